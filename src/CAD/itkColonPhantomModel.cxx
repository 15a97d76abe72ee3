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
#include "itkColonPhantomModel.h"
#include "itkEnumNameTable.h"
#include "itkColonPhantomGeometry.h"
#include "itkAtomicFileWriter.h"
#include "itkMacro.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace itk {
namespace LinesOfCurvature {
inline namespace PhantomGenerator {

namespace {
using namespace PhantomGeometry;

constexpr double StepZ = 1.0; // centreline sampling along z, mm
constexpr double TubeHU = 150.0;
constexpr double TubeOuterRadius = 4.0;
constexpr double TubeInnerRadius = 2.5;
} // namespace

// ----------------------------------------------------------------------------------------------------
std::uint64_t
PortableRandom::NextBits()
{
  m_State += 0x9E3779B97F4A7C15ULL;
  std::uint64_t z = m_State;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double
PortableRandom::Uniform()
{
  return static_cast<double>(NextBits() >> 11) * (1.0 / 9007199254740992.0);
}

double
PortableRandom::Uniform(double a, double b)
{
  return a + (b - a) * Uniform();
}

double
PortableRandom::Normal()
{
  return NormalFromHash(NextBits());
}

std::uint64_t
VoxelHash(std::uint64_t seed, std::int64_t i, std::int64_t j, std::int64_t k)
{
  const std::uint64_t key = (static_cast<std::uint64_t>(i + (1 << 20)) & 0x1FFFFFULL) |
                            ((static_cast<std::uint64_t>(j + (1 << 20)) & 0x1FFFFFULL) << 21) |
                            ((static_cast<std::uint64_t>(k + (1 << 20)) & 0x1FFFFFULL) << 42);
  return SplitMix(key ^ SplitMix(seed));
}

double
NormalFromHash(std::uint64_t hash)
{
  const std::uint64_t h2 = SplitMix(hash);
  const double        u1 = (static_cast<double>(hash >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  const double        u2 = static_cast<double>(h2 >> 11) * (1.0 / 9007199254740992.0);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * Pi * u2);
}

const char *
PolypShapeName(PolypShape shape)
{
  using S = PolypShape;
  static constexpr NamedEnumerator<S> names[] = {
    { S::Sessile, "sessile" }, { S::Pedunculated, "pedunculated" }, { S::Flat, "flat" }, { S::Lobulated, "lobulated" }
  };
  return NameInTable(names, shape);
}

const char *
MimicKindName(MimicKind kind)
{
  using K = MimicKind;
  static constexpr NamedEnumerator<K> names[] = {
    { K::StoolBall, "stool" },    { K::TaggedStoolBall, "tagged_stool" },   { K::FoldEnd, "fold_end" },
    { K::Bump, "bump" },          { K::RectalTube, "rectal_tube" },         { K::CoatedStool, "coated_stool" },
    { K::FoldKnob, "fold_knob" }, { K::IleocecalValve, "ileocecal_valve" }, { K::Balloon, "balloon" }
  };
  return NameInTable(names, kind);
}

// ----------------------------------------------------------------------------------------------------
ColonPhantomModel::ColonPhantomModel(const ColonPhantomParameters & parameters)
    : m_Parameters(parameters)
{
  const auto & p = m_Parameters;
  for (unsigned d = 0; d < 3; ++d)
  {
    if (p.Size[d] < 8 || p.Size[d] > 4096)
    {
      itkGenericExceptionMacro(<< "phantom size must be 8..4096 voxels along each axis, got " << p.Size[d]);
    }
    if (!(p.Spacing[d] >= 0.05 && p.Spacing[d] <= 10.0))
    {
      itkGenericExceptionMacro(<< "phantom spacing must be 0.05..10 mm, got " << p.Spacing[d]);
    }
    m_Origin[d] = -0.5 * (p.Size[d] - 1) * p.Spacing[d];
  }
  if (!(p.NoiseSigma >= 0.0 && p.NoiseSigma <= 1000.0))
  {
    itkGenericExceptionMacro(<< "phantom noise must be 0..1000 HU, got " << p.NoiseSigma);
  }
  if (!(p.NoiseCorrelation >= 0.0 && p.NoiseCorrelation <= 5.0))
  {
    itkGenericExceptionMacro(<< "phantom noise correlation must be 0..5 mm, got " << p.NoiseCorrelation);
  }
  if (!(p.EdgeBlur > 0.0 && p.EdgeBlur <= 5.0))
  {
    itkGenericExceptionMacro(<< "phantom edge blur must be in (0, 5] mm, got " << p.EdgeBlur);
  }
  if (!(p.MinimumPolypDiameter >= 1.0 && p.MinimumPolypDiameter <= p.MaximumPolypDiameter &&
        p.MaximumPolypDiameter <= 30.0))
  {
    itkGenericExceptionMacro(<< "phantom polyp diameters must satisfy 1 <= minimum <= maximum <= 30 mm, got "
                             << p.MinimumPolypDiameter << ".." << p.MaximumPolypDiameter);
  }
  if (!(p.WallThickness >= 0.5 && p.WallThickness <= 10.0))
  {
    itkGenericExceptionMacro(<< "phantom wall thickness must be 0.5..10 mm, got " << p.WallThickness);
  }
  if (!(p.FluidDepth >= 0.0 && p.FluidDepth <= 40.0))
  {
    itkGenericExceptionMacro(<< "phantom fluid depth must be 0..40 mm, got " << p.FluidDepth);
  }
  if (p.NumberOfPolyps > 100 || p.NumberOfStoolBalls > 100 || p.NumberOfBumps > 100)
  {
    itkGenericExceptionMacro(<< "phantom: at most 100 polyps, stool balls and bumps each");
  }

  const double boxVariance =
    (p.Spacing[0] * p.Spacing[0] + p.Spacing[1] * p.Spacing[1] + p.Spacing[2] * p.Spacing[2]) / 36.0;
  m_Blur = std::sqrt(p.EdgeBlur * p.EdgeBlur + boxVariance);
  m_FractionTable = MakeEdgeTable();

  // Noise: white, or smoothed in-plane by a separable Gaussian normalised to unit variance.
  m_NoiseSeed = SplitMix(p.Seed ^ 0x6E6F697365ULL);
  for (unsigned d = 0; d < 2; ++d)
  {
    auto & kernel = d == 0 ? m_NoiseKernelX : m_NoiseKernelY;
    if (p.NoiseCorrelation <= 0.0)
    {
      kernel = { 1.0 };
      continue;
    }
    const double sigma = p.NoiseCorrelation / p.Spacing[d];
    const int    radius = std::max(1, static_cast<int>(std::ceil(3.0 * sigma)));
    double       sum2 = 0.0;
    for (int n = -radius; n <= radius; ++n)
    {
      kernel.push_back(std::exp(-0.5 * n * n / (sigma * sigma)));
      sum2 += kernel.back() * kernel.back();
    }
    for (auto & w : kernel)
    {
      w /= std::sqrt(sum2);
    }
  }

  PortableRandom random(p.Seed);
  BuildCentreline(random);
  PlaceFolds(random, PhantomFoldRanges{});
  PlacePolyps(random);
  PlaceMimics(random);
  BuildBlocks();
  if (p.FluidDepth > 0.0)
  {
    // The most posterior point of the lumen wall, sampled along the centreline.
    double lowest = -1e300;
    for (std::size_t i = 0; i < m_Centre.size(); ++i)
    {
      const double r = LumenRadius(m_Arc[i]);
      const double ty = m_Tangent[i][1];
      lowest = std::max(lowest, m_Centre[i][1] + r * std::sqrt(std::max(0.0, 1.0 - ty * ty)));
    }
    m_FluidLevel = lowest - p.FluidDepth;
  }
}

double
ColonPhantomModel::LumenRadius(double s) const
{
  const double r = m_R0 + m_RAmplitude * std::sin(2.0 * Pi * s / m_RWave + m_RPhase);
  if (m_NarrowRadius <= 0.0)
  {
    return r;
  }
  // A collapsed stretch of m_NarrowRadius over m_NarrowLength, eased in and out over at least 10 mm (and at
  // least the radius lost) at each end.
  const double u = std::abs(s - m_NarrowCentre) - 0.5 * m_NarrowLength;
  const double ramp = std::max(10.0, m_R0 - m_NarrowRadius);
  const double w = u <= 0.0 ? 1.0 : Smoothstep(1.0 - u / ramp);
  return r - w * (r - m_NarrowRadius);
}

void
ColonPhantomModel::BuildCentreline(PortableRandom & random)
{
  const auto & p = m_Parameters;
  const double hx = 0.5 * p.Size[0] * p.Spacing[0];
  const double hy = 0.5 * p.Size[1] * p.Spacing[1];
  const double hz = 0.5 * p.Size[2] * p.Spacing[2];
  m_BodyA = std::min(0.92 * hx, 175.0);
  m_BodyB = std::min(0.82 * hy, 140.0);

  m_R0 = random.Uniform(23.0, 27.0);
  m_RAmplitude = std::min({ 3.0, 30.0 - m_R0, m_R0 - 20.0 }) * random.Uniform(0.5, 1.0);
  m_RWave = random.Uniform(80.0, 160.0);
  m_RPhase = random.Uniform(0.0, 2.0 * Pi);
  m_MaxRadius = m_R0 + m_RAmplitude;

  const double outer = m_MaxRadius + p.WallThickness;
  const double room[2] = { m_BodyA - SkinThickness - outer - 12.0, m_BodyB - SkinThickness - outer - 12.0 };
  if (room[0] < 0.0 || room[1] < 0.0)
  {
    itkGenericExceptionMacro(<< "phantom: a field of view of " << 2 * hx << " x " << 2 * hy
                             << " mm is too small for a colon of " << 2 * outer
                             << " mm inside a body; use a larger size or spacing");
  }
  m_Z0 = -hz + outer + 8.0;
  m_Z1 = hz - outer - 8.0;
  if (m_Z1 - m_Z0 < 60.0)
  {
    itkGenericExceptionMacro(<< "phantom: a field of view " << 2 * hz
                             << " mm long is too short for a colon segment (at least " << 60.0 + 2 * (outer + 8.0)
                             << " mm needed)");
  }
  TraceCentreline(random, room);
}

void
ColonPhantomModel::TraceCentreline(PortableRandom & random, const double room[2])
{
  for (unsigned d = 0; d < 2; ++d)
  {
    m_Wave[d] = random.Uniform(180.0, 320.0);
    const double curvatureBound = m_Wave[d] * m_Wave[d] / (4.0 * Pi * Pi * 110.0); // keeps curvature < 1/110
    m_Amp[d] = random.Uniform(0.6, 1.0) * std::min(room[d], curvatureBound);
    m_Phase[d] = random.Uniform(0.0, 2.0 * Pi);
  }
  const auto   n = static_cast<std::size_t>(std::ceil((m_Z1 - m_Z0) / StepZ)) + 1;
  const double step = (m_Z1 - m_Z0) / static_cast<double>(n - 1);
  for (std::size_t i = 0; i < n; ++i)
  {
    const double z = m_Z0 + step * static_cast<double>(i);
    P3           c{ 0, 0, z };
    P3           t{ 0, 0, 1 };
    for (unsigned d = 0; d < 2; ++d)
    {
      const double w = 2.0 * Pi / m_Wave[d];
      c[d] = m_Amp[d] * std::sin(w * z + m_Phase[d]);
      t[d] = m_Amp[d] * w * std::cos(w * z + m_Phase[d]);
    }
    m_Centre.push_back(c);
    m_Tangent.push_back(Normalized(t));
    m_Arc.push_back(i == 0 ? 0.0 : m_Arc.back() + Norm(Sub(c, m_Centre[i - 1])));
  }
  // A rotation-minimising frame: carry the normal along, projected off each new tangent.
  P3 normal{ 1, 0, 0 };
  for (std::size_t i = 0; i < n; ++i)
  {
    const P3 & t = m_Tangent[i];
    normal = Normalized(Sub(normal, Scale(t, Dot(normal, t))));
    m_Normal.push_back(normal);
    m_Binormal.push_back(Cross(t, normal));
  }
}

std::array<double, 3>
ColonPhantomModel::WallPoint(double s, double theta, std::array<double, 3> * inward) const
{
  const auto  it = std::upper_bound(m_Arc.begin(), m_Arc.end(), s);
  std::size_t i = it == m_Arc.begin() ? 0 : static_cast<std::size_t>(it - m_Arc.begin()) - 1;
  i = std::min(i, m_Arc.size() - 2);
  const double u = std::min(1.0, std::max(0.0, (s - m_Arc[i]) / (m_Arc[i + 1] - m_Arc[i])));
  const P3     c = Lerp(m_Centre[i], m_Centre[i + 1], u);
  const P3     nrm = Normalized(Lerp(m_Normal[i], m_Normal[i + 1], u));
  const P3     bin = Normalized(Lerp(m_Binormal[i], m_Binormal[i + 1], u));
  const P3     radial = Add(Scale(nrm, std::cos(theta)), Scale(bin, std::sin(theta)));
  if (inward != nullptr)
  {
    *inward = Scale(radial, -1.0);
  }
  return Add(c, Scale(radial, LumenRadius(s)));
}

double
ColonPhantomModel::ThetaOfDirection(double s, const std::array<double, 3> & direction) const
{
  const auto  it = std::upper_bound(m_Arc.begin(), m_Arc.end(), s);
  std::size_t i = it == m_Arc.begin() ? 0 : static_cast<std::size_t>(it - m_Arc.begin()) - 1;
  i = std::min(i, m_Arc.size() - 2);
  return std::atan2(Dot(direction, m_Binormal[i]), Dot(direction, m_Normal[i]));
}

void
ColonPhantomModel::PlaceFolds(PortableRandom & random, const PhantomFoldRanges & ranges)
{
  const double length = m_Arc.back();
  const double last = length - m_MaxRadius - 5.0;
  double       s = m_MaxRadius + 5.0 + random.Uniform(0.0, 15.0);
  double       theta = random.Uniform(0.0, 2.0 * Pi);
  while (s < last)
  {
    PhantomFold f;
    f.ArcLength = s;
    f.Height =
      std::min(random.Uniform(ranges.Height[0], ranges.Height[1]), ranges.MaximumHeightFraction * LumenRadius(s));
    f.HalfWidth = random.Uniform(ranges.HalfWidth[0], ranges.HalfWidth[1]);
    f.Angle = theta;
    f.HalfSpan = random.Uniform(Pi / 3.0, 2.0 * Pi / 3.0);
    P3       inward;
    const P3 wall = WallPoint(s, theta, &inward); // before inward is read: argument order is unspecified
    f.Crest = Add(wall, Scale(inward, f.Height));
    m_Folds.push_back(f);
    s += random.Uniform(ranges.Gap[0], ranges.Gap[1]);
    theta = std::fmod(theta + 2.0 * Pi / 3.0 + random.Uniform(-0.3, 0.3), 2.0 * Pi);
  }
}

double
ColonPhantomModel::FoldSum(double s, double theta, double * dds, double * ddtheta) const
{
  double sum = 0.0;
  *dds = 0.0;
  *ddtheta = 0.0;
  for (const auto & f : m_Folds)
  {
    const double ds = s - f.ArcLength;
    if (std::abs(ds) >= f.HalfWidth)
    {
      continue;
    }
    const double a = AngleDifference(theta, f.Angle);
    const double u = a / f.HalfSpan;
    if (std::abs(u) >= 1.0)
    {
      continue;
    }
    // Envelope across the circumference: full height in the middle, tapering over the last 30 %.
    const double t = (1.0 - std::abs(u)) / 0.3;
    const double envelope = Smoothstep(t);
    const double denvelope = t < 1.0 ? 6.0 * t * (1.0 - t) * (-(u > 0 ? 1.0 : -1.0) / 0.3) / f.HalfSpan : 0.0;
    // Profile along the colon: a raised cosine of half-width HalfWidth.
    const double profile = 0.5 * (1.0 + std::cos(Pi * ds / f.HalfWidth));
    const double dprofile = -0.5 * Pi / f.HalfWidth * std::sin(Pi * ds / f.HalfWidth);
    sum += f.Height * envelope * profile;
    *dds += f.Height * envelope * dprofile;
    *ddtheta += f.Height * denvelope * profile;
  }
  return sum;
}

bool
ColonPhantomModel::IsFree(const std::array<double, 3> & c, double radius) const
{
  for (const auto & o : m_Objects)
  {
    double d;
    if (o.Type == 3)
    {
      d = CapsuleDistance(c, o.C, o.E, o.Radius);
    }
    else
    {
      const P3 centre = Scale(Add(o.Lo, o.Hi), 0.5);
      d = Norm(Sub(c, centre)) - 0.5 * Norm(Sub(o.Hi, o.Lo)) / std::sqrt(3.0);
    }
    if (d < radius + 2.0)
    {
      return false;
    }
  }
  return true;
}


void
ColonPhantomModel::PlacePolyps(PortableRandom & random)
{
  const auto & p = m_Parameters;
  const double length = m_Arc.back();
  // The rectal tube first: it lies near the inferior end, off the axis towards the posterior wall.
  if (p.RectalTube)
  {
    const double sEnd = std::min(random.Uniform(40.0, 60.0), 0.5 * length);
    const P3     posterior{ 0, 1, 0 };
    P3           inwardA, inwardB;
    const double thetaA = ThetaOfDirection(0.0, posterior);
    const double thetaB = ThetaOfDirection(sEnd, posterior);
    const P3     wallA = WallPoint(0.0, thetaA, &inwardA);
    const P3     wallB = WallPoint(sEnd, thetaB, &inwardB);
    Object       o;
    o.Type = 3;
    o.C = Add(wallA, Scale(inwardA, 0.75 * LumenRadius(0.0)));
    o.E = Add(wallB, Scale(inwardB, 0.75 * LumenRadius(sEnd)));
    o.Radius = TubeOuterRadius;
    o.Radius2 = TubeInnerRadius;
    o.HU = TubeHU;
    for (unsigned d = 0; d < 3; ++d)
    {
      o.Lo[d] = std::min(o.C[d], o.E[d]) - TubeOuterRadius - 4.0 * m_Blur - 1.0;
      o.Hi[d] = std::max(o.C[d], o.E[d]) + TubeOuterRadius + 4.0 * m_Blur + 1.0;
    }
    m_Objects.push_back(o);
    PhantomMimic m;
    m.Kind = MimicKind::RectalTube;
    m.Centre = o.C;
    m.End = o.E;
    m.Diameter = 2.0 * TubeOuterRadius;
    m.HU = TubeHU;
    m_Mimics.push_back(m);
  }

  for (unsigned n = 0; n < p.NumberOfPolyps; ++n)
  {
    bool placed = false;
    for (int attempt = 0; attempt < 2000 && !placed; ++attempt)
    {
      const double     u = random.Uniform();
      const PolypShape shape = u < 0.5 ? PolypShape::Sessile : (u < 0.75 ? PolypShape::Pedunculated : PolypShape::Flat);
      double           diameter = random.Uniform(p.MinimumPolypDiameter, p.MaximumPolypDiameter);
      if (shape != PolypShape::Sessile)
      {
        diameter = std::max(diameter, std::min(5.0, p.MaximumPolypDiameter));
      }
      const double s = random.Uniform(m_MaxRadius + 5.0, length - m_MaxRadius - 5.0);
      const double theta = random.Uniform(0.0, 2.0 * Pi);
      const double rho = 0.5 * diameter;
      P3           axis;
      const P3     base = WallPoint(s, theta, &axis);

      Object       o;
      PhantomPolyp polyp;
      polyp.Shape = shape;
      polyp.Diameter = diameter;
      polyp.Base = base;
      polyp.Axis = axis;
      o.HU = p.PolypHU;
      double extent = rho; // bounding radius about the truth centre
      if (shape == PolypShape::Sessile)
      {
        const double offset = random.Uniform(-0.2, 0.2) * rho;
        o.Type = 0;
        o.C = Add(base, Scale(axis, offset));
        o.Radius = rho;
        polyp.Height = rho + offset;
        polyp.Centre = Add(base, Scale(axis, 0.5 * polyp.Height));
        extent = rho * 1.6;
      }
      else if (shape == PolypShape::Pedunculated)
      {
        const double stalk = random.Uniform(0.8, 1.5) * rho;
        o.Type = 2;
        o.C = Add(base, Scale(axis, stalk + rho));
        o.E = Sub(base, Scale(axis, 2.0));
        o.Radius = rho;
        o.Radius2 = std::max(1.2, 0.3 * rho);
        polyp.Height = stalk + 2.0 * rho;
        polyp.Centre = o.C;
        extent = std::max(rho, 0.5 * polyp.Height) + 0.5 * polyp.Height;
      }
      else
      {
        const double height = random.Uniform(2.0, 2.8);
        o.Type = 1;
        o.C = base;
        o.Axis = axis;
        o.Radius = rho;
        o.Radius2 = height;
        polyp.Height = height;
        polyp.Centre = Add(base, Scale(axis, 0.5 * height));
        extent = rho + 0.5 * height;
      }
      if (HitsFold(m_Folds, s, theta, rho, LumenRadius(s)) || !IsFree(polyp.Centre, extent))
      {
        continue;
      }
      const double margin = 4.0 * m_Blur + 1.0;
      for (unsigned d = 0; d < 3; ++d)
      {
        o.Lo[d] = polyp.Centre[d] - extent - margin;
        o.Hi[d] = polyp.Centre[d] + extent + margin;
      }
      polyp.Id = static_cast<int>(m_Polyps.size()) + 1;
      m_Polyps.push_back(polyp);
      m_Objects.push_back(o);
      placed = true;
    }
    if (!placed)
    {
      itkGenericExceptionMacro(<< "phantom: cannot place " << p.NumberOfPolyps << " polyps on a colon segment of "
                               << static_cast<int>(length) << " mm; use a larger size or fewer polyps");
    }
  }
}

void
ColonPhantomModel::PlaceMimics(PortableRandom & random)
{
  const auto & p = m_Parameters;
  const double length = m_Arc.back();
  const double margin = 4.0 * m_Blur + 1.0;
  auto         box = [margin](Object & o, const P3 & c, double extent) {
    for (unsigned d = 0; d < 3; ++d)
    {
      o.Lo[d] = c[d] - extent - margin;
      o.Hi[d] = c[d] + extent + margin;
    }
  };
  // Stool balls rest on the dependent (posterior, +y in LPS) wall; every second one is tagged.
  for (unsigned n = 0; n < p.NumberOfStoolBalls; ++n)
  {
    for (int attempt = 0; attempt < 500; ++attempt)
    {
      const double diameter = random.Uniform(4.0, 10.0);
      const double s = random.Uniform(m_MaxRadius + 5.0, length - m_MaxRadius - 5.0);
      const double theta = ThetaOfDirection(s, { 0, 1, 0 }) + random.Uniform(-0.6, 0.6);
      const bool   tagged = n % 2 == 1;
      const double hu = tagged ? random.Uniform(300.0, 600.0) : random.Uniform(-50.0, 50.0);
      P3           axis;
      const P3     base = WallPoint(s, theta, &axis);
      const P3     centre = Add(base, Scale(axis, 0.85 * 0.5 * diameter));
      if (HitsFold(m_Folds, s, theta, 0.5 * diameter, LumenRadius(s)) || !IsFree(centre, 0.5 * diameter))
      {
        continue;
      }
      Object o;
      o.Type = 0;
      o.C = centre;
      o.Radius = 0.5 * diameter;
      o.HU = hu;
      box(o, centre, o.Radius);
      m_Objects.push_back(o);
      PhantomMimic m;
      m.Kind = tagged ? MimicKind::TaggedStoolBall : MimicKind::StoolBall;
      m.Centre = centre;
      m.Diameter = diameter;
      m.HU = hu;
      m_Mimics.push_back(m);
      break;
    }
  }
  // Low broad bumps of the wall.
  for (unsigned n = 0; n < p.NumberOfBumps; ++n)
  {
    for (int attempt = 0; attempt < 500; ++attempt)
    {
      const double diameter = random.Uniform(8.0, 16.0);
      const double height = random.Uniform(1.0, 2.0);
      const double s = random.Uniform(m_MaxRadius + 5.0, length - m_MaxRadius - 5.0);
      const double theta = random.Uniform(0.0, 2.0 * Pi);
      P3           axis;
      const P3     base = WallPoint(s, theta, &axis);
      const P3     centre = Add(base, Scale(axis, 0.5 * height));
      if (HitsFold(m_Folds, s, theta, 0.5 * diameter, LumenRadius(s)) || !IsFree(centre, 0.5 * diameter))
      {
        continue;
      }
      Object o;
      o.Type = 1;
      o.C = base;
      o.Axis = axis;
      o.Radius = 0.5 * diameter;
      o.Radius2 = height;
      o.HU = p.SoftTissueHU;
      box(o, centre, o.Radius + 0.5 * height);
      m_Objects.push_back(o);
      PhantomMimic m;
      m.Kind = MimicKind::Bump;
      m.Centre = centre;
      m.Diameter = diameter;
      m.HU = p.SoftTissueHU;
      m_Mimics.push_back(m);
      break;
    }
  }
  // The two ends of every fold, where its crescent has tapered to half its height.
  for (const auto & f : m_Folds)
  {
    for (int side = -1; side <= 1; side += 2)
    {
      P3           inward;
      const double theta = f.Angle + side * 0.85 * f.HalfSpan;
      const P3     wall = WallPoint(f.ArcLength, theta, &inward);
      PhantomMimic m;
      m.Kind = MimicKind::FoldEnd;
      m.Centre = Add(wall, Scale(inward, 0.25 * f.Height));
      m.Diameter = 2.0 * f.HalfWidth;
      m.HU = p.SoftTissueHU;
      m_Mimics.push_back(m);
    }
  }
  for (std::size_t n = 0; n < m_Mimics.size(); ++n)
  {
    m_Mimics[n].Id = static_cast<int>(n) + 1;
  }
}

std::size_t
ColonPhantomModel::NearestSegmentBruteForce(const std::array<double, 3> & p, double * distance) const
{
  const std::size_t segments = m_Centre.size() - 1;
  const double      step = (m_Z1 - m_Z0) / static_cast<double>(segments);
  const long        start =
    std::min(static_cast<long>(segments) - 1, std::max(0L, static_cast<long>(std::floor((p[2] - m_Z0) / step))));
  double      best = std::numeric_limits<double>::max();
  std::size_t bestIndex = static_cast<std::size_t>(start);
  // Segments are ordered along z: walk out from the one at p's height until z alone is farther than the best.
  for (int direction = -1; direction <= 1; direction += 2)
  {
    for (long i = direction < 0 ? start : start + 1; i >= 0 && i < static_cast<long>(segments); i += direction)
    {
      const auto   n = static_cast<std::size_t>(i);
      const double dz = std::min(std::abs(m_Centre[n][2] - p[2]), std::abs(m_Centre[n + 1][2] - p[2]));
      if ((m_Centre[n][2] - p[2]) * (m_Centre[n + 1][2] - p[2]) > 0 && dz > best)
      {
        break;
      }
      const double d = CapsuleDistance(p, m_Centre[n], m_Centre[n + 1], 0.0);
      if (d < best)
      {
        best = d;
        bestIndex = n;
      }
    }
  }
  *distance = best;
  return bestIndex;
}

void
ColonPhantomModel::BuildBlocks()
{
  const auto & p = m_Parameters;
  const long   bs[3] = { 8, 8, 4 };
  for (unsigned d = 0; d < 3; ++d)
  {
    m_Blocks[d] = (static_cast<long>(p.Size[d]) + bs[d] - 1) / bs[d];
  }
  m_BlockHint.assign(static_cast<std::size_t>(m_Blocks[0] * m_Blocks[1] * m_Blocks[2]), -1);
  const double halfDiagonal = 0.5 * std::sqrt(std::pow(bs[0] * p.Spacing[0], 2) + std::pow(bs[1] * p.Spacing[1], 2) +
                                              std::pow(bs[2] * p.Spacing[2], 2));
  const double reach = m_MaxRadius + p.WallThickness + 4.0 * m_Blur + 1.0 + halfDiagonal;
  for (long kb = 0; kb < m_Blocks[2]; ++kb)
  {
    const double z = m_Origin[2] + p.Spacing[2] * (std::min(kb * bs[2] + 0.5 * (bs[2] - 1), p.Size[2] - 1.0));
    // The centreline's x-y box over the heights within reach of this layer of blocks.
    double lo[2] = { 1e300, 1e300 }, hi[2] = { -1e300, -1e300 };
    for (const auto & c : m_Centre)
    {
      if (std::abs(c[2] - z) <= reach)
      {
        for (unsigned d = 0; d < 2; ++d)
        {
          lo[d] = std::min(lo[d], c[d]);
          hi[d] = std::max(hi[d], c[d]);
        }
      }
    }
    if (lo[0] > hi[0])
    {
      continue;
    }
    for (long jb = 0; jb < m_Blocks[1]; ++jb)
    {
      const double y = m_Origin[1] + p.Spacing[1] * (std::min(jb * bs[1] + 0.5 * (bs[1] - 1), p.Size[1] - 1.0));
      for (long ib = 0; ib < m_Blocks[0]; ++ib)
      {
        const double x = m_Origin[0] + p.Spacing[0] * (std::min(ib * bs[0] + 0.5 * (bs[0] - 1), p.Size[0] - 1.0));
        const double gx = std::max({ 0.0, lo[0] - x, x - hi[0] });
        const double gy = std::max({ 0.0, lo[1] - y, y - hi[1] });
        if (gx * gx + gy * gy > reach * reach)
        {
          continue;
        }
        double            distance = 0.0;
        const std::size_t segment = NearestSegmentBruteForce({ x, y, z }, &distance);
        if (distance <= reach)
        {
          m_BlockHint[static_cast<std::size_t>((kb * m_Blocks[1] + jb) * m_Blocks[0] + ib)] =
            static_cast<std::int32_t>(segment);
        }
      }
    }
  }
}

ColonPhantomModel::TubePoint
ColonPhantomModel::Tube(const std::array<double, 3> & p, std::size_t & hint) const
{
  const std::size_t segments = m_Centre.size() - 1;
  auto              squared = [&](std::size_t i, double * u) {
    const P3     ab = Sub(m_Centre[i + 1], m_Centre[i]);
    const double t = std::min(1.0, std::max(0.0, Dot(Sub(p, m_Centre[i]), ab) / Dot(ab, ab)));
    *u = t;
    const P3 v = Sub(p, Lerp(m_Centre[i], m_Centre[i + 1], t));
    return Dot(v, v);
  };
  std::size_t i = std::min(hint, segments - 1);
  double      u = 0.0;
  double      best = squared(i, &u);
  for (;;)
  {
    double       uPrev = 0.0, uNext = 0.0;
    const double dPrev = i > 0 ? squared(i - 1, &uPrev) : 1e300;
    const double dNext = i + 1 < segments ? squared(i + 1, &uNext) : 1e300;
    if (dPrev < best && dPrev <= dNext)
    {
      --i;
      best = dPrev;
      u = uPrev;
    }
    else if (dNext < best)
    {
      ++i;
      best = dNext;
      u = uNext;
    }
    else
    {
      break;
    }
  }
  hint = i;
  TubePoint t;
  const P3  q = Lerp(m_Centre[i], m_Centre[i + 1], u);
  const P3  v = Sub(p, q);
  const P3  nrm = Lerp(m_Normal[i], m_Normal[i + 1], u);
  const P3  bin = Lerp(m_Binormal[i], m_Binormal[i + 1], u);
  t.R = std::sqrt(best);
  t.S = m_Arc[i] + u * (m_Arc[i + 1] - m_Arc[i]);
  t.Theta = std::atan2(Dot(v, bin), Dot(v, nrm));
  t.Cap = (i == 0 && u <= 0.0) || (i + 1 == segments && u >= 1.0);
  t.Segment = i;
  t.U = u;
  return t;
}

double
ColonPhantomModel::Fraction(double d) const
{
  return EdgeTableLookup(m_FractionTable, d / m_Blur);
}

double
ColonPhantomModel::ObjectDistance(const Object & o, const std::array<double, 3> & p) const
{
  switch (o.Type)
  {
    case 0:
      return Norm(Sub(p, o.C)) - o.Radius;
    case 1: {
      const P3     v = Sub(p, o.C);
      const double along = Dot(v, o.Axis);
      const double across2 = std::max(0.0, Dot(v, v) - along * along);
      const double a = o.Radius, h = o.Radius2;
      const double k0 = std::sqrt(across2 / (a * a) + along * along / (h * h));
      const double k1 = std::sqrt(across2 / (a * a * a * a) + along * along / (h * h * h * h));
      return k1 > 0 ? k0 * (k0 - 1.0) / k1 : -std::min(a, h);
    }
    case 2:
      return SmoothMin(Norm(Sub(p, o.C)) - o.Radius, CapsuleDistance(p, o.E, o.C, o.Radius2), 1.5);
    default:
      return CapsuleDistance(p, o.C, o.E, o.Radius);
  }
}

double
ColonPhantomModel::ValueAt(const std::array<double, 3> & p, bool nearColon, std::size_t hint) const
{
  const auto & par = m_Parameters;
  double       v = par.AirHU;
  const double body = EllipseDistance(p[0], p[1], m_BodyA, m_BodyB);
  if (body < TableRange * m_Blur)
  {
    v += Fraction(body) * (par.SoftTissueHU - v);
    v += Fraction(body + SkinThickness) * (par.FatHU - v);
  }
  if (!nearColon)
  {
    return v;
  }
  const TubePoint t = Tube(p, hint);
  const double    radius = LumenRadius(t.S);
  const double    outer = radius + par.WallThickness;
  if (t.R >= outer + TableRange * m_Blur)
  {
    return v;
  }
  v += Fraction(t.R - outer) * (par.SoftTissueHU - v);
  double       dds = 0.0, ddtheta = 0.0;
  const double folds = t.Cap ? 0.0 : FoldSum(t.S, t.Theta, &dds, &ddtheta);
  const double rt = std::max(t.R, 1.0);
  const double slope = std::sqrt(1.0 + dds * dds + (ddtheta / rt) * (ddtheta / rt));
  const double lumen = Fraction((t.R - (radius - folds)) / slope);
  v += lumen * (par.AirHU - v);
  if (p[1] > m_FluidLevel - TableRange * m_Blur)
  {
    // the fluid takes the place of the lumen's air (not of the wall): the voxel mixes the materials linearly
    v += lumen * Fraction(m_FluidLevel - p[1]) * (par.FluidHU - par.AirHU);
  }
  const double clip = t.R - radius - 0.5 * par.WallThickness; // objects stay in the lumen and inner wall
  for (const auto & o : m_Objects)
  {
    if (p[0] < o.Lo[0] || p[0] > o.Hi[0] || p[1] < o.Lo[1] || p[1] > o.Hi[1] || p[2] < o.Lo[2] || p[2] > o.Hi[2])
    {
      continue;
    }
    if (o.Type == 3)
    {
      v += Fraction(CapsuleDistance(p, o.C, o.E, o.Radius)) * (o.HU - v);
      v += Fraction(CapsuleDistance(p, o.C, o.E, o.Radius2)) * (par.AirHU - v); // closed: air inside even in fluid
    }
    else
    {
      v += Fraction(std::max(ObjectDistance(o, p), clip)) * (o.HU - v);
    }
  }
  return v;
}

double
ColonPhantomModel::EvaluateNoiseFree(const std::array<double, 3> & point) const
{
  double            distance = 0.0;
  const std::size_t segment = NearestSegmentBruteForce(point, &distance);
  if (m_Scene)
  {
    return SceneValueAt(point, true, segment);
  }
  const bool near = distance < m_MaxRadius + m_Parameters.WallThickness + TableRange * m_Blur + 1.0;
  return ValueAt(point, near, segment);
}

void
ColonPhantomModel::FillRow(long i0, long j, long k, long count, float * out) const
{
  const auto & par = m_Parameters;
  if (m_Scene)
  {
    // Any direction cosines: the physical point of each voxel; the blocks are those of the index grid.
    const long kb = k / 4, jb = j / 8;
    P3         p0, step;
    for (unsigned r = 0; r < 3; ++r)
    {
      p0[r] = m_Origin[r] + m_Direction[r * 3 + 1] * par.Spacing[1] * static_cast<double>(j) +
              m_Direction[r * 3 + 2] * par.Spacing[2] * static_cast<double>(k) +
              m_Direction[r * 3] * par.Spacing[0] * static_cast<double>(i0);
      step[r] = m_Direction[r * 3] * par.Spacing[0];
    }
    for (long n = 0; n < count; ++n)
    {
      const std::int32_t hint =
        m_BlockHint[static_cast<std::size_t>((kb * m_Blocks[1] + jb) * m_Blocks[0] + (i0 + n) / 8)];
      out[n] = static_cast<float>(SceneValueAt(
        Add(p0, Scale(step, static_cast<double>(n))), hint >= 0, hint >= 0 ? static_cast<std::size_t>(hint) : 0));
    }
    return;
  }
  const long   jb = j / 8, kb = k / 4;
  const double y = m_Origin[1] + par.Spacing[1] * static_cast<double>(j);
  const double z = m_Origin[2] + par.Spacing[2] * static_cast<double>(k);
  for (long n = 0; n < count; ++n)
  {
    const long         i = i0 + n;
    const std::int32_t hint = m_BlockHint[static_cast<std::size_t>((kb * m_Blocks[1] + jb) * m_Blocks[0] + i / 8)];
    const P3           p{ m_Origin[0] + par.Spacing[0] * static_cast<double>(i), y, z };
    out[n] = static_cast<float>(ValueAt(p, hint >= 0, hint >= 0 ? static_cast<std::size_t>(hint) : 0));
  }
  if (par.NoiseSigma <= 0.0)
  {
    return;
  }
  if (m_NoiseKernelX.size() == 1 && m_NoiseKernelY.size() == 1)
  {
    for (long n = 0; n < count; ++n)
    {
      out[n] += static_cast<float>(par.NoiseSigma * NormalFromHash(VoxelHash(m_NoiseSeed, i0 + n, j, k)));
    }
    return;
  }
  // Correlated noise: white noise of the neighbouring rows, smoothed along y then along x.
  const long          rx = static_cast<long>(m_NoiseKernelX.size() / 2);
  const long          ry = static_cast<long>(m_NoiseKernelY.size() / 2);
  std::vector<double> column(static_cast<std::size_t>(count + 2 * rx), 0.0);
  for (long dy = -ry; dy <= ry; ++dy)
  {
    const double w = m_NoiseKernelY[static_cast<std::size_t>(dy + ry)];
    for (long n = 0; n < count + 2 * rx; ++n)
    {
      column[static_cast<std::size_t>(n)] += w * NormalFromHash(VoxelHash(m_NoiseSeed, i0 + n - rx, j + dy, k));
    }
  }
  for (long n = 0; n < count; ++n)
  {
    double sum = 0.0;
    for (long dx = -rx; dx <= rx; ++dx)
    {
      sum += m_NoiseKernelX[static_cast<std::size_t>(dx + rx)] * column[static_cast<std::size_t>(n + dx + rx)];
    }
    out[n] += static_cast<float>(par.NoiseSigma * sum);
  }
}

// ----------------------------------------------------------------------------------------------------

std::string
ColonPhantomModel::TruthJson() const
{
  if (m_Scene)
  {
    return SceneTruthJson();
  }
  const auto & p = m_Parameters;
  std::string  s = "{\n";
  s += "  \"generator\": \"itk::ColonPhantomImageSource\",\n";
  s += "  \"seed\": " + std::to_string(p.Seed) + ",\n";
  s += "  \"size\": [" + std::to_string(p.Size[0]) + ", " + std::to_string(p.Size[1]) + ", " +
       std::to_string(p.Size[2]) + "],\n";
  s += "  \"spacing\": " + Triple(p.Spacing) + ",\n";
  s += "  \"origin\": " + Triple(m_Origin) + ",\n";
  s += "  \"direction\": [1, 0, 0, 0, 1, 0, 0, 0, 1],\n";
  s += "  \"noise_hu\": " + Number(p.NoiseSigma) + ",\n";
  s += "  \"noise_correlation_mm\": " + Number(p.NoiseCorrelation) + ",\n";
  s += "  \"edge_blur_mm\": " + Number(p.EdgeBlur) + ",\n";
  s += "  \"hu\": {\"air\": " + Number(p.AirHU) + ", \"fat\": " + Number(p.FatHU) +
       ", \"soft_tissue\": " + Number(p.SoftTissueHU) + ", \"polyp\": " + Number(p.PolypHU) + "},\n";
  s += "  \"lumen_radius_mm\": [" + Number(m_R0 - m_RAmplitude) + ", " + Number(m_R0 + m_RAmplitude) + "],\n";
  s += "  \"wall_thickness_mm\": " + Number(p.WallThickness) + ",\n";
  s += "  \"polyps\": [";
  for (std::size_t n = 0; n < m_Polyps.size(); ++n)
  {
    const auto & q = m_Polyps[n];
    s += std::string(n ? ",\n" : "\n") + "    {\"id\": " + std::to_string(q.Id) + ", \"shape\": \"" +
         PolypShapeName(q.Shape) + "\", \"centre\": " + Triple(q.Centre) + ", \"diameter\": " + Number(q.Diameter) +
         ", \"height\": " + Number(q.Height) + ", \"base\": " + Triple(q.Base) + ", \"axis\": " + Triple(q.Axis) +
         ", \"submerged\": " + (q.Centre[1] > m_FluidLevel ? "true" : "false") + "}";
  }
  s += "\n  ],\n  \"fluid_level_y\": " + (p.FluidDepth > 0.0 ? Number(m_FluidLevel) : std::string("null")) +
       ",\n  \"fluid_hu\": " + Number(p.FluidHU) + ",\n  \"mimics\": [";
  for (std::size_t n = 0; n < m_Mimics.size(); ++n)
  {
    const auto & m = m_Mimics[n];
    s += std::string(n ? ",\n" : "\n") + "    {\"id\": " + std::to_string(m.Id) + ", \"kind\": \"" +
         MimicKindName(m.Kind) + "\", \"centre\": " + Triple(m.Centre) + ", \"diameter\": " + Number(m.Diameter) +
         ", \"hu\": " + Number(m.HU);
    if (m.Kind == MimicKind::RectalTube)
    {
      s += ", \"end\": " + Triple(m.End);
    }
    s += "}";
  }
  s += "\n  ],\n  \"folds\": [" + FoldsJson(m_Folds);
  s += "\n  ],\n  \"centreline\": [" + CentrelineJson(m_Centre);
  s += "]\n}\n";
  return s;
}

void
ColonPhantomModel::WriteTruthJson(const std::string & fileName) const
{
  WriteTextFileAtomically(fileName, TruthJson());
}

} // end namespace PhantomGenerator
} // end namespace LinesOfCurvature
} // end namespace itk
