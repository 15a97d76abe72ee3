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

#include "itkImage.h"
#include "itkTriangleSurfaceMesh.h"

#include <array>

namespace polypcad {

/** The VTK bridge of the mesh path (paper §4.1): VTK's flying edges (vtkFlyingEdges3D, a marching-cubes
 * variant) on the voxels of `image` inside the axis-aligned index box that holds the ball (centre,
 * radius + margin) (mm, LPS), turned into the module's TriangleSurfaceMesh in physical coordinates
 * (spacing, origin and direction cosines honoured).  The triangles are oriented so that their normals
 * point towards lower values (into the air, DESIGN.md).  radius <= 0 takes the whole image.  A box
 * outside the image, or without the iso-value, gives an empty mesh (the caller records the stop). */
itk::LinesOfCurvature::TriangleSurfaceMesh
ExtractIsoSurfaceMesh(const itk::Image<float, 3> *  image,
                      double                        isoValue,
                      const std::array<double, 3> & centre,
                      double                        radius,
                      double                        margin);

} // namespace polypcad

#endif
