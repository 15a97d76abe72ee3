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
  for (std::size_t k = 0; k < nz; ++k)
  {
    for (std::size_t j = 0; j < ny; ++j)
    {
      for (std::size_t i = 0; i < nx; ++i)
      {
        const std::size_t o = (k * ny + j) * nx + i;
        const bool        above = voxels[o] >= isoValue;
        const std::size_t index[3] = { i, j, k };
        for (unsigned int a = 0; a < 3; ++a)
        {
          if (index[a] + 1 < size[a] && (voxels[o + stride[a]] >= isoValue) != above)
          {
            band[o] = 1;
            band[o + stride[a]] = 1;
          }
        }
      }
    }
  }
  DilateMask(band, size, radius);
  return band;
}

void
DilateMask(std::vector<unsigned char> & mask, const std::array<std::size_t, 3> & size, unsigned int radius)
{
  if (radius == 0)
  {
    return;
  }
  const std::size_t          stride[3] = { 1, size[0], size[0] * size[1] };
  std::vector<unsigned char> line;
  for (unsigned int a = 0; a < 3; ++a)
  {
    const std::size_t n = size[a];
    line.resize(n);
    const unsigned int b = (a + 1) % 3, c = (a + 2) % 3;
    for (std::size_t v = 0; v < size[c]; ++v)
    {
      for (std::size_t u = 0; u < size[b]; ++u)
      {
        const std::size_t start = u * stride[b] + v * stride[c];
        for (std::size_t t = 0; t < n; ++t)
        {
          line[t] = mask[start + t * stride[a]];
        }
        // Running count of set voxels in the window [t - radius, t + radius].
        long count = 0;
        for (std::size_t t = 0; t < std::min<std::size_t>(radius, n); ++t)
        {
          count += line[t] ? 1 : 0;
        }
        for (std::size_t t = 0; t < n; ++t)
        {
          if (t + radius < n)
          {
            count += line[t + radius] ? 1 : 0;
          }
          if (t > radius)
          {
            count -= line[t - radius - 1] ? 1 : 0;
          }
          mask[start + t * stride[a]] = count > 0 ? 1 : 0;
        }
      }
    }
  }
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

} // end namespace IsoSurface
} // end namespace LinesOfCurvature
} // end namespace itk
