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
// Lines of curvature on implicit iso-surfaces (paper §4.2.2-4.2.3) against analytic truth: the torus's
// cross-section and axial circles, spacing and coverage, umbilic spheres, a sessile-polyp phantom,
// determinism, the writers and bad input.
#include "itkAnalyticVolumes.h"
#include "itkCurvatureLineTracer.h"
#include "itkCurvatureStreamlineSource.h"
#include "itkSessilePolypPhantom.h"
#include "itkStreamlineFeatures.h"
#include "itkStreamlineWriters.h"
#include "itkVolumeGeometryFromImage.h"

#include "itkCommand.h"

#include "gtest/gtest.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

using namespace itk::LinesOfCurvature;
using namespace itk::LinesOfCurvatureTest;

namespace {
constexpr double Pi = 3.14159265358979323846;

/** Torus R 20, r 8 mm about the z axis, 1 mm voxels, erf edge of width 1 mm from -1000 to 0: its -500
 * level set is the true surface. */
struct TorusScene
{
  Shape                   torus = Torus({ { 0, 0, 0 } }, 20.0, 8.0);
  ImageType::Pointer      image;
  VolumeGeometry          geometry;
  static constexpr double Iso = -500.0;
  TorusScene()
  {
    Grid g;
    g.Size = { { 72, 72, 32 } };
    g.Origin = { { -35.5, -35.5, -15.5 } };
    image = Render(torus, g, 1.0, -1000.0, 0.0);
    geometry = MakeVolumeGeometry(image.GetPointer());
  }
  static Point3
  Surface(double phi, double theta)
  {
    return { { (20.0 + 8.0 * std::cos(theta)) * std::cos(phi),
               (20.0 + 8.0 * std::cos(theta)) * std::sin(phi),
               8.0 * std::sin(theta) } };
  }
};

double
Distance(const std::array<double, 3> & a, const std::array<double, 3> & b)
{
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

/** Figures of one traced analytic circle. */
struct CircleFigures
{
  bool        Closed{ false };
  double      Gap{ -1.0 };
  double      WorstSurfaceDistance{ 0.0 };
  double      MeanAngle{ 0.0 };
  std::size_t Points{ 0 };
  double      Length{ 0.0 };
  std::string Stops;
};

CircleFigures
MeasureCircle(const TorusScene & scene, const Streamline & line)
{
  CircleFigures f;
  f.Closed = line.Closed;
  f.Gap = line.ClosureGap;
  f.Points = line.Points.size();
  f.Length = line.Length;
  f.Stops = std::string(StreamlineStopReasonName(line.BackwardStop)) + "/" + StreamlineStopReasonName(line.ForwardStop);
  double angle = 0.0;
  for (std::size_t i = 0; i < line.Points.size(); ++i)
  {
    const auto & p = line.Points[i].Position;
    f.WorstSurfaceDistance = std::max(f.WorstSurfaceDistance, std::abs(scene.torus.Phi(p)));
    if (i + 1 < line.Points.size())
    {
      const auto & q = line.Points[i + 1].Position;
      const Point3 mid = { { 0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]), 0.5 * (p[2] + q[2]) } };
      const Truth  t = scene.torus.TruthAt(mid);
      const auto   segment = Vec(q[0] - p[0], q[1] - p[1], q[2] - p[2]);
      angle += LineAngleDegrees(segment, line.Family == StreamlineFamily::Maximum ? t.E1 : t.E2);
    }
  }
  f.MeanAngle = line.Points.size() > 1 ? angle / (line.Points.size() - 1) : 0.0;
  return f;
}

struct Setting
{
  IntegratorType    Integrator;
  InterpolationMode Interpolation;
};
std::string
SettingName(const Setting & s)
{
  return std::string(IntegratorTypeName(s.Integrator)) + "_" + InterpolationModeName(s.Interpolation);
}
} // namespace

class TorusCircles : public ::testing::TestWithParam<Setting>
{};

// One family on the torus is the tube's cross-section circles (e1, k1 = 1/8), the other the circles
// about the axis (e2).  A line traced from one seed must come back to it after one turn: under the closure rule
// the miss distance at the seed measures the tracing's accuracy.  Under the paper's termination an exact orbit
// (RK4 + cubic) retraces itself after one turn and ends there, not going round again.
TEST_P(TorusCircles, CloseAfterOneTurnOnTheTrueSurface)
{
  const TorusScene              scene;
  const GaussianDerivativeField field(scene.image->GetBufferPointer(), scene.geometry, 1.0);
  const IsoSurfaceEvaluator     evaluator(field, GetParam().Interpolation);
  auto                          p = CurvatureLineTracerParameters::Defaults(scene.geometry.VoxelDiagonal());
  p.IsoValue = TorusScene::Iso;
  p.Integrator = GetParam().Integrator;
  p.UsePatch = false;
  p.MaximumStreamlines = 1;
  p.InitialSeedSearch = 5.0;
  p.Termination = TerminationRule::Closure;
  const CurvatureLineTracer tracer(evaluator, p);
  const bool                rk4Cubic =
    GetParam().Integrator == IntegratorType::RungeKutta4 && GetParam().Interpolation == InterpolationMode::Cubic;
  if (rk4Cubic)
  {
    auto paper = p;
    paper.Termination = TerminationRule::Paper;
    const CurvatureLineTracer once(evaluator, paper);
    for (const StreamlineFamily family : { StreamlineFamily::Maximum, StreamlineFamily::Minimum })
    {
      const auto result = once.TraceFamily(family, { TorusScene::Surface(0.3, 0.7) });
      ASSERT_EQ(result.Streamlines.size(), 1u) << result.Summary.EmptyReason;
      const auto & line = result.Streamlines.front();
      const double circumference =
        family == StreamlineFamily::Maximum ? 2 * Pi * 8.0 : 2 * Pi * (20.0 + 8.0 * std::cos(0.7));
      EXPECT_TRUE(line.Closed);
      EXPECT_TRUE(line.Loop);
      EXPECT_TRUE(line.ForwardStop == StreamlineStopReason::Retraced ||
                  line.BackwardStop == StreamlineStopReason::Retraced);
      EXPECT_NEAR(line.Length, circumference, 0.01 * circumference);
    }
  }

  for (const StreamlineFamily family : { StreamlineFamily::Maximum, StreamlineFamily::Minimum })
  {
    const auto result = tracer.TraceFamily(family, { TorusScene::Surface(0.3, 0.7) });
    ASSERT_EQ(result.Streamlines.size(), 1u) << result.Summary.EmptyReason;
    const CircleFigures f = MeasureCircle(scene, result.Streamlines.front());
    const double        circumference =
      family == StreamlineFamily::Maximum ? 2 * Pi * 8.0 : 2 * Pi * (20.0 + 8.0 * std::cos(0.7));
    std::cout << SettingName(GetParam()) << " " << StreamlineFamilyName(family) << ": closed " << f.Closed
              << ", closure gap " << f.Gap << " mm, worst distance to the true surface " << f.WorstSurfaceDistance
              << " mm, mean angle to the analytic direction " << f.MeanAngle << " deg, " << f.Points
              << " points, length " << f.Length << " mm (circle " << circumference << "), stops " << f.Stops
              << std::endl;
    EXPECT_TRUE(f.Closed);
    EXPECT_NEAR(f.Length, circumference, 0.01 * circumference);
    if (rk4Cubic)
    {
      // The bar for RK4 with the higher-order interpolation.
      EXPECT_LE(f.Gap, 0.05);
      EXPECT_LE(f.WorstSurfaceDistance, 0.01);
      EXPECT_LE(f.MeanAngle, 0.5);
    }
    else
    {
      // Every setting: the loop closes, and the points stay near the surface.  (Euler drifts across the
      // axial circles, which are not geodesics: about 0.6 mm per turn with linear interpolation.)
      EXPECT_LE(f.Gap, 1.0);
      EXPECT_LE(f.WorstSurfaceDistance, 0.05);
      EXPECT_LE(f.MeanAngle, 2.0);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Settings,
                         TorusCircles,
                         ::testing::Values(Setting{ IntegratorType::RungeKutta4, InterpolationMode::Cubic },
                                           Setting{ IntegratorType::Euler, InterpolationMode::Linear },
                                           Setting{ IntegratorType::RungeKutta2, InterpolationMode::Cubic },
                                           Setting{ IntegratorType::RungeKutta4, InterpolationMode::Linear }),
                         [](const auto & info) { return SettingName(info.param); });

// Fig. 5: a straight step of length L along a direction of normal curvature k leaves the surface by
// epsL when L = sqrt(epsL (2/|k| + epsL)); so the step is bounded by the curvature along the traced direction.
// On a solid cylinder of radius 6 mm the circles about its axis (e1, k1 = 1/6) take that step and the lines along
// its axis (e2, k2 = 0) take Lmax; bounding the step by the other family's curvature would swap the two.
TEST(CurvatureLineTracer, StepIsBoundedByTheCurvatureAlongTheLine)
{
  const double R = 6.0;
  Grid         g;
  g.Size = { { 40, 40, 40 } };
  g.Origin = { { -19.5, -19.5, -19.5 } };
  const auto                    image = Render(Cylinder({ { 0, 0, 0 } }, Vec(0, 0, 1), R), g, 1.0, -1000.0, 0.0);
  const VolumeGeometry          geometry = MakeVolumeGeometry(image.GetPointer());
  const GaussianDerivativeField field(image->GetBufferPointer(), geometry, 1.0);
  const IsoSurfaceEvaluator     evaluator(field, InterpolationMode::Cubic);
  auto                          p = CurvatureLineTracerParameters::Defaults(geometry.VoxelDiagonal());
  p.IsoValue = -500.0;
  p.Integrator = IntegratorType::Euler; // a straight step along the tangent, as in Fig. 5
  p.EpsilonL = 0.1;
  p.MaximumStep = 2.0;
  p.UsePatch = false;
  p.MaximumStreamlines = 1;
  p.MaximumStepsPerHalf = 6;
  const CurvatureLineTracer tracer(evaluator, p);
  const double              circleStep = std::sqrt(p.EpsilonL * (2.0 * R + p.EpsilonL));
  EXPECT_NEAR(tracer.StepLength(1.0 / R), circleStep, 1e-12);
  const Point3 seed = { { R, 0.0, 0.0 } };
  for (const StreamlineFamily family : { StreamlineFamily::Maximum, StreamlineFamily::Minimum })
  {
    const auto result = tracer.TraceFamily(family, { seed });
    ASSERT_EQ(result.Streamlines.size(), 1u) << result.Summary.EmptyReason;
    const auto & line = result.Streamlines.front();
    ASSERT_EQ(line.Points.size(), 13u); // six steps each way from the seed
    // A step of L along the circle's tangent, projected back onto the circle, is a chord of 2 R sin(atan(L/R)/2).
    const double expected =
      family == StreamlineFamily::Maximum ? 2.0 * R * std::sin(0.5 * std::atan(circleStep / R)) : p.MaximumStep;
    for (std::size_t i = 1; i < line.Points.size(); ++i)
    {
      EXPECT_NEAR(Distance(line.Points[i].Position, line.Points[i - 1].Position), expected, 0.01 * expected)
        << StreamlineFamilyName(family) << " segment " << i;
    }
  }
  // The choice of curvature in one place.
  SurfaceGeometry onCylinder;
  onCylinder.K1 = 1.0 / R;
  onCylinder.K2 = 0.0;
  EXPECT_DOUBLE_EQ(CurvatureLineTracer::TracedCurvature(StreamlineFamily::Maximum, onCylinder), 1.0 / R);
  EXPECT_DOUBLE_EQ(CurvatureLineTracer::ControllingCurvature(StreamlineFamily::Maximum, onCylinder), 0.0);
  EXPECT_DOUBLE_EQ(CurvatureLineTracer::TracedCurvature(StreamlineFamily::Minimum, onCylinder), 0.0);
}

namespace {
using SourceType = itk::CurvatureStreamlineSource<ImageType>;

SourceType::Pointer
TorusPatchSource(const TorusScene & scene, SeedingMode seeding)
{
  auto source = SourceType::New();
  source->SetInput(scene.image);
  source->SetIsoValue(TorusScene::Iso);
  source->SetSigma(1.0);
  const Point3          c = TorusScene::Surface(0.0, 0.5);
  SourceType::PointType centre;
  for (unsigned int a = 0; a < 3; ++a)
  {
    centre[a] = c[a];
  }
  source->SetCenter(centre);
  source->SetRadius(16.0);
  source->SetSeeding(seeding);
  source->SetEvenSpacing(2.0);
  return source;
}

/** Spacing and coverage of a patch of streamlines against the analytic torus. */
void
CheckSpacingAndCoverage(const TorusScene & scene, SourceType * source, const char * label)
{
  source->Update();
  const auto * set = source->GetOutput();
  const auto & p = source->GetTracerParameters();
  // A tracer with the same parameters gives the d_s and d_v formulas (with their clamps).
  const GaussianDerivativeField field(scene.image->GetBufferPointer(), scene.geometry, 1.0);
  const IsoSurfaceEvaluator     evaluator(field);
  const CurvatureLineTracer     formulas(evaluator, p);
  const auto &                  lines = set->GetStreamlines();
  for (const StreamlineFamily family : { StreamlineFamily::Maximum, StreamlineFamily::Minimum })
  {
    ASSERT_GT(set->GetNumberOfStreamlines(family), 3u);
    // No two points of different streamlines of one family closer than d_v (of the point traced later).
    double worstRatio = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < lines.size(); ++a)
    {
      for (std::size_t b = a + 1; b < lines.size(); ++b)
      {
        if (lines[a].Family != family || lines[b].Family != family)
        {
          continue;
        }
        for (const auto & q : lines[b].Points)
        {
          const double dv = formulas.ValidationDistance(family == StreamlineFamily::Maximum ? q.K2 : q.K1);
          for (const auto & r : lines[a].Points)
          {
            worstRatio = std::min(worstRatio, Distance(q.Position, r.Position) / dv);
          }
        }
      }
    }
    // Every surface point of the patch within 2 d_s of a streamline of the family.
    double       worstCoverage = 0.0;
    unsigned int samples = 0;
    for (int i = 0; i < 360; ++i)
    {
      for (int j = 0; j < 120; ++j)
      {
        const Point3 s = TorusScene::Surface(2 * Pi * i / 360.0, 2 * Pi * j / 120.0);
        if (Distance(s, p.PatchCenter) > p.PatchRadius - 1.0)
        {
          continue;
        }
        const Truth  t = scene.torus.TruthAt(s);
        const double ds = formulas.SeedSpacing(family == StreamlineFamily::Maximum ? t.K2 : t.K1);
        double       nearest = std::numeric_limits<double>::infinity();
        for (const auto & line : lines)
        {
          if (line.Family != family)
          {
            continue;
          }
          for (const auto & q : line.Points)
          {
            nearest = std::min(nearest, Distance(s, q.Position));
          }
        }
        worstCoverage = std::max(worstCoverage, nearest / ds);
        ++samples;
      }
    }
    std::cout << label << " " << StreamlineFamilyName(family) << ": " << set->GetNumberOfStreamlines(family)
              << " streamlines, " << set->GetNumberOfPoints(family) << " points; closest pair of different streamlines "
              << worstRatio << " d_v; farthest of " << samples << " surface samples " << worstCoverage
              << " d_s from a streamline" << std::endl;
    EXPECT_GE(worstRatio, 0.9);
    EXPECT_LE(worstCoverage, 2.0);
  }
}
} // namespace

TEST(CurvatureStreamlineSource, CurvatureControlledSpacingOnTorusPatch)
{
  const TorusScene scene;
  auto             source = TorusPatchSource(scene, SeedingMode::CurvatureControlled);
  CheckSpacingAndCoverage(scene, source, "curvature spacing");
}

TEST(CurvatureStreamlineSource, EvenSpacingOnTorusPatch)
{
  const TorusScene scene;
  auto             source = TorusPatchSource(scene, SeedingMode::EvenlySpaced);
  CheckSpacingAndCoverage(scene, source, "even spacing 2 mm");
}

TEST(CurvatureStreamlineSource, IdenticalWhateverTheThreadCount)
{
  const TorusScene scene;
  auto             one = TorusPatchSource(scene, SeedingMode::CurvatureControlled);
  one->SetNumberOfWorkUnits(1);
  one->Update();
  auto two = TorusPatchSource(scene, SeedingMode::CurvatureControlled);
  two->SetNumberOfWorkUnits(2);
  two->Update();
  const auto & a = one->GetOutput()->GetStreamlines();
  const auto & b = two->GetOutput()->GetStreamlines();
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 0u);
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    ASSERT_EQ(a[i].Family, b[i].Family);
    ASSERT_EQ(a[i].Points.size(), b[i].Points.size());
    for (std::size_t j = 0; j < a[i].Points.size(); ++j)
    {
      ASSERT_EQ(a[i].Points[j].Position, b[i].Points[j].Position);
    }
  }
}

// Many patches at once (one derivative field, work items per patch and family): the same lines as one
// patch at a time, whatever the number of work units.
TEST(CurvatureLineTracer, ManyPatchesInParallelMatchOneAtATime)
{
  const TorusScene              scene;
  const GaussianDerivativeField field(scene.image->GetBufferPointer(), scene.geometry, 1.0);
  const IsoSurfaceEvaluator     evaluator(field);
  auto                          p = CurvatureLineTracerParameters::Defaults(scene.geometry.VoxelDiagonal());
  p.IsoValue = TorusScene::Iso;
  const std::vector<CurvatureLineTracer::PointType> centres = { TorusScene::Surface(0.0, 0.5),
                                                                TorusScene::Surface(1.5, 2.0),
                                                                TorusScene::Surface(3.0, -1.0),
                                                                TorusScene::Surface(4.5, 3.1) };
  const std::vector<StreamlineFamily>               families = { StreamlineFamily::Maximum, StreamlineFamily::Minimum };
  std::vector<std::vector<std::vector<Streamline>>> runs;
  for (const unsigned int workUnits : { 1u, 2u, 8u })
  {
    auto threader = itk::MultiThreaderBase::New();
    threader->SetNumberOfWorkUnits(workUnits);
    const auto results = TracePatches(evaluator, p, centres, 10.0, families, threader);
    ASSERT_EQ(results.size(), centres.size());
    std::vector<std::vector<Streamline>> flat;
    for (const auto & patch : results)
    {
      for (const auto & family : patch)
      {
        EXPECT_FALSE(family.Streamlines.empty());
        flat.push_back(family.Streamlines);
      }
    }
    runs.push_back(flat);
  }
  // One at a time, in this thread.
  std::vector<std::vector<Streamline>> sequential;
  for (const auto & c : centres)
  {
    auto q = p;
    q.PatchCenter = c;
    q.PatchRadius = 10.0;
    q.InitialSeedSearch = 10.0;
    const CurvatureLineTracer tracer(evaluator, q);
    for (const auto family : families)
    {
      sequential.push_back(tracer.TraceFamily(family, { c }).Streamlines);
    }
  }
  runs.push_back(sequential);
  for (std::size_t r = 1; r < runs.size(); ++r)
  {
    ASSERT_EQ(runs[r].size(), runs[0].size());
    for (std::size_t i = 0; i < runs[0].size(); ++i)
    {
      ASSERT_EQ(runs[r][i].size(), runs[0][i].size());
      for (std::size_t j = 0; j < runs[0][i].size(); ++j)
      {
        ASSERT_EQ(runs[r][i][j].Points.size(), runs[0][i][j].Points.size());
        for (std::size_t k = 0; k < runs[0][i][j].Points.size(); ++k)
        {
          ASSERT_EQ(runs[r][i][j].Points[k].Position, runs[0][i][j].Points[k].Position);
        }
      }
    }
  }
}

// At an umbilic point the principal directions are undefined: a sphere gives a finite output whose
// summary says the lines stopped (or never started) at umbilic points.
TEST(CurvatureStreamlineSource, SphereIsUmbilicFiniteWithStopReason)
{
  for (const double noise : { 0.0, 20.0 })
  {
    Grid g;
    g.Size = { { 40, 40, 40 } };
    g.Origin = { { -19.5, -19.5, -19.5 } };
    auto image = Render(Sphere({ { 0, 0, 0 } }, 10.0), g, 1.0, -1000.0, 0.0, noise, 3);
    auto source = SourceType::New();
    source->SetInput(image);
    source->SetIsoValue(-500.0);
    SourceType::PointType centre;
    centre[0] = 0.0;
    centre[1] = 2.0;
    centre[2] = 9.5;
    source->SetCenter(centre);
    source->Update();
    const auto * set = source->GetOutput();
    for (const StreamlineFamily family : { StreamlineFamily::Maximum, StreamlineFamily::Minimum })
    {
      const auto & s = set->GetSummary(family);
      const auto   umbilic = s.StopCounts[static_cast<unsigned int>(StreamlineStopReason::Umbilic)];
      std::cout << "sphere R 10, noise " << noise << " HU, " << StreamlineFamilyName(family) << ": "
                << set->GetNumberOfStreamlines(family) << " streamlines, " << set->GetNumberOfPoints(family)
                << " points, seeds tried " << s.SeedsTried << ", degenerate " << s.SeedsDegenerate << ", umbilic stops "
                << umbilic << (s.EmptyReason.empty() ? "" : ", empty: ") << s.EmptyReason << std::endl;
      EXPECT_TRUE(s.Traced);
      EXPECT_FALSE(s.ReachedMaximumStreamlines);
      EXPECT_GT(umbilic, 0u);
      for (const auto & line : set->GetStreamlines())
      {
        for (const auto & q : line.Points)
        {
          EXPECT_TRUE(std::isfinite(q.Position[0] + q.Position[1] + q.Position[2] + q.K1 + q.K2));
        }
      }
    }
  }
}

// The sessile polyp phantom (0.77 x 0.77 x 1.6 mm, 20 HU noise), paper defaults: the maximum-curvature
// family holds a streamline that goes (almost) all the way round the polyp's neck.
TEST(CurvatureStreamlineSource, SessilePolypNeckHasClosedMaximumLine)
{
  const SessilePolypPhantom phantom;
  auto                      image = phantom.Render();
  auto                      source = SourceType::New();
  source->SetInput(image);
  const Point3          tip = phantom.PolypTip(0);
  SourceType::PointType centre;
  centre[0] = tip[0] + 1.0;
  centre[1] = tip[1];
  centre[2] = tip[2];
  source->SetCenter(centre);
  source->SetFamilies(StreamlineFamilySelection::Maximum);
  source->Update();
  const auto * set = source->GetOutput();
  const Point3 axis = phantom.PolypCentre(0); // the polyp's axis is the x axis through this point
  double       bestSweep = 0.0;
  double       bestGap = -1.0;
  bool         bestClosed = false;
  double       bestRadius = 0.0;
  for (const auto & line : set->GetStreamlines())
  {
    double sweep = 0.0, radius = 0.0;
    for (std::size_t i = 0; i < line.Points.size(); ++i)
    {
      const auto & a = line.Points[i].Position;
      const auto & b = line.Points[(i + 1) % line.Points.size()].Position;
      radius += std::hypot(a[1] - axis[1], a[2] - axis[2]) / line.Points.size();
      if (i + 1 == line.Points.size() && !line.Closed)
      {
        break;
      }
      double d = std::atan2(b[2] - axis[2], b[1] - axis[1]) - std::atan2(a[2] - axis[2], a[1] - axis[1]);
      d = std::remainder(d, 2 * Pi);
      sweep += d;
    }
    // The neck: between the polyp's ball and the wall, hyperbolic (k1 > 0 > k2) for most of the line.
    std::size_t hyperbolic = 0;
    for (const auto & q : line.Points)
    {
      hyperbolic += q.K1 > 0.0 && q.K2 < 0.0 ? 1 : 0;
    }
    const bool aroundNeck = radius >= 0.8 * phantom.Polyps[0].Radius &&
                            radius <= phantom.Polyps[0].Radius + 2.0 * phantom.Blend &&
                            2 * hyperbolic >= line.Points.size();
    if (aroundNeck && std::abs(sweep) > std::abs(bestSweep))
    {
      bestSweep = sweep;
      bestGap = line.Closed ? line.ClosureGap : Distance(line.Points.front().Position, line.Points.back().Position);
      bestClosed = line.Closed;
      bestRadius = radius;
    }
  }
  std::cout << "sessile polyp (radius " << phantom.Polyps[0].Radius
            << " mm): " << set->GetNumberOfStreamlines(StreamlineFamily::Maximum) << " max streamlines, "
            << set->GetNumberOfClosedStreamlines(StreamlineFamily::Maximum)
            << " closed; of those on the (hyperbolic) neck the one farthest round the polyp axis sweeps "
            << std::abs(bestSweep) * 180 / Pi << " deg at mean radius " << bestRadius << " mm, closed " << bestClosed
            << ", gap " << bestGap << " mm" << std::endl;
  EXPECT_GE(std::abs(bestSweep), 2 * Pi * 330.0 / 360.0);
  EXPECT_TRUE(bestClosed || bestGap < 2.0);
}

// A candidate's centre can lie inside a pedunculated polyp's head, where the gradient leads down the
// stalk: the first seed is then the nearest surface point, and the maximum-curvature family still holds
// a closed line around the polyp's axis on its hyperbolic neck (the head's underside and the stalk).  Under the
// closure rule it is a loop on the neck; under the paper's termination the line goes on round the axis, past one
// turn, and winds more than 2 pi.
TEST(CurvatureLineTracer, SeedInsideAPedunculatedHeadFindsTheNeck)
{
  const PedunculatedPolypScene  scene;
  const VolumeGeometry          geometry = MakeVolumeGeometry(scene.Image.GetPointer());
  const GaussianDerivativeField field(scene.Image->GetBufferPointer(), geometry, 2.0);
  const IsoSurfaceEvaluator     evaluator(field);
  for (const TerminationRule rule : { TerminationRule::Closure, TerminationRule::Paper })
  {
    auto p = CurvatureLineTracerParameters::Defaults(geometry.VoxelDiagonal());
    p.IsoValue = PedunculatedPolypScene::Iso;
    p.Termination = rule;
    const Point3 inside = { { 0.1, -0.05, 7.4 } }; // 1.6 mm below the head's centre, towards the stalk
    p.PatchCenter = inside;
    p.PatchRadius = 10.0;
    p.InitialSeedSearch = 10.0;
    ASSERT_FALSE(evaluator.Project(inside, p.IsoValue, p.ProjectionStep, p.InitialSeedSearch).Success)
      << "the scene no longer shows the gradient march missing the head";
    const CurvatureLineTracer tracer(evaluator, p);
    const auto                result = tracer.TraceFamily(StreamlineFamily::Maximum, { inside });
    ASSERT_FALSE(result.Streamlines.empty()) << result.Summary.EmptyReason;
    const auto & seed = result.Streamlines.front().Seed;
    EXPECT_LT(std::abs(scene.Polyp.Phi(seed)), 0.1);
    EXPECT_LT(Distance(seed, inside), 2.0); // the head's underside, 1.6 mm off; not the wall 7.4 mm below
    // Closed lines about the z axis on the neck: mostly hyperbolic, centred on the axis.
    unsigned int neckLines = 0;
    double       mostWinding = 0.0;
    for (const auto & line : result.Streamlines)
    {
      std::size_t         hyperbolic = 0;
      Point3              centroid = { { 0.0, 0.0, 0.0 } };
      std::vector<Point3> points, normals;
      for (const auto & q : line.Points)
      {
        hyperbolic += q.K1 > 0.0 && q.K2 < 0.0 ? 1 : 0;
        for (unsigned int a = 0; a < 3; ++a)
        {
          centroid[a] += q.Position[a] / line.Points.size();
        }
        points.push_back(q.Position);
        normals.push_back(q.Normal);
      }
      // Below the head's centre (z 9) and above the wall's fillet (z 0; a spiral that runs down the stalk onto
      // the wall has its centroid there).
      const bool onNeck = rule == TerminationRule::Closure ? centroid[2] > 0.5 && centroid[2] < 9.0
                                                           : centroid[2] > -1.0 && centroid[2] < 9.0;
      if (line.Closed && 2 * hyperbolic >= line.Points.size() && std::hypot(centroid[0], centroid[1]) < 0.5 && onNeck)
      {
        ++neckLines;
        const double winding = WindingAngle(points, normals, line.Loop);
        mostWinding = std::max(mostWinding, winding);
        std::cout << TerminationRuleName(rule) << ": neck line at z " << centroid[2] << " mm, " << line.Points.size()
                  << " points, " << 100.0 * hyperbolic / line.Points.size() << " % hyperbolic, gap " << line.ClosureGap
                  << " mm, winding " << winding << " rad, stops " << StreamlineStopReasonName(line.BackwardStop) << "/"
                  << StreamlineStopReasonName(line.ForwardStop) << std::endl;
      }
    }
    std::cout << TerminationRuleName(rule) << ": " << result.Streamlines.size() << " maximum-curvature lines, "
              << neckLines << " closed on the neck" << std::endl;
    EXPECT_GE(neckLines, 1u);
    if (rule == TerminationRule::Paper)
    {
      EXPECT_GT(mostWinding, 2 * Pi);
    }
    else
    {
      // One turn round the stalk-like neck: its geodesic turning stays below 2 pi.
      EXPECT_LT(mostWinding, 2 * Pi);
    }
  }
}

// Given seeds and no patch: the lines run over the whole image; a cross-section circle through the seed.
TEST(CurvatureStreamlineSource, SeedPointsWithoutPatch)
{
  const TorusScene scene;
  auto             source = SourceType::New();
  source->SetInput(scene.image);
  source->SetIsoValue(TorusScene::Iso);
  source->SetSigma(1.0);
  source->SetFamilies(StreamlineFamilySelection::Maximum);
  source->SetIntegrator(IntegratorType::RungeKutta4);
  source->SetInterpolation(InterpolationMode::Cubic);
  source->SetMaximumStreamlines(1);
  const Point3          s = TorusScene::Surface(2.0, -2.5);
  SourceType::PointType seed;
  for (unsigned int a = 0; a < 3; ++a)
  {
    seed[a] = s[a] + 0.4; // off the surface: projected first
  }
  source->SetSeedPoints({ seed });
  source->Update();
  const auto & lines = source->GetOutput()->GetStreamlines();
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_TRUE(lines[0].Closed);
  EXPECT_NEAR(lines[0].Length, 2 * Pi * 8.0, 0.1);
  EXPECT_LT(std::abs(scene.torus.Phi(lines[0].Seed)), 0.01);
  EXPECT_EQ(lines[0].Points[lines[0].SeedIndex].Position, lines[0].Seed);
  EXPECT_FALSE(source->GetTracerParameters().UsePatch);
}

// Any scalar pixel type: a short-integer copy of the torus gives the same lines as the float volume.
TEST(CurvatureStreamlineSource, IntegerPixelsGiveTheSameLines)
{
  const TorusScene scene;
  using ShortImage = itk::Image<short, 3>;
  auto copy = ShortImage::New();
  copy->CopyInformation(scene.image);
  copy->SetRegions(scene.image->GetLargestPossibleRegion());
  copy->Allocate();
  const std::size_t n = scene.image->GetLargestPossibleRegion().GetNumberOfPixels();
  for (std::size_t i = 0; i < n; ++i)
  {
    copy->GetBufferPointer()[i] = static_cast<short>(std::lround(scene.image->GetBufferPointer()[i]));
  }
  auto rounded = ImageType::New(); // the float volume rounded the same way
  rounded->CopyInformation(scene.image);
  rounded->SetRegions(scene.image->GetLargestPossibleRegion());
  rounded->Allocate();
  for (std::size_t i = 0; i < n; ++i)
  {
    rounded->GetBufferPointer()[i] = copy->GetBufferPointer()[i];
  }
  auto integer = itk::CurvatureStreamlineSource<ShortImage>::New();
  integer->SetInput(copy);
  integer->SetIsoValue(TorusScene::Iso);
  itk::CurvatureStreamlineSource<ShortImage>::PointType centre;
  const Point3                                          c = TorusScene::Surface(0.0, 0.5);
  for (unsigned int a = 0; a < 3; ++a)
  {
    centre[a] = c[a];
  }
  integer->SetCenter(centre);
  integer->Update();
  auto floating = SourceType::New();
  floating->SetInput(rounded);
  floating->SetIsoValue(TorusScene::Iso);
  floating->SetCenter(centre);
  floating->Update();
  const auto & a = integer->GetOutput()->GetStreamlines();
  const auto & b = floating->GetOutput()->GetStreamlines();
  ASSERT_GT(a.size(), 0u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    ASSERT_EQ(a[i].Points.size(), b[i].Points.size());
    EXPECT_EQ(a[i].Points.back().Position, b[i].Points.back().Position);
  }
}

// The output is a pipeline data object: updating it runs the source, a changed parameter runs it again.
TEST(CurvatureStreamlineSource, OutputUpdatesThroughThePipeline)
{
  const TorusScene            scene;
  auto                        source = TorusPatchSource(scene, SeedingMode::CurvatureControlled);
  itk::StreamlineSet::Pointer output = source->GetOutput();
  output->Update();
  const std::size_t both = output->GetStreamlines().size();
  EXPECT_GT(output->GetNumberOfStreamlines(StreamlineFamily::Minimum), 0u);
  source->SetFamilies(StreamlineFamilySelection::Maximum);
  output->Update();
  EXPECT_EQ(output->GetNumberOfStreamlines(StreamlineFamily::Minimum), 0u);
  EXPECT_LT(output->GetStreamlines().size(), both);
  EXPECT_FALSE(output->GetSummary(StreamlineFamily::Minimum).Traced);
  const auto mesh = output->ToMesh();
  EXPECT_EQ(mesh->GetNumberOfPoints(), output->GetNumberOfPoints(StreamlineFamily::Maximum));
}

TEST(StreamlineWriters, CsvVtpAndMeshHoldEveryPoint)
{
  const TorusScene scene;
  auto             source = TorusPatchSource(scene, SeedingMode::CurvatureControlled);
  source->Update();
  const auto * set = source->GetOutput();
  std::size_t  points = 0, segments = 0, closed = 0;
  for (const auto & line : set->GetStreamlines())
  {
    points += line.Points.size();
    segments += line.Points.size() - 1 + (line.Closed ? 1 : 0);
    closed += line.Closed ? 1 : 0;
  }
  const std::string dir = ::testing::TempDir();
  WriteStreamlinesCSVFile(dir + "/streamlines-test.csv", set->GetStreamlines());
  WriteStreamlinesVTPFile(dir + "/streamlines-test.vtp", set->GetStreamlines());
  std::ifstream csv(dir + "/streamlines-test.csv");
  std::string   header;
  std::getline(csv, header);
  EXPECT_EQ(header, "line,family,closed,x,y,z,nx,ny,nz,k1,k2");
  std::size_t rows = 0;
  for (std::string row; std::getline(csv, row);)
  {
    ++rows;
  }
  EXPECT_EQ(rows, points);
  std::ifstream      vtp(dir + "/streamlines-test.vtp");
  std::ostringstream text;
  text << vtp.rdbuf();
  std::ostringstream expected;
  expected << "NumberOfPoints=\"" << points << "\" NumberOfVerts=\"0\" NumberOfLines=\"" << set->GetStreamlines().size()
           << "\"";
  EXPECT_NE(text.str().find(expected.str()), std::string::npos);
  EXPECT_NE(text.str().find("</VTKFile>"), std::string::npos);
  WriteStreamlinesVTKFile(dir + "/streamlines-test.vtk", set->GetStreamlines());
  std::ifstream legacy(dir + "/streamlines-test.vtk");
  std::string   word;
  std::size_t   legacyPoints = 0, legacyLines = 0, legacySize = 0;
  while (legacy >> word)
  {
    if (word == "POINTS")
    {
      legacy >> legacyPoints;
    }
    else if (word == "LINES")
    {
      legacy >> legacyLines >> legacySize;
    }
  }
  EXPECT_EQ(legacyPoints, points);
  EXPECT_EQ(legacyLines, set->GetStreamlines().size());
  EXPECT_EQ(legacySize, legacyLines + segments + set->GetStreamlines().size()); // count + ids per line
  const auto mesh = set->ToMesh();
  EXPECT_EQ(mesh->GetNumberOfPoints(), points);
  EXPECT_EQ(mesh->GetNumberOfCells(), segments);
  std::cout << "writers: " << set->GetStreamlines().size() << " streamlines, " << points << " points, " << closed
            << " closed" << std::endl;
  // A file that cannot be written: an exception, no file left behind.
  EXPECT_THROW(WriteStreamlinesCSVFile("/nonexistent-dir/x.csv", set->GetStreamlines()), itk::ExceptionObject);
}

TEST(CurvatureStreamlineSource, BadInput)
{
  const TorusScene scene;
  auto             source = TorusPatchSource(scene, SeedingMode::CurvatureControlled);

  // A centre far from any surface: an empty set that says why.
  SourceType::PointType far;
  far[0] = 0.0;
  far[1] = 0.0;
  far[2] = 14.0;
  source->SetCenter(far);
  source->Update();
  EXPECT_TRUE(source->GetOutput()->GetStreamlines().empty());
  EXPECT_NE(source->GetOutput()->GetSummary(StreamlineFamily::Maximum).EmptyReason.find("no iso-surface"),
            std::string::npos);

  // A patch outside the image, and radii <= 0: exceptions.
  SourceType::PointType outside;
  outside[0] = 200.0;
  outside[1] = 0.0;
  outside[2] = 0.0;
  source->SetCenter(outside);
  EXPECT_THROW(source->Update(), itk::ExceptionObject);
  source->SetCenter(far);
  for (const double radius : { 0.0, -3.0 })
  {
    source->SetRadius(radius);
    EXPECT_THROW(source->Update(), itk::ExceptionObject);
  }

  // A flat image: an empty set with a reason.
  Grid g;
  g.Size = { { 16, 16, 16 } };
  auto flat = Render(Sphere({ { 0, 0, 0 } }, 1000.0), g, 1.0, -1000.0, -1000.0);
  auto onFlat = SourceType::New();
  onFlat->SetInput(flat);
  SourceType::PointType c;
  c.Fill(8.0);
  onFlat->SetCenter(c);
  onFlat->Update();
  EXPECT_TRUE(onFlat->GetOutput()->GetStreamlines().empty());
  EXPECT_FALSE(onFlat->GetOutput()->GetSummary(StreamlineFamily::Minimum).EmptyReason.empty());
  std::cout << "flat image: " << onFlat->GetOutput()->GetSummary(StreamlineFamily::Minimum).EmptyReason << std::endl;

  // Neither a centre nor seeds; no input: refused by VerifyPreconditions with one line, before any work.
  auto none = SourceType::New();
  none->SetInput(flat);
  EXPECT_THROW(none->Update(), itk::ExceptionObject);
  auto message = [](SourceType * s) {
    try
    {
      s->Update();
    }
    catch (const itk::ExceptionObject & e)
    {
      return std::string(e.GetDescription());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(none), "set a patch centre or seed points");
  EXPECT_EQ(message(SourceType::New()), "no input image");
  onFlat->SetSigma(0.0);
  EXPECT_EQ(message(onFlat), "sigma must be > 0 mm (got 0)");
}

TEST(CurvatureStreamlineSource, ProgressRisesWithEverySeed)
{
  const TorusScene   scene;
  auto               source = TorusPatchSource(scene, SeedingMode::CurvatureControlled);
  std::vector<float> seen;
  auto               observer = itk::CStyleCommand::New();
  observer->SetClientData(&seen);
  observer->SetCallback([](itk::Object * caller, const itk::EventObject &, void * data) {
    static_cast<std::vector<float> *>(data)->push_back(static_cast<itk::ProcessObject *>(caller)->GetProgress());
  });
  source->AddObserver(itk::ProgressEvent(), observer);
  source->SetNumberOfWorkUnits(1); // the events come from the thread that called Update
  source->Update();
  const auto & summary = source->GetOutput()->GetSummary(StreamlineFamily::Maximum);
  std::cout << seen.size() << " progress events for " << summary.SeedsTried << " + "
            << source->GetOutput()->GetSummary(StreamlineFamily::Minimum).SeedsTried << " seeds" << std::endl;
  ASSERT_GT(seen.size(), 20u) << "one event per seed, not only at the start and the end";
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_FLOAT_EQ(seen.front(), 0.0f);
  EXPECT_FLOAT_EQ(seen.back(), 1.0f);
  EXPECT_GT(seen[seen.size() / 2], 0.05f);
  EXPECT_LT(seen[seen.size() / 2], 0.95f);
}
