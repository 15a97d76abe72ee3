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
#ifndef itkShapeIndexImageFilter_h
#define itkShapeIndexImageFilter_h

#include "itkUnaryFunctorImageFilter.h"
#include "itkPrincipalCurvatureImageFilter.h"

namespace itk {

/** \class ShapeIndexImageFilter
 * \brief Koenderink's shape index of a (k1, k2) curvature image, in [0, 1] (cap 1, saddle 0.5, cup 0).
 *
 * Input: the curvature output of PrincipalCurvatureImageFilter. Used by the candidate pre-detection
 * (Yoshida and Naeppi's volumetric shape index, paper §6.1).
 * \ingroup LinesOfCurvature
 */
template <typename TInputImage, typename TOutputImage>
class ShapeIndexImageFilter
    : public UnaryFunctorImageFilter<
        TInputImage,
        TOutputImage,
        Functor::ShapeIndex<typename TInputImage::PixelType, typename TOutputImage::PixelType>>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(ShapeIndexImageFilter);
  using Self = ShapeIndexImageFilter;
  using Superclass =
    UnaryFunctorImageFilter<TInputImage,
                            TOutputImage,
                            Functor::ShapeIndex<typename TInputImage::PixelType, typename TOutputImage::PixelType>>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  itkNewMacro(Self);
  itkTypeMacro(ShapeIndexImageFilter, UnaryFunctorImageFilter);

protected:
  ShapeIndexImageFilter() = default;
  ~ShapeIndexImageFilter() override = default;
};

/** \class CurvednessImageFilter
 * \brief Curvedness sqrt((k1^2 + k2^2) / 2) of a (k1, k2) curvature image, in 1/mm.
 * \ingroup LinesOfCurvature
 */
template <typename TInputImage, typename TOutputImage>
class CurvednessImageFilter
    : public UnaryFunctorImageFilter<
        TInputImage,
        TOutputImage,
        Functor::Curvedness<typename TInputImage::PixelType, typename TOutputImage::PixelType>>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CurvednessImageFilter);
  using Self = CurvednessImageFilter;
  using Superclass =
    UnaryFunctorImageFilter<TInputImage,
                            TOutputImage,
                            Functor::Curvedness<typename TInputImage::PixelType, typename TOutputImage::PixelType>>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  itkNewMacro(Self);
  itkTypeMacro(CurvednessImageFilter, UnaryFunctorImageFilter);

protected:
  CurvednessImageFilter() = default;
  ~CurvednessImageFilter() override = default;
};

} // end namespace itk

#endif
