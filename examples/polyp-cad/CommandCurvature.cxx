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
// polyp-cad curvature: the §4.2.1 geometry of the iso-surface at given physical points.
#include "Commands.h"
#include "itkIsoSurfaceEvaluator.h"
#include "itkCsvTable.h"
#include "itkAtomicFileWriter.h"
#include "itkVolumeGeometryFromImage.h"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace polypcad {

int
RunCurvature(const std::vector<std::string> & arguments)
{
  using namespace itk::LinesOfCurvature;
  CommandLine cli("curvature",
                  "Principal curvatures k1 >= k2 (1/mm), directions e1, e2 and normal N (LPS, pointing into the air)\n"
                  "of the iso-surface at each point of a CSV file (header x,y,z, physical mm).");
  AddVolumeOptions(cli);
  cli.AddOption("points", "PTS.csv", "points to evaluate (header x,y,z)");
  cli.AddOption("sigma", "MM", "Gaussian scale of the derivatives", "2.0");
  cli.AddOption("iso", "HU", "iso-value of the surface (used with --project)", "-650");
  cli.AddOption("interpolation", "linear|cubic", "interpolation between voxels", "linear");
  cli.AddFlag("project", "move each point onto the iso-surface first (paper 4.2.2) and report the projected point");
  cli.AddOption("search", "MM", "with --project: how far to search for the surface (default 3 voxel diagonals)");
  cli.AddOption("out", "OUT.csv", "output file (default: standard output)");
  AddForceOption(cli, "replace an existing --out file");
  if (!cli.Parse(arguments))
  {
    std::cout << cli.Usage();
    return 0;
  }
  const double sigma = cli.GetDouble("sigma", 1e-3, 100.0);
  const double iso = cli.GetDouble("iso");
  const auto   interpolation = GetNamed(cli, "interpolation", InterpolationNames());
  if (!cli.Has("points"))
  {
    throw UsageError("missing required option --points");
  }
  CheckOutputs(cli, { "out" });
  const auto points = ReadPointsCsv(cli.Get("points"));
  const auto image = ReadVolume(cli);

  const VolumeGeometry    geometry = MakeVolumeGeometry(image.GetPointer());
  const double            diagonal = geometry.VoxelDiagonal();
  const double            search = cli.Has("search") ? cli.GetDouble("search", 1e-6, 1000.0) : 3.0 * diagonal;
  GaussianDerivativeField field(image->GetBufferPointer(), geometry, sigma);
  IsoSurfaceEvaluator     evaluator(field, interpolation);

  std::ostringstream out;
  out << "x,y,z,k1,k2,e1x,e1y,e1z,e2x,e2y,e2z,nx,ny,nz,si,cv,status\n";
  char line[512];
  for (auto p : points)
  {
    std::string status;
    if (cli.Has("project") && evaluator.IsInside(p))
    {
      const auto projected = evaluator.Project(p, iso, diagonal / 20.0, search);
      if (projected.Success)
      {
        p = projected.Point;
      }
      else
      {
        status = projected.Status == GeometryStatus::Flat ? "flat" : "no-surface";
      }
    }
    SurfaceGeometry g = evaluator.Evaluate(p);
    if (status.empty())
    {
      status = GeometryStatusName(g.Status);
    }
    if (g.Status == GeometryStatus::Outside || g.Status == GeometryStatus::Flat)
    {
      g = SurfaceGeometry{}; // no answer: zeros, the status says why
    }
    std::snprintf(line,
                  sizeof(line),
                  "%.6f,%.6f,%.6f,%.8g,%.8g,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.8g,%s\n",
                  p[0],
                  p[1],
                  p[2],
                  g.K1,
                  g.K2,
                  g.E1[0],
                  g.E1[1],
                  g.E1[2],
                  g.E2[0],
                  g.E2[1],
                  g.E2[2],
                  g.Normal[0],
                  g.Normal[1],
                  g.Normal[2],
                  ShapeIndex(g.K1, g.K2),
                  Curvedness(g.K1, g.K2),
                  status.c_str());
    out << line;
  }
  if (cli.Has("out"))
  {
    WriteTextFileAtomically(cli.Get("out"), out.str());
  }
  else
  {
    std::cout << out.str();
  }
  return 0;
}

} // namespace polypcad
