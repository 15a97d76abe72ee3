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
// Evaluation of the candidate pre-detection (paper §6.1) on the phantoms of seeds FIRST..LAST (default
// 1..10) with default settings: by-polyp sensitivity for polyps of at least 6 mm (a polyp is found when a
// candidate's centre lies within the polyp's diameter of the polyp's centre) and false candidates per
// scan (candidates that match no polyp of any size).  A measuring program, not a test: it prints and
// returns 0 unless something fails to run.
//
// With a STRATUM the scans are those of the randomized family (ColonPhantomImageSource with Randomize on),
// the polyps counted 3..20 mm.
//
// usage: itkCandidateEvaluation [FIRST LAST [STRATUM]]
#include "itkColonLumenSegmentation.h"
#include "itkColonPhantomImageSource.h"
#include "itkPolypCandidateDetector.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <string>

namespace loc = itk::LinesOfCurvature;

namespace {
double
Distance(const std::array<double, 3> & a, const std::array<double, 3> & b)
{
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}
} // namespace

int
main(int argc, char * argv[])
{
  long        first = 1, last = 10;
  std::string stratum;
  if (argc == 3 || argc == 4)
  {
    first = std::strtol(argv[1], nullptr, 10);
    last = std::strtol(argv[2], nullptr, 10);
    stratum = argc == 4 ? argv[3] : "";
  }
  else if (argc != 1)
  {
    std::cerr << "usage: itkCandidateEvaluation [FIRST LAST [STRATUM]]" << std::endl;
    return 2;
  }
  if (first < 0 || last < first)
  {
    std::cerr << "itkCandidateEvaluation: bad seed range" << std::endl;
    return 2;
  }
  using ImageType = itk::Image<float, 3>;
  unsigned int                        large = 0, largeFound = 0, all = 0, allFound = 0;
  unsigned int                        falseTotal = 0, scans = 0, failedScans = 0;
  std::map<std::string, unsigned int> falseNear; // what the false candidates lie on
  std::map<std::string, unsigned int> shapeTotal, shapeFound;
  try
  {
    for (long seed = first; seed <= last; ++seed)
    {
      const auto start = std::chrono::steady_clock::now();
      auto       source = itk::ColonPhantomImageSource<ImageType>::New();
      source->SetSeed(static_cast<std::uint64_t>(seed));
      if (!stratum.empty())
      {
        source->RandomizeOn();
        source->SetStratum(stratum);
      }
      source->Update();
      const auto & model = source->GetModel();
      const auto   made = std::chrono::steady_clock::now();
      if (const auto * c = model.GetConditions())
      {
        std::printf("seed %2ld: %s, %s %s %s-first, %u x %u x %u of %.2f x %.2f x %.2f mm (slice %.2f mm), %s kernel "
                    "FWHM %.2f mm, %s noise %.0f HU, lumen %.0f mm%s%s%s\n",
                    seed,
                    c->Stratum.c_str(),
                    loc::PhantomPlaneName(c->Plane),
                    c->Prone ? "prone" : "supine",
                    c->FeetFirst ? "feet" : "head",
                    c->Size[0],
                    c->Size[1],
                    c->Size[2],
                    c->Spacing[0],
                    c->Spacing[1],
                    c->Spacing[2],
                    c->SliceThickness,
                    loc::PhantomKernelName(c->Kernel),
                    c->PsfFwhm,
                    loc::PhantomNoiseKindName(c->NoiseKind),
                    c->NoiseHU,
                    c->LumenRadius,
                    c->NarrowingRadius > 0.0 ? ", collapsed stretch" : "",
                    c->FluidDepth > 0.0 ? ", tagged fluid" : "",
                    c->RectalTubeOpen ? ", open rectal tube" : "");
      }

      auto detector = itk::PolypCandidateDetector<ImageType>::New();
      try
      {
        const auto lumen = loc::SegmentColonLumen(source->GetOutput());
        detector->SetInput(source->GetOutput());
        detector->SetLumenMask(lumen.Mask);
        detector->Update();
      }
      catch (const itk::ExceptionObject & e)
      {
        // A scan the pre-detection cannot take (no lumen found): its polyps count as missed.
        std::printf("seed %2ld: no candidates: %s\n", seed, e.GetDescription());
        for (const auto & polyp : model.GetPolyps())
        {
          ++all;
          large += polyp.Diameter >= 6.0 ? 1 : 0;
          shapeTotal[loc::PolypShapeName(polyp.Shape)] += polyp.Diameter >= 6.0 ? 1 : 0;
        }
        ++scans;
        ++failedScans;
        continue;
      }
      const auto & candidates = detector->GetCandidates();
      const auto   done = std::chrono::steady_clock::now();

      std::vector<bool> matched(candidates.size(), false);
      unsigned int      found = 0, counted = 0, foundAny = 0;
      for (const auto & polyp : model.GetPolyps())
      {
        bool hit = false;
        for (std::size_t c = 0; c < candidates.size(); ++c)
        {
          if (Distance(candidates[c].Center, polyp.Centre) <= polyp.Diameter)
          {
            hit = true;
            matched[c] = true;
          }
        }
        ++all;
        foundAny += hit ? 1 : 0;
        if (polyp.Diameter >= 6.0)
        {
          ++counted;
          found += hit ? 1 : 0;
          const std::string shape = loc::PolypShapeName(polyp.Shape);
          ++shapeTotal[shape];
          shapeFound[shape] += hit ? 1 : 0;
        }
        if (!hit)
        {
          std::printf("  seed %ld: missed %s polyp %d, %.1f mm, at (%.1f, %.1f, %.1f)\n",
                      seed,
                      loc::PolypShapeName(polyp.Shape),
                      polyp.Id,
                      polyp.Diameter,
                      polyp.Centre[0],
                      polyp.Centre[1],
                      polyp.Centre[2]);
        }
      }
      unsigned int falseHere = 0;
      for (std::size_t c = 0; c < candidates.size(); ++c)
      {
        if (matched[c])
        {
          continue;
        }
        ++falseHere;
        std::string near = "wall/fold";
        for (const auto & m : model.GetMimics())
        {
          const double reach = m.Kind == loc::MimicKind::RectalTube ? 15.0 : std::max(m.Diameter, 5.0);
          if (Distance(candidates[c].Center, m.Centre) <= reach ||
              (m.Kind == loc::MimicKind::RectalTube && Distance(candidates[c].Center, m.End) <= reach))
          {
            near = loc::MimicKindName(m.Kind);
            break;
          }
        }
        ++falseNear[near];
      }
      large += counted;
      largeFound += found;
      allFound += foundAny;
      falseTotal += falseHere;
      ++scans;
      std::printf("seed %2ld: %zu candidates, polyps >= 6 mm found %u/%u, all polyps %u/%zu, false %u, band %lu "
                  "voxels (phantom %.1f s, lumen + candidates %.1f s)\n",
                  seed,
                  candidates.size(),
                  found,
                  counted,
                  foundAny,
                  model.GetPolyps().size(),
                  falseHere,
                  static_cast<unsigned long>(detector->GetNumberOfBandVoxels()),
                  std::chrono::duration<double>(made - start).count(),
                  std::chrono::duration<double>(done - made).count());
      std::fflush(stdout);
    }
  }
  catch (const itk::ExceptionObject & e)
  {
    std::cerr << "itkCandidateEvaluation: " << e.GetDescription() << std::endl;
    return 1;
  }
  std::printf("\nseeds %ld-%ld%s%s, default settings:\n",
              first,
              last,
              stratum.empty() ? "" : ", randomized stratum ",
              stratum.c_str());
  if (failedScans > 0)
  {
    std::printf("  scans without candidates (no lumen found): %u\n", failedScans);
  }
  std::printf("  by-polyp sensitivity, polyps >= 6 mm: %u/%u = %.1f %%\n",
              largeFound,
              large,
              large > 0 ? 100.0 * largeFound / large : 0.0);
  for (const auto & s : shapeTotal)
  {
    std::printf("    %s: %u/%u\n", s.first.c_str(), shapeFound[s.first], s.second);
  }
  std::printf("  all polyps: %u/%u = %.1f %%\n", allFound, all, all > 0 ? 100.0 * allFound / all : 0.0);
  std::printf("  false candidates: %u in %u scans = %.1f per scan\n",
              falseTotal,
              scans,
              scans > 0 ? static_cast<double>(falseTotal) / scans : 0.0);
  for (const auto & f : falseNear)
  {
    std::printf("    at %s: %u\n", f.first.c_str(), f.second);
  }
  return 0;
}
