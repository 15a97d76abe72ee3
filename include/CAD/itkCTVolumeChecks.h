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
#ifndef itkCTVolumeChecks_h
#define itkCTVolumeChecks_h

#include "LinesOfCurvatureCADExport.h"
#include "itkImage.h"
#include "itkPolypCandidateRegions.h"

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Dicom {

/** What CheckCTVolume found in a CT volume that it did not refuse. */
struct CTVolumeCheckResult
{
  double                MinimumHU{ 0.0 };
  double                MaximumHU{ 0.0 };
  double                AirFraction{ 0.0 }; ///< of the voxels below the air threshold
  std::size_t           DenseVoxels{ 0 };   ///< voxels at or above the dense-material ceiling (metal, saturated data)
  std::array<double, 3> FirstDenseVoxel{ { 0.0, 0.0, 0.0 } }; ///< physical LPS mm
};

/** The limits CheckCTVolume applies; every one is documented with the check. */
struct CTVolumeCheckParameters
{
  /** Gaussian scale of the derivatives (mm): the volume must be at least 8 sigma and 2 ceil(4 sigma / spacing) + 1
   * voxels across along every axis, the width of the truncated derivative kernels.  Default 2 mm. */
  double Sigma{ 2.0 };
  /** Air lies below this (HU).  Default -800. */
  double AirThreshold{ -800.0 };
  /** Dense material: at or above this the voxel is metal or saturated data, never tissue, stool or contrast (oral
   * contrast reaches about 1000-1500 HU, cortical bone about 2000).  Default 3000 HU. */
  double DenseCeiling{ 3000.0 };
};

/** Checks a CT volume (HU) before the CAD runs on it, and refuses with one line naming the cause (itk::ExceptionObject)
 * what it cannot analyse:
 * - a voxel that is NaN or infinite (the count and the first one's index and position are named);
 * - a volume thinner than the derivative kernels along an axis ("too thin to analyse": slices, mm, what is needed);
 * - no air at all (every voxel at or above AirThreshold), saying when the values look like stored values without
 *   their rescale (at least 5 % of the voxels within -300..300, air moved up by about 1024, and 5 % within 900..1300,
 *   soft tissue moved up: RescaleIntercept / RescaleSlope missing);
 * - nothing but air (every voxel below AirThreshold: no patient in the volume).
 * Dense voxels (>= DenseCeiling) are counted, not refused: the CAD drops candidates that touch them.
 * `context` names the volume in messages. */
LinesOfCurvatureCAD_EXPORT CTVolumeCheckResult
CheckCTVolume(const Image<float, 3> * image, const CTVolumeCheckParameters & parameters, const std::string & context);

/** Removes the candidates with a voxel at or above `ceiling` (HU) within `margin` mm beyond half their extent from
 * their centre, and returns how many: dense material (metal, saturated data) is no polyp, and its HU would swamp the
 * intensity features. */
LinesOfCurvatureCAD_EXPORT std::size_t
                           DropCandidatesOnDenseMaterial(const Image<float, 3> *       image,
                                                         std::vector<PolypCandidate> & candidates,
                                                         double                        ceiling,
                                                         double                        margin);

} // end namespace Dicom
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
