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
#ifndef itkColonPhantomModel_h
#define itkColonPhantomModel_h

#include "itkColonPhantomConditions.h"

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace PhantomGenerator {

/** A small, portable pseudo-random generator (SplitMix64): the same sequence on every platform and
 * standard library, so that a phantom is the same for a seed everywhere. */
class LinesOfCurvatureCAD_EXPORT PortableRandom
{
public:
  explicit PortableRandom(std::uint64_t seed)
      : m_State(seed)
  {}
  /** The next 64 random bits. */
  std::uint64_t
  NextBits();
  /** Uniform in [0, 1). */
  double
  Uniform();
  /** Uniform in [a, b). */
  double
  Uniform(double a, double b);
  /** Standard normal (Box-Muller). */
  double
  Normal();

private:
  std::uint64_t m_State;
};

/** A 64-bit hash of (seed, i, j, k): the phantom's per-voxel noise comes from it, so that every voxel's
 * noise is fixed by the seed and the voxel's index, whatever the threading. */
LinesOfCurvatureCAD_EXPORT std::uint64_t
                           VoxelHash(std::uint64_t seed, std::int64_t i, std::int64_t j, std::int64_t k);

/** A standard normal number drawn from a hash (Box-Muller on two uniforms taken from it). */
LinesOfCurvatureCAD_EXPORT double
NormalFromHash(std::uint64_t hash);

/** Kinds of false-positive mimic in the phantom. */
enum class MimicKind
{
  StoolBall,       ///< untagged stool ball (-50..50 HU) resting on the dependent (posterior) wall
  TaggedStoolBall, ///< stool ball tagged with oral contrast (300..600 HU)
  FoldEnd,         ///< an end of a haustral fold (the fold's crescent tapers there)
  Bump,            ///< a low, broad bump of the wall (an ellipsoidal swelling 1..2 mm high)
  RectalTube,      ///< a rectal-tube-like hollow cylinder lying in the lumen near the rectal end
  CoatedStool,     ///< randomized family: untagged stool with a thin bright shell of contrast over part of it
  FoldKnob,        ///< randomized family: a thickened knob on a fold's crest, or a fold end swollen into a polypoid tip
  IleocecalValve,  ///< randomized family: a lipomatous lip-shaped bulge of the wall (fat inside)
  Balloon          ///< randomized family: the inflated retention balloon near the rectal tube's tip
};

LinesOfCurvatureCAD_EXPORT const char *
PolypShapeName(PolypShape shape);
LinesOfCurvatureCAD_EXPORT const char *
MimicKindName(MimicKind kind);

/** One polyp of the phantom's truth: physical LPS mm. */
struct PhantomPolyp
{
  int                   Id{ 0 };
  PolypShape            Shape{ PolypShape::Sessile };
  std::array<double, 3> Centre{};        ///< centre of the part that protrudes into the lumen (inside the tissue)
  double                Diameter{};      ///< across the polyp (head diameter for a pedunculated one), mm
  double                Height{};        ///< how far its top stands above the wall, mm
  std::array<double, 3> Base{};          ///< point of the undisturbed inner wall under the polyp
  std::array<double, 3> Axis{};          ///< unit vector from the wall into the lumen at the base
  double                HU{};            ///< its attenuation
  std::array<double, 3> HeadCentre{};    ///< centre of the head (or lobe cluster); randomized family
  int                   Condition{ -1 }; ///< randomized family: index into the conditions' Polyps
};

/** One mimic of the phantom's truth. */
struct PhantomMimic
{
  int                   Id{ 0 };
  MimicKind             Kind{ MimicKind::StoolBall };
  std::array<double, 3> Centre{}; ///< its centre (mm)
  double                Diameter{};
  double                HU{};              ///< its attenuation (for folds and bumps: the wall's)
  std::array<double, 3> End{};             ///< rectal tube only: the other end of its axis (Centre is one end)
  std::string           Detail;            ///< randomized family: stool placement, tube "open" / "closed", knob or tip
  std::vector<std::array<double, 3>> Path; ///< randomized rectal tube: its axis from the tip, out of the body when open
};

/** One haustral fold: a crescent ridge across part of the circumference. */
struct PhantomFold
{
  double                ArcLength{}; ///< position along the centreline, mm
  double                Height{};    ///< 3..8 mm
  double                HalfWidth{}; ///< half its base width along the colon, mm
  double                Angle{};     ///< angle of its middle around the centreline, rad
  double                HalfSpan{};  ///< half its angular extent, rad (a crescent of 120..240 degrees)
  std::array<double, 3> Crest{};     ///< the top of its middle, mm
};

/** The fold ranges of the default phantom: spacing 20..40 mm, height 3..8 mm, half width 2..3 mm. */
struct PhantomFoldRanges
{
  double Gap[2]{ 20.0, 40.0 };
  double Height[2]{ 3.0, 8.0 };
  double HalfWidth[2]{ 2.0, 3.0 };
  double MaximumHeightFraction{ 1e300 }; ///< height at most this fraction of the local lumen radius
};

/** Parameters of the phantom.  Lengths in mm, attenuations in HU. */
struct ColonPhantomParameters
{
  std::uint64_t           Seed{ 1 };
  unsigned int            NumberOfPolyps{ 8 };
  std::array<unsigned, 3> Size{ { 320, 320, 200 } };
  std::array<double, 3>   Spacing{ { 0.77, 0.77, 1.6 } };
  double                  NoiseSigma{ 20.0 };      ///< HU; 0 = noise-free
  double                  NoiseCorrelation{ 0.0 }; ///< in-plane Gaussian correlation length of the noise, mm; 0 = white
  double                  EdgeBlur{ 0.6 };         ///< sigma of the scanner's point spread, mm (> 0)
  double                  MinimumPolypDiameter{ 3.0 };
  double                  MaximumPolypDiameter{ 15.0 };
  unsigned int            NumberOfStoolBalls{ 4 };
  unsigned int            NumberOfBumps{ 3 };
  bool                    RectalTube{ true };
  double                  AirHU{ -1000.0 };
  double                  FatHU{ -100.0 };
  double                  SoftTissueHU{ 40.0 };
  double                  PolypHU{ 50.0 };
  double                  WallThickness{ 2.5 };
  double                  FluidDepth{ 0.0 }; ///< depth of tagged fluid pooled on the dependent wall, mm; 0 = none
  double                  FluidHU{ 450.0 };  ///< attenuation of the tagged fluid
};

/** \class ColonPhantomModel
 * \brief The scene of a synthetic CT colonography scan, as plain geometry: a colon segment with haustral
 * folds, polyps of the three Paris shapes and false-positive mimics, inside an abdomen.
 *
 * The volume is an axial scan (identity direction cosines) centred on the origin of the LPS frame.  The
 * abdomen is an elliptic cylinder along z (skin and muscle 8 mm at the soft-tissue value, fat inside),
 * surrounded by outside air.  The colon is a tube of air (lumen radius 20..30 mm, varying slowly along
 * it) around a smooth curved centreline running mostly along z, with rounded closed ends inside the
 * volume; its wall is WallThickness of soft tissue inside the fat.  Haustral folds (crescents 3..8 mm
 * high, every 20..40 mm, in three rows 120 degrees apart) narrow the lumen.  Polyps (sessile,
 * pedunculated, flat; MinimumPolypDiameter..MaximumPolypDiameter across, pedunculated and flat ones at
 * least 5 mm) sit on the wall between folds.  Mimics: stool balls on the posterior (dependent) wall, some
 * tagged; low wall bumps; the fold ends; a closed rectal-tube-like hollow cylinder near the rectal
 * (inferior) end.  These are the polyps and false candidates that the pre-detection of paper §6.1 meets.
 * Optionally (FluidDepth > 0) tagged fluid (FluidHU) fills the lumen below a horizontal air-fluid level
 * FluidDepth above the colon's most posterior (dependent, +y) wall point, as oral contrast pools in a
 * supine patient; polyps and mimics below the level stand in fluid instead of air.
 *
 * Every edge is partial-volume: a voxel takes the fraction of each object its blurred footprint covers,
 * computed from the signed distance d to the object's surface as erfc(d / (sqrt(2) s)) / 2 with
 * s = sqrt(EdgeBlur^2 + (sx^2 + sy^2 + sz^2) / 36) (point spread plus the mean box variance of a voxel).
 * Objects are painted from the outside in (air, body, fat, colon wall, lumen air, polyps and mimics).
 *
 * Everything is fixed by the seed through PortableRandom; the noise of a voxel is NormalFromHash of
 * VoxelHash(seed, index), optionally smoothed in-plane with a Gaussian of NoiseCorrelation mm and
 * rescaled to keep its standard deviation NoiseSigma; so the volume does not depend on how it is split
 * between threads.
 *
 * Speed: a coarse pass over blocks of 8 x 8 x 4 voxels finds the blocks near the colon and, for each, the
 * nearest centreline segment; only those voxels evaluate the colon's geometry, starting their nearest-point
 * search from that segment.
 *
 * Throws itk::ExceptionObject (one line) when the parameters are out of range or the volume is too small
 * to hold the colon with the requested polyps.
 *
 * The randomized family (the constructor from ColonPhantomConditions, drawn by DrawPhantomConditions) builds
 * the same kind of scene under conditions drawn from a seed: any pixel and slice spacing, slice thickness,
 * point spread (with the overshoot of a sharp kernel), CT-like correlated noise, supine or prone, head- or
 * feet-first, axial, coronal or sagittal grids (direction cosines), a lumen radius profile with collapsed
 * stretches, folds with knobs, polyps of four shapes with ellipsoidal heads, fillets and undercut necks,
 * irregular and coated stool with gas inside, a rectal tube with a balloon and an optionally open air
 * channel to the outside, an ileocecal-valve-like fatty lump (itkColonPhantomScene.cxx).  There the blur is
 * anisotropic: a surface whose normal n makes an angle with the slice direction t is blurred with
 * s(n)^2 = s_xy^2 (1 - (n.t)^2) + s_z^2 (n.t)^2 (s_xy from the PSF FWHM, s_z from the slice thickness); FillRow
 * gives the noise-free values and AddNoiseAndRound adds the noise to the whole volume and rounds to HU
 * integers.
 */
class LinesOfCurvatureCAD_EXPORT ColonPhantomModel
{
public:
  explicit ColonPhantomModel(const ColonPhantomParameters & parameters);
  /** A scan of the randomized family (checked by CheckPhantomConditions). */
  explicit ColonPhantomModel(const ColonPhantomConditions & conditions);
  ~ColonPhantomModel();

  /** True for a scan of the randomized family. */
  bool
  IsRandomized() const
  {
    return m_Scene != nullptr;
  }
  /** The conditions of a randomized scan; nullptr for the default phantom. */
  const ColonPhantomConditions *
  GetConditions() const;
  /** Direction cosines, row-major (columns are the image axes in LPS): the identity for the default phantom. */
  std::array<double, 9>
  GetDirection() const
  {
    return m_Direction;
  }
  /** +1 when the dependent wall is posterior (supine; LPS +y), -1 when anterior (prone). */
  double
  GetGravity() const
  {
    return m_Gravity;
  }

  const ColonPhantomParameters &
  GetParameters() const
  {
    return m_Parameters;
  }
  /** Physical position of voxel (0, 0, 0), mm. */
  std::array<double, 3>
  GetOrigin() const
  {
    return m_Origin;
  }

  const std::vector<PhantomPolyp> &
  GetPolyps() const
  {
    return m_Polyps;
  }
  const std::vector<PhantomMimic> &
  GetMimics() const
  {
    return m_Mimics;
  }
  const std::vector<PhantomFold> &
  GetFolds() const
  {
    return m_Folds;
  }
  /** Centreline samples (mm), about 1 mm apart. */
  const std::vector<std::array<double, 3>> &
  GetCentreline() const
  {
    return m_Centre;
  }
  /** Lumen radius (without folds) at arc length s, mm. */
  double
  LumenRadius(double s) const;
  /** The y (LPS, posterior) of the air-fluid level; fluid lies at larger y (supine) or smaller y (prone,
   * GetGravity() < 0).  Without fluid: +infinity. */
  double
  GetFluidLevel() const
  {
    return m_FluidLevel;
  }
  /** Length of the centreline, mm. */
  double
  GetLength() const
  {
    return m_Arc.back();
  }
  /** The undisturbed inner wall (no folds, polyps or mimics) at arc length s and angle theta around the
   * centreline; `inward` (if given) receives the unit direction from there towards the centreline. */
  std::array<double, 3>
  WallPoint(double s, double theta, std::array<double, 3> * inward) const;

  /** The noise-free attenuation at a physical point (HU); the slow path, for tests and probes. */
  double
  EvaluateNoiseFree(const std::array<double, 3> & point) const;

  /** Fills one row of the volume: voxels (i0 .. i0 + count - 1, j, k), in HU; noise included except in a
   * randomized scan, whose noise AddNoiseAndRound adds. */
  void
  FillRow(long i0, long j, long k, long count, float * out) const;

  /** Randomized scans: adds the noise to the whole volume (size of the conditions, x fastest) and rounds every
   * voxel to whole HU, with up to `workUnits` threads (the result does not depend on them).  Does nothing for
   * the default phantom. */
  void
  AddNoiseAndRound(float * volume, unsigned int workUnits) const;

  /** The truth as JSON (mm, HU, LPS):
   * `{"generator", "seed", "size":[nx,ny,nz], "spacing":[..], "origin":[..], "direction":[9 numbers],
   * "noise_hu", "hu":{"air","fat","soft_tissue","polyp"}, "lumen_radius_mm":[min,max],
   * "polyps":[{"id","shape":"sessile|pedunculated|flat","centre":[x,y,z],"diameter","height","base":[..],
   * "axis":[..],"submerged"}], "fluid_level_y" (null without fluid),
   * "mimics":[{"id","kind":"stool|tagged_stool|fold_end|bump|rectal_tube","centre":[..], "diameter","hu"(,"end":[..]
   * for the tube)}], "folds":[{"arc_length","height","half_width","angle", "half_span","crest":[..]}],
   * "centreline":[[x,y,z], ... every 5 mm]}`. */
  std::string
  TruthJson() const;
  /** Writes TruthJson() atomically. */
  void
  WriteTruthJson(const std::string & fileName) const;

private:
  /** A polyp or mimic as it is painted. */
  struct Object
  {
    int                   Type{ 0 };    // 0 sphere, 1 ellipsoid, 2 head on a stalk, 3 hollow closed tube
    std::array<double, 3> C{};          // centre (sphere, ellipsoid, head) or first end (tube)
    std::array<double, 3> E{};          // stalk foot (2) or second end (3)
    std::array<double, 3> Axis{};       // ellipsoid axis
    double                Radius{ 0 };  // sphere / head / ellipsoid across-axis semi-axis / tube outer radius
    double                Radius2{ 0 }; // ellipsoid along-axis semi-axis, stalk radius, tube inner radius
    double                HU{ 0 };
    std::array<double, 3> Lo{}, Hi{}; // bounding box (mm) including the blur margin
  };
  struct TubePoint
  {
    double      R{ 0 };     // distance from the centreline
    double      S{ 0 };     // arc length of the nearest point
    double      Theta{ 0 }; // angle around the centreline
    bool        Cap{ false };
    std::size_t Segment{ 0 }; // the nearest centreline segment
    double      U{ 0 };       // where on it (0..1)
  };
  struct Scene; // the randomized family's objects, blur and noise (itkColonPhantomScene.cxx)

  void
  BuildCentreline(PortableRandom & random);
  void
  TraceCentreline(PortableRandom & random, const double room[2]);
  void
  PlaceFolds(PortableRandom & random, const PhantomFoldRanges & ranges);
  void
  PlacePolyps(PortableRandom & random);
  void
  PlaceMimics(PortableRandom & random);
  void
  BuildBlocks();

  double
  ThetaOfDirection(double s, const std::array<double, 3> & direction) const;
  std::size_t
  NearestSegmentBruteForce(const std::array<double, 3> & p, double * distance) const;
  TubePoint
  Tube(const std::array<double, 3> & p, std::size_t & hint) const;
  double
  FoldSum(double s, double theta, double * dds, double * ddtheta) const;
  double
  Fraction(double signedDistance) const;
  double
  ObjectDistance(const Object & o, const std::array<double, 3> & p) const;
  double
  ValueAt(const std::array<double, 3> & p, bool nearColon, std::size_t hint) const;
  bool
  IsFree(const std::array<double, 3> & c, double radius) const;
  // The randomized family (itkColonPhantomScene.cxx).
  void
  BuildScene(PortableRandom & random);
  void
  PlaceSceneRectalTube(PortableRandom & random);
  void
  PlaceSceneValve(PortableRandom & random);
  void
  PlaceScenePolyps(PortableRandom & random);
  void
  PlaceSceneStool(PortableRandom & random);
  void
  PlaceSceneBumps(PortableRandom & random);
  void
  PlaceSceneFoldKnobs(PortableRandom & random);
  void
  AddMimic(MimicKind                     kind,
           const std::array<double, 3> & centre,
           double                        diameter,
           double                        hu,
           const std::string &           detail);
  std::array<double, 3>
  WallFrame(double                  s,
            double                  theta,
            std::array<double, 3> * inward,
            std::array<double, 3> * along,
            std::array<double, 3> * around) const;
  void
  BuildSceneBlocks();
  double
  SceneValueAt(const std::array<double, 3> & p, bool nearColon, std::size_t hint) const;
  double
  FluidLevelFromDepth(double depth) const;
  /** Whether a point lies under the fluid: below the level, or in the filled stretch. */
  bool
  FluidAt(const std::array<double, 3> & p) const;
  /** "under", "at", "above" the fluid (by its base and top), or "dry" in a scan without fluid. */
  std::string
  FluidPosition(const PhantomPolyp & polyp) const;
  std::string
  SceneTruthJson() const;

  ColonPhantomParameters             m_Parameters;
  std::array<double, 3>              m_Origin{};
  double                             m_Blur{ 1.0 };
  double                             m_BodyA{ 0 }, m_BodyB{ 0 };
  double                             m_R0{ 25 }, m_RAmplitude{ 0 }, m_RWave{ 100 }, m_RPhase{ 0 };
  double                             m_MaxRadius{ 30 };
  std::array<double, 2>              m_Amp{}, m_Wave{}, m_Phase{};
  double                             m_Z0{ 0 }, m_Z1{ 0 };
  std::vector<std::array<double, 3>> m_Centre, m_Tangent, m_Normal, m_Binormal;
  std::vector<double>                m_Arc;
  std::vector<PhantomFold>           m_Folds;
  std::vector<PhantomPolyp>          m_Polyps;
  std::vector<PhantomMimic>          m_Mimics;
  std::vector<Object>                m_Objects;
  std::array<long, 3>                m_Blocks{};
  std::vector<std::int32_t>          m_BlockHint; // nearest segment of a block near the colon, -1 far
  std::vector<float>                 m_FractionTable;
  std::vector<double>                m_NoiseKernelX, m_NoiseKernelY;
  std::uint64_t                      m_NoiseSeed{ 0 };
  double                             m_FluidLevel{ 1e300 };
  double                             m_FilledArc{ 0.0 }; ///< arc length of the filled stretch's middle
  std::array<double, 9>              m_Direction{ { 1, 0, 0, 0, 1, 0, 0, 0, 1 } };
  double                             m_Gravity{ 1.0 };
  double                             m_HalfExtent[3]{ 0, 0, 0 }; // of the scanned box along LPS x, y, z
  double                             m_NarrowRadius{ 0 }, m_NarrowCentre{ 0 }, m_NarrowLength{ 0 };
  std::shared_ptr<Scene>             m_Scene;
};

} // end namespace PhantomGenerator
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
