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
#include "itkGaussianDerivativeField.h"
#include "itkMacro.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace itk {
namespace LinesOfCurvature {
inline namespace IsoSurface {

double
VolumeGeometry::VoxelDiagonal() const
{
  return std::sqrt(Spacing[0] * Spacing[0] + Spacing[1] * Spacing[1] + Spacing[2] * Spacing[2]);
}

std::array<double, 3>
VolumeGeometry::IndexToPoint(const std::array<double, 3> & index) const
{
  std::array<double, 3> p{};
  for (unsigned int r = 0; r < 3; ++r)
  {
    double s = Origin[r];
    for (unsigned int c = 0; c < 3; ++c)
    {
      s += Direction[3 * r + c] * Spacing[c] * index[c];
    }
    p[r] = s;
  }
  return p;
}

std::array<double, 3>
VolumeGeometry::PointToIndex(const std::array<double, 3> & point) const
{
  // The direction matrix is orthonormal: its inverse is its transpose.
  std::array<double, 3> index{};
  for (unsigned int c = 0; c < 3; ++c)
  {
    double s = 0.0;
    for (unsigned int r = 0; r < 3; ++r)
    {
      s += Direction[3 * r + c] * (point[r] - Origin[r]);
    }
    index[c] = s / Spacing[c];
  }
  return index;
}

namespace {
constexpr unsigned int B = GaussianDerivativeField::BlockSize;
constexpr unsigned int BlockVoxels = B * B * B;

long
Clamp(long i, std::size_t n)
{
  return i < 0 ? 0 : (i >= static_cast<long>(n) ? static_cast<long>(n) - 1 : i);
}

/** Moment-normalised sampled Gaussian kernels of orders 0, 1, 2 for one axis (taps -r..r). */
void
MakeKernels(double                sigma,
            double                spacing,
            int                   radius,
            std::vector<double> & g0,
            std::vector<double> & g1,
            std::vector<double> & g2)
{
  const int n = 2 * radius + 1;
  g0.assign(n, 0.0);
  g1.assign(n, 0.0);
  g2.assign(n, 0.0);
  const double s2 = sigma * sigma;
  for (int j = -radius; j <= radius; ++j)
  {
    const double x = j * spacing;
    const double g = std::exp(-0.5 * x * x / s2);
    g0[j + radius] = g;
    // Output(x_i) = sum_j w[j] f(x_{i+j}): the derivative of G(x_i - x) in x_i at offset x is -G'(x).
    g1[j + radius] = x / s2 * g;
    g2[j + radius] = (x * x / (s2 * s2) - 1.0 / s2) * g;
  }
  double sum0 = 0.0;
  for (double w : g0)
  {
    sum0 += w;
  }
  for (double & w : g0)
  {
    w /= sum0;
  }
  // First order: exact on f = x.
  double m1 = 0.0;
  for (int j = -radius; j <= radius; ++j)
  {
    m1 += g1[j + radius] * j * spacing;
  }
  for (double & w : g1)
  {
    w /= m1;
  }
  // Second order: zero on constants, exact on f = x^2 / 2.
  double sum2 = 0.0;
  for (double w : g2)
  {
    sum2 += w;
  }
  for (int j = 0; j < n; ++j)
  {
    g2[j] -= sum2 * g0[j];
  }
  double m2 = 0.0;
  for (int j = -radius; j <= radius; ++j)
  {
    const double x = j * spacing;
    m2 += g2[j + radius] * 0.5 * x * x;
  }
  for (double & w : g2)
  {
    w /= m2;
  }
}
} // namespace

GaussianDerivativeField::GaussianDerivativeField(const float * voxels, const VolumeGeometry & geometry, double sigma)
    : m_Voxels(voxels)
    , m_Geometry(geometry)
    , m_Sigma(sigma)
{
  if (voxels == nullptr || geometry.NumberOfVoxels() == 0)
  {
    itkGenericExceptionMacro(<< "GaussianDerivativeField: empty volume");
  }
  if (!(sigma > 0.0) || !std::isfinite(sigma))
  {
    itkGenericExceptionMacro(<< "GaussianDerivativeField: sigma must be > 0 mm, got " << sigma);
  }
  for (unsigned int a = 0; a < 3; ++a)
  {
    if (!(geometry.Spacing[a] > 0.0))
    {
      itkGenericExceptionMacro(<< "GaussianDerivativeField: spacing must be > 0 mm on every axis");
    }
    m_Radius[a] = std::max(1, static_cast<int>(std::ceil(4.0 * sigma / geometry.Spacing[a])));
    MakeKernels(sigma, geometry.Spacing[a], m_Radius[a], m_Kernel[0][a], m_Kernel[1][a], m_Kernel[2][a]);
    m_NumberOfBlocks[a] = (geometry.Size[a] + B - 1) / B;
  }
  m_Blocks = std::vector<std::atomic<float *>>(m_NumberOfBlocks[0] * m_NumberOfBlocks[1] * m_NumberOfBlocks[2]);
  m_CoefficientBlocks = std::vector<std::atomic<float *>>(m_Blocks.size());
  for (auto & b : m_Blocks)
  {
    b.store(nullptr, std::memory_order_relaxed);
  }
  for (auto & b : m_CoefficientBlocks)
  {
    b.store(nullptr, std::memory_order_relaxed);
  }
}

GaussianDerivativeField::~GaussianDerivativeField()
{
  for (auto & b : m_Blocks)
  {
    delete[] b.load();
  }
  for (auto & b : m_CoefficientBlocks)
  {
    delete[] b.load();
  }
}

float
GaussianDerivativeField::RawValue(long i, long j, long k) const
{
  const auto & n = m_Geometry.Size;
  return m_Voxels[(static_cast<std::size_t>(Clamp(k, n[2])) * n[1] + static_cast<std::size_t>(Clamp(j, n[1]))) * n[0] +
                  static_cast<std::size_t>(Clamp(i, n[0]))];
}

void
GaussianDerivativeField::ComputeBlock(std::size_t bi, std::size_t bj, std::size_t bk, float * out) const
{
  const auto & n = m_Geometry.Size;
  const long   x0 = static_cast<long>(bi * B);
  const long   y0 = static_cast<long>(bj * B);
  const long   z0 = static_cast<long>(bk * B);
  const int    rx = m_Radius[0];
  const int    ry = m_Radius[1];
  const int    rz = m_Radius[2];
  const long   ny = B + 2 * ry; // padded rows
  const long   nz = B + 2 * rz; // padded planes

  // Pass 1, along i: orders 0..2 on every padded (j, k) row, for the block's i range.
  std::vector<double> p1(3 * static_cast<std::size_t>(nz * ny) * B);
  auto                P1 = [&](int order, long z, long y, long x) -> double & {
    return p1[((static_cast<std::size_t>(order) * nz + z) * ny + y) * B + x];
  };
  std::vector<double> row(B + 2 * rx);
  for (long z = 0; z < nz; ++z)
  {
    const std::size_t kk = static_cast<std::size_t>(Clamp(z0 + z - rz, n[2]));
    for (long y = 0; y < ny; ++y)
    {
      const std::size_t jj = static_cast<std::size_t>(Clamp(y0 + y - ry, n[1]));
      const float *     line = m_Voxels + (kk * n[1] + jj) * n[0];
      for (long x = 0; x < static_cast<long>(row.size()); ++x)
      {
        row[x] = line[Clamp(x0 + x - rx, n[0])];
      }
      for (int order = 0; order < 3; ++order)
      {
        const std::vector<double> & w = m_Kernel[order][0];
        for (unsigned int x = 0; x < B; ++x)
        {
          double s = 0.0;
          for (int t = 0; t <= 2 * rx; ++t)
          {
            s += w[t] * row[x + t];
          }
          P1(order, z, y, x) = s;
        }
      }
    }
  }

  // Pass 2, along j: the six (i-order, j-order) pairs with total order <= 2.
  static constexpr int pairs[6][2] = { { 0, 0 }, { 1, 0 }, { 0, 1 }, { 2, 0 }, { 1, 1 }, { 0, 2 } };
  std::vector<double>  p2(6 * static_cast<std::size_t>(nz) * B * B);
  auto                 P2 = [&](int pair, long z, long y, long x) -> double & {
    return p2[((static_cast<std::size_t>(pair) * nz + z) * B + y) * B + x];
  };
  for (int pr = 0; pr < 6; ++pr)
  {
    const std::vector<double> & w = m_Kernel[pairs[pr][1]][1];
    for (long z = 0; z < nz; ++z)
    {
      for (unsigned int y = 0; y < B; ++y)
      {
        for (unsigned int x = 0; x < B; ++x)
        {
          double s = 0.0;
          for (int t = 0; t <= 2 * ry; ++t)
          {
            s += w[t] * P1(pairs[pr][0], z, y + t, x);
          }
          P2(pr, z, y, x) = s;
        }
      }
    }
  }

  // Pass 3, along k: the ten channels (pair index, k-order).
  static constexpr int channels[NumberOfDerivativeChannels][2] = { { 0, 0 }, { 1, 0 }, { 2, 0 }, { 0, 1 }, { 3, 0 },
                                                                   { 4, 0 }, { 1, 1 }, { 5, 0 }, { 2, 1 }, { 0, 2 } };
  std::fill(out, out + BlockVoxels * NumberOfDerivativeChannels, 0.0f);
  for (unsigned int z = 0; z < B; ++z)
  {
    if (z0 + static_cast<long>(z) >= static_cast<long>(n[2]))
    {
      break;
    }
    for (unsigned int y = 0; y < B; ++y)
    {
      if (y0 + static_cast<long>(y) >= static_cast<long>(n[1]))
      {
        break;
      }
      for (unsigned int x = 0; x < B; ++x)
      {
        if (x0 + static_cast<long>(x) >= static_cast<long>(n[0]))
        {
          break;
        }
        float * voxel = out + ((z * B + y) * B + x) * NumberOfDerivativeChannels;
        for (unsigned int c = 0; c < NumberOfDerivativeChannels; ++c)
        {
          const std::vector<double> & w = m_Kernel[channels[c][1]][2];
          double                      s = 0.0;
          for (int t = 0; t <= 2 * rz; ++t)
          {
            s += w[t] * P2(channels[c][0], z + t, y, x);
          }
          voxel[c] = static_cast<float>(s);
        }
      }
    }
  }
}

namespace {
constexpr int BSplineRadius = 12;

/** Taps -12..12 of the inverse of the sampled cubic B-spline [1/6, 2/3, 1/6]. */
const std::vector<double> &
BSplinePrefilter()
{
  static const std::vector<double> taps = [] {
    const double        z = std::sqrt(3.0) - 2.0;
    std::vector<double> t(2 * BSplineRadius + 1);
    for (int n = -BSplineRadius; n <= BSplineRadius; ++n)
    {
      t[n + BSplineRadius] = std::sqrt(3.0) * std::pow(z, std::abs(n));
    }
    return t;
  }();
  return taps;
}

/** Atomic lazy block slot: computes with `compute` on first use. */
template <typename TCompute>
float *
LazyBlock(std::atomic<float *> & slot, std::size_t count, TCompute compute)
{
  float * block = slot.load(std::memory_order_acquire);
  if (block != nullptr)
  {
    return block;
  }
  auto fresh = std::make_unique<float[]>(count);
  compute(fresh.get());
  float * expected = nullptr;
  if (slot.compare_exchange_strong(expected, fresh.get(), std::memory_order_acq_rel))
  {
    return fresh.release();
  }
  return expected; // another thread stored the same numbers first
}
} // namespace

const float *
GaussianDerivativeField::VoxelChannels(long i, long j, long k) const
{
  const auto &      n = m_Geometry.Size;
  const std::size_t ci = static_cast<std::size_t>(Clamp(i, n[0]));
  const std::size_t cj = static_cast<std::size_t>(Clamp(j, n[1]));
  const std::size_t ck = static_cast<std::size_t>(Clamp(k, n[2]));
  const std::size_t bi = ci / B, bj = cj / B, bk = ck / B;
  float *           block = LazyBlock(m_Blocks[(bk * m_NumberOfBlocks[1] + bj) * m_NumberOfBlocks[0] + bi],
                            BlockVoxels * NumberOfDerivativeChannels,
                            [&](float * out) { ComputeBlock(bi, bj, bk, out); });
  return block + (((ck % B) * B + (cj % B)) * B + (ci % B)) * NumberOfDerivativeChannels;
}


float
GaussianDerivativeField::BSplineCoefficient(long i, long j, long k) const
{
  const auto &      n = m_Geometry.Size;
  const std::size_t ci = static_cast<std::size_t>(Clamp(i, n[0]));
  const std::size_t cj = static_cast<std::size_t>(Clamp(j, n[1]));
  const std::size_t ck = static_cast<std::size_t>(Clamp(k, n[2]));
  const std::size_t bi = ci / B, bj = cj / B, bk = ck / B;
  float *           block = LazyBlock(
    m_CoefficientBlocks[(bk * m_NumberOfBlocks[1] + bj) * m_NumberOfBlocks[0] + bi], BlockVoxels, [&](float * out) {
      // Separable prefilter over the block plus 12 voxels each side: along i, then j, then k.
      const auto & h = BSplinePrefilter();
      const long   r = BSplineRadius, p = B + 2 * r;
      const long   x0 = static_cast<long>(bi * B) - r, y0 = static_cast<long>(bj * B) - r,
                 z0 = static_cast<long>(bk * B) - r;
      std::vector<double> a(static_cast<std::size_t>(p * p) * B), b(static_cast<std::size_t>(p) * B * B);
      for (long z = 0; z < p; ++z)
        for (long y = 0; y < p; ++y)
          for (unsigned int x = 0; x < B; ++x)
          {
            double s = 0.0;
            for (long t = 0; t <= 2 * r; ++t)
              s += h[t] * RawValue(x0 + r + x - r + t, y0 + y, z0 + z);
            a[(z * p + y) * B + x] = s;
          }
      for (long z = 0; z < p; ++z)
        for (unsigned int y = 0; y < B; ++y)
          for (unsigned int x = 0; x < B; ++x)
          {
            double s = 0.0;
            for (long t = 0; t <= 2 * r; ++t)
              s += h[t] * a[(z * p + y + t) * B + x];
            b[(z * B + y) * B + x] = s;
          }
      for (unsigned int z = 0; z < B; ++z)
        for (unsigned int y = 0; y < B; ++y)
          for (unsigned int x = 0; x < B; ++x)
          {
            double s = 0.0;
            for (long t = 0; t <= 2 * r; ++t)
              s += h[t] * b[((z + t) * B + y) * B + x];
            out[(z * B + y) * B + x] = static_cast<float>(s);
          }
    });
  return block[((ck % B) * B + (cj % B)) * B + (ci % B)];
}

SurfaceDerivatives
AxisFrameToPhysical(const double * c, const std::array<double, 9> & d)
{
  // Axis-frame derivatives per mm along the image axes a_c = Direction column c.
  const double ga[3] = { c[1], c[2], c[3] };
  const double ha[3][3] = { { c[4], c[5], c[6] }, { c[5], c[7], c[8] }, { c[6], c[8], c[9] } };

  SurfaceDerivatives out;
  out.Value = c[0];
  for (unsigned int r = 0; r < 3; ++r)
  {
    out.Gradient[r] = d[3 * r] * ga[0] + d[3 * r + 1] * ga[1] + d[3 * r + 2] * ga[2];
  }
  double dh[3][3];
  for (unsigned int r = 0; r < 3; ++r)
  {
    for (unsigned int q = 0; q < 3; ++q)
    {
      dh[r][q] = d[3 * r] * ha[0][q] + d[3 * r + 1] * ha[1][q] + d[3 * r + 2] * ha[2][q];
    }
  }
  for (unsigned int r = 0; r < 3; ++r)
  {
    for (unsigned int q = r; q < 3; ++q)
    {
      out.Hessian(r, q) = dh[r][0] * d[3 * q] + dh[r][1] * d[3 * q + 1] + dh[r][2] * d[3 * q + 2];
    }
  }
  return out;
}

std::size_t
GaussianDerivativeField::GetNumberOfCachedBlocks() const
{
  std::size_t count = 0;
  for (const auto & b : m_Blocks)
  {
    count += b.load(std::memory_order_relaxed) != nullptr ? 1 : 0;
  }
  return count;
}

} // end namespace IsoSurface
} // end namespace LinesOfCurvature
} // end namespace itk
