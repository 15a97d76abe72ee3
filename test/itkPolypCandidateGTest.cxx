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
// Lumen segmentation and polyp candidate pre-detection on analytic colon scenes made at test time: an air
// tube in tissue with hemispherical bumps of known centre and diameter, thin ring folds, outside air, a
// lung-sized air body, gas bubbles and tagged fluid; and on small randomized phantoms with a rectal
// catheter whose channel is open or closed, on axial, coronal and sagittal grids.
#include "itkColonLumenSegmentation.h"
#include "itkColonPhantomConditions.h"
#include "itkColonPhantomImageSource.h"
#include "itkPolypCandidateDetector.h"
#include "itkPolypCandidateRegions.h"
#include "itkColonTestScenes.h"

#include "gtest/gtest.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkMultiThreaderBase.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

using namespace itk::LinesOfCurvatureTest;
namespace loc = itk::LinesOfCurvature;
using DetectorType = itk::PolypCandidateDetector<ImageType>;

namespace {
double
Distance(const std::array<double, 3> & a, const Point3 & b)
{
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

unsigned char
MaskAt(const loc::LumenMaskImageType * mask, const Point3 & p)
{
  loc::LumenMaskImageType::PointType q;
  for (unsigned int a = 0; a < 3; ++a)
  {
    q[a] = p[a];
  }
  loc::LumenMaskImageType::IndexType index;
  if (!mask->TransformPhysicalPointToIndex(q, index))
  {
    ADD_FAILURE() << "point " << q << " is outside the mask";
    return 255;
  }
  return mask->GetPixel(index);
}

/** The full pre-detection: lumen, then candidates with default settings. */
std::vector<loc::PolypCandidate>
Detect(const ImageType * image, unsigned int workUnits = 0, DetectorType::Pointer * keep = nullptr)
{
  const loc::LumenSegmentationResult lumen = loc::SegmentColonLumen(image);
  auto                               detector = DetectorType::New();
  detector->SetInput(image);
  detector->SetLumenMask(lumen.Mask);
  if (workUnits > 0)
  {
    detector->SetNumberOfWorkUnits(workUnits);
  }
  detector->Update();
  for (const auto & c : detector->GetCandidates())
  {
    std::cout << "  candidate " << c.Id << " at (" << c.Center[0] << ", " << c.Center[1] << ", " << c.Center[2]
              << "): " << c.Voxels << " voxels, extent " << c.ExtentMM << " mm, SI " << c.MeanShapeIndex << ", CV "
              << c.MeanCurvedness << std::endl;
  }
  if (keep != nullptr)
  {
    *keep = detector;
  }
  return detector->GetCandidates();
}

TubeScene
BumpyTube()
{
  TubeScene s;
  s.Bumps = { { 0.0, -30.0, 10.0 }, { 2.0, 0.0, 6.0 }, { -2.2, 30.0, 8.0 } };
  s.Folds = { { -13.0, 5.0, 2.5 }, { 15.0, 6.0, 2.5 } };
  return s;
}
} // namespace

// ---------------------------------------------------------------------------------------------------
// Lumen segmentation
// ---------------------------------------------------------------------------------------------------

TEST(LinesOfCurvatureCandidates, LumenKeepsTheColonAndDropsOutsideAirLungsAndBubbles)
{
  TubeScene scene;
  scene.TubeAxis = { { -70.0, 0.0, 0.0 } };
  scene.TubeRadius = 20.0;
  scene.BodyRadius = 120.0;
  scene.AirBodies = { { { { 45.0, 0.0, 0.0 } }, 60.0 },    // a lung: far thicker than any colon
                      { { { -70.0, 60.0, 0.0 } }, 5.0 } }; // a gas bubble of 0.5 mL
  const Grid grid = CentredGrid(256.0, 160.0, { { 2.0, 2.0, 2.0 } });
  const auto image = scene.Render(grid);
  const auto result = loc::SegmentColonLumen(image);
  std::cout << loc::DescribeLumenSegmentation(result);

  EXPECT_EQ(MaskAt(result.Mask, { { -70.0, 0.0, 0.0 } }), 1) << "tube axis";
  EXPECT_EQ(MaskAt(result.Mask, { { -70.0, 0.0, 78.0 } }), 1) << "tube at the last slice";
  EXPECT_EQ(MaskAt(result.Mask, { { -70.0, 17.0, 0.0 } }), 1) << "tube near its wall";
  EXPECT_EQ(MaskAt(result.Mask, { { -70.0, 22.0, 0.0 } }), 0) << "wall tissue";
  EXPECT_EQ(MaskAt(result.Mask, { { 45.0, 0.0, 0.0 } }), 0) << "lung";
  EXPECT_EQ(MaskAt(result.Mask, { { -70.0, 60.0, 0.0 } }), 0) << "bubble";
  EXPECT_EQ(MaskAt(result.Mask, { { 126.0, 126.0, 0.0 } }), 0) << "outside air";

  // The kept lumen: the tube's air up to the -800 HU level of the erf edge.
  const double level = std::sqrt(2.0) * scene.EdgeWidth * -0.6145; // erfc^-1 (2 * 200/1040) * sqrt2 * w
  const double expected = M_PI * std::pow(scene.TubeRadius + level, 2) * 162.0 / 8.0;
  EXPECT_NEAR(static_cast<double>(result.LumenVoxels), expected, 0.02 * expected);

  const double cell = 4.0; // the coarse cell of the radius measurement: 2 x 2 mm voxels (3 mm rounds to 2)
  unsigned int kept = 0, outside = 0, thick = 0, small = 0;
  for (const auto & c : result.Components)
  {
    switch (c.Decision)
    {
      case loc::LumenComponentDecision::Kept:
        ++kept;
        EXPECT_NEAR(c.InscribedRadiusMM, scene.TubeRadius + level, cell);
        break;
      case loc::LumenComponentDecision::OutsideAir:
        ++outside;
        break;
      case loc::LumenComponentDecision::TooThick:
        ++thick;
        EXPECT_NEAR(c.InscribedRadiusMM, 60.0 + level, cell);
        break;
      case loc::LumenComponentDecision::TooSmall:
        ++small;
        EXPECT_NEAR(
          c.VolumeMM3, 4.0 / 3.0 * M_PI * std::pow(5.0 + level, 3), 0.3 * 4.0 / 3.0 * M_PI * std::pow(5.0 + level, 3));
        break;
      case loc::LumenComponentDecision::TooThin:
        ADD_FAILURE() << "no air reaches outside the body in this scene, so nothing is cut";
        break;
    }
  }
  EXPECT_EQ(kept, 1u);
  EXPECT_EQ(outside, 1u);
  EXPECT_EQ(thick, 1u);
  EXPECT_EQ(small, 1u);
  // The mask is on the image's grid.
  EXPECT_EQ(result.Mask->GetLargestPossibleRegion(), image->GetLargestPossibleRegion());
  EXPECT_EQ(result.Mask->GetSpacing(), image->GetSpacing());
  EXPECT_EQ(result.Mask->GetOrigin(), image->GetOrigin());
}

TEST(LinesOfCurvatureCandidates, LumenIncludesTaggedFluidOnlyOnRequest)
{
  TubeScene scene;
  scene.BodyRadius = 34.0;
  const Grid grid = CentredGrid(72.0, 60.0, { { 1.0, 1.0, 1.5 } });
  auto       image = scene.Render(grid);
  // A pool of tagged fluid (400 HU) in the dependent part of the lumen (posterior: +y), with a level
  // at y = 8 mm, and a dense "bone" of 400 HU in the body away from the lumen.
  float * v = image->GetBufferPointer();
  for (itk::SizeValueType o = 0; o < image->GetBufferedRegion().GetNumberOfPixels(); ++o)
  {
    ImageType::PointType p;
    image->TransformIndexToPhysicalPoint(image->ComputeIndex(o), p);
    const double rho = std::hypot(p[0], p[1]);
    if (rho < scene.TubeRadius - 0.5 && p[1] > 8.0)
    {
      v[o] = 400.0f;
    }
    if (std::hypot(p[0] - 20.0, p[1] + 20.0) < 2.0)
    {
      v[o] = 400.0f;
    }
  }
  loc::LumenSegmentationParameters parameters;
  const auto                       plain = loc::SegmentColonLumen(image, parameters);
  parameters.IncludeTaggedFluid = true;
  const auto fluid = loc::SegmentColonLumen(image, parameters);
  std::cout << loc::DescribeLumenSegmentation(fluid);

  const Point3 air{ { 0.0, -5.0, 0.0 } }, pool{ { 0.0, 15.0, 0.0 } }, level{ { 0.0, 8.0, 0.0 } },
    bone{ { 20.0, -20.0, 0.0 } };
  EXPECT_EQ(MaskAt(plain.Mask, air), 1);
  EXPECT_EQ(MaskAt(plain.Mask, pool), 0);
  EXPECT_EQ(plain.FluidVoxels, 0u);
  EXPECT_EQ(MaskAt(fluid.Mask, air), 1);
  EXPECT_EQ(MaskAt(fluid.Mask, pool), 1);
  EXPECT_EQ(MaskAt(fluid.Mask, level), 1) << "the air-fluid level joins the lumen";
  EXPECT_EQ(MaskAt(fluid.Mask, bone), 0) << "dense tissue away from the lumen stays out";
  EXPECT_EQ(MaskAt(fluid.Mask, { { 0.0, 23.0, 0.0 } }), 0) << "the wall under the pool";
  // Fluid voxels: the pool's cross-section (a circular segment of radius R - 0.5 below y = 8) times the
  // length, and a thin layer at the level.
  const double r = scene.TubeRadius - 0.5, h = 8.0;
  const double segment = r * r * std::acos(h / r) - h * std::sqrt(r * r - h * h);
  const double poolVoxels = segment * 61.5 / 1.5;
  EXPECT_GT(static_cast<double>(fluid.FluidVoxels), 0.95 * poolVoxels);
  EXPECT_LT(static_cast<double>(fluid.FluidVoxels), 1.35 * poolVoxels);
}

TEST(LinesOfCurvatureCandidates, LumenNotFoundIsExplainedOnOneLine)
{
  TubeScene scene;
  scene.TubeAxis = { { -70.0, 0.0, 0.0 } };
  scene.TubeRadius = 20.0;
  scene.BodyRadius = 120.0;
  scene.AirBodies = { { { { 45.0, 0.0, 0.0 } }, 60.0 } }; // a lung
  const auto image = scene.Render(CentredGrid(256.0, 160.0, { { 2.0, 2.0, 2.0 } }));
  const auto oneLine = [](const std::string & s) { return !s.empty() && s.find('\n') == std::string::npos; };

  loc::LumenSegmentationParameters p;
  const auto                       found = loc::SegmentColonLumen(image, p);
  ASSERT_GT(found.LumenVoxels, 0u);
  EXPECT_NE(loc::DescribeMissingLumen(found, p).find("1 of 3 air components kept"), std::string::npos)
    << loc::DescribeMissingLumen(found, p);

  // Everything too small: the lung, the largest air inside the body, is named (the outside air is not).
  p.MinimumComponentVolume = 1.0e7;
  const auto small = loc::SegmentColonLumen(image, p);
  ASSERT_EQ(small.LumenVoxels, 0u);
  const std::string tooSmall = loc::DescribeMissingLumen(small, p);
  std::cout << tooSmall << std::endl;
  EXPECT_TRUE(oneLine(tooSmall));
  EXPECT_EQ(tooSmall.find("the largest air component inside the body ("), 0u) << tooSmall;
  EXPECT_NE(tooSmall.find("was dropped as too small (below 10000000.0 mm3) (of 3 air components, none kept)"),
            std::string::npos)
    << tooSmall;

  // Everything too thick: the lung's inscribed radius and the limit are quoted.
  p = {};
  p.MaximumLumenRadius = 10.0;
  const auto thick = loc::SegmentColonLumen(image, p);
  ASSERT_EQ(thick.LumenVoxels, 0u);
  const std::string tooThick = loc::DescribeMissingLumen(thick, p);
  std::cout << tooThick << std::endl;
  EXPECT_TRUE(oneLine(tooThick));
  EXPECT_NE(tooThick.find("was dropped as too thick (inscribed radius "), std::string::npos) << tooThick;
  EXPECT_NE(tooThick.find("mm, above 10.0 mm: lungs or stomach)"), std::string::npos) << tooThick;

  // No air at all.
  const std::string noAir = loc::DescribeMissingLumen(loc::LumenSegmentationResult{}, p);
  EXPECT_EQ(noAir, "no voxel lies below the air threshold (-800.0 HU)");
}

TEST(LinesOfCurvatureCandidates, LumenBadInputs)
{
  EXPECT_THROW(loc::SegmentColonLumen(nullptr), itk::ExceptionObject);
  TubeScene                        scene;
  const auto                       image = scene.Render(CentredGrid(40.0, 20.0));
  loc::LumenSegmentationParameters p;
  p.MinimumComponentVolume = -1.0;
  EXPECT_THROW(loc::SegmentColonLumen(image, p), itk::ExceptionObject);
  p = {};
  p.CoarseCellSize = 0.0;
  EXPECT_THROW(loc::SegmentColonLumen(image, p), itk::ExceptionObject);
  p = {};
  p.IncludeTaggedFluid = true;
  p.TaggedFluidThreshold = -900.0; // below the air threshold
  EXPECT_THROW(loc::SegmentColonLumen(image, p), itk::ExceptionObject);
  p = {};
  p.BodyThreshold = -900.0; // below the air threshold
  EXPECT_THROW(loc::SegmentColonLumen(image, p), itk::ExceptionObject);
  p = {};
  p.CutDepth = 0.0;
  EXPECT_THROW(loc::SegmentColonLumen(image, p), itk::ExceptionObject);
  p = {};
  p.BodyGapRadius = std::nan("");
  EXPECT_THROW(loc::SegmentColonLumen(image, p), itk::ExceptionObject);
  p = {};
  p.MinimumCutRadius = -1.0;
  EXPECT_THROW(loc::SegmentColonLumen(image, p), itk::ExceptionObject);

  // No air at all: an empty mask, not an error.
  auto solid = ImageType::New();
  solid->SetRegions(ImageType::RegionType(ImageType::SizeType{ { 20, 20, 20 } }));
  solid->Allocate();
  solid->FillBuffer(40.0f);
  const auto none = loc::SegmentColonLumen(solid);
  EXPECT_EQ(none.LumenVoxels, 0u);
  EXPECT_TRUE(none.Components.empty());
}

// ---------------------------------------------------------------------------------------------------
// Outside air by the body's outline: any face, any orientation, a catheter's open channel
// ---------------------------------------------------------------------------------------------------

namespace {
/** The same scan on a permuted (and flipped) grid: new image axis a is old axis perm[a], reversed where
 * flip[a]; the direction cosines and the origin follow, so every voxel keeps its physical position (an exact
 * coronal or sagittal reslice of an axial scan). */
template <typename TImage>
typename TImage::Pointer
Reslice(const TImage * in, const std::array<unsigned int, 3> & perm, const std::array<bool, 3> & flip)
{
  const auto                     size = in->GetLargestPossibleRegion().GetSize();
  typename TImage::SizeType      newSize;
  typename TImage::SpacingType   spacing;
  typename TImage::DirectionType direction;
  typename TImage::IndexType     first;
  for (unsigned int a = 0; a < 3; ++a)
  {
    newSize[a] = size[perm[a]];
    spacing[a] = in->GetSpacing()[perm[a]];
    for (unsigned int r = 0; r < 3; ++r)
    {
      direction(r, a) = in->GetDirection()(r, perm[a]) * (flip[a] ? -1.0 : 1.0);
    }
    first[perm[a]] = flip[a] ? static_cast<long>(size[perm[a]]) - 1 : 0;
  }
  typename TImage::PointType origin;
  in->TransformIndexToPhysicalPoint(first, origin);
  auto out = TImage::New();
  out->SetRegions(typename TImage::RegionType(newSize));
  out->SetSpacing(spacing);
  out->SetDirection(direction);
  out->SetOrigin(origin);
  out->Allocate();
  for (itk::ImageRegionIteratorWithIndex<TImage> it(out, out->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    typename TImage::IndexType from;
    for (unsigned int a = 0; a < 3; ++a)
    {
      from[perm[a]] = flip[a] ? static_cast<long>(size[perm[a]]) - 1 - it.GetIndex()[a] : it.GetIndex()[a];
    }
    it.Set(in->GetPixel(from));
  }
  return out;
}

/** Coronal (rows left to right, columns head to feet, slices front to back) and sagittal (rows front to
 * back, columns head to feet, slices right to left) reslices of an axial LPS scan. */
const std::array<unsigned int, 3> CoronalAxes{ { 0, 2, 1 } }, SagittalAxes{ { 1, 2, 0 } };
const std::array<bool, 3>         HeadToFeet{ { false, true, false } };

unsigned int
CountKept(const loc::LumenSegmentationResult & r, loc::LumenComponentDecision d = loc::LumenComponentDecision::Kept)
{
  return static_cast<unsigned int>(std::count_if(
    r.Components.begin(), r.Components.end(), [d](const loc::LumenComponent & c) { return c.Decision == d; }));
}

/** Lumen voxels of `mask` at the physical points of the lumen voxels of `reference` (a resliced grid of the
 * same scan): equal to reference's count when the two masks are the same in physical space. */
unsigned long
SamePhysicalVoxels(const loc::LumenMaskImageType * reference, const loc::LumenMaskImageType * mask)
{
  unsigned long same = 0;
  for (itk::ImageRegionConstIteratorWithIndex<loc::LumenMaskImageType> it(reference,
                                                                          reference->GetLargestPossibleRegion());
       !it.IsAtEnd();
       ++it)
  {
    if (it.Get() == 0)
    {
      continue;
    }
    loc::LumenMaskImageType::PointType p;
    reference->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    loc::LumenMaskImageType::IndexType index;
    if (mask->TransformPhysicalPointToIndex(p, index) && mask->GetPixel(index) != 0)
    {
      ++same;
    }
  }
  return same;
}

/** A scene of signed distances (positive in air): a colon segment along z through (-40, 0) of radius 20 mm,
 * cut by the first slice and ending in a rounded cap at z = 30 mm; a lung (a ball of 60 mm) at the top,
 * cut by the last slice; a cylindrical body of radius 100 mm with outside air around it. */
double
LungsAndCutColon(const Point3 & p)
{
  const double colon = 20.0 - std::hypot(p[0] + 40.0, p[1], std::max(0.0, p[2] - 30.0));
  const double lung = 60.0 - std::hypot(p[0] - 35.0, p[1], p[2] - 85.0);
  const double outside = std::hypot(p[0], p[1]) - 100.0;
  return std::max({ colon, lung, outside });
}

/** The field of view cuts the body on three sides: tissue everywhere but the colon (radius 18 mm along z
 * through (0, 8)) and outside air in front of the body (y < -40 mm), which meets one in-plane face. */
double
OutsideAirOnOneSide(const Point3 & p)
{
  return std::max(18.0 - std::hypot(p[0], p[1] - 8.0), -40.0 - p[1]);
}

ImageType::Pointer
RenderScene(double (*phi)(const Point3 &), const Grid & grid, std::uint64_t seed)
{
  Shape s;
  s.Phi = phi;
  s.TruthAt = [](const Point3 &) { return Truth{}; };
  return Render(s, grid, 0.8, -1000.0, 40.0, 20.0, seed);
}
} // namespace

TEST(LinesOfCurvatureCandidates, LumenKeepsAColonCutByTheFirstSliceAndDropsLungsAtTheTopInAnyOrientation)
{
  Grid       grid = CentredGrid(240.0, 200.0, { { 1.5, 1.5, 2.0 } });
  const auto axial = RenderScene(LungsAndCutColon, grid, 3);
  const auto reference = loc::SegmentColonLumen(axial);
  std::cout << loc::DescribeLumenSegmentation(reference);
  EXPECT_EQ(CountKept(reference), 1u);
  EXPECT_EQ(CountKept(reference, loc::LumenComponentDecision::TooThick), 1u) << "the lung";
  EXPECT_EQ(CountKept(reference, loc::LumenComponentDecision::OutsideAir), 1u);
  EXPECT_TRUE(reference.Cuts.empty());
  EXPECT_EQ(MaskAt(reference.Mask, { { -40.0, 0.0, -99.0 } }), 1) << "the colon at the first slice";
  EXPECT_EQ(MaskAt(reference.Mask, { { -40.0, 0.0, 40.0 } }), 1) << "the colon's cap";
  EXPECT_EQ(MaskAt(reference.Mask, { { 35.0, 0.0, 99.0 } }), 0) << "the lung at the last slice";
  EXPECT_EQ(MaskAt(reference.Mask, { { 115.0, 115.0, 0.0 } }), 0) << "outside air";
  // The colon's air: a cylinder of 130 mm (from the first slice at z = -100) plus a half ball, to the -800 HU
  // level of the erf edge.
  const double r = 20.0 - 0.6145 * std::sqrt(2.0) * 0.8;
  const double expected = (M_PI * r * r * 130.0 + 2.0 / 3.0 * M_PI * r * r * r) / (1.5 * 1.5 * 2.0);
  EXPECT_NEAR(static_cast<double>(reference.LumenVoxels), expected, 0.03 * expected);

  // The same scan as exact coronal and sagittal reslices: the same mask in physical space.
  for (const auto & axes : { CoronalAxes, SagittalAxes })
  {
    const auto resliced = loc::SegmentColonLumen(Reslice<ImageType>(axial, axes, HeadToFeet));
    EXPECT_EQ(resliced.LumenVoxels, reference.LumenVoxels);
    EXPECT_EQ(SamePhysicalVoxels(reference.Mask, resliced.Mask), reference.LumenVoxels);
    EXPECT_EQ(CountKept(resliced, loc::LumenComponentDecision::TooThick), 1u);
  }
  // Tilted by 15 degrees about the left-right axis (an oblique acquisition): the same decisions, the colon
  // within a few per cent.
  const double c = std::cos(M_PI / 12.0), s = std::sin(M_PI / 12.0);
  grid.Direction = { { 1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c } };
  for (unsigned int a = 0; a < 3; ++a)
  {
    grid.Origin[a] = 0.0;
    for (unsigned int b = 0; b < 3; ++b)
    {
      grid.Origin[a] -= grid.Direction[3 * a + b] * 0.5 * (grid.Size[b] - 1) * grid.Spacing[b];
    }
  }
  const auto tilted = loc::SegmentColonLumen(RenderScene(LungsAndCutColon, grid, 3));
  EXPECT_EQ(CountKept(tilted), 1u);
  EXPECT_EQ(CountKept(tilted, loc::LumenComponentDecision::TooThick), 1u);
  EXPECT_EQ(MaskAt(tilted.Mask, { { -40.0, 0.0, 0.0 } }), 1);
  EXPECT_EQ(MaskAt(tilted.Mask, { { 35.0, 0.0, 85.0 } }), 0);
}

TEST(LinesOfCurvatureCandidates, LumenDropsOutsideAirThatMeetsOneFaceOnly)
{
  const Grid grid = CentredGrid(150.0, 80.0, { { 1.2, 1.2, 2.0 } });
  const auto axial = RenderScene(OutsideAirOnOneSide, grid, 4);
  const auto reference = loc::SegmentColonLumen(axial);
  std::cout << loc::DescribeLumenSegmentation(reference);
  EXPECT_EQ(CountKept(reference), 1u);
  EXPECT_EQ(CountKept(reference, loc::LumenComponentDecision::OutsideAir), 1u);
  EXPECT_EQ(MaskAt(reference.Mask, { { 0.0, 8.0, 0.0 } }), 1) << "the colon";
  EXPECT_EQ(MaskAt(reference.Mask, { { 0.0, -60.0, 0.0 } }), 0) << "outside air in front";
  const auto coronal = loc::SegmentColonLumen(Reslice<ImageType>(axial, CoronalAxes, HeadToFeet));
  EXPECT_EQ(coronal.LumenVoxels, reference.LumenVoxels);
  EXPECT_EQ(SamePhysicalVoxels(reference.Mask, coronal.Mask), reference.LumenVoxels);
}

namespace {
/** A small randomized scan (axial, supine, head first; 0.9 x 0.9 x 2.5 mm voxels, the smallest body, a
 * field of view that holds it, a short segment) with a rectal catheter whose channel is open or closed. */
loc::ColonPhantomConditions
SmallScanWithCatheter(std::uint64_t seed, bool open)
{
  auto c = loc::DrawPhantomConditions(seed, "standard");
  c.Plane = loc::PhantomPlane::Axial;
  c.Prone = false;
  c.FeetFirst = false;
  c.Spacing = { { 0.9, 0.9, 2.5 } };
  c.SliceThickness = 2.5;
  c.SegmentLength = 80.0;
  c.BodySemiAxisX = 125.0;
  c.BodySemiAxisY = 100.0;
  c.FieldOfView = { { 137.0, 112.0 } };
  const double halfZ = 0.5 * c.SegmentLength + c.LumenRadius + c.LumenRadiusAmplitude + c.WallThickness + 22.0;
  c.Size = { { static_cast<unsigned>(std::ceil(2.0 * 137.0 / 0.9)),
               static_cast<unsigned>(std::ceil(2.0 * 112.0 / 0.9)),
               static_cast<unsigned>(std::ceil(2.0 * halfZ / 2.5)) } };
  c.RectalTube = true;
  c.RectalTubeOpen = open;
  return c;
}

struct PhantomScan
{
  ImageType::Pointer                 Image;
  std::vector<loc::PhantomPolyp>     Polyps;
  std::vector<std::array<double, 3>> TubePath;
  double                             TubeDiameter{ 0.0 };
};

PhantomScan
MakeScan(const loc::ColonPhantomConditions & c)
{
  auto source = itk::ColonPhantomImageSource<ImageType>::New();
  source->SetConditions(c);
  source->Update();
  PhantomScan scan;
  scan.Image = source->GetOutput();
  scan.Polyps = source->GetModel().GetPolyps();
  for (const auto & m : source->GetModel().GetMimics())
  {
    if (m.Kind == loc::MimicKind::RectalTube)
    {
      scan.TubePath = m.Path;
      scan.TubeDiameter = m.Diameter;
    }
  }
  return scan;
}

/** For each polyp of at least 6 mm, the index of the nearest candidate within its diameter of its centre
 * (-1: missed). */
std::vector<int>
MatchPolyps(const std::vector<loc::PhantomPolyp> & polyps, const std::vector<loc::PolypCandidate> & candidates)
{
  std::vector<int> match;
  for (const auto & polyp : polyps)
  {
    if (polyp.Diameter < 6.0)
    {
      continue;
    }
    int best = -1;
    for (std::size_t c = 0; c < candidates.size(); ++c)
    {
      const double d = Distance(candidates[c].Center, { { polyp.Centre[0], polyp.Centre[1], polyp.Centre[2] } });
      if (d <= polyp.Diameter && (best < 0 || d < Distance(candidates[best].Center,
                                                           { { polyp.Centre[0], polyp.Centre[1], polyp.Centre[2] } })))
      {
        best = static_cast<int>(c);
      }
    }
    match.push_back(best);
  }
  return match;
}

double
DistanceToPath(const std::array<double, 3> & p, const std::vector<std::array<double, 3>> & path)
{
  double best = 1e300;
  for (std::size_t n = 0; n + 1 < path.size(); ++n)
  {
    double ab[3], ap[3], t = 0.0, l2 = 0.0;
    for (unsigned int a = 0; a < 3; ++a)
    {
      ab[a] = path[n + 1][a] - path[n][a];
      ap[a] = p[a] - path[n][a];
      t += ab[a] * ap[a];
      l2 += ab[a] * ab[a];
    }
    t = l2 > 0.0 ? std::clamp(t / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(ap[0] - t * ab[0], ap[1] - t * ab[1], ap[2] - t * ab[2]));
  }
  return best;
}

/** Each polyp found in `reference` is found in `other`, by a candidate within 1 mm of the reference's. */
void
ExpectSamePolypsFound(const std::vector<loc::PolypCandidate> & reference,
                      const std::vector<int> &                 referenceMatch,
                      const std::vector<loc::PolypCandidate> & other,
                      const std::vector<int> &                 otherMatch,
                      const char *                             what)
{
  ASSERT_EQ(referenceMatch.size(), otherMatch.size());
  for (std::size_t n = 0; n < referenceMatch.size(); ++n)
  {
    EXPECT_EQ(referenceMatch[n] >= 0, otherMatch[n] >= 0) << what << ": polyp " << n;
    if (referenceMatch[n] >= 0 && otherMatch[n] >= 0)
    {
      const auto & a = reference[referenceMatch[n]].Center;
      const auto & b = other[otherMatch[n]].Center;
      EXPECT_LE(Distance(a, { { b[0], b[1], b[2] } }), 1.0) << what << ": polyp " << n;
    }
  }
}
} // namespace

TEST(LinesOfCurvatureCandidates, CathetersOpenChannelIsCutAndTheSamePolypsAreFoundInAnyOrientation)
{
  const std::uint64_t seed = 22; // a catheter whose channel leaves the body into the outside air
  const PhantomScan   open = MakeScan(SmallScanWithCatheter(seed, true));
  const PhantomScan   closed = MakeScan(SmallScanWithCatheter(seed, false));
  ASSERT_EQ(open.Polyps.size(), closed.Polyps.size());
  for (std::size_t n = 0; n < open.Polyps.size(); ++n)
  {
    ASSERT_EQ(open.Polyps[n].Centre, closed.Polyps[n].Centre) << "the same scan but for the channel";
  }

  const auto openLumen = loc::SegmentColonLumen(open.Image);
  const auto closedLumen = loc::SegmentColonLumen(closed.Image);
  std::cout << "open channel:\n" << loc::DescribeLumenSegmentation(openLumen);
  std::cout << "closed channel:\n" << loc::DescribeLumenSegmentation(closedLumen);
  EXPECT_TRUE(closedLumen.Cuts.empty());
  ASSERT_EQ(openLumen.Cuts.size(), 1u) << "the channel to the outside air is cut";
  const loc::LumenCut & cut = openLumen.Cuts.front();
  EXPECT_GT(cut.AreaMM2, 0.0);
  EXPECT_LT(cut.AreaMM2, M_PI * std::pow(0.5 * open.TubeDiameter, 2)) << "a cross-section of the channel";
  EXPECT_LE(DistanceToPath(cut.Centre, open.TubePath), 0.5 * open.TubeDiameter) << "on the catheter's axis";
  // Under the skin (the body is the ellipse of 125 x 100 mm): inside it, within 20 mm of the outline.
  const double e = std::hypot(cut.Centre[0] / 125.0, cut.Centre[1] / 100.0);
  EXPECT_LT(e, 1.0);
  EXPECT_GT(e, 1.0 - 20.0 / 100.0);
  EXPECT_EQ(openLumen.Components[cut.Component - 1].Decision, loc::LumenComponentDecision::Kept);
  EXPECT_EQ(openLumen.Components[cut.Component - 1].CutFrom, cut.CutFrom);
  EXPECT_NE(loc::DescribeLumenSegmentation(openLumen).find("cut: component"), std::string::npos);
  // A colon part required to be wider than the colon is: the cause names the cut part and its radius.
  loc::LumenSegmentationParameters wide;
  wide.MinimumCutRadius = 30.0;
  const auto        lost = loc::SegmentColonLumen(open.Image, wide);
  const std::string why = loc::DescribeMissingLumen(lost, wide);
  std::cout << why << std::endl;
  EXPECT_EQ(lost.LumenVoxels, 0u);
  EXPECT_TRUE(lost.Cuts.empty());
  EXPECT_EQ(why.find('\n'), std::string::npos);
  EXPECT_NE(why.find("also reaches outside its outline; its largest part more than 8.0 mm inside ("), std::string::npos)
    << why;
  EXPECT_NE(why.find("was dropped as too thin (inscribed radius "), std::string::npos) << why;
  EXPECT_NE(why.find(" mm, below 30.0 mm)"), std::string::npos) << why;
  // The lumen is the same but for the channel: within 2 %.
  EXPECT_NEAR(static_cast<double>(openLumen.LumenVoxels),
              static_cast<double>(closedLumen.LumenVoxels),
              0.02 * static_cast<double>(closedLumen.LumenVoxels));

  const auto detect = [](const ImageType * image, const loc::LumenSegmentationResult & lumen) {
    auto detector = DetectorType::New();
    detector->SetInput(image);
    detector->SetLumenMask(lumen.Mask);
    detector->Update();
    return detector->GetCandidates();
  };
  const auto openCandidates = detect(open.Image, openLumen);
  const auto closedCandidates = detect(closed.Image, closedLumen);
  const auto openMatch = MatchPolyps(open.Polyps, openCandidates);
  const auto closedMatch = MatchPolyps(closed.Polyps, closedCandidates);
  EXPECT_GE(std::count_if(closedMatch.begin(), closedMatch.end(), [](int m) { return m >= 0; }), 3);
  ExpectSamePolypsFound(closedCandidates, closedMatch, openCandidates, openMatch, "open channel");

  // The same mask, decisions and cut for any number of ITK threads.
  const auto threads = itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads();
  for (const unsigned int n : { 1u, 5u })
  {
    itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(n);
    const auto again = loc::SegmentColonLumen(open.Image);
    EXPECT_EQ(loc::DescribeLumenSegmentation(again), loc::DescribeLumenSegmentation(openLumen)) << n << " threads";
    EXPECT_TRUE(std::equal(again.Mask->GetBufferPointer(),
                           again.Mask->GetBufferPointer() + again.Mask->GetBufferedRegion().GetNumberOfPixels(),
                           openLumen.Mask->GetBufferPointer()))
      << n << " threads";
  }
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(threads);

  // The open scan as exact coronal and sagittal reslices: the same lumen, cut and polyps.
  for (const auto & axes : { CoronalAxes, SagittalAxes })
  {
    const auto image = Reslice<ImageType>(open.Image, axes, HeadToFeet);
    const auto lumen = loc::SegmentColonLumen(image);
    EXPECT_EQ(lumen.LumenVoxels, openLumen.LumenVoxels);
    EXPECT_EQ(SamePhysicalVoxels(openLumen.Mask, lumen.Mask), openLumen.LumenVoxels);
    ASSERT_EQ(lumen.Cuts.size(), 1u);
    EXPECT_LE(Distance(lumen.Cuts.front().Centre, { { cut.Centre[0], cut.Centre[1], cut.Centre[2] } }), 1e-6);
    EXPECT_NEAR(lumen.Cuts.front().AreaMM2, cut.AreaMM2, 1e-9);
    const auto candidates = detect(image, lumen);
    ExpectSamePolypsFound(openCandidates, openMatch, candidates, MatchPolyps(open.Polyps, candidates), "resliced");
  }
}

// ---------------------------------------------------------------------------------------------------
// Candidate grouping (plain function, exact counts)
// ---------------------------------------------------------------------------------------------------

namespace {
loc::VolumeGeometry
UnitGrid(std::size_t n)
{
  loc::VolumeGeometry g;
  g.Size = { { n, n, n } };
  return g;
}
/** A cube of side `side` voxels at (i0, j0, k0) with the given SI and curvedness, appended in offset order
 * after sorting by the caller. */
void
AddCube(std::vector<loc::WallSample> & samples,
        const loc::VolumeGeometry &    g,
        std::size_t                    i0,
        std::size_t                    j0,
        std::size_t                    k0,
        std::size_t                    side,
        float                          si,
        float                          cv)
{
  for (std::size_t k = k0; k < k0 + side; ++k)
    for (std::size_t j = j0; j < j0 + side; ++j)
      for (std::size_t i = i0; i < i0 + side; ++i)
        samples.push_back({ (k * g.Size[1] + j) * g.Size[0] + i, si, cv });
}
void
SortSamples(std::vector<loc::WallSample> & samples)
{
  std::sort(samples.begin(), samples.end(), [](const loc::WallSample & a, const loc::WallSample & b) {
    return a.Offset < b.Offset;
  });
}
} // namespace

TEST(LinesOfCurvatureCandidates, GroupingIsHysteresisThenMergeThenSize)
{
  const auto                   g = UnitGrid(60);
  std::vector<loc::WallSample> samples;
  // A: 4^3 voxels of SI 0.85 with one seed voxel (SI 0.95) in a corner: grows over all 64.
  AddCube(samples, g, 5, 5, 5, 4, 0.85f, 0.2f);
  samples.back().ShapeIndex = 0.95f;
  // B: 4^3 voxels of SI 0.85 and no seed: no candidate.
  AddCube(samples, g, 30, 5, 5, 4, 0.85f, 0.2f);
  // C: a seed cube 3^3 whose neighbours have SI 0.7 (below growth): 27 voxels only.
  AddCube(samples, g, 5, 30, 5, 3, 0.95f, 0.2f);
  AddCube(samples, g, 8, 30, 5, 3, 0.7f, 0.2f);
  // D, E: two seed cubes of 2^3, 6 voxels apart (centres 7 apart): merged into one of 16 voxels.
  AddCube(samples, g, 5, 5, 40, 2, 0.95f, 0.2f);
  AddCube(samples, g, 12, 5, 40, 2, 0.95f, 0.2f);
  // F: a seed cube of 2^3 with too low a curvedness: not a seed.
  AddCube(samples, g, 40, 40, 40, 2, 0.95f, 0.01f);
  // G: a single seed voxel: 1 mm^3, below the minimum volume.
  AddCube(samples, g, 50, 20, 20, 1, 0.99f, 0.3f);
  SortSamples(samples);

  const auto c = loc::GroupCandidateRegions(samples, g, loc::CandidateRegionParameters{});
  ASSERT_EQ(c.size(), 3u);
  // In the order of their first seed voxel: C (k = 5, j = 30), A (its seed at k = 8), D+E (k = 40).
  EXPECT_EQ(c[0].Voxels, 27u);
  EXPECT_NEAR(c[0].Center[0], 6.0, 1e-9);
  EXPECT_NEAR(c[0].ExtentMM, 2.0 * std::sqrt(3.0), 1e-9);
  EXPECT_EQ(c[1].Voxels, 64u);
  EXPECT_NEAR(c[1].Center[0], 6.5, 1e-9);
  EXPECT_NEAR(c[1].MeanShapeIndex, (63 * 0.85 + 0.95) / 64.0, 1e-6);
  EXPECT_NEAR(c[1].ExtentMM, 2.0 * std::sqrt(3.0) * 1.5, 1e-9);
  EXPECT_EQ(c[2].Voxels, 16u);
  EXPECT_NEAR(c[2].Center[0], 9.0, 1e-9);
  EXPECT_NEAR(c[2].VolumeMM3, 16.0, 1e-9);
  for (unsigned int i = 0; i < c.size(); ++i)
  {
    EXPECT_EQ(c[i].Id, i + 1);
  }

  // No merging below the distance of D and E: four candidates of which G is still too small.
  loc::CandidateRegionParameters p;
  p.MergeDistance = 5.0;
  p.MinimumVolume = 5.0;
  EXPECT_EQ(loc::GroupCandidateRegions(samples, g, p).size(), 4u);
  // Too large: the 64-voxel region goes when the maximum is 50 mm^3.
  p = {};
  p.MaximumVolume = 50.0;
  EXPECT_EQ(loc::GroupCandidateRegions(samples, g, p).size(), 2u);
}

TEST(LinesOfCurvatureCandidates, GroupingBadInputs)
{
  const auto                   g = UnitGrid(10);
  std::vector<loc::WallSample> unsorted = { { 5, 0.95f, 0.2f }, { 3, 0.95f, 0.2f } };
  EXPECT_THROW(loc::GroupCandidateRegions(unsorted, g, {}), itk::ExceptionObject);
  std::vector<loc::WallSample> outside = { { 1000, 0.95f, 0.2f } };
  EXPECT_THROW(loc::GroupCandidateRegions(outside, g, {}), itk::ExceptionObject);
  loc::CandidateRegionParameters p;
  p.GrowthShapeIndex = 0.95; // above the seed threshold
  EXPECT_THROW(loc::ValidateCandidateRegionParameters(p), itk::ExceptionObject);
  p = {};
  p.MaximumSeedCurvedness = 0.03; // below the minimum
  EXPECT_THROW(loc::ValidateCandidateRegionParameters(p), itk::ExceptionObject);
  p = {};
  p.MergeDistance = std::nan("");
  EXPECT_THROW(loc::ValidateCandidateRegionParameters(p), itk::ExceptionObject);
  p = {};
  p.MinimumVolume = 100.0;
  p.MaximumVolume = 50.0;
  EXPECT_THROW(loc::ValidateCandidateRegionParameters(p), itk::ExceptionObject);
  EXPECT_TRUE(loc::GroupCandidateRegions({}, g, {}).empty());
}

// ---------------------------------------------------------------------------------------------------
// The detector on analytic scenes
// ---------------------------------------------------------------------------------------------------

namespace {
/** Checks that every bump of the scene has a candidate within its diameter of its centre, with a cap-like
 * patch of about its size, and that no other candidate exists; returns the matched extent per bump. */
std::vector<double>
ExpectBumpsFound(const TubeScene & scene, const std::vector<loc::PolypCandidate> & candidates)
{
  std::vector<int>    matchOf(candidates.size(), -1);
  std::vector<double> extentOf(scene.Bumps.size(), 0.0);
  for (std::size_t b = 0; b < scene.Bumps.size(); ++b)
  {
    const Point3 centre = scene.BumpCentre(scene.Bumps[b]);
    const double d = scene.Bumps[b].Diameter;
    int          best = -1;
    for (std::size_t c = 0; c < candidates.size(); ++c)
    {
      if (Distance(candidates[c].Center, centre) <= d &&
          (best < 0 || Distance(candidates[c].Center, centre) < Distance(candidates[best].Center, centre)))
      {
        best = static_cast<int>(c);
      }
    }
    if (best < 0)
    {
      ADD_FAILURE() << "bump " << b << " of " << d << " mm at z = " << centre[2] << " not found";
      continue;
    }
    matchOf[best] = static_cast<int>(b);
    const auto & c = candidates[best];
    // The patch is the cap: its extent follows the bump's diameter and its shape is cap-like.
    EXPECT_GT(c.ExtentMM, 0.5 * d) << "bump " << b;
    EXPECT_LT(c.ExtentMM, 1.6 * d) << "bump " << b;
    EXPECT_GE(c.MeanShapeIndex, 0.85);
    EXPECT_GT(c.MeanCurvedness, 0.5 / d);
    EXPECT_LT(c.MeanCurvedness, 4.0 / d);
    extentOf[b] = c.ExtentMM;
  }
  // Nothing else: the folds and the smooth wall give no candidate.
  for (std::size_t c = 0; c < candidates.size(); ++c)
  {
    EXPECT_GE(matchOf[c], 0) << "false candidate " << candidates[c].Id << " at z = " << candidates[c].Center[2];
  }
  return extentOf;
}
} // namespace

TEST(LinesOfCurvatureCandidates, BumpsOfKnownPositionAndSizeAreFound)
{
  const TubeScene scene = BumpyTube();
  const auto      image = scene.Render(CentredGrid(70.0, 100.0));
  const auto      extentOf = ExpectBumpsFound(scene, Detect(image));
  // Larger bumps give larger patches.
  EXPECT_GT(extentOf[0], extentOf[2]); // 10 mm > 8 mm
  EXPECT_GT(extentOf[2], extentOf[1]); // 8 mm > 6 mm
}

TEST(LinesOfCurvatureCandidates, CentresArePhysicalOnARotatedGrid)
{
  // The same scene on a grid turned by 30 degrees about z and shifted: the candidates stay on the bumps'
  // physical centres.
  const TubeScene scene = BumpyTube();
  Grid            grid = CentredGrid(70.0, 100.0);
  const double    c = std::cos(M_PI / 6.0), s = std::sin(M_PI / 6.0);
  grid.Direction = { { c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0 } };
  const Point3 shift{ { 0.3, -0.2, 0.5 } };
  for (unsigned int a = 0; a < 3; ++a)
  {
    double rotated = 0.0;
    for (unsigned int b = 0; b < 3; ++b)
    {
      rotated += grid.Direction[3 * a + b] * grid.Origin[b];
    }
    grid.Origin[a] = rotated + shift[a];
  }
  ExpectBumpsFound(scene, Detect(scene.Render(grid, 11)));
}

TEST(LinesOfCurvatureCandidates, SmoothTubeGivesNone)
{
  TubeScene             scene;
  const auto            image = scene.Render(CentredGrid(70.0, 100.0), 7);
  DetectorType::Pointer detector;
  const auto            candidates = Detect(image, 0, &detector);
  EXPECT_TRUE(candidates.empty());
  // The band is the wall: about its area times its depth, a shell around the tube.
  EXPECT_GT(detector->GetNumberOfBandVoxels(), 2.0 * M_PI * scene.TubeRadius * 100.0 / (0.77 * 1.6));
}

TEST(LinesOfCurvatureCandidates, FoldsAreNotCaps)
{
  TubeScene scene;
  scene.Folds = { { -20.0, 3.0, 2.0 }, { 0.0, 5.0, 2.5 }, { 20.0, 8.0, 3.0 } };
  const auto image = scene.Render(CentredGrid(70.0, 100.0), 3);
  EXPECT_TRUE(Detect(image).empty());
}

TEST(LinesOfCurvatureCandidates, SameCandidatesForAnyNumberOfThreads)
{
  const auto image = BumpyTube().Render(CentredGrid(70.0, 100.0), 5);
  const auto one = Detect(image, 1);
  const auto three = Detect(image, 3);
  EXPECT_EQ(loc::FormatCandidatesCsv(one), loc::FormatCandidatesCsv(three));
  EXPECT_FALSE(one.empty());
}

TEST(LinesOfCurvatureCandidates, CsvIsWrittenAtomically)
{
  const auto        image = BumpyTube().Render(CentredGrid(70.0, 100.0), 2);
  const auto        candidates = Detect(image);
  const std::string file = "candidates-test.csv";
  loc::WriteCandidatesCsv(file, candidates);
  std::ifstream in(file);
  std::string   line;
  std::getline(in, line);
  EXPECT_EQ(line, "id,x,y,z,voxels,volume_mm3,extent_mm,mean_si,mean_cv");
  std::size_t rows = 0;
  while (std::getline(in, line))
  {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 8);
  }
  EXPECT_EQ(rows, candidates.size());
  std::remove(file.c_str());
  EXPECT_THROW(loc::WriteCandidatesCsv("no-such-directory/x.csv", candidates), itk::ExceptionObject);
}

TEST(LinesOfCurvatureCandidates, DetectorBadInputs)
{
  TubeScene  scene;
  const auto image = scene.Render(CentredGrid(40.0, 20.0));
  auto       detector = DetectorType::New();
  detector->SetInput(image);
  EXPECT_THROW(detector->Update(), itk::ExceptionObject) << "no lumen mask";

  auto small = loc::LumenMaskImageType::New();
  small->SetRegions(loc::LumenMaskImageType::RegionType(loc::LumenMaskImageType::SizeType{ { 8, 8, 8 } }));
  small->Allocate();
  small->FillBuffer(0);
  detector->SetLumenMask(small);
  EXPECT_THROW(detector->Update(), itk::ExceptionObject) << "mask of another size";

  const auto lumen = loc::SegmentColonLumen(image);
  detector->SetLumenMask(lumen.Mask);
  detector->SetSigma(0.0);
  EXPECT_THROW(detector->Update(), itk::ExceptionObject) << "sigma 0";
  detector->SetSigma(2.0);
  detector->SetGrowthShapeIndex(0.95);
  EXPECT_THROW(detector->Update(), itk::ExceptionObject) << "growth above seed";
  detector->SetGrowthShapeIndex(0.8);
  detector->Update();
  EXPECT_TRUE(detector->GetCandidates().empty());

  // An empty lumen: no band, no candidates, no error.
  auto empty = loc::LumenMaskImageType::New();
  empty->CopyInformation(image);
  empty->SetRegions(image->GetLargestPossibleRegion());
  empty->Allocate();
  empty->FillBuffer(0);
  detector->SetLumenMask(empty);
  detector->Update();
  EXPECT_TRUE(detector->GetCandidates().empty());
  EXPECT_EQ(detector->GetNumberOfBandVoxels(), 0u);

  std::ostringstream print;
  detector->Print(print);
  EXPECT_NE(print.str().find("MergeDistance: 10"), std::string::npos);
}
