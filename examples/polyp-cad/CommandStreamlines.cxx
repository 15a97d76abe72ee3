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
// polyp-cad streamlines: lines of curvature on the iso-surface around a patch centre (paper §4.2.2-4.2.3).
#include "Commands.h"
#include "MeshBridge.h"
#include "itkCurvatureStreamlineSource.h"
#include "itkJsonValue.h"
#include "itkStreamlineWriters.h"

#include <chrono>
#include <cmath>
#include <iostream>

namespace polypcad {

namespace {
using namespace itk::LinesOfCurvature;

CommandLine
StreamlinesCommandLine()
{
  CommandLine cli("streamlines",
                  "Lines of curvature on the iso-surface in a patch about a centre (paper 4.2.2-4.2.3), with\n"
                  "curvature-controlled seeding; prints one JSON object (streamlines, points and closed ones per\n"
                  "family, seconds) and writes the lines as VTK polydata (.vtp) and/or CSV.");
  AddVolumeOptions(cli);
  cli.AddOption("center", "X,Y,Z", "patch centre (physical LPS mm); projected onto the surface it is the first seed");
  cli.AddOption("radius", "MM", "patch radius", "16");
  cli.AddOption("sigma", "MM", "Gaussian scale of the derivatives", "2.0");
  cli.AddOption("iso", "HU", "iso-value of the surface", "-650");
  cli.AddOption("family", "max|min|both", "which lines: along e1 (max), e2 (min) or both", "both");
  cli.AddOption("integrator", "euler|rk2|rk4", "integration scheme", "euler");
  AddTerminationOption(cli);
  cli.AddOption("interpolation", "linear|cubic", "interpolation between voxels", "linear");
  cli.AddOption("spacing",
                "curvature|even[:MM]",
                "curvature-controlled spacing (paper) or one fixed separation (default 2 mm)",
                "curvature");
  cli.AddOption("out", "LINES.vtp", "VTK polydata output for ParaView and 3D Slicer: XML (.vtp) or legacy (.vtk)");
  cli.AddOption("csv", "LINES.csv", "CSV output: line,family,closed,x,y,z,nx,ny,nz,k1,k2");
  AddForceOption(cli, "replace existing --out and --csv files");
  cli.AddOption("surface",
                "implicit|mesh",
                "trace on the implicit iso-surface (4.2) or on a flying-edges mesh with NVV curvature (4.1; first\n"
                "order steps; --sigma, --integrator and --interpolation apply to implicit only)",
                "implicit");
  cli.AddOption("nvv-radius", "MM", "mesh surface: geodesic radius of the NVV neighbourhoods", "4");
  return cli;
}

/** --spacing: curvature-controlled (the paper's), or even with one fixed separation (even, even:MM; default 2 mm). */
struct SpacingChoice
{
  bool   Even{ false };
  double EvenSpacing{ 2.0 };
};

SpacingChoice
ParseSpacingOption(const std::string & spacing)
{
  SpacingChoice choice;
  double &      evenSpacing = choice.EvenSpacing;
  bool &        even = choice.Even;
  if (spacing == "even" || spacing.rfind("even:", 0) == 0)
  {
    even = true;
    if (spacing.size() > 5)
    {
      std::size_t used = 0;
      try
      {
        evenSpacing = std::stod(spacing.substr(5), &used);
      }
      catch (const std::exception &)
      {
        used = 0;
      }
      if (used != spacing.size() - 5 || !(evenSpacing > 0.0) || !(evenSpacing <= 100.0))
      {
        throw UsageError("--spacing: expected even:MM with 0 < MM <= 100, got '" + spacing + "'");
      }
    }
  }
  else if (spacing != "curvature")
  {
    throw UsageError("--spacing: expected curvature, even or even:MM, got '" + spacing + "'");
  }
  return choice;
}

/** The lines on a flying-edges mesh of the patch with NVV curvature (paper 4.1). */
MeshPatchResult
TraceOnMesh(const CTImageType *           image,
            double                        iso,
            const std::array<double, 3> & center,
            double                        radius,
            double                        nvvRadius,
            const SpacingChoice &         spacing,
            TerminationRule               termination,
            StreamlineFamilySelection     family)
{
  const auto & sp = image->GetSpacing();
  auto tracing = CurvatureLineTracerParameters::Defaults(std::sqrt(sp[0] * sp[0] + sp[1] * sp[1] + sp[2] * sp[2]));
  tracing.IsoValue = iso;
  tracing.Seeding = spacing.Even ? SeedingMode::EvenlySpaced : SeedingMode::CurvatureControlled;
  tracing.EvenSpacing = spacing.EvenSpacing;
  tracing.Termination = termination;
  NormalVectorVotingParameters nvv;
  nvv.GeodesicRadius = nvvRadius;
  std::vector<StreamlineFamily> families;
  if (family != StreamlineFamilySelection::Minimum)
  {
    families.push_back(StreamlineFamily::Maximum);
  }
  if (family != StreamlineFamilySelection::Maximum)
  {
    families.push_back(StreamlineFamily::Minimum);
  }
  return TraceMeshPatch(image, iso, center, radius, nvv, tracing, families);
}

/** The JSON line printed: per family traced, its streamlines, points and closed ones (and why it is empty). */
JsonValue
StreamlinesSummaryJson(const itk::StreamlineSet & set,
                       const std::string &        familyName,
                       const std::string &        surface,
                       double                     seconds,
                       std::string &              emptyReason)
{
  JsonValue json = JsonValue::MakeObject();
  json.Set("family", JsonValue::MakeString(familyName));
  json.Set("surface", JsonValue::MakeString(surface));
  for (const StreamlineFamily f : { StreamlineFamily::Maximum, StreamlineFamily::Minimum })
  {
    const auto & summary = set.GetSummary(f);
    if (!summary.Traced)
    {
      continue;
    }
    JsonValue entry = JsonValue::MakeObject();
    entry.Set("streamlines", JsonValue::MakeNumber(static_cast<double>(set.GetNumberOfStreamlines(f))));
    entry.Set("points", JsonValue::MakeNumber(static_cast<double>(set.GetNumberOfPoints(f))));
    entry.Set("closed", JsonValue::MakeNumber(static_cast<double>(set.GetNumberOfClosedStreamlines(f))));
    if (summary.ReachedMaximumStreamlines)
    {
      entry.Set("reached_maximum_streamlines", JsonValue::MakeBoolean(true));
    }
    if (!summary.EmptyReason.empty())
    {
      entry.Set("empty_reason", JsonValue::MakeString(summary.EmptyReason));
      emptyReason = summary.EmptyReason;
    }
    json.Set(StreamlineFamilyName(f), entry);
  }
  json.Set("seconds", JsonValue::MakeNumber(seconds));
  return json;
}
} // namespace

int
RunStreamlines(const std::vector<std::string> & arguments)
{
  using SourceType = itk::CurvatureStreamlineSource<CTImageType>;
  CommandLine cli = StreamlinesCommandLine();
  if (!cli.Parse(arguments))
  {
    std::cout << cli.Usage();
    return 0;
  }
  const auto   center = cli.GetTriple("center");
  const double radius = cli.GetDouble("radius", 1e-3, 1000.0);
  const double sigma = cli.GetDouble("sigma", 1e-3, 100.0);
  const double iso = cli.GetDouble("iso");
  const auto   familyName = cli.GetChoice("family", ChoiceNames(FamilySelectionNames()));
  const auto   family = ValueOfName(FamilySelectionNames(), familyName, "--family");
  const auto   integrator = GetNamed(cli, "integrator", IntegratorNames());
  const auto   termination = ReadTerminationOption(cli);
  const auto   interpolation = GetNamed(cli, "interpolation", InterpolationNames());
  const auto   spacing = cli.Get("spacing");
  const auto   surface = cli.GetChoice("surface", { "implicit", "mesh" });
  const double nvvRadius = cli.GetDouble("nvv-radius", 1e-3, 100.0);
  if (surface == "mesh" && (integrator != IntegratorType::Euler || interpolation != InterpolationMode::Linear))
  {
    throw UsageError("--surface mesh traces with first-order steps on the mesh: --integrator and --interpolation "
                     "apply to --surface implicit only");
  }
  const SpacingChoice spacingChoice = ParseSpacingOption(spacing);
  const std::string   out = cli.Get("out");
  const auto          endsWith = [&](const char * suffix) {
    const std::string s(suffix);
    return out.size() > s.size() && out.compare(out.size() - s.size(), s.size(), s) == 0;
  };
  if (!out.empty() && !endsWith(".vtp") && !endsWith(".vtk"))
  {
    throw UsageError("--out: expected a file name ending in .vtp or .vtk, got '" + out + "'");
  }
  CheckOutputs(cli, { "out", "csv" });
  const auto image = ReadVolume(cli);

  auto source = SourceType::New();
  source->SetInput(image);
  source->SetIsoValue(iso);
  source->SetSigma(sigma);
  source->SetFamilies(family);
  source->SetIntegrator(integrator);
  source->SetInterpolation(interpolation);
  source->SetSeeding(spacingChoice.Even ? SeedingMode::EvenlySpaced : SeedingMode::CurvatureControlled);
  source->SetEvenSpacing(spacingChoice.EvenSpacing);
  source->SetTermination(termination);
  SourceType::PointType c;
  for (unsigned int a = 0; a < 3; ++a)
  {
    c[a] = center[a];
  }
  source->SetCenter(c);
  source->SetRadius(radius);

  itk::StreamlineSet::ConstPointer set;
  double                           seconds = 0.0;
  if (surface == "mesh")
  {
    const auto result = TraceOnMesh(image, iso, center, radius, nvvRadius, spacingChoice, termination, family);
    seconds = result.ExtractSeconds + result.CurvatureSeconds + result.TraceSeconds;
    set = result.Streamlines.GetPointer();
  }
  else
  {
    const auto start = std::chrono::steady_clock::now();
    source->Update();
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    set = source->GetOutput();
  }

  std::string     emptyReason;
  const JsonValue json = StreamlinesSummaryJson(*set, familyName, surface, seconds, emptyReason);
  std::cout << json.Write(false) << std::endl;
  if (set->GetStreamlines().empty())
  {
    // Nothing to write: say why, leave no files behind.
    std::cerr << "polyp-cad streamlines: error: no streamlines: " << emptyReason << std::endl;
    return 1;
  }
  if (endsWith(".vtk"))
  {
    WriteStreamlinesVTKFile(out, set->GetStreamlines());
  }
  else if (!out.empty())
  {
    WriteStreamlinesVTPFile(out, set->GetStreamlines());
  }
  if (cli.Has("csv"))
  {
    WriteStreamlinesCSVFile(cli.Get("csv"), set->GetStreamlines());
  }
  return 0;
}

} // namespace polypcad
