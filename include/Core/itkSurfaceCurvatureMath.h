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
#ifndef itkSurfaceCurvatureMath_h
#define itkSurfaceCurvatureMath_h

#include "LinesOfCurvatureExport.h"
#include "itkVector.h"
#include "itkSymmetricSecondRankTensor.h"

#include <cstdint>
#include <ostream>

namespace itk {
namespace LinesOfCurvature {
inline namespace CurvatureMath {

/** Why a point has (or has no) curvature answer. */
enum class GeometryStatus : std::uint8_t
{
  Valid = 0,   ///< k1, k2, e1, e2 and N are defined.
  Outside = 1, ///< the point lies outside the image (or outside the computed band).
  Flat = 2,    ///< |grad f| is below the flatness tolerance: no surface passes here; k = 0, directions unset.
  Umbilic = 3  ///< k1 == k2 within the umbilic tolerance: k is defined, the directions are not.
};

/** "ok", "outside", "flat", "umbilic": the words the command line and the CSV files use. */
LinesOfCurvature_EXPORT const char *
GeometryStatusName(GeometryStatus status);

LinesOfCurvature_EXPORT std::ostream &
                        operator<<(std::ostream & os, GeometryStatus status);

/** Value, gradient and Hessian of the (smoothed) image at one point, in the physical (LPS) frame,
 * per mm.  The Hessian is stored as ITK's symmetric tensor (xx, xy, xz, yy, yz, zz). */
struct SurfaceDerivatives
{
  double                               Value{ 0.0 };
  Vector<double, 3>                    Gradient{ 0.0 };
  SymmetricSecondRankTensor<double, 3> Hessian{ 0.0 };
};

/** Principal curvatures and frame of the iso-surface through one point.
 *
 * Conventions (README, Conventions and decisions): the normal N = -grad f / |grad f| points from tissue (high HU) into
 * the lumen (air); k = -lambda / |grad f| with lambda the eigenvalues of the Hessian restricted to the tangent plane,
 * k1 >= k2.  A tissue cap bulging into air has k1, k2 > 0; the inner wall of an air tube of radius R has k = -1/R
 * across it.  e1 (for k1, the maximum-curvature direction) and e2 are unit tangent vectors with e1 x e2 = N; as line
 * fields their sign carries no meaning. */
struct SurfaceGeometry
{
  double            K1{ 0.0 };
  double            K2{ 0.0 };
  Vector<double, 3> E1{ 0.0 };
  Vector<double, 3> E2{ 0.0 };
  Vector<double, 3> Normal{ 0.0 };
  double            GradientMagnitude{ 0.0 };
  GeometryStatus    Status{ GeometryStatus::Outside };
};

/** Tolerances of ComputeSurfaceGeometry. */
struct GeometryTolerances
{
  /** |grad f| below this (intensity units per mm) counts as flat. */
  double MinimumGradientMagnitude{ 1e-6 };
  /** |k1 - k2| <= UmbilicTolerance * max(|k1|, |k2|) counts as umbilic, as does k1 == k2 == 0. */
  double UmbilicTolerance{ 1e-3 };
};

/** Paper §4.2.1 (van Vliet and Verbeek's iso-surface curvature): rotate the Hessian into a frame whose
 * first axis is the gradient, take the 2 x 2 block in the tangent plane, solve its eigenproblem in
 * closed form, divide the eigenvalues by -|grad f| and carry the eigenvectors back to 3-D.  This is
 * the one implementation of that math in the module: the image filter, the continuous evaluator used
 * while tracing and the tests all call it. Never returns NaN: flat points get k = 0 and status Flat. */
LinesOfCurvature_EXPORT SurfaceGeometry
ComputeSurfaceGeometry(const SurfaceDerivatives & derivatives, const GeometryTolerances & tolerances = {});

/** Koenderink's shape index, SI = 1/2 + atan((k1 + k2) / (k1 - k2)) / pi, in [0, 1]: cap 1, ridge 0.75,
 * saddle 0.5, rut 0.25, cup 0.  Umbilic points give 1 (k > 0) or 0 (k < 0); a flat point (k1 = k2 = 0)
 * gives 0.5.  Expects k1 >= k2. */
LinesOfCurvature_EXPORT double
ShapeIndex(double k1, double k2);

/** Curvedness CV = sqrt((k1^2 + k2^2) / 2) in 1/mm. */
LinesOfCurvature_EXPORT double
Curvedness(double k1, double k2);

/** Length scales of tracing and seeding (§4.2.2, §4.2.3), all in mm.  Each formula grows without bound
 * as |k| -> 0; the result is clamped to `maximum` there (and is never below 0). */
struct StepFormulas
{
  /** §4.2.2: step L = sqrt(epsL (2/|k| + epsL)): the chord of the osculating circle whose sagitta is epsL;
   * clamped to maximumStep (Lmax). */
  LinesOfCurvature_EXPORT static double
  StepLength(double k, double epsilonL, double maximumStep);

  /** §4.2.3: seed distance d_s = sqrt(eps1 (2/|k| + eps1)), clamped to maximumSpacing. */
  LinesOfCurvature_EXPORT static double
  SeedSpacing(double k, double epsilon1, double maximumSpacing);

  /** §4.2.3: eps2 = (1/|k|) (1 - sqrt((2 + |k| eps1) / (2 (1 + |k| eps1)))); tends to eps1 / 4 as k -> 0. */
  LinesOfCurvature_EXPORT static double
  ValidationError(double k, double epsilon1);

  /** §4.2.3: validation distance d_v = 2 sqrt(eps2 (2/|k| - eps2)), clamped to maximumSpacing. */
  LinesOfCurvature_EXPORT static double
  ValidationDistance(double k, double epsilon1, double maximumSpacing);
};

} // end namespace CurvatureMath
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
