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
using ImageType = itk::Image<float, 3>;

double
Distance(const std::array<double, 3> & a, const std::array<double, 3> & b)
{
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

/** The counts over the scans. */
struct Tally
{
  unsigned int                        Large = 0, LargeFound = 0, All = 0, AllFound = 0;
  unsigned int                        FalseTotal = 0, Scans = 0, FailedScans = 0;
  std::map<std::string, unsigned int> FalseNear; // what the false candidates lie on
  std::map<std::string, unsigned int> ShapeTotal, ShapeFound;
};

void
PrintConditions(long seed, const loc::ColonPhantomConditions & c)
{
  std::printf("seed %2ld: %s, %s %s %s-first, %u x %u x %u of %.2f x %.2f x %.2f mm (slice %.2f mm), %s kernel "
              "FWHM %.2f mm, %s noise %.0f HU, lumen %.0f mm%s%s%s\n",
              seed,
              c.Stratum.c_str(),
              loc::PhantomPlaneName(c.Plane),
              c.Prone ? "prone" : "supine",
              c.FeetFirst ? "feet" : "head",
              c.Size[0],
              c.Size[1],
              c.Size[2],
              c.Spacing[0],
              c.Spacing[1],
              c.Spacing[2],
              c.SliceThickness,
              loc::PhantomKernelName(c.Kernel),
              c.PsfFwhm,
              loc::PhantomNoiseKindName(c.NoiseKind),
              c.NoiseHU,
              c.LumenRadius,
              c.NarrowingRadius > 0.0 ? ", collapsed stretch" : "",
              c.FluidDepth > 0.0 ? ", tagged fluid" : "",
              c.RectalTubeOpen ? ", open rectal tube" : "");
}

/** What a false candidate lies on: the nearest mimic within its reach, else the wall or a fold. */
std::string
FalseCandidateSite(const std::array<double, 3> & centre, const loc::ColonPhantomModel & model)
{
  for (const auto & m : model.GetMimics())
  {
    const double reach = m.Kind == loc::MimicKind::RectalTube ? 15.0 : std::max(m.Diameter, 5.0);
    if (Distance(centre, m.Centre) <= reach ||
        (m.Kind == loc::MimicKind::RectalTube && Distance(centre, m.End) <= reach))
    {
      return loc::MimicKindName(m.Kind);
    }
  }
  return "wall/fold";
}

/** Matches one scan's candidates to its polyps (printing those missed) and counts them into `tally`; prints the
 * scan's line. */
void
CountScan(long                                     seed,
          const loc::ColonPhantomModel &           model,
          const std::vector<loc::PolypCandidate> & candidates,
          unsigned long                            bandVoxels,
          double                                   phantomSeconds,
          double                                   detectSeconds,
          Tally &                                  tally)
{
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
    ++tally.All;
    foundAny += hit ? 1 : 0;
    if (polyp.Diameter >= 6.0)
    {
      ++counted;
      found += hit ? 1 : 0;
      const std::string shape = loc::PolypShapeName(polyp.Shape);
      ++tally.ShapeTotal[shape];
      tally.ShapeFound[shape] += hit ? 1 : 0;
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
    if (!matched[c])
    {
      ++falseHere;
      ++tally.FalseNear[FalseCandidateSite(candidates[c].Center, model)];
    }
  }
  tally.Large += counted;
  tally.LargeFound += found;
  tally.AllFound += foundAny;
  tally.FalseTotal += falseHere;
  ++tally.Scans;
  std::printf("seed %2ld: %zu candidates, polyps >= 6 mm found %u/%u, all polyps %u/%zu, false %u, band %lu "
              "voxels (phantom %.1f s, lumen + candidates %.1f s)\n",
              seed,
              candidates.size(),
              found,
              counted,
              foundAny,
              model.GetPolyps().size(),
              falseHere,
              bandVoxels,
              phantomSeconds,
              detectSeconds);
  std::fflush(stdout);
}

/** One scan: the phantom, its lumen and candidates, counted into `tally` (a scan without a lumen: its polyps
 * missed). */
void
EvaluateSeed(long seed, const std::string & stratum, Tally & tally)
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
    PrintConditions(seed, *c);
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
      ++tally.All;
      tally.Large += polyp.Diameter >= 6.0 ? 1 : 0;
      tally.ShapeTotal[loc::PolypShapeName(polyp.Shape)] += polyp.Diameter >= 6.0 ? 1 : 0;
    }
    ++tally.Scans;
    ++tally.FailedScans;
    return;
  }
  const auto done = std::chrono::steady_clock::now();
  CountScan(seed,
            model,
            detector->GetCandidates(),
            static_cast<unsigned long>(detector->GetNumberOfBandVoxels()),
            std::chrono::duration<double>(made - start).count(),
            std::chrono::duration<double>(done - made).count(),
            tally);
}

void
PrintTotals(long first, long last, const std::string & stratum, Tally & t)
{
  std::printf("\nseeds %ld-%ld%s%s, default settings:\n",
              first,
              last,
              stratum.empty() ? "" : ", randomized stratum ",
              stratum.c_str());
  if (t.FailedScans > 0)
  {
    std::printf("  scans without candidates (no lumen found): %u\n", t.FailedScans);
  }
  std::printf("  by-polyp sensitivity, polyps >= 6 mm: %u/%u = %.1f %%\n",
              t.LargeFound,
              t.Large,
              t.Large > 0 ? 100.0 * t.LargeFound / t.Large : 0.0);
  for (const auto & s : t.ShapeTotal)
  {
    std::printf("    %s: %u/%u\n", s.first.c_str(), t.ShapeFound[s.first], s.second);
  }
  std::printf("  all polyps: %u/%u = %.1f %%\n", t.AllFound, t.All, t.All > 0 ? 100.0 * t.AllFound / t.All : 0.0);
  std::printf("  false candidates: %u in %u scans = %.1f per scan\n",
              t.FalseTotal,
              t.Scans,
              t.Scans > 0 ? static_cast<double>(t.FalseTotal) / t.Scans : 0.0);
  for (const auto & f : t.FalseNear)
  {
    std::printf("    at %s: %u\n", f.first.c_str(), f.second);
  }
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
  Tally tally;
  try
  {
    for (long seed = first; seed <= last; ++seed)
    {
      EvaluateSeed(seed, stratum, tally);
    }
  }
  catch (const itk::ExceptionObject & e)
  {
    std::cerr << "itkCandidateEvaluation: " << e.GetDescription() << std::endl;
    return 1;
  }
  PrintTotals(first, last, stratum, tally);
  return 0;
}
