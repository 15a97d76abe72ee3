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
// Curvature on the same marching-cubes mesh of the analytic torus (R 20, r 8 mm, 1 mm voxels): this module's
// Normal Vector Voting (paper 4.1) beside CGAL's jet fitting (Monge_via_jet_fitting, jet degree 2-4, the
// vertices within the same radius), noise-free and with noise of 1/20 of the edge contrast.  Prints accuracy against
// the analytic truth and time; it measures, it does not assert.
//   itkMeshCurvatureBenchmark
#include "MeshBridge.h"
#include "itkAnalyticVolumes.h"
#include "itkNormalVectorVotingCurvature.h"

#include "itkMeshJetFitting.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <unordered_map>

namespace {
using namespace itk::LinesOfCurvature;
namespace T = itk::LinesOfCurvatureTest;

struct Score
{
  double      K1{ 0 }, K2{ 0 }, Angle{ 0 };
  std::size_t Count{ 0 };
  void
  Add(const std::array<double, 3> & x, double k1, double k2, const itk::Vector<double, 3> & e1, const T::Shape & s)
  {
    const T::Truth t = s.TruthAt(x);
    K1 += std::abs(k1 - t.K1) / std::abs(t.K1);
    K2 += std::abs(k2 - t.K2) / std::abs(t.K1);
    Angle += T::LineAngleDegrees(e1, t.E1);
    ++Count;
  }
  void
  Print(const char * name, double seconds) const
  {
    std::printf("  %-34s |dk1|/k1 %6.2f %%  |dk2|/k1 %6.2f %%  e1 %5.2f deg  %6.2f s  (%zu vertices)\n",
                name,
                100.0 * K1 / Count,
                100.0 * K2 / Count,
                Angle / Count,
                seconds,
                Count);
  }
};

/** Vertices within `radius` (Euclidean) of every vertex, through a grid of that cell size. */
std::vector<std::vector<std::uint32_t>>
Neighbourhoods(const TriangleSurfaceMesh & mesh, double radius)
{
  const auto key = [&](const std::array<double, 3> & p, int dx, int dy, int dz) {
    const long i = static_cast<long>(std::floor(p[0] / radius)) + dx;
    const long j = static_cast<long>(std::floor(p[1] / radius)) + dy;
    const long k = static_cast<long>(std::floor(p[2] / radius)) + dz;
    return (i * 73856093L) ^ (j * 19349663L) ^ (k * 83492791L);
  };
  std::unordered_map<long, std::vector<std::uint32_t>> cells;
  for (std::uint32_t v = 0; v < mesh.GetNumberOfVertices(); ++v)
  {
    cells[key(mesh.GetVertex(v), 0, 0, 0)].push_back(v);
  }
  std::vector<std::vector<std::uint32_t>> result(mesh.GetNumberOfVertices());
  for (std::uint32_t v = 0; v < mesh.GetNumberOfVertices(); ++v)
  {
    const auto & p = mesh.GetVertex(v);
    result[v].push_back(v); // the point of the estimate first, as CGAL expects
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz)
        {
          const auto it = cells.find(key(p, dx, dy, dz));
          if (it == cells.end())
            continue;
          for (const std::uint32_t q : it->second)
          {
            const auto & x = mesh.GetVertex(q);
            if (q != v && std::hypot(x[0] - p[0], x[1] - p[1], x[2] - p[2]) <= radius)
              result[v].push_back(q);
          }
        }
  }
  return result;
}
} // namespace

int
main()
{
  const T::Shape torus = T::Torus({ { 0.0, 0.0, 0.0 } }, 20.0, 8.0);
  T::Grid        grid;
  grid.Size = { { 64, 64, 24 } };
  grid.Origin = { { -31.5, -31.5, -11.5 } };
  using Clock = std::chrono::steady_clock;
  for (const double noise : { 0.0, 50.0 })
  {
    const auto image = T::Render(torus, grid, 1.0, -1000.0, 0.0, noise, 7);
    const auto mesh = polypcad::ExtractIsoSurfaceMesh(image, -500.0, { { 0.0, 0.0, 0.0 } }, 0.0, 0.0);
    std::printf("torus R 20, r 8 mm, noise %.0f (contrast 1000): %zu vertices, %zu triangles, mean edge %.3f mm\n",
                noise,
                mesh.GetNumberOfVertices(),
                mesh.GetNumberOfTriangles(),
                mesh.GetMeanEdgeLength());
    for (const double radius : noise > 0.0 ? std::vector<double>{ 5.0, 7.0 } : std::vector<double>{ 4.0, 5.0 })
    {
      NormalVectorVotingParameters p;
      p.GeodesicRadius = radius;
      auto         start = Clock::now();
      const auto   nvv = ComputeNormalVectorVotingCurvature(mesh, p);
      const double nvvSeconds = std::chrono::duration<double>(Clock::now() - start).count();
      Score        nvvScore;
      for (std::size_t v = 0; v < mesh.GetNumberOfVertices(); ++v)
      {
        if (nvv[v].Status == GeometryStatus::Valid)
          nvvScore.Add(mesh.GetVertex(v), nvv[v].K1, nvv[v].K2, nvv[v].E1, torus);
      }

      char label[64];
      std::snprintf(label, sizeof(label), "NVV, geodesic radius %.0f mm", radius);
      nvvScore.Print(label, nvvSeconds);
      const auto near = Neighbourhoods(mesh, radius);
      for (const unsigned int degree : { 2u, 3u, 4u })
      {
        start = Clock::now();
        Score                              jetScore;
        std::vector<std::array<double, 3>> points;
        for (std::size_t v = 0; v < mesh.GetNumberOfVertices(); ++v)
        {
          if (near[v].size() < 20)
            continue;
          points.clear();
          for (const std::uint32_t q : near[v])
          {
            points.push_back(mesh.GetVertex(q));
          }
          const auto &           n = nvv[v].Normal;
          const T::JetEstimate   jet = T::JetFit(points, { { n[0], n[1], n[2] } }, degree);
          itk::Vector<double, 3> e1;
          e1[0] = jet.E1[0];
          e1[1] = jet.E1[1];
          e1[2] = jet.E1[2];
          jetScore.Add(mesh.GetVertex(v), jet.K1, jet.K2, e1, torus);
        }
        const double jetSeconds = std::chrono::duration<double>(Clock::now() - start).count();
        std::snprintf(label, sizeof(label), "CGAL jet fitting d=%u, radius %.0f mm", degree, radius);
        jetScore.Print(label, jetSeconds);
      }
    }
  }
  std::printf("reference: CGAL jet fitting on the marching-cubes mesh 2.3 %% / 0.45 deg noise-free\n");
  return 0;
}
