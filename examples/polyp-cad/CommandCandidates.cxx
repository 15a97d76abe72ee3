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
// polyp-cad candidates: lumen segmentation and polyp candidate pre-detection (paper §6.1).
#include "itkElectronicCleansing.h"
#include "Commands.h"
#include "itkPolypCadApplication.h"
#include "itkCTVolumeChecks.h"
#include "itkColonLumenSegmentation.h"
#include "itkPolypCandidateDetector.h"

#include <chrono>
#include <iostream>
#include <sstream>

namespace polypcad {

namespace {
/** A default value as the usage shows it: 0.9, not 0.900000. */
std::string
Text(double value)
{
  std::ostringstream out;
  out << value;
  return out.str();
}
} // namespace

int
RunCandidates(const std::vector<std::string> & arguments)
{
  using namespace itk::LinesOfCurvature;
  const CandidateRegionParameters defaults;
  CommandLine                     cli("candidates",
                  "Polyp candidates of a CT colonography scan: the colon lumen (air below --air, outside air,\n"
                                      "lungs and small air bodies removed), then patches of the colon wall whose shape index and\n"
                                      "curvedness are cap-like.  Writes one row per candidate:\n"
                                      "id,x,y,z,voxels,volume_mm3,extent_mm,mean_si,mean_cv (centre in physical LPS mm).");
  AddVolumeOptions(cli);
  cli.AddOption("out", "CANDIDATES.csv", "output file (written to a temporary file, then renamed)");
  AddForceOption(cli, "replace an existing --out file");
  cli.AddOption("sigma", "MM", "Gaussian scale of the curvature", "2.0");
  cli.AddOption("iso", "HU", "iso-value of the colon wall", "-650");
  cli.AddOption("air", "HU", "lumen: voxels below this are air", "-800");
  cli.AddFlag("tagged-fluid", "lumen: include tagged fluid (above 200 HU) pooled under the air");
  cli.AddOption("cleansing",
                "off|auto|on",
                "electronic cleansing of tagged fluid and stool touching the lumen (auto: when there is any; on: "
                "the same, and say so when there is none)",
                "auto");
  cli.AddOption("seed-si", "SI", "seeds: shape index at least", Text(defaults.SeedShapeIndex));
  cli.AddOption("min-cv", "1/MM", "seeds: curvedness at least", Text(defaults.MinimumSeedCurvedness));
  cli.AddOption("max-cv", "1/MM", "seeds: curvedness at most", Text(defaults.MaximumSeedCurvedness));
  cli.AddOption("growth-si", "SI", "growth: shape index at least", Text(defaults.GrowthShapeIndex));
  cli.AddOption("growth-cv", "1/MM", "growth: curvedness at least", Text(defaults.MinimumGrowthCurvedness));
  cli.AddOption("merge", "MM", "merge regions whose centres are closer", Text(defaults.MergeDistance));
  cli.AddOption("min-volume", "MM3", "drop smaller regions", Text(defaults.MinimumVolume));
  cli.AddOption("max-volume", "MM3", "drop larger regions", Text(defaults.MaximumVolume));
  cli.AddOption("max-extent", "MM", "drop wider regions", Text(defaults.MaximumExtent));
  cli.AddFlag("verbose", "report the lumen segmentation's decisions on standard error");
  if (!cli.Parse(arguments))
  {
    std::cout << cli.Usage();
    return 0;
  }
  const std::string         out = cli.Require("out");
  const double              sigma = cli.GetDouble("sigma", 1e-3, 100.0);
  const double              iso = cli.GetDouble("iso");
  CandidateRegionParameters regions;
  regions.SeedShapeIndex = cli.GetDouble("seed-si", 0.0, 1.0);
  regions.MinimumSeedCurvedness = cli.GetDouble("min-cv", 0.0);
  regions.MaximumSeedCurvedness = cli.GetDouble("max-cv", 0.0);
  regions.GrowthShapeIndex = cli.GetDouble("growth-si", 0.0, 1.0);
  regions.MinimumGrowthCurvedness = cli.GetDouble("growth-cv", 0.0);
  regions.MergeDistance = cli.GetDouble("merge", 0.0);
  regions.MinimumVolume = cli.GetDouble("min-volume", 0.0);
  regions.MaximumVolume = cli.GetDouble("max-volume", 0.0);
  regions.MaximumExtent = cli.GetDouble("max-extent", 1e-6);
  try
  {
    ValidateCandidateRegionParameters(regions);
  }
  catch (const itk::ExceptionObject & e)
  {
    throw UsageError(OneLineMessage(e.GetDescription()));
  }
  LumenSegmentationParameters lumenParameters;
  lumenParameters.AirThreshold = cli.GetDouble("air", -2000.0, 2000.0);
  lumenParameters.IncludeTaggedFluid = cli.Has("tagged-fluid");
  if (!(lumenParameters.AirThreshold < iso))
  {
    throw UsageError("--air must lie below --iso (the lumen is the air inside the wall's iso-surface)");
  }

  const CleansingMode cleansingMode = GetNamed(cli, "cleansing", CleansingNames());
  CheckOutputs(cli, { "out" });
  const auto              start = std::chrono::steady_clock::now();
  const auto              image = ReadVolume(cli);
  const auto              read = std::chrono::steady_clock::now();
  CTVolumeCheckParameters check;
  check.Sigma = sigma;
  check.AirThreshold = lumenParameters.AirThreshold;
  const auto input = CheckCTVolume(image, check, cli.Has("image") ? cli.Get("image") : cli.Get("dicom"));
  auto       lumen = SegmentColonLumen(image, lumenParameters);
  if (cli.Has("verbose"))
  {
    std::cerr << DescribeLumenSegmentation(lumen);
  }
  if (lumen.LumenVoxels == 0)
  {
    std::cerr << "polyp-cad candidates: warning: no colon lumen: " << DescribeMissingLumen(lumen, lumenParameters)
              << "; no candidates" << std::endl;
  }
  // Electronic cleansing: the candidates are found on the cleansed volume and its grown lumen.
  CTImageType::ConstPointer        work = image;
  LumenMaskImageType::ConstPointer workLumen = lumen.Mask;
  double                           cleansedML = 0.0;
  if (cleansingMode != CleansingMode::Off && lumen.LumenVoxels > 0)
  {
    ElectronicCleansingParameters cleansing;
    cleansing.LumenAirThreshold = lumenParameters.AirThreshold;
    const auto cleansed = CleanseTaggedMaterial(image, lumen.Mask, cleansing);
    if (cli.Has("verbose"))
    {
      std::cerr << DescribeCleansing(cleansed);
    }
    if (cleansed.AnyCleansed())
    {
      work = cleansed.Image;
      workLumen = cleansed.Lumen;
      cleansedML = cleansed.CleansedVolumeMM3 / 1000.0;
    }
    else if (cleansingMode == CleansingMode::On)
    {
      std::cerr << "polyp-cad candidates: warning: cleansing on, but no tagged material touches the lumen: nothing "
                   "cleansed"
                << std::endl;
    }
  }
  const auto segmented = std::chrono::steady_clock::now();

  auto detector = itk::PolypCandidateDetector<CTImageType>::New();
  detector->SetInput(work);
  detector->SetLumenMask(workLumen);
  detector->SetSigma(sigma);
  detector->SetIsoValue(iso);
  detector->SetRegionParameters(regions);
  detector->Update();
  lumen.Mask = nullptr;
  workLumen = nullptr;
  auto candidates = detector->GetCandidates();
  if (input.DenseVoxels > 0)
  {
    const auto dropped = DropCandidatesOnDenseMaterial(image, candidates, check.DenseCeiling, 2.0);
    std::cerr << DenseMaterialWarning("candidates", input, check.DenseCeiling, dropped) << std::endl;
  }
  WriteCandidatesCsv(out, candidates);
  const auto done = std::chrono::steady_clock::now();
  auto       seconds = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  std::cerr << "polyp-cad candidates: " << candidates.size() << " candidates -> " << out << " ("
            << detector->GetNumberOfBandVoxels() << " wall voxels; read " << seconds(start, read) << " s, lumen "
            << seconds(read, segmented) << " s, candidates " << seconds(segmented, done) << " s"
            << (cleansedML > 0.0 ? "; cleansed " + Text(cleansedML) + " mL of tagged material" : std::string()) << ")"
            << std::endl;
  return 0;
}

} // namespace polypcad
