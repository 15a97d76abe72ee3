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
#ifndef itkColonTestScenes_h
#define itkColonTestScenes_h

// Small analytic colon scenes for the lumen and candidate tests: an air tube along z in soft tissue,
// inside a cylindrical body surrounded by outside air, with spherical-cap bumps on the wall (polyps of
// known centre and diameter), thin ring folds, and extra air or dense bodies.  Rendered with the erf
// edge of itkAnalyticVolumes.h, so every edge has partial volume.

#include "itkAnalyticVolumes.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace itk {
namespace LinesOfCurvatureTest {

struct SceneBump
{
  double Angle{ 0.0 };    ///< around the tube axis, rad (0 = +x)
  double Z{ 0.0 };        ///< mm
  double Diameter{ 8.0 }; ///< mm; a sphere of this diameter centred on the wall: a hemispherical cap
  /** > 0: a pedunculated polyp instead, its spherical head this far (mm) off the wall on a cylindrical
   * stalk of StalkDiameter along the wall's normal. */
  double Stalk{ 0.0 };
  double StalkDiameter{ 3.0 }; ///< mm
};

struct SceneFold
{
  double Z{ 0.0 };         ///< mm
  double Height{ 5.0 };    ///< how far it stands into the lumen, mm
  double Thickness{ 2.5 }; ///< along the tube, mm
};

struct SceneSphere
{
  Point3 Centre{ { 0.0, 0.0, 0.0 } };
  double Radius{ 5.0 };
};

struct TubeScene
{
  double                   TubeRadius{ 22.0 };
  Point3                   TubeAxis{ { 0.0, 0.0, 0.0 } }; ///< the axis passes through (x, y) of this point
  double                   BodyRadius{ 32.0 };            ///< about the z axis; outside is air
  std::vector<SceneBump>   Bumps;
  std::vector<SceneFold>   Folds;
  std::vector<SceneSphere> AirBodies; ///< air spheres cut out of the tissue (lungs, gas bubbles)
  double                   TissueHU{ 40.0 };
  double                   AirHU{ -1000.0 };
  double                   EdgeWidth{ 0.8 };
  double                   Noise{ 20.0 };

  /** Physical centre of a bump's sphere: on the undisturbed wall, or a pedunculated polyp's head centre. */
  Point3
  BumpCentre(const SceneBump & b) const
  {
    const double r = b.Stalk > 0.0 ? TubeRadius - b.Stalk - 0.5 * b.Diameter : TubeRadius;
    return { { TubeAxis[0] + r * std::cos(b.Angle), TubeAxis[1] + r * std::sin(b.Angle), b.Z } };
  }

  /** Signed distance to the tissue (negative inside tissue). */
  double
  Phi(const Point3 & p) const
  {
    const double rho = std::hypot(p[0] - TubeAxis[0], p[1] - TubeAxis[1]);
    double       phi = TubeRadius - rho;
    for (const auto & b : Bumps)
    {
      const Point3 c = BumpCentre(b);
      phi = std::min(phi, std::hypot(p[0] - c[0], p[1] - c[1], p[2] - c[2]) - 0.5 * b.Diameter);
      if (b.Stalk > 0.0)
      {
        // Capped cylinder along the inward normal u from 1 mm inside the wall to the head's centre.
        const double u[2] = { -std::cos(b.Angle), -std::sin(b.Angle) };
        const double w[3] = { p[0] - (TubeAxis[0] + (TubeRadius + 1.0) * std::cos(b.Angle)),
                              p[1] - (TubeAxis[1] + (TubeRadius + 1.0) * std::sin(b.Angle)),
                              p[2] - b.Z };
        const double along = w[0] * u[0] + w[1] * u[1];
        const double across = std::hypot(w[0] - along * u[0], w[1] - along * u[1], w[2]);
        const double half = 0.5 * (1.0 + b.Stalk + 0.5 * b.Diameter);
        const double dr = across - 0.5 * b.StalkDiameter;
        const double dz = std::abs(along - half) - half;
        phi = std::min(phi, CappedCylinderDistance(dr, dz));
      }
    }
    for (const auto & f : Folds)
    {
      // A ring ridge: a slab across the tube ending in a rounded crest at radius TubeRadius - Height.
      const double half = 0.5 * f.Thickness;
      const double crest = TubeRadius - f.Height + half; // radius of the crest's centre line
      const double dz = std::abs(p[2] - f.Z);
      const double ring = std::hypot(rho - crest, dz) - half;
      const double slab = std::max(dz - half, crest - rho);
      phi = std::min(phi, std::min(ring, slab));
    }
    phi = std::max(phi, std::hypot(p[0], p[1]) - BodyRadius); // everything lies inside the body
    for (const auto & a : AirBodies)
    {
      phi = std::max(phi, a.Radius - std::hypot(p[0] - a.Centre[0], p[1] - a.Centre[1], p[2] - a.Centre[2]));
    }
    return phi;
  }

  ImageType::Pointer
  Render(const Grid & grid, std::uint64_t seed = 1) const
  {
    Shape s;
    s.Phi = [this](const Point3 & p) { return this->Phi(p); };
    s.TruthAt = [](const Point3 &) { return Truth{}; };
    return LinesOfCurvatureTest::Render(s, grid, EdgeWidth, AirHU, TissueHU, Noise, seed);
  }
};

/** A grid of the paper's voxels (0.77 x 0.77 x 1.6 mm) centred on the z axis. */
inline Grid
CentredGrid(double width, double length, std::array<double, 3> spacing = { { 0.77, 0.77, 1.6 } })
{
  Grid g;
  g.Spacing = spacing;
  const double extent[3] = { width, width, length };
  for (unsigned int a = 0; a < 3; ++a)
  {
    g.Size[a] = static_cast<unsigned int>(std::ceil(extent[a] / spacing[a])) + 1;
    g.Origin[a] = -0.5 * (g.Size[a] - 1) * spacing[a];
  }
  return g;
}

} // end namespace LinesOfCurvatureTest
} // end namespace itk

#endif
