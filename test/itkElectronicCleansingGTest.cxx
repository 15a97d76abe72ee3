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
// Electronic cleansing on analytic three-material scenes: an air tube in tissue with tagged fluid pooled below a
// horizontal level (posterior, +y in LPS), polyps under, at and above it, a contrast coat, tagged stool, a vessel
// with a contrast bolus behind the wall, and a volume of contrast only.  Each scene is rendered as the blur of its
// materials (air, tissue, contrast), so every boundary, and the line where the three meet, has partial volume.
#include "itkColonLumenSegmentation.h"
#include "itkColonPhantomImageSource.h"
#include "itkElectronicCleansing.h"
#include "itkElectronicCleansingImageFilter.h"
#include "itkGaussianDerivativeField.h"
#include "itkIsoSurfaceEvaluator.h"
#include "itkPolypCadPipeline.h"
#include "itkPolypCandidateDetector.h"
#include "itkSurfaceCurvatureMath.h"
#include "itkVolumeGeometryFromImage.h"
#include "itkColonTestScenes.h"

#include "gtest/gtest.h"
#include "itkCommand.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkMultiThreaderBase.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>
#include <vector>

using namespace itk::LinesOfCurvatureTest;
namespace loc = itk::LinesOfCurvature;

namespace {

constexpr double Pi = 3.14159265358979323846;

double
Phi(double z)
{
  return 0.5 * std::erfc(-z / std::sqrt(2.0));
}

/** A tube scene with tagged material: fluid below the level y = Level (inside the lumen), contrast spheres
 * (tagged stool, or a vessel's bolus when they lie in the tissue), and a coat of contrast over a bump. */
struct TaggedScene
{
  TubeScene Tube;
  double    Level{ 1e9 }; ///< fluid where y > Level (LPS: posterior); 1e9 = none
  double    ContrastHU{ 500.0 };
  struct Blob
  {
    Point3 Centre;
    double Radius;
    double HU;
  };
  std::vector<Blob> Blobs;   ///< contrast spheres (anywhere)
  std::vector<Blob> Vessels; ///< contrast cylinders along z through (x, y) of Centre
  double            CoatThickness{ 0.0 };
  int               CoatBump{ -1 }; ///< which bump carries the coat (in the lumen, outside its tissue)

  ImageType::Pointer
  Render(const Grid & grid, std::uint64_t seed = 1) const
  {
    const double w = Tube.EdgeWidth, a = Tube.AirHU, t = Tube.TissueHU;
    Shape        s;
    s.Phi = [this](const Point3 & p) { return Tube.Phi(p); };
    s.TruthAt = [](const Point3 &) { return Truth{}; };
    auto         image = itk::LinesOfCurvatureTest::Render(s, grid, w, a, t, 0.0, seed);
    NormalNoise  random(seed);
    float *      buffer = image->GetBufferPointer();
    const size_t n = image->GetLargestPossibleRegion().GetNumberOfPixels();
    for (size_t o = 0; o < n; ++o)
    {
      const auto           index = image->ComputeIndex(static_cast<itk::OffsetValueType>(o));
      ImageType::PointType q;
      image->TransformIndexToPhysicalPoint(index, q);
      const Point3 p = { { q[0], q[1], q[2] } };
      const double tissue = Phi(-Tube.Phi(p) / w); // tissue fraction
      double       lumen = 1.0 - tissue;
      double       v = a + (t - a) * tissue;
      if (Level < 1e8)
      {
        // inside the tube only (not the air around the body)
        const double inTube =
          Phi((Tube.TubeRadius + 4.0 - std::hypot(p[0] - Tube.TubeAxis[0], p[1] - Tube.TubeAxis[1])) / w);
        const double fluid = lumen * inTube * Phi((p[1] - Level) / w);
        v += (ContrastHU - a) * fluid;
      }
      if (CoatBump >= 0 && CoatThickness > 0.0)
      {
        const auto & b = Tube.Bumps[static_cast<size_t>(CoatBump)];
        const Point3 c = Tube.BumpCentre(b);
        const double r = std::hypot(p[0] - c[0], p[1] - c[1], p[2] - c[2]);
        // the shell between the bump's surface and CoatThickness above it, on the air side only
        const double shell = Phi((0.5 * b.Diameter + CoatThickness - r) / w) - Phi((0.5 * b.Diameter - r) / w);
        v += (ContrastHU - a) * std::max(0.0, std::min(lumen, shell));
      }
      for (const auto & blob : Blobs)
      {
        const double f =
          Phi((blob.Radius - std::hypot(p[0] - blob.Centre[0], p[1] - blob.Centre[1], p[2] - blob.Centre[2])) / w);
        v = v + f * (blob.HU - v);
      }
      for (const auto & vessel : Vessels)
      {
        const double f = Phi((vessel.Radius - std::hypot(p[0] - vessel.Centre[0], p[1] - vessel.Centre[1])) / w);
        v = v + f * (vessel.HU - v);
      }
      buffer[o] = static_cast<float>(v + Tube.Noise * random.Next());
    }
    return image;
  }
};

TubeScene
SmallTube()
{
  TubeScene tube;
  tube.TubeRadius = 14.0;
  tube.BodyRadius = 24.0;
  tube.EdgeWidth = 1.0;
  tube.Noise = 15.0;
  return tube;
}

Grid
SceneGrid()
{
  return CentredGrid(52.0, 40.0, { { 0.7, 0.7, 1.0 } });
}

loc::LumenMaskImageType::Pointer
Lumen(const ImageType * image)
{
  loc::LumenSegmentationParameters p;
  p.MinimumComponentVolume = 500.0;
  return loc::SegmentColonLumen(image, p).Mask;
}

// The radius along the ray from the tube's axis at angle `angle` (z fixed) where the CAD's smoothed field
// (sigma 2 mm) crosses -650 HU going outward from the lumen, or NaN.
double
WallRadius(const loc::IsoSurfaceEvaluator & evaluator, double angle, double z, double from, double to)
{
  double previous = std::numeric_limits<double>::quiet_NaN();
  for (double r = from; r <= to; r += 0.05)
  {
    const std::array<double, 3> p = { { r * std::cos(angle), r * std::sin(angle), z } };
    const double                v = evaluator.Value(p) + 650.0;
    if (!std::isnan(previous) && previous < 0.0 && v >= 0.0)
    {
      return r - 0.05 * v / (v - previous);
    }
    previous = v;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

struct Field
{
  explicit Field(const ImageType * image)
      : Geometry(loc::MakeVolumeGeometry(image))
      , Derivatives(image->GetBufferPointer(), Geometry, 2.0)
      , Evaluator(Derivatives)
  {}
  loc::VolumeGeometry          Geometry;
  loc::GaussianDerivativeField Derivatives;
  loc::IsoSurfaceEvaluator     Evaluator;
};

// k1, k2 at the top of a bump: the -650 HU surface point on the bump's axis.
std::array<double, 2>
CapCurvatures(const ImageType * image, const TubeScene & tube, const SceneBump & bump)
{
  const Field  f(image);
  const Point3 c = tube.BumpCentre(bump);
  const double u[2] = { std::cos(bump.Angle), std::sin(bump.Angle) };
  const double r0 = std::hypot(c[0], c[1]) - 0.5 * bump.Diameter; // the top, from the axis
  const double r = WallRadius(f.Evaluator, bump.Angle, bump.Z, r0 - 4.0, r0 + 3.0);
  EXPECT_FALSE(std::isnan(r));
  const std::array<double, 3> p = { { r * u[0], r * u[1], bump.Z } };
  const auto                  g = f.Evaluator.Evaluate(p);
  return { { g.K1, g.K2 } };
}

} // namespace

// The wall under the fluid keeps its place: along rays from the axis into the submerged half, the cleansed
// volume's -650 HU surface (CAD smoothing, 2 mm) lies within 0.5 mm of the same scene's wall without fluid; the
// air-fluid level itself leaves no surface; nothing is changed far from the contrast.
TEST(ElectronicCleansing, SubmergedWallKeepsItsPlaceAndTheLevelLeavesNoSurface)
{
  TaggedScene wet;
  wet.Tube = SmallTube();
  wet.Level = 4.0; // 10 mm of fluid at the bottom of a 14 mm tube
  TaggedScene dry = wet;
  dry.Level = 1e9;
  const auto grid = SceneGrid();
  const auto wetImage = wet.Render(grid, 3);
  const auto dryImage = dry.Render(grid, 3);
  const auto lumen = Lumen(wetImage);

  const auto result = loc::CleanseTaggedMaterial(wetImage, lumen);
  std::cout << loc::DescribeCleansing(result);
  ASSERT_TRUE(result.AnyCleansed());
  EXPECT_NEAR(result.MeasuredBlurSigma, wet.Tube.EdgeWidth, 0.3);
  // The fluid: the circular segment of the tube below y = 4 over the image's length, about 40 mm x 151 mm^2.
  const double h = wet.Tube.TubeRadius - wet.Level, R = wet.Tube.TubeRadius;
  const double segment = R * R * std::acos((R - h) / R) - (R - h) * std::sqrt(2.0 * R * h - h * h);
  EXPECT_NEAR(result.CleansedVolumeMM3, segment * 40.7, 0.15 * segment * 40.7);

  const Field cleansed(result.Image);
  const Field reference(dryImage);
  const Field raw(wetImage);
  double      worst = 0.0, sum = 0.0, worstRaw = 0.0;
  int         n = 0, missingRaw = 0;
  for (double z = -10.0; z <= 10.0; z += 5.0)
  {
    for (double angle = 0.05 * Pi; angle <= 0.95 * Pi; angle += 0.05 * Pi)
    {
      const double rc = WallRadius(cleansed.Evaluator, angle, z, 2.0, 19.0);
      const double rd = WallRadius(reference.Evaluator, angle, z, 2.0, 19.0);
      ASSERT_FALSE(std::isnan(rd));
      ASSERT_FALSE(std::isnan(rc)) << "no wall at angle " << angle << ", z " << z;
      worst = std::max(worst, std::abs(rc - rd));
      if (std::abs(rc - rd) > 0.3)
      {
        std::cout << "  angle " << angle << " z " << z << ": cleansed " << rc << " dry " << rd << std::endl;
      }
      sum += std::abs(rc - rd);
      ++n;
      const double rr = WallRadius(raw.Evaluator, angle, z, 2.0, 19.0);
      if (std::isnan(rr) || std::abs(rr - rd) > 1.0)
      {
        ++missingRaw;
      }
      else
      {
        worstRaw = std::max(worstRaw, std::abs(rr - rd));
      }
    }
  }
  std::cout << "submerged half of the wall: mean |cleansed - dry| " << sum / n << " mm, worst " << worst
            << " mm; without cleansing " << missingRaw << " of " << n << " rays find no wall within 1 mm of it"
            << std::endl;
  EXPECT_LE(worst, 0.5);
  EXPECT_LE(sum / n, 0.2);
  EXPECT_GT(missingRaw, n / 2); // what cleansing is for: under the fluid there is no -650 HU wall at its place

  // The level: straight down the middle of the lumen the cleansed field stays air until the wall.
  double highest = -2000.0;
  for (double y = -8.0; y <= 11.0; y += 0.1)
  {
    for (double x : { -6.0, 0.0, 6.0 })
    {
      highest = std::max(highest, cleansed.Evaluator.Value({ { x, y, 0.0 } }));
    }
  }
  std::cout << "highest smoothed value across the level: " << highest << " HU" << std::endl;
  EXPECT_LT(highest, -800.0);

  // Far from the contrast (the upper half of the tube and the body around it) voxels are left bit for bit.
  const float * in = wetImage->GetBufferPointer();
  const float * out = result.Image->GetBufferPointer();
  size_t        changedAbove = 0;
  for (size_t o = 0; o < wetImage->GetLargestPossibleRegion().GetNumberOfPixels(); ++o)
  {
    ImageType::PointType q;
    wetImage->TransformIndexToPhysicalPoint(wetImage->ComputeIndex(static_cast<itk::OffsetValueType>(o)), q);
    if (q[1] < wet.Level - 6.0 && in[o] != out[o])
    {
      ++changedAbove;
    }
  }
  EXPECT_EQ(changedAbove, 0u);
}

// A polyp under the fluid keeps its principal curvatures within 10 % of the same polyp in air, and the CAD's
// pre-detection finds it (not without cleansing); polyps at and above the level are found as well, and the
// level itself gives no candidate.
TEST(ElectronicCleansing, PolypsUnderAtAndAboveTheLevelKeepTheirShape)
{
  TaggedScene wet;
  wet.Tube = SmallTube();
  wet.Level = 3.0;
  SceneBump under, at, above;
  under.Angle = 0.5 * Pi; // the bottom: y = 14, 11 mm under the level
  under.Z = -10.0;
  under.Diameter = 8.0;
  at.Angle = std::asin(3.0 / 14.0); // the wall meets the level here
  at.Z = 2.0;
  at.Diameter = 8.0;
  above.Angle = -0.5 * Pi; // the top
  above.Z = 12.0;
  above.Diameter = 8.0;
  wet.Tube.Bumps = { under, at, above };
  TaggedScene dry = wet;
  dry.Level = 1e9;
  const auto grid = SceneGrid();
  const auto wetImage = wet.Render(grid, 5);
  const auto dryImage = dry.Render(grid, 5);
  const auto lumen = Lumen(wetImage);
  const auto result = loc::CleanseTaggedMaterial(wetImage, lumen);
  std::cout << loc::DescribeCleansing(result);
  ASSERT_TRUE(result.AnyCleansed());

  const auto wetK = CapCurvatures(result.Image, wet.Tube, under);
  const auto dryK = CapCurvatures(dryImage, dry.Tube, under);
  std::cout << "polyp under fluid: k1 " << wetK[0] << " k2 " << wetK[1] << " 1/mm; in air " << dryK[0] << " " << dryK[1]
            << std::endl;
  EXPECT_GT(dryK[1], 0.05);
  EXPECT_NEAR(wetK[0], dryK[0], 0.1 * dryK[0]);
  EXPECT_NEAR(wetK[1], dryK[1], 0.1 * dryK[1]);

  using DetectorType = itk::PolypCandidateDetector<ImageType>;
  auto detect = [](const ImageType * image, const loc::LumenMaskImageType * mask) {
    auto detector = DetectorType::New();
    detector->SetInput(image);
    detector->SetLumenMask(mask);
    detector->Update();
    return detector->GetCandidates();
  };
  auto near = [](const std::vector<itk::LinesOfCurvature::PolypCandidate> & candidates, const Point3 & p) {
    for (const auto & c : candidates)
    {
      if (std::hypot(c.Center[0] - p[0], c.Center[1] - p[1], c.Center[2] - p[2]) < 6.0)
      {
        return true;
      }
    }
    return false;
  };
  const auto found = detect(result.Image, result.Lumen);
  const auto uncleansed = detect(wetImage, lumen);
  for (const auto & b : { under, at, above })
  {
    const Point3 c = wet.Tube.BumpCentre(b);
    EXPECT_TRUE(near(found, c)) << "no candidate on the polyp at angle " << b.Angle;
  }
  EXPECT_FALSE(near(uncleansed, wet.Tube.BumpCentre(under)));
  std::cout << found.size() << " candidates after cleansing, " << uncleansed.size() << " before" << std::endl;
  // Every candidate is one of the polyps: none on the level or where it meets the wall.
  for (const auto & c : found)
  {
    bool onPolyp = false;
    for (const auto & b : { under, at, above })
    {
      const Point3 p = wet.Tube.BumpCentre(b);
      onPolyp = onPolyp || std::hypot(c.Center[0] - p[0], c.Center[1] - p[1], c.Center[2] - p[2]) < 6.0;
    }
    EXPECT_TRUE(onPolyp) << "a candidate at (" << c.Center[0] << ", " << c.Center[1] << ", " << c.Center[2] << ")";
  }
}

// The features of a polyp under fluid are those of the same polyp in air.  Its interior is not cleansed away (the
// tissue side of a tissue-contrast boundary takes its contrast fraction from the voxel's own value, not from a
// smoothed one that would reach deeper than the contrast did): its mean within 20 HU of the dry polyp's.  And the CAD
// measures the scanner's noise, not the cleansing's air: the polyp has only cleansed air in front of it (values of
// the cleansing's model, the noise clipped at the air's level), so its noise is the lumen air's over the scan (within
// 15 % of the scene's noise), and its texture, the interior's spread over that noise, is within 30 % of the dry
// polyp's.
TEST(ElectronicCleansing, FeaturesOfAPolypUnderFluidUseTheScannersNoise)
{
  TaggedScene wet;
  wet.Tube = SmallTube();
  wet.Level = 3.0;
  SceneBump under;
  under.Angle = 0.5 * Pi;
  under.Z = -10.0;
  under.Diameter = 8.0;
  wet.Tube.Bumps = { under };
  TaggedScene dry = wet;
  dry.Level = 1e9;
  const auto grid = SceneGrid();
  const auto wetImage = wet.Render(grid, 5);
  const auto dryImage = dry.Render(grid, 5);
  auto       candidateOn = [&](const ImageType * image, loc::CleansingMode mode, double & noise) {
    loc::PolypCadParameters parameters;
    parameters.Lumen.MinimumComponentVolume = 500.0;
    parameters.Cleansing = mode;
    const auto   result = loc::RunPolypCad(image, parameters);
    const Point3 c = wet.Tube.BumpCentre(under);
    for (const auto & candidate : result.Candidates)
    {
      const auto & p = candidate.Candidate.Center;
      if (std::hypot(p[0] - c[0], p[1] - c[1], p[2] - c[2]) < 6.0)
      {
        noise = result.Cleansing.LumenAirNoiseHU;
        return candidate.Features;
      }
    }
    ADD_FAILURE() << "no candidate on the polyp";
    return loc::PolypCandidateFeatures{};
  };
  double     scanNoise = 0.0, unused = 0.0;
  const auto submerged = candidateOn(wetImage, loc::CleansingMode::On, scanNoise);
  const auto inAir = candidateOn(dryImage, loc::CleansingMode::Off, unused);
  std::cout << "noise: under fluid " << submerged.NoiseHU << " HU (the lumen's " << scanNoise << "), in air "
            << inAir.NoiseHU << " HU; texture " << submerged.InteriorTexture << " and " << inAir.InteriorTexture
            << "; interior " << submerged.InteriorMeanHU << " +- " << submerged.InteriorStdHU << " and "
            << inAir.InteriorMeanHU << " +- " << inAir.InteriorStdHU << std::endl;
  EXPECT_NEAR(scanNoise, wet.Tube.Noise, 0.15 * wet.Tube.Noise);
  EXPECT_EQ(submerged.NoiseHU, scanNoise);
  EXPECT_NEAR(inAir.NoiseHU, wet.Tube.Noise, 0.25 * wet.Tube.Noise); // 63 samples in front of it
  EXPECT_NEAR(submerged.InteriorTexture, inAir.InteriorTexture, 0.3 * inAir.InteriorTexture);
  EXPECT_NEAR(submerged.InteriorMeanHU, inAir.InteriorMeanHU, 20.0);
}

// A level with no polyp gives no candidate after cleansing; tagged stool on the wall is cleansed too.
TEST(ElectronicCleansing, LevelAloneGivesNoCandidateAndTaggedStoolIsCleansed)
{
  TaggedScene wet;
  wet.Tube = SmallTube();
  wet.Level = 6.0;
  wet.ContrastHU = 900.0;
  // A tagged stool ball resting on the upper wall (in air): 10 mm across, 700 HU (darker than the fluid).
  wet.Blobs.push_back({ { { 0.0, -14.0 + 4.5, 8.0 } }, 5.0, 700.0 });
  const auto image = wet.Render(SceneGrid(), 7);
  const auto lumen = Lumen(image);
  const auto result = loc::CleanseTaggedMaterial(image, lumen);
  std::cout << loc::DescribeCleansing(result);
  std::size_t cleansedBodies = 0;
  for (const auto & b : result.Bodies)
  {
    cleansedBodies += b.Cleansed ? 1 : 0;
  }
  EXPECT_EQ(cleansedBodies, 2u);
  auto detector = itk::PolypCandidateDetector<ImageType>::New();
  detector->SetInput(result.Image);
  detector->SetLumenMask(result.Lumen);
  detector->Update();
  for (const auto & c : detector->GetCandidates())
  {
    ADD_FAILURE() << "a candidate at (" << c.Center[0] << ", " << c.Center[1] << ", " << c.Center[2] << ")";
  }
  // Where the ball was the cleansed field is air.
  const Field f(result.Image);
  EXPECT_LT(f.Evaluator.Value({ { 0.0, -9.5, 8.0 } }), -800.0);
}

// A scanner sharper than its voxels (blur 0.25 mm on 0.7 mm voxels), the level at seven heights across a voxel row:
// the level's step has no voxel between tissue and contrast values, where the two kinds of step could be told apart,
// yet the voxels it cuts through are cleansed: no voxel within 1.5 mm of the level, 2 mm or more from the wall, stays
// above -650 HU (before the band was also grown down from the region, 812 voxels at up to -193 HU stayed at one
// height: a membrane across the lumen, and a ledge where it met the wall).  At one height of the seven the pool is
// not recognised at all (no transition voxel brings it to the lumen; README, known limits).
TEST(ElectronicCleansing, SharpLevelLeavesNoLine)
{
  int notCleansed = 0;
  for (const double level : { 5.0, 5.1, 5.2, 5.3, 5.4, 5.5, 5.6 }) // wherever the level cuts a voxel row
  {
    TaggedScene wet;
    wet.Tube = SmallTube();
    wet.Tube.EdgeWidth = 0.25;
    wet.Level = level;
    wet.ContrastHU = 700.0;
    const auto image = wet.Render(SceneGrid(), 17);
    const auto lumen = Lumen(image);
    const auto result = loc::CleanseTaggedMaterial(image, lumen);
    if (!result.AnyCleansed())
    {
      std::cout << "level " << level << " mm: not cleansed" << std::endl;
      ++notCleansed;
      continue;
    }
    std::size_t checked = 0, left = 0;
    double      worst = -1000.0;
    const auto  region = image->GetLargestPossibleRegion();
    for (itk::ImageRegionConstIteratorWithIndex<ImageType> it(result.Image, region); !it.IsAtEnd(); ++it)
    {
      ImageType::PointType q;
      image->TransformIndexToPhysicalPoint(it.GetIndex(), q);
      const double r = std::hypot(q[0] - wet.Tube.TubeAxis[0], q[1] - wet.Tube.TubeAxis[1]);
      if (r < wet.Tube.TubeRadius - 2.0 && std::abs(q[1] - wet.Level) < 1.5 && std::abs(q[2]) < 15.0)
      {
        ++checked;
        left += it.Get() > -650.0f ? 1 : 0;
        worst = std::max(worst, static_cast<double>(it.Get()));
      }
    }
    std::cout << "level " << level << " mm: " << checked << " voxels about it, " << left << " above -650 HU (highest "
              << worst << " HU)" << std::endl;
    EXPECT_GT(checked, 1000u);
    EXPECT_EQ(left, 0u);
  }
  EXPECT_LE(notCleansed, 1);
}

// A noisy scan of faint tagging (seed 42004 of the fluid stratum, a scan of the cleansing cohorts: a coronal grid,
// 67 HU of CT-like noise, 460 HU tagging, a filled stretch): the gradient test misses part of the open level, which
// then kept tissue values (a sheet across the pool, and candidates where it met the wall).  Taken for the band by
// its geometry (air above, contrast below, flat), the open level is cleansed whole.  The open level: voxels within
// 1.5 mm of the level's height where the same scan without its fluid has air 3 mm away along every axis.  (The
// same seed drawn for a smaller voxel budget shows no sheet: the whole scan it is.)
TEST(ElectronicCleansing, NoisyFaintLevelLeavesNoSheet)
{
  using Source = itk::ColonPhantomImageSource<ImageType>;
  auto conditions = loc::DrawPhantomConditions(42004, "fluid");
  auto wet = Source::New();
  wet->SetConditions(conditions);
  wet->Update();
  conditions.FluidDepth = 0.0;
  conditions.FilledLength = 0.0;
  auto dry = Source::New();
  dry->SetConditions(conditions);
  dry->Update();
  const double level = wet->GetModel().GetFluidLevel();
  const auto * image = wet->GetOutput();
  const auto * air = dry->GetOutput();
  const auto   lumen = Lumen(image);
  const auto   region = image->GetLargestPossibleRegion();
  long         reach[3];
  for (unsigned int d = 0; d < 3; ++d)
  {
    reach[d] = std::lround(3.0 / image->GetSpacing()[d]);
  }
  auto open = [&](const ImageType::IndexType & index) {
    for (unsigned int d = 0; d < 3; ++d)
    {
      for (const long s : { -1L, 1L })
      {
        auto n = index;
        n[d] += s * reach[d];
        if (!region.IsInside(n) || air->GetPixel(n) > -900.0f)
        {
          return false;
        }
      }
    }
    return air->GetPixel(index) < -900.0f;
  };
  std::size_t left[2] = { 0, 0 }, checked = 0;
  for (const bool complete : { false, true })
  {
    loc::ElectronicCleansingParameters p;
    p.CompleteLevelBand = complete;
    const auto result = loc::CleanseTaggedMaterial(image, lumen, p);
    ASSERT_TRUE(result.AnyCleansed());
    checked = 0;
    for (itk::ImageRegionConstIteratorWithIndex<ImageType> it(result.Image, region); !it.IsAtEnd(); ++it)
    {
      ImageType::PointType q;
      image->TransformIndexToPhysicalPoint(it.GetIndex(), q);
      if (std::abs(q[1] - level) < 1.5 && open(it.GetIndex()))
      {
        ++checked;
        left[complete ? 1 : 0] += it.Get() > -650.0f ? 1 : 0;
      }
    }
    std::cout << "level band " << (complete ? "completed by its geometry" : "by the gradient only") << ": "
              << left[complete ? 1 : 0] << " of " << checked << " voxels of the open level above -650 HU ("
              << result.LevelBandVoxels << " voxels taken for the band by their geometry)" << std::endl;
  }
  EXPECT_GT(checked, 1000u);
  EXPECT_GT(left[0], 20u);
  EXPECT_LE(left[1], left[0] / 10);
}

// A contrast coat over a polyp in air, in a scan with a pool of the same contrast: the coat is too thin for its air
// side to show an air-contrast step, so it is left (README: a coated polyp), and the polyp keeps its shape: a 0.3 mm
// coat within 10 % of the uncoated polyp's curvatures, a 1.5 mm coat a polyp larger by about the coat (curvature
// down by at most 30 %), never smaller (the cleansing does not eat into it) and still a candidate.
TEST(ElectronicCleansing, CoatedPolypKeepsItsShape)
{
  for (const double coat : { 1.5, 0.3 })
  {
    TaggedScene coated;
    coated.Tube = SmallTube();
    SceneBump polyp;
    polyp.Angle = -0.5 * Pi;
    polyp.Diameter = 9.0;
    coated.Tube.Bumps = { polyp };
    coated.CoatBump = 0;
    coated.CoatThickness = coat;
    coated.ContrastHU = 800.0;
    coated.Level = 9.0; // a pool at the bottom: the scan's tagging level
    TaggedScene plain = coated;
    plain.CoatThickness = 0.0;
    plain.Level = 1e9;
    const auto grid = SceneGrid();
    const auto image = coated.Render(grid, 9);
    const auto lumen = Lumen(image);
    const auto result = loc::CleanseTaggedMaterial(image, lumen);
    std::cout << "coat " << coat << " mm: " << loc::DescribeCleansing(result);
    const auto k = CapCurvatures(result.Image, coated.Tube, polyp);
    const auto k0 = CapCurvatures(plain.Render(grid, 9), plain.Tube, polyp);
    std::cout << "coat " << coat << " mm: k1 " << k[0] << " k2 " << k[1] << "; uncoated " << k0[0] << " " << k0[1]
              << std::endl;
    const double tolerance = coat < 1.0 ? 0.1 : 0.3;
    EXPECT_GE(k[0], (1.0 - tolerance) * k0[0]);
    EXPECT_GE(k[1], (1.0 - tolerance) * k0[1]);
    EXPECT_LE(k[0], 1.1 * k0[0]);
    EXPECT_LE(k[1], 1.1 * k0[1]);
    EXPECT_TRUE(result.AnyCleansed()); // the pool
    auto detector = itk::PolypCandidateDetector<ImageType>::New();
    detector->SetInput(result.Image);
    detector->SetLumenMask(result.Lumen);
    detector->Update();
    const Point3 c = coated.Tube.BumpCentre(polyp);
    bool         found = false;
    for (const auto & candidate : detector->GetCandidates())
    {
      found =
        found || std::hypot(candidate.Center[0] - c[0], candidate.Center[1] - c[1], candidate.Center[2] - c[2]) < 6.0;
    }
    EXPECT_TRUE(found) << "the coated polyp is no candidate";
  }
}

// Contrast that does not touch the lumen - a bolus in vessels 3 and 4 mm behind the wall - is left at a sharp and at
// a clinical blur: the image comes back unchanged (README: at heavier blur a thin wall no longer separates them).  A
// volume of contrast only has no lumen: nothing is cleansed, and the CAD says why.
TEST(ElectronicCleansing, ContrastAwayFromTheLumenAndAllContrastAreLeft)
{
  for (const double blur : { 0.8, 1.2 })
  {
    TaggedScene scene;
    scene.Tube = SmallTube();
    scene.Tube.EdgeWidth = blur;
    scene.Vessels.push_back({ { { 14.0 + 3.0 + 2.5, 0.0, 0.0 } }, 2.5, 450.0 }); // 3 mm of wall tissue between
    scene.Vessels.push_back({ { { -14.0 - 4.0 - 1.5, 0.0, 0.0 } }, 1.5, 1200.0 });
    const auto image = scene.Render(SceneGrid(), 11);
    const auto lumen = Lumen(image);
    const auto result = loc::CleanseTaggedMaterial(image, lumen);
    std::cout << "blur " << blur << " mm: " << loc::DescribeCleansing(result);
    EXPECT_FALSE(result.AnyCleansed());
    EXPECT_EQ(result.Image.GetPointer(), image.GetPointer());
    EXPECT_GE(result.Bodies.size(), 2u);
  }

  auto contrast = ImageType::New();
  contrast->SetRegions(ImageType::RegionType(ImageType::SizeType{ { 30, 30, 20 } }));
  contrast->Allocate();
  contrast->FillBuffer(600.0f);
  auto empty = loc::LumenMaskImageType::New();
  empty->SetRegions(contrast->GetLargestPossibleRegion());
  empty->Allocate();
  empty->FillBuffer(0);
  const auto result = loc::CleanseTaggedMaterial(contrast, empty);
  EXPECT_FALSE(result.AnyCleansed());
  EXPECT_EQ(result.Image.GetPointer(), contrast.GetPointer());
  loc::PolypCadParameters parameters;
  parameters.Cleansing = loc::CleansingMode::On;
  try
  {
    loc::RunPolypCad(contrast, parameters);
    ADD_FAILURE() << "a volume of contrast only was analysed";
  }
  catch (const itk::ExceptionObject & e)
  {
    std::cout << e.GetDescription() << std::endl;
    EXPECT_NE(std::string(e.GetDescription()).find("no air"), std::string::npos);
  }
}

// The same cleansed volume, voxel for voxel, with one thread and with two; a volume without tagging comes back as
// it was (the same image); bad parameters and a mask of another grid are one-line errors.
TEST(ElectronicCleansing, DeterministicAndChecked)
{
  TaggedScene wet;
  wet.Tube = SmallTube();
  wet.Level = 5.0;
  const auto image = wet.Render(SceneGrid(), 13);
  const auto lumen = Lumen(image);
  const auto threads = itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads();
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(1);
  const auto one = loc::CleanseTaggedMaterial(image, lumen);
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(std::max(2u, threads));
  const auto two = loc::CleanseTaggedMaterial(image, lumen);
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(threads);
  const size_t n = image->GetLargestPossibleRegion().GetNumberOfPixels();
  ASSERT_TRUE(one.AnyCleansed());
  EXPECT_TRUE(
    std::equal(one.Image->GetBufferPointer(), one.Image->GetBufferPointer() + n, two.Image->GetBufferPointer()));
  EXPECT_TRUE(
    std::equal(one.Lumen->GetBufferPointer(), one.Lumen->GetBufferPointer() + n, two.Lumen->GetBufferPointer()));

  // The ITK filter gives the same voxels, reports progress to the end, and prints its parameters.
  auto filter = itk::ElectronicCleansingImageFilter::New();
  filter->SetInput(image);
  filter->SetLumenMask(lumen);
  float last = 0.0f;
  auto  observer = itk::CStyleCommand::New();
  observer->SetClientData(&last);
  observer->SetCallback([](itk::Object * caller, const itk::EventObject &, void * data) {
    *static_cast<float *>(data) = static_cast<itk::ProcessObject *>(caller)->GetProgress();
  });
  filter->AddObserver(itk::ProgressEvent(), observer);
  filter->Update();
  EXPECT_TRUE(std::equal(
    one.Image->GetBufferPointer(), one.Image->GetBufferPointer() + n, filter->GetOutput()->GetBufferPointer()));
  EXPECT_EQ(filter->GetReport().CleansedVoxels, one.CleansedVoxels);
  ASSERT_NE(filter->GetCleansedLumen(), nullptr);
  EXPECT_FLOAT_EQ(last, 1.0f);
  std::ostringstream printed;
  filter->Print(printed);
  EXPECT_NE(printed.str().find("GradientSeparation: 0.65"), std::string::npos);
  auto noMask = itk::ElectronicCleansingImageFilter::New();
  noMask->SetInput(image);
  EXPECT_THROW(noMask->Update(), itk::ExceptionObject);

  TaggedScene dry = wet;
  dry.Level = 1e9;
  const auto dryImage = dry.Render(SceneGrid(), 13);
  const auto unchanged = loc::CleanseTaggedMaterial(dryImage, Lumen(dryImage));
  EXPECT_FALSE(unchanged.AnyCleansed());
  EXPECT_EQ(unchanged.Image.GetPointer(), dryImage.GetPointer());

  loc::ElectronicCleansingParameters bad;
  bad.TaggedThreshold = 0.0;
  EXPECT_THROW(loc::CleanseTaggedMaterial(image, lumen, bad), itk::ExceptionObject);
  bad = {};
  bad.GradientSeparation = 1.5;
  EXPECT_THROW(loc::CleanseTaggedMaterial(image, lumen, bad), itk::ExceptionObject);
  auto other = loc::LumenMaskImageType::New();
  other->SetRegions(loc::LumenMaskImageType::RegionType(loc::LumenMaskImageType::SizeType{ { 5, 5, 5 } }));
  other->Allocate();
  EXPECT_THROW(loc::CleanseTaggedMaterial(image, other), itk::ExceptionObject);
  EXPECT_THROW(loc::CleanseTaggedMaterial(nullptr, lumen), itk::ExceptionObject);
  EXPECT_EQ(loc::CleansingModeFromName("auto"), loc::CleansingMode::Auto);
  EXPECT_THROW(loc::CleansingModeFromName("always"), itk::ExceptionObject);
}
