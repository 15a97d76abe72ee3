set(LinesOfCurvature_SRCS
  itkSurfaceCurvatureMath.cxx
  itkGaussianDerivativeField.cxx
  itkIsoSurfaceEvaluator.cxx
  itkNarrowBandVoxels.cxx
  itkLinesOfCurvatureIO.cxx
  itkCTVolumeReader.cxx
  itkStreamlineFeatures.cxx
  itkCohortStatistics.cxx
  itkCurvatureLineTracer.cxx
  itkStreamlineWriters.cxx
  )

itk_module_add_library(LinesOfCurvature ${LinesOfCurvature_SRCS})
