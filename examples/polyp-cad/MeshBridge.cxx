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
#include "MeshBridge.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkMultiThreaderBase.h"

#include <vtkCellArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace polypcad {

itk::LinesOfCurvature::TriangleSurfaceMesh
ExtractIsoSurfaceMesh(const itk::Image<float, 3> *  image,
                      double                        isoValue,
                      const std::array<double, 3> & centre,
                      double                        radius,
                      double                        margin)
{
  using ImageType = itk::Image<float, 3>;
  using MeshType = itk::LinesOfCurvature::TriangleSurfaceMesh;
  const auto largest = image->GetLargestPossibleRegion();
  long       lo[3], hi[3];
  for (unsigned int a = 0; a < 3; ++a)
  {
    lo[a] = largest.GetIndex(a);
    hi[a] = largest.GetIndex(a) + static_cast<long>(largest.GetSize(a)) - 1;
  }
  if (radius > 0.0)
  {
    // The index box of the physical box about the ball: its eight corners mapped to continuous indices.
    const double r = radius + margin;
    double       blo[3] = { 1e300, 1e300, 1e300 }, bhi[3] = { -1e300, -1e300, -1e300 };
    for (unsigned int corner = 0; corner < 8; ++corner)
    {
      ImageType::PointType p;
      for (unsigned int a = 0; a < 3; ++a)
      {
        p[a] = centre[a] + (((corner >> a) & 1u) ? r : -r);
      }
      itk::ContinuousIndex<double, 3> ci;
      image->TransformPhysicalPointToContinuousIndex(p, ci);
      for (unsigned int a = 0; a < 3; ++a)
      {
        blo[a] = std::min(blo[a], ci[a]);
        bhi[a] = std::max(bhi[a], ci[a]);
      }
    }
    for (unsigned int a = 0; a < 3; ++a)
    {
      lo[a] = std::max(lo[a], static_cast<long>(std::floor(std::max(blo[a], -1e9))));
      hi[a] = std::min(hi[a], static_cast<long>(std::ceil(std::min(bhi[a], 1e9))));
    }
  }
  for (unsigned int a = 0; a < 3; ++a)
  {
    if (hi[a] - lo[a] < 1)
    {
      return MeshType();
    }
  }
  const int dims[3] = { static_cast<int>(hi[0] - lo[0] + 1),
                        static_cast<int>(hi[1] - lo[1] + 1),
                        static_cast<int>(hi[2] - lo[2] + 1) };

  // The box's voxels as vtkImageData in index units (spacing 1, origin = the box's first index).
  vtkNew<vtkImageData> volume;
  volume->SetDimensions(dims[0], dims[1], dims[2]);
  volume->SetOrigin(static_cast<double>(lo[0]), static_cast<double>(lo[1]), static_cast<double>(lo[2]));
  volume->SetSpacing(1.0, 1.0, 1.0);
  vtkNew<vtkFloatArray> scalars;
  scalars->SetNumberOfValues(static_cast<vtkIdType>(dims[0]) * dims[1] * dims[2]);
  vtkIdType n = 0;
  for (long k = lo[2]; k <= hi[2]; ++k)
  {
    for (long j = lo[1]; j <= hi[1]; ++j)
    {
      for (long i = lo[0]; i <= hi[0]; ++i)
      {
        scalars->SetValue(n++, image->GetPixel({ { i, j, k } }));
      }
    }
  }
  volume->GetPointData()->SetScalars(scalars);

  vtkNew<vtkFlyingEdges3D> surface;
  surface->SetInputData(volume);
  surface->SetValue(0, isoValue);
  surface->ComputeNormalsOff();
  surface->ComputeGradientsOff();
  surface->ComputeScalarsOff();
  surface->Update();
  vtkPolyData * poly = surface->GetOutput();

  std::vector<MeshType::PointType> vertices(static_cast<std::size_t>(poly->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i)
  {
    double c[3];
    poly->GetPoint(i, c);
    itk::ContinuousIndex<double, 3> ci;
    for (unsigned int a = 0; a < 3; ++a)
    {
      ci[a] = c[a];
    }
    ImageType::PointType p;
    image->TransformContinuousIndexToPhysicalPoint(ci, p);
    vertices[static_cast<std::size_t>(i)] = { { p[0], p[1], p[2] } };
  }
  std::vector<MeshType::TriangleType> triangles;
  triangles.reserve(static_cast<std::size_t>(poly->GetNumberOfPolys()));
  vtkCellArray *    polys = poly->GetPolys();
  vtkNew<vtkIdList> ids;
  for (polys->InitTraversal(); polys->GetNextCell(ids);)
  {
    if (ids->GetNumberOfIds() == 3)
    {
      triangles.push_back({ { static_cast<std::uint32_t>(ids->GetId(0)),
                              static_cast<std::uint32_t>(ids->GetId(1)),
                              static_cast<std::uint32_t>(ids->GetId(2)) } });
    }
  }
  MeshType mesh(std::move(vertices), std::move(triangles));

  // Orientation: the majority of triangles must have lower values on their normal's side.
  using InterpolatorType = itk::LinearInterpolateImageFunction<ImageType, double>;
  auto interpolator = InterpolatorType::New();
  interpolator->SetInputImage(image);
  double       probe = 0.0;
  const auto & spacing = image->GetSpacing();
  probe = 0.25 * std::min({ spacing[0], spacing[1], spacing[2] });
  long votes = 0;
  for (std::size_t t = 0; t < mesh.GetNumberOfTriangles(); t += 7)
  {
    if (mesh.IsDegenerate(t))
    {
      continue;
    }
    const auto           c = mesh.GetTriangleCentroid(t);
    const auto &         nrm = mesh.GetTriangleNormal(t);
    ImageType::PointType plus, minus;
    for (unsigned int a = 0; a < 3; ++a)
    {
      plus[a] = c[a] + probe * nrm[a];
      minus[a] = c[a] - probe * nrm[a];
    }
    if (interpolator->IsInsideBuffer(plus) && interpolator->IsInsideBuffer(minus))
    {
      votes += interpolator->Evaluate(plus) < interpolator->Evaluate(minus) ? 1 : -1;
    }
  }
  if (votes < 0)
  {
    mesh.FlipOrientation();
  }
  return mesh;
}

MeshPatchResult
TraceMeshPatch(const itk::Image<float, 3> *                                 image,
               double                                                       isoValue,
               const std::array<double, 3> &                                centre,
               double                                                       radius,
               const itk::LinesOfCurvature::NormalVectorVotingParameters &  curvature,
               itk::LinesOfCurvature::CurvatureLineTracerParameters         tracing,
               const std::vector<itk::LinesOfCurvature::StreamlineFamily> & families)
{
  using namespace itk::LinesOfCurvature;
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  curvature.Validate();
  tracing.UsePatch = true;
  tracing.PatchCenter = centre;
  tracing.PatchRadius = radius;
  tracing.InitialSeedSearch = radius;
  tracing.Validate();

  MeshPatchResult               result;
  const auto                    t0 = Clock::now();
  const auto                    mesh = ExtractIsoSurfaceMesh(image, isoValue, centre, radius, curvature.GeodesicRadius);
  const auto                    t1 = Clock::now();
  const auto                    vertexCurvature = ComputeNormalVectorVotingCurvature(mesh, curvature);
  const auto                    t2 = Clock::now();
  const MeshCurvatureLineTracer tracer(mesh, vertexCurvature, tracing);
  result.Streamlines = itk::StreamlineSet::New();
  // The families in parallel, as CurvatureStreamlineSource does (the tracer is read-only; each family is
  // traced sequentially, so the result does not depend on the threads).
  std::vector<MeshCurvatureLineTracer::FamilyResult> traced(families.size());
  auto                                               threader = itk::MultiThreaderBase::New();
  threader->ParallelizeArray(
    0,
    families.size(),
    [&](itk::SizeValueType i) { traced[i] = tracer.TraceFamily(families[i], { centre }); },
    nullptr);
  std::vector<Streamline> all;
  for (std::size_t i = 0; i < families.size(); ++i)
  {
    result.Streamlines->GetSummary(families[i]) = traced[i].Summary;
    result.MeshStops.BoundaryEdges += traced[i].MeshStops.BoundaryEdges;
    result.MeshStops.NonManifoldEdges += traced[i].MeshStops.NonManifoldEdges;
    result.MeshStops.DegenerateTriangles += traced[i].MeshStops.DegenerateTriangles;
    for (auto & line : traced[i].Streamlines)
    {
      all.push_back(std::move(line));
    }
  }
  result.Streamlines->SetStreamlines(std::move(all));
  const auto t3 = Clock::now();
  result.Vertices = mesh.GetNumberOfVertices();
  result.Triangles = mesh.GetNumberOfTriangles();
  result.Topology = mesh.GetTopologyReport();
  result.ExtractSeconds = seconds(t0, t1);
  result.CurvatureSeconds = seconds(t1, t2);
  result.TraceSeconds = seconds(t2, t3);
  return result;
}

} // namespace polypcad
