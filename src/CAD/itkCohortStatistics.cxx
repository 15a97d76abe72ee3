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
#include "itkCohortStatistics.h"
#include "itkMacro.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>

namespace itk {
namespace LinesOfCurvature {
inline namespace Study {

double
Quantile(std::vector<double> values, double q)
{
  if (values.empty())
  {
    itkGenericExceptionMacro(<< "Quantile of an empty sample");
  }
  std::sort(values.begin(), values.end());
  q = std::min(1.0, std::max(0.0, q));
  const double      h = q * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(values.size() - 1, lo + 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

MedianIQR
ComputeMedianIQR(const std::vector<double> & values)
{
  MedianIQR r;
  r.Count = values.size();
  if (values.empty())
  {
    return r;
  }
  r.Median = Quantile(values, 0.5);
  r.Q1 = Quantile(values, 0.25);
  r.Q3 = Quantile(values, 0.75);
  return r;
}

namespace {
/** Standard normal upper tail P(Z > z). */
double
NormalUpperTail(double z)
{
  return 0.5 * std::erfc(z / std::sqrt(2.0));
}

/** Number of arrangements of m x's among m + n with each value of U = 0..mn (no ties), by the recurrence
 * c(m, n, u) = c(m - 1, n, u - n) + c(m, n - 1, u). Returned as probabilities. */
std::vector<double>
ExactUDistribution(std::size_t m, std::size_t n)
{
  // f[j][u]: counts for (i, j) with i the current number of x's, built up in i.
  const std::size_t                maxU = m * n;
  std::vector<std::vector<double>> f(n + 1, std::vector<double>(maxU + 1, 0.0));
  for (std::size_t j = 0; j <= n; ++j)
  {
    f[j][0] = 1.0; // i = 0: U = 0 in one way
  }
  for (std::size_t i = 1; i <= m; ++i)
  {
    std::vector<std::vector<double>> g(n + 1, std::vector<double>(maxU + 1, 0.0));
    g[0][0] = 1.0; // j = 0: U = 0
    for (std::size_t j = 1; j <= n; ++j)
    {
      for (std::size_t u = 0; u <= i * j; ++u)
      {
        // The largest of the i + j values is an x (it beats all j y's) or a y.
        double c = g[j - 1][u];
        if (u >= j)
        {
          c += f[j][u - j];
        }
        g[j][u] = c;
      }
    }
    f.swap(g);
  }
  std::vector<double> p = f[n];
  const double        total = std::accumulate(p.begin(), p.end(), 0.0);
  for (double & v : p)
  {
    v /= total;
  }
  return p;
}
} // namespace

RankSumResult
WilcoxonRankSum(const std::vector<double> & x, const std::vector<double> & y)
{
  if (x.empty() || y.empty())
  {
    itkGenericExceptionMacro(<< "Wilcoxon rank-sum test needs two non-empty samples (got " << x.size() << " and "
                             << y.size() << ")");
  }
  const std::size_t                    m = x.size(), n = y.size(), N = m + n;
  std::vector<std::pair<double, bool>> all; // value, is x
  all.reserve(N);
  for (double v : x)
  {
    all.emplace_back(v, true);
  }
  for (double v : y)
  {
    all.emplace_back(v, false);
  }
  std::sort(all.begin(), all.end(), [](const auto & a, const auto & b) { return a.first < b.first; });
  // Mid-ranks and the tie correction sum of (t^3 - t).
  double      W = 0.0, ties = 0.0;
  std::size_t i = 0;
  while (i < N)
  {
    std::size_t j = i;
    while (j + 1 < N && all[j + 1].first == all[i].first)
    {
      ++j;
    }
    const double rank = 0.5 * static_cast<double>(i + j) + 1.0;
    const double t = static_cast<double>(j - i + 1);
    ties += t * t * t - t;
    for (std::size_t k = i; k <= j; ++k)
    {
      if (all[k].second)
      {
        W += rank;
      }
    }
    i = j + 1;
  }
  RankSumResult r;
  r.W = W;
  r.U = W - 0.5 * static_cast<double>(m) * static_cast<double>(m + 1);
  const double meanU = 0.5 * static_cast<double>(m) * static_cast<double>(n);
  if (ties == 0.0 && N <= 50 && std::min(m, n) <= 20)
  {
    const auto   p = ExactUDistribution(m, n);
    const auto   u = static_cast<std::size_t>(std::llround(r.U));
    const auto   mirror = static_cast<std::size_t>(std::llround(2.0 * meanU - r.U));
    const size_t lo = std::min(u, mirror), hi = std::max(u, mirror);
    double       tail = 0.0;
    for (std::size_t k = 0; k <= lo; ++k)
    {
      tail += p[k];
    }
    for (std::size_t k = hi; k < p.size(); ++k)
    {
      tail += p[k];
    }
    if (lo == hi)
    {
      tail = 1.0; // U at the centre of the distribution
    }
    r.PValue = std::min(1.0, tail);
    r.Exact = true;
    return r;
  }
  const double Nd = static_cast<double>(N);
  const double variance =
    static_cast<double>(m) * static_cast<double>(n) / 12.0 * ((Nd + 1.0) - ties / (Nd * (Nd - 1.0)));
  if (!(variance > 0.0))
  {
    r.PValue = 1.0; // every value tied
    return r;
  }
  const double deviation = std::max(0.0, std::abs(r.U - meanU) - 0.5);
  r.Z = (r.U >= meanU ? 1.0 : -1.0) * deviation / std::sqrt(variance);
  r.PValue = std::min(1.0, 2.0 * NormalUpperTail(std::abs(r.Z)));
  return r;
}

double
RocAuc(const std::vector<double> & positives, const std::vector<double> & negatives)
{
  if (positives.empty() || negatives.empty())
  {
    itkGenericExceptionMacro(<< "ROC AUC needs positives and negatives (got " << positives.size() << " and "
                             << negatives.size() << ")");
  }
  const auto r = WilcoxonRankSum(positives, negatives);
  return r.U / (static_cast<double>(positives.size()) * static_cast<double>(negatives.size()));
}

std::vector<RocPoint>
RocCurve(const std::vector<double> & positives, const std::vector<double> & negatives)
{
  std::set<double, std::greater<double>> thresholds(positives.begin(), positives.end());
  thresholds.insert(negatives.begin(), negatives.end());
  std::vector<RocPoint> curve;
  curve.push_back({ std::numeric_limits<double>::infinity(), 0.0, 0.0 });
  for (double t : thresholds)
  {
    RocPoint p;
    p.Threshold = t;
    const auto tp = std::count_if(positives.begin(), positives.end(), [t](double s) { return s >= t; });
    const auto fp = std::count_if(negatives.begin(), negatives.end(), [t](double s) { return s >= t; });
    p.TruePositiveRate = positives.empty() ? 0.0 : static_cast<double>(tp) / static_cast<double>(positives.size());
    p.FalsePositiveRate = negatives.empty() ? 0.0 : static_cast<double>(fp) / static_cast<double>(negatives.size());
    curve.push_back(p);
  }
  return curve;
}

std::vector<FrocPoint>
FrocCurve(const std::vector<ScoredCandidate> & candidates, const std::vector<std::size_t> & polypsPerScan)
{
  const std::size_t scans = polypsPerScan.size();
  if (scans == 0)
  {
    itkGenericExceptionMacro(<< "FROC needs at least one scan");
  }
  const std::size_t totalPolyps = std::accumulate(polypsPerScan.begin(), polypsPerScan.end(), std::size_t{ 0 });
  // For each polyp (scan, index), the best score of a candidate matching it.
  std::map<std::pair<std::size_t, long>, double> best;
  std::vector<double>                            falseScores;
  for (const auto & c : candidates)
  {
    if (c.Scan >= scans)
    {
      itkGenericExceptionMacro(<< "FROC: candidate of scan " << c.Scan << " but only " << scans << " scans");
    }
    if (c.Polyp >= 0)
    {
      if (static_cast<std::size_t>(c.Polyp) >= polypsPerScan[c.Scan])
      {
        itkGenericExceptionMacro(<< "FROC: candidate matches polyp " << c.Polyp << " of scan " << c.Scan
                                 << ", which has " << polypsPerScan[c.Scan] << " counted polyps");
      }
      auto key = std::make_pair(c.Scan, c.Polyp);
      auto it = best.find(key);
      if (it == best.end() || c.Score > it->second)
      {
        best[key] = c.Score;
      }
    }
    else if (c.Polyp == -1)
    {
      falseScores.push_back(c.Score);
    }
  }
  std::set<double, std::greater<double>> thresholds;
  for (const auto & c : candidates)
  {
    thresholds.insert(c.Score);
  }
  std::vector<FrocPoint> curve;
  curve.push_back({ std::numeric_limits<double>::infinity(), 0.0, 0.0 });
  for (double t : thresholds)
  {
    FrocPoint p;
    p.Threshold = t;
    std::size_t found = 0;
    for (const auto & b : best)
    {
      found += b.second >= t ? 1 : 0;
    }
    const auto fp = std::count_if(falseScores.begin(), falseScores.end(), [t](double s) { return s >= t; });
    p.Sensitivity = totalPolyps == 0 ? 0.0 : static_cast<double>(found) / static_cast<double>(totalPolyps);
    p.FalsePositivesPerScan = static_cast<double>(fp) / static_cast<double>(scans);
    curve.push_back(p);
  }
  return curve;
}

FrocPoint
SensitivityAt(const std::vector<FrocPoint> & curve, double falsePositivesPerScan)
{
  FrocPoint best;
  best.Threshold = std::numeric_limits<double>::infinity();
  for (const auto & p : curve)
  {
    if (p.FalsePositivesPerScan <= falsePositivesPerScan && p.Sensitivity > best.Sensitivity)
    {
      best = p;
    }
  }
  return best;
}

} // end namespace Study
} // end namespace LinesOfCurvature
} // end namespace itk
