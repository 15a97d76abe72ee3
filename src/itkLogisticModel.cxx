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

#include <cmath>

namespace itk {
namespace LinesOfCurvature {

namespace {
double
Sigmoid(double t)
{
  return t >= 0.0 ? 1.0 / (1.0 + std::exp(-t)) : std::exp(t) / (1.0 + std::exp(t));
}
} // namespace

LogisticModel
LogisticModel::Train(const std::vector<std::string> &         featureNames,
                     const std::vector<std::vector<double>> & x,
                     const std::vector<int> &                 labels,
                     double                                   lambda)
{
  const std::size_t n = x.size(), d = featureNames.size();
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
    positives += labels[i] ? 1 : 0;
  }
  if (positives == 0 || positives == n)
  {
    itkGenericExceptionMacro(<< "LogisticModel::Train: the training set holds one class only (" << positives
                             << " positives of " << n << ")");
  }
  LogisticModel model;
  model.Features = featureNames;
  model.Mean.assign(d, 0.0);
  model.Scale.assign(d, 1.0);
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
  Eigen::MatrixXd penalty = lambda * Eigen::MatrixXd::Identity(d + 1, d + 1);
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
  model.Weights.resize(d);
  for (std::size_t j = 0; j < d; ++j)
  {
    model.Weights[j] = beta(j + 1);
  }
  return model;
}

double
LogisticModel::Predict(const std::vector<double> & row) const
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
  return Sigmoid(t);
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
  j.Set("type", JsonValue::MakeString("logistic"));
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
  if (json.Get("type", context).AsString(context + ": type") != "logistic")
  {
    itkGenericExceptionMacro(<< context << ": type must be \"logistic\"");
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
    const LogisticModel model = LogisticModel::Train(featureNames, trainX, trainY, lambda);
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
