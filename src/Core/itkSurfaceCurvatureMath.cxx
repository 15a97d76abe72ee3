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
#include "itkSurfaceCurvatureMath.h"
#include "itkEnumNameTable.h"

#include "itkMath.h"

#include <algorithm>
#include <cmath>

namespace itk {
namespace LinesOfCurvature {
inline namespace CurvatureMath {

const char *
GeometryStatusName(GeometryStatus status)
{
  using S = GeometryStatus;
  static constexpr NamedEnumerator<S> names[] = {
    { S::Valid, "ok" }, { S::Outside, "outside" }, { S::Flat, "flat" }, { S::Umbilic, "umbilic" }
  };
  return NameInTable(names, status);
}

std::ostream &
operator<<(std::ostream & os, GeometryStatus status)
{
  return os << GeometryStatusName(status);
}

namespace {
using Vec3 = Vector<double, 3>;

/** H * a for the symmetric tensor H. */
Vec3
Apply(const SymmetricSecondRankTensor<double, 3> & h, const Vec3 & a)
{
  Vec3 r;
  r[0] = h(0, 0) * a[0] + h(0, 1) * a[1] + h(0, 2) * a[2];
  r[1] = h(1, 0) * a[0] + h(1, 1) * a[1] + h(1, 2) * a[2];
  r[2] = h(2, 0) * a[0] + h(2, 1) * a[1] + h(2, 2) * a[2];
  return r;
}

/** A unit vector orthogonal to the unit vector n, built from the axis least aligned with n. */
Vec3
AnyOrthogonal(const Vec3 & n)
{
  Vec3         axis(0.0);
  unsigned int smallest = 0;
  for (unsigned int i = 1; i < 3; ++i)
  {
    if (std::abs(n[i]) < std::abs(n[smallest]))
    {
      smallest = i;
    }
  }
  axis[smallest] = 1.0;
  Vec3 u = CrossProduct(n, axis);
  u.Normalize();
  return u;
}
} // namespace

SurfaceGeometry
ComputeSurfaceGeometry(const SurfaceDerivatives & derivatives, const GeometryTolerances & tolerances)
{
  SurfaceGeometry out;
  const double    gradientMagnitude = derivatives.Gradient.GetNorm();
  out.GradientMagnitude = gradientMagnitude;
  if (!(gradientMagnitude > tolerances.MinimumGradientMagnitude) || !std::isfinite(gradientMagnitude))
  {
    out.Status = GeometryStatus::Flat;
    return out;
  }

  // The gradient frame: n along grad f, (u, v) spanning the tangent plane.
  const Vec3 n = derivatives.Gradient / gradientMagnitude;
  const Vec3 u = AnyOrthogonal(n);
  const Vec3 v = CrossProduct(n, u);

  // The tangent block H_t of the rotated Hessian (§4.2.1).
  const Vec3   hu = Apply(derivatives.Hessian, u);
  const Vec3   hv = Apply(derivatives.Hessian, v);
  const double huu = u * hu;
  const double huv = u * hv;
  const double hvv = v * hv;

  // Closed-form eigen-analysis of the symmetric 2 x 2 block: eigenvalues mean +/- radius, the larger
  // one along angle theta in the (u, v) plane.
  const double mean = 0.5 * (huu + hvv);
  const double halfDifference = 0.5 * (huu - hvv);
  const double radius = std::hypot(halfDifference, huv);
  const double theta = 0.5 * std::atan2(huv, halfDifference);
  const double lambdaLarge = mean + radius;
  const double lambdaSmall = mean - radius;

  // k = -lambda / |g|: the smaller eigenvalue gives the larger curvature k1, along the direction
  // orthogonal (in the tangent plane) to the larger eigenvalue's eigenvector.
  out.K1 = -lambdaSmall / gradientMagnitude;
  out.K2 = -lambdaLarge / gradientMagnitude;
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  out.E1 = u * (-s) + v * c;
  out.Normal = -n;
  out.E2 = CrossProduct(out.Normal, out.E1);

  const double scale = std::max(std::abs(out.K1), std::abs(out.K2));
  out.Status =
    (out.K1 - out.K2 <= tolerances.UmbilicTolerance * scale) ? GeometryStatus::Umbilic : GeometryStatus::Valid;
  return out;
}

double
ShapeIndex(double k1, double k2)
{
  const double sum = k1 + k2;
  const double difference = k1 - k2;
  if (difference <= 0.0)
  {
    // Umbilic (or flat): the limit of the formula from either side of the sphere.
    return sum > 0.0 ? 1.0 : (sum < 0.0 ? 0.0 : 0.5);
  }
  // atan2 with a positive second argument equals atan(sum / difference) without the division.
  return 0.5 + std::atan2(sum, difference) / itk::Math::pi;
}

double
Curvedness(double k1, double k2)
{
  return std::sqrt(0.5 * (k1 * k1 + k2 * k2));
}

double
StepFormulas::StepLength(double k, double epsilonL, double maximumStep)
{
  const double a = std::abs(k);
  if (!(a > 0.0))
  {
    return maximumStep;
  }
  return std::min(maximumStep, std::sqrt(epsilonL * (2.0 / a + epsilonL)));
}

double
StepFormulas::SeedSpacing(double k, double epsilon1, double maximumSpacing)
{
  // Same osculating-circle chord as the step length, with epsilon1 as the sagitta.
  return StepLength(k, epsilon1, maximumSpacing);
}

double
StepFormulas::ValidationError(double k, double epsilon1)
{
  // 1 - sqrt(q) written as (1 - q) / (1 + sqrt(q)) with 1 - q = x / (2 (1 + x)), x = |k| eps1:
  // the same value as the paper's expression, without its cancellation as k -> 0.
  const double x = std::abs(k) * epsilon1;
  const double q = (2.0 + x) / (2.0 * (1.0 + x));
  return epsilon1 / (2.0 * (1.0 + x) * (1.0 + std::sqrt(q)));
}

double
StepFormulas::ValidationDistance(double k, double epsilon1, double maximumSpacing)
{
  const double a = std::abs(k);
  if (!(a > 0.0))
  {
    return maximumSpacing;
  }
  const double e2 = ValidationError(k, epsilon1);
  return std::min(maximumSpacing, 2.0 * std::sqrt(std::max(0.0, e2 * (2.0 / a - e2))));
}

} // end namespace CurvatureMath
} // end namespace LinesOfCurvature
} // end namespace itk
