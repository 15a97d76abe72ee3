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
#include "itkColonLumenSegmentation.h"
#include "itkEnumNameTable.h"

#include "itkBinaryDilateImageFilter.h"
#include "itkContinuousIndex.h"
#include "itkBinaryThresholdImageFilter.h"
#include "itkFlatStructuringElement.h"
#include "itkConnectedComponentImageFilter.h"
#include "itkRelabelComponentImageFilter.h"
#include "itkSignedMaurerDistanceMapImageFilter.h"
#include "itkMacro.h"
#include "itkMemoryBudget.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

namespace itk {
namespace LinesOfCurvature {
inline namespace Lumen {

const char *
LumenComponentDecisionName(LumenComponentDecision decision)
{
  using D = LumenComponentDecision;
  static constexpr NamedEnumerator<D> names[] = { { D::Kept, "kept" },
                                                  { D::OutsideAir, "outside-air" },
                                                  { D::TooSmall, "too-small" },
                                                  { D::TooThick, "too-thick" },
                                                  { D::TooThin, "too-thin" } };
  return NameInTable(names, decision);
}

namespace {
using CTImage = Image<float, 3>;
using LabelImage = Image<unsigned int, 3>;
using CellImage = Image<unsigned char, 3>;
using Size3 = std::array<std::size_t, 3>;

/** Connected components (face connectivity) of a byte mask, largest first: label 1 is the largest; the sizes in
 * voxels are returned in `sizes` (index label - 1). */
LabelImage::Pointer
ComponentsBySize(const LumenMaskImageType * mask, std::vector<unsigned long> & sizes)
{
  using ComponentType = ConnectedComponentImageFilter<LumenMaskImageType, LabelImage>;
  using RelabelType = RelabelComponentImageFilter<LabelImage, LabelImage>;
  auto components = ComponentType::New();
  components->SetInput(mask);
  components->SetFullyConnected(false);
  auto relabel = RelabelType::New();
  relabel->SetInput(components->GetOutput());
  relabel->SetSortByObjectSize(true);
  relabel->InPlaceOn();
  relabel->Update();
  sizes.assign(relabel->GetSizeOfObjectsInPixels().begin(), relabel->GetSizeOfObjectsInPixels().end());
  LabelImage::Pointer labels = relabel->GetOutput();
  labels->DisconnectPipeline();
  return labels;
}

/** ComponentsBySize of the voxels of `image` in [lower, upper]. */
LabelImage::Pointer
LabelRange(const CTImage * image, float lower, float upper, std::vector<unsigned long> & sizes)
{
  using ThresholdType = BinaryThresholdImageFilter<CTImage, LumenMaskImageType>;
  auto threshold = ThresholdType::New();
  threshold->SetInput(image);
  threshold->SetLowerThreshold(lower);
  threshold->SetUpperThreshold(upper);
  threshold->SetInsideValue(1);
  threshold->SetOutsideValue(0);
  threshold->Update();
  return ComponentsBySize(threshold->GetOutput(), sizes);
}

/** Dilates a byte mask (on the grid of `reference`) in place by a box of per-axis radii (voxels), with
 * ITK's BinaryDilateImageFilter. */
void
DilateBox(std::vector<unsigned char> & mask, const CTImage * reference, const std::array<long, 3> & radius)
{
  using KernelType = FlatStructuringElement<3>;
  using DilateType = BinaryDilateImageFilter<LumenMaskImageType, LumenMaskImageType, KernelType>;
  auto image = LumenMaskImageType::New();
  image->CopyInformation(reference);
  image->SetRegions(reference->GetBufferedRegion());
  image->GetPixelContainer()->SetImportPointer(mask.data(), mask.size(), false);
  KernelType::RadiusType r;
  for (unsigned int a = 0; a < 3; ++a)
  {
    r[a] = static_cast<SizeValueType>(std::max(0L, radius[a]));
  }
  auto dilate = DilateType::New();
  dilate->SetInput(image);
  dilate->SetKernel(KernelType::Box(r));
  dilate->SetForegroundValue(1);
  dilate->SetBackgroundValue(0);
  dilate->Update();
  const unsigned char * out = dilate->GetOutput()->GetBufferPointer();
  std::copy(out, out + mask.size(), mask.begin());
}

/** Per-axis radii in voxels covering `distance` mm. */
std::array<long, 3>
RadiiFor(double distance, const CTImage::SpacingType & spacing)
{
  std::array<long, 3> r{};
  for (unsigned int a = 0; a < 3; ++a)
  {
    r[a] = static_cast<long>(std::ceil(distance / spacing[a] - 1e-9));
  }
  return r;
}

/** A coarse grid over the image: cells of Factor[a] voxels along image axis a (about the cell size in mm;
 * the last cell along an axis may hold fewer). */
struct CoarseGrid
{
  Size3                 Factor{};
  Size3                 Cells{};
  std::array<double, 3> Spacing{}; ///< mm
  std::size_t           NumberOfCells{ 0 };
  /** Per axis, the offset (in cells) contributed by each voxel index: the cell of voxel (i, j, k) is
   * Of[0][i] + Of[1][j] + Of[2][k]. */
  std::array<std::vector<std::size_t>, 3> Of;

  /** Voxels of the image in cell index `c` along axis `a`. */
  std::size_t
  VoxelsAlong(unsigned int a, std::size_t c, const Size3 & size) const
  {
    return std::min(Factor[a], size[a] - c * Factor[a]);
  }
};

CoarseGrid
MakeCoarseGrid(const Size3 & size, const CTImage::SpacingType & spacing, double cellSize)
{
  CoarseGrid  g;
  std::size_t stride = 1;
  for (unsigned int a = 0; a < 3; ++a)
  {
    g.Factor[a] = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(cellSize / spacing[a])));
    g.Cells[a] = (size[a] + g.Factor[a] - 1) / g.Factor[a];
    g.Spacing[a] = spacing[a] * static_cast<double>(g.Factor[a]);
    g.Of[a].resize(size[a]);
    for (std::size_t i = 0; i < size[a]; ++i)
    {
      g.Of[a][i] = (i / g.Factor[a]) * stride;
    }
    stride *= g.Cells[a];
  }
  g.NumberOfCells = stride;
  return g;
}

/** Largest inscribed radius (mm) of each label in `candidates` (others get 0), measured on the coarse grid:
 * a coarse cell belongs to a candidate label when at least half of its voxels carry that label (and no
 * voxel another candidate label), so the coarse object's boundary lies where the fine one does.  The
 * exact (Maurer) distance of a cell to the nearest cell outside the object, whose centre lies about half
 * a cell beyond the boundary, minus half a cell, estimates the radius of the largest ball centred there. */
std::vector<double>
InscribedRadii(const LabelImage * labels, const std::vector<bool> & candidates, const CoarseGrid & g)
{
  const Size3                size{ { labels->GetBufferedRegion().GetSize(0),
                                     labels->GetBufferedRegion().GetSize(1),
                                     labels->GetBufferedRegion().GetSize(2) } };
  const std::size_t          numberOfCells = g.NumberOfCells;
  std::vector<unsigned int>  cellLabel(numberOfCells, 0);
  std::vector<unsigned int>  count(numberOfCells, 0), total(numberOfCells, 0);
  std::vector<unsigned char> mixed(numberOfCells, 0);
  const unsigned int *       buffer = labels->GetBufferPointer();
  std::size_t                offset = 0;
  for (std::size_t k = 0; k < size[2]; ++k)
  {
    for (std::size_t j = 0; j < size[1]; ++j)
    {
      const std::size_t rowCell = g.Of[2][k] + g.Of[1][j];
      for (std::size_t i = 0; i < size[0]; ++i, ++offset)
      {
        const std::size_t  cell = rowCell + g.Of[0][i];
        const unsigned int l = buffer[offset];
        ++total[cell];
        if (l == 0 || l > candidates.size() || !candidates[l - 1])
        {
          continue;
        }
        if (cellLabel[cell] == 0)
        {
          cellLabel[cell] = l;
        }
        if (cellLabel[cell] == l)
        {
          ++count[cell];
        }
        else
        {
          mixed[cell] = 1;
        }
      }
    }
  }
  using DistanceImage = Image<float, 3>;
  auto                   solid = CellImage::New();
  CellImage::RegionType  region;
  CellImage::SpacingType coarseSpacing;
  for (unsigned int a = 0; a < 3; ++a)
  {
    region.SetSize(a, g.Cells[a]);
    coarseSpacing[a] = g.Spacing[a];
  }
  solid->SetRegions(region);
  solid->SetSpacing(coarseSpacing);
  solid->Allocate();
  unsigned char * s = solid->GetBufferPointer();
  bool            any = false;
  for (std::size_t c = 0; c < numberOfCells; ++c)
  {
    // Inverted: the candidate cells are the background, so that their (positive, outside) Maurer distance
    // is the exact distance to the nearest other cell.
    const bool inside = !mixed[c] && cellLabel[c] > 0 && 2 * count[c] >= total[c];
    s[c] = inside ? 0 : 1;
    any |= inside;
  }
  std::vector<double> radius(candidates.size(), 0.0);
  if (!any)
  {
    return radius;
  }
  using DistanceType = SignedMaurerDistanceMapImageFilter<CellImage, DistanceImage>;
  auto distance = DistanceType::New();
  distance->SetInput(solid);
  distance->SetBackgroundValue(0);
  distance->SetInsideIsPositive(false);
  distance->SetSquaredDistance(false);
  distance->SetUseImageSpacing(true);
  distance->Update();
  const float * d = distance->GetOutput()->GetBufferPointer();
  const double  halfCell = 0.5 * std::min({ coarseSpacing[0], coarseSpacing[1], coarseSpacing[2] });
  for (std::size_t c = 0; c < numberOfCells; ++c)
  {
    if (s[c] == 0)
    {
      double & r = radius[cellLabel[c] - 1];
      r = std::max(r, static_cast<double>(d[c]) - halfCell);
    }
  }
  return radius;
}

/** The image axis closest to the patient's long axis (LPS z): the transverse planes lie across it. */
unsigned int
LongAxis(const CTImage * image)
{
  const auto & direction = image->GetDirection();
  unsigned int best = 2;
  for (unsigned int a = 0; a < 3; ++a)
  {
    if (std::abs(direction(2, a)) > std::abs(direction(2, best)) + 1e-9)
    {
      best = a;
    }
  }
  return best;
}

/** Cell classes of the body outline (bits, so that a component's classes can be or-ed). */
constexpr unsigned char OutsideBody = 1; ///< outside the body's filled, closed outline
constexpr unsigned char DeepInside = 2;  ///< inside it, at least CutDepth from the outside

/** A binary dilation (or erosion) of the cells within each plane across `axis` by a disc of `radius` mm:
 * the cells whose centres lie within it (physical, so anisotropic cells get an elliptic disc of cells).
 * Beyond the image nothing is added (dilation) and nothing is removed (erosion): the image's border is not an
 * edge of the object.  The disc holds a few dozen cells on the coarse grid, so each cell is tested
 * directly. */
std::vector<unsigned char>
PlanarMorphology(const std::vector<unsigned char> & in,
                 const CoarseGrid &                 g,
                 unsigned int                       axis,
                 double                             radius,
                 bool                               dilate)
{
  const unsigned int u = axis == 0 ? 1 : 0, w = axis == 2 ? 1 : 2;
  const std::size_t  stride[3] = { 1, g.Cells[0], g.Cells[0] * g.Cells[1] };
  struct Offset
  {
    long           Du, Dw;
    std::ptrdiff_t Step;
  };
  std::vector<Offset> disc;
  const long          ru = static_cast<long>(std::floor(radius / g.Spacing[u] + 1e-9));
  const long          rw = static_cast<long>(std::floor(radius / g.Spacing[w] + 1e-9));
  for (long dw = -rw; dw <= rw; ++dw)
  {
    for (long du = -ru; du <= ru; ++du)
    {
      const double d2 = std::pow(du * g.Spacing[u], 2) + std::pow(dw * g.Spacing[w], 2);
      if ((du != 0 || dw != 0) && d2 <= radius * radius + 1e-9)
      {
        disc.push_back(
          { du,
            dw,
            static_cast<std::ptrdiff_t>(du * static_cast<long>(stride[u]) + dw * static_cast<long>(stride[w])) });
      }
    }
  }
  const unsigned char        keep = dilate ? 1 : 0; // dilation keeps the 1s, erosion the 0s
  std::vector<unsigned char> out(in.size());
  const long                 nu = static_cast<long>(g.Cells[u]), nw = static_cast<long>(g.Cells[w]);
  for (std::size_t t = 0; t < g.Cells[axis]; ++t)
  {
    for (long cw = 0; cw < nw; ++cw)
    {
      for (long cu = 0; cu < nu; ++cu)
      {
        const std::size_t c =
          t * stride[axis] + static_cast<std::size_t>(cu) * stride[u] + static_cast<std::size_t>(cw) * stride[w];
        bool hit = in[c] == keep;
        for (std::size_t n = 0; !hit && n < disc.size(); ++n)
        {
          const long ou = cu + disc[n].Du, ow = cw + disc[n].Dw;
          hit = ou >= 0 && ow >= 0 && ou < nu && ow < nw &&
                in[static_cast<std::size_t>(static_cast<std::ptrdiff_t>(c) + disc[n].Step)] == keep;
        }
        out[c] = hit ? keep : static_cast<unsigned char>(1 - keep);
      }
    }
  }
  return out;
}

/** The body's outline on the coarse grid: per cell 0 (inside, near the outline), OutsideBody or DeepInside.
 * Tissue cells (at least half their voxels at or above the body threshold) are closed by a disc of the gap
 * radius in each plane across `axis`.  Outside are the cells of the plane's border that are not tissue (before
 * the closing: air that meets the border, even in a closed gap), and every cell reached from them through cells
 * that are not closed tissue (4-connected); the others are the body, deep where no outside cell lies within the
 * cut depth. */
std::vector<unsigned char>
BodyCells(const CTImage * image, const CoarseGrid & g, unsigned int axis, const LumenSegmentationParameters & p)
{
  const auto                 region = image->GetBufferedRegion();
  const Size3                size{ { region.GetSize(0), region.GetSize(1), region.GetSize(2) } };
  const std::size_t          n = g.NumberOfCells;
  std::vector<unsigned char> tissue(n, 0);
  {
    std::vector<unsigned int> count(n, 0);
    const float *             v = image->GetBufferPointer();
    const float               threshold = static_cast<float>(p.BodyThreshold);
    std::size_t               offset = 0;
    for (std::size_t k = 0; k < size[2]; ++k)
    {
      for (std::size_t j = 0; j < size[1]; ++j)
      {
        unsigned int * row = count.data() + g.Of[2][k] + g.Of[1][j];
        for (std::size_t i = 0; i < size[0]; ++i, ++offset)
        {
          row[g.Of[0][i]] += v[offset] >= threshold ? 1u : 0u;
        }
      }
    }
    std::size_t c = 0;
    for (std::size_t c2 = 0; c2 < g.Cells[2]; ++c2)
    {
      for (std::size_t c1 = 0; c1 < g.Cells[1]; ++c1)
      {
        const std::size_t plane = g.VoxelsAlong(2, c2, size) * g.VoxelsAlong(1, c1, size);
        for (std::size_t c0 = 0; c0 < g.Cells[0]; ++c0, ++c)
        {
          tissue[c] = 2 * static_cast<std::size_t>(count[c]) >= plane * g.VoxelsAlong(0, c0, size) ? 1 : 0;
        }
      }
    }
  }
  const std::vector<unsigned char> shut =
    p.BodyGapRadius > 0.0
      ? PlanarMorphology(PlanarMorphology(tissue, g, axis, p.BodyGapRadius, true), g, axis, p.BodyGapRadius, false)
      : tissue;

  // Fill: in each plane, what the plane's border reaches through cells that are not closed tissue.
  std::vector<unsigned char> cls(n, 0);
  const std::size_t          stride[3] = { 1, g.Cells[0], g.Cells[0] * g.Cells[1] };
  const unsigned int         u = axis == 0 ? 1 : 0, w = axis == 2 ? 1 : 2;
  std::vector<std::size_t>   stack;
  for (std::size_t t = 0; t < g.Cells[axis]; ++t)
  {
    const std::size_t base = t * stride[axis];
    const auto        visit = [&](std::size_t cu, std::size_t cw, bool border) {
      const std::size_t c = base + cu * stride[u] + cw * stride[w];
      if (!cls[c] && (!shut[c] || (border && !tissue[c])))
      {
        cls[c] = OutsideBody;
        stack.push_back(c);
      }
    };
    for (std::size_t cu = 0; cu < g.Cells[u]; ++cu)
    {
      visit(cu, 0, true);
      visit(cu, g.Cells[w] - 1, true);
    }
    for (std::size_t cw = 0; cw < g.Cells[w]; ++cw)
    {
      visit(0, cw, true);
      visit(g.Cells[u] - 1, cw, true);
    }
    while (!stack.empty())
    {
      const std::size_t c = stack.back();
      stack.pop_back();
      const std::size_t cu = (c / stride[u]) % g.Cells[u], cw = (c / stride[w]) % g.Cells[w];
      if (cu > 0)
      {
        visit(cu - 1, cw, false);
      }
      if (cu + 1 < g.Cells[u])
      {
        visit(cu + 1, cw, false);
      }
      if (cw > 0)
      {
        visit(cu, cw - 1, false);
      }
      if (cw + 1 < g.Cells[w])
      {
        visit(cu, cw + 1, false);
      }
    }
  }
  // Deep inside: the body (every cell not outside) eroded by the cut depth.
  std::vector<unsigned char> body(n);
  for (std::size_t c = 0; c < n; ++c)
  {
    body[c] = cls[c] == OutsideBody ? 0 : 1;
  }
  const std::vector<unsigned char> deep = PlanarMorphology(body, g, axis, p.CutDepth, false);
  for (std::size_t c = 0; c < n; ++c)
  {
    if (deep[c])
    {
      cls[c] = DeepInside;
    }
  }
  return cls;
}

/** Offset in the image buffer of voxel (i, j, k). */
inline std::size_t
OffsetOf(const Size3 & size, std::size_t i, std::size_t j, std::size_t k)
{
  return (k * size[1] + j) * size[0] + i;
}

/** The cuts between the voxels labelled `part` and those labelled `rest` (face neighbours), within the box
 * [lo, hi] that holds the part: the part's voxels on the cut, grouped by 26-connectivity, each group with
 * its centroid (physical mm) and the area of its faces on the cut. */
std::vector<LumenCut>
CutsBetween(const LabelImage *          labels,
            unsigned int                part,
            unsigned int                rest,
            const std::array<long, 3> & lo,
            const std::array<long, 3> & hi)
{
  const auto               region = labels->GetBufferedRegion();
  const Size3              size{ { region.GetSize(0), region.GetSize(1), region.GetSize(2) } };
  const auto               spacing = labels->GetSpacing();
  const double             faceArea[3] = { spacing[1] * spacing[2], spacing[0] * spacing[2], spacing[0] * spacing[1] };
  const unsigned int *     l = labels->GetBufferPointer();
  std::vector<std::size_t> onCut; // offsets, ascending
  std::vector<double>      area;
  for (long k = lo[2]; k <= hi[2]; ++k)
  {
    for (long j = lo[1]; j <= hi[1]; ++j)
    {
      for (long i = lo[0]; i <= hi[0]; ++i)
      {
        const std::size_t o = OffsetOf(size, i, j, k);
        if (l[o] != part)
        {
          continue;
        }
        const long index[3] = { i, j, k };
        const long step[3] = { 1, static_cast<long>(size[0]), static_cast<long>(size[0] * size[1]) };
        double     faces = 0.0;
        for (unsigned int a = 0; a < 3; ++a)
        {
          if (index[a] > 0 && l[o - step[a]] == rest)
          {
            faces += faceArea[a];
          }
          if (index[a] + 1 < static_cast<long>(size[a]) && l[o + step[a]] == rest)
          {
            faces += faceArea[a];
          }
        }
        if (faces > 0.0)
        {
          onCut.push_back(o);
          area.push_back(faces);
        }
      }
    }
  }
  // Group the cut's voxels (union-find over 26-neighbours, found by binary search in the sorted offsets).
  std::vector<std::size_t> parent(onCut.size());
  for (std::size_t n = 0; n < onCut.size(); ++n)
  {
    parent[n] = n;
  }
  const auto root = [&](std::size_t n) {
    while (parent[n] != n)
    {
      parent[n] = parent[parent[n]];
      n = parent[n];
    }
    return n;
  };
  for (std::size_t n = 0; n < onCut.size(); ++n)
  {
    const std::size_t o = onCut[n];
    const long        i = static_cast<long>(o % size[0]), j = static_cast<long>((o / size[0]) % size[1]),
               k = static_cast<long>(o / (size[0] * size[1]));
    for (long dk = -1; dk <= 1; ++dk)
    {
      for (long dj = -1; dj <= 1; ++dj)
      {
        for (long di = -1; di <= 1; ++di)
        {
          const long ni = i + di, nj = j + dj, nk = k + dk;
          if ((di == 0 && dj == 0 && dk == 0) || ni < 0 || nj < 0 || nk < 0 || ni >= static_cast<long>(size[0]) ||
              nj >= static_cast<long>(size[1]) || nk >= static_cast<long>(size[2]))
          {
            continue;
          }
          const std::size_t no = OffsetOf(size, ni, nj, nk);
          if (no <= o)
          {
            continue;
          }
          const auto it = std::lower_bound(onCut.begin(), onCut.end(), no);
          if (it != onCut.end() && *it == no)
          {
            const std::size_t a = root(n), b = root(static_cast<std::size_t>(it - onCut.begin()));
            parent[std::max(a, b)] = std::min(a, b);
          }
        }
      }
    }
  }
  std::vector<LumenCut>              cuts;
  std::vector<std::array<double, 4>> sums; // index sums and count, per group
  std::vector<std::size_t>           groupOf(onCut.size());
  for (std::size_t n = 0; n < onCut.size(); ++n)
  {
    const std::size_t r = root(n);
    if (r == n)
    {
      groupOf[n] = cuts.size();
      cuts.emplace_back();
      sums.push_back({ { 0.0, 0.0, 0.0, 0.0 } });
    }
    else
    {
      groupOf[n] = groupOf[r];
    }
    const std::size_t o = onCut[n];
    auto &            sum = sums[groupOf[n]];
    sum[0] += static_cast<double>(o % size[0]);
    sum[1] += static_cast<double>((o / size[0]) % size[1]);
    sum[2] += static_cast<double>(o / (size[0] * size[1]));
    sum[3] += 1.0;
    cuts[groupOf[n]].AreaMM2 += area[n];
  }
  for (std::size_t c = 0; c < cuts.size(); ++c)
  {
    ContinuousIndex<double, 3> index;
    for (unsigned int a = 0; a < 3; ++a)
    {
      index[a] = sums[c][a] / sums[c][3];
    }
    LabelImage::PointType point;
    labels->TransformContinuousIndexToPhysicalPoint(index, point);
    for (unsigned int a = 0; a < 3; ++a)
    {
      cuts[c].Centre[a] = point[a];
    }
  }
  std::stable_sort(
    cuts.begin(), cuts.end(), [](const LumenCut & a, const LumenCut & b) { return a.AreaMM2 > b.AreaMM2; });
  return cuts;
}
void
ValidateLumenParameters(const LumenSegmentationParameters & p)
{
  if (!std::isfinite(p.AirThreshold) || !(p.MinimumComponentVolume >= 0.0) ||
      !std::isfinite(p.MinimumComponentVolume) || !(p.CoarseCellSize > 0.0) || !std::isfinite(p.CoarseCellSize) ||
      !std::isfinite(p.MaximumLumenRadius))
  {
    itkGenericExceptionMacro(<< "SegmentColonLumen: invalid parameters (air threshold " << p.AirThreshold
                             << " HU, minimum volume " << p.MinimumComponentVolume << " mm3, cell " << p.CoarseCellSize
                             << " mm)");
  }
  if (!(p.BodyThreshold > p.AirThreshold) || !(p.BodyThreshold < 0.0) || !(p.BodyGapRadius >= 0.0) ||
      !(p.BodyGapRadius <= 30.0) || !(p.CutDepth >= 1.0) || !(p.CutDepth <= 30.0) || !(p.MinimumCutRadius >= 0.0) ||
      !std::isfinite(p.MinimumCutRadius))
  {
    itkGenericExceptionMacro(<< "SegmentColonLumen: invalid body parameters (body threshold " << p.BodyThreshold
                             << " HU, above the air threshold and below 0; gap radius " << p.BodyGapRadius
                             << " mm, 0..30; cut depth " << p.CutDepth << " mm, 1..30; minimum cut radius "
                             << p.MinimumCutRadius << " mm, >= 0)");
  }
  if (p.IncludeTaggedFluid && (!(p.FluidContactDistance > 0.0) || !std::isfinite(p.TaggedFluidThreshold) ||
                               !(p.TaggedFluidThreshold > p.AirThreshold)))
  {
    itkGenericExceptionMacro(<< "SegmentColonLumen: tagged fluid needs a threshold above the air threshold and a "
                                "positive contact distance");
  }
}

/** What each air component reaches of the body's outline (BodyCells): the classes it touches, its voxels deep
 * inside and their bounding box, and whether it touches a slice-border face of the image. */
struct ComponentReach
{
  std::vector<unsigned char>       Reach;
  std::vector<unsigned long>       DeepVoxels;
  std::vector<std::array<long, 6>> DeepBox; // lo i, j, k, hi i, j, k
  std::vector<bool>                AcrossFace;
};

ComponentReach
MeasureComponentReach(const unsigned int *                label,
                      std::size_t                         components,
                      const std::vector<unsigned char> &  body,
                      const CoarseGrid &                  grid,
                      const Size3 &                       size,
                      unsigned int                        axis,
                      const LumenSegmentationParameters & p)
{
  ComponentReach r;
  r.Reach.assign(components, 0);
  r.DeepVoxels.assign(components, 0);
  r.DeepBox.assign(components,
                   { { std::numeric_limits<long>::max(),
                       std::numeric_limits<long>::max(),
                       std::numeric_limits<long>::max(),
                       -1,
                       -1,
                       -1 } });
  r.AcrossFace.assign(components, false);
  std::size_t offset = 0;
  for (std::size_t k = 0; k < size[2]; ++k)
  {
    for (std::size_t j = 0; j < size[1]; ++j)
    {
      const unsigned char * row = body.data() + grid.Of[2][k] + grid.Of[1][j];
      const std::size_t     index[3] = { 0, j, k };
      bool                  face = false;
      if (p.RemoveSliceBorderComponents && axis != 0)
      {
        face = index[axis] == 0 || index[axis] + 1 == size[axis];
      }
      for (std::size_t i = 0; i < size[0]; ++i, ++offset)
      {
        const unsigned int l = label[offset];
        if (l == 0)
        {
          continue;
        }
        const unsigned char cls = row[grid.Of[0][i]];
        r.Reach[l - 1] |= cls;
        if (cls == DeepInside)
        {
          ++r.DeepVoxels[l - 1];
          auto & box = r.DeepBox[l - 1];
          box[0] = std::min(box[0], static_cast<long>(i));
          box[1] = std::min(box[1], static_cast<long>(j));
          box[2] = std::min(box[2], static_cast<long>(k));
          box[3] = std::max(box[3], static_cast<long>(i));
          box[4] = std::max(box[4], static_cast<long>(j));
          box[5] = std::max(box[5], static_cast<long>(k));
        }
        if (face || (p.RemoveSliceBorderComponents && axis == 0 && (i == 0 || i + 1 == size[0])))
        {
          r.AcrossFace[l - 1] = true;
        }
      }
    }
  }
  return r;
}

/** A part cut from air that reaches outside the body: its label, the component it was cut from, its box. */
struct CutPart
{
  unsigned int        Label;
  unsigned int        From;
  std::array<long, 3> Lo, Hi;
};

/** Cuts component c (outside air that also lies deep inside the body): its deep air, in face-connected parts (on
 * its bounding box), each relabelled as a component of its own and judged by size; the rest keeps the component's
 * label (outside air). */
void
CutDeepAir(std::size_t                         c,
           const std::array<long, 6> &         box,
           unsigned int *                      label,
           const std::vector<unsigned char> &  body,
           const CoarseGrid &                  grid,
           const Size3 &                       size,
           double                              voxelVolume,
           const LumenSegmentationParameters & p,
           LumenSegmentationResult &           result,
           std::vector<bool> &                 candidates,
           std::vector<CutPart> &              parts)
{
  const std::array<long, 3>      lo{ { box[0], box[1], box[2] } }, hi{ { box[3], box[4], box[5] } };
  LumenMaskImageType::RegionType roi;
  for (unsigned int a = 0; a < 3; ++a)
  {
    roi.SetIndex(a, lo[a]);
    roi.SetSize(a, static_cast<SizeValueType>(hi[a] - lo[a] + 1));
  }
  // The part mask and its labels (relabelled in place).
  CheckMemoryBudget(static_cast<double>(roi.GetNumberOfPixels()) * (1.0 + 4.0),
                    "lumen segmentation (cutting air that reaches outside the body)");
  auto deep = LumenMaskImageType::New();
  deep->SetRegions(roi);
  deep->Allocate();
  unsigned char *    m = deep->GetBufferPointer();
  const unsigned int l = static_cast<unsigned int>(c + 1);
  std::size_t        n = 0;
  for (long k = lo[2]; k <= hi[2]; ++k)
  {
    for (long j = lo[1]; j <= hi[1]; ++j)
    {
      const std::size_t row = OffsetOf(size, 0, j, k);
      for (long i = lo[0]; i <= hi[0]; ++i, ++n)
      {
        m[n] = label[row + i] == l && body[grid.Of[0][i] + grid.Of[1][j] + grid.Of[2][k]] == DeepInside ? 1 : 0;
      }
    }
  }
  std::vector<unsigned long> partSizes;
  const LabelImage::Pointer  partLabels = ComponentsBySize(deep, partSizes);
  const unsigned int *       q = partLabels->GetBufferPointer();
  const auto                 first = static_cast<unsigned int>(result.Components.size());
  n = 0;
  for (long k = lo[2]; k <= hi[2]; ++k)
  {
    for (long j = lo[1]; j <= hi[1]; ++j)
    {
      const std::size_t row = OffsetOf(size, 0, j, k);
      for (long i = lo[0]; i <= hi[0]; ++i, ++n)
      {
        if (q[n] > 0)
        {
          label[row + i] = first + q[n];
        }
      }
    }
  }
  for (std::size_t s = 0; s < partSizes.size(); ++s)
  {
    LumenComponent part;
    part.Voxels = partSizes[s];
    part.VolumeMM3 = static_cast<double>(partSizes[s]) * voxelVolume;
    part.CutFrom = l;
    const bool big = part.VolumeMM3 >= p.MinimumComponentVolume;
    part.Decision = big ? LumenComponentDecision::Kept : LumenComponentDecision::TooSmall;
    result.Components.push_back(part);
    candidates.push_back(big);
    parts.push_back({ first + static_cast<unsigned int>(s) + 1, l, lo, hi });
  }
}

/** 5b: the thickness of what is left: lungs and stomach are too thick; parts cut from outside air too thin.  The
 * first `airComponents` components are the air's own, the rest parts cut from them. */
void
JudgeThickness(const LabelImage *                  labels,
               std::size_t                         airComponents,
               const CoarseGrid &                  grid,
               const LumenSegmentationParameters & p,
               LumenSegmentationResult &           result,
               std::vector<bool> &                 candidates)
{
  bool thinTest = false;
  for (std::size_t c = airComponents; c < result.Components.size(); ++c)
  {
    thinTest |= candidates[c] && p.MinimumCutRadius > 0.0;
  }
  if (!(p.MaximumLumenRadius > 0.0 || thinTest))
  {
    return;
  }
  const std::vector<double> radius = InscribedRadii(labels, candidates, grid);
  for (std::size_t c = 0; c < result.Components.size(); ++c)
  {
    LumenComponent & comp = result.Components[c];
    if (!candidates[c] || (comp.CutFrom == 0 && !(p.MaximumLumenRadius > 0.0)))
    {
      continue;
    }
    comp.InscribedRadiusMM = radius[c];
    if (p.MaximumLumenRadius > 0.0 && radius[c] > p.MaximumLumenRadius)
    {
      comp.Decision = LumenComponentDecision::TooThick;
      candidates[c] = false;
    }
    else if (comp.CutFrom > 0 && radius[c] < p.MinimumCutRadius)
    {
      comp.Decision = LumenComponentDecision::TooThin;
      candidates[c] = false;
    }
  }
}

/** 6: tagged fluid that pools under the kept air (mask m), and the air-fluid layer between them, join the mask. */
void
AddTaggedFluid(const CTImage *                     image,
               unsigned char *                     m,
               const LumenSegmentationParameters & p,
               LumenSegmentationResult &           result)
{
  const std::size_t          numberOfVoxels = image->GetLargestPossibleRegion().GetNumberOfPixels();
  const auto                 radii = RadiiFor(p.FluidContactDistance, image->GetSpacing());
  std::vector<unsigned char> nearAir(m, m + numberOfVoxels);
  DilateBox(nearAir, image, radii);
  std::vector<unsigned long> fluidSizes;
  const float                fluidLower =
    std::nextafter(static_cast<float>(p.TaggedFluidThreshold), std::numeric_limits<float>::max());
  LabelImage::Pointer  fluidLabels = LabelRange(image, fluidLower, std::numeric_limits<float>::max(), fluidSizes);
  const unsigned int * fl = fluidLabels->GetBufferPointer();
  std::vector<bool>    joins(fluidSizes.size(), false);
  for (std::size_t o = 0; o < numberOfVoxels; ++o)
  {
    if (fl[o] > 0 && nearAir[o])
    {
      joins[fl[o] - 1] = true;
    }
  }
  std::vector<unsigned char> fluid(numberOfVoxels, 0);
  for (std::size_t o = 0; o < numberOfVoxels; ++o)
  {
    fluid[o] = (fl[o] > 0 && joins[fl[o] - 1]) ? 1 : 0;
  }
  fluidLabels = nullptr;
  std::vector<unsigned char> nearFluid(fluid);
  DilateBox(nearFluid, image, radii);
  for (std::size_t o = 0; o < numberOfVoxels; ++o)
  {
    if (!m[o] && (fluid[o] || (nearAir[o] && nearFluid[o])))
    {
      m[o] = 1;
      ++result.FluidVoxels;
    }
  }
}
} // namespace

LumenSegmentationResult
SegmentColonLumen(const Image<float, 3> * image, const LumenSegmentationParameters & p)
{
  if (image == nullptr)
  {
    itkGenericExceptionMacro(<< "SegmentColonLumen: no input image");
  }
  const auto region = image->GetBufferedRegion();
  if (region.GetNumberOfPixels() == 0 || region != image->GetLargestPossibleRegion())
  {
    itkGenericExceptionMacro(<< "SegmentColonLumen: the input image is empty or not fully buffered");
  }
  ValidateLumenParameters(p);
  const auto        spacing = image->GetSpacing();
  const double      voxelVolume = spacing[0] * spacing[1] * spacing[2];
  const Size3       size{ { region.GetSize(0), region.GetSize(1), region.GetSize(2) } };
  const std::size_t numberOfVoxels = size[0] * size[1] * size[2];
  const CoarseGrid  grid = MakeCoarseGrid(size, spacing, p.CoarseCellSize);
  // The input, the air mask, the component labels and their relabelled copy, the lumen mask; on the coarse
  // grid the tissue counts and the masks of the body outline.
  CheckMemoryBudget(static_cast<double>(numberOfVoxels) * (4.0 + 1.0 + 4.0 + 4.0 + 1.0) +
                      static_cast<double>(grid.NumberOfCells) * 16.0,
                    "lumen segmentation");

  // 1-2: air components, largest first.
  std::vector<unsigned long> sizes;
  const float                lowest = std::numeric_limits<float>::lowest();
  const float                airUpper = std::nextafter(static_cast<float>(p.AirThreshold), lowest);
  LabelImage::Pointer        labels = LabelRange(image, lowest, airUpper, sizes);
  unsigned int *             label = labels->GetBufferPointer();

  LumenSegmentationResult result;
  result.Components.resize(sizes.size());
  for (std::size_t c = 0; c < sizes.size(); ++c)
  {
    result.Components[c].Voxels = sizes[c];
    result.Components[c].VolumeMM3 = static_cast<double>(sizes[c]) * voxelVolume;
  }

  // 3: the body's outline in the transverse planes; what each component reaches.
  const unsigned int               axis = LongAxis(image);
  const std::vector<unsigned char> body = BodyCells(image, grid, axis, p);
  const ComponentReach             reached = MeasureComponentReach(label, sizes.size(), body, grid, size, axis, p);

  // 4-5a: outside air, cuts, size.
  std::vector<bool>    candidates(sizes.size(), false);
  std::vector<CutPart> parts;
  for (std::size_t c = 0; c < sizes.size(); ++c)
  {
    LumenComponent & comp = result.Components[c];
    if (reached.Reach[c] & OutsideBody)
    {
      comp.Decision = LumenComponentDecision::OutsideAir;
      comp.ReachesOutside = true;
    }
    else if (reached.AcrossFace[c])
    {
      comp.Decision = LumenComponentDecision::OutsideAir;
    }
    else if (comp.VolumeMM3 < p.MinimumComponentVolume)
    {
      comp.Decision = LumenComponentDecision::TooSmall;
    }
    else
    {
      candidates[c] = true;
    }
  }
  // Components outside the body that also lie deep inside it are cut.
  for (std::size_t c = 0; c < sizes.size(); ++c)
  {
    if ((reached.Reach[c] & OutsideBody) && (reached.Reach[c] & DeepInside) &&
        static_cast<double>(reached.DeepVoxels[c]) * voxelVolume >= p.MinimumComponentVolume)
    {
      CutDeepAir(c, reached.DeepBox[c], label, body, grid, size, voxelVolume, p, result, candidates, parts);
    }
  }

  // 5b: thickness; then the cuts of the parts kept.
  JudgeThickness(labels, sizes.size(), grid, p, result, candidates);
  for (const CutPart & part : parts)
  {
    if (candidates[part.Label - 1])
    {
      for (LumenCut cut : CutsBetween(labels, part.Label, part.From, part.Lo, part.Hi))
      {
        cut.Component = part.Label;
        cut.CutFrom = part.From;
        result.Cuts.push_back(cut);
      }
    }
  }

  auto mask = LumenMaskImageType::New();
  mask->CopyInformation(image);
  mask->SetRegions(region);
  mask->Allocate();
  unsigned char * m = mask->GetBufferPointer();
  for (std::size_t o = 0; o < numberOfVoxels; ++o)
  {
    const unsigned int l = label[o];
    m[o] = (l > 0 && candidates[l - 1]) ? 1 : 0;
  }
  labels = nullptr; // free the air labels before the fluid pass

  // 6: tagged fluid.
  if (p.IncludeTaggedFluid)
  {
    AddTaggedFluid(image, m, p, result);
  }
  for (std::size_t o = 0; o < numberOfVoxels; ++o)
  {
    result.LumenVoxels += m[o];
  }
  result.Mask = mask;
  return result;
}

std::string
DescribeLumenSegmentation(const LumenSegmentationResult & result)
{
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  constexpr std::size_t listed = 12; // the largest components, then a count of the rest
  std::size_t           rest = 0;
  for (std::size_t c = 0; c < result.Components.size(); ++c)
  {
    const LumenComponent & comp = result.Components[c];
    const bool             smallPart = comp.CutFrom > 0 && comp.Decision == LumenComponentDecision::TooSmall;
    if (smallPart || (c >= listed && comp.Decision != LumenComponentDecision::Kept && comp.CutFrom == 0))
    {
      ++rest;
      continue;
    }
    out << "air component " << c + 1 << ": " << comp.Voxels << " voxels, " << comp.VolumeMM3 << " mm3";
    if (comp.InscribedRadiusMM > 0.0)
    {
      out << ", inscribed radius " << comp.InscribedRadiusMM << " mm";
    }
    if (comp.CutFrom > 0)
    {
      out << ", cut from component " << comp.CutFrom;
    }
    out << ", " << LumenComponentDecisionName(comp.Decision) << "\n";
  }
  if (rest > 0)
  {
    out << rest << " smaller air components dropped\n";
  }
  for (const LumenCut & cut : result.Cuts)
  {
    out << "cut: component " << cut.Component << " joined component " << cut.CutFrom
        << " (air reaching outside the body) through " << cut.AreaMM2 << " mm2 at (" << cut.Centre[0] << ", "
        << cut.Centre[1] << ", " << cut.Centre[2] << ") mm\n";
  }
  out << "lumen: " << result.LumenVoxels << " voxels";
  if (result.FluidVoxels > 0)
  {
    out << " (" << result.FluidVoxels << " of tagged fluid and air-fluid layer)";
  }
  out << "\n";
  return out.str();
}

namespace {
/** The fate of one component as a clause: "dropped as too thick (inscribed radius 61.0 mm, above 50.0 mm:
 * lungs or stomach)". */
std::string
DecisionClause(const LumenComponent & comp, const LumenSegmentationParameters & p)
{
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  switch (comp.Decision)
  {
    case LumenComponentDecision::Kept:
      out << "kept";
      break;
    case LumenComponentDecision::OutsideAir:
      out << (comp.ReachesOutside ? "dropped as outside air (it reaches outside the body's outline)"
                                  : "dropped as outside air (it touches the first or last transverse slice)");
      break;
    case LumenComponentDecision::TooSmall:
      out << "dropped as too small (below " << p.MinimumComponentVolume << " mm3)";
      break;
    case LumenComponentDecision::TooThick:
      out << "dropped as too thick (inscribed radius " << comp.InscribedRadiusMM << " mm, above "
          << p.MaximumLumenRadius << " mm: lungs or stomach)";
      break;
    case LumenComponentDecision::TooThin:
      out << "dropped as too thin (inscribed radius " << comp.InscribedRadiusMM << " mm, below " << p.MinimumCutRadius
          << " mm)";
      break;
  }
  return out.str();
}
} // namespace

std::string
DescribeMissingLumen(const LumenSegmentationResult & result, const LumenSegmentationParameters & p)
{
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  const auto & all = result.Components;
  if (all.empty())
  {
    out << "no voxel lies below the air threshold (" << p.AirThreshold << " HU)";
    return out.str();
  }
  const auto kept = std::count_if(
    all.begin(), all.end(), [](const LumenComponent & c) { return c.Decision == LumenComponentDecision::Kept; });
  if (kept > 0)
  {
    out << kept << " of " << all.size() << " air components kept, " << result.LumenVoxels << " lumen voxels";
    return out.str();
  }
  // The components as found come first, largest first; the parts cut from them follow, by component and size.
  const auto found = static_cast<std::size_t>(
    std::count_if(all.begin(), all.end(), [](const LumenComponent & c) { return c.CutFrom == 0; }));
  const auto largestPart = [&all](std::size_t c) {
    return std::find_if(all.begin(), all.end(), [c](const LumenComponent & part) { return part.CutFrom == c + 1; });
  };
  // The largest component that lies inside the body, at least in part: air outside the body's outline with
  // nothing of colon size deep inside says nothing about the colon.
  std::size_t c = 0;
  while (c < found && all[c].ReachesOutside && largestPart(c) == all.end())
  {
    ++c;
  }
  if (c == found)
  {
    if (found == 1)
    {
      out << "the only air component reaches outside the body's outline, with no part of colon size more than ";
    }
    else
    {
      out << "all " << found << " air components reach outside the body's outline, none with a part of colon size "
          << "more than ";
    }
    out << p.CutDepth << " mm inside it";
    return out.str();
  }
  const auto part = largestPart(c);
  if (part != all.end())
  {
    out << "the largest air component reaching into the body (" << all[c].VolumeMM3
        << " mm3) also reaches outside its outline; its largest part more than " << p.CutDepth << " mm inside ("
        << part->VolumeMM3 << " mm3) was " << DecisionClause(*part, p);
  }
  else
  {
    out << "the largest air component inside the body (" << all[c].VolumeMM3 << " mm3) was "
        << DecisionClause(all[c], p);
  }
  if (found > 1)
  {
    out << " (of " << found << " air components, none kept)";
  }
  return out.str();
}

} // end namespace Lumen
} // end namespace LinesOfCurvature
} // end namespace itk
