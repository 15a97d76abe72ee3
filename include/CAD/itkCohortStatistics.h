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
#ifndef itkCohortStatistics_h
#define itkCohortStatistics_h

#include "LinesOfCurvatureCADExport.h"

#include <cstddef>
#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Study {

/** Quantile q in [0, 1] with linear interpolation between order statistics (Hyndman and Fan's type 7,
 * the default of R and NumPy).  Throws on an empty sample. */
LinesOfCurvatureCAD_EXPORT double
Quantile(std::vector<double> values, double q);

/** Median and inter-quartile range (first and third quartile), as the paper's §6.1 reports them. */
struct MedianIQR
{
  double      Median{ 0.0 };
  double      Q1{ 0.0 };
  double      Q3{ 0.0 };
  std::size_t Count{ 0 };
};
LinesOfCurvatureCAD_EXPORT MedianIQR
ComputeMedianIQR(const std::vector<double> & values);

/** Wilcoxon rank-sum (Mann-Whitney) test of sample x against sample y, two-sided. */
struct RankSumResult
{
  /** Mann-Whitney U of x: the number of pairs (x_i, y_j) with x_i > y_j, ties counting one half. */
  double U{ 0.0 };
  /** Rank sum of x (mid-ranks for ties). */
  double W{ 0.0 };
  /** Standardised statistic of the normal approximation (with tie and continuity correction); 0 if exact. */
  double Z{ 0.0 };
  double PValue{ 1.0 };
  /** True when the p-value comes from the exact null distribution (small samples without ties). */
  bool Exact{ false };
};

/** The test.  Exact p-value (enumeration of the null distribution of U) when there are no ties and
 * n_x + n_y <= 50 with min(n_x, n_y) <= 20; otherwise the normal approximation with the tie-corrected
 * variance and a continuity correction of 1/2.  Throws when either sample is empty. */
LinesOfCurvatureCAD_EXPORT RankSumResult
WilcoxonRankSum(const std::vector<double> & x, const std::vector<double> & y);

/** Area under the ROC curve of a score for positives against negatives: U / (n_pos n_neg), ties one half. */
LinesOfCurvatureCAD_EXPORT double
RocAuc(const std::vector<double> & positives, const std::vector<double> & negatives);

/** One point of an ROC curve. */
struct RocPoint
{
  double Threshold{ 0.0 };
  double FalsePositiveRate{ 0.0 };
  double TruePositiveRate{ 0.0 };
};
/** The ROC curve (score >= threshold is positive), thresholds from +inf down to the smallest score. */
LinesOfCurvatureCAD_EXPORT std::vector<RocPoint>
                           RocCurve(const std::vector<double> & positives, const std::vector<double> & negatives);

/** A scored candidate of a scan for FROC analysis: the polyp it matches (index into that scan's polyps,
 * -1 for a false positive). */
struct ScoredCandidate
{
  std::size_t Scan{ 0 };
  double      Score{ 0.0 };
  long        Polyp{ -1 };
};

/** One point of a free-response ROC curve: by-polyp sensitivity against false positives per scan. */
struct FrocPoint
{
  double Threshold{ 0.0 };
  double FalsePositivesPerScan{ 0.0 };
  double Sensitivity{ 0.0 };
};

/** The FROC curve over a cohort: for each distinct score threshold t (from the highest down), a polyp is
 * found when at least one candidate matching it has score >= t; every unmatched candidate with score >= t
 * is a false positive.  `polypsPerScan[s]` is the number of polyps of scan s counted in the sensitivity
 * (candidates matching a polyp outside that count, e.g. below a size limit, must be given Polyp = -2 to be
 * ignored: neither found nor false). */
LinesOfCurvatureCAD_EXPORT std::vector<FrocPoint>
FrocCurve(const std::vector<ScoredCandidate> & candidates, const std::vector<std::size_t> & polypsPerScan);

/** The highest sensitivity on a FROC curve at no more than `falsePositivesPerScan`. */
LinesOfCurvatureCAD_EXPORT FrocPoint
SensitivityAt(const std::vector<FrocPoint> & curve, double falsePositivesPerScan);

} // end namespace Study
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
