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
#ifndef itkMeshCurvatureLineTracer_h
#define itkMeshCurvatureLineTracer_h

#include "LinesOfCurvatureExport.h"
#include "itkCurvatureLineTracer.h"
#include "itkStreamlineSet.h"
#include "itkSurfaceCurvatureMath.h"
#include "itkTriangleSurfaceMesh.h"

#include <array>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Tracing {

/** Where a line's ends met the mesh itself (counted besides the StreamlineStopReason they are recorded as). */
struct MeshStopCounts
{
  unsigned int BoundaryEdges{ 0 };       ///< a boundary edge (hole or mesh border) inside the patch: ProjectionFailed
  unsigned int NonManifoldEdges{ 0 };    ///< an edge of more than two triangles: ProjectionFailed
  unsigned int DegenerateTriangles{ 0 }; ///< a zero-area triangle or a vertex without estimate: Flat
};

/** A point of the mesh: a triangle and barycentric coordinates in it. */
struct MeshLocation
{
  std::int64_t          Triangle{ -1 };
  std::array<double, 3> Barycentric{ { 1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0 } };
};

/** \class MeshCurvatureLineTracer
 * \brief Lines of curvature on a triangle mesh (paper §4.1) with the seeding and stopping rules of the
 * iso-surface tracer (§4.2.2-4.2.3); the output is the same Streamline type, so the feature calculation
 * (§5) runs unchanged on it.
 *
 * Input: the mesh (normals into the air), a curvature estimate per vertex (e.g.
 * ComputeNormalVectorVotingCurvature), and CurvatureLineTracerParameters.  Used fields: EpsilonL,
 * MaximumStep, Epsilon1, MaximumSpacing, Seeding, EvenSpacing, UsePatch, PatchCenter, PatchRadius,
 * InitialSeedSearch, UmbilicTolerance, SeparationTolerance, Termination, RetraceDistance, ClosureDistance,
 * ClosureArcLength, MaximumStepsPerHalf, MaximumStreamlines.
 * IsoValue, Integrator, ProjectionStep and ProjectionSearch have no meaning on a mesh (the surface is
 * explicit; the integration is first order, as in the paper's comparison §4.3) and are ignored.
 *
 * Directions inside a triangle: the family's direction (e1 for Maximum, e2 for Minimum) at its three
 * corners, each first flipped to agree with the previous step's direction (line fields carry no sign),
 * blended with the barycentric weights and projected onto the triangle's plane.  k1 and k2 are blended the
 * same way; the normal of a point is the blended vertex normal.
 *
 * A step of length L = StepFormulas::StepLength(k, epsL, Lmax) (k the normal curvature along the traced
 * direction: k1 along e1, k2 along e2) moves straight inside the current triangle.  The crossing with the triangle's
 * edges is found in the triangle's own 2-D frame (corner 0 at the origin, edge 0-1 along the x axis): the point's and
 * the direction's barycentric coordinates follow from the 2-D coordinates, and the first coordinate to reach zero names
 * the edge.  If the step ends before an edge it ends there; otherwise it ends at the crossing, which becomes a
 * streamline point, and the next step starts in the triangle on the other side of the edge with a new direction (so
 * every edge crossing adds a point, §4.1).  Points are kept as (triangle, barycentric) and lie exactly on the mesh.
 *
 * Stops (StreamlineStopReason): LeftPatch, TooClose (closer than (1 - SeparationTolerance) d_v to another
 * line of the family), the line's own earlier points as the TerminationRule says (LineSelfApproach, the same
 * rule as on the iso-surface: Retraced under Paper, Closed under Closure), MaximumSteps, Umbilic (blended
 * |k1 - k2| <= UmbilicTolerance max|k|, or no usable corner direction), Flat (a degenerate triangle, or a corner
 * without an estimate), ProjectionFailed (a boundary or non-manifold edge: the walk cannot continue on the
 * surface; counted in MeshStopCounts too), Stalled (the new direction turns back across the edge just crossed,
 * or more than 16 zero-length crossings at a vertex).  Closed, ClosureGap, Loop and Length are set as on the
 * iso-surface (LineSelfApproach::Finish).
 *
 * Seeding (§4.2.3 on the mesh): the initial seeds are moved to the closest point of the mesh (at most
 * InitialSeedSearch away).  At every line point two candidate seeds are placed at d_s on either side, by
 * walking d_s over the mesh along +-(N x T) (the mesh analogue of placing them in the tangent plane and
 * projecting back); candidates are taken first in, first out and kept when they lie in the patch, are not
 * degenerate and are at least (1 - SeparationTolerance) d_v from every line of the family.  As in the
 * iso-surface tracer, fallback candidates on rings of radius MaximumSpacing, 2 MaximumSpacing, ... (up to
 * 8 MaximumSpacing or the patch radius) around the first initial seed are used when the queue runs empty.
 *
 * Every loop is bounded (steps per half, crossings per walk, streamlines per family, two candidates per
 * point).  The tracer is read-only after construction: several families may be traced concurrently; each
 * call is sequential and deterministic. */
class LinesOfCurvature_EXPORT MeshCurvatureLineTracer
{
public:
  using PointType = std::array<double, 3>;

  struct FamilyResult
  {
    std::vector<Streamline> Streamlines;
    StreamlineFamilySummary Summary;
    MeshStopCounts          MeshStops;
  };

  /** The mesh and the estimates must outlive the tracer.  Throws (one line) on bad parameters or when the
   * number of estimates differs from the number of vertices. */
  MeshCurvatureLineTracer(const TriangleSurfaceMesh &           mesh,
                          const std::vector<SurfaceGeometry> &  vertexCurvature,
                          const CurvatureLineTracerParameters & parameters);

  const CurvatureLineTracerParameters &
  GetParameters() const
  {
    return m_Parameters;
  }

  /** Traces one family seeded from the initial seeds (each moved to the closest mesh point first). */
  FamilyResult
  TraceFamily(StreamlineFamily family, const std::vector<PointType> & initialSeeds) const;

  /** The closest point of the mesh to `point` if it lies within maxDistance (mm); Triangle -1 otherwise. */
  MeshLocation
  Locate(const PointType & point, double maxDistance) const;

  /** The physical point of a location. */
  PointType
  Position(const MeshLocation & location) const;

private:
  const TriangleSurfaceMesh &          m_Mesh;
  const std::vector<SurfaceGeometry> & m_Curvature;
  CurvatureLineTracerParameters        m_Parameters;
};

} // end namespace Tracing
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
