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
// The noise of the randomized phantom family: white, or white noise filtered to a CT noise power spectrum
// NPS(f) = f exp(-f^2 / (2 fp^2)) in-plane (the ramp filter times an apodisation window; peak at fp) and
// correlated along z by the slice profile.  Every voxel's white noise is a hash of the seed and its index and
// the filters are fixed sums, so the result does not depend on the number of threads.
#include "itkColonPhantomGeometry.h"
#include "itkMultiThreaderBase.h"

#include <algorithm>
#include <cmath>

namespace itk {
namespace LinesOfCurvature {
inline namespace PhantomGenerator {
namespace PhantomGeometry {

PhantomNoiseFilter
DesignPhantomNoise(const ColonPhantomConditions & c, double sliceSigma)
{
  PhantomNoiseFilter noise;
  if (c.NoiseKind == PhantomNoiseKind::CTLike)
  {
    // The ideal kernel (the square root of the spectrum) sampled on the pixel grid by a 64-point inverse DFT,
    // cut to a disc of radius R pixels and made to sum to zero again (the ramp passes no zero frequency; the
    // cut tail carried that balance).  R is the smallest (3..8) whose spectrum still peaks within 10 % of fp.
    constexpr int       N = 64, RMax = 8;
    const int           width = 2 * RMax + 1;
    std::vector<double> cosine(N);
    for (int k = 0; k < N; ++k)
    {
      cosine[static_cast<std::size_t>(k)] = std::cos(2.0 * Pi * k / N);
    }
    const auto          phase = [](int k) { return static_cast<std::size_t>(((k % N) + N) % N); };
    std::vector<double> full(static_cast<std::size_t>(width * width), 0.0);
    for (int v = -N / 2; v < N / 2; ++v)
    {
      for (int u = -N / 2; u < N / 2; ++u)
      {
        const double fx = u / (N * c.Spacing[0]), fy = v / (N * c.Spacing[1]);
        const double f = std::sqrt(fx * fx + fy * fy);
        const double h = std::sqrt(f) * std::exp(-f * f / (4.0 * c.NoisePeak * c.NoisePeak)) / (N * N);
        for (int n = -RMax; n <= RMax; ++n)
        {
          for (int m = -RMax; m <= RMax; ++m)
          {
            full[static_cast<std::size_t>((n + RMax) * width + m + RMax)] += h * cosine[phase(u * m + v * n)];
          }
        }
      }
    }
    const auto cut = [&](int r) {
      std::vector<double> kernel;
      double              sum = 0.0, inside = 0.0;
      for (int n = -r; n <= r; ++n)
      {
        for (int m = -r; m <= r; ++m)
        {
          const bool disc = m * m + n * n <= r * r;
          kernel.push_back(disc ? full[static_cast<std::size_t>((n + RMax) * width + m + RMax)] : 0.0);
          sum += kernel.back();
          inside += disc ? 1.0 : 0.0;
        }
      }
      std::size_t k = 0;
      for (int n = -r; n <= r; ++n)
      {
        for (int m = -r; m <= r; ++m, ++k)
        {
          kernel[k] -= m * m + n * n <= r * r ? sum / inside : 0.0;
        }
      }
      return kernel;
    };
    // Where the power of a kernel's transfer function peaks along fx (fy = 0).
    const auto peakOf = [&](const std::vector<double> & kernel, int r) {
      double best = -1.0, where = 0.0;
      for (int u = 1; u < N / 2; ++u)
      {
        double      re = 0.0;
        std::size_t k = 0;
        for (int n = -r; n <= r; ++n)
        {
          for (int m = -r; m <= r; ++m, ++k)
          {
            re += kernel[k] * cosine[phase(u * m)];
          }
        }
        if (re * re > best)
        {
          best = re * re;
          where = u / (N * c.Spacing[0]);
        }
      }
      return where;
    };
    noise.RadiusXY = RMax;
    for (int r = 3; r < RMax; ++r)
    {
      if (std::abs(peakOf(cut(r), r) - c.NoisePeak) <= 0.1 * c.NoisePeak + 1.0 / (N * c.Spacing[0]))
      {
        noise.RadiusXY = r;
        break;
      }
    }
    noise.KernelXY = cut(noise.RadiusXY);
    double sum2 = 0.0;
    for (const double w : noise.KernelXY)
    {
      sum2 += w * w;
    }
    for (auto & w : noise.KernelXY)
    {
      w /= std::sqrt(sum2);
    }
    // Along z: neighbouring slices share the slice profile, correlation exp(-dz^2 / (4 s_z^2)); a sampled
    // Gaussian has it when it spans a slice or more, three taps [a, 1, a] match the nearest lag otherwise.
    const double sk = sliceSigma / c.Spacing[2]; // slice profile in slices
    const double r1 = std::exp(-0.25 / (sk * sk));
    if (sk < 0.8 && r1 > 0.01)
    {
      const double a = (1.0 - std::sqrt(1.0 - 2.0 * r1 * r1)) / (2.0 * r1);
      const double norm = std::sqrt(1.0 + 2.0 * a * a);
      noise.KernelZ = { a / norm, 1.0 / norm, a / norm };
    }
    else if (sk >= 0.8)
    {
      const int rz = static_cast<int>(std::ceil(3.0 * sk));
      noise.KernelZ.clear();
      double s2 = 0.0;
      for (int m = -rz; m <= rz; ++m)
      {
        noise.KernelZ.push_back(std::exp(-0.5 * m * m / (sk * sk)));
        s2 += noise.KernelZ.back() * noise.KernelZ.back();
      }
      for (auto & w : noise.KernelZ)
      {
        w /= std::sqrt(s2);
      }
    }
  }
  return noise;
}

void
AddPhantomNoise(const PhantomNoiseFilter &     noise,
                const ColonPhantomConditions & c,
                std::uint64_t                  seed,
                float *                        volume,
                unsigned int                   workUnits)
{
  const long   nx = c.Size[0], ny = c.Size[1], nz = c.Size[2];
  const double sigma = c.NoiseHU;
  auto         threader = MultiThreaderBase::New();
  threader->SetNumberOfWorkUnits(std::max(1u, workUnits));
  const long r = noise.RadiusXY;
  const long rz = static_cast<long>(noise.KernelZ.size() / 2);
  if (r == 0 && rz == 0)
  {
    threader->ParallelizeArray(
      0,
      static_cast<SizeValueType>(nz),
      [&](SizeValueType k) {
        float * slice = volume + static_cast<std::size_t>(k) * nx * ny;
        for (long j = 0; j < ny; ++j)
        {
          for (long i = 0; i < nx; ++i)
          {
            float & out = slice[j * nx + i];
            out = static_cast<float>(
              std::round(out + sigma * NormalFromHash(VoxelHash(seed, i, j, static_cast<std::int64_t>(k)))));
          }
        }
      },
      nullptr);
    return;
  }
  // In-plane filtered noise of every slice the z kernel reaches (slices -rz .. nz - 1 + rz), then along z.
  const long         slices = nz + 2 * rz;
  std::vector<float> filtered(static_cast<std::size_t>(slices) * nx * ny);
  const long         px = nx + 2 * r, py = ny + 2 * r, width = 2 * r + 1;
  threader->ParallelizeArray(
    0,
    static_cast<SizeValueType>(slices),
    [&](SizeValueType s) {
      const long          k = static_cast<long>(s) - rz;
      std::vector<double> white(static_cast<std::size_t>(px * py));
      for (long j = 0; j < py; ++j)
      {
        for (long i = 0; i < px; ++i)
        {
          white[static_cast<std::size_t>(j * px + i)] = NormalFromHash(VoxelHash(seed, i - r, j - r, k));
        }
      }
      std::vector<double> row(static_cast<std::size_t>(nx));
      float *             out = filtered.data() + static_cast<std::size_t>(s) * nx * ny;
      for (long j = 0; j < ny; ++j)
      {
        std::fill(row.begin(), row.end(), 0.0);
        for (long n = 0; n < width; ++n)
        {
          const double * line = white.data() + (j + n) * px;
          for (long m = 0; m < width; ++m)
          {
            const double w = noise.KernelXY[static_cast<std::size_t>(n * width + m)];
            if (w == 0.0)
            {
              continue; // the corners outside the kernel's disc
            }
            const double * in = line + m;
            for (long i = 0; i < nx; ++i)
            {
              row[static_cast<std::size_t>(i)] += w * in[i];
            }
          }
        }
        for (long i = 0; i < nx; ++i)
        {
          out[j * nx + i] = static_cast<float>(row[static_cast<std::size_t>(i)]);
        }
      }
    },
    nullptr);
  threader->ParallelizeArray(
    0,
    static_cast<SizeValueType>(nz),
    [&](SizeValueType k) {
      float * slice = volume + static_cast<std::size_t>(k) * nx * ny;
      for (long n = 0; n < nx * ny; ++n)
      {
        double sum = 0.0;
        for (long m = 0; m <= 2 * rz; ++m)
        {
          sum += noise.KernelZ[static_cast<std::size_t>(m)] * filtered[(static_cast<std::size_t>(k) + m) * nx * ny + n];
        }
        slice[n] = static_cast<float>(std::round(slice[n] + sigma * sum));
      }
    },
    nullptr);
}

} // namespace PhantomGeometry
} // end namespace PhantomGenerator
} // end namespace LinesOfCurvature
} // end namespace itk
