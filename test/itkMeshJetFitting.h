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
// The peer of the mesh curvature benchmark: CGAL's jet fitting, in a translation unit of its own (CGAL uses the
// system Eigen, ITK its own copy; the two must not meet in one file).
#ifndef itkMeshJetFitting_h
#define itkMeshJetFitting_h

#include <array>
#include <vector>

namespace itk {
namespace LinesOfCurvatureTest {

struct JetEstimate
{
  double                K1{ 0.0 }; ///< module convention: positive on convex tissue (N into the air)
  double                K2{ 0.0 };
  std::array<double, 3> E1{ { 0.0, 0.0, 0.0 } };
};

/** CGAL::Monge_via_jet_fitting (jet degree `degree`, Monge degree 2) at points[0] from all the points; `normal` is the
 * module's N there (into the air), used to orient CGAL's normal. */
JetEstimate
JetFit(const std::vector<std::array<double, 3>> & points, const std::array<double, 3> & normal, unsigned int degree);

} // end namespace LinesOfCurvatureTest
} // end namespace itk

#endif
