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
#include "itkCurvatureLineTracer.h"
#include "itkEnumNameTable.h"
#include "itkLineSelfApproach.h"
#include "itkPointArithmetic.h"
#include "itkStreamlineSeedingEngine.h"
#include "itkMacro.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

namespace itk {
namespace LinesOfCurvature {
inline namespace Tracing {

const char *
IntegratorTypeName(IntegratorType integrator)
{
  using I = IntegratorType;
  static constexpr NamedEnumerator<I> names[] = { { I::Euler, "euler" },
                                                  { I::RungeKutta2, "rk2" },
                                                  { I::RungeKutta4, "rk4" } };
  return NameInTable(names, integrator, "euler");
}

const char *
TerminationRuleName(TerminationRule rule)
{
  return rule == TerminationRule::Closure ? "closure" : "paper";
}

CurvatureLineTracerParameters
CurvatureLineTracerParameters::Defaults(double voxelDiagonal)
{
  CurvatureLineTracerParameters p;
  p.ProjectionStep = voxelDiagonal / 20.0;
  p.ProjectionSearch = 3.0 * voxelDiagonal;
  p.EpsilonL = voxelDiagonal / 10.0;
  p.MaximumStep = 0.3;
  p.Epsilon1 = voxelDiagonal / 10.0;
  p.MaximumSpacing = StepFormulas::SeedSpacing(1.0 / 16.0, p.Epsilon1, std::numeric_limits<double>::max());
  p.RetraceDistance = p.Epsilon1;
  return p;
}

namespace {
[[noreturn]] void
Fail(const std::string & message)
{
  throw ExceptionObject(__FILE__, __LINE__, message, "CurvatureLineTracerParameters::Validate");
}

bool
PositiveFinite(double v)
{
  return std::isfinite(v) && v > 0.0;
}
} // namespace

void
CurvatureLineTracerParameters::Validate() const
{
  const std::pair<const char *, double> positive[] = {
    { "ProjectionStep", ProjectionStep },
    { "ProjectionSearch", ProjectionSearch },
    { "EpsilonL", EpsilonL },
    { "MaximumStep", MaximumStep },
    { "Epsilon1", Epsilon1 },
    { "MaximumSpacing", MaximumSpacing },
    { "EvenSpacing", EvenSpacing },
    { "InitialSeedSearch", InitialSeedSearch },
    { "RetraceDistance", RetraceDistance },
    { "ClosureDistance", ClosureDistance },
  };
  for (const auto & p : positive)
  {
    if (!PositiveFinite(p.second))
    {
      std::ostringstream m;
      m << "streamline parameter " << p.first << " must be a finite number > 0 (got " << p.second << ")";
      Fail(m.str());
    }
  }
  if (UsePatch && !PositiveFinite(PatchRadius))
  {
    std::ostringstream m;
    m << "patch radius must be > 0 mm (got " << PatchRadius << ")";
    Fail(m.str());
  }
  if (!std::isfinite(IsoValue))
  {
    Fail("iso-value must be finite");
  }
  for (double c : PatchCenter)
  {
    if (!std::isfinite(c))
    {
      Fail("patch centre must be finite");
    }
  }
  if (!(UmbilicTolerance >= 0.0 && UmbilicTolerance < 1.0))
  {
    Fail("UmbilicTolerance must lie in [0, 1)");
  }
  if (!(SeparationTolerance >= 0.0 && SeparationTolerance < 1.0))
  {
    Fail("SeparationTolerance must lie in [0, 1)");
  }
  if (MaximumStepsPerHalf < 1 || MaximumStreamlines < 1)
  {
    Fail("MaximumStepsPerHalf and MaximumStreamlines must be >= 1");
  }
  if (!(std::isfinite(ClosureArcLength) && ClosureArcLength >= 0.0))
  {
    std::ostringstream m;
    m << "streamline parameter ClosureArcLength must be a finite number >= 0 (got " << ClosureArcLength << ")";
    Fail(m.str());
  }
  const double cell = Seeding == SeedingMode::EvenlySpaced ? EvenSpacing : MaximumSpacing;
  if (RetraceDistance > cell)
  {
    std::ostringstream m;
    m << "streamline parameter RetraceDistance (" << RetraceDistance << " mm) must not exceed the "
      << (Seeding == SeedingMode::EvenlySpaced ? "EvenSpacing" : "MaximumSpacing") << " (" << cell << " mm)";
    Fail(m.str());
  }
}

CurvatureLineTracer::CurvatureLineTracer(const IsoSurfaceEvaluator &           evaluator,
                                         const CurvatureLineTracerParameters & parameters)
    : m_Evaluator(evaluator)
    , m_Parameters(parameters)
{
  m_Parameters.Validate();
}

double
CurvatureLineTracer::StepLength(double k) const
{
  return StepFormulas::StepLength(k, m_Parameters.EpsilonL, m_Parameters.MaximumStep);
}

double
CurvatureLineTracer::SeedSpacing(double k) const
{
  if (m_Parameters.Seeding == SeedingMode::EvenlySpaced)
  {
    return m_Parameters.EvenSpacing;
  }
  return StepFormulas::SeedSpacing(k, m_Parameters.Epsilon1, m_Parameters.MaximumSpacing);
}

double
CurvatureLineTracer::ValidationDistance(double k) const
{
  if (m_Parameters.Seeding == SeedingMode::EvenlySpaced)
  {
    return m_Parameters.EvenSpacing;
  }
  return StepFormulas::ValidationDistance(k, m_Parameters.Epsilon1, m_Parameters.MaximumSpacing);
}

bool
CurvatureLineTracer::HasDirections(const SurfaceGeometry & g) const
{
  if (g.Status != GeometryStatus::Valid)
  {
    return false;
  }
  const double scale = std::max(std::abs(g.K1), std::abs(g.K2));
  return std::abs(g.K1 - g.K2) > m_Parameters.UmbilicTolerance * scale && scale > 0.0;
}

namespace {
using Point = std::array<double, 3>;

using namespace PointArithmetic;

inline Point
ToPoint(const Vector<double, 3> & v)
{
  return { { v[0], v[1], v[2] } };
}
StreamlineStopReason
ReasonFromStatus(GeometryStatus status)
{
  switch (status)
  {
    case GeometryStatus::Outside:
      return StreamlineStopReason::LeftImage;
    case GeometryStatus::Flat:
      return StreamlineStopReason::Flat;
    default:
      return StreamlineStopReason::Umbilic;
  }
}

/** The implicit iso-surface as StreamlineSeedingEngine sees it: candidates are points near the surface, projected
 * onto it (§4.2.2); lines are integrated along the family's direction and projected back after every step. */
class ImplicitSurface
{
public:
  using Place = Point;
  using Sample = SurfaceGeometry;
  using Engine = StreamlineSeedingEngine<ImplicitSurface>;

  ImplicitSurface(const CurvatureLineTracer & tracer, const IsoSurfaceEvaluator & evaluator, StreamlineFamily family)
      : m_Tracer(tracer)
      , m_Evaluator(evaluator)
      , m_P(tracer.GetParameters())
      , m_Family(family)
  {}

  CurvatureLineTracer::FamilyResult
  Run(const std::vector<Point> & initialSeeds, const CurvatureLineTracer::SeedObserver & observer)
  {
    CurvatureLineTracer::FamilyResult result;
    Engine                            engine(*this, m_P, m_Family);
    engine.SetSeedObserver(observer);
    std::vector<Engine::Candidate> initial;
    for (const auto & s : initialSeeds)
    {
      initial.push_back({ s, m_P.InitialSeedSearch, true, false, 0.0 });
    }
    result.Streamlines = engine.Run(initial, result.Summary);
    if (result.Streamlines.empty())
    {
      std::ostringstream notReached;
      if (!m_InitialProjected)
      {
        notReached << "no iso-surface (" << m_P.IsoValue << ") within " << m_P.InitialSeedSearch << " mm of the seed";
      }
      result.Summary.EmptyReason = engine.EmptyReason(!initialSeeds.empty(), notReached.str());
    }
    return result;
  }

  Engine::Prepared
  Prepare(Engine & engine, const Engine::Candidate & c)
  {
    Engine::Prepared out;
    if (!m_Evaluator.IsInside(c.Where))
    {
      return out;
    }
    if (c.ParentSpacing > 0.0)
    {
      // Cheap pre-test before projecting: a candidate that lies within half its parent's spacing of
      // another streamline (it landed on a neighbouring line) cannot become valid.
      if (engine.NearAnyLine(c.Where, 0.5 * (1.0 - m_P.SeparationTolerance) * c.ParentSpacing))
      {
        return out;
      }
    }
    auto projected = m_Evaluator.Project(c.Where, m_P.IsoValue, m_P.ProjectionStep, c.Search);
    if (!projected.Success && c.Initial && !c.Fallback)
    {
      // The march along the gradient can miss the surface from an initial seed inside a protrusion (from
      // the centre of a pedunculated polyp's head the gradient leads down the stalk into the wall): take
      // the nearest surface point in any direction instead.
      projected = m_Evaluator.NearestSurfacePoint(c.Where, m_P.IsoValue, m_P.ProjectionStep, c.Search);
    }
    if (!projected.Success)
    {
      return out;
    }
    m_InitialProjected = m_InitialProjected || c.Initial;
    const Point seed = projected.Point;
    if (c.Initial && !c.Fallback)
    {
      QueueRings(engine, seed);
    }
    if (!InPatch(seed))
    {
      return out;
    }
    const SurfaceGeometry g = m_Evaluator.Evaluate(seed);
    if (!m_Tracer.HasDirections(g))
    {
      out.Result = Engine::Prepared::Outcome::Degenerate;
      out.Degeneracy = ReasonFromStatus(g.Status == GeometryStatus::Valid ? GeometryStatus::Umbilic : g.Status);
      return out;
    }
    out.Result = Engine::Prepared::Outcome::Ready;
    out.Start = seed;
    out.Geometry = g;
    return out;
  }

  Point
  Position(const Place & p) const
  {
    return p;
  }
  Point
  SeedDirection(const SurfaceGeometry & g) const
  {
    return ToPoint(m_Family == StreamlineFamily::Maximum ? g.E1 : g.E2);
  }
  double
  ValidationDistance(const SurfaceGeometry & g) const
  {
    return m_Tracer.ValidationDistance(CurvatureLineTracer::ControllingCurvature(m_Family, g));
  }
  StreamlinePoint
  MakePoint(const Point & p, const SurfaceGeometry & g) const
  {
    StreamlinePoint s;
    s.Position = p;
    s.Normal = ToPoint(g.Normal);
    s.K1 = g.K1;
    s.K2 = g.K2;
    return s;
  }

  /** Queues the pair of candidate seeds at +-d_s across the line at p (direction t, geometry g). */
  void
  QueueSeeds(Engine & engine, const Point & p, const Point & t, const SurfaceGeometry & g) const
  {
    const double k = CurvatureLineTracer::ControllingCurvature(m_Family, g);
    const double ds = m_Tracer.SeedSpacing(k);
    const double dv = m_Tracer.ValidationDistance(k);
    // V1 = T x g and V2 = g x T (§4.2.3); g = -|g| N, so T x g is parallel to N x T.
    Point        v = Cross(ToPoint(g.Normal), t);
    const double n = Norm(v);
    if (!(n > 0.0))
    {
      return;
    }
    v = { { v[0] / n, v[1] / n, v[2] / n } };
    engine.QueueCandidate({ AddScaled(p, v, ds), m_P.ProjectionSearch, false, false, dv });
    engine.QueueCandidate({ AddScaled(p, v, -ds), m_P.ProjectionSearch, false, false, dv });
  }

  /** Traces one half from the seed along t0 (sign +1 forward, -1 backward); `self` applies the termination rule
   * to the line's own earlier points. */
  Engine::Half
  TraceHalf(Engine &                engine,
            const Point &           seed,
            const SurfaceGeometry & seedGeometry,
            const Point &           t0,
            double                  sign,
            unsigned int            line,
            LineSelfApproach &      self) const
  {
    Engine::Half    half;
    Point           p = seed;
    SurfaceGeometry g = seedGeometry;
    Point           t = t0;
    double          arc = 0.0;
    for (unsigned int step = 0;; ++step)
    {
      if (step >= m_P.MaximumStepsPerHalf)
      {
        half.Stop = StreamlineStopReason::MaximumSteps;
        break;
      }
      const double         L = m_Tracer.StepLength(CurvatureLineTracer::TracedCurvature(m_Family, g));
      StreamlineStopReason reason = StreamlineStopReason::None;
      Point                q;
      if (!Integrate(p, t, L, q, reason))
      {
        half.Stop = reason;
        break;
      }
      if (!m_Evaluator.IsInside(q))
      {
        half.Stop = StreamlineStopReason::LeftImage;
        break;
      }
      const auto projected = m_Evaluator.Project(q, m_P.IsoValue, m_P.ProjectionStep, m_P.ProjectionSearch);
      if (!projected.Success)
      {
        half.Stop = projected.Status == GeometryStatus::Outside ? StreamlineStopReason::LeftImage
                    : projected.Status == GeometryStatus::Flat  ? StreamlineStopReason::Flat
                                                                : StreamlineStopReason::ProjectionFailed;
        break;
      }
      q = projected.Point;
      if (!InPatch(q))
      {
        half.Stop = StreamlineStopReason::LeftPatch;
        break;
      }
      const Point  chord = Sub(q, p);
      const double length = Norm(chord);
      if (length > 3.0 * L)
      {
        // The projection jumped to another sheet of the surface.
        half.Stop = StreamlineStopReason::ProjectionFailed;
        break;
      }
      if (!(Dot(chord, t) > 0.25 * L))
      {
        half.Stop = StreamlineStopReason::Stalled;
        break;
      }
      const SurfaceGeometry gq = m_Evaluator.Evaluate(q);
      if (!m_Tracer.HasDirections(gq))
      {
        half.Stop = ReasonFromStatus(gq.Status == GeometryStatus::Valid ? GeometryStatus::Umbilic : gq.Status);
        break;
      }
      const double arcQ = arc + sign * length;
      half.Stop = engine.AcceptStep(p, q, ValidationDistance(gq), line, arcQ, self);
      if (half.Stop != StreamlineStopReason::None)
      {
        break;
      }
      const Point tq = Direction(gq, { { chord[0] / length, chord[1] / length, chord[2] / length } });
      half.Points.push_back(MakePoint(q, gq));
      engine.AddPoint(q, line, arcQ);
      QueueSeeds(engine, q, tq, gq);
      p = q;
      g = gq;
      t = tq;
      arc = arcQ;
    }
    return half;
  }

private:
  bool
  InPatch(const Point & p) const
  {
    return !m_P.UsePatch || Norm(Sub(p, m_P.PatchCenter)) <= m_P.PatchRadius;
  }

  /** Fallback candidates on the engine's rings about an initial seed, in the plane normal to the gradient there;
   * each ring point is searched for at most about its ring radius off the surface. */
  void
  QueueRings(Engine & engine, const Point & seed) const
  {
    SurfaceDerivatives d;
    if (!m_Evaluator.Derivatives(seed, d) || !(d.Gradient.GetNorm() > 0.0))
    {
      return;
    }
    Point        n = ToPoint(d.Gradient);
    const double gn = Norm(n);
    n = { { n[0] / gn, n[1] / gn, n[2] / gn } };
    // Any unit vector orthogonal to n, then the second one.
    const Point  helper = std::abs(n[0]) < 0.9 ? Point{ { 1.0, 0.0, 0.0 } } : Point{ { 0.0, 1.0, 0.0 } };
    Point        u = Cross(n, helper);
    const double un = Norm(u);
    u = { { u[0] / un, u[1] / un, u[2] / un } };
    const Point  v = Cross(n, u);
    const double step = m_P.MaximumSpacing;
    engine.ForEachRingPoint([&](unsigned int ring, double a) {
      const Point  offset = { { std::cos(a) * u[0] + std::sin(a) * v[0],
                                std::cos(a) * u[1] + std::sin(a) * v[1],
                                std::cos(a) * u[2] + std::sin(a) * v[2] } };
      const double search = std::min(m_P.InitialSeedSearch, std::max(m_P.ProjectionSearch, ring * step));
      engine.QueueFallback({ AddScaled(seed, offset, ring * step), search, true, true, 0.0 });
    });
  }

  /** The family's direction at a geometry, oriented to agree with `previous`. */
  Point
  Direction(const SurfaceGeometry & g, const Point & previous) const
  {
    Point e = ToPoint(m_Family == StreamlineFamily::Maximum ? g.E1 : g.E2);
    if (Dot(e, previous) < 0.0)
    {
      e = { { -e[0], -e[1], -e[2] } };
    }
    return e;
  }

  /** Direction at an intermediate (Runge-Kutta) point; false with a reason when there is none. */
  bool
  StageDirection(const Point & p, const Point & previous, Point & out, StreamlineStopReason & reason) const
  {
    const SurfaceGeometry g = m_Evaluator.Evaluate(p);
    if (!m_Tracer.HasDirections(g))
    {
      reason = ReasonFromStatus(g.Status == GeometryStatus::Valid ? GeometryStatus::Umbilic : g.Status);
      return false;
    }
    out = Direction(g, previous);
    return true;
  }

  /** One unprojected step of length L from p along t (the oriented direction at p). */
  bool
  Integrate(const Point & p, const Point & t, double L, Point & out, StreamlineStopReason & reason) const
  {
    switch (m_P.Integrator)
    {
      case IntegratorType::Euler:
        out = AddScaled(p, t, L);
        return true;
      case IntegratorType::RungeKutta2: {
        Point k2;
        if (!StageDirection(AddScaled(p, t, 0.5 * L), t, k2, reason))
        {
          return false;
        }
        out = AddScaled(p, k2, L);
        return true;
      }
      case IntegratorType::RungeKutta4: {
        Point k2, k3, k4;
        if (!StageDirection(AddScaled(p, t, 0.5 * L), t, k2, reason) ||
            !StageDirection(AddScaled(p, k2, 0.5 * L), t, k3, reason) ||
            !StageDirection(AddScaled(p, k3, L), t, k4, reason))
        {
          return false;
        }
        Point sum;
        for (unsigned int a = 0; a < 3; ++a)
        {
          sum[a] = (t[a] + 2.0 * k2[a] + 2.0 * k3[a] + k4[a]) / 6.0;
        }
        out = AddScaled(p, sum, L);
        return true;
      }
    }
    return false;
  }

  const CurvatureLineTracer &           m_Tracer;
  const IsoSurfaceEvaluator &           m_Evaluator;
  const CurvatureLineTracerParameters & m_P;
  StreamlineFamily                      m_Family;
  bool                                  m_InitialProjected{ false };
};
} // namespace

CurvatureLineTracer::FamilyResult
CurvatureLineTracer::TraceFamily(StreamlineFamily               family,
                                 const std::vector<PointType> & initialSeeds,
                                 const SeedObserver &           observer) const
{
  ImplicitSurface surface(*this, m_Evaluator, family);
  return surface.Run(initialSeeds, observer);
}

std::vector<std::vector<CurvatureLineTracer::FamilyResult>>
TracePatches(const IsoSurfaceEvaluator &                         evaluator,
             const CurvatureLineTracerParameters &               parameters,
             const std::vector<CurvatureLineTracer::PointType> & centres,
             double                                              radius,
             const std::vector<StreamlineFamily> &               families,
             MultiThreaderBase *                                 threader)
{
  std::vector<CurvatureLineTracer> tracers;
  tracers.reserve(centres.size());
  for (const auto & c : centres)
  {
    CurvatureLineTracerParameters p = parameters;
    p.UsePatch = true;
    p.PatchCenter = c;
    p.PatchRadius = radius;
    p.InitialSeedSearch = radius;
    tracers.emplace_back(evaluator, p); // validates
  }
  std::vector<std::vector<CurvatureLineTracer::FamilyResult>> results(
    centres.size(), std::vector<CurvatureLineTracer::FamilyResult>(families.size()));
  MultiThreaderBase::Pointer own;
  if (threader == nullptr)
  {
    own = MultiThreaderBase::New();
    threader = own.GetPointer();
  }
  const std::size_t n = centres.size() * families.size();
  threader->ParallelizeArray(
    0,
    n,
    [&](SizeValueType item) {
      const std::size_t patch = item / families.size();
      const std::size_t family = item % families.size();
      results[patch][family] = tracers[patch].TraceFamily(families[family], { centres[patch] });
    },
    nullptr);
  return results;
}

} // end namespace Tracing
} // end namespace LinesOfCurvature
} // end namespace itk
