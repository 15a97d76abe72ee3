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
#ifndef itkCurvatureStreamlineSource_h
#define itkCurvatureStreamlineSource_h

#include "itkCurvatureLineTracer.h"
#include "itkProcessObject.h"
#include "itkStreamlineSet.h"

#include <sstream>
#include <vector>

namespace itk {

/** \class CurvatureStreamlineSource
 * \brief Lines of curvature on the implicit iso-surface of a scalar image, with curvature-controlled
 * seeding and spacing (paper §4.2.2-4.2.3): image in, StreamlineSet out.
 *
 * A thin ITK adapter over LinesOfCurvature::CurvatureLineTracer (see there for the method): it
 * builds a GaussianDerivativeField and an IsoSurfaceEvaluator over the input, derives the defaults
 * from the voxel's longest diagonal D, and traces the requested families in parallel with the
 * process object's multi-threader (one family per work item; each family is traced sequentially, so
 * the result does not depend on the number of threads).
 *
 * Parameters (lengths in mm, physical LPS points):
 * - IsoValue: iso-value of the surface, default -650 (HU).
 * - Sigma: Gaussian scale of the derivatives, default 2 mm, > 0 (§4.2.1).
 * - Families: Maximum (e1), Minimum (e2) or Both (default).
 * - Integrator: Euler (default, the paper), RungeKutta2, RungeKutta4.
 * - Interpolation: Linear (default, the paper) or Cubic.
 * - SurfaceSource: Input (default: project onto the input's own iso-surface) or Smoothed.
 * - Center (required unless SeedPoints are given) and Radius (default 16 mm, > 0): the patch; tracing
 *   stops at its boundary, and the centre projected onto the surface is the first seed.  Without a
 *   centre the given seeds are traced over the whole image.
 * - SeedPoints: explicit first seeds, used instead of the centre (each projected onto the surface).
 * - ProjectionStep d (default D/20), EpsilonL (default D/10), MaximumStep Lmax (default 0.3 mm),
 *   Epsilon1 (default D/10), MaximumSpacing (clamp of d_s and d_v where |k| -> 0; default d_s at
 *   |k| = 1/16 per mm): a value of 0 selects the default.
 * - Seeding: CurvatureControlled (default) or EvenlySpaced with EvenSpacing (default 2 mm).
 * - UmbilicTolerance (default 0.02), MaximumStepsPerHalf (default 2000), MaximumStreamlines per family
 *   (default 1000).
 * - Termination: Paper (default: a line goes on past its own earlier points and ends where it retraces itself,
 *   within RetraceDistance, default D/10 (0 selects it)) or Closure (a line ends where it first closes);
 *   ClosureDistance (default 1 mm) and ClosureArcLength (default 5 mm) judge closure (§5.2).
 *
 * Bad parameters (radius <= 0, no centre and no seeds, a patch that does not meet the image) raise an
 * exception with a one-line message; a centre with no surface nearby, or a flat image, gives an empty
 * set whose family summaries say why.
 *
 * \ingroup LinesOfCurvature */
template <typename TInputImage>
class ITK_TEMPLATE_EXPORT CurvatureStreamlineSource : public ProcessObject
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CurvatureStreamlineSource);

  using Self = CurvatureStreamlineSource;
  using Superclass = ProcessObject;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  using InputImageType = TInputImage;
  using OutputType = StreamlineSet;
  using PointType = typename InputImageType::PointType;
  using FamilySelectionType = LinesOfCurvature::StreamlineFamilySelection;
  using IntegratorType = LinesOfCurvature::IntegratorType;
  using InterpolationType = LinesOfCurvature::InterpolationMode;
  using SurfaceSourceType = LinesOfCurvature::SurfaceSource;
  using SeedingType = LinesOfCurvature::SeedingMode;
  using TerminationType = LinesOfCurvature::TerminationRule;

  static_assert(InputImageType::ImageDimension == 3, "CurvatureStreamlineSource works on 3-D images");

  itkNewMacro(Self);
  itkTypeMacro(CurvatureStreamlineSource, ProcessObject);

  using Superclass::SetInput;
  void
  SetInput(const InputImageType * image);
  const InputImageType *
  GetInput() const;

  OutputType *
  GetOutput();

  itkSetMacro(IsoValue, double);
  itkGetConstMacro(IsoValue, double);
  itkSetMacro(Sigma, double);
  itkGetConstMacro(Sigma, double);
  itkSetEnumMacro(Families, FamilySelectionType);
  itkGetEnumMacro(Families, FamilySelectionType);
  itkSetEnumMacro(Integrator, IntegratorType);
  itkGetEnumMacro(Integrator, IntegratorType);
  itkSetEnumMacro(Interpolation, InterpolationType);
  itkGetEnumMacro(Interpolation, InterpolationType);
  itkSetEnumMacro(SurfaceSource, SurfaceSourceType);
  itkGetEnumMacro(SurfaceSource, SurfaceSourceType);

  /** The patch centre; setting it makes tracing stop at the patch boundary. */
  void
  SetCenter(const PointType & center)
  {
    if (!m_CenterSet || center != m_Center)
    {
      m_Center = center;
      m_CenterSet = true;
      this->Modified();
    }
  }
  itkGetConstReferenceMacro(Center, PointType);
  itkGetConstMacro(CenterSet, bool);
  /** Forgets the centre: the seed points are then traced over the whole image. */
  void
  UnsetCenter()
  {
    if (m_CenterSet)
    {
      m_CenterSet = false;
      this->Modified();
    }
  }
  itkSetMacro(Radius, double);
  itkGetConstMacro(Radius, double);

  void
  SetSeedPoints(const std::vector<PointType> & seeds)
  {
    m_SeedPoints = seeds;
    this->Modified();
  }
  const std::vector<PointType> &
  GetSeedPoints() const
  {
    return m_SeedPoints;
  }

  itkSetMacro(ProjectionStep, double);
  itkGetConstMacro(ProjectionStep, double);
  itkSetMacro(EpsilonL, double);
  itkGetConstMacro(EpsilonL, double);
  itkSetMacro(MaximumStep, double);
  itkGetConstMacro(MaximumStep, double);
  itkSetMacro(Epsilon1, double);
  itkGetConstMacro(Epsilon1, double);
  itkSetMacro(MaximumSpacing, double);
  itkGetConstMacro(MaximumSpacing, double);
  itkSetEnumMacro(Seeding, SeedingType);
  itkGetEnumMacro(Seeding, SeedingType);
  itkSetMacro(EvenSpacing, double);
  itkGetConstMacro(EvenSpacing, double);
  itkSetMacro(UmbilicTolerance, double);
  itkGetConstMacro(UmbilicTolerance, double);
  itkSetMacro(MaximumStepsPerHalf, unsigned int);
  itkGetConstMacro(MaximumStepsPerHalf, unsigned int);
  itkSetMacro(MaximumStreamlines, unsigned int);
  itkGetConstMacro(MaximumStreamlines, unsigned int);
  itkSetEnumMacro(Termination, TerminationType);
  itkGetEnumMacro(Termination, TerminationType);
  itkSetMacro(RetraceDistance, double);
  itkGetConstMacro(RetraceDistance, double);
  itkSetMacro(ClosureDistance, double);
  itkGetConstMacro(ClosureDistance, double);
  itkSetMacro(ClosureArcLength, double);
  itkGetConstMacro(ClosureArcLength, double);

  /** The tracer parameters the last Update used (after the defaults were derived from the voxel size). */
  const LinesOfCurvature::CurvatureLineTracerParameters &
  GetTracerParameters() const
  {
    return m_TracerParameters;
  }

  using Superclass::MakeOutput;
  DataObjectPointer
  MakeOutput(DataObjectPointerArraySizeType idx) override;

protected:
  CurvatureStreamlineSource();
  ~CurvatureStreamlineSource() override = default;

  void
  GenerateInputRequestedRegion() override;
  void
  GenerateOutputInformation() override
  {} // a streamline set carries no meta-information
  /** Checks the input and the parameters before any work: one-line errors. */
  void
  VerifyPreconditions() ITKv5_CONST override;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  /** Throws an ExceptionObject whose description is just the one-line message made of `parts` (no class
   * and address prefix: the command line prints it as it is). */
  template <typename... TParts>
  [[noreturn]] static void
  Fail(const TParts &... parts)
  {
    std::ostringstream message;
    (message << ... << parts);
    throw ExceptionObject(__FILE__, __LINE__, message.str(), "CurvatureStreamlineSource");
  }

  double                 m_IsoValue{ -650.0 };
  double                 m_Sigma{ 2.0 };
  FamilySelectionType    m_Families{ FamilySelectionType::Both };
  IntegratorType         m_Integrator{ IntegratorType::Euler };
  InterpolationType      m_Interpolation{ InterpolationType::Linear };
  SurfaceSourceType      m_SurfaceSource{ SurfaceSourceType::Input };
  PointType              m_Center{};
  bool                   m_CenterSet{ false };
  double                 m_Radius{ 16.0 };
  std::vector<PointType> m_SeedPoints;
  double                 m_ProjectionStep{ 0.0 };
  double                 m_EpsilonL{ 0.0 };
  double                 m_MaximumStep{ 0.3 };
  double                 m_Epsilon1{ 0.0 };
  double                 m_MaximumSpacing{ 0.0 };
  SeedingType            m_Seeding{ SeedingType::CurvatureControlled };
  double                 m_EvenSpacing{ 2.0 };
  double                 m_UmbilicTolerance{ 0.02 };
  unsigned int           m_MaximumStepsPerHalf{ 2000 };
  unsigned int           m_MaximumStreamlines{ 1000 };
  TerminationType        m_Termination{ TerminationType::Paper };
  double                 m_RetraceDistance{ 0.0 };
  double                 m_ClosureDistance{ 1.0 };
  double                 m_ClosureArcLength{ 5.0 };

  LinesOfCurvature::CurvatureLineTracerParameters m_TracerParameters;
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkCurvatureStreamlineSource.hxx"
#endif

#endif
