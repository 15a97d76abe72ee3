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

#include <array>
#include <cstddef>
#include <vector>

namespace itk {
namespace LinesOfCurvature {

/** The features of paper §5 on one streamline of curvature, as plain functions of its samples.
 * Points in mm (LPS), in tracing order (one continuous polyline, both halves of a line traced
 * backwards and forwards from its seed joined end to end); normals unit, pointing into the lumen. */
using Point3 = std::array<double, 3>;

/** A point is hyperbolic when k1 k2 < 0 (paper §5.1). */
inline bool
IsHyperbolic(double k1, double k2)
{
  return k1 * k2 < 0.0;
}

/** Number of hyperbolic samples n_h. */
LinesOfCurvature_EXPORT std::size_t
                        CountHyperbolic(const std::vector<double> & k1, const std::vector<double> & k2);

/** Hyperbolic percentage HP = 100 n_h / N (paper §5.1); 0 for an empty line. */
LinesOfCurvature_EXPORT double
HyperbolicPercentage(const std::vector<double> & k1, const std::vector<double> & k2);

/** Winding angle in radians (paper §5.2, generalised to curves on a surface): at every interior sample the
 * incoming and outgoing segment directions are projected onto the tangent plane (normal N at the sample),
 * and the angle from the first to the second, signed by the right-hand rule about N, is summed along the
 * line; the result is the absolute value of the sum.  A planar circle gives 2 pi (less one segment's turn
 * per end of an open polyline), a straight line 0, a figure-eight about 0, a latitude circle at polar angle
 * a on a sphere 2 pi cos a (its geodesic turning).  With `closed` the polyline is a loop (its last sample
 * joins its first) and the turn at every sample counts.  Segments shorter than 1e-9 mm are skipped. */
LinesOfCurvature_EXPORT double
WindingAngle(const std::vector<Point3> & points, const std::vector<Point3> & normals, bool closed = false);

/** Mean distance of the samples from their centroid, mm (paper §5.2's mean radius). */
LinesOfCurvature_EXPORT double
MeanRadius(const std::vector<Point3> & points);

/** Arc length of the polyline, mm. */
LinesOfCurvature_EXPORT double
ArcLength(const std::vector<Point3> & points);

/** Closure (paper §5.2): true when two samples lie closer than `closeDistance` (mm) while the arc between
 * them is at least `minimumArcLength` (mm).  Uses a spatial hash, not all pairs. */
LinesOfCurvature_EXPORT bool
IsClosed(const std::vector<Point3> & points, double closeDistance, double minimumArcLength);

} // end namespace LinesOfCurvature
} // end namespace itk

#endif
