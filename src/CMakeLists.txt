# The module's two libraries, one per area (README, "Layout"):
#   LinesOfCurvature     src/Core, include/Core  the curvature library: surface math, Gaussian derivatives,
#                                                curvature and shape-index filters, both line tracers, the
#                                                streamline set, its features and writers.  ITK only (the
#                                                DEPENDS of itk-module.cmake).
#   LinesOfCurvatureCAD  src/CAD,  include/CAD   the CT-colonography CAD built on it: reading and checking
#                                                DICOM, the phantom, lumen, cleansing, candidates, scoring,
#                                                study and statistics, structured reports.  It alone links
#                                                GDCM, DCMTK and ZLIB.
set(LinesOfCurvature_SRCS
  Core/itkSurfaceCurvatureMath.cxx
  Core/itkGaussianDerivativeField.cxx
  Core/itkIsoSurfaceEvaluator.cxx
  Core/itkNarrowBandVoxels.cxx
  Core/itkMemoryBudget.cxx
  Core/itkAtomicFileWriter.cxx
  Core/itkStreamlineFeatures.cxx
  Core/itkPolypCandidateFeatureCalculator.cxx
  Core/itkLineSelfApproach.cxx
  Core/itkCurvatureLineTracer.cxx
  Core/itkStreamlineWriters.cxx
  Core/itkTriangleSurfaceMesh.cxx
  Core/itkNormalVectorVotingCurvature.cxx
  Core/itkMeshCurvatureLineTracer.cxx
  )
set(LinesOfCurvatureCAD_SRCS
  CAD/itkCsvTable.cxx
  CAD/itkOutputFolderPolicy.cxx
  CAD/itkAtomicOutputFolder.cxx
  CAD/itkCTVolumeChecks.cxx
  CAD/itkDicomFileCheck.cxx
  CAD/itkIsolatedProcess.cxx
  CAD/itkCTVolumeReader.cxx
  CAD/itkColonPhantomConditions.cxx
  CAD/itkColonPhantomModel.cxx
  CAD/itkColonPhantomNoise.cxx
  CAD/itkColonPhantomScene.cxx
  CAD/itkDicomSeriesWriter.cxx
  CAD/itkCadStructuredReport.cxx
  CAD/itkColonLumenSegmentation.cxx
  CAD/itkElectronicCleansing.cxx
  CAD/itkElectronicCleansingImageFilter.cxx
  CAD/itkPolypCandidateRegions.cxx
  CAD/itkCohortStatistics.cxx
  CAD/itkJsonValue.cxx
  CAD/itkLogisticModel.cxx
  CAD/itkPolypCadPipeline.cxx
  CAD/itkPolypCadFilter.cxx
  CAD/itkPolypCadApplication.cxx
  CAD/itkPolypStudy.cxx
  CAD/itkStudyAnnotations.cxx
  )

if(NOT COMMAND loc_add_module_library)
  # ITK's own module machinery (an ITK source tree or ITKModuleExternal; src/cmake/ defines this macro for
  # an installed ITK without it).  ITK's itk_module_add_library would link every dependency of the module
  # into its one library; here the curvature library links the public DEPENDS only, the CAD library the
  # private ones as well, and both are exported with the module's targets.  (Not exercised by the Debian
  # build; an ITK 5.4 source tree builds it.)
  macro(loc_add_module_library _name)
    add_library(${_name} ${ITK_LIBRARY_BUILD_TYPE} ${ARGN})
    target_compile_features(${_name} PUBLIC cxx_std_${CMAKE_CXX_STANDARD})
    foreach(_dep IN LISTS ITK_MODULE_LinesOfCurvature_PUBLIC_DEPENDS)
      target_link_libraries(${_name} PUBLIC ${${_dep}_LIBRARIES})
    endforeach()
    if(NOT "${_name}" STREQUAL "LinesOfCurvature")
      foreach(_dep IN LISTS ITK_MODULE_LinesOfCurvature_PRIVATE_DEPENDS)
        target_link_libraries(${_name} PRIVATE ${${_dep}_LIBRARIES})
      endforeach()
      include(GenerateExportHeader)
      generate_export_header(${_name} EXPORT_FILE_NAME ${LinesOfCurvature_BINARY_DIR}/include/${_name}Export.h
        EXPORT_MACRO_NAME ${_name}_EXPORT)
      # Inside an ITK source tree ITK puts only the module's own export header on the include path (in ITKCommon's
      # build folder), so this one's folder is given with the target.
      target_include_directories(${_name} PUBLIC $<BUILD_INTERFACE:${LinesOfCurvature_BINARY_DIR}/include>)
      install(FILES ${LinesOfCurvature_BINARY_DIR}/include/${_name}Export.h
        DESTINATION ${LinesOfCurvature_INSTALL_INCLUDE_DIR} COMPONENT Development)
    endif()
    itk_module_target(${_name})
  endmacro()
  # ITK installs include/ as it is (with its area folders); its users expect the headers in one folder.
  install(DIRECTORY ${LinesOfCurvature_SOURCE_DIR}/include/Core/ ${LinesOfCurvature_SOURCE_DIR}/include/CAD/
    DESTINATION ${LinesOfCurvature_INSTALL_INCLUDE_DIR} COMPONENT Development)
endif()

loc_add_module_library(LinesOfCurvature ${LinesOfCurvature_SRCS})

# The CAD library: ITK's module machinery knows one library per module, so both are made by
# loc_add_module_library (above, or src/cmake/ for an installed ITK without the machinery).
loc_add_module_library(LinesOfCurvatureCAD ${LinesOfCurvatureCAD_SRCS})
target_link_libraries(LinesOfCurvatureCAD PUBLIC LinesOfCurvature)

# The scoring model shipped with the module, compiled in (replaceable at run time with --model).
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/CAD/itkDefaultPolypModel.json LOC_DEFAULT_MODEL_JSON)
configure_file(CAD/itkDefaultPolypModel.h.in ${CMAKE_CURRENT_BINARY_DIR}/itkDefaultPolypModel.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/CAD/itkDefaultPolypModel.json)
target_include_directories(LinesOfCurvatureCAD PRIVATE ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/CAD)

# The JSON reader (itkJsonValue.cxx) parses with nlohmann/json (Debian's nlohmann-json3-dev, header-only).
find_package(nlohmann_json 3.2 REQUIRED)
target_link_libraries(LinesOfCurvatureCAD PRIVATE nlohmann_json::nlohmann_json)

# DICOM structured reports (itkCadStructuredReport.cxx) are written and read with DCMTK's dcmsr and dcmdata, the
# system DCMTK that ITK's ITKDCMTK module (itk-module.cmake) is built against.
find_package(DCMTK REQUIRED NO_MODULE)
target_link_libraries(LinesOfCurvatureCAD PRIVATE DCMTK::dcmsr DCMTK::dcmdata)
# The module's version, the reports' default Software Versions and Algorithm Version.
set_property(SOURCE CAD/itkCadStructuredReport.cxx APPEND PROPERTY COMPILE_DEFINITIONS
  LOC_MODULE_VERSION="${LinesOfCurvature_VERSION}")
