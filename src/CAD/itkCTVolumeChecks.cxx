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
#include "itkCTVolumeChecks.h"
#include "itkMultiThreaderBase.h"
#include "itkContinuousIndex.h"
#include "itkMacro.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Dicom {

namespace {
std::array<double, 3>
Physical(const Image<float, 3> * image, std::size_t offset)
{
  const auto                 size = image->GetLargestPossibleRegion().GetSize();
  Image<float, 3>::IndexType index;
  index[0] = static_cast<IndexValueType>(offset % size[0]);
  index[1] = static_cast<IndexValueType>((offset / size[0]) % size[1]);
  index[2] = static_cast<IndexValueType>(offset / (size[0] * size[1]));
  Image<float, 3>::PointType p;
  image->TransformIndexToPhysicalPoint(index, p);
  return { { p[0], p[1], p[2] } };
}

std::string
IndexText(const Image<float, 3> * image, std::size_t offset)
{
  const auto         size = image->GetLargestPossibleRegion().GetSize();
  std::ostringstream s;
  s << "(" << offset % size[0] << ", " << (offset / size[0]) % size[1] << ", " << offset / (size[0] * size[1]) << ")";
  return s.str();
}
/** Whether a voxel at or above `ceiling` lies within `margin` mm beyond half the candidate's extent from its
 * centre. */
bool
TouchesDense(const Image<float, 3> * image, const PolypCandidate & c, double ceiling, double margin)
{
  const double               radius = 0.5 * c.ExtentMM + margin;
  Image<float, 3>::PointType centre;
  for (unsigned int a = 0; a < 3; ++a)
  {
    centre[a] = c.Center[a];
  }
  itk::ContinuousIndex<double, 3> middle;
  image->TransformPhysicalPointToContinuousIndex(centre, middle);
  const auto region = image->GetLargestPossibleRegion();
  long       lo[3], hi[3];
  for (unsigned int a = 0; a < 3; ++a)
  {
    const double reach = radius / image->GetSpacing()[a] + 1.0; // axis-aligned bound, enough for any direction
    lo[a] = std::max<long>(0, static_cast<long>(std::floor(middle[a] - reach)));
    hi[a] = std::min<long>(static_cast<long>(region.GetSize(a)) - 1, static_cast<long>(std::ceil(middle[a] + reach)));
  }
  Image<float, 3>::IndexType index;
  for (index[2] = lo[2]; index[2] <= hi[2]; ++index[2])
  {
    for (index[1] = lo[1]; index[1] <= hi[1]; ++index[1])
    {
      for (index[0] = lo[0]; index[0] <= hi[0]; ++index[0])
      {
        if (image->GetPixel(index) < ceiling)
        {
          continue;
        }
        Image<float, 3>::PointType p;
        image->TransformIndexToPhysicalPoint(index, p);
        if (p.EuclideanDistanceTo(centre) <= radius)
        {
          return true;
        }
      }
    }
  }
  return false;
}

} // namespace

std::size_t
DropCandidatesOnDenseMaterial(const Image<float, 3> *       image,
                              std::vector<PolypCandidate> & candidates,
                              double                        ceiling,
                              double                        margin)
{
  const auto before = candidates.size();
  candidates.erase(std::remove_if(candidates.begin(),
                                  candidates.end(),
                                  [&](const PolypCandidate & c) { return TouchesDense(image, c, ceiling, margin); }),
                   candidates.end());
  return before - candidates.size();
}

CTVolumeCheckResult
CheckCTVolume(const Image<float, 3> * image, const CTVolumeCheckParameters & parameters, const std::string & context)
{
  if (image == nullptr || image->GetBufferPointer() == nullptr)
  {
    itkGenericExceptionMacro(<< context << ": no volume");
  }
  CTVolumeCheckResult r;
  const auto          size = image->GetLargestPossibleRegion().GetSize();
  const auto &        spacing = image->GetSpacing();
  // Thick enough for the derivative kernels along every axis.
  for (unsigned int a = 0; a < 3; ++a)
  {
    const double      needMM = 8.0 * parameters.Sigma;
    const std::size_t needVoxels = 2 * static_cast<std::size_t>(std::ceil(4.0 * parameters.Sigma / spacing[a])) + 1;
    const double      haveMM = static_cast<double>(size[a]) * spacing[a];
    if (haveMM < needMM || size[a] < needVoxels)
    {
      std::ostringstream m;
      m << context << ": too thin to analyse: " << size[a] << " " << (a == 2 ? "slices" : "voxels") << " (" << haveMM
        << " mm) along image axis " << a << "; the curvature at sigma " << parameters.Sigma << " mm needs at least "
        << std::max(needVoxels, static_cast<std::size_t>(std::ceil(needMM / spacing[a]))) << " (" << needMM << " mm)";
      itkGenericExceptionMacro(<< m.str());
    }
  }
  const float *     v = image->GetBufferPointer();
  const std::size_t n = image->GetLargestPossibleRegion().GetNumberOfPixels();
  // One pass, shared out over the threads by slices; each slice's counts, extremes and first offenders are
  // combined in slice order, so the result is the same for any number of threads.
  struct Tally
  {
    std::size_t NonFinite{ 0 }, FirstNonFinite{ 0 }, Air{ 0 }, Dense{ 0 }, FirstDense{ 0 }, ShiftedAir{ 0 },
      ShiftedTissue{ 0 };
    double Lo{ std::numeric_limits<double>::infinity() }, Hi{ -std::numeric_limits<double>::infinity() };
  };
  const std::size_t  slices = size[2], plane = n / std::max<std::size_t>(1, size[2]);
  std::vector<Tally> tallies(slices);
  MultiThreaderBase::New()->ParallelizeArray(
    0,
    static_cast<SizeValueType>(slices),
    [&](SizeValueType k) {
      Tally &           t = tallies[k];
      const std::size_t begin = static_cast<std::size_t>(k) * plane;
      for (std::size_t i = begin; i < begin + plane; ++i)
      {
        const double x = v[i];
        if (!std::isfinite(x))
        {
          t.FirstNonFinite = t.NonFinite == 0 ? i : t.FirstNonFinite;
          ++t.NonFinite;
          continue;
        }
        t.Lo = std::min(t.Lo, x);
        t.Hi = std::max(t.Hi, x);
        t.Air += x < parameters.AirThreshold ? 1 : 0;
        // Stored CT values without their rescale put air near 0 and soft tissue near 1000-1100.
        t.ShiftedAir += x > -300.0 && x < 300.0 ? 1 : 0;
        t.ShiftedTissue += x > 900.0 && x < 1300.0 ? 1 : 0;
        if (x >= parameters.DenseCeiling)
        {
          t.FirstDense = t.Dense == 0 ? i : t.FirstDense;
          ++t.Dense;
        }
      }
    },
    nullptr);
  std::size_t nonFinite = 0, firstNonFinite = 0, air = 0, firstDense = 0, shiftedAir = 0, shiftedTissue = 0;
  double      lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Tally & t : tallies)
  {
    firstNonFinite = nonFinite == 0 && t.NonFinite > 0 ? t.FirstNonFinite : firstNonFinite;
    nonFinite += t.NonFinite;
    firstDense = r.DenseVoxels == 0 && t.Dense > 0 ? t.FirstDense : firstDense;
    r.DenseVoxels += t.Dense;
    air += t.Air;
    shiftedAir += t.ShiftedAir;
    shiftedTissue += t.ShiftedTissue;
    lo = std::min(lo, t.Lo);
    hi = std::max(hi, t.Hi);
  }
  if (nonFinite > 0)
  {
    const auto         p = Physical(image, firstNonFinite);
    std::ostringstream m;
    m << context << ": " << nonFinite << " voxel" << (nonFinite == 1 ? " is" : "s are")
      << " NaN or infinite (the first at voxel " << IndexText(image, firstNonFinite) << ", " << p[0] << ", " << p[1]
      << ", " << p[2] << " mm LPS): refused, a CT volume holds finite HU only";
    itkGenericExceptionMacro(<< m.str());
  }
  r.MinimumHU = lo;
  r.MaximumHU = hi;
  r.AirFraction = static_cast<double>(air) / static_cast<double>(n);
  if (air == 0)
  {
    std::ostringstream m;
    m << context << ": no air in the volume (no voxel below " << parameters.AirThreshold << " HU; values " << lo
      << " to " << hi << ")";
    if (shiftedAir > n / 20 && shiftedTissue > n / 20)
    {
      m << ": these look like stored values without their rescale to HU (RescaleIntercept / RescaleSlope missing?)";
    }
    else
    {
      m << ": a CT colonography scan has an air-filled colon";
    }
    itkGenericExceptionMacro(<< m.str());
  }
  if (air == n)
  {
    itkGenericExceptionMacro(<< context << ": nothing but air (every voxel below " << parameters.AirThreshold
                             << " HU): no patient in the volume");
  }
  if (r.DenseVoxels > 0)
  {
    r.FirstDenseVoxel = Physical(image, firstDense);
  }
  return r;
}

} // end namespace Dicom
} // end namespace LinesOfCurvature
} // end namespace itk
