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
#ifndef itkPolypCandidateDetector_hxx
#define itkPolypCandidateDetector_hxx

#include "itkPolypCandidateDetector.h"
#include "itkMemoryBudget.h"
#include "itkNarrowBandVoxels.h"
#include "itkProgressTransformer.h"
#include "itkVolumeGeometryFromImage.h"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

namespace itk {

template <typename TInputImage>
PolypCandidateDetector<TInputImage>::PolypCandidateDetector()
{
  this->SetNumberOfRequiredInputs(1);
  this->AddRequiredInputName("LumenMask");
  this->SetNumberOfRequiredOutputs(1);
  this->SetNthOutput(0, this->MakeOutput(0));
}

template <typename TInputImage>
DataObject::Pointer
PolypCandidateDetector<TInputImage>::MakeOutput(DataObjectPointerArraySizeType)
{
  return CandidateListObjectType::New().GetPointer();
}

template <typename TInputImage>
void
PolypCandidateDetector<TInputImage>::SetInput(const InputImageType * image)
{
  this->SetNthInput(0, const_cast<InputImageType *>(image));
}

template <typename TInputImage>
auto
PolypCandidateDetector<TInputImage>::GetInput() const -> const InputImageType *
{
  return itkDynamicCastInDebugMode<const InputImageType *>(this->ProcessObject::GetInput(0));
}

template <typename TInputImage>
void
PolypCandidateDetector<TInputImage>::SetLumenMask(const MaskImageType * mask)
{
  this->ProcessObject::SetInput("LumenMask", const_cast<MaskImageType *>(mask));
}

template <typename TInputImage>
auto
PolypCandidateDetector<TInputImage>::GetLumenMask() const -> const MaskImageType *
{
  return itkDynamicCastInDebugMode<const MaskImageType *>(this->ProcessObject::GetInput("LumenMask"));
}

template <typename TInputImage>
auto
PolypCandidateDetector<TInputImage>::GetCandidatesOutput() -> CandidateListObjectType *
{
  return itkDynamicCastInDebugMode<CandidateListObjectType *>(this->ProcessObject::GetOutput(0));
}

template <typename TInputImage>
auto
PolypCandidateDetector<TInputImage>::GetCandidates() const -> const CandidateListType &
{
  const auto * output = itkDynamicCastInDebugMode<const CandidateListObjectType *>(this->ProcessObject::GetOutput(0));
  return output->Get();
}

template <typename TInputImage>
void
PolypCandidateDetector<TInputImage>::SetRegionParameters(const LinesOfCurvature::CandidateRegionParameters & p)
{
  m_SeedShapeIndex = p.SeedShapeIndex;
  m_MinimumSeedCurvedness = p.MinimumSeedCurvedness;
  m_MaximumSeedCurvedness = p.MaximumSeedCurvedness;
  m_GrowthShapeIndex = p.GrowthShapeIndex;
  m_MinimumGrowthCurvedness = p.MinimumGrowthCurvedness;
  m_MergeDistance = p.MergeDistance;
  m_MinimumVolume = p.MinimumVolume;
  m_MaximumVolume = p.MaximumVolume;
  m_MaximumExtent = p.MaximumExtent;
  this->Modified();
}

template <typename TInputImage>
LinesOfCurvature::CandidateRegionParameters
PolypCandidateDetector<TInputImage>::GetRegionParameters() const
{
  LinesOfCurvature::CandidateRegionParameters p;
  p.SeedShapeIndex = m_SeedShapeIndex;
  p.MinimumSeedCurvedness = m_MinimumSeedCurvedness;
  p.MaximumSeedCurvedness = m_MaximumSeedCurvedness;
  p.GrowthShapeIndex = m_GrowthShapeIndex;
  p.MinimumGrowthCurvedness = m_MinimumGrowthCurvedness;
  p.MergeDistance = m_MergeDistance;
  p.MinimumVolume = m_MinimumVolume;
  p.MaximumVolume = m_MaximumVolume;
  p.MaximumExtent = m_MaximumExtent;
  return p;
}

template <typename TInputImage>
void
PolypCandidateDetector<TInputImage>::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (!(m_Sigma > 0.0) || !std::isfinite(m_Sigma))
  {
    itkExceptionMacro(<< "Sigma must be a positive number of mm, got " << m_Sigma);
  }
  if (!std::isfinite(m_IsoValue))
  {
    itkExceptionMacro(<< "IsoValue must be finite");
  }
  LinesOfCurvature::ValidateCandidateRegionParameters(this->GetRegionParameters());
  const InputImageType * input = this->GetInput();
  const MaskImageType *  mask = this->GetLumenMask();
  if (mask->GetLargestPossibleRegion().GetSize() != input->GetLargestPossibleRegion().GetSize())
  {
    itkExceptionMacro(<< "the lumen mask (" << mask->GetLargestPossibleRegion().GetSize()
                      << ") must have the size of the CT volume (" << input->GetLargestPossibleRegion().GetSize()
                      << ")");
  }
}

template <typename TInputImage>
void
PolypCandidateDetector<TInputImage>::GenerateData()
{
  const InputImageType * input = this->GetInput();
  const MaskImageType *  lumen = this->GetLumenMask();
  if (input->GetBufferedRegion() != input->GetLargestPossibleRegion() ||
      lumen->GetBufferedRegion() != lumen->GetLargestPossibleRegion())
  {
    itkExceptionMacro(<< "the CT volume and the lumen mask must be fully buffered");
  }
  const auto        geometry = LinesOfCurvature::MakeVolumeGeometry(input);
  const std::size_t numberOfVoxels = geometry.NumberOfVoxels();
  // Band masks (3 bytes a voxel while they are made, one kept) and a float copy of a non-float input; the
  // curvatures are kept for the band's voxels only.
  LinesOfCurvature::CheckMemoryBudget(
    static_cast<double>(numberOfVoxels) *
      (3.0 + (std::is_same<typename InputImageType::PixelType, float>::value ? 0.0 : 4.0)),
    "candidate detection");
  std::vector<float> converted;
  const float *      voxels = LinesOfCurvature::FloatVoxels(input, converted);

  // 1. The wall band: tissue-side iso-crossing voxels next to the lumen.
  std::vector<unsigned char> band = LinesOfCurvature::IsoCrossingBand(voxels, geometry.Size, m_IsoValue, m_BandRadius);
  {
    std::vector<unsigned char> nearLumen(numberOfVoxels);
    const unsigned char *      l = lumen->GetBufferPointer();
    for (std::size_t o = 0; o < numberOfVoxels; ++o)
    {
      nearLumen[o] = l[o] != 0 ? 1 : 0;
    }
    LinesOfCurvature::DilateMask(nearLumen, geometry.Size, m_LumenDilation);
    for (std::size_t o = 0; o < numberOfVoxels; ++o)
    {
      band[o] = (band[o] && nearLumen[o] && voxels[o] >= m_IsoValue) ? 1 : 0;
    }
  }
  this->UpdateProgress(0.05f);

  // 2. Curvatures in the band only (the §4.2.1 geometry of PrincipalCurvatureImageFilter's narrow band, with its
  // default tolerances), kept as shape index and curvedness of the valid and umbilic voxels: per field block, then
  // in offset order.
  const LinesOfCurvature::GaussianDerivativeField        field(voxels, geometry, m_Sigma);
  const auto                                             blocks = LinesOfCurvature::BlocksTouching(band, geometry.Size);
  std::vector<std::vector<LinesOfCurvature::WallSample>> perBlock(blocks.size());
  {
    ProgressTransformer curvatureStage(0.05f, 0.95f, this);
    this->GetMultiThreader()->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
    LinesOfCurvature::ComputeBandGeometry(
      field,
      band.data(),
      blocks,
      LinesOfCurvature::GeometryTolerances{},
      this->GetMultiThreader(),
      curvatureStage.GetProcessObject(),
      [&perBlock](std::size_t b, std::size_t o, const LinesOfCurvature::SurfaceGeometry & g) {
        if (g.Status != LinesOfCurvature::GeometryStatus::Valid &&
            g.Status != LinesOfCurvature::GeometryStatus::Umbilic)
        {
          return;
        }
        // the curvatures as the filter's float output holds them
        const float                  k1 = static_cast<float>(g.K1), k2 = static_cast<float>(g.K2);
        LinesOfCurvature::WallSample w;
        w.Offset = o;
        w.ShapeIndex = static_cast<float>(LinesOfCurvature::ShapeIndex(k1, k2));
        w.Curvedness = static_cast<float>(LinesOfCurvature::Curvedness(k1, k2));
        perBlock[b].push_back(w);
      });
  }
  std::vector<LinesOfCurvature::WallSample> samples;
  for (auto & v : perBlock)
  {
    samples.insert(samples.end(), v.begin(), v.end());
    v = {};
  }
  std::sort(
    samples.begin(), samples.end(), [](const LinesOfCurvature::WallSample & a, const LinesOfCurvature::WallSample & b) {
      return a.Offset < b.Offset;
    });
  m_NumberOfBandVoxels =
    static_cast<SizeValueType>(std::count(band.begin(), band.end(), static_cast<unsigned char>(1)));
  band = {};

  // 3. Seeds, growth, merging, size selection.
  const LinesOfCurvature::CandidateRegionParameters parameters = this->GetRegionParameters();
  m_NumberOfSeedVoxels = 0;
  for (const auto & w : samples)
  {
    if (w.ShapeIndex >= parameters.SeedShapeIndex && w.Curvedness >= parameters.MinimumSeedCurvedness &&
        w.Curvedness <= parameters.MaximumSeedCurvedness)
    {
      ++m_NumberOfSeedVoxels;
    }
  }
  this->GetCandidatesOutput()->Set(LinesOfCurvature::GroupCandidateRegions(samples, geometry, parameters));
  this->UpdateProgress(1.0f);
}

template <typename TInputImage>
void
PolypCandidateDetector<TInputImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Sigma: " << m_Sigma << " mm" << std::endl;
  os << indent << "IsoValue: " << m_IsoValue << std::endl;
  os << indent << "BandRadius: " << m_BandRadius << " voxels" << std::endl;
  os << indent << "LumenDilation: " << m_LumenDilation << " voxels" << std::endl;
  os << indent << "SeedShapeIndex: " << m_SeedShapeIndex << std::endl;
  os << indent << "MinimumSeedCurvedness: " << m_MinimumSeedCurvedness << " 1/mm" << std::endl;
  os << indent << "MaximumSeedCurvedness: " << m_MaximumSeedCurvedness << " 1/mm" << std::endl;
  os << indent << "GrowthShapeIndex: " << m_GrowthShapeIndex << std::endl;
  os << indent << "MinimumGrowthCurvedness: " << m_MinimumGrowthCurvedness << " 1/mm" << std::endl;
  os << indent << "MergeDistance: " << m_MergeDistance << " mm" << std::endl;
  os << indent << "MinimumVolume: " << m_MinimumVolume << " mm3" << std::endl;
  os << indent << "MaximumVolume: " << m_MaximumVolume << " mm3" << std::endl;
  os << indent << "MaximumExtent: " << m_MaximumExtent << " mm" << std::endl;
  os << indent << "NumberOfBandVoxels: " << m_NumberOfBandVoxels << std::endl;
  os << indent << "NumberOfSeedVoxels: " << m_NumberOfSeedVoxels << std::endl;
}

} // end namespace itk

#endif
