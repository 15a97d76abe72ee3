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
#include "itkLogisticModel.h"
#include "itkMacro.h"
#include "itk_eigen.h"
#include ITK_EIGEN(Dense)

#include <algorithm>
#include <cmath>
#include <map>

namespace itk {
namespace LinesOfCurvature {

namespace {
double
Sigmoid(double t)
{
  return t >= 0.0 ? 1.0 / (1.0 + std::exp(-t)) : std::exp(t) / (1.0 + std::exp(t));
}
} // namespace

std::string
ModelKindName(ModelKind kind)
{
  switch (kind)
  {
    case ModelKind::Logistic:
      return "logistic";
    case ModelKind::BoostedStumps:
      return "stumps";
    case ModelKind::LogisticPlusStumps:
      return "logistic+stumps";
  }
  return "logistic";
}

ModelKind
ModelKindFromName(const std::string & name)
{
  for (const auto kind : { ModelKind::Logistic, ModelKind::BoostedStumps, ModelKind::LogisticPlusStumps })
  {
    if (ModelKindName(kind) == name)
    {
      return kind;
    }
  }
  itkGenericExceptionMacro(<< "unknown model kind '" << name << "' (logistic, stumps or logistic+stumps)");
}

namespace {
/** Throws unless `x` and `labels` are a non-empty, rectangular, two-class training set of `d` features. */
void
CheckTrainingSet(std::size_t d, const std::vector<std::vector<double>> & x, const std::vector<int> & labels)
{
  const std::size_t n = x.size();
  if (n == 0 || labels.size() != n)
  {
    itkGenericExceptionMacro(<< "LogisticModel::Train: " << n << " rows and " << labels.size() << " labels");
  }
  std::size_t positives = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    if (x[i].size() != d)
    {
      itkGenericExceptionMacro(<< "LogisticModel::Train: row " << i << " has " << x[i].size() << " features, expected "
                               << d);
    }
    for (double v : x[i])
    {
      if (!std::isfinite(v))
      {
        itkGenericExceptionMacro(<< "LogisticModel::Train: row " << i << " holds a value that is not a finite number");
      }
    }
    positives += labels[i] ? 1 : 0;
  }
  if (positives == 0 || positives == n)
  {
    itkGenericExceptionMacro(<< "LogisticModel::Train: the training set holds one class only (" << positives
                             << " positives of " << n << ")");
  }
}

/** The stump thresholds of one feature: midpoints below the quantiles k / bins (k = 1 .. bins - 1) of its values,
 * each strictly inside their range, ascending and distinct. */
std::vector<double>
QuantileThresholds(std::vector<double> values, unsigned int bins)
{
  std::sort(values.begin(), values.end());
  std::vector<double> thresholds;
  const std::size_t   n = values.size();
  for (unsigned int k = 1; k < bins; ++k)
  {
    const std::size_t at = (n * k) / bins;
    if (at == 0 || at >= n)
    {
      continue;
    }
    // The largest value below values[at]: the split lies between the two.
    const auto below = std::lower_bound(values.begin(), values.end(), values[at]);
    if (below == values.begin())
    {
      continue;
    }
    const double t = 0.5 * (*(below - 1) + values[at]);
    if (thresholds.empty() || t > thresholds.back())
    {
      thresholds.push_back(t);
    }
  }
  return thresholds;
}

/** Adds `settings.Rounds` stumps to `model` by gradient boosting of the logistic loss from its current scores. */
void
BoostStumps(LogisticModel &                          model,
            const std::vector<std::vector<double>> & x,
            const std::vector<int> &                 labels,
            const ModelTrainingSettings &            settings)
{
  const std::size_t                     n = x.size(), d = model.Features.size();
  std::vector<std::vector<double>>      thresholds(d);
  std::vector<std::vector<std::size_t>> bin(d, std::vector<std::size_t>(n, 0)); // thresholds <= value
  for (std::size_t j = 0; j < d; ++j)
  {
    std::vector<double> column(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      column[i] = x[i][j];
    }
    thresholds[j] = QuantileThresholds(column, settings.Bins);
    for (std::size_t i = 0; i < n; ++i)
    {
      bin[j][i] = static_cast<std::size_t>(std::upper_bound(thresholds[j].begin(), thresholds[j].end(), x[i][j]) -
                                           thresholds[j].begin());
    }
  }
  std::vector<double> score(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    score[i] = model.Score(x[i]);
  }
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> merged; // (feature, threshold index) -> stump
  std::vector<double>                                        g(n), h(n);
  for (unsigned int round = 0; round < settings.Rounds; ++round)
  {
    double G = 0.0, H = 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
      const double p = Sigmoid(score[i]);
      g[i] = p - (labels[i] ? 1.0 : 0.0);
      h[i] = std::max(1e-12, p * (1.0 - p));
      G += g[i];
      H += h[i];
    }
    const double lambda = settings.LeafPenalty;
    double       bestGain = 1e-12;
    std::size_t  bestFeature = d, bestSplit = 0;
    double       bestGL = 0.0, bestHL = 0.0;
    for (std::size_t j = 0; j < d; ++j)
    {
      const std::size_t   splits = thresholds[j].size();
      std::vector<double> gb(splits + 1, 0.0), hb(splits + 1, 0.0);
      for (std::size_t i = 0; i < n; ++i)
      {
        gb[bin[j][i]] += g[i];
        hb[bin[j][i]] += h[i];
      }
      double GL = 0.0, HL = 0.0;
      for (std::size_t k = 0; k < splits; ++k)
      {
        GL += gb[k];
        HL += hb[k];
        const double GR = G - GL, HR = H - HL;
        if (HL < settings.MinimumLeafWeight || HR < settings.MinimumLeafWeight)
        {
          continue;
        }
        const double gain = GL * GL / (HL + lambda) + GR * GR / (HR + lambda) - G * G / (H + lambda);
        if (gain > bestGain)
        {
          bestGain = gain;
          bestFeature = j;
          bestSplit = k;
          bestGL = GL;
          bestHL = HL;
        }
      }
    }
    if (bestFeature == d)
    {
      break; // no split lowers the loss
    }
    const double below = -settings.Shrinkage * bestGL / (bestHL + lambda);
    const double above = -settings.Shrinkage * (G - bestGL) / (H - bestHL + lambda);
    const auto   key = std::make_pair(bestFeature, bestSplit);
    const auto   found = merged.find(key);
    if (found == merged.end())
    {
      merged.emplace(key, model.Stumps.size());
      model.Stumps.push_back({ bestFeature, thresholds[bestFeature][bestSplit], below, above });
    }
    else
    {
      model.Stumps[found->second].Below += below;
      model.Stumps[found->second].Above += above;
    }
    for (std::size_t i = 0; i < n; ++i)
    {
      score[i] += bin[bestFeature][i] <= bestSplit ? below : above;
    }
  }
}
} // namespace

LogisticModel
LogisticModel::Train(const std::vector<std::string> &         featureNames,
                     const std::vector<std::vector<double>> & x,
                     const std::vector<int> &                 labels,
                     double                                   lambda)
{
  ModelTrainingSettings settings;
  settings.Lambda = lambda;
  return Train(featureNames, x, labels, settings);
}

LogisticModel
LogisticModel::Train(const std::vector<std::string> &         featureNames,
                     const std::vector<std::vector<double>> & x,
                     const std::vector<int> &                 labels,
                     const ModelTrainingSettings &            settings)
{
  const std::size_t n = x.size(), d = featureNames.size();
  CheckTrainingSet(d, x, labels);
  if (!(settings.Lambda >= 0.0) || !(settings.Shrinkage > 0.0 && settings.Shrinkage <= 1.0) || settings.Bins < 2 ||
      !(settings.LeafPenalty >= 0.0) || !(settings.MinimumLeafWeight >= 0.0))
  {
    itkGenericExceptionMacro(<< "LogisticModel::Train: penalties >= 0, shrinkage in (0, 1] and at least 2 bins");
  }
  LogisticModel model;
  model.Features = featureNames;
  model.Mean.assign(d, 0.0);
  model.Scale.assign(d, 1.0);
  model.Weights.assign(d, 0.0);
  for (std::size_t j = 0; j < d; ++j)
  {
    double s = 0.0, s2 = 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
      s += x[i][j];
      s2 += x[i][j] * x[i][j];
    }
    model.Mean[j] = s / n;
    const double variance = std::max(0.0, s2 / n - model.Mean[j] * model.Mean[j]);
    model.Scale[j] = variance > 1e-24 ? std::sqrt(variance) : 1.0;
  }
  if (settings.Kind == ModelKind::BoostedStumps)
  {
    std::size_t positives = 0;
    for (int label : labels)
    {
      positives += label ? 1 : 0;
    }
    model.Bias = std::log(static_cast<double>(positives) / static_cast<double>(n - positives));
    BoostStumps(model, x, labels, settings);
    return model;
  }
  // Design matrix with a leading column of ones for the bias.
  Eigen::MatrixXd A(n, d + 1);
  Eigen::VectorXd y(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    A(i, 0) = 1.0;
    for (std::size_t j = 0; j < d; ++j)
    {
      A(i, j + 1) = (x[i][j] - model.Mean[j]) / model.Scale[j];
    }
    y(i) = labels[i] ? 1.0 : 0.0;
  }
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(d + 1);
  Eigen::MatrixXd penalty = settings.Lambda * Eigen::MatrixXd::Identity(d + 1, d + 1);
  penalty(0, 0) = 0.0;
  for (int iteration = 0; iteration < 50; ++iteration)
  {
    const Eigen::VectorXd eta = A * beta;
    Eigen::VectorXd       p(n), w(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      p(i) = Sigmoid(eta(i));
      w(i) = std::max(1e-10, p(i) * (1.0 - p(i)));
    }
    const Eigen::VectorXd gradient = A.transpose() * (y - p) - penalty * beta;
    const Eigen::MatrixXd hessian = A.transpose() * w.asDiagonal() * A + penalty;
    const Eigen::VectorXd step = hessian.ldlt().solve(gradient);
    beta += step;
    if (step.norm() < 1e-10 * (1.0 + beta.norm()))
    {
      break;
    }
  }
  model.Bias = beta(0);
  for (std::size_t j = 0; j < d; ++j)
  {
    model.Weights[j] = beta(j + 1);
  }
  if (settings.Kind == ModelKind::LogisticPlusStumps)
  {
    BoostStumps(model, x, labels, settings);
  }
  return model;
}

double
LogisticModel::Score(const std::vector<double> & row) const
{
  if (row.size() != Weights.size())
  {
    itkGenericExceptionMacro(<< "LogisticModel::Predict: " << row.size() << " features, the model has "
                             << Weights.size());
  }
  double t = Bias;
  for (std::size_t j = 0; j < row.size(); ++j)
  {
    t += Weights[j] * (row[j] - Mean[j]) / Scale[j];
  }
  for (const auto & stump : Stumps)
  {
    t += row[stump.Feature] < stump.Threshold ? stump.Below : stump.Above;
  }
  return t;
}

double
LogisticModel::Predict(const std::vector<double> & row) const
{
  return Sigmoid(Score(row));
}

JsonValue
LogisticModel::ToJson() const
{
  auto numbers = [](const std::vector<double> & v) {
    JsonValue a = JsonValue::MakeArray();
    for (double x : v)
    {
      a.Append(JsonValue::MakeNumber(x));
    }
    return a;
  };
  JsonValue j = JsonValue::MakeObject();
  j.Set("type", JsonValue::MakeString(Stumps.empty() ? "logistic" : "boosted-stumps"));
  JsonValue names = JsonValue::MakeArray();
  for (const auto & f : Features)
  {
    names.Append(JsonValue::MakeString(f));
  }
  j.Set("features", names);
  j.Set("mean", numbers(Mean));
  j.Set("scale", numbers(Scale));
  j.Set("weights", numbers(Weights));
  j.Set("bias", JsonValue::MakeNumber(Bias));
  if (!Stumps.empty())
  {
    JsonValue stumps = JsonValue::MakeArray();
    for (const auto & stump : Stumps)
    {
      JsonValue t = JsonValue::MakeObject();
      t.Set("feature", JsonValue::MakeString(Features[stump.Feature]));
      t.Set("threshold", JsonValue::MakeNumber(stump.Threshold));
      t.Set("below", JsonValue::MakeNumber(stump.Below));
      t.Set("above", JsonValue::MakeNumber(stump.Above));
      stumps.Append(t);
    }
    j.Set("stumps", stumps);
  }
  if (!OperatingPoints.empty())
  {
    JsonValue points = JsonValue::MakeArray();
    for (const auto & o : OperatingPoints)
    {
      JsonValue q = JsonValue::MakeObject();
      q.Set("false_positives_per_scan", JsonValue::MakeNumber(o.FalsePositivesPerScan));
      q.Set("threshold", JsonValue::MakeNumber(o.Threshold));
      q.Set("sensitivity_6mm", JsonValue::MakeNumber(o.Sensitivity));
      points.Append(q);
    }
    j.Set("operating_points", points);
    j.Set("default_false_positives_per_scan", JsonValue::MakeNumber(DefaultFalsePositivesPerScan));
  }
  if (!Provenance.IsNull())
  {
    j.Set("provenance", Provenance);
  }
  return j;
}

LogisticModel
LogisticModel::FromJson(const JsonValue & json, const std::string & context)
{
  const std::string type = json.Get("type", context).AsString(context + ": type");
  if (type != "logistic" && type != "boosted-stumps")
  {
    itkGenericExceptionMacro(<< context << ": type must be \"logistic\" or \"boosted-stumps\"");
  }
  LogisticModel m;
  for (const auto & f : json.Get("features", context).AsArray(context + ": features"))
  {
    m.Features.push_back(f.AsString(context + ": features[]"));
  }
  auto numbers = [&](const char * key) {
    std::vector<double> v;
    for (const auto & e : json.Get(key, context).AsArray(context + ": " + key))
    {
      v.push_back(e.AsNumber(context + ": " + key + "[]"));
    }
    if (v.size() != m.Features.size())
    {
      itkGenericExceptionMacro(<< context << ": " << key << " has " << v.size() << " values for " << m.Features.size()
                               << " features");
    }
    return v;
  };
  m.Mean = numbers("mean");
  m.Scale = numbers("scale");
  m.Weights = numbers("weights");
  m.Bias = json.Get("bias", context).AsNumber(context + ": bias");
  if (type == "boosted-stumps")
  {
    for (const auto & t : json.Get("stumps", context).AsArray(context + ": stumps"))
    {
      const std::string where = context + ": stumps[]";
      const std::string name = t.Get("feature", where).AsString(where + ".feature");
      const auto        at = std::find(m.Features.begin(), m.Features.end(), name);
      if (at == m.Features.end())
      {
        itkGenericExceptionMacro(<< where << ": feature '" << name << "' is not one of the model's features");
      }
      ModelStump stump;
      stump.Feature = static_cast<std::size_t>(at - m.Features.begin());
      stump.Threshold = t.Get("threshold", where).AsNumber(where + ".threshold");
      stump.Below = t.Get("below", where).AsNumber(where + ".below");
      stump.Above = t.Get("above", where).AsNumber(where + ".above");
      if (!std::isfinite(stump.Threshold) || !std::isfinite(stump.Below) || !std::isfinite(stump.Above))
      {
        itkGenericExceptionMacro(<< where << ": threshold, below and above must be finite numbers");
      }
      m.Stumps.push_back(stump);
    }
    if (m.Stumps.empty())
    {
      itkGenericExceptionMacro(<< context << ": a boosted-stumps model needs at least one stump");
    }
  }
  else if (json.Has("stumps"))
  {
    itkGenericExceptionMacro(<< context << ": a logistic model has no stumps (type \"boosted-stumps\" has)");
  }
  if (json.Has("operating_points"))
  {
    for (const auto & q : json.Get("operating_points", context).AsArray(context + ": operating_points"))
    {
      const std::string   where = context + ": operating_points[]";
      ModelOperatingPoint o;
      o.FalsePositivesPerScan = q.Get("false_positives_per_scan", where).AsNumber(where + ".false_positives_per_scan");
      o.Threshold = q.Get("threshold", where).AsNumber(where + ".threshold");
      o.Sensitivity = q.Get("sensitivity_6mm", where).AsNumber(where + ".sensitivity_6mm");
      if (!(o.FalsePositivesPerScan >= 0.0) || !std::isfinite(o.FalsePositivesPerScan) || !std::isfinite(o.Threshold) ||
          !(o.Sensitivity >= 0.0 && o.Sensitivity <= 1.0))
      {
        itkGenericExceptionMacro(<< where
                                 << ": false marks per scan >= 0, a finite threshold and a sensitivity in [0, 1]");
      }
      if (!m.OperatingPoints.empty() && o.FalsePositivesPerScan < m.OperatingPoints.back().FalsePositivesPerScan)
      {
        itkGenericExceptionMacro(<< context << ": operating_points must be in ascending false marks per scan");
      }
      m.OperatingPoints.push_back(o);
    }
    m.DefaultFalsePositivesPerScan =
      json.Get("default_false_positives_per_scan", context).AsNumber(context + ": default_false_positives_per_scan");
    if (!(m.DefaultFalsePositivesPerScan >= 0.0) || !std::isfinite(m.DefaultFalsePositivesPerScan))
    {
      itkGenericExceptionMacro(<< context << ": default_false_positives_per_scan must be a number >= 0");
    }
    if (m.DefaultFalsePositivesPerScan > 0.0)
    {
      m.ThresholdForFalsePositives(m.DefaultFalsePositivesPerScan); // throws when no point fits
    }
  }
  if (json.Has("provenance"))
  {
    m.Provenance = json.Get("provenance", context);
    if (!m.Provenance.IsObject())
    {
      itkGenericExceptionMacro(<< context << ": provenance must be an object");
    }
  }
  for (double s : m.Scale)
  {
    if (!(s > 0.0) || !std::isfinite(s))
    {
      itkGenericExceptionMacro(<< context << ": every scale must be a positive number");
    }
  }
  return m;
}

double
LogisticModel::ThresholdForFalsePositives(double falsePositivesPerScan) const
{
  if (OperatingPoints.empty())
  {
    itkGenericExceptionMacro(<< "the scoring model has no calibrated operating points (train it with polyp-cad study "
                                "--train-model, or give a threshold)");
  }
  const ModelOperatingPoint * best = nullptr;
  for (const auto & o : OperatingPoints)
  {
    if (o.FalsePositivesPerScan <= falsePositivesPerScan + 1e-12)
    {
      best = &o; // ascending: the last that fits is the most sensitive
    }
  }
  if (best == nullptr)
  {
    itkGenericExceptionMacro(<< "the scoring model's strictest calibrated operating point has "
                             << OperatingPoints.front().FalsePositivesPerScan << " false marks per scan, more than "
                             << falsePositivesPerScan);
  }
  return best->Threshold;
}

double
LogisticModel::DefaultThreshold() const
{
  return OperatingPoints.empty() || !(DefaultFalsePositivesPerScan > 0.0)
           ? 0.5
           : ThresholdForFalsePositives(DefaultFalsePositivesPerScan);
}

std::vector<double>
CrossValidatedPredictions(const std::vector<std::string> &         featureNames,
                          const std::vector<std::vector<double>> & x,
                          const std::vector<int> &                 labels,
                          const std::vector<std::size_t> &         groups,
                          unsigned int                             folds,
                          double                                   lambda)
{
  ModelTrainingSettings settings;
  settings.Lambda = lambda;
  return CrossValidatedPredictions(featureNames, x, labels, groups, folds, settings);
}

std::vector<double>
CrossValidatedPredictions(const std::vector<std::string> &         featureNames,
                          const std::vector<std::vector<double>> & x,
                          const std::vector<int> &                 labels,
                          const std::vector<std::size_t> &         groups,
                          unsigned int                             folds,
                          const ModelTrainingSettings &            settings)
{
  if (groups.size() != x.size() || folds < 2)
  {
    itkGenericExceptionMacro(<< "CrossValidatedPredictions: one group per row and at least 2 folds are needed");
  }
  std::vector<double> out(x.size(), 0.5);
  for (unsigned int f = 0; f < folds; ++f)
  {
    std::vector<std::vector<double>> trainX;
    std::vector<int>                 trainY;
    for (std::size_t i = 0; i < x.size(); ++i)
    {
      if (groups[i] % folds != f)
      {
        trainX.push_back(x[i]);
        trainY.push_back(labels[i]);
      }
    }
    if (trainX.size() == x.size())
    {
      continue; // empty fold
    }
    const LogisticModel model = LogisticModel::Train(featureNames, trainX, trainY, settings);
    for (std::size_t i = 0; i < x.size(); ++i)
    {
      if (groups[i] % folds == f)
      {
        out[i] = model.Predict(x[i]);
      }
    }
  }
  return out;
}

} // end namespace LinesOfCurvature
} // end namespace itk
