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
#include "itkNarrowBandVoxels.h"
#include "itkGaussianDerivativeField.h"
#include "itkMultiThreaderBase.h"
#include "itkProcessObject.h"

#include <algorithm>

namespace itk {
namespace LinesOfCurvature {
inline namespace IsoSurface {

std::vector<unsigned char>
IsoCrossingBand(const float * voxels, const std::array<std::size_t, 3> & size, double isoValue, unsigned int radius)
{
  const std::size_t          nx = size[0], ny = size[1], nz = size[2];
  std::vector<unsigned char> band(nx * ny * nz, 0);
  const std::size_t          stride[3] = { 1, nx, nx * ny };
  // A voxel is in the band when a face neighbour lies on the other side of the iso-value; each voxel decides for
  // itself, so the slices are shared out over the threads.
  MultiThreaderBase::New()->ParallelizeArray(
    0,
    static_cast<SizeValueType>(nz),
    [&](SizeValueType kk) {
      const std::size_t k = static_cast<std::size_t>(kk);
      for (std::size_t j = 0; j < ny; ++j)
      {
        for (std::size_t i = 0; i < nx; ++i)
        {
          const std::size_t o = (k * ny + j) * nx + i;
          const bool        above = voxels[o] >= isoValue;
          const std::size_t index[3] = { i, j, k };
          bool              crossing = false;
          for (unsigned int a = 0; a < 3 && !crossing; ++a)
          {
            crossing = (index[a] + 1 < size[a] && (voxels[o + stride[a]] >= isoValue) != above) ||
                       (index[a] > 0 && (voxels[o - stride[a]] >= isoValue) != above);
          }
          band[o] = crossing ? 1 : 0;
        }
      }
    },
    nullptr);
  DilateMask(band, size, radius);
  return band;
}

namespace {
// The running count of set voxels of `lines` (n lines of `width` values each, line t at t * width) in the window
// [t - radius, t + radius] along t, written to `out` (the same layout and stride `outStride` between lines) as 0 or
// 1.  Every line position keeps its own count, so the inner loop runs along memory.
void
DilateAlongLines(const unsigned char *       lines,
                 std::size_t                 n,
                 std::size_t                 width,
                 unsigned int                radius,
                 unsigned char *             out,
                 std::size_t                 outStride,
                 std::vector<unsigned int> & count)
{
  count.assign(width, 0);
  for (std::size_t t = 0; t < std::min<std::size_t>(radius, n); ++t)
  {
    for (std::size_t i = 0; i < width; ++i)
    {
      count[i] += lines[t * width + i];
    }
  }
  for (std::size_t t = 0; t < n; ++t)
  {
    if (t + radius < n)
    {
      const unsigned char * add = lines + (t + radius) * width;
      for (std::size_t i = 0; i < width; ++i)
      {
        count[i] += add[i];
      }
    }
    if (t > radius)
    {
      const unsigned char * drop = lines + (t - radius - 1) * width;
      for (std::size_t i = 0; i < width; ++i)
      {
        count[i] -= drop[i];
      }
    }
    unsigned char * o = out + t * outStride;
    for (std::size_t i = 0; i < width; ++i)
    {
      o[i] = count[i] > 0 ? 1 : 0;
    }
  }
}
} // namespace

void
DilateMask(std::vector<unsigned char> & mask, const std::array<std::size_t, 3> & size, unsigned int radius)
{
  if (radius == 0 || mask.empty())
  {
    return;
  }
  const std::size_t nx = size[0], ny = size[1], nz = size[2];
  for (unsigned char & m : mask)
  {
    m = m != 0 ? 1 : 0; // the counts add the values
  }
  // A box dilation is separable: along the rows, the columns and the slices in turn, each a running count.  The
  // rows and columns of one slice, and the slices of one row of the volume, are independent: they are shared out
  // over the threads, and the result is the same for any number of them.
  unsigned char * data = mask.data();
  auto            threader = MultiThreaderBase::New();
  threader->ParallelizeArray(
    0,
    static_cast<SizeValueType>(nz),
    [&](SizeValueType k) {
      unsigned char *            plane = data + static_cast<std::size_t>(k) * nx * ny;
      std::vector<unsigned char> copy(plane, plane + nx * ny);
      std::vector<unsigned int>  count;
      for (std::size_t j = 0; j < ny; ++j) // along the rows
      {
        const unsigned char * in = copy.data() + j * nx;
        unsigned char *       out = plane + j * nx;
        unsigned int          running = 0;
        for (std::size_t t = 0; t < std::min<std::size_t>(radius, nx); ++t)
        {
          running += in[t];
        }
        for (std::size_t t = 0; t < nx; ++t)
        {
          running += t + radius < nx ? in[t + radius] : 0;
          running -= t > radius ? in[t - radius - 1] : 0;
          out[t] = running > 0 ? 1 : 0;
        }
      }
      // along the columns: the rows of the slice are the lines' positions
      copy.assign(plane, plane + nx * ny);
      DilateAlongLines(copy.data(), ny, nx, radius, plane, nx, count);
    },
    nullptr);
  threader->ParallelizeArray(
    0,
    static_cast<SizeValueType>(ny),
    [&](SizeValueType j) {
      // along the slices for row j: gather its nz rows, dilate, write them back
      std::vector<unsigned char> rows(nz * nx);
      for (std::size_t k = 0; k < nz; ++k)
      {
        std::copy_n(data + (k * ny + static_cast<std::size_t>(j)) * nx, nx, rows.data() + k * nx);
      }
      std::vector<unsigned int> count;
      DilateAlongLines(rows.data(), nz, nx, radius, data + static_cast<std::size_t>(j) * nx, nx * ny, count);
    },
    nullptr);
}

std::vector<std::size_t>
BlocksTouching(const std::vector<unsigned char> & mask, const std::array<std::size_t, 3> & size)
{
  constexpr std::size_t      B = GaussianDerivativeField::BlockSize;
  const std::size_t          nb[3] = { (size[0] + B - 1) / B, (size[1] + B - 1) / B, (size[2] + B - 1) / B };
  std::vector<unsigned char> touched(nb[0] * nb[1] * nb[2], 0);
  for (std::size_t k = 0; k < size[2]; ++k)
  {
    for (std::size_t j = 0; j < size[1]; ++j)
    {
      const std::size_t row = (k * size[1] + j) * size[0];
      for (std::size_t i = 0; i < size[0]; ++i)
      {
        if (mask[row + i])
        {
          touched[((k / B) * nb[1] + j / B) * nb[0] + i / B] = 1;
        }
      }
    }
  }
  std::vector<std::size_t> blocks;
  for (std::size_t b = 0; b < touched.size(); ++b)
  {
    if (touched[b])
    {
      blocks.push_back(b);
    }
  }
  return blocks;
}

void
ComputeBandGeometry(const GaussianDerivativeField &                                                field,
                    const unsigned char *                                                          band,
                    const std::vector<std::size_t> &                                               blocks,
                    const GeometryTolerances &                                                     tolerances,
                    MultiThreaderBase *                                                            threader,
                    ProcessObject *                                                                progress,
                    const std::function<void(std::size_t, std::size_t, const SurfaceGeometry &)> & store)
{
  constexpr unsigned int B = GaussianDerivativeField::BlockSize;
  const auto &           n = field.GetGeometry().Size;
  const auto             nb = field.GetNumberOfBlocks();
  threader->ParallelizeArray(
    0,
    blocks.size(),
    [&](SizeValueType b) {
      const std::size_t  block = blocks[b];
      const std::size_t  bi = block % nb[0];
      const std::size_t  bj = (block / nb[0]) % nb[1];
      const std::size_t  bk = block / (nb[0] * nb[1]);
      std::vector<float> channels(B * B * B * NumberOfDerivativeChannels);
      field.ComputeBlock(bi, bj, bk, channels.data());
      double c[NumberOfDerivativeChannels];
      for (unsigned int z = 0; z < B && bk * B + z < n[2]; ++z)
      {
        for (unsigned int y = 0; y < B && bj * B + y < n[1]; ++y)
        {
          for (unsigned int x = 0; x < B && bi * B + x < n[0]; ++x)
          {
            const std::size_t offset = ((bk * B + z) * n[1] + bj * B + y) * n[0] + bi * B + x;
            if (!band[offset])
            {
              continue;
            }
            const float * v = channels.data() + ((z * B + y) * B + x) * NumberOfDerivativeChannels;
            for (unsigned int ch = 0; ch < NumberOfDerivativeChannels; ++ch)
            {
              c[ch] = v[ch];
            }
            store(static_cast<std::size_t>(b), offset, ComputeSurfaceGeometry(field.ToPhysical(c), tolerances));
          }
        }
      }
    },
    progress);
}

} // end namespace IsoSurface
} // end namespace LinesOfCurvature
} // end namespace itk
