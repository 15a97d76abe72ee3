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
#include "RenderReport.h"
#include "RenderPatch.h"
#include "itkCohortStatistics.h"
#include "itkCsvTable.h"

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkFloatArray.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace polypcad {

namespace {
using namespace itk::LinesOfCurvature;
namespace fs = std::filesystem;

std::string
Format(const char * format, double value)
{
  char text[64];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

/** One series of a chart: points (x, y), drawn as a line or as markers. */
struct Series
{
  std::string         Name;
  std::vector<double> X, Y;
  bool                Line{ true };
  unsigned char       Colour[3]{ 0, 0, 0 };
  int                 Marker{ vtkPlotPoints::CIRCLE };
  float               Width{ 2.0f };
};

void
PlotPNG(const std::string &         fileName,
        const std::string &         title,
        const std::string &         xTitle,
        const std::string &         yTitle,
        const std::vector<Series> & series,
        const std::array<double, 4> range, // x0, x1, y0, y1
        int                         width,
        int                         height,
        bool                        legendTopLeft = false)
{
  EnsureRenderingDisplay();
  vtkNew<vtkContextView> view;
  view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
  view->GetRenderWindow()->SetOffScreenRendering(1);
  view->GetRenderWindow()->SetMultiSamples(0);
  view->GetRenderWindow()->SetSize(width, height);
  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  chart->SetTitle(title);
  chart->GetTitleProperties()->SetFontSize(16);
  chart->GetAxis(vtkAxis::BOTTOM)->SetTitle(xTitle);
  chart->GetAxis(vtkAxis::LEFT)->SetTitle(yTitle);
  chart->GetAxis(vtkAxis::BOTTOM)->SetBehavior(vtkAxis::FIXED);
  chart->GetAxis(vtkAxis::LEFT)->SetBehavior(vtkAxis::FIXED);
  chart->GetAxis(vtkAxis::BOTTOM)->SetRange(range[0], range[1]);
  chart->GetAxis(vtkAxis::LEFT)->SetRange(range[2], range[3]);
  chart->SetShowLegend(true);
  chart->GetLegend()->SetHorizontalAlignment(legendTopLeft ? vtkChartLegend::LEFT : vtkChartLegend::RIGHT);
  chart->GetLegend()->SetVerticalAlignment(legendTopLeft ? vtkChartLegend::TOP : vtkChartLegend::BOTTOM);
  std::vector<vtkSmartPointer<vtkTable>> tables;
  for (const auto & s : series)
  {
    if (s.X.empty())
    {
      continue;
    }
    auto                  table = vtkSmartPointer<vtkTable>::New();
    vtkNew<vtkFloatArray> x, y;
    x->SetName((s.Name + " x").c_str());
    y->SetName(s.Name.c_str());
    table->AddColumn(x);
    table->AddColumn(y);
    table->SetNumberOfRows(static_cast<vtkIdType>(s.X.size()));
    for (std::size_t i = 0; i < s.X.size(); ++i)
    {
      table->SetValue(static_cast<vtkIdType>(i), 0, s.X[i]);
      table->SetValue(static_cast<vtkIdType>(i), 1, s.Y[i]);
    }
    tables.push_back(table);
    vtkPlot * plot = chart->AddPlot(s.Line ? vtkChart::LINE : vtkChart::POINTS);
    plot->SetInputData(table, 0, 1);
    plot->SetColor(s.Colour[0], s.Colour[1], s.Colour[2], 255);
    plot->SetWidth(s.Width);
    if (!s.Line)
    {
      vtkPlotPoints::SafeDownCast(plot)->SetMarkerStyle(s.Marker);
      vtkPlotPoints::SafeDownCast(plot)->SetMarkerSize(s.Width);
    }
  }
  view->GetRenderWindow()->Render();
  WriteRenderWindowPNG(view->GetRenderWindow(), fileName);
}

std::string
Html(const std::string & text)
{
  std::string out;
  for (char c : text)
  {
    out += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : c == '"' ? "&quot;" : std::string(1, c);
  }
  return out;
}

std::string
FileSafe(const std::string & name)
{
  std::string out = name;
  for (char & c : out)
  {
    c = std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
  }
  return out;
}
} // namespace

void
AddRenderOption(CommandLine & cli)
{
  cli.AddOption("render",
                "none|marks|all",
                "PNG rendering and iso-surface .vtp of the patch of every CAD mark, of every candidate, or none",
                "marks");
}

std::string
ReadRenderOption(const CommandLine & cli)
{
  return cli.GetChoice("render", { "none", "marks", "all" });
}

void
RenderDetectCandidates(AtomicOutputFolder &       folder,
                       const PolypCadResult &     result,
                       const CTImageType *        image,
                       const PolypCadParameters & parameters,
                       bool                       allCandidates)
{
  for (const auto & c : result.Candidates)
  {
    if (!c.Mark && !allCandidates)
    {
      continue;
    }
    PatchView view;
    view.Center = c.Candidate.Center;
    view.Radius = parameters.TracerDefaults ? 16.0 : parameters.Tracer.PatchRadius;
    view.IsoValue = parameters.IsoValue;
    try
    {
      view.Normal = PatchViewNormal(image, view.Center, parameters.Sigma, parameters.IsoValue);
    }
    catch (const std::exception &)
    {
      // No surface within reach of the centre (e.g. a candidate under tagged fluid): look along the mean
      // normal of the candidate's streamlines; a candidate without any is not drawn.
      std::array<double, 3> sum{ { 0.0, 0.0, 0.0 } };
      for (const auto & line : c.Streamlines)
      {
        for (const auto & p : line.Points)
        {
          for (unsigned int a = 0; a < 3; ++a)
          {
            sum[a] += p.Normal[a];
          }
        }
      }
      if (!(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2] > 0.0))
      {
        continue;
      }
      view.Normal = sum;
    }
    view.Streamlines = c.Streamlines;
    view.Selected = c.Features.Selected;
    view.ShowSelectedLegend = true;
    char caption[200];
    std::snprintf(caption,
                  sizeof(caption),
                  "candidate %u%s: score %.2f, winding %.2f rad, mean radius %.1f mm",
                  c.Candidate.Id,
                  c.Mark ? " (CAD mark)" : "",
                  c.Score,
                  c.Features.MaximumWindingAngle,
                  c.Features.MeanRadius);
    view.Caption = caption;
    const std::string name = "candidate-" + std::to_string(c.Candidate.Id);
    RenderPatchPNG(image, view, 640, 480, folder.File(name + ".png"));
    WritePatchSurfaceVTP(image, view, folder.File(name + "-surface.vtp"));
  }
}

std::vector<StudyImage>
CollectStudyImages(const std::string & detectFolder,
                   const std::string & copyTo,
                   const std::string & relative,
                   const std::string & scan,
                   const ScanTruth &   truth)
{
  std::vector<StudyImage> images;
  const std::string       csv = detectFolder + "/candidates.csv";
  if (!fs::exists(csv))
  {
    return images;
  }
  const CsvTable    table = ReadCsvTable(csv);
  const std::size_t id = table.Column("id", csv), x = table.Column("x", csv), y = table.Column("y", csv),
                    z = table.Column("z", csv), score = table.Column("score", csv);
  for (std::size_t r = 0; r < table.Rows.size(); ++r)
  {
    const auto &      row = table.Rows[r];
    const std::string where = csv + ": row " + std::to_string(r + 2);
    const std::string name = "candidate-" + row[id] + ".png";
    if (!fs::exists(detectFolder + "/" + name))
    {
      continue;
    }
    if (!copyTo.empty())
    {
      fs::create_directories(copyTo);
      fs::copy_file(detectFolder + "/" + name, copyTo + "/" + name, fs::copy_options::overwrite_existing);
    }
    StudyImage image;
    image.Path = relative + "/" + name;
    image.Scan = scan;
    image.Candidate = static_cast<long>(ParseCsvNumber(row[id], where));
    image.Score = ParseCsvNumber(row[score], where);
    image.Polyp = MatchPolyp(
      { { ParseCsvNumber(row[x], where), ParseCsvNumber(row[y], where), ParseCsvNumber(row[z], where) } }, truth);
    if (image.Polyp >= 0)
    {
      image.Shape = truth.Polyps[static_cast<std::size_t>(image.Polyp)].Shape;
      image.Diameter = truth.Polyps[static_cast<std::size_t>(image.Polyp)].Diameter;
    }
    images.push_back(image);
  }
  return images;
}

namespace {
double
FeatureOf(const StudyCandidate & c, const std::string & name)
{
  const auto f = c.Features.find(name);
  return f == c.Features.end() ? 0.0 : f->second;
}

// The logistic model's decision boundary in this plane: the other features at their cohort medians, the
// linear predictor equal to logit(threshold), solved for the mean radius along the winding axis (a model with
// boosted trees has no straight boundary: none is drawn).
Series
LogisticBoundary(const StudyFigures & figures, double maxWinding, double maxRadius)
{
  const auto & candidates = figures.Candidates;
  Series       logistic;
  if (figures.Model != nullptr && figures.Model->Trees.empty() && !candidates.empty())
  {
    const auto & m = *figures.Model;
    double       constant = m.Bias - std::log(figures.ProbabilityThreshold / (1.0 - figures.ProbabilityThreshold));
    double       slopeW = 0.0, slopeR = 0.0;
    for (std::size_t i = 0; i < m.Features.size(); ++i)
    {
      const double weight = m.Weights[i] / m.Scale[i];
      if (m.Features[i] == "winding_angle")
      {
        slopeW = weight;
        constant -= weight * m.Mean[i];
      }
      else if (m.Features[i] == "mean_radius_mm")
      {
        slopeR = weight;
        constant -= weight * m.Mean[i];
      }
      else
      {
        std::vector<double> values;
        for (const auto & c : candidates)
        {
          values.push_back(FeatureOf(c, m.Features[i]));
        }
        constant += weight * (ComputeMedianIQR(values).Median - m.Mean[i]);
      }
    }
    // constant + slopeW w + slopeR r = 0
    if (std::abs(slopeR) > 1e-12)
    {
      for (int k = 0; k <= 200; ++k)
      {
        const double w = maxWinding * k / 200.0, r = -(constant + slopeW * w) / slopeR;
        if (r >= 0.0 && r <= maxRadius)
        {
          logistic.X.push_back(w);
          logistic.Y.push_back(r);
        }
      }
    }
    else if (std::abs(slopeW) > 1e-12)
    {
      const double w = -constant / slopeW;
      if (w >= 0.0 && w <= maxWinding)
      {
        logistic.X = { w, w };
        logistic.Y = { 0.0, maxRadius };
      }
    }
    logistic.Name =
      "logistic model, p = " + Format("%.2g", figures.ProbabilityThreshold) + " (other features at their medians)";
    logistic.Colour[0] = 20;
    logistic.Colour[1] = 150;
    logistic.Colour[2] = 60;
  }
  return logistic;
}

// Fig. 11: mean radius against winding angle, true vs false positives, the two-feature rule (scatter.png).
void
WriteScatterFigure(const std::string & folder, const StudyFigures & figures)
{
  const auto & candidates = figures.Candidates;
  Series       truePositives, falsePositives, boundary;
  truePositives.Name = "true positives (polyps)";
  truePositives.Line = false;
  truePositives.Colour[0] = 220;
  truePositives.Colour[1] = 30;
  truePositives.Colour[2] = 30;
  truePositives.Width = 7.0f;
  falsePositives.Name = "false positives";
  falsePositives.Line = false;
  falsePositives.Colour[0] = 40;
  falsePositives.Colour[1] = 90;
  falsePositives.Colour[2] = 200;
  falsePositives.Marker = vtkPlotPoints::CROSS;
  falsePositives.Width = 7.0f;
  double maxWinding = figures.WindingThreshold * 1.5, maxRadius = figures.MaximumMeanRadius * 1.2;
  for (const auto & c : candidates)
  {
    const double w = FeatureOf(c, "winding_angle"), r = FeatureOf(c, "mean_radius_mm");
    Series &     s = c.Polyp >= 0 ? truePositives : falsePositives;
    s.X.push_back(w);
    s.Y.push_back(r);
    maxWinding = std::max(maxWinding, w);
    maxRadius = std::max(maxRadius, r);
  }
  maxWinding *= 1.05;
  maxRadius *= 1.05;
  boundary.Name = "two-feature rule: winding >= " + Format("%.3g", figures.WindingThreshold) + " rad, radius " +
                  Format("%.3g", figures.MinimumMeanRadius) + "-" + Format("%.3g", figures.MaximumMeanRadius) + " mm";
  boundary.X = { maxWinding, figures.WindingThreshold, figures.WindingThreshold, maxWinding };
  boundary.Y = {
    figures.MinimumMeanRadius, figures.MinimumMeanRadius, figures.MaximumMeanRadius, figures.MaximumMeanRadius
  };
  const Series logistic = LogisticBoundary(figures, maxWinding, maxRadius);
  PlotPNG(folder + "/scatter.png",
          "Mean radius vs winding angle of the selected streamline (paper Fig. 11)",
          "winding angle (rad)",
          "mean radius (mm)",
          { falsePositives, truePositives, boundary, logistic },
          { { 0.0, maxWinding, 0.0, maxRadius } },
          800,
          600,
          true);
}

// FROC curves for polyps >= 6 mm and >= 10 mm (froc.png).
void
WriteFrocFigure(const std::string & folder, const StudyFigures & figures)
{
  auto froc = [](const std::vector<FrocPoint> & curve,
                 const std::string &            name,
                 unsigned char                  r,
                 unsigned char                  g,
                 unsigned char                  b) {
    Series s;
    s.Name = name;
    s.Colour[0] = r;
    s.Colour[1] = g;
    s.Colour[2] = b;
    for (const auto & p : curve)
    {
      s.X.push_back(p.FalsePositivesPerScan);
      s.Y.push_back(p.Sensitivity);
    }
    return s;
  };
  const Series froc6 = froc(figures.Report.Froc6, "polyps >= 6 mm", 220, 30, 30);
  const Series froc10 = froc(figures.Report.Froc10, "polyps >= 10 mm", 40, 90, 200);
  double       maxFp = 1.0;
  for (const auto & s : { froc6, froc10 })
  {
    for (double v : s.X)
    {
      maxFp = std::max(maxFp, v);
    }
  }
  PlotPNG(folder + "/froc.png",
          "FROC: by-polyp sensitivity vs false positives per scan",
          "false positives per scan",
          "sensitivity",
          { froc6, froc10 },
          { { 0.0, maxFp * 1.02, 0.0, 1.02 } },
          800,
          600);
}

// ROC per feature and for the score (roc-NAME.png); returns the names and files drawn.
std::vector<std::pair<std::string, std::string>>
WriteRocFigures(const std::string & folder, const StudyFigures & figures)
{
  const auto &                                     candidates = figures.Candidates;
  std::vector<std::pair<std::string, std::string>> rocs; // name, file
  std::vector<std::string>                         names = CandidateFeatureNames();
  names.insert(names.begin(), "score");
  for (const auto & name : names)
  {
    std::vector<double> positives, negatives;
    for (const auto & c : candidates)
    {
      (c.Polyp >= 0 ? positives : negatives).push_back(name == "score" ? c.Score : FeatureOf(c, name));
    }
    if (positives.empty() || negatives.empty())
    {
      continue;
    }
    Series s;
    s.Name = name;
    s.Colour[0] = 220;
    s.Colour[1] = 30;
    s.Colour[2] = 30;
    for (const auto & p : RocCurve(positives, negatives))
    {
      s.X.push_back(p.FalsePositiveRate);
      s.Y.push_back(p.TruePositiveRate);
    }
    Series chance;
    chance.Name = "chance";
    chance.X = { 0.0, 1.0 };
    chance.Y = { 0.0, 1.0 };
    chance.Colour[0] = chance.Colour[1] = chance.Colour[2] = 150;
    chance.Width = 1.0f;
    const std::string file = "roc-" + FileSafe(name) + ".png";
    PlotPNG(folder + "/" + file,
            name + ": ROC AUC " + Format("%.3f", RocAuc(positives, negatives)),
            "false positive rate",
            "true positive rate",
            { s, chance },
            { { 0.0, 1.0, 0.0, 1.02 } },
            420,
            400);
    rocs.emplace_back(name, file);
  }
  return rocs;
}

// index.html: relative links only, no scripts, no external assets.
std::string
StudyIndexHtml(const StudyFigures & figures, const std::vector<std::pair<std::string, std::string>> & rocs)
{
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>polyp-cad study</title>\n"
       << "<style>body{font-family:sans-serif;margin:2em;max-width:1400px}pre{background:#f4f4f4;padding:1em}"
       << "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}"
       << "figure{display:inline-block;margin:6px;vertical-align:top}figcaption{font-size:90%;max-width:640px}"
       << ".tp{color:#b00}.fp{color:#235}</style></head><body>\n"
       << "<h1>polyp-cad study: " << figures.Report.Scans << " scans, " << figures.Report.Candidates
       << " candidates</h1>\n<p>Scoring: " << Html(figures.Scoring)
       << ". Files: <a href=\"study.json\">study.json</a>, <a href=\"table.txt\">table.txt</a>, "
       << "<a href=\"candidates.csv\">candidates.csv</a> (labelled), <a href=\"froc_6mm.csv\">froc_6mm.csv</a>, "
       << "<a href=\"froc_10mm.csv\">froc_10mm.csv</a>.</p>\n"
       << "<h2>Paper section 6.1 figures</h2>\n<pre>" << Html(figures.Table) << "</pre>\n"
       << "<h2>Mean radius vs winding angle (Fig. 11) and FROC</h2>\n"
       << "<figure><img src=\"scatter.png\" width=\"800\" alt=\"scatter\"><figcaption>Each candidate's selected "
       << "streamline with the largest winding angle (paper 5.2); the box is the two-feature rule.</figcaption>"
       << "</figure>\n<figure><img src=\"froc.png\" width=\"800\" alt=\"FROC\"><figcaption>A polyp is found when a "
       << "candidate's centre lies within its diameter of the polyp's centre.</figcaption></figure>\n"
       << "<h2>ROC per feature</h2>\n<table><tr><th>feature</th><th>ROC AUC (true vs false candidates)</th></tr>\n";
  for (const auto & f : figures.Report.FeatureAuc)
  {
    html << "<tr><td style=\"text-align:left\">" << Html(f.first) << "</td><td>" << Format("%.3f", f.second)
         << "</td></tr>\n";
  }
  html << "<tr><td style=\"text-align:left\">score</td><td>" << Format("%.3f", figures.Report.ScoreAuc)
       << "</td></tr>\n</table>\n";
  for (const auto & r : rocs)
  {
    html << "<figure><img src=\"" << r.second << "\" width=\"420\" alt=\"ROC " << Html(r.first) << "\"></figure>\n";
  }
  html << "<h2>Candidate renderings</h2>\n<p>" << figures.Images.size()
       << " images: the candidate's 16 mm patch seen from the lumen, lines of maximum curvature red, minimum "
       << "blue, the selected neck lines yellow.</p>\n";
  for (const auto & image : figures.Images)
  {
    html << "<figure><a href=\"" << Html(image.Path) << "\"><img src=\"" << Html(image.Path)
         << "\" width=\"320\" alt=\"candidate\"></a><figcaption>" << Html(image.Scan) << " candidate "
         << image.Candidate << ", score " << Format("%.2f", image.Score) << ": ";
    if (image.Polyp >= 0)
    {
      html << "<span class=\"tp\">true positive</span> (" << Html(image.Shape) << " polyp, "
           << Format("%.1f", image.Diameter) << " mm)";
    }
    else
    {
      html << "<span class=\"fp\">false positive</span>";
    }
    html << "</figcaption></figure>\n";
  }
  html << "</body></html>\n";
  return html.str();
}
} // namespace

void
WriteStudyFigures(const std::string & folder, const StudyFigures & figures)
{
  WriteScatterFigure(folder, figures);
  WriteFrocFigure(folder, figures);
  const auto rocs = WriteRocFigures(folder, figures);
  WriteTextFileAtomically(folder + "/index.html", StudyIndexHtml(figures, rocs));
}

} // namespace polypcad
