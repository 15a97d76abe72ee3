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

#include "LinesOfCurvatureCADExport.h"
#include "itkJsonValue.h"

#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Model {

/** A calibrated operating point of a scoring model: on its training FROC (out-of-fold scores, polyps >= 6 mm),
 * marking at scores >= Threshold gave FalsePositivesPerScan false marks per scan and found Sensitivity of the
 * polyps. */
struct ModelOperatingPoint
{
  double FalsePositivesPerScan{ 0.0 };
  double Threshold{ 0.5 };
  double Sensitivity{ 0.0 };
};

/** A node of a boosted regression tree: a split (rows whose value of Feature, before standardisation, is below
 * Threshold go to node Below, the others, also a value that is not a number, to node Above) or, when Leaf, a value
 * added to the score. */
struct ModelTreeNode
{
  bool        Leaf{ true };
  double      Value{ 0.0 };
  std::size_t Feature{ 0 };
  double      Threshold{ 0.0 };
  std::size_t Below{ 0 };
  std::size_t Above{ 0 };
};

/** One additive term of a boosted model: a regression tree over the model's features, its root Nodes[0] (a stump is
 * a tree of one split and two leaves). */
struct LinesOfCurvatureCAD_EXPORT ModelTree
{
  std::vector<ModelTreeNode> Nodes;

  /** The value of the leaf a row reaches. */
  double
  Evaluate(const std::vector<double> & row) const;
  /** Splits on the longest path from the root to a leaf. */
  unsigned int
  Depth() const;
};

/** What LogisticModel::Train fits: the linear score only, boosted trees only (the linear weights stay 0), or the
 * linear score first and trees boosted on top of it. */
enum class ModelKind
{
  Logistic,
  BoostedTrees,
  LogisticPlusTrees
};

/** The name of a model kind on the command line and in a study's record: "logistic", "trees",
 * "logistic+trees". */
LinesOfCurvatureCAD_EXPORT std::string
                           ModelKindName(ModelKind kind);
/** The kind of a name ModelKindName writes; throws (one line) for any other. */
LinesOfCurvatureCAD_EXPORT ModelKind
ModelKindFromName(const std::string & name);

/** How LogisticModel::Train fits a model. */
struct ModelTrainingSettings
{
  ModelKind Kind{ ModelKind::Logistic };
  /** L2 penalty of the linear weights (standardised features; the bias is not penalised). */
  double Lambda{ 1.0 };
  /** Boosting rounds (one tree each; trees of one split on the same feature and threshold are merged). */
  unsigned int Rounds{ 200 };
  /** Splits from a tree's root to its leaves at most (1: stumps; 2 or more let features act together, e.g. a high
   * curvedness counting for a candidate of low contrast and against one of a polyp's). */
  unsigned int TreeDepth{ 3 };
  /** Each tree's leaf values are their Newton step times this (0 < shrinkage <= 1). */
  double Shrinkage{ 0.1 };
  /** A split's threshold is one of the quantiles k / Bins of its feature on the training rows. */
  unsigned int Bins{ 32 };
  /** L2 penalty of a leaf's value (in units of the summed Hessian of the logistic loss). */
  double LeafPenalty{ 1.0 };
  /** Each side of a split must hold at least this much of the logistic loss's Hessian (about 4 / p(1-p) rows). */
  double MinimumLeafWeight{ 1.0 };
};

/** \class LogisticModel
 * \brief The CAD's second-stage score: the logistic of an additive score over named candidate features, a linear
 * part (L2-regularised logistic regression) plus, optionally, boosted regression trees.
 *
 * The score of a row x is  Bias + sum_j Weights_j (x_j - Mean_j) / Scale_j + sum_k Tree_k(x),  and the probability
 * of a polyp its logistic.  Features are standardised (mean, standard deviation of the training set) and the linear
 * weights found by Newton's method (iteratively reweighted least squares, at most 50 iterations) on the penalised
 * log-likelihood with penalty lambda/2 |w|^2 (the bias is not penalised).  Trees are fitted by gradient boosting of
 * the logistic loss (each grown greedily to ModelTrainingSettings::TreeDepth on the gradient and Hessian, its leaves
 * one shrunk Newton step; thresholds at training quantiles): a sum of trees can follow a window of a feature (a
 * polyp's contrast lies between untagged and tagged stool's) and, with two or more levels, features acting together,
 * without squares or products chosen by hand, and no feature can move the score without bound on a scan unlike the
 * training ones.  The model is a small JSON file:
 * {"type": "logistic" or "boosted-trees", "features": [...], "mean": [...], "scale": [...], "weights": [...],
 * "bias": b, "trees": [node, ...] (boosted-trees only; node = {"feature": name, "threshold": t, "below": node or
 * value, "above": node or value}),
 * "operating_points": [...], "default_false_positives_per_scan": f, "provenance": {...}}; the operating points
 * (the threshold for a budget of false marks per scan, calibrated on training data) and the provenance (which scans
 * trained it, with which settings, and how it was checked) are optional; the provenance is kept as written. */
class LinesOfCurvatureCAD_EXPORT LogisticModel
{
public:
  std::vector<std::string> Features;
  std::vector<double>      Mean;
  std::vector<double>      Scale;
  std::vector<double>      Weights;
  double                   Bias{ 0.0 };
  /** Boosted trees added to the linear score (empty for a plain logistic model). */
  std::vector<ModelTree> Trees;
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
LinesOfCurvatureCAD_EXPORT std::vector<double>
                           CrossValidatedPredictions(const std::vector<std::string> &         featureNames,
                                                     const std::vector<std::vector<double>> & x,
                                                     const std::vector<int> &                 labels,
                                                     const std::vector<std::size_t> &         groups,
                                                     unsigned int                             folds,
                                                     const ModelTrainingSettings &            settings = {});

} // end namespace Model
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
