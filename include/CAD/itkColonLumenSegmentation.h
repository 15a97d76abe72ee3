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

#include "LinesOfCurvatureCADExport.h"
#include "itkImage.h"

#include <array>
#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Lumen {

/** One byte per voxel: 1 inside the colon lumen, 0 elsewhere. */
using LumenMaskImageType = Image<unsigned char, 3>;

/** Parameters of SegmentColonLumen.  Every length and volume is physical (mm, mm^3), every intensity
 * in HU; none depends on the image's orientation, direction cosines or voxel size. */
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
  /** Cell size of the coarse grid on which the inscribed radius and the body outline are measured.
   * Default 3 mm; > 0. */
  double CoarseCellSize{ 3.0 };
  /** Voxels at or above this value are the patient's tissue when the body outline is found (fat is about
   * -100 HU, skin and muscle 20-60 HU, a catheter's plastic 50-250 HU; air and lung lie below -800 HU).
   * Default -500 HU; must lie above AirThreshold and below 0 HU. */
  double BodyThreshold{ -500.0 };
  /** Gaps in the body's outline narrower than about twice this are closed before the outline is filled
   * (a morphological closing of the tissue with a disc of this radius in each transverse plane): the air
   * channel of a rectal catheter, 2-7 mm across, that runs through the skin is one.  Default 7 mm (a
   * 7 mm channel covers up to three cells of the coarse grid); 0..30 mm, 0 closes nothing. */
  double BodyGapRadius{ 7.0 };
  /** An air body that reaches outside the body (a colon joined to the outside air, or to air at the image's
   * border, through a catheter's channel) is cut this deep under the body's outline: what lies deeper stays
   * a candidate for the lumen, the rest is outside air.  A catheter's stub standing out of the skin (up to
   * twice this across) is never that deep, so the cut lies under the skin.  Default 8 mm (the colon's air
   * lies deeper: under the skin, muscle or fat, and its own wall); 1..30 mm. */
  double CutDepth{ 8.0 };
  /** A part cut from an air body that reaches the outside is kept only when its largest inscribed ball has
   * at least this radius (and it passes the size and thickness tests): air in closed gaps of the outline
   * (skin folds, the gluteal cleft), a catheter's channel and air under the skin are thinner; the colon,
   * 4-9 cm across, is not.  Measured like MaximumLumenRadius.  Default 8 mm; >= 0 (0 switches the test
   * off). */
  double MinimumCutRadius{ 8.0 };
  /** When true, components touching the two faces of the image across the body's long axis (the first
   * and last slice of an axial scan) are dropped as well.  By default they are kept: the scan range may
   * cut the rectum or the caecum.  Default false. */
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
  OutsideAir = 1, ///< outside the body, or the part of an air body outside the cut (CutDepth)
  TooSmall = 2,   ///< below MinimumComponentVolume
  TooThick = 3,   ///< inscribed radius above MaximumLumenRadius (lungs, stomach)
  TooThin = 4     ///< a part cut from outside air whose inscribed radius is below MinimumCutRadius
};

/** "kept", "outside-air", "too-small", "too-thick", "too-thin". */
LinesOfCurvatureCAD_EXPORT const char *
LumenComponentDecisionName(LumenComponentDecision decision);

/** One connected air component and what was decided about it. */
struct LumenComponent
{
  unsigned long          Voxels{ 0 };
  double                 VolumeMM3{ 0.0 };
  double                 InscribedRadiusMM{ 0.0 }; ///< 0 when not measured (dropped before the test)
  LumenComponentDecision Decision{ LumenComponentDecision::Kept };
  /** 0 for an air component as found; otherwise this is a part cut from the air component of that index
   * (1-based), which reached outside the body: its air deeper than CutDepth under the outline. */
  unsigned int CutFrom{ 0 };
  /** Some of its air lies outside the body's outline (for an air component as found; false for a part). */
  bool ReachesOutside{ false };
};

/** Where a kept part was cut from air that reaches outside the body: the cross-section between the part
 * and the rest of its air component (about CutDepth under the body's outline).  The area is that of the
 * voxel faces between the two, so a channel running obliquely through the grid gives more than its
 * cross-section: a rectal catheter's open channel gives 2-70 mm^2. */
struct LumenCut
{
  std::array<double, 3> Centre{ { 0.0, 0.0, 0.0 } }; ///< centroid of the cross-section, physical (LPS) mm
  double                AreaMM2{ 0.0 };              ///< area of the faces on the cut, mm^2
  unsigned int          Component{ 0 };              ///< the kept part (1-based index into Components)
  unsigned int          CutFrom{ 0 };                ///< the air component it was cut from (1-based)
};

/** The lumen mask and the decisions taken. */
struct LumenSegmentationResult
{
  LumenMaskImageType::Pointer Mask;
  /** Every air component of at least one voxel, largest first; then the parts cut from those that reach
   * outside the body (CutFrom > 0), in the order of their air component, largest first. */
  std::vector<LumenComponent> Components;
  /** Every cut between a kept part and the air outside it, by part, largest cross-section first; empty
   * when no kept air reached outside the body. */
  std::vector<LumenCut> Cuts;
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
 * 3. The body: tissue (at or above BodyThreshold) on a coarse grid (cells of about CoarseCellSize mm), in
 *    each transverse plane (the planes across the image axis closest to the patient's long axis, LPS z, so
 *    the same planes in physical space for an axial, coronal or sagittal grid) closed by a disc of
 *    BodyGapRadius (BinaryDilateImageFilter, BinaryErodeImageFilter) and filled: outside the body is the air
 *    where a plane meets the image's border, and what that air reaches through cells that are not closed
 *    tissue.  Air inside the body's outline - the lumen, a rectum or caecum cut by the first or last slice,
 *    the lungs - is inside, whatever face of the image it touches; where the field of view cuts the body,
 *    the tissue at the border is inside too.
 * 4. Components that reach outside the body but never lie deeper than CutDepth inside it are outside
 *    air.  A component that does both (a colon joined to the outside air or the image border
 *    by a catheter's channel) is cut: its air deeper than CutDepth inside the body is split into parts
 *    (ConnectedComponentImageFilter on its bounding box), each part is judged like a component (size,
 *    thickness) and kept only with an inscribed radius of at least MinimumCutRadius; the rest is outside
 *    air, and every cut of a kept part is reported (LumenSegmentationResult::Cuts).
 * 5. Components below MinimumComponentVolume are dropped; of the rest, those whose largest inscribed ball
 *    (Maurer distance map on the coarse grid, SignedMaurerDistanceMapImageFilter) is wider than
 *    MaximumLumenRadius are dropped as lungs or stomach.
 * 6. With IncludeTaggedFluid: components above TaggedFluidThreshold that come within FluidContactDistance
 *    of the kept air, and the layer between the two, are added.
 *
 * The mask has the input's grid (size, spacing, origin, direction); a permuted or flipped grid of the same
 * scan gives the same mask in physical space (up to the coarse grid's cells at a cut).  Throws
 * itk::ExceptionObject with a one-line message on a null or empty image, invalid parameters, or buffers
 * beyond the memory budget (itkMemoryBudget.h).  Deterministic for any thread count. */
LinesOfCurvatureCAD_EXPORT LumenSegmentationResult
SegmentColonLumen(const Image<float, 3> * image, const LumenSegmentationParameters & parameters = {});

/** One line per decision, for logs: "air component 1: 123456 voxels, 98765.4 mm3, kept"; a part cut from
 * air that reaches the outside says so, and each cut has a line with its place and area. */
LinesOfCurvatureCAD_EXPORT std::string
                           DescribeLumenSegmentation(const LumenSegmentationResult & result);

/** Why no lumen was kept, on one line without a final full stop, for error messages.  It names the largest
 * air component that lies inside the body's outline at least in part, and its fate: "the largest air
 * component inside the body (1500.0 mm3) was dropped as too small (below 2000.0 mm3)"; for one that also
 * reaches outside the outline, the fate of its largest part cut deeper than CutDepth ("... its largest part
 * more than 8.0 mm inside (7324.0 mm3) was dropped as too thin (inscribed radius 7.5 mm, below 8.0 mm)").
 * When every component lies outside the body, or there is no air at all, it says so.  `parameters` are
 * those of the segmentation (their values are quoted).  For a result with a lumen it counts the components
 * kept. */
LinesOfCurvatureCAD_EXPORT std::string
DescribeMissingLumen(const LumenSegmentationResult & result, const LumenSegmentationParameters & parameters = {});

} // end namespace Lumen
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
