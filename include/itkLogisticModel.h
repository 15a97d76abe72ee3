/*=========================================================================
 *
 *  LinesOfCurvature: lines of curvature for polyp detection in CT colonography.
 *
 *  Licensed under the Apache License, Version 2.0 (the "License");
 *  you may not use this file except in compliance with the License.
 *  You may obtain a copy of the License at
 *
 *         http://www.apache.org/licenses/LICENSE-2.0.txt
 *
 *=========================================================================*/
#ifndef itkLogisticModel_h
#define itkLogisticModel_h

#include "LinesOfCurvatureExport.h"
#include "itkLinesOfCurvatureJson.h"

#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {

/** A calibrated operating point of a scoring model: on its training FROC (out-of-fold scores, polyps >= 6 mm),
 * marking at scores >= Threshold gave FalsePositivesPerScan false marks per scan and found Sensitivity of the
 * polyps. */
struct ModelOperatingPoint
{
  double FalsePositivesPerScan{ 0.0 };
  double Threshold{ 0.5 };
  double Sensitivity{ 0.0 };
};

/** \class LogisticModel
 * \brief L2-regularised logistic regression over named candidate features, the CAD's second-stage score.
 *
 * Features are standardised (mean, standard deviation of the training set) and the weights found by
 * Newton's method (iteratively reweighted least squares, at most 50 iterations) on the penalised
 * log-likelihood with penalty lambda/2 |w|^2 (the bias is not penalised).  The model is a small JSON file:
 * {"type": "logistic", "features": [...], "mean": [...], "scale": [...], "weights": [...], "bias": b,
 * "operating_points": [...], "default_false_positives_per_scan": f, "provenance": {...}}; the operating points
 * (the threshold for a budget of false marks per scan, calibrated on training data) and the provenance (which scans
 * trained it, with which settings, and how it was checked) are optional; the provenance is kept as written. */
class LinesOfCurvature_EXPORT LogisticModel
{
public:
  std::vector<std::string> Features;
  std::vector<double>      Mean;
  std::vector<double>      Scale;
  std::vector<double>      Weights;
  double                   Bias{ 0.0 };
  /** Where the model comes from (an object; null when unknown): written and read back unchanged. */
  JsonValue Provenance;
  /** Calibrated operating points, false marks per scan ascending (empty: uncalibrated). */
  std::vector<ModelOperatingPoint> OperatingPoints;
  /** The operating point a mark uses unless told otherwise (false marks per scan; 0: threshold 0.5). */
  double DefaultFalsePositivesPerScan{ 0.0 };

  /** The threshold of the most sensitive calibrated point with at most `falsePositivesPerScan` false marks per
   * scan; throws (one line) when the model is uncalibrated or no point is that strict. */
  double
  ThresholdForFalsePositives(double falsePositivesPerScan) const;
  /** ThresholdForFalsePositives(DefaultFalsePositivesPerScan), or 0.5 for an uncalibrated model. */
  double
  DefaultThreshold() const;

  /** Trains on rows of `x` (one per candidate, columns = `featureNames`) with labels 0 / 1. Throws when the
   * data are empty, ragged, or hold one class only. */
  static LogisticModel
  Train(const std::vector<std::string> &         featureNames,
        const std::vector<std::vector<double>> & x,
        const std::vector<int> &                 labels,
        double                                   lambda = 1.0);

  /** Probability of the positive class for one row of features (in the order of Features). */
  double
  Predict(const std::vector<double> & row) const;

  JsonValue
  ToJson() const;
  /** Reads a model; `context` names its source in messages. Throws on a malformed model. */
  static LogisticModel
  FromJson(const JsonValue & json, const std::string & context);
};

/** Out-of-fold probabilities by k-fold cross-validation where folds follow `groups` (e.g. the scan each
 * candidate comes from, so that no scan is in its own training set): group g goes to fold g mod k. */
LinesOfCurvature_EXPORT std::vector<double>
                        CrossValidatedPredictions(const std::vector<std::string> &         featureNames,
                                                  const std::vector<std::vector<double>> & x,
                                                  const std::vector<int> &                 labels,
                                                  const std::vector<std::size_t> &         groups,
                                                  unsigned int                             folds,
                                                  double                                   lambda = 1.0);

} // end namespace LinesOfCurvature
} // end namespace itk

#endif
