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
#ifndef PolypCadRenderReport_h
#define PolypCadRenderReport_h

// What `detect` and `study` draw: one rendering per CAD mark (or candidate), the study's plots (Fig. 11
// scatter, FROC, per-feature ROC) and the index.html report that ties them together.
#include "CommandLine.h"
#include "itkCTVolumeReader.h"
#include "itkAtomicOutputFolder.h"
#include "itkPolypCadPipeline.h"
#include "itkPolypStudy.h"

#include <string>
#include <vector>

namespace polypcad {

/** --render none|marks|all (default marks). */
void
AddRenderOption(CommandLine & cli);
/** The --render choice: "none", "marks" or "all". */
std::string
ReadRenderOption(const CommandLine & cli);

/** For every CAD mark (or every candidate with `allCandidates`): candidate-<id>.png (640 x 480, the patch as
 * `polyp-cad render --selected` draws it, with the candidate's own streamlines and selection) and
 * candidate-<id>-surface.vtp (the patch's iso-surface) into the folder.  The camera looks along the wall normal
 * at the centre, or along the mean normal of the candidate's streamlines when no surface is near the centre; a
 * candidate with neither is not drawn. */
void
RenderDetectCandidates(itk::LinesOfCurvature::AtomicOutputFolder &       folder,
                       const itk::LinesOfCurvature::PolypCadResult &     result,
                       const itk::LinesOfCurvature::CTImageType *        image,
                       const itk::LinesOfCurvature::PolypCadParameters & parameters,
                       bool                                              allCandidates);

/** A candidate image of the study report. */
struct StudyImage
{
  std::string Path; ///< relative to the study folder
  std::string Scan;
  long        Candidate{ 0 };
  double      Score{ 0.0 };
  long        Polyp{ -1 }; ///< index into the scan's truth, -1 for a false positive
  std::string Shape;       ///< the polyp's shape when true
  double      Diameter{ 0.0 };
};

/** The candidate images of one scan's detect folder (candidate-<id>.png beside its candidates.csv), labelled
 * against the truth; when `copyTo` is not empty they are copied there (a folder inside the study folder, made
 * when missing).  `relative` is the images' folder relative to the study folder. */
std::vector<StudyImage>
CollectStudyImages(const std::string &                      detectFolder,
                   const std::string &                      copyTo,
                   const std::string &                      relative,
                   const std::string &                      scan,
                   const itk::LinesOfCurvature::ScanTruth & truth);

/** Everything the study's figures and report show. */
struct StudyFigures
{
  std::vector<itk::LinesOfCurvature::StudyCandidate> Candidates;
  itk::LinesOfCurvature::StudyReport                 Report;
  std::vector<std::string>                           ScanNames;
  std::string                                        Table; ///< StudyReportTable
  std::string                                        Scoring;
  double                                             WindingThreshold{ 5.0 };   ///< the two-feature rule (rad)
  double                                             MinimumMeanRadius{ 1.5 };  ///< mm
  double                                             MaximumMeanRadius{ 10.0 }; ///< mm
  std::vector<StudyImage>                            Images;
  /** The logistic model that scored the candidates (null when another score was used) and its probability
   * threshold: the scatter then also shows where that model's boundary crosses the plane, the other features
   * held at their cohort medians. */
  const itk::LinesOfCurvature::LogisticModel * Model{ nullptr };
  double                                       ProbabilityThreshold{ 0.5 };
};

/** Writes scatter.png (paper Fig. 11: mean radius against winding angle, true and false positives, the
 * two-feature decision boundary and, with a logistic Model, its boundary in this plane), froc.png (>= 6 mm and >= 10
 * mm), roc-<feature>.png per feature and for the score, and index.html (tables, plots, candidate images; relative links
 * only) into `folder`. */
void
WriteStudyFigures(const std::string & folder, const StudyFigures & figures);

} // namespace polypcad

#endif
