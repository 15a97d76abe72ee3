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
#include "itkPrincipalCurvatureImageFilter.h"
#include "itkProgressAccumulator.h"
#include "itkVolumeGeometryFromImage.h"

#include <cmath>
#include <type_traits>
#include <vector>

namespace itk {

namespace PolypCandidateDetail {
/** The curvature filter with its band mask set through ProcessObject's keyed input: ITK 5.2's
 * ProcessObject has no public SetNamedInput, which PrincipalCurvatureImageFilter::SetMaskImage calls. */
template <typename TInputImage>
class WallBandCurvatureFilter : public PrincipalCurvatureImageFilter<TInputImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(WallBandCurvatureFilter);
  using Self = WallBandCurvatureFilter;
  using Superclass = PrincipalCurvatureImageFilter<TInputImage>;
  using Pointer = SmartPointer<Self>;
  itkNewMacro(Self);
  itkTypeMacro(WallBandCurvatureFilter, PrincipalCurvatureImageFilter);

  void
  SetBand(const typename Superclass::MaskImageType * band)
  {
    this->ProcessObject::SetInput("MaskImage", const_cast<typename Superclass::MaskImageType *>(band));
  }

protected:
  WallBandCurvatureFilter() = default;
  ~WallBandCurvatureFilter() override = default;
};
} // namespace PolypCandidateDetail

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
  // Band masks (3 bytes), a float copy of a non-float input, and the curvature filter's k1, k2 and status.
  LinesOfCurvature::CheckMemoryBudget(
    static_cast<double>(numberOfVoxels) *
      (3.0 + (std::is_same<typename InputImageType::PixelType, float>::value ? 0.0 : 4.0) + 9.0),
    "candidate detection");
  std::vector<float> converted;
  const float *      voxels = LinesOfCurvature::FloatVoxels(input, converted);

  // 1. The wall band: tissue-side iso-crossing voxels next to the lumen.
  auto band = MaskImageType::New();
  band->CopyInformation(input);
  band->SetRegions(input->GetLargestPossibleRegion());
  band->Allocate();
  {
    std::vector<unsigned char> crossing =
      LinesOfCurvature::IsoCrossingBand(voxels, geometry.Size, m_IsoValue, m_BandRadius);
    std::vector<unsigned char> nearLumen(numberOfVoxels);
    const unsigned char *      l = lumen->GetBufferPointer();
    for (std::size_t o = 0; o < numberOfVoxels; ++o)
    {
      nearLumen[o] = l[o] != 0 ? 1 : 0;
    }
    LinesOfCurvature::DilateMask(nearLumen, geometry.Size, m_LumenDilation);
    unsigned char * b = band->GetBufferPointer();
    for (std::size_t o = 0; o < numberOfVoxels; ++o)
    {
      b[o] = (crossing[o] && nearLumen[o] && voxels[o] >= m_IsoValue) ? 1 : 0;
    }
  }
  this->UpdateProgress(0.05f);

  // 2. Curvatures in the band only.
  using CurvatureFilterType = PolypCandidateDetail::WallBandCurvatureFilter<InputImageType>;
  auto localInput = InputImageType::New(); // a graft keeps the caller's pipeline out of the mini-pipeline
  localInput->Graft(input);
  auto curvature = CurvatureFilterType::New();
  curvature->SetInput(localInput);
  curvature->SetBand(band);
  curvature->SetUseNarrowBand(true);
  curvature->SetSigma(m_Sigma);
  curvature->SetIsoValue(m_IsoValue);
  curvature->SetComputeDirections(false);
  curvature->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  auto progress = ProgressAccumulator::New();
  progress->SetMiniPipelineFilter(this);
  progress->RegisterInternalFilter(curvature, 0.9f);
  curvature->Update();

  std::vector<LinesOfCurvature::WallSample> samples;
  {
    const unsigned char * b = band->GetBufferPointer();
    const unsigned char * status = curvature->GetStatusOutput()->GetBufferPointer();
    const auto *          k = curvature->GetOutput()->GetBufferPointer();
    for (std::size_t o = 0; o < numberOfVoxels; ++o)
    {
      const auto s = static_cast<LinesOfCurvature::GeometryStatus>(status[o]);
      if (!b[o] || (s != LinesOfCurvature::GeometryStatus::Valid && s != LinesOfCurvature::GeometryStatus::Umbilic))
      {
        continue;
      }
      LinesOfCurvature::WallSample w;
      w.Offset = o;
      w.ShapeIndex = static_cast<float>(LinesOfCurvature::ShapeIndex(k[o][0], k[o][1]));
      w.Curvedness = static_cast<float>(LinesOfCurvature::Curvedness(k[o][0], k[o][1]));
      samples.push_back(w);
    }
  }
  m_NumberOfBandVoxels = curvature->GetNumberOfComputedVoxels();
  curvature = nullptr; // release the curvature images before grouping
  band = nullptr;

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
