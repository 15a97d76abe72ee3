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
#include "itkPolypCadFilter.h"

#include <mutex>

namespace itk {

PolypCadFilter::PolypCadFilter()
{
  this->SetNumberOfRequiredInputs(1);
  this->SetNumberOfRequiredOutputs(1);
  this->SetNthOutput(0, this->MakeOutput(0));
}

DataObject::Pointer
PolypCadFilter::MakeOutput(DataObjectPointerArraySizeType)
{
  return ResultObjectType::New().GetPointer();
}

void
PolypCadFilter::SetInput(const ImageType * image)
{
  this->ProcessObject::SetNthInput(0, const_cast<ImageType *>(image));
}

auto
PolypCadFilter::GetInput() const -> const ImageType *
{
  return itkDynamicCastInDebugMode<const ImageType *>(this->ProcessObject::GetInput(0));
}

auto
PolypCadFilter::GetResultOutput() -> ResultObjectType *
{
  return itkDynamicCastInDebugMode<ResultObjectType *>(this->ProcessObject::GetOutput(0));
}

auto
PolypCadFilter::GetResult() const -> const ResultType &
{
  const auto & result = itkDynamicCastInDebugMode<const ResultObjectType *>(this->ProcessObject::GetOutput(0))->Get();
  if (!result)
  {
    itkExceptionMacro(<< "no result yet: call Update() first");
  }
  return *result;
}

void
PolypCadFilter::GenerateInputRequestedRegion()
{
  Superclass::GenerateInputRequestedRegion();
  auto * input = const_cast<ImageType *>(this->GetInput());
  if (input != nullptr)
  {
    input->SetRequestedRegionToLargestPossibleRegion();
  }
}

void
PolypCadFilter::GenerateData()
{
  std::mutex progressMutex;
  m_LumenDecisions.clear();
  auto result = LinesOfCurvature::RunPolypCad(
    this->GetInput(),
    m_Parameters,
    [this, &progressMutex](const std::string & stage, double fraction) {
      // Called from worker threads too: ITK's observers run one at a time.
      std::lock_guard<std::mutex> lock(progressMutex);
      m_CurrentStage = stage;
      this->UpdateProgress(static_cast<float>(fraction));
    },
    [this](const LinesOfCurvature::LumenSegmentationResult & lumen) {
      m_LumenDecisions = LinesOfCurvature::DescribeLumenSegmentation(lumen);
    });
  this->GetResultOutput()->Set(std::make_shared<const ResultType>(std::move(result)));
}

void
PolypCadFilter::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  const auto & p = m_Parameters;
  os << indent << "Sigma: " << p.Sigma << " mm" << std::endl;
  os << indent << "IsoValue: " << p.IsoValue << std::endl;
  os << indent << "PatchRadius: " << p.Tracer.PatchRadius << " mm (TracerDefaults " << (p.TracerDefaults ? "on" : "off")
     << ")" << std::endl;
  os << indent << "Integrator: " << LinesOfCurvature::IntegratorTypeName(p.Tracer.Integrator) << std::endl;
  os << indent << "Interpolation: " << LinesOfCurvature::InterpolationModeName(p.Interpolation) << std::endl;
  os << indent << "NumberOfSelected: " << p.NumberOfSelected << std::endl;
  os << indent << "MinimumHyperbolicPercentage: " << p.MinimumHyperbolicPercentage << " %" << std::endl;
  os << indent << "Scoring: " << LinesOfCurvature::ScoringModeName(p.Scoring) << std::endl;
  os << indent << "WindingThreshold: " << p.WindingThreshold << " rad, MeanRadius: " << p.MinimumMeanRadius << " to "
     << p.MaximumMeanRadius << " mm" << std::endl;
  os << indent << "Model features: " << p.Model.Features.size() << ", ProbabilityThreshold: " << p.ProbabilityThreshold
     << std::endl;
  os << indent << "Threads: " << p.Threads << std::endl;
  os << indent << "CurrentStage: " << m_CurrentStage << std::endl;
}

} // end namespace itk
