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
#include "itkColonPhantomConditions.h"
#include "itkEnumNameTable.h"
#include "itkColonPhantomModel.h"
#include "itkJsonValue.h"
#include "itkMacro.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <type_traits>

namespace itk {
namespace LinesOfCurvature {
inline namespace PhantomGenerator {

namespace {
constexpr double       Pi = 3.14159265358979323846;
constexpr double       LargestBudget = 100.0e6;
constexpr const char * Version = "LinesOfCurvature colon phantom family 2";

/** How a stratum moves the draws away from `standard`. */
struct StratumRule
{
  const char * Name;
  const char * Description;
};
const StratumRule Rules[] = {
  { "standard", "every factor over its whole range" },
  { "low-dose", "noise 50..80 HU" },
  { "thick-slices", "slice spacing and thickness 2..3 mm" },
  { "thin-slices", "slice spacing and thickness 0.5..0.8 mm (a shorter segment or a smaller field of view)" },
  { "smooth-kernel", "smooth kernel, in-plane PSF FWHM 1.5..2.0 mm" },
  { "sharp-kernel", "sharp kernel with 15..25 % edge overshoot, PSF FWHM 0.6..0.9 mm" },
  { "flat-lesions", "polyps mostly flat or lobulated" },
  { "prone", "patient prone: stool and fluid on the anterior wall" },
  { "feet-first", "patient feet-first" },
  { "coronal", "coronal acquisition plane" },
  { "sagittal", "sagittal acquisition plane" },
  { "narrow-lumen", "lumen radius 12..16 mm with a collapsed stretch of 5..10 mm" },
  { "tagged", "much tagged or coated stool and tagged fluid" },
  { "any", "one of the strata above, drawn from the seed" },
  { "fluid",
    "tagged fluid pools 5..25 mm deep at 300..1000 HU, a stretch filled in half, coated polyps, tagged stool" },
};
/** How many strata "any" draws from: those before it. */
constexpr std::size_t AnyCount = 13;

/** Draws a from the list with the given weights. */
template <typename T>
T
Pick(PortableRandom & random, std::initializer_list<std::pair<T, double>> choices)
{
  double total = 0.0;
  for (const auto & c : choices)
  {
    total += c.second;
  }
  double u = random.Uniform() * total;
  for (const auto & c : choices)
  {
    if (u < c.second)
    {
      return c.first;
    }
    u -= c.second;
  }
  return choices.begin()->first;
}

std::array<double, 4>
RandomRotation(PortableRandom & random)
{
  std::array<double, 4> q{};
  double                n = 0.0;
  for (auto & c : q)
  {
    c = random.Normal();
    n += c * c;
  }
  n = std::sqrt(std::max(n, 1e-300));
  for (auto & c : q)
  {
    c /= n;
  }
  return q;
}

// Reading and writing one field list: the visitor is called once per member, with its JSON name.
template <typename Visitor>
void
VisitPolyp(PhantomPolypConditions & p, Visitor & v)
{
  v("shape", p.Shape);
  v("diameter_mm", p.Diameter);
  v("protrusion", p.Protrusion);
  v("neck_fillet_mm", p.NeckFillet);
  v("axis_ratio", p.AxisRatio);
  v("middle_ratio", p.MiddleRatio);
  v("orientation", p.Orientation);
  v("hu_offset", p.HUOffset);
  v("lobes", p.Lobes);
  v("stalk_length_mm", p.StalkLength);
  v("stalk_radius_mm", p.StalkRadius);
  v("flat_height_mm", p.FlatHeight);
  v("coat_hu", p.CoatHU);
  v("coat_thickness_mm", p.CoatThickness);
  v("coat_half_angle_rad", p.CoatHalfAngle);
}

template <typename Visitor>
void
VisitStool(PhantomStoolConditions & s, Visitor & v)
{
  v("composition", s.Composition);
  v("placement", s.Placement);
  v("diameter_mm", s.Diameter);
  v("hu", s.HU);
  v("blobs", s.Blobs);
  v("wobble", s.Wobble);
  v("air_inclusions", s.AirInclusions);
  v("coat_hu", s.CoatHU);
  v("coat_thickness_mm", s.CoatThickness);
  v("coat_half_angle_rad", s.CoatHalfAngle);
}

template <typename Visitor>
void
VisitConditions(ColonPhantomConditions & c, Visitor & v)
{
  v("generator_version", c.GeneratorVersion);
  v("stratum", c.Stratum);
  v("seed", c.Seed);
  v("plane", c.Plane);
  v("prone", c.Prone);
  v("feet_first", c.FeetFirst);
  v("size", c.Size);
  v("spacing_mm", c.Spacing);
  v("slice_thickness_mm", c.SliceThickness);
  v("kernel", c.Kernel);
  v("psf_fwhm_mm", c.PsfFwhm);
  v("overshoot", c.Overshoot);
  v("noise_kind", c.NoiseKind);
  v("noise_hu", c.NoiseHU);
  v("noise_peak_per_mm", c.NoisePeak);
  v("field_of_view_half_mm", c.FieldOfView);
  v("body_semi_axes_mm", c.BodySemiAxisX, c.BodySemiAxisY);
  v("air_hu", c.AirHU);
  v("fat_hu", c.FatHU);
  v("wall_hu", c.WallHU);
  v("wall_thickness_mm", c.WallThickness);
  v("segment_length_mm", c.SegmentLength);
  v("lumen_radius_mm", c.LumenRadius);
  v("lumen_radius_amplitude_mm", c.LumenRadiusAmplitude);
  v("lumen_radius_wavelength_mm", c.LumenRadiusWavelength);
  v("lumen_radius_phase_rad", c.LumenRadiusPhase);
  v("narrowing_radius_mm", c.NarrowingRadius);
  v("narrowing_centre", c.NarrowingCentre);
  v("narrowing_length_mm", c.NarrowingLength);
  v("fold_gap_mm", c.FoldGap[0], c.FoldGap[1]);
  v("fold_height_mm", c.FoldHeight[0], c.FoldHeight[1]);
  v("fold_half_width_mm", c.FoldHalfWidth[0], c.FoldHalfWidth[1]);
  v("fold_knob_probability", c.FoldKnobProbability);
  v("fold_tips", c.FoldTips);
  v("polyps", c.Polyps);
  v("stool", c.Stool);
  v("bumps", c.Bumps);
  v("rectal_tube", c.RectalTube);
  v("rectal_tube_open", c.RectalTubeOpen);
  v("tube_hu", c.TubeHU);
  v("balloon_diameter_mm", c.BalloonDiameter);
  v("ileocecal_valve", c.IleocecalValve);
  v("valve_fat_hu", c.ValveFatHU);
  v("valve_length_mm", c.ValveLength);
  v("valve_height_mm", c.ValveHeight);
  v("fluid_depth_mm", c.FluidDepth);
  v("fluid_hu", c.FluidHU);
  v("filled_length_mm", c.FilledLength);
  v("filled_centre", c.FilledCentre);
}

const char *
EnumName(PolypShape e)
{
  return PolypShapeName(e);
}
const char *
EnumName(PhantomPlane e)
{
  return PhantomPlaneName(e);
}
const char *
EnumName(PhantomKernel e)
{
  return PhantomKernelName(e);
}
const char *
EnumName(PhantomNoiseKind e)
{
  return PhantomNoiseKindName(e);
}
const char *
EnumName(StoolComposition e)
{
  return StoolCompositionName(e);
}
const char *
EnumName(StoolPlacement e)
{
  return StoolPlacementName(e);
}

template <typename E>
constexpr int EnumCount = 4;
template <>
constexpr int EnumCount<PhantomPlane> = 3;
template <>
constexpr int EnumCount<PhantomKernel> = 3;
template <>
constexpr int EnumCount<PhantomNoiseKind> = 2;
template <>
constexpr int EnumCount<StoolComposition> = 3;
template <>
constexpr int EnumCount<StoolPlacement> = 2;

struct Writer
{
  JsonValue Out = JsonValue::MakeObject();

  void
  operator()(const char * name, double v)
  {
    Out.Set(name, JsonValue::MakeNumber(v));
  }
  void
  operator()(const char * name, double a, double b)
  {
    auto pair = JsonValue::MakeArray();
    pair.Append(JsonValue::MakeNumber(a));
    pair.Append(JsonValue::MakeNumber(b));
    Out.Set(name, pair);
  }
  void
  operator()(const char * name, bool v)
  {
    Out.Set(name, JsonValue::MakeBoolean(v));
  }
  void
  operator()(const char * name, unsigned int v)
  {
    Out.Set(name, JsonValue::MakeNumber(v));
  }
  void
  operator()(const char * name, std::uint64_t v)
  {
    // A seed above 2^53 would not survive a JSON number: it is written as a string too.
    Out.Set(name, JsonValue::MakeNumber(static_cast<double>(v)));
    Out.Set(std::string(name) + "_text", JsonValue::MakeString(std::to_string(v)));
  }
  void
  operator()(const char * name, const std::string & v)
  {
    Out.Set(name, JsonValue::MakeString(v));
  }
  template <typename E, typename = std::enable_if_t<std::is_enum<E>::value>>
  void
  operator()(const char * name, E e)
  {
    Out.Set(name, JsonValue::MakeString(EnumName(e)));
  }
  template <typename T, std::size_t N>
  void
  operator()(const char * name, const std::array<T, N> & a)
  {
    auto array = JsonValue::MakeArray();
    for (const auto & x : a)
    {
      array.Append(JsonValue::MakeNumber(static_cast<double>(x)));
    }
    Out.Set(name, array);
  }
  template <typename T>
  void
  operator()(const char * name, std::vector<T> & items)
  {
    auto array = JsonValue::MakeArray();
    for (auto & item : items)
    {
      Writer w;
      Visit(item, w);
      array.Append(w.Out);
    }
    Out.Set(name, array);
  }
  static void
  Visit(PhantomPolypConditions & p, Writer & w)
  {
    VisitPolyp(p, w);
  }
  static void
  Visit(PhantomStoolConditions & s, Writer & w)
  {
    VisitStool(s, w);
  }
};

struct Reader
{
  const JsonValue & In;
  std::string       Context;

  const JsonValue &
  Member(const char * name) const
  {
    return In.Get(name, Context);
  }
  std::string
  Where(const char * name) const
  {
    return Context + "." + name;
  }
  void
  operator()(const char * name, double & v) const
  {
    // Members added with the stratum fluid: absent from the truth files of earlier scans (their value 0 there).
    static const char * const added[] = {
      "coat_hu", "coat_thickness_mm", "coat_half_angle_rad", "filled_length_mm", "filled_centre"
    };
    if (!In.Has(name) &&
        std::any_of(std::begin(added), std::end(added), [name](const char * a) { return std::string(a) == name; }))
    {
      return;
    }
    v = Member(name).AsNumber(Where(name));
  }
  void
  operator()(const char * name, double & a, double & b) const
  {
    const auto & array = Member(name).AsArray(Where(name));
    if (array.size() != 2)
    {
      itkGenericExceptionMacro(<< Where(name) << ": expected 2 numbers");
    }
    a = array[0].AsNumber(Where(name));
    b = array[1].AsNumber(Where(name));
  }
  void
  operator()(const char * name, bool & v) const
  {
    v = Member(name).AsBoolean(Where(name));
  }
  void
  operator()(const char * name, unsigned int & v) const
  {
    const double x = Member(name).AsNumber(Where(name));
    if (!(x >= 0.0 && x <= 4294967295.0) || x != std::floor(x))
    {
      itkGenericExceptionMacro(<< Where(name) << ": expected a whole number");
    }
    v = static_cast<unsigned int>(x);
  }
  void
  operator()(const char * name, std::uint64_t & v) const
  {
    const std::string & text = Member((std::string(name) + "_text").c_str()).AsString(Where(name));
    if (text.empty() || text.size() > 20 || text.find_first_not_of("0123456789") != std::string::npos)
    {
      itkGenericExceptionMacro(<< Where(name) << ": expected a whole number");
    }
    v = std::stoull(text);
  }
  void
  operator()(const char * name, std::string & v) const
  {
    v = Member(name).AsString(Where(name));
  }
  template <typename E, typename = std::enable_if_t<std::is_enum<E>::value>>
  void
  operator()(const char * name, E & e) const
  {
    const std::string & text = Member(name).AsString(Where(name));
    for (int n = 0; n < EnumCount<E>; ++n)
    {
      if (text == EnumName(static_cast<E>(n)))
      {
        e = static_cast<E>(n);
        return;
      }
    }
    itkGenericExceptionMacro(<< Where(name) << ": unknown value \"" << text << "\"");
  }
  template <typename T, std::size_t N>
  void
  operator()(const char * name, std::array<T, N> & a) const
  {
    const auto & array = Member(name).AsArray(Where(name));
    if (array.size() != N)
    {
      itkGenericExceptionMacro(<< Where(name) << ": expected " << N << " numbers");
    }
    for (std::size_t n = 0; n < N; ++n)
    {
      a[n] = static_cast<T>(array[n].AsNumber(Where(name)));
    }
  }
  template <typename T>
  void
  operator()(const char * name, std::vector<T> & items) const
  {
    const auto & array = Member(name).AsArray(Where(name));
    items.assign(array.size(), T{});
    for (std::size_t n = 0; n < array.size(); ++n)
    {
      Reader r{ array[n], Where(name) + "[" + std::to_string(n) + "]" };
      Visit(items[n], r);
    }
  }
  static void
  Visit(PhantomPolypConditions & p, Reader & r)
  {
    VisitPolyp(p, r);
  }
  static void
  Visit(PhantomStoolConditions & s, Reader & r)
  {
    VisitStool(s, r);
  }
};
} // namespace

// ----------------------------------------------------------------------------------------------------
const char *
PhantomNoiseKindName(PhantomNoiseKind kind)
{
  return kind == PhantomNoiseKind::White ? "white" : "ct";
}

const char *
PhantomKernelName(PhantomKernel kernel)
{
  using K = PhantomKernel;
  static constexpr NamedEnumerator<K> names[] = { { K::Smooth, "smooth" },
                                                  { K::Standard, "standard" },
                                                  { K::Sharp, "sharp" } };
  return NameInTable(names, kernel);
}

const char *
PhantomPlaneName(PhantomPlane plane)
{
  using P = PhantomPlane;
  static constexpr NamedEnumerator<P> names[] = { { P::Axial, "axial" },
                                                  { P::Coronal, "coronal" },
                                                  { P::Sagittal, "sagittal" } };
  return NameInTable(names, plane);
}

const char *
StoolCompositionName(StoolComposition composition)
{
  using C = StoolComposition;
  static constexpr NamedEnumerator<C> names[] = { { C::Untagged, "untagged" },
                                                  { C::Tagged, "tagged" },
                                                  { C::Coated, "coated" } };
  return NameInTable(names, composition);
}

const char *
StoolPlacementName(StoolPlacement placement)
{
  return placement == StoolPlacement::Dependent ? "dependent" : "adherent";
}

const std::vector<PhantomStratum> &
PhantomStrata()
{
  static const std::vector<PhantomStratum> strata = [] {
    std::vector<PhantomStratum> list;
    for (const auto & r : Rules)
    {
      list.push_back({ r.Name, r.Description });
    }
    return list;
  }();
  return strata;
}

std::array<double, 9>
PhantomDirection(PhantomPlane plane, bool prone, bool feetFirst)
{
  // Columns: the row direction, the column direction and the slice normal of the scanner's grid, for a
  // head-first supine patient ...
  std::array<std::array<double, 3>, 3> axes;
  switch (plane)
  {
    case PhantomPlane::Axial:
      axes = { { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } } };
      break;
    case PhantomPlane::Coronal:
      axes = { { { 1, 0, 0 }, { 0, 0, -1 }, { 0, 1, 0 } } };
      break;
    case PhantomPlane::Sagittal:
      axes = { { { 0, 1, 0 }, { 0, 0, -1 }, { -1, 0, 0 } } };
      break;
  }
  // ... and seen from the patient turned in the scanner: prone is half a turn about the long axis (z),
  // feet-first half a turn about the vertical (y).  Both keep the frame right-handed.
  const double          flip[3] = { (prone != feetFirst) ? -1.0 : 1.0, prone ? -1.0 : 1.0, feetFirst ? -1.0 : 1.0 };
  std::array<double, 9> d{};
  for (unsigned column = 0; column < 3; ++column)
  {
    for (unsigned row = 0; row < 3; ++row)
    {
      d[row * 3 + column] = flip[row] * axes[column][row];
    }
  }
  return d;
}

namespace {
/** Whether the scan's stratum is the one named. */
struct StratumIs
{
  std::string Name;
  bool
  operator()(const char * name) const
  {
    return Name == name;
  }
};

// The acquisition: plane, position, sampling, kernel (blur) and noise.
void
DrawAcquisition(PortableRandom & random, const StratumIs & is, ColonPhantomConditions & c)
{
  c.Plane =
    is("coronal") ? PhantomPlane::Coronal
    : is("sagittal")
      ? PhantomPlane::Sagittal
      : Pick<PhantomPlane>(
          random, { { PhantomPlane::Axial, 0.8 }, { PhantomPlane::Coronal, 0.1 }, { PhantomPlane::Sagittal, 0.1 } });
  c.Prone = is("prone") || random.Uniform() < 0.25;
  c.FeetFirst = is("feet-first") || random.Uniform() < 0.2;
  const double pixel = random.Uniform(0.5, 0.9);
  double       thickness = random.Uniform(0.5, 3.0);
  double       spacing = std::min(3.0, std::max(0.5, thickness * random.Uniform(0.5, 1.25)));
  if (is("thick-slices"))
  {
    thickness = random.Uniform(2.0, 3.0);
    spacing = random.Uniform(2.0, thickness);
  }
  else if (is("thin-slices"))
  {
    thickness = random.Uniform(0.5, 0.8);
    spacing = random.Uniform(0.5, thickness);
  }
  c.SliceThickness = thickness;
  c.Spacing = { { pixel, pixel, spacing } };

  c.Kernel =
    is("smooth-kernel") ? PhantomKernel::Smooth
    : is("sharp-kernel")
      ? PhantomKernel::Sharp
      : Pick<PhantomKernel>(
          random, { { PhantomKernel::Smooth, 0.3 }, { PhantomKernel::Standard, 0.5 }, { PhantomKernel::Sharp, 0.2 } });
  switch (c.Kernel)
  {
    case PhantomKernel::Smooth:
      c.PsfFwhm = is("smooth-kernel") ? random.Uniform(1.5, 2.0) : random.Uniform(1.2, 2.0);
      c.NoisePeak = random.Uniform(0.15, 0.25);
      break;
    case PhantomKernel::Standard:
      c.PsfFwhm = random.Uniform(0.8, 1.5);
      c.NoisePeak = random.Uniform(0.25, 0.35);
      break;
    case PhantomKernel::Sharp:
      c.PsfFwhm = random.Uniform(0.6, is("sharp-kernel") ? 0.9 : 1.0);
      c.Overshoot = is("sharp-kernel") ? random.Uniform(0.15, 0.25) : random.Uniform(0.08, 0.25);
      c.NoisePeak = random.Uniform(0.35, 0.5);
      break;
  }
  c.NoiseKind = random.Uniform() < 0.8 ? PhantomNoiseKind::CTLike : PhantomNoiseKind::White;
  c.NoiseHU = is("low-dose") ? random.Uniform(50.0, 80.0) : random.Uniform(10.0, 80.0);
  // The peak stays below 0.7 of the in-plane Nyquist frequency.
  c.NoisePeak = c.NoiseKind == PhantomNoiseKind::White ? 0.0 : std::min(c.NoisePeak, 0.35 / pixel);
}

// The body, its tissue, the lumen (with its narrowing) and the folds.
void
DrawAnatomy(PortableRandom & random, const StratumIs & is, ColonPhantomConditions & c)
{
  c.BodySemiAxisX = random.Uniform(120.0, 170.0);
  c.BodySemiAxisY = random.Uniform(95.0, std::min(135.0, c.BodySemiAxisX - 10.0));
  c.FatHU = random.Uniform(-120.0, -80.0);
  c.WallHU = random.Uniform(20.0, 60.0);
  c.WallThickness = random.Uniform(1.5, 3.5);

  // Lumen.
  c.LumenRadius = is("narrow-lumen") ? random.Uniform(12.0, 16.0) : random.Uniform(12.0, 33.0);
  c.LumenRadiusAmplitude = std::min(35.0 - c.LumenRadius, random.Uniform(0.0, 4.0));
  c.LumenRadiusWavelength = random.Uniform(80.0, 200.0);
  c.LumenRadiusPhase = random.Uniform(0.0, 2.0 * Pi);
  const bool narrowing = is("narrow-lumen") || random.Uniform() < 0.25;
  c.NarrowingRadius = random.Uniform(5.0, 10.0);
  c.NarrowingCentre = random.Uniform(0.45, 0.8);
  c.NarrowingLength = random.Uniform(15.0, 40.0);
  if (!narrowing)
  {
    c.NarrowingRadius = 0.0;
  }

  // Folds.
  c.FoldGap[0] = random.Uniform(15.0, 22.0);
  c.FoldGap[1] = c.FoldGap[0] + random.Uniform(8.0, 20.0);
  c.FoldHeight[0] = random.Uniform(2.0, 4.0);
  c.FoldHeight[1] = random.Uniform(6.0, 10.0);
  c.FoldHalfWidth[0] = random.Uniform(1.5, 2.5);
  c.FoldHalfWidth[1] = random.Uniform(3.0, 4.5);
  c.FoldKnobProbability = random.Uniform(0.2, 0.5);
  c.FoldTips = static_cast<unsigned>(random.Uniform(2.0, 6.0));
}

// The grid: the body's cross-section (plus a margin) and the segment, cut to at most 30 M voxels by
// shortening the segment first, then narrowing the field of view, then shortening further.
double
DrawGrid(PortableRandom & random, double maximumVoxels, ColonPhantomConditions & c)
{
  const double outer = c.LumenRadius + c.LumenRadiusAmplitude + c.WallThickness;
  double       length = random.Uniform(150.0, 260.0);
  double       fov[2] = { c.BodySemiAxisX + 12.0, c.BodySemiAxisY + 12.0 };
  const auto   d = PhantomDirection(c.Plane, c.Prone, c.FeetFirst);
  double       lpsSpacing[3] = { 1.0, 1.0, 1.0 };
  for (unsigned axis = 0; axis < 3; ++axis)
  {
    for (unsigned row = 0; row < 3; ++row)
    {
      if (d[row * 3 + axis] != 0.0)
      {
        lpsSpacing[row] = c.Spacing[axis];
      }
    }
  }
  const auto halfZ = [&outer](double l) { return 0.5 * l + outer + 22.0; };
  const auto voxels = [&](double l, const double * f) {
    return std::ceil(2.0 * f[0] / lpsSpacing[0]) * std::ceil(2.0 * f[1] / lpsSpacing[1]) *
           std::ceil(2.0 * halfZ(l) / lpsSpacing[2]);
  };
  if (voxels(length, fov) > maximumVoxels)
  {
    length = std::max(110.0, length * maximumVoxels / voxels(length, fov) - 1.0);
  }
  if (voxels(length, fov) > maximumVoxels)
  {
    const double shrink = std::sqrt(maximumVoxels / voxels(length, fov)) * 0.995;
    fov[0] = std::max(outer + 30.0, fov[0] * shrink);
    fov[1] = std::max(outer + 30.0, fov[1] * shrink);
  }
  while (voxels(length, fov) > maximumVoxels && length > 70.0)
  {
    length -= 2.0;
  }
  c.SegmentLength = length;
  c.FieldOfView = { { fov[0], fov[1] } };
  const double lpsHalf[3] = { fov[0], fov[1], halfZ(length) };
  for (unsigned axis = 0; axis < 3; ++axis)
  {
    for (unsigned row = 0; row < 3; ++row)
    {
      if (d[row * 3 + axis] != 0.0)
      {
        c.Size[axis] = static_cast<unsigned>(std::ceil(2.0 * lpsHalf[row] / c.Spacing[axis]));
      }
    }
  }
  return length;
}

// Polyps: about one per 30 mm of colon, at least four.
void
DrawPolypConditions(PortableRandom & random, const StratumIs & is, double length, ColonPhantomConditions & c)
{
  const unsigned polyps = std::max(4u, static_cast<unsigned>(length / 30.0 + random.Uniform(0.0, 2.0)));
  for (unsigned n = 0; n < polyps; ++n)
  {
    PhantomPolypConditions p;
    p.Shape = is("flat-lesions") ? Pick<PolypShape>(random,
                                                    { { PolypShape::Flat, 0.5 },
                                                      { PolypShape::Lobulated, 0.3 },
                                                      { PolypShape::Sessile, 0.15 },
                                                      { PolypShape::Pedunculated, 0.05 } })
                                 : Pick<PolypShape>(random,
                                                    { { PolypShape::Sessile, 0.4 },
                                                      { PolypShape::Pedunculated, 0.2 },
                                                      { PolypShape::Flat, 0.2 },
                                                      { PolypShape::Lobulated, 0.2 } });
    // At most 0.9 of the narrowest lumen radius outside a collapsed stretch: the polyp must fit.
    const double smallest = p.Shape == PolypShape::Sessile ? 3.0 : 5.0;
    p.Diameter = random.Uniform(smallest, std::min(20.0, 0.9 * (c.LumenRadius - c.LumenRadiusAmplitude)));
    const double radius = 0.5 * p.Diameter;
    p.Protrusion = random.Uniform(0.2, 1.0);
    p.NeckFillet = radius * random.Uniform(0.0, 0.6);
    p.AxisRatio = random.Uniform() < 0.5 ? 1.0 : random.Uniform(1.0, 1.6);
    p.MiddleRatio = random.Uniform(1.0, p.AxisRatio);
    p.Orientation = RandomRotation(random);
    p.HUOffset = random.Uniform(-50.0, 100.0);
    if (p.Shape == PolypShape::Lobulated)
    {
      p.Lobes = 2 + static_cast<unsigned>(random.Uniform() * 3.0);
    }
    if (p.Shape == PolypShape::Pedunculated)
    {
      // The head stays within 0.8 of the narrowest radius above the wall.
      p.StalkLength = std::max(
        0.3 * radius,
        std::min(radius * random.Uniform(0.5, 1.5), 0.8 * (c.LumenRadius - c.LumenRadiusAmplitude) - p.Diameter));
      p.StalkRadius = std::max(1.2, radius * random.Uniform(0.25, 0.45));
      p.Protrusion = (p.StalkLength + p.Diameter) / p.Diameter;
    }
    if (p.Shape == PolypShape::Flat)
    {
      p.FlatHeight = random.Uniform(1.5, 3.0);
      p.Protrusion = p.FlatHeight / p.Diameter;
      p.AxisRatio = std::min(p.AxisRatio, 1.3);
      p.MiddleRatio = std::min(p.MiddleRatio, p.AxisRatio);
    }
    c.Polyps.push_back(p);
  }
}

// Stool: untagged, tagged or coated pieces, dependent or adherent.
void
DrawStoolConditions(PortableRandom & random, const StratumIs & is, ColonPhantomConditions & c)
{
  const bool tagged = is("tagged");
  const auto stool = static_cast<unsigned>(tagged ? random.Uniform(8.0, 13.0) : random.Uniform(4.0, 11.0));
  for (unsigned n = 0; n < stool; ++n)
  {
    PhantomStoolConditions s;
    s.Composition = tagged ? Pick<StoolComposition>(random,
                                                    { { StoolComposition::Tagged, 0.5 },
                                                      { StoolComposition::Coated, 0.4 },
                                                      { StoolComposition::Untagged, 0.1 } })
                           : Pick<StoolComposition>(random,
                                                    { { StoolComposition::Untagged, 0.5 },
                                                      { StoolComposition::Tagged, 0.3 },
                                                      { StoolComposition::Coated, 0.2 } });
    s.Placement = random.Uniform() < 0.7 ? StoolPlacement::Dependent : StoolPlacement::Adherent;
    s.Diameter = random.Uniform(3.0, 16.0);
    s.HU = s.Composition == StoolComposition::Tagged ? random.Uniform(300.0, 1000.0) : random.Uniform(-100.0, 50.0);
    s.Blobs = random.Uniform() < 0.5 ? 1 : 2 + static_cast<unsigned>(random.Uniform() * 3.0);
    s.Wobble = random.Uniform(0.0, 0.25);
    s.AirInclusions = s.Diameter > 6.0 ? static_cast<unsigned>(random.Uniform() * 4.0) : 0;
    if (s.Composition == StoolComposition::Coated)
    {
      s.CoatHU = random.Uniform(400.0, 1000.0);
      s.CoatThickness = random.Uniform(0.5, 1.5);
      s.CoatHalfAngle = random.Uniform(0.8, 2.2);
    }
    c.Stool.push_back(s);
  }
}

// Bumps, the rectal tube and its balloon, the ileocecal valve, and the tagged fluid (last: a fluid stratum
// changes nothing drawn before it).
void
DrawMimicsAndFluid(PortableRandom & random, const StratumIs & is, ColonPhantomConditions & c)
{
  const bool tagged = is("tagged");
  c.Bumps = static_cast<unsigned>(random.Uniform(4.0, 11.0));
  c.RectalTube = random.Uniform() < 0.7;
  c.RectalTubeOpen = c.RectalTube && random.Uniform() < 0.5;
  c.TubeHU = random.Uniform(50.0, 250.0);
  c.BalloonDiameter = c.RectalTube && random.Uniform() < 0.7 ? random.Uniform(14.0, 26.0) : 0.0;
  c.IleocecalValve = random.Uniform() < 0.5;
  c.ValveFatHU = random.Uniform(-120.0, -80.0);
  c.ValveLength = random.Uniform(14.0, 28.0);
  c.ValveHeight = random.Uniform(4.0, 10.0);
  const bool fluid = random.Uniform() < (tagged ? 0.8 : 0.3);
  c.FluidDepth = fluid ? random.Uniform(3.0, 15.0) : 0.0;
  c.FluidHU = random.Uniform(300.0, 900.0);
  if (is("fluid"))
  {
    // Drawn after everything else, so that the rest of the scan is that of the same seed's standard draws.
    c.FluidDepth = random.Uniform(5.0, 25.0);
    c.FluidHU = random.Uniform(300.0, 1000.0);
    c.FilledLength = random.Uniform() < 0.5 ? random.Uniform(20.0, 50.0) : 0.0;
    c.FilledCentre = random.Uniform(0.25, 0.75);
    for (auto & p : c.Polyps)
    {
      if (random.Uniform() < 0.3)
      {
        p.CoatHU = random.Uniform(300.0, 1000.0);
        p.CoatThickness = random.Uniform(0.3, 1.5);
        p.CoatHalfAngle = random.Uniform(0.8, 2.0);
      }
    }
    for (auto & st : c.Stool)
    {
      if (st.Composition == StoolComposition::Untagged && random.Uniform() < 0.5)
      {
        st.Composition = StoolComposition::Tagged;
        st.HU = random.Uniform(300.0, 1000.0);
      }
    }
  }
}
} // namespace

ColonPhantomConditions
DrawPhantomConditions(std::uint64_t seed, const std::string & stratumName, double maximumVoxels)
{
  if (!(maximumVoxels >= 1.0e6 && maximumVoxels <= 100.0e6))
  {
    itkGenericExceptionMacro(<< "phantom voxel budget must be 1..100 M voxels, got " << maximumVoxels);
  }
  std::string stratum = stratumName;
  bool        known = false;
  std::string names;
  for (const auto & r : Rules)
  {
    known |= stratum == r.Name;
    names += std::string(names.empty() ? "" : ", ") + r.Name;
  }
  if (!known)
  {
    itkGenericExceptionMacro(<< "unknown phantom stratum \"" << stratumName << "\" (known: " << names << ")");
  }
  PortableRandom random(seed ^ 0x436F6E646974ULL);
  if (stratum == "any")
  {
    const auto count = AnyCount;
    stratum = Rules[std::min<std::size_t>(count - 1, static_cast<std::size_t>(random.Uniform() * count))].Name;
  }
  const StratumIs is{ stratum };

  ColonPhantomConditions c;
  c.Seed = seed;
  c.Stratum = stratum;
  c.GeneratorVersion = Version;
  // The draws, in this order: it is part of every seed's scan.
  DrawAcquisition(random, is, c);
  DrawAnatomy(random, is, c);
  const double length = DrawGrid(random, maximumVoxels, c);
  DrawPolypConditions(random, is, length, c);
  DrawStoolConditions(random, is, c);
  DrawMimicsAndFluid(random, is, c);
  CheckPhantomConditions(c);
  return c;
}

void
CheckPhantomConditions(const ColonPhantomConditions & c)
{
  const auto range = [](const char * name, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi))
    {
      itkGenericExceptionMacro(<< "phantom condition " << name << " = " << v << " is outside " << lo << ".." << hi);
    }
  };
  range("pixel spacing", c.Spacing[0], 0.5, 0.9);
  range("pixel spacing", c.Spacing[1], 0.5, 0.9);
  range("slice spacing", c.Spacing[2], 0.5, 3.0);
  range("slice thickness", c.SliceThickness, 0.5, 3.0);
  range("psf fwhm", c.PsfFwhm, 0.6, 2.0);
  range("overshoot", c.Overshoot, 0.0, 0.3);
  range("noise", c.NoiseHU, 0.0, 80.0);
  range("noise peak", c.NoisePeak, 0.0, 0.7);
  for (unsigned d = 0; d < 3; ++d)
  {
    range("size", c.Size[d], 8, 4096);
  }
  range("voxels", static_cast<double>(c.Size[0]) * c.Size[1] * c.Size[2], 0.0, LargestBudget * 1.02);
  range("body half width", c.BodySemiAxisX, 60.0, 200.0);
  range("body half depth", c.BodySemiAxisY, 60.0, 200.0);
  range("fat", c.FatHU, -150.0, -50.0);
  range("wall", c.WallHU, 0.0, 100.0);
  range("wall thickness", c.WallThickness, 1.0, 5.0);
  range("lumen radius", c.LumenRadius, 12.0, 35.0);
  range("lumen radius amplitude", c.LumenRadiusAmplitude, 0.0, 35.0 - c.LumenRadius);
  range("lumen radius wavelength", c.LumenRadiusWavelength, 40.0, 400.0);
  if (c.NarrowingRadius > 0.0)
  {
    range("narrowing radius", c.NarrowingRadius, 5.0, 10.0);
    range("narrowing centre", c.NarrowingCentre, 0.3, 0.9);
    range("narrowing length", c.NarrowingLength, 10.0, 50.0);
  }
  range("segment length", c.SegmentLength, 60.0, 300.0);
  range("fold gap", c.FoldGap[0], 10.0, c.FoldGap[1]);
  range("fold height", c.FoldHeight[0], 1.0, c.FoldHeight[1]);
  range("fold half width", c.FoldHalfWidth[0], 1.0, c.FoldHalfWidth[1]);
  range("fold height", c.FoldHeight[1], 1.0, 12.0);
  range("fold half width", c.FoldHalfWidth[1], 1.0, 6.0);
  range("fold knob probability", c.FoldKnobProbability, 0.0, 1.0);
  range("polyps", static_cast<double>(c.Polyps.size()), 0.0, 30.0);
  for (const auto & p : c.Polyps)
  {
    range("polyp diameter", p.Diameter, 3.0, 20.0);
    range("polyp hu offset", p.HUOffset, -50.0, 100.0);
    range("polyp axis ratio", p.AxisRatio, 1.0, 1.6);
    range("polyp neck fillet", p.NeckFillet, 0.0, 0.6 * 0.5 * p.Diameter + 1e-9);
    if (p.Shape == PolypShape::Sessile || p.Shape == PolypShape::Lobulated)
    {
      range("polyp protrusion", p.Protrusion, 0.2, 1.0);
    }
  }
  range("stool", static_cast<double>(c.Stool.size()), 0.0, 30.0);
  for (const auto & s : c.Stool)
  {
    range("stool diameter", s.Diameter, 3.0, 16.0);
    if (s.Composition == StoolComposition::Tagged)
    {
      range("tagged stool", s.HU, 300.0, 1000.0);
    }
    else
    {
      range("untagged stool", s.HU, -100.0, 50.0);
    }
  }
  range("tube", c.TubeHU, 0.0, 400.0);
  range("fluid depth", c.FluidDepth, 0.0, 25.0);
  range("fluid", c.FluidHU, 300.0, 1000.0);
  range("filled stretch", c.FilledLength, 0.0, 60.0);
  range("filled stretch centre", c.FilledCentre, 0.0, 1.0);
  for (const auto & p : c.Polyps)
  {
    range("polyp coat thickness", p.CoatThickness, 0.0, 2.0);
    if (p.CoatThickness > 0.0)
    {
      range("polyp coat", p.CoatHU, 300.0, 1000.0);
      range("polyp coat half angle", p.CoatHalfAngle, 0.1, 3.2);
    }
  }
}

JsonValue
ConditionsToJson(const ColonPhantomConditions & conditions)
{
  ColonPhantomConditions copy = conditions;
  Writer                 writer;
  VisitConditions(copy, writer);
  return writer.Out;
}

ColonPhantomConditions
ConditionsFromJson(const JsonValue & json, const std::string & context)
{
  ColonPhantomConditions c;
  Reader                 reader{ json, context };
  VisitConditions(c, reader);
  return c;
}

} // end namespace PhantomGenerator
} // end namespace LinesOfCurvature
} // end namespace itk
