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
#include "itkMeshJetFitting.h"

#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Simple_cartesian.h>

namespace itk {
namespace LinesOfCurvatureTest {

JetEstimate
JetFit(const std::vector<std::array<double, 3>> & points, const std::array<double, 3> & normal, unsigned int degree)
{
  using Kernel = CGAL::Simple_cartesian<double>;
  using Fitting = CGAL::Monge_via_jet_fitting<Kernel>;
  std::vector<Kernel::Point_3> in;
  in.reserve(points.size());
  for (const auto & p : points)
  {
    in.emplace_back(p[0], p[1], p[2]);
  }
  Fitting             fitting;
  Fitting::Monge_form monge = fitting(in.begin(), in.end(), degree, 2);
  // CGAL's curvatures are positive where the surface bends towards its normal: with the normal into the tissue
  // (against the module's N) they follow the module's sign convention.
  monge.comply_wrt_given_normal(Kernel::Vector_3(-normal[0], -normal[1], -normal[2]));
  JetEstimate e;
  e.K1 = monge.principal_curvatures(0);
  e.K2 = monge.principal_curvatures(1);
  const auto d = monge.maximal_principal_direction();
  e.E1 = { { d.x(), d.y(), d.z() } };
  return e;
}

} // end namespace LinesOfCurvatureTest
} // end namespace itk
