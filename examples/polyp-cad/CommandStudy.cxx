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
#include "itkCsvTable.h"
#include "itkJsonValue.h"
#include "itkLogisticModel.h"
#include "itkPolypStudy.h"
#include "itkStudyAnnotations.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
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
/** The scans of one cohort with their truth and candidates (detect run, or read from <scan>/detect). */
struct LoadedCohort
{
  std::vector<CohortScan>                          Scans;
  std::vector<ScanTruth>                           Truths;
  std::vector<StudyCandidate>                      Candidates;
  std::vector<StudyImage>                          Images;
  std::vector<bool>                                Failed;
  std::vector<std::pair<std::string, std::string>> Failures; ///< scan name, reason
};

/** Runs detect on every scan of `cohort` (or reads <scan>/detect/candidates.csv unless `rerun`).  With `outputs`, each
 * scan's detect folder is written under it as <name> (and images are collected); a scan whose detect run fails is
 * recorded with its reason and the others go on. */
LoadedCohort
LoadCohort(const std::string &  cohort,
           bool                 rerun,
           DetectSettings &     settings,
           const CommandLine &  cli,
           AtomicOutputFolder * folder,
           const std::string &  outputs,
           const std::string &  label)
{
  LoadedCohort loaded;
  loaded.Scans = ListCohort(cohort);
  // A scan that fails is reported with its reason and its polyps count as missed; the others go on.
  const auto recordFailure = [&loaded](const CohortScan & scan, const itk::ExceptionObject & e) {
    loaded.Failed.back() = true;
    loaded.Failures.emplace_back(scan.Name, OneLineMessage(e.GetDescription()));
    std::cerr << "polyp-cad study: " << scan.Name << ": " << loaded.Failures.back().second << " (counted as missed)"
              << std::endl;
  };
  for (const auto & scan : loaded.Scans)
  {
    LoadScanTruth(scan); // every truth file read before any scan runs (checked against its scan once read)
  }
  for (std::size_t s = 0; s < loaded.Scans.size(); ++s)
  {
    const auto & scan = loaded.Scans[s];
    loaded.Truths.push_back(LoadScanTruth(scan));
    loaded.Failed.push_back(false);
    const std::string existing = scan.Folder + "/detect/candidates.csv";
    if (!rerun && fs::exists(existing))
    {
      if (scan.Source != ScanTruthSource::TruthJson) // annotations are always checked against their scan
      {
        CTReadOptions options;
        options.Log = &std::cerr;
        loaded.Truths.back() = LoadScanTruth(scan, ReadCTVolume(scan.Volume, options), &std::cerr);
      }
      auto read = ReadDetectCandidates(existing, s, loaded.Truths.back());
      loaded.Candidates.insert(loaded.Candidates.end(), read.begin(), read.end());
      if (folder != nullptr)
      {
        const auto shown = CollectStudyImages(scan.Folder + "/detect",
                                              folder->File("images/" + scan.Name),
                                              "images/" + scan.Name,
                                              scan.Name,
                                              loaded.Truths.back());
        loaded.Images.insert(loaded.Images.end(), shown.begin(), shown.end());
      }
      continue;
    }
    PolypCadResult            result;
    CTImageType::ConstPointer image;
    try
    {
      CTReadOptions options;
      options.Log = &std::cerr;
      const auto read = ReadCTVolume(scan.Volume, options);
      image = read.GetPointer();
    }
    catch (const itk::ExceptionObject & e)
    {
      recordFailure(scan, e); // a scan that cannot be read is a result too
      continue;
    }
    loaded.Truths.back() = LoadScanTruth(scan, image, &std::cerr); // a wrong truth stops the study
    try
    {
      result =
        RunDetectOn(image,
                    settings,
                    label + " " + std::to_string(s + 1) + "/" + std::to_string(loaded.Scans.size()) + " " + scan.Name,
                    scan.Volume);
    }
    catch (const itk::ExceptionObject & e)
    {
      recordFailure(scan, e); // so is a scan the CAD cannot analyse (no colon lumen, say)
      continue;
    }
    if (folder != nullptr)
    {
      // Each scan's detect output inside the study folder (committed with it).
      AtomicOutputFolder scanFolder(folder->File(outputs + "/" + scan.Name),
                                    ResultFolderOptions(cli, "detect", scan.Volume, image));
      WriteDetectFolder(scanFolder, result, image, settings, scan.Volume);
      scanFolder.Commit();
      const auto shown = CollectStudyImages(
        folder->File(outputs + "/" + scan.Name), "", outputs + "/" + scan.Name, scan.Name, loaded.Truths.back());
      loaded.Images.insert(loaded.Images.end(), shown.begin(), shown.end());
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
      sc.Polyp = MatchPolyp(c.Candidate.Center, loaded.Truths.back());
      loaded.Candidates.push_back(sc);
    }
  }
  return loaded;
}

/** The rows (features in `names` order), labels and scan groups of candidates. */
struct TrainingData
{
  std::vector<std::vector<double>> Rows;
  std::vector<int>                 Labels;
  std::vector<std::size_t>         Groups;
};

TrainingData
MakeTrainingData(const std::vector<StudyCandidate> & candidates,
                 const std::vector<std::string> &    names,
                 const std::vector<bool> &           use)
{
  TrainingData data;
  for (std::size_t i = 0; i < candidates.size(); ++i)
  {
    if (!use.empty() && !use[i])
    {
      continue;
    }
    const auto row = ModelTermValues(candidates[i].Features, names);
    data.Rows.push_back(row);
    data.Labels.push_back(candidates[i].Polyp >= 0 ? 1 : 0);
    data.Groups.push_back(candidates[i].Scan);
  }
  return data;
}

/** The feature names of --features (comma-separated), each one the pipeline computes; default: every feature. */
std::vector<std::string>
ReadFeatureList(const CommandLine & cli)
{
  if (!cli.Has("features"))
  {
    return CandidateFeatureNames();
  }
  std::vector<std::string> names;
  std::stringstream        list(cli.Get("features"));
  std::string              name;
  while (std::getline(list, name, ','))
  {
    const auto & known = CandidateFeatureNames();
    if (!IsModelTerm(name))
    {
      std::string all;
      for (const auto & k : known)
      {
        all += (all.empty() ? "" : ", ") + k;
      }
      throw UsageError("--features: unknown feature '" + name + "' (known: " + all +
                       "; and NAME^2 for the square of one)");
    }
    if (std::find(names.begin(), names.end(), name) != names.end())
    {
      throw UsageError("--features: '" + name + "' given twice");
    }
    names.push_back(name);
  }
  if (names.empty())
  {
    throw UsageError("--features: give at least one feature name");
  }
  return names;
}

/** A model trained on `data`, with operating points calibrated on its cross-validated (by scan) FROC. */
LogisticModel
TrainCalibratedModel(const std::vector<std::string> &    names,
                     const TrainingData &                data,
                     const std::vector<StudyCandidate> & candidates,
                     const std::vector<ScanTruth> &      truths,
                     unsigned int                        folds,
                     const ModelTrainingSettings &       training,
                     double                              defaultFalsePositives,
                     std::vector<double> *               crossValidated)
{
  auto       model = LogisticModel::Train(names, data.Rows, data.Labels, training);
  const auto cv = CrossValidatedPredictions(names, data.Rows, data.Labels, data.Groups, folds, training);
  std::vector<StudyCandidate> scored = candidates;
  for (std::size_t i = 0; i < scored.size(); ++i)
  {
    scored[i].Score = cv[i];
  }
  model.OperatingPoints = CalibrateOperatingPoints(StudyFroc(scored, truths, 6.0));
  model.DefaultFalsePositivesPerScan = 0.0;
  for (const auto & o : model.OperatingPoints)
  {
    if (o.FalsePositivesPerScan <= defaultFalsePositives + 1e-12)
    {
      model.DefaultFalsePositivesPerScan = defaultFalsePositives;
    }
  }
  if (crossValidated != nullptr)
  {
    *crossValidated = cv;
  }
  return model;
}

/** The candidates and truths of the scans whose stratum is (`keep`) or is not (!`keep`) `stratum`, re-indexed. */
void
SubsetByStratum(const LoadedCohort &          cohort,
                const std::string &           stratum,
                bool                          keep,
                std::vector<StudyCandidate> & candidates,
                std::vector<ScanTruth> &      truths)
{
  std::vector<long> index(cohort.Truths.size(), -1);
  for (std::size_t s = 0; s < cohort.Truths.size(); ++s)
  {
    if ((cohort.Truths[s].Stratum == stratum) == keep)
    {
      index[s] = static_cast<long>(truths.size());
      truths.push_back(cohort.Truths[s]);
    }
  }
  for (const auto & c : cohort.Candidates)
  {
    if (index[c.Scan] >= 0)
    {
      candidates.push_back(c);
      candidates.back().Scan = static_cast<std::size_t>(index[c.Scan]);
    }
  }
}

/** The scans of a cohort as a model's provenance lists them: name, and seed, generator and stratum from the truth. */
JsonValue
ScanList(const std::vector<CohortScan> & scans)
{
  JsonValue list = JsonValue::MakeArray();
  for (const auto & scan : scans)
  {
    list.Append(StudyScanProvenance(scan));
  }
  return list;
}
/** The study command's options beyond detect's: the models trained here and how the cohort is scored. */
struct StudyOptions
{
  std::vector<std::string> Features;
  ModelTrainingSettings    Training;
  std::string              KindName;
  double                   CalibrateFp{ 3.0 };
  unsigned int             Folds{ 5 };
  std::string              Rule;           // the termination rule that scores
  std::string              ComparisonRule; // the other one, measured beside it
};

CommandLine
StudyCommandLine()
{
  CommandLine cli(
    "study",
    "Evaluates the CAD on a cohort: every sub-folder of --cohort holding truth.json (or a site's\n"
    "annotations.csv / annotations.json: '# frame: LPS' then id,x,y,z,diameter_mm,shape; README, Training on\n"
    "your own cases) and a volume (dicom/ or volume.nrrd) is one scan. Runs detect on each (or reads "
    "<scan>/detect/candidates.csv when present),\n"
    "labels candidates (centre within the polyp's diameter of its centre), and writes the winding-angle\n"
    "medians and IQR of true and false positives with the Wilcoxon rank-sum test (paper 6.1), ROC AUC per\n"
    "feature, FROC curves for polyps >= 6 mm and >= 10 mm, and the FROC per stratum of randomized phantoms\n"
    "(with the paper's two-feature rule beside the score). Scans that detect runs on are measured under both\n"
    "termination rules (--termination chooses the one that scores). A scan detect fails on is reported and\n"
    "its polyps count as missed.\n"
    "Scores: the shipped model (or --model); with --cross-validate out-of-fold predictions (folds by scan);\n"
    "with --train-cohort a model trained on that cohort's scans (disjoint from --cohort), and with\n"
    "--leave-one-stratum-out each stratum of --cohort scored by a model trained on the other strata of the\n"
    "training cohort. --train-model writes the model trained on --train-cohort (else on --cohort), with its\n"
    "operating points calibrated on its cross-validated FROC and its provenance.");
  cli.AddOption("cohort", "DIR", "cohort folder (the scans evaluated)");
  cli.AddOption("out", "OUTDIR", "output folder (appears whole when the study succeeds; not inside the cohort)");
  AddForceOption(cli,
                 "write into an OUTDIR that holds other files (they are kept) or another study's result (it is "
                 "replaced), and replace an existing --train-model file");
  cli.AddFlag("rerun", "run detect even where a scan has a detect/ folder");
  cli.AddFlag("cross-validate", "score candidates by the cross-validated model (--model-kind)");
  cli.AddOption("folds", "K", "folds of the cross-validation (by scan)", "5");
  cli.AddOption("train-cohort", "DIR", "train the scoring model on this cohort's scans and score --cohort with it");
  cli.AddFlag("leave-one-stratum-out",
              "score each stratum by a model trained without it: on the other strata of --train-cohort, or (with "
              "--cross-validate) of --cohort itself");
  cli.AddOption("features",
                "A,B,...",
                "features of the models trained here, NAME^2 for the square of one (default: every feature)");
  cli.AddOption("lambda", "L", "L2 penalty of the models trained here (standardised features)", "1");
  cli.AddOption("model-kind",
                "logistic|trees|logistic+trees",
                "models trained here: logistic regression, boosted trees, or trees boosted on a logistic regression",
                "logistic");
  cli.AddOption("boost-rounds", "N", "boosting rounds of a trees model (one tree each)", "200");
  cli.AddOption("tree-depth", "D", "splits from a tree's root to its leaves at most (1: stumps)", "3");
  cli.AddOption("shrinkage", "S", "each tree's Newton step is shrunk by this factor", "0.1");
  cli.AddOption("calibrate-fp", "N", "the default operating point of a trained model (false marks per scan)", "3");
  cli.AddOption("train-model", "MODEL.json", "write the model trained on --train-cohort (else on --cohort) here");
  AddDetectOptions(cli);
  AddMemoryOption(cli);
  return cli;
}

/** Checks how the study's options combine and reads them (with detect's into `settings`). */
StudyOptions
ReadStudyOptions(const CommandLine & cli, DetectSettings & settings)
{
  const std::string cohort = cli.Require("cohort");
  const std::string outDir = cli.Require("out");
  if (cli.Has("train-model") && !cli.Get("train-model").empty() &&
      ComparePaths(cli.Get("train-model"), outDir) == PathOverlap::Inside)
  {
    throw UsageError("--train-model " + cli.Get("train-model") + " lies inside --out " + outDir +
                     " (the study folder is written whole: write the model elsewhere)");
  }
  if (cli.Has("leave-one-stratum-out") && !cli.Has("train-cohort") && !cli.Has("cross-validate"))
  {
    throw UsageError("--leave-one-stratum-out needs --train-cohort or --cross-validate (the strata left out of the "
                     "training)");
  }
  if (cli.Has("train-cohort") && cli.Has("cross-validate"))
  {
    throw UsageError("give --train-cohort or --cross-validate, not both");
  }
  if (cli.Has("train-cohort") && ComparePaths(cli.Get("train-cohort"), cohort) != PathOverlap::Apart)
  {
    throw UsageError("--train-cohort and --cohort must be different folders, neither inside the other");
  }
  CheckOutputs(cli, { "train-model" }, "out");
  settings = ReadDetectOptions(cli);
  ApplyMemoryOption(cli);
  StudyOptions o;
  o.Features = ReadFeatureList(cli);
  o.Training.Lambda = cli.GetDouble("lambda", 1e-6, 1e6);
  try
  {
    o.Training.Kind = ModelKindFromName(cli.Get("model-kind"));
  }
  catch (const itk::ExceptionObject &)
  {
    throw UsageError("--model-kind: unknown model kind '" + cli.Get("model-kind") +
                     "' (logistic, trees or logistic+trees)");
  }
  o.Training.Rounds = static_cast<unsigned int>(cli.GetInteger("boost-rounds", 1, 100000));
  o.Training.Shrinkage = cli.GetDouble("shrinkage", 1e-4, 1.0);
  o.Training.TreeDepth = static_cast<unsigned int>(cli.GetInteger("tree-depth", 1, 8));
  o.KindName = ModelKindName(o.Training.Kind);
  o.CalibrateFp = cli.GetDouble("calibrate-fp", 0.25, 10.0);
  o.Folds = static_cast<unsigned int>(cli.GetInteger("folds", 2, 100));
  // Scans that detect runs on are measured under both termination rules (the §6.1 table of each).
  settings.Parameters.CompareTerminations = true;
  const TerminationRule termination = ValueOfName(TerminationNames(), settings.Request.Termination, "--termination");
  o.Rule = TerminationRuleName(termination);
  o.ComparisonRule =
    TerminationRuleName(termination == TerminationRule::Paper ? TerminationRule::Closure : TerminationRule::Paper);
  return o;
}

/** Scores `test` by models trained on `train`: one model, or (leaveOneStratumOut) one per stratum of `test` trained
 * on the other strata.  Returns how it was scored. */
std::string
ScoreByTrainingCohort(const LoadedCohort & train, LoadedCohort & test, const StudyOptions & o, bool leaveOneStratumOut)
{
  if (leaveOneStratumOut)
  {
    std::set<std::string> strata;
    for (const auto & t : test.Truths)
    {
      strata.insert(t.Stratum);
    }
    for (const auto & stratum : strata)
    {
      std::vector<StudyCandidate> trainingCandidates;
      std::vector<ScanTruth>      trainingTruths;
      SubsetByStratum(train, stratum, false, trainingCandidates, trainingTruths);
      const auto data = MakeTrainingData(trainingCandidates, o.Features, {});
      const auto model = LogisticModel::Train(o.Features, data.Rows, data.Labels, o.Training);
      for (auto & c : test.Candidates)
      {
        if (test.Truths[c.Scan].Stratum == stratum)
        {
          const auto row = ModelTermValues(c.Features, o.Features);
          c.Score = model.Predict(row);
        }
      }
    }
    return o.KindName + ", each stratum scored by a model trained on the training cohort's other strata";
  }
  const auto data = MakeTrainingData(train.Candidates, o.Features, {});
  const auto model = LogisticModel::Train(o.Features, data.Rows, data.Labels, o.Training);
  for (auto & c : test.Candidates)
  {
    const auto row = ModelTermValues(c.Features, o.Features);
    c.Score = model.Predict(row);
  }
  return o.KindName + ", trained on the training cohort";
}

/** Scores `test` by out-of-fold predictions: folds by scan, or one fold a stratum (leaveOneStratumOut: each stratum
 * scored by a model that never saw it).  Returns how it was scored. */
std::string
ScoreByCrossValidation(LoadedCohort & test, const StudyOptions & o, bool leaveOneStratumOut)
{
  auto data = MakeTrainingData(test.Candidates, o.Features, {});
  auto k = o.Folds;
  if (leaveOneStratumOut)
  {
    std::map<std::string, std::size_t> strata;
    for (const auto & t : test.Truths)
    {
      strata.emplace(t.Stratum, strata.size());
    }
    for (std::size_t i = 0; i < test.Candidates.size(); ++i)
    {
      data.Groups[i] = strata.at(test.Truths[test.Candidates[i].Scan].Stratum);
    }
    k = static_cast<unsigned int>(strata.size());
    if (k < 2)
    {
      throw UsageError("--leave-one-stratum-out: the cohort holds one stratum only");
    }
  }
  const auto cv = CrossValidatedPredictions(o.Features, data.Rows, data.Labels, data.Groups, k, o.Training);
  for (std::size_t i = 0; i < test.Candidates.size(); ++i)
  {
    test.Candidates[i].Score = cv[i];
  }
  return o.KindName +
         (leaveOneStratumOut ? ", cross-validated by stratum (each left out)" : ", cross-validated by scan");
}

/** Scores by the chosen model (or the paper's rule) from the features, also candidates read from an earlier detect
 * folder, whose score column is that of whatever model ran there. */
void
ScoreByChosenModel(LoadedCohort & test, const DetectSettings & settings)
{
  for (auto & c : test.Candidates)
  {
    if (settings.Parameters.Scoring == ScoringMode::Logistic)
    {
      const auto row = ModelTermValues(c.Features, settings.Parameters.Model.Features);
      c.Score = settings.Parameters.Model.Predict(row);
    }
    else
    {
      c.Score =
        PaperRuleScore(c.Features, settings.Parameters.MinimumMeanRadius, settings.Parameters.MaximumMeanRadius);
    }
  }
}

/** Trains the model --train-model writes on `source` (calibrated on its cross-validated FROC), records its
 * provenance (and, with a separate training cohort, the held-out figures on `test`) and writes it. */
void
WriteTrainedModel(const std::string &    file,
                  const LoadedCohort &   source,
                  const LoadedCohort *   test,
                  const StudyReport &    report,
                  const std::string &    scoring,
                  const StudyOptions &   o,
                  const DetectSettings & settings)
{
  std::vector<double> cv;
  auto                model = TrainCalibratedModel(o.Features,
                                    MakeTrainingData(source.Candidates, o.Features, {}),
                                    source.Candidates,
                                    source.Truths,
                                    o.Folds,
                                    o.Training,
                                    o.CalibrateFp,
                                    &cv);
  JsonValue           p = JsonValue::MakeObject();
  p.Set("trained_by", JsonValue::MakeString("polyp-cad study --train-model"));
  p.Set("termination", JsonValue::MakeString(o.Rule));
  p.Set("hyperbolic_tolerance_per_mm", JsonValue::MakeNumber(settings.Parameters.HyperbolicTolerance));
  p.Set("sigma_mm", JsonValue::MakeNumber(settings.Parameters.Sigma));
  p.Set("iso_hu", JsonValue::MakeNumber(settings.Parameters.IsoValue));
  p.Set("model_kind", JsonValue::MakeString(o.KindName));
  p.Set("lambda", JsonValue::MakeNumber(o.Training.Lambda));
  if (o.Training.Kind != ModelKind::Logistic)
  {
    p.Set("boost_rounds", JsonValue::MakeNumber(o.Training.Rounds));
    p.Set("tree_depth", JsonValue::MakeNumber(o.Training.TreeDepth));
    p.Set("shrinkage", JsonValue::MakeNumber(o.Training.Shrinkage));
    p.Set("split_bins", JsonValue::MakeNumber(o.Training.Bins));
  }
  p.Set("training_scans", ScanList(source.Scans));
  std::size_t positives = 0;
  for (const auto & c : source.Candidates)
  {
    positives += c.Polyp >= 0 ? 1 : 0;
  }
  p.Set("training_candidates", JsonValue::MakeNumber(static_cast<double>(source.Candidates.size())));
  p.Set("training_true_candidates", JsonValue::MakeNumber(static_cast<double>(positives)));
  {
    std::vector<StudyCandidate> scored = source.Candidates;
    for (std::size_t i = 0; i < scored.size(); ++i)
    {
      scored[i].Score = cv[i];
    }
    const auto froc = StudyFroc(scored, source.Truths, 6.0);
    JsonValue  c = JsonValue::MakeObject();
    c.Set("folds", JsonValue::MakeNumber(o.Folds));
    c.Set("sensitivity_6mm_at_3_fp", JsonValue::MakeNumber(SensitivityAt(froc, 3.0).Sensitivity));
    c.Set("false_positives_per_scan", JsonValue::MakeNumber(SensitivityAt(froc, 3.0).FalsePositivesPerScan));
    p.Set("cross_validated_by_scan", c);
  }
  if (test != nullptr)
  {
    // The evaluated cohort is disjoint from the training one: its figures are held-out results.
    JsonValue e = JsonValue::MakeObject();
    e.Set("scans", ScanList(test->Scans));
    e.Set("scoring", JsonValue::MakeString(scoring));
    JsonValue strata = JsonValue::MakeArray();
    for (const auto & t : report.Strata)
    {
      JsonValue q = JsonValue::MakeObject();
      q.Set("stratum", JsonValue::MakeString(t.Name));
      q.Set("sensitivity_6mm_at_3_fp", JsonValue::MakeNumber(t.At[2].Sensitivity));
      q.Set("false_positives_per_scan", JsonValue::MakeNumber(t.At[2].FalsePositivesPerScan));
      strata.Append(q);
    }
    e.Set("strata", strata);
    p.Set("evaluation", e);
  }
  model.Provenance = p;
  WriteTextFileAtomically(file, model.ToJson().Write());
}

/** study.json, table.txt, candidates.csv, the FROC curves and (unless --render none) the figures, into `folder`. */
void
WriteStudyOutputs(AtomicOutputFolder &   folder,
                  const CommandLine &    cli,
                  const LoadedCohort &   test,
                  const LoadedCohort &   train,
                  const StudyReport &    report,
                  const std::string &    scoring,
                  const StudyOptions &   o,
                  const DetectSettings & settings)
{
  JsonValue json = StudyReportJson(report);
  json.Set("scoring", JsonValue::MakeString(scoring));
  json.Set("features", [&] {
    JsonValue a = JsonValue::MakeArray();
    for (const auto & f : o.Features)
    {
      a.Append(JsonValue::MakeString(f));
    }
    return a;
  }());
  if (cli.Has("train-cohort"))
  {
    json.Set("training_scans", ScanList(train.Scans));
  }
  WriteTextFileAtomically(folder.File("study.json"), json.Write());
  WriteTextFileAtomically(folder.File("table.txt"), StudyReportTable(report));
  WriteTextFileAtomically(folder.File("candidates.csv"),
                          LabelledCsv(test.Candidates, test.Scans, test.Truths, o.ComparisonRule));
  WriteTextFileAtomically(folder.File("froc_6mm.csv"), FrocCsv(report.Froc6));
  WriteTextFileAtomically(folder.File("froc_10mm.csv"), FrocCsv(report.Froc10));
  if (settings.Render != "none")
  {
    // scatter.png (Fig. 11), froc.png, roc-*.png and index.html.
    StudyFigures figures;
    figures.Candidates = test.Candidates;
    figures.Report = report;
    figures.Table = StudyReportTable(report);
    figures.Scoring = scoring;
    figures.WindingThreshold = settings.Parameters.WindingThreshold;
    figures.MinimumMeanRadius = settings.Parameters.MinimumMeanRadius;
    figures.MaximumMeanRadius = settings.Parameters.MaximumMeanRadius;
    figures.Images = test.Images;
    if (settings.Parameters.Scoring == ScoringMode::Logistic && !cli.Has("cross-validate") && !cli.Has("train-cohort"))
    {
      figures.Model = &settings.Parameters.Model;
      figures.ProbabilityThreshold = settings.Parameters.ProbabilityThreshold;
    }
    WriteStudyFigures(folder.GetTemporaryPath(), figures);
  }
}
} // namespace

int
RunStudy(const std::vector<std::string> & arguments)
{
  CommandLine cli = StudyCommandLine();
  if (!cli.Parse(arguments))
  {
    std::cout << cli.Usage();
    return 0;
  }
  DetectSettings     settings;
  const StudyOptions o = ReadStudyOptions(cli, settings);
  const std::string  cohort = cli.Require("cohort");

  AtomicOutputFolder folder(cli.Require("out"), ResultFolderOptions(cli, "study", cohort));
  fs::create_directory(folder.File("detect"));
  LoadedCohort test = LoadCohort(cohort, cli.Has("rerun"), settings, cli, &folder, "detect", "study");
  std::string  scoring =
    settings.Parameters.Scoring == ScoringMode::Logistic ? "logistic (" + settings.ModelSource + ")" : "paper";

  // The training cohort, when there is one: its candidates train the model(s) that score the evaluated cohort.
  LoadedCohort train;
  if (cli.Has("train-cohort"))
  {
    train = LoadCohort(cli.Get("train-cohort"), cli.Has("rerun"), settings, cli, nullptr, "", "training");
    scoring = ScoreByTrainingCohort(train, test, o, cli.Has("leave-one-stratum-out"));
  }
  else if (cli.Has("cross-validate"))
  {
    scoring = ScoreByCrossValidation(test, o, cli.Has("leave-one-stratum-out"));
  }
  else
  {
    ScoreByChosenModel(test, settings);
  }

  StudyReport report = ComputeStudy(test.Candidates, test.Truths, o.Rule, o.ComparisonRule, test.Failed);
  report.FailedScans = test.Failures;
  if (cli.Has("train-model"))
  {
    WriteTrainedModel(cli.Get("train-model"),
                      cli.Has("train-cohort") ? train : test,
                      cli.Has("train-cohort") ? &test : nullptr,
                      report,
                      scoring,
                      o,
                      settings);
  }
  WriteStudyOutputs(folder, cli, test, train, report, scoring, o, settings);
  folder.Commit();
  std::cout << StudyReportTable(report);
  return 0;
}

} // namespace polypcad
