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
#ifndef itkPolypCadFilter_h
#define itkPolypCadFilter_h

#include "LinesOfCurvatureCADExport.h"
#include "itkPolypCadPipeline.h"
#include "itkProcessObject.h"
#include "itkSimpleDataObjectDecorator.h"

#include <memory>
#include <string>

namespace itk {

/** \class PolypCadFilter
 * \brief The whole CAD run as an ITK process object: CT volume in, scored candidates out.
 *
 * A thin adapter over LinesOfCurvature::RunPolypCad (lumen segmentation, candidate pre-detection by shape
 * index and curvedness, lines of curvature on each candidate's patch (paper §4.2), features (§5), score,
 * marks) so that the run composes in an ITK pipeline and reports ITK ProgressEvents (with the stage in
 * GetCurrentStage()).  Parameters: LinesOfCurvature::PolypCadParameters, documented there.
 * Output: the result (candidates with features, streamlines, scores and marks; timings) as a decorated
 * data object.
 * \ingroup LinesOfCurvature
 */
class LinesOfCurvatureCAD_EXPORT PolypCadFilter : public ProcessObject
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(PolypCadFilter);
  using Self = PolypCadFilter;
  using Superclass = ProcessObject;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  itkNewMacro(Self);
  itkTypeMacro(PolypCadFilter, ProcessObject);

  using ImageType = Image<float, 3>;
  using ParametersType = LinesOfCurvature::PolypCadParameters;
  using ResultType = LinesOfCurvature::PolypCadResult;
  using ResultObjectType = SimpleDataObjectDecorator<std::shared_ptr<const ResultType>>;
  using DataObjectPointerArraySizeType = Superclass::DataObjectPointerArraySizeType;
  using Superclass::MakeOutput;
  using Superclass::SetInput;

  void
  SetInput(const ImageType * image);
  const ImageType *
  GetInput() const;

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

  /** The stage being run while progress events arrive: lumen, candidates, streamlines, done. */
  const std::string &
  GetCurrentStage() const
  {
    return m_CurrentStage;
  }

  /** The lumen segmentation's decisions in the last update, one line each (DescribeLumenSegmentation): also
   * after an update that failed for want of a lumen.  Empty before the lumen is segmented, and when the
   * parameters give the candidates. */
  const std::string &
  GetLumenDecisions() const
  {
    return m_LumenDecisions;
  }

  const ResultType &
  GetResult() const;
  ResultObjectType *
  GetResultOutput();

protected:
  PolypCadFilter();
  ~PolypCadFilter() override = default;
  DataObject::Pointer
  MakeOutput(DataObjectPointerArraySizeType idx) override;
  void
  GenerateInputRequestedRegion() override;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  ParametersType m_Parameters;
  std::string    m_CurrentStage;
  std::string    m_LumenDecisions;
};

} // end namespace itk

#endif
