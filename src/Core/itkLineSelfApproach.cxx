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
#include "itkLineSelfApproach.h"
#include "itkPointArithmetic.h"
#include "itkStreamlineFeatures.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace itk {
namespace LinesOfCurvature {
inline namespace Tracing {

namespace {
using Point = LineSelfApproach::PointType;
using namespace PointArithmetic;

double
SegmentDistance(const Point & q, const Point & a, const Point & b)
{
  const Point  ab = Sub(b, a);
  const double len2 = Dot(ab, ab);
  const double t = len2 > 0.0 ? std::clamp(Dot(Sub(q, a), ab) / len2, 0.0, 1.0) : 0.0;
  return Distance(q, { { a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2] } });
}
} // namespace

void
LinePointGrid::Insert(const PointType & p, unsigned int line, double arc)
{
  m_Entries.push_back({ p, line, arc });
  m_Cells[Key(p)].push_back(static_cast<std::uint32_t>(m_Entries.size() - 1));
}

void
LinePointGrid::RemoveLast()
{
  auto & cell = m_Cells[Key(m_Entries.back().P)];
  cell.pop_back();
  m_Entries.pop_back();
}

LinePointGrid::Answer
LinePointGrid::Query(const PointType & p, double radius, unsigned int line, double arc, double minimumArc) const
{
  Answer             a;
  const double       r2 = radius * radius;
  const std::int64_t c[3] = { Coordinate(p[0]), Coordinate(p[1]), Coordinate(p[2]) };
  for (std::int64_t dz = -1; dz <= 1; ++dz)
  {
    for (std::int64_t dy = -1; dy <= 1; ++dy)
    {
      for (std::int64_t dx = -1; dx <= 1; ++dx)
      {
        const auto it = m_Cells.find(Pack(c[0] + dx, c[1] + dy, c[2] + dz));
        if (it == m_Cells.end())
        {
          continue;
        }
        for (const std::uint32_t index : it->second)
        {
          const Entry & e = m_Entries[index];
          const double  d2 = Dot(Sub(e.P, p), Sub(e.P, p));
          if (d2 >= r2)
          {
            continue;
          }
          const double d = std::sqrt(d2);
          if (e.Line != line)
          {
            a.Other = std::min(a.Other, d);
          }
          else if (std::abs(e.Arc - arc) >= minimumArc)
          {
            a.Self = std::min(a.Self, d);
          }
        }
      }
    }
  }
  return a;
}

std::int64_t
LinePointGrid::Coordinate(double x) const
{
  return static_cast<std::int64_t>(std::floor(x / m_Cell));
}

std::uint64_t
LinePointGrid::Pack(std::int64_t i, std::int64_t j, std::int64_t k)
{
  const std::int64_t bias = 1 << 20;
  const std::int64_t mask = (1 << 21) - 1;
  return (static_cast<std::uint64_t>((i + bias) & mask) << 42) | (static_cast<std::uint64_t>((j + bias) & mask) << 21) |
         static_cast<std::uint64_t>((k + bias) & mask);
}

std::uint64_t
LinePointGrid::Key(const PointType & p) const
{
  return Pack(Coordinate(p[0]), Coordinate(p[1]), Coordinate(p[2]));
}

LineSelfApproach::LineSelfApproach(const CurvatureLineTracerParameters & parameters,
                                   const PointType &                     seed,
                                   const PointType &                     seedDirection,
                                   bool                                  forward)
    : m_Parameters(parameters)
    , m_Seed(seed)
    , m_SeedDirection(seedDirection)
    , m_Forward(forward)
{}

double
LineSelfApproach::QueryRadius(double validationDistance) const
{
  return m_Parameters.Termination == TerminationRule::Paper ? std::max(validationDistance, m_Parameters.RetraceDistance)
                                                            : validationDistance;
}

StreamlineStopReason
LineSelfApproach::Step(const PointType &             p,
                       const PointType &             q,
                       const LinePointGrid::Answer & nearest,
                       double                        validationDistance)
{
  if (m_Parameters.Termination == TerminationRule::Paper)
  {
    return nearest.Self < m_Parameters.RetraceDistance ? StreamlineStopReason::Retraced : StreamlineStopReason::None;
  }
  if (m_Closing)
  {
    // Approaching the seed from behind: stop at the closest approach, where the line passes the seed's normal
    // plane (or starts moving away from the seed).
    const double gap = SegmentDistance(m_Seed, p, q);
    if (Dot(Sub(q, m_Seed), m_SeedDirection) >= 0.0 || gap > m_ClosingBest || ++m_ClosingSteps > 64)
    {
      m_ClosedThroughSeed = true;
      m_Gap = std::min(gap, m_ClosingBest);
      return StreamlineStopReason::Closed;
    }
    m_ClosingBest = std::min(m_ClosingBest, Distance(q, m_Seed));
    return StreamlineStopReason::None;
  }
  if (nearest.Self < validationDistance)
  {
    if (m_Forward && Distance(q, m_Seed) < 1.5 * validationDistance)
    {
      m_Closing = true;
      m_ClosingBest = Distance(q, m_Seed);
      return StreamlineStopReason::None;
    }
    m_Gap = nearest.Self;
    return StreamlineStopReason::Closed;
  }
  return StreamlineStopReason::None;
}

void
LineSelfApproach::Finish(const CurvatureLineTracerParameters & parameters,
                         const LineSelfApproach &              forward,
                         const LineSelfApproach &              backward,
                         Streamline &                          line)
{
  std::vector<Point3> points;
  points.reserve(line.Points.size());
  for (const auto & p : line.Points)
  {
    points.push_back(p.Position);
  }
  line.Closed = false;
  line.ClosureGap = -1.0;
  if (parameters.Termination == TerminationRule::Paper)
  {
    const double gap = ClosestSelfApproach(points, parameters.ClosureArcLength, parameters.ClosureDistance);
    if (gap < parameters.ClosureDistance)
    {
      line.Closed = true;
      line.ClosureGap = gap;
    }
  }
  else
  {
    line.Closed = line.ForwardStop == StreamlineStopReason::Closed || line.BackwardStop == StreamlineStopReason::Closed;
    if (line.Closed)
    {
      line.ClosureGap = forward.ClosedThroughSeed() || line.ForwardStop == StreamlineStopReason::Closed
                          ? forward.Gap()
                          : backward.Gap();
    }
  }
  line.Loop = line.Closed && points.size() > 2 && EndGap(points) < parameters.ClosureDistance;
  line.Length = ArcLength(points) + (line.Loop ? EndGap(points) : 0.0);
}

} // end namespace Tracing
} // end namespace LinesOfCurvature
} // end namespace itk
