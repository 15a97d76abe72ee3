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
// PrincipalCurvatureImageFilter against analytic truth: per voxel near the surface, the filter's k1,
// k2, e1, e2 are compared with those of the analytic level set through the voxel.
#include "itkPrincipalCurvatureImageFilter.h"
#include "itkShapeIndexImageFilter.h"
#include "itkAnalyticVolumes.h"
#include "itkMultiThreaderBase.h"
#include "itkNarrowBandVoxels.h"

#include "gtest/gtest.h"

#include <cmath>
#include <iostream>

using namespace itk::LinesOfCurvatureTest;
using FilterType = itk::PrincipalCurvatureImageFilter<ImageType>;

namespace {
struct Errors
{
  double       MeanK1{ 0 };    // mean |dk1| / k1
  double       MeanK2{ 0 };    // mean |dk2| / k1
  double       MeanAngle{ 0 }; // mean angle of e1, degrees
  unsigned int Count{ 0 };
};

/** Errors over the voxels within `shell` mm of the true surface whose status is in the band. */
Errors
Measure(FilterType * filter, const ImageType * image, const Shape & shape, double shell, bool directions)
{
  Errors       e;
  const auto   region = image->GetBufferedRegion();
  const auto * k = filter->GetOutput()->GetBufferPointer();
  const auto * e1 = filter->GetMaximumDirectionOutput()->GetBufferPointer();
  const auto * status = filter->GetStatusOutput()->GetBufferPointer();
  unsigned int angles = 0;
  for (itk::SizeValueType o = 0; o < region.GetNumberOfPixels(); ++o)
  {
    const auto           index = image->ComputeIndex(o);
    ImageType::PointType p;
    image->TransformIndexToPhysicalPoint(index, p);
    const Point3 q{ { p[0], p[1], p[2] } };
    if (std::abs(shape.Phi(q)) > shell)
    {
      continue;
    }
    // Keep clear of the volume's edges, where the Gaussian sees replicated voxels.
    bool nearEdge = false;
    for (unsigned int a = 0; a < 3; ++a)
    {
      nearEdge |= index[a] < 6 || index[a] > static_cast<long>(region.GetSize(a)) - 7;
    }
    if (nearEdge)
    {
      continue;
    }
    EXPECT_NE(status[o], static_cast<unsigned char>(itk::LinesOfCurvature::GeometryStatus::Outside))
      << "voxel " << index << " near the surface is outside the band";
    const Truth t = shape.TruthAt(q);
    e.MeanK1 += std::abs(k[o][0] - t.K1) / std::abs(t.K1);
    e.MeanK2 += std::abs(k[o][1] - t.K2) / std::abs(t.K1);
    if (directions && t.DirectionsKnown)
    {
      itk::Vector<double, 3> d;
      for (unsigned int a = 0; a < 3; ++a)
        d[a] = e1[o][a];
      e.MeanAngle += LineAngleDegrees(d, t.E1);
      ++angles;
    }
    ++e.Count;
  }
  if (e.Count > 0)
  {
    e.MeanK1 /= e.Count;
    e.MeanK2 /= e.Count;
  }
  if (angles > 0)
  {
    e.MeanAngle /= angles;
  }
  return e;
}

Grid
TorusGrid()
{
  Grid g;
  g.Size = { { 64, 64, 26 } };
  g.Origin = { { -31.5, -31.5, -12.5 } };
  return g;
}
} // namespace

class TorusAccuracy : public ::testing::TestWithParam<bool>
{};

TEST_P(TorusAccuracy, NoiseFreeSigmaOneMillimetre)
{
  const Shape torus = Torus({ { 0, 0, 0 } }, 20.0, 8.0);
  auto        image = Render(torus, TorusGrid());
  auto        filter = FilterType::New();
  filter->SetInput(image);
  filter->SetSigma(1.0);
  filter->SetUseNarrowBand(GetParam());
  filter->SetIsoValue(-500.0);
  filter->Update();
  const Errors e = Measure(filter, image, torus, 0.5, true);
  std::cout << (GetParam() ? "narrow band" : "full volume") << " torus sigma 1: k1 " << 100 * e.MeanK1 << " %, k2 "
            << 100 * e.MeanK2 << " %, e1 " << e.MeanAngle << " deg over " << e.Count << " voxels" << std::endl;
  ASSERT_GT(e.Count, 1000u);
  EXPECT_LE(e.MeanK1, 0.005);
  EXPECT_LE(e.MeanK2, 0.002);
  EXPECT_LE(e.MeanAngle, 0.3);
}

TEST_P(TorusAccuracy, NoisySigmaTwoMillimetres)
{
  const Shape torus = Torus({ { 0, 0, 0 } }, 20.0, 8.0);
  // White noise of 1/20 of the edge contrast (1000).
  auto image = Render(torus, TorusGrid(), 1.0, -1000.0, 0.0, 50.0, 7);
  auto filter = FilterType::New();
  filter->SetInput(image);
  filter->SetSigma(2.0);
  filter->SetUseNarrowBand(GetParam());
  filter->SetIsoValue(-500.0);
  filter->SetBandRadius(2);
  filter->Update();
  const Errors e = Measure(filter, image, torus, 0.5, true);
  std::cout << (GetParam() ? "narrow band" : "full volume") << " noisy torus sigma 2: k1 " << 100 * e.MeanK1
            << " %, e1 " << e.MeanAngle << " deg over " << e.Count << " voxels" << std::endl;
  ASSERT_GT(e.Count, 1000u);
  EXPECT_LE(e.MeanK1, 0.03);
  EXPECT_LE(e.MeanAngle, 1.2);
}

INSTANTIATE_TEST_SUITE_P(Modes, TorusAccuracy, ::testing::Values(false, true), [](const auto & info) {
  return info.param ? std::string("NarrowBand") : std::string("FullVolume");
});

/** Spheres of 5, 10 and 20 mm on the paper's anisotropic CT grid (0.77 x 0.77 x 1.6 mm) with an oblique
 * direction matrix, at the paper's sigma of 2 mm (at sigma 1 mm the 1.6 mm slices undersample the
 * Gaussian and the error is about 4 %). */
class SphereAnisotropic : public ::testing::TestWithParam<double>
{};

TEST_P(SphereAnisotropic, CurvatureIsOneOverRadius)
{
  const double R = GetParam();
  Grid         g;
  const double halfWidth = R + 8.0;
  g.Spacing = { { 0.77, 0.77, 1.6 } };
  for (unsigned int a = 0; a < 3; ++a)
  {
    g.Size[a] = static_cast<unsigned int>(std::ceil(2 * halfWidth / g.Spacing[a]));
  }
  // Rotation of 30 degrees about (1, 1, 0)/sqrt 2.
  const double c = std::cos(itk::Math::pi / 6), s = std::sin(itk::Math::pi / 6), u = 1 / std::sqrt(2.0);
  g.Direction = {
    { c + u * u * (1 - c), u * u * (1 - c), u * s, u * u * (1 - c), c + u * u * (1 - c), -u * s, -u * s, u * s, c }
  };
  // Origin chosen so that the grid's centre is the sphere's centre (0, 0, 0).
  const Point3 centreIndex{ { 0.5 * (g.Size[0] - 1), 0.5 * (g.Size[1] - 1), 0.5 * (g.Size[2] - 1) } };
  for (unsigned int r = 0; r < 3; ++r)
  {
    double v = 0;
    for (unsigned int a = 0; a < 3; ++a)
      v += g.Direction[3 * r + a] * g.Spacing[a] * centreIndex[a];
    g.Origin[r] = -v;
  }
  const Shape sphere = Sphere({ { 0, 0, 0 } }, R);
  auto        image = Render(sphere, g, 1.0);
  for (bool narrow : { false, true })
  {
    auto filter = FilterType::New();
    filter->SetInput(image);
    filter->SetSigma(2.0);
    filter->SetUseNarrowBand(narrow);
    filter->SetIsoValue(-500.0);
    filter->SetBandRadius(2);
    filter->Update();
    const Errors e = Measure(filter, image, sphere, 0.4, false);
    std::cout << "sphere R " << R << (narrow ? " narrow band" : " full volume") << ": k1 " << 100 * e.MeanK1
              << " %, k2 " << 100 * e.MeanK2 << " % over " << e.Count << " voxels" << std::endl;
    ASSERT_GT(e.Count, 100u);
    EXPECT_LE(e.MeanK1, 0.005);
    EXPECT_LE(e.MeanK2, 0.005);
  }
}

INSTANTIATE_TEST_SUITE_P(Radii, SphereAnisotropic, ::testing::Values(5.0, 10.0, 20.0));

TEST(PrincipalCurvatureImageFilter, ObliqueCylinderDirections)
{
  Grid g;
  g.Size = { { 48, 48, 48 } };
  g.Origin = { { -23.5, -23.5, -23.5 } };
  itk::Vector<double, 3> axis = Vec(1, 2, 3);
  const Shape            cylinder = Cylinder({ { 0, 0, 0 } }, axis, 10.0);
  auto                   image = Render(cylinder, g);
  auto                   filter = FilterType::New();
  filter->SetInput(image);
  filter->SetSigma(1.0);
  filter->Update();
  const Errors e = Measure(filter, image, cylinder, 0.5, true);
  std::cout << "cylinder r 10: k1 " << 100 * e.MeanK1 << " %, |k2|/k1 " << 100 * e.MeanK2 << " %, e1 " << e.MeanAngle
            << " deg" << std::endl;
  EXPECT_LE(e.MeanK1, 0.01);
  EXPECT_LE(e.MeanK2, 0.005);
  EXPECT_LE(e.MeanAngle, 0.3);
}

TEST(PrincipalCurvatureImageFilter, EllipsoidCurvatures)
{
  Grid g;
  g.Size = { { 56, 44, 36 } };
  g.Origin = { { -27.5, -21.5, -17.5 } };
  const Shape ellipsoid = Ellipsoid({ { 0, 0, 0 } }, 20.0, 14.0, 10.0);
  auto        image = Render(ellipsoid, g);
  auto        filter = FilterType::New();
  filter->SetInput(image);
  filter->SetSigma(1.0);
  filter->SetUseNarrowBand(true);
  filter->SetIsoValue(-500.0);
  filter->Update();
  const Errors e = Measure(filter, image, ellipsoid, 0.4, false);
  std::cout << "ellipsoid 20/14/10: k1 " << 100 * e.MeanK1 << " %, k2 " << 100 * e.MeanK2 << " %" << std::endl;
  EXPECT_LE(e.MeanK1, 0.015);
  EXPECT_LE(e.MeanK2, 0.015);

  // At the tip (20, 0, 0) the principal directions are the y axis (k = 20/14^2) and the z axis (20/10^2).
  ImageType::PointType tip;
  tip[0] = 20.0;
  tip[1] = 0.0;
  tip[2] = 0.0;
  ImageType::IndexType index;
  ASSERT_TRUE(image->TransformPhysicalPointToIndex(tip, index));
  image->TransformIndexToPhysicalPoint(index, tip);
  const Truth t = ellipsoid.TruthAt({ { tip[0], tip[1], tip[2] } }); // the scaled ellipsoid through the voxel
  const auto  k = filter->GetOutput()->GetPixel(index);
  const auto  d1 = filter->GetMaximumDirectionOutput()->GetPixel(index);
  EXPECT_NEAR(k[0], t.K1, 0.03 * t.K1);
  EXPECT_NEAR(k[1], t.K2, 0.03 * t.K1);
  EXPECT_GT(std::abs(d1[2]), 0.99);
}

TEST(PrincipalCurvatureImageFilter, FlatImageGivesFlatStatusAndNoNaN)
{
  Grid g;
  g.Size = { { 16, 16, 16 } };
  auto image = ImageType::New();
  image->SetRegions(ImageType::RegionType(ImageType::SizeType{ { 16, 16, 16 } }));
  image->Allocate();
  image->FillBuffer(40.0f);
  for (bool narrow : { false, true })
  {
    auto filter = FilterType::New();
    filter->SetInput(image);
    filter->SetUseNarrowBand(narrow);
    filter->Update();
    const auto * k = filter->GetOutput()->GetBufferPointer();
    const auto * status = filter->GetStatusOutput()->GetBufferPointer();
    for (itk::SizeValueType o = 0; o < 16 * 16 * 16; ++o)
    {
      ASSERT_FALSE(std::isnan(k[o][0]) || std::isnan(k[o][1]));
      // Full volume: every voxel flat; narrow band: no crossing, nothing computed.
      ASSERT_EQ(status[o], narrow ? 1 : 2);
    }
    EXPECT_EQ(filter->GetNumberOfComputedVoxels(), narrow ? 0u : 4096u);
  }
}

TEST(PrincipalCurvatureImageFilter, RejectsNonPositiveSigma)
{
  auto image = Render(Sphere({ { 8, 8, 8 } }, 4.0), Grid{});
  auto filter = FilterType::New();
  filter->SetInput(image);
  filter->SetSigma(0.0);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
}

TEST(PrincipalCurvatureImageFilter, ShapeIndexOfSphereIsCap)
{
  Grid g;
  g.Size = { { 32, 32, 32 } };
  g.Origin = { { -15.5, -15.5, -15.5 } };
  auto image = Render(Sphere({ { 0, 0, 0 } }, 8.0), g);
  auto filter = FilterType::New();
  filter->SetInput(image);
  filter->SetSigma(1.0);
  filter->SetUseNarrowBand(true);
  filter->SetIsoValue(-500.0);
  auto shapeIndex = itk::ShapeIndexImageFilter<FilterType::OutputImageType, ImageType>::New();
  shapeIndex->SetInput(filter->GetOutput());
  auto curvedness = itk::CurvednessImageFilter<FilterType::OutputImageType, ImageType>::New();
  curvedness->SetInput(filter->GetOutput());
  curvedness->Update();
  shapeIndex->Update();
  ImageType::IndexType index = { { 24, 16, 16 } }; // 8.5 mm from the centre, on the x axis
  EXPECT_NEAR(shapeIndex->GetOutput()->GetPixel(index), 1.0, 1e-3);
  EXPECT_NEAR(curvedness->GetOutput()->GetPixel(index), 1.0 / 8.5, 3e-3);
}

TEST(PrincipalCurvatureImageFilter, IdenticalWhateverTheThreadCount)
{
  Grid g;
  g.Size = { { 40, 36, 30 } };
  g.Origin = { { -19.5, -17.5, -14.5 } };
  auto image = Render(Ellipsoid({ { 0, 0, 0 } }, 14.0, 11.0, 9.0), g, 1.0, -1000.0, 0.0, 20.0, 5);
  for (bool narrow : { false, true })
  {
    std::vector<std::vector<float>> results;
    for (unsigned int threads : { 1u, 2u, 5u })
    {
      auto filter = FilterType::New();
      filter->SetInput(image);
      filter->SetUseNarrowBand(narrow);
      filter->SetNumberOfWorkUnits(threads);
      filter->Update();
      const float *      k = reinterpret_cast<const float *>(filter->GetOutput()->GetBufferPointer());
      const float *      e = reinterpret_cast<const float *>(filter->GetMaximumDirectionOutput()->GetBufferPointer());
      const std::size_t  n = image->GetBufferedRegion().GetNumberOfPixels();
      std::vector<float> all(k, k + 2 * n);
      all.insert(all.end(), e, e + 3 * n);
      results.push_back(all);
    }
    EXPECT_EQ(results[0], results[1]) << (narrow ? "narrow band" : "full volume");
    EXPECT_EQ(results[0], results[2]) << (narrow ? "narrow band" : "full volume");
  }
}

TEST(PrincipalCurvatureImageFilter, MaskRestrictsTheNarrowBand)
{
  Grid g;
  g.Size = { { 32, 32, 32 } };
  g.Origin = { { -15.5, -15.5, -15.5 } };
  auto image = Render(Sphere({ { 0, 0, 0 } }, 8.0), g);
  // A mask of one slab of voxels (z index 20..22) only.
  auto mask = FilterType::MaskImageType::New();
  mask->CopyInformation(image);
  mask->SetRegions(image->GetLargestPossibleRegion());
  mask->Allocate();
  mask->FillBuffer(0);
  for (itk::SizeValueType o = 0; o < 32 * 32 * 32; ++o)
  {
    const auto index = image->ComputeIndex(o);
    mask->GetBufferPointer()[o] = index[2] >= 20 && index[2] <= 22 ? 1 : 0;
  }
  auto filter = FilterType::New();
  filter->SetInput(image);
  filter->SetSigma(1.0);
  filter->SetUseNarrowBand(true);
  filter->SetMaskImage(mask);
  filter->Update();
  EXPECT_EQ(filter->GetMaskImage(), mask.GetPointer());
  EXPECT_EQ(filter->GetNumberOfComputedVoxels(), 3u * 32u * 32u);
  const ImageType::IndexType onSurface = { { 16, 16, 24 } }; // z = 8.5 mm: on the sphere's pole, outside the mask
  const ImageType::IndexType inMask = { { 16, 22, 21 } };
  EXPECT_EQ(filter->GetStatusOutput()->GetPixel(onSurface), 1); // outside the band
  EXPECT_NE(filter->GetStatusOutput()->GetPixel(inMask), 1);
  EXPECT_GT(filter->GetOutput()->GetPixel(inMask)[0], 0.05f);
}

// The separable, threaded box dilation of the wall band gives what the cube's definition gives: every voxel within
// `radius` voxels along each axis of a set voxel, clipped at the volume's faces; for any thread count.
TEST(NarrowBandVoxels, DilateMaskIsTheCubeDilation)
{
  const std::array<std::size_t, 3> size{ { 23, 17, 11 } };
  std::vector<unsigned char>       mask(size[0] * size[1] * size[2], 0);
  std::uint32_t                    state = 12345u;
  for (auto & m : mask)
  {
    state = state * 1664525u + 1013904223u;
    m = (state >> 24) < 6 ? static_cast<unsigned char>(1 + (state >> 28)) : 0; // sparse, values other than 1 too
  }
  mask[0] = 1;               // a corner
  mask[mask.size() - 1] = 1; // the opposite corner
  const unsigned int saved = itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads();
  for (const unsigned int radius : { 1u, 3u, 30u })
  {
    std::vector<unsigned char> expected(mask.size(), 0);
    const long                 r = static_cast<long>(radius);
    for (long k = 0; k < static_cast<long>(size[2]); ++k)
      for (long j = 0; j < static_cast<long>(size[1]); ++j)
        for (long i = 0; i < static_cast<long>(size[0]); ++i)
        {
          bool any = false;
          for (long c = std::max(0L, k - r); c <= std::min<long>(size[2] - 1, k + r) && !any; ++c)
            for (long b = std::max(0L, j - r); b <= std::min<long>(size[1] - 1, j + r) && !any; ++b)
              for (long a = std::max(0L, i - r); a <= std::min<long>(size[0] - 1, i + r) && !any; ++a)
              {
                any = mask[static_cast<std::size_t>((c * static_cast<long>(size[1]) + b) * static_cast<long>(size[0]) +
                                                    a)] != 0;
              }
          expected[static_cast<std::size_t>((k * static_cast<long>(size[1]) + j) * static_cast<long>(size[0]) + i)] =
            any ? 1 : 0;
        }
    for (const unsigned int threads : { 1u, 2u, 3u })
    {
      itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(threads);
      std::vector<unsigned char> dilated = mask;
      itk::LinesOfCurvature::DilateMask(dilated, size, radius);
      EXPECT_EQ(dilated, expected) << "radius " << radius << ", " << threads << " threads";
    }
  }
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(saved);
  std::vector<unsigned char> unchanged = mask;
  itk::LinesOfCurvature::DilateMask(unchanged, size, 0);
  EXPECT_EQ(unchanged, mask); // radius 0 leaves the mask as it is
}

// The iso-crossing band before its dilation holds both voxels of every face-neighbour pair on opposite sides of the
// iso-value, and nothing else; for any thread count.
TEST(NarrowBandVoxels, IsoCrossingBandIsEveryCrossingPair)
{
  const std::array<std::size_t, 3> size{ { 13, 9, 7 } };
  std::vector<float>               voxels(size[0] * size[1] * size[2]);
  std::uint32_t                    state = 777u;
  for (auto & x : voxels)
  {
    state = state * 1664525u + 1013904223u;
    x = (state >> 16) % 3 == 0 ? 100.0f : -900.0f;
  }
  std::vector<unsigned char> expected(voxels.size(), 0);
  const std::size_t          stride[3] = { 1, size[0], size[0] * size[1] };
  for (std::size_t o = 0; o < voxels.size(); ++o)
  {
    const std::size_t index[3] = { o % size[0], (o / size[0]) % size[1], o / stride[2] };
    for (unsigned int a = 0; a < 3; ++a)
    {
      if (index[a] + 1 < size[a] && (voxels[o] >= -650.0f) != (voxels[o + stride[a]] >= -650.0f))
      {
        expected[o] = expected[o + stride[a]] = 1;
      }
    }
  }
  const unsigned int saved = itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads();
  for (const unsigned int threads : { 1u, 2u })
  {
    itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(threads);
    EXPECT_EQ(itk::LinesOfCurvature::IsoCrossingBand(voxels.data(), size, -650.0, 0), expected) << threads;
  }
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(saved);
}
