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
#ifndef itkStreamlineFeatures_h
#define itkStreamlineFeatures_h

#include "LinesOfCurvatureExport.h"
#include "itkPointArithmetic.h"

#include <array>
#include <cstddef>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Features {

/** The features of paper §5 on one streamline of curvature, as plain functions of its samples.
 * Points in mm (LPS), in tracing order (one continuous polyline, both halves of a line traced
 * backwards and forwards from its seed joined end to end); normals unit, pointing into the lumen (Point3). */

/** A point is hyperbolic when its principal curvatures have opposite signs (paper §5.1), each at least `tolerance`
 * (1/mm, >= 0) away from zero: k1 > tolerance and k2 < -tolerance (k1 >= k2).  With tolerance 0 this is
 * k1 k2 < 0; a tolerance keeps noise from deciding on a nearly flat or cylindrical wall, where one curvature is
 * about zero. */
inline bool
IsHyperbolic(double k1, double k2, double tolerance = 0.0)
{
  return (k1 > tolerance && k2 < -tolerance) || (k2 > tolerance && k1 < -tolerance);
}

/** Number of hyperbolic samples n_h (IsHyperbolic with `tolerance`). */
LinesOfCurvature_EXPORT std::size_t
CountHyperbolic(const std::vector<double> & k1, const std::vector<double> & k2, double tolerance = 0.0);

/** Hyperbolic percentage HP = 100 n_h / N (paper §5.1); 0 for an empty line. */
LinesOfCurvature_EXPORT double
HyperbolicPercentage(const std::vector<double> & k1, const std::vector<double> & k2, double tolerance = 0.0);

/** Winding angle in radians (paper §5.2, generalised to curves on a surface): at every interior sample the
 * incoming and outgoing segment directions are projected onto the tangent plane (normal N at the sample),
 * and the angle from the first to the second, signed by the right-hand rule about N, is summed along the
 * line; the result is the absolute value of the sum.  A planar circle gives 2 pi (less one segment's turn
 * per end of an open polyline), a straight line 0, a figure-eight about 0, a latitude circle at polar angle
 * a on a sphere 2 pi cos a (its geodesic turning), a spiral of n turns about 2 pi n.  Only the segments between
 * consecutive samples are summed: nothing is added for the gap between the ends.  With `loop` the polyline is a
 * loop (its last sample joins its first, which a caller asks for only when the ends lie within the closure
 * distance) and the turn at every sample, the closing segment's included, counts.  Segments shorter than 1e-9 mm
 * are skipped; the sign follows the right-hand rule about N before the absolute value is taken. */
LinesOfCurvature_EXPORT double
WindingAngle(const std::vector<Point3> & points, const std::vector<Point3> & normals, bool loop = false);

/** The signed sum of WindingAngle, before the absolute value: positive when the line turns counter-clockwise
 * seen from the side the normals point to; it changes sign with the normals and with the direction of travel. */
LinesOfCurvature_EXPORT double
SignedWindingAngle(const std::vector<Point3> & points, const std::vector<Point3> & normals, bool loop = false);

/** The signed turn (rad, in (-pi, pi]) from the direction `incoming` to `outgoing`, both projected onto the
 * plane with unit normal `normal`, by the right-hand rule about it; 0 when either projection vanishes.  The
 * one place where the turn of §5.2 is computed. */
LinesOfCurvature_EXPORT double
TangentPlaneTurn(const Point3 & incoming, const Point3 & outgoing, const Point3 & normal);

/** Mean distance of the samples from their centroid, mm (paper §5.2's mean radius). */
LinesOfCurvature_EXPORT double
MeanRadius(const std::vector<Point3> & points);

/** Arc length of the polyline, mm. */
LinesOfCurvature_EXPORT double
ArcLength(const std::vector<Point3> & points);

/** The closest approach of the polyline to itself: the smallest distance (mm) between two samples with at least
 * `minimumArcLength` (mm) of line between them, looked for below `searchDistance` (mm, > 0); infinity when no
 * such pair lies closer than that.  Uses a spatial hash, not all pairs. */
LinesOfCurvature_EXPORT double
ClosestSelfApproach(const std::vector<Point3> & points, double minimumArcLength, double searchDistance);

/** Closure (paper §5.2): true when two samples lie closer than `closeDistance` (mm) while the arc between
 * them is at least `minimumArcLength` (mm). */
LinesOfCurvature_EXPORT bool
IsClosed(const std::vector<Point3> & points, double closeDistance, double minimumArcLength);

/** Distance (mm) between the first and the last sample; 0 for fewer than two. */
LinesOfCurvature_EXPORT double
EndGap(const std::vector<Point3> & points);

} // end namespace Features
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
