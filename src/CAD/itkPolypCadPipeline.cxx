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
#include "itkPolypCadPipeline.h"
#include "itkMemoryBudget.h"
#include "itkPolypCandidateDetector.h"
#include "itkGaussianDerivativeField.h"
#include "itkIsoSurfaceEvaluator.h"
#include "itkVolumeGeometryFromImage.h"
#include "itkMultiThreaderBase.h"
#include "itkDefaultPolypModel.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace itk {
namespace LinesOfCurvature {
inline namespace Cad {

const char *
ScoringModeName(ScoringMode mode)
{
  return mode == ScoringMode::Features ? "paper" : "logistic";
}

OperatingPoint
ParseOperatingPoint(const std::string & text)
{
  const auto   equals = text.find('=');
  const auto   key = text.substr(0, equals);
  char *       end = nullptr;
  const char * start = equals == std::string::npos ? text.c_str() + text.size() : text.c_str() + equals + 1;
  const double value = std::strtod(start, &end);
  const bool   number = end != start && *end == '\0' && std::isfinite(value);
  if ((key != "fp" && key != "threshold") || !number || value < 0.0 || (key == "fp" && !(value > 0.0)))
  {
    itkGenericExceptionMacro(<< "operating point: expected fp=N (false marks per scan, N > 0) or threshold=T (T >= 0), "
                                "got '"
                             << text << "'");
  }
  return { key == "fp" ? OperatingPoint::Kind::FalsePositives : OperatingPoint::Kind::Threshold, value };
}

std::string
ApplyOperatingPoint(PolypCadParameters & parameters, const OperatingPoint & point)
{
  auto format = [](const char * key, double v) {
    char text[64];
    std::snprintf(text, sizeof(text), "%s=%.6g", key, v);
    return std::string(text);
  };
  const bool paper = parameters.Scoring == ScoringMode::Features;
  if (point.Type == OperatingPoint::Kind::Threshold)
  {
    (paper ? parameters.WindingThreshold : parameters.ProbabilityThreshold) = point.Value;
    return format("threshold", point.Value);
  }
  if (paper)
  {
    if (point.Type == OperatingPoint::Kind::FalsePositives)
    {
      itkGenericExceptionMacro(<< "operating point fp=N needs the logistic model's calibration; the paper's scoring "
                                  "takes threshold=T (rad)");
    }
    return format("threshold", parameters.WindingThreshold);
  }
  const double fp =
    point.Type == OperatingPoint::Kind::FalsePositives ? point.Value : parameters.Model.DefaultFalsePositivesPerScan;
  parameters.ProbabilityThreshold = fp > 0.0 ? parameters.Model.ThresholdForFalsePositives(fp) : 0.5;
  return fp > 0.0 ? format("fp", fp) : format("threshold", parameters.ProbabilityThreshold);
}

LogisticModel
DefaultPolypModel()
{
  static const LogisticModel model =
    LogisticModel::FromJson(ParseJson(DefaultPolypModelJson, "built-in model"), "built-in model");
  return model;
}

const std::vector<std::string> &
CandidateFeatureNames()
{
  static const std::vector<std::string> names = { "winding_angle",
                                                  "mean_radius_mm",
                                                  "hyperbolic_percentage",
                                                  "closed",
                                                  "selected_loops",
                                                  "loop_gap_mm",
                                                  "selected_streamlines",
                                                  "streamlines",
                                                  "centroid_offset_mm",
                                                  "line_mean_k1",
                                                  "line_mean_k2",
                                                  "mean_si",
                                                  "mean_cv",
                                                  "volume_mm3",
                                                  "extent_mm",
                                                  "interior_mean_hu",
                                                  "interior_std_hu",
                                                  "interior_contrast_hu",
                                                  "interior_texture",
                                                  "protrusion_mm",
                                                  "ring_fold_mm",
                                                  "interior_air_fraction" };
  return names;
}

namespace {
/** "NAME" for "NAME^2", else empty. */
std::string
SquaredFeature(const std::string & term)
{
  const std::string suffix = "^2";
  if (term.size() > suffix.size() && term.compare(term.size() - suffix.size(), suffix.size(), suffix) == 0)
  {
    return term.substr(0, term.size() - suffix.size());
  }
  return {};
}
} // namespace

bool
IsModelTerm(const std::string & term)
{
  const auto &      names = CandidateFeatureNames();
  const std::string base = SquaredFeature(term);
  return std::find(names.begin(), names.end(), base.empty() ? term : base) != names.end();
}

double
ModelTermValue(const std::map<std::string, double> & values, const std::string & term)
{
  if (!IsModelTerm(term))
  {
    itkGenericExceptionMacro(<< "the scoring model uses an unknown feature '" << term << "'");
  }
  const std::string base = SquaredFeature(term);
  const auto        v = values.find(base.empty() ? term : base);
  if (v == values.end())
  {
    itkGenericExceptionMacro(<< "no value of the feature '" << (base.empty() ? term : base) << "'");
  }
  return base.empty() ? v->second : v->second * v->second;
}

std::vector<double>
ModelTermValues(const std::map<std::string, double> & values, const std::vector<std::string> & terms)
{
  std::vector<double> row;
  row.reserve(terms.size());
  for (const auto & term : terms)
  {
    row.push_back(ModelTermValue(values, term));
  }
  return row;
}

std::map<std::string, double>
CandidateFeatureValues(const PolypCandidateFeatures & f)
{
  return { { "winding_angle", f.MaximumWindingAngle },
           { "mean_radius_mm", f.MeanRadius },
           { "hyperbolic_percentage", f.HyperbolicPercentage },
           { "closed", f.Closed ? 1.0 : 0.0 },
           { "selected_loops", static_cast<double>(f.SelectedLoops) },
           { "loop_gap_mm", f.LargestLoopGap },
           { "selected_streamlines", static_cast<double>(f.Selected.size()) },
           { "streamlines", static_cast<double>(f.NumberOfFamilyStreamlines) },
           { "centroid_offset_mm", f.CentroidOffset },
           { "line_mean_k1", f.MeanK1 },
           { "line_mean_k2", f.MeanK2 },
           { "interior_mean_hu", f.InteriorMeanHU },
           { "interior_std_hu", f.InteriorStdHU },
           { "interior_contrast_hu", f.InteriorContrastHU },
           { "interior_texture", f.InteriorTexture },
           { "protrusion_mm", f.ProtrusionMM },
           { "ring_fold_mm", f.RingFoldMM },
           { "interior_air_fraction", f.InteriorAirFraction },
           { "mean_si", f.ShapeIndex },
           { "mean_cv", f.Curvedness },
           { "volume_mm3", f.VolumeMM3 },
           { "extent_mm", f.ExtentMM } };
}

namespace {
double
Since(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/** The model's feature row for a candidate; throws when the model names a feature that does not exist. */
std::vector<double>
ModelRow(const LogisticModel & model, const PolypCandidateFeatures & features)
{
  return ModelTermValues(CandidateFeatureValues(features), model.Features);
}
/** Mean and standard deviation of the input (the evaluator's surface source must be the input) along the inward normal,
 * 0.5 to 3 mm under the surface, at the candidate centre and at four points 1.5 mm around it in the tangent plane (25
 * samples). */
void
InteriorIntensity(const IsoSurfaceEvaluator &   evaluator,
                  const std::array<double, 3> & centre,
                  PolypCandidateFeatures &      f)
{
  const SurfaceGeometry g = evaluator.Evaluate(centre);
  if (g.Status == GeometryStatus::Outside || g.Status == GeometryStatus::Flat)
  {
    return;
  }
  std::vector<double> values;
  for (int side = 0; side < 5; ++side)
  {
    const double u = side == 1 ? 1.5 : side == 2 ? -1.5 : 0.0;
    const double v = side == 3 ? 1.5 : side == 4 ? -1.5 : 0.0;
    for (int step = 0; step < 5; ++step)
    {
      const double          depth = 0.5 + 0.625 * step;
      std::array<double, 3> p{};
      for (unsigned int a = 0; a < 3; ++a)
      {
        p[a] = centre[a] + u * g.E1[a] + v * g.E2[a] - depth * g.Normal[a];
      }
      if (evaluator.IsInside(p))
      {
        values.push_back(evaluator.Value(p)); // the input's own (unsmoothed) values
      }
    }
  }
  if (values.empty())
  {
    return;
  }
  double sum = 0.0, sum2 = 0.0;
  for (double v : values)
  {
    sum += v;
    sum2 += v * v;
  }
  f.InteriorMeanHU = sum / values.size();
  f.InteriorStdHU = std::sqrt(std::max(0.0, sum2 / values.size() - f.InteriorMeanHU * f.InteriorMeanHU));
}
/** The voxel value nearest to a physical point, or NaN outside the image. */
template <typename TImage>
double
NearestVoxel(const TImage * image, const std::array<double, 3> & p)
{
  typename TImage::PointType point;
  for (unsigned int a = 0; a < 3; ++a)
  {
    point[a] = p[a];
  }
  typename TImage::IndexType index;
  if (!image->TransformPhysicalPointToIndex(point, index))
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return static_cast<double>(image->GetPixel(index));
}

/** Mean and standard deviation of the finite values; false when fewer than `minimum`. */
bool
MeanStd(const std::vector<double> & values, std::size_t minimum, double & mean, double & sd)
{
  if (values.size() < minimum)
  {
    return false;
  }
  double sum = 0.0, sum2 = 0.0;
  for (double v : values)
  {
    sum += v;
    sum2 += v * v;
  }
  mean = sum / values.size();
  sd = std::sqrt(std::max(0.0, sum2 / values.size() - mean * mean));
  return true;
}

/** InteriorAirFraction (below): the fraction of air outside the lumen among the tissue and such air within 0.4 of
 * the candidate's extent (at least 2 mm) of its centre; 0 with fewer than 10 such voxels. */
double
SealedAirFraction(const Image<float, 3> *    image,
                  const LumenMaskImageType * lumen,
                  double                     airThreshold,
                  double                     isoValue,
                  const PolypCandidate &     candidate)
{
  const auto & c = candidate.Center;
  const double radius = std::max(2.0, 0.4 * candidate.ExtentMM);
  // The sphere's box in index space: radius / spacing about the centre's index along each axis (whatever the
  // direction cosines).
  Image<float, 3>::PointType centre;
  for (unsigned int a = 0; a < 3; ++a)
  {
    centre[a] = c[a];
  }
  const auto                      region = image->GetLargestPossibleRegion();
  const auto                      spacing = image->GetSpacing();
  itk::ContinuousIndex<double, 3> at;
  image->TransformPhysicalPointToContinuousIndex(centre, at);
  Image<float, 3>::IndexType from, to;
  for (unsigned int a = 0; a < 3; ++a)
  {
    const double first = std::floor(at[a] - radius / spacing[a]);
    const double last = std::ceil(at[a] + radius / spacing[a]);
    from[a] = static_cast<IndexValueType>(std::max<double>(first, region.GetIndex(a)));
    to[a] = static_cast<IndexValueType>(
      std::min<double>(last, region.GetIndex(a) + static_cast<double>(region.GetSize(a)) - 1.0));
  }
  std::size_t tissue = 0, pockets = 0;
  for (IndexValueType k = from[2]; k <= to[2]; ++k)
  {
    for (IndexValueType j = from[1]; j <= to[1]; ++j)
    {
      for (IndexValueType i = from[0]; i <= to[0]; ++i)
      {
        const Image<float, 3>::IndexType index{ { i, j, k } };
        Image<float, 3>::PointType       p;
        image->TransformIndexToPhysicalPoint(index, p);
        if ((p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]) + (p[2] - c[2]) * (p[2] - c[2]) >
            radius * radius)
        {
          continue;
        }
        const double x = image->GetPixel(index);
        if (x > isoValue)
        {
          ++tissue;
        }
        else if (x < airThreshold && lumen->GetPixel(index) == 0)
        {
          ++pockets;
        }
      }
    }
  }
  return tissue + pockets >= 10 ? static_cast<double>(pockets) / static_cast<double>(tissue + pockets) : 0.0;
}

/** A frame at a surface point: the normal (into the air) and two tangents. */
struct SurfaceFrame
{
  std::array<double, 3> O, N, U, V;
  std::array<double, 3>
  At(const std::array<double, 3> & o, double a, double b, double depth) const
  {
    return std::array<double, 3>{ { o[0] + a * U[0] + b * V[0] + depth * N[0],
                                    o[1] + a * U[1] + b * V[1] + depth * N[1],
                                    o[2] + a * U[2] + b * V[2] + depth * N[2] } };
  }
};

/** The noise of the air in front of the candidate: the standard deviation of the voxels below -500 HU 3-6 mm in
 * front of the surface point, on 9 columns 2 mm apart (voxels the cleansing changed left out); false with fewer than
 * 12 samples. */
bool
AirNoiseInFront(const SurfaceFrame &    frame,
                const Image<float, 3> * image,
                const Image<float, 3> * original,
                double &                noise)
{
  std::vector<double> air;
  for (int k = 0; k < 9; ++k)
  {
    const double a = k == 0 ? 0.0 : 2.0 * std::cos(k * 0.7853981633974483);
    const double b = k == 0 ? 0.0 : 2.0 * std::sin(k * 0.7853981633974483);
    for (double height = 3.0; height <= 6.0 + 1e-9; height += 0.5)
    {
      const auto   q = frame.At(frame.O, a, b, height);
      const double x = NearestVoxel(image, q);
      if (std::isfinite(x) && x < -500.0 && (original == nullptr || NearestVoxel(original, q) == x))
      {
        air.push_back(x);
      }
    }
  }
  double airMean = 0.0;
  return MeanStd(air, 12, airMean, noise) && noise > 0.0;
}

/** The wall around the candidate: 16 points on a ring beyond its extent, each moved onto the surface, and the values
 * under them at the depths of the interior. */
struct WallRing
{
  std::vector<double>                Wall;
  std::array<double, 3>              Sum{ { 0.0, 0.0, 0.0 } }, NormalSum{ { 0.0, 0.0, 0.0 } };
  unsigned int                       Points{ 0 };
  std::vector<std::array<double, 3>> At;    // the points on the surface
  std::vector<std::size_t>           Index; // their places on the ring (0..15)
};

WallRing
SampleWallRing(const IsoSurfaceEvaluator &           evaluator,
               const Image<float, 3> *               image,
               const SurfaceFrame &                  frame,
               double                                ring,
               double                                centreDepth,
               const CurvatureLineTracerParameters & tracing)
{
  WallRing r;
  for (int k = 0; k < 16; ++k)
  {
    const double theta = k * 0.39269908169872414;
    const auto   projected = evaluator.Project(frame.At(frame.O, ring * std::cos(theta), ring * std::sin(theta), 0.0),
                                             tracing.IsoValue,
                                             tracing.ProjectionStep,
                                             tracing.InitialSeedSearch);
    if (!projected.Success)
    {
      continue;
    }
    const SurfaceGeometry w = evaluator.Evaluate(projected.Point);
    if (w.Status == GeometryStatus::Outside || w.Status == GeometryStatus::Flat)
    {
      continue;
    }
    for (unsigned int a = 0; a < 3; ++a)
    {
      r.Sum[a] += projected.Point[a];
      r.NormalSum[a] += w.Normal[a];
    }
    ++r.Points;
    r.At.push_back({ { projected.Point[0], projected.Point[1], projected.Point[2] } });
    r.Index.push_back(static_cast<std::size_t>(k));
    for (int step = 0; step < 5; ++step)
    {
      const double          depth = centreDepth + 0.5 + 0.625 * step; // as InteriorIntensity samples
      std::array<double, 3> q{};
      for (unsigned int a = 0; a < 3; ++a)
      {
        q[a] = projected.Point[a] - depth * w.Normal[a];
      }
      const double x = NearestVoxel(image, q);
      if (std::isfinite(x))
      {
        r.Wall.push_back(x);
      }
    }
  }
  return r;
}

/** ProtrusionMM and RingFoldMM from the ring (with at least 8 points): the surface point's height over the ring's
 * plane, and the largest rise of two opposite ring points over the ring's median height. */
void
RingHeights(const std::array<double, 3> & s0, const WallRing & r, PolypCandidateFeatures & f)
{
  const double normalLength =
    std::sqrt(r.NormalSum[0] * r.NormalSum[0] + r.NormalSum[1] * r.NormalSum[1] + r.NormalSum[2] * r.NormalSum[2]);
  if (r.Points < 8 || !(normalLength > 0.0))
  {
    return;
  }
  double height = 0.0;
  for (unsigned int a = 0; a < 3; ++a)
  {
    height += (s0[a] - r.Sum[a] / r.Points) * r.NormalSum[a] / normalLength;
  }
  f.ProtrusionMM = height;
  std::array<double, 16> heights;
  heights.fill(std::numeric_limits<double>::quiet_NaN());
  std::vector<double> valid;
  for (std::size_t k = 0; k < r.At.size(); ++k)
  {
    double h = 0.0;
    for (unsigned int a = 0; a < 3; ++a)
    {
      h += (r.At[k][a] - r.Sum[a] / r.Points) * r.NormalSum[a] / normalLength;
    }
    heights[r.Index[k]] = h;
    valid.push_back(h);
  }
  std::nth_element(valid.begin(), valid.begin() + valid.size() / 2, valid.end());
  const double median = valid[valid.size() / 2];
  double       rise = 0.0;
  for (std::size_t k = 0; k < 8; ++k)
  {
    if (std::isfinite(heights[k]) && std::isfinite(heights[k + 8]))
    {
      rise = std::max(rise, std::min(heights[k], heights[k + 8]) - median);
    }
  }
  f.RingFoldMM = rise;
}

/** The features measured against the candidate's surroundings, which do not depend on the scanner's noise level or
 * the patient's wall: the candidate's interior mean less the HU of the wall around it, the interior's standard
 * deviation over the noise's, and how far the candidate's surface stands above the wall around it (protrusion: the
 * height of the surface point over the centre above the plane of the ring, through the ring points' centroid and
 * normal to their mean normal).  The
 * candidate's centre (the centroid of its wall voxels) lies a little under the surface; the wall is sampled on a ring
 * 3 mm beyond the candidate's extent at the same depths under the surface as the interior (the centre's depth plus
 * 0.5-3 mm, median of the samples), the noise in the air 3-6 mm in front of the surface at the centre (standard
 * deviation of the voxels there below -500 HU).  On a cleansed scan (`original` is the scan before cleansing) a voxel
 * the cleansing changed is no sample of the noise: its value is the cleansing's model of air, not the scanner's (a
 * polyp under fluid has only such air in front of it); with fewer than 12 samples left the noise is the lumen air's
 * over the whole scan (`scanNoise`, when positive).  Without enough samples the contrast is 0 and the texture 1.
 * The ring also gives RingFoldMM: with h_k the heights of its 16 points over that plane, the largest
 * min(h_k, h_k+8) - median(h) over the 8 opposite pairs (a fold running through the ring raises two opposite sides;
 * the wall of a tube of radius R raises those along the tube by about rho^2 / (2 R) at ring radius rho).
 * InteriorAirFraction: of the voxels within 0.4 of the candidate's extent (at least 2 mm) of its centre that are
 * tissue (above the iso-value) or air (below the lumen's air threshold) outside the lumen, the fraction that are the
 * latter: pockets sealed in tissue (the lumen's own air, in a crease too, is the lumen's). */
void
SurroundingFeatures(const IsoSurfaceEvaluator &           evaluator,
                    const Image<float, 3> *               image,
                    const Image<float, 3> *               original,
                    double                                scanNoise,
                    const LumenMaskImageType *            lumen,
                    double                                airThreshold,
                    const PolypCandidate &                candidate,
                    const CurvatureLineTracerParameters & tracing,
                    PolypCandidateFeatures &              f)
{
  f.InteriorContrastHU = 0.0;
  f.InteriorTexture = 1.0;
  f.NoiseHU = 0.0;
  f.ProtrusionMM = 0.0;
  f.RingFoldMM = 0.0;
  f.InteriorAirFraction = 0.0;
  const auto & c = candidate.Center;
  if (lumen != nullptr)
  {
    f.InteriorAirFraction = SealedAirFraction(image, lumen, airThreshold, tracing.IsoValue, candidate);
  }
  auto surface = evaluator.Project(c, tracing.IsoValue, tracing.ProjectionStep, tracing.InitialSeedSearch);
  if (!surface.Success)
  {
    surface = evaluator.NearestSurfacePoint(c, tracing.IsoValue, tracing.ProjectionStep, tracing.InitialSeedSearch);
  }
  if (!surface.Success)
  {
    return;
  }
  const SurfaceGeometry g = evaluator.Evaluate(surface.Point);
  if (g.Status == GeometryStatus::Outside || g.Status == GeometryStatus::Flat)
  {
    return;
  }
  const auto & s0 = surface.Point;
  const double centreDepth =
    std::sqrt((c[0] - s0[0]) * (c[0] - s0[0]) + (c[1] - s0[1]) * (c[1] - s0[1]) + (c[2] - s0[2]) * (c[2] - s0[2]));
  const SurfaceFrame frame{ { { s0[0], s0[1], s0[2] } },
                            { { g.Normal[0], g.Normal[1], g.Normal[2] } },
                            { { g.E1[0], g.E1[1], g.E1[2] } },
                            { { g.E2[0], g.E2[1], g.E2[2] } } };
  double             noise = 0.0;
  bool               haveNoise = AirNoiseInFront(frame, image, original, noise);
  if (!haveNoise && original != nullptr && scanNoise > 0.0)
  {
    noise = scanNoise;
    haveNoise = true;
  }
  WallRing ring = SampleWallRing(evaluator, image, frame, 0.5 * candidate.ExtentMM + 3.0, centreDepth, tracing);
  if (ring.Wall.size() >= 20)
  {
    auto & wall = ring.Wall;
    std::nth_element(wall.begin(), wall.begin() + wall.size() / 2, wall.end());
    f.InteriorContrastHU = f.InteriorMeanHU - wall[wall.size() / 2];
  }
  if (haveNoise)
  {
    f.NoiseHU = noise;
    f.InteriorTexture = f.InteriorStdHU / noise;
  }
  RingHeights(frame.O, ring, f);
}

/** The §5 features of a candidate's lines (PolypCandidateFeatureCalculator with the run's selection parameters and
 * the tracer's closure thresholds). */
PolypCandidateFeatures
CandidateFeatures(const PolypCandidate &                candidate,
                  const std::vector<Streamline> &       lines,
                  const PolypCadParameters &            parameters,
                  const CurvatureLineTracerParameters & tracing)
{
  auto set = StreamlineSet::New();
  set->SetStreamlines(lines);
  auto calculator = PolypCandidateFeatureCalculator::New();
  calculator->SetStreamlineSet(set);
  calculator->SetCandidateCenter(candidate.Center);
  calculator->SetPreDetection(
    candidate.MeanShapeIndex, candidate.MeanCurvedness, candidate.VolumeMM3, candidate.ExtentMM);
  calculator->SetNumberOfSelected(parameters.NumberOfSelected);
  calculator->SetMinimumHyperbolicPercentage(parameters.MinimumHyperbolicPercentage);
  calculator->SetHyperbolicTolerance(parameters.HyperbolicTolerance);
  calculator->SetClosureDistance(tracing.ClosureDistance);
  calculator->SetClosureArcLength(tracing.ClosureArcLength);
  calculator->Compute();
  return calculator->GetFeatures();
}
} // namespace

std::vector<std::size_t>
MarksByScore(const PolypCadResult & result)
{
  std::vector<std::size_t> marked;
  for (std::size_t i = 0; i < result.Candidates.size(); ++i)
  {
    if (result.Candidates[i].Mark)
    {
      marked.push_back(i);
    }
  }
  std::stable_sort(marked.begin(), marked.end(), [&](std::size_t a, std::size_t b) {
    return result.Candidates[a].Score > result.Candidates[b].Score;
  });
  return marked;
}

double
MarkDiameter(const PolypCadCandidate & c)
{
  return c.Features.BestStreamline >= 0 ? 2.0 * c.Features.MeanRadius : c.Candidate.ExtentMM;
}

namespace {
/** Steps 1-2 of RunPolypCad: the lumen, electronic cleansing, and the candidates on the volume they leave (`work`,
 * `lumenMask`: the input's, or the cleansed ones). */
std::vector<PolypCandidate>
FindCandidatesOnScan(const Image<float, 3> *            image,
                     const PolypCadParameters &         parameters,
                     const PolypCadProgress &           report,
                     const PolypCadLumenReport &        lumenReport,
                     PolypCadResult &                   result,
                     Image<float, 3>::ConstPointer &    work,
                     LumenMaskImageType::ConstPointer & lumenMask)
{
  std::vector<PolypCandidate> candidates;
  // 1. Lumen.
  report("lumen", 0.0);
  auto t0 = std::chrono::steady_clock::now();
  result.Lumen = SegmentColonLumen(image, parameters.Lumen);
  result.Timings.Lumen = Since(t0);
  if (lumenReport)
  {
    lumenReport(result.Lumen);
  }
  if (result.Lumen.LumenVoxels == 0)
  {
    itkGenericExceptionMacro(<< "no colon lumen: " << DescribeMissingLumen(result.Lumen, parameters.Lumen));
  }
  lumenMask = result.Lumen.Mask;

  // 1b. Electronic cleansing: tagged material touching the lumen becomes air, and the lumen grows with it.
  if (parameters.Cleansing != CleansingMode::Off)
  {
    report("cleansing", 0.05);
    ElectronicCleansingParameters cleansing = parameters.CleansingParameters;
    cleansing.LumenAirThreshold = parameters.Lumen.AirThreshold;
    cleansing.DenseCeiling = std::min(cleansing.DenseCeiling, parameters.DenseCeiling);
    result.Cleansing = CleanseTaggedMaterial(image, result.Lumen.Mask, cleansing);
    result.CleansingRan = true;
    result.Timings.Cleansing = result.Cleansing.Seconds;
    if (result.Cleansing.AnyCleansed())
    {
      work = result.Cleansing.Image;
      lumenMask = result.Cleansing.Lumen;
    }
  }

  // 2. Candidates.
  report("candidates", 0.1);
  t0 = std::chrono::steady_clock::now();
  using DetectorType = PolypCandidateDetector<Image<float, 3>>;
  auto detector = DetectorType::New();
  detector->SetInput(work);
  detector->SetLumenMask(lumenMask);
  detector->SetSigma(parameters.Sigma);
  detector->SetIsoValue(parameters.IsoValue);
  if (parameters.Threads > 0)
  {
    detector->SetNumberOfWorkUnits(parameters.Threads);
  }
  detector->Update();
  candidates = detector->GetCandidates();
  detector = nullptr;
  result.Timings.Candidates = Since(t0);
  return candidates;
}

/** Step 3 for one candidate (out.Candidate set): its lines of curvature in both families, the §5 features, the
 * interior and surrounding measures, the features under the other termination rule when asked, and its score. */
void
MeasureCandidate(const IsoSurfaceEvaluator &           evaluator,
                 const CurvatureLineTracerParameters & tracing,
                 const PolypCadParameters &            parameters,
                 const Image<float, 3> *               image,
                 const Image<float, 3> *               work,
                 const LumenMaskImageType *            lumenMask,
                 const PolypCadResult &                result,
                 PolypCadCandidate &                   out)
{
  const bool                    cleansed = work != image;
  CurvatureLineTracerParameters local = tracing;
  local.PatchCenter = out.Candidate.Center;
  const CurvatureLineTracer tracer(evaluator, local);
  auto                      maximum = tracer.TraceFamily(StreamlineFamily::Maximum, { out.Candidate.Center });
  auto                      minimum = tracer.TraceFamily(StreamlineFamily::Minimum, { out.Candidate.Center });
  out.MaximumSummary = maximum.Summary;
  out.MinimumSummary = minimum.Summary;
  out.Streamlines = std::move(maximum.Streamlines);
  out.Streamlines.insert(out.Streamlines.end(), minimum.Streamlines.begin(), minimum.Streamlines.end());

  out.Features = CandidateFeatures(out.Candidate, out.Streamlines, parameters, local);
  InteriorIntensity(evaluator, out.Candidate.Center, out.Features);
  SurroundingFeatures(evaluator,
                      work,
                      cleansed ? image : nullptr,
                      cleansed ? result.Cleansing.LumenAirNoiseHU : 0.0,
                      lumenMask,
                      parameters.Lumen.AirThreshold,
                      out.Candidate,
                      local,
                      out.Features);
  if (parameters.CompareTerminations)
  {
    CurvatureLineTracerParameters other = local;
    other.Termination = local.Termination == TerminationRule::Paper ? TerminationRule::Closure : TerminationRule::Paper;
    const CurvatureLineTracer otherTracer(evaluator, other);
    const auto lines = otherTracer.TraceFamily(StreamlineFamily::Maximum, { out.Candidate.Center }).Streamlines;
    out.ComparisonFeatures = CandidateFeatures(out.Candidate, lines, parameters, other);
    out.ComparisonFeatures.InteriorMeanHU = out.Features.InteriorMeanHU;
    out.ComparisonFeatures.InteriorStdHU = out.Features.InteriorStdHU;
    out.ComparisonFeatures.InteriorContrastHU = out.Features.InteriorContrastHU;
    out.ComparisonFeatures.InteriorTexture = out.Features.InteriorTexture;
    out.ComparisonFeatures.NoiseHU = out.Features.NoiseHU;
    out.ComparisonFeatures.ProtrusionMM = out.Features.ProtrusionMM;
    out.ComparisonFeatures.RingFoldMM = out.Features.RingFoldMM;
    out.ComparisonFeatures.InteriorAirFraction = out.Features.InteriorAirFraction;
    out.HasComparison = true;
  }

  if (parameters.Scoring == ScoringMode::Features)
  {
    const bool inRange = out.Features.MeanRadius >= parameters.MinimumMeanRadius &&
                         out.Features.MeanRadius <= parameters.MaximumMeanRadius;
    out.Score = inRange ? out.Features.MaximumWindingAngle : 0.0;
    out.Mark = out.Score >= parameters.WindingThreshold;
  }
  else
  {
    out.Score = parameters.Model.Predict(ModelRow(parameters.Model, out.Features));
    out.Mark = out.Score >= parameters.ProbabilityThreshold;
  }
}
} // namespace

PolypCadResult
RunPolypCad(const Image<float, 3> *     image,
            const PolypCadParameters &  parameters,
            const PolypCadProgress &    progress,
            const PolypCadLumenReport & lumenReport)
{
  const auto     start = std::chrono::steady_clock::now();
  PolypCadResult result;
  auto           report = [&](const std::string & stage, double fraction) {
    if (progress)
    {
      progress(stage, fraction);
    }
  };
  if (parameters.Scoring == ScoringMode::Logistic)
  {
    ModelRow(parameters.Model, PolypCandidateFeatures{}); // fail early on a model that does not fit
  }
  if (image != nullptr)
  {
    // Measured peak of the whole run with electronic cleansing (README: 1.7-1.8 GB for 512 x 512 x 300): about 23
    // bytes per voxel.
    CheckMemoryBudget(23.0 * static_cast<double>(image->GetLargestPossibleRegion().GetNumberOfPixels()), "the CAD run");
  }

  // 0. The input: refused with its cause when the CAD cannot analyse it.
  {
    CTVolumeCheckParameters check;
    check.Sigma = parameters.Sigma;
    check.AirThreshold = parameters.Lumen.AirThreshold;
    check.DenseCeiling = parameters.DenseCeiling;
    result.Input = CheckCTVolume(image, check, parameters.InputName);
  }

  // The volume and lumen the candidates are found and measured on: the input's, or the cleansed ones.
  Image<float, 3>::ConstPointer    work = image;
  LumenMaskImageType::ConstPointer lumenMask;
  std::vector<PolypCandidate>      candidates;
  if (parameters.UseGivenCandidates)
  {
    candidates = parameters.GivenCandidates;
  }
  else
  {
    candidates = FindCandidatesOnScan(image, parameters, report, lumenReport, result, work, lumenMask);
  }
  if (result.Input.DenseVoxels > 0)
  {
    // Dense material (metal, saturated data) is no polyp: a candidate within 2 mm of it is dropped.
    result.DenseCandidatesDropped = DropCandidatesOnDenseMaterial(image, candidates, parameters.DenseCeiling, 2.0);
  }

  // 3. Lines of curvature and features per candidate, in parallel over candidates.
  report("streamlines", 0.3);
  const auto                    t0 = std::chrono::steady_clock::now();
  const VolumeGeometry          geometry = MakeVolumeGeometry(work.GetPointer());
  GaussianDerivativeField       field(work->GetBufferPointer(), geometry, parameters.Sigma);
  IsoSurfaceEvaluator           evaluator(field, parameters.Interpolation);
  CurvatureLineTracerParameters tracing =
    parameters.TracerDefaults ? CurvatureLineTracerParameters::Defaults(geometry.VoxelDiagonal()) : parameters.Tracer;
  tracing.IsoValue = parameters.IsoValue;
  tracing.UsePatch = true;

  result.Candidates.resize(candidates.size());
  std::mutex  progressMutex;
  std::size_t done = 0;
  auto        threader = MultiThreaderBase::New();
  if (parameters.Threads > 0)
  {
    threader->SetNumberOfWorkUnits(parameters.Threads);
  }
  threader->ParallelizeArray(
    0,
    candidates.size(),
    [&](SizeValueType c) {
      PolypCadCandidate & out = result.Candidates[c];
      out.Candidate = candidates[c];
      MeasureCandidate(evaluator, tracing, parameters, image, work, lumenMask, result, out);
      std::lock_guard<std::mutex> lock(progressMutex);
      ++done;
      report("streamlines", 0.3 + 0.7 * static_cast<double>(done) / static_cast<double>(candidates.size()));
    },
    nullptr);
  result.Timings.Streamlines = Since(t0);
  for (const auto & c : result.Candidates)
  {
    result.NumberOfMarks += c.Mark ? 1 : 0;
  }
  result.Timings.Total = Since(start);
  report("done", 1.0);
  return result;
}

} // end namespace Cad
} // end namespace LinesOfCurvature
} // end namespace itk
