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

#include "itkImageRegionConstIterator.h"
#include "itkMemoryBudget.h"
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

const char *
CleansingModeName(CleansingMode mode)
{
  switch (mode)
  {
    case CleansingMode::Off:
      return "off";
    case CleansingMode::Auto:
      return "auto";
    case CleansingMode::On:
      return "on";
  }
  return "auto";
}

CleansingMode
CleansingModeFromName(const std::string & name)
{
  for (const auto mode : { CleansingMode::Off, CleansingMode::Auto, CleansingMode::On })
  {
    if (name == CleansingModeName(mode))
    {
      return mode;
    }
  }
  itkGenericExceptionMacro(<< "unknown cleansing mode '" << name << "' (off, auto or on)");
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

} // namespace

ElectronicCleansingResult
CleanseTaggedMaterial(const ImageType *                     image,
                      const LumenMaskImageType *            mask,
                      const ElectronicCleansingParameters & p,
                      const std::function<void(double)> &   progress)
{
  const auto start = std::chrono::steady_clock::now();
  auto       report = [&](double f) {
    if (progress)
    {
      progress(f);
    }
  };
  if (image == nullptr || mask == nullptr)
  {
    itkGenericExceptionMacro(<< "electronic cleansing: no " << (image == nullptr ? "image" : "lumen mask"));
  }
  if (!SameGrid(image, mask))
  {
    itkGenericExceptionMacro(<< "electronic cleansing: the lumen mask is not on the image's grid");
  }
  Validate(p);
  ElectronicCleansingResult result;
  result.Image = image;
  result.Lumen = mask;
  result.LumenAirHU = p.AirHU;

  const auto            region = image->GetLargestPossibleRegion();
  const long            N[3] = { static_cast<long>(region.GetSize(0)),
                                 static_cast<long>(region.GetSize(1)),
                                 static_cast<long>(region.GetSize(2)) };
  const double          sp[3] = { image->GetSpacing()[0], image->GetSpacing()[1], image->GetSpacing()[2] };
  const double          voxelVolume = sp[0] * sp[1] * sp[2];
  const float *         in = image->GetBufferPointer();
  const unsigned char * lumen = mask->GetBufferPointer();
  auto                  full = [&](long i, long j, long k) { return static_cast<size_t>((k * N[1] + j) * N[0] + i); };

  // The lumen's bounding box, the median of its air, and its noise away from the wall (a sample at least 2 mm from
  // the mask's edge along every axis: nearer, the wall's blur spreads the values too).
  long               lo[3] = { N[0], N[1], N[2] }, hi[3] = { -1, -1, -1 };
  std::vector<float> air, awayFromWall;
  {
    long reach[3];
    for (unsigned int d = 0; d < 3; ++d)
    {
      reach[d] = std::max(1L, static_cast<long>(std::ceil(2.0 / sp[d])));
    }
    auto inLumen = [&](long i, long j, long k) {
      return i >= 0 && j >= 0 && k >= 0 && i < N[0] && j < N[1] && k < N[2] && lumen[full(i, j, k)] != 0;
    };
    size_t o = 0, n = 0;
    for (long k = 0; k < N[2]; ++k)
      for (long j = 0; j < N[1]; ++j)
        for (long i = 0; i < N[0]; ++i, ++o)
        {
          if (lumen[o] != 0)
          {
            lo[0] = std::min(lo[0], i), hi[0] = std::max(hi[0], i);
            lo[1] = std::min(lo[1], j), hi[1] = std::max(hi[1], j);
            lo[2] = std::min(lo[2], k), hi[2] = std::max(hi[2], k);
            if (n++ % 7 == 0)
            {
              air.push_back(in[o]);
              if (inLumen(i - reach[0], j, k) && inLumen(i + reach[0], j, k) && inLumen(i, j - reach[1], k) &&
                  inLumen(i, j + reach[1], k) && inLumen(i, j, k - reach[2]) && inLumen(i, j, k + reach[2]))
              {
                awayFromWall.push_back(in[o]);
              }
            }
          }
        }
  }
  if (hi[0] < 0)
  {
    result.Seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result; // no lumen: nothing touches it
  }
  result.LumenAirHU = Median(air);
  {
    auto &       noiseSamples = awayFromWall.size() >= 100 ? awayFromWall : air;
    const double centre = Median(noiseSamples);
    for (auto & x : noiseSamples)
    {
      x = static_cast<float>(std::abs(static_cast<double>(x) - centre));
    }
    result.LumenAirNoiseHU = 1.4826 * Median(noiseSamples);
  }
  air = {};
  awayFromWall = {};
  const double a = p.AirHU, t = p.TissueHU;

  // The box worked on: the lumen's, grown by what can touch it (contact reach and blur).
  const double margin = 15.0;
  Box          box;
  for (unsigned int d = 0; d < 3; ++d)
  {
    const long m = static_cast<long>(std::ceil(margin / sp[d]));
    box.Begin[d] = std::max(0L, lo[d] - m);
    box.Size[d] = std::min(N[d] - 1, hi[d] + m) - box.Begin[d] + 1;
  }
  CheckMemoryBudget(28.0 * static_cast<double>(box.Count()) + 5.0 * static_cast<double>(region.GetNumberOfPixels()),
                    "electronic cleansing");
  const ImageType::Pointer smoothedImage = SmoothedBox(image, box, p.PresmoothingSigma);
  const float *            S = smoothedImage->GetBufferPointer();
  report(0.2);
  const long   B[3] = { box.Size[0], box.Size[1], box.Size[2] };
  const long   stride[3] = { 1, B[0], B[0] * B[1] };
  const size_t count = box.Count();
  auto         boxIndex = [&](size_t o, long & i, long & j, long & k) {
    i = static_cast<long>(o % static_cast<size_t>(B[0]));
    j = static_cast<long>((o / static_cast<size_t>(B[0])) % static_cast<size_t>(B[1]));
    k = static_cast<long>(o / (static_cast<size_t>(B[0]) * static_cast<size_t>(B[1])));
  };
  auto inLumen = [&](long i, long j, long k) {
    return lumen[full(i + box.Begin[0], j + box.Begin[1], k + box.Begin[2])] != 0;
  };
  auto interior = [&](long i, long j, long k) {
    return i > 0 && j > 0 && k > 0 && i < B[0] - 1 && j < B[1] - 1 && k < B[2] - 1;
  };
  auto gradient = [&](size_t o) {
    double g2 = 0.0;
    for (unsigned int d = 0; d < 3; ++d)
    {
      const double g = (S[o + static_cast<size_t>(stride[d])] - S[o - static_cast<size_t>(stride[d])]) / (2.0 * sp[d]);
      g2 += g * g;
    }
    return std::sqrt(g2);
  };
  const auto & step = StepGradient();
  // Where the lumen is for a transition voxel: 2.5 blur widths down its gradient (air lies there beyond an
  // air-contrast step; tissue lies there beyond a vessel's or a bone's contrast).
  auto lumenDownhill = [&](size_t o, double distance) {
    long         c[3];
    const double g = gradient(o);
    if (!(g > 0.0))
    {
      return false;
    }
    boxIndex(o, c[0], c[1], c[2]);
    for (unsigned int d = 0; d < 3; ++d)
    {
      const double gd = (S[o + static_cast<size_t>(stride[d])] - S[o - static_cast<size_t>(stride[d])]) / (2.0 * sp[d]);
      c[d] = c[d] - std::lround(distance * gd / g / sp[d]);
      if (c[d] < 0 || c[d] >= B[d])
      {
        return false;
      }
    }
    return inLumen(c[0], c[1], c[2]);
  };

  // Whether the voxel 3 mm up the gradient is tagged: then this is an air-contrast step, not the wall.
  auto TaggedUphill = [&](size_t o, long i, long j, long k, double g) {
    long c[3] = { i, j, k };
    for (unsigned int d = 0; d < 3; ++d)
    {
      const double gd = (S[o + static_cast<size_t>(stride[d])] - S[o - static_cast<size_t>(stride[d])]) / (2.0 * sp[d]);
      c[d] = std::min(B[d] - 1, std::max(0L, c[d] + std::lround(3.0 * gd / g / sp[d])));
    }
    return S[static_cast<size_t>(c[0] + c[1] * stride[1] + c[2] * stride[2])] >= p.TaggedThreshold;
  };
  // 1. The blur, measured on the lumen's air-tissue wall: voxels next to the lumen about half way from air to tissue,
  // where a blurred step of height t - a and total sigma s has the gradient (t - a) phi(Phi^-1(f)) / s.  The blur
  // across the slices (image axis 2) is often wider than in the slice plane: with u the gradient's direction, the
  // step sees s^2 = s_plane^2 (1 - u_2^2) + s_slice^2 u_2^2; s_plane is the median over voxels whose gradient lies
  // near the plane, s_slice the median solved from those whose gradient runs along the slices.
  std::vector<float> inPlane, acrossSlices;
  auto               sliceComponent = [&](size_t o, double g) {
    const double g2 = (S[o + static_cast<size_t>(stride[2])] - S[o - static_cast<size_t>(stride[2])]) / (2.0 * sp[2]);
    return g2 * g2 / (g * g);
  };
  for (size_t o = 0; o < count; ++o)
  {
    long i, j, k;
    boxIndex(o, i, j, k);
    if (!interior(i, j, k) || S[o] < -600.0f || S[o] > -400.0f || inLumen(i, j, k))
    {
      continue;
    }
    const double g = gradient(o);
    if (g > 1.0 && lumenDownhill(o, 3.0) && !TaggedUphill(o, i, j, k, g))
    {
      const double sigma = (t - a) * step((S[o] - a) / (t - a)) / g;
      const double u2 = sliceComponent(o, g);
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
  const double fallback = std::sqrt(1.0 + p.PresmoothingSigma * p.PresmoothingSigma);
  const double plane = std::min(3.5, std::max(0.5, inPlane.size() >= 50 ? Median(inPlane) : fallback));
  double       slice = plane;
  if (acrossSlices.size() >= 100)
  {
    std::vector<float> solved;
    for (size_t n = 0; n + 1 < acrossSlices.size(); n += 2)
    {
      const double s2 = acrossSlices[n], u2 = acrossSlices[n + 1];
      solved.push_back(static_cast<float>(std::sqrt(std::max(0.0, (s2 - plane * plane * (1.0 - u2)) / u2))));
    }
    slice = std::min(5.0, std::max(plane, static_cast<double>(Median(solved))));
  }
  inPlane = {};
  acrossSlices = {};
  const double total = plane; // the blur of the smoothed image in the slice plane: the scale of every distance
  // The blur a step sees along its gradient direction.
  auto blurAlong = [&](size_t o, double g) {
    const double u2 = g > 0.0 ? std::min(1.0, sliceComponent(o, g)) : 0.0;
    return std::sqrt(plane * plane * (1.0 - u2) + slice * slice * u2);
  };
  const double presmoothing2 = p.PresmoothingSigma * p.PresmoothingSigma;
  const double planeFloor = std::max(0.3, 0.5 * std::min(sp[0], sp[1])), sliceFloor = std::max(0.3, 0.5 * sp[2]);
  result.MeasuredBlurSigma =
    std::sqrt(std::max(planeFloor * planeFloor, plane * plane - presmoothing2)); // the scanner's own
  result.MeasuredSliceBlurSigma = std::sqrt(std::max(sliceFloor * sliceFloor, slice * slice - presmoothing2));
  result.BlurSigma = p.BlurSigma > 0.0 ? p.BlurSigma : result.MeasuredBlurSigma;
  result.SliceBlurSigma = p.BlurSigma > 0.0 ? p.BlurSigma : result.MeasuredSliceBlurSigma;
  report(0.3);

  // 2. Tagged bodies: connected (face) voxels of the smoothed image at or above the threshold, below the dense ceiling.
  std::vector<std::uint8_t>  flags(count, 0);
  std::vector<std::uint32_t> label(count, 0);
  for (size_t o = 0; o < count; ++o)
  {
    if (S[o] >= p.TaggedThreshold && S[o] < p.DenseCeiling)
    {
      flags[o] |= Core;
    }
  }
  struct Body
  {
    CleansedBody       Out;
    std::vector<float> Interior;
    double             Sum[3]{ 0, 0, 0 };
    double             Brightest{ -1e30 };
    bool               Dense{ false };
  };
  long deep[3];
  for (unsigned int d = 0; d < 3; ++d)
  {
    deep[d] = std::max(1L, std::lround(1.5 * total / sp[d]));
  }
  std::vector<Body>   bodies;
  std::vector<size_t> stack;
  for (size_t o = 0; o < count; ++o)
  {
    if (!(flags[o] & Core) || label[o] != 0)
    {
      continue;
    }
    bodies.emplace_back();
    const auto id = static_cast<std::uint32_t>(bodies.size());
    Body &     body = bodies.back();
    label[o] = id;
    stack.assign(1, o);
    while (!stack.empty())
    {
      const size_t v = stack.back();
      stack.pop_back();
      long i, j, k;
      boxIndex(v, i, j, k);
      ++body.Out.Voxels;
      body.Sum[0] += static_cast<double>(i + box.Begin[0]);
      body.Sum[1] += static_cast<double>(j + box.Begin[1]);
      body.Sum[2] += static_cast<double>(k + box.Begin[2]);
      const long c[3] = { i, j, k };
      bool       inside = true;
      body.Brightest = std::max(body.Brightest, static_cast<double>(S[v]));
      for (unsigned int d = 0; d < 3; ++d)
      {
        for (const long s : { -1L, 1L })
        {
          if (c[d] + s < 0 || c[d] + s >= B[d])
          {
            inside = false;
            continue;
          }
          const size_t n = static_cast<size_t>(static_cast<long>(v) + s * stride[d]);
          if (S[n] >= p.DenseCeiling)
          {
            body.Dense = true; // the halo of metal or saturated data
          }
          if ((flags[n] & Core) && label[n] == 0)
          {
            label[n] = id;
            stack.push_back(n);
          }
          // the interior: tagged 1.5 blur widths away on every side, out of reach of the boundary's partial volume
          const long far = c[d] + s * deep[d];
          inside = inside && far >= 0 && far < B[d] &&
                   (flags[static_cast<size_t>(static_cast<long>(v) + s * deep[d] * stride[d])] & Core);
        }
      }
      if (inside)
      {
        body.Interior.push_back(S[v]);
        flags[v] |= Interior;
      }
    }
  }
  for (auto & body : bodies)
  {
    body.Out.VolumeMM3 = static_cast<double>(body.Out.Voxels) * voxelVolume;
    body.Out.Thick = body.Interior.size() >= 5;
    body.Out.TaggingHU = body.Out.Thick ? Median(body.Interior) : body.Brightest;
    body.Interior = {};
    ImageType::PointType       physical;
    ContinuousIndex<double, 3> ci;
    for (unsigned int d = 0; d < 3; ++d)
    {
      ci[d] = body.Sum[d] / static_cast<double>(body.Out.Voxels);
    }
    image->TransformContinuousIndexToPhysicalPoint(ci, physical);
    for (unsigned int d = 0; d < 3; ++d)
    {
      body.Out.Centre[d] = physical[d];
    }
    if (body.Out.VolumeMM3 < p.MinimumVolume)
    {
      body.Out.Reason = "too small";
    }
    else if (body.Dense)
    {
      body.Out.Reason = "next to dense material (metal)";
    }
    else if (body.Out.TaggingHU < p.MinimumTaggedHU)
    {
      body.Out.Reason = "not contrast (interior below the minimum tagging)";
    }
  }
  // A thin body (a coat, a small ball: no interior out of the blur's reach) never shows its level; it takes that of
  // the largest thick body of contrast in the scan (the same oral contrast), or DefaultTaggingHU, and at least its
  // brightest voxel.
  double reference = p.DefaultTaggingHU;
  {
    unsigned long largest = 0;
    for (const auto & body : bodies)
    {
      if (body.Out.Thick && body.Out.Reason.empty() && body.Out.Voxels > largest)
      {
        largest = body.Out.Voxels;
        reference = body.Out.TaggingHU;
      }
    }
  }
  for (auto & body : bodies)
  {
    if (!body.Out.Thick && body.Out.Reason.empty())
    {
      body.Out.TaggingHU = std::max(reference, body.Brightest);
    }
  }
  // The local tagging level: the interiors' values averaged over 3 mm (tagging is uneven: stool is tagged unevenly,
  // and a ball may lie in a pool of another level); where no interior is near, the body's level.
  std::vector<float> localLevel(count, 0.0f);
  {
    ImageType::Pointer sum = ZeroImageOn(image, box), weight = ZeroImageOn(image, box);
    float *            sb = sum->GetBufferPointer();
    float *            wb = weight->GetBufferPointer();
    for (size_t o = 0; o < count; ++o)
    {
      if ((flags[o] & Interior) && bodies[label[o] - 1].Out.Reason.empty())
      {
        sb[o] = S[o];
        wb[o] = 1.0f;
      }
    }
    sum = Smoothed(sum, 3.0);
    weight = Smoothed(weight, 3.0);
    sb = sum->GetBufferPointer();
    wb = weight->GetBufferPointer();
    for (size_t o = 0; o < count; ++o)
    {
      if (wb[o] > 0.05f)
      {
        localLevel[o] = std::max(static_cast<float>(p.MinimumTaggedHU), sb[o] / wb[o]);
      }
    }
  }
  auto levelAt = [&](size_t o, std::uint32_t id) {
    return localLevel[o] > 0.0f ? static_cast<double>(localLevel[o]) : bodies[id - 1].Out.TaggingHU;
  };
  report(0.4);

  // 3. Air-contrast transition voxels of each body, and their contact with the lumen.  A voxel of the body whose
  // value lies between the tissue's (plus a margin) and the body's level is a transition voxel when its gradient
  // reaches GradientFraction of an air-contrast step's: a tissue-contrast step at the same value is about half as
  // steep.  The lumen's reach: its mask grown by 2.5 blur widths + 0.5 mm along each axis (a box).
  auto airContrastGradient = [&](double value, double level, double blur) {
    return (level - a) * step((value - a) / (level - a)) / blur;
  };
  // Whether the voxel lies on an air-contrast transition: its gradient reaches the geometric mean of an air-contrast
  // step's and a tissue-contrast step's at its value (and at least half the air-contrast step's), where the two are
  // told apart (the tissue-contrast step's is at most GradientSeparation of the other).  Below the tissue's value a
  // voxel descending from such a transition only needs half the air-contrast gradient (there the alternative is the
  // wall's own air-tissue step, about as steep).
  auto onAirContrast = [&](size_t o, double value, double level, bool descending) {
    const double g = gradient(o);
    const double blur = blurAlong(o, g);
    const double gA = airContrastGradient(value, level, blur);
    if (value <= t)
    {
      return descending && g >= 0.5 * gA;
    }
    const double gT = (level - t) * step((value - t) / (level - t)) / blur;
    if (gT > p.GradientSeparation * gA)
    {
      return false;
    }
    return g >= std::max(0.5 * gA, std::sqrt(gA * gT));
  };
  for (size_t o = 0; o < count; ++o)
  {
    long i, j, k;
    boxIndex(o, i, j, k);
    if (!interior(i, j, k) || S[o] < t + 100.0)
    {
      continue;
    }
    // the body: its own, or that of a tagged face neighbour (a low tagging level's transition lies partly below the
    // threshold)
    std::uint32_t id = label[o];
    for (unsigned int d = 0; d < 3 && id == 0; ++d)
    {
      for (const long s : { -1L, 1L })
      {
        const size_t n = static_cast<size_t>(static_cast<long>(o) + s * stride[d]);
        if ((flags[n] & Core) && id == 0)
        {
          id = label[n];
        }
      }
    }
    if (id == 0)
    {
      continue;
    }
    Body &       body = bodies[id - 1];
    const double level = levelAt(o, id);
    if (!body.Out.Reason.empty() || S[o] >= level)
    {
      continue;
    }
    if (onAirContrast(o, S[o], level, false))
    {
      flags[o] |= Transition;
      label[o] = id;
      ++body.Out.TransitionVoxels;
      if (lumenDownhill(o, 2.5 * total))
      {
        ++body.Out.ContactVoxels;
      }
    }
  }
  for (auto & body : bodies)
  {
    if (body.Out.Reason.empty())
    {
      body.Out.Cleansed = body.Out.ContactVoxels >= p.MinimumContactVoxels &&
                          (static_cast<double>(body.Out.ContactVoxels) >=
                             p.MinimumContactFraction * static_cast<double>(body.Out.TransitionVoxels) ||
                           body.Out.ContactVoxels >= p.SureContactVoxels);
      body.Out.Reason = body.Out.Cleansed ? "cleansed" : "no contact with the lumen";
    }
  }
  report(0.5);

  // 4. The contrast region (contrast fraction above one half) of each cleansed body, and its air-contrast band:
  //    - its voxels at or above (c + t) / 2, grown through voxels at or above it (a low tagging level lies below the
  //      threshold);
  //    - from each air-contrast transition voxel, up to the body's level (within two blur widths) and down the
  //      transition (within three), steep all the way: the band, in the region while above (c + a) / 2.
  enum Mode : std::uint8_t
  {
    Flood,
    Down,
    Up
  };
  std::deque<std::pair<size_t, Mode>> queue;
  std::vector<float>                  travelled(count, 0.0f);
  for (size_t o = 0; o < count; ++o)
  {
    if (label[o] == 0 || !bodies[label[o] - 1].Out.Cleansed)
    {
      continue;
    }
    const double c = levelAt(o, label[o]);
    if (flags[o] & Transition)
    {
      flags[o] |= Band | (S[o] >= 0.5 * (c + a) ? Region : 0);
      queue.emplace_back(o, Down);
      queue.emplace_back(o, Up);
    }
    if ((flags[o] & Core) && S[o] >= 0.5 * (c + t))
    {
      flags[o] |= Region;
      queue.emplace_back(o, Flood);
    }
  }
  const double down = 3.0 * total, up = 2.0 * total;
  auto         grow = [&]() {
    while (!queue.empty())
    {
      const size_t v = queue.front().first;
      const Mode   mode = queue.front().second;
      queue.pop_front();
      long c3[3];
      boxIndex(v, c3[0], c3[1], c3[2]);
      const std::uint32_t id = label[v];
      const double        c = levelAt(v, id);
      for (unsigned int d = 0; d < 3; ++d)
      {
        for (const long s : { -1L, 1L })
        {
          if (c3[d] + s < 0 || c3[d] + s >= B[d])
          {
            continue;
          }
          const size_t n = static_cast<size_t>(static_cast<long>(v) + s * stride[d]);
          long         ni, nj, nk;
          boxIndex(n, ni, nj, nk);
          if (!interior(ni, nj, nk) || inLumen(ni, nj, nk) || S[n] >= p.DenseCeiling ||
              (label[n] != 0 && label[n] != id))
          {
            continue;
          }
          const double along = static_cast<double>(travelled[v]) + sp[d];
          if (mode == Flood)
          {
            if (!(flags[n] & Region) && S[n] >= 0.5 * (c + t))
            {
              flags[n] |= Region;
              label[n] = id;
              queue.emplace_back(n, Flood);
            }
          }
          else if (!(flags[n] & Band))
          {
            const bool ok = mode == Down ? along <= down && S[n] <= S[v] + 20.0f && S[n] >= a + 0.03 * (c - a) &&
                                             onAirContrast(n, S[n], c, true)
                                                 : along <= up && S[n] >= S[v] - 20.0f && S[n] >= 0.5 * (c + t);
            if (ok)
            {
              flags[n] |= Band | (S[n] >= 0.5 * (c + a) ? Region : 0);
              label[n] = id;
              travelled[n] = static_cast<float>(along);
              queue.emplace_back(n, mode);
            }
          }
        }
      }
    }
  };
  grow();
  // A transition sharper than the voxels (a scanner blur under half a voxel) has no voxel between the tissue's value
  // and the contrast's where the two steps can be told apart, so no transition voxel: there the air side is reached
  // from the region itself, down from each region voxel with a neighbour below the tissue's value (the same steep
  // descent is asked of every voxel on the way; a tissue-contrast boundary does not descend below the tissue).
  for (size_t o = 0; o < count; ++o)
  {
    if (!(flags[o] & Region) || (flags[o] & Band))
    {
      continue;
    }
    long c3[3];
    boxIndex(o, c3[0], c3[1], c3[2]);
    bool airSide = false;
    for (unsigned int d = 0; d < 3 && !airSide; ++d)
    {
      for (const long s : { -1L, 1L })
      {
        if (c3[d] + s >= 0 && c3[d] + s < B[d])
        {
          const size_t n = static_cast<size_t>(static_cast<long>(o) + s * stride[d]);
          airSide = airSide || (!(flags[n] & (Region | Band)) && S[n] < t);
        }
      }
    }
    if (airSide)
    {
      queue.emplace_back(o, Down);
    }
  }
  grow();
  travelled = {};
  report(0.6);

  // Near the air side of the air-contrast band (within one blur width): where the level met the wall, voxels mix all
  // three materials and their own value under-states the contrast; there the contrast fraction is at least the region's
  // blur.
  std::vector<std::uint8_t> nearBand(count, 0);
  {
    for (size_t o = 0; o < count; ++o)
    {
      // the band's air side (below (c + a) / 2): a tissue-contrast voxel taken for the band never lies there
      nearBand[o] = (flags[o] & Band) && !(flags[o] & Region) ? 1 : 0;
    }
    std::vector<std::uint8_t> tmp(count, 0);
    for (unsigned int d = 0; d < 3; ++d)
    {
      const long r = static_cast<long>(std::ceil(total / sp[d]));
      const long L = B[d];
      for (size_t o = 0; o < count; ++o)
      {
        long c3[3];
        boxIndex(o, c3[0], c3[1], c3[2]);
        if (c3[d] != 0)
        {
          continue; // one pass per line along axis d, from its first voxel
        }
        long running = 0;
        for (long x = 0; x < std::min(L, r); ++x)
        {
          running += nearBand[o + static_cast<size_t>(x * stride[d])];
        }
        for (long x = 0; x < L; ++x)
        {
          if (x + r < L)
          {
            running += nearBand[o + static_cast<size_t>((x + r) * stride[d])];
          }
          if (x - r - 1 >= 0)
          {
            running -= nearBand[o + static_cast<size_t>((x - r - 1) * stride[d])];
          }
          tmp[o + static_cast<size_t>(x * stride[d])] = running > 0 ? 1 : 0;
        }
      }
      nearBand.swap(tmp);
    }
  }

  // 5. Rebuild: f_c = the region blurred by the scanner's blur, v' = v - blur(region (c - a)), capped.
  long rlo[3] = { B[0], B[1], B[2] }, rhi[3] = { -1, -1, -1 };
  for (size_t o = 0; o < count; ++o)
  {
    if (flags[o] & Region)
    {
      long c3[3];
      boxIndex(o, c3[0], c3[1], c3[2]);
      for (unsigned int d = 0; d < 3; ++d)
      {
        rlo[d] = std::min(rlo[d], c3[d]);
        rhi[d] = std::max(rhi[d], c3[d]);
      }
      ++result.CleansedVoxels;
      bodies[label[o] - 1].Out.CleansedVolumeMM3 += voxelVolume;
    }
  }
  for (auto & body : bodies)
  {
    if (body.Out.VolumeMM3 >= p.MinimumVolume)
    {
      result.Bodies.push_back(body.Out);
    }
  }
  std::stable_sort(result.Bodies.begin(), result.Bodies.end(), [](const CleansedBody & x, const CleansedBody & y) {
    return x.Voxels > y.Voxels;
  });
  result.CleansedVolumeMM3 = static_cast<double>(result.CleansedVoxels) * voxelVolume;
  if (result.CleansedVoxels == 0)
  {
    result.Seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report(1.0);
    return result;
  }

  Box blurBox;
  for (unsigned int d = 0; d < 3; ++d)
  {
    const long m = static_cast<long>(std::ceil(4.0 * result.BlurSigma / sp[d])) + 1;
    blurBox.Begin[d] = std::max(0L, box.Begin[d] + rlo[d] - m);
    blurBox.Size[d] = std::min(N[d] - 1, box.Begin[d] + rhi[d] + m) - blurBox.Begin[d] + 1;
  }
  auto fraction = ZeroImageOn(image, blurBox);
  auto removed = ZeroImageOn(image, blurBox);
  {
    float *    fb = fraction->GetBufferPointer();
    float *    rb = removed->GetBufferPointer();
    const long Q[3] = { blurBox.Size[0], blurBox.Size[1], blurBox.Size[2] };
    for (long k = 0; k < Q[2]; ++k)
      for (long j = 0; j < Q[1]; ++j)
        for (long i = 0; i < Q[0]; ++i)
        {
          const long bi = i + blurBox.Begin[0] - box.Begin[0], bj = j + blurBox.Begin[1] - box.Begin[1],
                     bk = k + blurBox.Begin[2] - box.Begin[2];
          if (bi < 0 || bj < 0 || bk < 0 || bi >= B[0] || bj >= B[1] || bk >= B[2])
          {
            continue;
          }
          const size_t o = static_cast<size_t>((bk * B[1] + bj) * B[0] + bi);
          if (flags[o] & Region)
          {
            const size_t q = static_cast<size_t>((k * Q[1] + j) * Q[0] + i);
            fb[q] = 1.0f;
            rb[q] = static_cast<float>(levelAt(o, label[o]) - a);
          }
        }
  }
  fraction = Smoothed(fraction, result.BlurSigma, result.SliceBlurSigma);
  removed = Smoothed(removed, result.BlurSigma, result.SliceBlurSigma);
  report(0.8);

  auto cleansed = ImageType::New();
  cleansed->CopyInformation(image);
  cleansed->SetRegions(region);
  cleansed->Allocate();
  std::copy(in, in + region.GetNumberOfPixels(), cleansed->GetBufferPointer());
  auto lumenOut = LumenMaskImageType::New();
  lumenOut->CopyInformation(mask);
  lumenOut->SetRegions(region);
  lumenOut->Allocate();
  std::copy(lumen, lumen + region.GetNumberOfPixels(), lumenOut->GetBufferPointer());
  {
    float *         out = cleansed->GetBufferPointer();
    unsigned char * lout = lumenOut->GetBufferPointer();
    const float *   fb = fraction->GetBufferPointer();
    const float *   rb = removed->GetBufferPointer();
    const long      Q[3] = { blurBox.Size[0], blurBox.Size[1], blurBox.Size[2] };
    const double    ceilingTissue = t + 150.0;
    const float     lumenAir = static_cast<float>(p.LumenAirThreshold);
    auto            threader = MultiThreaderBase::New();
    threader->ParallelizeArray(
      0,
      Q[2],
      [&](SizeValueType kk) {
        const long k = static_cast<long>(kk);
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
            const size_t o = full(i + blurBox.Begin[0], j + blurBox.Begin[1], k + blurBox.Begin[2]);
            // the local tagging level (above the air's)
            const double c = std::max(a + 1.0, a + static_cast<double>(rb[q]) / std::max(blurred, 1e-4));
            // The contrast fraction from the voxel's own value (not the lightly smoothed one, which is spread wider
            // than the contrast itself: it would take tissue away under a tissue-contrast boundary and leave a line
            // along a sharp level), by the two materials it mixes: air and contrast on the air-contrast transition,
            // tissue and contrast elsewhere (never more than twice the blurred region's, so that bright tissue away
            // from the contrast is left alone).
            double     fc = blurred;
            const long bi = i + blurBox.Begin[0] - box.Begin[0], bj = j + blurBox.Begin[1] - box.Begin[1],
                       bk = k + blurBox.Begin[2] - box.Begin[2];
            if (bi >= 0 && bj >= 0 && bk >= 0 && bi < B[0] && bj < B[1] && bk < B[2])
            {
              const size_t b = static_cast<size_t>((bk * B[1] + bj) * B[0] + bi);
              const double value = static_cast<double>(in[o]);
              fc = (flags[b] & Band) ? (value - a) / (c - a) : std::min((value - t) / (c - t), 2.0 * blurred);
              if (nearBand[b] && !(flags[b] & Band))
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
      },
      nullptr);

    // Residue: a small piece above the wall's iso-value left inside the cleansed zone, touching neither the tissue
    // the cleansing did not change nor the zone's edge (a few voxels where a noisy, unevenly blurred level met the
    // wall or a fold), is the contrast's, not the patient's: it becomes air.  Each piece above the iso-value is
    // followed whole (face neighbours within the zone's box); a large one (the wall) is never residue.
    const long                Qs[3] = { 1, Q[0], Q[0] * Q[1] };
    std::vector<std::uint8_t> seen(static_cast<size_t>(Q[0] * Q[1] * Q[2]), 0);
    std::vector<size_t>       piece, stack;
    const float               iso = static_cast<float>(p.ResidueHU);
    auto                      at = [&](size_t q, long c[3]) {
      c[0] = static_cast<long>(q % static_cast<size_t>(Q[0]));
      c[1] = static_cast<long>((q / static_cast<size_t>(Q[0])) % static_cast<size_t>(Q[1]));
      c[2] = static_cast<long>(q / static_cast<size_t>(Q[0] * Q[1]));
      return full(c[0] + blurBox.Begin[0], c[1] + blurBox.Begin[1], c[2] + blurBox.Begin[2]);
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
        if (piece.size() <= p.MaximumResidueVoxels)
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
      if (residue && piece.size() <= p.MaximumResidueVoxels)
      {
        for (const size_t q : piece)
        {
          long         c3[3];
          const size_t o = at(q, c3);
          out[o] = static_cast<float>(a);
          lout[o] = 1;
        }
        result.ResidueVoxels += piece.size();
      }
    }
  }
  flags = {};
  label = {};
  localLevel = {};
  nearBand = {};
  result.Image = cleansed;
  result.Lumen = lumenOut;
  result.Seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report(1.0);
  return result;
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
      << result.CleansedVolumeMM3 / 1000.0 << " mL (" << result.ResidueVoxels << " voxels of residue); blur "
      << std::setprecision(2) << result.BlurSigma << " mm in the slice plane, " << result.SliceBlurSigma
      << " mm across the slices (measured " << result.MeasuredBlurSigma << ", " << result.MeasuredSliceBlurSigma
      << " mm), lumen air " << std::setprecision(0) << result.LumenAirHU << " HU, its noise " << result.LumenAirNoiseHU
      << " HU\n";
  return out.str();
}

} // end namespace LinesOfCurvature
} // end namespace itk
