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
#ifndef itkPolypCandidateRegions_h
#define itkPolypCandidateRegions_h

#include "LinesOfCurvatureCADExport.h"
#include "itkGaussianDerivativeField.h"

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Candidates {

/** One polyp candidate of the pre-detection (paper §6.1): a connected patch of cap-shaped colon wall. */
struct PolypCandidate
{
  unsigned int          Id{ 0 };                     ///< 1, 2, ... in the order of the list
  std::array<double, 3> Center{ { 0.0, 0.0, 0.0 } }; ///< centroid of the patch's voxels, mm (LPS)
  std::size_t           Voxels{ 0 };                 ///< wall-band voxels in the patch
  double                VolumeMM3{ 0.0 };            ///< Voxels times the voxel volume (mm^3)
  double                ExtentMM{ 0.0 };             ///< twice the largest distance of a voxel from Center (mm)
  double                MeanShapeIndex{ 0.0 };       ///< mean shape index over the patch, in [0, 1]
  double                MeanCurvedness{ 0.0 };       ///< mean curvedness over the patch (1/mm)

  bool
  operator==(const PolypCandidate & o) const
  {
    return Id == o.Id && Center == o.Center && Voxels == o.Voxels && VolumeMM3 == o.VolumeMM3 &&
           ExtentMM == o.ExtentMM && MeanShapeIndex == o.MeanShapeIndex && MeanCurvedness == o.MeanCurvedness;
  }
  bool
  operator!=(const PolypCandidate & o) const
  {
    return !(*this == o);
  }
};

/** A wall voxel with its shape index and curvedness.  Offset: linear voxel index, i fastest. */
struct WallSample
{
  std::size_t Offset{ 0 };
  float       ShapeIndex{ 0.0f };
  float       Curvedness{ 0.0f };
};

/** Thresholds of the grouping (Yoshida and Naeppi's hysteresis on the volumetric shape index).  Every
 * value is documented with its unit, default and range. */
struct CandidateRegionParameters
{
  /** A seed has SI >= this.  Default 0.9 (cap-like); range (GrowthShapeIndex, 1]. */
  double SeedShapeIndex{ 0.9 };
  /** A seed has curvedness in [MinimumSeedCurvedness, MaximumSeedCurvedness] (1/mm).  Curvedness of a
   * sphere is 1/radius: the defaults 0.04 and 1.0 accept caps of radius 1 to 25 mm.  The lower bound is
   * set by flat polyps (Paris 0-IIa): a 14 mm plaque 2.5 mm high has a top of curvedness about 0.055
   * at sigma 2 mm, and 0.08 missed two of sixteen flat polyps of the phantoms.  The wall itself (colon
   * radius 20-45 mm: curvedness <= 0.035) is a rut (SI about 0.25), not a seed. */
  double MinimumSeedCurvedness{ 0.04 };
  double MaximumSeedCurvedness{ 1.0 };
  /** A region grows from its seeds over 26-connected wall voxels with SI >= this.  Default 0.8; range
   * [0, SeedShapeIndex]. */
  double GrowthShapeIndex{ 0.8 };
  /** ... and curvedness >= this (1/mm), so that growth does not wander over the flat wall where noise
   * alone makes the shape index.  Default 0.04 (radius 25 mm); >= 0. */
  double MinimumGrowthCurvedness{ 0.04 };
  /** Regions whose centres are closer than this are merged (single linkage), mm.  Default 10; >= 0. */
  double MergeDistance{ 10.0 };
  /** Merged regions smaller than this are dropped, mm^3 of wall band.  Default 10; >= 0. */
  double MinimumVolume{ 10.0 };
  /** ... and larger than this, mm^3.  Default 4000; > MinimumVolume. */
  double MaximumVolume{ 4000.0 };
  /** ... and wider than this (ExtentMM), mm.  Default 40; > 0. */
  double MaximumExtent{ 40.0 };
};

/** Throws itk::ExceptionObject with a one-line message when a parameter is out of its range. */
LinesOfCurvatureCAD_EXPORT void
ValidateCandidateRegionParameters(const CandidateRegionParameters & parameters);

/** Seeds, hysteresis growth, connected regions, merging and size selection over the wall samples
 * (`samples` sorted by Offset, one per voxel, on the grid `geometry`).  Candidates are listed in the
 * order of their first seed voxel (slice by slice) and numbered from 1.  Deterministic. */
LinesOfCurvatureCAD_EXPORT std::vector<PolypCandidate>
                           GroupCandidateRegions(const std::vector<WallSample> &   samples,
                                                 const VolumeGeometry &            geometry,
                                                 const CandidateRegionParameters & parameters);

/** The header of a candidates CSV file. */
LinesOfCurvatureCAD_EXPORT const char *
CandidatesCsvHeader();

/** The candidates as CSV text: the header `id,x,y,z,voxels,volume_mm3,extent_mm,mean_si,mean_cv`, then
 * one row per candidate. */
LinesOfCurvatureCAD_EXPORT std::string
                           FormatCandidatesCsv(const std::vector<PolypCandidate> & candidates);

/** Writes FormatCandidatesCsv atomically (temporary file, then rename). */
LinesOfCurvatureCAD_EXPORT void
WriteCandidatesCsv(const std::string & fileName, const std::vector<PolypCandidate> & candidates);

} // end namespace Candidates
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
