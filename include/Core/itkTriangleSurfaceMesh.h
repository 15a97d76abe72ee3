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
#ifndef itkTriangleSurfaceMesh_h
#define itkTriangleSurfaceMesh_h

#include "LinesOfCurvatureExport.h"

#include <array>
#include <cstdint>
#include <ostream>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace MeshCurvature {

/** What is wrong (or merely open) about a triangle mesh's topology. */
struct MeshTopologyReport
{
  std::size_t BoundaryEdges{ 0 };       ///< edges of exactly one triangle: holes and the patch border
  std::size_t NonManifoldEdges{ 0 };    ///< edges shared by more than two triangles
  std::size_t DegenerateTriangles{ 0 }; ///< repeated corners or area below the degenerate-area bound
  std::size_t InconsistentEdges{ 0 };   ///< edges both of whose triangles run through them in the same sense
  std::size_t UnusedVertices{ 0 };      ///< vertices of no triangle
};

LinesOfCurvature_EXPORT std::ostream &
                        operator<<(std::ostream & os, const MeshTopologyReport & report);

/** \class TriangleSurfaceMesh
 * \brief The triangle mesh of the mesh path (paper §4.1): vertices in physical LPS mm, triangles as
 * vertex triples, and the adjacency the curvature estimator and the tracer walk on.
 *
 * Plain C++ (no VTK, no ITK pipeline); built once, then read-only and safe to share between threads.
 *
 * Orientation: a triangle (a, b, c) has the normal (b - a) x (c - a) / |.|; the mesh path expects the
 * triangles oriented so that this normal points into the air (README, Conventions and decisions: N = -grad f / |grad
 * f|).
 *
 * Adjacency: edge i of triangle t joins its corners i and (i + 1) mod 3.  GetNeighbor(t, i) is the
 * other triangle on that edge, or NoNeighbor on a boundary edge (one triangle) and on a non-manifold
 * edge (more than two triangles; a walk over the surface cannot choose a side there).  Degenerate
 * triangles (a repeated corner, or area below `degenerateArea` mm^2) have a zero normal; they stay in
 * the mesh and are counted in the topology report, so a walk that reaches one can record the stop.
 *
 * \ingroup LinesOfCurvature */
class LinesOfCurvature_EXPORT TriangleSurfaceMesh
{
public:
  using PointType = std::array<double, 3>;
  using TriangleType = std::array<std::uint32_t, 3>;
  static constexpr std::int64_t NoNeighbor = -1;

  TriangleSurfaceMesh() = default;

  /** Takes the geometry and builds the adjacency.  Throws itk::ExceptionObject (one line) on a corner
   * index out of range or a non-finite vertex.  degenerateArea: mm^2, >= 0, default 1e-10. */
  TriangleSurfaceMesh(std::vector<PointType>    vertices,
                      std::vector<TriangleType> triangles,
                      double                    degenerateArea = 1e-10);

  std::size_t
  GetNumberOfVertices() const
  {
    return m_Vertices.size();
  }
  std::size_t
  GetNumberOfTriangles() const
  {
    return m_Triangles.size();
  }
  bool
  IsEmpty() const
  {
    return m_Triangles.empty();
  }
  const PointType &
  GetVertex(std::size_t v) const
  {
    return m_Vertices[v];
  }
  const TriangleType &
  GetTriangle(std::size_t t) const
  {
    return m_Triangles[t];
  }
  const std::vector<PointType> &
  GetVertices() const
  {
    return m_Vertices;
  }
  const std::vector<TriangleType> &
  GetTriangles() const
  {
    return m_Triangles;
  }

  /** The triangle across edge `edge` (0..2) of triangle t, or NoNeighbor. */
  std::int64_t
  GetNeighbor(std::size_t t, unsigned int edge) const
  {
    return m_Neighbors[t][edge];
  }
  /** True when edge `edge` of t is shared by more than two triangles. */
  bool
  IsNonManifoldEdge(std::size_t t, unsigned int edge) const
  {
    return (m_EdgeFlags[t] >> edge) & 1u;
  }
  bool
  IsDegenerate(std::size_t t) const
  {
    return m_Area[t] <= m_DegenerateArea;
  }
  /** Unit normal (zero for a degenerate triangle). */
  const PointType &
  GetTriangleNormal(std::size_t t) const
  {
    return m_Normal[t];
  }
  /** Area in mm^2. */
  double
  GetTriangleArea(std::size_t t) const
  {
    return m_Area[t];
  }
  PointType
  GetTriangleCentroid(std::size_t t) const;

  /** The triangles having vertex v as a corner: [first, last). */
  std::pair<const std::uint32_t *, const std::uint32_t *>
  GetVertexTriangles(std::size_t v) const
  {
    const std::uint32_t * base = m_VertexTriangles.data();
    return { base + m_VertexTriangleOffsets[v], base + m_VertexTriangleOffsets[v + 1] };
  }
  /** The vertices joined to v by an edge: [first, last), ascending. */
  std::pair<const std::uint32_t *, const std::uint32_t *>
  GetVertexNeighbors(std::size_t v) const
  {
    const std::uint32_t * base = m_VertexNeighbors.data();
    return { base + m_VertexNeighborOffsets[v], base + m_VertexNeighborOffsets[v + 1] };
  }

  const MeshTopologyReport &
  GetTopologyReport() const
  {
    return m_Report;
  }

  /** Mean edge length (mm); 0 for an empty mesh. */
  double
  GetMeanEdgeLength() const
  {
    return m_MeanEdgeLength;
  }

  /** Reverses every triangle (and so every normal); the adjacency is rebuilt. */
  void
  FlipOrientation();

private:
  void
  BuildTopology();

  std::vector<PointType>                   m_Vertices;
  std::vector<TriangleType>                m_Triangles;
  double                                   m_DegenerateArea{ 1e-10 };
  std::vector<std::array<std::int64_t, 3>> m_Neighbors;
  std::vector<std::uint8_t>                m_EdgeFlags;
  std::vector<PointType>                   m_Normal;
  std::vector<double>                      m_Area;
  std::vector<std::uint32_t>               m_VertexTriangleOffsets{ 0 };
  std::vector<std::uint32_t>               m_VertexTriangles;
  std::vector<std::uint32_t>               m_VertexNeighborOffsets{ 0 };
  std::vector<std::uint32_t>               m_VertexNeighbors;
  MeshTopologyReport                       m_Report;
  double                                   m_MeanEdgeLength{ 0.0 };
};

} // end namespace MeshCurvature
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
