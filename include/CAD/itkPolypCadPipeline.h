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
#ifndef itkPolypCadPipeline_h
#define itkPolypCadPipeline_h

#include "LinesOfCurvatureCADExport.h"
#include "itkCTVolumeChecks.h"
#include "itkColonLumenSegmentation.h"
#include "itkElectronicCleansing.h"
#include "itkCurvatureLineTracer.h"
#include "itkLogisticModel.h"
#include "itkPolypCandidateFeatureCalculator.h"
#include "itkPolypCandidateRegions.h"

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Cad {

/** How candidates are scored (paper §6.1 and beyond). */
enum class ScoringMode : std::uint8_t
{
  /** The paper's two features (Fig. 11): score = winding angle when the mean radius lies within
   * [MinimumMeanRadius, MaximumMeanRadius], else 0; a mark when the score reaches WindingThreshold. */
  Features = 0,
  /** A logistic regression over all candidate features (LogisticModel); a mark when the probability
   * reaches ProbabilityThreshold. */
  Logistic = 1
};
LinesOfCurvatureCAD_EXPORT const char *
ScoringModeName(ScoringMode mode);

/** Every parameter of the CAD run, with the defaults of the README and the paper. */
struct LinesOfCurvatureCAD_EXPORT PolypCadParameters
{
  LumenSegmentationParameters Lumen;
  /** Electronic cleansing of tagged fluid and stool that touch the lumen (CleanseTaggedMaterial), between the lumen
   * segmentation and the pre-detection: Auto (the default) cleanses when tagged material touches the lumen, so a
   * scan without tagging is analysed exactly as with Off.  The lumen's AirThreshold is the cleansing's
   * LumenAirThreshold. */
  CleansingMode                 Cleansing{ CleansingMode::Auto };
  ElectronicCleansingParameters CleansingParameters;
  /** Gaussian scale (mm) of all derivatives: pre-detection and tracing.  Default 2.0 (§4.2.1). */
  double Sigma{ 2.0 };
  /** Iso-value of the colon wall (HU).  Default -650. */
  double IsoValue{ -650.0 };
  /** Streamline tracing (patch radius 16 mm, integrator, seeding, ...): tracer defaults for the scan's
   * voxel diagonal unless set; IsoValue and PatchCenter are filled in per candidate. */
  bool                          TracerDefaults{ true };
  CurvatureLineTracerParameters Tracer;
  InterpolationMode             Interpolation{ InterpolationMode::Linear };
  /** Feature selection (§5.1): N, the minimum HP, and the tolerance (1/mm) that both principal curvatures of a
   * hyperbolic point must clear (PolypCandidateFeatureCalculator::SetHyperbolicTolerance, default 0.01).  Closure
   * (§5.2) is judged with the tracer's ClosureDistance and ClosureArcLength. */
  unsigned int NumberOfSelected{ 3 };
  double       MinimumHyperbolicPercentage{ 50.0 };
  double       HyperbolicTolerance{ 0.01 };
  /** Scoring. */
  ScoringMode   Scoring{ ScoringMode::Logistic };
  double        WindingThreshold{ 5.0 };   ///< rad, Features mode
  double        MinimumMeanRadius{ 1.5 };  ///< mm, Features mode
  double        MaximumMeanRadius{ 10.0 }; ///< mm, Features mode
  LogisticModel Model;                     ///< Logistic mode; DefaultPolypModel() unless replaced
  double        ProbabilityThreshold{ 0.5 };
  /** Also measure each candidate's features with its lines of maximum curvature traced under the other
   * termination rule (PolypCadCandidate::ComparisonFeatures), to compare the rules in a study; the score and mark
   * come from the rule in Tracer.  Default off. */
  bool CompareTerminations{ false };
  /** With UseGivenCandidates the lumen and the pre-detection are not run: the lines, features and scores are
   * computed for these candidates (e.g. read back from an earlier run's candidates.csv), so that line and feature
   * settings can be compared on the same candidates quickly.  Default off. */
  bool                        UseGivenCandidates{ false };
  std::vector<PolypCandidate> GivenCandidates;
  /** Voxels at or above this (HU) are dense material (metal, saturated data): candidates within 2 mm of one are
   * dropped and counted (CheckCTVolume).  Default 3000 HU. */
  double DenseCeiling{ 3000.0 };
  /** How messages name the input (e.g. its file or folder).  Default "the volume". */
  std::string InputName{ "the volume" };
  /** Work units for the candidates (0: ITK's default, all cores). Results do not depend on it. */
  unsigned int Threads{ 0 };
};

/** Where candidates are marked: Default (the model's own calibrated operating point, or threshold 0.5 for an
 * uncalibrated model; 5.0 rad for the paper's scoring), a budget of false marks per scan (the model's calibration:
 * LogisticModel::ThresholdForFalsePositives), or a threshold on the score. */
struct OperatingPoint
{
  enum class Kind
  {
    Default,
    FalsePositives,
    Threshold
  };
  Kind   Type{ Kind::Default };
  double Value{ 0.0 };
};

/** "fp=N" (N > 0) or "threshold=T" (T >= 0); throws itk::ExceptionObject with a one-line message otherwise. */
LinesOfCurvatureCAD_EXPORT OperatingPoint
ParseOperatingPoint(const std::string & text);

/** Sets the mark threshold of `parameters` (ProbabilityThreshold or WindingThreshold, by its scoring) from the
 * operating point and returns it as applied ("fp=N" or "threshold=T").  Throws when a budget of false marks is asked
 * of the paper's scoring, or of a model without calibration. */
LinesOfCurvatureCAD_EXPORT std::string
                           ApplyOperatingPoint(PolypCadParameters & parameters, const OperatingPoint & point);

/** The model shipped with the module (trained on phantom cohorts, see README), as parsed JSON text. */
LinesOfCurvatureCAD_EXPORT LogisticModel
DefaultPolypModel();

/** The named features of a candidate as the scoring model sees them. */
LinesOfCurvatureCAD_EXPORT std::map<std::string, double>
                           CandidateFeatureValues(const PolypCandidateFeatures & features);

/** The names CandidateFeatureValues provides, in a fixed order. */
LinesOfCurvatureCAD_EXPORT const std::vector<std::string> &
                                 CandidateFeatureNames();

/** Whether `term` is a term a scoring model may use: a feature CandidateFeatureValues names, or the square of one
 * written "NAME^2".  A square lets a linear score fall off on both sides of a feature's typical polyp value (the
 * interior contrast of a polyp lies between that of untagged and of tagged stool). */
LinesOfCurvatureCAD_EXPORT bool
IsModelTerm(const std::string & term);

/** The value of a model term (IsModelTerm) for the named features `values`; throws itk::ExceptionObject (one line)
 * for an unknown term or a feature missing from `values`. */
LinesOfCurvatureCAD_EXPORT double
ModelTermValue(const std::map<std::string, double> & values, const std::string & term);

/** The row of a model with `terms` (ModelTermValue of each, in order): what LogisticModel::Predict takes. */
LinesOfCurvatureCAD_EXPORT std::vector<double>
ModelTermValues(const std::map<std::string, double> & values, const std::vector<std::string> & terms);

/** One scored candidate. */
struct PolypCadCandidate
{
  PolypCandidate          Candidate;
  PolypCandidateFeatures  Features;
  double                  Score{ 0.0 };
  bool                    Mark{ false };
  std::vector<Streamline> Streamlines; ///< both families of the candidate's patch
  /** With PolypCadParameters::CompareTerminations: the features under the other termination rule. */
  bool                    HasComparison{ false };
  PolypCandidateFeatures  ComparisonFeatures;
  StreamlineFamilySummary MaximumSummary;
  StreamlineFamilySummary MinimumSummary;
};

/** Seconds spent per stage. */
struct PolypCadTimings
{
  double Lumen{ 0.0 };
  double Cleansing{ 0.0 };
  double Candidates{ 0.0 };
  double Streamlines{ 0.0 };
  double Total{ 0.0 };
};

struct PolypCadResult
{
  /** What the input check found (CheckCTVolume), and the candidates dropped because they touch dense voxels. */
  CTVolumeCheckResult     Input;
  std::size_t             DenseCandidatesDropped{ 0 };
  LumenSegmentationResult Lumen;
  /** What the electronic cleansing found and did (CleansingRan false with Cleansing Off or given candidates).  The
   * lumen mask above is the segmentation's; the candidates were found on Cleansing.Image and Cleansing.Lumen. */
  bool                           CleansingRan{ false };
  ElectronicCleansingResult      Cleansing;
  std::vector<PolypCadCandidate> Candidates;
  PolypCadTimings                Timings;
  std::size_t                    NumberOfMarks{ 0 };
};

/** The indices of the marked candidates, by score, highest first (ties: the earlier candidate first): the order in
 * which marks are reported. */
LinesOfCurvatureCAD_EXPORT std::vector<std::size_t>
                           MarksByScore(const PolypCadResult & result);

/** The diameter (mm) reported for a mark: twice the mean radius of its neck line, or the candidate's extent when no
 * line was selected. */
LinesOfCurvatureCAD_EXPORT double
MarkDiameter(const PolypCadCandidate & candidate);

/** Progress: stage name and fraction done of the whole run, in [0, 1]; called from the calling thread
 * between stages and from worker threads (serialised) while candidates are processed. */
using PolypCadProgress = std::function<void(const std::string & stage, double fraction)>;

/** The lumen segmentation's result, handed over as soon as it is known: also when no lumen was found and the
 * run is about to fail, so that a caller can log every decision (DescribeLumenSegmentation). */
using PolypCadLumenReport = std::function<void(const LumenSegmentationResult & lumen)>;

/** The whole CAD run on a CT volume (HU, LPS mm): lumen segmentation, candidate pre-detection by shape
 * index and curvedness, lines of curvature of both families on each candidate's patch (§4.2), features
 * (§5), score and mark.  Candidates are processed in parallel and results are identical whatever the
 * number of threads.  Throws itk::ExceptionObject with a one-line message when no colon lumen is found:
 * "no colon lumen: " and its cause (DescribeMissingLumen); `lumenReport`, when given, has been called with
 * the decisions before. */
LinesOfCurvatureCAD_EXPORT PolypCadResult
RunPolypCad(const Image<float, 3> *     image,
            const PolypCadParameters &  parameters,
            const PolypCadProgress &    progress = {},
            const PolypCadLumenReport & lumenReport = {});

} // end namespace Cad
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
