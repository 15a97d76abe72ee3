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
// The continuous evaluator and the §4.2.2 projection, at points on analytic surfaces.
#include "itkIsoSurfaceEvaluator.h"
#include "itkVolumeGeometryFromImage.h"
#include "itkAnalyticVolumes.h"

#include "gtest/gtest.h"

#include <cmath>
#include <iostream>
#include <limits>

using namespace itk::LinesOfCurvature;
using namespace itk::LinesOfCurvatureTest;

namespace {
struct TorusFixture
{
  Shape              torus = Torus({ { 0, 0, 0 } }, 20.0, 8.0);
  ImageType::Pointer image;
  VolumeGeometry     geometry;
  explicit TorusFixture(double noise = 0.0)
  {
    Grid g;
    g.Size = { { 64, 64, 26 } };
    g.Origin = { { -31.5, -31.5, -12.5 } };
    image = Render(torus, g, 1.0, -1000.0, 0.0, noise, 11);
    geometry = MakeVolumeGeometry(image.GetPointer());
  }
  /** A point of the true surface at angles (phi around the axis, theta around the tube). */
  static Point3
  Surface(double phi, double theta, double offset = 0.0)
  {
    const double r = 8.0 + offset;
    return { { (20.0 + r * std::cos(theta)) * std::cos(phi),
               (20.0 + r * std::cos(theta)) * std::sin(phi),
               r * std::sin(theta) } };
  }
};
} // namespace

class EvaluatorAccuracy : public ::testing::TestWithParam<InterpolationMode>
{};

TEST_P(EvaluatorAccuracy, TorusSurfacePoints)
{
  TorusFixture            f;
  GaussianDerivativeField field(f.image->GetBufferPointer(), f.geometry, 1.0);
  IsoSurfaceEvaluator     evaluator(field, GetParam());
  double                  k1 = 0, k2 = 0, angle = 0;
  unsigned int            n = 0;
  for (int a = 0; a < 24; ++a)
  {
    for (int b = 0; b < 24; ++b)
    {
      const Point3 p = TorusFixture::Surface(2 * itk::Math::pi * (a + 0.3) / 24, 2 * itk::Math::pi * (b + 0.1) / 24);
      const auto   g = evaluator.Evaluate(p);
      ASSERT_EQ(g.Status, GeometryStatus::Valid);
      const Truth t = f.torus.TruthAt(p);
      k1 += std::abs(g.K1 - t.K1) / t.K1;
      k2 += std::abs(g.K2 - t.K2) / t.K1;
      angle += LineAngleDegrees(g.E1, t.E1);
      ++n;
    }
  }
  std::cout << InterpolationModeName(GetParam()) << ": k1 " << 100 * k1 / n << " %, k2 " << 100 * k2 / n << " %, e1 "
            << angle / n << " deg" << std::endl;
  EXPECT_LE(k1 / n, 0.005);
  EXPECT_LE(k2 / n, 0.002);
  EXPECT_LE(angle / n, 0.3);
}

TEST_P(EvaluatorAccuracy, ProjectionLandsOnTheInputSurface)
{
  TorusFixture            f;
  GaussianDerivativeField field(f.image->GetBufferPointer(), f.geometry, 2.0);
  IsoSurfaceEvaluator     evaluator(field, GetParam());
  const double            d = f.geometry.VoxelDiagonal() / 20.0;
  double                  worst = 0.0;
  for (int a = 0; a < 16; ++a)
  {
    for (double offset : { -0.6, -0.2, 0.3, 0.7 })
    {
      const Point3 start = TorusFixture::Surface(0.4 * a, 0.9 * a + 0.2, offset);
      // The edge is erfc(phi / (sqrt 2 w)) from -1000 to 0: its -500 level set is phi = 0.
      const auto result = evaluator.Project(start, -500.0, d, 5.0);
      ASSERT_TRUE(result.Success);
      worst = std::max(worst, std::abs(f.torus.Phi(result.Point)));
    }
  }
  std::cout << InterpolationModeName(GetParam()) << ": projection worst distance " << worst << " mm" << std::endl;
  EXPECT_LE(worst, GetParam() == InterpolationMode::Cubic ? 0.01 : 0.05);
}

INSTANTIATE_TEST_SUITE_P(Modes,
                         EvaluatorAccuracy,
                         ::testing::Values(InterpolationMode::Linear, InterpolationMode::Cubic),
                         [](const auto & info) { return std::string(InterpolationModeName(info.param)); });

TEST(IsoSurfaceEvaluator, CubicValuesInterpolateTheVoxels)
{
  // The B-spline prefilter makes the cubic interpolation pass through every voxel value.
  TorusFixture            f;
  GaussianDerivativeField field(f.image->GetBufferPointer(), f.geometry, 1.0);
  IsoSurfaceEvaluator     evaluator(field, InterpolationMode::Cubic);
  double                  worst = 0.0;
  for (long k = 2; k < 24; k += 3)
    for (long j = 2; j < 62; j += 7)
      for (long i = 2; i < 62; i += 5)
      {
        const auto p = f.geometry.IndexToPoint({ { double(i), double(j), double(k) } });
        worst = std::max(worst, std::abs(evaluator.Value(p) - field.RawValue(i, j, k)));
      }
  EXPECT_LT(worst, 0.05); // HU, on a contrast of 1000
}

TEST(IsoSurfaceEvaluator, SmoothedSurfaceShrinksInsideConvexTube)
{
  // The smoothed volume's iso-surface lies inside a convex surface by about sigma^2 / (2 r).
  TorusFixture            f;
  GaussianDerivativeField field(f.image->GetBufferPointer(), f.geometry, 2.0);
  IsoSurfaceEvaluator     smoothed(field, InterpolationMode::Cubic, SurfaceSource::Smoothed);
  const Point3            outerEquator = TorusFixture::Surface(0.3, 0.0);
  const auto              result = smoothed.Project(outerEquator, -500.0, 0.05, 5.0);
  ASSERT_TRUE(result.Success);
  const double shift = f.torus.Phi(result.Point);
  std::cout << "smoothed iso-surface shift at the outer equator: " << shift << " mm" << std::endl;
  EXPECT_LT(shift, -0.1);
  EXPECT_GT(shift, -0.4);
}

TEST(IsoSurfaceEvaluator, OutsideFlatAndNoSurface)
{
  VolumeGeometry geometry;
  geometry.Size = { { 8, 8, 8 } };
  std::vector<float>      voxels(512, 40.0f);
  GaussianDerivativeField field(voxels.data(), geometry, 1.0);
  IsoSurfaceEvaluator     evaluator(field);
  EXPECT_EQ(evaluator.Evaluate({ { -1.0, 2.0, 2.0 } }).Status, GeometryStatus::Outside);
  const auto g = evaluator.Evaluate({ { 3.5, 3.5, 3.5 } });
  EXPECT_EQ(g.Status, GeometryStatus::Flat);
  EXPECT_FALSE(std::isnan(g.K1));
  const auto p = evaluator.Project({ { 3.5, 3.5, 3.5 } }, -650.0, 0.1, 3.0);
  EXPECT_FALSE(p.Success);
  EXPECT_EQ(p.Status, GeometryStatus::Flat);
  // No crossing anywhere: the search in every direction finds nothing within 2 mm, and leaves the grid
  // in every direction when allowed 50 mm.
  const auto inside = evaluator.NearestSurfacePoint({ { 3.5, 3.5, 3.5 } }, -650.0, 0.1, 2.0);
  EXPECT_FALSE(inside.Success);
  EXPECT_EQ(inside.Status, GeometryStatus::Valid); // nothing within 2 mm, still inside the grid
  const auto everywhere = evaluator.NearestSurfacePoint({ { 3.5, 3.5, 3.5 } }, -650.0, 0.1, 50.0);
  EXPECT_FALSE(everywhere.Success);
  EXPECT_EQ(everywhere.Status, GeometryStatus::Outside);
  EXPECT_EQ(evaluator.NearestSurfacePoint({ { -1.0, 0.0, 0.0 } }, -650.0, 0.1, 2.0).Status, GeometryStatus::Outside);
}

namespace {
/** The pedunculated polyp scene of the analytic volumes, with a brute-force distance to its boundary. */
struct StalkScene
{
  PedunculatedPolypScene scene;
  VolumeGeometry         geometry = MakeVolumeGeometry(scene.Image.GetPointer());
  /** Distance from p to the boundary, searched along 4000 directions by marching the analytic distance
   * in 0.005 mm steps (p inside the tissue). */
  double
  BruteForceDistance(const Point3 & p) const
  {
    double       best = std::numeric_limits<double>::infinity();
    const double golden = itk::Math::pi * (3.0 - std::sqrt(5.0));
    for (int r = 0; r < 4000; ++r)
    {
      const double z = 1.0 - (2.0 * r + 1.0) / 4000.0;
      const double rho = std::sqrt(1.0 - z * z);
      const Point3 u = { { rho * std::cos(golden * r), rho * std::sin(golden * r), z } };
      for (double t = 0.0; t < std::min(best, 8.0); t += 0.005)
      {
        if (scene.Polyp.Phi({ { p[0] + t * u[0], p[1] + t * u[1], p[2] + t * u[2] } }) > 0.0)
        {
          best = t;
          break;
        }
      }
    }
    return best;
  }
};
} // namespace

// From inside a pedunculated head, below its centre, the gradient march of Project() heads down the
// stalk into the wall and finds no surface; NearestSurfacePoint() finds the nearest point of the head.
TEST(IsoSurfaceEvaluator, NearestSurfacePointFromInsideAPedunculatedHead)
{
  const StalkScene              scene;
  const GaussianDerivativeField field(scene.scene.Image->GetBufferPointer(), scene.geometry, 2.0);
  const IsoSurfaceEvaluator     evaluator(field);
  const double                  d = scene.geometry.VoxelDiagonal() / 20.0;
  unsigned int                  projectionMisses = 0;
  for (const double z : { 7.2, 7.6, 8.0, 8.4, 9.0, 9.6 })
  {
    const Point3 start = { { 0.1, -0.05, z } };
    const auto   projected = evaluator.Project(start, PedunculatedPolypScene::Iso, d, 8.0);
    projectionMisses += projected.Success ? 0 : 1;
    const auto nearest = evaluator.NearestSurfacePoint(start, PedunculatedPolypScene::Iso, d, 8.0);
    ASSERT_TRUE(nearest.Success) << "z " << z;
    const double found =
      std::hypot(nearest.Point[0] - start[0], nearest.Point[1] - start[1], nearest.Point[2] - start[2]);
    const double truth = scene.BruteForceDistance(start);
    std::cout << "start z " << z << ": gradient march " << (projected.Success ? "found the surface" : "missed")
              << ", nearest surface point at " << found << " mm (true distance " << truth << " mm), |phi| "
              << std::abs(scene.scene.Polyp.Phi(nearest.Point)) << " mm" << std::endl;
    // Near the crease between head and stalk the interpolated surface of the 0.5 mm voxels sits up to
    // 0.06 mm off the analytic one, and the rays are 18 degrees apart: 0.1 and 0.15 mm.
    EXPECT_LT(std::abs(scene.scene.Polyp.Phi(nearest.Point)), 0.1);
    EXPECT_NEAR(found, truth, 0.15);
  }
  EXPECT_GE(projectionMisses, 1u) << "the scene no longer shows the gradient march missing the head";
}
