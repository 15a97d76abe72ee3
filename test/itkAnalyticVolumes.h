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
#ifndef itkAnalyticVolumes_h
#define itkAnalyticVolumes_h

// Analytic test volumes: a smooth edge f = low + (high - low) * (1 - erf(phi / (sqrt(2) w))) / 2 of a
// signed distance (or ellipsoidal radius) phi, so that every level set of f is a known surface, with
// closed-form principal curvatures and directions.  Tissue (high) inside, air (low) outside, as in CT.

#include "itkImage.h"
#include "itkSurfaceCurvatureMath.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>

namespace itk {
namespace LinesOfCurvatureTest {
using Point3 = std::array<double, 3>;
using ImageType = Image<float, 3>;

/** Analytic truth at a point: curvatures and directions of the level set of phi through the point, in
 * the module's sign convention (convex tissue: k > 0). */
struct Truth
{
  double            K1{ 0.0 };
  double            K2{ 0.0 };
  Vector<double, 3> E1{ 0.0 };
  Vector<double, 3> E2{ 0.0 };
  bool              DirectionsKnown{ true };
};

/** A shape: signed distance (negative inside), and the truth on the level set through a point. */
struct Shape
{
  std::function<double(const Point3 &)> Phi;
  std::function<Truth(const Point3 &)>  TruthAt;
};

inline Vector<double, 3>
Vec(double x, double y, double z)
{
  Vector<double, 3> v;
  v[0] = x;
  v[1] = y;
  v[2] = z;
  return v;
}

/** Sphere of radius r about c. */
inline Shape
Sphere(Point3 c, double r)
{
  Shape s;
  s.Phi = [=](const Point3 & p) { return std::hypot(p[0] - c[0], p[1] - c[1], p[2] - c[2]) - r; };
  s.TruthAt = [=](const Point3 & p) {
    Truth        t;
    const double rho = std::hypot(p[0] - c[0], p[1] - c[1], p[2] - c[2]);
    t.K1 = t.K2 = 1.0 / rho;
    t.DirectionsKnown = false;
    return t;
  };
  return s;
}

/** Infinite cylinder of radius r about the axis through c along the unit vector a. */
inline Shape
Cylinder(Point3 c, Vector<double, 3> a, double r)
{
  a.Normalize();
  auto radial = [=](const Point3 & p) {
    Vector<double, 3> d = Vec(p[0] - c[0], p[1] - c[1], p[2] - c[2]);
    return d - a * (d * a);
  };
  Shape s;
  s.Phi = [=](const Point3 & p) { return radial(p).GetNorm() - r; };
  s.TruthAt = [=](const Point3 & p) {
    Truth                   t;
    const Vector<double, 3> q = radial(p);
    const double            rho = q.GetNorm();
    t.K1 = 1.0 / rho;
    t.K2 = 0.0;
    t.E2 = a;
    Vector<double, 3> n = q / rho;
    t.E1 = CrossProduct(a, n);
    return t;
  };
  return s;
}

/** Torus about the axis through c along z: ring radius R, tube radius r. */
inline Shape
Torus(Point3 c, double R, double r)
{
  Shape s;
  s.Phi = [=](const Point3 & p) {
    const double x = p[0] - c[0], y = p[1] - c[1], z = p[2] - c[2];
    return std::hypot(std::hypot(x, y) - R, z) - r;
  };
  s.TruthAt = [=](const Point3 & p) {
    const double x = p[0] - c[0], y = p[1] - c[1], z = p[2] - c[2];
    const double rho = std::hypot(x, y);
    const double tube = std::hypot(rho - R, z); // tube radius of the level set through p
    const double cosTheta = (rho - R) / tube;   // 1 on the outer equator
    Truth        t;
    t.K1 = 1.0 / tube;
    t.K2 = cosTheta / (R + tube * cosTheta);
    // e2 along the ring (azimuthal), e1 along the cross-section circle.
    t.E2 = Vec(-y / rho, x / rho, 0.0);
    const Vector<double, 3> n = Vec((rho - R) / tube * x / rho, (rho - R) / tube * y / rho, z / tube);
    t.E1 = CrossProduct(n, t.E2);
    return t;
  };
  return s;
}

/** Ellipsoid with semi-axes a, b, c along x, y, z about `centre`; phi is the ellipsoidal radius minus
 * one, scaled by the smallest semi-axis, so that every level set is a scaled ellipsoid.  Truth: the
 * closed-form Gaussian and mean curvature of the scaled ellipsoid through the point; directions are
 * known at the six axis points only. */
inline Shape
Ellipsoid(Point3 centre, double a, double b, double c)
{
  const double scale = std::min(a, std::min(b, c));
  Shape        s;
  s.Phi = [=](const Point3 & p) {
    const double x = p[0] - centre[0], y = p[1] - centre[1], z = p[2] - centre[2];
    return (std::sqrt(x * x / (a * a) + y * y / (b * b) + z * z / (c * c)) - 1.0) * scale;
  };
  s.TruthAt = [=](const Point3 & p) {
    const double x = p[0] - centre[0], y = p[1] - centre[1], z = p[2] - centre[2];
    const double rho = std::sqrt(x * x / (a * a) + y * y / (b * b) + z * z / (c * c));
    const double A = a * rho, B = b * rho, C = c * rho; // semi-axes of the level set through p
    const double h2 = x * x / (A * A * A * A) + y * y / (B * B * B * B) + z * z / (C * C * C * C);
    const double K = 1.0 / (A * A * B * B * C * C * h2 * h2);
    const double H =
      (A * A + B * B + C * C - (x * x + y * y + z * z)) / (2.0 * A * A * B * B * C * C * std::pow(h2, 1.5));
    const double root = std::sqrt(std::max(0.0, H * H - K));
    Truth        t;
    t.K1 = H + root;
    t.K2 = H - root;
    t.DirectionsKnown = false;
    return t;
  };
  return s;
}

/** Distance to a capped cylinder from the point's distance beyond its side (dr: distance from the axis
 * less the radius) and beyond its ends (dz: distance from the middle along the axis less half the length). */
inline double
CappedCylinderDistance(double dr, double dz)
{
  return std::min(std::max(dr, dz), 0.0) + std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
}

/** A pedunculated polyp on a flat wall: tissue where z <= 0, a spherical head of radius headRadius about
 * (0, 0, headHeight) and a cylindrical stalk of radius stalkRadius on the z axis joining them.  The
 * union's distance is exact outside the tissue, which is all the rendered edge needs; the truth is not
 * known in closed form (DirectionsKnown false, curvatures 0). */
inline Shape
PedunculatedPolyp(double headRadius, double headHeight, double stalkRadius)
{
  Shape s;
  s.Phi = [=](const Point3 & p) {
    const double head = std::hypot(p[0], p[1], p[2] - headHeight) - headRadius;
    // Capped cylinder from z = -1 to the head's centre.
    const double halfLength = 0.5 * (headHeight + 1.0);
    const double dr = std::hypot(p[0], p[1]) - stalkRadius;
    const double dz = std::abs(p[2] - (0.5 * headHeight - 0.5)) - halfLength;
    return std::min(std::min(head, CappedCylinderDistance(dr, dz)), p[2]);
  };
  s.TruthAt = [](const Point3 &) {
    Truth t;
    t.DirectionsKnown = false;
    return t;
  };
  return s;
}

/** Deterministic standard normal numbers (xorshift64* + Box-Muller), the same on every platform. */
class NormalNoise
{
public:
  explicit NormalNoise(std::uint64_t seed)
      : m_State(seed * 2685821657736338717ull + 1)
  {}
  double
  Next()
  {
    if (m_HasSpare)
    {
      m_HasSpare = false;
      return m_Spare;
    }
    const double u1 = (static_cast<double>(NextBits() >> 11) + 0.5) / 9007199254740992.0;
    const double u2 = (static_cast<double>(NextBits() >> 11) + 0.5) / 9007199254740992.0;
    const double m = std::sqrt(-2.0 * std::log(u1));
    m_Spare = m * std::sin(2.0 * 3.14159265358979323846 * u2);
    m_HasSpare = true;
    return m * std::cos(2.0 * 3.14159265358979323846 * u2);
  }

private:
  std::uint64_t
  NextBits()
  {
    m_State ^= m_State >> 12;
    m_State ^= m_State << 25;
    m_State ^= m_State >> 27;
    return m_State * 2685821657736338717ull;
  }
  std::uint64_t m_State;
  bool          m_HasSpare{ false };
  double        m_Spare{ 0.0 };
};

/** Grid of a test volume. */
struct Grid
{
  std::array<unsigned int, 3> Size{ { 64, 64, 64 } };
  std::array<double, 3>       Spacing{ { 1.0, 1.0, 1.0 } };
  Point3                      Origin{ { 0.0, 0.0, 0.0 } };
  /** Rotation (row-major) applied as the image's direction cosines. */
  std::array<double, 9> Direction{ { 1, 0, 0, 0, 1, 0, 0, 0, 1 } };
};

/** Renders f = low + (high - low) (1 - erf(phi / (sqrt 2 w))) / 2, plus white noise of the given
 * standard deviation. */
inline ImageType::Pointer
Render(const Shape & shape,
       const Grid &  grid,
       double        edgeWidth = 1.0,
       double        low = -1000.0,
       double        high = 0.0,
       double        noise = 0.0,
       std::uint64_t seed = 1)
{
  auto                  image = ImageType::New();
  ImageType::RegionType region;
  ImageType::SizeType   size;
  for (unsigned int a = 0; a < 3; ++a)
  {
    size[a] = grid.Size[a];
  }
  region.SetSize(size);
  image->SetRegions(region);
  ImageType::SpacingType   spacing;
  ImageType::PointType     origin;
  ImageType::DirectionType direction;
  for (unsigned int a = 0; a < 3; ++a)
  {
    spacing[a] = grid.Spacing[a];
    origin[a] = grid.Origin[a];
    for (unsigned int c = 0; c < 3; ++c)
    {
      direction(a, c) = grid.Direction[3 * a + c];
    }
  }
  image->SetSpacing(spacing);
  image->SetOrigin(origin);
  image->SetDirection(direction);
  image->Allocate();
  NormalNoise random(seed);
  float *     buffer = image->GetBufferPointer();
  std::size_t offset = 0;
  for (unsigned int k = 0; k < size[2]; ++k)
  {
    for (unsigned int j = 0; j < size[1]; ++j)
    {
      for (unsigned int i = 0; i < size[0]; ++i, ++offset)
      {
        ImageType::IndexType index = { { i, j, k } };
        ImageType::PointType p;
        image->TransformIndexToPhysicalPoint(index, p);
        const double phi = shape.Phi({ { p[0], p[1], p[2] } });
        double       v = low + (high - low) * 0.5 * std::erfc(phi / (std::sqrt(2.0) * edgeWidth));
        if (noise > 0.0)
        {
          v += noise * random.Next();
        }
        buffer[offset] = static_cast<float>(v);
      }
    }
  }
  return image;
}

/** The pedunculated polyp of PedunculatedPolyp(3, 9, 1.2) (head radius 3 mm, 9 mm above the wall, stalk
 * radius 1.2 mm) in 48^3 voxels of 0.5 mm, tissue 0 HU and air -1000 HU with an erf edge of 0.5 mm: its
 * -500 level set is the shape's boundary. */
struct PedunculatedPolypScene
{
  static constexpr double Iso = -500.0;
  Shape                   Polyp = PedunculatedPolyp(3.0, 9.0, 1.2);
  ImageType::Pointer      Image;
  PedunculatedPolypScene()
  {
    Grid g;
    g.Size = { { 48, 48, 48 } };
    g.Spacing = { { 0.5, 0.5, 0.5 } };
    g.Origin = { { -11.75, -11.75, -6.0 } };
    Image = Render(Polyp, g, 0.5, -1000.0, 0.0);
  }
};

/** Angle in degrees between two line directions (sign ignored). */
inline double
LineAngleDegrees(const Vector<double, 3> & a, const Vector<double, 3> & b)
{
  const double c = std::abs(a * b) / (a.GetNorm() * b.GetNorm());
  return std::acos(std::min(1.0, c)) * 180.0 / 3.14159265358979323846;
}

} // end namespace LinesOfCurvatureTest
} // end namespace itk

#endif
