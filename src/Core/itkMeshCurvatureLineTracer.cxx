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
#include "itkMeshCurvatureLineTracer.h"
#include "itkLineSelfApproach.h"
#include "itkStreamlineSeedingEngine.h"
#include "itkMacro.h"
#include "itk_eigen.h"
#include ITK_EIGEN(Dense)

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <sstream>
#include <unordered_map>

namespace itk {
namespace LinesOfCurvature {
inline namespace Tracing {

namespace {
using Vec3 = Eigen::Vector3d;
constexpr double Infinity = std::numeric_limits<double>::infinity();
/** Moves shorter than this (mm) across a triangle count as crossing an edge in place. */
constexpr double       TinyMove = 1e-6;
constexpr unsigned int MaximumZeroCrossings = 16;
/** Bound on the triangles one walk may cross (a seed placement walks at most a few mm). */
constexpr unsigned int MaximumCrossings = 100000;

Vec3
V(const std::array<double, 3> & p)
{
  return Vec3(p[0], p[1], p[2]);
}
Vec3
V(const Vector<double, 3> & p)
{
  return Vec3(p[0], p[1], p[2]);
}
std::array<double, 3>
A(const Vec3 & v)
{
  return { { v[0], v[1], v[2] } };
}

/** How a walk over the mesh ended. */
enum class WalkEnd
{
  Inside,      ///< the full length was walked
  Crossed,     ///< stopped at an edge crossing (only when asked to)
  Boundary,    ///< reached a boundary edge
  NonManifold, ///< reached an edge of more than two triangles
  Degenerate,  ///< entered a degenerate triangle
  Stalled      ///< the direction vanished on a triangle, or too many crossings in place
};

/** Walking straight over the mesh, triangle by triangle. */
class MeshWalker
{
public:
  explicit MeshWalker(const TriangleSurfaceMesh & mesh)
      : m_Mesh(mesh)
  {}

  Vec3
  Position(const MeshLocation & l) const
  {
    const auto & tri = m_Mesh.GetTriangle(static_cast<std::size_t>(l.Triangle));
    return l.Barycentric[0] * V(m_Mesh.GetVertex(tri[0])) + l.Barycentric[1] * V(m_Mesh.GetVertex(tri[1])) +
           l.Barycentric[2] * V(m_Mesh.GetVertex(tri[2]));
  }

  /** Rate of change of the barycentric coordinates per mm along d, from the triangle's 2-D frame: corner 0
   * at the origin, edge 0-1 along x, y in the plane (normal x x). */
  std::array<double, 3>
  BarycentricRate(std::size_t t, const Vec3 & d) const
  {
    const auto & tri = m_Mesh.GetTriangle(t);
    const Vec3   a = V(m_Mesh.GetVertex(tri[0]));
    const Vec3   ab = V(m_Mesh.GetVertex(tri[1])) - a;
    const Vec3   ac = V(m_Mesh.GetVertex(tri[2])) - a;
    const double bx = ab.norm();
    const Vec3   ex = ab / bx;
    const Vec3   ey = V(m_Mesh.GetTriangleNormal(t)).cross(ex);
    const double cx = ac.dot(ex), cy = ac.dot(ey);
    const double dx = d.dot(ex), dy = d.dot(ey);
    const double r1 = (dx * cy - dy * cx) / (bx * cy);
    const double r2 = dy / cy;
    return { { -r1 - r2, r1, r2 } };
  }

  /** Walks `length` mm from `l` along d (projected onto each triangle in turn).  With stopAtEdge the walk
   * ends at the first edge crossed (after a move of at least TinyMove).  On return l is the end point
   * and d the direction in its triangle's plane. */
  WalkEnd
  Walk(MeshLocation & l, Vec3 & d, double length, bool stopAtEdge) const
  {
    double       remaining = length;
    unsigned int inPlace = 0;
    for (unsigned int crossings = 0;; ++crossings)
    {
      if (crossings > MaximumCrossings)
      {
        return WalkEnd::Stalled;
      }
      const auto t = static_cast<std::size_t>(l.Triangle);
      if (m_Mesh.IsDegenerate(t))
      {
        return WalkEnd::Degenerate;
      }
      const Vec3 n = V(m_Mesh.GetTriangleNormal(t));
      d -= d.dot(n) * n;
      const double dn = d.norm();
      if (!(dn > 1e-12))
      {
        return WalkEnd::Stalled;
      }
      d /= dn;
      const auto rate = BarycentricRate(t, d);
      double     exit = Infinity;
      int        corner = -1;
      for (int j = 0; j < 3; ++j)
      {
        if (rate[j] < 0.0)
        {
          const double s = std::max(0.0, l.Barycentric[j]) / -rate[j];
          if (corner < 0 || s < exit || (s == exit && rate[j] < rate[corner]))
          {
            exit = s;
            corner = j;
          }
        }
      }
      if (exit >= remaining)
      {
        Advance(l, rate, remaining, -1);
        return WalkEnd::Inside;
      }
      Advance(l, rate, exit, corner);
      remaining -= exit;
      // The edge opposite `corner` joins corners corner + 1 and corner + 2: edge number corner + 1.
      const unsigned int edge = static_cast<unsigned int>(corner + 1) % 3;
      if (m_Mesh.IsNonManifoldEdge(t, edge))
      {
        return WalkEnd::NonManifold;
      }
      const std::int64_t next = m_Mesh.GetNeighbor(t, edge);
      if (next == TriangleSurfaceMesh::NoNeighbor)
      {
        return WalkEnd::Boundary;
      }
      const auto &       tri = m_Mesh.GetTriangle(t);
      const auto &       other = m_Mesh.GetTriangle(static_cast<std::size_t>(next));
      const unsigned int ia = edge, ib = (edge + 1) % 3;
      MeshLocation       moved;
      moved.Triangle = next;
      moved.Barycentric = { { 0.0, 0.0, 0.0 } };
      for (unsigned int i = 0; i < 3; ++i)
      {
        moved.Barycentric[i] = other[i] == tri[ia] ? l.Barycentric[ia] : other[i] == tri[ib] ? l.Barycentric[ib] : 0.0;
      }
      l = moved;
      if (exit >= TinyMove)
      {
        if (stopAtEdge)
        {
          return WalkEnd::Crossed;
        }
      }
      else if (++inPlace > MaximumZeroCrossings)
      {
        return WalkEnd::Stalled;
      }
    }
  }

private:
  static void
  Advance(MeshLocation & l, const std::array<double, 3> & rate, double s, int zeroCorner)
  {
    double sum = 0.0;
    for (int j = 0; j < 3; ++j)
    {
      l.Barycentric[j] = j == zeroCorner ? 0.0 : std::max(0.0, l.Barycentric[j] + s * rate[j]);
      sum += l.Barycentric[j];
    }
    for (double & b : l.Barycentric)
    {
      b /= sum;
    }
  }

  const TriangleSurfaceMesh & m_Mesh;
};

/** Closest point of triangle (a, b, c) to p, as barycentric coordinates (Ericson's region tests). */
std::array<double, 3>
ClosestBarycentric(const Vec3 & p, const Vec3 & a, const Vec3 & b, const Vec3 & c)
{
  const Vec3   ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0)
  {
    return { { 1.0, 0.0, 0.0 } };
  }
  const Vec3   bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3)
  {
    return { { 0.0, 1.0, 0.0 } };
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
  {
    const double v = d1 / (d1 - d3);
    return { { 1.0 - v, v, 0.0 } };
  }
  const Vec3   cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6)
  {
    return { { 0.0, 0.0, 1.0 } };
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
  {
    const double w = d2 / (d2 - d6);
    return { { 1.0 - w, 0.0, w } };
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
  {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return { { 0.0, 1.0 - w, w } };
  }
  const double denominator = 1.0 / (va + vb + vc);
  const double v = vb * denominator, w = vc * denominator;
  return { { 1.0 - v - w, v, w } };
}

/** Blended geometry at a mesh point. */
struct PointSample
{
  double               K1{ 0.0 };
  double               K2{ 0.0 };
  Vec3                 Normal{ Vec3::Zero() };
  Vec3                 Direction{ Vec3::Zero() };
  StreamlineStopReason Failure{ StreamlineStopReason::None };
};

/** A triangle mesh as StreamlineSeedingEngine sees it: candidates are located points of the mesh; lines walk
 * over its triangles along the family's direction blended from the vertices' NVV estimates (§4.1). */
class MeshSurface
{
public:
  using Place = MeshLocation;
  using Sample = PointSample;
  using Engine = StreamlineSeedingEngine<MeshSurface>;

  MeshSurface(const TriangleSurfaceMesh &           mesh,
              const std::vector<SurfaceGeometry> &  curvature,
              const CurvatureLineTracerParameters & p,
              StreamlineFamily                      family)
      : m_Mesh(mesh)
      , m_Curvature(curvature)
      , m_P(p)
      , m_Family(family)
      , m_Walker(mesh)
  {}

  MeshCurvatureLineTracer::FamilyResult
  Run(const std::vector<MeshLocation> & seeds, bool anySeedGiven)
  {
    MeshCurvatureLineTracer::FamilyResult result;
    m_MeshStops = &result.MeshStops;
    Engine                         engine(*this, m_P, m_Family);
    std::vector<Engine::Candidate> initial;
    for (const auto & s : seeds)
    {
      initial.push_back({ s, 0.0, true, false, 0.0 });
    }
    result.Streamlines = engine.Run(initial, result.Summary);
    m_MeshStops = nullptr;
    if (result.Streamlines.empty())
    {
      if (m_Mesh.IsEmpty())
      {
        result.Summary.EmptyReason = "no surface: the mesh of the patch is empty";
      }
      else
      {
        std::ostringstream notReached;
        if (seeds.empty())
        {
          notReached << "no mesh surface within " << m_P.InitialSeedSearch << " mm of the seed";
        }
        result.Summary.EmptyReason = engine.EmptyReason(anySeedGiven, notReached.str());
      }
    }
    return result;
  }

  Engine::Prepared
  Prepare(Engine & engine, const Engine::Candidate & c)
  {
    Engine::Prepared out;
    if (c.Initial && !m_RingsQueued)
    {
      QueueRings(engine, c.Where);
      m_RingsQueued = true;
    }
    if (!InPatch(m_Walker.Position(c.Where)))
    {
      return out;
    }
    const PointSample g = SampleAt(c.Where, Vec3::Zero());
    if (g.Failure != StreamlineStopReason::None)
    {
      out.Result = Engine::Prepared::Outcome::Degenerate;
      out.Degeneracy = g.Failure;
      return out;
    }
    out.Result = Engine::Prepared::Outcome::Ready;
    out.Start = c.Where;
    out.Geometry = g;
    return out;
  }

  Engine::Point
  Position(const MeshLocation & l) const
  {
    return A(m_Walker.Position(l));
  }
  Engine::Point
  SeedDirection(const PointSample & g) const
  {
    return A(g.Direction);
  }
  double
  ValidationDistance(const PointSample & g) const
  {
    return Validation(Controlling(g));
  }
  StreamlinePoint
  MakePoint(const MeshLocation & l, const PointSample & g) const
  {
    return MakePointAt(m_Walker.Position(l), g);
  }

  /** Two candidates d_s away on either side of the line, walked over the mesh along +-(N x T). */
  void
  QueueSeeds(Engine & engine, const MeshLocation & l, const Engine::Point & direction, const PointSample & g) const
  {
    const double k = Controlling(g);
    const double ds = Spacing(k);
    const double dv = Validation(k);
    const Vec3   side = V(m_Mesh.GetTriangleNormal(static_cast<std::size_t>(l.Triangle))).cross(V(direction));
    for (const double sign : { 1.0, -1.0 })
    {
      MeshLocation to = l;
      Vec3         d = sign * side;
      if (m_Walker.Walk(to, d, ds, false) == WalkEnd::Inside)
      {
        engine.QueueCandidate({ to, 0.0, false, false, dv });
      }
    }
  }

  Engine::Half
  TraceHalf(Engine &              engine,
            const MeshLocation &  start,
            const PointSample &   startSample,
            const Engine::Point & t0,
            double                sign,
            unsigned int          line,
            LineSelfApproach &    self) const
  {
    Engine::Half     half;
    MeshStopCounts & meshStops = *m_MeshStops;
    MeshLocation     l = start;
    Vec3             p = m_Walker.Position(start);
    Vec3             t = V(t0);
    double           k = Traced(startSample);
    double           arc = 0.0;
    for (unsigned int step = 0;; ++step)
    {
      if (step >= m_P.MaximumStepsPerHalf)
      {
        half.Stop = StreamlineStopReason::MaximumSteps;
        break;
      }
      MeshLocation  next = l;
      Vec3          d = t;
      const WalkEnd end = m_Walker.Walk(next, d, StepFormulas::StepLength(k, m_P.EpsilonL, m_P.MaximumStep), true);
      if (end == WalkEnd::Boundary || end == WalkEnd::NonManifold)
      {
        if (!InPatch(m_Walker.Position(next)))
        {
          half.Stop = StreamlineStopReason::LeftPatch;
        }
        else
        {
          half.Stop = StreamlineStopReason::ProjectionFailed;
          ++(end == WalkEnd::Boundary ? meshStops.BoundaryEdges : meshStops.NonManifoldEdges);
        }
        break;
      }
      if (end == WalkEnd::Degenerate || end == WalkEnd::Stalled)
      {
        half.Stop = end == WalkEnd::Degenerate ? StreamlineStopReason::Flat : StreamlineStopReason::Stalled;
        meshStops.DegenerateTriangles += end == WalkEnd::Degenerate ? 1 : 0;
        break;
      }
      const Vec3 q = m_Walker.Position(next);
      if (!InPatch(q))
      {
        half.Stop = StreamlineStopReason::LeftPatch;
        break;
      }
      const Vec3   chord = q - p;
      const double length = chord.norm();
      if (!(chord.dot(t) > 0.0))
      {
        half.Stop = StreamlineStopReason::Stalled;
        break;
      }
      const PointSample g = SampleAt(next, chord / length);
      if (g.Failure != StreamlineStopReason::None)
      {
        half.Stop = g.Failure;
        meshStops.DegenerateTriangles += g.Failure == StreamlineStopReason::Flat ? 1 : 0;
        break;
      }
      const double arcQ = arc + sign * length;
      half.Stop = engine.AcceptStep(A(p), A(q), ValidationDistance(g), line, arcQ, self);
      if (half.Stop != StreamlineStopReason::None)
      {
        break;
      }
      half.Points.push_back(MakePointAt(q, g));
      engine.AddPoint(A(q), line, arcQ);
      QueueSeeds(engine, next, A(g.Direction), g);
      l = next;
      p = q;
      t = g.Direction;
      k = Traced(g);
      arc = arcQ;
    }
    return half;
  }

private:
  /** The curvature across the line (spacing, §4.2.3) and along it (step length, Fig. 5). */
  double
  Controlling(const PointSample & g) const
  {
    return m_Family == StreamlineFamily::Maximum ? g.K2 : g.K1;
  }
  double
  Traced(const PointSample & g) const
  {
    return m_Family == StreamlineFamily::Maximum ? g.K1 : g.K2;
  }
  double
  Validation(double k) const
  {
    return m_P.Seeding == SeedingMode::EvenlySpaced
             ? m_P.EvenSpacing
             : StepFormulas::ValidationDistance(k, m_P.Epsilon1, m_P.MaximumSpacing);
  }
  double
  Spacing(double k) const
  {
    return m_P.Seeding == SeedingMode::EvenlySpaced ? m_P.EvenSpacing
                                                    : StepFormulas::SeedSpacing(k, m_P.Epsilon1, m_P.MaximumSpacing);
  }
  bool
  InPatch(const Vec3 & p) const
  {
    return !m_P.UsePatch || (p - V(m_P.PatchCenter)).norm() <= m_P.PatchRadius;
  }
  /** k1, k2, normal and the family's direction (flipped per corner to agree with `reference`, or with the
   * first usable corner when reference is zero) blended at l. */
  PointSample
  SampleAt(const MeshLocation & l, const Vec3 & reference) const
  {
    PointSample  s;
    const auto   t = static_cast<std::size_t>(l.Triangle);
    const auto & tri = m_Mesh.GetTriangle(t);
    if (m_Mesh.IsDegenerate(t))
    {
      s.Failure = StreamlineStopReason::Flat;
      return s;
    }
    Vec3 ref = reference;
    for (unsigned int i = 0; i < 3; ++i)
    {
      const SurfaceGeometry & g = m_Curvature[tri[i]];
      if (g.Status == GeometryStatus::Flat || g.Status == GeometryStatus::Outside)
      {
        s.Failure = StreamlineStopReason::Flat;
        return s;
      }
      const double b = l.Barycentric[i];
      s.K1 += b * g.K1;
      s.K2 += b * g.K2;
      s.Normal += b * V(g.Normal);
      if (g.Status != GeometryStatus::Valid)
      {
        continue; // umbilic corner: no direction
      }
      Vec3 e = V(m_Family == StreamlineFamily::Maximum ? g.E1 : g.E2);
      if (!(ref.squaredNorm() > 0.0))
      {
        ref = e;
      }
      s.Direction += (e.dot(ref) < 0.0 ? -b : b) * e;
    }
    const double scale = std::max(std::abs(s.K1), std::abs(s.K2));
    const Vec3   n = V(m_Mesh.GetTriangleNormal(t));
    s.Direction -= s.Direction.dot(n) * n;
    if (!(std::abs(s.K1 - s.K2) > m_P.UmbilicTolerance * scale && scale > 0.0) || !(s.Direction.norm() > 1e-3))
    {
      s.Failure = StreamlineStopReason::Umbilic;
      return s;
    }
    s.Direction.normalize();
    s.Normal = s.Normal.norm() > 0.0 ? Vec3(s.Normal.normalized()) : n;
    return s;
  }

  StreamlinePoint
  MakePointAt(const Vec3 & p, const PointSample & g) const
  {
    StreamlinePoint s;
    s.Position = A(p);
    s.Normal = A(g.Normal);
    s.K1 = g.K1;
    s.K2 = g.K2;
    return s;
  }

  /** Fallback candidates on the engine's rings about the first initial seed, walked over the mesh. */
  void
  QueueRings(Engine & engine, const MeshLocation & l) const
  {
    const Vec3   n = V(m_Mesh.GetTriangleNormal(static_cast<std::size_t>(l.Triangle)));
    const Vec3   u = n.cross(std::abs(n[0]) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).normalized();
    const Vec3   w = n.cross(u);
    const double step = m_P.MaximumSpacing;
    engine.ForEachRingPoint([&](unsigned int ring, double a) {
      MeshLocation to = l;
      Vec3         d = std::cos(a) * u + std::sin(a) * w;
      if (m_Walker.Walk(to, d, ring * step, false) == WalkEnd::Inside)
      {
        engine.QueueFallback({ to, 0.0, false, false, 0.0 });
      }
    });
  }

  const TriangleSurfaceMesh &           m_Mesh;
  const std::vector<SurfaceGeometry> &  m_Curvature;
  const CurvatureLineTracerParameters & m_P;
  StreamlineFamily                      m_Family;
  MeshWalker                            m_Walker;
  MeshStopCounts *                      m_MeshStops{ nullptr }; ///< the running family's, while Run runs
  bool                                  m_RingsQueued{ false };
};
} // namespace

MeshCurvatureLineTracer::MeshCurvatureLineTracer(const TriangleSurfaceMesh &           mesh,
                                                 const std::vector<SurfaceGeometry> &  vertexCurvature,
                                                 const CurvatureLineTracerParameters & parameters)
    : m_Mesh(mesh)
    , m_Curvature(vertexCurvature)
    , m_Parameters(parameters)
{
  m_Parameters.Validate();
  if (vertexCurvature.size() != mesh.GetNumberOfVertices())
  {
    std::ostringstream m;
    m << "mesh tracer: " << vertexCurvature.size() << " curvature estimates for " << mesh.GetNumberOfVertices()
      << " vertices";
    throw ExceptionObject(__FILE__, __LINE__, m.str(), "MeshCurvatureLineTracer");
  }
}

MeshLocation
MeshCurvatureLineTracer::Locate(const PointType & point, double maxDistance) const
{
  MeshLocation best;
  double       bestDistance = maxDistance;
  const Vec3   p = V(point);
  for (std::size_t t = 0; t < m_Mesh.GetNumberOfTriangles(); ++t)
  {
    if (m_Mesh.IsDegenerate(t))
    {
      continue;
    }
    const auto & tri = m_Mesh.GetTriangle(t);
    const Vec3   a = V(m_Mesh.GetVertex(tri[0])), b = V(m_Mesh.GetVertex(tri[1])), c = V(m_Mesh.GetVertex(tri[2]));
    // Cheap rejection: farther than the current best from every corner's bounding sphere.
    const Vec3   centre = (a + b + c) / 3.0;
    const double reach = std::max({ (a - centre).norm(), (b - centre).norm(), (c - centre).norm() });
    if ((p - centre).norm() - reach > bestDistance)
    {
      continue;
    }
    const auto   w = ClosestBarycentric(p, a, b, c);
    const double d = (w[0] * a + w[1] * b + w[2] * c - p).norm();
    if (d <= bestDistance)
    {
      bestDistance = d;
      best.Triangle = static_cast<std::int64_t>(t);
      best.Barycentric = w;
    }
  }
  return best;
}

MeshCurvatureLineTracer::PointType
MeshCurvatureLineTracer::Position(const MeshLocation & location) const
{
  return A(MeshWalker(m_Mesh).Position(location));
}

MeshCurvatureLineTracer::FamilyResult
MeshCurvatureLineTracer::TraceFamily(StreamlineFamily family, const std::vector<PointType> & initialSeeds) const
{
  std::vector<MeshLocation> located;
  for (const auto & s : initialSeeds)
  {
    const MeshLocation l = Locate(s, m_Parameters.InitialSeedSearch);
    if (l.Triangle >= 0)
    {
      located.push_back(l);
    }
  }
  MeshSurface surface(m_Mesh, m_Curvature, m_Parameters, family);
  return surface.Run(located, !initialSeeds.empty());
}

} // end namespace Tracing
} // end namespace LinesOfCurvature
} // end namespace itk
