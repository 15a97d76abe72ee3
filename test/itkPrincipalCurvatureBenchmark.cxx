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
// Benchmark of per-voxel iso-surface curvature on a CT-like volume (not a test: it measures).
//   (a) the composite a user would write by hand: full-volume ITK gradient + Hessian, then per voxel the
//       Hessian projected on the tangent plane and a 3 x 3 symmetric eigen-analysis;
//   (b) PrincipalCurvatureImageFilter on the full volume;
//   (c) PrincipalCurvatureImageFilter in narrow-band mode at the air / tissue iso-value.
// Each runs in a child process so that its peak memory (max RSS) is its own; the parent prints the table.
//
// usage: itkPrincipalCurvatureBenchmark [nx ny nz] [threads]   (default 256 256 200, all cores)
#include "itkPrincipalCurvatureImageFilter.h"
#include "itkGradientRecursiveGaussianImageFilter.h"
#include "itkHessianRecursiveGaussianImageFilter.h"
#include "itkSymmetricEigenAnalysis.h"
#include "itkMultiThreaderBase.h"
#include "itkAnalyticVolumes.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {
using ImageType = itk::Image<float, 3>;

/** A CT-like volume: an air-filled tube (colon, radius 25 mm) winding through soft tissue inside a body
 * ellipse surrounded by air, partial-volume edges, 20 HU noise; 0.77 x 0.77 x 1.6 mm voxels. */
ImageType::Pointer
MakeVolume(unsigned int nx, unsigned int ny, unsigned int nz)
{
  auto image = ImageType::New();
  image->SetRegions(ImageType::RegionType(ImageType::SizeType{ { nx, ny, nz } }));
  ImageType::SpacingType spacing;
  spacing[0] = spacing[1] = 0.77;
  spacing[2] = 1.6;
  image->SetSpacing(spacing);
  image->Allocate();
  const double                           cx = 0.5 * nx * 0.77, cy = 0.5 * ny * 0.77;
  itk::LinesOfCurvatureTest::NormalNoise noise(3);
  float *                                v = image->GetBufferPointer();
  for (unsigned int k = 0; k < nz; ++k)
  {
    const double z = k * 1.6;
    // Centre of the tube drifts on a circle as z grows.
    const double tx = cx + 0.2 * cx * std::cos(z / 60.0), ty = cy + 0.2 * cy * std::sin(z / 45.0);
    for (unsigned int j = 0; j < ny; ++j)
    {
      for (unsigned int i = 0; i < nx; ++i)
      {
        const double x = i * 0.77, y = j * 0.77;
        const double body = std::hypot((x - cx) / (0.45 * nx * 0.77), (y - cy) / (0.40 * ny * 0.77)) - 1.0;
        const double tube = std::hypot(x - tx, y - ty) - 25.0;
        const double inBody = 0.5 * std::erfc(body * 80.0 / std::sqrt(2.0));     // ~1 mm edge
        const double inTissue = 0.5 * std::erfc(-tube / (std::sqrt(2.0) * 0.8)); // 0 in the lumen
        const double hu = -1000.0 + inBody * (1040.0 * inTissue);
        *v++ = static_cast<float>(hu + 20.0 * noise.Next());
      }
    }
  }
  return image;
}

double
Seconds(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/** (a): what a user writes with ITK's own filters and a 3 x 3 eigen-analysis per voxel. */
void
HandComposite(const ImageType * input, unsigned int threads)
{
  using GradientFilter = itk::GradientRecursiveGaussianImageFilter<ImageType>;
  using HessianFilter = itk::HessianRecursiveGaussianImageFilter<ImageType>;
  auto gradient = GradientFilter::New();
  gradient->SetInput(input);
  gradient->SetSigma(2.0);
  gradient->SetNumberOfWorkUnits(threads);
  gradient->Update();
  auto hessian = HessianFilter::New();
  hessian->SetInput(input);
  hessian->SetSigma(2.0);
  hessian->SetNumberOfWorkUnits(threads);
  hessian->Update();
  using CurvatureImage = itk::Image<itk::Vector<float, 2>, 3>;
  auto out = CurvatureImage::New();
  out->SetRegions(input->GetBufferedRegion());
  out->Allocate();
  const auto * g = gradient->GetOutput()->GetBufferPointer();
  const auto * h = hessian->GetOutput()->GetBufferPointer();
  auto *       o = out->GetBufferPointer();
  const auto   n = input->GetBufferedRegion().GetNumberOfPixels();
  auto         mt = itk::MultiThreaderBase::New();
  mt->SetNumberOfWorkUnits(threads);
  mt->ParallelizeArray(
    0,
    n,
    [&](itk::SizeValueType p) {
      using Matrix = itk::Matrix<double, 3, 3>;
      const double gm = g[p].GetNorm();
      if (gm < 1e-6)
      {
        o[p].Fill(0.0f);
        return;
      }
      itk::Vector<double, 3> nrm;
      for (unsigned int a = 0; a < 3; ++a)
        nrm[a] = g[p][a] / gm;
      Matrix P, H, PHP;
      for (unsigned int r = 0; r < 3; ++r)
        for (unsigned int c = 0; c < 3; ++c)
        {
          P(r, c) = (r == c ? 1.0 : 0.0) - nrm[r] * nrm[c];
          H(r, c) = h[p](r, c);
        }
      PHP = P * H * P;
      itk::SymmetricEigenAnalysis<Matrix, itk::FixedArray<double, 3>, Matrix> eigen(3);
      itk::FixedArray<double, 3>                                              values;
      Matrix                                                                  vectors;
      eigen.ComputeEigenValuesAndVectors(PHP, values, vectors);
      // Drop the eigenvalue whose eigenvector is the normal; the other two are the tangent ones.
      unsigned int normal = 0;
      double       best = 0.0;
      for (unsigned int e = 0; e < 3; ++e)
      {
        double d = 0.0;
        for (unsigned int a = 0; a < 3; ++a)
          d += vectors(e, a) * nrm[a];
        if (std::abs(d) > best)
        {
          best = std::abs(d);
          normal = e;
        }
      }
      double       k[2];
      unsigned int m = 0;
      for (unsigned int e = 0; e < 3; ++e)
        if (e != normal)
          k[m++] = -values[e] / gm;
      o[p][0] = static_cast<float>(std::max(k[0], k[1]));
      o[p][1] = static_cast<float>(std::min(k[0], k[1]));
    },
    nullptr);
}

void
Filter(const ImageType * input, unsigned int threads, bool narrow, itk::SizeValueType & computed)
{
  auto filter = itk::PrincipalCurvatureImageFilter<ImageType>::New();
  filter->SetInput(input);
  filter->SetSigma(2.0);
  filter->SetUseNarrowBand(narrow);
  filter->SetIsoValue(-650.0);
  filter->SetNumberOfWorkUnits(threads);
  filter->Update();
  computed = filter->GetNumberOfComputedVoxels();
}
} // namespace

int
main(int argc, char * argv[])
{
  unsigned int nx = 256, ny = 256, nz = 200;
  if (argc >= 4)
  {
    nx = static_cast<unsigned int>(std::atoi(argv[1]));
    ny = static_cast<unsigned int>(std::atoi(argv[2]));
    nz = static_cast<unsigned int>(std::atoi(argv[3]));
  }
  unsigned int threads = argc >= 5 ? static_cast<unsigned int>(std::atoi(argv[4]))
                                   : itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads();
  if (nx < 16 || ny < 16 || nz < 16 || threads < 1)
  {
    std::fprintf(stderr, "usage: %s [nx ny nz] [threads]  (each size >= 16)\n", argv[0]);
    return 2;
  }
  auto start = std::chrono::steady_clock::now();
  auto volume = MakeVolume(nx, ny, nz);
  std::printf("CT-like volume %u x %u x %u (0.77 x 0.77 x 1.6 mm, %.1f M voxels) made in %.2f s; sigma 2 mm; %u "
              "threads\n",
              nx,
              ny,
              nz,
              volume->GetBufferedRegion().GetNumberOfPixels() / 1e6,
              Seconds(start),
              threads);
  std::printf("%-52s %10s %14s %16s\n", "method", "time (s)", "peak RSS (MB)", "voxels computed");
  const char * names[3] = { "(a) hand composite: ITK gradient + Hessian + eigen",
                            "(b) PrincipalCurvatureImageFilter, full volume",
                            "(c) PrincipalCurvatureImageFilter, narrow band" };
  double       times[3] = { 0, 0, 0 };
  for (int mode = 0; mode < 3; ++mode)
  {
    int fds[2];
    if (pipe(fds) != 0)
    {
      return 1;
    }
    const pid_t child = fork();
    if (child == 0)
    {
      close(fds[0]);
      const auto         t0 = std::chrono::steady_clock::now();
      itk::SizeValueType computed = volume->GetBufferedRegion().GetNumberOfPixels();
      if (mode == 0)
        HandComposite(volume, threads);
      else
        Filter(volume, threads, mode == 2, computed);
      const double result[2] = { Seconds(t0), static_cast<double>(computed) };
      if (write(fds[1], result, sizeof(result)) != sizeof(result))
        _exit(1);
      _exit(0);
    }
    close(fds[1]);
    double        result[2] = { 0, 0 };
    const ssize_t got = read(fds[0], result, sizeof(result));
    close(fds[0]);
    int           status = 0;
    struct rusage usage;
    wait4(child, &status, 0, &usage);
    if (got != sizeof(result) || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    {
      std::fprintf(stderr, "%s: failed\n", names[mode]);
      return 1;
    }
    times[mode] = result[0];
    std::printf("%-52s %10.2f %14.0f %16.0f\n", names[mode], result[0], usage.ru_maxrss / 1024.0, result[1]);
  }
  std::printf("speed-up over (a): (b) %.2fx, (c) %.2fx\n", times[0] / times[1], times[0] / times[2]);
  return 0;
}
