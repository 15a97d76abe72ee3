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
#ifndef itkPrincipalCurvatureImageFilter_h
#define itkPrincipalCurvatureImageFilter_h

#include "itkImageToImageFilter.h"
#include "itkImage.h"
#include "itkVector.h"
#include "itkSurfaceCurvatureMath.h"

namespace itk {

/** \class PrincipalCurvatureImageFilter
 * \brief Principal curvatures and directions of the iso-surfaces of a scalar volume, per voxel.
 *
 * Implements paper §4.2.1 (Zhao et al., "Lines of Curvature for Polyp Detection in Virtual
 * Colonoscopy", IEEE TVCG 2006, after van Vliet and Verbeek): Gaussian derivatives of the volume give
 * the gradient g and the Hessian H at each voxel; H is rotated into a frame whose first axis is g, the
 * 2 x 2 tangent block is diagonalised, and its eigenvalues divided by -|g| are the principal curvatures
 * of the iso-surface through the voxel.  The math itself is LinesOfCurvature::ComputeSurfaceGeometry.
 *
 * Conventions: the normal N = -g / |g| points towards lower values (from tissue into the air of the
 * lumen); k1 >= k2; a convex tissue cap has k1, k2 > 0.  Everything is physical: sigma in mm, derivatives
 * per mm along the LPS axes (spacing and direction cosines honoured).
 *
 * Two ways to compute the derivatives:
 * - whole volume (default): GradientRecursiveGaussianImageFilter and
 *   HessianRecursiveGaussianImageFilter at sigma over the full image;
 * - narrow band (UseNarrowBand on): only where the iso-surface can be, i.e. within BandRadius voxels of a
 *   crossing of IsoValue by the input between face neighbours, or inside a mask image when one is set
 *   (SetMaskImage).  Derivatives there come from sampled, moment-normalised Gaussian kernels (4 sigma)
 *   applied block by block (GaussianDerivativeField); a CT scan then costs a fraction of a full-volume
 *   Hessian.  Voxels outside the band get k = 0, zero vectors and status Outside.
 *
 * Outputs:
 * - 0: k1, k2 as Image<Vector<float, 2>, 3> (1/mm);
 * - 1, 2: e1 and e2 as Image<Vector<float, 3>, 3> (unit, LPS) when ComputeDirections is on (default on);
 * - 3: the normal N as Image<Vector<float, 3>, 3> when ComputeNormals is on (default off);
 * - 4: the status (LinesOfCurvature::GeometryStatus as unsigned char: 0 ok, 1 outside the band, 2 flat,
 *   3 umbilic) as Image<unsigned char, 3>.
 *
 * Parameters:
 * - Sigma: Gaussian scale in mm, > 0, default 2.0 (the paper's choice for CT, §4.2.1).
 * - UseNarrowBand: default false.
 * - IsoValue: the iso-value in input units (HU for CT), default -650 (between air and soft tissue).
 * - BandRadius: voxels (0..16) by which the crossing voxels are dilated, default 1.
 * - MinimumGradientMagnitude: below it (input units per mm) a voxel is flat, default 1e-6.
 * - UmbilicTolerance: relative |k1 - k2| below which a voxel is umbilic, default 1e-3.
 *
 * \ingroup LinesOfCurvature
 */
template <typename TInputImage, typename TOutputImage = Image<Vector<float, 2>, TInputImage::ImageDimension>>
class ITK_TEMPLATE_EXPORT PrincipalCurvatureImageFilter : public ImageToImageFilter<TInputImage, TOutputImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(PrincipalCurvatureImageFilter);

  using Self = PrincipalCurvatureImageFilter;
  using Superclass = ImageToImageFilter<TInputImage, TOutputImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(PrincipalCurvatureImageFilter, ImageToImageFilter);

  static constexpr unsigned int ImageDimension = TInputImage::ImageDimension;
  static_assert(ImageDimension == 3, "PrincipalCurvatureImageFilter works on 3-D volumes");

  using InputImageType = TInputImage;
  using InputPixelType = typename InputImageType::PixelType;
  using OutputImageType = TOutputImage;
  using DirectionImageType = Image<Vector<float, 3>, ImageDimension>;
  using StatusImageType = Image<unsigned char, ImageDimension>;
  using MaskImageType = Image<unsigned char, ImageDimension>;
  using DataObjectPointerArraySizeType = typename Superclass::DataObjectPointerArraySizeType;
  using Superclass::MakeOutput;

  itkSetMacro(Sigma, double);
  itkGetConstMacro(Sigma, double);
  itkSetMacro(UseNarrowBand, bool);
  itkGetConstMacro(UseNarrowBand, bool);
  itkBooleanMacro(UseNarrowBand);
  itkSetMacro(IsoValue, double);
  itkGetConstMacro(IsoValue, double);
  itkSetClampMacro(BandRadius, unsigned int, 0, 16);
  itkGetConstMacro(BandRadius, unsigned int);
  itkSetMacro(ComputeDirections, bool);
  itkGetConstMacro(ComputeDirections, bool);
  itkBooleanMacro(ComputeDirections);
  itkSetMacro(ComputeNormals, bool);
  itkGetConstMacro(ComputeNormals, bool);
  itkBooleanMacro(ComputeNormals);
  itkSetMacro(MinimumGradientMagnitude, double);
  itkGetConstMacro(MinimumGradientMagnitude, double);
  itkSetMacro(UmbilicTolerance, double);
  itkGetConstMacro(UmbilicTolerance, double);

  /** Restricts the narrow band to the non-zero voxels of this mask (same grid as the input). */
  void
  SetMaskImage(const MaskImageType * mask);
  const MaskImageType *
  GetMaskImage() const;

  /** k1, k2 per voxel (1/mm). */
  OutputImageType *
  GetCurvatureOutput()
  {
    return this->GetOutput();
  }
  DirectionImageType *
  GetMaximumDirectionOutput();
  DirectionImageType *
  GetMinimumDirectionOutput();
  DirectionImageType *
  GetNormalOutput();
  StatusImageType *
  GetStatusOutput();

  /** Number of voxels whose geometry was computed in the last update (the band's size). */
  itkGetConstMacro(NumberOfComputedVoxels, SizeValueType);

protected:
  PrincipalCurvatureImageFilter();
  ~PrincipalCurvatureImageFilter() override = default;

  DataObject::Pointer
  MakeOutput(DataObjectPointerArraySizeType idx) override;

  void
  GenerateInputRequestedRegion() override;
  void
  EnlargeOutputRequestedRegion(DataObject * output) override;
  void
  VerifyPreconditions() ITKv5_CONST override;

  void
  GenerateData() override;

  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  void
  AllocateOutputs() override;
  void
  GenerateFullVolume();
  void
  GenerateNarrowBand();

  double        m_Sigma{ 2.0 };
  bool          m_UseNarrowBand{ false };
  double        m_IsoValue{ -650.0 };
  unsigned int  m_BandRadius{ 1 };
  bool          m_ComputeDirections{ true };
  bool          m_ComputeNormals{ false };
  double        m_MinimumGradientMagnitude{ 1e-6 };
  double        m_UmbilicTolerance{ 1e-3 };
  SizeValueType m_NumberOfComputedVoxels{ 0 };
};

namespace Functor {
/** Per-pixel measure of a (k1, k2) pixel: TMeasure(k1, k2), e.g. LinesOfCurvature::ShapeIndex. */
template <typename TCurvature, typename TOutput, double (*TMeasure)(double, double)>
class CurvatureMeasure
{
public:
  bool
  operator==(const CurvatureMeasure &) const
  {
    return true;
  }
  bool
  operator!=(const CurvatureMeasure &) const
  {
    return false;
  }
  TOutput
  operator()(const TCurvature & k) const
  {
    return static_cast<TOutput>(TMeasure(k[0], k[1]));
  }
};

/** Per-pixel shape index of a (k1, k2) pixel: LinesOfCurvature::ShapeIndex. */
template <typename TCurvature, typename TOutput = float>
using ShapeIndex = CurvatureMeasure<TCurvature, TOutput, &LinesOfCurvature::ShapeIndex>;

/** Per-pixel curvedness of a (k1, k2) pixel (1/mm): LinesOfCurvature::Curvedness. */
template <typename TCurvature, typename TOutput = float>
using Curvedness = CurvatureMeasure<TCurvature, TOutput, &LinesOfCurvature::Curvedness>;
} // end namespace Functor

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkPrincipalCurvatureImageFilter.hxx"
#endif

#endif
