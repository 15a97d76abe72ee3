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
#ifndef itkPrincipalCurvatureImageFilter_hxx
#define itkPrincipalCurvatureImageFilter_hxx

#include "itkPrincipalCurvatureImageFilter.h"
#include "itkGaussianDerivativeField.h"
#include "itkMemoryBudget.h"
#include "itkNarrowBandVoxels.h"
#include "itkVolumeGeometryFromImage.h"
#include "itkGradientRecursiveGaussianImageFilter.h"
#include "itkHessianRecursiveGaussianImageFilter.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkProgressAccumulator.h"
#include "itkProgressTransformer.h"
#include "itkMath.h"

#include <cmath>
#include <vector>

namespace itk {

template <typename TInputImage, typename TOutputImage>
PrincipalCurvatureImageFilter<TInputImage, TOutputImage>::PrincipalCurvatureImageFilter()
{
  this->SetNumberOfRequiredInputs(1);
  this->SetNumberOfRequiredOutputs(5);
  for (DataObjectPointerArraySizeType i = 1; i < 5; ++i)
  {
    this->SetNthOutput(i, this->MakeOutput(i));
  }
  this->AddOptionalInputName("MaskImage");
}

template <typename TInputImage, typename TOutputImage>
DataObject::Pointer
PrincipalCurvatureImageFilter<TInputImage, TOutputImage>::MakeOutput(DataObjectPointerArraySizeType idx)
{
  if (idx >= 1 && idx <= 3)
  {
    return DirectionImageType::New().GetPointer();
  }
  if (idx == 4)
  {
    return StatusImageType::New().GetPointer();
  }
  return Superclass::MakeOutput(idx);
}

template <typename TInputImage, typename TOutputImage>
void
PrincipalCurvatureImageFilter<TInputImage, TOutputImage>::SetMaskImage(const MaskImageType * mask)
{
  this->ProcessObject::SetInput("MaskImage", const_cast<MaskImageType *>(mask));
}

template <typename TInputImage, typename TOutputImage>
auto
PrincipalCurvatureImageFilter<TInputImage, TOutputImage>::GetMaskImage() const -> const MaskImageType *
{
  return itkDynamicCastInDebugMode<const MaskImageType *>(this->ProcessObject::GetInput("MaskImage"));
}

template <typename TInputImage, typename TOutputImage>
auto
PrincipalCurvatureImageFilter<TInputImage, TOutputImage>::GetMaximumDirectionOutput() -> DirectionImageType *
{
  return itkDynamicCastInDebugMode<DirectionImageType *>(this->ProcessObject::GetOutput(1));
}

template <typename TInputImage, typename TOutputImage>
auto
PrincipalCurvatureImageFilter<TInputImage, TOutputImage>::GetMinimumDirectionOutput() -> DirectionImageType *
{
  return itkDynamicCastInDebugMode<DirectionImageType *>(this->ProcessObject::GetOutput(2));
}

template <typename TInputImage, typename TOutputImage>
auto
PrincipalCurvatureImageFilter<TInputImage, TOutputImage>::GetNormalOutput() -> DirectionImageType *
{
  return itkDynamicCastInDebugMode<DirectionImageType *>(this->ProcessObject::GetOutput(3));
}

template <typename TInputImage, typename TOutputImage>
auto
PrincipalCurvatureImageFilter<TInputImage, TOutputImage>::GetStatusOutput() -> StatusImageType *
{
  return itkDynamicCastInDebugMode<StatusImageType *>(this->ProcessObject::GetOutput(4));
}

template <typename TInputImage, typename TOutputImage>
void
PrincipalCurvatureImageFilter<TInputImage, TOutputImage>::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (!(m_Sigma > 0.0) || !std::isfinite(m_Sigma))
  {
    itkExceptionMacro(<< "Sigma must be a positive number of mm, got " << m_Sigma);
  }
  const MaskImageType * mask = this->GetMaskImage();
  if (mask != nullptr &&
      mask->GetLargestPossibleRegion().GetSize() != this->GetInput()->GetLargestPossibleRegion().GetSize())
  {
    itkExceptionMacro(<< "The mask image must have the size of the input image");
  }
}

template <typename TInputImage, typename TOutputImage>
void
PrincipalCurvatureImageFilter<TInputImage, TOutputImage>::GenerateInputRequestedRegion()
{
  // The Gaussian derivatives reach across the whole volume: ask for all of it (as the Hessian filter does).
  Superclass::GenerateInputRequestedRegion();
  auto * input = const_cast<InputImageType *>(this->GetInput());
  if (input != nullptr)
  {
    input->SetRequestedRegionToLargestPossibleRegion();
  }
  auto * mask = const_cast<MaskImageType *>(this->GetMaskImage());
  if (mask != nullptr)
  {
    mask->SetRequestedRegionToLargestPossibleRegion();
  }
}

template <typename TInputImage, typename TOutputImage>
void
PrincipalCurvatureImageFilter<TInputImage, TOutputImage>::EnlargeOutputRequestedRegion(DataObject * output)
{
  Superclass::EnlargeOutputRequestedRegion(output);
  output->SetRequestedRegionToLargestPossibleRegion();
}

template <typename TInputImage, typename TOutputImage>
void
PrincipalCurvatureImageFilter<TInputImage, TOutputImage>::AllocateOutputs()
{
  const typename InputImageType::RegionType region = this->GetInput()->GetLargestPossibleRegion();
  // Outputs, plus in whole-volume mode the float gradient and Hessian images and a float copy of the input.
  const double bytesPerVoxel = sizeof(typename OutputImageType::PixelType) + 1.0 +
                               (m_ComputeDirections ? 2.0 : 0.0) * sizeof(typename DirectionImageType::PixelType) +
                               (m_ComputeNormals ? 1.0 : 0.0) * sizeof(typename DirectionImageType::PixelType) +
                               (m_UseNarrowBand ? 0.0 : (1.0 + 3.0 + 6.0) * sizeof(float));
  LinesOfCurvature::CheckMemoryBudget(bytesPerVoxel * static_cast<double>(region.GetNumberOfPixels()),
                                      "PrincipalCurvatureImageFilter");
  auto allocate = [&region](ImageBase<ImageDimension> * image, bool wanted) {
    if (wanted)
    {
      image->SetBufferedRegion(region);
      image->Allocate();
    }
    else
    {
      // A switched-off output stays empty.
      typename InputImageType::RegionType empty;
      image->SetBufferedRegion(empty);
      image->Allocate();
    }
  };
  OutputImageType * curvatures = this->GetOutput();
  allocate(curvatures, true);
  curvatures->FillBuffer(typename OutputImageType::PixelType(0.0f));
  allocate(this->GetMaximumDirectionOutput(), m_ComputeDirections);
  allocate(this->GetMinimumDirectionOutput(), m_ComputeDirections);
  allocate(this->GetNormalOutput(), m_ComputeNormals);
  allocate(this->GetStatusOutput(), true);
  this->GetStatusOutput()->FillBuffer(static_cast<unsigned char>(LinesOfCurvature::GeometryStatus::Outside));
  if (m_ComputeDirections)
  {
    this->GetMaximumDirectionOutput()->FillBuffer(typename DirectionImageType::PixelType(0.0f));
    this->GetMinimumDirectionOutput()->FillBuffer(typename DirectionImageType::PixelType(0.0f));
  }
  if (m_ComputeNormals)
  {
    this->GetNormalOutput()->FillBuffer(typename DirectionImageType::PixelType(0.0f));
  }
}

template <typename TInputImage, typename TOutputImage>
void
PrincipalCurvatureImageFilter<TInputImage, TOutputImage>::GenerateData()
{
  this->AllocateOutputs();
  if (m_UseNarrowBand)
  {
    this->GenerateNarrowBand();
  }
  else
  {
    this->GenerateFullVolume();
  }
}

namespace PrincipalCurvatureDetail {
/** Writes one voxel's geometry into the filter's output buffers. */
struct OutputBuffers
{
  float *         Curvatures{ nullptr }; // 2 per voxel
  float *         E1{ nullptr };         // 3 per voxel, or null
  float *         E2{ nullptr };
  float *         Normal{ nullptr };
  unsigned char * Status{ nullptr };

  void
  Store(std::size_t offset, const LinesOfCurvature::SurfaceGeometry & g) const
  {
    Status[offset] = static_cast<unsigned char>(g.Status);
    Curvatures[2 * offset] = static_cast<float>(g.K1);
    Curvatures[2 * offset + 1] = static_cast<float>(g.K2);
    if (g.Status == LinesOfCurvature::GeometryStatus::Flat)
    {
      return; // directions and normal stay zero
    }
    for (unsigned int a = 0; a < 3; ++a)
    {
      if (E1 != nullptr)
      {
        E1[3 * offset + a] = static_cast<float>(g.E1[a]);
        E2[3 * offset + a] = static_cast<float>(g.E2[a]);
      }
      if (Normal != nullptr)
      {
        Normal[3 * offset + a] = static_cast<float>(g.Normal[a]);
      }
    }
  }
};
} // namespace PrincipalCurvatureDetail

template <typename TInputImage, typename TOutputImage>
void
PrincipalCurvatureImageFilter<TInputImage, TOutputImage>::GenerateFullVolume()
{
  using GradientImageType = Image<CovariantVector<float, ImageDimension>, ImageDimension>;
  using HessianImageType = Image<SymmetricSecondRankTensor<float, ImageDimension>, ImageDimension>;
  using GradientFilterType = GradientRecursiveGaussianImageFilter<InputImageType, GradientImageType>;
  using HessianFilterType = HessianRecursiveGaussianImageFilter<InputImageType, HessianImageType>;

  // A private graft of the input so that the mini-pipeline does not touch the caller's pipeline.
  auto localInput = InputImageType::New();
  localInput->Graft(this->GetInput());

  auto progress = ProgressAccumulator::New();
  progress->SetMiniPipelineFilter(this);

  // Derivatives along the image axes (per mm); the direction cosines are applied per voxel below so
  // that gradient and Hessian are rotated together.
  auto gradient = GradientFilterType::New();
  gradient->SetInput(localInput);
  gradient->SetSigma(m_Sigma);
  gradient->SetNormalizeAcrossScale(false);
  gradient->SetUseImageDirection(false);
  gradient->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  progress->RegisterInternalFilter(gradient, 0.3f);
  gradient->Update();

  auto hessian = HessianFilterType::New();
  hessian->SetInput(localInput);
  hessian->SetSigma(m_Sigma);
  hessian->SetNormalizeAcrossScale(false);
  hessian->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  progress->RegisterInternalFilter(hessian, 0.55f);
  hessian->Update();

  const GradientImageType * g = gradient->GetOutput();
  const HessianImageType *  h = hessian->GetOutput();

  const auto                           geometry = LinesOfCurvature::MakeVolumeGeometry(this->GetInput());
  LinesOfCurvature::GeometryTolerances tolerances;
  tolerances.MinimumGradientMagnitude = m_MinimumGradientMagnitude;
  tolerances.UmbilicTolerance = m_UmbilicTolerance;

  PrincipalCurvatureDetail::OutputBuffers out;
  out.Curvatures = reinterpret_cast<float *>(this->GetOutput()->GetBufferPointer());
  out.Status = this->GetStatusOutput()->GetBufferPointer();
  if (m_ComputeDirections)
  {
    out.E1 = reinterpret_cast<float *>(this->GetMaximumDirectionOutput()->GetBufferPointer());
    out.E2 = reinterpret_cast<float *>(this->GetMinimumDirectionOutput()->GetBufferPointer());
  }
  if (m_ComputeNormals)
  {
    out.Normal = reinterpret_cast<float *>(this->GetNormalOutput()->GetBufferPointer());
  }
  const auto * gradientBuffer = g->GetBufferPointer();
  const auto * hessianBuffer = h->GetBufferPointer();
  const auto   region = this->GetOutput()->GetBufferedRegion();
  const auto   size = region.GetSize();

  ProgressTransformer lastStage(0.85f, 1.0f, this);
  this->GetMultiThreader()->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  this->GetMultiThreader()->ParallelizeArray(
    0,
    size[2],
    [&](SizeValueType z) {
      double channels[LinesOfCurvature::NumberOfDerivativeChannels];
      channels[0] = 0.0;
      const std::size_t first = static_cast<std::size_t>(z) * size[0] * size[1];
      for (std::size_t offset = first; offset < first + size[0] * size[1]; ++offset)
      {
        const auto & gv = gradientBuffer[offset];
        const auto & hv = hessianBuffer[offset];
        channels[1] = gv[0];
        channels[2] = gv[1];
        channels[3] = gv[2];
        channels[4] = hv(0, 0);
        channels[5] = hv(0, 1);
        channels[6] = hv(0, 2);
        channels[7] = hv(1, 1);
        channels[8] = hv(1, 2);
        channels[9] = hv(2, 2);
        out.Store(offset,
                  LinesOfCurvature::ComputeSurfaceGeometry(
                    LinesOfCurvature::AxisFrameToPhysical(channels, geometry.Direction), tolerances));
      }
    },
    lastStage.GetProcessObject());
  m_NumberOfComputedVoxels = region.GetNumberOfPixels();
}

template <typename TInputImage, typename TOutputImage>
void
PrincipalCurvatureImageFilter<TInputImage, TOutputImage>::GenerateNarrowBand()
{
  const InputImageType * input = this->GetInput();
  const auto             geometry = LinesOfCurvature::MakeVolumeGeometry(input);
  const std::size_t      numberOfVoxels = geometry.NumberOfVoxels();

  // The field reads float voxels: use the input's buffer when it is float already.
  std::vector<float> converted;
  const float *      voxels = LinesOfCurvature::FloatVoxels(input, converted);

  // Which voxels to compute.
  std::vector<unsigned char> band;
  const MaskImageType *      mask = this->GetMaskImage();
  if (mask != nullptr)
  {
    band.assign(mask->GetBufferPointer(), mask->GetBufferPointer() + numberOfVoxels);
  }
  else
  {
    band = LinesOfCurvature::IsoCrossingBand(voxels, geometry.Size, m_IsoValue, m_BandRadius);
  }

  LinesOfCurvature::GaussianDerivativeField field(voxels, geometry, m_Sigma);
  const auto                                blocks = LinesOfCurvature::BlocksTouching(band, geometry.Size);

  LinesOfCurvature::GeometryTolerances tolerances;
  tolerances.MinimumGradientMagnitude = m_MinimumGradientMagnitude;
  tolerances.UmbilicTolerance = m_UmbilicTolerance;

  PrincipalCurvatureDetail::OutputBuffers out;
  out.Curvatures = reinterpret_cast<float *>(this->GetOutput()->GetBufferPointer());
  out.Status = this->GetStatusOutput()->GetBufferPointer();
  if (m_ComputeDirections)
  {
    out.E1 = reinterpret_cast<float *>(this->GetMaximumDirectionOutput()->GetBufferPointer());
    out.E2 = reinterpret_cast<float *>(this->GetMinimumDirectionOutput()->GetBufferPointer());
  }
  if (m_ComputeNormals)
  {
    out.Normal = reinterpret_cast<float *>(this->GetNormalOutput()->GetBufferPointer());
  }

  this->GetMultiThreader()->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  LinesOfCurvature::ComputeBandGeometry(
    field,
    band.data(),
    blocks,
    tolerances,
    this->GetMultiThreader(),
    this,
    [&out](std::size_t, std::size_t offset, const LinesOfCurvature::SurfaceGeometry & g) { out.Store(offset, g); });

  SizeValueType computed = 0;
  for (unsigned char b : band)
  {
    computed += b ? 1 : 0;
  }
  m_NumberOfComputedVoxels = computed;
}

template <typename TInputImage, typename TOutputImage>
void
PrincipalCurvatureImageFilter<TInputImage, TOutputImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Sigma: " << m_Sigma << " mm" << std::endl;
  os << indent << "UseNarrowBand: " << (m_UseNarrowBand ? "On" : "Off") << std::endl;
  os << indent << "IsoValue: " << m_IsoValue << std::endl;
  os << indent << "BandRadius: " << m_BandRadius << " voxels" << std::endl;
  os << indent << "ComputeDirections: " << (m_ComputeDirections ? "On" : "Off") << std::endl;
  os << indent << "ComputeNormals: " << (m_ComputeNormals ? "On" : "Off") << std::endl;
  os << indent << "MinimumGradientMagnitude: " << m_MinimumGradientMagnitude << std::endl;
  os << indent << "UmbilicTolerance: " << m_UmbilicTolerance << std::endl;
  os << indent << "NumberOfComputedVoxels: " << m_NumberOfComputedVoxels << std::endl;
}

} // end namespace itk

#endif
