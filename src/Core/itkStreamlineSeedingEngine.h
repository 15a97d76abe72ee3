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
#ifndef itkStreamlineSeedingEngine_h
#define itkStreamlineSeedingEngine_h

// A private header of the curvature library: the seeding engine of CurvatureLineTracer (the implicit
// iso-surface) and MeshCurvatureLineTracer (a triangle mesh).

#include "itkCurvatureLineTracer.h"
#include "itkLineSelfApproach.h"

#include <array>
#include <cmath>
#include <deque>
#include <functional>
#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Tracing {

/** \class StreamlineSeedingEngine
 * \brief Curvature-controlled seeding and spacing of one family of lines (paper §4.2.3), the same on any surface.
 *
 * Candidates wait in a queue (the initial seeds first, then the pair at +-d_s across every traced point); ring
 * candidates about the initial seed are a fallback taken only when the queue is empty.  A candidate is accepted
 * when its surface says it lies on the patch at a point with principal directions (TSurface::Prepare) and no
 * other line passes within d_v; its line is traced in both directions from it (TSurface::TraceHalf), each new
 * point checked against the other lines (d_v) and the line itself (LineSelfApproach) by AcceptStep.  One
 * LinePointGrid holds every point traced.
 *
 * TSurface provides:
 * - `Place`, a place on or near the surface (the implicit tracer: a physical point; the mesh tracer: a triangle
 *   and barycentric coordinates), and `Sample`, the geometry there;
 * - `Prepared Prepare(Engine &, const Candidate &)`: the candidate's start and geometry, or why it is refused;
 * - `Point Position(const Place &)`, `Point SeedDirection(const Sample &)` (the family's direction at a seed),
 *   `double ValidationDistance(const Sample &)` (d_v), `StreamlinePoint MakePoint(const Place &, const Sample &)`;
 * - `void QueueSeeds(Engine &, const Place &, const Point & direction, const Sample &)`: the pair across a point;
 * - `Half TraceHalf(Engine &, const Place &, const Sample &, const Point & direction, double sign, unsigned int
 *   line, LineSelfApproach &)`. */
template <typename TSurface>
class StreamlineSeedingEngine
{
public:
  using Point = std::array<double, 3>;
  using Place = typename TSurface::Place;
  using Sample = typename TSurface::Sample;

  /** A queued candidate seed. */
  struct Candidate
  {
    Place  Where{};
    double Search{ 0.0 }; ///< how far off the surface it may lie (implicit surface), mm
    bool   Initial{ false };
    bool   Fallback{ false }; ///< on a ring about an initial seed
    /** d_v at the point the candidate was generated from (0 for initial and fallback candidates). */
    double ParentSpacing{ 0.0 };
  };

  /** What a surface made of a candidate. */
  struct Prepared
  {
    enum class Outcome
    {
      Rejected,   ///< off the surface or the patch, or close to a line
      Degenerate, ///< at a flat or umbilic point: no line starts there
      Ready
    };
    Outcome              Result{ Outcome::Rejected };
    StreamlineStopReason Degeneracy{ StreamlineStopReason::None };
    Place                Start{};
    Sample               Geometry{};
  };

  /** One half of a line, without its seed. */
  struct Half
  {
    std::vector<StreamlinePoint> Points;
    StreamlineStopReason         Stop{ StreamlineStopReason::None };
  };

  StreamlineSeedingEngine(TSurface & surface, const CurvatureLineTracerParameters & p, StreamlineFamily family)
      : m_Surface(surface)
      , m_P(p)
      , m_Family(family)
      , m_Grid(p.Seeding == SeedingMode::EvenlySpaced ? p.EvenSpacing : p.MaximumSpacing)
  {}

  /** Traces the family from the initial candidates; fills `summary` but for its EmptyReason. */
  std::vector<Streamline>
  Run(const std::vector<Candidate> & initial, StreamlineFamilySummary & summary)
  {
    std::vector<Streamline> lines;
    summary.Traced = true;
    m_Queue.assign(initial.begin(), initial.end());
    while (!m_Queue.empty() || !m_Fallback.empty())
    {
      if (lines.size() >= m_P.MaximumStreamlines)
      {
        summary.ReachedMaximumStreamlines = true;
        break;
      }
      std::deque<Candidate> & from = m_Queue.empty() ? m_Fallback : m_Queue;
      const Candidate         c = from.front();
      from.pop_front();
      ++summary.SeedsTried;
      const Prepared start = m_Surface.Prepare(*this, c);
      if (m_SeedObserver)
      {
        // After Prepare: the fallback rings an initial seed brings are waiting too.
        m_SeedObserver(summary.SeedsTried, m_Queue.size() + m_Fallback.size());
      }
      if (start.Result == Prepared::Outcome::Rejected)
      {
        ++summary.SeedsRejected;
        continue;
      }
      if (start.Result == Prepared::Outcome::Degenerate)
      {
        ++summary.SeedsDegenerate;
        m_LastDegenerate = start.Degeneracy;
        ++summary.StopCounts[static_cast<unsigned int>(start.Degeneracy)];
        continue;
      }
      const double dv = m_Surface.ValidationDistance(start.Geometry);
      if (m_Grid.Query(m_Surface.Position(start.Start), dv, LinePointGrid::NoLine, 0.0, 0.0).Other <
          (1.0 - m_P.SeparationTolerance) * dv)
      {
        ++summary.SeedsRejected;
        continue;
      }
      Streamline line = TraceOne(start.Start, start.Geometry, static_cast<unsigned int>(lines.size()));
      CountStops(summary, line);
      if (line.Points.size() < 2)
      {
        // Nothing but the seed: not a streamline.  Its point is taken out of the grid again.
        m_Grid.RemoveLast();
        ++summary.SeedsRejected;
        continue;
      }
      lines.push_back(std::move(line));
    }
    return lines;
  }

  /** Why no line was traced once the seeds reached the surface: the last degenerate seed, or lines no longer than
   * their seeds. */
  std::string
  EmptyReasonAfterSeeding() const
  {
    if (m_LastDegenerate != StreamlineStopReason::None)
    {
      return std::string("the seed lies at a degenerate point (") + StreamlineStopReasonName(m_LastDegenerate) +
             "): no principal direction";
    }
    return "no streamline longer than its seed";
  }

  /** Why a family has no streamline: no seed given; the surface not reached from the seeds (`notReached`: the
   * surface's own words, empty when it was reached); or what the seeding met (EmptyReasonAfterSeeding). */
  std::string
  EmptyReason(bool seedGiven, const std::string & notReached) const
  {
    if (!seedGiven)
    {
      return "no seed given";
    }
    return notReached.empty() ? EmptyReasonAfterSeeding() : notReached;
  }

  /** The checks of a new point q (after p) of line `line` at signed arc length `arc` from its seed, d_v there:
   * another line within (1 - tolerance) d_v ends the half (TooClose), else the line's own termination rule. */
  StreamlineStopReason
  AcceptStep(const Point & p, const Point & q, double dv, unsigned int line, double arc, LineSelfApproach & self)
  {
    const auto near = m_Grid.Query(q, self.QueryRadius(dv), line, arc, LineSelfApproach::MinimumArc(dv));
    if (near.Other < (1.0 - m_P.SeparationTolerance) * dv)
    {
      return StreamlineStopReason::TooClose;
    }
    return self.Step(p, q, near, dv);
  }

  /** Records an accepted point of line `line`. */
  void
  AddPoint(const Point & q, unsigned int line, double arc)
  {
    m_Grid.Insert(q, line, arc);
  }

  /** Whether a point lies within `reach` of a line traced so far. */
  bool
  NearAnyLine(const Point & p, double reach) const
  {
    return m_Grid.Query(p, reach, LinePointGrid::NoLine, 0.0, 0.0).Other < reach;
  }

  void
  QueueCandidate(const Candidate & c)
  {
    m_Queue.push_back(c);
  }
  void
  QueueFallback(const Candidate & c)
  {
    m_Fallback.push_back(c);
  }

  /** The fallback rings about an initial seed: radii step, 2 step, ... up to the patch radius or 8 steps,
   * whichever is less, with at least 8 and about one point per step along each ring, alternate rings turned by
   * half a point.  Calls f(ring, angle) in order. */
  template <typename TFunction>
  void
  ForEachRingPoint(TFunction f) const
  {
    const double step = m_P.MaximumSpacing;
    const double reach = std::min(8.0 * step, m_P.UsePatch ? m_P.PatchRadius : 8.0 * step);
    const double pi = 3.14159265358979323846;
    for (unsigned int ring = 1; ring * step <= reach; ++ring)
    {
      const unsigned int count = std::max(8u, static_cast<unsigned int>(std::ceil(2.0 * pi * ring)));
      for (unsigned int i = 0; i < count; ++i)
      {
        f(ring, 2.0 * pi * (i + 0.5 * (ring % 2)) / count);
      }
    }
  }

  /** Told after every candidate taken from the queue (CurvatureLineTracer::SeedObserver). */
  void
  SetSeedObserver(std::function<void(unsigned int, std::size_t)> observer)
  {
    m_SeedObserver = std::move(observer);
  }

  StreamlineFamily
  GetFamily() const
  {
    return m_Family;
  }

private:
  static void
  CountStops(StreamlineFamilySummary & summary, const Streamline & line)
  {
    for (const StreamlineStopReason r : { line.BackwardStop, line.ForwardStop })
    {
      if (r != StreamlineStopReason::None)
      {
        ++summary.StopCounts[static_cast<unsigned int>(r)];
      }
    }
  }

  /** The line through an accepted seed: forward, then (unless it closed through the seed) backward. */
  Streamline
  TraceOne(const Place & start, const Sample & g, unsigned int line)
  {
    Streamline s;
    s.Family = m_Family;
    const Point seed = m_Surface.Position(start);
    s.Seed = seed;
    const Point e = m_Surface.SeedDirection(g);
    const Point minusE = { { -e[0], -e[1], -e[2] } };
    m_Grid.Insert(seed, line, 0.0);
    const std::size_t queued = m_Queue.size();
    m_Surface.QueueSeeds(*this, start, e, g);
    LineSelfApproach forwardSelf(m_P, seed, e, true);
    LineSelfApproach backwardSelf(m_P, seed, minusE, false);
    Half             forward = m_Surface.TraceHalf(*this, start, g, e, 1.0, line, forwardSelf);
    Half             backward;
    if (!forwardSelf.ClosedThroughSeed())
    {
      backward = m_Surface.TraceHalf(*this, start, g, minusE, -1.0, line, backwardSelf);
    }
    s.ForwardStop = forward.Stop;
    s.BackwardStop = backward.Stop;
    if (forward.Points.empty() && backward.Points.empty())
    {
      m_Queue.resize(queued); // the seed's own candidates go with it
      s.Points.push_back(m_Surface.MakePoint(start, g));
      return s;
    }
    s.Points.reserve(forward.Points.size() + backward.Points.size() + 1);
    s.Points.assign(backward.Points.rbegin(), backward.Points.rend());
    s.SeedIndex = s.Points.size();
    s.Points.push_back(m_Surface.MakePoint(start, g));
    s.Points.insert(s.Points.end(), forward.Points.begin(), forward.Points.end());
    LineSelfApproach::Finish(m_P, forwardSelf, backwardSelf, s);
    return s;
  }

  TSurface &                                     m_Surface;
  const CurvatureLineTracerParameters &          m_P;
  StreamlineFamily                               m_Family;
  LinePointGrid                                  m_Grid;
  std::deque<Candidate>                          m_Queue;
  std::deque<Candidate>                          m_Fallback;
  StreamlineStopReason                           m_LastDegenerate{ StreamlineStopReason::None };
  std::function<void(unsigned int, std::size_t)> m_SeedObserver;
};

} // end namespace Tracing
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
