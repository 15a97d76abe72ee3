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
#ifndef itkElectronicCleansing_h
#define itkElectronicCleansing_h

#include "LinesOfCurvatureCADExport.h"
#include "itkColonLumenSegmentation.h"
#include "itkImage.h"

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Cleansing {

/** When the CAD cleanses tagged material: never, when tagged material touches the lumen (the default), or
 * always (the same as auto where tagged material is found; when none is, the run says so). */
enum class CleansingMode : unsigned char
{
  Off = 0,
  Auto = 1,
  On = 2
};
/** "off", "auto", "on". */
LinesOfCurvatureCAD_EXPORT const char *
CleansingModeName(CleansingMode mode);
/** The mode named "off", "auto" or "on"; throws itk::ExceptionObject with a one-line message otherwise. */
LinesOfCurvatureCAD_EXPORT CleansingMode
CleansingModeFromName(const std::string & name);

/** Parameters of CleanseTaggedMaterial.  Intensities in HU, lengths in mm. */
struct ElectronicCleansingParameters
{
  /** Tagged material: voxels of the lightly smoothed image (PresmoothingSigma) at or above this value.  Soft tissue
   * lies below 100 HU, oral contrast at 300-1000 HU.  Default 200; between TissueHU and DenseCeiling. */
  double TaggedThreshold{ 200.0 };
  /** A connected body of tagged material is cleansed only when the median of its interior (voxels whose six
   * neighbours are tagged too) reaches this: a cluster of bright tissue hovering at the threshold is not contrast.
   * Default 250; at least TaggedThreshold. */
  double MinimumTaggedHU{ 250.0 };
  /** At or above this the voxel is metal or saturated, never tagging.  Default 3000. */
  double DenseCeiling{ 3000.0 };
  /** Attenuation of the colon wall and other soft tissue in the three-material model.  Default 40. */
  double TissueHU{ 40.0 };
  /** Attenuation of the lumen's air in the three-material model.  Default -1000 (the median of the lumen's voxels
   * is measured and reported alongside). */
  double AirHU{ -1000.0 };
  /** Scale of the light smoothing under every decision (thresholds and gradients), so that noise does not decide.
   * Default 0.7 mm; > 0. */
  double PresmoothingSigma{ 0.7 };
  /** Air-contrast and tissue-contrast transitions are told apart by their gradient only at values where a blurred
   * tissue-contrast step is at most this fraction as steep as an air-contrast step (at the same value); there a
   * voxel is on an air-contrast transition when its gradient reaches the geometric mean of the two.  Default 0.65;
   * in (0, 1). */
  double GradientSeparation{ 0.65 };
  /** The scanner's blur (Gaussian sigma, mm) used to rebuild the partial volume of the cleansed boundaries.
   * Default 0: measured on the lumen's air-tissue wall (ElectronicCleansingResult::MeasuredBlurSigma). */
  double BlurSigma{ 0.0 };
  /** The tagging level of a thin tagged body (a coat, a small ball) when the scan has no thick body of contrast to
   * take it from.  Default 600; at least MinimumTaggedHU. */
  double DefaultTaggingHU{ 600.0 };
  /** Tagged bodies smaller than this are left (noise, a calcification).  Default 5 mm^3; >= 0. */
  double MinimumVolume{ 5.0 };
  /** A tagged body touches the lumen when at least this many of its air-contrast transition voxels have the lumen
   * 2.5 blur widths down their gradient.  Default 8; >= 1. */
  unsigned int MinimumContactVoxels{ 8 };
  /** ... and when they are at least this fraction of its air-contrast transition voxels: a vessel's bolus behind a
   * thin wall may show a few steep voxels with the lumen beyond, a pool or a ball on the wall shows mostly such.
   * Default 0.2; in [0, 1]. */
  double MinimumContactFraction{ 0.2 };
  /** ... or when they are at least this many whatever the fraction (a pool's level, a filled stretch's ends: a large
   * body also has a large submerged wall, where noise makes some voxels pass for a transition).  Default 100. */
  unsigned long SureContactVoxels{ 100 };
  /** A piece of the cleansed zone above this value (the wall's iso-value) that touches neither tissue the cleansing
   * left alone nor the zone's edge, and has at most MaximumResidueVoxels voxels, is residue of the contrast and
   * becomes air.  Defaults -650 HU and 2000 voxels. */
  double        ResidueHU{ -650.0 };
  unsigned long MaximumResidueVoxels{ 2000 };
  /** The lumen's air threshold (the segmentation's AirThreshold): cleansed voxels below it join the lumen mask.
   * Default -800. */
  double LumenAirThreshold{ -800.0 };
  /** Take the open air-fluid level of a pool for its air-contrast transition by its geometry (air above, contrast
   * below, flat over 1.5 blur widths to every side) where the gradient test missed it: in a noisy scan of faint
   * tagging the gradient alone leaves part of the level with tissue values.  Default on. */
  bool CompleteLevelBand{ true };
};

/** One connected body of tagged material and what was decided about it. */
struct CleansedBody
{
  unsigned long         Voxels{ 0 };              ///< tagged voxels (at or above TaggedThreshold)
  double                VolumeMM3{ 0.0 };         ///< of those voxels
  double                TaggingHU{ 0.0 };         ///< the contrast level used: the median of the interior when thick
  bool                  Thick{ false };           ///< has an interior 1.5 blur widths from its boundary
  unsigned long         TransitionVoxels{ 0 };    ///< voxels on an air-contrast transition (by their gradient)
  unsigned long         ContactVoxels{ 0 };       ///< of those, the ones with the lumen 2.5 blur widths downhill
  bool                  Cleansed{ false };        ///< touches the lumen and is contrast
  std::string           Reason;                   ///< "cleansed", "no contact with the lumen", "too small", ...
  std::array<double, 3> Centre{ { 0, 0, 0 } };    ///< centroid of its tagged voxels, physical (LPS) mm
  double                CleansedVolumeMM3{ 0.0 }; ///< voxels turned to air (contrast fraction above one half)
};

/** The cleansed volume and the decisions taken. */
struct ElectronicCleansingResult
{
  /** The cleansed volume (the input itself, unchanged, when nothing was cleansed). */
  Image<float, 3>::ConstPointer Image;
  /** The lumen mask with every voxel the cleansing changed that is now below LumenAirThreshold added (the input mask
   * when nothing was cleansed). */
  LumenMaskImageType::ConstPointer Lumen;
  /** Every tagged body of at least MinimumVolume within reach of the lumen's bounding box, largest first. */
  std::vector<CleansedBody> Bodies;
  /** Voxels whose contrast fraction is above one half, and their volume: what was cleansed. */
  unsigned long CleansedVoxels{ 0 };
  /** Voxels of residue (ElectronicCleansingParameters::ResidueHU) turned to air. */
  unsigned long ResidueVoxels{ 0 };
  /** Voxels of the open air-fluid level taken for its band by their geometry (CompleteLevelBand). */
  unsigned long LevelBandVoxels{ 0 };
  double        CleansedVolumeMM3{ 0.0 };
  /** The blur measured on the lumen's wall in the slice plane (mm), the one used, and the median air of the lumen
   * (HU). */
  double MeasuredBlurSigma{ 0.0 };
  double BlurSigma{ 0.0 };
  /** The same across the slices (image axis 2: the slice thickness widens it). */
  double MeasuredSliceBlurSigma{ 0.0 };
  double SliceBlurSigma{ 0.0 };
  double LumenAirHU{ 0.0 };
  /** The noise of the lumen's air before cleansing (HU, 1.4826 times the median absolute deviation of the same
   * samples): the scanner's noise, for measures that would otherwise read it off air the cleansing made (whose
   * values are a model's, not the scanner's). */
  double LumenAirNoiseHU{ 0.0 };
  double Seconds{ 0.0 };
  bool
  AnyCleansed() const
  {
    return CleansedVoxels > 0;
  }
};

/** Electronic cleansing of fecal tagging: turns tagged fluid and stool that touch the colon lumen into air,
 * so that the wall under them has again an air-tissue iso-surface (the CAD's -650 HU) at its own place.
 *
 * The method (README, "Electronic cleansing") models every voxel near tagged material as a blurred mixture of
 * three materials, air a, tissue t and contrast c: v = a f_a + t f_t + c f_c.  Replacing the contrast by air gives
 * v' = v - f_c (c - a) exactly, at air-contrast, tissue-contrast and three-material boundaries alike, provided the
 * contrast fraction f_c is known.  f_c is the scanner's blur of the contrast's region, so the work is to find the
 * region's boundary where the contrast fraction is one half:
 * 1. tagged bodies: connected voxels of the lightly smoothed image at or above TaggedThreshold; each body's contrast
 *    level c is the median of its interior;
 * 2. the half-contrast boundary against tissue lies at (c + t) / 2, against air at (c + a) / 2.  Which one applies
 *    is told by the gradient: an air-contrast step is about twice as steep as a tissue-contrast step at the same
 *    intensity, and the gradient a step has at each intensity follows from the blur, measured on the lumen's own
 *    air-tissue wall (never taken below half a voxel).  A voxel between (c + a) / 2 and (c + t) / 2 is contrast
 *    when it descends from the body along steep air-contrast transition voxels, so a wall under fluid is never
 *    taken for the fluid's surface; a step sharper than the voxels is descended from the region itself;
 * 3. a body is cleansed only when such air-contrast transition voxels bring it next to the lumen (MinimumContact
 *    Voxels): contrast in vessels or bone, behind the wall's tissue, has no air-contrast transition and is left;
 * 4. f_c is the contrast region blurred by the measured blur, refined by the voxel's own value by the two materials
 *    it mixes (air and contrast on the band, tissue and contrast elsewhere), v' = v - f_c (c - a), and v' is capped
 *    at a + (1 - f_c)(t + 150 - a): what is left of a voxel once its contrast is gone is at most tissue.
 * Voxels the contrast region's blur does not reach are left bit for bit.  A thin contrast coat on a polyp that
 * stays below TaggedThreshold after the light smoothing is left (its outer surface stays the polyp's -650 HU
 * surface); a thicker coat is cleansed and the polyp's own tissue surface becomes the wall.
 *
 * `mask` is the lumen (SegmentColonLumen) on the image's grid.  Deterministic whatever the number of threads.
 * Throws itk::ExceptionObject with a one-line message on a null image, a mask of another grid, invalid parameters
 * or buffers beyond the memory budget.  `progress`, when given, is called with the fraction done. */
LinesOfCurvatureCAD_EXPORT ElectronicCleansingResult
CleanseTaggedMaterial(const Image<float, 3> *               image,
                      const LumenMaskImageType *            mask,
                      const ElectronicCleansingParameters & parameters = {},
                      const std::function<void(double)> &   progress = {});

/** One line per tagged body and a summary line, for logs. */
LinesOfCurvatureCAD_EXPORT std::string
                           DescribeCleansing(const ElectronicCleansingResult & result);

} // end namespace Cleansing
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
