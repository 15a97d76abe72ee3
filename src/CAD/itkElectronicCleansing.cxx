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
#include "itkElectronicCleansing.h"
#include "itkEnumNameTable.h"

#include "itkImageRegionConstIterator.h"
#include "itkMemoryBudget.h"
#include "itkPointArithmetic.h"
#include "itkMultiThreaderBase.h"
#include "itkRegionOfInterestImageFilter.h"
#include "itkSmoothingRecursiveGaussianImageFilter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <deque>
#include <iomanip>
#include <limits>
#include <sstream>

namespace itk {
namespace LinesOfCurvature {
inline namespace Cleansing {

namespace {
constexpr NamedEnumerator<CleansingMode> CleansingModeNames[] = { { CleansingMode::Off, "off" },
                                                                  { CleansingMode::Auto, "auto" },
                                                                  { CleansingMode::On, "on" } };
} // namespace

const char *
CleansingModeName(CleansingMode mode)
{
  return NameInTable(CleansingModeNames, mode, "auto");
}

CleansingMode
CleansingModeFromName(const std::string & name)
{
  CleansingMode mode = CleansingMode::Auto;
  if (!EnumeratorInTable(CleansingModeNames, name, mode))
  {
    itkGenericExceptionMacro(<< "unknown cleansing mode '" << name << "' (" << NamesInTable(CleansingModeNames) << ")");
  }
  return mode;
}

namespace {

using ImageType = Image<float, 3>;

// phi(Phi^-1(f)) for f in [0, 1]: the gradient of a unit step blurred by a unit Gaussian where the step's blurred
// value is f.  Tabulated once (the inverse by bisection on erfc).
class StepGradientTable
{
public:
  StepGradientTable()
  {
    for (std::size_t n = 0; n < m_Values.size(); ++n)
    {
      const double f = static_cast<double>(n) / static_cast<double>(m_Values.size() - 1);
      double       lo = -8.0, hi = 8.0;
      for (int it = 0; it < 60; ++it)
      {
        const double mid = 0.5 * (lo + hi);
        (0.5 * std::erfc(-mid / std::sqrt(2.0)) < f ? lo : hi) = mid;
      }
      const double z = 0.5 * (lo + hi);
      m_Values[n] = std::exp(-0.5 * z * z) / std::sqrt(2.0 * 3.14159265358979323846);
    }
  }
  double
  operator()(double f) const
  {
    f = std::min(1.0, std::max(0.0, f));
    const double x = f * static_cast<double>(m_Values.size() - 1);
    const auto   n = std::min(static_cast<std::size_t>(x), m_Values.size() - 2);
    const double t = x - static_cast<double>(n);
    return (1.0 - t) * m_Values[n] + t * m_Values[n + 1];
  }

private:
  std::array<double, 2049> m_Values{};
};

const StepGradientTable &
StepGradient()
{
  static const StepGradientTable table;
  return table;
}

double
Median(std::vector<float> & values)
{
  if (values.empty())
  {
    return 0.0;
  }
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

bool
SameGrid(const ImageType * image, const LumenMaskImageType * mask)
{
  if (image->GetLargestPossibleRegion() != mask->GetLargestPossibleRegion())
  {
    return false;
  }
  for (unsigned int a = 0; a < 3; ++a)
  {
    if (std::abs(image->GetSpacing()[a] - mask->GetSpacing()[a]) > 1e-6 * image->GetSpacing()[a] ||
        std::abs(image->GetOrigin()[a] - mask->GetOrigin()[a]) > 1e-3)
    {
      return false;
    }
    for (unsigned int b = 0; b < 3; ++b)
    {
      if (std::abs(image->GetDirection()(a, b) - mask->GetDirection()(a, b)) > 1e-6)
      {
        return false;
      }
    }
  }
  return true;
}

void
Validate(const ElectronicCleansingParameters & p)
{
  auto bad = [](const char * what, double value, const char * range) {
    itkGenericExceptionMacro(<< "electronic cleansing: " << what << " must be " << range << ", got " << value);
  };
  if (!std::isfinite(p.TissueHU) || !std::isfinite(p.AirHU) || !(p.AirHU < p.TissueHU))
  {
    bad("the air's attenuation", p.AirHU, "finite and below the tissue's");
  }
  if (!std::isfinite(p.TaggedThreshold) || !(p.TaggedThreshold > p.TissueHU) || !(p.TaggedThreshold < p.DenseCeiling))
  {
    bad("the tagged threshold", p.TaggedThreshold, "above the tissue's attenuation and below the dense ceiling");
  }
  if (!std::isfinite(p.MinimumTaggedHU) || !(p.MinimumTaggedHU >= p.TaggedThreshold) ||
      !(p.MinimumTaggedHU < p.DenseCeiling))
  {
    bad("the minimum tagging", p.MinimumTaggedHU, "at least the tagged threshold and below the dense ceiling");
  }
  if (!(p.PresmoothingSigma > 0.0 && p.PresmoothingSigma <= 5.0))
  {
    bad("the presmoothing sigma", p.PresmoothingSigma, "in (0, 5] mm");
  }
  if (!(p.GradientSeparation > 0.0 && p.GradientSeparation < 1.0))
  {
    bad("the gradient separation", p.GradientSeparation, "in (0, 1)");
  }
  if (!(p.BlurSigma >= 0.0 && p.BlurSigma <= 5.0))
  {
    bad("the blur sigma", p.BlurSigma, "in [0, 5] mm (0: measured)");
  }
  if (!(p.MinimumVolume >= 0.0) || !std::isfinite(p.MinimumVolume))
  {
    bad("the minimum volume", p.MinimumVolume, ">= 0 mm^3");
  }
  if (!(p.MinimumContactFraction >= 0.0 && p.MinimumContactFraction <= 1.0))
  {
    bad("the minimum contact fraction", p.MinimumContactFraction, "in [0, 1]");
  }
  if (!(p.DefaultTaggingHU >= p.MinimumTaggedHU && p.DefaultTaggingHU < p.DenseCeiling))
  {
    bad("the default tagging", p.DefaultTaggingHU, "at least the minimum tagging and below the dense ceiling");
  }
  if (p.MinimumContactVoxels < 1)
  {
    bad("the minimum contact", p.MinimumContactVoxels, ">= 1 voxel");
  }
  if (!std::isfinite(p.ResidueHU))
  {
    bad("the residue threshold", p.ResidueHU, "finite");
  }
  if (!std::isfinite(p.LumenAirThreshold))
  {
    bad("the lumen's air threshold", p.LumenAirThreshold, "finite");
  }
}

// A box of the image, with the strides of its own buffer.
struct Box
{
  long Begin[3]{ 0, 0, 0 };
  long Size[3]{ 0, 0, 0 };
  size_t
  Count() const
  {
    return static_cast<size_t>(Size[0]) * static_cast<size_t>(Size[1]) * static_cast<size_t>(Size[2]);
  }
  ImageType::RegionType
  Region() const
  {
    ImageType::RegionType r;
    for (unsigned int a = 0; a < 3; ++a)
    {
      r.SetIndex(a, Begin[a]);
      r.SetSize(a, static_cast<SizeValueType>(Size[a]));
    }
    return r;
  }
};

// A zero image on `box` of the image's grid.
ImageType::Pointer
ZeroImageOn(const ImageType * image, const Box & box)
{
  auto img = ImageType::New();
  img->SetRegions(box.Region());
  img->SetSpacing(image->GetSpacing());
  img->SetOrigin(image->GetOrigin());
  img->SetDirection(image->GetDirection());
  img->Allocate();
  img->FillBuffer(0.0f);
  return img;
}

// The image smoothed by a Gaussian of `sigma` mm in the slice plane and `sliceSigma` (default: the same) across the
// slices (the recursive filter; deterministic for any thread count), or the image itself when it has fewer than four
// samples along an axis.
ImageType::Pointer
Smoothed(const ImageType::Pointer & img, double sigma, double sliceSigma = -1.0)
{
  const auto size = img->GetLargestPossibleRegion().GetSize();
  if (!(sigma > 0.0) || size[0] < 4 || size[1] < 4 || size[2] < 4)
  {
    return img;
  }
  using SmoothType = SmoothingRecursiveGaussianImageFilter<ImageType, ImageType>;
  auto                       smooth = SmoothType::New();
  SmoothType::SigmaArrayType sigmas;
  sigmas[0] = sigmas[1] = sigma;
  sigmas[2] = sliceSigma > 0.0 ? sliceSigma : sigma; // image axis 2: across the slices
  smooth->SetInput(img);
  smooth->SetSigmaArray(sigmas);
  smooth->Update();
  ImageType::Pointer out = smooth->GetOutput();
  out->DisconnectPipeline();
  return out;
}

ImageType::Pointer
SmoothedBox(const ImageType * image, const Box & box, double sigma)
{
  auto roi = RegionOfInterestImageFilter<ImageType, ImageType>::New();
  roi->SetInput(image);
  roi->SetRegionOfInterest(box.Region());
  roi->Update();
  ImageType::Pointer out = roi->GetOutput();
  out->DisconnectPipeline();
  return Smoothed(out, sigma);
}

enum Flag : std::uint8_t
{
  Core = 1,       // at or above the tagged threshold (smoothed)
  Region = 2,     // contrast fraction above one half: cleansed
  Transition = 8, // an air-contrast transition voxel
  Seen = 16,
  Band = 32,    // on the air-contrast transition: its contrast fraction is (v - a) / (c - a)
  Interior = 64 // 1.5 blur widths inside its body on every side
};

// One tagged body while it is measured: its report, the values of its interior and its voxel-index sum.
struct TaggedBody
{
  CleansedBody       Out;
  std::vector<float> Interior;
  double             Sum[3]{ 0, 0, 0 };
  double             Brightest{ -1e30 };
  bool               Dense{ false };
};

// How a voxel was reached while the contrast region and its band grow (stage 4).
enum GrowMode : std::uint8_t
{
  Flood,
  Down,
  Up
};

/* CleanseTaggedMaterial, stage by stage.  The stages share the image, the lumen, the box worked on (the lumen's,
 * grown by what can touch it), its lightly smoothed copy S, and per-voxel flags and body labels on that box; each
 * stage is one member function, run in order by Run():
 *   MeasureLumenAir      the lumen's box, the median of its air and the air's noise;
 *   SmoothWorkBox        the box worked on and its smoothed copy;
 *   MeasureBlur          (1) the scanner's blur in the slice plane and across the slices, from the air-tissue wall;
 *   FindTaggedBodies     (2) connected tagged bodies, their interiors, levels and reasons to be left;
 *   MeasureLocalLevel        the local tagging level;
 *   FindLumenContact     (3) air-contrast transition voxels and their contact with the lumen;
 *   GrowContrastRegion   (4) the contrast region and its air-contrast band;
 *   MarkNearBand             voxels within one blur width of the band's air side;
 *   CollectRegion            the region's extent and the bodies reported;
 *   Rebuild              (5) the cleansed volume and lumen;
 *   RemoveResidue            small pieces above the wall's iso-value left inside the cleansed zone. */
class TaggedMaterialCleanser
{
public:
  TaggedMaterialCleanser(const ImageType *                     image,
                         const LumenMaskImageType *            mask,
                         const ElectronicCleansingParameters & p,
                         const std::function<void(double)> &   progress)
      : m_Image(image)
      , m_Mask(mask)
      , m_P(p)
      , m_Progress(progress)
      , m_A(p.AirHU)
      , m_T(p.TissueHU)
      , m_Step(StepGradient())
  {}

  ElectronicCleansingResult
  Run()
  {
    const auto start = std::chrono::steady_clock::now();
    m_Result.Image = m_Image;
    m_Result.Lumen = m_Mask;
    m_Result.LumenAirHU = m_P.AirHU;
    m_Region = m_Image->GetLargestPossibleRegion();
    for (unsigned int d = 0; d < 3; ++d)
    {
      m_N[d] = static_cast<long>(m_Region.GetSize(d));
      m_Spacing[d] = m_Image->GetSpacing()[d];
    }
    m_VoxelVolume = m_Spacing[0] * m_Spacing[1] * m_Spacing[2];
    m_In = m_Image->GetBufferPointer();
    m_LumenIn = m_Mask->GetBufferPointer();
    auto finish = [&]() {
      m_Result.Seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return m_Result;
    };
    long lo[3], hi[3];
    if (!MeasureLumenAir(lo, hi))
    {
      return finish(); // no lumen: nothing touches it
    }
    SmoothWorkBox(lo, hi);
    Report(0.2);
    MeasureBlur();
    Report(0.3);
    FindTaggedBodies();
    MeasureLocalLevel();
    Report(0.4);
    FindLumenContact();
    Report(0.5);
    GrowContrastRegion();
    if (m_P.CompleteLevelBand)
    {
      CompleteLevelBand();
    }
    Report(0.6);
    MarkNearBand();
    long rlo[3], rhi[3];
    if (!CollectRegion(rlo, rhi))
    {
      Report(1.0);
      return finish();
    }
    Rebuild(rlo, rhi);
    m_Flags = {};
    m_Label = {};
    m_LocalLevel = {};
    m_NearBand = {};
    ElectronicCleansingResult result = finish();
    Report(1.0);
    return result;
  }

private:
  void
  Report(double f) const
  {
    if (m_Progress)
    {
      m_Progress(f);
    }
  }

  size_t
  Full(long i, long j, long k) const
  {
    return static_cast<size_t>((k * m_N[1] + j) * m_N[0] + i);
  }

  void
  BoxIndex(size_t o, long & i, long & j, long & k) const
  {
    i = static_cast<long>(o % static_cast<size_t>(m_B[0]));
    j = static_cast<long>((o / static_cast<size_t>(m_B[0])) % static_cast<size_t>(m_B[1]));
    k = static_cast<long>(o / (static_cast<size_t>(m_B[0]) * static_cast<size_t>(m_B[1])));
  }

  // Whether box voxel (i, j, k) is in the lumen.
  bool
  InLumen(long i, long j, long k) const
  {
    return m_LumenIn[Full(i + m_Box.Begin[0], j + m_Box.Begin[1], k + m_Box.Begin[2])] != 0;
  }

  bool
  Interior(long i, long j, long k) const
  {
    return i > 0 && j > 0 && k > 0 && i < m_B[0] - 1 && j < m_B[1] - 1 && k < m_B[2] - 1;
  }

  // The central difference of the smoothed image along axis d at box voxel o (mm^-1 HU).
  double
  GradientAlong(size_t o, unsigned int d) const
  {
    return (m_S[o + static_cast<size_t>(m_Stride[d])] - m_S[o - static_cast<size_t>(m_Stride[d])]) /
           (2.0 * m_Spacing[d]);
  }

  double
  Gradient(size_t o) const
  {
    double g2 = 0.0;
    for (unsigned int d = 0; d < 3; ++d)
    {
      const double g = GradientAlong(o, d);
      g2 += g * g;
    }
    return std::sqrt(g2);
  }

  // Where the lumen is for a transition voxel: `distance` mm down its gradient (air lies there beyond an
  // air-contrast step; tissue lies there beyond a vessel's or a bone's contrast).
  bool
  LumenDownhill(size_t o, double distance) const
  {
    long         c[3];
    const double g = Gradient(o);
    if (!(g > 0.0))
    {
      return false;
    }
    BoxIndex(o, c[0], c[1], c[2]);
    for (unsigned int d = 0; d < 3; ++d)
    {
      const double gd = GradientAlong(o, d);
      c[d] = c[d] - std::lround(distance * gd / g / m_Spacing[d]);
      if (c[d] < 0 || c[d] >= m_B[d])
      {
        return false;
      }
    }
    return InLumen(c[0], c[1], c[2]);
  }

  // Whether the voxel 3 mm up the gradient is tagged: then this is an air-contrast step, not the wall.
  bool
  TaggedUphill(size_t o, long i, long j, long k, double g) const
  {
    long c[3] = { i, j, k };
    for (unsigned int d = 0; d < 3; ++d)
    {
      const double gd = GradientAlong(o, d);
      c[d] = std::min(m_B[d] - 1, std::max(0L, c[d] + std::lround(3.0 * gd / g / m_Spacing[d])));
    }
    return m_S[static_cast<size_t>(c[0] + c[1] * m_Stride[1] + c[2] * m_Stride[2])] >= m_P.TaggedThreshold;
  }

  // The squared slice-axis component of the gradient's direction.
  double
  SliceComponent(size_t o, double g) const
  {
    const double g2 = GradientAlong(o, 2);
    return g2 * g2 / (g * g);
  }

  // The blur a step sees along its gradient direction.
  double
  BlurAlong(size_t o, double g) const
  {
    const double u2 = g > 0.0 ? std::min(1.0, SliceComponent(o, g)) : 0.0;
    return std::sqrt(m_Plane * m_Plane * (1.0 - u2) + m_Slice * m_Slice * u2);
  }

  double
  LevelAt(size_t o, std::uint32_t id) const
  {
    return m_LocalLevel[o] > 0.0f ? static_cast<double>(m_LocalLevel[o]) : m_Bodies[id - 1].Out.TaggingHU;
  }

  double
  AirContrastGradient(double value, double level, double blur) const
  {
    return (level - m_A) * m_Step((value - m_A) / (level - m_A)) / blur;
  }

  // Whether the voxel lies on an air-contrast transition: its gradient reaches the geometric mean of an
  // air-contrast step's and a tissue-contrast step's at its value (and at least half the air-contrast step's),
  // where the two are told apart (the tissue-contrast step's is at most GradientSeparation of the other).  Below
  // the tissue's value a voxel descending from such a transition only needs half the air-contrast gradient (there
  // the alternative is the wall's own air-tissue step, about as steep).
  bool
  OnAirContrast(size_t o, double value, double level, bool descending) const
  {
    const double g = Gradient(o);
    const double blur = BlurAlong(o, g);
    const double gA = AirContrastGradient(value, level, blur);
    if (value <= m_T)
    {
      return descending && g >= 0.5 * gA;
    }
    const double gT = (level - m_T) * m_Step((value - m_T) / (level - m_T)) / blur;
    if (gT > m_P.GradientSeparation * gA)
    {
      return false;
    }
    return g >= std::max(0.5 * gA, std::sqrt(gA * gT));
  }

  // The lumen's bounding box (lo..hi, voxel indices), the median of its air, and its noise away from the wall (a
  // sample at least 2 mm from the mask's edge along every axis: nearer, the wall's blur spreads the values too).
  // False when the lumen is empty.
  bool
  MeasureLumenAir(long lo[3], long hi[3])
  {
    std::vector<float> air, awayFromWall;
    long               reach[3];
    for (unsigned int d = 0; d < 3; ++d)
    {
      lo[d] = m_N[d];
      hi[d] = -1;
      reach[d] = std::max(1L, static_cast<long>(std::ceil(2.0 / m_Spacing[d])));
    }
    auto inLumen = [&](long i, long j, long k) {
      return i >= 0 && j >= 0 && k >= 0 && i < m_N[0] && j < m_N[1] && k < m_N[2] && m_LumenIn[Full(i, j, k)] != 0;
    };
    size_t o = 0, n = 0;
    for (long k = 0; k < m_N[2]; ++k)
      for (long j = 0; j < m_N[1]; ++j)
        for (long i = 0; i < m_N[0]; ++i, ++o)
        {
          if (m_LumenIn[o] != 0)
          {
            lo[0] = std::min(lo[0], i), hi[0] = std::max(hi[0], i);
            lo[1] = std::min(lo[1], j), hi[1] = std::max(hi[1], j);
            lo[2] = std::min(lo[2], k), hi[2] = std::max(hi[2], k);
            if (n++ % 7 == 0)
            {
              air.push_back(m_In[o]);
              if (inLumen(i - reach[0], j, k) && inLumen(i + reach[0], j, k) && inLumen(i, j - reach[1], k) &&
                  inLumen(i, j + reach[1], k) && inLumen(i, j, k - reach[2]) && inLumen(i, j, k + reach[2]))
              {
                awayFromWall.push_back(m_In[o]);
              }
            }
          }
        }
    if (hi[0] < 0)
    {
      return false;
    }
    m_Result.LumenAirHU = Median(air);
    auto &       noiseSamples = awayFromWall.size() >= 100 ? awayFromWall : air;
    const double centre = Median(noiseSamples);
    for (auto & x : noiseSamples)
    {
      x = static_cast<float>(std::abs(static_cast<double>(x) - centre));
    }
    m_Result.LumenAirNoiseHU = 1.4826 * Median(noiseSamples);
    return true;
  }

  // The box worked on: the lumen's, grown by what can touch it (contact reach and blur), and its smoothed copy.
  void
  SmoothWorkBox(const long lo[3], const long hi[3])
  {
    const double margin = 15.0;
    for (unsigned int d = 0; d < 3; ++d)
    {
      const long m = static_cast<long>(std::ceil(margin / m_Spacing[d]));
      m_Box.Begin[d] = std::max(0L, lo[d] - m);
      m_Box.Size[d] = std::min(m_N[d] - 1, hi[d] + m) - m_Box.Begin[d] + 1;
    }
    CheckMemoryBudget(28.0 * static_cast<double>(m_Box.Count()) +
                        5.0 * static_cast<double>(m_Region.GetNumberOfPixels()),
                      "electronic cleansing");
    m_Smoothed = SmoothedBox(m_Image, m_Box, m_P.PresmoothingSigma);
    m_S = m_Smoothed->GetBufferPointer();
    for (unsigned int d = 0; d < 3; ++d)
    {
      m_B[d] = m_Box.Size[d];
    }
    m_Stride[0] = 1;
    m_Stride[1] = m_B[0];
    m_Stride[2] = m_B[0] * m_B[1];
    m_Count = m_Box.Count();
  }

  // 1. The blur, measured on the lumen's air-tissue wall: voxels next to the lumen about half way from air to
  // tissue, where a blurred step of height t - a and total sigma s has the gradient (t - a) phi(Phi^-1(f)) / s.  The
  // blur across the slices (image axis 2) is often wider than in the slice plane: with u the gradient's direction,
  // the step sees s^2 = s_plane^2 (1 - u_2^2) + s_slice^2 u_2^2; s_plane is the median over voxels whose gradient
  // lies near the plane, s_slice the median solved from those whose gradient runs along the slices.
  void
  MeasureBlur()
  {
    const double       a = m_A, t = m_T;
    std::vector<float> inPlane, acrossSlices;
    for (size_t o = 0; o < m_Count; ++o)
    {
      long i, j, k;
      BoxIndex(o, i, j, k);
      if (!Interior(i, j, k) || m_S[o] < -600.0f || m_S[o] > -400.0f || InLumen(i, j, k))
      {
        continue;
      }
      const double g = Gradient(o);
      if (g > 1.0 && LumenDownhill(o, 3.0) && !TaggedUphill(o, i, j, k, g))
      {
        const double sigma = (t - a) * m_Step((m_S[o] - a) / (t - a)) / g;
        const double u2 = SliceComponent(o, g);
        if (u2 < 0.25)
        {
          inPlane.push_back(static_cast<float>(sigma));
        }
        else if (u2 > 0.64)
        {
          acrossSlices.push_back(static_cast<float>(sigma * sigma)); // solved below once s_plane is known
          acrossSlices.push_back(static_cast<float>(u2));
        }
      }
    }
    const double fallback = std::sqrt(1.0 + m_P.PresmoothingSigma * m_P.PresmoothingSigma);
    m_Plane = std::min(3.5, std::max(0.5, inPlane.size() >= 50 ? Median(inPlane) : fallback));
    m_Slice = m_Plane;
    if (acrossSlices.size() >= 100)
    {
      std::vector<float> solved;
      for (size_t n = 0; n + 1 < acrossSlices.size(); n += 2)
      {
        const double s2 = acrossSlices[n], u2 = acrossSlices[n + 1];
        solved.push_back(static_cast<float>(std::sqrt(std::max(0.0, (s2 - m_Plane * m_Plane * (1.0 - u2)) / u2))));
      }
      m_Slice = std::min(5.0, std::max(m_Plane, static_cast<double>(Median(solved))));
    }
    m_Total = m_Plane; // the blur of the smoothed image in the slice plane: the scale of every distance
    const double presmoothing2 = m_P.PresmoothingSigma * m_P.PresmoothingSigma;
    const double planeFloor = std::max(0.3, 0.5 * std::min(m_Spacing[0], m_Spacing[1]));
    const double sliceFloor = std::max(0.3, 0.5 * m_Spacing[2]);
    m_Result.MeasuredBlurSigma =
      std::sqrt(std::max(planeFloor * planeFloor, m_Plane * m_Plane - presmoothing2)); // the scanner's own
    m_Result.MeasuredSliceBlurSigma = std::sqrt(std::max(sliceFloor * sliceFloor, m_Slice * m_Slice - presmoothing2));
    m_Result.BlurSigma = m_P.BlurSigma > 0.0 ? m_P.BlurSigma : m_Result.MeasuredBlurSigma;
    m_Result.SliceBlurSigma = m_P.BlurSigma > 0.0 ? m_P.BlurSigma : m_Result.MeasuredSliceBlurSigma;
  }

  // 2. Tagged bodies: connected (face) voxels of the smoothed image at or above the threshold, below the dense
  // ceiling; each with its interior (tagged 1.5 blur widths away on every side), its level and its reason to be left.
  void
  FindTaggedBodies()
  {
    m_Flags.assign(m_Count, 0);
    m_Label.assign(m_Count, 0);
    for (size_t o = 0; o < m_Count; ++o)
    {
      if (m_S[o] >= m_P.TaggedThreshold && m_S[o] < m_P.DenseCeiling)
      {
        m_Flags[o] |= Core;
      }
    }
    long deep[3];
    for (unsigned int d = 0; d < 3; ++d)
    {
      deep[d] = std::max(1L, std::lround(1.5 * m_Total / m_Spacing[d]));
    }
    std::vector<size_t> stack;
    for (size_t o = 0; o < m_Count; ++o)
    {
      if (!(m_Flags[o] & Core) || m_Label[o] != 0)
      {
        continue;
      }
      m_Bodies.emplace_back();
      const auto   id = static_cast<std::uint32_t>(m_Bodies.size());
      TaggedBody & body = m_Bodies.back();
      m_Label[o] = id;
      stack.assign(1, o);
      while (!stack.empty())
      {
        const size_t v = stack.back();
        stack.pop_back();
        long i, j, k;
        BoxIndex(v, i, j, k);
        ++body.Out.Voxels;
        body.Sum[0] += static_cast<double>(i + m_Box.Begin[0]);
        body.Sum[1] += static_cast<double>(j + m_Box.Begin[1]);
        body.Sum[2] += static_cast<double>(k + m_Box.Begin[2]);
        const long c[3] = { i, j, k };
        bool       inside = true;
        body.Brightest = std::max(body.Brightest, static_cast<double>(m_S[v]));
        for (unsigned int d = 0; d < 3; ++d)
        {
          for (const long s : { -1L, 1L })
          {
            if (c[d] + s < 0 || c[d] + s >= m_B[d])
            {
              inside = false;
              continue;
            }
            const size_t n = static_cast<size_t>(static_cast<long>(v) + s * m_Stride[d]);
            if (m_S[n] >= m_P.DenseCeiling)
            {
              body.Dense = true; // the halo of metal or saturated data
            }
            if ((m_Flags[n] & Core) && m_Label[n] == 0)
            {
              m_Label[n] = id;
              stack.push_back(n);
            }
            // the interior: tagged 1.5 blur widths away on every side, out of reach of the boundary's partial volume
            const long far = c[d] + s * deep[d];
            inside = inside && far >= 0 && far < m_B[d] &&
                     (m_Flags[static_cast<size_t>(static_cast<long>(v) + s * deep[d] * m_Stride[d])] & Core);
          }
        }
        if (inside)
        {
          body.Interior.push_back(m_S[v]);
          m_Flags[v] |= Flag::Interior;
        }
      }
    }
    SummarizeBodies();
  }

  // Each body's volume, centre, tagging level and reason to be left.  A thin body (a coat, a small ball: no
  // interior out of the blur's reach) never shows its level; it takes that of the largest thick body of contrast in
  // the scan (the same oral contrast), or DefaultTaggingHU, and at least its brightest voxel.
  void
  SummarizeBodies()
  {
    for (auto & body : m_Bodies)
    {
      body.Out.VolumeMM3 = static_cast<double>(body.Out.Voxels) * m_VoxelVolume;
      body.Out.Thick = body.Interior.size() >= 5;
      body.Out.TaggingHU = body.Out.Thick ? Median(body.Interior) : body.Brightest;
      body.Interior = {};
      ImageType::PointType       physical;
      ContinuousIndex<double, 3> ci;
      for (unsigned int d = 0; d < 3; ++d)
      {
        ci[d] = body.Sum[d] / static_cast<double>(body.Out.Voxels);
      }
      m_Image->TransformContinuousIndexToPhysicalPoint(ci, physical);
      for (unsigned int d = 0; d < 3; ++d)
      {
        body.Out.Centre[d] = physical[d];
      }
      if (body.Out.VolumeMM3 < m_P.MinimumVolume)
      {
        body.Out.Reason = "too small";
      }
      else if (body.Dense)
      {
        body.Out.Reason = "next to dense material (metal)";
      }
      else if (body.Out.TaggingHU < m_P.MinimumTaggedHU)
      {
        body.Out.Reason = "not contrast (interior below the minimum tagging)";
      }
    }
    double        reference = m_P.DefaultTaggingHU;
    unsigned long largest = 0;
    for (const auto & body : m_Bodies)
    {
      if (body.Out.Thick && body.Out.Reason.empty() && body.Out.Voxels > largest)
      {
        largest = body.Out.Voxels;
        reference = body.Out.TaggingHU;
      }
    }
    for (auto & body : m_Bodies)
    {
      if (!body.Out.Thick && body.Out.Reason.empty())
      {
        body.Out.TaggingHU = std::max(reference, body.Brightest);
      }
    }
  }

  // The local tagging level: the interiors' values averaged over 3 mm (tagging is uneven: stool is tagged unevenly,
  // and a ball may lie in a pool of another level); where no interior is near, the body's level (LevelAt).
  void
  MeasureLocalLevel()
  {
    m_LocalLevel.assign(m_Count, 0.0f);
    ImageType::Pointer sum = ZeroImageOn(m_Image, m_Box), weight = ZeroImageOn(m_Image, m_Box);
    float *            sb = sum->GetBufferPointer();
    float *            wb = weight->GetBufferPointer();
    for (size_t o = 0; o < m_Count; ++o)
    {
      if ((m_Flags[o] & Flag::Interior) && m_Bodies[m_Label[o] - 1].Out.Reason.empty())
      {
        sb[o] = m_S[o];
        wb[o] = 1.0f;
      }
    }
    sum = Smoothed(sum, 3.0);
    weight = Smoothed(weight, 3.0);
    sb = sum->GetBufferPointer();
    wb = weight->GetBufferPointer();
    for (size_t o = 0; o < m_Count; ++o)
    {
      if (wb[o] > 0.05f)
      {
        m_LocalLevel[o] = std::max(static_cast<float>(m_P.MinimumTaggedHU), sb[o] / wb[o]);
      }
    }
  }

  // 3. Air-contrast transition voxels of each body, and their contact with the lumen.  A voxel of the body whose
  // value lies between the tissue's (plus a margin) and the body's level is a transition voxel when it lies on an
  // air-contrast transition (OnAirContrast): a tissue-contrast step at the same value is about half as steep.  It
  // touches the lumen when the lumen lies 2.5 blur widths down its gradient.  A body is cleansed with enough contact.
  void
  FindLumenContact()
  {
    for (size_t o = 0; o < m_Count; ++o)
    {
      long i, j, k;
      BoxIndex(o, i, j, k);
      if (!Interior(i, j, k) || m_S[o] < m_T + 100.0)
      {
        continue;
      }
      // the body: its own, or that of a tagged face neighbour (a low tagging level's transition lies partly below
      // the threshold)
      std::uint32_t id = m_Label[o];
      for (unsigned int d = 0; d < 3 && id == 0; ++d)
      {
        for (const long s : { -1L, 1L })
        {
          const size_t n = static_cast<size_t>(static_cast<long>(o) + s * m_Stride[d]);
          if ((m_Flags[n] & Core) && id == 0)
          {
            id = m_Label[n];
          }
        }
      }
      if (id == 0)
      {
        continue;
      }
      TaggedBody & body = m_Bodies[id - 1];
      const double level = LevelAt(o, id);
      if (!body.Out.Reason.empty() || m_S[o] >= level)
      {
        continue;
      }
      if (OnAirContrast(o, m_S[o], level, false))
      {
        m_Flags[o] |= Transition;
        m_Label[o] = id;
        ++body.Out.TransitionVoxels;
        if (LumenDownhill(o, 2.5 * m_Total))
        {
          ++body.Out.ContactVoxels;
        }
      }
    }
    for (auto & body : m_Bodies)
    {
      if (body.Out.Reason.empty())
      {
        body.Out.Cleansed = body.Out.ContactVoxels >= m_P.MinimumContactVoxels &&
                            (static_cast<double>(body.Out.ContactVoxels) >=
                               m_P.MinimumContactFraction * static_cast<double>(body.Out.TransitionVoxels) ||
                             body.Out.ContactVoxels >= m_P.SureContactVoxels);
        body.Out.Reason = body.Out.Cleansed ? "cleansed" : "no contact with the lumen";
      }
    }
  }

  // 4. The contrast region (contrast fraction above one half) of each cleansed body, and its air-contrast band:
  //    - its voxels at or above (c + t) / 2, grown through voxels at or above it (a low tagging level lies below the
  //      threshold);
  //    - from each air-contrast transition voxel, up to the body's level (within two blur widths) and down the
  //      transition (within three), steep all the way: the band, in the region while above (c + a) / 2.
  // A transition sharper than the voxels (a scanner blur under half a voxel) has no voxel between the tissue's value
  // and the contrast's where the two steps can be told apart, so no transition voxel: there the air side is reached
  // from the region itself, down from each region voxel with a neighbour below the tissue's value (the same steep
  // descent is asked of every voxel on the way; a tissue-contrast boundary does not descend below the tissue).
  void
  GrowContrastRegion()
  {
    const double a = m_A, t = m_T;
    m_Travelled.assign(m_Count, 0.0f);
    for (size_t o = 0; o < m_Count; ++o)
    {
      if (m_Label[o] == 0 || !m_Bodies[m_Label[o] - 1].Out.Cleansed)
      {
        continue;
      }
      const double c = LevelAt(o, m_Label[o]);
      if (m_Flags[o] & Transition)
      {
        m_Flags[o] |= Band | (m_S[o] >= 0.5 * (c + a) ? Region : 0);
        m_Queue.emplace_back(o, Down);
        m_Queue.emplace_back(o, Up);
      }
      if ((m_Flags[o] & Core) && m_S[o] >= 0.5 * (c + t))
      {
        m_Flags[o] |= Region;
        m_Queue.emplace_back(o, Flood);
      }
    }
    Grow();
    for (size_t o = 0; o < m_Count; ++o)
    {
      if (!(m_Flags[o] & Region) || (m_Flags[o] & Band))
      {
        continue;
      }
      long c3[3];
      BoxIndex(o, c3[0], c3[1], c3[2]);
      bool airSide = false;
      for (unsigned int d = 0; d < 3 && !airSide; ++d)
      {
        for (const long s : { -1L, 1L })
        {
          if (c3[d] + s >= 0 && c3[d] + s < m_B[d])
          {
            const size_t n = static_cast<size_t>(static_cast<long>(o) + s * m_Stride[d]);
            airSide = airSide || (!(m_Flags[n] & (Region | Band)) && m_S[n] < t);
          }
        }
      }
      if (airSide)
      {
        m_Queue.emplace_back(o, Down);
      }
    }
    Grow();
    m_Travelled = {};
  }

  // Grows the region and the band from the voxels queued, breadth first.
  void
  Grow()
  {
    const double a = m_A, t = m_T;
    const double down = 3.0 * m_Total, up = 2.0 * m_Total;
    while (!m_Queue.empty())
    {
      const size_t   v = m_Queue.front().first;
      const GrowMode mode = m_Queue.front().second;
      m_Queue.pop_front();
      long c3[3];
      BoxIndex(v, c3[0], c3[1], c3[2]);
      const std::uint32_t id = m_Label[v];
      const double        c = LevelAt(v, id);
      for (unsigned int d = 0; d < 3; ++d)
      {
        for (const long s : { -1L, 1L })
        {
          if (c3[d] + s < 0 || c3[d] + s >= m_B[d])
          {
            continue;
          }
          const size_t n = static_cast<size_t>(static_cast<long>(v) + s * m_Stride[d]);
          long         ni, nj, nk;
          BoxIndex(n, ni, nj, nk);
          if (!Interior(ni, nj, nk) || InLumen(ni, nj, nk) || m_S[n] >= m_P.DenseCeiling ||
              (m_Label[n] != 0 && m_Label[n] != id))
          {
            continue;
          }
          const double along = static_cast<double>(m_Travelled[v]) + m_Spacing[d];
          if (mode == Flood)
          {
            if (!(m_Flags[n] & Region) && m_S[n] >= 0.5 * (c + t))
            {
              m_Flags[n] |= Region;
              m_Label[n] = id;
              m_Queue.emplace_back(n, Flood);
            }
          }
          else if (!(m_Flags[n] & Band))
          {
            const bool ok = mode == Down ? along <= down && m_S[n] <= m_S[v] + 20.0f && m_S[n] >= a + 0.03 * (c - a) &&
                                             OnAirContrast(n, m_S[n], c, true)
                                         : along <= up && m_S[n] >= m_S[v] - 20.0f && m_S[n] >= 0.5 * (c + t);
            if (ok)
            {
              m_Flags[n] |= Band | (m_S[n] >= 0.5 * (c + a) ? Region : 0);
              m_Label[n] = id;
              m_Travelled[n] = static_cast<float>(along);
              m_Queue.emplace_back(n, mode);
            }
          }
        }
      }
    }
  }

  // The height along `up` (unit, on the image axes) of box voxel c3: its position index * spacing on the full
  // image's axes, in mm.
  double
  HeightAlong(const double up[3], const long c3[3]) const
  {
    double h = 0.0;
    for (unsigned int d = 0; d < 3; ++d)
    {
      h += up[d] * static_cast<double>(c3[d] + m_Box.Begin[d]) * m_Spacing[d];
    }
    return h;
  }

  // The level's band where noise hid it.  A pool's level is flat and horizontal: up is the patient axis (one of the
  // image's direction cosines' rows, either sense) along which most of the body's air-contrast band points, and
  // the level's height is the median height of those band voxels half way from air to contrast (a body whose band
  // points up over less than 100 mm^2 has no level).  A voxel within two
  // blur widths of that height with air above it and contrast below it (the smoothed image 2.5 blur widths up and
  // down), there and 1.5 blur widths to either side along the level, lies on the open level, away from the wall
  // and from anything standing in the pool: it is on the air-contrast transition whatever its gradient says (in a
  // noisy scan of faint tagging the gradient test misses some of the level, which then kept tissue values: a sheet
  // of about -400 HU across the pool, and candidates where it met the wall).
  void
  CompleteLevelBand()
  {
    const double a = m_A;
    double       ups[6][3];
    for (unsigned int m = 0; m < 3; ++m)
    {
      for (unsigned int d = 0; d < 3; ++d)
      {
        ups[2 * m][d] = m_Image->GetDirection()(m, d);
        ups[2 * m + 1][d] = -ups[2 * m][d];
      }
    }
    std::vector<std::array<long, 6>> votes(m_Bodies.size(), { { 0, 0, 0, 0, 0, 0 } });
    auto                             airSide = [&](size_t o, double & g) {
      long i, j, k;
      if (!(m_Flags[o] & Band) || (m_Flags[o] & Region) || m_Label[o] == 0)
      {
        return false;
      }
      BoxIndex(o, i, j, k);
      g = Interior(i, j, k) ? Gradient(o) : 0.0;
      return g > 0.0;
    };
    auto pointsAlong = [&](size_t o, double g, const double up[3]) {
      double c = 0.0;
      for (unsigned int d = 0; d < 3; ++d)
      {
        c -= up[d] * GradientAlong(o, d) / g;
      }
      return c >= std::cos(25.0 * 3.14159265358979323846 / 180.0);
    };
    for (size_t o = 0; o < m_Count; ++o)
    {
      double g;
      if (airSide(o, g))
      {
        for (unsigned int u = 0; u < 6; ++u)
        {
          votes[m_Label[o] - 1][u] += pointsAlong(o, g, ups[u]) ? 1 : 0;
        }
      }
    }
    for (size_t b = 0; b < m_Bodies.size(); ++b)
    {
      if (!m_Bodies[b].Out.Cleansed)
      {
        continue;
      }
      const auto         best = std::max_element(votes[b].begin(), votes[b].end());
      const unsigned int u = static_cast<unsigned int>(best - votes[b].begin());
      const double *     up = ups[u];
      const double       u2 = up[2] * up[2]; // the squared slice-axis component of up
      const double       blur = std::sqrt(m_Plane * m_Plane * (1.0 - u2) + m_Slice * m_Slice * u2);
      // A level is wide: its band, about 2.5 blur widths deep, over at least 100 mm^2 (a ball's or a coat's top,
      // whose air side points up too, is far smaller).
      if (static_cast<double>(*best) * m_VoxelVolume < 100.0 * 2.5 * blur)
      {
        continue;
      }
      const double       c = m_Bodies[b].Out.TaggingHU;
      std::vector<float> heights;
      for (size_t o = 0; o < m_Count; ++o)
      {
        double g;
        if (m_Label[o] == b + 1 && airSide(o, g) && pointsAlong(o, g, up) &&
            std::abs(m_S[o] - 0.5 * (c + a)) <= 0.2 * (c - a))
        {
          long c3[3];
          BoxIndex(o, c3[0], c3[1], c3[2]);
          heights.push_back(static_cast<float>(HeightAlong(up, c3)));
        }
      }
      if (heights.size() < 20)
      {
        continue;
      }
      const double level = Median(heights);
      MarkOpenLevel(static_cast<std::uint32_t>(b + 1), up, level, blur, c);
    }
  }

  // Stage 7's marking: the voxels of the open level of body `id` (up, its height, the blur along up, its tagging
  // level c) join its band.
  void
  MarkOpenLevel(std::uint32_t id, const double up[3], double level, double blur, double c)
  {
    const double a = m_A;
    // two directions along the level
    using namespace PointArithmetic;
    const Point3 u{ { up[0], up[1], up[2] } };
    const Point3 e1 = Cross(u, { { std::abs(up[0]) < 0.9 ? 1.0 : 0.0, std::abs(up[0]) < 0.9 ? 0.0 : 1.0, 0.0 } });
    const double n1 = Norm(e1);
    const Point3 e1u{ { e1[0] / n1, e1[1] / n1, e1[2] / n1 } };
    const Point3 side[2] = { e1u, Cross(u, e1u) };
    // the smoothed value at box voxel c3 moved by `mm` (image axes), or NaN outside the box
    auto at = [&](const long c3[3], const double mm[3]) {
      long n[3];
      for (unsigned int d = 0; d < 3; ++d)
      {
        n[d] = c3[d] + std::lround(mm[d] / m_Spacing[d]);
        if (n[d] < 0 || n[d] >= m_B[d])
        {
          return std::numeric_limits<double>::quiet_NaN();
        }
      }
      return static_cast<double>(m_S[static_cast<size_t>(n[0] + n[1] * m_Stride[1] + n[2] * m_Stride[2])]);
    };
    const double airCeiling = a + 0.2 * (c - a), contrastFloor = c - 0.3 * (c - a);
    for (size_t o = 0; o < m_Count; ++o)
    {
      if ((m_Flags[o] & Band) || (m_Label[o] != 0 && m_Label[o] != id))
      {
        continue;
      }
      long c3[3];
      BoxIndex(o, c3[0], c3[1], c3[2]);
      if (std::abs(HeightAlong(up, c3) - level) > 2.0 * blur || !Interior(c3[0], c3[1], c3[2]) ||
          InLumen(c3[0], c3[1], c3[2]) || m_S[o] < a + 0.03 * (c - a) || m_S[o] > c)
      {
        continue;
      }
      bool open = true;
      for (int p = 0; p < 5 && open; ++p)
      {
        double base[3] = { 0, 0, 0 };
        if (p > 0)
        {
          const double sign = (p % 2) ? 1.0 : -1.0;
          for (unsigned int d = 0; d < 3; ++d)
          {
            base[d] = sign * 1.5 * blur * side[(p - 1) / 2][d];
          }
        }
        double above[3], below[3];
        for (unsigned int d = 0; d < 3; ++d)
        {
          above[d] = base[d] + 2.5 * blur * up[d];
          below[d] = base[d] - 2.5 * blur * up[d];
        }
        const double va = at(c3, above), vb = at(c3, below);
        open = va <= airCeiling && vb >= contrastFloor; // false for NaN too
      }
      if (open)
      {
        m_Flags[o] |= Band | (m_S[o] >= 0.5 * (c + a) ? Region : 0);
        m_Label[o] = id;
        ++m_Result.LevelBandVoxels;
      }
    }
  }

  // Near the air side of the air-contrast band (within one blur width): where the level met the wall, voxels mix
  // all three materials and their own value under-states the contrast; there the contrast fraction is at least the
  // region's blur.  A separable running maximum over a box of one blur width.
  void
  MarkNearBand()
  {
    m_NearBand.assign(m_Count, 0);
    for (size_t o = 0; o < m_Count; ++o)
    {
      // the band's air side (below (c + a) / 2): a tissue-contrast voxel taken for the band never lies there
      m_NearBand[o] = (m_Flags[o] & Band) && !(m_Flags[o] & Region) ? 1 : 0;
    }
    std::vector<std::uint8_t> tmp(m_Count, 0);
    for (unsigned int d = 0; d < 3; ++d)
    {
      const long r = static_cast<long>(std::ceil(m_Total / m_Spacing[d]));
      const long L = m_B[d];
      for (size_t o = 0; o < m_Count; ++o)
      {
        long c3[3];
        BoxIndex(o, c3[0], c3[1], c3[2]);
        if (c3[d] != 0)
        {
          continue; // one pass per line along axis d, from its first voxel
        }
        long running = 0;
        for (long x = 0; x < std::min(L, r); ++x)
        {
          running += m_NearBand[o + static_cast<size_t>(x * m_Stride[d])];
        }
        for (long x = 0; x < L; ++x)
        {
          if (x + r < L)
          {
            running += m_NearBand[o + static_cast<size_t>((x + r) * m_Stride[d])];
          }
          if (x - r - 1 >= 0)
          {
            running -= m_NearBand[o + static_cast<size_t>((x - r - 1) * m_Stride[d])];
          }
          tmp[o + static_cast<size_t>(x * m_Stride[d])] = running > 0 ? 1 : 0;
        }
      }
      m_NearBand.swap(tmp);
    }
  }

  // The region's extent on the box (rlo..rhi), its volume per body, and the bodies reported (largest first).  False
  // when nothing is cleansed.
  bool
  CollectRegion(long rlo[3], long rhi[3])
  {
    for (unsigned int d = 0; d < 3; ++d)
    {
      rlo[d] = m_B[d];
      rhi[d] = -1;
    }
    for (size_t o = 0; o < m_Count; ++o)
    {
      if (m_Flags[o] & Region)
      {
        long c3[3];
        BoxIndex(o, c3[0], c3[1], c3[2]);
        for (unsigned int d = 0; d < 3; ++d)
        {
          rlo[d] = std::min(rlo[d], c3[d]);
          rhi[d] = std::max(rhi[d], c3[d]);
        }
        ++m_Result.CleansedVoxels;
        m_Bodies[m_Label[o] - 1].Out.CleansedVolumeMM3 += m_VoxelVolume;
      }
    }
    for (auto & body : m_Bodies)
    {
      if (body.Out.VolumeMM3 >= m_P.MinimumVolume)
      {
        m_Result.Bodies.push_back(body.Out);
      }
    }
    std::stable_sort(m_Result.Bodies.begin(),
                     m_Result.Bodies.end(),
                     [](const CleansedBody & x, const CleansedBody & y) { return x.Voxels > y.Voxels; });
    m_Result.CleansedVolumeMM3 = static_cast<double>(m_Result.CleansedVoxels) * m_VoxelVolume;
    return m_Result.CleansedVoxels != 0;
  }

  // The box index of blur-box voxel (i, j, k), or false when it lies outside the box worked on.
  bool
  BoxOffsetOf(long i, long j, long k, size_t & o) const
  {
    const long bi = i + m_BlurBox.Begin[0] - m_Box.Begin[0], bj = j + m_BlurBox.Begin[1] - m_Box.Begin[1],
               bk = k + m_BlurBox.Begin[2] - m_Box.Begin[2];
    if (bi < 0 || bj < 0 || bk < 0 || bi >= m_B[0] || bj >= m_B[1] || bk >= m_B[2])
    {
      return false;
    }
    o = static_cast<size_t>((bk * m_B[1] + bj) * m_B[0] + bi);
    return true;
  }

  // 5. Rebuild: f_c = the region blurred by the scanner's blur, v' = v - blur(region (c - a)), capped; the lumen
  // takes the voxels that become air; then the residue is removed.
  void
  Rebuild(const long rlo[3], const long rhi[3])
  {
    for (unsigned int d = 0; d < 3; ++d)
    {
      const long m = static_cast<long>(std::ceil(4.0 * m_Result.BlurSigma / m_Spacing[d])) + 1;
      m_BlurBox.Begin[d] = std::max(0L, m_Box.Begin[d] + rlo[d] - m);
      m_BlurBox.Size[d] = std::min(m_N[d] - 1, m_Box.Begin[d] + rhi[d] + m) - m_BlurBox.Begin[d] + 1;
    }
    auto       fraction = ZeroImageOn(m_Image, m_BlurBox);
    auto       removed = ZeroImageOn(m_Image, m_BlurBox);
    const long Q[3] = { m_BlurBox.Size[0], m_BlurBox.Size[1], m_BlurBox.Size[2] };
    {
      float * fb = fraction->GetBufferPointer();
      float * rb = removed->GetBufferPointer();
      for (long k = 0; k < Q[2]; ++k)
        for (long j = 0; j < Q[1]; ++j)
          for (long i = 0; i < Q[0]; ++i)
          {
            size_t o;
            if (BoxOffsetOf(i, j, k, o) && (m_Flags[o] & Region))
            {
              const size_t q = static_cast<size_t>((k * Q[1] + j) * Q[0] + i);
              fb[q] = 1.0f;
              rb[q] = static_cast<float>(LevelAt(o, m_Label[o]) - m_A);
            }
          }
    }
    fraction = Smoothed(fraction, m_Result.BlurSigma, m_Result.SliceBlurSigma);
    removed = Smoothed(removed, m_Result.BlurSigma, m_Result.SliceBlurSigma);
    Report(0.8);

    auto cleansed = ImageType::New();
    cleansed->CopyInformation(m_Image);
    cleansed->SetRegions(m_Region);
    cleansed->Allocate();
    std::copy(m_In, m_In + m_Region.GetNumberOfPixels(), cleansed->GetBufferPointer());
    auto lumenOut = LumenMaskImageType::New();
    lumenOut->CopyInformation(m_Mask);
    lumenOut->SetRegions(m_Region);
    lumenOut->Allocate();
    std::copy(m_LumenIn, m_LumenIn + m_Region.GetNumberOfPixels(), lumenOut->GetBufferPointer());
    const float *   fb = fraction->GetBufferPointer();
    const float *   rb = removed->GetBufferPointer();
    float *         out = cleansed->GetBufferPointer();
    unsigned char * lout = lumenOut->GetBufferPointer();
    auto            threader = MultiThreaderBase::New();
    threader->ParallelizeArray(
      0, Q[2], [&](SizeValueType k) { RebuildSlice(static_cast<long>(k), fb, rb, out, lout); }, nullptr);
    RemoveResidue(fb, out, lout);
    m_Result.Image = cleansed;
    m_Result.Lumen = lumenOut;
  }

  // Stage 5 on one slice k of the blur box: each voxel the blurred region reaches loses its contrast.
  void
  RebuildSlice(long k, const float * fb, const float * rb, float * out, unsigned char * lout) const
  {
    const double a = m_A, t = m_T;
    const long   Q[3] = { m_BlurBox.Size[0], m_BlurBox.Size[1], m_BlurBox.Size[2] };
    const double ceilingTissue = t + 150.0;
    const float  lumenAir = static_cast<float>(m_P.LumenAirThreshold);
    for (long j = 0; j < Q[1]; ++j)
    {
      for (long i = 0; i < Q[0]; ++i)
      {
        const size_t q = static_cast<size_t>((k * Q[1] + j) * Q[0] + i);
        const double blurred = std::min(1.0, std::max(0.0, static_cast<double>(fb[q])));
        if (blurred < 1e-4)
        {
          continue;
        }
        const size_t o = Full(i + m_BlurBox.Begin[0], j + m_BlurBox.Begin[1], k + m_BlurBox.Begin[2]);
        // the local tagging level (above the air's)
        const double c = std::max(a + 1.0, a + static_cast<double>(rb[q]) / std::max(blurred, 1e-4));
        // The contrast fraction from the voxel's own value (not the lightly smoothed one, which is spread wider than
        // the contrast itself: it would take tissue away under a tissue-contrast boundary and leave a line along a
        // sharp level), by the two materials it mixes: air and contrast on the air-contrast transition, tissue and
        // contrast elsewhere (never more than twice the blurred region's, so that bright tissue away from the
        // contrast is left alone).
        double fc = blurred;
        size_t b;
        if (BoxOffsetOf(i, j, k, b))
        {
          const double value = static_cast<double>(m_In[o]);
          fc = (m_Flags[b] & Band) ? (value - a) / (c - a) : std::min((value - t) / (c - t), 2.0 * blurred);
          if (m_NearBand[b] && !(m_Flags[b] & Band))
          {
            fc = std::max(fc, blurred);
          }
          fc = std::min(1.0, std::max(0.0, fc));
        }
        double v = static_cast<double>(out[o]) - fc * (c - a);
        v = std::min(v, a + (1.0 - fc) * (ceilingTissue - a));
        out[o] = static_cast<float>(v);
        if (out[o] < lumenAir)
        {
          lout[o] = 1; // air where contrast was: the lumen's
        }
      }
    }
  }

  // Residue: a small piece above the wall's iso-value left inside the cleansed zone, touching neither the tissue the
  // cleansing did not change nor the zone's edge (a few voxels where a noisy, unevenly blurred level met the wall or
  // a fold), is the contrast's, not the patient's: it becomes air.  Each piece above the iso-value is followed whole
  // (face neighbours within the zone's box); a large one (the wall) is never residue.
  void
  RemoveResidue(const float * fb, float * out, unsigned char * lout)
  {
    const long                Q[3] = { m_BlurBox.Size[0], m_BlurBox.Size[1], m_BlurBox.Size[2] };
    const long                Qs[3] = { 1, Q[0], Q[0] * Q[1] };
    std::vector<std::uint8_t> seen(static_cast<size_t>(Q[0] * Q[1] * Q[2]), 0);
    std::vector<size_t>       piece, stack;
    const float               iso = static_cast<float>(m_P.ResidueHU);
    auto                      at = [&](size_t q, long c[3]) {
      c[0] = static_cast<long>(q % static_cast<size_t>(Q[0]));
      c[1] = static_cast<long>((q / static_cast<size_t>(Q[0])) % static_cast<size_t>(Q[1]));
      c[2] = static_cast<long>(q / static_cast<size_t>(Q[0] * Q[1]));
      return Full(c[0] + m_BlurBox.Begin[0], c[1] + m_BlurBox.Begin[1], c[2] + m_BlurBox.Begin[2]);
    };
    for (size_t q0 = 0; q0 < seen.size(); ++q0)
    {
      long c0[3];
      if (seen[q0] || fb[q0] < 1e-4f || out[at(q0, c0)] < iso)
      {
        continue;
      }
      bool residue = true;
      piece.clear();
      stack.assign(1, q0);
      seen[q0] = 1;
      while (!stack.empty())
      {
        const size_t q = stack.back();
        stack.pop_back();
        if (piece.size() <= m_P.MaximumResidueVoxels)
        {
          piece.push_back(q);
        }
        long c3[3];
        at(q, c3);
        for (unsigned int d = 0; d < 3; ++d)
        {
          for (const long sgn : { -1L, 1L })
          {
            if (c3[d] + sgn < 0 || c3[d] + sgn >= Q[d])
            {
              residue = false; // reaches the zone's box
              continue;
            }
            const size_t n = static_cast<size_t>(static_cast<long>(q) + sgn * Qs[d]);
            long         cn[3];
            if (seen[n] || out[at(n, cn)] < iso)
            {
              continue;
            }
            residue = residue && fb[n] >= 1e-4f; // else it joins tissue the cleansing left alone
            seen[n] = 1;
            stack.push_back(n);
          }
        }
      }
      if (residue && piece.size() <= m_P.MaximumResidueVoxels)
      {
        for (const size_t q : piece)
        {
          long         c3[3];
          const size_t o = at(q, c3);
          out[o] = static_cast<float>(m_A);
          lout[o] = 1;
        }
        m_Result.ResidueVoxels += piece.size();
      }
    }
  }

  const ImageType *                       m_Image;
  const LumenMaskImageType *              m_Mask;
  const ElectronicCleansingParameters &   m_P;
  const std::function<void(double)> &     m_Progress;
  const double                            m_A; // the air's HU
  const double                            m_T; // the tissue's HU
  const StepGradientTable &               m_Step;
  ElectronicCleansingResult               m_Result;
  ImageType::RegionType                   m_Region;
  long                                    m_N[3]{ 0, 0, 0 };
  double                                  m_Spacing[3]{ 1, 1, 1 };
  double                                  m_VoxelVolume{ 1.0 };
  const float *                           m_In{ nullptr };
  const unsigned char *                   m_LumenIn{ nullptr };
  Box                                     m_Box;     // the box worked on
  Box                                     m_BlurBox; // the contrast region's box grown by its blur (stage 5)
  ImageType::Pointer                      m_Smoothed;
  const float *                           m_S{ nullptr }; // the smoothed box
  long                                    m_B[3]{ 0, 0, 0 };
  long                                    m_Stride[3]{ 1, 0, 0 };
  size_t                                  m_Count{ 0 };
  double                                  m_Plane{ 1.0 }; // the blur of the smoothed image in the slice plane
  double                                  m_Slice{ 1.0 }; // and across the slices
  double                                  m_Total{ 1.0 }; // the scale of every distance: m_Plane
  std::vector<std::uint8_t>               m_Flags;
  std::vector<std::uint32_t>              m_Label;
  std::vector<TaggedBody>                 m_Bodies;
  std::vector<float>                      m_LocalLevel;
  std::vector<float>                      m_Travelled;
  std::deque<std::pair<size_t, GrowMode>> m_Queue;
  std::vector<std::uint8_t>               m_NearBand;
};

} // namespace

ElectronicCleansingResult
CleanseTaggedMaterial(const ImageType *                     image,
                      const LumenMaskImageType *            mask,
                      const ElectronicCleansingParameters & p,
                      const std::function<void(double)> &   progress)
{
  if (image == nullptr || mask == nullptr)
  {
    itkGenericExceptionMacro(<< "electronic cleansing: no " << (image == nullptr ? "image" : "lumen mask"));
  }
  if (!SameGrid(image, mask))
  {
    itkGenericExceptionMacro(<< "electronic cleansing: the lumen mask is not on the image's grid");
  }
  Validate(p);
  return TaggedMaterialCleanser(image, mask, p, progress).Run();
}


std::string
DescribeCleansing(const ElectronicCleansingResult & result)
{
  std::ostringstream out;
  out << std::fixed << std::setprecision(1);
  std::size_t shown = 0, cleansed = 0;
  for (const auto & b : result.Bodies)
  {
    cleansed += b.Cleansed ? 1 : 0;
    if (shown++ < 20)
    {
      out << "tagged body " << shown << ": " << b.VolumeMM3 << " mm3 at (" << b.Centre[0] << ", " << b.Centre[1] << ", "
          << b.Centre[2] << ") mm, tagging " << b.TaggingHU << " HU, " << b.ContactVoxels << " of "
          << b.TransitionVoxels << " air-contrast voxels at the lumen, " << b.Reason << "\n";
    }
  }
  if (result.Bodies.size() > shown)
  {
    out << "(" << result.Bodies.size() - shown << " more tagged bodies)\n";
  }
  out << "cleansed " << cleansed << " of " << result.Bodies.size() << " tagged bodies, "
      << result.CleansedVolumeMM3 / 1000.0 << " mL (" << result.ResidueVoxels << " voxels of residue, "
      << result.LevelBandVoxels << " of the level taken by its geometry); blur " << std::setprecision(2)
      << result.BlurSigma << " mm in the slice plane, " << result.SliceBlurSigma << " mm across the slices (measured "
      << result.MeasuredBlurSigma << ", " << result.MeasuredSliceBlurSigma << " mm), lumen air " << std::setprecision(0)
      << result.LumenAirHU << " HU, its noise " << result.LumenAirNoiseHU << " HU\n";
  return out.str();
}

} // end namespace Cleansing
} // end namespace LinesOfCurvature
} // end namespace itk
