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
#ifndef itkPolypCandidateDetector_h
#define itkPolypCandidateDetector_h

#include "itkProcessObject.h"
#include "itkImage.h"
#include "itkSimpleDataObjectDecorator.h"
#include "itkPolypCandidateRegions.h"

#include <vector>

namespace itk {

/** \class PolypCandidateDetector
 * \brief Polyp candidate pre-detection on the colon wall by shape index and curvedness.
 *
 * The first stage of the paper's CAD protocol (§6.1), after Yoshida and Naeppi's volumetric shape
 * index: suspect places on the colon wall are patches whose iso-surface is cap-shaped.
 *
 * 1. Wall band: the voxels on the tissue side (value >= IsoValue) of the iso-surface, within BandRadius
 *    voxels of a crossing of IsoValue between face neighbours (LinesOfCurvature::IsoCrossingBand), and
 *    within LumenDilation voxels of the lumen mask.  Only the colon's own wall is kept: the skin, bone
 *    and other air bodies are not near the lumen.
 * 2. Principal curvatures of the iso-surfaces in that band only (LinesOfCurvature::ComputeBandGeometry, the
 *    narrow-band mode of PrincipalCurvatureImageFilter, at Sigma), kept for the band's voxels alone: no
 *    full-volume Hessian or curvature image is ever made.  Shape index and curvedness
 *    (LinesOfCurvature::ShapeIndex, Curvedness) per band voxel.
 * 3. Seeds (SI >= SeedShapeIndex, curvedness in [MinimumSeedCurvedness, MaximumSeedCurvedness]),
 *    hysteresis growth over 26-connected band voxels with SI >= GrowthShapeIndex and curvedness >=
 *    MinimumGrowthCurvedness, merging of regions whose centres are closer than MergeDistance, and
 *    removal of regions outside [MinimumVolume, MaximumVolume] or wider than MaximumExtent
 *    (LinesOfCurvature::GroupCandidateRegions).
 *
 * Inputs: 0, the CT volume (HU); "LumenMask", the lumen (non-zero inside) on the same grid, e.g. from
 * LinesOfCurvature::SegmentColonLumen.  Output 0: the candidate list (SimpleDataObjectDecorator of
 * std::vector<LinesOfCurvature::PolypCandidate>), centres in physical mm (LPS).
 *
 * Parameters (unit, default, range):
 * - Sigma: Gaussian scale of the derivatives, mm, 2.0 (paper §4.2.1), > 0.
 * - IsoValue: the wall's iso-value, HU, -650, between air and tissue.
 * - BandRadius: voxels by which the iso-crossing voxels are dilated, 1, 0..8.
 * - LumenDilation: voxels by which the lumen is dilated to reach its wall, 3, 1..16.  The lumen mask of
 *   SegmentColonLumen stops at -800 HU, about one voxel short of the -650 HU surface.
 * - SeedShapeIndex 0.9, MinimumSeedCurvedness 0.04 1/mm, MaximumSeedCurvedness 1.0 1/mm,
 *   GrowthShapeIndex 0.8, MinimumGrowthCurvedness 0.04 1/mm, MergeDistance 10 mm, MinimumVolume 10 mm^3,
 *   MaximumVolume 4000 mm^3, MaximumExtent 40 mm: see LinesOfCurvature::CandidateRegionParameters.
 *
 * Results do not depend on the number of threads.  Missing inputs, a mask of another size or a parameter
 * out of range raise an itk::ExceptionObject with a one-line message.
 *
 * \ingroup LinesOfCurvature
 */
template <typename TInputImage>
class ITK_TEMPLATE_EXPORT PolypCandidateDetector : public ProcessObject
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(PolypCandidateDetector);

  using Self = PolypCandidateDetector;
  using Superclass = ProcessObject;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(PolypCandidateDetector, ProcessObject);

  static constexpr unsigned int ImageDimension = TInputImage::ImageDimension;
  static_assert(ImageDimension == 3, "PolypCandidateDetector works on 3-D volumes");

  using InputImageType = TInputImage;
  using MaskImageType = Image<unsigned char, ImageDimension>;
  using CandidateType = LinesOfCurvature::PolypCandidate;
  using CandidateListType = std::vector<CandidateType>;
  using CandidateListObjectType = SimpleDataObjectDecorator<CandidateListType>;
  using DataObjectPointerArraySizeType = typename Superclass::DataObjectPointerArraySizeType;
  using Superclass::MakeOutput;
  using Superclass::SetInput;

  /** The CT volume. */
  void
  SetInput(const InputImageType * image);
  const InputImageType *
  GetInput() const;
  /** The lumen mask (non-zero inside the lumen), on the input's grid. */
  void
  SetLumenMask(const MaskImageType * mask);
  const MaskImageType *
  GetLumenMask() const;

  /** The candidates of the last update. */
  const CandidateListType &
  GetCandidates() const;
  CandidateListObjectType *
  GetCandidatesOutput();

  itkSetMacro(Sigma, double);
  itkGetConstMacro(Sigma, double);
  itkSetMacro(IsoValue, double);
  itkGetConstMacro(IsoValue, double);
  itkSetClampMacro(BandRadius, unsigned int, 0, 8);
  itkGetConstMacro(BandRadius, unsigned int);
  itkSetClampMacro(LumenDilation, unsigned int, 1, 16);
  itkGetConstMacro(LumenDilation, unsigned int);
  itkSetMacro(SeedShapeIndex, double);
  itkGetConstMacro(SeedShapeIndex, double);
  itkSetMacro(MinimumSeedCurvedness, double);
  itkGetConstMacro(MinimumSeedCurvedness, double);
  itkSetMacro(MaximumSeedCurvedness, double);
  itkGetConstMacro(MaximumSeedCurvedness, double);
  itkSetMacro(GrowthShapeIndex, double);
  itkGetConstMacro(GrowthShapeIndex, double);
  itkSetMacro(MinimumGrowthCurvedness, double);
  itkGetConstMacro(MinimumGrowthCurvedness, double);
  itkSetMacro(MergeDistance, double);
  itkGetConstMacro(MergeDistance, double);
  itkSetMacro(MinimumVolume, double);
  itkGetConstMacro(MinimumVolume, double);
  itkSetMacro(MaximumVolume, double);
  itkGetConstMacro(MaximumVolume, double);
  itkSetMacro(MaximumExtent, double);
  itkGetConstMacro(MaximumExtent, double);

  /** All grouping thresholds at once. */
  void
  SetRegionParameters(const LinesOfCurvature::CandidateRegionParameters & parameters);
  LinesOfCurvature::CandidateRegionParameters
  GetRegionParameters() const;

  /** Wall-band voxels whose curvature was computed in the last update. */
  itkGetConstMacro(NumberOfBandVoxels, SizeValueType);
  /** Band voxels that were seeds in the last update. */
  itkGetConstMacro(NumberOfSeedVoxels, SizeValueType);

protected:
  PolypCandidateDetector();
  ~PolypCandidateDetector() override = default;

  DataObject::Pointer
  MakeOutput(DataObjectPointerArraySizeType idx) override;
  void
  VerifyPreconditions() ITKv5_CONST override;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  double        m_Sigma{ 2.0 };
  double        m_IsoValue{ -650.0 };
  unsigned int  m_BandRadius{ 1 };
  unsigned int  m_LumenDilation{ 3 };
  double        m_SeedShapeIndex{ LinesOfCurvature::CandidateRegionParameters{}.SeedShapeIndex };
  double        m_MinimumSeedCurvedness{ LinesOfCurvature::CandidateRegionParameters{}.MinimumSeedCurvedness };
  double        m_MaximumSeedCurvedness{ LinesOfCurvature::CandidateRegionParameters{}.MaximumSeedCurvedness };
  double        m_GrowthShapeIndex{ LinesOfCurvature::CandidateRegionParameters{}.GrowthShapeIndex };
  double        m_MinimumGrowthCurvedness{ LinesOfCurvature::CandidateRegionParameters{}.MinimumGrowthCurvedness };
  double        m_MergeDistance{ LinesOfCurvature::CandidateRegionParameters{}.MergeDistance };
  double        m_MinimumVolume{ LinesOfCurvature::CandidateRegionParameters{}.MinimumVolume };
  double        m_MaximumVolume{ LinesOfCurvature::CandidateRegionParameters{}.MaximumVolume };
  double        m_MaximumExtent{ LinesOfCurvature::CandidateRegionParameters{}.MaximumExtent };
  SizeValueType m_NumberOfBandVoxels{ 0 };
  SizeValueType m_NumberOfSeedVoxels{ 0 };
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkPolypCandidateDetector.hxx"
#endif

#endif
