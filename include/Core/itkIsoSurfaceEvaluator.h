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
#ifndef itkIsoSurfaceEvaluator_h
#define itkIsoSurfaceEvaluator_h

#include "LinesOfCurvatureExport.h"
#include "itkGaussianDerivativeField.h"

#include <array>

namespace itk {
namespace LinesOfCurvature {
inline namespace IsoSurface {

/** How values and derivatives are interpolated between voxels. */
enum class InterpolationMode : std::uint8_t
{
  Linear = 0, ///< trilinear, as in the paper (§4.2.2)
  /** Values: cubic B-spline interpolation of the prefiltered voxels (C2, exact at the voxels); derivatives:
   * Keys cubic convolution (a = -1/2) of the derivative voxels (C1, exact on quadratics). 4 x 4 x 4 voxels. */
  Cubic = 1
};

/** Which iso-surface points are projected onto (README, Conventions and decisions). */
enum class SurfaceSource : std::uint8_t
{
  /** The input data's own interpolated iso-surface (default): no shrinkage on curved surfaces. */
  Input = 0,
  /** The Gaussian-smoothed volume's iso-surface: lies inside a convex surface by about sigma^2 / (2 r). */
  Smoothed = 1
};

LinesOfCurvature_EXPORT const char *
InterpolationModeName(InterpolationMode mode);

/** Outcome of projecting a point onto the iso-surface (§4.2.2). */
struct ProjectionResult
{
  bool                  Success{ false };
  std::array<double, 3> Point{ { 0.0, 0.0, 0.0 } };
  /** Marching steps of length d taken before the iso-value was bracketed. */
  unsigned int Steps{ 0 };
  /** Why it failed: Outside (left the image), Flat (no gradient to follow), or Valid with Success false
   * when no crossing was found within the search distance. */
  GeometryStatus Status{ GeometryStatus::Valid };
};

/** \class IsoSurfaceEvaluator
 * \brief The iso-surface geometry of paper §4.2.1 at any physical point, and the projection onto the
 * iso-surface of §4.2.2.
 *
 * Derivatives come from a GaussianDerivativeField (Gaussian sigma in mm) interpolated between voxels
 * (linear or cubic); they are turned into k1, k2, e1, e2, N by ComputeSurfaceGeometry.  Values used
 * for the projection come from the input data (default) or from the smoothed volume.
 *
 * Projection: at P the value i and gradient g are evaluated; P moves in steps of d along +g when
 * i < iso and along -g otherwise, until two consecutive values bracket the iso-value; the crossing is
 * interpolated linearly between them (the paper's formula) and then refined by up to three steps of
 * regula falsi inside the bracket.  The search gives up after a maximum distance.
 *
 * All points are physical (mm, LPS).  Thread-safe for concurrent calls. */
class LinesOfCurvature_EXPORT IsoSurfaceEvaluator
{
public:
  using PointType = std::array<double, 3>;

  IsoSurfaceEvaluator(const GaussianDerivativeField & field,
                      InterpolationMode               interpolation = InterpolationMode::Linear,
                      SurfaceSource                   source = SurfaceSource::Input,
                      const GeometryTolerances &      tolerances = {});

  const GaussianDerivativeField &
  GetField() const
  {
    return m_Field;
  }
  InterpolationMode
  GetInterpolation() const
  {
    return m_Interpolation;
  }
  SurfaceSource
  GetSurfaceSource() const
  {
    return m_Source;
  }

  /** True when the point lies inside the voxel grid (continuous index within [0, size - 1]). */
  bool
  IsInside(const PointType & point) const;

  /** Interpolated physical derivatives; false (and `out` untouched) outside the grid. */
  bool
  Derivatives(const PointType & point, SurfaceDerivatives & out) const;

  /** k1, k2, e1, e2, N at the point; status Outside beyond the grid. */
  SurfaceGeometry
  Evaluate(const PointType & point) const;

  /** The interpolated value of the surface source (input or smoothed) at a point inside the grid. */
  double
  Value(const PointType & point) const;

  /** The march of Project() takes at most this many steps (the search then ends early when
   * maximumDistance / step is larger): every projection is bounded. */
  static constexpr unsigned int MaximumProjectionSteps = 100000;

  /** Projects `point` onto the iso-surface `isoValue` with marching step `step` (mm), searching at most
   * `maximumDistance` mm and at most MaximumProjectionSteps steps. */
  ProjectionResult
  Project(const PointType & point, double isoValue, double step, double maximumDistance) const;

  /** The iso-surface point nearest to `point` within `maximumDistance` mm, found by marching in steps of
   * `step` along 128 fixed directions (a Fibonacci lattice of the sphere, about 18 degrees apart) in
   * lockstep; the first crossing met is refined as in Project().  Unlike Project() it does not follow the
   * gradient, so it also finds the surface from a point where the gradient is zero or leads away from
   * the nearest surface: the centre of a pedunculated polyp's head, where the gradient points down the
   * stalk.  Costs up to 128 times a projection; bounded by MaximumProjectionSteps steps per direction.
   * Status Outside when every direction leaves the grid first, Valid with Success false when nothing
   * is found within the distance. */
  ProjectionResult
  NearestSurfacePoint(const PointType & point, double isoValue, double step, double maximumDistance) const;

private:
  /** The start of Project() and NearestSurfacePoint(): false, with `result` final, when the point lies
   * outside the grid (Outside) or exactly on the surface (Success); else `start` = value - isoValue. */
  bool
  BeginSearch(const PointType & point, double isoValue, ProjectionResult & result, double & start) const;
  double
  RawInterpolated(const std::array<double, 3> & index) const;
  void
  ChannelsInterpolated(const std::array<double, 3> & index, double * channels) const;

  const GaussianDerivativeField & m_Field;
  InterpolationMode               m_Interpolation;
  SurfaceSource                   m_Source;
  GeometryTolerances              m_Tolerances;
};

} // end namespace IsoSurface
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
