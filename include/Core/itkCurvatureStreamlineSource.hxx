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
#ifndef itkCurvatureStreamlineSource_hxx
#define itkCurvatureStreamlineSource_hxx

#include "itkCurvatureStreamlineSource.h"
#include "itkGaussianDerivativeField.h"
#include "itkIsoSurfaceEvaluator.h"
#include "itkMultiThreaderBase.h"
#include "itkVolumeGeometryFromImage.h"

#include <cmath>
#include <sstream>

namespace itk {

template <typename TInputImage>
CurvatureStreamlineSource<TInputImage>::CurvatureStreamlineSource()
{
  this->SetNumberOfRequiredInputs(1);
  this->SetNumberOfRequiredOutputs(1);
  this->SetNthOutput(0, this->MakeOutput(0));
}

template <typename TInputImage>
void
CurvatureStreamlineSource<TInputImage>::SetInput(const InputImageType * image)
{
  this->SetNthInput(0, const_cast<InputImageType *>(image));
}

template <typename TInputImage>
auto
CurvatureStreamlineSource<TInputImage>::GetInput() const -> const InputImageType *
{
  return itkDynamicCastInDebugMode<const InputImageType *>(this->GetPrimaryInput());
}

template <typename TInputImage>
auto
CurvatureStreamlineSource<TInputImage>::GetOutput() -> OutputType *
{
  return itkDynamicCastInDebugMode<OutputType *>(this->GetPrimaryOutput());
}

template <typename TInputImage>
ProcessObject::DataObjectPointer
CurvatureStreamlineSource<TInputImage>::MakeOutput(DataObjectPointerArraySizeType)
{
  return OutputType::New().GetPointer();
}

template <typename TInputImage>
void
CurvatureStreamlineSource<TInputImage>::GenerateInputRequestedRegion()
{
  Superclass::GenerateInputRequestedRegion();
  // The Gaussian derivative field reads the whole buffer.
  if (this->GetInput() != nullptr)
  {
    const_cast<InputImageType *>(this->GetInput())->SetRequestedRegionToLargestPossibleRegion();
  }
}

template <typename TInputImage>
void
CurvatureStreamlineSource<TInputImage>::VerifyPreconditions() ITKv5_CONST
{
  using namespace LinesOfCurvature;
  const InputImageType * input = this->GetInput();
  if (input == nullptr)
  {
    Fail("no input image");
  }
  Superclass::VerifyPreconditions();
  if (!(m_Radius > 0.0) || !std::isfinite(m_Radius))
  {
    Fail("patch radius must be > 0 mm (got ", m_Radius, ")");
  }
  if (!(m_Sigma > 0.0) || !std::isfinite(m_Sigma))
  {
    Fail("sigma must be > 0 mm (got ", m_Sigma, ")");
  }
  if (!m_CenterSet && m_SeedPoints.empty())
  {
    Fail("set a patch centre or seed points");
  }
  const VolumeGeometry geometry = MakeVolumeGeometry(input);
  for (unsigned int a = 0; a < 3; ++a)
  {
    if (geometry.Size[a] < 2)
    {
      Fail("the image must have at least 2 voxels along every axis");
    }
  }
  if (m_CenterSet)
  {
    // Distance from the centre to the voxel grid's box (direction cosines are orthonormal).
    const auto index = geometry.PointToIndex({ { m_Center[0], m_Center[1], m_Center[2] } });
    double     outside2 = 0.0;
    for (unsigned int a = 0; a < 3; ++a)
    {
      const double beyond =
        std::max(0.0, std::max(-index[a], index[a] - (static_cast<double>(geometry.Size[a]) - 1.0))) *
        geometry.Spacing[a];
      outside2 += beyond * beyond;
    }
    if (std::sqrt(outside2) >= m_Radius)
    {
      Fail("the patch (centre ", m_Center, ", radius ", m_Radius, " mm) lies outside the image");
    }
  }
}

template <typename TInputImage>
void
CurvatureStreamlineSource<TInputImage>::GenerateData()
{
  using namespace LinesOfCurvature;
  const InputImageType * input = this->GetInput(); // checked by VerifyPreconditions
  const VolumeGeometry   geometry = MakeVolumeGeometry(input);

  const double D = geometry.VoxelDiagonal();
  auto         p = CurvatureLineTracerParameters::Defaults(D);
  p.IsoValue = m_IsoValue;
  p.Integrator = m_Integrator;
  p.ProjectionStep = m_ProjectionStep > 0.0 ? m_ProjectionStep : p.ProjectionStep;
  p.EpsilonL = m_EpsilonL > 0.0 ? m_EpsilonL : p.EpsilonL;
  p.MaximumStep = m_MaximumStep > 0.0 ? m_MaximumStep : p.MaximumStep;
  p.Epsilon1 = m_Epsilon1 > 0.0 ? m_Epsilon1 : p.Epsilon1;
  p.MaximumSpacing =
    m_MaximumSpacing > 0.0 ? m_MaximumSpacing : StepFormulas::SeedSpacing(1.0 / 16.0, p.Epsilon1, 1e300);
  p.Seeding = m_Seeding;
  p.EvenSpacing = m_EvenSpacing;
  p.UsePatch = m_CenterSet;
  p.PatchCenter = { { m_Center[0], m_Center[1], m_Center[2] } };
  p.PatchRadius = m_Radius;
  p.InitialSeedSearch = m_Radius;
  p.UmbilicTolerance = m_UmbilicTolerance;
  p.MaximumStepsPerHalf = m_MaximumStepsPerHalf;
  p.MaximumStreamlines = m_MaximumStreamlines;
  p.Termination = m_Termination;
  p.RetraceDistance = m_RetraceDistance > 0.0 ? m_RetraceDistance : p.RetraceDistance;
  p.ClosureDistance = m_ClosureDistance;
  p.ClosureArcLength = m_ClosureArcLength;
  m_TracerParameters = p;

  std::vector<CurvatureLineTracer::PointType> seeds;
  if (!m_SeedPoints.empty())
  {
    for (const auto & s : m_SeedPoints)
    {
      seeds.push_back({ { s[0], s[1], s[2] } });
    }
  }
  else
  {
    seeds.push_back(p.PatchCenter);
  }

  std::vector<float>            storage;
  const float *                 voxels = FloatVoxels(input, storage);
  const GaussianDerivativeField field(voxels, geometry, m_Sigma);
  const IsoSurfaceEvaluator     evaluator(field, m_Interpolation, m_SurfaceSource);
  const CurvatureLineTracer     tracer(evaluator, p); // validates the parameters

  std::vector<StreamlineFamily> families;
  if (m_Families != FamilySelectionType::Minimum)
  {
    families.push_back(StreamlineFamily::Maximum);
  }
  if (m_Families != FamilySelectionType::Maximum)
  {
    families.push_back(StreamlineFamily::Minimum);
  }
  std::vector<CurvatureLineTracer::FamilyResult> results(families.size());
  this->UpdateProgress(0.0f);
  // Progress per seed: a family's share grows with the fraction of its candidates taken so far (of those taken
  // and those waiting; never back), so the bar moves with every seed and reaches the family's share at its end.
  const float         share = 0.99f / static_cast<float>(families.size());
  std::vector<float>  reported(families.size(), 0.0f);
  MultiThreaderBase * threader = this->GetMultiThreader();
  threader->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  threader->ParallelizeArray(
    0,
    families.size(),
    [&](SizeValueType i) {
      results[i] = tracer.TraceFamily(families[i], seeds, [&, i](unsigned int tried, std::size_t waiting) {
        const float done = share * static_cast<float>(tried) / static_cast<float>(tried + waiting);
        if (done > reported[i])
        {
          this->IncrementProgress(done - reported[i]);
          reported[i] = done;
        }
      });
    },
    nullptr);

  OutputType * output = this->GetOutput();
  output->Initialize();
  std::vector<Streamline> all;
  for (std::size_t i = 0; i < families.size(); ++i)
  {
    output->GetSummary(families[i]) = results[i].Summary;
    for (auto & s : results[i].Streamlines)
    {
      all.push_back(std::move(s));
    }
  }
  output->SetStreamlines(std::move(all));
  this->UpdateProgress(1.0f);
}

template <typename TInputImage>
void
CurvatureStreamlineSource<TInputImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "IsoValue: " << m_IsoValue << std::endl;
  os << indent << "Sigma: " << m_Sigma << std::endl;
  os << indent << "Families: " << static_cast<int>(m_Families) << std::endl;
  os << indent << "Integrator: " << LinesOfCurvature::IntegratorTypeName(m_Integrator) << std::endl;
  os << indent << "Interpolation: " << LinesOfCurvature::InterpolationModeName(m_Interpolation) << std::endl;
  os << indent << "SurfaceSource: " << static_cast<int>(m_SurfaceSource) << std::endl;
  os << indent << "Center: " << m_Center << (m_CenterSet ? "" : " (unset)") << std::endl;
  os << indent << "CenterSet: " << m_CenterSet << std::endl;
  os << indent << "Radius: " << m_Radius << std::endl;
  os << indent << "SeedPoints: " << m_SeedPoints.size() << std::endl;
  os << indent << "ProjectionStep: " << m_ProjectionStep << std::endl;
  os << indent << "EpsilonL: " << m_EpsilonL << std::endl;
  os << indent << "MaximumStep: " << m_MaximumStep << std::endl;
  os << indent << "Epsilon1: " << m_Epsilon1 << std::endl;
  os << indent << "MaximumSpacing: " << m_MaximumSpacing << std::endl;
  os << indent << "Seeding: " << (m_Seeding == SeedingType::EvenlySpaced ? "even" : "curvature") << std::endl;
  os << indent << "EvenSpacing: " << m_EvenSpacing << std::endl;
  os << indent << "UmbilicTolerance: " << m_UmbilicTolerance << std::endl;
  os << indent << "MaximumStepsPerHalf: " << m_MaximumStepsPerHalf << std::endl;
  os << indent << "MaximumStreamlines: " << m_MaximumStreamlines << std::endl;
  os << indent << "Termination: " << LinesOfCurvature::TerminationRuleName(m_Termination) << std::endl;
  os << indent << "RetraceDistance: " << m_RetraceDistance << std::endl;
  os << indent << "ClosureDistance: " << m_ClosureDistance << std::endl;
  os << indent << "ClosureArcLength: " << m_ClosureArcLength << std::endl;
  os << indent << "TracerParameters: d " << m_TracerParameters.ProjectionStep << ", epsL "
     << m_TracerParameters.EpsilonL << ", Lmax " << m_TracerParameters.MaximumStep << ", eps1 "
     << m_TracerParameters.Epsilon1 << ", max spacing " << m_TracerParameters.MaximumSpacing << std::endl;
}

} // end namespace itk

#endif
