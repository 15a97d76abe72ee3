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
    m_Model = std::make_shared<const LinesOfCurvature::ColonPhantomModel>(this->GetParameters());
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
  OutputImageType *                   output = this->GetOutput();
  const auto &                        model = this->GetModel();
  const auto                          origin = model.GetOrigin();
  typename OutputImageType::PointType origin3;
  for (unsigned int d = 0; d < ImageDimension; ++d)
  {
    origin3[d] = origin[d];
  }
  typename OutputImageType::DirectionType direction;
  direction.SetIdentity();
  LinesOfCurvature::CheckMemoryBudget(static_cast<double>(sizeof(typename OutputImageType::PixelType)) * m_Size[0] *
                                        m_Size[1] * m_Size[2],
                                      "the phantom volume");
  output->SetLargestPossibleRegion(OutputImageRegionType(m_Size));
  output->SetSpacing(m_Spacing);
  output->SetOrigin(origin3);
  output->SetDirection(direction);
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
  os << indent << "Model: " << (m_Model ? "built" : "not built") << std::endl;
}

} // end namespace itk

#endif
