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
// The §4.2.1 math on derivatives written down by hand for surfaces with known curvature.
#include "itkSurfaceCurvatureMath.h"
#include "itkGaussianDerivativeField.h"

#include "gtest/gtest.h"

#include <cmath>

using namespace itk::LinesOfCurvature;

namespace {
/** Derivatives of f = F(phi) at a point where phi has unit gradient `n` (pointing out of the tissue),
 * F' = -1 (tissue bright), and the tangent Hessian of phi is diag(c1, c2) in the frame (t1, t2). */
SurfaceDerivatives
Make(const itk::Vector<double, 3> & n,
     const itk::Vector<double, 3> & t1,
     const itk::Vector<double, 3> & t2,
     double                         c1,
     double                         c2)
{
  SurfaceDerivatives d;
  d.Gradient = -n;
  for (unsigned int r = 0; r < 3; ++r)
  {
    for (unsigned int q = r; q < 3; ++q)
    {
      d.Hessian(r, q) = -(c1 * t1[r] * t1[q] + c2 * t2[r] * t2[q]);
    }
  }
  return d;
}

itk::Vector<double, 3>
V(double x, double y, double z)
{
  itk::Vector<double, 3> v;
  v[0] = x;
  v[1] = y;
  v[2] = z;
  return v;
}
} // namespace

TEST(SurfaceCurvatureMath, SphereIsUmbilicWithPositiveCurvature)
{
  // phi = |x| - r: Hessian of phi in the tangent plane is I / r.
  const auto g = ComputeSurfaceGeometry(Make(V(1, 0, 0), V(0, 1, 0), V(0, 0, 1), 0.1, 0.1));
  EXPECT_EQ(g.Status, GeometryStatus::Umbilic);
  EXPECT_NEAR(g.K1, 0.1, 1e-12);
  EXPECT_NEAR(g.K2, 0.1, 1e-12);
  EXPECT_NEAR(g.Normal[0], 1.0, 1e-12); // out of the tissue
}

TEST(SurfaceCurvatureMath, ObliqueCylinderGivesDirectionsAndSigns)
{
  // A tube of tissue of radius 4 along a = (1, 1, 1)/sqrt 3, at a point with outward normal n.
  auto a = V(1, 1, 1);
  a.Normalize();
  auto n = V(1, -1, 0);
  n.Normalize();
  const auto t1 = itk::CrossProduct(a, n);
  const auto g = ComputeSurfaceGeometry(Make(n, t1, a, 0.25, 0.0));
  ASSERT_EQ(g.Status, GeometryStatus::Valid);
  EXPECT_NEAR(g.K1, 0.25, 1e-12);
  EXPECT_NEAR(g.K2, 0.0, 1e-12);
  EXPECT_NEAR(std::abs(g.E1 * t1), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(g.E2 * a), 1.0, 1e-12);
  // Right-handed frame: e1 x e2 = N.
  const auto cross = itk::CrossProduct(g.E1, g.E2);
  for (unsigned int i = 0; i < 3; ++i)
  {
    EXPECT_NEAR(cross[i], g.Normal[i], 1e-12);
  }
}

TEST(SurfaceCurvatureMath, LumenWallIsConcave)
{
  // Inside an air tube of radius 25 mm (tissue outside): across the tube k = -1/25.
  const auto n = V(0, 0, -1); // from the wall into the air at the top of the tube
  const auto g = ComputeSurfaceGeometry(Make(n, V(1, 0, 0), V(0, 1, 0), -1.0 / 25.0, 0.0));
  EXPECT_NEAR(g.K1, 0.0, 1e-12);
  EXPECT_NEAR(g.K2, -1.0 / 25.0, 1e-12);
  EXPECT_NEAR(std::abs(g.E2[0]), 1.0, 1e-12);
}

TEST(SurfaceCurvatureMath, SaddleOrdersCurvatures)
{
  const auto g = ComputeSurfaceGeometry(Make(V(0, 0, 1), V(1, 0, 0), V(0, 1, 0), -0.2, 0.3));
  EXPECT_NEAR(g.K1, 0.3, 1e-12);
  EXPECT_NEAR(g.K2, -0.2, 1e-12);
  EXPECT_NEAR(std::abs(g.E1[1]), 1.0, 1e-12);
  EXPECT_NEAR(ShapeIndex(g.K1, g.K2), 0.5 + std::atan(0.1 / 0.5) / itk::Math::pi, 1e-12);
}

TEST(SurfaceCurvatureMath, FlatPointHasNoNaN)
{
  SurfaceDerivatives d; // zero gradient
  d.Hessian(0, 0) = 3.0;
  const auto g = ComputeSurfaceGeometry(d);
  EXPECT_EQ(g.Status, GeometryStatus::Flat);
  EXPECT_EQ(g.K1, 0.0);
  EXPECT_EQ(g.K2, 0.0);
  EXPECT_STREQ(GeometryStatusName(g.Status), "flat");
}

TEST(SurfaceCurvatureMath, ShapeIndexAndCurvedness)
{
  EXPECT_DOUBLE_EQ(ShapeIndex(1.0, 1.0), 1.0);   // cap
  EXPECT_DOUBLE_EQ(ShapeIndex(1.0, 0.0), 0.75);  // ridge
  EXPECT_DOUBLE_EQ(ShapeIndex(1.0, -1.0), 0.5);  // saddle
  EXPECT_DOUBLE_EQ(ShapeIndex(0.0, -1.0), 0.25); // rut
  EXPECT_DOUBLE_EQ(ShapeIndex(-1.0, -1.0), 0.0); // cup
  EXPECT_DOUBLE_EQ(ShapeIndex(0.0, 0.0), 0.5);   // flat
  EXPECT_DOUBLE_EQ(Curvedness(0.3, -0.4), std::sqrt(0.125));
}

TEST(SurfaceCurvatureMath, StepAndSpacingFormulas)
{
  const double k = 0.125, eps = 0.1732;
  EXPECT_NEAR(StepFormulas::StepLength(k, eps, 10.0), std::sqrt(eps * (2.0 / k + eps)), 1e-12);
  EXPECT_DOUBLE_EQ(StepFormulas::StepLength(k, eps, 0.3), 0.3);
  EXPECT_DOUBLE_EQ(StepFormulas::StepLength(0.0, eps, 0.3), 0.3);
  // eps2 against the paper's expression, and its small-k limit eps1 / 4.
  const double e2 = (1.0 / k) * (1.0 - std::sqrt((2.0 + k * eps) / (2.0 * (1.0 + k * eps))));
  EXPECT_NEAR(StepFormulas::ValidationError(k, eps), e2, 1e-12);
  EXPECT_NEAR(StepFormulas::ValidationError(1e-12, eps), eps / 4.0, 1e-12);
  EXPECT_NEAR(StepFormulas::ValidationDistance(k, eps, 100.0), 2.0 * std::sqrt(e2 * (2.0 / k - e2)), 1e-12);
  // Seeds placed at d_s are valid against their own streamline: d_v < d_s.
  EXPECT_LT(StepFormulas::ValidationDistance(k, eps, 100.0), StepFormulas::SeedSpacing(k, eps, 100.0));
  EXPECT_DOUBLE_EQ(StepFormulas::ValidationDistance(0.0, eps, 2.0), 2.0);
}

TEST(GaussianDerivativeField, KernelsAreExactOnQuadratics)
{
  // f = 3 + 2x - y + 0.5 z + 0.25 x^2 + 0.1 x y - 0.3 z^2 on an anisotropic, rotated grid.
  VolumeGeometry geometry;
  geometry.Size = { { 40, 40, 24 } };
  geometry.Spacing = { { 0.77, 0.77, 1.6 } };
  geometry.Origin = { { -15.0, -12.0, -18.0 } };
  const double c = std::cos(0.4), s = std::sin(0.4);
  geometry.Direction = { { c, -s, 0, s, c, 0, 0, 0, 1 } };
  std::vector<float> voxels(geometry.NumberOfVoxels());
  auto               f = [](const std::array<double, 3> & p) {
    return 3 + 2 * p[0] - p[1] + 0.5 * p[2] + 0.25 * p[0] * p[0] + 0.1 * p[0] * p[1] - 0.3 * p[2] * p[2];
  };
  std::size_t o = 0;
  for (std::size_t k = 0; k < geometry.Size[2]; ++k)
    for (std::size_t j = 0; j < geometry.Size[1]; ++j)
      for (std::size_t i = 0; i < geometry.Size[0]; ++i)
        voxels[o++] = static_cast<float>(f(geometry.IndexToPoint({ { double(i), double(j), double(k) } })));
  GaussianDerivativeField field(voxels.data(), geometry, 1.5);
  const long              i = 20, j = 19, k = 12; // far enough from the edges
  const float *           ch = field.VoxelChannels(i, j, k);
  double                  c10[NumberOfDerivativeChannels];
  for (unsigned int q = 0; q < NumberOfDerivativeChannels; ++q)
    c10[q] = ch[q];
  const auto d = field.ToPhysical(c10);
  const auto p = geometry.IndexToPoint({ { double(i), double(j), double(k) } });
  // Smoothing a quadratic adds sigma^2/2 * trace of its Hessian to the value only.
  EXPECT_NEAR(d.Value, f(p) + 0.5 * 1.5 * 1.5 * (0.5 - 0.6), 2e-3);
  EXPECT_NEAR(d.Gradient[0], 2 + 0.5 * p[0] + 0.1 * p[1], 2e-4);
  EXPECT_NEAR(d.Gradient[1], -1 + 0.1 * p[0], 2e-4);
  EXPECT_NEAR(d.Gradient[2], 0.5 - 0.6 * p[2], 2e-4);
  EXPECT_NEAR(d.Hessian(0, 0), 0.5, 1e-4);
  EXPECT_NEAR(d.Hessian(0, 1), 0.1, 1e-4);
  EXPECT_NEAR(d.Hessian(0, 2), 0.0, 1e-4);
  EXPECT_NEAR(d.Hessian(1, 1), 0.0, 1e-4);
  EXPECT_NEAR(d.Hessian(2, 2), -0.6, 1e-4);
  EXPECT_EQ(field.GetNumberOfCachedBlocks(), 1u);
}
