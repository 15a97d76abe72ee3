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
#ifndef itkColonPhantomConditions_h
#define itkColonPhantomConditions_h

#include "LinesOfCurvatureCADExport.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Json {
class JsonValue;
} // end namespace Json
inline namespace PhantomGenerator {

/** Shape classes of the Paris classification that the phantom draws. */
enum class PolypShape
{
  Sessile,      ///< 0-Is: a dome; default phantom a spherical cap 0.8..1.2 radii high, randomized an ellipsoidal head
  Pedunculated, ///< 0-Ip: a head on a stalk (spherical in the default phantom)
  Flat,         ///< 0-IIa: a low plaque (flattened ellipsoid), elevation under 3 mm
  Lobulated     ///< a cluster of 2..4 overlapping lobes (randomized family only)
};

/** Noise texture of a randomized scan. */
enum class PhantomNoiseKind
{
  White, ///< independent voxels
  CTLike ///< a CT noise power spectrum: ramp times apodisation in-plane (a mid-frequency peak), the slice profile along
         ///< z
};

/** Reconstruction kernel class of a randomized scan. */
enum class PhantomKernel
{
  Smooth,   ///< soft-tissue kernel, wide point spread
  Standard, ///< standard body kernel
  Sharp     ///< edge-enhancing kernel: over- and undershoot next to every edge
};

/** Plane of the image grid (the slice normal is the third image axis). */
enum class PhantomPlane
{
  Axial,   ///< slices across the body's long axis (LPS z)
  Coronal, ///< slices stacked from anterior to posterior
  Sagittal ///< slices stacked from left to right
};

/** What a piece of stool is made of. */
enum class StoolComposition
{
  Untagged, ///< -100..+50 HU
  Tagged,   ///< oral contrast throughout, 300..1000 HU
  Coated    ///< untagged inside, a thin bright shell of contrast over part of the surface
};

/** Where a piece of stool lies. */
enum class StoolPlacement
{
  Dependent, ///< resting on the dependent wall (posterior supine, anterior prone)
  Adherent   ///< stuck to the wall anywhere around the circumference, touching it
};

/** The drawn attributes of one polyp of a randomized scan (where it sits is drawn by the model). */
struct PhantomPolypConditions
{
  PolypShape Shape{ PolypShape::Sessile };
  double     Diameter{ 8.0 }; ///< longest diameter of the head (or lobe cluster), 3..20 mm
  double     Protrusion{
    0.6
  }; ///< height of its top above the wall / diameter: 0.2..1 (sessile, lobulated), > 1 pedunculated, flat < 0.5
  double NeckFillet{
    1.0
  }; ///< radius of the fillet joining it to the wall, 0 (a sharp crease) .. 0.6 of the head radius, mm
  double                AxisRatio{ 1.0 };              ///< longest / shortest semi-axis of the head, 1..1.6
  double                MiddleRatio{ 1.0 };            ///< longest / middle semi-axis, 1..AxisRatio
  std::array<double, 4> Orientation{ { 1, 0, 0, 0 } }; ///< unit quaternion (w, x, y, z) of the head's axes
  double                HUOffset{ 10.0 };              ///< its attenuation relative to the wall's, -50..+100 HU
  unsigned int          Lobes{ 1 };                    ///< lobulated: 2..4; otherwise 1
  double                StalkLength{ 0 };              ///< pedunculated: 0.5..1.5 head radii, mm; otherwise 0
  double                StalkRadius{ 0 };              ///< pedunculated: 1.2 mm .. 0.45 head radius; otherwise 0
  double                FlatHeight{ 0 };               ///< flat: elevation 1.5..3 mm; otherwise 0
  /** A thin coat of oral contrast over the polyp's top (stratum fluid): its outer CoatThickness (0.3..1.5 mm; 0 =
   * none) at CoatHU (300..1000) within CoatHalfAngle (0.8..2.0 rad) of the wall's normal. */
  double CoatHU{ 0 };
  double CoatThickness{ 0 };
  double CoatHalfAngle{ 0 };
};

/** The drawn attributes of one piece of stool. */
struct PhantomStoolConditions
{
  StoolComposition Composition{ StoolComposition::Untagged };
  StoolPlacement   Placement{ StoolPlacement::Dependent };
  double           Diameter{ 6.0 };    ///< 3..16 mm
  double           HU{ 0.0 };          ///< untagged -100..+50, tagged 300..1000 HU
  unsigned int     Blobs{ 1 };         ///< 1: a perturbed sphere; 2..4: a union of blobs
  double           Wobble{ 0.1 };      ///< relative amplitude of the surface perturbation, 0..0.25
  unsigned int     AirInclusions{ 0 }; ///< bubbles of gas inside, 0..3
  double           CoatHU{ 0.0 };      ///< coated: the shell's attenuation, 400..1000 HU
  double           CoatThickness{ 0 }; ///< coated: 0.5..1.5 mm
  double           CoatHalfAngle{ 0 }; ///< coated: half angle of the coated cap, 0.8..2.2 rad
};

/** \brief Every condition of one randomized phantom scan: acquisition, anatomy, lesions and mimics.
 *
 * Drawn from a seed by DrawPhantomConditions within the ranges of a stratum; a ColonPhantomModel built
 * from them places the objects (from the same seed) and paints the scan.  All of them are written to the
 * truth as its "conditions" object (ConditionsToJson) and read back exactly (ConditionsFromJson).
 * Lengths in mm, attenuations in HU, angles in rad; physical coordinates are LPS. */
struct ColonPhantomConditions
{
  std::uint64_t Seed{ 1 };
  std::string   Stratum{ "standard" };
  std::string   GeneratorVersion;

  // Acquisition.
  PhantomPlane            Plane{ PhantomPlane::Axial };
  bool                    Prone{ false };     ///< patient prone (dependent wall anterior) instead of supine
  bool                    FeetFirst{ false }; ///< feet-first instead of head-first
  std::array<unsigned, 3> Size{
    { 0, 0, 0 }
  }; ///< voxels along the image axes (chosen to hold the segment, <= 30 M voxels)
  std::array<double, 3> Spacing{ { 0.7, 0.7, 1.0 } }; ///< pixel 0.5..0.9, pixel, slice spacing 0.5..3 mm (image axes)
  double                SliceThickness{ 1.0 };        ///< FWHM of the slice sensitivity profile, 0.5..3 mm
  PhantomKernel         Kernel{ PhantomKernel::Standard };
  double                PsfFwhm{ 1.0 }; ///< FWHM of the in-plane line spread function, 0.6..2 mm
  double Overshoot{ 0.0 }; ///< sharp kernel: the edge response's overshoot beyond the step, 0.08..0.25; else 0
  PhantomNoiseKind      NoiseKind{ PhantomNoiseKind::CTLike };
  double                NoiseHU{ 20.0 };  ///< standard deviation of the noise, 10..80 HU
  double                NoisePeak{ 0.3 }; ///< CT-like: frequency of the in-plane noise power peak, cycles/mm; white: 0
  std::array<double, 2> FieldOfView{ { 0, 0 } }; ///< half extents of the scanned box across the body (LPS x, y), mm

  // Body and tissue.
  double BodySemiAxisX{ 150.0 }; ///< half width of the elliptic body outline, 120..170 mm
  double BodySemiAxisY{ 115.0 }; ///< half depth, 95..135 mm
  double AirHU{ -1000.0 };
  double FatHU{ -100.0 };      ///< -120..-80 HU
  double WallHU{ 40.0 };       ///< colon wall and skin/muscle, 20..60 HU
  double WallThickness{ 2.5 }; ///< 1.5..3.5 mm

  // Colon segment.
  double SegmentLength{ 200.0 };         ///< extent of the centreline along z, mm (shorter for fine voxels)
  double LumenRadius{ 25.0 };            ///< mean lumen radius, 12..35 mm
  double LumenRadiusAmplitude{ 2.0 };    ///< slow variation, 0..4 mm
  double LumenRadiusWavelength{ 120.0 }; ///< mm
  double LumenRadiusPhase{ 0.0 };        ///< rad
  double NarrowingRadius{ 0.0 };         ///< radius of a collapsed stretch, 5..10 mm; 0 = none
  double NarrowingCentre{ 0.5 };         ///< its middle as a fraction of the centreline's length
  double NarrowingLength{ 25.0 };        ///< its length along the colon, 15..40 mm

  // Haustral folds.
  double       FoldGap[2]{ 18.0, 40.0 };     ///< spacing along the colon, mm
  double       FoldHeight[2]{ 2.0, 10.0 };   ///< mm (at most 0.4 of the local radius)
  double       FoldHalfWidth[2]{ 1.5, 4.5 }; ///< half thickness at the base, mm
  double       FoldKnobProbability{ 0.3 };   ///< chance that a fold carries a thickened knob
  unsigned int FoldTips{ 3 };                ///< fold ends swollen into polypoid tips

  // Lesions and mimics.
  std::vector<PhantomPolypConditions> Polyps;
  std::vector<PhantomStoolConditions> Stool;
  unsigned int                        Bumps{ 6 }; ///< low broad wall bumps
  bool                                RectalTube{ true };
  bool   RectalTubeOpen{ false }; ///< its air channel runs out of the body to the outside air
  double TubeHU{ 150.0 };         ///< plastic of the tube and balloon, 50..250 HU
  double BalloonDiameter{ 0.0 };  ///< inflated retention balloon near the tip, 14..26 mm; 0 = none
  bool   IleocecalValve{ false }; ///< a lipomatous lip-shaped bulge of the wall
  double ValveFatHU{ -100.0 };    ///< its core, -120..-80 HU
  double ValveLength{ 20.0 };     ///< its extent around the circumference, 14..28 mm
  double ValveHeight{ 7.0 };      ///< how far it stands into the lumen, 4..10 mm
  double FluidDepth{ 0.0 };       ///< tagged fluid pooled on the dependent wall, 3..15 mm; 0 = none
  double FluidHU{ 500.0 };        ///< 300..900 HU (stratum fluid: 300..1000)
  /** A stretch of the colon filled with tagged fluid from wall to wall (as behind a collapsed stretch), its middle at
   * FilledCentre (fraction of the centreline's length) and FilledLength long (20..50 mm; 0 = none). */
  double FilledLength{ 0.0 };
  double FilledCentre{ 0.5 };
};

/** One named stratum of the randomized family. */
struct PhantomStratum
{
  std::string Name;
  std::string Description; ///< one line
};

/** The named strata, in the order `polyp-cad phantom --list-strata` prints them: "any" draws one of those before
 * it from the seed; "fluid" (tagged fluid pools for the electronic cleansing) comes after it and is never drawn by
 * "any", so that the scans of every other stratum stay what they were. */
LinesOfCurvatureCAD_EXPORT const std::vector<PhantomStratum> &
                                 PhantomStrata();

/** Draws every condition of a randomized scan from `seed` within the ranges of `stratum` (a name of
 * PhantomStrata(); "any" draws the stratum from the seed too).  Deterministic: the same seed and stratum give
 * the same conditions on every platform.  The grid holds the body's cross-section (plus 12 mm) and a segment
 * of 150..260 mm; where that exceeds `maximumVoxels` (default 30 M; 1 M..100 M) the segment is shortened to
 * 110 mm, then the field of view narrowed (down to the colon plus 30 mm; the body is then cut), then the
 * segment shortened further (down to 70 mm).  A smaller budget gives quicker scans whose number of polyps and
 * later draws may differ.  Throws itk::ExceptionObject (one line naming the strata) for an unknown stratum. */
LinesOfCurvatureCAD_EXPORT ColonPhantomConditions
DrawPhantomConditions(std::uint64_t seed, const std::string & stratum, double maximumVoxels = 30.0e6);

/** Checks every condition against its range (the family's widest ranges); throws itk::ExceptionObject with
 * one line naming the first one outside. */
LinesOfCurvatureCAD_EXPORT void
CheckPhantomConditions(const ColonPhantomConditions & conditions);

/** The conditions as a JSON object (numbers to 17 significant digits: ConditionsFromJson gives them back
 * exactly). */
LinesOfCurvatureCAD_EXPORT JsonValue
ConditionsToJson(const ColonPhantomConditions & conditions);

/** Reads conditions written by ConditionsToJson; throws itk::ExceptionObject naming `context` and the member
 * on a missing or mistyped one. */
LinesOfCurvatureCAD_EXPORT ColonPhantomConditions
ConditionsFromJson(const JsonValue & json, const std::string & context);

/** The direction cosines (row-major 3 x 3, columns = image axes in LPS) of a plane and patient position.
 * Axial head-first supine is the identity; prone turns the patient half round the long axis, feet-first half
 * round the vertical. */
LinesOfCurvatureCAD_EXPORT std::array<double, 9>
                           PhantomDirection(PhantomPlane plane, bool prone, bool feetFirst);

LinesOfCurvatureCAD_EXPORT const char *
PhantomNoiseKindName(PhantomNoiseKind kind);
LinesOfCurvatureCAD_EXPORT const char *
PhantomKernelName(PhantomKernel kernel);
LinesOfCurvatureCAD_EXPORT const char *
PhantomPlaneName(PhantomPlane plane);
LinesOfCurvatureCAD_EXPORT const char *
StoolCompositionName(StoolComposition composition);
LinesOfCurvatureCAD_EXPORT const char *
StoolPlacementName(StoolPlacement placement);

} // end namespace PhantomGenerator
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
