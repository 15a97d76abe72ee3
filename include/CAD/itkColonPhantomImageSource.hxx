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
#ifndef itkColonPhantomImageSource_hxx
#define itkColonPhantomImageSource_hxx

#include "itkColonPhantomImageSource.h"
#include "itkImageScanlineIterator.h"
#include "itkMemoryBudget.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

namespace itk {

template <typename TOutputImage>
ColonPhantomImageSource<TOutputImage>::ColonPhantomImageSource()
{
  const LinesOfCurvature::ColonPhantomParameters defaults;
  for (unsigned int d = 0; d < ImageDimension; ++d)
  {
    m_Size[d] = defaults.Size[d];
    m_Spacing[d] = defaults.Spacing[d];
  }
  this->DynamicMultiThreadingOn();
}

template <typename TOutputImage>
LinesOfCurvature::ColonPhantomParameters
ColonPhantomImageSource<TOutputImage>::GetParameters() const
{
  LinesOfCurvature::ColonPhantomParameters p;
  p.Seed = m_Seed;
  p.NumberOfPolyps = m_NumberOfPolyps;
  for (unsigned int d = 0; d < ImageDimension; ++d)
  {
    p.Size[d] = static_cast<unsigned>(std::min<SizeValueType>(m_Size[d], 1u << 30));
    p.Spacing[d] = m_Spacing[d];
  }
  p.NoiseSigma = m_NoiseSigma;
  p.NoiseCorrelation = m_NoiseCorrelation;
  p.EdgeBlur = m_EdgeBlur;
  p.MinimumPolypDiameter = m_MinimumPolypDiameter;
  p.MaximumPolypDiameter = m_MaximumPolypDiameter;
  p.NumberOfStoolBalls = m_NumberOfStoolBalls;
  p.NumberOfBumps = m_NumberOfBumps;
  p.RectalTube = m_RectalTube;
  p.AirHU = m_AirHU;
  p.FatHU = m_FatHU;
  p.SoftTissueHU = m_SoftTissueHU;
  p.PolypHU = m_PolypHU;
  p.WallThickness = m_WallThickness;
  p.FluidDepth = m_FluidDepth;
  p.FluidHU = m_FluidHU;
  return p;
}

template <typename TOutputImage>
const LinesOfCurvature::ColonPhantomModel &
ColonPhantomImageSource<TOutputImage>::GetModel()
{
  if (m_Model == nullptr || m_ModelTime < this->GetMTime())
  {
    if (m_Conditions)
    {
      m_Model = std::make_shared<const LinesOfCurvature::ColonPhantomModel>(*m_Conditions);
    }
    else if (m_Randomize)
    {
      m_Model = std::make_shared<const LinesOfCurvature::ColonPhantomModel>(
        LinesOfCurvature::DrawPhantomConditions(m_Seed, m_Stratum));
    }
    else
    {
      m_Model = std::make_shared<const LinesOfCurvature::ColonPhantomModel>(this->GetParameters());
    }
    m_ModelTime = this->GetMTime();
  }
  return *m_Model;
}

template <typename TOutputImage>
void
ColonPhantomImageSource<TOutputImage>::WriteTruth(const std::string & fileName)
{
  this->GetModel().WriteTruthJson(fileName);
}

template <typename TOutputImage>
void
ColonPhantomImageSource<TOutputImage>::GenerateOutputInformation()
{
  OutputImageType *                       output = this->GetOutput();
  const auto &                            model = this->GetModel();
  const auto &                            parameters = model.GetParameters();
  const auto                              origin = model.GetOrigin();
  const auto                              cosines = model.GetDirection();
  typename OutputImageType::PointType     origin3;
  typename OutputImageType::DirectionType direction;
  SizeType                                size;
  SpacingType                             spacing;
  for (unsigned int d = 0; d < ImageDimension; ++d)
  {
    origin3[d] = origin[d];
    size[d] = parameters.Size[d];
    spacing[d] = parameters.Spacing[d];
    for (unsigned int c = 0; c < ImageDimension; ++c)
    {
      direction(d, c) = cosines[d * 3 + c];
    }
  }
  LinesOfCurvature::CheckMemoryBudget(static_cast<double>(sizeof(typename OutputImageType::PixelType)) * size[0] *
                                        size[1] * size[2] * (model.IsRandomized() ? 3.0 : 1.0),
                                      "the phantom volume");
  output->SetLargestPossibleRegion(OutputImageRegionType(size));
  output->SetSpacing(spacing);
  output->SetOrigin(origin3);
  output->SetDirection(direction);
}

template <typename TOutputImage>
void
ColonPhantomImageSource<TOutputImage>::GenerateData()
{
  if (!m_Model || !m_Model->IsRandomized())
  {
    Superclass::GenerateData();
    return;
  }
  // Noise-free rows (threaded), then the correlated noise over the whole volume and the rounding to HU.
  this->AllocateOutputs();
  OutputImageType *  output = this->GetOutput();
  const auto &       model = *m_Model;
  const auto         region = output->GetRequestedRegion();
  const auto         n = static_cast<std::size_t>(region.GetNumberOfPixels());
  std::vector<float> temporary(std::is_same<OutputPixelType, float>::value ? 0 : n);
  float *    volume = temporary.empty() ? reinterpret_cast<float *>(output->GetBufferPointer()) : temporary.data();
  const auto size = region.GetSize();
  this->GetMultiThreader()->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  this->GetMultiThreader()->template ParallelizeImageRegion<ImageDimension>(
    region,
    [&](const OutputImageRegionType & part) {
      const auto count = static_cast<long>(part.GetSize(0));
      for (ImageScanlineIterator<OutputImageType> it(output, part); !it.IsAtEnd(); it.NextLine())
      {
        const auto index = it.GetIndex();
        model.FillRow(index[0],
                      index[1],
                      index[2],
                      count,
                      volume + index[0] + size[0] * (index[1] + size[1] * static_cast<std::size_t>(index[2])));
      }
    },
    this);
  model.AddNoiseAndRound(volume, this->GetNumberOfWorkUnits());
  if (!temporary.empty())
  {
    OutputPixelType * out = output->GetBufferPointer();
    for (std::size_t i = 0; i < n; ++i)
    {
      out[i] = static_cast<OutputPixelType>(std::min<double>(
        std::max<double>(temporary[i], static_cast<double>(std::numeric_limits<OutputPixelType>::lowest())),
        static_cast<double>(std::numeric_limits<OutputPixelType>::max())));
    }
  }
}

template <typename TOutputImage>
void
ColonPhantomImageSource<TOutputImage>::DynamicThreadedGenerateData(const OutputImageRegionType & region)
{
  OutputImageType *                      output = this->GetOutput();
  const auto &                           model = *m_Model; // built by GenerateOutputInformation
  const auto                             count = static_cast<long>(region.GetSize(0));
  std::vector<float>                     row(static_cast<std::size_t>(count));
  ImageScanlineIterator<OutputImageType> it(output, region);
  while (!it.IsAtEnd())
  {
    const auto index = it.GetIndex();
    model.FillRow(index[0], index[1], index[2], count, row.data());
    for (long n = 0; n < count; ++n, ++it)
    {
      if (std::is_integral<OutputPixelType>::value)
      {
        const double v = std::round(static_cast<double>(row[static_cast<std::size_t>(n)]));
        it.Set(static_cast<OutputPixelType>(
          std::min<double>(std::max<double>(v, static_cast<double>(std::numeric_limits<OutputPixelType>::lowest())),
                           static_cast<double>(std::numeric_limits<OutputPixelType>::max()))));
      }
      else
      {
        it.Set(static_cast<OutputPixelType>(row[static_cast<std::size_t>(n)]));
      }
    }
    it.NextLine();
  }
}

template <typename TOutputImage>
void
ColonPhantomImageSource<TOutputImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Seed: " << m_Seed << std::endl;
  os << indent << "NumberOfPolyps: " << m_NumberOfPolyps << std::endl;
  os << indent << "Size: " << m_Size << std::endl;
  os << indent << "Spacing: " << m_Spacing << std::endl;
  os << indent << "NoiseSigma: " << m_NoiseSigma << std::endl;
  os << indent << "NoiseCorrelation: " << m_NoiseCorrelation << std::endl;
  os << indent << "EdgeBlur: " << m_EdgeBlur << std::endl;
  os << indent << "MinimumPolypDiameter: " << m_MinimumPolypDiameter << std::endl;
  os << indent << "MaximumPolypDiameter: " << m_MaximumPolypDiameter << std::endl;
  os << indent << "NumberOfStoolBalls: " << m_NumberOfStoolBalls << std::endl;
  os << indent << "NumberOfBumps: " << m_NumberOfBumps << std::endl;
  os << indent << "RectalTube: " << (m_RectalTube ? "On" : "Off") << std::endl;
  os << indent << "AirHU: " << m_AirHU << std::endl;
  os << indent << "FatHU: " << m_FatHU << std::endl;
  os << indent << "SoftTissueHU: " << m_SoftTissueHU << std::endl;
  os << indent << "PolypHU: " << m_PolypHU << std::endl;
  os << indent << "WallThickness: " << m_WallThickness << std::endl;
  os << indent << "FluidDepth: " << m_FluidDepth << std::endl;
  os << indent << "FluidHU: " << m_FluidHU << std::endl;
  os << indent << "Randomize: " << (m_Randomize ? "On" : "Off") << std::endl;
  os << indent << "Stratum: " << m_Stratum << std::endl;
  os << indent << "Model: " << (m_Model ? "built" : "not built") << std::endl;
}

} // end namespace itk

#endif
