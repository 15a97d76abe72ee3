set(LinesOfCurvature_SRCS
  itkSurfaceCurvatureMath.cxx
  itkGaussianDerivativeField.cxx
  itkIsoSurfaceEvaluator.cxx
  itkNarrowBandVoxels.cxx
  itkLinesOfCurvatureIO.cxx
  itkOutputFolderPolicy.cxx
  itkMemoryBudget.cxx
  itkCTVolumeChecks.cxx
  itkDicomFileCheck.cxx
  itkIsolatedProcess.cxx
  itkCTVolumeReader.cxx
  itkColonPhantomConditions.cxx
  itkColonPhantomModel.cxx
  itkColonPhantomNoise.cxx
  itkColonPhantomScene.cxx
  itkDicomSeriesWriter.cxx
  itkCadStructuredReport.cxx
  itkColonLumenSegmentation.cxx
  itkElectronicCleansing.cxx
  itkElectronicCleansingImageFilter.cxx
  itkPolypCandidateRegions.cxx
  itkStreamlineFeatures.cxx
  itkCohortStatistics.cxx
  itkLinesOfCurvatureJson.cxx
  itkLogisticModel.cxx
  itkPolypCandidateFeatureCalculator.cxx
  itkPolypCadPipeline.cxx
  itkPolypCadFilter.cxx
  itkPolypStudy.cxx
  itkStudyAnnotations.cxx
  itkLineSelfApproach.cxx
  itkCurvatureLineTracer.cxx
  itkStreamlineWriters.cxx
  itkTriangleSurfaceMesh.cxx
  itkNormalVectorVotingCurvature.cxx
  itkMeshCurvatureLineTracer.cxx
  )

itk_module_add_library(LinesOfCurvature ${LinesOfCurvature_SRCS})

# The scoring model shipped with the module, compiled in (replaceable at run time with --model).
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/itkDefaultPolypModel.json LOC_DEFAULT_MODEL_JSON)
configure_file(itkDefaultPolypModel.h.in ${CMAKE_CURRENT_BINARY_DIR}/itkDefaultPolypModel.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/itkDefaultPolypModel.json)
target_include_directories(LinesOfCurvature PRIVATE ${CMAKE_CURRENT_BINARY_DIR})

# DICOM structured reports (itkCadStructuredReport.cxx) are written and read with DCMTK's dcmsr and dcmdata, the
# system DCMTK that ITK's ITKDCMTK module (itk-module.cmake) is built against.
find_package(DCMTK REQUIRED NO_MODULE)
target_link_libraries(LinesOfCurvature PRIVATE DCMTK::dcmsr DCMTK::dcmdata)
# The module's version, the reports' default Software Versions and Algorithm Version.
set_property(SOURCE itkCadStructuredReport.cxx APPEND PROPERTY COMPILE_DEFINITIONS
  LOC_MODULE_VERSION="${LinesOfCurvature_VERSION}")
