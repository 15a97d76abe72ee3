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
#ifndef itkSessilePolypPhantom_h
#define itkSessilePolypPhantom_h

// A CT-like phantom for the streamline tests and benchmark: the inside of an air-filled colon tube
// (radius TubeRadius about the z axis, tissue outside) with sessile polyps on its wall.  Each polyp is
// a ball centred on the wall, joined to the wall by a smooth minimum of the two signed distances, which
// makes a concave (anticlastic) neck around it.  Voxels 0.77 x 0.77 x 1.6 mm, air -1000 HU, tissue
// 40 HU, erf edge, white noise (default 20 HU).

#include "itkAnalyticVolumes.h"

#include <algorithm>
#include <vector>

namespace itk {
namespace LinesOfCurvatureTest {

struct SessilePolyp
{
  double Z{ 0.0 };      ///< position along the tube (mm); the polyp sits on the wall at +x
  double Radius{ 5.0 }; ///< radius of the polyp's ball (mm)
};

struct SessilePolypPhantom
{
  double                    TubeRadius{ 25.0 };
  double                    Blend{ 2.5 }; ///< width of the smooth minimum at the neck (mm)
  double                    EdgeWidth{ 1.0 };
  double                    Noise{ 20.0 };
  std::vector<SessilePolyp> Polyps{ SessilePolyp{} };

  /** Centre of polyp i's ball: on the wall. */
  Point3
  PolypCentre(std::size_t i) const
  {
    return { { TubeRadius, 0.0, Polyps[i].Z } };
  }
  /** Polyp i's tip on the surface (protruding into the lumen, towards -x). */
  Point3
  PolypTip(std::size_t i) const
  {
    return { { TubeRadius - Polyps[i].Radius, 0.0, Polyps[i].Z } };
  }

  Shape
  MakeShape() const
  {
    const double              tube = TubeRadius, k = Blend;
    const std::vector<Point3> centres = [&] {
      std::vector<Point3> c;
      for (std::size_t i = 0; i < Polyps.size(); ++i)
      {
        c.push_back(PolypCentre(i));
      }
      return c;
    }();
    std::vector<double> radii;
    for (const auto & p : Polyps)
    {
      radii.push_back(p.Radius);
    }
    Shape s;
    s.Phi = [=](const Point3 & p) {
      double phi = tube - std::hypot(p[0], p[1]); // negative in the tissue outside the tube
      for (std::size_t i = 0; i < centres.size(); ++i)
      {
        const double b = std::hypot(p[0] - centres[i][0], p[1] - centres[i][1], p[2] - centres[i][2]) - radii[i];
        const double h = std::max(k - std::abs(phi - b), 0.0) / k;
        phi = std::min(phi, b) - h * h * k / 4.0;
      }
      return phi;
    };
    s.TruthAt = [](const Point3 &) { return Truth{}; };
    return s;
  }

  /** The volume: covers the wall within 24 mm of every polyp (in y and z). */
  ImageType::Pointer
  Render(std::uint64_t seed = 7) const
  {
    double zMin = 0.0, zMax = 0.0;
    for (const auto & p : Polyps)
    {
      zMin = std::min(zMin, p.Z);
      zMax = std::max(zMax, p.Z);
    }
    Grid g;
    g.Spacing = { { 0.77, 0.77, 1.6 } };
    g.Size = { { 32, 64, static_cast<unsigned int>(std::ceil((zMax - zMin + 48.0) / 1.6)) + 1 } };
    g.Origin = { { TubeRadius - 13.0, -0.5 * 63 * 0.77, zMin - 24.0 } };
    return LinesOfCurvatureTest::Render(MakeShape(), g, EdgeWidth, -1000.0, 40.0, Noise, seed);
  }

  /** The iso-value between air and tissue at the middle of the edge. */
  static constexpr double IsoValue = -480.0;
};

} // end namespace LinesOfCurvatureTest
} // end namespace itk

#endif
