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
#include "itkElectronicCleansingImageFilter.h"

namespace itk {

ElectronicCleansingImageFilter::ElectronicCleansingImageFilter()
{
  this->SetNumberOfRequiredInputs(1);
  this->AddRequiredInputName("LumenMask");
}

void
ElectronicCleansingImageFilter::SetLumenMask(const MaskImageType * mask)
{
  this->ProcessObject::SetInput("LumenMask", const_cast<MaskImageType *>(mask));
}

auto
ElectronicCleansingImageFilter::GetLumenMask() const -> const MaskImageType *
{
  return itkDynamicCastInDebugMode<const MaskImageType *>(this->ProcessObject::GetInput("LumenMask"));
}

void
ElectronicCleansingImageFilter::GenerateInputRequestedRegion()
{
  Superclass::GenerateInputRequestedRegion();
  // The whole volume: the tagged bodies and the lumen are found over all of it.
  if (auto * input = const_cast<ImageType *>(this->GetInput()))
  {
    input->SetRequestedRegionToLargestPossibleRegion();
  }
  if (auto * mask = const_cast<MaskImageType *>(this->GetLumenMask()))
  {
    mask->SetRequestedRegionToLargestPossibleRegion();
  }
}

void
ElectronicCleansingImageFilter::EnlargeOutputRequestedRegion(DataObject * output)
{
  Superclass::EnlargeOutputRequestedRegion(output);
  output->SetRequestedRegionToLargestPossibleRegion();
}

void
ElectronicCleansingImageFilter::GenerateData()
{
  m_Report = LinesOfCurvature::CleanseTaggedMaterial(
    this->GetInput(), this->GetLumenMask(), m_Parameters, [this](double fraction) {
      this->UpdateProgress(static_cast<float>(fraction));
    });
  // The cleansed volume, or the input's own pixels when nothing was cleansed.
  this->GraftOutput(const_cast<ImageType *>(m_Report.Image.GetPointer()));
}

void
ElectronicCleansingImageFilter::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  const auto & p = m_Parameters;
  os << indent << "TaggedThreshold: " << p.TaggedThreshold << " HU\n"
     << indent << "MinimumTaggedHU: " << p.MinimumTaggedHU << " HU\n"
     << indent << "DenseCeiling: " << p.DenseCeiling << " HU\n"
     << indent << "TissueHU: " << p.TissueHU << " HU\n"
     << indent << "AirHU: " << p.AirHU << " HU\n"
     << indent << "PresmoothingSigma: " << p.PresmoothingSigma << " mm\n"
     << indent << "GradientSeparation: " << p.GradientSeparation << "\n"
     << indent << "BlurSigma: " << p.BlurSigma << " mm (0: measured)\n"
     << indent << "DefaultTaggingHU: " << p.DefaultTaggingHU << " HU\n"
     << indent << "MinimumVolume: " << p.MinimumVolume << " mm^3\n"
     << indent << "MinimumContactVoxels: " << p.MinimumContactVoxels << "\n"
     << indent << "MinimumContactFraction: " << p.MinimumContactFraction << "\n"
     << indent << "SureContactVoxels: " << p.SureContactVoxels << "\n"
     << indent << "ResidueHU: " << p.ResidueHU << " HU\n"
     << indent << "MaximumResidueVoxels: " << p.MaximumResidueVoxels << "\n"
     << indent << "LumenAirThreshold: " << p.LumenAirThreshold << " HU\n"
     << indent << "CompleteLevelBand: " << (p.CompleteLevelBand ? "on" : "off") << "\n"
     << indent << "Report: " << m_Report.Bodies.size() << " tagged bodies, " << m_Report.CleansedVolumeMM3
     << " mm^3 cleansed, blur " << m_Report.BlurSigma << " mm (" << m_Report.SliceBlurSigma
     << " mm across the slices)\n";
}

} // end namespace itk
