// Uses the installed package whole (test/consumer-core uses the curvature library alone): the cohort
// statistics of the CAD library on samples whose answers are known, and the curvature library's shape
// index and curvedness of a sphere of radius 8 mm, through the CAD target that brings it.
#include "itkCohortStatistics.h"
#include "itkSurfaceCurvatureMath.h"

#include <cmath>
#include <iostream>

int
main()
{
  // Every positive above every negative: AUC 1; the median of 1..5 is 3, its quartiles 2 and 4.
  const double auc = itk::LinesOfCurvature::RocAuc({ 2.0, 3.0, 4.0 }, { 1.0, 1.5 });
  const auto   m = itk::LinesOfCurvature::ComputeMedianIQR({ 5.0, 1.0, 4.0, 2.0, 3.0 });
  std::cout << "AUC " << auc << " median " << m.Median << " (" << m.Q1 << "-" << m.Q3 << ")" << std::endl;
  const bool   statisticsOk = auc == 1.0 && m.Median == 3.0 && m.Q1 == 2.0 && m.Q3 == 4.0;
  const double k = 1.0 / 8.0;
  const double si = itk::LinesOfCurvature::ShapeIndex(k, k);
  const double cv = itk::LinesOfCurvature::Curvedness(k, k);
  std::cout << "sphere: shape index " << si << " curvedness " << cv << " /mm" << std::endl;
  const bool curvatureOk = si == 1.0 && std::abs(cv - k) < 1e-12;
  return statisticsOk && curvatureOk ? 0 : 1;
}
