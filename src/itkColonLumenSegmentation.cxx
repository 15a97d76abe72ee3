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
#include "itkColonLumenSegmentation.h"

#include "itkBinaryDilateImageFilter.h"
#include "itkBinaryThresholdImageFilter.h"
#include "itkFlatStructuringElement.h"
#include "itkConnectedComponentImageFilter.h"
#include "itkRelabelComponentImageFilter.h"
#include "itkSignedMaurerDistanceMapImageFilter.h"
#include "itkMacro.h"
#include "itkMemoryBudget.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

namespace itk {
namespace LinesOfCurvature {

const char *
LumenComponentDecisionName(LumenComponentDecision decision)
{
  switch (decision)
  {
    case LumenComponentDecision::Kept:
      return "kept";
    case LumenComponentDecision::OutsideAir:
      return "outside-air";
    case LumenComponentDecision::TooSmall:
      return "too-small";
    case LumenComponentDecision::TooThick:
      return "too-thick";
  }
  return "unknown";
}

namespace {
using CTImage = Image<float, 3>;
using LabelImage = Image<unsigned int, 3>;
using Size3 = std::array<std::size_t, 3>;

/** Connected components (face connectivity) of the voxels of `image` in [lower, upper], largest first:
 * label 1 is the largest; the sizes in voxels are returned in `sizes` (index label - 1). */
LabelImage::Pointer
LabelRange(const CTImage * image, float lower, float upper, std::vector<unsigned long> & sizes)
{
  using ThresholdType = BinaryThresholdImageFilter<CTImage, LumenMaskImageType>;
  using ComponentType = ConnectedComponentImageFilter<LumenMaskImageType, LabelImage>;
  using RelabelType = RelabelComponentImageFilter<LabelImage, LabelImage>;
  auto threshold = ThresholdType::New();
  threshold->SetInput(image);
  threshold->SetLowerThreshold(lower);
  threshold->SetUpperThreshold(upper);
  threshold->SetInsideValue(1);
  threshold->SetOutsideValue(0);
  auto components = ComponentType::New();
  components->SetInput(threshold->GetOutput());
  components->SetFullyConnected(false);
  auto relabel = RelabelType::New();
  relabel->SetInput(components->GetOutput());
  relabel->SetSortByObjectSize(true);
  relabel->InPlaceOn();
  relabel->Update();
  sizes.assign(relabel->GetSizeOfObjectsInPixels().begin(), relabel->GetSizeOfObjectsInPixels().end());
  LabelImage::Pointer labels = relabel->GetOutput();
  labels->DisconnectPipeline();
  return labels;
}

/** Dilates a byte mask (on the grid of `reference`) in place by a box of per-axis radii (voxels), with
 * ITK's BinaryDilateImageFilter. */
void
DilateBox(std::vector<unsigned char> & mask, const CTImage * reference, const std::array<long, 3> & radius)
{
  using KernelType = FlatStructuringElement<3>;
  using DilateType = BinaryDilateImageFilter<LumenMaskImageType, LumenMaskImageType, KernelType>;
  auto image = LumenMaskImageType::New();
  image->CopyInformation(reference);
  image->SetRegions(reference->GetBufferedRegion());
  image->GetPixelContainer()->SetImportPointer(mask.data(), mask.size(), false);
  KernelType::RadiusType r;
  for (unsigned int a = 0; a < 3; ++a)
  {
    r[a] = static_cast<SizeValueType>(std::max(0L, radius[a]));
  }
  auto dilate = DilateType::New();
  dilate->SetInput(image);
  dilate->SetKernel(KernelType::Box(r));
  dilate->SetForegroundValue(1);
  dilate->SetBackgroundValue(0);
  dilate->Update();
  const unsigned char * out = dilate->GetOutput()->GetBufferPointer();
  std::copy(out, out + mask.size(), mask.begin());
}

/** Per-axis radii in voxels covering `distance` mm. */
std::array<long, 3>
RadiiFor(double distance, const CTImage::SpacingType & spacing)
{
  std::array<long, 3> r{};
  for (unsigned int a = 0; a < 3; ++a)
  {
    r[a] = static_cast<long>(std::ceil(distance / spacing[a] - 1e-9));
  }
  return r;
}

/** Largest inscribed radius (mm) of each label in `candidates` (others get 0), measured on a coarse grid:
 * a coarse cell belongs to a candidate label when at least half of its voxels carry that label (and no
 * voxel another candidate label), so the coarse object's boundary lies where the fine one does.  The
 * exact (Maurer) distance of a cell to the nearest cell outside the object, whose centre lies about half
 * a cell beyond the boundary, minus half a cell, estimates the radius of the largest ball centred there. */
std::vector<double>
InscribedRadii(const LabelImage * labels, const std::vector<bool> & candidates, double cellSize)
{
  const auto                 spacing = labels->GetSpacing();
  const Size3                size{ { labels->GetBufferedRegion().GetSize(0),
                                     labels->GetBufferedRegion().GetSize(1),
                                     labels->GetBufferedRegion().GetSize(2) } };
  std::array<std::size_t, 3> factor{}, coarse{};
  for (unsigned int a = 0; a < 3; ++a)
  {
    factor[a] = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(cellSize / spacing[a])));
    coarse[a] = (size[a] + factor[a] - 1) / factor[a];
  }
  const std::size_t          numberOfCells = coarse[0] * coarse[1] * coarse[2];
  std::vector<unsigned int>  cellLabel(numberOfCells, 0);
  std::vector<unsigned int>  count(numberOfCells, 0), total(numberOfCells, 0);
  std::vector<unsigned char> mixed(numberOfCells, 0);
  const unsigned int *       buffer = labels->GetBufferPointer();
  std::size_t                offset = 0;
  for (std::size_t k = 0; k < size[2]; ++k)
  {
    for (std::size_t j = 0; j < size[1]; ++j)
    {
      const std::size_t rowCell = ((k / factor[2]) * coarse[1] + j / factor[1]) * coarse[0];
      for (std::size_t i = 0; i < size[0]; ++i, ++offset)
      {
        const std::size_t  cell = rowCell + i / factor[0];
        const unsigned int l = buffer[offset];
        ++total[cell];
        if (l == 0 || l > candidates.size() || !candidates[l - 1])
        {
          continue;
        }
        if (cellLabel[cell] == 0)
        {
          cellLabel[cell] = l;
        }
        if (cellLabel[cell] == l)
        {
          ++count[cell];
        }
        else
        {
          mixed[cell] = 1;
        }
      }
    }
  }
  using CoarseImage = Image<unsigned char, 3>;
  using DistanceImage = Image<float, 3>;
  auto                     solid = CoarseImage::New();
  CoarseImage::RegionType  region;
  CoarseImage::SpacingType coarseSpacing;
  for (unsigned int a = 0; a < 3; ++a)
  {
    region.SetSize(a, coarse[a]);
    coarseSpacing[a] = spacing[a] * static_cast<double>(factor[a]);
  }
  solid->SetRegions(region);
  solid->SetSpacing(coarseSpacing);
  solid->Allocate();
  unsigned char * s = solid->GetBufferPointer();
  bool            any = false;
  for (std::size_t c = 0; c < numberOfCells; ++c)
  {
    // Inverted: the candidate cells are the background, so that their (positive, outside) Maurer distance
    // is the exact distance to the nearest other cell.
    const bool inside = !mixed[c] && cellLabel[c] > 0 && 2 * count[c] >= total[c];
    s[c] = inside ? 0 : 1;
    any |= inside;
  }
  std::vector<double> radius(candidates.size(), 0.0);
  if (!any)
  {
    return radius;
  }
  using DistanceType = SignedMaurerDistanceMapImageFilter<CoarseImage, DistanceImage>;
  auto distance = DistanceType::New();
  distance->SetInput(solid);
  distance->SetBackgroundValue(0);
  distance->SetInsideIsPositive(false);
  distance->SetSquaredDistance(false);
  distance->SetUseImageSpacing(true);
  distance->Update();
  const float * d = distance->GetOutput()->GetBufferPointer();
  const double  halfCell = 0.5 * std::min({ coarseSpacing[0], coarseSpacing[1], coarseSpacing[2] });
  for (std::size_t c = 0; c < numberOfCells; ++c)
  {
    if (s[c] == 0)
    {
      double & r = radius[cellLabel[c] - 1];
      r = std::max(r, static_cast<double>(d[c]) - halfCell);
    }
  }
  return radius;
}
} // namespace

LumenSegmentationResult
SegmentColonLumen(const Image<float, 3> * image, const LumenSegmentationParameters & p)
{
  if (image == nullptr)
  {
    itkGenericExceptionMacro(<< "SegmentColonLumen: no input image");
  }
  const auto region = image->GetBufferedRegion();
  if (region.GetNumberOfPixels() == 0 || region != image->GetLargestPossibleRegion())
  {
    itkGenericExceptionMacro(<< "SegmentColonLumen: the input image is empty or not fully buffered");
  }
  // The input, the air mask, the component labels and their relabelled copy, the lumen mask.
  CheckMemoryBudget(static_cast<double>(region.GetNumberOfPixels()) * (4.0 + 1.0 + 4.0 + 4.0 + 1.0),
                    "lumen segmentation");
  if (!std::isfinite(p.AirThreshold) || !(p.MinimumComponentVolume >= 0.0) ||
      !std::isfinite(p.MinimumComponentVolume) || !(p.CoarseCellSize > 0.0) || !std::isfinite(p.MaximumLumenRadius))
  {
    itkGenericExceptionMacro(<< "SegmentColonLumen: invalid parameters (air threshold " << p.AirThreshold
                             << " HU, minimum volume " << p.MinimumComponentVolume << " mm3, cell " << p.CoarseCellSize
                             << " mm)");
  }
  if (p.IncludeTaggedFluid && (!(p.FluidContactDistance > 0.0) || !std::isfinite(p.TaggedFluidThreshold) ||
                               !(p.TaggedFluidThreshold > p.AirThreshold)))
  {
    itkGenericExceptionMacro(<< "SegmentColonLumen: tagged fluid needs a threshold above the air threshold and a "
                                "positive contact distance");
  }
  const auto        spacing = image->GetSpacing();
  const double      voxelVolume = spacing[0] * spacing[1] * spacing[2];
  const Size3       size{ { region.GetSize(0), region.GetSize(1), region.GetSize(2) } };
  const std::size_t numberOfVoxels = size[0] * size[1] * size[2];

  // 1-2: air components, largest first.
  std::vector<unsigned long> sizes;
  const float                lowest = std::numeric_limits<float>::lowest();
  const float                airUpper = std::nextafter(static_cast<float>(p.AirThreshold), lowest);
  LabelImage::Pointer        labels = LabelRange(image, lowest, airUpper, sizes);
  const unsigned int *       label = labels->GetBufferPointer();

  LumenSegmentationResult result;
  result.Components.resize(sizes.size());
  for (std::size_t c = 0; c < sizes.size(); ++c)
  {
    result.Components[c].Voxels = sizes[c];
    result.Components[c].VolumeMM3 = static_cast<double>(sizes[c]) * voxelVolume;
  }

  // 3a: outside air, connected to the in-plane border (and to the first/last slice on request).
  std::vector<bool> touches(sizes.size(), false);
  for (std::size_t k = 0; k < size[2]; ++k)
  {
    const bool sliceBorder = p.RemoveSliceBorderComponents && (k == 0 || k + 1 == size[2]);
    for (std::size_t j = 0; j < size[1]; ++j)
    {
      const bool        rowBorder = sliceBorder || j == 0 || j + 1 == size[1];
      const std::size_t row = (k * size[1] + j) * size[0];
      for (std::size_t i = 0; i < size[0]; i += (rowBorder || size[0] < 2) ? 1 : size[0] - 1)
      {
        const unsigned int l = label[row + i];
        if (l > 0)
        {
          touches[l - 1] = true;
        }
      }
    }
  }
  // 3b: size, then 3c: thickness of what is left.
  std::vector<bool> candidates(sizes.size(), false);
  for (std::size_t c = 0; c < sizes.size(); ++c)
  {
    LumenComponent & comp = result.Components[c];
    if (touches[c])
    {
      comp.Decision = LumenComponentDecision::OutsideAir;
    }
    else if (comp.VolumeMM3 < p.MinimumComponentVolume)
    {
      comp.Decision = LumenComponentDecision::TooSmall;
    }
    else
    {
      candidates[c] = true;
    }
  }
  if (p.MaximumLumenRadius > 0.0)
  {
    const std::vector<double> radius = InscribedRadii(labels, candidates, p.CoarseCellSize);
    for (std::size_t c = 0; c < sizes.size(); ++c)
    {
      if (candidates[c])
      {
        result.Components[c].InscribedRadiusMM = radius[c];
        if (radius[c] > p.MaximumLumenRadius)
        {
          result.Components[c].Decision = LumenComponentDecision::TooThick;
          candidates[c] = false;
        }
      }
    }
  }

  auto mask = LumenMaskImageType::New();
  mask->CopyInformation(image);
  mask->SetRegions(region);
  mask->Allocate();
  unsigned char * m = mask->GetBufferPointer();
  for (std::size_t o = 0; o < numberOfVoxels; ++o)
  {
    const unsigned int l = label[o];
    m[o] = (l > 0 && candidates[l - 1]) ? 1 : 0;
  }
  labels = nullptr; // free the air labels before the fluid pass

  // 4: tagged fluid that pools under the kept air, and the air-fluid layer between them.
  if (p.IncludeTaggedFluid)
  {
    const auto                 radii = RadiiFor(p.FluidContactDistance, spacing);
    std::vector<unsigned char> nearAir(m, m + numberOfVoxels);
    DilateBox(nearAir, image, radii);
    std::vector<unsigned long> fluidSizes;
    const float                fluidLower =
      std::nextafter(static_cast<float>(p.TaggedFluidThreshold), std::numeric_limits<float>::max());
    LabelImage::Pointer  fluidLabels = LabelRange(image, fluidLower, std::numeric_limits<float>::max(), fluidSizes);
    const unsigned int * fl = fluidLabels->GetBufferPointer();
    std::vector<bool>    joins(fluidSizes.size(), false);
    for (std::size_t o = 0; o < numberOfVoxels; ++o)
    {
      if (fl[o] > 0 && nearAir[o])
      {
        joins[fl[o] - 1] = true;
      }
    }
    std::vector<unsigned char> fluid(numberOfVoxels, 0);
    for (std::size_t o = 0; o < numberOfVoxels; ++o)
    {
      fluid[o] = (fl[o] > 0 && joins[fl[o] - 1]) ? 1 : 0;
    }
    fluidLabels = nullptr;
    std::vector<unsigned char> nearFluid(fluid);
    DilateBox(nearFluid, image, radii);
    for (std::size_t o = 0; o < numberOfVoxels; ++o)
    {
      if (!m[o] && (fluid[o] || (nearAir[o] && nearFluid[o])))
      {
        m[o] = 1;
        ++result.FluidVoxels;
      }
    }
  }
  for (std::size_t o = 0; o < numberOfVoxels; ++o)
  {
    result.LumenVoxels += m[o];
  }
  result.Mask = mask;
  return result;
}

std::string
DescribeLumenSegmentation(const LumenSegmentationResult & result)
{
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  constexpr std::size_t listed = 12; // the largest components, then a count of the rest
  std::size_t           rest = 0;
  for (std::size_t c = 0; c < result.Components.size(); ++c)
  {
    const LumenComponent & comp = result.Components[c];
    if (c >= listed && comp.Decision != LumenComponentDecision::Kept)
    {
      ++rest;
      continue;
    }
    out << "air component " << c + 1 << ": " << comp.Voxels << " voxels, " << comp.VolumeMM3 << " mm3";
    if (comp.InscribedRadiusMM > 0.0)
    {
      out << ", inscribed radius " << comp.InscribedRadiusMM << " mm";
    }
    out << ", " << LumenComponentDecisionName(comp.Decision) << "\n";
  }
  if (rest > 0)
  {
    out << rest << " smaller air components dropped\n";
  }
  out << "lumen: " << result.LumenVoxels << " voxels";
  if (result.FluidVoxels > 0)
  {
    out << " (" << result.FluidVoxels << " of tagged fluid and air-fluid layer)";
  }
  out << "\n";
  return out.str();
}

} // end namespace LinesOfCurvature
} // end namespace itk
