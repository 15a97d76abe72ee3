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
// The JSON reader/writer and the logistic scoring model.
#include "itkLinesOfCurvatureJson.h"
#include "itkLogisticModel.h"
#include "itkAnalyticVolumes.h"

#include "gtest/gtest.h"

#include <cmath>

using namespace itk::LinesOfCurvature;

TEST(Json, ParsesAndWritesBack)
{
  const std::string text = R"({"name": "scan \"1\"", "n": -12.5e-1, "ok": true, "none": null,
    "list": [1, 2, {"x": [0.25]}], "utf": "\u00e9\ud83d\ude00"})";
  const JsonValue   v = ParseJson(text, "t.json");
  EXPECT_EQ(v.Get("name", "t").AsString("name"), "scan \"1\"");
  EXPECT_DOUBLE_EQ(v.Get("n", "t").AsNumber("n"), -1.25);
  EXPECT_TRUE(v.Get("ok", "t").AsBoolean("ok"));
  EXPECT_TRUE(v.Get("none", "t").IsNull());
  EXPECT_DOUBLE_EQ(v.Get("list", "t").AsArray("l")[2].Get("x", "x").AsArray("x")[0].AsNumber("x"), 0.25);
  EXPECT_EQ(v.Get("utf", "t").AsString("u"), "\xc3\xa9\xf0\x9f\x98\x80");
  // Written and read again: the same document.
  const JsonValue again = ParseJson(v.Write(), "again");
  EXPECT_EQ(again.Write(false), v.Write(false));
  EXPECT_DOUBLE_EQ(ParseJson(JsonValue::MakeNumber(0.1 + 0.2).Write(), "n").AsNumber("n"), 0.1 + 0.2);
}

TEST(Json, ErrorsNameTheFileLineAndMember)
{
  try
  {
    ParseJson("{\n  \"a\": [1, 2,,]\n}", "bad.json");
    FAIL() << "no exception";
  }
  catch (const itk::ExceptionObject & e)
  {
    EXPECT_NE(std::string(e.GetDescription()).find("bad.json:2:"), std::string::npos) << e.GetDescription();
  }
  for (const char * bad : { "",
                            "{",
                            "[1 2]",
                            "{\"a\" 1}",
                            "01",
                            "1.",
                            "-",
                            "\"\\x\"",
                            "\"\\ud800\"",
                            "nul",
                            "1 2",
                            "[1e999]",
                            "\"a\nb\"" })
  {
    EXPECT_THROW(ParseJson(bad, "bad"), itk::ExceptionObject) << bad;
  }
  EXPECT_THROW(ParseJson(std::string(100, '[') + std::string(100, ']'), "deep"), itk::ExceptionObject);
  const JsonValue v = ParseJson("{\"a\": 1}", "m.json");
  EXPECT_THROW(v.Get("b", "m.json"), itk::ExceptionObject);
  EXPECT_THROW(v.Get("a", "m.json").AsString("m.json: a"), itk::ExceptionObject);
  EXPECT_THROW(ReadJsonFile("/nonexistent/x.json"), itk::ExceptionObject);
}

TEST(LogisticModel, RecoversGeneratingWeights)
{
  // Labels drawn from a known logistic model on two features; the fit should recover its weights.
  itk::LinesOfCurvatureTest::NormalNoise noise(23);
  std::vector<std::vector<double>>       x;
  std::vector<int>                       y;
  std::uint64_t                          state = 99;
  for (int i = 0; i < 4000; ++i)
  {
    const double a = noise.Next(), b = noise.Next();
    const double p = 1.0 / (1.0 + std::exp(-(0.5 + 2.0 * a - 1.0 * b)));
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    const double u = static_cast<double>(state >> 11) / 9007199254740992.0;
    x.push_back({ a, b });
    y.push_back(u < p ? 1 : 0);
  }
  const auto model = LogisticModel::Train({ "a", "b" }, x, y, 1e-6);
  // Standardised weights: the generating weight times the feature's standard deviation (about 1).
  EXPECT_NEAR(model.Weights[0] / model.Scale[0], 2.0, 0.2);
  EXPECT_NEAR(model.Weights[1] / model.Scale[1], -1.0, 0.15);
  EXPECT_GT(model.Predict({ 2.0, -1.0 }), 0.95);
  EXPECT_LT(model.Predict({ -2.0, 1.0 }), 0.05);
  // Through JSON and back: the same predictions.
  const auto again = LogisticModel::FromJson(ParseJson(model.ToJson().Write(), "model.json"), "model.json");
  EXPECT_DOUBLE_EQ(again.Predict({ 0.3, 0.7 }), model.Predict({ 0.3, 0.7 }));
  EXPECT_TRUE(again.Provenance.IsNull());
  // A provenance is kept as written.
  auto withProvenance = model;
  withProvenance.Provenance = ParseJson(R"({"training_scans": [{"name": "scan101", "seed": 101}]})", "p");
  const auto read = LogisticModel::FromJson(ParseJson(withProvenance.ToJson().Write(), "m"), "m");
  EXPECT_EQ(read.Provenance.Write(false), withProvenance.Provenance.Write(false));
  EXPECT_THROW(LogisticModel::FromJson(ParseJson(R"({"type": "logistic", "features": [], "mean": [], "scale": [],
    "weights": [], "bias": 0, "provenance": 3})",
                                                 "m"),
                                       "m"),
               itk::ExceptionObject);
  // Cross-validated predictions rank as well as the fitted ones.
  std::vector<std::size_t> groups(x.size());
  for (std::size_t i = 0; i < groups.size(); ++i)
    groups[i] = i / 400; // ten "scans"
  const auto cv = CrossValidatedPredictions({ "a", "b" }, x, y, groups, 5, 1e-6);
  double     agree = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    agree += (cv[i] > 0.5) == (model.Predict(x[i]) > 0.5) ? 1 : 0;
  EXPECT_GT(agree / x.size(), 0.97);
}

TEST(LogisticModel, RejectsBadInput)
{
  EXPECT_THROW(LogisticModel::Train({ "a" }, { { 1.0 }, { 2.0 } }, { 1, 1 }), itk::ExceptionObject);
  EXPECT_THROW(LogisticModel::Train({ "a" }, { { 1.0 }, { 2.0, 3.0 } }, { 0, 1 }), itk::ExceptionObject);
  EXPECT_THROW(LogisticModel::FromJson(ParseJson("{\"type\": \"tree\"}", "m"), "m"), itk::ExceptionObject);
  EXPECT_THROW(LogisticModel::FromJson(ParseJson(R"({"type": "logistic", "features": ["a"], "mean": [0],
    "scale": [0], "weights": [1], "bias": 0})",
                                                 "m"),
                                       "m"),
               itk::ExceptionObject);
}
