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
// polyp-cad compare: paper Table 1 (§4.3), lines of curvature on the triangle mesh (§4.1) and on the
// implicit iso-surface (§4.2) of the same patches, measured in one run.
#include "Commands.h"
#include "MeshBridge.h"
#include "itkCurvatureStreamlineSource.h"
#include "itkCsvTable.h"
#include "itkAtomicFileWriter.h"
#include "itkPolypCandidateFeatureCalculator.h"
#include "itkPolypStudy.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

namespace polypcad {

namespace {
using namespace itk::LinesOfCurvature;
struct PatchFigures
{
  double Streamlines{ 0.0 };
  double Points{ 0.0 };
  double Closed{ 0.0 };
  double Seconds{ 0.0 };
  double WindingAngle{ 0.0 };
  double MeanRadius{ 0.0 };
};

PatchFigures
Figures(const itk::StreamlineSet * set, const std::array<double, 3> & centre, double seconds)
{
  using namespace itk::LinesOfCurvature;
  PatchFigures f;
  for (const StreamlineFamily family : { StreamlineFamily::Maximum, StreamlineFamily::Minimum })
  {
    f.Streamlines += static_cast<double>(set->GetNumberOfStreamlines(family));
    f.Points += static_cast<double>(set->GetNumberOfPoints(family));
    f.Closed += static_cast<double>(set->GetNumberOfClosedStreamlines(family));
  }
  f.Seconds = seconds;
  if (set->GetNumberOfStreamlines(StreamlineFamily::Maximum) > 0)
  {
    auto calculator = itk::PolypCandidateFeatureCalculator::New();
    calculator->SetStreamlineSet(set);
    itk::PolypCandidateFeatureCalculator::PointType c;
    for (unsigned int a = 0; a < 3; ++a)
    {
      c[a] = centre[a];
    }
    calculator->SetCandidateCenter(c);
    calculator->Compute();
    f.WindingAngle = calculator->GetFeatures().MaximumWindingAngle;
    f.MeanRadius = calculator->GetFeatures().MeanRadius;
  }
  return f;
}
CommandLine
CompareCommandLine()
{
  CommandLine cli("compare",
                  "Paper Table 1 (4.3): lines of curvature of both families per patch on the triangle mesh (flying\n"
                  "edges + Normal Vector Voting, 4.1) and on the implicit iso-surface (4.2), the same patches in one\n"
                  "run, first-order steps and linear interpolation as in the paper's comparison; prints the averages\n"
                  "per patch beside the paper's row.");
  AddVolumeOptions(cli);
  cli.AddOption("centers", "CENTERS.csv", "patch centres (header naming x,y,z, mm), e.g. polyp-cad candidates output");
  cli.AddOption("radius", "MM", "patch radius", "16");
  cli.AddOption("sigma", "MM", "implicit surface: Gaussian scale of the derivatives", "2.0");
  cli.AddOption("iso", "HU", "iso-value of the surface", "-650");
  cli.AddOption("nvv-radius", "MM", "mesh surface: geodesic radius of the NVV neighbourhoods", "4");
  AddTerminationOption(cli);
  cli.AddOption("out",
                "PATCHES.csv",
                "per patch and surface: id,x,y,z,surface,streamlines,points,closed,seconds,"
                "winding_angle,mean_radius,polyp");
  cli.AddOption("truth",
                "TRUTH.json",
                "ground truth (polyp-cad phantom): the CSV's polyp column names the polyp a centre detects (within\n"
                "its diameter), -1 for a false candidate");
  AddForceOption(cli, "replace an existing --out file");
  return cli;
}

/** The time a mesh patch took, by stage, summed over the patches, and its triangles. */
struct MeshTimes
{
  double Extract{ 0.0 }, Curvature{ 0.0 }, Trace{ 0.0 }, Triangles{ 0.0 };
};

/** Table 1: the averages per patch on both surfaces beside the paper's row, then the mesh's time by stage. */
void
PrintTable1(const std::vector<PatchFigures> & mesh,
            const std::vector<PatchFigures> & implicit,
            const MeshTimes &                 times,
            double                            radius)
{
  const std::size_t patches = mesh.size();
  const double      n = static_cast<double>(patches);
  const auto        mean = [&](const std::vector<PatchFigures> & v, double PatchFigures::*field) {
    double s = 0.0;
    for (const auto & f : v)
    {
      s += f.*field;
    }
    return s / n;
  };
  char line[256];
  std::cout << "Table 1 (paper 4.3): lines of curvature per patch (radius " << radius << " mm, both families), "
            << patches << " patches\n";
  std::snprintf(
    line, sizeof(line), "%-30s %14s %14s %14s %14s\n", "", "triangle mesh", "iso-surface", "paper: mesh", "paper: iso");
  std::cout << line;
  // One row: our two averages with `ours` decimals beside the paper's with `paper` decimals.
  auto row =
    [&](const char * label, double PatchFigures::*member, int ours, double paperMesh, double paperIso, int paper) {
      std::snprintf(line,
                    sizeof(line),
                    "%-30s %14.*f %14.*f %14.*f %14.*f\n",
                    label,
                    ours,
                    mean(mesh, member),
                    ours,
                    mean(implicit, member),
                    paper,
                    paperMesh,
                    paper,
                    paperIso);
      std::cout << line;
    };
  row("average number of streamlines", &PatchFigures::Streamlines, 1, 43.3, 41.2, 1);
  row("average number of points", &PatchFigures::Points, 0, 1781.0, 1072.0, 0);
  row("average computation time (s)", &PatchFigures::Seconds, 3, 6.60, 3.78, 2);
  std::snprintf(line,
                sizeof(line),
                "%-30s %14.1f %14.1f\n",
                "closed streamlines",
                mean(mesh, &PatchFigures::Closed),
                mean(implicit, &PatchFigures::Closed));
  std::cout << line;
  std::snprintf(line,
                sizeof(line),
                "mesh time per patch: flying edges %.3f s, NVV %.3f s, tracing %.3f s; %.0f triangles per patch\n",
                times.Extract / n,
                times.Curvature / n,
                times.Trace / n,
                times.Triangles / n);
  std::cout << line;
  std::cout << "paper: 2.6 GHz Pentium 4, curvature estimation excluded (preprocessing); here: everything from the "
               "volume, the two families in parallel on both surfaces\n";
}

/** --out: per patch and surface its figures and the polyp it detects. */
void
WritePatchCsv(const std::string &                        file,
              const std::vector<std::array<double, 3>> & centres,
              const std::vector<PatchFigures> &          mesh,
              const std::vector<PatchFigures> &          implicit,
              const std::vector<long> &                  polyp)
{
  AtomicFileWriter writer(file);
  {
    std::ofstream out(writer.GetTemporaryPath());
    out << "id,x,y,z,surface,streamlines,points,closed,seconds,winding_angle,mean_radius,polyp\n";
    out.precision(10);
    for (std::size_t i = 0; i < centres.size(); ++i)
    {
      for (const auto * which : { &mesh, &implicit })
      {
        const PatchFigures & f = (*which)[i];
        out << i << "," << centres[i][0] << "," << centres[i][1] << "," << centres[i][2] << ","
            << (which == &mesh ? "mesh" : "implicit") << "," << f.Streamlines << "," << f.Points << "," << f.Closed
            << "," << f.Seconds << "," << f.WindingAngle << "," << f.MeanRadius << "," << polyp[i] << "\n";
      }
    }
    if (!out)
    {
      throw std::runtime_error("cannot write " + file);
    }
  }
  writer.Commit();
}
} // namespace

int
RunCompare(const std::vector<std::string> & arguments)
{
  using namespace itk::LinesOfCurvature;
  using SourceType = itk::CurvatureStreamlineSource<CTImageType>;
  CommandLine cli = CompareCommandLine();
  if (!cli.Parse(arguments))
  {
    std::cout << cli.Usage();
    return 0;
  }
  CheckOutputs(cli, { "out" });
  const auto   centres = ReadPointsCsv(cli.Require("centers"));
  const double radius = cli.GetDouble("radius", 1e-3, 1000.0);
  const double sigma = cli.GetDouble("sigma", 1e-3, 100.0);
  const double iso = cli.GetDouble("iso");
  const double nvvRadius = cli.GetDouble("nvv-radius", 1e-3, 100.0);
  if (centres.empty())
  {
    throw UsageError("--centers: the file has no points");
  }
  const auto        image = ReadVolume(cli);
  std::vector<long> polyp(centres.size(), -1);
  if (cli.Has("truth") && !cli.Get("truth").empty())
  {
    const ScanTruth truth = ReadScanTruth(cli.Get("truth"));
    CheckTruthMatchesScan(truth, image, cli.Get("truth"));
    for (std::size_t i = 0; i < centres.size(); ++i)
    {
      const long match = MatchPolyp(centres[i], truth);
      polyp[i] = match < 0 ? -1 : truth.Polyps[static_cast<std::size_t>(match)].Id;
    }
  }

  const auto & sp = image->GetSpacing();
  auto tracing = CurvatureLineTracerParameters::Defaults(std::sqrt(sp[0] * sp[0] + sp[1] * sp[1] + sp[2] * sp[2]));
  tracing.IsoValue = iso;
  tracing.Termination = ReadTerminationOption(cli);
  NormalVectorVotingParameters nvv;
  nvv.GeodesicRadius = nvvRadius;

  using Clock = std::chrono::steady_clock;
  std::vector<PatchFigures> mesh, implicit;
  MeshTimes                 times;
  for (const auto & centre : centres)
  {
    auto source = SourceType::New();
    source->SetInput(image);
    source->SetIsoValue(iso);
    source->SetSigma(sigma);
    source->SetFamilies(StreamlineFamilySelection::Both);
    SourceType::PointType c;
    for (unsigned int a = 0; a < 3; ++a)
    {
      c[a] = centre[a];
    }
    source->SetCenter(c);
    source->SetTermination(tracing.Termination);
    source->SetRadius(radius);
    const auto start = Clock::now();
    source->Update();
    implicit.push_back(
      Figures(source->GetOutput(), centre, std::chrono::duration<double>(Clock::now() - start).count()));

    const auto m = TraceMeshPatch(
      image, iso, centre, radius, nvv, tracing, { StreamlineFamily::Maximum, StreamlineFamily::Minimum });
    mesh.push_back(Figures(m.Streamlines, centre, m.ExtractSeconds + m.CurvatureSeconds + m.TraceSeconds));
    times.Extract += m.ExtractSeconds;
    times.Curvature += m.CurvatureSeconds;
    times.Trace += m.TraceSeconds;
    times.Triangles += static_cast<double>(m.Triangles);
  }

  PrintTable1(mesh, implicit, times, radius);

  if (cli.Has("out") && !cli.Get("out").empty())
  {
    WritePatchCsv(cli.Get("out"), centres, mesh, implicit, polyp);
  }
  return 0;
}

} // namespace polypcad
