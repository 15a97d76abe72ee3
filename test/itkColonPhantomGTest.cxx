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
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkLinesOfCurvatureJson.h"
#include "itkPolypStudy.h"

#include "gtest/gtest.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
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

TEST(ColonPhantom, TaggedFluidFillsTheLumenBelowTheLevel)
{
  auto dry = SmallSource(6, 0.0);
  dry->Update();
  auto wet = SmallSource(6, 0.0);
  wet->SetFluidDepth(15.0);
  wet->Update();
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
