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
#include "itkNormalVectorVotingCurvature.h"
#include "itkMacro.h"
#include "itk_eigen.h"
#include ITK_EIGEN(Dense)

#include <algorithm>
#include <cmath>
#include <queue>
#include <sstream>
#include <limits>

namespace itk {
namespace LinesOfCurvature {
inline namespace MeshCurvature {

void
NormalVectorVotingParameters::Validate() const
{
  const auto fail = [](const std::string & m) {
    throw ExceptionObject(__FILE__, __LINE__, m, "NormalVectorVotingParameters::Validate");
  };
  if (!std::isfinite(GeodesicRadius) || !(GeodesicRadius > 0.0))
  {
    std::ostringstream m;
    m << "NVV geodesic radius must be a finite number > 0 mm (got " << GeodesicRadius << ")";
    fail(m.str());
  }
  if (!std::isfinite(Sigma) || Sigma < 0.0)
  {
    std::ostringstream m;
    m << "NVV sigma must be finite and >= 0 mm (got " << Sigma << ")";
    fail(m.str());
  }
  if (MinimumVotes < 3)
  {
    fail("NVV MinimumVotes must be >= 3");
  }
  if (!(UmbilicTolerance >= 0.0 && UmbilicTolerance < 1.0))
  {
    fail("NVV UmbilicTolerance must lie in [0, 1)");
  }
}

namespace {
using Vec3 = Eigen::Vector3d;

Vec3
ToEigen(const TriangleSurfaceMesh::PointType & p)
{
  return Vec3(p[0], p[1], p[2]);
}

Vector<double, 3>
ToItk(const Vec3 & v)
{
  Vector<double, 3> out;
  out[0] = v[0];
  out[1] = v[1];
  out[2] = v[2];
  return out;
}

/** Per-work-unit scratch: geodesic distances of the current disc (a dense array over the mesh's vertices,
 * reset after each disc through the list of the vertices reached). */
class DiscSearch
{
public:
  explicit DiscSearch(const TriangleSurfaceMesh & mesh)
      : m_Mesh(mesh)
      , m_Distance(mesh.GetNumberOfVertices(), std::numeric_limits<double>::infinity())
  {}

  /** Dijkstra from v cut at radius; fills Order (reached vertices in order of distance, v first). */
  void
  Run(std::uint32_t v, double radius)
  {
    for (const std::uint32_t q : m_Touched)
    {
      m_Distance[q] = std::numeric_limits<double>::infinity();
    }
    m_Touched.clear();
    Order.clear();
    using Item = std::pair<double, std::uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
    m_Distance[v] = 0.0;
    m_Touched.push_back(v);
    heap.push({ 0.0, v });
    while (!heap.empty())
    {
      const Item top = heap.top();
      heap.pop();
      if (top.first > m_Distance[top.second])
      {
        continue; // stale entry
      }
      Order.push_back(top.second);
      const Vec3 p = ToEigen(m_Mesh.GetVertex(top.second));
      const auto range = m_Mesh.GetVertexNeighbors(top.second);
      for (const std::uint32_t * q = range.first; q != range.second; ++q)
      {
        const double d = top.first + (ToEigen(m_Mesh.GetVertex(*q)) - p).norm();
        if (d > radius || !(d < m_Distance[*q]))
        {
          continue;
        }
        if (m_Distance[*q] == std::numeric_limits<double>::infinity())
        {
          m_Touched.push_back(*q);
        }
        m_Distance[*q] = d;
        heap.push({ d, *q });
      }
    }
  }

  /** Geodesic distance of a reached vertex (infinity otherwise). */
  double
  Distance(std::uint32_t q) const
  {
    return m_Distance[q];
  }
  bool
  Reached(std::uint32_t q) const
  {
    return m_Distance[q] < std::numeric_limits<double>::infinity();
  }

  std::vector<std::uint32_t> Order;

private:
  const TriangleSurfaceMesh & m_Mesh;
  std::vector<double>         m_Distance;
  std::vector<std::uint32_t>  m_Touched;
};

SurfaceGeometry
EstimateAtVertex(const TriangleSurfaceMesh &          mesh,
                 const NormalVectorVotingParameters & p,
                 std::uint32_t                        v,
                 DiscSearch &                         disc,
                 std::vector<std::uint32_t> &         triangles)
{
  SurfaceGeometry g;
  g.Status = GeometryStatus::Flat;
  g.GradientMagnitude = 1.0;
  const double sigma = p.EffectiveSigma();
  const Vec3   x = ToEigen(mesh.GetVertex(v));

  // Orientation reference: area-weighted normals of the triangles at v.
  Vec3       reference = Vec3::Zero();
  const auto fan = mesh.GetVertexTriangles(v);
  for (const std::uint32_t * t = fan.first; t != fan.second; ++t)
  {
    reference += mesh.GetTriangleArea(*t) * ToEigen(mesh.GetTriangleNormal(*t));
  }
  if (!(reference.norm() > 0.0))
  {
    return g;
  }

  disc.Run(v, p.GeodesicRadius);

  // The disc's triangles: every corner reached.
  triangles.clear();
  for (const std::uint32_t q : disc.Order)
  {
    const auto range = mesh.GetVertexTriangles(q);
    for (const std::uint32_t * t = range.first; t != range.second; ++t)
    {
      const auto & tri = mesh.GetTriangle(*t);
      if (mesh.IsDegenerate(*t) || std::min({ tri[0], tri[1], tri[2] }) != q)
      {
        continue; // listed once: from its lowest corner
      }
      if (disc.Reached(tri[0]) && disc.Reached(tri[1]) && disc.Reached(tri[2]))
      {
        triangles.push_back(*t);
      }
    }
  }
  if (triangles.empty())
  {
    return g;
  }
  std::sort(triangles.begin(), triangles.end()); // a fixed summation order

  // 2. Normal voting.
  double largestArea = 0.0;
  for (const std::uint32_t t : triangles)
  {
    largestArea = std::max(largestArea, mesh.GetTriangleArea(t));
  }
  Eigen::Matrix3d votes = Eigen::Matrix3d::Zero();
  for (const std::uint32_t t : triangles)
  {
    const Vec3   n = ToEigen(mesh.GetTriangleNormal(t));
    const Vec3   c = ToEigen(mesh.GetTriangleCentroid(t));
    const Vec3   w = x - c;
    const double w2 = w.squaredNorm();
    const Vec3   vote = w2 > 0.0 ? Vec3(n - 2.0 * n.dot(w) / w2 * w) : n;
    const auto & tri = mesh.GetTriangle(t);
    double       s = 0.0;
    for (unsigned int i = 0; i < 3; ++i)
    {
      s += disc.Distance(tri[i]) / 3.0;
    }
    const double weight = mesh.GetTriangleArea(t) / largestArea * std::exp(-s / sigma);
    votes += weight * vote * vote.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> normalSolver(votes);
  Vec3                                           normal = normalSolver.eigenvectors().col(2);
  if (normal.dot(reference) < 0.0)
  {
    normal = -normal;
  }

  // 3. Curvature-tensor voting in the tangent frame (u, w): each triangle's normal changes from N by the
  // shape operator applied to its offset, n_t - N = S (c_t - x) + e, tangential parts; S (2 x 2 symmetric)
  // and the offset e (which absorbs an error of N) by weighted least squares.
  const Vec3                  helper = std::abs(normal[0]) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3                  u = normal.cross(helper).normalized();
  const Vec3                  w = normal.cross(u);
  Eigen::Matrix<double, 5, 5> normalMatrix = Eigen::Matrix<double, 5, 5>::Zero();
  Eigen::Matrix<double, 5, 1> rhs = Eigen::Matrix<double, 5, 1>::Zero();
  unsigned int                voters = 0;
  for (const std::uint32_t t : triangles)
  {
    const Vec3   dx = ToEigen(mesh.GetTriangleCentroid(t)) - x;
    const Vec3   dn = ToEigen(mesh.GetTriangleNormal(t)) - normal;
    const double xu = dx.dot(u), xw = dx.dot(w);
    const auto & tri = mesh.GetTriangle(t);
    double       s = 0.0;
    for (unsigned int i = 0; i < 3; ++i)
    {
      s += disc.Distance(tri[i]) / 3.0;
    }
    const double                weight = mesh.GetTriangleArea(t) / largestArea * std::exp(-s / sigma);
    Eigen::Matrix<double, 5, 1> r1, r2;
    r1 << xu, xw, 0.0, 1.0, 0.0;
    r2 << 0.0, xu, xw, 0.0, 1.0;
    normalMatrix += weight * (r1 * r1.transpose() + r2 * r2.transpose());
    rhs += weight * (dn.dot(u) * r1 + dn.dot(w) * r2);
    ++voters;
  }
  g.Normal = ToItk(normal);
  if (voters < p.MinimumVotes)
  {
    return g;
  }
  const Eigen::Matrix<double, 5, 1> form = normalMatrix.ldlt().solve(rhs);
  if (!form.allFinite())
  {
    return g;
  }
  Eigen::Matrix2d S;
  S << form[0], form[1], form[1], form[2];
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> formSolver(S);
  const double                                   k1 = formSolver.eigenvalues()[1];
  const double                                   k2 = formSolver.eigenvalues()[0];
  const auto                                     v1 = formSolver.eigenvectors().col(1);
  const Vec3                                     e1 = (v1[0] * u + v1[1] * w).normalized();
  g.K1 = k1;
  g.K2 = k2;
  g.E1 = ToItk(e1);
  g.E2 = ToItk(normal.cross(e1));
  const double scale = std::max(std::abs(k1), std::abs(k2));
  g.Status =
    (std::abs(k1 - k2) <= p.UmbilicTolerance * scale || scale == 0.0) ? GeometryStatus::Umbilic : GeometryStatus::Valid;
  return g;
}
} // namespace

std::vector<SurfaceGeometry>
ComputeNormalVectorVotingCurvature(const TriangleSurfaceMesh &          mesh,
                                   const NormalVectorVotingParameters & parameters,
                                   MultiThreaderBase *                  threader)
{
  parameters.Validate();
  const std::size_t            nv = mesh.GetNumberOfVertices();
  std::vector<SurfaceGeometry> result(nv);
  if (nv == 0)
  {
    return result;
  }
  MultiThreaderBase::Pointer own;
  if (threader == nullptr)
  {
    own = MultiThreaderBase::New();
    threader = own.GetPointer();
  }
  constexpr std::size_t block = 512;
  const std::size_t     blocks = (nv + block - 1) / block;
  threader->ParallelizeArray(
    0,
    blocks,
    [&](SizeValueType b) {
      DiscSearch                 disc(mesh);
      std::vector<std::uint32_t> triangles;
      const std::size_t          end = std::min(nv, (b + 1) * block);
      for (std::size_t v = b * block; v < end; ++v)
      {
        result[v] = EstimateAtVertex(mesh, parameters, static_cast<std::uint32_t>(v), disc, triangles);
      }
    },
    nullptr);
  return result;
}

} // end namespace MeshCurvature
} // end namespace LinesOfCurvature
} // end namespace itk
