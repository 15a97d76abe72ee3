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
// Benchmark (measures, asserts nothing): the "iso-surface" row of the paper's Table 1 (§4.3) -
// streamlines, points and time per 16 mm patch - on a CT-like sessile-polyp phantom (curved wall,
// 0.77 x 0.77 x 1.6 mm voxels, 20 HU noise).  One core: each family is traced by the plain tracer in
// this thread.  "cold" includes the Gaussian derivatives of the blocks the patch visits (a fresh
// field per run), "warm" reuses a field whose blocks are already computed.
//
//   itkStreamlineBenchmark [repetitions]
#include "itkCurvatureLineTracer.h"
#include "itkSessilePolypPhantom.h"
#include "itkVolumeGeometryFromImage.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace itk::LinesOfCurvature;
using namespace itk::LinesOfCurvatureTest;

namespace {
using Clock = std::chrono::steady_clock;

double
Milliseconds(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double, std::milli>(b - a).count();
}

/** The fastest of the repetitions: the machine is shared, so the minimum is the best estimate of the cost. */
double
Best(const std::vector<double> & v)
{
  return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
}

struct Patch
{
  std::string Name;
  Point3      Centre;
};

struct Row
{
  std::size_t Streamlines[2]{ 0, 0 };
  std::size_t Points[2]{ 0, 0 };
  std::size_t Closed[2]{ 0, 0 };
  double      ColdMs[2]{ 0, 0 };
  double      WarmMs[2]{ 0, 0 };
  double      BothColdMs{ 0 };
};

Row
Measure(const ImageType *      image,
        const VolumeGeometry & geometry,
        const Patch &          patch,
        IntegratorType         integrator,
        InterpolationMode      interpolation,
        int                    repetitions)
{
  auto p = CurvatureLineTracerParameters::Defaults(geometry.VoxelDiagonal());
  p.Integrator = integrator;
  p.PatchCenter = patch.Centre;
  p.PatchRadius = 16.0;
  p.InitialSeedSearch = 16.0;
  Row                 row;
  std::vector<double> cold[2], warm[2], both;
  for (int r = 0; r < repetitions; ++r)
  {
    // Cold: a fresh field, both families one after the other, as one core would do a patch.
    const auto                    t0 = Clock::now();
    const GaussianDerivativeField field(image->GetBufferPointer(), geometry, 2.0);
    const IsoSurfaceEvaluator     evaluator(field, interpolation);
    const CurvatureLineTracer     tracer(evaluator, p);
    const auto                    max = tracer.TraceFamily(StreamlineFamily::Maximum, { patch.Centre });
    const auto                    t1 = Clock::now();
    const auto                    min = tracer.TraceFamily(StreamlineFamily::Minimum, { patch.Centre });
    const auto                    t2 = Clock::now();
    both.push_back(Milliseconds(t0, t2));
    cold[0].push_back(Milliseconds(t0, t1));
    // Each family alone on a fresh field.
    {
      const auto                    s = Clock::now();
      const GaussianDerivativeField f2(image->GetBufferPointer(), geometry, 2.0);
      const IsoSurfaceEvaluator     e2(f2, interpolation);
      const CurvatureLineTracer     t(e2, p);
      t.TraceFamily(StreamlineFamily::Minimum, { patch.Centre });
      cold[1].push_back(Milliseconds(s, Clock::now()));
    }
    // Warm: the first field's blocks are now computed.
    for (unsigned int f = 0; f < 2; ++f)
    {
      const auto s = Clock::now();
      tracer.TraceFamily(f == 0 ? StreamlineFamily::Maximum : StreamlineFamily::Minimum, { patch.Centre });
      warm[f].push_back(Milliseconds(s, Clock::now()));
    }
    const CurvatureLineTracer::FamilyResult * results[2] = { &max, &min };
    for (unsigned int f = 0; f < 2; ++f)
    {
      row.Streamlines[f] = results[f]->Streamlines.size();
      row.Points[f] = 0;
      row.Closed[f] = 0;
      for (const auto & s : results[f]->Streamlines)
      {
        row.Points[f] += s.Points.size();
        row.Closed[f] += s.Closed ? 1 : 0;
      }
    }
  }
  for (unsigned int f = 0; f < 2; ++f)
  {
    row.ColdMs[f] = Best(cold[f]);
    row.WarmMs[f] = Best(warm[f]);
  }
  row.BothColdMs = Best(both);
  return row;
}
} // namespace

int
main(int argc, char * argv[])
{
  const int repetitions = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;

  SessilePolypPhantom phantom;
  phantom.Polyps = { SessilePolyp{ -36.0, 3.0 }, SessilePolyp{ 0.0, 4.0 }, SessilePolyp{ 36.0, 5.0 } };
  const auto           image = phantom.Render();
  const VolumeGeometry geometry = MakeVolumeGeometry(image.GetPointer());

  std::vector<Patch> patches;
  for (std::size_t i = 0; i < phantom.Polyps.size(); ++i)
  {
    Point3 c = phantom.PolypTip(i);
    c[0] += 1.0; // a candidate centre just inside the polyp's cap
    char name[64];
    std::snprintf(name, sizeof(name), "polyp r %.0f mm", phantom.Polyps[i].Radius);
    patches.push_back({ name, c });
  }
  patches.push_back({ "wall between polyps", { { phantom.TubeRadius + 0.5, 0.0, -18.0 } } });
  patches.push_back({ "wall between polyps", { { phantom.TubeRadius + 0.5, 0.0, 18.0 } } });

  std::printf("Sessile-polyp phantom: tube radius %.0f mm, %zu x %zu x %zu voxels of 0.77 x 0.77 x 1.6 mm, noise %.0f "
              "HU; sigma 2 mm, iso -650 HU, patch radius 16 mm, defaults from D = %.3f mm; best of %d runs, one "
              "core.\n\n",
              phantom.TubeRadius,
              geometry.Size[0],
              geometry.Size[1],
              geometry.Size[2],
              phantom.Noise,
              geometry.VoxelDiagonal(),
              repetitions);
  struct Setting
  {
    IntegratorType    Integrator;
    InterpolationMode Interpolation;
  };
  for (const Setting setting : { Setting{ IntegratorType::Euler, InterpolationMode::Linear },
                                 Setting{ IntegratorType::RungeKutta4, InterpolationMode::Cubic } })
  {
    std::printf("%s + %s\n\n", IntegratorTypeName(setting.Integrator), InterpolationModeName(setting.Interpolation));
    std::printf("| patch | family | streamlines | points | closed | ms cold | ms warm |\n");
    std::printf("| --- | --- | --- | --- | --- | --- | --- |\n");
    double sumLines = 0, sumPoints = 0, sumBoth = 0, sumWarm = 0;
    for (const auto & patch : patches)
    {
      const Row row =
        Measure(image.GetPointer(), geometry, patch, setting.Integrator, setting.Interpolation, repetitions);
      for (unsigned int f = 0; f < 2; ++f)
      {
        std::printf("| %s | %s | %zu | %zu | %zu | %.1f | %.1f |\n",
                    patch.Name.c_str(),
                    f == 0 ? "max" : "min",
                    row.Streamlines[f],
                    row.Points[f],
                    row.Closed[f],
                    row.ColdMs[f],
                    row.WarmMs[f]);
      }
      std::printf("| %s | both | %zu | %zu | %zu | %.1f | %.1f |\n",
                  patch.Name.c_str(),
                  row.Streamlines[0] + row.Streamlines[1],
                  row.Points[0] + row.Points[1],
                  row.Closed[0] + row.Closed[1],
                  row.BothColdMs,
                  row.WarmMs[0] + row.WarmMs[1]);
      sumLines += row.Streamlines[0] + row.Streamlines[1];
      sumPoints += row.Points[0] + row.Points[1];
      sumBoth += row.BothColdMs;
      sumWarm += row.WarmMs[0] + row.WarmMs[1];
    }
    const double n = static_cast<double>(patches.size());
    std::printf("| **mean per patch** | both | %.1f | %.0f | | %.1f | %.1f |\n\n",
                sumLines / n,
                sumPoints / n,
                sumBoth / n,
                sumWarm / n);
  }
  // All patches at once through TracePatches (work items per patch and family, one shared field).
  std::vector<Point3> centres;
  for (const auto & patch : patches)
  {
    centres.push_back(patch.Centre);
  }
  for (const unsigned int workUnits : { 1u, 2u })
  {
    std::vector<double> times;
    std::size_t         lines = 0;
    for (int r = 0; r < repetitions; ++r)
    {
      auto threader = itk::MultiThreaderBase::New();
      threader->SetNumberOfWorkUnits(workUnits);
      const auto                    t0 = Clock::now();
      const GaussianDerivativeField field(image->GetBufferPointer(), geometry, 2.0);
      const IsoSurfaceEvaluator     evaluator(field, InterpolationMode::Linear);
      const auto                    results = TracePatches(evaluator,
                                        CurvatureLineTracerParameters::Defaults(geometry.VoxelDiagonal()),
                                        centres,
                                        16.0,
                                        { StreamlineFamily::Maximum, StreamlineFamily::Minimum },
                                        threader);
      times.push_back(Milliseconds(t0, Clock::now()));
      lines = 0;
      for (const auto & patch : results)
      {
        for (const auto & family : patch)
        {
          lines += family.Streamlines.size();
        }
      }
    }
    std::printf("TracePatches, euler + linear, %zu patches x 2 families, %u work unit(s): %.1f ms in all (cold), "
                "%zu streamlines\n",
                centres.size(),
                workUnits,
                Best(times),
                lines);
  }
  std::printf("\nPaper, Table 1 (iso-surface, 2.6 GHz Pentium 4): 41.2 streamlines, 1072 points, 3.78 s per patch.\n");
  return 0;
}
