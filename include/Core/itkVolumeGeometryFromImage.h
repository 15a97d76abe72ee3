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
#ifndef itkVolumeGeometryFromImage_h
#define itkVolumeGeometryFromImage_h

#include "itkGaussianDerivativeField.h"
#include "itkImage.h"

#include <type_traits>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace IsoSurface {

/** The grid of an ITK 3-D image's buffered region as a VolumeGeometry (origin moved to the buffered
 * region's first voxel). */
template <typename TImage>
VolumeGeometry
MakeVolumeGeometry(const TImage * image)
{
  static_assert(TImage::ImageDimension == 3, "3-D images only");
  VolumeGeometry             g;
  const auto                 region = image->GetBufferedRegion();
  typename TImage::PointType first;
  image->TransformIndexToPhysicalPoint(region.GetIndex(), first);
  for (unsigned int a = 0; a < 3; ++a)
  {
    g.Size[a] = region.GetSize(a);
    g.Spacing[a] = image->GetSpacing()[a];
    g.Origin[a] = first[a];
    for (unsigned int c = 0; c < 3; ++c)
    {
      g.Direction[3 * a + c] = image->GetDirection()(a, c);
    }
  }
  return g;
}

/** The image's voxels as floats: its own buffer when the pixel type is float, otherwise a converted
 * copy held in `storage`. */
template <typename TImage>
const float *
FloatVoxels(const TImage * image, std::vector<float> & storage)
{
  using PixelType = typename TImage::PixelType;
  if constexpr (std::is_same<PixelType, float>::value)
  {
    return image->GetBufferPointer();
  }
  else
  {
    const std::size_t n = image->GetBufferedRegion().GetNumberOfPixels();
    const PixelType * p = image->GetBufferPointer();
    storage.resize(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      storage[i] = static_cast<float>(p[i]);
    }
    return storage.data();
  }
}

} // end namespace IsoSurface
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
