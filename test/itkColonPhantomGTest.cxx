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
// The colon phantom: deterministic for a seed whatever the threading, HU levels and partial volume
// against the erfc edge model, noise statistics, and a truth that agrees with the volume.
#include "itkColonPhantomImageSource.h"
#include "itkCommand.h"
#include "itkDicomSeriesWriter.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkJsonValue.h"
#include "itkPolypStudy.h"

#include "gtest/gtest.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <utility>
#include <vector>

using namespace itk::LinesOfCurvature;

namespace {
using ImageType = itk::Image<float, 3>;
using SourceType = itk::ColonPhantomImageSource<ImageType>;
using P3 = std::array<double, 3>;

/** A small phantom (142 x 142 x 240 mm at the default spacing): quick to make, room for four polyps. */
SourceType::Pointer
SmallSource(std::uint64_t seed, double noise, unsigned polyps = 4)
{
  auto                 source = SourceType::New();
  SourceType::SizeType size{ { 184, 184, 150 } };
  source->SetSize(size);
  source->SetSeed(seed);
  source->SetNoiseSigma(noise);
  source->SetNumberOfPolyps(polyps);
  return source;
}

P3
Along(const P3 & p, const P3 & d, double t)
{
  return { p[0] + t * d[0], p[1] + t * d[1], p[2] + t * d[2] };
}

P3
Lerp(const P3 & a, const P3 & b, double u)
{
  return { a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]), a[2] + u * (b[2] - a[2]) };
}

double
Distance(const P3 & a, const P3 & b)
{
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

/** Value of the image at the voxel nearest a physical point. */
float
At(const ImageType * image, const P3 & p)
{
  ImageType::PointType q;
  q[0] = p[0];
  q[1] = p[1];
  q[2] = p[2];
  ImageType::IndexType index;
  EXPECT_TRUE(image->TransformPhysicalPointToIndex(q, index));
  return image->GetPixel(index);
}

/** Is a point of the undisturbed wall far from every polyp, mimic and fold? */
bool
Undisturbed(const ColonPhantomModel & model, double s, const P3 & wall, double margin)
{
  for (const auto & f : model.GetFolds())
  {
    if (std::abs(s - f.ArcLength) < f.HalfWidth + margin)
    {
      return false;
    }
  }
  for (const auto & p : model.GetPolyps())
  {
    if (Distance(wall, p.Base) < p.Diameter + p.Height + margin)
    {
      return false;
    }
  }
  for (const auto & m : model.GetMimics())
  {
    const bool hit = m.Kind == MimicKind::RectalTube ? s < Distance(m.Centre, m.End) + 40.0
                                                     : Distance(wall, m.Centre) < m.Diameter + margin;
    if (hit)
    {
      return false;
    }
  }
  return true;
}
} // namespace

TEST(ColonPhantom, SameSeedSameVolumeWhateverTheThreading)
{
  auto one = SmallSource(7, 20.0);
  one->SetNumberOfWorkUnits(1);
  one->Update();
  auto many = SmallSource(7, 20.0);
  many->SetNumberOfWorkUnits(7);
  many->Update();
  const auto n = one->GetOutput()->GetBufferedRegion().GetNumberOfPixels();
  ASSERT_EQ(n, many->GetOutput()->GetBufferedRegion().GetNumberOfPixels());
  EXPECT_EQ(
    0, std::memcmp(one->GetOutput()->GetBufferPointer(), many->GetOutput()->GetBufferPointer(), n * sizeof(float)));
  EXPECT_EQ(one->GetModel().TruthJson(), many->GetModel().TruthJson());

  auto other = SmallSource(8, 20.0);
  other->Update();
  EXPECT_NE(
    0, std::memcmp(one->GetOutput()->GetBufferPointer(), other->GetOutput()->GetBufferPointer(), n * sizeof(float)));
  EXPECT_NE(one->GetModel().TruthJson(), other->GetModel().TruthJson());
}

TEST(ColonPhantom, FastPathAgreesWithThePointEvaluation)
{
  auto source = SmallSource(3, 0.0);
  source->Update();
  const auto &      model = source->GetModel();
  const ImageType * image = source->GetOutput();
  const auto        size = image->GetLargestPossibleRegion().GetSize();
  PortableRandom    random(99);
  int               nearColon = 0;
  for (int n = 0; n < 3000; ++n)
  {
    ImageType::IndexType index;
    for (unsigned d = 0; d < 3; ++d)
    {
      index[d] = static_cast<long>(random.Uniform() * size[d]);
    }
    ImageType::PointType q;
    image->TransformIndexToPhysicalPoint(index, q);
    const double expected = model.EvaluateNoiseFree({ q[0], q[1], q[2] });
    EXPECT_NEAR(image->GetPixel(index), expected, 1e-3) << index;
    nearColon += expected < -500 && std::abs(q[0]) < 60 && std::abs(q[1]) < 60;
  }
  EXPECT_GT(nearColon, 30); // the sample did cross the colon
}

TEST(ColonPhantom, HULevelsAndPartialVolumeFollowTheEdgeModel)
{
  auto source = SmallSource(5, 0.0);
  source->SetWallThickness(6.0); // thick enough for the wall's own value to show
  source->Update();
  const auto &      model = source->GetModel();
  const ImageType * image = source->GetOutput();

  // Outside air in a corner; lumen air on the centreline; fat beside the colon.
  ImageType::IndexType corner{ { 0, 0, 0 } };
  EXPECT_NEAR(image->GetPixel(corner), -1000.0, 1e-3);
  const auto & line = model.GetCentreline();
  const P3     middle = line[line.size() / 2];
  EXPECT_NEAR(model.EvaluateNoiseFree(middle), -1000.0, 0.5);

  // Blur of the edge model: s = sqrt(EdgeBlur^2 + |spacing|^2 / 36).
  const double s = std::sqrt(0.36 + (0.77 * 0.77 * 2 + 1.6 * 1.6) / 36.0);
  int          checked = 0;
  for (int n = 0; n < 400 && checked < 12; ++n)
  {
    const double arc = model.GetLength() * (0.25 + 0.5 * n / 400.0);
    const double theta = 2.39996 * n;
    P3           inward;
    const P3     wall = model.WallPoint(arc, theta, &inward);
    if (!Undisturbed(model, arc, wall, 6.0))
    {
      continue;
    }
    ++checked;
    // Air-tissue edge: half way at the surface, erfc(1/sqrt2)/2 = 0.1587 tissue one blur width inside the air.
    EXPECT_NEAR(model.EvaluateNoiseFree(wall), -480.0, 8.0);
    EXPECT_NEAR(model.EvaluateNoiseFree(Along(wall, inward, s)), -1000.0 + 0.1587 * 1040.0, 12.0);
    EXPECT_NEAR(model.EvaluateNoiseFree(Along(wall, inward, -s)), -1000.0 + 0.8413 * 1040.0, 12.0);
    // Wall tissue in its middle, fat outside it.
    EXPECT_NEAR(model.EvaluateNoiseFree(Along(wall, inward, -3.0)), 40.0, 1.0);
    EXPECT_NEAR(model.EvaluateNoiseFree(Along(wall, inward, -12.0)), -100.0, 1.0);
    // Not binary: a profile across the edge at 0.2 mm steps passes through intermediate values.
    int intermediate = 0;
    for (double t = -2.0; t <= 2.0; t += 0.2)
    {
      const double v = model.EvaluateNoiseFree(Along(wall, inward, t));
      intermediate += v > -950.0 && v < 0.0;
    }
    EXPECT_GE(intermediate, 5);
    (void)image;
  }
  EXPECT_GE(checked, 8);
}

TEST(ColonPhantom, NoiseHasTheRequestedSpreadAndCorrelation)
{
  auto clean = SmallSource(4, 0.0);
  clean->Update();
  for (const double correlation : { 0.0, 1.0 })
  {
    auto noisy = SmallSource(4, 20.0);
    noisy->SetNoiseCorrelation(correlation);
    noisy->Update();
    const float * a = noisy->GetOutput()->GetBufferPointer();
    const float * b = clean->GetOutput()->GetBufferPointer();
    const auto    n = noisy->GetOutput()->GetBufferedRegion().GetNumberOfPixels();
    double        sum = 0, sum2 = 0, lag = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
      const double e = a[i] - b[i];
      sum += e;
      sum2 += e * e;
      if (i + 1 < n)
      {
        lag += e * (a[i + 1] - b[i + 1]);
      }
    }
    const double mean = sum / n;
    const double sd = std::sqrt(sum2 / n - mean * mean);
    EXPECT_NEAR(mean, 0.0, 0.1) << correlation;
    EXPECT_NEAR(sd, 20.0, correlation > 0 ? 0.6 : 0.1) << correlation;
    const double r = lag / n / (sd * sd);
    if (correlation > 0)
    {
      // Gaussian of 1 mm at 0.77 mm pixels: neighbour correlation exp(-0.77^2 / 4) = 0.86.
      EXPECT_NEAR(r, std::exp(-0.77 * 0.77 / 4.0), 0.05);
    }
    else
    {
      EXPECT_NEAR(r, 0.0, 0.01);
    }
  }
}

TEST(ColonPhantom, TruthAgreesWithTheVolume)
{
  int shapes[3] = { 0, 0, 0 };
  int tagged = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed)
  {
    auto source = SmallSource(seed, 0.0);
    source->Update();
    const auto & model = source->GetModel();
    ASSERT_EQ(model.GetPolyps().size(), 4u);
    for (const auto & p : model.GetPolyps())
    {
      ++shapes[static_cast<int>(p.Shape)];
      EXPECT_GE(p.Diameter, 3.0);
      EXPECT_LE(p.Diameter, 15.0);
      if (p.Shape == PolypShape::Flat)
      {
        EXPECT_LT(p.Height, 3.0);
      }
      if (p.Shape == PolypShape::Sessile)
      {
        EXPECT_NEAR(p.Height / (0.5 * p.Diameter), 1.0, 0.2 + 1e-9);
      }
      if (p.Shape == PolypShape::Pedunculated)
      {
        EXPECT_GT(p.Height, p.Diameter);
      }
      // The centre is tissue, in the image as well as in the model.
      EXPECT_GT(model.EvaluateNoiseFree(p.Centre), -150.0) << "seed " << seed << " polyp " << p.Id;
      EXPECT_GT(At(source->GetOutput(), p.Centre), -400.0) << "seed " << seed << " polyp " << p.Id;
      // It stands in air: beyond its top along the axis, and (mostly) beside it.
      const double top = p.Shape == PolypShape::Pedunculated ? 0.5 * p.Diameter : 0.5 * p.Height;
      EXPECT_LT(model.EvaluateNoiseFree(Along(p.Centre, p.Axis, top + 3.0)), -900.0) << "polyp " << p.Id;
      // Along the colon (where the wall is straight), just beyond its edge, at its centre's height.
      const auto & line = model.GetCentreline();
      std::size_t  nearest = 0;
      for (std::size_t n = 0; n < line.size(); ++n)
      {
        nearest = Distance(line[n], p.Base) < Distance(line[nearest], p.Base) ? n : nearest;
      }
      const auto & a = line[nearest > 0 ? nearest - 1 : 0];
      const auto & b = line[std::min(nearest + 1, line.size() - 1)];
      P3           t{ b[0] - a[0], b[1] - a[1], b[2] - a[2] };
      const double length = std::hypot(t[0], t[1], t[2]);
      for (auto & c : t)
      {
        c /= length;
      }
      for (const double side : { -1.0, 1.0 })
      {
        EXPECT_LT(model.EvaluateNoiseFree(Along(p.Centre, t, side * (0.5 * p.Diameter + 1.2))), -500.0)
          << "seed " << seed << " polyp " << p.Id << " " << PolypShapeName(p.Shape);
      }
    }
    for (const auto & m : model.GetMimics())
    {
      if (m.Kind == MimicKind::TaggedStoolBall || m.Kind == MimicKind::StoolBall)
      {
        tagged += m.Kind == MimicKind::TaggedStoolBall;
        EXPECT_NEAR(model.EvaluateNoiseFree(m.Centre), m.HU, 0.05 * std::abs(m.HU) + 5.0);
      }
      if (m.Kind == MimicKind::TaggedStoolBall)
      {
        EXPECT_GE(m.HU, 300.0);
        EXPECT_LE(m.HU, 600.0);
      }
      if (m.Kind == MimicKind::RectalTube)
      {
        // Hollow: air on its axis, its plastic wall (radii 2.5..4 mm) bright around it.
        const P3 middle{ 0.5 * (m.Centre[0] + m.End[0]),
                         0.5 * (m.Centre[1] + m.End[1]),
                         0.5 * (m.Centre[2] + m.End[2]) };
        EXPECT_NEAR(model.EvaluateNoiseFree(middle), -1000.0, 1.0);
        P3           axis{ m.End[0] - m.Centre[0], m.End[1] - m.Centre[1], m.End[2] - m.Centre[2] };
        P3           across{ axis[1], -axis[0], 0.0 };
        const double norm = std::hypot(across[0], across[1]);
        for (auto & c : across)
        {
          c /= norm;
        }
        EXPECT_GT(model.EvaluateNoiseFree(Along(middle, across, 3.25)), -400.0);
        EXPECT_GT(model.EvaluateNoiseFree(Along(middle, across, -3.25)), -400.0);
      }
    }
    // Folds every 20..40 mm, 3..8 mm high.
    const auto & folds = model.GetFolds();
    ASSERT_GE(folds.size(), 2u);
    for (std::size_t n = 0; n < folds.size(); ++n)
    {
      EXPECT_GE(folds[n].Height, 3.0);
      EXPECT_LE(folds[n].Height, 8.0);
      EXPECT_GT(model.EvaluateNoiseFree(Along(folds[n].Crest, { 0, 0, 0 }, 0)), -1000.0 + 0.3 * 1040.0);
      if (n > 0)
      {
        const double gap = folds[n].ArcLength - folds[n - 1].ArcLength;
        EXPECT_GE(gap, 20.0);
        EXPECT_LE(gap, 40.0);
      }
    }
    const std::string json = model.TruthJson();
    std::size_t       count = 0;
    for (std::size_t at = json.find("\"shape\""); at != std::string::npos; at = json.find("\"shape\"", at + 1))
    {
      ++count;
    }
    EXPECT_EQ(count, model.GetPolyps().size());
  }
  EXPECT_GT(shapes[0], 0);
  EXPECT_GT(shapes[1], 0);
  EXPECT_GT(shapes[2], 0);
  EXPECT_GT(tagged, 0);
}

TEST(ColonPhantom, BadParametersAreRefusedWithOneLine)
{
  auto check = [](SourceType::Pointer source, const char * words) {
    try
    {
      source->Update();
      ADD_FAILURE() << "no exception for " << words;
    }
    catch (const itk::ExceptionObject & e)
    {
      const std::string what = e.GetDescription();
      EXPECT_NE(what.find(words), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  };
  auto                 tooSmall = SmallSource(1, 20.0);
  SourceType::SizeType size{ { 64, 64, 64 } };
  tooSmall->SetSize(size);
  check(tooSmall, "too small");
  auto crowded = SmallSource(1, 20.0, 100);
  check(crowded, "cannot place");
  auto                    badSpacing = SmallSource(1, 20.0);
  SourceType::SpacingType spacing;
  spacing.Fill(0.0);
  badSpacing->SetSpacing(spacing);
  check(badSpacing, "spacing");
  auto badNoise = SmallSource(1, -1.0);
  check(badNoise, "noise");
}

TEST(ColonPhantom, IntegerOutputProgressAndPrintSelf)
{
  auto floats = SmallSource(2, 20.0);
  floats->Update();
  using ShortSource = itk::ColonPhantomImageSource<itk::Image<short, 3>>;
  auto                  shorts = ShortSource::New();
  ShortSource::SizeType size{ { 184, 184, 150 } };
  shorts->SetSize(size);
  shorts->SetSeed(2);
  shorts->SetNumberOfPolyps(4);
  double last = -1.0;
  int    events = 0;
  auto   observer = itk::CStyleCommand::New();
  struct Progress
  {
    ShortSource * Source;
    double *      Last;
    int *         Events;
  } state{ shorts.GetPointer(), &last, &events };
  observer->SetClientData(&state);
  observer->SetCallback([](itk::Object *, const itk::EventObject &, void * data) {
    auto * s = static_cast<Progress *>(data);
    *s->Last = s->Source->GetProgress();
    ++*s->Events;
  });
  shorts->AddObserver(itk::ProgressEvent(), observer);
  shorts->Update();
  EXPECT_GE(events, 2);
  EXPECT_DOUBLE_EQ(last, 1.0);
  const float * f = floats->GetOutput()->GetBufferPointer();
  const short * s = shorts->GetOutput()->GetBufferPointer();
  for (std::size_t n = 0; n < floats->GetOutput()->GetBufferedRegion().GetNumberOfPixels(); n += 97)
  {
    ASSERT_EQ(s[n], static_cast<short>(std::round(f[n]))) << n;
  }
  std::ostringstream printed;
  shorts->Print(printed);
  for (const char * name : { "Seed: 2",
                             "NumberOfPolyps: 4",
                             "Size",
                             "Spacing",
                             "NoiseSigma: 20",
                             "NoiseCorrelation",
                             "EdgeBlur",
                             "MinimumPolypDiameter",
                             "MaximumPolypDiameter",
                             "NumberOfStoolBalls",
                             "NumberOfBumps",
                             "RectalTube",
                             "AirHU",
                             "FatHU",
                             "SoftTissueHU",
                             "PolypHU",
                             "WallThickness" })
  {
    EXPECT_NE(printed.str().find(name), std::string::npos) << name;
  }
}

TEST(ColonPhantom, TruthJsonIsReadBackByTheStudyReader)
{
  auto source = SmallSource(9, 20.0);
  source->Update();
  const auto &    model = source->GetModel();
  const ScanTruth truth = ParseScanTruth(ParseJson(model.TruthJson(), "truth.json"), "truth.json");
  ASSERT_EQ(truth.Polyps.size(), model.GetPolyps().size());
  for (std::size_t n = 0; n < truth.Polyps.size(); ++n)
  {
    const auto & p = model.GetPolyps()[n];
    EXPECT_EQ(truth.Polyps[n].Shape, PolypShapeName(p.Shape));
    EXPECT_NEAR(truth.Polyps[n].Diameter, p.Diameter, 1e-4);
    EXPECT_LT(Distance(truth.Polyps[n].Centre, p.Centre), 1e-3);
  }
  EXPECT_TRUE(truth.HasGrid);
  EXPECT_NO_THROW(CheckTruthMatchesScan(truth, source->GetOutput(), "truth.json"));
  const auto json = ParseJson(model.TruthJson(), "truth.json");
  EXPECT_EQ(json.Get("mimics", "truth").AsArray("mimics").size(), model.GetMimics().size());
}

namespace {
/** The noise-free small phantom of `seed` without fluid and with `depth` mm of tagged fluid: the same scene. */
std::pair<SourceType::Pointer, SourceType::Pointer>
DryAndWet(std::uint64_t seed, double depth)
{
  auto dry = SmallSource(seed, 0.0);
  dry->Update();
  auto wet = SmallSource(seed, 0.0);
  wet->SetFluidDepth(depth);
  wet->Update();
  return { dry, wet };
}
} // namespace

TEST(ColonPhantom, TaggedFluidFillsTheLumenBelowTheLevel)
{
  const auto [dry, wet] = DryAndWet(6, 15.0);
  const double level = wet->GetModel().GetFluidLevel();
  EXPECT_GT(dry->GetModel().GetFluidLevel(), 1e100);
  EXPECT_EQ(dry->GetModel().GetPolyps().size(), wet->GetModel().GetPolyps().size()); // the same scene
  const double blur = 4.0 * std::sqrt(0.36 + (0.77 * 0.77 * 2 + 1.6 * 1.6) / 36.0);
  const auto * a = dry->GetOutput();
  const auto * b = wet->GetOutput();
  long         fluid = 0, changedAboveLevel = 0, fluidWasNotAir = 0;
  for (itk::ImageRegionConstIteratorWithIndex<ImageType> it(b, b->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    ImageType::PointType q;
    b->TransformIndexToPhysicalPoint(it.GetIndex(), q);
    const float before = a->GetPixel(it.GetIndex());
    if (it.Get() != before && q[1] < level - blur)
    {
      ++changedAboveLevel;
    }
    if (std::abs(it.Get() - 450.0) < 1.0)
    {
      ++fluid;
      bool nearStool = false; // a submerged tagged stool ball blends with the fluid
      for (const auto & m : wet->GetModel().GetMimics())
      {
        nearStool |=
          m.Kind == MimicKind::TaggedStoolBall && Distance({ q[0], q[1], q[2] }, m.Centre) < 0.5 * m.Diameter + 3.0;
      }
      fluidWasNotAir += it.Get() != before && before > -990.0 && !nearStool;
    }
  }
  EXPECT_EQ(changedAboveLevel, 0);
  EXPECT_GT(fluid, 1000);
  EXPECT_EQ(fluidWasNotAir, 0);
  const std::string json = wet->GetModel().TruthJson();
  EXPECT_NE(json.find("\"fluid_level_y\": " + std::to_string(level).substr(0, 4)), std::string::npos);
  EXPECT_NE(dry->GetModel().TruthJson().find("\"fluid_level_y\": null"), std::string::npos);
}

// Partial volume under the fluid is linear in the materials: where the wall meets the fluid, the fluid takes the
// place of the air the same voxel holds in the dry scene, not of the wall (wet = dry + (fluid - air) x the voxel's
// air fraction).  Mixing the fluid over the voxel's whole value instead puts a film of air between the fluid and the
// wall: 260 HU less than the materials give half way through the wall's step.
TEST(ColonPhantom, FluidTakesThePlaceOfTheAirNotOfTheWall)
{
  const auto [dry, wet] = DryAndWet(6, 15.0);
  const auto & model = wet->GetModel();
  const double level = model.GetFluidLevel();
  const double blur = 4.0 * std::sqrt(0.36 + (0.77 * 0.77 * 2 + 1.6 * 1.6) / 36.0);
  const double air = wet->GetAirHU(), tissue = wet->GetSoftTissueHU(), fluid = wet->GetFluidHU();
  const auto * a = dry->GetOutput();
  const auto * b = wet->GetOutput();
  long         wall = 0, linear = 0;
  double       worst = 0.0;
  for (itk::ImageRegionConstIteratorWithIndex<ImageType> it(b, b->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    ImageType::PointType q;
    b->TransformIndexToPhysicalPoint(it.GetIndex(), q);
    const double before = a->GetPixel(it.GetIndex());
    if (q[1] < level + blur || before <= -900.0 || before >= -100.0 || it.Get() == before)
    {
      continue; // not the colon wall's step (which the fluid changes) well under the level
    }
    const P3 x{ { q[0], q[1], q[2] } };
    bool     nearObject = false;
    for (const auto & p : model.GetPolyps())
    {
      nearObject |= Distance(x, p.Centre) < 0.5 * p.Diameter + 4.0;
    }
    for (const auto & m : model.GetMimics())
    {
      nearObject |= Distance(x, m.Centre) < 0.5 * m.Diameter + 4.0;
    }
    if (nearObject)
    {
      continue;
    }
    ++wall;
    const double expected = before + (fluid - air) * (tissue - before) / (tissue - air);
    const double error = std::abs(static_cast<double>(it.Get()) - expected);
    linear += error < 2.0;
    worst = std::max(worst, error);
  }
  std::cout << "wall under the fluid: " << linear << " of " << wall << " voxels within 2 HU of the linear mix (worst "
            << worst << " HU)\n";
  EXPECT_GT(wall, 200);
  EXPECT_GE(linear, 0.95 * static_cast<double>(wall));
}

namespace {
/** FNV-1a over bytes: a checksum that fixes the default phantom's voxels and truth. */
std::uint64_t
Fnv1a(const void * data, std::size_t bytes, std::uint64_t hash = 0xcbf29ce484222325ULL)
{
  const auto * b = static_cast<const unsigned char *>(data);
  for (std::size_t n = 0; n < bytes; ++n)
  {
    hash = (hash ^ b[n]) * 0x100000001b3ULL;
  }
  return hash;
}
} // namespace

TEST(ColonPhantom, DefaultPhantomIsUnchanged)
{
  // The fixed phantom is the reference the detection figures were measured on: its voxels and its truth
  // stay the same for a seed and options, whatever else the generator learns.
  auto                 source = SourceType::New();
  SourceType::SizeType size{ { 184, 184, 96 } };
  source->SetSize(size);
  source->SetSeed(11);
  source->SetNumberOfPolyps(2);
  source->SetNoiseCorrelation(0.8);
  source->Update();
  const auto        n = source->GetOutput()->GetBufferedRegion().GetNumberOfPixels();
  const std::string truth = source->GetModel().TruthJson();
  std::printf("default phantom checksums: voxels %016llx truth %016llx\n",
              static_cast<unsigned long long>(Fnv1a(source->GetOutput()->GetBufferPointer(), n * sizeof(float))),
              static_cast<unsigned long long>(Fnv1a(truth.data(), truth.size())));
  EXPECT_EQ(Fnv1a(source->GetOutput()->GetBufferPointer(), n * sizeof(float)), 0xc2f9dffe9731ccadULL);
  EXPECT_EQ(Fnv1a(truth.data(), truth.size()), 0x103c0975c700dd6bULL);
}

// ----------------------------------------------------------------------------------------------------
// The randomized family.

namespace {
constexpr double SmallBudget = 4.0e6; // voxels: quick scans for the tests

/** Noise-free voxels of slices k0 .. k0 + n - 1 of a model (x fastest). */
std::vector<float>
NoiseFreeSlices(const ColonPhantomModel & model, long k0, long n)
{
  const auto &       size = model.GetParameters().Size;
  std::vector<float> out(static_cast<std::size_t>(size[0]) * size[1] * n);
  for (long k = 0; k < n; ++k)
  {
    for (long j = 0; j < static_cast<long>(size[1]); ++j)
    {
      model.FillRow(0, j, k0 + k, size[0], out.data() + (k * size[1] + j) * size[0]);
    }
  }
  return out;
}

SourceType::Pointer
RandomSource(std::uint64_t seed, const std::string & stratum, double budget = SmallBudget)
{
  auto source = SourceType::New();
  source->SetConditions(DrawPhantomConditions(seed, stratum, budget));
  return source;
}

/** A point of the undisturbed inner wall of a randomized scan (far from folds and objects) and its inward normal. */
bool
QuietWallPoint(const ColonPhantomModel & model, int n, P3 * wall, P3 * inward)
{
  // The wall's normal lies in the image plane (the slice normal is the third column of the direction).
  const auto d = model.GetDirection();
  const P3   slice{ d[2], d[5], d[8] };
  for (int attempt = n; attempt < n + 3000; ++attempt)
  {
    const double s = model.GetLength() * (0.2 + 0.6 * ((attempt * 0.618034) - std::floor(attempt * 0.618034)));
    *wall = model.WallPoint(s, 2.39996 * attempt, inward);
    bool quiet = model.LumenRadius(s) > 8.0 &&
                 std::abs(model.LumenRadius(s + 1.0) - model.LumenRadius(s - 1.0)) < 0.2 &&
                 std::abs(inward->at(0) * slice[0] + inward->at(1) * slice[1] + inward->at(2) * slice[2]) < 0.3;
    for (const auto & f : model.GetFolds())
    {
      quiet &= std::abs(s - f.ArcLength) > f.HalfWidth + 3.0;
    }
    for (const auto & p : model.GetPolyps())
    {
      quiet &= Distance(*wall, p.Base) > 0.5 * p.Diameter + p.Height + 4.0;
    }
    for (const auto & m : model.GetMimics())
    {
      quiet &= Distance(*wall, m.Centre) > 0.5 * m.Diameter + 4.0;
      for (const auto & q : m.Path)
      {
        quiet &= Distance(*wall, q) > 15.0;
      }
    }
    if (model.GetFluidLevel() < 1e299)
    {
      quiet &= model.GetGravity() * ((*wall)[1] - model.GetFluidLevel()) < -6.0;
    }
    if (quiet)
    {
      return true;
    }
  }
  return false;
}

/** FWHM of the derivative of an edge profile sampled every `step` mm (the profile rises or falls). */
double
ProfileFwhm(const std::vector<double> & profile, double step)
{
  std::vector<double> lsf;
  for (std::size_t n = 1; n < profile.size(); ++n)
  {
    lsf.push_back(std::abs(profile[n] - profile[n - 1]));
  }
  const auto   peak = std::max_element(lsf.begin(), lsf.end()) - lsf.begin();
  const double half = 0.5 * lsf[static_cast<std::size_t>(peak)];
  double       left = 0, right = 0;
  for (auto n = peak; n > 0; --n)
  {
    if (lsf[static_cast<std::size_t>(n - 1)] < half)
    {
      const double a = lsf[static_cast<std::size_t>(n - 1)], b = lsf[static_cast<std::size_t>(n)];
      left = (n - 1) + (half - a) / (b - a);
      break;
    }
  }
  for (auto n = peak; n + 1 < static_cast<long>(lsf.size()); ++n)
  {
    if (lsf[static_cast<std::size_t>(n + 1)] < half)
    {
      const double a = lsf[static_cast<std::size_t>(n)], b = lsf[static_cast<std::size_t>(n + 1)];
      right = n + (a - half) / (a - b);
      break;
    }
  }
  return (right - left) * step;
}
} // namespace

TEST(ColonPhantomFamily, DrawnConditionsLieInTheirRanges)
{
  int planes[3] = { 0, 0, 0 }, kernels[3] = { 0, 0, 0 }, shapes[4] = { 0, 0, 0, 0 }, stool[3] = { 0, 0, 0 };
  int prone = 0, feetFirst = 0, white = 0, narrow = 0, open = 0, closed = 0, valves = 0, fluid = 0, balloons = 0;
  int undercut = 0, broad = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed)
  {
    const auto c = DrawPhantomConditions(seed, seed % 2 ? "standard" : "any");
    EXPECT_NO_THROW(CheckPhantomConditions(c));
    EXPECT_EQ(c.GeneratorVersion, "LinesOfCurvature colon phantom family 2");
    ++planes[static_cast<int>(c.Plane)];
    ++kernels[static_cast<int>(c.Kernel)];
    prone += c.Prone;
    feetFirst += c.FeetFirst;
    white += c.NoiseKind == PhantomNoiseKind::White;
    EXPECT_GE(c.NoiseHU, 10.0);
    EXPECT_LE(c.NoiseHU, 80.0);
    EXPECT_GE(c.PsfFwhm, 0.6);
    EXPECT_LE(c.PsfFwhm, 2.0);
    EXPECT_EQ(c.Overshoot > 0.0, c.Kernel == PhantomKernel::Sharp);
    for (unsigned d = 0; d < 2; ++d)
    {
      EXPECT_GE(c.Spacing[d], 0.5);
      EXPECT_LE(c.Spacing[d], 0.9);
    }
    EXPECT_GE(c.Spacing[2], 0.5);
    EXPECT_LE(c.Spacing[2], 3.0);
    EXPECT_GE(c.SliceThickness, 0.5);
    EXPECT_LE(c.SliceThickness, 3.0);
    EXPECT_LE(static_cast<double>(c.Size[0]) * c.Size[1] * c.Size[2], 30.0e6);
    EXPECT_GE(c.LumenRadius, 12.0);
    EXPECT_LE(c.LumenRadius + c.LumenRadiusAmplitude, 35.0);
    if (c.NarrowingRadius > 0.0)
    {
      ++narrow;
      EXPECT_GE(c.NarrowingRadius, 5.0);
      EXPECT_LE(c.NarrowingRadius, 10.0);
    }
    EXPECT_GE(c.Polyps.size(), 4u);
    for (const auto & p : c.Polyps)
    {
      ++shapes[static_cast<int>(p.Shape)];
      EXPECT_GE(p.Diameter, 3.0);
      EXPECT_LE(p.Diameter, 20.0);
      EXPECT_GE(p.HUOffset, -50.0);
      EXPECT_LE(p.HUOffset, 100.0);
      EXPECT_GE(p.AxisRatio, 1.0);
      EXPECT_LE(p.AxisRatio, 1.6);
      if (p.Shape == PolypShape::Sessile || p.Shape == PolypShape::Lobulated)
      {
        EXPECT_GE(p.Protrusion, 0.2);
        EXPECT_LE(p.Protrusion, 1.0);
        undercut += p.Protrusion > 0.6 && p.NeckFillet < 0.1 * p.Diameter;
        broad += p.NeckFillet > 0.2 * p.Diameter;
      }
      if (p.Shape == PolypShape::Lobulated)
      {
        EXPECT_GE(p.Lobes, 2u);
        EXPECT_LE(p.Lobes, 4u);
      }
      if (p.Shape == PolypShape::Flat)
      {
        EXPECT_LT(p.FlatHeight, 3.0 + 1e-9);
      }
    }
    EXPECT_GE(c.Stool.size(), 4u);
    for (const auto & s : c.Stool)
    {
      ++stool[static_cast<int>(s.Composition)];
      if (s.Composition == StoolComposition::Tagged)
      {
        EXPECT_GE(s.HU, 300.0);
        EXPECT_LE(s.HU, 1000.0);
      }
      else
      {
        EXPECT_GE(s.HU, -100.0);
        EXPECT_LE(s.HU, 50.0);
      }
    }
    open += c.RectalTubeOpen;
    closed += c.RectalTube && !c.RectalTubeOpen;
    balloons += c.BalloonDiameter > 0.0;
    valves += c.IleocecalValve;
    fluid += c.FluidDepth > 0.0;
  }
  // Every kind of condition occurs.
  for (int n = 0; n < 3; ++n)
  {
    EXPECT_GT(planes[n], 5) << n;
    EXPECT_GT(kernels[n], 10) << n;
    EXPECT_GT(stool[n], 20) << n;
  }
  for (int n = 0; n < 4; ++n)
  {
    EXPECT_GT(shapes[n], 50) << n;
  }
  EXPECT_GT(prone, 30);
  EXPECT_GT(feetFirst, 20);
  EXPECT_GT(white, 15);
  EXPECT_GT(narrow, 30);
  EXPECT_GT(open, 20);
  EXPECT_GT(closed, 20);
  EXPECT_GT(balloons, 30);
  EXPECT_GT(valves, 40);
  EXPECT_GT(fluid, 30);
  EXPECT_GT(undercut, 20);
  EXPECT_GT(broad, 20);
}

TEST(ColonPhantomFamily, EveryStratumDrawsItsExtreme)
{
  std::vector<std::string> drawn;
  for (const auto & stratum : PhantomStrata())
  {
    int flat = 0, polyps = 0, tagged = 0, stool = 0, fluid = 0;
    for (std::uint64_t seed = 1; seed <= 30; ++seed)
    {
      const auto        c = DrawPhantomConditions(seed, stratum.Name);
      const std::string n = stratum.Name;
      if (n == "any")
      {
        EXPECT_NE(c.Stratum, "any");
        drawn.push_back(c.Stratum);
        continue;
      }
      EXPECT_EQ(c.Stratum, n);
      if (n == "low-dose")
      {
        EXPECT_GE(c.NoiseHU, 50.0);
      }
      if (n == "thick-slices")
      {
        EXPECT_GE(c.Spacing[2], 2.0);
        EXPECT_GE(c.SliceThickness, 2.0);
      }
      if (n == "thin-slices")
      {
        EXPECT_LE(c.Spacing[2], 0.8);
        EXPECT_LE(c.SliceThickness, 0.8);
      }
      if (n == "smooth-kernel")
      {
        EXPECT_EQ(c.Kernel, PhantomKernel::Smooth);
        EXPECT_GE(c.PsfFwhm, 1.5);
      }
      if (n == "sharp-kernel")
      {
        EXPECT_EQ(c.Kernel, PhantomKernel::Sharp);
        EXPECT_GE(c.Overshoot, 0.15);
        EXPECT_LE(c.PsfFwhm, 0.9);
      }
      if (n == "prone")
      {
        EXPECT_TRUE(c.Prone);
      }
      if (n == "feet-first")
      {
        EXPECT_TRUE(c.FeetFirst);
      }
      if (n == "coronal")
      {
        EXPECT_EQ(c.Plane, PhantomPlane::Coronal);
      }
      if (n == "sagittal")
      {
        EXPECT_EQ(c.Plane, PhantomPlane::Sagittal);
      }
      if (n == "narrow-lumen")
      {
        EXPECT_LE(c.LumenRadius, 16.0);
        EXPECT_GT(c.NarrowingRadius, 0.0);
      }
      for (const auto & p : c.Polyps)
      {
        ++polyps;
        flat += p.Shape == PolypShape::Flat || p.Shape == PolypShape::Lobulated;
      }
      for (const auto & s : c.Stool)
      {
        ++stool;
        tagged += s.Composition != StoolComposition::Untagged;
      }
      fluid += c.FluidDepth > 0.0;
    }
    if (stratum.Name == "flat-lesions")
    {
      EXPECT_GT(flat, 0.7 * polyps);
    }
    if (stratum.Name == "tagged")
    {
      EXPECT_GT(tagged, 0.8 * stool);
      EXPECT_GE(fluid, 18);
    }
    if (stratum.Name == "standard")
    {
      EXPECT_LT(flat, 0.6 * polyps);
      EXPECT_LT(tagged, 0.7 * stool);
    }
  }
  std::sort(drawn.begin(), drawn.end());
  EXPECT_GE(std::unique(drawn.begin(), drawn.end()) - drawn.begin(), 8); // "any" spreads over the strata
  try
  {
    DrawPhantomConditions(1, "noisy");
    ADD_FAILURE() << "no exception for an unknown stratum";
  }
  catch (const itk::ExceptionObject & e)
  {
    const std::string what = e.GetDescription();
    EXPECT_NE(what.find("unknown phantom stratum \"noisy\""), std::string::npos) << what;
    EXPECT_NE(what.find("low-dose"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(ColonPhantomFamily, SameSeedSameScanWhateverTheThreading)
{
  auto one = RandomSource(21, "any");
  one->SetNumberOfWorkUnits(1);
  one->Update();
  auto many = RandomSource(21, "any");
  many->SetNumberOfWorkUnits(5);
  many->Update();
  const auto n = one->GetOutput()->GetBufferedRegion().GetNumberOfPixels();
  ASSERT_EQ(n, many->GetOutput()->GetBufferedRegion().GetNumberOfPixels());
  EXPECT_EQ(
    0, std::memcmp(one->GetOutput()->GetBufferPointer(), many->GetOutput()->GetBufferPointer(), n * sizeof(float)));
  EXPECT_EQ(one->GetModel().TruthJson(), many->GetModel().TruthJson());
  // Whole HU, as a scanner stores them.
  const float * v = one->GetOutput()->GetBufferPointer();
  for (std::size_t i = 0; i < n; i += 101)
  {
    ASSERT_EQ(v[i], std::round(v[i])) << i;
  }
  // The seed decides: the same seed and stratum through Randomize, another seed another scan.
  auto drawn = SourceType::New();
  drawn->RandomizeOn();
  drawn->SetSeed(21);
  drawn->SetStratum("any");
  EXPECT_EQ(drawn->GetModel().GetConditions()->Stratum, one->GetModel().GetConditions()->Stratum);
  auto other = RandomSource(22, "any");
  EXPECT_NE(one->GetModel().TruthJson(), other->GetModel().TruthJson());
}

TEST(ColonPhantomFamily, TruthJsonRoundTrip)
{
  for (const char * stratum : { "standard", "coronal", "tagged" })
  {
    const auto        drawn = DrawPhantomConditions(31, stratum, SmallBudget);
    ColonPhantomModel model(drawn);
    const std::string text = model.TruthJson();
    const auto        json = ParseJson(text, "truth.json");
    // The conditions come back exactly, and rebuild the same scene.
    const auto back = ConditionsFromJson(json.Get("conditions", "truth.json"), "truth.json: conditions");
    EXPECT_EQ(ConditionsToJson(back).Write(false), ConditionsToJson(drawn).Write(false));
    EXPECT_EQ(ColonPhantomModel(back).TruthJson(), text) << stratum;
    EXPECT_EQ(json.Get("stratum", "t").AsString("t"), stratum);
    EXPECT_TRUE(json.Get("randomized", "t").AsBoolean("t"));
    for (const char * key : { "noise_kind",
                              "noise_hu",
                              "psf_fwhm_mm",
                              "kernel",
                              "spacing_mm",
                              "slice_thickness_mm",
                              "plane",
                              "prone",
                              "feet_first",
                              "lumen_radius_mm",
                              "narrowing_radius_mm",
                              "fold_height_mm",
                              "polyps",
                              "stool",
                              "rectal_tube_open",
                              "ileocecal_valve",
                              "stratum",
                              "generator_version" })
    {
      EXPECT_TRUE(json.Get("conditions", "t").Has(key)) << key;
    }
    // The study reader takes it, and it matches the scan's grid.
    auto source = SourceType::New();
    source->SetConditions(back);
    source->UpdateOutputInformation();
    const ScanTruth truth = ParseScanTruth(json, "truth.json");
    ASSERT_EQ(truth.Polyps.size(), model.GetPolyps().size());
    EXPECT_GE(truth.Polyps.size(), 2u);
    EXPECT_TRUE(truth.HasGrid);
    auto image = ImageType::New();
    image->CopyInformation(source->GetOutput());
    image->SetRegions(source->GetOutput()->GetLargestPossibleRegion());
    EXPECT_NO_THROW(CheckTruthMatchesScan(truth, image, "truth.json"));
    const auto & direction = json.Get("direction", "t").AsArray("t");
    for (unsigned r = 0; r < 3; ++r)
    {
      for (unsigned c = 0; c < 3; ++c)
      {
        EXPECT_EQ(direction[r * 3 + c].AsNumber("t"), image->GetDirection()(r, c));
      }
    }
  }
  try
  {
    auto json = ParseJson("{\"seed\": 1}", "x.json");
    ConditionsFromJson(json, "x.json: conditions");
    ADD_FAILURE() << "no exception";
  }
  catch (const itk::ExceptionObject & e)
  {
    EXPECT_NE(std::string(e.GetDescription()).find("x.json: conditions"), std::string::npos) << e.GetDescription();
  }
}

TEST(ColonPhantomFamily, NoiseMatchesTheDrawnLevelAndSpectrum)
{
  int ctLike = 0, white = 0;
  for (std::uint64_t seed = 1; seed <= 40 && (ctLike < 2 || white < 1); ++seed)
  {
    auto       conditions = DrawPhantomConditions(seed, "standard", SmallBudget);
    const bool ct = conditions.NoiseKind == PhantomNoiseKind::CTLike;
    if ((ct && ctLike >= 2) || (!ct && white >= 1) || conditions.Plane != PhantomPlane::Axial)
    {
      continue;
    }
    (ct ? ctLike : white)++;
    auto source = SourceType::New();
    source->SetConditions(conditions);
    source->Update();
    const auto & model = source->GetModel();
    const auto & size = conditions.Size;
    // Six slices where the lumen is widest (much air far from any wall: a uniform region).
    const auto & line = model.GetCentreline();
    std::size_t  widest = line.size() / 2;
    for (std::size_t n = line.size() / 5; n < 4 * line.size() / 5; ++n)
    {
      widest = model.LumenRadius(1.0 * n) > model.LumenRadius(1.0 * widest) ? n : widest;
    }
    const long nx = size[0], ny = size[1], slices = 6;
    const long k0 = std::min<long>(
      size[2] - slices,
      std::max<long>(0, std::lround((line[widest][2] - model.GetOrigin()[2]) / conditions.Spacing[2]) - slices / 2));
    const auto          clean = NoiseFreeSlices(model, k0, slices);
    const float *       noisy = source->GetOutput()->GetBufferPointer() + static_cast<std::size_t>(k0) * nx * ny;
    std::vector<double> noise(clean.size());
    double              sum2 = 0.0, uniform2 = 0.0, lag = 0.0;
    long                uniform = 0;
    for (std::size_t i = 0; i < clean.size(); ++i)
    {
      noise[i] = noisy[i] - clean[i];
      sum2 += noise[i] * noise[i];
      if (std::abs(clean[i] - conditions.AirHU) < 1e-3) // outside air or lumen air: uniform
      {
        uniform2 += (noisy[i] - conditions.AirHU) * (noisy[i] - conditions.AirHU);
        ++uniform;
      }
    }
    for (std::size_t i = 0; i + nx * ny < clean.size(); ++i)
    {
      lag += noise[i] * noise[i + nx * ny];
    }
    const double sd = std::sqrt(sum2 / noise.size());
    EXPECT_NEAR(sd, conditions.NoiseHU, 0.1 * conditions.NoiseHU) << "seed " << seed;
    ASSERT_GT(uniform, 2000);
    EXPECT_NEAR(std::sqrt(uniform2 / uniform), conditions.NoiseHU, 0.1 * conditions.NoiseHU) << "seed " << seed;
    // Along z: correlated through the slice profile, r = exp(-dz^2 / (4 s^2)), s = thickness / 2.355.
    const double s = conditions.SliceThickness / 2.35482;
    const double r = lag / (clean.size() - nx * ny) / (sd * sd);
    const double expected = ct && s / conditions.Spacing[2] >= 0.3
                              ? std::exp(-conditions.Spacing[2] * conditions.Spacing[2] / (4.0 * s * s))
                              : 0.0;
    EXPECT_NEAR(r, expected, 0.08) << "seed " << seed;

    // The noise power spectrum in-plane: 64 x 64 blocks, radially averaged.
    constexpr int       B = 64;
    const double        df = 1.0 / (B * conditions.Spacing[0]);
    std::vector<double> power(B, 0.0), count(B, 0.0);
    for (long k = 0; k < slices; ++k)
    {
      for (long y0 = 0; y0 + B <= ny; y0 += B)
      {
        for (long x0 = 0; x0 + B <= nx; x0 += B)
        {
          std::vector<double> re(B * B), im(B * B), tr(B * B), ti(B * B);
          for (int y = 0; y < B; ++y)
          {
            for (int x = 0; x < B; ++x)
            {
              re[y * B + x] = noise[(k * ny + y0 + y) * nx + x0 + x];
            }
          }
          // Separable DFT: rows, then columns.
          for (int y = 0; y < B; ++y)
          {
            for (int u = 0; u < B; ++u)
            {
              double a = 0, b = 0;
              for (int x = 0; x < B; ++x)
              {
                a += re[y * B + x] * std::cos(2 * 3.14159265358979 * u * x / B);
                b -= re[y * B + x] * std::sin(2 * 3.14159265358979 * u * x / B);
              }
              tr[y * B + u] = a;
              ti[y * B + u] = b;
            }
          }
          for (int u = 0; u < B; ++u)
          {
            for (int v = 0; v < B; ++v)
            {
              double a = 0, b = 0;
              for (int y = 0; y < B; ++y)
              {
                const double c = std::cos(2 * 3.14159265358979 * v * y / B),
                             sn = std::sin(2 * 3.14159265358979 * v * y / B);
                a += tr[y * B + u] * c + ti[y * B + u] * sn;
                b += ti[y * B + u] * c - tr[y * B + u] * sn;
              }
              const int    fu = u <= B / 2 ? u : u - B, fv = v <= B / 2 ? v : v - B;
              const double f = std::hypot(fu, fv);
              const auto   bin = static_cast<std::size_t>(std::round(f));
              if (bin < static_cast<std::size_t>(B / 2))
              {
                power[bin] += a * a + b * b;
                count[bin] += 1.0;
              }
            }
          }
        }
      }
    }
    std::vector<double> nps;
    for (int b = 0; b < B / 2; ++b)
    {
      nps.push_back(count[b] > 0 ? power[b] / count[b] : 0.0);
    }
    const auto   peak = std::max_element(nps.begin() + 1, nps.end()) - nps.begin();
    const double peakFrequency = peak * df;
    if (ct)
    {
      // A band-pass: almost nothing at zero frequency, the peak where it was drawn.
      EXPECT_LT(nps[0], 0.2 * nps[static_cast<std::size_t>(peak)]) << "seed " << seed;
      EXPECT_LT(nps[1], 0.6 * nps[static_cast<std::size_t>(peak)]) << "seed " << seed;
      EXPECT_GT(peak, 2);
      EXPECT_NEAR(peakFrequency, conditions.NoisePeak, 0.3 * conditions.NoisePeak + df) << "seed " << seed;
    }
    else
    {
      // White: flat, the low frequencies as strong as the high ones.
      double low = 0, high = 0;
      for (int b = 1; b < 6; ++b)
      {
        low += nps[b];
        high += nps[B / 2 - b];
      }
      EXPECT_NEAR(low / high, 1.0, 0.3) << "seed " << seed;
    }
  }
  EXPECT_EQ(ctLike, 2);
  EXPECT_EQ(white, 1);
}

TEST(ColonPhantomFamily, EdgesAreBlurredAsDrawn)
{
  int sharp = 0, checked = 0, sliceChecked = 0, crowded = 0;
  for (std::uint64_t seed = 1; seed <= 24; ++seed)
  {
    const auto c = DrawPhantomConditions(seed, seed % 3 == 0 ? "sharp-kernel" : seed % 3 == 1 ? "any" : "coronal");
    ColonPhantomModel model(c);
    // The body's outline where its normal lies in the image plane (x for axial and coronal grids, y for
    // sagittal ones), and where it lies along the slice normal (y for coronal, x for sagittal).
    const auto profile = [&](unsigned axis) {
      std::vector<double> values;
      for (double t = -4.0; t <= 6.0; t += 0.02)
      {
        P3 p{ 0, 0, 0.3 * c.SegmentLength };
        p[axis] = (axis == 0 ? c.BodySemiAxisX : c.BodySemiAxisY) + t;
        values.push_back(model.EvaluateNoiseFree(p));
      }
      return values;
    };
    const unsigned inPlane = c.Plane == PhantomPlane::Sagittal ? 1 : 0;
    EXPECT_NEAR(ProfileFwhm(profile(inPlane), 0.02), c.PsfFwhm, 0.15 * c.PsfFwhm)
      << "seed " << seed << " " << PhantomKernelName(c.Kernel);
    ++checked;
    if (c.Plane != PhantomPlane::Axial)
    {
      const unsigned across = c.Plane == PhantomPlane::Coronal ? 1 : 0;
      EXPECT_NEAR(ProfileFwhm(profile(across), 0.02), c.SliceThickness, 0.15 * c.SliceThickness) << "seed " << seed;
      ++sliceChecked;
    }
    // A sharp kernel over- and undershoots next to the colon wall; the others do not.
    P3 wall, inward;
    if (!QuietWallPoint(model, static_cast<int>(seed), &wall, &inward))
    {
      ++crowded; // no stretch of plain wall with its normal in the image plane: a crowded narrow colon
      continue;
    }
    double lowest = 1e300, highest = -1e300;
    for (double t = 0.2; t <= 6.0; t += 0.05)
    {
      lowest = std::min(lowest, model.EvaluateNoiseFree(Along(wall, inward, t)));
      highest = std::max(highest, model.EvaluateNoiseFree(Along(wall, inward, -t * 0.25)));
    }
    const double contrast = c.WallHU - c.AirHU;
    if (c.Kernel == PhantomKernel::Sharp)
    {
      ++sharp;
      EXPECT_LT(lowest, c.AirHU - 0.3 * c.Overshoot * contrast) << "seed " << seed;
    }
    else
    {
      EXPECT_GT(lowest, c.AirHU - 1.0) << "seed " << seed;
    }
  }
  EXPECT_GE(sharp, 6);
  EXPECT_LE(crowded, 4);
  EXPECT_EQ(checked, 24);
  EXPECT_GE(sliceChecked, 8);
}

TEST(ColonPhantomFamily, TruthAgreesWithThePaintedVolume)
{
  int shapes[4] = { 0, 0, 0, 0 };
  for (std::uint64_t seed = 1; seed <= 12; ++seed)
  {
    const auto        c = DrawPhantomConditions(seed, seed % 2 ? "any" : "flat-lesions");
    ColonPhantomModel model(c);
    EXPECT_GE(model.GetPolyps().size(), c.Polyps.size() / 2) << "seed " << seed;
    for (const auto & p : model.GetPolyps())
    {
      ++shapes[static_cast<int>(p.Shape)];
      const auto & drawn = c.Polyps[static_cast<std::size_t>(p.Condition)];
      EXPECT_EQ(p.Shape, drawn.Shape);
      EXPECT_EQ(p.Diameter, drawn.Diameter);
      EXPECT_NEAR(p.HU, c.WallHU + drawn.HUOffset, 1e-9);
      const std::string what = "seed " + std::to_string(seed) + " polyp " + std::to_string(p.Id) + " " +
                               PolypShapeName(p.Shape) + " " + std::to_string(p.Diameter) + " mm";
      // Tissue at the centre of what stands above the wall (the polyp's own HU where the blur allows), air
      // 1 mm beyond its top along the axis.
      const double centre = model.EvaluateNoiseFree(p.Centre);
      if (p.Height >= 3.0)
      {
        EXPECT_GT(centre, 0.5 * (c.AirHU + p.HU)) << what;
      }
      if (p.Shape != PolypShape::Lobulated && p.Height >= 6.0 && p.Diameter >= 8.0 && c.PsfFwhm < 1.5 &&
          c.SliceThickness < 1.5 &&
          (c.FluidDepth <= 0.0 || model.GetGravity() * (p.Centre[1] - model.GetFluidLevel()) < -6.0))
      {
        EXPECT_NEAR(centre, p.HU, 0.05 * (p.HU - c.AirHU)) << what;
      }
      EXPECT_LT(model.EvaluateNoiseFree(Along(p.Base, p.Axis, p.Height + 1.0 + 0.5 * c.SliceThickness)),
                0.5 * (c.AirHU + c.WallHU))
        << what;
      if (c.FluidDepth <= 0.0)
      {
        EXPECT_LT(model.EvaluateNoiseFree(Along(p.Base, p.Axis, p.Height + 4.0)), c.AirHU + 100.0) << what;
      }
    }
  }
  for (int n = 0; n < 4; ++n)
  {
    EXPECT_GT(shapes[n], 2) << PolypShapeName(static_cast<PolypShape>(n));
  }
}

TEST(ColonPhantomFamily, StoolAndFluidSettleOnTheDependentWall)
{
  for (const char * stratum : { "prone", "tagged" })
  {
    int dependent = 0, wet = 0;
    for (std::uint64_t seed = 1; seed <= 8; ++seed)
    {
      auto c = DrawPhantomConditions(seed, stratum);
      if (std::string(stratum) == "tagged")
      {
        c.Prone = false;
      }
      ColonPhantomModel model(c);
      const double      g = model.GetGravity();
      EXPECT_EQ(g, c.Prone ? -1.0 : 1.0);
      const auto & line = model.GetCentreline();
      for (const auto & m : model.GetMimics())
      {
        if (m.Detail != "dependent")
        {
          continue;
        }
        std::size_t nearest = 0;
        for (std::size_t n = 0; n < line.size(); ++n)
        {
          nearest = Distance(line[n], m.Centre) < Distance(line[nearest], m.Centre) ? n : nearest;
        }
        // Prone: anterior (smaller y) of the centreline; supine: posterior.
        EXPECT_GT(g * (m.Centre[1] - line[nearest][1]), 0.0) << stratum << " seed " << seed << " mimic " << m.Id;
        ++dependent;
      }
      if (c.FluidDepth > 0.0)
      {
        // The fluid lies on the dependent side of its level, in the lumen: near the dependent wall, below the
        // level, the lumen holds fluid (mostly: stool rests there too); 3 mm above the level, air.
        ++wet;
        int below = 0, fluidBelow = 0, above = 0, airAbove = 0;
        for (std::size_t n = 0; n < line.size(); n += 3)
        {
          const double r = model.LumenRadius(n * 1.0);
          const P3     q{ line[n][0], line[n][1] + g * (r - 1.5), line[n][2] };
          if (r > 10.0 && g * (q[1] - model.GetFluidLevel()) > 2.0)
          {
            ++below;
            fluidBelow += model.EvaluateNoiseFree(q) > 0.5 * (c.AirHU + c.FluidHU);
            const P3 dry{ q[0], model.GetFluidLevel() - g * 3.0, q[2] };
            if (std::abs(line[n][1] - dry[1]) < r - 5.0 && (!c.RectalTube || n > 80)) // clear of the tube and balloon
            {
              ++above;
              airAbove += model.EvaluateNoiseFree(dry) < -900.0;
            }
          }
        }
        EXPECT_TRUE(below > 0 || c.FluidDepth < 6.0) << stratum << " seed " << seed;
        EXPECT_GE(fluidBelow, 0.7 * below) << stratum << " seed " << seed;
        EXPECT_GE(airAbove, 0.7 * above) << stratum << " seed " << seed;
      }
    }
    EXPECT_GT(dependent, 10) << stratum;
    if (std::string(stratum) == "tagged")
    {
      EXPECT_GT(wet, 4);
    }
  }
}

TEST(ColonPhantomFamily, OpenRectalTubeJoinsTheLumenToTheOutsideAir)
{
  int open = 0, closed = 0;
  for (std::uint64_t seed = 1; seed <= 40 && (open < 2 || closed < 2); ++seed)
  {
    const auto c = DrawPhantomConditions(seed, "standard");
    if (!c.RectalTube)
    {
      continue;
    }
    ColonPhantomModel model(c);
    for (const auto & m : model.GetMimics())
    {
      if (m.Kind != MimicKind::RectalTube)
      {
        continue;
      }
      ASSERT_GE(m.Path.size(), 4u);
      // Air on the tube's axis from just behind its tip to its end; its plastic around the axis.
      double worst = -1e300;
      for (std::size_t n = 0; n + 1 < m.Path.size(); ++n)
      {
        const double length = Distance(m.Path[n], m.Path[n + 1]);
        const double last = n + 2 == m.Path.size() && !c.RectalTubeOpen ? 1.0 - 8.0 / length : 1.0;
        // An open tube from 2 mm in front of its tip (in the lumen's air), a closed one from behind its tip.
        const double from = n > 0 ? 0.0 : c.RectalTubeOpen ? -2.0 / length : 8.0 / length;
        for (double u = from; u <= last; u += 0.05)
        {
          worst = std::max(worst, model.EvaluateNoiseFree(Lerp(m.Path[n], m.Path[n + 1], u)));
        }
      }
      EXPECT_LT(worst, -800.0) << "seed " << seed;
      if (c.RectalTubeOpen && m.Detail == "open to the outside air")
      {
        ++open;
        EXPECT_EQ(m.Path.size(), 6u);
        const P3 & end = m.Path.back();
        EXPECT_GT(std::hypot(end[0] / c.BodySemiAxisX, end[1] / c.BodySemiAxisY), 1.0); // outside the body
      }
      if (!c.RectalTubeOpen)
      {
        ++closed;
        EXPECT_EQ(m.Detail, "closed");
        EXPECT_EQ(m.Path.size(), 4u);
        // Closed at both ends: plastic, not air, where the channel stops.
        EXPECT_GT(model.EvaluateNoiseFree(m.Path.back()), -500.0) << "seed " << seed;
        EXPECT_GT(model.EvaluateNoiseFree(m.Path.front()), -500.0) << "seed " << seed;
      }
    }
  }
  EXPECT_GE(open, 2);
  EXPECT_GE(closed, 2);
}

TEST(ColonPhantomFamily, CoronalSagittalAndProneDicomKeepPhysicalPositions)
{
  int series = 0;
  for (const char * stratum : { "coronal", "sagittal", "feet-first" })
  {
    auto c = DrawPhantomConditions(3, stratum, SmallBudget);
    c.Prone = std::string(stratum) == "feet-first";
    c.Size = DrawPhantomConditions(3, stratum, SmallBudget).Size;
    auto source = SourceType::New();
    source->SetConditions(c);
    source->Update();
    const ImageType * image = source->GetOutput();
    const auto &      model = source->GetModel();
    ASSERT_FALSE(model.GetPolyps().empty());
    const auto & polyp = model.GetPolyps().front();
    // A block around the first polyp, as its own image at the same physical place.
    ImageType::PointType centre;
    for (unsigned d = 0; d < 3; ++d)
    {
      centre[d] = polyp.Centre[d];
    }
    ImageType::IndexType at;
    ASSERT_TRUE(image->TransformPhysicalPointToIndex(centre, at));
    const auto           size = image->GetLargestPossibleRegion().GetSize();
    ImageType::IndexType start;
    ImageType::SizeType  block;
    for (unsigned d = 0; d < 3; ++d)
    {
      const long half = d < 2 ? 24 : 10;
      start[d] = std::max(0L, at[d] - half);
      block[d] = static_cast<itk::SizeValueType>(std::min<long>(static_cast<long>(size[d]) - start[d], 2 * half + 1));
    }
    auto crop = ImageType::New();
    crop->SetRegions(ImageType::RegionType(block));
    crop->SetSpacing(image->GetSpacing());
    crop->SetDirection(image->GetDirection());
    ImageType::PointType origin;
    image->TransformIndexToPhysicalPoint(start, origin);
    crop->SetOrigin(origin);
    crop->Allocate();
    for (itk::ImageRegionIteratorWithIndex<ImageType> it(crop, crop->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
    {
      ImageType::IndexType index = it.GetIndex();
      for (unsigned d = 0; d < 3; ++d)
      {
        index[d] += start[d];
      }
      it.Set(image->GetPixel(index));
    }
    const std::string folder = std::string(LOC_TEST_OUTPUT_DIR) + "/phantom-family-dicom/" + stratum;
    std::filesystem::remove_all(folder); // this test's own folder, left by an earlier (interrupted) run
    DicomSeriesOptions options;
    options.SliceThickness = c.SliceThickness;
    options.PatientPosition = std::string(c.FeetFirst ? "FF" : "HF") + (c.Prone ? "P" : "S");
    WriteCTDicomSeries(crop, folder, options);
    const auto back = ReadCTVolume(folder);
    ++series;
    ASSERT_EQ(back->GetLargestPossibleRegion().GetSize(), block) << stratum;
    for (unsigned r = 0; r < 3; ++r)
    {
      EXPECT_NEAR(back->GetOrigin()[r], origin[r], 1e-3) << stratum;
      EXPECT_NEAR(back->GetSpacing()[r], image->GetSpacing()[r], 1e-4) << stratum;
      for (unsigned k = 0; k < 3; ++k)
      {
        EXPECT_NEAR(back->GetDirection()(r, k), image->GetDirection()(r, k), 1e-6) << stratum;
      }
    }
    // The truth's polyp centre finds the same voxel, and every voxel came back.
    ImageType::IndexType there;
    ASSERT_TRUE(back->TransformPhysicalPointToIndex(centre, there));
    EXPECT_EQ(back->GetPixel(there), image->GetPixel(at)) << stratum;
    EXPECT_GT(back->GetPixel(there), -400.0f) << stratum;
    long differ = 0;
    for (itk::ImageRegionConstIteratorWithIndex<ImageType> it(crop, crop->GetLargestPossibleRegion()); !it.IsAtEnd();
         ++it)
    {
      differ += back->GetPixel(it.GetIndex()) != it.Get();
    }
    EXPECT_EQ(differ, 0) << stratum;
  }
  EXPECT_EQ(series, 3);
}
