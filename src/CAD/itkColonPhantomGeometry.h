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
// Distance helpers shared by the colon phantom's sources (not installed).
#ifndef itkColonPhantomGeometry_h
#define itkColonPhantomGeometry_h

#include "itkColonPhantomModel.h"
#include "itkPointArithmetic.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace PhantomGenerator {
namespace PhantomGeometry {
constexpr double Pi = 3.14159265358979323846;
using P3 = std::array<double, 3>;
constexpr double TableRange = 4.0; // the fraction table covers |d| <= 4 s
constexpr int    TableSteps = 512; // entries per unit of d / s
constexpr double SkinThickness = 8.0;

inline std::uint64_t
SplitMix(std::uint64_t z)
{
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

using namespace PointArithmetic;

/** The unit vector along a; (1, 0, 0) for a zero vector. */
inline P3
Normalized(const P3 & a)
{
  const double n = Norm(a);
  return n > 0 ? Scale(a, 1.0 / n) : P3{ 1, 0, 0 };
}
/** Angle difference wrapped into (-pi, pi]. */
inline double
AngleDifference(double a, double b)
{
  double d = std::fmod(a - b, 2.0 * Pi);
  if (d > Pi)
  {
    d -= 2.0 * Pi;
  }
  else if (d <= -Pi)
  {
    d += 2.0 * Pi;
  }
  return d;
}
/** Distance from p to the segment a-b minus r (a capsule). */
inline double
CapsuleDistance(const P3 & p, const P3 & a, const P3 & b, double r)
{
  const P3     ab = Sub(b, a);
  const double l2 = Dot(ab, ab);
  const double u = l2 > 0 ? std::min(1.0, std::max(0.0, Dot(Sub(p, a), ab) / l2)) : 0.0;
  return Norm(Sub(p, Lerp(a, b, u))) - r;
}
/** Polynomial smooth minimum of two distances (blend width k mm). */
inline double
SmoothMin(double a, double b, double k)
{
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}
inline double
Smoothstep(double t)
{
  t = std::min(1.0, std::max(0.0, t));
  return t * t * (3.0 - 2.0 * t);
}
/** Approximate signed distance to an ellipse (semi-axes a, b) in the plane. */
inline double
EllipseDistance(double x, double y, double a, double b)
{
  const double k0 = std::sqrt((x / a) * (x / a) + (y / b) * (y / b));
  const double k1 = std::sqrt((x / (a * a)) * (x / (a * a)) + (y / (b * b)) * (y / (b * b)));
  return k1 > 0 ? k0 * (k0 - 1.0) / k1 : -std::min(a, b);
}

/** Conflict with a fold: near it along the colon and within its angular span (plus the object's size). */
inline bool
HitsFold(const std::vector<PhantomFold> & folds, double s, double theta, double halfSize, double radius)
{
  for (const auto & f : folds)
  {
    if (std::abs(s - f.ArcLength) < f.HalfWidth + halfSize + 1.5 &&
        std::abs(AngleDifference(theta, f.Angle)) < f.HalfSpan + (halfSize + 1.5) / radius)
    {
      return true;
    }
  }
  return false;
}
inline std::string
Triple(const P3 & p)
{
  char buffer[128];
  std::snprintf(buffer, sizeof(buffer), "[%.4f, %.4f, %.4f]", p[0], p[1], p[2]);
  return buffer;
}
inline std::string
Number(double v)
{
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.4f", v);
  return buffer;
}

/** The fraction of a blurred edge's inside at x standard deviations of the blur from it (negative inside),
 * erfc(x / sqrt 2) / 2, tabulated over |x| <= TableRange at TableSteps entries per unit. */
inline std::vector<float>
MakeEdgeTable()
{
  std::vector<float> table(2 * static_cast<std::size_t>(TableRange * TableSteps) + 2);
  for (std::size_t n = 0; n < table.size(); ++n)
  {
    const double x = static_cast<double>(n) / TableSteps - TableRange;
    table[n] = static_cast<float>(0.5 * std::erfc(x / std::sqrt(2.0)));
  }
  return table;
}
/** The tabulated edge fraction at x (linear between the entries). */
inline double
EdgeTableLookup(const std::vector<float> & table, double x)
{
  if (x <= -TableRange)
  {
    return 1.0;
  }
  if (x >= TableRange)
  {
    return 0.0;
  }
  const double f = (x + TableRange) * TableSteps;
  const auto   n = static_cast<std::size_t>(f);
  const double w = f - static_cast<double>(n);
  return table[n] + w * (table[n + 1] - table[n]);
}
/** The truth's list of folds (the members of its "folds" array). */
inline std::string
FoldsJson(const std::vector<PhantomFold> & folds)
{
  std::string s;
  for (std::size_t n = 0; n < folds.size(); ++n)
  {
    const auto & f = folds[n];
    s += std::string(n ? ",\n" : "\n") + "    {\"arc_length\": " + Number(f.ArcLength) +
         ", \"height\": " + Number(f.Height) + ", \"half_width\": " + Number(f.HalfWidth) +
         ", \"angle\": " + Number(f.Angle) + ", \"half_span\": " + Number(f.HalfSpan) +
         ", \"crest\": " + Triple(f.Crest) + "}";
  }
  return s;
}
/** The truth's centreline: every fifth sample. */
inline std::string
CentrelineJson(const std::vector<std::array<double, 3>> & centre)
{
  std::string s;
  for (std::size_t n = 0; n < centre.size(); n += 5)
  {
    s += std::string(n ? ", " : "") + Triple(centre[n]);
  }
  return s;
}

/** The noise filter of a randomized scan (itkColonPhantomNoise.cxx): an in-plane kernel of (2 RadiusXY + 1)^2
 * taps (x fastest; RadiusXY 0 and one tap for white noise) and one along z, both of unit energy. */
struct PhantomNoiseFilter
{
  std::vector<double> KernelXY{ 1.0 };
  int                 RadiusXY{ 0 };
  std::vector<double> KernelZ{ 1.0 };
};
/** The filter of the conditions' noise; sliceSigma is the standard deviation of the slice profile (mm). */
PhantomNoiseFilter
DesignPhantomNoise(const ColonPhantomConditions & conditions, double sliceSigma);
/** Adds the filtered noise (conditions' NoiseHU, white noise hashed from `seed`) to the whole volume of the
 * conditions' size (x fastest) and rounds every voxel to whole HU, with up to `workUnits` threads. */
void
AddPhantomNoise(const PhantomNoiseFilter &     noise,
                const ColonPhantomConditions & conditions,
                std::uint64_t                  seed,
                float *                        volume,
                unsigned int                   workUnits);
} // namespace PhantomGeometry
} // end namespace PhantomGenerator
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
