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
// The JSON reader/writer, the logistic scoring model and the study's annotation files.
#include "itkCsvTable.h"
#include "itkJsonValue.h"
#include "itkLogisticModel.h"
#include "itkPolypCadPipeline.h"
#include "itkPolypStudy.h"
#include "itkStudyAnnotations.h"
#include "itkAnalyticVolumes.h"

#include "gtest/gtest.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <unistd.h>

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
  ModelTrainingSettings almostUnpenalised;
  almostUnpenalised.Lambda = 1e-6;
  const auto cv = CrossValidatedPredictions({ "a", "b" }, x, y, groups, 5, almostUnpenalised);
  double     agree = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    agree += (cv[i] > 0.5) == (model.Predict(x[i]) > 0.5) ? 1 : 0;
  EXPECT_GT(agree / x.size(), 0.97);
}

TEST(LogisticModel, SquaredTermsScoreAWindow)
{
  // Model terms: a feature or its square ("NAME^2"); unknown names are refused.
  const std::map<std::string, double> values{ { "interior_contrast_hu", -3.0 }, { "mean_cv", 0.25 } };
  EXPECT_TRUE(IsModelTerm("interior_contrast_hu"));
  EXPECT_TRUE(IsModelTerm("interior_contrast_hu^2"));
  EXPECT_FALSE(IsModelTerm("interior_contrast_hu^3"));
  EXPECT_FALSE(IsModelTerm("no_such_feature^2"));
  EXPECT_FALSE(IsModelTerm("^2"));
  EXPECT_DOUBLE_EQ(ModelTermValue(values, "interior_contrast_hu"), -3.0);
  EXPECT_DOUBLE_EQ(ModelTermValue(values, "interior_contrast_hu^2"), 9.0);
  EXPECT_THROW(ModelTermValue(values, "no_such_feature"), itk::ExceptionObject);
  EXPECT_THROW(ModelTermValue(values, "winding_angle^2"), itk::ExceptionObject); // a known feature with no value

  // Positives inside a window of x (|x| < 1), negatives on both sides: x alone cannot rank them, x with x^2 can.
  std::vector<std::vector<double>> linear, quadratic;
  std::vector<int>                 y;
  for (int i = 0; i < 400; ++i)
  {
    const double x = -3.0 + 6.0 * (i + 0.5) / 400.0;
    linear.push_back({ x });
    quadratic.push_back({ x, x * x });
    y.push_back(std::abs(x) < 1.0 ? 1 : 0);
  }
  const auto auc = [&](const LogisticModel & m, const std::vector<std::vector<double>> & rows) {
    double pairs = 0, wins = 0;
    for (std::size_t i = 0; i < rows.size(); ++i)
      for (std::size_t j = 0; j < rows.size(); ++j)
        if (y[i] == 1 && y[j] == 0)
        {
          const double a = m.Predict(rows[i]), b = m.Predict(rows[j]);
          pairs += 1;
          wins += a > b ? 1.0 : a == b ? 0.5 : 0.0;
        }
    return wins / pairs;
  };
  const auto lin = LogisticModel::Train({ "interior_contrast_hu" }, linear, y, 1.0);
  const auto quad = LogisticModel::Train({ "interior_contrast_hu", "interior_contrast_hu^2" }, quadratic, y, 1.0);
  EXPECT_LT(auc(lin, linear), 0.6);
  EXPECT_GT(auc(quad, quadratic), 0.99);
  EXPECT_LT(quad.Weights[1], 0.0); // the score falls off with the square
}

TEST(LogisticModel, BoostedTreesFollowAWindowAThresholdAndAnInteraction)
{
  // Positives where |a| < 1 and b > 0.3 (a window of one feature, a step of another) and c is noise: no linear
  // score of a, b, c ranks them; boosted stumps recover both, ignore c, and survive the JSON round trip exactly.
  std::vector<std::vector<double>> x;
  std::vector<int>                 y, xorLabels;
  unsigned int                     state = 12345u;
  const auto                       uniform = [&state]() {
    state = state * 1664525u + 1013904223u;
    return (state >> 8) / 16777216.0;
  };
  for (int i = 0; i < 2000; ++i)
  {
    const double a = -3.0 + 6.0 * uniform(), b = uniform(), c = uniform();
    x.push_back({ a, b, c });
    y.push_back(std::abs(a) < 1.0 && b > 0.3 ? 1 : 0);
    xorLabels.push_back((a > 0.0) != (b > 0.5) ? 1 : 0);
  }
  const auto auc = [&](const LogisticModel & m, const std::vector<int> & labels) {
    double pairs = 0, wins = 0;
    for (std::size_t i = 0; i < x.size(); i += 3)
      for (std::size_t j = 0; j < x.size(); j += 3)
        if (labels[i] == 1 && labels[j] == 0)
        {
          const double p = m.Predict(x[i]), q = m.Predict(x[j]);
          pairs += 1;
          wins += p > q ? 1.0 : p == q ? 0.5 : 0.0;
        }
    return wins / pairs;
  };
  ModelTrainingSettings settings;
  settings.Kind = ModelKind::BoostedTrees;
  settings.TreeDepth = 1;
  const auto stumps = LogisticModel::Train({ "a", "b", "c" }, x, y, settings);
  const auto linear = LogisticModel::Train({ "a", "b", "c" }, x, y, 1.0);
  EXPECT_LT(auc(linear, y), 0.75);
  EXPECT_GT(auc(stumps, y), 0.98);
  ASSERT_FALSE(stumps.Trees.empty());
  EXPECT_LE(stumps.Trees.size(), settings.Rounds);
  for (double w : stumps.Weights)
  {
    EXPECT_EQ(w, 0.0);
  }
  // c (noise) gets at most a small share of the score's range; a and b carry it.
  double range[3] = { 0.0, 0.0, 0.0 };
  for (const auto & t : stumps.Trees)
  {
    ASSERT_EQ(t.Depth(), 1u);
    ASSERT_EQ(t.Nodes.size(), 3u);
    range[t.Nodes[0].Feature] += std::abs(t.Nodes[t.Nodes[0].Above].Value - t.Nodes[t.Nodes[0].Below].Value);
  }
  EXPECT_LT(range[2], 0.1 * (range[0] + range[1]));
  EXPECT_GT(range[0], range[2]);
  EXPECT_GT(range[1], range[2]);
  // Window: a = 0 scores above a = +-2 whatever b is; step: b = 0.6 above b = 0.1.
  EXPECT_GT(stumps.Predict({ 0.0, 0.6, 0.5 }), stumps.Predict({ 2.0, 0.6, 0.5 }) + 0.5);
  EXPECT_GT(stumps.Predict({ 0.0, 0.6, 0.5 }), stumps.Predict({ -2.0, 0.6, 0.5 }) + 0.5);
  EXPECT_GT(stumps.Predict({ 0.0, 0.6, 0.5 }), stumps.Predict({ 0.0, 0.1, 0.5 }) + 0.5);

  // An interaction (positive where exactly one of a > 0, b > 0.5 holds): no sum of one-feature terms ranks it, trees
  // of two levels do.
  const auto xorStumps = LogisticModel::Train({ "a", "b", "c" }, x, xorLabels, settings);
  settings.TreeDepth = 2;
  const auto xorTrees = LogisticModel::Train({ "a", "b", "c" }, x, xorLabels, settings);
  EXPECT_LT(auc(xorStumps, xorLabels), 0.6);
  EXPECT_GT(auc(xorTrees, xorLabels), 0.98);
  unsigned int deepest = 0;
  for (const auto & t : xorTrees.Trees)
  {
    deepest = std::max(deepest, t.Depth());
  }
  EXPECT_EQ(deepest, 2u);

  // Round trip: type boosted-trees, the same score to the last bit (numbers are written with 17 digits).
  for (const LogisticModel * model : { &stumps, &xorTrees })
  {
    const auto json = model->ToJson();
    EXPECT_EQ(json.Get("type", "m").AsString("type"), "boosted-trees");
    const auto again = LogisticModel::FromJson(ParseJson(json.Write(), "m"), "m");
    ASSERT_EQ(again.Trees.size(), model->Trees.size());
    for (std::size_t i = 0; i < x.size(); i += 97)
    {
      EXPECT_EQ(again.Score(x[i]), model->Score(x[i]));
    }
    EXPECT_EQ(again.ToJson().Write(), json.Write());
  }
  // Deterministic: the same rows give the same model.
  EXPECT_EQ(LogisticModel::Train({ "a", "b", "c" }, x, xorLabels, settings).ToJson().Write(),
            xorTrees.ToJson().Write());

  // Trees boosted on the linear fit lower its training loss and keep its weights.
  settings.Kind = ModelKind::LogisticPlusTrees;
  const auto both = LogisticModel::Train({ "a", "b", "c" }, x, y, settings);
  for (std::size_t j = 0; j < 3; ++j)
  {
    EXPECT_DOUBLE_EQ(both.Weights[j], linear.Weights[j]);
  }
  const auto loss = [&](const LogisticModel & m) {
    double l = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i)
    {
      const double p = m.Predict(x[i]);
      l -= y[i] ? std::log(p) : std::log(1.0 - p);
    }
    return l / x.size();
  };
  EXPECT_LT(loss(both), 0.7 * loss(linear));
  EXPECT_GT(auc(both, y), 0.97);

  // Names of the kinds; a tree naming a feature the model does not have, trees in a logistic model, a tree that does
  // not split, a tree deeper than the reader takes.
  EXPECT_EQ(ModelKindFromName(ModelKindName(ModelKind::LogisticPlusTrees)), ModelKind::LogisticPlusTrees);
  EXPECT_THROW(ModelKindFromName("forest"), itk::ExceptionObject);
  const std::string head = R"({"features": ["a"], "mean": [0], "scale": [1], "weights": [0], "bias": 0, )";
  EXPECT_THROW(LogisticModel::FromJson(
                 ParseJson(head + R"("type": "boosted-trees", "trees": [{"feature": "b", "threshold": 0, "below": 0,
                   "above": 1}]})",
                           "m"),
                 "m"),
               itk::ExceptionObject);
  EXPECT_THROW(LogisticModel::FromJson(
                 ParseJson(head + R"("type": "logistic", "trees": [{"feature": "a", "threshold": 0, "below": 0,
                   "above": 1}]})",
                           "m"),
                 "m"),
               itk::ExceptionObject);
  EXPECT_THROW(LogisticModel::FromJson(ParseJson(head + R"("type": "boosted-trees", "trees": [0.5]})", "m"), "m"),
               itk::ExceptionObject);
  std::string deep = "0";
  for (int level = 0; level < 20; ++level)
  {
    deep = R"({"feature": "a", "threshold": 0, "below": )" + deep + R"(, "above": 1})";
  }
  EXPECT_THROW(
    LogisticModel::FromJson(ParseJson(head + R"("type": "boosted-trees", "trees": [)" + deep + "]}", "m"), "m"),
    itk::ExceptionObject);
  EXPECT_THROW(LogisticModel::Train({ "a" }, { { 1.0 }, { std::nan("") } }, { 0, 1 }), itk::ExceptionObject);
}

TEST(EnumNameTable, NamesBothWaysAndEveryStopReasonNamedOnce)
{
  enum class Colour
  {
    Red,
    Green,
    Blue,
    Unnamed
  };
  static constexpr NamedEnumerator<Colour> names[] = { { Colour::Red, "red" },
                                                       { Colour::Green, "green" },
                                                       { Colour::Blue, "blue" } };
  EXPECT_STREQ(NameInTable(names, Colour::Green), "green");
  EXPECT_STREQ(NameInTable(names, Colour::Unnamed), "unknown");
  EXPECT_STREQ(NameInTable(names, Colour::Unnamed, "red"), "red");
  Colour colour = Colour::Red;
  EXPECT_TRUE(EnumeratorInTable(names, "blue", colour));
  EXPECT_EQ(colour, Colour::Blue);
  EXPECT_FALSE(EnumeratorInTable(names, "Blue", colour)); // names are matched exactly; the value is left as it was
  EXPECT_EQ(colour, Colour::Blue);
  EXPECT_EQ(NamesInTable(names), "red, green or blue");

  // A table has no compiler check that it names every enumerator (a switch had): the stop reasons written into
  // every streamline file are each named, and no two alike.
  std::set<std::string> seen;
  for (unsigned int r = 0; r < NumberOfStreamlineStopReasons; ++r)
  {
    const std::string name = StreamlineStopReasonName(static_cast<StreamlineStopReason>(r));
    EXPECT_NE(name, "unknown") << r;
    EXPECT_TRUE(seen.insert(name).second) << name;
  }
  try
  {
    ModelKindFromName("forest");
    ADD_FAILURE() << "an unknown model kind was accepted";
  }
  catch (const itk::ExceptionObject & e)
  {
    EXPECT_NE(std::string(e.GetDescription()).find("'forest' (logistic, trees or logistic+trees)"), std::string::npos)
      << e.GetDescription();
  }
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

namespace {
/** A 40 x 30 x 20 scan at 0.8 x 0.8 x 2 mm, origin (10, 120, -300) mm, identity direction: voxels span x 9.6..41.6,
 * y 119.6..143.6, z -301..-261 mm.  Soft tissue (40 HU), with air (-1000 HU) where x < 26 mm. */
itk::Image<float, 3>::Pointer
AnnotationScan()
{
  auto                             image = itk::Image<float, 3>::New();
  itk::Image<float, 3>::RegionType region;
  region.SetSize({ { 40, 30, 20 } });
  image->SetRegions(region);
  const double spacing[3] = { 0.8, 0.8, 2.0 }, origin[3] = { 10.0, 120.0, -300.0 };
  image->SetSpacing(spacing);
  image->SetOrigin(origin);
  image->Allocate();
  for (itk::IndexValueType k = 0; k < 20; ++k)
    for (itk::IndexValueType j = 0; j < 30; ++j)
      for (itk::IndexValueType i = 0; i < 40; ++i)
        image->SetPixel({ { i, j, k } }, 10.0 + 0.8 * static_cast<double>(i) < 26.0 ? -1000.0f : 40.0f);
  return image;
}

/** The one-line message of what `f` throws ("(no exception)" when it does not). */
std::string
Failure(const std::function<void()> & f)
{
  try
  {
    f();
  }
  catch (const itk::ExceptionObject & e)
  {
    return e.GetDescription();
  }
  return "(no exception)";
}

#define EXPECT_ONE_LINE_WITH(message, fragment)                                                                        \
  do                                                                                                                   \
  {                                                                                                                    \
    const std::string m_ = (message);                                                                                  \
    EXPECT_NE(m_.find(fragment), std::string::npos) << m_;                                                             \
    EXPECT_EQ(m_.find('\n'), std::string::npos) << m_;                                                                 \
  } while (false)
} // namespace

TEST(StudyAnnotations, ReadsCsvInLps)
{
  const auto image = AnnotationScan();
  // A byte order mark, CRLF line ends, a comment, columns in another order, an extra column, blank lines.
  const std::string  text = "\xEF\xBB\xBF# frame: LPS\r\n# reader 2, 2024\r\nshape,diameter_mm,z,y,x,id,segment\r\n"
                            "sessile,8.5,-280,130,24,7,sigmoid\r\n\r\npedunculated,12,-270.5,125,20,3,descending\r\n";
  std::ostringstream log;
  const ScanTruth    truth = ParseAnnotationsCsv(text, "a.csv", image, &log);
  ASSERT_EQ(truth.Polyps.size(), 2u);
  EXPECT_FALSE(truth.HasGrid);
  EXPECT_EQ(truth.Polyps[0].Id, 7);
  EXPECT_EQ(truth.Polyps[0].Shape, "sessile");
  EXPECT_DOUBLE_EQ(truth.Polyps[0].Diameter, 8.5);
  EXPECT_DOUBLE_EQ(truth.Polyps[0].Centre[0], 24.0);
  EXPECT_DOUBLE_EQ(truth.Polyps[0].Centre[1], 130.0);
  EXPECT_DOUBLE_EQ(truth.Polyps[0].Centre[2], -280.0);
  EXPECT_EQ(truth.Polyps[1].Id, 3);
  EXPECT_DOUBLE_EQ(truth.Polyps[1].Centre[2], -270.5);
  EXPECT_EQ(log.str(), ""); // both next to air
  // Without an id column the ids are the rows' ranks; without shape, none; a header alone is a negative scan.
  const ScanTruth plain =
    ParseAnnotationsCsv("# frame: lps\nx,y,z,diameter_mm\n24,130,-280,6\n20,125,-270,7\n", "b.csv", image);
  ASSERT_EQ(plain.Polyps.size(), 2u);
  EXPECT_EQ(plain.Polyps[0].Id, 1);
  EXPECT_EQ(plain.Polyps[1].Id, 2);
  EXPECT_EQ(plain.Polyps[1].Shape, "");
  EXPECT_TRUE(ParseAnnotationsCsv("# frame: LPS\nid,x,y,z,diameter_mm\n", "none.csv", image).Polyps.empty());
  // Without the image only the file is checked.
  EXPECT_EQ(ParseAnnotationsCsv("# frame: LPS\nx,y,z,diameter_mm\n500,0,0,6\n", "far.csv").Polyps.size(), 1u);
}

TEST(StudyAnnotations, ReadsJsonInLps)
{
  const auto        image = AnnotationScan();
  const std::string text = R"({"frame": "LPS", "patient": "CTC-0001",
    "polyps": [{"id": 1, "centre": [24, 130, -280], "diameter_mm": 8.5, "shape": "sessile", "segment": "sigmoid"},
               {"centre": [20, 125, -270], "diameter_mm": 6}]})";
  const ScanTruth   truth = ParseAnnotationsJson(ParseJson(text, "a.json"), "a.json", image);
  ASSERT_EQ(truth.Polyps.size(), 2u);
  EXPECT_EQ(truth.Polyps[0].Id, 1);
  EXPECT_EQ(truth.Polyps[0].Shape, "sessile");
  EXPECT_DOUBLE_EQ(truth.Polyps[0].Diameter, 8.5);
  EXPECT_EQ(truth.Polyps[1].Id, 2);
  EXPECT_DOUBLE_EQ(truth.Polyps[1].Centre[1], 125.0);
  EXPECT_TRUE(
    ParseAnnotationsJson(ParseJson(R"({"frame": "LPS", "polyps": []})", "n.json"), "n.json", image).Polyps.empty());
}

TEST(StudyAnnotations, ConvertsDeclaredRas)
{
  const auto      image = AnnotationScan();
  const ScanTruth csv = ParseAnnotationsCsv("# frame: RAS\nid,x,y,z,diameter_mm\n1,-24,-130,-280,8\n", "r.csv", image);
  ASSERT_EQ(csv.Polyps.size(), 1u);
  EXPECT_DOUBLE_EQ(csv.Polyps[0].Centre[0], 24.0);
  EXPECT_DOUBLE_EQ(csv.Polyps[0].Centre[1], 130.0);
  EXPECT_DOUBLE_EQ(csv.Polyps[0].Centre[2], -280.0);
  const ScanTruth json = ParseAnnotationsJson(
    ParseJson(R"({"frame": "RAS", "polyps": [{"centre": [-24, -130, -280], "diameter_mm": 8}]})", "r.json"),
    "r.json",
    image);
  ASSERT_EQ(json.Polyps.size(), 1u);
  EXPECT_DOUBLE_EQ(json.Polyps[0].Centre[0], 24.0);
  EXPECT_DOUBLE_EQ(json.Polyps[0].Centre[1], 130.0);
}

TEST(StudyAnnotations, BadFilesGiveOneLineNamingTheRow)
{
  const auto image = AnnotationScan();
  auto       csv = [&](const std::string & body) {
    return Failure([&] { ParseAnnotationsCsv("# frame: LPS\n" + body, "a.csv", image); });
  };
  auto json = [&](const std::string & text) {
    return Failure([&] { ParseAnnotationsJson(ParseJson(text, "a.json"), "a.json", image); });
  };
  const std::string header = "id,x,y,z,diameter_mm\n", good = "1,24,130,-280,8\n";
  // A centre outside the volume: the file, the line, the polyp, and the scan's extent.
  EXPECT_ONE_LINE_WITH(csv(header + good + "2,24,130,-200,8\n"),
                       "a.csv: line 4 (polyp 2): centre (24, 130, -200) mm lies outside the scan (LPS x 9.6..41.6, "
                       "y 119.6..143.6, z -301.0..-261.0 mm)");
  EXPECT_ONE_LINE_WITH(json(R"({"frame": "LPS", "polyps": [{"id": 4, "centre": [0, 0, 0], "diameter_mm": 8}]})"),
                       "a.json: polyps[0] (polyp 4): centre (0, 0, 0) mm lies outside the scan");
  // RAS coordinates in an LPS file, and LPS ones in a RAS file.
  EXPECT_ONE_LINE_WITH(csv(header + "1,-24,-130,-280,8\n"),
                       "a.csv: line 3 (polyp 1): centre (-24, -130, -280) mm lies outside the scan; negated x and y "
                       "(RAS) it would lie inside: annotations must be LPS");
  EXPECT_ONE_LINE_WITH(Failure([&] { ParseAnnotationsCsv("# frame: RAS\n" + header + good, "r.csv", image); }),
                       "r.csv: line 3 (polyp 1): centre (24, 130, -280) mm RAS, (-24, -130, -280) mm LPS, lies outside "
                       "the scan; as written (LPS) it would lie inside");
  EXPECT_ONE_LINE_WITH(json(R"({"frame": "LPS", "polyps": [{"centre": [-24, -130, -280], "diameter_mm": 8}]})"),
                       "a.json: polyps[0] (polyp 1): centre (-24, -130, -280) mm lies outside the scan; negated x and "
                       "y (RAS) it would lie inside: annotations must be LPS");
  // Sizes: missing, not positive, absurd, in another unit.
  EXPECT_ONE_LINE_WITH(csv(header + "1,24,130,-280,\n"), "a.csv: line 3 (polyp 1): diameter_mm is missing");
  EXPECT_ONE_LINE_WITH(csv("id,x,y,z\n" + good.substr(0, 13) + "\n"),
                       "a.csv:2: the header must name the columns x, y, z and diameter_mm (it names id,x,y,z)");
  EXPECT_ONE_LINE_WITH(csv(header + "1,24,130,-280,0\n"), "a.csv: line 3 (polyp 1): diameter_mm 0 is not a size");
  EXPECT_ONE_LINE_WITH(csv(header + "1,24,130,-280,-3\n"), "a.csv: line 3 (polyp 1): diameter_mm -3 is not a size");
  EXPECT_ONE_LINE_WITH(csv(header + "1,24,130,-280,150\n"),
                       "a.csv: line 3 (polyp 1): diameter_mm 150 is above 100 mm: not a polyp's size in mm");
  EXPECT_ONE_LINE_WITH(csv(header + "1,24,130,-280,0.8\n"),
                       "a.csv: line 3 (polyp 1): diameter_mm 0.8 is below 1 mm: sizes are in mm");
  EXPECT_ONE_LINE_WITH(csv(header + "1,24,130,-280,8mm\n"),
                       "a.csv: line 3 (polyp 1): diameter_mm: \"8mm\" is not a finite number");
  EXPECT_ONE_LINE_WITH(json(R"({"frame": "LPS", "polyps": [{"centre": [24, 130, -280]}]})"),
                       "a.json: polyps[0] (polyp 1): diameter_mm is missing");
  EXPECT_ONE_LINE_WITH(json(R"({"frame": "LPS", "polyps": [{"centre": [24, 130, -280], "diameter_mm": 120}]})"),
                       "a.json: polyps[0] (polyp 1): diameter_mm 120 is above 100 mm");
  EXPECT_ONE_LINE_WITH(json(R"({"frame": "LPS", "polyps": [{"centre": [24, 130, -280], "diameter_mm": "8"}]})"),
                       "a.json: polyps[0] (polyp 1): diameter_mm: expected a number, found a string");
  // Coordinates.
  EXPECT_ONE_LINE_WITH(csv(header + good + "2,24,,-280,8\n"), "a.csv: line 4 (polyp 2): coordinate y is missing");
  EXPECT_ONE_LINE_WITH(csv(header + "1,24,130\n"), "a.csv:3: 3 fields, the header has 5");
  EXPECT_ONE_LINE_WITH(json(R"({"frame": "LPS", "polyps": [{"centre": [24, 130], "diameter_mm": 8}]})"),
                       "a.json: polyps[0] (polyp 1): centre holds 2 numbers, expected 3 (x, y, z)");
  EXPECT_ONE_LINE_WITH(json(R"({"frame": "LPS", "polyps": [{"center": [24, 130, -280], "diameter_mm": 8}]})"),
                       "a.json: polyps[0] (polyp 1): centre is missing");
  EXPECT_ONE_LINE_WITH(json(R"({"frame": "LPS", "polyps": [{"centre": [24, null, -280], "diameter_mm": 8}]})"),
                       "a.json: polyps[0] (polyp 1): centre y: expected a number, found null");
  // Ids.
  EXPECT_ONE_LINE_WITH(csv(header + good + "1,20,125,-270,8\n"),
                       "a.csv: line 4 (polyp 1): id 1 is given twice (first at line 3)");
  EXPECT_ONE_LINE_WITH(json(R"({"frame": "LPS", "polyps": [{"id": 2, "centre": [24, 130, -280], "diameter_mm": 8},
                                {"id": 2, "centre": [20, 125, -270], "diameter_mm": 8}]})"),
                       "a.json: polyps[1] (polyp 2): id 2 is given twice (first at polyps[0])");
  EXPECT_ONE_LINE_WITH(csv(header + "1.5,24,130,-280,8\n"), "a.csv: line 3: id 1.5 is not a positive whole number");
  EXPECT_ONE_LINE_WITH(csv(header + ",24,130,-280,8\n"), "a.csv: line 3: id is missing");
  // Frames: undeclared, unknown, declared twice or late, or as a column.
  const std::string noFrame = Failure([&] { ParseAnnotationsCsv(header + good, "a.csv", image); });
  EXPECT_ONE_LINE_WITH(noFrame, "a.csv: no frame declared: the first line must be '# frame: LPS'");
  EXPECT_ONE_LINE_WITH(json(R"({"polyps": []})"), "a.json: no frame declared");
  EXPECT_ONE_LINE_WITH(Failure([&] { ParseAnnotationsCsv("# frame: RAI\n" + header, "a.csv", image); }),
                       "a.csv:1: unknown frame 'RAI' (LPS: DICOM patient coordinates in mm; RAS: converted");
  EXPECT_ONE_LINE_WITH(json(R"({"frame": "voxel", "polyps": []})"), "a.json: frame: unknown frame 'voxel'");
  EXPECT_ONE_LINE_WITH(csv("# frame: LPS\n" + header), "a.csv:2: the frame is declared twice (first on line 1)");
  EXPECT_ONE_LINE_WITH(csv(header + "# frame: RAS\n" + good), "a.csv:3: the frame is declared after the header");
  EXPECT_ONE_LINE_WITH(csv("x,y,z,diameter_mm,frame\n"), "a.csv:2: a 'frame' column is not read");
  EXPECT_ONE_LINE_WITH(json(R"({"frame": "LPS"})"), "a.json: no \"polyps\" list");
  EXPECT_ONE_LINE_WITH(json(R"([])"), "a.json: expected an object");
  // Shapes go into CSV files.
  EXPECT_ONE_LINE_WITH(json(R"({"frame": "LPS", "polyps": [{"centre": [24, 130, -280], "diameter_mm": 8,
                                "shape": "sessile, 2 lobes"}]})"),
                       "a.json: polyps[0] (polyp 1): shape \"sessile, 2 lobes\" holds a comma");
}

TEST(StudyAnnotations, BoundsFollowTheDirectionCosines)
{
  // Turned 90 degrees about z: index i runs along +y, j along -x; voxels span x -29.5..0.5, y -0.5..39.5 mm.
  auto                             image = itk::Image<float, 3>::New();
  itk::Image<float, 3>::RegionType region;
  region.SetSize({ { 40, 30, 20 } });
  image->SetRegions(region);
  itk::Image<float, 3>::DirectionType direction;
  direction.Fill(0.0);
  direction(0, 1) = -1.0;
  direction(1, 0) = 1.0;
  direction(2, 2) = 1.0;
  image->SetDirection(direction);
  image->Allocate();
  image->FillBuffer(-1000.0f);
  EXPECT_TRUE(PointLiesInScan({ { -20.0, 35.0, 5.0 } }, image));
  EXPECT_FALSE(PointLiesInScan({ { 20.0, 20.0, 5.0 } }, image)); // inside the unturned box
  EXPECT_TRUE(PointLiesInScan({ { 0.5, -0.5, -0.5 } }, image));  // a corner of the voxels' extent
  EXPECT_FALSE(PointLiesInScan({ { 0.51, 0.0, 0.0 } }, image));
  EXPECT_EQ(ParseAnnotationsCsv("# frame: LPS\nx,y,z,diameter_mm\n-20,35,5,8\n", "t.csv", image).Polyps.size(), 1u);
  EXPECT_ONE_LINE_WITH(
    Failure([&] { ParseAnnotationsCsv("# frame: LPS\nx,y,z,diameter_mm\n20,20,5,8\n", "t.csv", image); }),
    "t.csv: line 3 (polyp 1): centre (20, 20, 5) mm lies outside the scan (LPS x -29.5..0.5, y -0.5..39.5, "
    "z -0.5..19.5 mm)");
}

TEST(StudyAnnotations, NotesACentreFarFromAir)
{
  const auto         image = AnnotationScan();
  std::ostringstream log;
  // x = 40 mm: the nearest air is 14.8 mm away, beyond 4 + 5 mm.
  ParseAnnotationsCsv("# frame: LPS\nid,x,y,z,diameter_mm\n1,24,130,-280,8\n2,40,130,-280,8\n", "a.csv", image, &log);
  EXPECT_EQ(log.str().find("a.csv: line 3"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("a.csv: line 4 (polyp 2): note: no air (below -700 HU) within 9 mm of the centre"),
            std::string::npos)
    << log.str();
}

TEST(StudyAnnotations, CohortFoldersAndTheirTruth)
{
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / ("loc-annotations-" + std::to_string(::getpid()));
  fs::remove_all(root);
  auto write = [](const fs::path & file, const std::string & text) {
    fs::create_directories(file.parent_path());
    std::ofstream(file) << text;
  };
  write(root / "c" / "b-csv" / "volume.nrrd", "");
  write(root / "c" / "b-csv" / "annotations.csv", "# frame: RAS\nid,x,y,z,diameter_mm\n5,-24,-130,-280,8\n");
  write(root / "c" / "a-json" / "dicom" / "1.dcm", "");
  write(root / "c" / "a-json" / "annotations.json", R"({"frame": "LPS", "polyps": []})");
  write(root / "c" / "c-truth" / "volume.mha", "");
  write(root / "c" / "c-truth" / "truth.json", R"({"generator": "g", "seed": 7, "polyps": []})");
  write(root / "c" / ".hidden" / "volume.nrrd", "");
  write(root / "c" / "notes" / "readme.txt", "");
  const auto scans = ListStudyCohort((root / "c").string());
  ASSERT_EQ(scans.size(), 3u);
  EXPECT_EQ(scans[0].Name, "a-json");
  EXPECT_EQ(scans[0].Source, ScanTruthSource::AnnotationsJson);
  EXPECT_EQ(fs::path(scans[0].Volume).filename(), "dicom");
  EXPECT_EQ(scans[1].Source, ScanTruthSource::AnnotationsCsv);
  EXPECT_EQ(fs::path(scans[1].TruthFile).filename(), "annotations.csv");
  EXPECT_EQ(scans[2].Source, ScanTruthSource::TruthJson);
  // The truth of each, in LPS, checked against a scan when given one.
  const auto image = AnnotationScan();
  const auto lps = LoadScanTruth(scans[1], image);
  ASSERT_EQ(lps.Polyps.size(), 1u);
  EXPECT_EQ(lps.Polyps[0].Id, 5);
  EXPECT_DOUBLE_EQ(lps.Polyps[0].Centre[0], 24.0);
  EXPECT_TRUE(LoadScanTruth(scans[0], image).Polyps.empty());
  EXPECT_TRUE(LoadScanTruth(scans[2]).Polyps.empty());
  // What a model trained on them records.
  EXPECT_EQ(StudyScanProvenance(scans[1]).Write(false), R"({"name":"b-csv","annotations":"annotations.csv"})");
  EXPECT_EQ(StudyScanProvenance(scans[2]).Write(false), R"({"name":"c-truth","generator":"g","seed":7})");
  // Folders that are not one scan each.
  write(root / "c" / "d-both" / "volume.nrrd", "");
  write(root / "c" / "d-both" / "truth.json", "{}");
  write(root / "c" / "d-both" / "annotations.csv", "");
  EXPECT_ONE_LINE_WITH(Failure([&] { ListStudyCohort((root / "c").string()); }),
                       "d-both: holds both truth.json and annotations.csv: keep one truth file per scan");
  fs::remove_all(root / "c" / "d-both");
  write(root / "c" / "e-none" / "dicom" / "1.dcm", "");
  EXPECT_ONE_LINE_WITH(Failure([&] { ListStudyCohort((root / "c").string()); }),
                       "e-none: has dicom but no truth.json, annotations.csv or annotations.json");
  fs::remove_all(root / "c" / "e-none");
  write(root / "c" / "f-novolume" / "annotations.json", "{}");
  EXPECT_ONE_LINE_WITH(Failure([&] { ListStudyCohort((root / "c").string()); }),
                       "f-novolume: has annotations.json but no dicom/ folder or volume.nrrd");
  fs::create_directories(root / "empty");
  EXPECT_ONE_LINE_WITH(Failure([&] { ListStudyCohort((root / "empty").string()); }), "no scan folders");
  EXPECT_ONE_LINE_WITH(Failure([&] { ListStudyCohort((root / "nothere").string()); }), "no such cohort folder");
  EXPECT_ONE_LINE_WITH(Failure([&] { ReadAnnotations((root / "x.txt").string()); }), "not an annotations file");
  EXPECT_ONE_LINE_WITH(Failure([&] { ReadAnnotations((root / "missing.csv").string()); }), "cannot open");
  fs::remove_all(root);
}

TEST(CsvTable, RowsKeepTheirLineNumbers)
{
  const CsvTable t = ParseCsvTable("a,b\n\n1,2\n\n\n3,\n", "t.csv");
  ASSERT_EQ(t.Rows.size(), 2u);
  EXPECT_EQ(t.Lines[0], 3u);
  EXPECT_EQ(t.Lines[1], 6u);
  EXPECT_EQ(t.Rows[1][1], "");
}

TEST(StudyFroc, FlatPolypsLeftOutAreNeitherFoundNorFalse)
{
  // One scan, a sessile and a flat 8 mm polyp, a 4 mm polyp; candidates on each and one false positive.
  ScanTruth  truth;
  const auto polyp = [&](const char * shape, double x, double diameter) {
    TruthPolyp p;
    p.Id = static_cast<long>(truth.Polyps.size());
    p.Shape = shape;
    p.Centre = { { x, 0.0, 0.0 } };
    p.Diameter = diameter;
    truth.Polyps.push_back(p);
  };
  polyp("sessile", 0.0, 8.0);
  polyp("flat", 50.0, 8.0);
  polyp("sessile", 100.0, 4.0);
  const auto candidate = [](long polypIndex, double score) {
    StudyCandidate c;
    c.Polyp = polypIndex;
    c.Score = score;
    return c;
  };
  // Scores: flat 0.9, false 0.8, sessile 0.7, small 0.95.
  const std::vector<StudyCandidate> candidates{
    candidate(1, 0.9), candidate(-1, 0.8), candidate(0, 0.7), candidate(2, 0.95)
  };
  const std::vector<ScanTruth> truths{ truth };
  const auto                   all = StudyFroc(candidates, truths, 6.0);
  const auto                   notFlat = StudyFroc(candidates, truths, 6.0, true);
  // Both polyps >= 6 mm count: at 0 FP only the flat one (score 0.9) is found, 1/2.
  EXPECT_DOUBLE_EQ(SensitivityAt(all, 0.0).Sensitivity, 0.5);
  EXPECT_DOUBLE_EQ(SensitivityAt(all, 1.0).Sensitivity, 1.0);
  // Without flat ones only the sessile polyp counts; it is found only past the false positive.
  EXPECT_DOUBLE_EQ(SensitivityAt(notFlat, 0.0).Sensitivity, 0.0);
  EXPECT_DOUBLE_EQ(SensitivityAt(notFlat, 1.0).Sensitivity, 1.0);
  EXPECT_DOUBLE_EQ(SensitivityAt(notFlat, 1.0).FalsePositivesPerScan, 1.0);
  // The flat candidate is no false positive: at its threshold (0.9) nothing false is marked.
  for (const auto & p : notFlat)
  {
    if (p.Threshold >= 0.85)
    {
      EXPECT_DOUBLE_EQ(p.FalsePositivesPerScan, 0.0);
      EXPECT_DOUBLE_EQ(p.Sensitivity, 0.0);
    }
  }
}
