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
// polyp-cad study: the paper's §6.1 evaluation (and FROC) over a cohort of scans with ground truth.
#include "Commands.h"
#include "DetectSupport.h"
#include "RenderReport.h"
#include "itkLinesOfCurvatureJson.h"
#include "itkLogisticModel.h"
#include "itkPolypStudy.h"
#include "itkStudyAnnotations.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace polypcad {

namespace {
using namespace itk::LinesOfCurvature;
namespace fs = std::filesystem;

/** A scan of the cohort: a sub-folder with a volume (dicom/ or volume.nrrd / .nii.gz / .mha) and truth.json,
 * annotations.csv or annotations.json (itkStudyAnnotations.h). */
using CohortScan = StudyCohortScan;

std::vector<CohortScan>
ListCohort(const std::string & cohort)
{
  return ListStudyCohort(cohort);
}

/** Candidates of a detect folder's candidates.csv, with the features the study needs. */
std::vector<StudyCandidate>
ReadDetectCandidates(const std::string & file, std::size_t scan, const ScanTruth & truth)
{
  const CsvTable              table = ReadCsvTable(file);
  std::vector<StudyCandidate> out;
  const std::size_t           x = table.Column("x", file), y = table.Column("y", file), z = table.Column("z", file);
  const std::size_t           score = table.Column("score", file);
  for (std::size_t r = 0; r < table.Rows.size(); ++r)
  {
    const auto &      row = table.Rows[r];
    const std::string where = file + ": row " + std::to_string(r + 2);
    StudyCandidate    c;
    c.Scan = scan;
    c.Score = ParseCsvNumber(row[score], where);
    for (const auto & name : CandidateFeatureNames())
    {
      c.Features[name] = ParseCsvNumber(row[table.Column(name, file)], where);
    }
    c.Centre = { { ParseCsvNumber(row[x], where), ParseCsvNumber(row[y], where), ParseCsvNumber(row[z], where) } };
    c.Polyp = MatchPolyp(c.Centre, truth);
    out.push_back(c);
  }
  return out;
}

/** The features compared across termination rules in the labelled CSV (prefixed with the comparison rule's name). */
const std::vector<std::string> &
ComparedFeatureNames()
{
  static const std::vector<std::string> names = { "winding_angle", "mean_radius_mm", "hyperbolic_percentage",
                                                  "closed",        "selected_loops", "loop_gap_mm" };
  return names;
}

std::string
LabelledCsv(const std::vector<StudyCandidate> & candidates,
            const std::vector<CohortScan> &     scans,
            const std::vector<ScanTruth> &      truths,
            const std::string &                 comparisonRule)
{
  const bool compared = !comparisonRule.empty() && !candidates.empty() &&
                        std::all_of(candidates.begin(), candidates.end(), [](const StudyCandidate & c) {
                          return !c.ComparisonFeatures.empty();
                        });
  std::ostringstream out;
  out << "scan,x,y,z";
  for (const auto & name : CandidateFeatureNames())
  {
    out << "," << name;
  }
  for (const auto & name : compared ? ComparedFeatureNames() : std::vector<std::string>{})
  {
    out << "," << comparisonRule << "_" << name;
  }
  out << ",score,polyp,polyp_shape,polyp_diameter_mm,label\n";
  for (const auto & c : candidates)
  {
    out << scans[c.Scan].Name << CentreCsvFields(c.Centre);
    for (const auto & name : CandidateFeatureNames())
    {
      const auto f = c.Features.find(name);
      out << "," << (f == c.Features.end() ? 0.0 : f->second);
    }
    for (const auto & name : compared ? ComparedFeatureNames() : std::vector<std::string>{})
    {
      out << "," << c.ComparisonFeatures.at(name);
    }
    // The matched polyp as truth.json names it (its id), or -1 for a false positive.
    out << "," << c.Score;
    if (c.Polyp >= 0)
    {
      const auto & polyp = truths[c.Scan].Polyps[static_cast<std::size_t>(c.Polyp)];
      out << "," << polyp.Id << "," << polyp.Shape << "," << polyp.Diameter << ",1\n";
    }
    else
    {
      out << ",-1,,,0\n";
    }
  }
  return out.str();
}

/** What a model trained by the study records of its training: the scans (with the generator, seed and stratum
 * their truth.json names, when it does), the tracing and feature settings, and the cross-validated figures. */
JsonValue
TrainingProvenance(const std::vector<CohortScan> &     scans,
                   const DetectSettings &              settings,
                   bool                                crossValidated,
                   const std::vector<StudyCandidate> & candidates,
                   const std::vector<ScanTruth> &      truths)
{
  JsonValue p = JsonValue::MakeObject();
  p.Set("trained_by", JsonValue::MakeString("polyp-cad study --train-model"));
  p.Set("termination", JsonValue::MakeString(TerminationRuleName(settings.Termination)));
  p.Set("hyperbolic_tolerance_per_mm", JsonValue::MakeNumber(settings.Parameters.HyperbolicTolerance));
  p.Set("sigma_mm", JsonValue::MakeNumber(settings.Parameters.Sigma));
  p.Set("iso_hu", JsonValue::MakeNumber(settings.Parameters.IsoValue));
  JsonValue list = JsonValue::MakeArray();
  for (const auto & scan : scans)
  {
    list.Append(StudyScanProvenance(scan));
  }
  p.Set("training_scans", list);
  std::size_t positives = 0;
  for (const auto & c : candidates)
  {
    positives += c.Polyp >= 0 ? 1 : 0;
  }
  p.Set("training_candidates", JsonValue::MakeNumber(static_cast<double>(candidates.size())));
  p.Set("training_true_candidates", JsonValue::MakeNumber(static_cast<double>(positives)));
  if (crossValidated)
  {
    const StudyReport report = ComputeStudy(candidates, truths);
    JsonValue         cv = JsonValue::MakeObject();
    cv.Set("sensitivity_6mm_at_3_fp", JsonValue::MakeNumber(report.At3PerScan6.Sensitivity));
    cv.Set("false_positives_per_scan", JsonValue::MakeNumber(report.At3PerScan6.FalsePositivesPerScan));
    cv.Set("score_auc", JsonValue::MakeNumber(report.ScoreAuc));
    p.Set("cross_validated_by_scan", cv);
  }
  return p;
}

std::string
FrocCsv(const std::vector<FrocPoint> & curve)
{
  std::ostringstream out;
  out << "threshold,false_positives_per_scan,sensitivity\n";
  for (const auto & p : curve)
  {
    if (std::isfinite(p.Threshold))
    {
      out << p.Threshold << "," << p.FalsePositivesPerScan << "," << p.Sensitivity << "\n";
    }
  }
  return out.str();
}
} // namespace

int
RunStudy(const std::vector<std::string> & arguments)
{
  CommandLine cli(
    "study",
    "Evaluates the CAD on a cohort: every sub-folder of --cohort holding truth.json (or a site's\n"
    "annotations.csv / annotations.json: '# frame: LPS' then id,x,y,z,diameter_mm,shape; README, Training on\n"
    "your own cases) and a volume (dicom/ or\n"
    "volume.nrrd) is one scan. Runs detect on each (or reads <scan>/detect/candidates.csv when present),\n"
    "labels candidates (centre within the polyp's diameter of its centre), and writes the winding-angle\n"
    "medians and IQR of true and false positives with the Wilcoxon rank-sum test (paper 6.1), ROC AUC per\n"
    "feature and FROC curves for polyps >= 6 mm and >= 10 mm. Scans that detect runs on are measured under\n"
    "both termination rules (--termination chooses the one that scores), and the winding figures of each are\n"
    "reported. With --cross-validate the logistic score is\n"
    "replaced by out-of-fold predictions (folds by scan); --train-model writes a model fitted on all scans.");
  cli.AddOption("cohort", "DIR", "cohort folder");
  cli.AddOption("out", "OUTDIR", "output folder (appears whole when the study succeeds; not inside the cohort)");
  AddForceOption(cli,
                 "write into an OUTDIR that holds other files (they are kept) or another study's result (it is "
                 "replaced), and replace an existing --train-model file");
  cli.AddFlag("rerun", "run detect even where a scan has a detect/ folder");
  cli.AddFlag("cross-validate", "score candidates by cross-validated logistic regression over all features");
  cli.AddOption("folds", "K", "folds of the cross-validation (by scan)", "5");
  cli.AddOption("train-model", "MODEL.json", "fit the logistic model on all candidates and write it here");
  AddDetectOptions(cli);
  AddMemoryOption(cli);
  if (!cli.Parse(arguments))
  {
    std::cout << cli.Usage();
    return 0;
  }
  const std::string cohort = cli.Require("cohort");
  const std::string outDir = cli.Require("out");
  if (cli.Has("train-model") && !cli.Get("train-model").empty() &&
      ComparePaths(cli.Get("train-model"), outDir) == PathOverlap::Inside)
  {
    throw UsageError("--train-model " + cli.Get("train-model") + " lies inside --out " + outDir +
                     " (the study folder is written whole: write the model elsewhere)");
  }
  CheckOutputs(cli, { "train-model" }, "out");
  DetectSettings settings = ReadDetectOptions(cli);
  ApplyMemoryOption(cli);
  // Scans that detect runs on are measured under both termination rules (the §6.1 table of each).
  settings.Parameters.CompareTerminations = true;
  const std::string rule = TerminationRuleName(settings.Termination);
  const std::string comparisonRule = TerminationRuleName(
    settings.Termination == TerminationRule::Paper ? TerminationRule::Closure : TerminationRule::Paper);
  const auto scans = ListCohort(cohort);
  const long folds = cli.GetInteger("folds", 2, 100);
  for (const auto & scan : scans)
  {
    LoadScanTruth(scan); // every truth file read before any scan runs (checked against its scan once read)
  }

  AtomicOutputFolder          folder(outDir, ResultFolderOptions(cli, "study", cohort));
  std::vector<ScanTruth>      truths;
  std::vector<StudyCandidate> candidates;
  std::vector<StudyImage>     images; // candidate renderings for index.html
  fs::create_directory(folder.File("detect"));
  for (std::size_t s = 0; s < scans.size(); ++s)
  {
    const auto & scan = scans[s];
    truths.push_back(LoadScanTruth(scan));
    const std::string existing = scan.Folder + "/detect/candidates.csv";
    CTReadOptions     options;
    options.Log = &std::cerr;
    if (!cli.Has("rerun") && fs::exists(existing))
    {
      if (scan.Source != ScanTruthSource::TruthJson) // annotations are always checked against their scan
      {
        truths.back() = LoadScanTruth(scan, ReadCTVolume(scan.Volume, options), &std::cerr);
      }
      auto read = ReadDetectCandidates(existing, s, truths.back());
      candidates.insert(candidates.end(), read.begin(), read.end());
      const auto shown = CollectStudyImages(
        scan.Folder + "/detect", folder.File("images/" + scan.Name), "images/" + scan.Name, scan.Name, truths.back());
      images.insert(images.end(), shown.begin(), shown.end());
      continue;
    }
    const auto image = ReadCTVolume(scan.Volume, options);
    truths.back() = LoadScanTruth(scan, image, &std::cerr);
    const auto result = RunDetectOn(
      image, settings, "study " + std::to_string(s + 1) + "/" + std::to_string(scans.size()) + " " + scan.Name);
    {
      // Each scan's detect output inside the study folder (committed with it).
      AtomicOutputFolder scanFolder(folder.File("detect/" + scan.Name),
                                    ResultFolderOptions(cli, "detect", scan.Volume, image));
      WriteDetectFolder(scanFolder, result, image, settings, scan.Volume);
      scanFolder.Commit();
      const auto shown =
        CollectStudyImages(folder.File("detect/" + scan.Name), "", "detect/" + scan.Name, scan.Name, truths.back());
      images.insert(images.end(), shown.begin(), shown.end());
    }
    for (const auto & c : result.Candidates)
    {
      StudyCandidate sc;
      sc.Scan = s;
      sc.Features = CandidateFeatureValues(c.Features);
      if (c.HasComparison)
      {
        sc.ComparisonFeatures = CandidateFeatureValues(c.ComparisonFeatures);
      }
      sc.Score = c.Score;
      sc.Centre = c.Candidate.Center;
      sc.Polyp = MatchPolyp(c.Candidate.Center, truths.back());
      candidates.push_back(sc);
    }
  }

  // Logistic regression over all features: cross-validated scores and / or the model fitted on everything.
  std::vector<std::vector<double>> rows;
  std::vector<int>                 labels;
  std::vector<std::size_t>         groups;
  for (const auto & c : candidates)
  {
    std::vector<double> row;
    for (const auto & name : CandidateFeatureNames())
    {
      row.push_back(c.Features.at(name));
    }
    rows.push_back(row);
    labels.push_back(c.Polyp >= 0 ? 1 : 0);
    groups.push_back(c.Scan);
  }
  if (cli.Has("cross-validate"))
  {
    const auto cv =
      CrossValidatedPredictions(CandidateFeatureNames(), rows, labels, groups, static_cast<unsigned int>(folds));
    for (std::size_t i = 0; i < candidates.size(); ++i)
    {
      candidates[i].Score = cv[i];
    }
  }
  if (cli.Has("train-model"))
  {
    auto model = LogisticModel::Train(CandidateFeatureNames(), rows, labels);
    model.Provenance = TrainingProvenance(scans, settings, cli.Has("cross-validate"), candidates, truths);
    WriteTextFileAtomically(cli.Get("train-model"), model.ToJson().Write());
  }

  const StudyReport report = ComputeStudy(candidates, truths, rule, comparisonRule);
  JsonValue         json = StudyReportJson(report);
  json.Set("scoring",
           JsonValue::MakeString(cli.Has("cross-validate") ? "logistic, cross-validated by scan"
                                                           : ScoringModeName(settings.Parameters.Scoring)));
  WriteTextFileAtomically(folder.File("study.json"), json.Write());
  WriteTextFileAtomically(folder.File("table.txt"), StudyReportTable(report));
  WriteTextFileAtomically(folder.File("candidates.csv"), LabelledCsv(candidates, scans, truths, comparisonRule));
  WriteTextFileAtomically(folder.File("froc_6mm.csv"), FrocCsv(report.Froc6));
  WriteTextFileAtomically(folder.File("froc_10mm.csv"), FrocCsv(report.Froc10));
  if (settings.Render != "none")
  {
    // scatter.png (Fig. 11), froc.png, roc-*.png and index.html.
    StudyFigures figures;
    figures.Candidates = candidates;
    figures.Report = report;
    figures.Table = StudyReportTable(report);
    figures.Scoring =
      cli.Has("cross-validate") ? "logistic, cross-validated by scan" : ScoringModeName(settings.Parameters.Scoring);
    figures.WindingThreshold = settings.Parameters.WindingThreshold;
    figures.MinimumMeanRadius = settings.Parameters.MinimumMeanRadius;
    figures.MaximumMeanRadius = settings.Parameters.MaximumMeanRadius;
    figures.Images = images;
    if (settings.Parameters.Scoring == ScoringMode::Logistic && !cli.Has("cross-validate"))
    {
      figures.Model = &settings.Parameters.Model;
      figures.ProbabilityThreshold = settings.Parameters.ProbabilityThreshold;
    }
    WriteStudyFigures(folder.GetTemporaryPath(), figures);
  }
  folder.Commit();
  std::cout << StudyReportTable(report);
  return 0;
}

} // namespace polypcad
