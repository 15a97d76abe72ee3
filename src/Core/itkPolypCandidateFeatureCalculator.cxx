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
#include "itkPolypCandidateFeatureCalculator.h"
#include "itkStreamlineFeatures.h"

#include <algorithm>
#include <cmath>

namespace itk {

void
PolypCandidateFeatureCalculator::SetPreDetection(double shapeIndex,
                                                 double curvedness,
                                                 double volumeMM3,
                                                 double extentMM)
{
  m_ShapeIndex = shapeIndex;
  m_Curvedness = curvedness;
  m_VolumeMM3 = volumeMM3;
  m_ExtentMM = extentMM;
  this->Modified();
}

void
PolypCandidateFeatureCalculator::Compute()
{
  using namespace LinesOfCurvature;
  if (m_StreamlineSet.IsNull())
  {
    itkExceptionMacro(<< "no streamline set: call SetStreamlineSet first");
  }
  if (!(m_ClosureDistance > 0.0) || !(m_ClosureArcLength >= 0.0) || !std::isfinite(m_ClosureDistance) ||
      !std::isfinite(m_ClosureArcLength))
  {
    itkExceptionMacro(<< "ClosureDistance must be > 0 mm and ClosureArcLength >= 0 mm (got " << m_ClosureDistance
                      << " and " << m_ClosureArcLength << ")");
  }
  if (!(m_HyperbolicTolerance >= 0.0) || !std::isfinite(m_HyperbolicTolerance))
  {
    itkExceptionMacro(<< "HyperbolicTolerance must be >= 0 1/mm (got " << m_HyperbolicTolerance << ")");
  }
  FeaturesType f;
  f.ShapeIndex = m_ShapeIndex;
  f.Curvedness = m_Curvedness;
  f.VolumeMM3 = m_VolumeMM3;
  f.ExtentMM = m_ExtentMM;
  const auto & lines = m_StreamlineSet->GetStreamlines();
  f.NumberOfStreamlines = static_cast<unsigned int>(lines.size());

  // §5.1: hyperbolic points per line of the family; keep those with HP >= the minimum.
  struct Ranked
  {
    std::size_t Index;
    std::size_t Hyperbolic;
    double      Percentage;
  };
  std::vector<Ranked> ranked;
  for (std::size_t i = 0; i < lines.size(); ++i)
  {
    const auto & s = lines[i];
    if (s.Family != m_Family || s.Points.empty())
    {
      continue;
    }
    ++f.NumberOfFamilyStreamlines;
    std::size_t h = 0;
    for (const auto & p : s.Points)
    {
      h += IsHyperbolic(p.K1, p.K2, m_HyperbolicTolerance) ? 1 : 0;
    }
    const double hp = 100.0 * static_cast<double>(h) / static_cast<double>(s.Points.size());
    if (hp >= m_MinimumHyperbolicPercentage && h > 0)
    {
      ranked.push_back({ i, h, hp });
    }
  }
  std::stable_sort(
    ranked.begin(), ranked.end(), [](const Ranked & a, const Ranked & b) { return a.Hyperbolic > b.Hyperbolic; });
  if (ranked.size() > m_NumberOfSelected)
  {
    ranked.resize(m_NumberOfSelected);
  }

  // §5.2 on each selected line; the largest winding angle wins.
  double best = -1.0;
  for (const auto & r : ranked)
  {
    const auto &        s = lines[r.Index];
    std::vector<Point3> points, normals;
    points.reserve(s.Points.size() + 1);
    normals.reserve(s.Points.size() + 1);
    for (const auto & p : s.Points)
    {
      points.push_back(p.Position);
      normals.push_back(p.Normal);
    }
    f.Selected.push_back(r.Index);
    const bool   closed = s.Closed || IsClosed(points, m_ClosureDistance, m_ClosureArcLength);
    const double endGap = EndGap(points);
    const bool   loop = closed && points.size() > 2 && endGap < m_ClosureDistance;
    if (loop)
    {
      ++f.SelectedLoops;
      f.LargestLoopGap = std::max(f.LargestLoopGap, endGap);
    }
    const double winding = WindingAngle(points, normals, loop);
    if (winding > best)
    {
      best = winding;
      f.MaximumWindingAngle = winding;
      f.BestStreamline = static_cast<long>(r.Index);
      f.MeanRadius = MeanRadius(points);
      f.HyperbolicPercentage = r.Percentage;
      f.ArcLength = ArcLength(points) + (loop ? endGap : 0.0);
      f.MeanK1 = 0.0;
      f.MeanK2 = 0.0;
      for (const auto & p : s.Points)
      {
        f.MeanK1 += p.K1 / static_cast<double>(s.Points.size());
        f.MeanK2 += p.K2 / static_cast<double>(s.Points.size());
      }
      f.Closed = closed;
      Point3 c{ { 0.0, 0.0, 0.0 } };
      for (const auto & p : points)
      {
        for (unsigned int a = 0; a < 3; ++a)
        {
          c[a] += p[a] / static_cast<double>(points.size());
        }
      }
      f.CentroidOffset = std::sqrt((c[0] - m_CandidateCenter[0]) * (c[0] - m_CandidateCenter[0]) +
                                   (c[1] - m_CandidateCenter[1]) * (c[1] - m_CandidateCenter[1]) +
                                   (c[2] - m_CandidateCenter[2]) * (c[2] - m_CandidateCenter[2]));
    }
  }
  m_Features = f;
}

void
PolypCandidateFeatureCalculator::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "StreamlineSet: " << m_StreamlineSet.GetPointer() << std::endl;
  os << indent << "CandidateCenter: " << m_CandidateCenter[0] << ", " << m_CandidateCenter[1] << ", "
     << m_CandidateCenter[2] << " mm" << std::endl;
  os << indent << "Family: " << LinesOfCurvature::StreamlineFamilyName(m_Family) << std::endl;
  os << indent << "NumberOfSelected: " << m_NumberOfSelected << std::endl;
  os << indent << "MinimumHyperbolicPercentage: " << m_MinimumHyperbolicPercentage << " %" << std::endl;
  os << indent << "ClosureDistance: " << m_ClosureDistance << " mm" << std::endl;
  os << indent << "ClosureArcLength: " << m_ClosureArcLength << " mm" << std::endl;
  os << indent << "HyperbolicTolerance: " << m_HyperbolicTolerance << " 1/mm" << std::endl;
  os << indent << "PreDetection: SI " << m_ShapeIndex << ", CV " << m_Curvedness << " 1/mm, volume " << m_VolumeMM3
     << " mm^3, extent " << m_ExtentMM << " mm" << std::endl;
  os << indent << "Features: winding " << m_Features.MaximumWindingAngle << " rad, mean radius "
     << m_Features.MeanRadius << " mm, HP " << m_Features.HyperbolicPercentage << " %, closed "
     << (m_Features.Closed ? "yes" : "no") << ", loops " << m_Features.SelectedLoops << " (largest gap "
     << m_Features.LargestLoopGap << " mm), selected " << m_Features.Selected.size() << " of "
     << m_Features.NumberOfFamilyStreamlines << std::endl;
}

} // end namespace itk
