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
// polyp-cad detect: the whole CAD run on one scan, written as an output folder that appears whole.
#include "Commands.h"
#include "DetectSupport.h"
#include "Progress.h"
#include "RenderReport.h"
#include "itkCsvTable.h"
#include "itkAtomicOutputFolder.h"
#include "itkJsonValue.h"
#include "itkCadStructuredReport.h"
#include "itkCommand.h"
#include "itkPolypCadApplication.h"
#include "itkPolypCadFilter.h"
#include "itkPolypCadPipeline.h"
#include "itkStreamlineWriters.h"

#include <iomanip>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace polypcad {

namespace {
using namespace itk::LinesOfCurvature;

JsonValue
Number(double v)
{
  return JsonValue::MakeNumber(v);
}

std::string
CandidatesCsv(const PolypCadResult & result)
{
  // Identity and position, then every named feature of the scoring model, then the decision.
  std::ostringstream out;
  out << "id,x,y,z,voxels";
  for (const auto & name : CandidateFeatureNames())
  {
    out << "," << name;
  }
  out << ",streamlines_min,score,mark\n";
  char number[64];
  auto put = [&](double v) {
    std::snprintf(number, sizeof(number), ",%.6g", v);
    out << number;
  };
  for (const auto & c : result.Candidates)
  {
    out << c.Candidate.Id << CentreCsvFields(c.Candidate.Center);
    out << "," << c.Candidate.Voxels;
    const auto values = CandidateFeatureValues(c.Features);
    for (const auto & name : CandidateFeatureNames())
    {
      put(values.at(name));
    }
    std::size_t minimum = 0;
    for (const auto & s : c.Streamlines)
    {
      minimum += s.Family == StreamlineFamily::Minimum ? 1 : 0;
    }
    out << "," << minimum;
    put(c.Score);
    out << "," << (c.Mark ? 1 : 0) << "\n";
  }
  return out.str();
}
} // namespace

std::string
CentreCsvFields(const std::array<double, 3> & centre)
{
  char number[96];
  std::snprintf(number, sizeof(number), ",%.3f,%.3f,%.3f", centre[0], centre[1], centre[2]);
  return number;
}

std::vector<PolypCandidate>
ReadCandidateList(const std::string & file)
{
  const CsvTable              table = ReadCsvTable(file);
  std::vector<PolypCandidate> out;
  const char * columns[] = { "id", "x", "y", "z", "voxels", "volume_mm3", "extent_mm", "mean_si", "mean_cv" };
  std::vector<std::size_t> at;
  for (const char * name : columns)
  {
    at.push_back(table.Column(name, file));
  }
  for (std::size_t r = 0; r < table.Rows.size(); ++r)
  {
    const auto &      row = table.Rows[r];
    const std::string where = file + ": row " + std::to_string(r + 2);
    auto              number = [&](std::size_t k) { return ParseCsvNumber(row[at[k]], where); };
    PolypCandidate    c;
    c.Id = static_cast<unsigned int>(number(0));
    c.Center = { { number(1), number(2), number(3) } };
    c.Voxels = static_cast<std::size_t>(number(4));
    c.VolumeMM3 = number(5);
    c.ExtentMM = number(6);
    c.MeanShapeIndex = number(7);
    c.MeanCurvedness = number(8);
    out.push_back(c);
  }
  return out;
}

void
AddDetectOptions(CommandLine & cli)
{
  cli.AddOption("threads", "N", "worker threads (results do not depend on it; default: all cores)");
  cli.AddOption("scoring",
                "logistic|paper",
                "logistic model over all features, or the paper's two features (winding angle, mean radius; "
                "'features' is the same)",
                "logistic");
  cli.AddOption("model", "MODEL.json", "scoring model (default: the model built into the program)");
  cli.AddOption("operating-point",
                "fp=N|threshold=T",
                "where to mark: the model's calibrated threshold for N false marks per scan, or a threshold T "
                "(default: the model's own operating point; paper scoring: threshold 5.0 rad)");
  cli.AddOption("threshold", "T", "the same as --operating-point threshold=T");
  cli.AddOption("sigma", "MM", "Gaussian scale of all derivatives", "2.0");
  cli.AddOption("iso", "HU", "iso-value of the colon wall", "-650");
  cli.AddOption("interpolation", "linear|cubic", "interpolation while tracing", "linear");
  cli.AddOption("integrator", "euler|rk2|rk4", "streamline integrator", "euler");
  AddTerminationOption(cli);
  cli.AddOption("closure-distance", "MM", "a line is closed when two of its points come this close (§5.2)", "1.0");
  cli.AddOption("closure-arc", "MM", "... while at least this much line lies between those two points", "5.0");
  cli.AddOption("max-steps", "N", "integration steps per half-line at most", "2000");
  cli.AddOption("hyperbolic-tolerance",
                "1/MM",
                "both principal curvatures of a hyperbolic point must be at least this far from 0",
                "0.01");
  cli.AddOption("cleansing",
                "off|auto|on",
                "electronic cleansing of tagged fluid and stool touching the lumen (auto: when there is any; on: "
                "the same, and say so when there is none)",
                "auto");
  cli.AddFlag("quiet", "no progress on standard error");
  AddRenderOption(cli);
}

DetectSettings
ReadDetectOptions(const CommandLine & cli)
{
  // The options by name, after the command line's own range checks; what they mean, and the checks shared with
  // the Python package, are MakePolypCadSettings's.
  DetectSettings    settings;
  PolypCadRequest & request = settings.Request;
  request.Sigma = cli.GetDouble("sigma", 0.1, 20.0);
  request.IsoValue = cli.GetDouble("iso");
  request.Interpolation = cli.GetChoice("interpolation", ChoiceNames(InterpolationNames()));
  request.Integrator = cli.GetChoice("integrator", ChoiceNames(IntegratorNames()));
  request.Termination = cli.GetChoice("termination", ChoiceNames(TerminationNames()));
  request.ClosureDistance = cli.GetDouble("closure-distance", 0.0, 100.0);
  request.ClosureArcLength = cli.GetDouble("closure-arc", 0.0, 1000.0);
  request.MaximumStepsPerHalf = static_cast<unsigned int>(cli.GetInteger("max-steps", 1, 1000000));
  request.HyperbolicTolerance = cli.GetDouble("hyperbolic-tolerance", 0.0, 10.0);
  request.Scoring = cli.GetChoice("scoring", ChoiceNames(ScoringNames()));
  if (cli.Has("threshold"))
  {
    request.Threshold = cli.GetDouble("threshold", 0.0, 1000.0);
  }
  if (cli.Has("operating-point"))
  {
    request.OperatingPoint = cli.Get("operating-point");
  }
  if (cli.Has("threads"))
  {
    request.Threads = static_cast<unsigned int>(cli.GetInteger("threads", 1, 256));
  }
  if (cli.Has("model"))
  {
    request.ModelFile = cli.Get("model");
  }
  request.Cleansing = cli.GetChoice("cleansing", ChoiceNames(CleansingNames()));
  try
  {
    PolypCadSettings made = MakePolypCadSettings(request);
    settings.Parameters = std::move(made.Parameters);
    settings.ModelSource = made.ModelSource;
    settings.OperatingPoint = made.OperatingPoint;
  }
  catch (const PolypCadSettingError & e)
  {
    throw UsageError("--" + e.Setting() + ": " + OneLineMessage(e.what()));
  }
  settings.Quiet = cli.Has("quiet");
  settings.Render = ReadRenderOption(cli);
  return settings;
}

PolypCadResult
RunDetectOn(const CTImageType * image, DetectSettings & settings, const std::string & task, const std::string & source)
{
  // The tracer's defaults follow the scan's voxel size; the integrator and the termination are chosen on the
  // command line.
  ApplyTracerSettings(settings.Parameters, settings.Request, image->GetSpacing());
  settings.Parameters.InputName = source;
  // The library's process object; its ITK progress events drive the bar.
  ProgressBar bar(task, settings.Quiet);
  auto        cad = itk::PolypCadFilter::New();
  cad->SetInput(image);
  cad->SetParameters(settings.Parameters);
  auto observer = itk::CStyleCommand::New();
  observer->SetCallback([](itk::Object * caller, const itk::EventObject &, void * data) {
    const auto * filter = static_cast<itk::PolypCadFilter *>(caller);
    static_cast<ProgressBar *>(data)->Update(filter->GetCurrentStage(), filter->GetProgress());
  });
  observer->SetClientData(&bar);
  cad->AddObserver(itk::ProgressEvent(), observer);
  try
  {
    cad->Update();
  }
  catch (const itk::ExceptionObject &)
  {
    // The error itself is one line; the decisions that led to it (no lumen, say) follow on request.
    bar.Finish();
    if (settings.Verbose)
    {
      std::cerr << cad->GetLumenDecisions();
    }
    throw;
  }
  PolypCadResult result = cad->GetResult();
  bar.Finish();
  if (settings.Verbose)
  {
    std::cerr << cad->GetLumenDecisions();
    if (result.CleansingRan)
    {
      std::cerr << DescribeCleansing(result.Cleansing);
    }
  }
  if (result.CleansingRan && result.Cleansing.AnyCleansed())
  {
    // Formatted apart, so that standard error keeps its own precision for what follows.
    std::ostringstream volume;
    volume << std::fixed << std::setprecision(1) << result.Cleansing.CleansedVolumeMM3 / 1000.0;
    std::cerr << task << ": cleansed " << volume.str() << " mL of tagged material touching the lumen" << std::endl;
  }
  else if (settings.Parameters.Cleansing == CleansingMode::On && result.CleansingRan)
  {
    std::cerr << task << ": warning: cleansing on, but no tagged material touches the lumen: nothing cleansed"
              << std::endl;
  }
  return result;
}

namespace {
/** marks.json: the scan's identity, the scoring, and the marks, highest score first. */
JsonValue
MarksJson(const PolypCadResult & result,
          const CTImageType *    image,
          const DetectSettings & settings,
          const std::string &    source)
{
  const PolypCadParameters & parameters = settings.Parameters;
  const auto &               dictionary = image->GetMetaDataDictionary();
  JsonValue                  marks = JsonValue::MakeObject();
  const ScanIdentity         scan = ScanIdentityOf(dictionary);
  marks.Set("patient_id", JsonValue::MakeString(scan.PatientID));
  marks.Set("study_instance_uid", JsonValue::MakeString(scan.StudyInstanceUID));
  marks.Set("series_instance_uid", JsonValue::MakeString(scan.SeriesInstanceUID));
  marks.Set("frame_of_reference_uid", JsonValue::MakeString(scan.FrameOfReferenceUID));
  marks.Set("source", JsonValue::MakeString(source));
  marks.Set("scoring", JsonValue::MakeString(ScoringModeName(parameters.Scoring)));
  JsonValue list = JsonValue::MakeArray();
  for (const std::size_t index : MarksByScore(result)) // highest score first
  {
    const PolypCadCandidate & c = result.Candidates[index];
    JsonValue                 m = JsonValue::MakeObject();
    m.Set("id", Number(c.Candidate.Id));
    JsonValue position = JsonValue::MakeArray();
    for (unsigned int a = 0; a < 3; ++a)
    {
      position.Append(Number(std::round(c.Candidate.Center[a] * 1000.0) / 1000.0));
    }
    m.Set("position", position);
    m.Set("diameter_mm", Number(std::round(MarkDiameter(c) * 100.0) / 100.0));
    m.Set("score", Number(c.Score));
    list.Append(m);
  }
  marks.Set("marks", list);
  return marks;
}

/** streamlines.vtp: every candidate's lines, with the candidate id and the selection as cell data. */
void
WriteAllStreamlines(AtomicOutputFolder & folder, const PolypCadResult & result)
{
  std::vector<Streamline> all;
  StreamlineCellArray     candidateIds{ "candidate", {} }, selected{ "selected", {} };
  for (const auto & c : result.Candidates)
  {
    for (std::size_t s = 0; s < c.Streamlines.size(); ++s)
    {
      all.push_back(c.Streamlines[s]);
      candidateIds.Values.push_back(static_cast<double>(c.Candidate.Id));
      bool isSelected = false;
      for (std::size_t index : c.Features.Selected)
      {
        isSelected = isSelected || index == s;
      }
      selected.Values.push_back(isSelected ? (static_cast<long>(s) == c.Features.BestStreamline ? 2.0 : 1.0) : 0.0);
    }
  }
  WriteStreamlinesVTPFile(folder.File("streamlines.vtp"), all, { candidateIds, selected });
}

/** summary.json's parameters: those of the run that change its result. */
JsonValue
ParametersJson(const DetectSettings & settings)
{
  const PolypCadParameters & parameters = settings.Parameters;
  JsonValue                  p = JsonValue::MakeObject();
  p.Set("sigma_mm", Number(parameters.Sigma));
  p.Set("iso_hu", Number(parameters.IsoValue));
  p.Set("patch_radius_mm", Number(parameters.Tracer.PatchRadius));
  p.Set("integrator", JsonValue::MakeString(IntegratorTypeName(parameters.Tracer.Integrator)));
  p.Set("termination", JsonValue::MakeString(TerminationRuleName(parameters.Tracer.Termination)));
  p.Set("retrace_distance_mm", Number(parameters.Tracer.RetraceDistance));
  p.Set("closure_distance_mm", Number(parameters.Tracer.ClosureDistance));
  p.Set("closure_arc_length_mm", Number(parameters.Tracer.ClosureArcLength));
  p.Set("maximum_steps_per_half", Number(parameters.Tracer.MaximumStepsPerHalf));
  p.Set("hyperbolic_tolerance_per_mm", Number(parameters.HyperbolicTolerance));
  p.Set("interpolation", JsonValue::MakeString(InterpolationModeName(parameters.Interpolation)));
  p.Set("selected_streamlines_n", Number(parameters.NumberOfSelected));
  p.Set("minimum_hyperbolic_percentage", Number(parameters.MinimumHyperbolicPercentage));
  p.Set("scoring", JsonValue::MakeString(ScoringModeName(parameters.Scoring)));
  p.Set("operating_point", JsonValue::MakeString(settings.OperatingPoint));
  if (parameters.Scoring == ScoringMode::Logistic)
  {
    p.Set("model", JsonValue::MakeString(settings.ModelSource));
    p.Set("probability_threshold", Number(parameters.ProbabilityThreshold));
  }
  else
  {
    p.Set("winding_threshold_rad", Number(parameters.WindingThreshold));
    p.Set("mean_radius_range_mm", [&] {
      JsonValue r = JsonValue::MakeArray();
      r.Append(Number(parameters.MinimumMeanRadius));
      r.Append(Number(parameters.MaximumMeanRadius));
      return r;
    }());
  }
  return p;
}

/** summary.json's counts: lumen voxels, candidates, marks, streamlines and their points. */
JsonValue
CountsJson(const PolypCadResult & result)
{
  JsonValue counts = JsonValue::MakeObject();
  counts.Set("lumen_voxels", Number(static_cast<double>(result.Lumen.LumenVoxels)));
  counts.Set("candidates", Number(static_cast<double>(result.Candidates.size())));
  counts.Set("marks", Number(static_cast<double>(result.NumberOfMarks)));
  std::size_t lines = 0, points = 0;
  for (const auto & c : result.Candidates)
  {
    lines += c.Streamlines.size();
    for (const auto & s : c.Streamlines)
    {
      points += s.Points.size();
    }
  }
  counts.Set("streamlines", Number(static_cast<double>(lines)));
  counts.Set("streamline_points", Number(static_cast<double>(points)));
  return counts;
}

/** summary.json's input check: the HU range, air fraction and dense material. */
JsonValue
InputJson(const PolypCadResult & result, const PolypCadParameters & parameters)
{
  JsonValue input = JsonValue::MakeObject();
  input.Set("minimum_hu", Number(result.Input.MinimumHU));
  input.Set("maximum_hu", Number(result.Input.MaximumHU));
  input.Set("air_fraction", Number(result.Input.AirFraction));
  input.Set("dense_ceiling_hu", Number(parameters.DenseCeiling));
  input.Set("dense_voxels", Number(static_cast<double>(result.Input.DenseVoxels)));
  input.Set("candidates_dropped_on_dense_material", Number(static_cast<double>(result.DenseCandidatesDropped)));
  return input;
}

/** Where the lumen was cut from air that reaches outside the body (a rectal catheter's open channel). */
JsonValue
LumenCutsJson(const PolypCadResult & result)
{
  JsonValue lumen = JsonValue::MakeObject();
  JsonValue cuts = JsonValue::MakeArray();
  for (const auto & cut : result.Lumen.Cuts)
  {
    JsonValue c = JsonValue::MakeObject();
    JsonValue centre = JsonValue::MakeArray();
    for (const double x : cut.Centre)
    {
      centre.Append(Number(x));
    }
    c.Set("centre_mm", centre);
    c.Set("area_mm2", Number(cut.AreaMM2));
    cuts.Append(c);
  }
  lumen.Set("channel_cuts", cuts);
  return lumen;
}

/** Electronic cleansing: what was turned from tagged material into air. */
JsonValue
CleansingJson(const PolypCadResult & result, const PolypCadParameters & parameters)
{
  JsonValue cleansing = JsonValue::MakeObject();
  cleansing.Set("mode", JsonValue::MakeString(CleansingModeName(parameters.Cleansing)));
  cleansing.Set("ran", JsonValue::MakeBoolean(result.CleansingRan));
  std::size_t bodiesCleansed = 0;
  for (const auto & b : result.Cleansing.Bodies)
  {
    bodiesCleansed += b.Cleansed ? 1 : 0;
  }
  cleansing.Set("cleansed_volume_ml", Number(result.Cleansing.CleansedVolumeMM3 / 1000.0));
  cleansing.Set("cleansed_voxels", Number(static_cast<double>(result.Cleansing.CleansedVoxels)));
  cleansing.Set("tagged_bodies", Number(static_cast<double>(result.Cleansing.Bodies.size())));
  cleansing.Set("tagged_bodies_cleansed", Number(static_cast<double>(bodiesCleansed)));
  cleansing.Set("blur_sigma_mm", Number(result.Cleansing.BlurSigma));
  cleansing.Set("lumen_air_hu", Number(result.Cleansing.LumenAirHU));
  cleansing.Set("lumen_air_noise_hu", Number(result.Cleansing.LumenAirNoiseHU));
  return cleansing;
}

/** The time of each step (the read's when known). */
JsonValue
SecondsJson(const PolypCadResult & result, double readSeconds)
{
  JsonValue seconds = JsonValue::MakeObject();
  if (readSeconds >= 0.0)
  {
    seconds.Set("read", Number(readSeconds));
  }
  seconds.Set("lumen", Number(result.Timings.Lumen));
  seconds.Set("cleansing", Number(result.Timings.Cleansing));
  seconds.Set("candidates", Number(result.Timings.Candidates));
  seconds.Set("streamlines_and_features", Number(result.Timings.Streamlines));
  seconds.Set("total", Number(result.Timings.Total));
  return seconds;
}

} // namespace

void
WriteDetectFolder(AtomicOutputFolder &   folder,
                  const PolypCadResult & result,
                  const CTImageType *    image,
                  const DetectSettings & settings,
                  const std::string &    source,
                  double                 readSeconds)
{
  const PolypCadParameters & parameters = settings.Parameters;
  WriteTextFileAtomically(folder.File("candidates.csv"), CandidatesCsv(result));
  WriteTextFileAtomically(folder.File("marks.json"), MarksJson(result, image, settings, source).Write());
  WriteAllStreamlines(folder, result);
  JsonValue summary = JsonValue::MakeObject();
  summary.Set("parameters", ParametersJson(settings));
  summary.Set("counts", CountsJson(result));
  summary.Set("input", InputJson(result, parameters));
  summary.Set("lumen", LumenCutsJson(result));
  summary.Set("cleansing", CleansingJson(result, parameters));
  summary.Set("seconds", SecondsJson(result, readSeconds));
  WriteTextFileAtomically(folder.File("summary.json"), summary.Write());
  if (settings.Render != "none")
  {
    // The renderings show the surface the CAD analysed: the cleansed one where tagged material was cleansed.
    const CTImageType * shown = result.Cleansing.AnyCleansed() ? result.Cleansing.Image.GetPointer() : image;
    RenderDetectCandidates(folder, result, shown, parameters, settings.Render == "all");
  }
}

int
RunDetect(const std::vector<std::string> & arguments)
{
  CommandLine cli(
    "detect",
    "Computer-aided detection on one CT colonography scan: lumen, candidates (shape index and\n"
    "curvedness), lines of curvature on each candidate's 16 mm patch, features (paper 5), score, marks.\n"
    "Writes OUTDIR/candidates.csv, marks.json, streamlines.vtp and summary.json (with --sr also two\n"
    "DICOM structured reports of the CT series: colon-cad-sr.dcm, measurement-report.dcm); the folder appears\n"
    "only when the run succeeds.  With --render marks (default) or all: candidate-<id>.png (the patch\n"
    "rendered) and candidate-<id>-surface.vtp per mark or candidate.  OUTDIR gets a manifest\n"
    "(.polyp-cad-manifest.json); an existing OUTDIR is written only when it holds nothing but an\n"
    "earlier result on the same series, and only the files that result lists are replaced.");
  AddVolumeOptions(cli);
  cli.AddOption("out", "OUTDIR", "output folder (not the input, nor a folder above or inside it)");
  AddForceOption(cli,
                 "write into an OUTDIR that holds other files (they are kept) or the result of another series "
                 "(it is replaced)");
  AddDetectOptions(cli);
  cli.AddOption("candidates-from",
                "CANDIDATES.csv",
                "take the candidates of an earlier run's candidates.csv (same scan) instead of segmenting the lumen "
                "and pre-detecting: the lines, features and scores are computed again");
  cli.AddFlag("verbose", "report the lumen segmentation's decisions on standard error (also when no lumen is found)");
  cli.AddFlag("sr",
              "also write the marks as DICOM structured reports of the CT series: colon-cad-sr.dcm (Colon CAD SR) and "
              "measurement-report.dcm (TID 1500 imaging measurement report); needs a DICOM CT series with a frame "
              "of reference (--dicom) and the logistic scoring");
  cli.AddOption(
    "device-serial", "SERIAL", "Device Serial Number written into the reports (default: this machine's host name)");
  if (!cli.Parse(arguments))
  {
    std::cout << cli.Usage();
    return 0;
  }
  const std::string outDir = cli.Require("out");
  CheckOutputs(cli, {}, "out"); // fails early: before the model and the volume are read
  DetectSettings settings = ReadDetectOptions(cli);
  settings.Verbose = cli.Has("verbose");
  if (cli.Has("candidates-from"))
  {
    settings.Parameters.UseGivenCandidates = true;
    settings.Parameters.GivenCandidates = ReadCandidateList(cli.Get("candidates-from"));
  }
  const bool reports = cli.Has("sr");
  if (reports && settings.Parameters.Scoring != ScoringMode::Logistic)
  {
    throw UsageError("--sr needs --scoring logistic: a report's Certainty of Finding is the model's probability");
  }
  if (!reports && cli.Has("device-serial"))
  {
    throw UsageError("--device-serial is for the reports of --sr");
  }
  const std::string input = cli.Has("image") ? cli.Get("image") : cli.Get("dicom");
  // With --sr the reader's notes wait until the series is known to suit the reports: a refusal is one line.
  std::ostringstream notes;
  const auto         readStart = std::chrono::steady_clock::now();
  const auto         image = ReadVolume(cli, reports ? &notes : &std::cerr);
  const double       readSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - readStart).count();
  if (reports)
  {
    CheckCadReportSource(image, input); // before the run: a scan the reports cannot refer to is refused now
    std::cerr << notes.str() << std::flush;
  }
  AtomicOutputFolder folder(outDir, ResultFolderOptions(cli, "detect", input, image));
  const auto         result = RunDetectOn(image, settings, "detect", input);
  if (result.Input.DenseVoxels > 0)
  {
    std::cerr << DenseMaterialWarning(
                   "detect", result.Input, settings.Parameters.DenseCeiling, result.DenseCandidatesDropped)
              << std::endl;
  }
  WriteDetectFolder(folder, result, image, settings, input, readSeconds);
  if (reports)
  {
    CadStructuredReportOptions options;
    options.SoftwareVersions = POLYP_CAD_VERSION;
    options.AlgorithmVersion = POLYP_CAD_VERSION;
    options.AlgorithmParameters = "scoring " + std::string(ScoringModeName(settings.Parameters.Scoring)) +
                                  ", operating point " + settings.OperatingPoint + ", model " + settings.ModelSource;
    if (cli.Has("device-serial"))
    {
      options.DeviceSerialNumber = cli.Get("device-serial");
    }
    else
    {
      char host[256] = {};
      if (gethostname(host, sizeof(host) - 1) == 0 && host[0] != 0)
      {
        options.DeviceSerialNumber = std::string(host).substr(0, 64);
      }
    }
    WriteCadStructuredReports(image,
                              CadReportFindings(result),
                              folder.File("colon-cad-sr.dcm"),
                              folder.File("measurement-report.dcm"),
                              options);
  }
  folder.Commit();
  if (result.Candidates.empty())
  {
    std::cerr << "polyp-cad detect: no polyp candidates on this scan (the output folder lists none)" << std::endl;
  }
  std::cout << "{\"candidates\": " << result.Candidates.size() << ", \"marks\": " << result.NumberOfMarks
            << ", \"seconds\": " << result.Timings.Total << ", \"out\": \"" << outDir << "\"}" << std::endl;
  return 0;
}

} // namespace polypcad
