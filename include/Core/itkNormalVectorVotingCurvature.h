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
#ifndef itkNormalVectorVotingCurvature_h
#define itkNormalVectorVotingCurvature_h

#include "LinesOfCurvatureExport.h"
#include "itkMultiThreaderBase.h"
#include "itkSurfaceCurvatureMath.h"
#include "itkTriangleSurfaceMesh.h"

#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace MeshCurvature {

/** Parameters of the Normal Vector Voting estimator (lengths in mm). */
struct LinesOfCurvature_EXPORT NormalVectorVotingParameters
{
  /** Geodesic radius of the neighbourhood (mm, > 0): the vertices reached from the centre vertex by
   * shortest paths over mesh edges no longer than this.  Default 4 mm (four to six edges of a
   * marching-cubes mesh of 1 mm or 0.77 x 0.77 x 1.6 mm voxels); larger on noisy meshes (the torus
   * test: 5 mm noise-free, 7 mm with noise of 1/20 of the contrast). */
  double GeodesicRadius{ 4.0 };
  /** Scale sigma of the vote weights exp(-s / sigma), s the geodesic distance of the voter (mm, >= 0).
   * Default 0: GeodesicRadius / 2. */
  double Sigma{ 0.0 };
  /** Fewest voting triangles for a curvature answer (>= 3).  Default 6. */
  unsigned int MinimumVotes{ 6 };
  /** Umbilic tolerance: |k1 - k2| <= UmbilicTolerance * max(|k1|, |k2|) gives status Umbilic; in
   * [0, 1).  Default 1e-3 (as GeometryTolerances). */
  double UmbilicTolerance{ 1e-3 };

  /** Sigma in use (Sigma, or GeodesicRadius / 2 when Sigma is 0). */
  double
  EffectiveSigma() const
  {
    return Sigma > 0.0 ? Sigma : 0.5 * GeodesicRadius;
  }
  /** Throws itk::ExceptionObject with a one-line message naming the first bad parameter. */
  void
  Validate() const;
};

/** Normal Vector Voting curvature (paper §4.1, after Page et al.) at every vertex of a triangle mesh.
 *
 * For each vertex v:
 *  1. Neighbourhood: Dijkstra over the mesh edges from v, cut at GeodesicRadius (a geodesic disc, not a
 *     k-ring: its extent does not depend on how finely the mesh is cut).
 *  2. Normal voting: every non-degenerate triangle of the disc (all corners inside) votes for the normal
 *     at v with its own normal carried along the circle arc joining its centroid to v (the normal
 *     reflected in the chord's bisecting plane), weighted by area / largest area * exp(-s / sigma).  The
 *     normal is the principal eigenvector of the weighted sum of the votes' outer products, signed to
 *     agree with the area-weighted normals of the triangles around v.
 *  3. Curvature-tensor voting: every triangle of the disc votes for the shape operator S (the 2 x 2
 *     second fundamental form in the tangent plane at v) with the change of its normal over its offset:
 *     the tangential part of n_t - N equals S times the tangential part of c_t - v (exact on a sphere).
 *     The votes, weighted as above, are combined by weighted least squares together with a constant
 *     tangential offset, so that a small error of N, or of v's own position, does not bias S.  (Page et
 *     al. sum the votes into a tensor and use Taubin's closed form, which assumes directions spread
 *     evenly around v; the least-squares combination needs no such assumption on the irregular discs of
 *     marching-cubes meshes.)
 *  4. Eigen-analysis of S gives k1 >= k2 and e1, e2 (e1 x e2 = N).
 *
 * Sign convention (README, Conventions and decisions): N follows the triangles' orientation, which the mesh path makes
 * point into the air; then a convex cap of tissue has k1, k2 > 0.  Result per vertex as a SurfaceGeometry
 * (GradientMagnitude is set to 1): status Flat when v has no usable triangle or fewer than MinimumVotes
 * voting triangles (an isolated vertex, a degenerate fan), Umbilic within UmbilicTolerance, otherwise Valid.
 *
 * Vertices are processed in parallel with the multi-threader (null: a default one); each vertex's answer
 * depends on nothing but the mesh, so the result is the same for any number of threads.
 * Throws (one line) on bad parameters. */
LinesOfCurvature_EXPORT std::vector<SurfaceGeometry>
                        ComputeNormalVectorVotingCurvature(const TriangleSurfaceMesh &          mesh,
                                                           const NormalVectorVotingParameters & parameters,
                                                           MultiThreaderBase *                  threader = nullptr);

} // end namespace MeshCurvature
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
