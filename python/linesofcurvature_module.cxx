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
// The compiled part of the `linesofcurvature` Python package (pybind11).  It converts NumPy arrays to and
// from the module's C++ types and calls the library; it holds no algorithm of its own.  The friendly
// signatures, documentation and the volume type are in linesofcurvature/__init__.py.
//
// Conventions: a volume arrives as a C-contiguous float32 array indexed [z, y, x] (ITK's buffer order, as
// itk.GetArrayFromImage gives it) with spacing and origin as (x, y, z) and the direction cosines as a
// row-major 3 x 3 matrix whose columns are the image axes; points are (x, y, z) in physical LPS mm.
// The GIL is released while the library runs; errors of the library become RuntimeError with its one-line
// message, bad arguments ValueError.
#include "itkCTVolumeReader.h"
#include "itkColonPhantomImageSource.h"
#include "itkCurvatureStreamlineSource.h"
#include "itkImageFileWriter.h"
#include "itkIsoSurfaceEvaluator.h"
#include "itkJsonValue.h"
#include "itkPolypCadApplication.h"
#include "itkPolypCadPipeline.h"
#include "itkPolypCandidateFeatureCalculator.h"
#include "itkPrincipalCurvatureImageFilter.h"
#include "itkVolumeGeometryFromImage.h"
#include "itkMetaDataObject.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace py = pybind11;
using namespace itk::LinesOfCurvature;

namespace {

using ImageType = CTImageType;
using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Triple = std::array<double, 3>;

/** A bad argument: raised as ValueError. */
[[noreturn]] void
Bad(const std::string & message)
{
  throw py::value_error(message);
}

void
RequireFinite(double value, const char * name)
{
  if (!std::isfinite(value))
  {
    Bad(std::string(name) + ": expected a finite number");
  }
}

void
RequirePositive(double value, const char * name)
{
  if (!std::isfinite(value) || !(value > 0.0))
  {
    Bad(std::string(name) + ": expected a finite number > 0, got " + std::to_string(value));
  }
}

Triple
ToTriple(const std::vector<double> & v, const char * name)
{
  if (v.size() != 3)
  {
    Bad(std::string(name) + ": expected 3 numbers (x, y, z), got " + std::to_string(v.size()));
  }
  for (double x : v)
  {
    RequireFinite(x, name);
  }
  return { { v[0], v[1], v[2] } };
}

/** Copies a [z, y, x] array with its geometry into an ITK image (so that Python may change or free the array
 * while the C++ runs). */
ImageType::Pointer
MakeImage(const FloatArray &          voxels,
          const std::vector<double> & spacing,
          const std::vector<double> & origin,
          const std::vector<double> & direction)
{
  if (voxels.ndim() != 3)
  {
    Bad("volume: expected a 3-D array indexed [z, y, x], got " + std::to_string(voxels.ndim()) + " dimensions");
  }
  const Triple s = ToTriple(spacing, "spacing");
  const Triple o = ToTriple(origin, "origin");
  for (double x : s)
  {
    RequirePositive(x, "spacing");
  }
  if (direction.size() != 9)
  {
    Bad("direction: expected a 3 x 3 matrix (9 numbers), got " + std::to_string(direction.size()));
  }
  ImageType::DirectionType d;
  for (unsigned int r = 0; r < 3; ++r)
  {
    for (unsigned int c = 0; c < 3; ++c)
    {
      RequireFinite(direction[3 * r + c], "direction");
      d(r, c) = direction[3 * r + c];
    }
  }
  const double det = vnl_determinant(d.GetVnlMatrix());
  if (!(std::abs(det) > 1e-6))
  {
    Bad("direction: the matrix is singular (determinant " + std::to_string(det) + ")");
  }
  ImageType::SizeType size;
  for (unsigned int a = 0; a < 3; ++a)
  {
    // NumPy's axis 0 is z: ITK's size is (x, y, z).
    size[a] = static_cast<itk::SizeValueType>(voxels.shape(2 - a));
    if (size[a] < 2)
    {
      Bad("volume: every axis needs at least 2 voxels, got shape (" + std::to_string(voxels.shape(0)) + ", " +
          std::to_string(voxels.shape(1)) + ", " + std::to_string(voxels.shape(2)) + ")");
    }
  }
  const float *     in = voxels.data();
  const std::size_t n = static_cast<std::size_t>(voxels.size());
  for (std::size_t i = 0; i < n; ++i)
  {
    if (!std::isfinite(in[i]))
    {
      Bad("volume: voxel " + std::to_string(i) + " is not a finite number");
    }
  }
  auto image = ImageType::New();
  image->SetRegions(ImageType::RegionType(size));
  ImageType::SpacingType sp;
  ImageType::PointType   org;
  for (unsigned int a = 0; a < 3; ++a)
  {
    sp[a] = s[a];
    org[a] = o[a];
  }
  image->SetSpacing(sp);
  image->SetOrigin(org);
  image->SetDirection(d);
  image->Allocate();
  std::memcpy(image->GetBufferPointer(), in, n * sizeof(float));
  return image;
}

/** An ITK image as the dict the Python side turns into a Volume. */
py::dict
ImageToDict(const ImageType * image)
{
  const auto size = image->GetBufferedRegion().GetSize();
  FloatArray voxels(
    { static_cast<py::ssize_t>(size[2]), static_cast<py::ssize_t>(size[1]), static_cast<py::ssize_t>(size[0]) });
  std::memcpy(voxels.mutable_data(), image->GetBufferPointer(), voxels.size() * sizeof(float));
  const VolumeGeometry g = MakeVolumeGeometry(image);
  py::dict             out;
  out["array"] = voxels;
  out["spacing"] = std::vector<double>(g.Spacing.begin(), g.Spacing.end());
  out["origin"] = std::vector<double>(g.Origin.begin(), g.Origin.end());
  out["direction"] = std::vector<double>(g.Direction.begin(), g.Direction.end());
  return out;
}

InterpolationMode
Interpolation(const std::string & value)
{
  return ValueOfName(InterpolationNames(), value, "interpolation");
}

TerminationRule
Termination(const std::string & value)
{
  return ValueOfName(TerminationNames(), value, "termination");
}

IntegratorType
Integrator(const std::string & value)
{
  return ValueOfName(IntegratorNames(), value, "integrator");
}

// ---------------------------------------------------------------------------------------------------------
// curvature at points (§4.2.1), optionally projected onto the iso-surface first (§4.2.2)

py::dict
Curvature(const FloatArray &          voxels,
          const std::vector<double> & spacing,
          const std::vector<double> & origin,
          const std::vector<double> & direction,
          const DoubleArray &         points,
          double                      sigma,
          double                      iso,
          const std::string &         interpolation,
          bool                        project,
          double                      search)
{
  RequirePositive(sigma, "sigma");
  RequireFinite(iso, "iso");
  const InterpolationMode mode = Interpolation(interpolation);
  if (points.ndim() != 2 || points.shape(1) != 3)
  {
    Bad("points: expected an array of shape (n, 3) of physical (x, y, z) mm");
  }
  const auto        image = MakeImage(voxels, spacing, origin, direction);
  const std::size_t n = static_cast<std::size_t>(points.shape(0));
  const double *    p = points.data();

  DoubleArray position({ n, std::size_t(3) }), k1(n), k2(n), e1({ n, std::size_t(3) }), e2({ n, std::size_t(3) }),
    normal({ n, std::size_t(3) });
  py::array_t<std::uint8_t> code(n);
  double *                  outPosition = position.mutable_data();
  double *                  outK1 = k1.mutable_data();
  double *                  outK2 = k2.mutable_data();
  double *                  outE1 = e1.mutable_data();
  double *                  outE2 = e2.mutable_data();
  double *                  outN = normal.mutable_data();
  std::uint8_t *            outCode = code.mutable_data();
  {
    py::gil_scoped_release  release;
    const VolumeGeometry    geometry = MakeVolumeGeometry(image.GetPointer());
    const double            diagonal = geometry.VoxelDiagonal();
    const double            searchDistance = search > 0.0 ? search : 3.0 * diagonal;
    GaussianDerivativeField field(image->GetBufferPointer(), geometry, sigma);
    IsoSurfaceEvaluator     evaluator(field, mode);
    for (std::size_t i = 0; i < n; ++i)
    {
      Triple point{ { p[3 * i], p[3 * i + 1], p[3 * i + 2] } };
      // Codes: 0..3 the GeometryStatus values; 4 no surface found by the projection.
      int status = -1;
      if (project && evaluator.IsInside(point))
      {
        const auto projected = evaluator.Project(point, iso, diagonal / 20.0, searchDistance);
        if (projected.Success)
        {
          point = projected.Point;
        }
        else
        {
          status = projected.Status == GeometryStatus::Flat ? int(GeometryStatus::Flat) : 4;
        }
      }
      SurfaceGeometry g = evaluator.Evaluate(point);
      if (status < 0)
      {
        status = int(g.Status);
      }
      if (g.Status == GeometryStatus::Outside || g.Status == GeometryStatus::Flat)
      {
        g = SurfaceGeometry{}; // no answer: zeros, the status says why
      }
      for (unsigned int a = 0; a < 3; ++a)
      {
        outPosition[3 * i + a] = point[a];
        outE1[3 * i + a] = g.E1[a];
        outE2[3 * i + a] = g.E2[a];
        outN[3 * i + a] = g.Normal[a];
      }
      outK1[i] = g.K1;
      outK2[i] = g.K2;
      outCode[i] = static_cast<std::uint8_t>(status);
    }
  }
  py::dict out;
  out["points"] = position;
  out["k1"] = k1;
  out["k2"] = k2;
  out["e1"] = e1;
  out["e2"] = e2;
  out["normal"] = normal;
  out["status_code"] = code;
  return out;
}

// ---------------------------------------------------------------------------------------------------------
// per-voxel curvature (PrincipalCurvatureImageFilter, §4.2.1)

/** A [z, y, x, components] copy of an ITK image of vectors (or [z, y, x] of scalars). */
template <typename TImage, typename TValue>
py::array_t<TValue>
ImageToArray(const TImage * image, std::size_t components)
{
  const auto               size = image->GetBufferedRegion().GetSize();
  std::vector<py::ssize_t> shape{ static_cast<py::ssize_t>(size[2]),
                                  static_cast<py::ssize_t>(size[1]),
                                  static_cast<py::ssize_t>(size[0]) };
  if (components > 1)
  {
    shape.push_back(static_cast<py::ssize_t>(components));
  }
  py::array_t<TValue> out(shape);
  std::memcpy(out.mutable_data(), image->GetBufferPointer(), out.size() * sizeof(TValue));
  return out;
}

py::dict
CurvatureImage(const FloatArray &          voxels,
               const std::vector<double> & spacing,
               const std::vector<double> & origin,
               const std::vector<double> & direction,
               double                      sigma,
               bool                        narrowBand,
               double                      iso,
               unsigned int                bandRadius,
               bool                        directions,
               bool                        normals)
{
  using FilterType = itk::PrincipalCurvatureImageFilter<ImageType>;
  RequirePositive(sigma, "sigma");
  RequireFinite(iso, "iso");
  if (bandRadius > 16)
  {
    Bad("band_radius: expected 0..16 voxels");
  }
  const auto image = MakeImage(voxels, spacing, origin, direction);
  auto       filter = FilterType::New();
  filter->SetInput(image);
  filter->SetSigma(sigma);
  filter->SetUseNarrowBand(narrowBand);
  filter->SetIsoValue(iso);
  filter->SetBandRadius(bandRadius);
  filter->SetComputeDirections(directions);
  filter->SetComputeNormals(normals);
  {
    py::gil_scoped_release release;
    filter->Update();
  }
  // k1, k2 interleaved per voxel: split into two [z, y, x] arrays.
  const auto k = ImageToArray<FilterType::OutputImageType, float>(filter->GetOutput(), 2);
  py::dict   out;
  out["k1"] = k[py::make_tuple(py::ellipsis(), 0)].attr("copy")();
  out["k2"] = k[py::make_tuple(py::ellipsis(), 1)].attr("copy")();
  if (directions)
  {
    out["e1"] = ImageToArray<FilterType::DirectionImageType, float>(filter->GetMaximumDirectionOutput(), 3);
    out["e2"] = ImageToArray<FilterType::DirectionImageType, float>(filter->GetMinimumDirectionOutput(), 3);
  }
  if (normals)
  {
    out["normal"] = ImageToArray<FilterType::DirectionImageType, float>(filter->GetNormalOutput(), 3);
  }
  out["status_code"] = ImageToArray<FilterType::StatusImageType, std::uint8_t>(filter->GetStatusOutput(), 1);
  out["computed_voxels"] = filter->GetNumberOfComputedVoxels();
  return out;
}

// ---------------------------------------------------------------------------------------------------------
// streamlines (§4.2.2-4.2.3)

py::dict
SummaryToDict(const StreamlineFamilySummary & s)
{
  py::dict out;
  out["traced"] = s.Traced;
  out["empty_reason"] = s.EmptyReason;
  out["seeds_tried"] = s.SeedsTried;
  out["seeds_rejected"] = s.SeedsRejected;
  out["seeds_degenerate"] = s.SeedsDegenerate;
  out["reached_maximum_streamlines"] = s.ReachedMaximumStreamlines;
  py::dict stops;
  for (unsigned int r = 0; r < NumberOfStreamlineStopReasons; ++r)
  {
    stops[StreamlineStopReasonName(static_cast<StreamlineStopReason>(r))] = s.StopCounts[r];
  }
  out["stops"] = stops;
  return out;
}

py::dict
StreamlineToDict(const Streamline & s)
{
  const std::size_t n = s.Points.size();
  DoubleArray       points({ n, std::size_t(3) }), normals({ n, std::size_t(3) }), k1(n), k2(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    const auto & p = s.Points[i];
    for (unsigned int a = 0; a < 3; ++a)
    {
      points.mutable_data()[3 * i + a] = p.Position[a];
      normals.mutable_data()[3 * i + a] = p.Normal[a];
    }
    k1.mutable_data()[i] = p.K1;
    k2.mutable_data()[i] = p.K2;
  }
  py::dict out;
  out["points"] = points;
  out["normals"] = normals;
  out["k1"] = k1;
  out["k2"] = k2;
  out["family"] = StreamlineFamilyName(s.Family);
  out["closed"] = s.Closed;
  out["loop"] = s.Loop;
  out["closure_gap"] = s.ClosureGap;
  out["length"] = s.Length;
  out["seed"] = std::vector<double>(s.Seed.begin(), s.Seed.end());
  out["seed_index"] = s.SeedIndex;
  out["backward_stop"] = StreamlineStopReasonName(s.BackwardStop);
  out["forward_stop"] = StreamlineStopReasonName(s.ForwardStop);
  return out;
}

py::list
StreamlinesToList(const std::vector<Streamline> & lines)
{
  py::list out;
  for (const auto & s : lines)
  {
    out.append(StreamlineToDict(s));
  }
  return out;
}

py::dict
Streamlines(const FloatArray &          voxels,
            const std::vector<double> & spacing,
            const std::vector<double> & origin,
            const std::vector<double> & direction,
            const std::vector<double> & center,
            double                      radius,
            double                      sigma,
            double                      iso,
            const std::string &         family,
            const std::string &         integrator,
            const std::string &         interpolation,
            const std::string &         seeding,
            double                      evenSpacing,
            unsigned int                maximumStreamlines,
            const std::string &         termination,
            double                      closureDistance,
            double                      closureArcLength,
            unsigned int                maximumSteps)
{
  using SourceType = itk::CurvatureStreamlineSource<ImageType>;
  const Triple c = ToTriple(center, "center");
  RequirePositive(radius, "radius");
  RequirePositive(sigma, "sigma");
  RequireFinite(iso, "iso");
  RequirePositive(evenSpacing, "even_spacing");
  if (maximumStreamlines < 1)
  {
    Bad("maximum_streamlines: expected at least 1");
  }
  if (maximumSteps < 1)
  {
    Bad("maximum_steps: expected at least 1");
  }
  RequirePositive(closureDistance, "closure_distance");
  if (!(closureArcLength >= 0.0) || !std::isfinite(closureArcLength))
  {
    Bad("closure_arc_length: expected a finite number >= 0");
  }
  const TerminationRule   terminationRule = Termination(termination);
  const auto              families = ValueOfName(FamilySelectionNames(), family, "family");
  const auto              seedingMode = ValueOfName(SeedingNames(), seeding, "seeding");
  const IntegratorType    integratorType = Integrator(integrator);
  const InterpolationMode mode = Interpolation(interpolation);
  const auto              image = MakeImage(voxels, spacing, origin, direction);

  auto source = SourceType::New();
  source->SetInput(image);
  source->SetIsoValue(iso);
  source->SetSigma(sigma);
  source->SetFamilies(families);
  source->SetIntegrator(integratorType);
  source->SetInterpolation(mode);
  source->SetSeeding(seedingMode);
  source->SetEvenSpacing(evenSpacing);
  source->SetMaximumStreamlines(maximumStreamlines);
  source->SetMaximumStepsPerHalf(maximumSteps);
  source->SetTermination(terminationRule);
  source->SetClosureDistance(closureDistance);
  source->SetClosureArcLength(closureArcLength);
  SourceType::PointType point;
  for (unsigned int a = 0; a < 3; ++a)
  {
    point[a] = c[a];
  }
  source->SetCenter(point);
  source->SetRadius(radius);
  {
    py::gil_scoped_release release;
    source->Update();
  }
  const auto * set = source->GetOutput();
  py::dict     out;
  out["lines"] = StreamlinesToList(set->GetStreamlines());
  py::dict summaries;
  for (const StreamlineFamily f : { StreamlineFamily::Maximum, StreamlineFamily::Minimum })
  {
    if (set->GetSummary(f).Traced)
    {
      summaries[StreamlineFamilyName(f)] = SummaryToDict(set->GetSummary(f));
    }
  }
  out["summaries"] = summaries;
  return out;
}

// ---------------------------------------------------------------------------------------------------------
// candidate features (§5)

/** A streamline dict (as StreamlineToDict makes it, or written by hand) back in C++. */
Streamline
StreamlineFromDict(const py::handle & item, std::size_t index)
{
  const std::string where = "streamlines[" + std::to_string(index) + "]";
  if (!py::isinstance<py::dict>(item))
  {
    Bad(where + ": expected a dict with points, normals, k1, k2, family");
  }
  const auto line = py::reinterpret_borrow<py::dict>(item);
  for (const char * key : { "points", "k1", "k2", "family" })
  {
    if (!line.contains(key))
    {
      Bad(where + ": missing '" + key + "'");
    }
  }
  Streamline s;
  const auto family = line["family"].cast<std::string>();
  if (family != "max" && family != "min")
  {
    Bad(where + ": family: expected max|min, got '" + family + "'");
  }
  s.Family = family == "max" ? StreamlineFamily::Maximum : StreamlineFamily::Minimum;
  const auto points = line["points"].cast<DoubleArray>();
  const auto k1 = line["k1"].cast<DoubleArray>();
  const auto k2 = line["k2"].cast<DoubleArray>();
  if (points.ndim() != 2 || points.shape(1) != 3)
  {
    Bad(where + ": points: expected shape (n, 3)");
  }
  const std::size_t n = static_cast<std::size_t>(points.shape(0));
  if (k1.ndim() != 1 || k2.ndim() != 1 || std::size_t(k1.shape(0)) != n || std::size_t(k2.shape(0)) != n)
  {
    Bad(where + ": k1 and k2: expected one value per point");
  }
  DoubleArray normals;
  if (line.contains("normals"))
  {
    normals = line["normals"].cast<DoubleArray>();
    if (normals.ndim() != 2 || std::size_t(normals.shape(0)) != n || normals.shape(1) != 3)
    {
      Bad(where + ": normals: expected the shape of points");
    }
  }
  s.Points.resize(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    for (unsigned int a = 0; a < 3; ++a)
    {
      s.Points[i].Position[a] = points.data()[3 * i + a];
      s.Points[i].Normal[a] = normals ? normals.data()[3 * i + a] : 0.0;
      RequireFinite(s.Points[i].Position[a], "streamline point");
    }
    s.Points[i].K1 = k1.data()[i];
    s.Points[i].K2 = k2.data()[i];
    RequireFinite(s.Points[i].K1, "streamline k1");
    RequireFinite(s.Points[i].K2, "streamline k2");
  }
  s.Closed = line.contains("closed") && line["closed"].cast<bool>();
  s.Loop = line.contains("loop") && line["loop"].cast<bool>();
  s.Length = line.contains("length") ? line["length"].cast<double>() : 0.0; // 0: the calculator measures it
  s.ClosureGap = line.contains("closure_gap") ? line["closure_gap"].cast<double>() : -1.0;
  s.SeedIndex = line.contains("seed_index") ? line["seed_index"].cast<std::size_t>() : 0;
  if (n > 0 && s.SeedIndex < n)
  {
    s.Seed = s.Points[s.SeedIndex].Position;
  }
  return s;
}

py::dict
FeaturesToDict(const PolypCandidateFeatures & f)
{
  py::dict out;
  for (const auto & [name, value] : CandidateFeatureValues(f))
  {
    out[py::str(name)] = value;
  }
  out["closed"] = f.Closed; // a bool rather than the model's 0/1
  out["best_streamline"] = f.BestStreamline;
  out["selected"] = f.Selected;
  out["arc_length_mm"] = f.ArcLength;
  return out;
}

py::dict
CandidateFeatures(const py::list &            lines,
                  const std::vector<double> & center,
                  const std::string &         family,
                  unsigned int                numberOfSelected,
                  double                      minimumHyperbolicPercentage,
                  double                      closureDistance,
                  double                      closureArcLength,
                  double                      hyperbolicTolerance)
{
  const Triple c = ToTriple(center, "center");
  const auto   f = ValueOfName(FamilyNames(), family, "family");
  if (numberOfSelected < 1 || numberOfSelected > 1000)
  {
    Bad("number_selected: expected 1..1000");
  }
  if (!(minimumHyperbolicPercentage >= 0.0 && minimumHyperbolicPercentage <= 100.0))
  {
    Bad("minimum_hyperbolic_percentage: expected 0..100");
  }
  RequirePositive(closureDistance, "closure_distance");
  if (!(closureArcLength >= 0.0) || !std::isfinite(closureArcLength))
  {
    Bad("closure_arc_length: expected a finite number >= 0");
  }
  if (!(hyperbolicTolerance >= 0.0) || !std::isfinite(hyperbolicTolerance))
  {
    Bad("hyperbolic_tolerance: expected a finite number >= 0");
  }
  std::vector<Streamline> converted;
  for (std::size_t i = 0; i < lines.size(); ++i)
  {
    converted.push_back(StreamlineFromDict(lines[i], i));
  }
  auto set = itk::StreamlineSet::New();
  set->SetStreamlines(std::move(converted));
  auto calculator = itk::PolypCandidateFeatureCalculator::New();
  calculator->SetStreamlineSet(set);
  calculator->SetCandidateCenter(c);
  calculator->SetFamily(f);
  calculator->SetNumberOfSelected(numberOfSelected);
  calculator->SetMinimumHyperbolicPercentage(minimumHyperbolicPercentage);
  calculator->SetClosureDistance(closureDistance);
  calculator->SetClosureArcLength(closureArcLength);
  calculator->SetHyperbolicTolerance(hyperbolicTolerance);
  {
    py::gil_scoped_release release;
    calculator->Compute();
  }
  return FeaturesToDict(calculator->GetFeatures());
}

// ---------------------------------------------------------------------------------------------------------
// reading, writing, phantom

py::dict
ReadVolume(const std::string & path, const std::string & series)
{
  std::ostringstream   log;
  CTImageType::Pointer image;
  {
    py::gil_scoped_release release;
    CTReadOptions          options;
    options.SeriesUID = series;
    options.Log = &log;
    image = ReadCTVolume(path, options);
  }
  py::dict out = ImageToDict(image);
  out["log"] = log.str();
  return out;
}

void
WriteVolume(const FloatArray &          voxels,
            const std::vector<double> & spacing,
            const std::vector<double> & origin,
            const std::vector<double> & direction,
            const std::string &         path)
{
  const auto             image = MakeImage(voxels, spacing, origin, direction);
  py::gil_scoped_release release;
  auto                   writer = itk::ImageFileWriter<ImageType>::New();
  writer->SetInput(image);
  writer->SetFileName(path);
  writer->Update();
}

py::dict
Phantom(std::uint64_t               seed,
        const std::vector<double> & size,
        const std::vector<double> & spacing,
        unsigned int                polyps,
        double                      noise,
        unsigned int                stoolBalls,
        unsigned int                bumps,
        bool                        rectalTube,
        double                      minimumDiameter,
        double                      maximumDiameter,
        double                      fluidDepth,
        bool                        randomize,
        const std::string &         stratum,
        double                      maxVoxels)
{
  using SourceType = itk::ColonPhantomImageSource<ImageType>;
  const Triple            n = ToTriple(size, "size");
  const Triple            s = ToTriple(spacing, "spacing");
  auto                    source = SourceType::New();
  SourceType::SizeType    sz;
  SourceType::SpacingType sp;
  for (unsigned int a = 0; a < 3; ++a)
  {
    if (n[a] != std::floor(n[a]) || n[a] < 8 || n[a] > 4096)
    {
      Bad("size: expected whole numbers of voxels in 8..4096 per axis (x, y, z)");
    }
    sz[a] = static_cast<itk::SizeValueType>(n[a]);
    sp[a] = s[a];
  }
  source->SetSeed(seed);
  source->SetSize(sz);
  source->SetSpacing(sp);
  source->SetNumberOfPolyps(polyps);
  source->SetNoiseSigma(noise);
  source->SetNumberOfStoolBalls(stoolBalls);
  source->SetNumberOfBumps(bumps);
  source->SetRectalTube(rectalTube);
  source->SetMinimumPolypDiameter(minimumDiameter);
  source->SetMaximumPolypDiameter(maximumDiameter);
  source->SetFluidDepth(fluidDepth);
  if (randomize)
  {
    // As polyp-cad phantom --randomize --stratum S --max-voxels M: the same conditions, voxels and truth.
    source->SetConditions(itk::LinesOfCurvature::DrawPhantomConditions(seed, stratum, maxVoxels * 1e6));
  }
  std::string truth;
  {
    py::gil_scoped_release release;
    truth = source->GetModel().TruthJson(); // validates the parameters (one-line error)
    source->Update();
  }
  py::dict out = ImageToDict(source->GetOutput());
  out["truth"] = truth;
  return out;
}

// ---------------------------------------------------------------------------------------------------------
// detect: the whole CAD run (§6.1)

/** The settings detect() passes (linesofcurvature/__init__.py), by polyp-cad detect's names. */
PolypCadRequest
RequestFromOptions(const py::dict & options)
{
  PolypCadRequest request;
  request.Scoring = options["scoring"].cast<std::string>();
  request.Threshold = options["threshold"].cast<double>();
  request.OperatingPoint = options["operating_point"].cast<std::string>();
  request.Sigma = options["sigma"].cast<double>();
  request.IsoValue = options["iso"].cast<double>();
  request.Interpolation = options["interpolation"].cast<std::string>();
  request.Integrator = options["integrator"].cast<std::string>();
  request.Termination = options["termination"].cast<std::string>();
  request.HyperbolicTolerance = options["hyperbolic_tolerance"].cast<double>();
  request.Threads = options["threads"].cast<unsigned int>();
  request.ModelText = options["model"].cast<std::string>();
  request.Cleansing = options["cleansing"].cast<std::string>();
  return request;
}

py::dict
Detect(const ImageType * image, const py::dict & options)
{
  // The settings mean what they mean to polyp-cad detect, with its checks (itkPolypCadApplication.h); only their
  // spelling is Python's (operating_point for --operating-point).
  const PolypCadRequest request = RequestFromOptions(options);
  const bool            withStreamlines = options["streamlines"].cast<bool>();
  PolypCadSettings      settings;
  try
  {
    settings = MakePolypCadSettings(request);
    ApplyTracerSettings(settings.Parameters, settings.Request, image->GetSpacing());
  }
  catch (const PolypCadSettingError & e)
  {
    std::string name = e.Setting();
    std::replace(name.begin(), name.end(), '-', '_');
    Bad(name + ": " + e.what());
  }
  const PolypCadParameters & parameters = settings.Parameters;
  const std::string &        applied = settings.OperatingPoint;
  PolypCadResult             result;
  {
    py::gil_scoped_release release;
    result = RunPolypCad(image, parameters);
  }
  py::list marks, candidates;
  for (const auto & c : result.Candidates)
  {
    py::dict d;
    d["id"] = c.Candidate.Id;
    d["position"] = std::vector<double>(c.Candidate.Center.begin(), c.Candidate.Center.end());
    d["voxels"] = c.Candidate.Voxels;
    d["volume_mm3"] = c.Candidate.VolumeMM3;
    d["extent_mm"] = c.Candidate.ExtentMM;
    d["features"] = FeaturesToDict(c.Features);
    d["score"] = c.Score;
    d["mark"] = c.Mark;
    if (withStreamlines)
    {
      d["streamlines"] = StreamlinesToList(c.Streamlines);
    }
    candidates.append(d);
  }
  for (const std::size_t index : MarksByScore(result)) // highest score first, as polyp-cad detect lists them
  {
    const auto & c = result.Candidates[index];
    py::dict     m;
    m["id"] = c.Candidate.Id;
    m["position"] = std::vector<double>(c.Candidate.Center.begin(), c.Candidate.Center.end());
    m["diameter_mm"] = MarkDiameter(c);
    m["score"] = c.Score;
    marks.append(m);
  }
  const ScanIdentity scan = ScanIdentityOf(image->GetMetaDataDictionary());
  py::dict           out;
  out["patient_id"] = scan.PatientID;
  out["study_instance_uid"] = scan.StudyInstanceUID;
  out["series_instance_uid"] = scan.SeriesInstanceUID;
  out["frame_of_reference_uid"] = scan.FrameOfReferenceUID;
  out["scoring"] = ScoringModeName(parameters.Scoring);
  out["operating_point"] = applied;
  out["marks"] = marks;
  out["candidates"] = candidates;
  out["lumen_voxels"] = result.Lumen.LumenVoxels;
  py::dict cleansed;
  cleansed["mode"] = CleansingModeName(parameters.Cleansing);
  cleansed["ran"] = result.CleansingRan;
  cleansed["cleansed_volume_ml"] = result.Cleansing.CleansedVolumeMM3 / 1000.0;
  cleansed["cleansed_voxels"] = result.Cleansing.CleansedVoxels;
  cleansed["blur_sigma_mm"] = result.Cleansing.BlurSigma;
  out["cleansing"] = cleansed;
  py::list cuts;
  for (const auto & cut : result.Lumen.Cuts)
  {
    py::dict c;
    c["centre_mm"] = std::vector<double>(cut.Centre.begin(), cut.Centre.end());
    c["area_mm2"] = cut.AreaMM2;
    cuts.append(c);
  }
  out["lumen_channel_cuts"] = cuts;
  py::dict timings;
  timings["lumen"] = result.Timings.Lumen;
  timings["cleansing"] = result.Timings.Cleansing;
  timings["candidates"] = result.Timings.Candidates;
  timings["streamlines"] = result.Timings.Streamlines;
  timings["total"] = result.Timings.Total;
  out["seconds"] = timings;
  return out;
}

/** The library's exception text as the command line prints it: one line, without ITK's "ITK ERROR: " and
 * "Class(0x...): " prefixes. */
/** m.def of a function whose first four arguments are a volume: array, spacing, origin, direction. */
template <typename TFunction, typename... TArguments>
void
DefOnVolume(py::module_ & m, const char * name, TFunction && function, TArguments &&... arguments)
{
  m.def(name,
        std::forward<TFunction>(function),
        py::arg("array"),
        py::arg("spacing"),
        py::arg("origin"),
        py::arg("direction"),
        std::forward<TArguments>(arguments)...);
}

} // namespace

PYBIND11_MODULE(_linesofcurvature, m)
{
  m.doc() = "Compiled core of the linesofcurvature package (see linesofcurvature/__init__.py).";

  // The library reports data errors as itk::ExceptionObject with a one-line description.
  py::register_exception_translator([](std::exception_ptr p) {
    try
    {
      if (p)
      {
        std::rethrow_exception(p);
      }
    }
    catch (const itk::ExceptionObject & e)
    {
      PyErr_SetString(PyExc_RuntimeError, OneLineErrorMessage(e.GetDescription()).c_str());
    }
    catch (const std::invalid_argument & e)
    {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  m.attr("STATUS_NAMES") = std::vector<std::string>{ GeometryStatusName(GeometryStatus::Valid),
                                                     GeometryStatusName(GeometryStatus::Outside),
                                                     GeometryStatusName(GeometryStatus::Flat),
                                                     GeometryStatusName(GeometryStatus::Umbilic),
                                                     "no-surface" };
  m.attr("FEATURE_NAMES") = CandidateFeatureNames();

  DefOnVolume(m,
              "curvature",
              &Curvature,
              py::arg("points"),
              py::arg("sigma"),
              py::arg("iso"),
              py::arg("interpolation"),
              py::arg("project"),
              py::arg("search"));
  DefOnVolume(m,
              "curvature_image",
              &CurvatureImage,
              py::arg("sigma"),
              py::arg("narrow_band"),
              py::arg("iso"),
              py::arg("band_radius"),
              py::arg("directions"),
              py::arg("normals"));
  DefOnVolume(m,
              "streamlines",
              &Streamlines,
              py::arg("center"),
              py::arg("radius"),
              py::arg("sigma"),
              py::arg("iso"),
              py::arg("family"),
              py::arg("integrator"),
              py::arg("interpolation"),
              py::arg("seeding"),
              py::arg("even_spacing"),
              py::arg("maximum_streamlines"),
              py::arg("termination"),
              py::arg("closure_distance"),
              py::arg("closure_arc_length"),
              py::arg("maximum_steps"));
  m.def("candidate_features",
        &CandidateFeatures,
        py::arg("lines"),
        py::arg("center"),
        py::arg("family"),
        py::arg("number_selected"),
        py::arg("minimum_hyperbolic_percentage"),
        py::arg("closure_distance"),
        py::arg("closure_arc_length"),
        py::arg("hyperbolic_tolerance"));
  m.def("read_volume", &ReadVolume, py::arg("path"), py::arg("series"));
  DefOnVolume(m, "write_volume", &WriteVolume, py::arg("path"));
  m.def("phantom",
        &Phantom,
        py::arg("seed"),
        py::arg("size"),
        py::arg("spacing"),
        py::arg("polyps"),
        py::arg("noise"),
        py::arg("stool_balls"),
        py::arg("bumps"),
        py::arg("rectal_tube"),
        py::arg("minimum_diameter"),
        py::arg("maximum_diameter"),
        py::arg("fluid_depth"),
        py::arg("randomize"),
        py::arg("stratum"),
        py::arg("max_voxels"));
  m.def("phantom_strata", [] {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto & s : itk::LinesOfCurvature::PhantomStrata())
    {
      out.emplace_back(s.Name, s.Description);
    }
    return out;
  });
  m.def(
    "detect_path",
    [](const std::string & path, const std::string & series, const py::dict & options) {
      CTImageType::Pointer image;
      {
        py::gil_scoped_release release;
        CTReadOptions          read;
        read.SeriesUID = series;
        image = ReadCTVolume(path, read);
      }
      py::dict out = Detect(image, options);
      out["source"] = path;
      return out;
    },
    py::arg("path"),
    py::arg("series"),
    py::arg("options"));
  DefOnVolume(
    m,
    "detect_array",
    [](const FloatArray &          voxels,
       const std::vector<double> & spacing,
       const std::vector<double> & origin,
       const std::vector<double> & direction,
       const py::dict &            options) {
      py::dict out = Detect(MakeImage(voxels, spacing, origin, direction), options);
      out["source"] = "array";
      return out;
    },
    py::arg("options"));
}
