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
#include "itkPolypStudy.h"
#include "itkMacro.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

namespace itk {
namespace LinesOfCurvature {
inline namespace Study {

namespace {
std::array<double, 3>
Triple(const JsonValue & v, const std::string & context)
{
  const auto & a = v.AsArray(context);
  if (a.size() != 3)
  {
    itkGenericExceptionMacro(<< context << ": expected 3 numbers, found " << a.size());
  }
  std::array<double, 3> t{};
  for (unsigned int i = 0; i < 3; ++i)
  {
    t[i] = a[i].AsNumber(context);
  }
  return t;
}

/** Flat lesions are reported apart from the other polyps (truth shape "flat"). */
bool
IsFlat(const TruthPolyp & p)
{
  return p.Shape == "flat";
}
} // namespace

ScanTruth
ParseScanTruth(const JsonValue & json, const std::string & context)
{
  ScanTruth    truth;
  const auto & polyps = json.Get("polyps", context).AsArray(context + ": polyps");
  for (std::size_t i = 0; i < polyps.size(); ++i)
  {
    const std::string where = context + ": polyps[" + std::to_string(i) + "]";
    TruthPolyp        p;
    p.Id = long(i + 1);
    if (polyps[i].Has("id"))
    {
      // A whole number that a long holds: converting anything else is undefined (found by fuzzing).
      const double id = polyps[i].Get("id", where).AsNumber(where + ".id");
      if (!(std::abs(id) <= 1e15) || id != std::floor(id))
      {
        itkGenericExceptionMacro(<< where << ".id: must be a whole number (got " << id << ")");
      }
      p.Id = static_cast<long>(id);
    }
    p.Shape = polyps[i].Has("shape") ? polyps[i].Get("shape", where).AsString(where + ".shape") : std::string();
    p.Centre = Triple(polyps[i].Get("centre", where), where + ".centre");
    p.Diameter = polyps[i].Get("diameter", where).AsNumber(where + ".diameter");
    if (!(p.Diameter > 0.0) || !std::isfinite(p.Diameter))
    {
      itkGenericExceptionMacro(<< where << ".diameter: must be a positive number of mm");
    }
    truth.Polyps.push_back(p);
  }
  if (json.Has("conditions") && json.Get("conditions", context).IsObject() &&
      json.Get("conditions", context).Has("stratum"))
  {
    truth.Stratum = json.Get("conditions", context).Get("stratum", context).AsString(context + ": conditions.stratum");
  }
  if (json.Has("size") && json.Has("spacing") && json.Has("origin"))
  {
    truth.HasGrid = true;
    truth.Size = Triple(json.Get("size", context), context + ": size");
    truth.Spacing = Triple(json.Get("spacing", context), context + ": spacing");
    truth.Origin = Triple(json.Get("origin", context), context + ": origin");
  }
  return truth;
}

ScanTruth
ReadScanTruth(const std::string & fileName)
{
  return ParseScanTruth(ReadJsonFile(fileName), fileName);
}

void
CheckTruthMatchesScan(const ScanTruth & truth, const Image<float, 3> * image, const std::string & context)
{
  const auto region = image->GetLargestPossibleRegion();
  if (truth.HasGrid)
  {
    for (unsigned int a = 0; a < 3; ++a)
    {
      const bool sizeDiffers = std::abs(truth.Size[a] - static_cast<double>(region.GetSize(a))) > 0.5;
      const bool spacingDiffers = std::abs(truth.Spacing[a] - image->GetSpacing()[a]) > 1e-3 * truth.Spacing[a];
      const bool originDiffers = std::abs(truth.Origin[a] - image->GetOrigin()[a]) > 0.01;
      if (sizeDiffers || spacingDiffers || originDiffers)
      {
        itkGenericExceptionMacro(<< context << ": does not match the scan ("
                                 << (sizeDiffers      ? "size"
                                     : spacingDiffers ? "spacing"
                                                      : "origin")
                                 << " differs along axis " << a << ")");
      }
    }
  }
  for (const auto & p : truth.Polyps)
  {
    Image<float, 3>::PointType point;
    for (unsigned int a = 0; a < 3; ++a)
    {
      point[a] = p.Centre[a];
    }
    Image<float, 3>::IndexType index;
    if (!image->TransformPhysicalPointToIndex(point, index))
    {
      itkGenericExceptionMacro(<< context << ": polyp " << p.Id << " lies outside the scan");
    }
  }
}

long
MatchPolyp(const std::array<double, 3> & centre, const ScanTruth & truth)
{
  long   best = -1;
  double bestDistance = 0.0;
  for (std::size_t i = 0; i < truth.Polyps.size(); ++i)
  {
    const auto & p = truth.Polyps[i];
    const double d = std::sqrt((centre[0] - p.Centre[0]) * (centre[0] - p.Centre[0]) +
                               (centre[1] - p.Centre[1]) * (centre[1] - p.Centre[1]) +
                               (centre[2] - p.Centre[2]) * (centre[2] - p.Centre[2]));
    if (d <= p.Diameter && (best < 0 || d < bestDistance))
    {
      best = static_cast<long>(i);
      bestDistance = d;
    }
  }
  return best;
}

std::vector<FrocPoint>
StudyFroc(const std::vector<StudyCandidate> & candidates,
          const std::vector<ScanTruth> &      truths,
          double                              minimumDiameter,
          bool                                excludeFlat)
{
  // Re-index each scan's counted polyps 0..n-1; candidates on smaller (or left-out flat) polyps are ignored (-2).
  std::vector<std::vector<long>> index(truths.size());
  std::vector<std::size_t>       counted(truths.size(), 0);
  for (std::size_t s = 0; s < truths.size(); ++s)
  {
    for (const auto & p : truths[s].Polyps)
    {
      const bool counts = p.Diameter >= minimumDiameter && !(excludeFlat && IsFlat(p));
      index[s].push_back(counts ? static_cast<long>(counted[s]++) : -2);
    }
  }
  std::vector<ScoredCandidate> scored;
  for (const auto & c : candidates)
  {
    ScoredCandidate sc;
    sc.Scan = c.Scan;
    sc.Score = c.Score;
    sc.Polyp = c.Polyp < 0 ? -1 : index[c.Scan][c.Polyp];
    scored.push_back(sc);
  }
  return FrocCurve(scored, counted);
}

double
PaperRuleScore(const std::map<std::string, double> & features, double minimumRadius, double maximumRadius)
{
  const auto radius = features.find("mean_radius_mm");
  const auto winding = features.find("winding_angle");
  if (radius == features.end() || winding == features.end())
  {
    return 0.0;
  }
  return radius->second >= minimumRadius && radius->second <= maximumRadius ? winding->second : 0.0;
}

StratumReport
ComputeStratum(const std::vector<StudyCandidate> & candidates,
               const std::vector<ScanTruth> &      truths,
               const std::vector<bool> &           failed,
               const std::string &                 stratum,
               const std::string &                 name,
               bool                                paper)
{
  StratumReport r;
  r.Name = name;
  // The stratum's scans, re-indexed 0..n-1.
  std::vector<long>           index(truths.size(), -1);
  std::vector<ScanTruth>      subset;
  std::vector<StudyCandidate> chosen;
  for (std::size_t s = 0; s < truths.size(); ++s)
  {
    if (stratum.empty() || truths[s].Stratum == stratum)
    {
      index[s] = static_cast<long>(subset.size());
      subset.push_back(truths[s]);
      r.FailedScans += s < failed.size() && failed[s] ? 1 : 0;
    }
  }
  for (const auto & c : candidates)
  {
    if (c.Scan < index.size() && index[c.Scan] >= 0)
    {
      StudyCandidate copy = c;
      copy.Scan = static_cast<std::size_t>(index[c.Scan]);
      if (paper)
      {
        copy.Score = PaperRuleScore(c.Features);
      }
      chosen.push_back(copy);
    }
  }
  r.Scans = subset.size();
  std::set<std::pair<std::size_t, long>> detected;
  for (const auto & c : chosen)
  {
    if (c.Polyp >= 0 && subset[c.Scan].Polyps[c.Polyp].Diameter >= 6.0)
    {
      detected.insert({ c.Scan, c.Polyp });
    }
  }
  for (const auto & t : subset)
  {
    for (const auto & p : t.Polyps)
    {
      r.Polyps6 += p.Diameter >= 6.0 ? 1 : 0;
      r.FlatPolyps6 += p.Diameter >= 6.0 && IsFlat(p) ? 1 : 0;
    }
  }
  r.PreDetection6 = r.Polyps6 == 0 ? 0.0 : static_cast<double>(detected.size()) / r.Polyps6;
  const auto froc = StudyFroc(chosen, subset, 6.0);
  const auto nonFlat = StudyFroc(chosen, subset, 6.0, true);
  for (unsigned int k = 0; k < 4; ++k)
  {
    r.At[k] = SensitivityAt(froc, k + 1.0);
    r.NonFlatAt[k] = SensitivityAt(nonFlat, k + 1.0);
  }
  // Flat polyps found at the threshold of the <= 3 FP/scan point.
  std::set<std::pair<std::size_t, long>> flatFound;
  for (const auto & c : chosen)
  {
    if (c.Polyp >= 0 && c.Score >= r.At[2].Threshold && subset[c.Scan].Polyps[c.Polyp].Diameter >= 6.0 &&
        IsFlat(subset[c.Scan].Polyps[c.Polyp]))
    {
      flatFound.insert({ c.Scan, c.Polyp });
    }
  }
  r.FlatSensitivity3 = r.FlatPolyps6 == 0 ? 0.0 : static_cast<double>(flatFound.size()) / r.FlatPolyps6;
  return r;
}

std::vector<ModelOperatingPoint>
CalibrateOperatingPoints(const std::vector<FrocPoint> & froc)
{
  std::vector<ModelOperatingPoint> points;
  for (unsigned int k = 1; k <= 40; ++k)
  {
    const FrocPoint p = SensitivityAt(froc, 0.25 * k);
    if (!std::isfinite(p.Threshold))
    {
      continue;
    }
    if (!points.empty() && points.back().Threshold == p.Threshold)
    {
      continue;
    }
    points.push_back({ p.FalsePositivesPerScan, p.Threshold, p.Sensitivity });
  }
  return points;
}

namespace {
/** The winding-angle figures of one set of features (the candidates' own, or their comparison features). */
TerminationWindingReport
WindingFigures(const std::vector<StudyCandidate> & candidates, const std::string & rule, bool comparison)
{
  TerminationWindingReport t;
  t.Rule = rule;
  std::vector<double> yes, no;
  for (const auto & c : candidates)
  {
    const auto & f = comparison ? c.ComparisonFeatures : c.Features;
    const auto   w = f.find("winding_angle");
    if (w == f.end())
    {
      continue;
    }
    (c.Polyp >= 0 ? yes : no).push_back(w->second);
    const auto loops = f.find("selected_loops");
    const auto gap = f.find("loop_gap_mm");
    if (loops != f.end())
    {
      t.SelectedLoops += loops->second;
    }
    if (gap != f.end())
    {
      t.LargestLoopGap = std::max(t.LargestLoopGap, gap->second);
    }
  }
  t.True = ComputeMedianIQR(yes);
  t.False = ComputeMedianIQR(no);
  if (!yes.empty() && !no.empty())
  {
    t.Wilcoxon = WilcoxonRankSum(yes, no);
    t.Auc = RocAuc(yes, no);
  }
  return t;
}
} // namespace

StudyReport
ComputeStudy(const std::vector<StudyCandidate> & candidates,
             const std::vector<ScanTruth> &      truths,
             const std::string &                 rule,
             const std::string &                 comparisonRule,
             const std::vector<bool> &           failed)
{
  StudyReport r;
  r.Scans = truths.size();
  r.Candidates = candidates.size();
  for (const auto & t : truths)
  {
    for (const auto & p : t.Polyps)
    {
      ++r.Polyps;
      r.Polyps6 += p.Diameter >= 6.0 ? 1 : 0;
      r.Polyps10 += p.Diameter >= 10.0 ? 1 : 0;
    }
  }
  std::vector<double>                        windingTrue, windingFalse, scoreTrue, scoreFalse;
  std::map<std::string, std::vector<double>> featureTrue, featureFalse;
  std::set<std::pair<std::size_t, long>>     detected6;
  for (const auto & c : candidates)
  {
    if (c.Scan >= truths.size())
    {
      itkGenericExceptionMacro(<< "study: candidate of scan " << c.Scan << " beyond the " << truths.size() << " scans");
    }
    const bool positive = c.Polyp >= 0;
    r.TruePositives += positive ? 1 : 0;
    const auto w = c.Features.find("winding_angle");
    if (w != c.Features.end())
    {
      (positive ? windingTrue : windingFalse).push_back(w->second);
    }
    (positive ? scoreTrue : scoreFalse).push_back(c.Score);
    for (const auto & f : c.Features)
    {
      (positive ? featureTrue : featureFalse)[f.first].push_back(f.second);
    }
    if (positive && truths[c.Scan].Polyps[c.Polyp].Diameter >= 6.0)
    {
      detected6.insert({ c.Scan, c.Polyp });
    }
  }
  r.WindingTrue = ComputeMedianIQR(windingTrue);
  r.WindingFalse = ComputeMedianIQR(windingFalse);
  if (!windingTrue.empty() && !windingFalse.empty())
  {
    r.Wilcoxon = WilcoxonRankSum(windingTrue, windingFalse);
    r.ScoreAuc = RocAuc(scoreTrue, scoreFalse);
    for (const auto & f : featureTrue)
    {
      const auto negatives = featureFalse.find(f.first);
      if (negatives != featureFalse.end() && !negatives->second.empty())
      {
        r.FeatureAuc[f.first] = RocAuc(f.second, negatives->second);
      }
    }
  }
  r.PreDetectionSensitivity6 = r.Polyps6 == 0 ? 0.0 : static_cast<double>(detected6.size()) / r.Polyps6;
  r.Froc6 = StudyFroc(candidates, truths, 6.0);
  r.Froc10 = StudyFroc(candidates, truths, 10.0);
  r.At3PerScan6 = SensitivityAt(r.Froc6, 3.0);
  r.At3PerScan10 = SensitivityAt(r.Froc10, 3.0);
  r.Terminations.push_back(WindingFigures(candidates, rule, false));
  const bool compared = !comparisonRule.empty() && !candidates.empty() &&
                        std::all_of(candidates.begin(), candidates.end(), [](const StudyCandidate & c) {
                          return !c.ComparisonFeatures.empty();
                        });
  if (compared)
  {
    r.Terminations.push_back(WindingFigures(candidates, comparisonRule, true));
  }
  {
    std::vector<StudyCandidate> paper = candidates;
    for (auto & c : paper)
    {
      c.Score = PaperRuleScore(c.Features);
    }
    r.PaperFroc6 = StudyFroc(paper, truths, 6.0);
  }
  std::set<std::string> strata;
  for (const auto & t : truths)
  {
    if (!t.Stratum.empty())
    {
      strata.insert(t.Stratum);
    }
  }
  for (const auto & name : strata)
  {
    r.Strata.push_back(ComputeStratum(candidates, truths, failed, name, name, false));
    r.PaperStrata.push_back(ComputeStratum(candidates, truths, failed, name, name, true));
  }
  r.Strata.push_back(ComputeStratum(candidates, truths, failed, "", "all", false));
  r.PaperStrata.push_back(ComputeStratum(candidates, truths, failed, "", "all", true));
  return r;
}

namespace {
JsonValue
Num(double v)
{
  return JsonValue::MakeNumber(v);
}
JsonValue
Stats(const MedianIQR & m)
{
  JsonValue j = JsonValue::MakeObject();
  j.Set("n", Num(static_cast<double>(m.Count)));
  j.Set("median", Num(m.Median));
  j.Set("q1", Num(m.Q1));
  j.Set("q3", Num(m.Q3));
  return j;
}
JsonValue
Curve(const std::vector<FrocPoint> & curve)
{
  JsonValue a = JsonValue::MakeArray();
  for (const auto & p : curve)
  {
    if (!std::isfinite(p.Threshold))
    {
      continue;
    }
    JsonValue q = JsonValue::MakeObject();
    q.Set("threshold", Num(p.Threshold));
    q.Set("false_positives_per_scan", Num(p.FalsePositivesPerScan));
    q.Set("sensitivity", Num(p.Sensitivity));
    a.Append(q);
  }
  return a;
}
} // namespace

JsonValue
StudyReportJson(const StudyReport & r)
{
  JsonValue j = JsonValue::MakeObject();
  j.Set("scans", Num(static_cast<double>(r.Scans)));
  j.Set("candidates", Num(static_cast<double>(r.Candidates)));
  j.Set("true_positive_candidates", Num(static_cast<double>(r.TruePositives)));
  j.Set("polyps", Num(static_cast<double>(r.Polyps)));
  j.Set("polyps_6mm", Num(static_cast<double>(r.Polyps6)));
  j.Set("polyps_10mm", Num(static_cast<double>(r.Polyps10)));
  j.Set("pre_detection_sensitivity_6mm", Num(r.PreDetectionSensitivity6));
  j.Set("winding_true", Stats(r.WindingTrue));
  j.Set("winding_false", Stats(r.WindingFalse));
  JsonValue w = JsonValue::MakeObject();
  w.Set("U", Num(r.Wilcoxon.U));
  w.Set("z", Num(r.Wilcoxon.Z));
  w.Set("p", Num(r.Wilcoxon.PValue));
  w.Set("exact", JsonValue::MakeBoolean(r.Wilcoxon.Exact));
  j.Set("wilcoxon", w);
  JsonValue auc = JsonValue::MakeObject();
  for (const auto & f : r.FeatureAuc)
  {
    auc.Set(f.first, Num(f.second));
  }
  j.Set("feature_auc", auc);
  j.Set("score_auc", Num(r.ScoreAuc));
  JsonValue at3 = JsonValue::MakeObject();
  at3.Set("sensitivity_6mm", Num(r.At3PerScan6.Sensitivity));
  at3.Set("false_positives_per_scan_6mm", Num(r.At3PerScan6.FalsePositivesPerScan));
  at3.Set("sensitivity_10mm", Num(r.At3PerScan10.Sensitivity));
  at3.Set("false_positives_per_scan_10mm", Num(r.At3PerScan10.FalsePositivesPerScan));
  j.Set("at_3_false_positives_per_scan", at3);
  j.Set("froc_6mm", Curve(r.Froc6));
  j.Set("froc_10mm", Curve(r.Froc10));
  JsonValue rules = JsonValue::MakeArray();
  for (const auto & t : r.Terminations)
  {
    JsonValue q = JsonValue::MakeObject();
    q.Set("termination", JsonValue::MakeString(t.Rule));
    q.Set("winding_true", Stats(t.True));
    q.Set("winding_false", Stats(t.False));
    q.Set("wilcoxon_p", Num(t.Wilcoxon.PValue));
    q.Set("winding_auc", Num(t.Auc));
    q.Set("selected_lines_summed_as_loops", Num(t.SelectedLoops));
    q.Set("largest_gap_summed_as_loop_mm", Num(t.LargestLoopGap));
    rules.Append(q);
  }
  j.Set("termination_rules", rules);
  j.Set("paper_rule_froc_6mm", Curve(r.PaperFroc6));
  auto strata = [&](const std::vector<StratumReport> & list) {
    JsonValue a = JsonValue::MakeArray();
    for (const auto & t : list)
    {
      JsonValue q = JsonValue::MakeObject();
      q.Set("stratum", JsonValue::MakeString(t.Name));
      q.Set("scans", Num(static_cast<double>(t.Scans)));
      q.Set("failed_scans", Num(static_cast<double>(t.FailedScans)));
      q.Set("polyps_6mm", Num(static_cast<double>(t.Polyps6)));
      q.Set("pre_detection_sensitivity_6mm", Num(t.PreDetection6));
      const auto points = [&](const FrocPoint(&at)[4]) {
        JsonValue froc = JsonValue::MakeArray();
        for (const auto & p : at)
        {
          JsonValue point = JsonValue::MakeObject();
          point.Set("sensitivity", Num(p.Sensitivity));
          point.Set("false_positives_per_scan", Num(p.FalsePositivesPerScan));
          point.Set("threshold", Num(std::isfinite(p.Threshold) ? p.Threshold : 0.0));
          froc.Append(point);
        }
        return froc;
      };
      q.Set("froc_6mm_at_1_2_3_4", points(t.At));
      q.Set("flat_polyps_6mm", Num(static_cast<double>(t.FlatPolyps6)));
      q.Set("flat_sensitivity_at_3", Num(t.FlatSensitivity3));
      q.Set("non_flat_froc_6mm_at_1_2_3_4", points(t.NonFlatAt));
      a.Append(q);
    }
    return a;
  };
  j.Set("strata", strata(r.Strata));
  j.Set("paper_rule_strata", strata(r.PaperStrata));
  JsonValue failures = JsonValue::MakeArray();
  for (const auto & f : r.FailedScans)
  {
    JsonValue q = JsonValue::MakeObject();
    q.Set("scan", JsonValue::MakeString(f.first));
    q.Set("reason", JsonValue::MakeString(f.second));
    failures.Append(q);
  }
  j.Set("failed_scans", failures);
  JsonValue paper = JsonValue::MakeObject();
  paper.Set("scans", Num(5));
  paper.Set("candidates", Num(331));
  paper.Set("true_positive_candidates", Num(50));
  paper.Set("winding_true", Stats({ 7.817, 6.770, 9.288, 50 }));
  paper.Set("winding_false", Stats({ 2.954, 1.995, 3.749, 281 }));
  paper.Set("wilcoxon_p", JsonValue::MakeString("< 0.001"));
  j.Set("paper", paper);
  return j;
}

std::string
StudyReportTable(const StudyReport & r)
{
  char               line[512];
  std::ostringstream out;
  out << "                                   this cohort                 paper (Zhao et al. 2006, 6.1)\n";
  std::snprintf(line,
                sizeof(line),
                "scans / candidates / true        %4zu / %4zu / %4zu          5 / 331 / 50\n",
                r.Scans,
                r.Candidates,
                r.TruePositives);
  out << line;
  std::snprintf(line,
                sizeof(line),
                "winding angle, true positives    %.3f (%.3f-%.3f)       7.817 (6.770-9.288)\n",
                r.WindingTrue.Median,
                r.WindingTrue.Q1,
                r.WindingTrue.Q3);
  out << line;
  std::snprintf(line,
                sizeof(line),
                "winding angle, false positives   %.3f (%.3f-%.3f)       2.954 (1.995-3.749)\n",
                r.WindingFalse.Median,
                r.WindingFalse.Q1,
                r.WindingFalse.Q3);
  out << line;
  std::snprintf(line,
                sizeof(line),
                "Wilcoxon rank-sum p (%s)     %-10.3g                 < 0.001\n",
                r.Wilcoxon.Exact ? "exact " : "normal",
                r.Wilcoxon.PValue);
  out << line;
  std::snprintf(line,
                sizeof(line),
                "pre-detection sensitivity >= 6 mm  %.1f %% of %zu polyps\n",
                100.0 * r.PreDetectionSensitivity6,
                r.Polyps6);
  out << line;
  std::snprintf(line,
                sizeof(line),
                "sensitivity >= 6 mm at <= 3 FP/scan   %.1f %% (%.2f FP/scan)\n",
                100.0 * r.At3PerScan6.Sensitivity,
                r.At3PerScan6.FalsePositivesPerScan);
  out << line;
  std::snprintf(line,
                sizeof(line),
                "sensitivity >= 10 mm at <= 3 FP/scan  %.1f %% of %zu polyps (%.2f FP/scan)\n",
                100.0 * r.At3PerScan10.Sensitivity,
                r.Polyps10,
                r.At3PerScan10.FalsePositivesPerScan);
  out << line;
  for (const auto & t : r.Terminations)
  {
    std::snprintf(line,
                  sizeof(line),
                  "%-8s termination: winding TP %.3f (%.3f-%.3f), FP %.3f (%.3f-%.3f), p %.3g, AUC %.3f; "
                  "%.0f selected lines summed as loops, largest gap %.3f mm\n",
                  t.Rule.c_str(),
                  t.True.Median,
                  t.True.Q1,
                  t.True.Q3,
                  t.False.Median,
                  t.False.Q1,
                  t.False.Q3,
                  t.Wilcoxon.PValue,
                  t.Auc,
                  t.SelectedLoops,
                  t.LargestLoopGap);
    out << line;
  }
  for (const auto & f : r.FailedScans)
  {
    std::snprintf(line, sizeof(line), "failed scan %s: %s\n", f.first.c_str(), f.second.c_str());
    out << line;
  }
  if (r.Strata.size() > 1 || (!r.Strata.empty() && r.Strata.front().Name != "all"))
  {
    out
      << "by stratum (polyps >= 6 mm): scans, polyps, pre-detection, sensitivity at <= 1 / 2 / 3 / 4 FP/scan, flat at 3"
         "; the paper's two-feature rule at <= 3; polyps other than flat ones at <= 1 / 2 / 3 / 4\n";
    double worst = 2.0;
    double worstNonFlat = 2.0;
    for (std::size_t i = 0; i < r.Strata.size(); ++i)
    {
      const auto & t = r.Strata[i];
      std::snprintf(
        line,
        sizeof(line),
        "  %-14s %3zu %4zu  %5.1f %%  %5.1f / %5.1f / %5.1f / %5.1f %%  flat %5.1f %% of %zu  paper %5.1f %%"
        "  not flat %5.1f / %5.1f / %5.1f / %5.1f %%%s\n",
        t.Name.c_str(),
        t.Scans,
        t.Polyps6,
        100.0 * t.PreDetection6,
        100.0 * t.At[0].Sensitivity,
        100.0 * t.At[1].Sensitivity,
        100.0 * t.At[2].Sensitivity,
        100.0 * t.At[3].Sensitivity,
        100.0 * t.FlatSensitivity3,
        t.FlatPolyps6,
        100.0 * r.PaperStrata[i].At[2].Sensitivity,
        100.0 * t.NonFlatAt[0].Sensitivity,
        100.0 * t.NonFlatAt[1].Sensitivity,
        100.0 * t.NonFlatAt[2].Sensitivity,
        100.0 * t.NonFlatAt[3].Sensitivity,
        t.FailedScans > 0 ? (" (" + std::to_string(t.FailedScans) + " failed)").c_str() : "");
      out << line;
      if (t.Name != "all")
      {
        worst = std::min(worst, t.At[2].Sensitivity);
        worstNonFlat = std::min(worstNonFlat, t.NonFlatAt[2].Sensitivity);
      }
    }
    if (worst <= 1.0)
    {
      std::snprintf(line,
                    sizeof(line),
                    "worst stratum: %.1f %% at <= 3 FP/scan (polyps other than flat ones: %.1f %%)\n",
                    100.0 * worst,
                    100.0 * worstNonFlat);
      out << line;
    }
  }
  std::snprintf(line, sizeof(line), "score ROC AUC (candidates)            %.3f\n", r.ScoreAuc);
  out << line;
  for (const auto & f : r.FeatureAuc)
  {
    std::snprintf(line, sizeof(line), "  AUC %-28s  %.3f\n", f.first.c_str(), f.second);
    out << line;
  }
  return out.str();
}

} // end namespace Study
} // end namespace LinesOfCurvature
} // end namespace itk
