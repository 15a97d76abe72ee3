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
#ifndef itkCurvatureLineTracer_h
#define itkCurvatureLineTracer_h

#include "LinesOfCurvatureExport.h"
#include "itkIsoSurfaceEvaluator.h"
#include "itkMultiThreaderBase.h"
#include "itkStreamlineSet.h"

#include <array>
#include <functional>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Tracing {

/** How each integration step is taken (§4.2.2). */
enum class IntegratorType : std::uint8_t
{
  Euler = 0,       ///< first order, as in the paper
  RungeKutta2 = 1, ///< midpoint rule
  RungeKutta4 = 2  ///< classical fourth-order Runge-Kutta
};

/** "euler", "rk2", "rk4". */
LinesOfCurvature_EXPORT const char *
IntegratorTypeName(IntegratorType integrator);

/** Which families a CurvatureStreamlineSource traces. */
enum class StreamlineFamilySelection : std::uint8_t
{
  Maximum = 0,
  Minimum = 1,
  Both = 2
};

/** How far apart streamlines of one family are placed (§4.2.3). */
enum class SeedingMode : std::uint8_t
{
  /** Seed distance d_s and validation distance d_v from the controlling curvature (the paper). */
  CurvatureControlled = 0,
  /** One fixed separation for both d_s and d_v (evenly spaced streamlines, for comparison). */
  EvenlySpaced = 1
};

/** How a line of curvature treats its own earlier points (the one stopping rule §4.2.3 leaves open). */
enum class TerminationRule : std::uint8_t
{
  /** The paper's stops (§4.2.3): a line ends near another line of its family (d_v), after
   * MaximumStepsPerHalf steps, off the patch or the image, or at a flat or umbilic point.  Its own earlier
   * points do not end it, so a line that spirals round a polyp neck goes on past one turn, unless it comes
   * within RetraceDistance of one of them more than 3 d_v of arc behind (Retraced): an exactly closed orbit is
   * traced once round, not forever.  Whether it is closed is judged afterwards by the rule of §5.2
   * (ClosureDistance, ClosureArcLength).  See LineSelfApproach. */
  Paper = 0,
  /** A line ends the first time it returns within d_v of its own points more than 3 d_v of arc behind, and
   * is recorded as closed with that distance as its gap (the forward half that comes back to its seed goes
   * on to the point of closest approach).  Kept for comparison. */
  Closure = 1
};

/** "paper" or "closure". */
LinesOfCurvature_EXPORT const char *
TerminationRuleName(TerminationRule rule);

/** The tracing and seeding parameters.  Lengths in mm; `Defaults(D)` derives them from the voxel's
 * longest diagonal D as the paper sets them (§4.2.2-4.2.3; see the README's table of defaults). */
struct LinesOfCurvature_EXPORT CurvatureLineTracerParameters
{
  /** Iso-value of the surface (intensity units, HU for CT).  Default -650. */
  double IsoValue{ -650.0 };
  /** Integration scheme.  Default Euler (the paper). */
  IntegratorType Integrator{ IntegratorType::Euler };
  /** Projection marching step d (mm, > 0).  Default D / 20 (§4.2.2). */
  double ProjectionStep{ 0.0 };
  /** How far the projection of a traced point or generated seed searches for the surface (mm, > 0).
   * Default 3 D. */
  double ProjectionSearch{ 0.0 };
  /** Sagitta bound epsL of a step (mm, > 0).  Default D / 10 (§4.2.2). */
  double EpsilonL{ 0.0 };
  /** Longest step Lmax (mm, > 0); also the step where |k| -> 0.  Default 0.3 mm (§4.2.2). */
  double MaximumStep{ 0.3 };
  /** Seeding bound eps1 (mm, > 0).  Default D / 10 (§4.2.3). */
  double Epsilon1{ 0.0 };
  /** Largest seed distance d_s and validation distance d_v (mm, > 0): both formulas grow without bound
   * as the controlling curvature |k| -> 0, so they are clamped here.  Default: d_s at |k| = 1/16 mm^-1
   * (the curvature of a sphere the size of the default patch), 2.4 mm for 1 mm voxels, 2.5 mm for
   * 0.77 x 0.77 x 1.6 mm. */
  double MaximumSpacing{ 0.0 };
  /** Curvature-controlled (default) or evenly spaced seeding. */
  SeedingMode Seeding{ SeedingMode::CurvatureControlled };
  /** Separation (mm, > 0) of the evenly spaced mode, used as both d_s and d_v.  Default 2 mm. */
  double EvenSpacing{ 2.0 };
  /** Whether tracing is confined to the patch (a ball of PatchRadius about PatchCenter). */
  bool                  UsePatch{ true };
  std::array<double, 3> PatchCenter{ { 0.0, 0.0, 0.0 } };
  /** Patch radius (mm, > 0).  Default 16 mm (§4.3). */
  double PatchRadius{ 16.0 };
  /** How far an initial seed (the patch centre or a given seed) may lie from the surface (mm, > 0).
   * Default: the patch radius. */
  double InitialSeedSearch{ 16.0 };
  /** A point is treated as umbilic (directions undefined: the line stops there) when
   * |k1 - k2| <= UmbilicTolerance * max(|k1|, |k2|), in [0, 1).  Default 0.02. */
  double UmbilicTolerance{ 0.02 };
  /** A seed is valid, and a streamline goes on, while it is at least (1 - SeparationTolerance) d_v from
   * every other streamline of its family; in [0, 1).  A seed placed at d_s across a curved surface and
   * projected lands almost exactly d_v from its own line (that is how eps2 follows from eps1), so a test
   * at exactly d_v would reject seeds and end neighbouring lines at the first wobble of the numbers.
   * Default 0.1. */
  double SeparationTolerance{ 0.1 };
  /** How a line treats its own earlier points.  Default Paper. */
  TerminationRule Termination{ TerminationRule::Paper };
  /** Paper rule: a line ends when it comes closer than this (mm, > 0, at most the grid cell MaximumSpacing or
   * EvenSpacing) to its own points more than 3 d_v of arc behind, i.e. when it retraces a closed orbit.  Default
   * eps1 = D / 10, the bound the seeding works to. */
  double RetraceDistance{ 0.0 };
  /** Paper rule, §5.2: a traced line is closed when two of its points lie closer than ClosureDistance (mm,
   * > 0) with at least ClosureArcLength (mm, >= 0) of line between them.  Defaults 1 mm and 5 mm. */
  double ClosureDistance{ 1.0 };
  double ClosureArcLength{ 5.0 };
  /** Bound on integration steps of each half of a streamline (>= 1).  Default 2000. */
  unsigned int MaximumStepsPerHalf{ 2000 };
  /** Bound on streamlines per family (>= 1).  Default 1000. */
  unsigned int MaximumStreamlines{ 1000 };

  /** The defaults for a voxel of longest diagonal D (mm). */
  static CurvatureLineTracerParameters
  Defaults(double voxelDiagonal);

  /** Throws itk::ExceptionObject with a one-line message naming the first bad parameter. */
  void
  Validate() const;
};

/** \class CurvatureLineTracer
 * \brief Traces lines of curvature on the implicit iso-surface of a volume (paper §4.2.2) and places
 * them with curvature-controlled seeding and spacing (§4.2.3).  Plain C++, no pipeline.
 *
 * Tracing: from a seed on the surface the line is followed forwards along the family's principal
 * direction (e1 for Maximum, e2 for Minimum, from IsoSurfaceEvaluator::Evaluate) and then backwards.
 * The directions are line fields, so each evaluated direction is flipped to agree with the previous
 * step's direction.  A step is Euler, midpoint (RK2) or classical RK4 of length
 * L = StepFormulas::StepLength(k, epsL, Lmax), where k is the normal curvature along the traced direction
 * (k1 when tracing e1, k2 when tracing e2: a straight step of length L along a direction of normal curvature k
 * ends epsL off the surface); L = Lmax wherever |k| -> 0.  Every new point is projected back onto the
 * iso-surface with IsoSurfaceEvaluator::Project (marching step d).
 *
 * A half ends (StreamlineStopReason) when the next point leaves the patch or the image, cannot be
 * projected, lies at a flat or umbilic point, would come closer than its d_v to another streamline of
 * the family (less SeparationTolerance), or after MaximumStepsPerHalf steps.  How it treats its own earlier
 * points is the TerminationRule: under Paper (the default) it ends only when it retraces itself (Retraced:
 * within RetraceDistance of its own points more than 3 d_v of arc behind) and Closed / ClosureGap are set
 * afterwards by the §5.2 rule (two points closer than ClosureDistance with ClosureArcLength of line between
 * them; the gap is the closest such approach); under Closure it ends the first time it returns within d_v of
 * its own points after an arc of 3 d_v (Closed; when the forward half comes back to its seed it continues to
 * the point of closest approach and records the miss distance as the closure gap).
 *
 * Seeding: the initial seeds (patch centre or given points) are projected onto the surface and taken
 * first; where the march along the gradient finds no surface within InitialSeedSearch (from inside a
 * pedunculated polyp's head it follows the stalk into the wall) the nearest surface point in any direction
 * is taken instead (IsoSurfaceEvaluator::NearestSurfacePoint).  A polyp's cap is nearly umbilic, so a line started
 * there may stop after a few steps and leave no usable seeds; therefore fallback candidates on rings of radius
 * MaximumSpacing, 2 MaximumSpacing, ... (up to the patch radius or 8 MaximumSpacing, about MaximumSpacing apart along
 * each ring, in the tangent plane of the projected initial seed) are kept aside and taken, in order, whenever the queue
 * below runs empty.  At every point of a traced line two candidate seeds are queued at +-d_s along T x g, with d_s =
 * StepFormulas::SeedSpacing(k, eps1, MaximumSpacing); when a candidate leaves the queue (first in, first out) it is
 * projected and taken only if it lies in the patch, is not degenerate, and is at least d_v =
 * StepFormulas::ValidationDistance(k, eps1, MaximumSpacing) (k at the seed; less SeparationTolerance) from every point
 * of the family's streamlines.  The run ends when the queue and the fallback candidates are exhausted, or after
 * MaximumStreamlines streamlines. Distances are found through a uniform grid of cell MaximumSpacing (or EvenSpacing).
 *
 * Every loop is bounded: steps per half, streamlines per family, and the queue (at most two candidates
 * per traced point).  Thread-safe: one tracer may trace several families concurrently; each call is
 * sequential and deterministic. */
class LinesOfCurvature_EXPORT CurvatureLineTracer
{
public:
  using PointType = std::array<double, 3>;

  struct FamilyResult
  {
    std::vector<Streamline> Streamlines;
    StreamlineFamilySummary Summary;
  };

  /** Validates the parameters (throws on bad ones).  The evaluator must outlive the tracer. */
  CurvatureLineTracer(const IsoSurfaceEvaluator & evaluator, const CurvatureLineTracerParameters & parameters);

  const CurvatureLineTracerParameters &
  GetParameters() const
  {
    return m_Parameters;
  }

  /** Called after every candidate seed taken from the queue, with the number taken so far and the number still
   * waiting (which grows as lines are traced): a measure of progress, from the tracing thread. */
  using SeedObserver = std::function<void(unsigned int tried, std::size_t waiting)>;

  /** Traces one family with seeding from the initial seeds (each projected onto the surface first). */
  FamilyResult
  TraceFamily(StreamlineFamily               family,
              const std::vector<PointType> & initialSeeds,
              const SeedObserver &           observer = {}) const;

  /** The curvature that controls the spacing of a family's lines (§4.2.3: the curvature across the line): k2
   * for Maximum, k1 for Minimum. */
  static double
  ControllingCurvature(StreamlineFamily family, const SurfaceGeometry & geometry)
  {
    return family == StreamlineFamily::Maximum ? geometry.K2 : geometry.K1;
  }
  /** The curvature that bounds a step (Fig. 5: the normal curvature along the traced direction, which
   * decides how far a straight step leaves the surface): k1 for Maximum, k2 for Minimum. */
  static double
  TracedCurvature(StreamlineFamily family, const SurfaceGeometry & geometry)
  {
    return family == StreamlineFamily::Maximum ? geometry.K1 : geometry.K2;
  }
  /** Step length L for the traced curvature k. */
  double
  StepLength(double k) const;
  /** Seed distance d_s for a controlling curvature k (EvenSpacing in the evenly spaced mode). */
  double
  SeedSpacing(double k) const;
  /** Validation distance d_v for a controlling curvature k (EvenSpacing in the evenly spaced mode). */
  double
  ValidationDistance(double k) const;
  /** True when the principal directions at this geometry are usable (status valid, not umbilic within
   * UmbilicTolerance). */
  bool
  HasDirections(const SurfaceGeometry & geometry) const;

private:
  const IsoSurfaceEvaluator &   m_Evaluator;
  CurvatureLineTracerParameters m_Parameters;
};

/** The streamlines of several patches, for instance every candidate of a scan, traced in parallel with
 * ITK's multi-threader: one work item per (patch, family), each traced sequentially from the patch centre
 * with `parameters` (PatchCenter replaced by the centre, PatchRadius by the radius).  The result is the
 * same whatever the number of work units: result[patch][i] belongs to families[i].  `threader` may be
 * null (then the global default multi-threader is used). */
LinesOfCurvature_EXPORT std::vector<std::vector<CurvatureLineTracer::FamilyResult>>
                        TracePatches(const IsoSurfaceEvaluator &                         evaluator,
                                     const CurvatureLineTracerParameters &               parameters,
                                     const std::vector<CurvatureLineTracer::PointType> & centres,
                                     double                                              radius,
                                     const std::vector<StreamlineFamily> &               families,
                                     MultiThreaderBase *                                 threader = nullptr);

} // end namespace Tracing
} // end namespace LinesOfCurvature
} // end namespace itk

#endif
