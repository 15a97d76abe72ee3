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
#ifndef itkColonPhantomImageSource_h
#define itkColonPhantomImageSource_h

#include "itkColonPhantomModel.h"
#include "itkImage.h"
#include "itkImageSource.h"

#include <memory>

namespace itk {

/** \class ColonPhantomImageSource
 * \brief A synthetic CT colonography scan with known polyps: the embedded test data of the CAD pipeline.
 *
 * An ITK source over LinesOfCurvature::ColonPhantomModel (see there for the scene): a colon segment of
 * air (-1000 HU) along a curved centreline, lumen 40..60 mm across, in a soft-tissue wall (40 HU) inside
 * fat (-100 HU) inside a body outline in outside air; haustral folds; sessile, pedunculated and flat
 * polyps; stool balls (some tagged), wall bumps, fold ends and a rectal tube as false-positive mimics;
 * partial volume at every edge and Gaussian noise.  These are the polyps and false candidates of the
 * CAD protocol of the paper (Zhao et al., IEEE TVCG 2006, §6.1).  The truth (every polyp and mimic) is
 * GetModel().GetPolyps() / GetMimics(), or WriteTruth(fileName) as JSON.
 *
 * The output is an axial volume in LPS with identity direction cosines, centred on the origin, in HU
 * (rounded and clamped for an integer pixel type).  It is the same for a seed whatever the number of
 * threads: each voxel's noise is a hash of the seed and its index.
 *
 * Parameters (lengths in mm, attenuations in HU):
 * - Seed: any 64-bit value, default 1.
 * - NumberOfPolyps: 0..100, default 8.
 * - Size: voxels, 8..4096 per axis, default 320 x 320 x 200 (246 x 246 x 320 mm at the default spacing:
 *   an abdomen cross-section holding a colon segment of about 240 mm with eight polyps).
 * - Spacing: 0.05..10 mm, default 0.77 x 0.77 x 1.6 (the paper's scans, §4.3, §6.1).
 * - NoiseSigma: standard deviation of the noise, 0..1000 HU, default 20.
 * - NoiseCorrelation: in-plane Gaussian correlation length of the noise, 0..5 mm, default 0 (white).
 * - EdgeBlur: sigma of the scanner's point spread, (0, 5] mm, default 0.6.
 * - MinimumPolypDiameter, MaximumPolypDiameter: 1 <= min <= max <= 30 mm, default 3 and 15.
 * - NumberOfStoolBalls: 0..100, default 4 (every second one tagged at 300..600 HU).
 * - NumberOfBumps: 0..100, default 3.
 * - RectalTube: default true.
 * - AirHU -1000, FatHU -100, SoftTissueHU 40, PolypHU 50 (defaults); WallThickness 0.5..10 mm, default 2.5.
 * - FluidDepth: tagged fluid pooled on the dependent (posterior) wall, 0..40 mm, default 0 (none);
 *   FluidHU default 450.
 *
 * The randomized family (Randomize on): every condition of the scan is drawn from the Seed within the ranges of
 * the Stratum (a name of LinesOfCurvature::PhantomStrata(), default "standard"; "any" draws the stratum too)
 * by LinesOfCurvature::DrawPhantomConditions, and the parameters above are not used: the grid (size, spacing,
 * direction cosines of an axial, coronal or sagittal acquisition of a supine or prone, head- or feet-first
 * patient), the blur, the noise and the scene all come from the conditions, which the truth lists.  The
 * voxels are whole HU (rounded) for every pixel type.  The same seed and stratum give the same volume
 * whatever the number of threads.
 *
 * \ingroup LinesOfCurvature
 */
template <typename TOutputImage = Image<float, 3>>
class ITK_TEMPLATE_EXPORT ColonPhantomImageSource : public ImageSource<TOutputImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(ColonPhantomImageSource);

  using Self = ColonPhantomImageSource;
  using Superclass = ImageSource<TOutputImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(ColonPhantomImageSource, ImageSource);

  using OutputImageType = TOutputImage;
  using OutputPixelType = typename OutputImageType::PixelType;
  using OutputImageRegionType = typename OutputImageType::RegionType;
  using SizeType = typename OutputImageType::SizeType;
  using SpacingType = typename OutputImageType::SpacingType;
  static constexpr unsigned int ImageDimension = OutputImageType::ImageDimension;
  static_assert(ImageDimension == 3, "ColonPhantomImageSource makes 3-D volumes");

  itkSetMacro(Seed, std::uint64_t);
  itkGetConstMacro(Seed, std::uint64_t);
  itkSetMacro(NumberOfPolyps, unsigned int);
  itkGetConstMacro(NumberOfPolyps, unsigned int);
  itkSetMacro(Size, SizeType);
  itkGetConstReferenceMacro(Size, SizeType);
  itkSetMacro(Spacing, SpacingType);
  itkGetConstReferenceMacro(Spacing, SpacingType);
  itkSetMacro(NoiseSigma, double);
  itkGetConstMacro(NoiseSigma, double);
  itkSetMacro(NoiseCorrelation, double);
  itkGetConstMacro(NoiseCorrelation, double);
  itkSetMacro(EdgeBlur, double);
  itkGetConstMacro(EdgeBlur, double);
  itkSetMacro(MinimumPolypDiameter, double);
  itkGetConstMacro(MinimumPolypDiameter, double);
  itkSetMacro(MaximumPolypDiameter, double);
  itkGetConstMacro(MaximumPolypDiameter, double);
  itkSetMacro(NumberOfStoolBalls, unsigned int);
  itkGetConstMacro(NumberOfStoolBalls, unsigned int);
  itkSetMacro(NumberOfBumps, unsigned int);
  itkGetConstMacro(NumberOfBumps, unsigned int);
  itkSetMacro(RectalTube, bool);
  itkGetConstMacro(RectalTube, bool);
  itkBooleanMacro(RectalTube);
  itkSetMacro(AirHU, double);
  itkGetConstMacro(AirHU, double);
  itkSetMacro(FatHU, double);
  itkGetConstMacro(FatHU, double);
  itkSetMacro(SoftTissueHU, double);
  itkGetConstMacro(SoftTissueHU, double);
  itkSetMacro(PolypHU, double);
  itkGetConstMacro(PolypHU, double);
  itkSetMacro(WallThickness, double);
  itkGetConstMacro(WallThickness, double);
  itkSetMacro(FluidDepth, double);
  itkGetConstMacro(FluidDepth, double);
  itkSetMacro(FluidHU, double);
  itkGetConstMacro(FluidHU, double);
  /** Draw the scan from the randomized family (default off: the fixed phantom of the parameters above). */
  itkSetMacro(Randomize, bool);
  itkGetConstMacro(Randomize, bool);
  itkBooleanMacro(Randomize);
  /** The stratum of the randomized family, default "standard". */
  itkSetStringMacro(Stratum);
  itkGetStringMacro(Stratum);
  /** Explicit conditions of a randomized scan (e.g. read back from a truth.json with ConditionsFromJson, or
   * drawn with another voxel budget): from then on they are used instead of Seed, Stratum and Randomize. */
  void
  SetConditions(const LinesOfCurvature::ColonPhantomConditions & conditions)
  {
    m_Conditions = std::make_shared<const LinesOfCurvature::ColonPhantomConditions>(conditions);
    this->Modified();
  }

  /** The parameters as the model takes them. */
  LinesOfCurvature::ColonPhantomParameters
  GetParameters() const;

  /** The scene of the current parameters (built on first use and again after a parameter changes);
   * throws itk::ExceptionObject when the parameters are invalid. */
  const LinesOfCurvature::ColonPhantomModel &
  GetModel();

  /** Writes the truth of the current parameters (every polyp and mimic) as JSON, atomically. */
  void
  WriteTruth(const std::string & fileName);

protected:
  ColonPhantomImageSource();
  ~ColonPhantomImageSource() override = default;

  void
  GenerateOutputInformation() override;
  /** The randomized family adds its noise to the whole volume after the threaded fill. */
  void
  GenerateData() override;
  void
  DynamicThreadedGenerateData(const OutputImageRegionType & region) override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  std::uint64_t m_Seed{ 1 };
  unsigned int  m_NumberOfPolyps{ 8 };
  SizeType      m_Size;
  SpacingType   m_Spacing;
  double        m_NoiseSigma{ 20.0 };
  double        m_NoiseCorrelation{ 0.0 };
  double        m_EdgeBlur{ 0.6 };
  double        m_MinimumPolypDiameter{ 3.0 };
  double        m_MaximumPolypDiameter{ 15.0 };
  unsigned int  m_NumberOfStoolBalls{ 4 };
  unsigned int  m_NumberOfBumps{ 3 };
  bool          m_RectalTube{ true };
  double        m_AirHU{ -1000.0 };
  double        m_FatHU{ -100.0 };
  double        m_SoftTissueHU{ 40.0 };
  double        m_PolypHU{ 50.0 };
  double        m_WallThickness{ 2.5 };
  double        m_FluidDepth{ 0.0 };
  double        m_FluidHU{ 450.0 };
  bool          m_Randomize{ false };
  std::string   m_Stratum{ "standard" };

  std::shared_ptr<const LinesOfCurvature::ColonPhantomConditions> m_Conditions;

  std::shared_ptr<const LinesOfCurvature::ColonPhantomModel> m_Model;
  ModifiedTimeType                                           m_ModelTime{ 0 };
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkColonPhantomImageSource.hxx"
#endif

#endif
