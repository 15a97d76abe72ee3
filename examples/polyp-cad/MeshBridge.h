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
#ifndef PolypCadMeshBridge_h
#define PolypCadMeshBridge_h

#include "itkCurvatureLineTracer.h"
#include "itkImage.h"
#include "itkMeshCurvatureLineTracer.h"
#include "itkNormalVectorVotingCurvature.h"
#include "itkStreamlineSet.h"
#include "itkTriangleSurfaceMesh.h"

#include <vector>

#include <array>

namespace polypcad {

/** The VTK bridge of the mesh path (paper §4.1): VTK's flying edges (vtkFlyingEdges3D, a marching-cubes
 * variant) on the voxels of `image` inside the axis-aligned index box that holds the ball (centre,
 * radius + margin) (mm, LPS), turned into the module's TriangleSurfaceMesh in physical coordinates
 * (spacing, origin and direction cosines honoured).  The triangles are oriented so that their normals
 * point towards lower values (into the air; README, Conventions and decisions).  radius <= 0 takes the whole image.  A
 * box outside the image, or without the iso-value, gives an empty mesh (the caller records the stop). */
itk::LinesOfCurvature::TriangleSurfaceMesh
ExtractIsoSurfaceMesh(const itk::Image<float, 3> *  image,
                      double                        isoValue,
                      const std::array<double, 3> & centre,
                      double                        radius,
                      double                        margin);

/** What the mesh path did on one patch. */
struct MeshPatchResult
{
  itk::StreamlineSet::Pointer               Streamlines;
  std::size_t                               Vertices{ 0 };
  std::size_t                               Triangles{ 0 };
  itk::LinesOfCurvature::MeshTopologyReport Topology;
  itk::LinesOfCurvature::MeshStopCounts     MeshStops; ///< summed over the families
  double                                    ExtractSeconds{ 0.0 };
  double                                    CurvatureSeconds{ 0.0 };
  double                                    TraceSeconds{ 0.0 };
};

/** The mesh path on one patch (paper §4.1): ExtractIsoSurfaceMesh on the ball (centre, radius) plus a margin
 * of the NVV geodesic radius (so that the discs at the patch border are whole), Normal Vector Voting
 * curvature, then MeshCurvatureLineTracer for each family from the patch centre (the families in parallel).
 * `tracing` gives the step, seeding and stopping parameters; its patch fields are replaced by (centre,
 * radius) and InitialSeedSearch by the radius.  The streamline set carries the families' summaries (an empty
 * mesh gives empty families with EmptyReason "no surface: the mesh of the patch is empty"). */
MeshPatchResult
TraceMeshPatch(const itk::Image<float, 3> *                                 image,
               double                                                       isoValue,
               const std::array<double, 3> &                                centre,
               double                                                       radius,
               const itk::LinesOfCurvature::NormalVectorVotingParameters &  curvature,
               itk::LinesOfCurvature::CurvatureLineTracerParameters         tracing,
               const std::vector<itk::LinesOfCurvature::StreamlineFamily> & families);

} // namespace polypcad

#endif
