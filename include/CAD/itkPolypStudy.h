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
#ifndef itkPolypStudy_h
#define itkPolypStudy_h

#include "LinesOfCurvatureCADExport.h"
#include "itkCohortStatistics.h"
#include "itkImage.h"
#include "itkJsonValue.h"
#include "itkLogisticModel.h"

#include <array>
#include <map>
#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Study {

/** A polyp of a scan's ground truth. */
struct TruthPolyp
{
  long                  Id{ 0 };
  std::string           Shape;
  std::array<double, 3> Centre{ { 0.0, 0.0, 0.0 } }; ///< mm, LPS
  double                Diameter{ 0.0 };             ///< mm
};

/** A scan's ground truth (truth.json as `polyp-cad phantom` writes it; only "polyps" is required; "size",
 * "spacing" and "origin", when present, are checked against the scan). */
struct ScanTruth
{
  std::vector<TruthPolyp> Polyps;
  bool                    HasGrid{ false };
  std::array<double, 3>   Size{ { 0, 0, 0 } };
  std::array<double, 3>   Spacing{ { 0, 0, 0 } };
  std::array<double, 3>   Origin{ { 0, 0, 0 } };
  /** The stratum of a randomized phantom ("conditions": {"stratum": ...} in truth.json); empty otherwise. */
  std::string Stratum;
};

/** Reads truth.json; throws a one-line message naming the file and the member on any problem. */
LinesOfCurvatureCAD_EXPORT ScanTruth
ReadScanTruth(const std::string & fileName);
LinesOfCurvatureCAD_EXPORT ScanTruth
ParseScanTruth(const JsonValue & json, const std::string & context);

/** Throws when the truth's grid (if it has one) differs from the scan's, or a polyp centre lies outside the
 * scan. */
LinesOfCurvatureCAD_EXPORT void
CheckTruthMatchesScan(const ScanTruth & truth, const Image<float, 3> * image, const std::string & context);

/** The polyp a candidate centre detects: the nearest polyp whose centre lies within its diameter of the
 * candidate centre (the usual CTC CAD criterion), or -1. */
LinesOfCurvatureCAD_EXPORT long
MatchPolyp(const std::array<double, 3> & centre, const ScanTruth & truth);

/** One candidate of a cohort, labelled. */
struct StudyCandidate
{
  std::size_t                   Scan{ 0 };
  std::array<double, 3>         Centre{ { 0.0, 0.0, 0.0 } }; ///< mm, LPS
  std::map<std::string, double> Features;                    ///< as CandidateFeatureValues names them
  double                        Score{ 0.0 };
  long                          Polyp{ -1 }; ///< index into the scan's truth polyps, -1 when false positive
  /** The same features measured with lines traced under the comparison termination rule (empty when not
   * measured). */
  std::map<std::string, double> ComparisonFeatures;
};

/** The winding-angle figures of paper §6.1 for the lines of one termination rule, and how many selected lines
 * were summed as loops (closed, ends within the closure distance) with the largest gap between ends so summed. */
struct TerminationWindingReport
{
  std::string   Rule;
  MedianIQR     True;
  MedianIQR     False;
  RankSumResult Wilcoxon;
  double        Auc{ 0.0 }; ///< ROC AUC of the winding angle, true against false candidates
  double        SelectedLoops{ 0.0 };
  double        LargestLoopGap{ 0.0 }; ///< mm
};

/** The figures of the candidates of one stratum's scans (or of all scans), for an out-of-distribution report. */
struct StratumReport
{
  std::string Name;
  std::size_t Scans{ 0 };
  std::size_t Polyps6{ 0 };            ///< polyps >= 6 mm
  double      PreDetection6{ 0.0 };    ///< fraction of them with a candidate
  FrocPoint   At[4];                   ///< the most sensitive FROC points (>= 6 mm) with <= 1, 2, 3, 4 FP/scan
  std::size_t FlatPolyps6{ 0 };        ///< flat polyps >= 6 mm (shape "flat")
  double      FlatSensitivity3{ 0.0 }; ///< of them, found at the threshold of At[2]
  /** The FROC points of the polyps >= 6 mm other than flat ones, at <= 1, 2, 3, 4 FP/scan: flat lesions are
   * reported apart (FlatSensitivity3), and a candidate on one is then neither found nor false. */
  FrocPoint   NonFlatAt[4];
  std::size_t FailedScans{ 0 }; ///< scans whose detect run failed (their polyps count as missed)
};

/** The cohort figures of paper §6.1 and of today's CAD evaluation. */
struct StudyReport
{
  std::size_t                   Scans{ 0 };
  std::size_t                   Candidates{ 0 };
  std::size_t                   TruePositives{ 0 }; ///< candidates matching a polyp
  std::size_t                   Polyps{ 0 };
  std::size_t                   Polyps6{ 0 };  ///< polyps >= 6 mm
  std::size_t                   Polyps10{ 0 }; ///< polyps >= 10 mm
  MedianIQR                     WindingTrue;   ///< winding angle of true-positive candidates
  MedianIQR                     WindingFalse;
  RankSumResult                 Wilcoxon;   ///< true vs false winding angles
  std::map<std::string, double> FeatureAuc; ///< ROC AUC of each feature (true vs false candidates)
  double                        ScoreAuc{ 0.0 };
  std::vector<FrocPoint>        Froc6;
  std::vector<FrocPoint>        Froc10;
  FrocPoint                     At3PerScan6; ///< best sensitivity (>= 6 mm) at <= 3 false positives per scan
  FrocPoint                     At3PerScan10;
  /** Candidate-level pre-detection sensitivity: polyps >= 6 mm with at least one candidate. */
  double PreDetectionSensitivity6{ 0.0 };
  /** The §6.1 figures per termination rule: the rule the lines were traced with, then the comparison rule when
   * every candidate has ComparisonFeatures. */
  std::vector<TerminationWindingReport> Terminations;
  /** The FROC (>= 6 mm) of the paper's two-feature rule on the same candidates: score = winding angle where the
   * mean radius lies in [1.5, 10] mm, else 0. */
  std::vector<FrocPoint> PaperFroc6;
  /** Per stratum (when the scans have strata), then "all"; the score's and the paper rule's. */
  std::vector<StratumReport> Strata;
  std::vector<StratumReport> PaperStrata;
  /** Scans whose detect run failed, with the reason (their polyps count as missed). */
  std::vector<std::pair<std::string, std::string>> FailedScans;
};

/** The paper's two-feature score (Fig. 11): the winding angle when the mean radius lies within [minimumRadius,
 * maximumRadius] mm, else 0. */
LinesOfCurvatureCAD_EXPORT double
PaperRuleScore(const std::map<std::string, double> & features, double minimumRadius = 1.5, double maximumRadius = 10.0);

/** The report of the candidates of the scans whose stratum is `stratum` (all scans when empty), named `name`;
 * `failed[s]` marks scans whose detect run failed.  `paper`: score them by PaperRuleScore instead. */
LinesOfCurvatureCAD_EXPORT StratumReport
ComputeStratum(const std::vector<StudyCandidate> & candidates,
               const std::vector<ScanTruth> &      truths,
               const std::vector<bool> &           failed,
               const std::string &                 stratum,
               const std::string &                 name,
               bool                                paper);

/** Operating points for a scoring model from its FROC on training data: for every budget 0.25, 0.5, ..., 10 false
 * marks per scan the most sensitive point within it (duplicates dropped), ascending. */
LinesOfCurvatureCAD_EXPORT std::vector<ModelOperatingPoint>
                           CalibrateOperatingPoints(const std::vector<FrocPoint> & froc);

/** Computes the report; `truths[s]` is scan s's truth.  `rule` names the termination rule of the candidates'
 * features, `comparisonRule` that of their ComparisonFeatures (empty: none); `failed[s]` marks scans whose detect run
 * failed (counted per stratum). */
LinesOfCurvatureCAD_EXPORT StudyReport
ComputeStudy(const std::vector<StudyCandidate> & candidates,
             const std::vector<ScanTruth> &      truths,
             const std::string &                 rule = "paper",
             const std::string &                 comparisonRule = "",
             const std::vector<bool> &           failed = {});

/** The FROC of one size limit: candidates on smaller polyps are neither found nor false; with `excludeFlat`,
 * neither are candidates on flat polyps (shape "flat"), which are then not counted either. */
LinesOfCurvatureCAD_EXPORT std::vector<FrocPoint>
                           StudyFroc(const std::vector<StudyCandidate> & candidates,
                                     const std::vector<ScanTruth> &      truths,
                                     double                              minimumDiameter,
                                     bool                                excludeFlat = false);

/** The report as JSON, with the paper's figures beside it. */
LinesOfCurvatureCAD_EXPORT JsonValue
StudyReportJson(const StudyReport & report);

/** The report as a plain-text table (the paper's §6.1 figures beside the measured ones). */
LinesOfCurvatureCAD_EXPORT std::string
                           StudyReportTable(const StudyReport & report);

} // end namespace Study
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
