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
#ifndef itkPolypCandidateFeatureCalculator_h
#define itkPolypCandidateFeatureCalculator_h

#include "LinesOfCurvatureExport.h"
#include "itkObject.h"
#include "itkObjectFactory.h"
#include "itkStreamlineSet.h"

#include <array>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Features {
/** The features of one polyp candidate (paper §5), plus the pre-detection figures passed through. */
struct PolypCandidateFeatures
{
  /** Largest winding angle (rad) among the selected streamlines; 0 when none is selected. */
  double MaximumWindingAngle{ 0.0 };
  /** Mean radius (mm) of the selected streamline with the largest winding angle. */
  double MeanRadius{ 0.0 };
  /** Its hyperbolic percentage HP (%). */
  double HyperbolicPercentage{ 0.0 };
  /** Whether it is (almost) closed (§5.2). */
  bool Closed{ false };
  /** How many of the selected streamlines were summed as loops (closed, ends within ClosureDistance), and the
   * largest distance (mm) between the ends of one of them (0 when none): never more than ClosureDistance. */
  unsigned int SelectedLoops{ 0 };
  double       LargestLoopGap{ 0.0 };
  /** Its arc length (mm), and the distance (mm) of its centroid from the candidate centre. */
  double ArcLength{ 0.0 };
  double CentroidOffset{ 0.0 };
  /** Mean k1 and k2 (1/mm) along it: how sharp the neck is across and along the line. */
  double MeanK1{ 0.0 };
  double MeanK2{ 0.0 };
  /** Index (into the streamline set) of that streamline, -1 when none is selected. */
  long BestStreamline{ -1 };
  /** Indices of the selected streamlines, most hyperbolic points first. */
  std::vector<std::size_t> Selected;
  /** Streamlines of the examined family, and of the whole set. */
  unsigned int NumberOfStreamlines{ 0 };
  unsigned int NumberOfFamilyStreamlines{ 0 };
  /** Pre-detection figures of the candidate (not computed here: copied from SetPreDetection). */
  double ShapeIndex{ 0.0 };
  double Curvedness{ 0.0 };
  double VolumeMM3{ 0.0 };
  double ExtentMM{ 0.0 };
  /** Mean and standard deviation of the input (HU) in the candidate's tissue just under the surface (set by
   * the CAD pipeline, not by the calculator): tagged stool is far brighter than tissue. */
  double InteriorMeanHU{ 0.0 };
  double InteriorStdHU{ 0.0 };
  /** The same, made independent of the patient's wall and the scanner's noise (set by the CAD pipeline): the interior
   * mean less the HU of the wall around the candidate, and the interior's standard deviation over the noise's (the
   * noise measured in the air in front of the candidate, NoiseHU). */
  double InteriorContrastHU{ 0.0 };
  double InteriorTexture{ 1.0 };
  double NoiseHU{ 0.0 };
  /** How far (mm) the candidate's surface stands above the wall around it (set by the CAD pipeline). */
  double ProtrusionMM{ 0.0 };
  /** How much the wall around the candidate rises and falls twice round it (mm; set by the CAD pipeline): the
   * amplitude of the cos 2theta part of the heights of a ring of wall points about the candidate.  A fold running
   * through the ring (a thickened knob on a fold) raises it on two opposite sides. */
  double RingFoldMM{ 0.0 };
  /** The fraction of points inside the candidate's tissue that hold air (set by the CAD pipeline): gas pockets are
   * common in stool, never in a polyp. */
  double InteriorAirFraction{ 0.0 };
};
} // end namespace Features
} // end namespace LinesOfCurvature

/** \class PolypCandidateFeatureCalculator
 * \brief Features of the lines of curvature around one polyp candidate (paper §5).
 *
 * Input: the StreamlineSet traced on the candidate's patch and the candidate's centre (mm, LPS).
 * - §5.1 selection: for every streamline of the examined family the number of hyperbolic points n_h
 *   (k1 > tau and k2 < -tau, tau = HyperbolicTolerance; k1 k2 < 0 when tau = 0) and HP = 100 n_h / N; the
 * NumberOfSelected streamlines with the largest n_h whose HP is at least MinimumHyperbolicPercentage are selected
 * (ties: the lower index first, so results do not depend on anything but the set's order).
 * - §5.2 features on each selected streamline: closure (the tracer's own closed flag, or two points closer
 *   than ClosureDistance with at least ClosureArcLength of line between them), the winding angle
 *   (LinesOfCurvature::WindingAngle over the points as traced; the one closing segment from the last point to
 *   the first is added only for a closed line whose ends lie closer than ClosureDistance, so nothing is summed
 *   across a gap the line never crossed), and the mean radius; the streamline with the largest winding angle
 *   gives the candidate's features.
 *
 * Parameters:
 * - Family: which lines to examine, default Maximum (the circular pattern around the polyp neck, §3).
 * - NumberOfSelected: N, default 3 (the paper uses 3 or 5), range >= 1.
 * - MinimumHyperbolicPercentage: default 50 (%), range 0..100.
 * - ClosureDistance: default 1.0 mm, > 0.  ClosureArcLength: default 5.0 mm, >= 0.
 * - HyperbolicTolerance: tau (1/mm, >= 0), default 0.01: the curvature of a 100 mm radius, 2.5 times the
 *   standard deviation of k on a colon wall at sigma 2 mm and 80 HU of noise (0.001 per 20 HU, measured), so that
 *   a wall whose curvature along one direction is zero (a cylinder) is no longer hyperbolic by the sign of noise
 *   (half of its points were); 0 gives the paper's sign test k1 k2 < 0.
 *
 * Use: SetStreamlineSet, SetCandidateCenter, optionally SetPreDetection, then Compute() and GetFeatures().
 * \ingroup LinesOfCurvature
 */
class LinesOfCurvature_EXPORT PolypCandidateFeatureCalculator : public Object
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(PolypCandidateFeatureCalculator);
  using Self = PolypCandidateFeatureCalculator;
  using Superclass = Object;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  itkNewMacro(Self);
  itkTypeMacro(PolypCandidateFeatureCalculator, Object);

  using PointType = std::array<double, 3>;
  using FeaturesType = LinesOfCurvature::PolypCandidateFeatures;
  using FamilyType = LinesOfCurvature::StreamlineFamily;

  itkSetConstObjectMacro(StreamlineSet, StreamlineSet);
  itkGetConstObjectMacro(StreamlineSet, StreamlineSet);
  void
  SetCandidateCenter(const PointType & centre)
  {
    m_CandidateCenter = centre;
    this->Modified();
  }
  const PointType &
  GetCandidateCenter() const
  {
    return m_CandidateCenter;
  }
  /** The pre-detection figures copied into the features: mean shape index, mean curvedness (1/mm), volume
   * (mm^3) and extent (mm). */
  void
  SetPreDetection(double shapeIndex, double curvedness, double volumeMM3, double extentMM);

  itkSetEnumMacro(Family, FamilyType);
  itkGetEnumMacro(Family, FamilyType);
  itkSetClampMacro(NumberOfSelected, unsigned int, 1, 1000);
  itkGetConstMacro(NumberOfSelected, unsigned int);
  itkSetClampMacro(MinimumHyperbolicPercentage, double, 0.0, 100.0);
  itkGetConstMacro(MinimumHyperbolicPercentage, double);
  itkSetMacro(ClosureDistance, double);
  itkGetConstMacro(ClosureDistance, double);
  itkSetMacro(ClosureArcLength, double);
  itkGetConstMacro(ClosureArcLength, double);
  itkSetMacro(HyperbolicTolerance, double);
  itkGetConstMacro(HyperbolicTolerance, double);

  /** Computes the features; throws when no streamline set is given or a parameter is out of range. */
  void
  Compute();
  const FeaturesType &
  GetFeatures() const
  {
    return m_Features;
  }

protected:
  PolypCandidateFeatureCalculator() = default;
  ~PolypCandidateFeatureCalculator() override = default;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  StreamlineSet::ConstPointer m_StreamlineSet;
  PointType                   m_CandidateCenter{ { 0.0, 0.0, 0.0 } };
  FamilyType                  m_Family{ FamilyType::Maximum };
  unsigned int                m_NumberOfSelected{ 3 };
  double                      m_MinimumHyperbolicPercentage{ 50.0 };
  double                      m_ClosureDistance{ 1.0 };
  double                      m_ClosureArcLength{ 5.0 };
  double                      m_HyperbolicTolerance{ 0.01 };
  double                      m_ShapeIndex{ 0.0 };
  double                      m_Curvedness{ 0.0 };
  double                      m_VolumeMM3{ 0.0 };
  double                      m_ExtentMM{ 0.0 };
  FeaturesType                m_Features;
};

} // end namespace itk

#endif
