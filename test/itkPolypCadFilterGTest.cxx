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

#include "gtest/gtest.h"

#include <cmath>

using namespace itk::LinesOfCurvatureTest;

TEST(PolypCadFilter, FindsTheCapsWithClosedNeckLinesAndReportsProgress)
{
  TubeScene scene;
  scene.Bumps = { { 0.0, -20.0, 10.0 }, { 2.2, 15.0, 8.0 } };
  const auto image = scene.Render(CentredGrid(70.0, 80.0), 3);

  itk::LinesOfCurvature::PolypCadParameters parameters;
  parameters.Scoring = itk::LinesOfCurvature::ScoringMode::Features;
  auto cad = itk::PolypCadFilter::New();
  cad->SetInput(image);
  cad->SetParameters(parameters);
  std::vector<float> progress;
  auto               observer = itk::CStyleCommand::New();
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
  for (const auto & bump : scene.Bumps)
  {
    const Point3                                     centre = scene.BumpCentre(bump);
    const itk::LinesOfCurvature::PolypCadCandidate * found = nullptr;
    for (const auto & c : result.Candidates)
    {
      if (std::hypot(c.Candidate.Center[0] - centre[0],
                     c.Candidate.Center[1] - centre[1],
                     c.Candidate.Center[2] - centre[2]) <= bump.Diameter)
      {
        found = &c;
      }
    }
    ASSERT_NE(found, nullptr) << "no candidate on the cap at z = " << bump.Z;
    // The cap's neck (where the hemisphere meets the wall) is ringed by a closed line of maximum
    // curvature, most of whose points are hyperbolic: it winds once round the cap.
    EXPECT_GE(found->Features.BestStreamline, 0);
    EXPECT_GT(found->Features.MaximumWindingAngle, 5.0);
    EXPECT_LT(found->Features.MaximumWindingAngle, 7.5);
    EXPECT_GE(found->Features.HyperbolicPercentage, 50.0);
    EXPECT_GT(found->Features.MeanRadius, 0.25 * bump.Diameter);
    EXPECT_LT(found->Features.MeanRadius, 1.0 * bump.Diameter);
    EXPECT_TRUE(found->Mark);
  }
  // A second run with two threads gives the same candidates and scores.
  parameters.Threads = 2;
  auto again = itk::PolypCadFilter::New();
  again->SetInput(image);
  again->SetParameters(parameters);
  again->Update();
  ASSERT_EQ(again->GetResult().Candidates.size(), result.Candidates.size());
  for (std::size_t i = 0; i < result.Candidates.size(); ++i)
  {
    EXPECT_EQ(again->GetResult().Candidates[i].Candidate, result.Candidates[i].Candidate);
    EXPECT_EQ(again->GetResult().Candidates[i].Score, result.Candidates[i].Score);
  }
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
