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
#ifndef itkElectronicCleansingImageFilter_h
#define itkElectronicCleansingImageFilter_h

#include "LinesOfCurvatureCADExport.h"
#include "itkElectronicCleansing.h"
#include "itkImageToImageFilter.h"

namespace itk {

/** \class ElectronicCleansingImageFilter
 * \brief Electronic cleansing of fecal tagging: CT volume + lumen mask in, cleansed volume out.
 *
 * A thin adapter over LinesOfCurvature::CleanseTaggedMaterial (method and parameters documented there and in the
 * README) so that the cleansing composes in an ITK pipeline and reports ProgressEvents.  Input 0 is the CT volume
 * (HU), the named input "LumenMask" the colon lumen on the same grid (LinesOfCurvature::SegmentColonLumen).
 * The output is the cleansed volume; when nothing was cleansed it shares the input's pixels (as an in-place filter
 * would).  GetCleansedLumen() is the lumen grown by the cleansed air, GetReport() what was found and done.
 * \ingroup LinesOfCurvature
 */
class LinesOfCurvatureCAD_EXPORT ElectronicCleansingImageFilter
    : public ImageToImageFilter<Image<float, 3>, Image<float, 3>>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(ElectronicCleansingImageFilter);
  using Self = ElectronicCleansingImageFilter;
  using Superclass = ImageToImageFilter<Image<float, 3>, Image<float, 3>>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  itkNewMacro(Self);
  itkTypeMacro(ElectronicCleansingImageFilter, ImageToImageFilter);

  using ImageType = Image<float, 3>;
  using MaskImageType = LinesOfCurvature::LumenMaskImageType;
  using ParametersType = LinesOfCurvature::ElectronicCleansingParameters;
  using ReportType = LinesOfCurvature::ElectronicCleansingResult;

  void
  SetLumenMask(const MaskImageType * mask);
  const MaskImageType *
  GetLumenMask() const;

  void
  SetParameters(const ParametersType & parameters)
  {
    m_Parameters = parameters;
    this->Modified();
  }
  const ParametersType &
  GetParameters() const
  {
    return m_Parameters;
  }

  /** The lumen with the cleansed air added (after Update()). */
  const MaskImageType *
  GetCleansedLumen() const
  {
    return m_Report.Lumen.GetPointer();
  }
  /** The tagged bodies, the decisions, the volume cleansed, the measured blur (after Update(); its Image and Lumen
   * are the output and GetCleansedLumen()). */
  const ReportType &
  GetReport() const
  {
    return m_Report;
  }

protected:
  ElectronicCleansingImageFilter();
  ~ElectronicCleansingImageFilter() override = default;
  void
  GenerateInputRequestedRegion() override;
  void
  EnlargeOutputRequestedRegion(DataObject * output) override;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  ParametersType m_Parameters;
  ReportType     m_Report;
};

} // end namespace itk

#endif
