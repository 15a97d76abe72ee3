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
// Cohort summary of `polyp-cad compare --truth ... --out PATCHES.csv` runs (one per scan): paper Table 1 over
// all patches, and the winding-angle separation of true and false candidates (§6.1: median, IQR, Wilcoxon
// rank-sum) on the triangle mesh and on the iso-surface side by side.  A report, run by hand; it asserts
// nothing.
//   itkMeshCohortComparison PATCHES1.csv [PATCHES2.csv ...]
#include "itkCohortStatistics.h"
#include "itkCsvTable.h"

#include <cstdio>
#include <iostream>
#include <map>

int
main(int argc, char * argv[])
{
  using namespace itk::LinesOfCurvature;
  if (argc < 2)
  {
    std::cerr << "usage: itkMeshCohortComparison PATCHES.csv..." << std::endl;
    return 2;
  }
  try
  {
    struct Sums
    {
      double              Patches{ 0 }, Streamlines{ 0 }, Points{ 0 }, Seconds{ 0 }, Closed{ 0 };
      std::vector<double> WindingTrue, WindingFalse;
    };
    std::map<std::string, Sums> bySurface;
    for (int a = 1; a < argc; ++a)
    {
      const std::string file = argv[a];
      const CsvTable    t = ReadCsvTable(file);
      const std::size_t cs = t.Column("surface", file), cl = t.Column("streamlines", file),
                        cp = t.Column("points", file), ct = t.Column("seconds", file), cc = t.Column("closed", file),
                        cw = t.Column("winding_angle", file), cy = t.Column("polyp", file);
      for (const auto & row : t.Rows)
      {
        Sums & s = bySurface[row[cs]];
        s.Patches += 1;
        s.Streamlines += ParseCsvNumber(row[cl], file);
        s.Points += ParseCsvNumber(row[cp], file);
        s.Seconds += ParseCsvNumber(row[ct], file);
        s.Closed += ParseCsvNumber(row[cc], file);
        (ParseCsvNumber(row[cy], file) >= 0 ? s.WindingTrue : s.WindingFalse).push_back(ParseCsvNumber(row[cw], file));
      }
    }
    for (const std::string surface : { "mesh", "implicit" })
    {
      const Sums & s = bySurface[surface];
      if (s.Patches == 0)
      {
        continue;
      }
      std::printf("%-9s %4.0f patches: %6.1f streamlines, %6.0f points, %5.1f closed, %7.3f s per patch\n",
                  surface.c_str(),
                  s.Patches,
                  s.Streamlines / s.Patches,
                  s.Points / s.Patches,
                  s.Closed / s.Patches,
                  s.Seconds / s.Patches);
      if (!s.WindingTrue.empty() && !s.WindingFalse.empty())
      {
        const MedianIQR     t = ComputeMedianIQR(s.WindingTrue);
        const MedianIQR     f = ComputeMedianIQR(s.WindingFalse);
        const RankSumResult w = WilcoxonRankSum(s.WindingTrue, s.WindingFalse);
        std::printf("          winding angle (rad): true %zu: %.3f (%.3f-%.3f), false %zu: %.3f (%.3f-%.3f), "
                    "Wilcoxon p = %.3g, AUC %.3f\n",
                    t.Count,
                    t.Median,
                    t.Q1,
                    t.Q3,
                    f.Count,
                    f.Median,
                    f.Q1,
                    f.Q3,
                    w.PValue,
                    w.U / (static_cast<double>(t.Count) * static_cast<double>(f.Count)));
      }
    }
    std::printf("paper: mesh 43.3 streamlines, 1781 points, 6.60 s; iso-surface 41.2, 1072, 3.78 s (2.6 GHz "
                "Pentium 4); winding angle true 7.817 (6.770-9.288), false 2.954 (1.995-3.749), p < 0.001\n");
  }
  catch (const std::exception & e)
  {
    std::cerr << "itkMeshCohortComparison: error: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
