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
// The whole CAD run through itk::PolypCadFilter on an analytic colon: hemispherical caps on an air tube.
#include "itkPolypCadFilter.h"
#include "itkCommand.h"
#include "itkColonTestScenes.h"
#include "itkIsoSurfaceEvaluator.h"
#include "itkVolumeGeometryFromImage.h"

#include "gtest/gtest.h"

#include <cmath>
#include <map>
#include <iostream>

using namespace itk::LinesOfCurvatureTest;

namespace {
/** A CAD filter on the image scored by the paper's two features (not yet updated). */
itk::PolypCadFilter::Pointer
FeatureScoredCad(const itk::Image<float, 3> * image, itk::LinesOfCurvature::PolypCadParameters & parameters)
{
  parameters.Scoring = itk::LinesOfCurvature::ScoringMode::Features;
  auto cad = itk::PolypCadFilter::New();
  cad->SetInput(image);
  cad->SetParameters(parameters);
  return cad;
}

/** The last candidate whose centre lies within `within` mm of `centre`, or null. */
const itk::LinesOfCurvature::PolypCadCandidate *
CandidateNear(const itk::LinesOfCurvature::PolypCadResult & result, const Point3 & centre, double within)
{
  const itk::LinesOfCurvature::PolypCadCandidate * found = nullptr;
  for (const auto & c : result.Candidates)
  {
    if (std::hypot(c.Candidate.Center[0] - centre[0],
                   c.Candidate.Center[1] - centre[1],
                   c.Candidate.Center[2] - centre[2]) <= within)
    {
      found = &c;
    }
  }
  return found;
}
} // namespace

TEST(PolypCadFilter, FindsTheCapsWithClosedNeckLinesAndReportsProgress)
{
  TubeScene scene;
  scene.Bumps = { { 0.0, -20.0, 10.0 }, { 2.2, 15.0, 8.0 } };
  const auto image = scene.Render(CentredGrid(70.0, 80.0), 3);

  itk::LinesOfCurvature::PolypCadParameters parameters;
  auto                                      cad = FeatureScoredCad(image, parameters);
  std::vector<float>                        progress;
  auto                                      observer = itk::CStyleCommand::New();
  observer->SetCallback([](itk::Object * caller, const itk::EventObject &, void * data) {
    static_cast<std::vector<float> *>(data)->push_back(static_cast<itk::ProcessObject *>(caller)->GetProgress());
  });
  observer->SetClientData(&progress);
  cad->AddObserver(itk::ProgressEvent(), observer);
  cad->Update();

  ASSERT_FALSE(progress.empty());
  EXPECT_FLOAT_EQ(progress.back(), 1.0f);
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
  EXPECT_EQ(cad->GetCurrentStage(), "done");

  const auto & result = cad->GetResult();
  EXPECT_GT(result.Lumen.LumenVoxels, 0u);
  // The paper's termination (the default): the lines of maximum curvature round the cap's neck (where the
  // hemisphere meets the wall, most of their points hyperbolic) go on past one turn, spiralling outwards as the
  // first-order steps drift, so the selected line winds more than once round the cap.
  for (const auto & bump : scene.Bumps)
  {
    const auto * found = CandidateNear(result, scene.BumpCentre(bump), bump.Diameter);
    ASSERT_NE(found, nullptr) << "no candidate on the cap at z = " << bump.Z;
    std::cout << "cap of " << bump.Diameter << " mm, paper termination: winding " << found->Features.MaximumWindingAngle
              << " rad, mean radius " << found->Features.MeanRadius << " mm, HP "
              << found->Features.HyperbolicPercentage << " %" << std::endl;
    EXPECT_GE(found->Features.BestStreamline, 0);
    EXPECT_GT(found->Features.MaximumWindingAngle, 2 * 3.14159265358979323846);
    EXPECT_GE(found->Features.HyperbolicPercentage, 50.0);
    EXPECT_TRUE(found->Features.Closed);
    EXPECT_LT(found->Features.LargestLoopGap, 1.0); // no line summed as a loop across a gap it did not cross
    EXPECT_GT(found->Features.MeanRadius, 0.25 * bump.Diameter);
    EXPECT_TRUE(found->Mark);
  }
  // Under the closure rule the same line ends where it first comes back near itself: it winds once round.
  {
    auto closure = parameters;
    closure.TracerDefaults = false;
    closure.Tracer = itk::LinesOfCurvature::CurvatureLineTracerParameters::Defaults(
      itk::LinesOfCurvature::MakeVolumeGeometry(image.GetPointer()).VoxelDiagonal());
    closure.Tracer.Termination = itk::LinesOfCurvature::TerminationRule::Closure;
    auto once = FeatureScoredCad(image, closure);
    once->Update();
    for (const auto & bump : scene.Bumps)
    {
      const auto * found = CandidateNear(once->GetResult(), scene.BumpCentre(bump), bump.Diameter);
      ASSERT_NE(found, nullptr) << "no candidate on the cap at z = " << bump.Z;
      std::cout << "cap of " << bump.Diameter << " mm, closure termination: winding "
                << found->Features.MaximumWindingAngle << " rad, mean radius " << found->Features.MeanRadius << " mm"
                << std::endl;
      EXPECT_GT(found->Features.MaximumWindingAngle, 5.0);
      EXPECT_LT(found->Features.MaximumWindingAngle, 7.5);
      EXPECT_GE(found->Features.HyperbolicPercentage, 50.0);
      EXPECT_GT(found->Features.MeanRadius, 0.25 * bump.Diameter);
      EXPECT_LT(found->Features.MeanRadius, 1.0 * bump.Diameter);
      EXPECT_LT(found->Features.LargestLoopGap, 1.0);
      EXPECT_TRUE(found->Mark);
    }
  }
  // A second run with two threads gives the same candidates and scores.
  parameters.Threads = 2;
  auto again = FeatureScoredCad(image, parameters);
  again->Update();
  ASSERT_EQ(again->GetResult().Candidates.size(), result.Candidates.size());
  for (std::size_t i = 0; i < result.Candidates.size(); ++i)
  {
    EXPECT_EQ(again->GetResult().Candidates[i].Candidate, result.Candidates[i].Candidate);
    EXPECT_EQ(again->GetResult().Candidates[i].Score, result.Candidates[i].Score);
  }
}

// A pedunculated polyp: the candidate's centre (the centroid of its wall voxels) lies inside the head,
// from where the march along the gradient follows the stalk into the wall; the patch is still traced
// (first seed: the nearest surface point) and a line of maximum curvature rings the neck.
TEST(PolypCadFilter, PedunculatedPolypHasLinesAroundItsNeck)
{
  TubeScene scene;
  SceneBump polyp;
  polyp.Angle = 0.5;
  polyp.Z = 0.0;
  polyp.Diameter = 8.0;
  polyp.Stalk = 5.0;
  polyp.StalkDiameter = 3.0;
  scene.Bumps = { polyp };
  const auto image = scene.Render(CentredGrid(70.0, 50.0), 5);

  itk::LinesOfCurvature::PolypCadParameters parameters;
  auto                                      cad = FeatureScoredCad(image, parameters);
  cad->Update();
  const Point3 head = scene.BumpCentre(polyp);
  const auto * found = CandidateNear(cad->GetResult(), head, polyp.Diameter);
  ASSERT_NE(found, nullptr) << "no candidate on the pedunculated polyp";
  const auto & f = found->Features;
  std::cout << "pedunculated polyp: candidate "
            << std::hypot(found->Candidate.Center[0] - head[0],
                          found->Candidate.Center[1] - head[1],
                          found->Candidate.Center[2] - head[2])
            << " mm from the head's centre, " << f.NumberOfFamilyStreamlines << " max lines, winding "
            << f.MaximumWindingAngle << " rad, mean radius " << f.MeanRadius << " mm, HP " << f.HyperbolicPercentage
            << " %, closed " << f.Closed << std::endl;
  // The scene shows what the test is about: from the candidate's centre the gradient march misses.
  const auto geometry = itk::LinesOfCurvature::MakeVolumeGeometry(image.GetPointer());
  const itk::LinesOfCurvature::GaussianDerivativeField field(image->GetBufferPointer(), geometry, parameters.Sigma);
  const itk::LinesOfCurvature::IsoSurfaceEvaluator     evaluator(field);
  const Point3 centre = { { found->Candidate.Center[0], found->Candidate.Center[1], found->Candidate.Center[2] } };
  EXPECT_FALSE(evaluator.Project(centre, parameters.IsoValue, geometry.VoxelDiagonal() / 20.0, 16.0).Success);
  // Lines, and a selected neck line (mostly hyperbolic) at least half way round the polyp, of a radius
  // between the stalk's and the head's.
  EXPECT_GT(f.NumberOfFamilyStreamlines, 0u);
  ASSERT_GE(f.BestStreamline, 0);
  EXPECT_GE(f.HyperbolicPercentage, 50.0);
  EXPECT_GT(f.MaximumWindingAngle, 3.14159265358979323846);
  EXPECT_LT(f.MaximumWindingAngle, 7.5);
  EXPECT_GT(f.MeanRadius, 0.5 * polyp.StalkDiameter);
  EXPECT_LT(f.MeanRadius, polyp.Diameter);
}

TEST(PolypCadFilter, NoColonIsAnError)
{
  auto image = itk::Image<float, 3>::New();
  image->SetRegions(itk::Image<float, 3>::RegionType(itk::Image<float, 3>::SizeType{ { 24, 24, 24 } }));
  image->Allocate();
  image->FillBuffer(40.0f);
  auto cad = itk::PolypCadFilter::New();
  cad->SetInput(image);
  EXPECT_THROW(cad->Update(), itk::ExceptionObject);
  EXPECT_THROW(cad->GetResult(), itk::ExceptionObject);
}

// The intensity features that transfer between scanners: the noise measured in the air in front of a candidate
// matches the scene's noise, a bump of wall tissue has no contrast to its wall, and the interior's spread over the
// noise does not grow with the noise.
TEST(PolypCadFilter, IntensityFeaturesAreRelativeToTheWallAndTheNoise)
{
  std::vector<double> noises, textures;
  for (const double noise : { 10.0, 40.0 })
  {
    TubeScene scene;
    scene.Noise = noise;
    scene.Bumps = { { 0.0, -10.0, 10.0 } };
    const auto                                image = scene.Render(CentredGrid(70.0, 60.0), 3);
    itk::LinesOfCurvature::PolypCadParameters parameters;
    auto                                      cad = FeatureScoredCad(image, parameters);
    cad->Update();
    const auto * found = CandidateNear(cad->GetResult(), scene.BumpCentre(scene.Bumps[0]), 10.0);
    ASSERT_NE(found, nullptr);
    const auto & f = found->Features;
    std::cout << "noise " << noise << " HU: measured " << f.NoiseHU << " HU, interior " << f.InteriorMeanHU
              << " HU, contrast to the wall " << f.InteriorContrastHU << " HU, texture " << f.InteriorTexture
              << std::endl;
    EXPECT_NEAR(f.NoiseHU, noise, 0.25 * noise);
    EXPECT_LT(std::abs(f.InteriorContrastHU), 0.1 * 1040.0); // tissue against tissue, against 1040 HU of edge
    noises.push_back(f.NoiseHU);
    textures.push_back(f.InteriorTexture);
  }
  EXPECT_GT(noises[1], 3.0 * noises[0]);
  EXPECT_LT(textures[1], 2.0 * textures[0]); // the raw spread grows fourfold, the texture does not
}

// The surroundings features: a fold running through a bump raises the ring of wall around it on two opposite sides
// (RingFoldMM; on a plain tube wall only the tube's own curvature, rho^2 / (4 R), remains), and an air pocket inside a
// bump shows in InteriorAirFraction while a solid bump has none.
TEST(PolypCadFilter, SurroundingsShowAFoldThroughTheRingAndAirInside)
{
  struct Case
  {
    const char * Name;
    bool         Fold;
    bool         Pocket;
  };
  std::map<std::string, itk::LinesOfCurvature::PolypCandidateFeatures> found;
  for (const Case & c :
       { Case{ "plain", false, false }, Case{ "on a fold", true, false }, Case{ "pocket", false, true } })
  {
    TubeScene scene;
    scene.Noise = 20.0;
    scene.Bumps = { { 0.0, 0.0, 14.0 } };
    if (c.Fold)
    {
      scene.Folds = { { 0.0, 4.0, 3.0 } };
    }
    const Point3 onWall = scene.BumpCentre(scene.Bumps[0]); // the sphere's centre, on the wall at x = 22 mm
    if (c.Pocket)
    {
      // A 2.5 mm air pocket 3 mm off the wall inside the cap (whose top stands 7 mm off it): 1.5 mm of tissue over it.
      scene.AirBodies = { { { { onWall[0] - 3.0, onWall[1], onWall[2] } }, 2.5 } };
    }
    const auto                                image = scene.Render(CentredGrid(70.0, 60.0), 5);
    itk::LinesOfCurvature::PolypCadParameters parameters;
    auto                                      cad = FeatureScoredCad(image, parameters);
    cad->Update();
    const auto * candidate = CandidateNear(cad->GetResult(), onWall, 10.0);
    ASSERT_NE(candidate, nullptr) << c.Name;
    const auto & f = candidate->Features;
    std::cout << c.Name << ": ring fold " << f.RingFoldMM << " mm, interior air " << f.InteriorAirFraction
              << ", protrusion " << f.ProtrusionMM << " mm, extent " << candidate->Candidate.ExtentMM << " mm, centre "
              << candidate->Candidate.Center[0] << " " << candidate->Candidate.Center[1] << " "
              << candidate->Candidate.Center[2] << std::endl;
    found[c.Name] = f;
  }
  // Tube of radius 22 mm, ring of radius 0.5 extent + 3 mm (about 10 mm): up to rho^2 / (2 R) = 2.3 mm from the tube
  // alone, less where the ring lies on the bump's skirt; the fold (4 mm high) adds more than a millimetre to that.
  EXPECT_LT(found["plain"].RingFoldMM, 2.0);
  EXPECT_GT(found["on a fold"].RingFoldMM, found["plain"].RingFoldMM + 1.0);
  EXPECT_EQ(found["plain"].InteriorAirFraction, 0.0);
  EXPECT_EQ(found["on a fold"].InteriorAirFraction, 0.0);
  EXPECT_GT(found["pocket"].InteriorAirFraction, 0.02);
  EXPECT_LT(found["pocket"].InteriorAirFraction, 0.2); // the pocket is about a tenth of the tissue within 5 mm
}
