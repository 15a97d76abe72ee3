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
#ifndef PolypCadRenderPatch_h
#define PolypCadRenderPatch_h

// VTK renderings of a candidate patch (paper Figs. 3, 8, 9, 12): the colon wall's iso-surface, Phong-shaded,
// seen from the lumen, with the lines of curvature as tubes.  VTK lives here, in the command-line program,
// never in the module's library.
#include "itkCTVolumeReader.h"
#include "itkStreamlineSet.h"

#include <array>
#include <cstddef>
#include <string>
#include <vector>

class vtkRenderWindow;

namespace polypcad {

/** Family colours of the renderings and plots (RGB in [0, 1]). */
constexpr std::array<double, 3> MaximumLineColour{ { 0.90, 0.16, 0.10 } };  // lines along e1: red
constexpr std::array<double, 3> MinimumLineColour{ { 0.12, 0.40, 0.95 } };  // lines along e2: blue
constexpr std::array<double, 3> SelectedLineColour{ { 1.00, 0.86, 0.00 } }; // selected neck lines: yellow
constexpr std::array<double, 3> WallColour{ { 0.92, 0.78, 0.68 } };         // the colon wall
constexpr std::array<double, 3> BackgroundColour{ { 0.06, 0.06, 0.08 } };

/** What to render around one patch.
 * - Center: the candidate centre (mm, LPS); the camera looks at it.
 * - Normal: unit normal of the wall at the centre (into the lumen, N = -grad f/|grad f|); the camera sits on
 *   Center + d Normal.  PatchViewNormal() computes it.
 * - Radius: patch radius (mm), default 16 (paper 4.3); the iso-surface is clipped to this sphere.
 * - IsoValue: HU of the wall's iso-surface, default -650.
 * - Streamlines: the lines of the patch; ShowMaximum / ShowMinimum pick the families drawn.
 * - Selected: indices into Streamlines drawn highlighted (thicker, yellow) instead of in their family colour.
 * - Caption: one line written in the top left corner, above the legend (may be empty). */
struct PatchView
{
  std::array<double, 3>                          Center{ { 0.0, 0.0, 0.0 } };
  std::array<double, 3>                          Normal{ { 0.0, 0.0, 1.0 } };
  double                                         Radius{ 16.0 };
  double                                         IsoValue{ -650.0 };
  std::vector<itk::LinesOfCurvature::Streamline> Streamlines;
  std::vector<std::size_t>                       Selected;
  bool                                           ShowMaximum{ true };
  bool                                           ShowMinimum{ true };
  bool                                           ShowSelectedLegend{ false };
  std::string                                    Caption;
};

/** The wall normal (into the lumen) at the iso-surface point nearest to `center`: the centre is projected
 * onto the input's iso-surface (paper 4.2.2) and N is taken from the Gaussian derivatives (sigma mm, 4.2.1).
 * Throws a one-line message when there is no surface near the centre. */
std::array<double, 3>
PatchViewNormal(const itk::LinesOfCurvature::CTImageType * image,
                const std::array<double, 3> &              center,
                double                                     sigma,
                double                                     isoValue);

/** Renders the patch off-screen into a PNG of width x height pixels (written under a temporary name and
 * renamed into place).  Identical input gives an identical image.  Needs an X display: the one in DISPLAY,
 * else a private Xvfb started for the process (EnsureRenderingDisplay). */
void
RenderPatchPNG(const itk::LinesOfCurvature::CTImageType * image,
               const PatchView &                          view,
               int                                        width,
               int                                        height,
               const std::string &                        fileName);

/** Grabs the window's back buffer (RGB) into a PNG, written under a temporary name and renamed into place. */
void
WriteRenderWindowPNG(vtkRenderWindow * window, const std::string & fileName);

/** Writes the patch's iso-surface (flying edges on the voxels within the patch sphere, clipped to it, with
 * point normals; LPS mm) as VTK XML polydata, atomically. */
void
WritePatchSurfaceVTP(const itk::LinesOfCurvature::CTImageType * image,
                     const PatchView &                          view,
                     const std::string &                        fileName);

/** Makes sure an X display is available to VTK's render window (Debian's VTK 9.1 renders through X only:
 * no OSMesa, no EGL).  When DISPLAY is unset or cannot be opened, starts `Xvfb -displayfd` (a free display
 * number, no TCP) as a child of this process, points DISPLAY at it, and stops it when the process ends.
 * Throws a one-line message when neither works. */
void
EnsureRenderingDisplay();

/** One off-screen render window of the given size for the whole process, without renderers: the patches of a run
 * are drawn one after another in it, so that the window, its OpenGL context and its compiled shaders are made once
 * (with Mesa's software renderer most of a patch's time otherwise).  It lives until the process ends, and goes
 * before the display EnsureRenderingDisplay started (made after it).  Not for use by two threads at once. */
vtkRenderWindow *
SharedOffscreenWindow(int width, int height);

/** "WxH" -> width, height within [16, 8192]; throws UsageError naming `option` otherwise. */
std::array<int, 2>
ParseRenderSize(const std::string & text, const std::string & option);

} // namespace polypcad

#endif
