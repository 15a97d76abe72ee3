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
// The §5 feature math on analytic curves, and the §6.1 statistics against known values.
#include "itkStreamlineFeatures.h"
#include "itkCohortStatistics.h"
#include "itkAnalyticVolumes.h"

#include "gtest/gtest.h"

#include <cmath>

using namespace itk::LinesOfCurvature;

namespace {
constexpr double Pi = 3.14159265358979323846;

/** A planar circle of radius r in the z = 0 plane, counter-clockwise about +z, n samples (not repeated). */
void
Circle(double r, std::size_t n, std::vector<Point3> & p, std::vector<Point3> & nrm, double turns = 1.0)
{
  p.clear();
  nrm.clear();
  for (std::size_t i = 0; i < n; ++i)
  {
    const double t = 2 * Pi * turns * static_cast<double>(i) / static_cast<double>(n);
    p.push_back({ { r * std::cos(t), r * std::sin(t), 0.0 } });
    nrm.push_back({ { 0.0, 0.0, 1.0 } });
  }
}
} // namespace

TEST(StreamlineFeatures, PlanarCircleWindsTwoPi)
{
  std::vector<Point3> p, n;
  Circle(4.0, 400, p, n);
  p.push_back(p.front()); // closed polyline
  n.push_back(n.front());
  EXPECT_NEAR(WindingAngle(p, n), 2 * Pi * 399.0 / 400.0, 1e-9); // every turn but the one at the seam
  EXPECT_NEAR(MeanRadius(p), 4.0, 0.02);
  {
    std::vector<Point3> loop(p.begin(), p.end() - 1), loopNormals(n.begin(), n.end() - 1);
    EXPECT_NEAR(WindingAngle(loop, loopNormals, true), 2 * Pi, 1e-9); // as a loop: the whole turn
    EXPECT_NEAR(MeanRadius(loop), 4.0, 1e-9);
  }
  EXPECT_TRUE(IsClosed(p, 0.5, 10.0));
  // Traversed the other way, or seen with the opposite normal, the absolute value is the same.
  std::reverse(p.begin(), p.end());
  EXPECT_NEAR(WindingAngle(p, n), 2 * Pi * 399.0 / 400.0, 1e-9);
}

TEST(StreamlineFeatures, SpiralOfOneAndAHalfTurnsWindsThreePi)
{
  std::vector<Point3> p, n;
  for (std::size_t i = 0; i <= 600; ++i)
  {
    const double t = 3 * Pi * static_cast<double>(i) / 600.0;
    const double r = 2.0 + 0.5 * t;
    p.push_back({ { r * std::cos(t), r * std::sin(t), 0.0 } });
    n.push_back({ { 0.0, 0.0, 1.0 } });
  }
  // The tangent of an Archimedean spiral turns by 3 pi plus the change of its angle to the radius.
  const auto   angleToRadius = [](double t) { return std::atan((2.0 + 0.5 * t) / 0.5); };
  const double expected = 3 * Pi + angleToRadius(3 * Pi) - angleToRadius(0.0);
  EXPECT_NEAR(WindingAngle(p, n), expected, 0.02);
  EXPECT_FALSE(IsClosed(p, 0.3, 5.0));
}

// A cylinder is developable: a curve drawn on it turns, in its tangent planes, exactly as the same curve drawn on
// the unrolled plane.  An Archimedean spiral of 1.5 turns wrapped onto the side of a cylinder of radius 20 mm
// therefore winds 3 pi plus the change of its angle to the radius, as in the plane.
TEST(StreamlineFeatures, SpiralOfOneAndAHalfTurnsOnACylinderWindsThreePi)
{
  const double        R = 20.0;
  std::vector<Point3> p, n;
  for (std::size_t i = 0; i <= 1200; ++i)
  {
    const double t = 3 * Pi * static_cast<double>(i) / 1200.0;
    const double r = 2.0 + 0.5 * t;
    const double u = r * std::cos(t), v = r * std::sin(t); // the plane's coordinates: u around, v along the axis
    const double phi = u / R;
    p.push_back({ { R * std::cos(phi), R * std::sin(phi), v } });
    n.push_back({ { std::cos(phi), std::sin(phi), 0.0 } }); // outward: the unrolled plane's +normal
  }
  const auto   angleToRadius = [](double t) { return std::atan((2.0 + 0.5 * t) / 0.5); };
  const double expected = 3 * Pi + angleToRadius(3 * Pi) - angleToRadius(0.0);
  EXPECT_NEAR(WindingAngle(p, n), expected, 0.01 * expected);
  // Its sign follows the normal: seen from inside the cylinder it turns the other way.
  std::vector<Point3> inward = n;
  for (auto & q : inward)
  {
    q = { { -q[0], -q[1], -q[2] } };
  }
  EXPECT_GT(SignedWindingAngle(p, n), 0.0);
  EXPECT_NEAR(SignedWindingAngle(p, inward), -SignedWindingAngle(p, n), 1e-9);
  EXPECT_NEAR(WindingAngle(p, inward), WindingAngle(p, n), 1e-9);
  // A helix about the cylinder's axis is a geodesic: it does not wind at all, however many turns it makes.
  p.clear();
  n.clear();
  for (std::size_t i = 0; i <= 900; ++i)
  {
    const double phi = 3 * Pi * static_cast<double>(i) / 900.0;
    p.push_back({ { R * std::cos(phi), R * std::sin(phi), 4.0 * phi } });
    n.push_back({ { std::cos(phi), std::sin(phi), 0.0 } });
  }
  EXPECT_NEAR(WindingAngle(p, n), 0.0, 1e-6);
}

// A cone of half-angle b unrolls into a plane sector of angle 2 pi sin b, so a curve that goes 1.5 times round
// its apex at a slowly growing distance winds 1.5 * 2 pi sin b (plus the change of its angle to the generator).
TEST(StreamlineFeatures, SpiralOnAConeWindsByTheUnrolledAngle)
{
  const double        b = 35.0 * Pi / 180.0;
  const double        turns = 1.5;
  std::vector<Point3> p, n;
  const std::size_t   count = 1500;
  for (std::size_t i = 0; i <= count; ++i)
  {
    const double phi = 2 * Pi * turns * static_cast<double>(i) / static_cast<double>(count); // about the axis
    const double s = 10.0 + 0.3 * phi; // distance from the apex along the surface
    const double rho = s * std::sin(b), z = -s * std::cos(b);
    p.push_back({ { rho * std::cos(phi), rho * std::sin(phi), z } });
    n.push_back({ { std::cos(b) * std::cos(phi), std::cos(b) * std::sin(phi), std::sin(b) } });
  }
  // In the unrolled sector the curve is the spiral s(theta) with theta = phi sin b, ds/dtheta = 0.3 / sin b.
  const auto   angleToGenerator = [&](double phi) { return std::atan((10.0 + 0.3 * phi) * std::sin(b) / 0.3); };
  const double phiEnd = 2 * Pi * turns;
  const double expected = phiEnd * std::sin(b) + angleToGenerator(phiEnd) - angleToGenerator(0.0);
  EXPECT_NEAR(WindingAngle(p, n), expected, 0.01 * expected);
}

TEST(StreamlineFeatures, LatitudeCircleOnSphereWindsByItsGeodesicTurning)
{
  // Polar angle a = 50 degrees on a sphere of radius 10: total geodesic turning 2 pi cos a.
  const double        a = 50.0 * Pi / 180.0, R = 10.0;
  std::vector<Point3> p, n;
  for (std::size_t i = 0; i <= 720; ++i)
  {
    const double t = 2 * Pi * static_cast<double>(i) / 720.0;
    const Point3 u{ { std::sin(a) * std::cos(t), std::sin(a) * std::sin(t), std::cos(a) } };
    p.push_back({ { R * u[0], R * u[1], R * u[2] } });
    n.push_back(u);
  }
  EXPECT_NEAR(WindingAngle(p, n), 2 * Pi * std::cos(a), 0.02);
  EXPECT_NEAR(MeanRadius(p), R * std::sin(a), 0.01);
}

TEST(StreamlineFeatures, StraightLineAndFigureEight)
{
  std::vector<Point3> p, n;
  for (int i = 0; i < 50; ++i)
  {
    p.push_back({ { 0.3 * i, 0.1 * i, 0.0 } });
    n.push_back({ { 0.0, 0.0, 1.0 } });
  }
  EXPECT_NEAR(WindingAngle(p, n), 0.0, 1e-12);
  EXPECT_NEAR(ArcLength(p), 49 * std::sqrt(0.1), 1e-9);
  EXPECT_FALSE(IsClosed(p, 0.2, 1.0));
  // Figure-eight (lemniscate of Gerono): the two lobes turn in opposite senses.
  p.clear();
  n.clear();
  for (int i = 0; i <= 800; ++i)
  {
    const double t = 2 * Pi * i / 800.0;
    p.push_back({ { 5 * std::sin(t), 5 * std::sin(t) * std::cos(t), 0.0 } });
    n.push_back({ { 0.0, 0.0, 1.0 } });
  }
  EXPECT_LT(WindingAngle(p, n), 0.05);
  EXPECT_TRUE(IsClosed(p, 0.2, 5.0)); // it returns to its start
}

TEST(StreamlineFeatures, NoisyCircleStillWindsAboutTwoPi)
{
  itk::LinesOfCurvatureTest::NormalNoise noise(17);
  std::vector<Point3>                    p, n;
  Circle(3.0, 60, p, n); // 0.31 mm segments
  p.push_back(p.front());
  n.push_back(n.front());
  for (auto & q : p)
  {
    q[0] += 0.01 * noise.Next();
    q[1] += 0.01 * noise.Next();
    q[2] += 0.05 * noise.Next(); // off the tangent plane: removed by the projection
  }
  // The turns telescope: noise changes only the directions at the two ends (about 0.05 rad each).
  EXPECT_NEAR(WindingAngle(p, n), 2 * Pi * 59.0 / 60.0, 0.15);
  EXPECT_NEAR(MeanRadius(p), 3.0, 0.02);
}

TEST(StreamlineFeatures, HyperbolicPercentage)
{
  const std::vector<double> k1 = { 0.2, 0.1, 0.3, 0.05, 0.0 };
  const std::vector<double> k2 = { -0.1, 0.05, -0.2, -0.01, -0.1 };
  EXPECT_EQ(CountHyperbolic(k1, k2), 3u); // k1 k2 < 0; a parabolic point (k1 = 0) is not hyperbolic
  EXPECT_DOUBLE_EQ(HyperbolicPercentage(k1, k2), 60.0);
  EXPECT_DOUBLE_EQ(HyperbolicPercentage({}, {}), 0.0);
  // With a tolerance both curvatures must clear it: (0.05, -0.01) is about parabolic and no longer counts.
  EXPECT_EQ(CountHyperbolic(k1, k2, 0.02), 2u);
  EXPECT_EQ(CountHyperbolic(k1, k2, 0.15), 1u); // only (0.3, -0.2)
  EXPECT_TRUE(IsHyperbolic(0.03, -0.03, 0.02));
  EXPECT_FALSE(IsHyperbolic(0.03, -0.01, 0.02));
}

TEST(StreamlineFeatures, ClosestSelfApproachAndEndGap)
{
  // A spiral of 1.5 turns in the plane whose radius grows by 0.6 mm a turn: its closest approach to itself with
  // a whole turn of arc between is the pitch, 0.6 mm, and its ends lie half a turn apart.
  std::vector<Point3> p;
  for (std::size_t i = 0; i <= 3000; ++i)
  {
    const double t = 3 * Pi * static_cast<double>(i) / 3000.0;
    const double r = 5.0 + 0.6 * t / (2 * Pi);
    p.push_back({ { r * std::cos(t), r * std::sin(t), 0.0 } });
  }
  EXPECT_NEAR(ClosestSelfApproach(p, 2 * Pi * 4.0, 2.0), 0.6, 0.01);
  EXPECT_TRUE(std::isinf(ClosestSelfApproach(p, 2 * Pi * 4.0, 0.5))); // nothing closer than 0.5 mm
  EXPECT_TRUE(IsClosed(p, 1.0, 5.0));
  EXPECT_FALSE(IsClosed(p, 0.5, 5.0));
  EXPECT_NEAR(EndGap(p), 5.0 + 5.9, 1e-9); // from (5, 0, 0) to (-5.9, 0, 0)
}

TEST(CohortStatistics, QuantilesAndMedianIQR)
{
  const std::vector<double> v = { 7, 1, 3, 5, 9, 2, 8 };
  const auto                m = ComputeMedianIQR(v);
  EXPECT_DOUBLE_EQ(m.Median, 5.0);
  EXPECT_DOUBLE_EQ(m.Q1, 2.5); // type 7: 1 + 0.25 * 6 = 2.5th order statistic -> between 2 and 3
  EXPECT_DOUBLE_EQ(m.Q3, 7.5);
  EXPECT_DOUBLE_EQ(Quantile({ 1.0, 2.0, 3.0, 4.0 }, 0.5), 2.5);
  EXPECT_THROW(Quantile({}, 0.5), itk::ExceptionObject);
}

TEST(CohortStatistics, WilcoxonExactMatchesReferenceValues)
{
  // Completely separated samples of 3 and 3: U = 0 and p = 2 / C(6, 3) = 0.1.
  auto r = WilcoxonRankSum({ 1, 2, 3 }, { 4, 5, 6 });
  EXPECT_TRUE(r.Exact);
  EXPECT_DOUBLE_EQ(r.U, 0.0);
  EXPECT_NEAR(r.PValue, 0.1, 1e-12);
  // Hollander and Wolfe's depression-scale data (10 vs 5): W = 35 (as U), two-sided exact p = 0.2544.
  r = WilcoxonRankSum({ 0.80, 0.83, 1.89, 1.04, 1.45, 1.38, 1.91, 1.64, 0.73, 1.46 }, { 1.15, 0.88, 0.90, 0.74, 1.21 });
  EXPECT_TRUE(r.Exact);
  EXPECT_DOUBLE_EQ(r.U, 35.0);
  EXPECT_NEAR(r.PValue, 0.2544, 5e-4);
}

TEST(CohortStatistics, WilcoxonNormalApproximationWithTies)
{
  // 30 vs 30 with many ties: compare with the formula written out by hand.
  std::vector<double> x, y;
  for (int i = 0; i < 30; ++i)
  {
    x.push_back(i % 7 + 2);
    y.push_back(i % 5);
  }
  const auto r = WilcoxonRankSum(x, y);
  EXPECT_FALSE(r.Exact);
  // U by counting pairs.
  double U = 0;
  for (double a : x)
    for (double b : y)
      U += a > b ? 1.0 : (a == b ? 0.5 : 0.0);
  EXPECT_DOUBLE_EQ(r.U, U);
  EXPECT_LT(r.PValue, 1e-3);
  EXPECT_GT(r.PValue, 0.0);
  // Symmetric: swapping the samples gives the same p.
  EXPECT_NEAR(WilcoxonRankSum(y, x).PValue, r.PValue, 1e-12);
  EXPECT_NEAR(RocAuc(x, y), U / 900.0, 1e-12);
}

TEST(CohortStatistics, FrocCountsPolypsOnceAndFalsePositivesPerScan)
{
  // Two scans, scan 0 with 2 polyps, scan 1 with 1.
  const std::vector<ScoredCandidate> c = { { 0, 0.9, 0 },  { 0, 0.8, 0 }, { 0, 0.7, -1 }, { 0, 0.4, 1 },
                                           { 1, 0.6, -1 }, { 1, 0.5, 0 }, { 1, 0.3, -1 }, { 1, 0.2, -2 } };
  const auto                         curve = FrocCurve(c, { 2, 1 });
  // At threshold 0.4 all three polyps are found with false positives 0.7 and 0.6: 1 per scan.
  const auto p = SensitivityAt(curve, 1.0);
  EXPECT_NEAR(p.Sensitivity, 1.0, 1e-12);
  EXPECT_NEAR(p.FalsePositivesPerScan, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.Threshold, 0.4);
  // At most 0.5 per scan: threshold 0.7 finds polyp (0, 0) only (its second candidate is no extra find).
  EXPECT_NEAR(SensitivityAt(curve, 0.5).Sensitivity, 1.0 / 3.0, 1e-12);
  // The ignored (-2) candidate is no false positive.
  EXPECT_NEAR(curve.back().FalsePositivesPerScan, 1.5, 1e-12);
}

#include "itkPolypCandidateFeatureCalculator.h"

namespace {
/** A streamline of the maximum family along a parametric curve; k1 k2 < 0 where `hyperbolic(t)`. */
template <typename TCurve, typename THyperbolic>
Streamline
MakeLine(TCurve curve, THyperbolic hyperbolic, std::size_t n, StreamlineFamily family = StreamlineFamily::Maximum)
{
  Streamline s;
  s.Family = family;
  for (std::size_t i = 0; i < n; ++i)
  {
    const double    t = static_cast<double>(i) / static_cast<double>(n);
    StreamlinePoint p;
    p.Position = curve(t);
    p.Normal = { { 0.0, 0.0, 1.0 } };
    p.K1 = 0.2;
    p.K2 = hyperbolic(t) ? -0.1 : 0.05;
    s.Points.push_back(p);
  }
  return s;
}
} // namespace

TEST(PolypCandidateFeatureCalculator, SelectsTheNeckLoopAndMeasuresIt)
{
  std::vector<Streamline> lines;
  // 0: a closed loop of radius 4 mm around (10, 0, 0), all hyperbolic: the neck.
  lines.push_back(MakeLine(
    [](double t) {
      return Point3{ { 10 + 4 * std::cos(2 * Pi * t), 4 * std::sin(2 * Pi * t), 0 } };
    },
    [](double) { return true; },
    200));
  lines.back().Closed = true;
  // 1: a straight line, 60 % hyperbolic: selected, but winds 0.
  lines.push_back(MakeLine(
    [](double t) {
      return Point3{ { 30 * t, 8.0, 0 } };
    },
    [](double t) { return t < 0.6; },
    100));
  // 2: a half circle, 40 % hyperbolic: below HP 50 %, never selected though it turns.
  lines.push_back(MakeLine(
    [](double t) {
      return Point3{ { 2 * std::cos(Pi * t), 2 * std::sin(Pi * t), 0 } };
    },
    [](double t) { return t < 0.4; },
    300));
  // 3: a loop of the minimum family: not examined.
  lines.push_back(MakeLine(
    [](double t) {
      return Point3{ { 3 * std::cos(2 * Pi * t), 3 * std::sin(2 * Pi * t), 1 } };
    },
    [](double) { return true; },
    500,
    StreamlineFamily::Minimum));
  auto set = itk::StreamlineSet::New();
  set->SetStreamlines(lines);

  auto calculator = itk::PolypCandidateFeatureCalculator::New();
  calculator->SetStreamlineSet(set);
  calculator->SetCandidateCenter({ { 10.0, 0.0, 0.0 } });
  calculator->SetPreDetection(0.95, 0.2, 120.0, 7.0);
  calculator->Compute();
  const auto & f = calculator->GetFeatures();
  EXPECT_EQ(f.NumberOfStreamlines, 4u);
  EXPECT_EQ(f.NumberOfFamilyStreamlines, 3u);
  ASSERT_EQ(f.Selected.size(), 2u);
  EXPECT_EQ(f.Selected[0], 0u); // most hyperbolic points first
  EXPECT_EQ(f.Selected[1], 1u);
  EXPECT_EQ(f.BestStreamline, 0);
  EXPECT_NEAR(f.MaximumWindingAngle, 2 * Pi, 1e-9); // closed before summing: the full turn
  EXPECT_NEAR(f.MeanRadius, 4.0, 1e-3);
  EXPECT_DOUBLE_EQ(f.HyperbolicPercentage, 100.0);
  EXPECT_TRUE(f.Closed);
  EXPECT_NEAR(f.CentroidOffset, 0.0, 1e-3);
  EXPECT_DOUBLE_EQ(f.ShapeIndex, 0.95);

  // With N = 1 only the loop is selected; with HP >= 100 % only the loop too; the minimum family's loop wins
  // when that family is examined.
  calculator->SetNumberOfSelected(1);
  calculator->Compute();
  EXPECT_EQ(calculator->GetFeatures().Selected.size(), 1u);
  calculator->SetFamily(StreamlineFamily::Minimum);
  calculator->Compute();
  EXPECT_EQ(calculator->GetFeatures().BestStreamline, 3);
  EXPECT_NEAR(calculator->GetFeatures().MeanRadius, 3.0, 1e-3);
}

// A line flagged closed whose ends lie 5 mm apart is summed along its points only: nothing is added for the gap
// it never crossed.  One whose ends lie within the closure distance is summed as a loop, and counted.
TEST(PolypCandidateFeatureCalculator, ClosedLineWithFarEndsIsNotSummedAsALoop)
{
  const double r = 4.0;
  const double gapAngle = 2.0 * std::asin(5.0 / (2.0 * r)); // the arc a 5 mm chord cuts off
  const double sweep = 2 * Pi - gapAngle;
  // 400 samples from angle 0 to `to` (MakeLine samples t = i / 400, i < 400).
  auto arc = [&](double to) {
    const double a = to * 400.0 / 399.0;
    return MakeLine(
      [&, a](double t) {
        return Point3{ { r * std::cos(a * t), r * std::sin(a * t), 0 } };
      },
      [](double) { return true; },
      400);
  };
  std::vector<Streamline> lines;
  lines.push_back(arc(sweep));
  lines.back().Closed = true; // as a tracer might flag it (it met itself elsewhere)
  ASSERT_NEAR(EndGap([&] {
                std::vector<Point3> q;
                for (const auto & x : lines.back().Points)
                  q.push_back(x.Position);
                return q;
              }()),
              5.0,
              0.01);
  auto set = itk::StreamlineSet::New();
  set->SetStreamlines(lines);
  auto calculator = itk::PolypCandidateFeatureCalculator::New();
  calculator->SetStreamlineSet(set);
  calculator->Compute();
  const auto & f = calculator->GetFeatures();
  ASSERT_EQ(f.BestStreamline, 0);
  // The turns at the 398 inner samples between the 399 segments: the swept angle less one segment's turn.
  EXPECT_NEAR(f.MaximumWindingAngle, sweep * 398.0 / 399.0, 1e-6);
  EXPECT_LT(f.MaximumWindingAngle, 2 * Pi - 1.0);
  EXPECT_EQ(f.SelectedLoops, 0u);
  EXPECT_DOUBLE_EQ(f.LargestLoopGap, 0.0);
  EXPECT_TRUE(f.Closed);

  // Ends 0.5 mm apart (below the 1 mm closure distance): a loop, the whole turn counted.
  const double small = 2.0 * std::asin(0.5 / (2.0 * r));
  lines[0] = arc(2 * Pi - small);
  lines[0].Closed = false; // closed by the calculator's own rule (two points 0.5 mm apart, 24 mm of arc between)
  set->SetStreamlines(lines);
  calculator->Compute();
  EXPECT_NEAR(calculator->GetFeatures().MaximumWindingAngle, 2 * Pi, 1e-6);
  EXPECT_EQ(calculator->GetFeatures().SelectedLoops, 1u);
  EXPECT_NEAR(calculator->GetFeatures().LargestLoopGap, 0.5, 0.01);
  // With a closure distance below the gap it is neither closed nor a loop.
  calculator->SetClosureDistance(0.4);
  calculator->Compute();
  EXPECT_FALSE(calculator->GetFeatures().Closed);
  EXPECT_EQ(calculator->GetFeatures().SelectedLoops, 0u);
  EXPECT_NEAR(calculator->GetFeatures().MaximumWindingAngle, (2 * Pi - small) * 398.0 / 399.0, 1e-6);
  // Bad parameters are refused with a message.
  calculator->SetClosureDistance(-1.0);
  EXPECT_THROW(calculator->Compute(), itk::ExceptionObject);
  calculator->SetClosureDistance(1.0);
  calculator->SetHyperbolicTolerance(-0.1);
  EXPECT_THROW(calculator->Compute(), itk::ExceptionObject);
}

TEST(PolypCandidateFeatureCalculator, EmptySetGivesZeroFeatures)
{
  auto calculator = itk::PolypCandidateFeatureCalculator::New();
  EXPECT_THROW(calculator->Compute(), itk::ExceptionObject);
  calculator->SetStreamlineSet(itk::StreamlineSet::New());
  calculator->Compute();
  EXPECT_EQ(calculator->GetFeatures().BestStreamline, -1);
  EXPECT_EQ(calculator->GetFeatures().MaximumWindingAngle, 0.0);
  EXPECT_TRUE(calculator->GetFeatures().Selected.empty());
}
