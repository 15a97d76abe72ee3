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
#include "itkTriangleSurfaceMesh.h"
#include "itkMacro.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace itk {
namespace LinesOfCurvature {
inline namespace MeshCurvature {

std::ostream &
operator<<(std::ostream & os, const MeshTopologyReport & r)
{
  os << r.BoundaryEdges << " boundary edges, " << r.NonManifoldEdges << " non-manifold edges, " << r.DegenerateTriangles
     << " degenerate triangles, " << r.InconsistentEdges << " inconsistently oriented edges, " << r.UnusedVertices
     << " unused vertices";
  return os;
}

TriangleSurfaceMesh::TriangleSurfaceMesh(std::vector<PointType>    vertices,
                                         std::vector<TriangleType> triangles,
                                         double                    degenerateArea)
    : m_Vertices(std::move(vertices))
    , m_Triangles(std::move(triangles))
    , m_DegenerateArea(degenerateArea)
{
  if (!(degenerateArea >= 0.0) || !std::isfinite(degenerateArea))
  {
    throw ExceptionObject(__FILE__, __LINE__, "degenerate-area bound must be finite and >= 0", "TriangleSurfaceMesh");
  }
  if (m_Vertices.size() >= std::numeric_limits<std::uint32_t>::max())
  {
    throw ExceptionObject(__FILE__, __LINE__, "mesh has too many vertices", "TriangleSurfaceMesh");
  }
  for (std::size_t v = 0; v < m_Vertices.size(); ++v)
  {
    for (double c : m_Vertices[v])
    {
      if (!std::isfinite(c))
      {
        std::ostringstream m;
        m << "mesh vertex " << v << " has a non-finite coordinate";
        throw ExceptionObject(__FILE__, __LINE__, m.str(), "TriangleSurfaceMesh");
      }
    }
  }
  for (std::size_t t = 0; t < m_Triangles.size(); ++t)
  {
    for (std::uint32_t c : m_Triangles[t])
    {
      if (c >= m_Vertices.size())
      {
        std::ostringstream m;
        m << "mesh triangle " << t << " names vertex " << c << " but the mesh has " << m_Vertices.size() << " vertices";
        throw ExceptionObject(__FILE__, __LINE__, m.str(), "TriangleSurfaceMesh");
      }
    }
  }
  BuildTopology();
}

TriangleSurfaceMesh::PointType
TriangleSurfaceMesh::GetTriangleCentroid(std::size_t t) const
{
  const auto & tri = m_Triangles[t];
  PointType    c{ { 0.0, 0.0, 0.0 } };
  for (unsigned int i = 0; i < 3; ++i)
  {
    for (unsigned int a = 0; a < 3; ++a)
    {
      c[a] += m_Vertices[tri[i]][a] / 3.0;
    }
  }
  return c;
}

void
TriangleSurfaceMesh::FlipOrientation()
{
  for (auto & t : m_Triangles)
  {
    std::swap(t[1], t[2]);
  }
  BuildTopology();
}

void
TriangleSurfaceMesh::BuildTopology()
{
  const std::size_t nt = m_Triangles.size();
  const std::size_t nv = m_Vertices.size();
  m_Report = {};
  m_Neighbors.assign(nt, { { NoNeighbor, NoNeighbor, NoNeighbor } });
  m_EdgeFlags.assign(nt, 0);
  m_Normal.assign(nt, { { 0.0, 0.0, 0.0 } });
  m_Area.assign(nt, 0.0);

  // Normals and areas.
  for (std::size_t t = 0; t < nt; ++t)
  {
    const auto & tri = m_Triangles[t];
    const auto & a = m_Vertices[tri[0]];
    const auto & b = m_Vertices[tri[1]];
    const auto & c = m_Vertices[tri[2]];
    const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
    const double w[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
    const double n[3] = { u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0] };
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    const bool   repeated = tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2];
    m_Area[t] = repeated ? 0.0 : 0.5 * len;
    if (m_Area[t] > m_DegenerateArea)
    {
      m_Normal[t] = { { n[0] / len, n[1] / len, n[2] / len } };
    }
    else
    {
      ++m_Report.DegenerateTriangles;
    }
  }

  // Edges: (low, high, triangle, edge) sorted, so that the result does not depend on hashing.
  struct EdgeRecord
  {
    std::uint32_t Low, High, Triangle;
    std::uint8_t  Edge;
    bool          Forward; ///< the triangle runs low -> high
  };
  std::vector<EdgeRecord> edges;
  edges.reserve(3 * nt);
  for (std::size_t t = 0; t < nt; ++t)
  {
    const auto & tri = m_Triangles[t];
    for (unsigned int e = 0; e < 3; ++e)
    {
      const std::uint32_t p = tri[e], q = tri[(e + 1) % 3];
      if (p == q)
      {
        continue;
      }
      edges.push_back(
        { std::min(p, q), std::max(p, q), static_cast<std::uint32_t>(t), static_cast<std::uint8_t>(e), p < q });
    }
  }
  std::sort(edges.begin(), edges.end(), [](const EdgeRecord & x, const EdgeRecord & y) {
    return x.Low != y.Low ? x.Low < y.Low : x.High != y.High ? x.High < y.High : x.Triangle < y.Triangle;
  });
  double                                  lengthSum = 0.0;
  std::size_t                             uniqueEdges = 0;
  std::vector<std::vector<std::uint32_t>> neighbours(nv);
  for (std::size_t i = 0; i < edges.size();)
  {
    std::size_t j = i;
    while (j < edges.size() && edges[j].Low == edges[i].Low && edges[j].High == edges[i].High)
    {
      ++j;
    }
    const std::size_t count = j - i;
    const auto &      p = m_Vertices[edges[i].Low];
    const auto &      q = m_Vertices[edges[i].High];
    lengthSum +=
      std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
    ++uniqueEdges;
    neighbours[edges[i].Low].push_back(edges[i].High);
    neighbours[edges[i].High].push_back(edges[i].Low);
    if (count == 1)
    {
      ++m_Report.BoundaryEdges;
    }
    else if (count == 2)
    {
      const EdgeRecord & x = edges[i];
      const EdgeRecord & y = edges[i + 1];
      if (x.Forward == y.Forward)
      {
        ++m_Report.InconsistentEdges;
      }
      m_Neighbors[x.Triangle][x.Edge] = y.Triangle;
      m_Neighbors[y.Triangle][y.Edge] = x.Triangle;
    }
    else
    {
      ++m_Report.NonManifoldEdges;
      for (std::size_t k = i; k < j; ++k)
      {
        m_EdgeFlags[edges[k].Triangle] |= static_cast<std::uint8_t>(1u << edges[k].Edge);
      }
    }
    i = j;
  }
  m_MeanEdgeLength = uniqueEdges > 0 ? lengthSum / static_cast<double>(uniqueEdges) : 0.0;

  // Vertex -> triangles and vertex -> vertices, compressed rows.
  std::vector<std::uint32_t> count(nv + 1, 0);
  for (const auto & tri : m_Triangles)
  {
    for (unsigned int i = 0; i < 3; ++i)
    {
      if (i == 0 || tri[i] != tri[0]) // a repeated corner lists the triangle once per distinct vertex
      {
        if (i != 2 || tri[2] != tri[1])
        {
          ++count[tri[i] + 1];
        }
      }
    }
  }
  for (std::size_t v = 0; v < nv; ++v)
  {
    m_Report.UnusedVertices += count[v + 1] == 0 ? 1 : 0;
    count[v + 1] += count[v];
  }
  m_VertexTriangleOffsets = count;
  m_VertexTriangles.assign(count[nv], 0);
  std::vector<std::uint32_t> fill(count.begin(), count.end() - 1);
  for (std::size_t t = 0; t < nt; ++t)
  {
    const auto & tri = m_Triangles[t];
    for (unsigned int i = 0; i < 3; ++i)
    {
      if (i == 0 || tri[i] != tri[0])
      {
        if (i != 2 || tri[2] != tri[1])
        {
          m_VertexTriangles[fill[tri[i]]++] = static_cast<std::uint32_t>(t);
        }
      }
    }
  }
  m_VertexNeighborOffsets.assign(nv + 1, 0);
  m_VertexNeighbors.clear();
  for (std::size_t v = 0; v < nv; ++v)
  {
    auto & list = neighbours[v];
    std::sort(list.begin(), list.end());
    m_VertexNeighbors.insert(m_VertexNeighbors.end(), list.begin(), list.end());
    m_VertexNeighborOffsets[v + 1] = static_cast<std::uint32_t>(m_VertexNeighbors.size());
  }
}

} // end namespace MeshCurvature
} // end namespace LinesOfCurvature
} // end namespace itk
