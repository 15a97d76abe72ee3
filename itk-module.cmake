# The module's single list of dependencies. It is read by ITK's own module
# machinery (inside an ITK source tree or through ITKModuleExternal) and, for an
# installed ITK without that machinery (Debian's 5.2), by
# cmake/LinesOfCurvatureStandalone.cmake.

get_filename_component(MY_CURRENT_DIR "${CMAKE_CURRENT_LIST_FILE}" PATH)
file(READ "${MY_CURRENT_DIR}/README.md" DOCUMENTATION)

itk_module(LinesOfCurvature
  ENABLE_SHARED
  DEPENDS
    ITKCommon
    ITKImageFeature
    ITKImageFilterBase
    ITKSmoothing
    ITKMesh
    ITKIOImageBase
    ITKIOGDCM
  PRIVATE_DEPENDS
    ITKEigen3
    ITKGDCM
    ITKDCMTK
    ITKZLIB
  COMPILE_DEPENDS
    ITKImageGradient
    ITKImageIntensity
    ITKThresholding
    ITKLabelMap
    ITKConnectedComponents
    ITKBinaryMathematicalMorphology
    ITKDistanceMap
    ITKImageGrid
    ITKImageSources
  TEST_DEPENDS
    ITKGoogleTest
    ITKIONRRD
    ITKIOMeta
    ITKIONIFTI
    ITKZLIB
  DESCRIPTION
    "${DOCUMENTATION}"
  EXCLUDE_FROM_DEFAULT
)
