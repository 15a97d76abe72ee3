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
// polyp-cad render: the patch around a centre as the paper's figures show it (Figs. 3, 8, 9, 12).
#include "Commands.h"
#include "RenderPatch.h"
#include "itkCurvatureStreamlineSource.h"
#include "itkElectronicCleansing.h"
#include "itkPolypCadApplication.h"
#include "itkPolypCandidateFeatureCalculator.h"
#include "itkStreamlineWriters.h"

#include <cstdio>
#include <iostream>

namespace polypcad {

namespace {
using namespace itk::LinesOfCurvature;

CommandLine
RenderCommandLine()
{
  CommandLine cli("render",
                  "Off-screen VTK rendering of the patch about a centre: the colon wall's iso-surface (flying\n"
                  "edges, Phong-shaded) seen from the lumen along the wall normal, the lines of curvature traced as\n"
                  "by `polyp-cad streamlines` as tubes coloured by family, optionally the selected neck lines\n"
                  "(paper 5.1) highlighted, a legend and a scale bar.  Needs an X display: DISPLAY, or else a\n"
                  "private Xvfb that the program starts itself.");
  AddVolumeOptions(cli);
  cli.AddOption("center", "X,Y,Z", "patch centre (physical LPS mm), e.g. a candidate centre");
  cli.AddOption("family", "max|min|both", "which lines to draw: along e1 (max), e2 (min) or both", "both");
  cli.AddFlag("selected", "highlight the streamlines the feature calculator selects (paper 5.1)");
  cli.AddOption("out", "PNG", "the image", "patch.png");
  cli.AddOption("size", "WxH", "image size in pixels", "800x600");
  cli.AddOption("radius", "MM", "patch radius", "16");
  cli.AddOption("sigma", "MM", "Gaussian scale of the derivatives", "2.0");
  cli.AddOption("iso", "HU", "iso-value of the surface", "-650");
  cli.AddOption("integrator", "euler|rk2|rk4", "integration scheme", "euler");
  AddTerminationOption(cli);
  cli.AddOption("interpolation", "linear|cubic", "interpolation between voxels", "linear");
  cli.AddOption("cleansing",
                "off|auto|on",
                "show the surface after electronic cleansing of tagged material touching the lumen (as detect "
                "analyses it)",
                "auto");
  cli.AddOption("surface", "SURFACE.vtp", "also write the patch's iso-surface as VTK XML polydata");
  cli.AddOption("lines", "LINES.vtp", "also write the drawn streamlines as VTK XML polydata");
  AddForceOption(cli, "replace existing --out, --surface and --lines files");
  return cli;
}

/** The surface detect analyses: with cleansing, tagged material touching the lumen cleansed (a volume without a
 * lumen, such as an analytic test shape, is shown as it is). */
CTImageType::ConstPointer
ShownVolume(CTImageType::ConstPointer image, CleansingMode cleansingMode)
{
  if (cleansingMode != itk::LinesOfCurvature::CleansingMode::Off)
  {
    const auto lumen = itk::LinesOfCurvature::SegmentColonLumen(image);
    if (lumen.LumenVoxels > 0)
    {
      const auto cleansed = itk::LinesOfCurvature::CleanseTaggedMaterial(image, lumen.Mask);
      if (cleansed.AnyCleansed())
      {
        image = cleansed.Image;
      }
      else if (cleansingMode == itk::LinesOfCurvature::CleansingMode::On)
      {
        std::cerr << "polyp-cad render: warning: cleansing on, but no tagged material touches the lumen: nothing "
                     "cleansed"
                  << std::endl;
      }
    }
  }
  return image;
}

/** --lines: the streamlines of the families drawn. */
void
WriteDrawnLines(const std::string & file, const PatchView & view)
{
  std::vector<Streamline> drawn;
  for (const auto & s : view.Streamlines)
  {
    if ((s.Family == StreamlineFamily::Maximum && view.ShowMaximum) ||
        (s.Family == StreamlineFamily::Minimum && view.ShowMinimum))
    {
      drawn.push_back(s);
    }
  }
  WriteStreamlinesVTPFile(file, drawn);
}
} // namespace

int
RunRender(const std::vector<std::string> & arguments)
{
  using SourceType = itk::CurvatureStreamlineSource<CTImageType>;
  CommandLine cli = RenderCommandLine();
  if (!cli.Parse(arguments))
  {
    std::cout << cli.Usage();
    return 0;
  }
  const auto        center = cli.GetTriple("center");
  const auto        family = GetNamed(cli, "family", FamilySelectionNames());
  const bool        selected = cli.Has("selected");
  const std::string out = cli.Get("out");
  const auto        size = ParseRenderSize(cli.Get("size"), "size");
  const double      radius = cli.GetDouble("radius", 1.0, 200.0);
  const double      sigma = cli.GetDouble("sigma", 1e-3, 100.0);
  const double      iso = cli.GetDouble("iso");
  const auto        integrator = GetNamed(cli, "integrator", IntegratorNames());
  const auto        termination = ReadTerminationOption(cli);
  const auto        interpolation = GetNamed(cli, "interpolation", InterpolationNames());
  const auto        endsWith = [](const std::string & name, const std::string & suffix) {
    return name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (!endsWith(out, ".png"))
  {
    throw UsageError("--out: expected a file name ending in .png, got '" + out + "'");
  }
  for (const char * option : { "surface", "lines" })
  {
    if (cli.Has(option) && !endsWith(cli.Get(option), ".vtp"))
    {
      throw UsageError(std::string("--") + option + ": expected a file name ending in .vtp, got '" + cli.Get(option) +
                       "'");
    }
  }
  const auto cleansingMode = GetNamed(cli, "cleansing", itk::LinesOfCurvature::CleansingNames());
  CheckOutputs(cli, { "out", "surface", "lines" });
  CTImageType::ConstPointer image = ReadVolume(cli);
  image = ShownVolume(image, cleansingMode);

  // The lines, traced exactly as `polyp-cad streamlines` traces them (the selection needs the e1 family).
  auto source = SourceType::New();
  source->SetInput(image);
  source->SetIsoValue(iso);
  source->SetSigma(sigma);
  source->SetFamilies(selected ? StreamlineFamilySelection::Both : family);
  source->SetTermination(termination);
  source->SetIntegrator(integrator);
  source->SetInterpolation(interpolation);
  SourceType::PointType c;
  for (unsigned int a = 0; a < 3; ++a)
  {
    c[a] = center[a];
  }
  source->SetCenter(c);
  source->SetRadius(radius);
  source->Update();
  const itk::StreamlineSet * set = source->GetOutput();

  PatchView view;
  view.Center = center;
  view.Radius = radius;
  view.IsoValue = iso;
  view.Normal = PatchViewNormal(image, center, sigma, iso);
  view.Streamlines = set->GetStreamlines();
  view.ShowMaximum = family != StreamlineFamilySelection::Minimum;
  view.ShowMinimum = family != StreamlineFamilySelection::Maximum;
  char caption[160];
  std::snprintf(caption, sizeof(caption), "centre %.1f, %.1f, %.1f mm (LPS)", center[0], center[1], center[2]);
  view.Caption = caption;
  double winding = 0.0, meanRadius = 0.0;
  if (selected)
  {
    auto calculator = itk::PolypCandidateFeatureCalculator::New();
    calculator->SetStreamlineSet(set);
    calculator->SetCandidateCenter(center);
    calculator->Compute();
    view.Selected = calculator->GetFeatures().Selected;
    view.ShowSelectedLegend = true;
    winding = calculator->GetFeatures().MaximumWindingAngle;
    meanRadius = calculator->GetFeatures().MeanRadius;
  }
  RenderPatchPNG(image, view, size[0], size[1], out);
  if (cli.Has("surface"))
  {
    WritePatchSurfaceVTP(image, view, cli.Get("surface"));
  }
  if (cli.Has("lines"))
  {
    WriteDrawnLines(cli.Get("lines"), view);
  }
  std::cout << "{\"out\": \"" << out << "\", \"width\": " << size[0] << ", \"height\": " << size[1]
            << ", \"streamlines_max\": " << set->GetNumberOfStreamlines(StreamlineFamily::Maximum)
            << ", \"streamlines_min\": " << set->GetNumberOfStreamlines(StreamlineFamily::Minimum)
            << ", \"selected\": " << view.Selected.size();
  if (selected)
  {
    std::cout << ", \"winding_angle\": " << winding << ", \"mean_radius_mm\": " << meanRadius;
  }
  std::cout << "}" << std::endl;
  return 0;
}

} // namespace polypcad
