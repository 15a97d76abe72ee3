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
#include "itkStreamlineFeatures.h"
#include "itkMacro.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdint>
#include <unordered_map>

namespace itk {
namespace LinesOfCurvature {
inline namespace Features {

namespace {
using namespace PointArithmetic;

/** a minus its component along the unit vector n. */
Point3
Tangential(const Point3 & a, const Point3 & n)
{
  const double d = Dot(a, n);
  return { { a[0] - d * n[0], a[1] - d * n[1], a[2] - d * n[2] } };
}
} // namespace

std::size_t
CountHyperbolic(const std::vector<double> & k1, const std::vector<double> & k2, double tolerance)
{
  if (k1.size() != k2.size())
  {
    itkGenericExceptionMacro(<< "CountHyperbolic: k1 and k2 have different lengths");
  }
  std::size_t n = 0;
  for (std::size_t i = 0; i < k1.size(); ++i)
  {
    n += IsHyperbolic(k1[i], k2[i], tolerance) ? 1 : 0;
  }
  return n;
}

double
HyperbolicPercentage(const std::vector<double> & k1, const std::vector<double> & k2, double tolerance)
{
  return k1.empty() ? 0.0
                    : 100.0 * static_cast<double>(CountHyperbolic(k1, k2, tolerance)) / static_cast<double>(k1.size());
}

double
TangentPlaneTurn(const Point3 & incoming, const Point3 & outgoing, const Point3 & normal)
{
  const Point3 a = Tangential(incoming, normal);
  const Point3 b = Tangential(outgoing, normal);
  if (!(Norm(a) > 1e-12 && Norm(b) > 1e-12))
  {
    return 0.0;
  }
  return std::atan2(Dot(Cross(a, b), normal), Dot(a, b));
}

double
WindingAngle(const std::vector<Point3> & points, const std::vector<Point3> & normals, bool loop)
{
  return std::abs(SignedWindingAngle(points, normals, loop));
}

double
SignedWindingAngle(const std::vector<Point3> & points, const std::vector<Point3> & normals, bool loop)
{
  if (points.size() != normals.size())
  {
    itkGenericExceptionMacro(<< "WindingAngle: points and normals have different lengths");
  }
  const std::size_t n = points.size();
  // The segments of non-zero length, each with the sample it starts at; a loop has one more segment, from
  // its last sample back to its first.
  std::vector<std::pair<std::size_t, Point3>> segments;
  const std::size_t                           count = loop ? n : (n > 0 ? n - 1 : 0);
  for (std::size_t i = 0; i < count && n >= 2; ++i)
  {
    const Point3 d = Sub(points[(i + 1) % n], points[i]);
    if (Norm(d) >= 1e-9)
    {
      segments.emplace_back(i, d);
    }
  }
  // Turn at the start of every segment but the first (and of the first too for a loop), measured in the
  // tangent plane at that sample and signed about its normal.
  double            sum = 0.0;
  const std::size_t first = loop ? 0 : 1;
  for (std::size_t s = first; s < segments.size(); ++s)
  {
    sum += TangentPlaneTurn(
      segments[(s + segments.size() - 1) % segments.size()].second, segments[s].second, normals[segments[s].first]);
  }
  return sum;
}

double
MeanRadius(const std::vector<Point3> & points)
{
  if (points.empty())
  {
    return 0.0;
  }
  Point3 c{ { 0.0, 0.0, 0.0 } };
  for (const auto & p : points)
  {
    for (unsigned int a = 0; a < 3; ++a)
    {
      c[a] += p[a];
    }
  }
  for (unsigned int a = 0; a < 3; ++a)
  {
    c[a] /= static_cast<double>(points.size());
  }
  double sum = 0.0;
  for (const auto & p : points)
  {
    sum += Norm(Sub(p, c));
  }
  return sum / static_cast<double>(points.size());
}

double
ArcLength(const std::vector<Point3> & points)
{
  double length = 0.0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i)
  {
    length += Norm(Sub(points[i + 1], points[i]));
  }
  return length;
}

double
ClosestSelfApproach(const std::vector<Point3> & points, double minimumArcLength, double searchDistance)
{
  double closest = std::numeric_limits<double>::infinity();
  if (points.size() < 2 || !(searchDistance > 0.0))
  {
    return closest;
  }
  // Cumulative arc length, and a hash of the samples on a grid of cell size searchDistance.
  std::vector<double> arc(points.size(), 0.0);
  for (std::size_t i = 1; i < points.size(); ++i)
  {
    arc[i] = arc[i - 1] + Norm(Sub(points[i], points[i - 1]));
  }
  auto cell = [searchDistance](const Point3 & p) {
    return std::array<std::int64_t, 3>{ { static_cast<std::int64_t>(std::floor(p[0] / searchDistance)),
                                          static_cast<std::int64_t>(std::floor(p[1] / searchDistance)),
                                          static_cast<std::int64_t>(std::floor(p[2] / searchDistance)) } };
  };
  auto key = [](std::int64_t x, std::int64_t y, std::int64_t z) {
    return (static_cast<std::uint64_t>(x) * 73856093u) ^ (static_cast<std::uint64_t>(y) * 19349663u) ^
           (static_cast<std::uint64_t>(z) * 83492791u);
  };
  std::unordered_multimap<std::uint64_t, std::size_t> grid;
  grid.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    const auto c = cell(points[i]);
    // Compare with every earlier sample in the neighbouring cells.
    for (std::int64_t dz = -1; dz <= 1; ++dz)
    {
      for (std::int64_t dy = -1; dy <= 1; ++dy)
      {
        for (std::int64_t dx = -1; dx <= 1; ++dx)
        {
          const auto range = grid.equal_range(key(c[0] + dx, c[1] + dy, c[2] + dz));
          for (auto it = range.first; it != range.second; ++it)
          {
            const std::size_t j = it->second;
            const double      d = Norm(Sub(points[i], points[j]));
            if (arc[i] - arc[j] >= minimumArcLength && d < searchDistance)
            {
              closest = std::min(closest, d);
            }
          }
        }
      }
    }
    grid.emplace(key(c[0], c[1], c[2]), i);
  }
  return closest;
}

bool
IsClosed(const std::vector<Point3> & points, double closeDistance, double minimumArcLength)
{
  return points.size() >= 3 && closeDistance > 0.0 &&
         ClosestSelfApproach(points, minimumArcLength, closeDistance) < closeDistance;
}

double
EndGap(const std::vector<Point3> & points)
{
  return points.size() < 2 ? 0.0 : Norm(Sub(points.back(), points.front()));
}

} // end namespace Features
} // end namespace LinesOfCurvature
} // end namespace itk
