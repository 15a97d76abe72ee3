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
#ifndef itkColonLumenSegmentation_h
#define itkColonLumenSegmentation_h

#include "LinesOfCurvatureExport.h"
#include "itkImage.h"

#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {

/** One byte per voxel: 1 inside the colon lumen, 0 elsewhere. */
using LumenMaskImageType = Image<unsigned char, 3>;

/** Parameters of SegmentColonLumen.  Every length and volume is physical (mm, mm^3), every intensity
 * in HU. */
struct LumenSegmentationParameters
{
  /** Voxels below this value are air.  Default -800 HU: well above the lumen's -1000 HU plus noise, well
   * below the partial-volume layer at the wall (the wall's iso-surface is at -650 HU), so the mask holds
   * the air itself and the wall band lies just outside it.  Range: any HU between air and tissue. */
  double AirThreshold{ -800.0 };
  /** Air components smaller than this are dropped (stray gas, noise).  Default 2000 mm^3 (2 mL);
   * >= 0. */
  double MinimumComponentVolume{ 2000.0 };
  /** Air bodies whose largest inscribed ball has a radius above this are not colon (lungs, a distended
   * stomach): the colon is 4-9 cm across.  Default 50 mm; <= 0 switches the test off.  The radius is
   * measured on a coarse grid (cells of about CoarseCellSize mm), so it is accurate to about one
   * cell. */
  double MaximumLumenRadius{ 50.0 };
  /** Cell size of the coarse grid on which the inscribed radius is measured.  Default 3 mm; > 0. */
  double CoarseCellSize{ 3.0 };
  /** Components touching the in-plane faces of the image (first and last column and row) are outside
   * air and dropped.  Components touching only the first or last slice are kept (the scan range may cut
   * the rectum).  When this is true, touching the first or last slice drops a component as well.
   * Default false. */
  bool RemoveSliceBorderComponents{ false };
  /** Include tagged fluid (contrast-enhanced residual fluid, 300-600 HU) that pools under the air, and
   * the partial-volume layer of the air-fluid level, in the lumen.  Default false. */
  bool IncludeTaggedFluid{ false };
  /** Voxels above this value are tagged fluid (with IncludeTaggedFluid).  Default 200 HU. */
  double TaggedFluidThreshold{ 200.0 };
  /** A fluid component joins the lumen when it comes within this distance of the kept air; the layer
   * of voxels within this distance of both air and fluid (the air-fluid level) joins as well.
   * Default 2 mm; > 0. */
  double FluidContactDistance{ 2.0 };
};

/** Why an air component was kept or dropped. */
enum class LumenComponentDecision : unsigned char
{
  Kept = 0,
  OutsideAir = 1, ///< connected to the image border
  TooSmall = 2,   ///< below MinimumComponentVolume
  TooThick = 3    ///< inscribed radius above MaximumLumenRadius (lungs, stomach)
};

/** "kept", "outside-air", "too-small", "too-thick". */
LinesOfCurvature_EXPORT const char *
LumenComponentDecisionName(LumenComponentDecision decision);

/** One connected air component and what was decided about it. */
struct LumenComponent
{
  unsigned long          Voxels{ 0 };
  double                 VolumeMM3{ 0.0 };
  double                 InscribedRadiusMM{ 0.0 }; ///< 0 when not measured (dropped before the test)
  LumenComponentDecision Decision{ LumenComponentDecision::Kept };
};

/** The lumen mask and the decisions taken. */
struct LumenSegmentationResult
{
  LumenMaskImageType::Pointer Mask;
  /** Every air component of at least one voxel, largest first. */
  std::vector<LumenComponent> Components;
  /** Voxels of tagged fluid (and of the air-fluid layer) added to the lumen. */
  unsigned long FluidVoxels{ 0 };
  /** Voxels in the final mask. */
  unsigned long LumenVoxels{ 0 };
};

/** Segments the colon lumen of a CT colonography volume (the preprocessing stage of the paper's CAD
 * protocol, §6.1).
 *
 * 1. Air: BinaryThresholdImageFilter below AirThreshold.
 * 2. Connected components (ConnectedComponentImageFilter, face connectivity), sorted by size
 *    (RelabelComponentImageFilter).
 * 3. Components touching the in-plane image border are outside air; components below
 *    MinimumComponentVolume are dropped; of the rest, those whose largest inscribed ball (Maurer distance
 *    map on a coarse grid, SignedMaurerDistanceMapImageFilter) is wider than MaximumLumenRadius are
 *    dropped as lungs or stomach.
 * 4. With IncludeTaggedFluid: components above TaggedFluidThreshold that come within FluidContactDistance
 *    of the kept air, and the layer between the two, are added.
 *
 * The mask has the input's grid (size, spacing, origin, direction).  Throws itk::ExceptionObject with a
 * one-line message on a null or empty image or invalid parameters.  Deterministic for any thread count. */
LinesOfCurvature_EXPORT LumenSegmentationResult
SegmentColonLumen(const Image<float, 3> * image, const LumenSegmentationParameters & parameters = {});

/** One line per decision, for logs: "air component 1: 123456 voxels, 98765.4 mm3, kept". */
LinesOfCurvature_EXPORT std::string
                        DescribeLumenSegmentation(const LumenSegmentationResult & result);

} // end namespace LinesOfCurvature
} // end namespace itk

#endif
