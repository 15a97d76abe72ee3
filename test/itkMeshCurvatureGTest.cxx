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
// The mesh path (paper §4.1): triangle mesh topology, Normal Vector Voting curvature against analytic truth
// on marching-cubes meshes of a torus and an ellipsoid, and bad meshes.
#include "MeshBridge.h"
#include "itkAnalyticVolumes.h"
#include "itkMeshCurvatureLineTracer.h"
#include "itkPolypCandidateFeatureCalculator.h"
#include "itkSessilePolypPhantom.h"
#include "itkNormalVectorVotingCurvature.h"
#include "itkTriangleSurfaceMesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace {
using namespace itk::LinesOfCurvature;
namespace T = itk::LinesOfCurvatureTest;

/** A 1 mm grid holding the box [-hx, hx] x [-hy, hy] x [-hz, hz] mm. */
T::Grid
CentredGrid(unsigned int nx, unsigned int ny, unsigned int nz)
{
  T::Grid g;
  g.Size = { { nx, ny, nz } };
  g.Origin = { { -0.5 * (nx - 1), -0.5 * (ny - 1), -0.5 * (nz - 1) } };
  return g;
}

struct Errors
{
  double      K1{ 0.0 };    ///< mean |dk1| / k1
  double      K2{ 0.0 };    ///< mean |dk2| / k1
  double      Angle{ 0.0 }; ///< mean e1 angle (degrees), where directions are known
  std::size_t Count{ 0 };
  std::size_t Invalid{ 0 };
};

Errors
Measure(const TriangleSurfaceMesh & mesh, const std::vector<SurfaceGeometry> & g, const T::Shape & shape)
{
  Errors      e;
  std::size_t angles = 0;
  for (std::size_t v = 0; v < mesh.GetNumberOfVertices(); ++v)
  {
    if (g[v].Status != GeometryStatus::Valid)
    {
      ++e.Invalid;
      continue;
    }
    const T::Truth t = shape.TruthAt(mesh.GetVertex(v));
    e.K1 += std::abs(g[v].K1 - t.K1) / std::abs(t.K1);
    e.K2 += std::abs(g[v].K2 - t.K2) / std::abs(t.K1);
    if (t.DirectionsKnown)
    {
      e.Angle += T::LineAngleDegrees(g[v].E1, t.E1);
      ++angles;
    }
    ++e.Count;
  }
  e.K1 /= std::max<std::size_t>(1, e.Count);
  e.K2 /= std::max<std::size_t>(1, e.Count);
  e.Angle /= std::max<std::size_t>(1, angles);
  return e;
}

TriangleSurfaceMesh
TorusMesh(double noise)
{
  const T::Shape shape = T::Torus({ { 0.0, 0.0, 0.0 } }, 20.0, 8.0);
  const auto     image = T::Render(shape, CentredGrid(64, 64, 24), 1.0, -1000.0, 0.0, noise, 7);
  return polypcad::ExtractIsoSurfaceMesh(image, -500.0, { { 0.0, 0.0, 0.0 } }, 0.0, 0.0);
}

TEST(NormalVectorVoting, TorusNoiseFree)
{
  const TriangleSurfaceMesh mesh = TorusMesh(0.0);
  ASSERT_GT(mesh.GetNumberOfTriangles(), 5000u);
  const auto & report = mesh.GetTopologyReport();
  EXPECT_EQ(report.BoundaryEdges, 0u);
  EXPECT_EQ(report.NonManifoldEdges, 0u);
  EXPECT_EQ(report.InconsistentEdges, 0u);
  NormalVectorVotingParameters p;
  p.GeodesicRadius = 5.0;
  const auto   g = ComputeNormalVectorVotingCurvature(mesh, p);
  const Errors e = Measure(mesh, g, T::Torus({ { 0.0, 0.0, 0.0 } }, 20.0, 8.0));
  std::cout << "NVV torus noise-free (" << mesh.GetNumberOfVertices() << " vertices, mean edge "
            << mesh.GetMeanEdgeLength() << " mm, radius " << p.GeodesicRadius << " mm): |dk1|/k1 " << 100.0 * e.K1
            << " %, |dk2|/k1 " << 100.0 * e.K2 << " %, e1 " << e.Angle << " deg, invalid " << e.Invalid << std::endl;
  EXPECT_LE(e.K1, 0.023);
  EXPECT_LE(e.Angle, 0.45);
  EXPECT_EQ(e.Invalid, 0u);
  // Normals point into the air: out of the tube.
  std::size_t outward = 0;
  for (std::size_t v = 0; v < mesh.GetNumberOfVertices(); ++v)
  {
    const auto & x = mesh.GetVertex(v);
    const double rho = std::hypot(x[0], x[1]);
    const double radial[3] = { x[0] / rho * (rho - 20.0), x[1] / rho * (rho - 20.0), x[2] };
    outward += radial[0] * g[v].Normal[0] + radial[1] * g[v].Normal[1] + radial[2] * g[v].Normal[2] > 0.0 ? 1 : 0;
  }
  EXPECT_EQ(outward, mesh.GetNumberOfVertices());
}

TEST(NormalVectorVoting, TorusNoisy)
{
  const TriangleSurfaceMesh    mesh = TorusMesh(50.0); // 1/20 of the edge contrast
  NormalVectorVotingParameters p;
  p.GeodesicRadius = 7.0;
  const auto   g = ComputeNormalVectorVotingCurvature(mesh, p);
  const Errors e = Measure(mesh, g, T::Torus({ { 0.0, 0.0, 0.0 } }, 20.0, 8.0));
  std::cout << "NVV torus noise 50 (radius " << p.GeodesicRadius << " mm): |dk1|/k1 " << 100.0 * e.K1 << " %, e1 "
            << e.Angle << " deg" << std::endl;
  EXPECT_LE(e.K1, 0.069);
  EXPECT_LE(e.Angle, 1.5);
}

TEST(NormalVectorVoting, EllipsoidNoiseFree)
{
  const T::Shape               shape = T::Ellipsoid({ { 0.0, 0.0, 0.0 } }, 15.0, 12.0, 9.0);
  const auto                   image = T::Render(shape, CentredGrid(38, 32, 26));
  const auto                   mesh = polypcad::ExtractIsoSurfaceMesh(image, -500.0, { { 0.0, 0.0, 0.0 } }, 0.0, 0.0);
  NormalVectorVotingParameters p;
  p.GeodesicRadius = 4.0;
  const auto   g = ComputeNormalVectorVotingCurvature(mesh, p);
  const Errors e = Measure(mesh, g, shape);
  std::cout << "NVV ellipsoid 15/12/9 noise-free: |dk1|/k1 " << 100.0 * e.K1 << " %, |dk2|/k1 " << 100.0 * e.K2 << " %"
            << std::endl;
  EXPECT_LE(e.K1, 0.023);
  EXPECT_LE(e.K2, 0.023);
  // Convex tissue: both curvatures positive everywhere.
  for (const auto & x : g)
  {
    EXPECT_GT(x.K2, 0.0);
  }
}

TEST(NormalVectorVoting, SameForAnyThreadCount)
{
  const T::Shape shape = T::Sphere({ { 0.0, 0.0, 0.0 } }, 6.0);
  const auto     mesh =
    polypcad::ExtractIsoSurfaceMesh(T::Render(shape, CentredGrid(20, 20, 20)), -500.0, { { 0.0, 0.0, 0.0 } }, 0.0, 0.0);
  auto one = itk::MultiThreaderBase::New();
  one->SetMaximumNumberOfThreads(1);
  one->SetNumberOfWorkUnits(1);
  auto three = itk::MultiThreaderBase::New();
  three->SetNumberOfWorkUnits(3);
  const auto a = ComputeNormalVectorVotingCurvature(mesh, {}, one);
  const auto b = ComputeNormalVectorVotingCurvature(mesh, {}, three);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t v = 0; v < a.size(); ++v)
  {
    EXPECT_EQ(a[v].K1, b[v].K1);
    EXPECT_EQ(a[v].K2, b[v].K2);
    EXPECT_EQ(a[v].E1, b[v].E1);
  }
}

TEST(MeshBridge, ObliqueAnisotropicGridAndPatch)
{
  // A sphere of radius 8 mm on 0.77 x 0.77 x 1.6 mm voxels with rotated direction cosines; a 6 mm patch.
  const T::Point3 c{ { 2.0, -1.0, 3.0 } };
  const T::Shape  sphere = T::Sphere(c, 8.0);
  T::Grid         grid;
  grid.Size = { { 40, 40, 22 } };
  grid.Spacing = { { 0.77, 0.77, 1.6 } };
  const double a = 0.5, ca = std::cos(a), sa = std::sin(a);
  grid.Direction = { { ca, -sa, 0.0, sa, ca, 0.0, 0.0, 0.0, 1.0 } };
  // Origin so that the grid's centre is the sphere's centre.
  const double half[3] = { 0.5 * 39 * 0.77, 0.5 * 39 * 0.77, 0.5 * 21 * 1.6 };
  grid.Origin = { { c[0] - (ca * half[0] - sa * half[1]), c[1] - (sa * half[0] + ca * half[1]), c[2] - half[2] } };
  const auto      image = T::Render(sphere, grid, 1.5); // an edge wide enough for linear steps of 1.6 mm
  const T::Point3 top{ { c[0], c[1], c[2] + 8.0 } };
  const auto      mesh = polypcad::ExtractIsoSurfaceMesh(image, -500.0, top, 6.0, 0.0);
  ASSERT_GT(mesh.GetNumberOfTriangles(), 100u);
  double      worst = 0.0;
  std::size_t outward = 0;
  for (std::size_t v = 0; v < mesh.GetNumberOfVertices(); ++v)
  {
    worst = std::max(worst, std::abs(sphere.Phi(mesh.GetVertex(v))));
  }
  for (std::size_t t = 0; t < mesh.GetNumberOfTriangles(); ++t)
  {
    const auto   x = mesh.GetTriangleCentroid(t);
    const auto & n = mesh.GetTriangleNormal(t);
    outward += (x[0] - c[0]) * n[0] + (x[1] - c[1]) * n[1] + (x[2] - c[2]) * n[2] > 0.0 ? 1 : 0;
    // Only the patch's box: every triangle near the top of the sphere.
    EXPECT_GT(x[2] - c[2], 0.0);
  }
  EXPECT_LT(worst, 0.1); // vertices on the true surface (linear interpolation along voxel edges)
  EXPECT_EQ(outward, mesh.GetNumberOfTriangles()); // normals into the air
  const auto  g = ComputeNormalVectorVotingCurvature(mesh, {});
  double      sum = 0.0;
  std::size_t n = 0;
  for (std::size_t v = 0; v < mesh.GetNumberOfVertices(); ++v)
  {
    const auto & x = mesh.GetVertex(v);
    if (std::hypot(x[0] - top[0], x[1] - top[1], x[2] - top[2]) < 3.0 && g[v].Status != GeometryStatus::Flat)
    {
      sum += 0.5 * (g[v].K1 + g[v].K2);
      ++n;
    }
  }
  ASSERT_GT(n, 10u);
  EXPECT_NEAR(sum / n, 1.0 / 8.0, 0.05 / 8.0); // mean curvature of the cap within 5 %
}

TEST(TriangleSurfaceMesh, BadMeshesAreReported)
{
  using P = TriangleSurfaceMesh::PointType;
  // Three triangles on one edge (0, 1): non-manifold; a fourth with a repeated corner: degenerate.
  const std::vector<P> v = { { { 0, 0, 0 } }, { { 1, 0, 0 } }, { { 0, 1, 0 } }, { { 0, -1, 0 } }, { { 0, 0, 1 } } };
  const TriangleSurfaceMesh mesh(v, { { { 0, 1, 2 } }, { { 1, 0, 3 } }, { { 0, 1, 4 } }, { { 2, 2, 3 } } });
  EXPECT_EQ(mesh.GetTopologyReport().NonManifoldEdges, 1u);
  EXPECT_EQ(mesh.GetTopologyReport().DegenerateTriangles, 1u);
  EXPECT_TRUE(mesh.IsNonManifoldEdge(0, 0));
  EXPECT_EQ(mesh.GetNeighbor(0, 0), TriangleSurfaceMesh::NoNeighbor);
  EXPECT_TRUE(mesh.IsDegenerate(3));
  EXPECT_GT(mesh.GetTopologyReport().BoundaryEdges, 0u);
  const auto g = ComputeNormalVectorVotingCurvature(mesh, {});
  for (const auto & x : g)
  {
    EXPECT_TRUE(std::isfinite(x.K1) && std::isfinite(x.K2));
    EXPECT_EQ(x.Status, GeometryStatus::Flat); // too few voters
  }
  // A corner index out of range, a non-finite vertex: one-line errors.
  EXPECT_THROW(TriangleSurfaceMesh(v, { { { 0, 1, 9 } } }), itk::ExceptionObject);
  EXPECT_THROW(TriangleSurfaceMesh({ { { 0, 0, std::nan("") } } }, {}), itk::ExceptionObject);
  NormalVectorVotingParameters bad;
  bad.GeodesicRadius = -1.0;
  EXPECT_THROW(ComputeNormalVectorVotingCurvature(mesh, bad), itk::ExceptionObject);
  // No surface in the patch: an empty mesh, no estimate.
  const T::Shape sphere = T::Sphere({ { 0.0, 0.0, 0.0 } }, 6.0);
  const auto     empty = polypcad::ExtractIsoSurfaceMesh(
    T::Render(sphere, CentredGrid(20, 20, 20)), -500.0, { { 100.0, 0.0, 0.0 } }, 5.0, 1.0);
  EXPECT_TRUE(empty.IsEmpty());
  EXPECT_TRUE(ComputeNormalVectorVotingCurvature(empty, {}).empty());
}

TEST(TriangleSurfaceMesh, HoleGivesBoundaryEdges)
{
  const TriangleSurfaceMesh closed = TorusMesh(0.0);
  auto                      triangles = closed.GetTriangles();
  triangles.erase(triangles.begin() + 100, triangles.begin() + 110);
  const TriangleSurfaceMesh holed(closed.GetVertices(), triangles);
  EXPECT_GE(holed.GetTopologyReport().BoundaryEdges, 12u);
  EXPECT_EQ(holed.GetTopologyReport().NonManifoldEdges, 0u);
}


CurvatureLineTracerParameters
TorusTracing()
{
  CurvatureLineTracerParameters p = CurvatureLineTracerParameters::Defaults(std::sqrt(3.0));
  p.UsePatch = false;
  p.InitialSeedSearch = 2.0;
  return p;
}

/** Distance from the tube's centre circle (R = 20 in the plane z = 0). */
double
TubeRadius(const std::array<double, 3> & x)
{
  return std::hypot(std::hypot(x[0], x[1]) - 20.0, x[2]);
}

TEST(MeshCurvatureLineTracer, TorusCrossSectionsClose)
{
  const TriangleSurfaceMesh    mesh = TorusMesh(0.0);
  NormalVectorVotingParameters nvv;
  nvv.GeodesicRadius = 5.0;
  const auto                    curvature = ComputeNormalVectorVotingCurvature(mesh, nvv);
  CurvatureLineTracerParameters p = TorusTracing();
  p.MaximumStreamlines = 1;
  p.Termination = TerminationRule::Closure; // the miss distance at the seed measures the tracing's accuracy
  const MeshCurvatureLineTracer tracer(mesh, curvature, p);
  CurvatureLineTracerParameters paper = p;
  paper.Termination = TerminationRule::Paper;
  const MeshCurvatureLineTracer paperTracer(mesh, curvature, paper);
  // One cross-section circle from each of eight seeds around the ring (outer equator, and 3 mm above it).
  std::size_t points = 0;
  double      worstGap = 0.0;
  double      paperLengths = 0.0;
  for (unsigned int i = 0; i < 8; ++i)
  {
    const double phi = 0.25 * 3.14159265358979 * i + 0.1;
    const double z = i % 2 ? 3.0 : 0.0;
    const double rho = 20.0 + std::sqrt(64.0 - z * z);
    const auto   result =
      tracer.TraceFamily(StreamlineFamily::Maximum, { { { rho * std::cos(phi), rho * std::sin(phi), z } } });
    ASSERT_EQ(result.Streamlines.size(), 1u);
    const auto & line = result.Streamlines[0];
    // Under the paper's termination the same circle is traced round and ends where it meets itself again:
    // closed (§5.2), not followed round a second time.
    {
      const auto again =
        paperTracer.TraceFamily(StreamlineFamily::Maximum, { { { rho * std::cos(phi), rho * std::sin(phi), z } } });
      ASSERT_EQ(again.Streamlines.size(), 1u);
      const auto & once = again.Streamlines[0];
      EXPECT_TRUE(once.Closed);
      EXPECT_TRUE(once.ForwardStop == StreamlineStopReason::Retraced ||
                  once.BackwardStop == StreamlineStopReason::Retraced);
      EXPECT_GT(once.Length, 2.0 * 3.14159265358979 * 8.0 - 0.5);
      EXPECT_LT(once.Length, 2.0 * 2.0 * 3.14159265358979 * 8.0);
      paperLengths = std::max(paperLengths, once.Length);
    }
    // A cross-section circle of the tube: closed through its seed within 0.1 mm, radius 8 mm.
    EXPECT_TRUE(line.Closed);
    EXPECT_GE(line.ClosureGap, 0.0);
    EXPECT_LT(line.ClosureGap, 0.1);
    worstGap = std::max(worstGap, line.ClosureGap);
    EXPECT_NEAR(line.Length, 2.0 * 3.14159265358979 * 8.0, 0.5);
    double worst = 0.0;
    for (const auto & q : line.Points)
    {
      worst = std::max(worst, std::abs(TubeRadius(q.Position) - 8.0));
      // On the mesh: the closest mesh point is the point itself.
      const auto l = tracer.Locate(q.Position, 0.5);
      ASSERT_GE(l.Triangle, 0);
      const auto x = tracer.Position(l);
      EXPECT_LT(std::hypot(x[0] - q.Position[0], x[1] - q.Position[1], x[2] - q.Position[2]), 1e-9);
      EXPECT_NEAR(q.K1, 1.0 / 8.0, 0.01);
    }
    EXPECT_LT(worst, 0.05);
    // The line stays in its cross-section plane (azimuth phi).
    for (const auto & q : line.Points)
    {
      EXPECT_NEAR(std::atan2(q.Position[1], q.Position[0]), std::atan2(std::sin(phi), std::cos(phi)), 0.01);
    }
    points += line.Points.size();
    EXPECT_EQ(result.MeshStops.BoundaryEdges + result.MeshStops.NonManifoldEdges + result.MeshStops.DegenerateTriangles,
              0u);
  }
  std::cout << "mesh lines on the torus: 8 cross-section circles, " << points << " points, worst closure gap "
            << worstGap << " mm; paper termination: longest line " << paperLengths << " mm" << std::endl;
}

// The mesh equivalent of the iso-surface tests on a polyp with a neck: on the marching-cubes mesh of a CT-like
// sessile polyp (5 mm ball blended into a 25 mm tube wall, 0.77 x 0.77 x 1.6 mm voxels, 20 HU noise) the selected
// line of maximum curvature rings the neck; under the paper's termination it goes on past one turn and winds more
// than 2 pi, under the closure rule it winds about once; neither is summed across a gap it did not cross.
TEST(MeshCurvatureLineTracer, SessilePolypNeckWindsPastOneTurnUnderThePaperRule)
{
  const T::SessilePolypPhantom phantom;
  const auto                   image = phantom.Render();
  const auto                   tip = phantom.PolypTip(0);
  const std::array<double, 3>  centre = { { tip[0] + 1.0, tip[1], tip[2] } };
  const double                 diagonal = std::sqrt(0.77 * 0.77 * 2 + 1.6 * 1.6);
  for (const TerminationRule rule : { TerminationRule::Paper, TerminationRule::Closure })
  {
    auto tracing = CurvatureLineTracerParameters::Defaults(diagonal);
    tracing.Termination = rule;
    const auto patch = polypcad::TraceMeshPatch(image,
                                                T::SessilePolypPhantom::IsoValue,
                                                centre,
                                                16.0,
                                                NormalVectorVotingParameters{},
                                                tracing,
                                                { StreamlineFamily::Maximum });
    auto       calculator = itk::PolypCandidateFeatureCalculator::New();
    calculator->SetStreamlineSet(patch.Streamlines);
    calculator->SetCandidateCenter(centre);
    calculator->Compute();
    const auto & f = calculator->GetFeatures();
    std::cout << "mesh, " << TerminationRuleName(rule) << ": " << f.NumberOfFamilyStreamlines << " max lines, winding "
              << f.MaximumWindingAngle << " rad, mean radius " << f.MeanRadius << " mm, HP " << f.HyperbolicPercentage
              << " %, closed " << f.Closed << ", loops " << f.SelectedLoops << std::endl;
    ASSERT_GE(f.BestStreamline, 0);
    EXPECT_GE(f.HyperbolicPercentage, 50.0);
    EXPECT_TRUE(f.Closed);
    EXPECT_LT(f.LargestLoopGap, calculator->GetClosureDistance());
    EXPECT_GT(f.MeanRadius, 0.8 * phantom.Polyps[0].Radius);
    if (rule == TerminationRule::Paper)
    {
      EXPECT_GT(f.MaximumWindingAngle, 2 * 3.14159265358979);
    }
    else
    {
      EXPECT_GT(f.MaximumWindingAngle, 4.5);
      EXPECT_LT(f.MaximumWindingAngle, 2 * 3.14159265358979 + 0.5);
    }
  }
}

TEST(MeshCurvatureLineTracer, FamiliesTracedConcurrentlyAreTheSame)
{
  const TriangleSurfaceMesh     mesh = TorusMesh(0.0);
  const auto                    curvature = ComputeNormalVectorVotingCurvature(mesh, {});
  CurvatureLineTracerParameters p = CurvatureLineTracerParameters::Defaults(std::sqrt(3.0));
  p.PatchCenter = { { 28.0, 0.0, 0.0 } };
  p.PatchRadius = 10.0;
  p.InitialSeedSearch = 10.0;
  const MeshCurvatureLineTracer tracer(mesh, curvature, p);
  const auto                    sequential = tracer.TraceFamily(StreamlineFamily::Minimum, { p.PatchCenter });
  std::vector<MeshCurvatureLineTracer::FamilyResult> parallel(2);
  auto                                               threader = itk::MultiThreaderBase::New();
  threader->SetNumberOfWorkUnits(2);
  threader->ParallelizeArray(
    0,
    2,
    [&](itk::SizeValueType i) {
      parallel[i] = tracer.TraceFamily(i ? StreamlineFamily::Minimum : StreamlineFamily::Maximum, { p.PatchCenter });
    },
    nullptr);
  ASSERT_GT(sequential.Streamlines.size(), 5u);
  ASSERT_EQ(parallel[1].Streamlines.size(), sequential.Streamlines.size());
  for (std::size_t i = 0; i < sequential.Streamlines.size(); ++i)
  {
    const auto & a = sequential.Streamlines[i];
    const auto & b = parallel[1].Streamlines[i];
    ASSERT_EQ(a.Points.size(), b.Points.size());
    for (std::size_t j = 0; j < a.Points.size(); ++j)
    {
      EXPECT_EQ(a.Points[j].Position, b.Points[j].Position);
    }
  }
  // Inside the patch only, and both families present.
  for (const auto & line : parallel[0].Streamlines)
  {
    for (const auto & q : line.Points)
    {
      EXPECT_LE(std::hypot(q.Position[0] - 28.0, q.Position[1], q.Position[2]), 10.0 + 1e-9);
    }
  }
  EXPECT_GT(parallel[0].Streamlines.size(), 3u);
}

TEST(MeshCurvatureLineTracer, HoleAndDegenerateTrianglesAreRecordedStops)
{
  const TriangleSurfaceMesh closed = TorusMesh(0.0);
  // A hole where the first cross-section circle passes over the top of the tube.
  std::vector<TriangleSurfaceMesh::TriangleType> kept;
  for (std::size_t t = 0; t < closed.GetNumberOfTriangles(); ++t)
  {
    const auto c = closed.GetTriangleCentroid(t);
    if (std::hypot(c[0] - 20.0, c[1], c[2] - 8.0) > 1.5)
    {
      kept.push_back(closed.GetTriangle(t));
    }
  }
  // Slivers: in some triangles far from the hole one corner moves onto the middle of the opposite edge.
  auto                      vertices = closed.GetVertices();
  std::vector<std::uint8_t> moved(vertices.size(), 0);
  std::size_t               slivers = 0;
  for (std::size_t t = 0; t < kept.size(); t += 97)
  {
    const auto & tri = kept[t];
    if (moved[tri[0]] || moved[tri[1]] || moved[tri[2]])
    {
      continue;
    }
    for (unsigned int a = 0; a < 3; ++a)
    {
      vertices[tri[2]][a] = 0.5 * (vertices[tri[0]][a] + vertices[tri[1]][a]);
    }
    moved[tri[0]] = moved[tri[1]] = moved[tri[2]] = 1;
    ++slivers;
  }
  const TriangleSurfaceMesh mesh(vertices, kept);
  EXPECT_GE(mesh.GetTopologyReport().DegenerateTriangles, slivers);
  EXPECT_GT(mesh.GetTopologyReport().BoundaryEdges, 0u);
  NormalVectorVotingParameters nvv;
  nvv.GeodesicRadius = 5.0;
  const auto                    curvature = ComputeNormalVectorVotingCurvature(mesh, nvv);
  const MeshCurvatureLineTracer tracer(mesh, curvature, TorusTracing());
  const auto                    result = tracer.TraceFamily(StreamlineFamily::Maximum, { { { 28.0, 0.0, 0.0 } } });
  ASSERT_FALSE(result.Streamlines.empty());
  // The first line runs into the hole at both ends: two recorded stops, not a closed circle.
  EXPECT_FALSE(result.Streamlines[0].Closed);
  EXPECT_EQ(result.Streamlines[0].ForwardStop, StreamlineStopReason::ProjectionFailed);
  EXPECT_EQ(result.Streamlines[0].BackwardStop, StreamlineStopReason::ProjectionFailed);
  EXPECT_GE(result.MeshStops.BoundaryEdges, 2u);
  EXPECT_GT(result.MeshStops.DegenerateTriangles, 0u);
  EXPECT_GT(result.Summary.StopCounts[static_cast<unsigned int>(StreamlineStopReason::Flat)], 0u);
  for (const auto & line : result.Streamlines)
  {
    for (const auto & q : line.Points)
    {
      EXPECT_TRUE(std::isfinite(q.K1) && std::isfinite(q.Position[0]));
    }
  }
}

TEST(MeshCurvatureLineTracer, EmptyAndFarSurfaces)
{
  const TriangleSurfaceMesh          empty;
  const std::vector<SurfaceGeometry> none;
  const MeshCurvatureLineTracer      tracer(empty, none, TorusTracing());
  const auto                         a = tracer.TraceFamily(StreamlineFamily::Minimum, { { { 0.0, 0.0, 0.0 } } });
  EXPECT_TRUE(a.Streamlines.empty());
  EXPECT_EQ(a.Summary.EmptyReason, "no surface: the mesh of the patch is empty");

  const TriangleSurfaceMesh     mesh = TorusMesh(0.0);
  const auto                    curvature = ComputeNormalVectorVotingCurvature(mesh, {});
  const MeshCurvatureLineTracer far(mesh, curvature, TorusTracing());
  const auto                    b = far.TraceFamily(StreamlineFamily::Maximum, { { { 0.0, 0.0, 30.0 } } });
  EXPECT_TRUE(b.Streamlines.empty());
  EXPECT_EQ(b.Summary.EmptyReason, "no mesh surface within 2 mm of the seed");
  // Wrong number of estimates: a one-line error.
  EXPECT_THROW(MeshCurvatureLineTracer(mesh, none, TorusTracing()), itk::ExceptionObject);
}

} // namespace
