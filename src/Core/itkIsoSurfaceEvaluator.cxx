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
#include "itkIsoSurfaceEvaluator.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace itk {
namespace LinesOfCurvature {
inline namespace IsoSurface {

const char *
InterpolationModeName(InterpolationMode mode)
{
  return mode == InterpolationMode::Cubic ? "cubic" : "linear";
}

namespace {
/** Interpolation taps along one axis: first voxel index and weights. */
struct Taps
{
  long         First{ 0 };
  unsigned int Count{ 2 };
  double       W[4]{ 0.0, 0.0, 0.0, 0.0 };
};

/** Keys' cubic convolution kernel with a = -1/2. */
double
Keys(double t)
{
  t = std::abs(t);
  if (t < 1.0)
  {
    return (1.5 * t - 2.5) * t * t + 1.0;
  }
  if (t < 2.0)
  {
    return ((-0.5 * t + 2.5) * t - 4.0) * t + 2.0;
  }
  return 0.0;
}

Taps
MakeTaps(double x, std::size_t n, InterpolationMode mode)
{
  Taps taps;
  // Keep the base voxel inside the grid so that the last voxel interpolates with weight 1.
  long base = static_cast<long>(std::floor(x));
  if (base >= static_cast<long>(n) - 1)
  {
    base = static_cast<long>(n) - 2;
  }
  if (base < 0)
  {
    base = 0;
  }
  const double f = x - base;
  if (mode == InterpolationMode::Linear || n < 2)
  {
    taps.First = base;
    taps.Count = n < 2 ? 1 : 2;
    taps.W[0] = n < 2 ? 1.0 : 1.0 - f;
    taps.W[1] = f;
    return taps;
  }
  taps.First = base - 1;
  taps.Count = 4;
  for (unsigned int t = 0; t < 4; ++t)
  {
    taps.W[t] = Keys(f - (static_cast<double>(t) - 1.0));
  }
  return taps;
}
/** Cubic B-spline weights of the four coefficients around x. */
Taps
MakeBSplineTaps(double x, std::size_t n)
{
  Taps taps;
  long base = static_cast<long>(std::floor(x));
  base = std::max(0L, std::min(base, static_cast<long>(n) - 2));
  const double f = x - base;
  taps.First = base - 1;
  taps.Count = 4;
  const double g = 1.0 - f;
  taps.W[0] = g * g * g / 6.0;
  taps.W[1] = (3.0 * f * f * f - 6.0 * f * f + 4.0) / 6.0;
  taps.W[2] = (-3.0 * f * f * f + 3.0 * f * f + 3.0 * f + 1.0) / 6.0;
  taps.W[3] = f * f * f / 6.0;
  return taps;
}
} // namespace

IsoSurfaceEvaluator::IsoSurfaceEvaluator(const GaussianDerivativeField & field,
                                         InterpolationMode               interpolation,
                                         SurfaceSource                   source,
                                         const GeometryTolerances &      tolerances)
    : m_Field(field)
    , m_Interpolation(interpolation)
    , m_Source(source)
    , m_Tolerances(tolerances)
{}

bool
IsoSurfaceEvaluator::IsInside(const PointType & point) const
{
  const auto   index = m_Field.GetGeometry().PointToIndex(point);
  const auto & n = m_Field.GetGeometry().Size;
  for (unsigned int a = 0; a < 3; ++a)
  {
    const double tolerance = 1e-9;
    if (!(index[a] >= -tolerance && index[a] <= static_cast<double>(n[a]) - 1.0 + tolerance))
    {
      return false;
    }
  }
  return true;
}

double
IsoSurfaceEvaluator::RawInterpolated(const std::array<double, 3> & index) const
{
  const auto & n = m_Field.GetGeometry().Size;
  if (m_Interpolation == InterpolationMode::Cubic && n[0] >= 2 && n[1] >= 2 && n[2] >= 2)
  {
    // Values: cubic B-spline interpolation of the prefiltered voxels (exact at voxels, C2, fourth order).
    Taps t[3];
    for (unsigned int a = 0; a < 3; ++a)
    {
      t[a] = MakeBSplineTaps(index[a], n[a]);
    }
    double sum = 0.0;
    for (unsigned int c = 0; c < 4; ++c)
    {
      for (unsigned int b = 0; b < 4; ++b)
      {
        double line = 0.0;
        for (unsigned int a = 0; a < 4; ++a)
        {
          line += t[0].W[a] * m_Field.BSplineCoefficient(t[0].First + a, t[1].First + b, t[2].First + c);
        }
        sum += t[2].W[c] * t[1].W[b] * line;
      }
    }
    return sum;
  }
  const Taps tx = MakeTaps(index[0], n[0], m_Interpolation);
  const Taps ty = MakeTaps(index[1], n[1], m_Interpolation);
  const Taps tz = MakeTaps(index[2], n[2], m_Interpolation);
  double     sum = 0.0;
  for (unsigned int c = 0; c < tz.Count; ++c)
  {
    for (unsigned int b = 0; b < ty.Count; ++b)
    {
      double line = 0.0;
      for (unsigned int a = 0; a < tx.Count; ++a)
      {
        line += tx.W[a] * m_Field.RawValue(tx.First + a, ty.First + b, tz.First + c);
      }
      sum += tz.W[c] * ty.W[b] * line;
    }
  }
  return sum;
}

void
IsoSurfaceEvaluator::ChannelsInterpolated(const std::array<double, 3> & index, double * channels) const
{
  const auto & n = m_Field.GetGeometry().Size;
  const Taps   tx = MakeTaps(index[0], n[0], m_Interpolation);
  const Taps   ty = MakeTaps(index[1], n[1], m_Interpolation);
  const Taps   tz = MakeTaps(index[2], n[2], m_Interpolation);
  for (unsigned int ch = 0; ch < NumberOfDerivativeChannels; ++ch)
  {
    channels[ch] = 0.0;
  }
  for (unsigned int c = 0; c < tz.Count; ++c)
  {
    for (unsigned int b = 0; b < ty.Count; ++b)
    {
      const double wbc = tz.W[c] * ty.W[b];
      for (unsigned int a = 0; a < tx.Count; ++a)
      {
        const double  w = wbc * tx.W[a];
        const float * v = m_Field.VoxelChannels(tx.First + a, ty.First + b, tz.First + c);
        for (unsigned int ch = 0; ch < NumberOfDerivativeChannels; ++ch)
        {
          channels[ch] += w * v[ch];
        }
      }
    }
  }
}

bool
IsoSurfaceEvaluator::Derivatives(const PointType & point, SurfaceDerivatives & out) const
{
  if (!IsInside(point))
  {
    return false;
  }
  double channels[NumberOfDerivativeChannels];
  ChannelsInterpolated(m_Field.GetGeometry().PointToIndex(point), channels);
  out = m_Field.ToPhysical(channels);
  return true;
}

SurfaceGeometry
IsoSurfaceEvaluator::Evaluate(const PointType & point) const
{
  SurfaceDerivatives d;
  if (!Derivatives(point, d))
  {
    SurfaceGeometry outside;
    outside.Status = GeometryStatus::Outside;
    return outside;
  }
  return ComputeSurfaceGeometry(d, m_Tolerances);
}

double
IsoSurfaceEvaluator::Value(const PointType & point) const
{
  const auto index = m_Field.GetGeometry().PointToIndex(point);
  if (m_Source == SurfaceSource::Input)
  {
    return RawInterpolated(index);
  }
  double channels[NumberOfDerivativeChannels];
  ChannelsInterpolated(index, channels);
  return channels[0];
}

namespace {
/** The crossing of the iso-value on a ray bracketed by (t1, v1) and (t2, v2) (values less the iso-value,
 * of opposite signs or v2 == 0): the paper's linear interpolation between the bracketing values (§4.2.2),
 * refined by up to three steps of regula falsi (Illinois variant) inside the bracket. */
template <typename TAlong, typename TValue>
double
RefineCrossingOnRay(const TAlong & along,
                    const TValue & value,
                    double         isoValue,
                    double         t1,
                    double         v1,
                    double         t2,
                    double         v2)
{
  double a = t1, fa = v1, b = t2, fb = v2;
  double t = a + (fa / (fa - fb)) * (b - a);
  int    side = 0;
  for (int iteration = 0; iteration < 3 && fb != 0.0; ++iteration)
  {
    const double ft = value(along(t)) - isoValue;
    if (ft == 0.0)
    {
      break;
    }
    if ((ft < 0.0) == (fa < 0.0))
    {
      a = t;
      fa = ft;
      if (side == -1)
      {
        fb *= 0.5;
      }
      side = -1;
    }
    else
    {
      b = t;
      fb = ft;
      if (side == 1)
      {
        fa *= 0.5;
      }
      side = 1;
    }
    t = a + (fa / (fa - fb)) * (b - a);
  }
  return t;
}
/** Marching steps of `step` to cover `maximumDistance`, at most MaximumProjectionSteps whatever the ratio (a
 * tiny step must not turn into billions of steps, nor a huge or NaN ratio into an out-of-range conversion). */
unsigned int
MarchSteps(double maximumDistance, double step)
{
  const double ratio = maximumDistance / step;
  const double bound = static_cast<double>(IsoSurfaceEvaluator::MaximumProjectionSteps);
  return ratio > 0.0 ? static_cast<unsigned int>(std::ceil(std::min(ratio, bound))) : 0u;
}

constexpr unsigned int NumberOfRays = 128;

/** The directions of NearestSurfacePoint: a Fibonacci lattice of the unit sphere, deterministic and nearly
 * uniform (about 18 degrees apart); made once. */
const std::array<IsoSurfaceEvaluator::PointType, NumberOfRays> &
RayDirections()
{
  static const auto directions = [] {
    std::array<IsoSurfaceEvaluator::PointType, NumberOfRays> d;
    const double                                             golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
    for (unsigned int r = 0; r < NumberOfRays; ++r)
    {
      const double z = 1.0 - (2.0 * r + 1.0) / NumberOfRays;
      const double radius = std::sqrt(std::max(0.0, 1.0 - z * z));
      d[r] = { { radius * std::cos(golden * r), radius * std::sin(golden * r), z } };
    }
    return d;
  }();
  return directions;
}
} // namespace

bool
IsoSurfaceEvaluator::BeginSearch(const PointType &  point,
                                 double             isoValue,
                                 ProjectionResult & result,
                                 double &           start) const
{
  result.Point = point;
  if (!IsInside(point))
  {
    result.Status = GeometryStatus::Outside;
    return false;
  }
  start = Value(point) - isoValue;
  if (start == 0.0)
  {
    result.Success = true;
    return false;
  }
  return true;
}

ProjectionResult
IsoSurfaceEvaluator::Project(const PointType & point, double isoValue, double step, double maximumDistance) const
{
  ProjectionResult result;
  double           start = 0.0;
  if (!BeginSearch(point, isoValue, result, start))
  {
    return result;
  }
  SurfaceDerivatives d;
  Derivatives(point, d); // inside the grid: BeginSearch checked
  const double gradientMagnitude = d.Gradient.GetNorm();
  if (!(gradientMagnitude > m_Tolerances.MinimumGradientMagnitude) || !(step > 0.0))
  {
    result.Status = GeometryStatus::Flat;
    return result;
  }
  // March towards the iso-value: up the gradient when below it, down when above.
  const double sign = start < 0.0 ? 1.0 : -1.0;
  PointType    direction;
  for (unsigned int a = 0; a < 3; ++a)
  {
    direction[a] = sign * d.Gradient[a] / gradientMagnitude;
  }
  auto along = [&](double t) {
    PointType p;
    for (unsigned int a = 0; a < 3; ++a)
    {
      p[a] = point[a] + t * direction[a];
    }
    return p;
  };

  const unsigned int maximumSteps = MarchSteps(maximumDistance, step);
  double             t1 = 0.0;
  double             v1 = start;
  for (unsigned int s = 1; s <= maximumSteps; ++s)
  {
    const double    t2 = s * step;
    const PointType p2 = along(t2);
    if (!IsInside(p2))
    {
      result.Status = GeometryStatus::Outside;
      return result;
    }
    const double v2 = Value(p2) - isoValue;
    if (v2 == 0.0 || (v1 < 0.0) != (v2 < 0.0))
    {
      result.Steps = s;
      result.Point = along(RefineCrossingOnRay(
        along, [this](const PointType & q) { return Value(q); }, isoValue, t1, v1, t2, v2));
      result.Success = true;
      return result;
    }
    t1 = t2;
    v1 = v2;
  }
  result.Steps = maximumSteps;
  return result;
}

ProjectionResult
IsoSurfaceEvaluator::NearestSurfacePoint(const PointType & point,
                                         double            isoValue,
                                         double            step,
                                         double            maximumDistance) const
{
  ProjectionResult result;
  double           start = 0.0;
  if (!BeginSearch(point, isoValue, result, start))
  {
    return result;
  }
  if (!(step > 0.0))
  {
    result.Status = GeometryStatus::Flat;
    return result;
  }
  const auto &                     directions = RayDirections();
  const unsigned int               maximumSteps = MarchSteps(maximumDistance, step);
  std::array<double, NumberOfRays> previous;
  std::array<bool, NumberOfRays>   alive;
  previous.fill(start);
  alive.fill(true);
  bool anyAlive = true;
  for (unsigned int s = 1; s <= maximumSteps && anyAlive; ++s)
  {
    anyAlive = false;
    double    best = std::numeric_limits<double>::infinity();
    PointType bestPoint = point;
    for (unsigned int r = 0; r < NumberOfRays; ++r)
    {
      if (!alive[r])
      {
        continue;
      }
      const PointType & u = directions[r];
      auto              along = [&](double t) {
        return PointType{ { point[0] + t * u[0], point[1] + t * u[1], point[2] + t * u[2] } };
      };
      const double    t2 = s * step;
      const PointType p2 = along(t2);
      if (!IsInside(p2))
      {
        alive[r] = false;
        continue;
      }
      anyAlive = true;
      const double v2 = Value(p2) - isoValue;
      const double v1 = previous[r];
      if (v2 == 0.0 || (v1 < 0.0) != (v2 < 0.0))
      {
        const double t = RefineCrossingOnRay(
          along, [this](const PointType & q) { return Value(q); }, isoValue, t2 - step, v1, t2, v2);
        if (t < best)
        {
          best = t;
          bestPoint = along(t);
        }
      }
      previous[r] = v2;
    }
    if (best < std::numeric_limits<double>::infinity())
    {
      result.Point = bestPoint;
      result.Steps = s;
      result.Success = true;
      return result;
    }
  }
  result.Steps = maximumSteps;
  result.Status = anyAlive ? GeometryStatus::Valid : GeometryStatus::Outside;
  return result;
}

} // end namespace IsoSurface
} // end namespace LinesOfCurvature
} // end namespace itk
