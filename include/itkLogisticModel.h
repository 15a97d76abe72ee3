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

/** One additive term of a boosted model: adds Below to the score when the feature's value (the model's row, before
 * standardisation) is below Threshold, else Above (a value that is not a number counts as not below). */
struct ModelStump
{
  std::size_t Feature{ 0 };
  double      Threshold{ 0.0 };
  double      Below{ 0.0 };
  double      Above{ 0.0 };
};

/** What LogisticModel::Train fits: the linear score only, boosted stumps only (the linear weights stay 0), or the
 * linear score first and stumps boosted on top of it. */
enum class ModelKind
{
  Logistic,
  BoostedStumps,
  LogisticPlusStumps
};

/** The name of a model kind on the command line and in a study's record: "logistic", "stumps",
 * "logistic+stumps". */
LinesOfCurvature_EXPORT std::string
                        ModelKindName(ModelKind kind);
/** The kind of a name ModelKindName writes; throws (one line) for any other. */
LinesOfCurvature_EXPORT ModelKind
ModelKindFromName(const std::string & name);

/** How LogisticModel::Train fits a model. */
struct ModelTrainingSettings
{
  ModelKind Kind{ ModelKind::Logistic };
  /** L2 penalty of the linear weights (standardised features; the bias is not penalised). */
  double Lambda{ 1.0 };
  /** Boosting rounds (one stump each; stumps on the same feature and threshold are merged). */
  unsigned int Rounds{ 200 };
  /** Each stump's values are its Newton step times this (0 < shrinkage <= 1). */
  double Shrinkage{ 0.1 };
  /** A stump's threshold is one of the quantiles k / Bins of its feature on the training rows. */
  unsigned int Bins{ 32 };
  /** L2 penalty of a stump's two values (in units of the summed Hessian of the logistic loss). */
  double LeafPenalty{ 1.0 };
  /** Each side of a stump must hold at least this much of the logistic loss's Hessian (about 4 / p(1-p) rows). */
  double MinimumLeafWeight{ 1.0 };
};

/** \class LogisticModel
 * \brief The CAD's second-stage score: the logistic of an additive score over named candidate features, a linear
 * part (L2-regularised logistic regression) plus, optionally, boosted stumps.
 *
 * The score of a row x is  Bias + sum_j Weights_j (x_j - Mean_j) / Scale_j + sum_k Stump_k(x),  and the probability
 * of a polyp its logistic.  Features are standardised (mean, standard deviation of the training set) and the linear
 * weights found by Newton's method (iteratively reweighted least squares, at most 50 iterations) on the penalised
 * log-likelihood with penalty lambda/2 |w|^2 (the bias is not penalised).  Stumps are fitted by gradient boosting of
 * the logistic loss (one Newton step per stump, shrunk; thresholds at training quantiles): each stump is a step
 * function of one feature, so the sum can follow a window (a polyp's contrast lies between untagged and tagged
 * stool's) or a bounded effect without choosing squares by hand, and no single feature can move the score without
 * bound on a scan unlike the training ones.  The model is a small JSON file:
 * {"type": "logistic" or "boosted-stumps", "features": [...], "mean": [...], "scale": [...], "weights": [...],
 * "bias": b, "stumps": [{"feature": name, "threshold": t, "below": a, "above": c}, ...] (boosted-stumps only),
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
  /** Boosted stumps added to the linear score (empty for a plain logistic model). */
  std::vector<ModelStump> Stumps;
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
  /** The same with every setting of the fit (the kind of model, its penalties, the boosting). Deterministic: the
   * same rows give the same model. */
  static LogisticModel
  Train(const std::vector<std::string> &         featureNames,
        const std::vector<std::vector<double>> & x,
        const std::vector<int> &                 labels,
        const ModelTrainingSettings &            settings);

  /** The additive score (the logit of Predict) for one row of features. */
  double
  Score(const std::vector<double> & row) const;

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
/** The same with every setting of the fit. */
LinesOfCurvature_EXPORT std::vector<double>
                        CrossValidatedPredictions(const std::vector<std::string> &         featureNames,
                                                  const std::vector<std::vector<double>> & x,
                                                  const std::vector<int> &                 labels,
                                                  const std::vector<std::size_t> &         groups,
                                                  unsigned int                             folds,
                                                  const ModelTrainingSettings &            settings);

} // end namespace LinesOfCurvature
} // end namespace itk

#endif
