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
#ifndef itkGaussianDerivativeField_h
#define itkGaussianDerivativeField_h

#include "LinesOfCurvatureExport.h"
#include "itkSurfaceCurvatureMath.h"
#include "itkMacro.h"

#include <array>
#include <atomic>
#include <cstddef>
#include <memory>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace IsoSurface {

/** Size, spacing (mm), origin (mm) and direction cosines (row-major, columns are the image axes in
 * LPS) of a 3-D voxel grid, as ITK's Image carries them. */
struct VolumeGeometry
{
  std::array<std::size_t, 3> Size{ { 0, 0, 0 } };
  std::array<double, 3>      Spacing{ { 1.0, 1.0, 1.0 } };
  std::array<double, 3>      Origin{ { 0.0, 0.0, 0.0 } };
  std::array<double, 9>      Direction{ { 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0 } };

  std::size_t
  NumberOfVoxels() const
  {
    return Size[0] * Size[1] * Size[2];
  }
  /** sqrt(sx^2 + sy^2 + sz^2): the paper's VoxelLongestDiagonal D (§4.2.2). */
  double
  VoxelDiagonal() const;
  /** Physical point (mm, LPS) of a continuous index. */
  std::array<double, 3>
  IndexToPoint(const std::array<double, 3> & index) const;
  /** Continuous index of a physical point. */
  std::array<double, 3>
  PointToIndex(const std::array<double, 3> & point) const;
};

/** The ten Gaussian-derivative channels of a voxel, per mm along the image axes:
 * smoothed value, f_i, f_j, f_k, f_ii, f_ij, f_ik, f_jj, f_jk, f_kk. */
constexpr unsigned int NumberOfDerivativeChannels = 10;

/** Converts the ten axis-frame channels (per mm along the image axes i, j, k) into physical (LPS)
 * derivatives, given the direction cosines: the gradient becomes D g and the Hessian D H D^T. */
LinesOfCurvature_EXPORT SurfaceDerivatives
AxisFrameToPhysical(const double * channels, const std::array<double, 9> & direction);

/** \class GaussianDerivativeField
 * \brief Gaussian derivatives of a volume up to second order, computed block by block on demand.
 *
 * Each 8 x 8 x 8 block is convolved with sampled, moment-normalised Gaussian kernels (G, G', G'')
 * truncated at 4 sigma, separably along the three axes over the block plus the kernel's reach (edge
 * voxels replicated).  Blocks are computed the first time they are asked for and kept, so a tracer
 * that stays on one patch of a large scan pays only for the voxels it visits.  Blocks can also be
 * computed into a caller's buffer without being kept (the narrow-band curvature filter does that).
 *
 * The kernels are normalised so that they are exact on polynomials up to second order: G sums to 1,
 * G' gives 1 on f = x and G'' gives 0 on a constant and 1 on f = x^2 / 2.  Sigma is in mm; with
 * anisotropic voxels each axis gets its own kernel length.
 *
 * Thread safety: VoxelChannels may be called from any number of threads; a block is computed by the
 * first thread that needs it (two threads racing compute the same numbers and one result is kept).
 * The input buffer must outlive the field and must not change. */
class LinesOfCurvature_EXPORT GaussianDerivativeField
{
public:
  static constexpr unsigned int BlockSize = 8;

  GaussianDerivativeField(const float * voxels, const VolumeGeometry & geometry, double sigma);
  ~GaussianDerivativeField();
  ITK_DISALLOW_COPY_AND_MOVE(GaussianDerivativeField);

  const VolumeGeometry &
  GetGeometry() const
  {
    return m_Geometry;
  }
  double
  GetSigma() const
  {
    return m_Sigma;
  }
  const float *
  GetVoxels() const
  {
    return m_Voxels;
  }
  /** Kernel radius in voxels along axis a. */
  int
  GetKernelRadius(unsigned int a) const
  {
    return m_Radius[a];
  }

  /** Raw (unsmoothed) voxel value, with the index clamped to the grid. */
  float
  RawValue(long i, long j, long k) const;

  /** The ten channels of voxel (i, j, k) (clamped to the grid); the pointer stays valid for the
   * lifetime of the field. */
  const float *
  VoxelChannels(long i, long j, long k) const;

  /** Number of blocks along each axis. */
  std::array<std::size_t, 3>
  GetNumberOfBlocks() const
  {
    return m_NumberOfBlocks;
  }
  /** Computes block (bi, bj, bk) into `out` (BlockSize^3 voxels x 10 channels, voxel-major, i fastest)
   * without keeping it. Voxels of the block beyond the grid are left at zero. */
  void
  ComputeBlock(std::size_t bi, std::size_t bj, std::size_t bk, float * out) const;

  /** AxisFrameToPhysical with this field's direction cosines. */
  SurfaceDerivatives
  ToPhysical(const double * channels) const
  {
    return AxisFrameToPhysical(channels, m_Geometry.Direction);
  }

  /** Cubic B-spline interpolation coefficient of voxel (i, j, k) (clamped to the grid): the raw volume
   * filtered with the inverse of the sampled cubic B-spline, sqrt(3) z^|n| with z = sqrt(3) - 2,
   * truncated at |n| <= 12 voxels per axis (|z|^12 < 2e-7).  Computed in 8^3 blocks on first use, kept,
   * thread-safe like VoxelChannels.  Interpolating these with the cubic B-spline reproduces the voxels
   * exactly and is C2 between them. */
  float
  BSplineCoefficient(long i, long j, long k) const;

  /** Number of blocks computed and kept so far. */
  std::size_t
  GetNumberOfCachedBlocks() const;

private:
  const float *                             m_Voxels;
  VolumeGeometry                            m_Geometry;
  double                                    m_Sigma;
  std::array<int, 3>                        m_Radius{};
  std::array<std::vector<double>, 3>        m_Kernel[3]; // [order][axis] -> taps -r..r
  std::array<std::size_t, 3>                m_NumberOfBlocks{};
  mutable std::vector<std::atomic<float *>> m_Blocks;
  mutable std::vector<std::atomic<float *>> m_CoefficientBlocks;
};

} // end namespace IsoSurface
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
