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
#ifndef itkLineSelfApproach_h
#define itkLineSelfApproach_h

#include "LinesOfCurvatureExport.h"
#include "itkCurvatureLineTracer.h"
#include "itkStreamlineSet.h"

#include <array>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Tracing {

/** \class LinePointGrid
 * \brief The points of one family's lines in a uniform grid of cubic cells, for the distance tests of the
 * tracers (§4.2.3: d_v to other lines; the TerminationRule: a line's own earlier points).  Every point keeps its
 * line and its signed arc length from the line's seed (forward half > 0).  Shared by the iso-surface and the mesh
 * tracer. */
class LinesOfCurvature_EXPORT LinePointGrid
{
public:
  using PointType = std::array<double, 3>;

  /** Nearest points (mm; infinity when none lies within the query radius). */
  struct Answer
  {
    double Other{ std::numeric_limits<double>::infinity() }; ///< of another line
    double Self{ std::numeric_limits<double>::infinity() };  ///< of the same line, at least minimumArc away along it
  };

  /** cell (mm, > 0): queries reach at most one cell. */
  explicit LinePointGrid(double cell)
      : m_Cell(cell)
  {}

  void
  Insert(const PointType & p, unsigned int line, double arc);
  /** Removes the most recently inserted point. */
  void
  RemoveLast();

  /** The nearest points within `radius` (<= the cell size) of p; the point asking lies on line `line` at arc
   * length `arc`. */
  Answer
  Query(const PointType & p, double radius, unsigned int line, double arc, double minimumArc) const;

  /** A line number no line has: a query with it sees every point as another line's. */
  static constexpr unsigned int NoLine = std::numeric_limits<unsigned int>::max();

private:
  struct Entry
  {
    PointType    P;
    unsigned int Line;
    double       Arc;
  };
  std::int64_t
  Coordinate(double x) const;
  static std::uint64_t
  Pack(std::int64_t i, std::int64_t j, std::int64_t k);
  std::uint64_t
  Key(const PointType & p) const;

  double                                                        m_Cell;
  std::vector<Entry>                                            m_Entries;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> m_Cells;
};

/** \class LineSelfApproach
 * \brief How one half of a line of curvature treats its own earlier points: the TerminationRule, shared by the
 * iso-surface tracer (CurvatureLineTracer) and the mesh tracer (MeshCurvatureLineTracer).
 *
 * For every new point q of the half the tracer queries its LinePointGrid for the nearest own point at least
 * MinimumArc(d_v) of arc away along the line (the line's own neighbourhood is never self-approach), within
 * QueryRadius(d_v), and hands the answer to Step():
 * - Paper: the line's own earlier points do not end it however often it comes back near them (a line that
 *   spirals round a polyp neck makes as many turns as it has room for: the paper ends a line only near other
 *   lines or at its step bound), unless it comes closer than RetraceDistance to one: then it retraces itself (an
 *   exactly closed orbit, or a crossing of its own other half) and ends as Retraced, so that it is traced once
 *   round, not forever.
 * - Closure: the half ends as Closed the first time it comes within d_v of its own points more than MinimumArc
 *   behind.  A forward half that comes back to within 1.5 d_v of its seed goes on towards the seed and ends at the
 *   closest approach, where it passes the seed's normal plane or starts to recede (at most 64 more steps), and
 *   the miss distance is its gap (ClosedThroughSeed: the backward half is then not traced).
 * Finish() sets Closed, ClosureGap, Loop and Length of the assembled line. */
class LinesOfCurvature_EXPORT LineSelfApproach
{
public:
  using PointType = std::array<double, 3>;

  /** seed and the half's first direction; forward: the forward half. */
  LineSelfApproach(const CurvatureLineTracerParameters & parameters,
                   const PointType &                     seed,
                   const PointType &                     seedDirection,
                   bool                                  forward);

  /** The minimum arc length (mm) between q and an own point for it to count as self-approach. */
  static double
  MinimumArc(double validationDistance)
  {
    return 3.0 * validationDistance;
  }
  /** How far (mm) the caller must search for own points around a point whose d_v is validationDistance. */
  double
  QueryRadius(double validationDistance) const;

  /** p: the half's last point, q: the new one, nearest: the grid's answer for q.  Returns None when the half goes
   * on (q is kept), else why it ends (q is not kept). */
  StreamlineStopReason
  Step(const PointType & p, const PointType & q, const LinePointGrid::Answer & nearest, double validationDistance);

  /** Closure rule: the half came back to its seed and ended there (the backward half is not traced). */
  bool
  ClosedThroughSeed() const
  {
    return m_ClosedThroughSeed;
  }
  /** The gap (mm) recorded when the half ended as Closed; -1 otherwise. */
  double
  Gap() const
  {
    return m_Gap;
  }

  /** Completes a line whose points are assembled (backward half reversed, seed, forward half) and whose stops are
   * set: Closed and ClosureGap (Closure: from the halves; Paper: the §5.2 rule with ClosureDistance and
   * ClosureArcLength, the gap being the closest such approach), Loop (closed and the ends closer than
   * ClosureDistance) and Length (the closing segment counted only for a loop). */
  static void
  Finish(const CurvatureLineTracerParameters & parameters,
         const LineSelfApproach &              forward,
         const LineSelfApproach &              backward,
         Streamline &                          line);

private:
  const CurvatureLineTracerParameters & m_Parameters;
  PointType                             m_Seed;
  PointType                             m_SeedDirection;
  bool                                  m_Forward;
  bool                                  m_Closing{ false };
  unsigned int                          m_ClosingSteps{ 0 };
  double                                m_ClosingBest{ 0.0 };
  bool                                  m_ClosedThroughSeed{ false };
  double                                m_Gap{ -1.0 };
};

} // end namespace Tracing
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
