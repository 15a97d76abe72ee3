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
// The randomized phantom family: the scene built from ColonPhantomConditions (objects, anisotropic blur with
// the sharp kernel's overshoot) and its CT-like noise.  The default phantom does not come here.
#include "itkColonPhantomGeometry.h"
#include "itkColonPhantomModel.h"
#include "itkJsonValue.h"
#include "itkMacro.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace itk {
namespace LinesOfCurvature {
inline namespace PhantomGenerator {

namespace {
using namespace PhantomGeometry;

constexpr double FwhmPerSigma = 2.3548200450309493;

/** One solid piece of an object. */
struct Primitive
{
  enum class Kind
  {
    Sphere,
    Ellipsoid,
    Capsule,
    Blob // a sphere with its radius perturbed by three low-order terms
  };
  Kind              Type{ Kind::Sphere };
  P3                C{};                   // centre; capsule: first end
  P3                E{};                   // capsule: second end
  std::array<P3, 3> Axes{};                // ellipsoid / blob frame
  P3                Semi{};                // ellipsoid semi-axes
  double            R{ 0 };                // sphere, blob, capsule radius
  P3                Wobble{ { 0, 0, 0 } }; // blob perturbation amplitudes (relative)
};

double
PrimitiveDistance(const Primitive & q, const P3 & p)
{
  switch (q.Type)
  {
    case Primitive::Kind::Sphere:
      return Norm(Sub(p, q.C)) - q.R;
    case Primitive::Kind::Capsule:
      return CapsuleDistance(p, q.C, q.E, q.R);
    case Primitive::Kind::Ellipsoid: {
      const P3 v = Sub(p, q.C);
      double   k0 = 0.0, k1 = 0.0;
      for (unsigned a = 0; a < 3; ++a)
      {
        const double x = Dot(v, q.Axes[a]);
        k0 += x * x / (q.Semi[a] * q.Semi[a]);
        k1 += x * x / (q.Semi[a] * q.Semi[a] * q.Semi[a] * q.Semi[a]);
      }
      k0 = std::sqrt(k0);
      k1 = std::sqrt(k1);
      return k1 > 0 ? k0 * (k0 - 1.0) / k1 : -std::min({ q.Semi[0], q.Semi[1], q.Semi[2] });
    }
    case Primitive::Kind::Blob: {
      const P3     v = Sub(p, q.C);
      const double r = Norm(v);
      if (r <= 0.0)
      {
        return -q.R;
      }
      const double x = Dot(v, q.Axes[0]) / r, y = Dot(v, q.Axes[1]) / r, z = Dot(v, q.Axes[2]) / r;
      const double shape =
        1.0 + q.Wobble[0] * (x * x - 1.0 / 3.0) + q.Wobble[1] * (y * y * y - 0.6 * y) + q.Wobble[2] * x * z;
      return (r - q.R * shape) / (1.0 + std::abs(q.Wobble[0]) + std::abs(q.Wobble[1]) + std::abs(q.Wobble[2]));
    }
  }
  return 1e300;
}

/** Bounding radius of a primitive about its centre (capsules: about either end). */
double
PrimitiveExtent(const Primitive & q)
{
  switch (q.Type)
  {
    case Primitive::Kind::Ellipsoid:
      return std::max({ q.Semi[0], q.Semi[1], q.Semi[2] });
    case Primitive::Kind::Blob:
      return q.R * (1.0 + std::abs(q.Wobble[0]) + std::abs(q.Wobble[1]) + std::abs(q.Wobble[2]));
    default:
      return q.R;
  }
}

/** Smooth minimum and the weight of b in its gradient (gradient = (1 - w) grad a + w grad b). */
inline double
BlendMin(double a, double b, double k, double * wb)
{
  if (k <= 0.0)
  {
    *wb = b < a ? 1.0 : 0.0;
    return std::min(a, b);
  }
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  *wb = a < b ? 0.5 * h : 1.0 - 0.5 * h;
  return std::min(a, b) - h * h * k * 0.25;
}

/** A rotation from a unit quaternion (w, x, y, z): its three columns. */
std::array<P3, 3>
RotationAxes(const std::array<double, 4> & q)
{
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return { { { 1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y) },
             { 2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x) },
             { 2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y) } } };
}

/** Two unit vectors completing `n` to an orthonormal frame. */
void
Complete(const P3 & n, P3 * a, P3 * b)
{
  const P3 helper = std::abs(n[0]) < 0.8 ? P3{ 1, 0, 0 } : P3{ 0, 1, 0 };
  *a = Normalized(Cross(n, helper));
  *b = Cross(n, *a);
}

P3
RandomUnit(PortableRandom & random)
{
  return Normalized({ random.Normal(), random.Normal(), random.Normal() });
}

double
EdgeFraction(double x)
{
  return 0.5 * std::erfc(x / std::sqrt(2.0));
}

/** The sharp kernel (1 + a) G(s) - a G(2 s): the overshoot of its edge response. */
double
OvershootOf(double a)
{
  double best = 0.0;
  for (double x = 0.0; x < 12.0; x += 0.01)
  {
    best = std::max(best, (1.0 + a) * EdgeFraction(-x) - a * EdgeFraction(-0.5 * x) - 1.0);
  }
  return best;
}

/** FWHM of the line spread (1 + a) g(x; 1) - a g(x; 2). */
double
UnitFwhm(double a)
{
  const auto   lsf = [a](double x) { return (1.0 + a) * std::exp(-0.5 * x * x) - 0.5 * a * std::exp(-0.125 * x * x); };
  const double half = 0.5 * lsf(0.0);
  double       lo = 0.0, hi = 4.0;
  for (int n = 0; n < 60; ++n)
  {
    const double mid = 0.5 * (lo + hi);
    (lsf(mid) > half ? lo : hi) = mid;
  }
  return lo + hi;
}

Primitive
SpherePart(const P3 & centre, double r)
{
  Primitive q;
  q.Type = Primitive::Kind::Sphere;
  q.C = centre;
  q.R = r;
  return q;
}

Primitive
EllipsoidPart(const P3 & centre, const std::array<P3, 3> & axes, const P3 & semi)
{
  Primitive q;
  q.Type = Primitive::Kind::Ellipsoid;
  q.C = centre;
  q.Axes = axes;
  q.Semi = semi;
  return q;
}

Primitive
CapsulePart(const P3 & a, const P3 & b, double r)
{
  Primitive q;
  q.Type = Primitive::Kind::Capsule;
  q.C = a;
  q.E = b;
  q.R = r;
  return q;
}
} // namespace

// ----------------------------------------------------------------------------------------------------
struct ColonPhantomModel::Scene
{
  enum class Clip
  {
    Colon, // stays within the lumen and the inner half of the wall
    None,  // anywhere (the rectal tube, which leaves the colon)
    Inside // stays Inset mm inside the layer Parent
  };
  /** One painted object: a smooth union of primitives at one attenuation. */
  struct Layer
  {
    std::vector<Primitive> Parts;
    double                 Blend{ 0 }; // smooth-union width of the parts, mm
    double                 HU{ 0 };
    Clip                   ClipMode{ Clip::Colon };
    int                    Parent{ -1 };
    double                 Inset{ 0 };
    double                 Fillet{ 0 }; // > 0: joined to the wall by a fillet of this radius (the wall's own surface)
    double                 CoatHU{ 0 }, CoatThickness{ 0 }, CoatCos{ 2 }; // coated cap: where the direction from
    P3                     CoatAxis{}, CoatCentre{}; // CoatCentre is within acos(CoatCos) of CoatAxis
    P3                     Lo{}, Hi{};
  };

  ColonPhantomConditions Conditions;
  double                 S1{ 1 }, S2{ 1 }, Sz{ 1 }, A{ 0 }; // blur sigmas (mm) and the sharp kernel's surround weight
  bool                   Isotropic{ false };                // the normal does not matter
  double                 Reach{ 4 };                        // beyond this distance an edge is fully on one side
  P3                     SliceAxis{ { 0, 0, 1 } };
  std::vector<Layer>     Layers;
  std::vector<int>       Free; // the layers with Clip::None, also painted far from the colon
  std::vector<std::pair<P3, double>> Occupied;
  std::vector<float>                 Table;
  PhantomNoiseFilter                 Noise;

  double
  Fraction(double x) const
  {
    return EdgeTableLookup(Table, x);
  }
  /** Fraction of the inside of an edge at signed distance d (negative inside) whose unit normal is n. */
  double
  Edge(double d, const P3 & n) const
  {
    if (d >= Reach)
    {
      return 0.0;
    }
    if (d <= -Reach)
    {
      return 1.0;
    }
    const double c2 = Isotropic ? 0.0 : std::min(1.0, Dot(n, SliceAxis) * Dot(n, SliceAxis));
    const double s1 = std::sqrt(S1 * S1 + (Sz * Sz - S1 * S1) * c2);
    double       e = Fraction(d / s1);
    if (A > 0.0)
    {
      const double s2 = std::sqrt(S2 * S2 + (Sz * Sz - S2 * S2) * c2);
      e = (1.0 + A) * e - A * Fraction(d / s2);
    }
    return e;
  }
  double
  Distance(const Layer & l, const P3 & p) const
  {
    double d = PrimitiveDistance(l.Parts[0], p);
    for (std::size_t n = 1; n < l.Parts.size(); ++n)
    {
      double w;
      d = BlendMin(d, PrimitiveDistance(l.Parts[n], p), l.Blend, &w);
    }
    return d;
  }
  /** Unit gradient of a layer's distance (forward differences), or any vector when the blur is isotropic. */
  P3
  Normal(const Layer & l, const P3 & p, double d) const
  {
    if (Isotropic)
    {
      return { 0, 0, 0 };
    }
    constexpr double h = 0.05;
    return Normalized({ Distance(l, { p[0] + h, p[1], p[2] }) - d,
                        Distance(l, { p[0], p[1] + h, p[2] }) - d,
                        Distance(l, { p[0], p[1], p[2] + h }) - d });
  }
  void
  Add(Layer layer)
  {
    double margin = Reach + 1.0 + layer.Blend + layer.Fillet;
    layer.Lo = { 1e300, 1e300, 1e300 };
    layer.Hi = { -1e300, -1e300, -1e300 };
    for (const auto & q : layer.Parts)
    {
      const double e = PrimitiveExtent(q) + margin;
      for (unsigned d = 0; d < 3; ++d)
      {
        const double lo = q.Type == Primitive::Kind::Capsule ? std::min(q.C[d], q.E[d]) : q.C[d];
        const double hi = q.Type == Primitive::Kind::Capsule ? std::max(q.C[d], q.E[d]) : q.C[d];
        layer.Lo[d] = std::min(layer.Lo[d], lo - e);
        layer.Hi[d] = std::max(layer.Hi[d], hi + e);
      }
    }
    if (layer.ClipMode == Clip::None)
    {
      Free.push_back(static_cast<int>(Layers.size()));
    }
    Layers.push_back(std::move(layer));
  }
  static bool
  Contains(const Layer & l, const P3 & p)
  {
    return p[0] >= l.Lo[0] && p[0] <= l.Hi[0] && p[1] >= l.Lo[1] && p[1] <= l.Hi[1] && p[2] >= l.Lo[2] &&
           p[2] <= l.Hi[2];
  }
  bool
  IsFree(const P3 & c, double radius) const
  {
    for (const auto & o : Occupied)
    {
      if (Norm(Sub(c, o.first)) < radius + o.second + 1.5)
      {
        return false;
      }
    }
    return true;
  }
};

ColonPhantomModel::~ColonPhantomModel() = default;

const ColonPhantomConditions *
ColonPhantomModel::GetConditions() const
{
  return m_Scene ? &m_Scene->Conditions : nullptr;
}

ColonPhantomModel::ColonPhantomModel(const ColonPhantomConditions & c)
    : m_Scene(std::make_shared<Scene>())
{
  CheckPhantomConditions(c);
  Scene & sc = *m_Scene;
  sc.Conditions = c;
  auto & p = m_Parameters;
  p.Seed = c.Seed;
  p.Size = c.Size;
  p.Spacing = c.Spacing;
  p.NoiseSigma = c.NoiseHU;
  p.NoiseCorrelation = 0.0;
  p.EdgeBlur = c.PsfFwhm / FwhmPerSigma;
  p.NumberOfPolyps = static_cast<unsigned>(c.Polyps.size());
  p.NumberOfStoolBalls = static_cast<unsigned>(c.Stool.size());
  p.NumberOfBumps = c.Bumps;
  p.RectalTube = c.RectalTube;
  p.MaximumPolypDiameter = 20.0;
  p.AirHU = c.AirHU;
  p.FatHU = c.FatHU;
  p.SoftTissueHU = c.WallHU;
  p.PolypHU = c.WallHU;
  p.WallThickness = c.WallThickness;
  p.FluidDepth = c.FluidDepth;
  p.FluidHU = c.FluidHU;

  // The grid: centred on the LPS origin, its axes along the direction cosines.
  m_Direction = PhantomDirection(c.Plane, c.Prone, c.FeetFirst);
  m_Gravity = c.Prone ? -1.0 : 1.0;
  for (unsigned r = 0; r < 3; ++r)
  {
    m_Origin[r] = 0.0;
    for (unsigned a = 0; a < 3; ++a)
    {
      m_Origin[r] -= 0.5 * m_Direction[r * 3 + a] * c.Spacing[a] * (c.Size[a] - 1.0);
      if (m_Direction[r * 3 + a] != 0.0)
      {
        m_HalfExtent[r] = 0.5 * c.Spacing[a] * c.Size[a];
      }
    }
    sc.SliceAxis[r] = m_Direction[r * 3 + 2];
  }

  // Blur: the in-plane line spread has the drawn FWHM; a sharp kernel is (1 + a) G(s1) - a G(2 s1) with a set
  // by the drawn overshoot; the slice profile is a Gaussian whose FWHM is the slice thickness.
  if (c.Overshoot > 0.0)
  {
    double lo = 0.0, hi = 4.0;
    for (int n = 0; n < 40; ++n)
    {
      const double mid = 0.5 * (lo + hi);
      (OvershootOf(mid) < c.Overshoot ? lo : hi) = mid;
    }
    sc.A = 0.5 * (lo + hi);
  }
  sc.S1 = c.PsfFwhm / UnitFwhm(sc.A);
  sc.S2 = 2.0 * sc.S1;
  sc.Sz = c.SliceThickness / FwhmPerSigma;
  sc.Isotropic = std::abs(sc.Sz - sc.S1) < 0.01 * sc.S1 && sc.A == 0.0;
  sc.Reach = TableRange * std::max({ sc.S1, sc.A > 0.0 ? sc.S2 : 0.0, sc.Sz });
  m_Blur = sc.Reach / TableRange;
  sc.Table = MakeEdgeTable();

  // Noise (itkColonPhantomNoise.cxx).
  m_NoiseSeed = SplitMix(c.Seed ^ 0x52414E444F4DULL);
  sc.Noise = DesignPhantomNoise(c, sc.Sz);

  // Body and colon.
  PortableRandom random(SplitMix(c.Seed) ^ 0x5343454E45ULL);
  m_BodyA = c.BodySemiAxisX;
  m_BodyB = c.BodySemiAxisY;
  m_R0 = c.LumenRadius;
  m_RAmplitude = c.LumenRadiusAmplitude;
  m_RWave = c.LumenRadiusWavelength;
  m_RPhase = c.LumenRadiusPhase;
  m_MaxRadius = m_R0 + m_RAmplitude;
  const double outer = m_MaxRadius + c.WallThickness;
  const double room[2] = {
    std::max(0.0, std::min(m_BodyA - SkinThickness - outer - 12.0, c.FieldOfView[0] - outer - 15.0)),
    std::max(0.0, std::min(m_BodyB - SkinThickness - outer - 12.0, c.FieldOfView[1] - outer - 15.0))
  };
  m_Z0 = -0.5 * c.SegmentLength;
  m_Z1 = 0.5 * c.SegmentLength;
  TraceCentreline(random, room);
  if (c.NarrowingRadius > 0.0)
  {
    m_NarrowRadius = c.NarrowingRadius;
    m_NarrowLength = c.NarrowingLength;
    m_NarrowCentre = c.NarrowingCentre * GetLength();
  }
  PhantomFoldRanges folds;
  for (unsigned n = 0; n < 2; ++n)
  {
    folds.Gap[n] = c.FoldGap[n];
    folds.Height[n] = c.FoldHeight[n];
    folds.HalfWidth[n] = c.FoldHalfWidth[n];
  }
  folds.MaximumHeightFraction = 0.4;
  PlaceFolds(random, folds);
  BuildScene(random);
  BuildSceneBlocks();
  if (c.FluidDepth > 0.0)
  {
    m_FluidLevel = FluidLevelFromDepth(c.FluidDepth);
  }
  m_FilledArc = c.FilledCentre * m_Arc.back();
}

bool
ColonPhantomModel::FluidAt(const std::array<double, 3> & p) const
{
  if (m_FluidLevel < 1e299 && m_Gravity * (p[1] - m_FluidLevel) > 0.0)
  {
    return true;
  }
  if (m_Scene->Conditions.FilledLength > 0.0)
  {
    double            distance = 0.0;
    const std::size_t i = NearestSegmentBruteForce(p, &distance);
    return std::abs(m_Arc[i] - m_FilledArc) < 0.5 * m_Scene->Conditions.FilledLength;
  }
  return false;
}

std::string
ColonPhantomModel::FluidPosition(const PhantomPolyp & q) const
{
  if (m_FluidLevel > 1e299 && m_Scene->Conditions.FilledLength <= 0.0)
  {
    return "dry";
  }
  // Its base on the wall and its top: both under the fluid, both above it, or the level between them.
  const bool base = FluidAt(q.Base);
  const bool top = FluidAt(
    { { q.Base[0] + q.Height * q.Axis[0], q.Base[1] + q.Height * q.Axis[1], q.Base[2] + q.Height * q.Axis[2] } });
  return base && top ? "under" : !base && !top ? "above" : "at";
}

double
ColonPhantomModel::FluidLevelFromDepth(double depth) const
{
  // The most dependent point of the lumen wall, sampled along the centreline.
  double lowest = -1e300;
  for (std::size_t i = 0; i < m_Centre.size(); ++i)
  {
    const double ty = m_Tangent[i][1];
    lowest =
      std::max(lowest, m_Gravity * m_Centre[i][1] + LumenRadius(m_Arc[i]) * std::sqrt(std::max(0.0, 1.0 - ty * ty)));
  }
  return m_Gravity * (lowest - depth);
}

// The randomized family's objects, in a fixed order (each draws from the one random stream in turn, so the order
// is part of every seed's scene): the rectal tube, the ileocecal valve, the polyps, stool, bumps, fold knobs and
// tips; then the mimics are numbered.
void
ColonPhantomModel::BuildScene(PortableRandom & random)
{
  PlaceSceneRectalTube(random);
  PlaceSceneValve(random);
  PlaceScenePolyps(random);
  PlaceSceneStool(random);
  PlaceSceneBumps(random);
  PlaceSceneFoldKnobs(random);
  for (std::size_t n = 0; n < m_Mimics.size(); ++n)
  {
    m_Mimics[n].Id = static_cast<int>(n) + 1;
  }
}

void
ColonPhantomModel::AddMimic(MimicKind kind, const P3 & centre, double diameter, double hu, const std::string & detail)
{
  PhantomMimic m;
  m.Kind = kind;
  m.Centre = centre;
  m.End = centre;
  m.Diameter = diameter;
  m.HU = hu;
  m.Detail = detail;
  m_Mimics.push_back(m);
}

// The local frame at the wall: inward normal, along the colon, around it.
std::array<double, 3>
ColonPhantomModel::WallFrame(double s, double theta, P3 * inward, P3 * along, P3 * around) const
{
  const P3    wall = WallPoint(s, theta, inward);
  const auto  it = std::upper_bound(m_Arc.begin(), m_Arc.end(), s);
  std::size_t i = it == m_Arc.begin() ? 0 : static_cast<std::size_t>(it - m_Arc.begin()) - 1;
  i = std::min(i, m_Arc.size() - 2);
  *along = Normalized(Sub(m_Tangent[i], Scale(*inward, Dot(m_Tangent[i], *inward))));
  *around = Cross(*inward, *along);
  return wall;
}

// The rectal tube near the inferior end (s = 0), with its balloon; an open tube's air channel leaves
// through the end of the colon and the posterior body wall to the outside air.
void
ColonPhantomModel::PlaceSceneRectalTube(PortableRandom & random)
{
  Scene &      sc = *m_Scene;
  const auto & c = sc.Conditions;
  const double length = GetLength();
  using Layer = Scene::Layer;
  using Clip = Scene::Clip;
  if (c.RectalTube)
  {
    const double    tipS = std::min(random.Uniform(35.0, 70.0), 0.45 * length);
    const double    phi = random.Uniform(0.0, 2.0 * Pi);
    const double    off = random.Uniform(0.0, 0.35);
    const double    ro = random.Uniform(3.0, 4.5);
    const double    ri = ro - random.Uniform(1.0, 1.5);
    std::vector<P3> path;
    for (const double u : { 1.0, 0.66, 0.33, 0.0 })
    {
      const double s = std::max(3.0, u * tipS);
      P3           inward;
      const P3     wall = WallPoint(s, phi, &inward);
      path.push_back(Add(wall, Scale(inward, (1.0 - off) * LumenRadius(s))));
    }
    std::string detail = "closed";
    if (c.RectalTubeOpen)
    {
      // Through the cap at the end of the colon, then posteriorly out of the body.
      const P3 exit = Sub(m_Centre[0], Scale(m_Tangent[0], LumenRadius(0.0) + c.WallThickness + 8.0));
      path.push_back(exit);
      P3 out = exit;
      while (EllipseDistance(out[0], out[1], m_BodyA, m_BodyB) < 12.0 && out[1] < m_HalfExtent[1] + 5.0)
      {
        out[1] += 1.0;
      }
      path.push_back(out);
      detail = out[1] >= m_HalfExtent[1] + 5.0 ? "open to the image border" : "open to the outside air";
    }
    if (c.BalloonDiameter > 0.0)
    {
      // A thin-walled air-filled bulb around the tube a little behind the tip.
      const double s = std::max(5.0, tipS - random.Uniform(8.0, 15.0));
      P3           inward;
      const P3     wall = WallPoint(s, phi, &inward);
      const P3     centre = Add(wall, Scale(inward, (1.0 - off) * LumenRadius(s)));
      const double rb = std::max(ro + 2.0, std::min(0.5 * c.BalloonDiameter, (0.85 - off) * LumenRadius(s)));
      P3           a, b;
      const P3     axis = Normalized(Sub(path[0], path[1]));
      Complete(axis, &a, &b);
      const double wallMm = random.Uniform(0.6, 1.0);
      Layer        shell;
      shell.Parts.push_back(EllipsoidPart(centre, { { axis, a, b } }, { 1.25 * rb, rb, rb }));
      shell.HU = c.TubeHU;
      shell.ClipMode = Clip::None;
      sc.Add(shell);
      Layer air;
      air.Parts.push_back(EllipsoidPart(centre, { { axis, a, b } }, { 1.25 * rb - wallMm, rb - wallMm, rb - wallMm }));
      air.HU = c.AirHU;
      air.ClipMode = Clip::None;
      sc.Add(air);
      sc.Occupied.push_back({ centre, 1.25 * rb });
      AddMimic(MimicKind::Balloon, centre, 2.0 * rb, c.TubeHU, "air-filled");
    }
    Layer tube, channel;
    tube.HU = c.TubeHU;
    tube.ClipMode = Clip::None;
    channel.HU = c.AirHU;
    channel.ClipMode = Clip::None;
    for (std::size_t n = 0; n + 1 < path.size(); ++n)
    {
      tube.Parts.push_back(CapsulePart(path[n], path[n + 1], ro));
      P3 a = path[n], b = path[n + 1];
      // An open tube's channel pierces its tip, so the lumen's air runs through it to the outside; a closed
      // one stops short of both ends.
      if (n == 0)
      {
        a = Add(a, Scale(Normalized(Sub(b, a)), c.RectalTubeOpen ? -(ro + 1.0) : ri + 1.0));
      }
      if (n + 2 == path.size() && !c.RectalTubeOpen)
      {
        b = Add(b, Scale(Normalized(Sub(a, b)), ri + 1.0));
      }
      channel.Parts.push_back(CapsulePart(a, b, ri));
      for (double t = 0.0; t <= 1.0; t += 0.2)
      {
        sc.Occupied.push_back({ Lerp(path[n], path[n + 1], t), ro + 2.0 });
      }
    }
    sc.Add(tube);
    sc.Add(channel);
    PhantomMimic m;
    m.Kind = MimicKind::RectalTube;
    m.Centre = path.front();
    m.End = path[3];
    m.Diameter = 2.0 * ro;
    m.HU = c.TubeHU;
    m.Detail = detail;
    m.Path = path;
    m_Mimics.push_back(m);
  }
}

// The ileocecal-valve-like lump: two lips of fat under a thin mucosa, a slit between them.
void
ColonPhantomModel::PlaceSceneValve(PortableRandom & random)
{
  Scene &      sc = *m_Scene;
  const auto & c = sc.Conditions;
  const double length = GetLength();
  using Layer = Scene::Layer;
  using Clip = Scene::Clip;
  if (c.IleocecalValve)
  {
    for (int attempt = 0; attempt < 300; ++attempt)
    {
      const double s = random.Uniform(0.25, 0.75) * length;
      const double theta = random.Uniform(0.0, 2.0 * Pi);
      const double lip = random.Uniform(3.0, 5.0);
      const double gap = random.Uniform(0.8, 2.0);
      const double h = std::min(c.ValveHeight, 0.35 * LumenRadius(s));
      P3           inward, along, around;
      const P3     wall = WallFrame(s, theta, &inward, &along, &around);
      const P3     centre = Add(wall, Scale(inward, 0.5 * h));
      const double extent = 0.5 * c.ValveLength + 2.0;
      if (LumenRadius(s) < 12.0 || HitsFold(m_Folds, s, theta, extent, LumenRadius(s)) || !sc.IsFree(centre, extent))
      {
        continue;
      }
      for (const double side : { -1.0, 1.0 })
      {
        const P3 c0 = Add(Add(wall, Scale(along, side * (lip + 0.5 * gap))), Scale(inward, -0.2 * h));
        Layer    cover;
        cover.Parts.push_back(EllipsoidPart(c0, { { around, along, inward } }, { 0.5 * c.ValveLength, lip, 1.2 * h }));
        cover.HU = c.WallHU;
        cover.Fillet = 2.0;
        sc.Add(cover);
        Layer fat;
        fat.Parts.push_back(
          EllipsoidPart(c0, { { around, along, inward } }, { 0.5 * c.ValveLength - 1.5, lip - 1.2, 1.2 * h - 1.5 }));
        fat.HU = c.ValveFatHU;
        fat.ClipMode = Clip::Inside;
        fat.Parent = static_cast<int>(sc.Layers.size()) - 1;
        fat.Inset = 1.0;
        sc.Add(fat);
      }
      sc.Occupied.push_back({ centre, extent });
      AddMimic(MimicKind::IleocecalValve, centre, c.ValveLength, c.ValveFatHU, "lipomatous");
      break;
    }
  }
}

// Polyps.
void
ColonPhantomModel::PlaceScenePolyps(PortableRandom & random)
{
  Scene &      sc = *m_Scene;
  const auto & c = sc.Conditions;
  const double sLo = 12.0, sHi = GetLength() - 12.0;
  using Layer = Scene::Layer;
  for (std::size_t k = 0; k < c.Polyps.size(); ++k)
  {
    const auto & q = c.Polyps[k];
    const double r = 0.5 * q.Diameter;
    for (int attempt = 0; attempt < 400; ++attempt)
    {
      const double s = random.Uniform(sLo, sHi);
      const double theta = random.Uniform(0.0, 2.0 * Pi);
      const double local = LumenRadius(s);
      if (q.Diameter > local || q.Protrusion * q.Diameter > 0.85 * local)
      {
        continue;
      }
      P3       axis, along, around;
      const P3 base = WallFrame(s, theta, &axis, &along, &around);
      auto     head = RotationAxes(q.Orientation);
      const P3 semi{ r, r / q.MiddleRatio, r / q.AxisRatio };
      Layer    layer;
      layer.HU = c.WallHU + q.HUOffset;
      layer.Fillet = q.NeckFillet > 0.05 ? q.NeckFillet : 0.0;
      PhantomPolyp polyp;
      polyp.Shape = q.Shape;
      polyp.Diameter = q.Diameter;
      polyp.Base = base;
      polyp.Axis = axis;
      polyp.HU = layer.HU;
      polyp.Condition = static_cast<int>(k);
      // Distance from an ellipsoid's centre to its surface along the wall normal.
      const auto along_axis = [&axis](const std::array<P3, 3> & axes, const P3 & ab) {
        double sum = 0.0;
        for (unsigned a = 0; a < 3; ++a)
        {
          sum += Dot(axes[a], axis) * Dot(axes[a], axis) / (ab[a] * ab[a]);
        }
        return 1.0 / std::sqrt(sum);
      };
      double extent = r;
      switch (q.Shape)
      {
        case PolypShape::Sessile: {
          const double top = q.Protrusion * q.Diameter;
          const P3     centre = Add(base, Scale(axis, top - along_axis(head, semi)));
          layer.Parts.push_back(EllipsoidPart(centre, head, semi));
          polyp.Height = top;
          polyp.HeadCentre = centre;
          extent = std::max(r, 0.5 * top) + 1.0;
          break;
        }
        case PolypShape::Lobulated: {
          // A main lobe and 1..3 others around it, leaning outwards; the cluster's top at the drawn protrusion.
          const double        main = r * random.Uniform(0.5, 0.65);
          std::vector<P3>     centres{ { 0, 0, 0 } };
          std::vector<double> radii{ main };
          const double        start = random.Uniform(0.0, 2.0 * Pi);
          for (unsigned n = 1; n < q.Lobes; ++n)
          {
            const double rl = main * random.Uniform(0.55, 0.9);
            const double angle = start + 2.0 * Pi * (n - 1) / (q.Lobes - 1) + random.Uniform(-0.4, 0.4);
            const P3     dir = Add(Scale(along, std::cos(angle)), Scale(around, std::sin(angle)));
            centres.push_back(Add(Scale(dir, r - rl), Scale(axis, random.Uniform(-0.3, 0.3) * rl)));
            radii.push_back(rl);
          }
          double top = -1e300;
          for (std::size_t n = 0; n < centres.size(); ++n)
          {
            top = std::max(top, Dot(centres[n], axis) + radii[n]);
          }
          const P3 middle = Add(base, Scale(axis, q.Protrusion * q.Diameter - top));
          for (std::size_t n = 0; n < centres.size(); ++n)
          {
            layer.Parts.push_back(SpherePart(Add(middle, centres[n]), radii[n]));
          }
          layer.Blend = 0.35 * main;
          polyp.Height = q.Protrusion * q.Diameter;
          polyp.HeadCentre = middle;
          extent = std::max(r, 0.5 * polyp.Height) + 1.0;
          break;
        }
        case PolypShape::Pedunculated: {
          const P3 centre = Add(base, Scale(axis, q.StalkLength + along_axis(head, semi)));
          layer.Parts.push_back(EllipsoidPart(centre, head, semi));
          layer.Parts.push_back(CapsulePart(Sub(base, Scale(axis, 1.0)), centre, q.StalkRadius));
          layer.Blend = 1.5;
          polyp.Height = q.StalkLength + 2.0 * along_axis(head, semi);
          polyp.HeadCentre = centre;
          extent = std::max(r, 0.5 * polyp.Height) + 0.5 * polyp.Height;
          break;
        }
        case PolypShape::Flat: {
          // A plaque in the wall's tangent plane, turned at random about the normal.
          const double angle = random.Uniform(0.0, Pi);
          const P3     u = Add(Scale(along, std::cos(angle)), Scale(around, std::sin(angle)));
          head = { { u, Cross(axis, u), axis } };
          layer.Parts.push_back(EllipsoidPart(base, head, { r, r / q.MiddleRatio, q.FlatHeight }));
          polyp.Height = q.FlatHeight;
          polyp.HeadCentre = base;
          extent = r + 1.0;
          break;
        }
      }
      polyp.Centre = Add(base, Scale(axis, 0.5 * polyp.Height));
      if (HitsFold(m_Folds, s, theta, r, local) || !sc.IsFree(polyp.Centre, extent))
      {
        continue;
      }
      if (q.CoatThickness > 0.0)
      {
        // A thin coat of contrast over the top: the polyp's outer CoatThickness within the half angle of the normal.
        layer.CoatHU = q.CoatHU;
        layer.CoatThickness = q.CoatThickness;
        layer.CoatCos = std::cos(q.CoatHalfAngle);
        layer.CoatAxis = axis;
        layer.CoatCentre = polyp.HeadCentre;
      }
      sc.Add(layer);
      sc.Occupied.push_back({ polyp.Centre, extent });
      polyp.Id = static_cast<int>(m_Polyps.size()) + 1;
      m_Polyps.push_back(polyp);
      break;
    }
  }
}

// Stool: irregular pieces (a perturbed sphere or blobs), some tagged or coated, some with gas inside.
void
ColonPhantomModel::PlaceSceneStool(PortableRandom & random)
{
  Scene &      sc = *m_Scene;
  const auto & c = sc.Conditions;
  const double sLo = 12.0, sHi = GetLength() - 12.0;
  const P3     down{ 0, m_Gravity, 0 };
  using Layer = Scene::Layer;
  using Clip = Scene::Clip;
  for (const auto & st : c.Stool)
  {
    const double r = 0.5 * st.Diameter;
    for (int attempt = 0; attempt < 300; ++attempt)
    {
      const double s = random.Uniform(sLo, sHi);
      const double theta = st.Placement == StoolPlacement::Dependent
                             ? ThetaOfDirection(s, down) + random.Uniform(-0.7, 0.7)
                             : random.Uniform(0.0, 2.0 * Pi);
      if (st.Diameter > 0.8 * LumenRadius(s))
      {
        continue;
      }
      P3       axis;
      const P3 base = WallPoint(s, theta, &axis);
      const P3 centre = Add(base, Scale(axis, random.Uniform(0.6, 0.9) * r));
      if (HitsFold(m_Folds, s, theta, r, LumenRadius(s)) || !sc.IsFree(centre, r))
      {
        continue;
      }
      Layer layer;
      layer.HU = st.HU;
      if (st.Blobs <= 1)
      {
        Primitive q;
        q.Type = Primitive::Kind::Blob;
        q.C = centre;
        q.R = r;
        q.Axes = RotationAxes({ random.Normal(), random.Normal(), random.Normal(), random.Normal() });
        for (unsigned a = 0; a < 3; ++a)
        {
          q.Axes[a] = Normalized(q.Axes[a]);
          q.Wobble[a] = random.Uniform(-1.0, 1.0) * st.Wobble;
        }
        q.Axes[1] = Normalized(Cross(q.Axes[2], q.Axes[0]));
        q.Axes[2] = Cross(q.Axes[0], q.Axes[1]);
        layer.Parts.push_back(q);
      }
      else
      {
        for (unsigned n = 0; n < st.Blobs; ++n)
        {
          // One draw per statement: the order of the draws is part of the seed's scan.
          const double rb = r * random.Uniform(0.45, 0.7);
          const double offset = (r - rb) * random.Uniform(0.3, 1.0);
          const P3     direction = RandomUnit(random);
          layer.Parts.push_back(SpherePart(Add(centre, Scale(direction, offset)), rb));
        }
        layer.Blend = 0.3 * r;
      }
      if (st.Composition == StoolComposition::Coated)
      {
        layer.CoatHU = st.CoatHU;
        layer.CoatThickness = st.CoatThickness;
        layer.CoatCos = std::cos(st.CoatHalfAngle);
        layer.CoatAxis = RandomUnit(random);
        layer.CoatCentre = centre;
      }
      sc.Add(layer);
      const int parent = static_cast<int>(sc.Layers.size()) - 1;
      for (unsigned n = 0; n < st.AirInclusions; ++n)
      {
        Layer        gas;
        const double radius = random.Uniform(0.5, std::min(2.0, 0.3 * r));
        const double offset = random.Uniform(0.0, 0.5) * r;
        const P3     direction = RandomUnit(random);
        gas.Parts.push_back(SpherePart(Add(centre, Scale(direction, offset)), radius));
        gas.HU = c.AirHU;
        gas.ClipMode = Clip::Inside;
        gas.Parent = parent;
        gas.Inset = 0.6;
        sc.Add(gas);
      }
      sc.Occupied.push_back({ centre, r });
      AddMimic(st.Composition == StoolComposition::Tagged   ? MimicKind::TaggedStoolBall
               : st.Composition == StoolComposition::Coated ? MimicKind::CoatedStool
                                                            : MimicKind::StoolBall,
               centre,
               st.Diameter,
               st.HU,
               StoolPlacementName(st.Placement));
      break;
    }
  }
}

// Low broad bumps of the wall.
void
ColonPhantomModel::PlaceSceneBumps(PortableRandom & random)
{
  Scene &      sc = *m_Scene;
  const auto & c = sc.Conditions;
  const double sLo = 12.0, sHi = GetLength() - 12.0;
  using Layer = Scene::Layer;
  for (unsigned n = 0; n < c.Bumps; ++n)
  {
    for (int attempt = 0; attempt < 300; ++attempt)
    {
      const double diameter = random.Uniform(6.0, 16.0);
      const double height = random.Uniform(1.0, 3.0);
      const double s = random.Uniform(sLo, sHi);
      const double theta = random.Uniform(0.0, 2.0 * Pi);
      P3           inward, along, around;
      const P3     base = WallFrame(s, theta, &inward, &along, &around);
      const P3     centre = Add(base, Scale(inward, 0.5 * height));
      if (HitsFold(m_Folds, s, theta, 0.5 * diameter, LumenRadius(s)) || !sc.IsFree(centre, 0.5 * diameter))
      {
        continue;
      }
      Layer layer;
      layer.Parts.push_back(EllipsoidPart(
        base, { { along, around, inward } }, { 0.5 * diameter, 0.5 * diameter * random.Uniform(0.6, 1.0), height }));
      layer.HU = c.WallHU;
      layer.Fillet = 2.0;
      sc.Add(layer);
      sc.Occupied.push_back({ centre, 0.5 * diameter });
      AddMimic(MimicKind::Bump, centre, diameter, c.WallHU, "");
      break;
    }
  }
}

// Thickened knobs on fold crests, and fold ends swollen into polypoid tips.
void
ColonPhantomModel::PlaceSceneFoldKnobs(PortableRandom & random)
{
  Scene &      sc = *m_Scene;
  const auto & c = sc.Conditions;
  using Layer = Scene::Layer;
  const auto crest = [this](const PhantomFold & f, double u, P3 * inward) {
    const P3     wall = WallPoint(f.ArcLength, f.Angle + u * f.HalfSpan, inward);
    const double envelope = Smoothstep((1.0 - std::abs(u)) / 0.3);
    return Add(wall, Scale(*inward, f.Height * envelope));
  };
  const auto knob = [&](const PhantomFold & f, double u, double radius, double sink, const char * detail) {
    P3       inward;
    const P3 top = crest(f, u, &inward);
    const P3 centre = Add(top, Scale(inward, -sink * radius));
    if (!sc.IsFree(centre, radius))
    {
      return;
    }
    Layer layer;
    layer.Parts.push_back(SpherePart(centre, radius));
    layer.HU = c.WallHU;
    layer.Fillet = 1.5;
    sc.Add(layer);
    sc.Occupied.push_back({ centre, radius });
    AddMimic(MimicKind::FoldKnob, centre, 2.0 * radius, c.WallHU, detail);
  };
  for (const auto & f : m_Folds)
  {
    const double u = random.Uniform(-0.6, 0.6);
    const double radius = std::min(random.Uniform(1.5, 3.5), 0.8 * f.Height + 0.5);
    if (random.Uniform() < c.FoldKnobProbability)
    {
      knob(f, u, radius, 0.3, "knob");
    }
  }
  for (unsigned n = 0; n < c.FoldTips && !m_Folds.empty(); ++n)
  {
    const auto & f = m_Folds[std::min(m_Folds.size() - 1, static_cast<std::size_t>(random.Uniform() * m_Folds.size()))];
    const double side = random.Uniform() < 0.5 ? -1.0 : 1.0;
    knob(f, side * 0.8, std::min(random.Uniform(2.0, 4.0), 0.6 * f.Height + 1.0), -0.2, "tip");
  }
  // The two ends of every fold (where its crescent has tapered to half its height) are false candidates too.
  for (const auto & f : m_Folds)
  {
    for (int side = -1; side <= 1; side += 2)
    {
      P3       inward;
      const P3 wall = WallPoint(f.ArcLength, f.Angle + side * 0.85 * f.HalfSpan, &inward);
      AddMimic(MimicKind::FoldEnd, Add(wall, Scale(inward, 0.25 * f.Height)), 2.0 * f.HalfWidth, c.WallHU, "");
    }
  }
}

void
ColonPhantomModel::BuildSceneBlocks()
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
  const double reach = m_MaxRadius + p.WallThickness + m_Scene->Reach + 1.0 + halfDiagonal;
  double       lo[2] = { 1e300, 1e300 }, hi[2] = { -1e300, -1e300 };
  for (const auto & c : m_Centre)
  {
    for (unsigned d = 0; d < 2; ++d)
    {
      lo[d] = std::min(lo[d], c[d]);
      hi[d] = std::max(hi[d], c[d]);
    }
  }
  for (long kb = 0; kb < m_Blocks[2]; ++kb)
  {
    for (long jb = 0; jb < m_Blocks[1]; ++jb)
    {
      for (long ib = 0; ib < m_Blocks[0]; ++ib)
      {
        const long index[3] = { ib, jb, kb };
        P3         q = m_Origin;
        for (unsigned a = 0; a < 3; ++a)
        {
          const double centre = std::min(index[a] * bs[a] + 0.5 * (bs[a] - 1), p.Size[a] - 1.0);
          for (unsigned r = 0; r < 3; ++r)
          {
            q[r] += m_Direction[r * 3 + a] * p.Spacing[a] * centre;
          }
        }
        const double gx = std::max({ 0.0, lo[0] - q[0], q[0] - hi[0] });
        const double gy = std::max({ 0.0, lo[1] - q[1], q[1] - hi[1] });
        const double gz = std::max({ 0.0, m_Z0 - q[2], q[2] - m_Z1 });
        if (gx * gx + gy * gy + gz * gz > reach * reach)
        {
          continue;
        }
        double            distance = 0.0;
        const std::size_t segment = NearestSegmentBruteForce(q, &distance);
        if (distance <= reach)
        {
          m_BlockHint[static_cast<std::size_t>((kb * m_Blocks[1] + jb) * m_Blocks[0] + ib)] =
            static_cast<std::int32_t>(segment);
        }
      }
    }
  }
}

double
ColonPhantomModel::SceneValueAt(const std::array<double, 3> & p, bool nearColon, std::size_t hint) const
{
  const Scene & sc = *m_Scene;
  const auto &  c = sc.Conditions;
  double        v = c.AirHU;
  const double  body = EllipseDistance(p[0], p[1], m_BodyA, m_BodyB);
  if (body < sc.Reach)
  {
    const P3 n = Normalized({ p[0] / (m_BodyA * m_BodyA), p[1] / (m_BodyB * m_BodyB), 0.0 });
    v += sc.Edge(body, n) * (c.WallHU - v);
    v += sc.Edge(body + SkinThickness, n) * (c.FatHU - v);
  }
  bool      inColon = false;
  TubePoint t;
  double    clip = 1e300;
  P3        radial{ 0, 0, 1 };
  if (nearColon)
  {
    t = Tube(p, hint);
    const double radius = LumenRadius(t.S);
    const double outer = radius + c.WallThickness;
    inColon = t.R < outer + sc.Reach;
    if (inColon)
    {
      const std::size_t i = t.Segment;
      radial = t.R > 1e-9 ? Scale(Sub(p, Lerp(m_Centre[i], m_Centre[i + 1], t.U)), 1.0 / t.R) : m_Normal[i];
      v += sc.Edge(t.R - outer, radial) * (c.WallHU - v);
      // The inner wall with its folds and the fillets of the objects joined to it, as a distance with a normal.
      double       dds = 0.0, ddtheta = 0.0;
      const double folds = t.Cap ? 0.0 : FoldSum(t.S, t.Theta, &dds, &ddtheta);
      const double dr =
        m_NarrowRadius > 0.0 || m_RAmplitude > 0.0 ? (LumenRadius(t.S + 0.1) - LumenRadius(t.S - 0.1)) / 0.2 : 0.0;
      const double rt = std::max(t.R, 1.0);
      const double gs = dds - dr, gt = ddtheta / rt;
      const double slope = std::sqrt(1.0 + gs * gs + gt * gt);
      const P3     around = Add(Scale(m_Normal[i], -std::sin(t.Theta)), Scale(m_Binormal[i], std::cos(t.Theta)));
      double       tissue = -(t.R - (radius - folds)) / slope; // negative in the wall
      P3           tissueGradient =
        Scale(Add(Add(radial, Scale(m_Tangent[i], t.Cap ? 0.0 : gs)), Scale(around, gt)), -1.0 / slope);
      for (const auto & l : sc.Layers)
      {
        if (l.Fillet <= 0.0 || !Scene::Contains(l, p))
        {
          continue;
        }
        const double d = sc.Distance(l, p);
        if (d > tissue + l.Fillet)
        {
          continue;
        }
        double w;
        tissue = BlendMin(tissue, d, l.Fillet, &w);
        if (w > 0.0)
        {
          tissueGradient = Add(Scale(tissueGradient, 1.0 - w), Scale(sc.Normal(l, p, d), w));
        }
      }
      const double lumen = sc.Edge(-tissue, Normalized(tissueGradient));
      v += lumen * (c.AirHU - v);
      // Tagged fluid takes the place of the lumen's air, not of the wall: of the voxel's lumen fraction, the part
      // under the level (or in the filled stretch) is fluid, so the voxel mixes the three materials linearly.
      double pooled = 0.0, filled = 0.0;
      if (m_FluidLevel < 1e299)
      {
        const double d = m_Gravity * (m_FluidLevel - p[1]);
        if (d < sc.Reach)
        {
          pooled = sc.Edge(d, { 0, 1, 0 });
        }
      }
      if (c.FilledLength > 0.0)
      {
        // The filled stretch: fluid from wall to wall, its ends across the colon.
        const double d = std::abs(t.S - m_FilledArc) - 0.5 * c.FilledLength;
        if (d < sc.Reach)
        {
          filled = sc.Edge(d, m_Tangent[i]);
        }
      }
      const double fluid = 1.0 - (1.0 - pooled) * (1.0 - filled);
      if (fluid > 0.0)
      {
        v += lumen * fluid * (c.FluidHU - c.AirHU);
      }
      clip = t.R - radius - 0.5 * c.WallThickness;
    }
  }
  const auto paint = [&](const Scene::Layer & l) {
    if (!Scene::Contains(l, p) || (l.ClipMode == Scene::Clip::Colon && !inColon))
    {
      return;
    }
    double d = sc.Distance(l, p);
    bool   clipped = false;
    if (l.ClipMode == Scene::Clip::Colon && clip > d)
    {
      d = clip;
      clipped = true;
    }
    else if (l.ClipMode == Scene::Clip::Inside)
    {
      d = std::max(d, sc.Distance(sc.Layers[static_cast<std::size_t>(l.Parent)], p) + l.Inset);
    }
    if (d >= sc.Reach)
    {
      return;
    }
    const P3 n = clipped ? radial : sc.Normal(l, p, d);
    if (l.CoatThickness > 0.0)
    {
      const P3     u = Normalized(Sub(p, l.CoatCentre));
      const double w = Smoothstep((Dot(u, l.CoatAxis) - l.CoatCos) / 0.2 + 0.5);
      v += sc.Edge(d, n) * (w * l.CoatHU + (1.0 - w) * l.HU - v);
      v += sc.Edge(d + l.CoatThickness, n) * (l.HU - v);
    }
    else
    {
      v += sc.Edge(d, n) * (l.HU - v);
    }
  };
  if (inColon)
  {
    for (const auto & l : sc.Layers)
    {
      paint(l);
    }
  }
  else
  {
    for (const int n : sc.Free)
    {
      paint(sc.Layers[static_cast<std::size_t>(n)]);
    }
  }
  return v;
}

void
ColonPhantomModel::AddNoiseAndRound(float * volume, unsigned int workUnits) const
{
  if (m_Scene)
  {
    AddPhantomNoise(m_Scene->Noise, m_Scene->Conditions, m_NoiseSeed, volume, workUnits);
  }
}

// ----------------------------------------------------------------------------------------------------
std::string
ColonPhantomModel::SceneTruthJson() const
{
  const auto & c = m_Scene->Conditions;
  const auto & p = m_Parameters;
  std::string  s = "{\n";
  s += "  \"generator\": \"itk::ColonPhantomImageSource\",\n";
  s += "  \"generator_version\": \"" + c.GeneratorVersion + "\",\n";
  s += "  \"randomized\": true,\n";
  s += "  \"stratum\": \"" + c.Stratum + "\",\n";
  s += "  \"seed\": " + std::to_string(p.Seed) + ",\n";
  s += "  \"size\": [" + std::to_string(p.Size[0]) + ", " + std::to_string(p.Size[1]) + ", " +
       std::to_string(p.Size[2]) + "],\n";
  s += "  \"spacing\": " + Triple(p.Spacing) + ",\n";
  s += "  \"origin\": " + Triple(m_Origin) + ",\n";
  s += "  \"direction\": [";
  for (unsigned n = 0; n < 9; ++n)
  {
    s += (n ? ", " : "") + std::to_string(static_cast<int>(m_Direction[n]));
  }
  s += "],\n";
  s += "  \"noise_hu\": " + Number(c.NoiseHU) + ",\n";
  s += "  \"hu\": {\"air\": " + Number(c.AirHU) + ", \"fat\": " + Number(c.FatHU) +
       ", \"soft_tissue\": " + Number(c.WallHU) + "},\n";
  s += "  \"gravity_y\": " + Number(m_Gravity) + ",\n";
  s += "  \"polyps\": [";
  for (std::size_t n = 0; n < m_Polyps.size(); ++n)
  {
    const auto & q = m_Polyps[n];
    const auto & d = c.Polyps[static_cast<std::size_t>(q.Condition)];
    s += std::string(n ? ",\n" : "\n") + "    {\"id\": " + std::to_string(q.Id) + ", \"shape\": \"" +
         PolypShapeName(q.Shape) + "\", \"centre\": " + Triple(q.Centre) + ", \"diameter\": " + Number(q.Diameter) +
         ", \"height\": " + Number(q.Height) + ", \"base\": " + Triple(q.Base) + ", \"axis\": " + Triple(q.Axis) +
         ", \"head_centre\": " + Triple(q.HeadCentre) + ", \"hu\": " + Number(q.HU) +
         ", \"protrusion\": " + Number(d.Protrusion) + ", \"neck_fillet_mm\": " + Number(d.NeckFillet) +
         ", \"axis_ratio\": " + Number(d.AxisRatio) + ", \"lobes\": " + std::to_string(d.Lobes) +
         ", \"condition\": " + std::to_string(q.Condition) + ", \"coat_mm\": " + Number(d.CoatThickness) +
         ", \"submerged\": " + (FluidAt(q.Centre) ? "true" : "false") + ", \"fluid\": \"" + FluidPosition(q) + "\"}";
  }
  s += "\n  ],\n  \"fluid_level_y\": " + (c.FluidDepth > 0.0 ? Number(m_FluidLevel) : std::string("null")) +
       ",\n  \"fluid_hu\": " + Number(c.FluidHU) + ",\n  \"mimics\": [";
  for (std::size_t n = 0; n < m_Mimics.size(); ++n)
  {
    const auto & m = m_Mimics[n];
    s += std::string(n ? ",\n" : "\n") + "    {\"id\": " + std::to_string(m.Id) + ", \"kind\": \"" +
         MimicKindName(m.Kind) + "\", \"centre\": " + Triple(m.Centre) + ", \"diameter\": " + Number(m.Diameter) +
         ", \"hu\": " + Number(m.HU);
    if (m.Kind == MimicKind::RectalTube)
    {
      s += ", \"end\": " + Triple(m.End) + ", \"path\": [";
      for (std::size_t k = 0; k < m.Path.size(); ++k)
      {
        s += (k ? ", " : "") + Triple(m.Path[k]);
      }
      s += "]";
    }
    if (!m.Detail.empty())
    {
      s += ", \"detail\": \"" + m.Detail + "\"";
    }
    s += "}";
  }
  s += "\n  ],\n  \"folds\": [" + FoldsJson(m_Folds);
  s += "\n  ],\n  \"lumen_radius_profile\": [";
  for (double a = 0.0; a <= GetLength(); a += 5.0)
  {
    s += std::string(a > 0.0 ? ", " : "") + "[" + Number(a) + ", " + Number(LumenRadius(a)) + "]";
  }
  s += "],\n  \"centreline\": [" + CentrelineJson(m_Centre);
  std::string conditions = ConditionsToJson(c).Write(true);
  for (std::size_t at = conditions.find('\n'); at != std::string::npos; at = conditions.find('\n', at + 3))
  {
    conditions.replace(at, 1, "\n  ");
  }
  s += "],\n  \"conditions\": " + conditions + "\n}\n";
  return s;
}

} // end namespace PhantomGenerator
} // end namespace LinesOfCurvature
} // end namespace itk
