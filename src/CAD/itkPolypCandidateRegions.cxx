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
#include "itkPolypCandidateRegions.h"
#include "itkAtomicFileWriter.h"
#include "itkMacro.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace itk {
namespace LinesOfCurvature {
inline namespace Candidates {

void
ValidateCandidateRegionParameters(const CandidateRegionParameters & p)
{
  auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(p.SeedShapeIndex) || !finite(p.GrowthShapeIndex) || p.SeedShapeIndex > 1.0 || p.GrowthShapeIndex < 0.0 ||
      p.GrowthShapeIndex > p.SeedShapeIndex)
  {
    itkGenericExceptionMacro(<< "candidate shape index thresholds must satisfy 0 <= growth (" << p.GrowthShapeIndex
                             << ") <= seed (" << p.SeedShapeIndex << ") <= 1");
  }
  if (!finite(p.MinimumSeedCurvedness) || !finite(p.MaximumSeedCurvedness) || p.MinimumSeedCurvedness < 0.0 ||
      p.MaximumSeedCurvedness <= p.MinimumSeedCurvedness)
  {
    itkGenericExceptionMacro(<< "candidate seed curvedness range [" << p.MinimumSeedCurvedness << ", "
                             << p.MaximumSeedCurvedness << "] 1/mm is empty or negative");
  }
  if (!finite(p.MinimumGrowthCurvedness) || p.MinimumGrowthCurvedness < 0.0)
  {
    itkGenericExceptionMacro(<< "candidate growth curvedness must be >= 0, got " << p.MinimumGrowthCurvedness);
  }
  if (!finite(p.MergeDistance) || p.MergeDistance < 0.0)
  {
    itkGenericExceptionMacro(<< "candidate merge distance must be >= 0 mm, got " << p.MergeDistance);
  }
  if (!finite(p.MinimumVolume) || !finite(p.MaximumVolume) || p.MinimumVolume < 0.0 ||
      p.MaximumVolume <= p.MinimumVolume)
  {
    itkGenericExceptionMacro(<< "candidate volume range [" << p.MinimumVolume << ", " << p.MaximumVolume
                             << "] mm3 is empty or negative");
  }
  if (!finite(p.MaximumExtent) || !(p.MaximumExtent > 0.0))
  {
    itkGenericExceptionMacro(<< "candidate maximum extent must be > 0 mm, got " << p.MaximumExtent);
  }
}

namespace {
/** Union-find with path halving; the smaller index becomes the root, so the result does not depend on the
 * order of the unions. */
class DisjointSets
{
public:
  explicit DisjointSets(std::size_t n)
      : m_Parent(n)
  {
    std::iota(m_Parent.begin(), m_Parent.end(), std::size_t{ 0 });
  }
  std::size_t
  Find(std::size_t a)
  {
    while (m_Parent[a] != a)
    {
      m_Parent[a] = m_Parent[m_Parent[a]];
      a = m_Parent[a];
    }
    return a;
  }
  void
  Join(std::size_t a, std::size_t b)
  {
    a = Find(a);
    b = Find(b);
    if (a != b)
    {
      m_Parent[std::max(a, b)] = std::min(a, b);
    }
  }

private:
  std::vector<std::size_t> m_Parent;
};

/** The candidate record of a set of samples (indices into `samples`). */
PolypCandidate
Describe(const std::vector<std::size_t> & members,
         const std::vector<WallSample> &  samples,
         const VolumeGeometry &           geometry)
{
  PolypCandidate c;
  const auto &   n = geometry.Size;
  auto           pointOf = [&](std::size_t offset) {
    const std::array<double, 3> index{ { static_cast<double>(offset % n[0]),
                                         static_cast<double>((offset / n[0]) % n[1]),
                                         static_cast<double>(offset / (n[0] * n[1])) } };
    return geometry.IndexToPoint(index);
  };
  double sumSI = 0.0, sumCV = 0.0;
  for (std::size_t m : members)
  {
    const auto p = pointOf(samples[m].Offset);
    for (unsigned int a = 0; a < 3; ++a)
    {
      c.Center[a] += p[a];
    }
    sumSI += samples[m].ShapeIndex;
    sumCV += samples[m].Curvedness;
  }
  const double count = static_cast<double>(members.size());
  for (unsigned int a = 0; a < 3; ++a)
  {
    c.Center[a] /= count;
  }
  double farthest = 0.0;
  for (std::size_t m : members)
  {
    const auto p = pointOf(samples[m].Offset);
    farthest = std::max(farthest, std::hypot(p[0] - c.Center[0], p[1] - c.Center[1], p[2] - c.Center[2]));
  }
  c.Voxels = members.size();
  c.VolumeMM3 = count * geometry.Spacing[0] * geometry.Spacing[1] * geometry.Spacing[2];
  c.ExtentMM = 2.0 * farthest;
  c.MeanShapeIndex = sumSI / count;
  c.MeanCurvedness = sumCV / count;
  return c;
}
} // namespace

std::vector<PolypCandidate>
GroupCandidateRegions(const std::vector<WallSample> &   samples,
                      const VolumeGeometry &            geometry,
                      const CandidateRegionParameters & p)
{
  ValidateCandidateRegionParameters(p);
  for (std::size_t s = 1; s < samples.size(); ++s)
  {
    if (samples[s].Offset <= samples[s - 1].Offset)
    {
      itkGenericExceptionMacro(<< "GroupCandidateRegions: wall samples must be sorted by offset, one per voxel");
    }
  }
  const auto & n = geometry.Size;
  if (!samples.empty() && samples.back().Offset >= geometry.NumberOfVoxels())
  {
    itkGenericExceptionMacro(<< "GroupCandidateRegions: a wall sample lies outside the " << n[0] << "x" << n[1] << "x"
                             << n[2] << " grid");
  }

  // Voxels a region may grow over (SI and curvedness above the growth thresholds), in offset order.
  std::vector<std::size_t> eligible;
  for (std::size_t s = 0; s < samples.size(); ++s)
  {
    if (samples[s].ShapeIndex >= p.GrowthShapeIndex && samples[s].Curvedness >= p.MinimumGrowthCurvedness)
    {
      eligible.push_back(s);
    }
  }
  auto findEligible = [&](std::size_t offset) -> std::ptrdiff_t {
    auto it = std::lower_bound(
      eligible.begin(), eligible.end(), offset, [&](std::size_t e, std::size_t o) { return samples[e].Offset < o; });
    if (it == eligible.end() || samples[*it].Offset != offset)
    {
      return -1;
    }
    return it - eligible.begin();
  };

  // Hysteresis: 26-connected components of the eligible voxels that hold at least one seed.
  std::vector<unsigned char>            visited(eligible.size(), 0);
  std::vector<std::vector<std::size_t>> regions; // sample indices
  std::vector<std::size_t>              stack;
  for (std::size_t e = 0; e < eligible.size(); ++e)
  {
    const WallSample & seed = samples[eligible[e]];
    if (visited[e] || seed.ShapeIndex < p.SeedShapeIndex || seed.Curvedness < p.MinimumSeedCurvedness ||
        seed.Curvedness > p.MaximumSeedCurvedness)
    {
      continue;
    }
    std::vector<std::size_t> region;
    visited[e] = 1;
    stack.assign(1, e);
    while (!stack.empty())
    {
      const std::size_t current = stack.back();
      stack.pop_back();
      region.push_back(eligible[current]);
      const std::size_t offset = samples[eligible[current]].Offset;
      const long        i = static_cast<long>(offset % n[0]);
      const long        j = static_cast<long>((offset / n[0]) % n[1]);
      const long        k = static_cast<long>(offset / (n[0] * n[1]));
      for (long dk = -1; dk <= 1; ++dk)
      {
        for (long dj = -1; dj <= 1; ++dj)
        {
          for (long di = -1; di <= 1; ++di)
          {
            const long ni = i + di, nj = j + dj, nk = k + dk;
            if ((di == 0 && dj == 0 && dk == 0) || ni < 0 || nj < 0 || nk < 0 || ni >= static_cast<long>(n[0]) ||
                nj >= static_cast<long>(n[1]) || nk >= static_cast<long>(n[2]))
            {
              continue;
            }
            const std::ptrdiff_t next =
              findEligible((static_cast<std::size_t>(nk) * n[1] + static_cast<std::size_t>(nj)) * n[0] +
                           static_cast<std::size_t>(ni));
            if (next >= 0 && !visited[next])
            {
              visited[next] = 1;
              stack.push_back(static_cast<std::size_t>(next));
            }
          }
        }
      }
    }
    std::sort(region.begin(), region.end());
    regions.push_back(std::move(region));
  }

  // Merge regions whose centres are closer than MergeDistance (single linkage).
  std::vector<PolypCandidate> described;
  described.reserve(regions.size());
  for (const auto & r : regions)
  {
    described.push_back(Describe(r, samples, geometry));
  }
  DisjointSets sets(regions.size());
  for (std::size_t a = 0; a < regions.size(); ++a)
  {
    for (std::size_t b = a + 1; b < regions.size(); ++b)
    {
      const auto & ca = described[a].Center;
      const auto & cb = described[b].Center;
      if (std::hypot(ca[0] - cb[0], ca[1] - cb[1], ca[2] - cb[2]) < p.MergeDistance)
      {
        sets.Join(a, b);
      }
    }
  }
  std::vector<std::vector<std::size_t>> merged(regions.size());
  for (std::size_t a = 0; a < regions.size(); ++a)
  {
    auto & target = merged[sets.Find(a)];
    target.insert(target.end(), regions[a].begin(), regions[a].end());
  }

  // Size selection; the roots are in the order of their regions' first voxels.
  std::vector<PolypCandidate> candidates;
  for (auto & members : merged)
  {
    if (members.empty())
    {
      continue;
    }
    std::sort(members.begin(), members.end());
    PolypCandidate c = Describe(members, samples, geometry);
    if (c.VolumeMM3 < p.MinimumVolume || c.VolumeMM3 > p.MaximumVolume || c.ExtentMM > p.MaximumExtent)
    {
      continue;
    }
    c.Id = static_cast<unsigned int>(candidates.size() + 1);
    candidates.push_back(c);
  }
  return candidates;
}

const char *
CandidatesCsvHeader()
{
  return "id,x,y,z,voxels,volume_mm3,extent_mm,mean_si,mean_cv";
}

std::string
FormatCandidatesCsv(const std::vector<PolypCandidate> & candidates)
{
  std::string text = CandidatesCsvHeader();
  text += "\n";
  char line[256];
  for (const auto & c : candidates)
  {
    std::snprintf(line,
                  sizeof(line),
                  "%u,%.3f,%.3f,%.3f,%zu,%.3f,%.3f,%.4f,%.4f\n",
                  c.Id,
                  c.Center[0],
                  c.Center[1],
                  c.Center[2],
                  c.Voxels,
                  c.VolumeMM3,
                  c.ExtentMM,
                  c.MeanShapeIndex,
                  c.MeanCurvedness);
    text += line;
  }
  return text;
}

void
WriteCandidatesCsv(const std::string & fileName, const std::vector<PolypCandidate> & candidates)
{
  WriteTextFileAtomically(fileName, FormatCandidatesCsv(candidates));
}

} // end namespace Candidates
} // end namespace LinesOfCurvature
} // end namespace itk
