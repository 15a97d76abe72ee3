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
#ifndef itkNarrowBandVoxels_h
#define itkNarrowBandVoxels_h

#include "LinesOfCurvatureExport.h"

#include "itkGaussianDerivativeField.h"
#include "itkSurfaceCurvatureMath.h"

#include <array>
#include <cstddef>
#include <functional>
#include <vector>

namespace itk {
class MultiThreaderBase;
class ProcessObject;
namespace LinesOfCurvature {
inline namespace IsoSurface {

/** The voxels where the iso-surface `isoValue` of a volume can pass: those whose value and a face
 * neighbour's value lie on opposite sides of the iso-value (both voxels of each such pair), dilated by
 * `radius` voxels (a cube).  One byte per voxel, 1 inside the band.  Voxel order: i fastest. */
LinesOfCurvature_EXPORT std::vector<unsigned char>
IsoCrossingBand(const float * voxels, const std::array<std::size_t, 3> & size, double isoValue, unsigned int radius);

/** Dilates a byte mask in place by a cube of the given radius (voxels), separably. */
LinesOfCurvature_EXPORT void
DilateMask(std::vector<unsigned char> & mask, const std::array<std::size_t, 3> & size, unsigned int radius);

/** Linear indices (i fastest) of the GaussianDerivativeField blocks that hold at least one non-zero voxel
 * of `mask`, in increasing order. */
LinesOfCurvature_EXPORT std::vector<std::size_t>
BlocksTouching(const std::vector<unsigned char> & mask, const std::array<std::size_t, 3> & size);

/** The §4.2.1 surface geometry of every voxel of `band` (one byte per voxel of the field's grid, non-zero inside),
 * block by block of the field (`blocks`, from BlocksTouching), shared out over `threader`'s threads.  `store` is
 * called once per band voxel with the block's place in `blocks`, the voxel's offset and its geometry; the calls for
 * one block come from one thread, in increasing offset order, so that a caller collecting per block needs no lock
 * and gets the same result for any number of threads.  `progress`, when given, receives the fraction of blocks
 * done. */
LinesOfCurvature_EXPORT void
ComputeBandGeometry(const GaussianDerivativeField &                                                field,
                    const unsigned char *                                                          band,
                    const std::vector<std::size_t> &                                               blocks,
                    const GeometryTolerances &                                                     tolerances,
                    MultiThreaderBase *                                                            threader,
                    ProcessObject *                                                                progress,
                    const std::function<void(std::size_t, std::size_t, const SurfaceGeometry &)> & store);

} // end namespace IsoSurface
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
