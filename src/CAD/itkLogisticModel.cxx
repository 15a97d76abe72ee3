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
#include "itkEnumNameTable.h"
#include "itkMacro.h"
#include "itk_eigen.h"
#include ITK_EIGEN(Dense)

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

namespace itk {
namespace LinesOfCurvature {
inline namespace Model {

namespace {
double
Sigmoid(double t)
{
  return t >= 0.0 ? 1.0 / (1.0 + std::exp(-t)) : std::exp(t) / (1.0 + std::exp(t));
}
} // namespace

namespace {
constexpr NamedEnumerator<ModelKind> ModelKindNames[] = { { ModelKind::Logistic, "logistic" },
                                                          { ModelKind::BoostedTrees, "trees" },
                                                          { ModelKind::LogisticPlusTrees, "logistic+trees" } };
} // namespace

std::string
ModelKindName(ModelKind kind)
{
  return NameInTable(ModelKindNames, kind, "logistic");
}

ModelKind
ModelKindFromName(const std::string & name)
{
  ModelKind kind = ModelKind::Logistic;
  if (!EnumeratorInTable(ModelKindNames, name, kind))
  {
    itkGenericExceptionMacro(<< "unknown model kind '" << name << "' (" << NamesInTable(ModelKindNames) << ")");
  }
  return kind;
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

/** The split thresholds of one feature: midpoints below the quantiles k / bins (k = 1 .. bins - 1) of its values,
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

/** The boosting's view of the training rows: each feature's thresholds and each row's bin (thresholds <= value). */
struct BinnedRows
{
  std::vector<std::vector<double>>      Thresholds;
  std::vector<std::vector<std::size_t>> Bin; // [feature][row]
};

/** Grows one tree on the rows `rows` of `binned` with gradients g and Hessians h, to `depth` more splits; appends its
 * nodes to `tree` and returns the index of its root. */
std::size_t
GrowTree(ModelTree &                      tree,
         const BinnedRows &               binned,
         const std::vector<std::size_t> & rows,
         const std::vector<double> &      g,
         const std::vector<double> &      h,
         unsigned int                     depth,
         const ModelTrainingSettings &    settings)
{
  double G = 0.0, H = 0.0;
  for (std::size_t i : rows)
  {
    G += g[i];
    H += h[i];
  }
  const double lambda = settings.LeafPenalty;
  const auto   leaf = [&]() {
    ModelTreeNode node;
    node.Value = -settings.Shrinkage * G / (H + lambda);
    tree.Nodes.push_back(node);
    return tree.Nodes.size() - 1;
  };
  if (depth == 0)
  {
    return leaf();
  }
  const std::size_t d = binned.Thresholds.size();
  double            bestGain = 1e-12;
  std::size_t       bestFeature = d, bestSplit = 0;
  for (std::size_t j = 0; j < d; ++j)
  {
    const std::size_t   splits = binned.Thresholds[j].size();
    std::vector<double> gb(splits + 1, 0.0), hb(splits + 1, 0.0);
    for (std::size_t i : rows)
    {
      gb[binned.Bin[j][i]] += g[i];
      hb[binned.Bin[j][i]] += h[i];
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
      }
    }
  }
  if (bestFeature == d)
  {
    return leaf(); // no split lowers the loss
  }
  std::vector<std::size_t> below, above;
  for (std::size_t i : rows)
  {
    (binned.Bin[bestFeature][i] <= bestSplit ? below : above).push_back(i);
  }
  ModelTreeNode split;
  split.Leaf = false;
  split.Feature = bestFeature;
  split.Threshold = binned.Thresholds[bestFeature][bestSplit];
  tree.Nodes.push_back(split);
  const std::size_t at = tree.Nodes.size() - 1;
  const std::size_t left = GrowTree(tree, binned, below, g, h, depth - 1, settings);
  const std::size_t right = GrowTree(tree, binned, above, g, h, depth - 1, settings);
  tree.Nodes[at].Below = left;
  tree.Nodes[at].Above = right;
  return at;
}

/** Adds `settings.Rounds` trees to `model` by gradient boosting of the logistic loss from its current scores; trees of
 * one split on the same feature and threshold are merged into one. */
void
BoostTrees(LogisticModel &                          model,
           const std::vector<std::vector<double>> & x,
           const std::vector<int> &                 labels,
           const ModelTrainingSettings &            settings)
{
  const std::size_t n = x.size(), d = model.Features.size();
  BinnedRows        binned;
  binned.Thresholds.resize(d);
  binned.Bin.assign(d, std::vector<std::size_t>(n, 0));
  for (std::size_t j = 0; j < d; ++j)
  {
    std::vector<double> column(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      column[i] = x[i][j];
    }
    binned.Thresholds[j] = QuantileThresholds(column, settings.Bins);
    for (std::size_t i = 0; i < n; ++i)
    {
      binned.Bin[j][i] =
        static_cast<std::size_t>(std::upper_bound(binned.Thresholds[j].begin(), binned.Thresholds[j].end(), x[i][j]) -
                                 binned.Thresholds[j].begin());
    }
  }
  std::vector<double> score(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    score[i] = model.Score(x[i]);
  }
  std::vector<std::size_t> all(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    all[i] = i;
  }
  std::map<std::pair<std::size_t, double>, std::size_t> stumps; // (feature, threshold) -> tree of one split
  std::vector<double>                                   g(n), h(n);
  for (unsigned int round = 0; round < settings.Rounds; ++round)
  {
    for (std::size_t i = 0; i < n; ++i)
    {
      const double p = Sigmoid(score[i]);
      g[i] = p - (labels[i] ? 1.0 : 0.0);
      h[i] = std::max(1e-12, p * (1.0 - p));
    }
    ModelTree tree;
    GrowTree(tree, binned, all, g, h, settings.TreeDepth, settings);
    if (tree.Nodes.front().Leaf)
    {
      break; // no split lowers the loss
    }
    for (std::size_t i = 0; i < n; ++i)
    {
      score[i] += tree.Evaluate(x[i]);
    }
    if (tree.Depth() == 1)
    {
      const auto key = std::make_pair(tree.Nodes[0].Feature, tree.Nodes[0].Threshold);
      const auto found = stumps.find(key);
      if (found != stumps.end())
      {
        auto & merged = model.Trees[found->second];
        merged.Nodes[merged.Nodes[0].Below].Value += tree.Nodes[tree.Nodes[0].Below].Value;
        merged.Nodes[merged.Nodes[0].Above].Value += tree.Nodes[tree.Nodes[0].Above].Value;
        continue;
      }
      stumps.emplace(key, model.Trees.size());
    }
    model.Trees.push_back(std::move(tree));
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
      !(settings.LeafPenalty >= 0.0) || !(settings.MinimumLeafWeight >= 0.0) || settings.TreeDepth < 1 ||
      settings.TreeDepth > 8)
  {
    itkGenericExceptionMacro(<< "LogisticModel::Train: penalties >= 0, shrinkage in (0, 1], at least 2 bins and a "
                                "tree depth of 1 to 8");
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
  if (settings.Kind == ModelKind::BoostedTrees)
  {
    std::size_t positives = 0;
    for (int label : labels)
    {
      positives += label ? 1 : 0;
    }
    model.Bias = std::log(static_cast<double>(positives) / static_cast<double>(n - positives));
    BoostTrees(model, x, labels, settings);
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
  if (settings.Kind == ModelKind::LogisticPlusTrees)
  {
    BoostTrees(model, x, labels, settings);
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
  for (const auto & tree : Trees)
  {
    t += tree.Evaluate(row);
  }
  return t;
}

double
ModelTree::Evaluate(const std::vector<double> & row) const
{
  std::size_t at = 0;
  for (std::size_t steps = 0; steps <= Nodes.size() && at < Nodes.size(); ++steps)
  {
    const auto & node = Nodes[at];
    if (node.Leaf)
    {
      return node.Value;
    }
    at = row[node.Feature] < node.Threshold ? node.Below : node.Above;
  }
  itkGenericExceptionMacro(<< "ModelTree::Evaluate: a malformed tree (a node index out of range or a cycle)");
}

unsigned int
ModelTree::Depth() const
{
  // Nodes are written parent before child (GrowTree and the JSON reader): one pass from the root down.
  std::vector<unsigned int> depth(Nodes.size(), 0);
  unsigned int              deepest = 0;
  for (std::size_t i = 0; i < Nodes.size(); ++i)
  {
    if (!Nodes[i].Leaf)
    {
      for (const std::size_t child : { Nodes[i].Below, Nodes[i].Above })
      {
        if (child > i && child < Nodes.size())
        {
          depth[child] = depth[i] + 1;
          deepest = std::max(deepest, depth[child]);
        }
      }
    }
  }
  return deepest;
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
  j.Set("type", JsonValue::MakeString(Trees.empty() ? "logistic" : "boosted-trees"));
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
  if (!Trees.empty())
  {
    JsonValue trees = JsonValue::MakeArray();
    for (const auto & tree : Trees)
    {
      const std::function<JsonValue(std::size_t)> node = [&](std::size_t at) {
        const auto & n = tree.Nodes[at];
        if (n.Leaf)
        {
          return JsonValue::MakeNumber(n.Value);
        }
        JsonValue t = JsonValue::MakeObject();
        t.Set("feature", JsonValue::MakeString(Features[n.Feature]));
        t.Set("threshold", JsonValue::MakeNumber(n.Threshold));
        t.Set("below", node(n.Below));
        t.Set("above", node(n.Above));
        return t;
      };
      trees.Append(node(0));
    }
    j.Set("trees", trees);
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
  if (type != "logistic" && type != "boosted-trees")
  {
    itkGenericExceptionMacro(<< context << ": type must be \"logistic\" or \"boosted-trees\"");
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
  if (type == "boosted-trees")
  {
    for (const auto & t : json.Get("trees", context).AsArray(context + ": trees"))
    {
      ModelTree                                                                       tree;
      const std::function<void(const JsonValue &, const std::string &, unsigned int)> read =
        [&](const JsonValue & v, const std::string & where, unsigned int level) {
          ModelTreeNode node;
          if (!v.IsObject())
          {
            node.Value = v.AsNumber(where);
            if (!std::isfinite(node.Value))
            {
              itkGenericExceptionMacro(<< where << ": a leaf must be a finite number");
            }
            tree.Nodes.push_back(node);
            return;
          }
          if (level >= 16)
          {
            itkGenericExceptionMacro(<< where << ": trees deeper than 16 splits are not read");
          }
          const std::string name = v.Get("feature", where).AsString(where + ".feature");
          const auto        at = std::find(m.Features.begin(), m.Features.end(), name);
          if (at == m.Features.end())
          {
            itkGenericExceptionMacro(<< where << ": feature '" << name << "' is not one of the model's features");
          }
          node.Leaf = false;
          node.Feature = static_cast<std::size_t>(at - m.Features.begin());
          node.Threshold = v.Get("threshold", where).AsNumber(where + ".threshold");
          if (!std::isfinite(node.Threshold))
          {
            itkGenericExceptionMacro(<< where << ": the threshold must be a finite number");
          }
          tree.Nodes.push_back(node);
          const std::size_t self = tree.Nodes.size() - 1;
          tree.Nodes[self].Below = tree.Nodes.size();
          read(v.Get("below", where), where + ".below", level + 1);
          tree.Nodes[self].Above = tree.Nodes.size();
          read(v.Get("above", where), where + ".above", level + 1);
        };
      read(t, context + ": trees[]", 0);
      if (tree.Nodes.front().Leaf)
      {
        itkGenericExceptionMacro(<< context << ": trees[]: a tree must split at its root");
      }
      m.Trees.push_back(std::move(tree));
    }
    if (m.Trees.empty())
    {
      itkGenericExceptionMacro(<< context << ": a boosted-trees model needs at least one tree");
    }
  }
  else if (json.Has("trees"))
  {
    itkGenericExceptionMacro(<< context << ": a logistic model has no trees (type \"boosted-trees\" has)");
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

} // end namespace Model
} // end namespace LinesOfCurvature
} // end namespace itk
