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
#ifndef itkPointArithmetic_h
#define itkPointArithmetic_h

#include <array>
#include <cmath>

namespace itk {
namespace LinesOfCurvature {
/** A point or direction in physical mm. */
using Point3 = std::array<double, 3>;

/** Arithmetic on the module's 3-D points and directions, std::array<double, 3> in physical mm (the type of
 * StreamlinePoint::Position and of every point the tracers, the feature calculation and the phantom exchange; the
 * README says why they are not itk::Point).  One set, for the tracers, the line features and the phantom; each
 * function is the plain component formula, so results do not depend on which file computes them. */
namespace PointArithmetic {

inline Point3
Add(const Point3 & a, const Point3 & b)
{
  return { { a[0] + b[0], a[1] + b[1], a[2] + b[2] } };
}
/** a + t b. */
inline Point3
AddScaled(const Point3 & a, const Point3 & b, double t)
{
  return { { a[0] + t * b[0], a[1] + t * b[1], a[2] + t * b[2] } };
}
inline Point3
Sub(const Point3 & a, const Point3 & b)
{
  return { { a[0] - b[0], a[1] - b[1], a[2] - b[2] } };
}
inline Point3
Scale(const Point3 & a, double s)
{
  return { { a[0] * s, a[1] * s, a[2] * s } };
}
inline double
Dot(const Point3 & a, const Point3 & b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline double
Norm(const Point3 & a)
{
  return std::sqrt(Dot(a, a));
}
inline double
Distance(const Point3 & a, const Point3 & b)
{
  return Norm(Sub(a, b));
}
inline Point3
Cross(const Point3 & a, const Point3 & b)
{
  return { { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] } };
}
/** a + u (b - a). */
inline Point3
Lerp(const Point3 & a, const Point3 & b, double u)
{
  return { { a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]), a[2] + u * (b[2] - a[2]) } };
}
} // end namespace PointArithmetic
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
