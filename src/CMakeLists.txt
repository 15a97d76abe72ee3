set(LinesOfCurvature_SRCS
  itkSurfaceCurvatureMath.cxx
  itkGaussianDerivativeField.cxx
  itkIsoSurfaceEvaluator.cxx
  itkNarrowBandVoxels.cxx
  itkLinesOfCurvatureIO.cxx
  itkCTVolumeReader.cxx
  itkColonPhantomModel.cxx
  itkDicomSeriesWriter.cxx
  itkColonLumenSegmentation.cxx
  itkPolypCandidateRegions.cxx
  itkStreamlineFeatures.cxx
  itkCohortStatistics.cxx
  itkLinesOfCurvatureJson.cxx
  itkLogisticModel.cxx
  itkPolypCandidateFeatureCalculator.cxx
  itkCurvatureLineTracer.cxx
  itkStreamlineWriters.cxx
  )

itk_module_add_library(LinesOfCurvature ${LinesOfCurvature_SRCS})
# GDCM's own headers (series scanner, UID generator) for the DICOM reader and writer; private.
target_include_directories(LinesOfCurvature SYSTEM PRIVATE ${ITKGDCM_INCLUDE_DIRS})
target_link_libraries(LinesOfCurvature PRIVATE ${ITKGDCM_LIBRARIES})
