# The module's single list of dependencies. It is read by ITK's own module
# machinery (inside an ITK source tree or through ITKModuleExternal) and, for an
# installed ITK without that machinery (Debian's 5.2), by
# cmake/LinesOfCurvatureStandalone.cmake.

# The module's description for ITK's module list: one sentence (the README holds semicolons, which CMake would
# split into arguments of itk_module).
set(DOCUMENTATION "Lines of curvature on iso-surfaces and meshes (principal curvatures and directions from Gaussian \
derivatives, curvature-controlled seeding, Normal Vector Voting), and computer-aided detection of colonic polyps in \
CT colonography built on them: DICOM reading, lumen, electronic cleansing, candidates, features, scoring, study.")

#
# The module builds two libraries (src/CMakeLists.txt): LinesOfCurvature, the curvature library, and
# LinesOfCurvatureCAD, the CT-colonography CAD built on it.  DEPENDS are the curvature library's public
# dependencies, and all that a program using only it links.  PRIVATE_DEPENDS and COMPILE_DEPENDS are the
# CAD library's (ITKEigen3 is header-only and used by both): DICOM input and output, compression, and the
# segmentation filters.  No header of either library includes a header of a PRIVATE_DEPENDS module.
itk_module(LinesOfCurvature
  ENABLE_SHARED
  DEPENDS
    ITKCommon
    ITKImageFeature
    ITKImageGradient
    ITKImageFilterBase
    ITKSmoothing
    ITKMesh
  PRIVATE_DEPENDS
    ITKEigen3
    ITKIOImageBase
    ITKIOGDCM
    ITKGDCM
    ITKDCMTK
    ITKZLIB
  COMPILE_DEPENDS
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
    ITKIOImageBase
    ITKIOGDCM
    ITKGDCM
    ITKIONRRD
    ITKIOMeta
    ITKIONIFTI
    ITKZLIB
  DESCRIPTION
    "${DOCUMENTATION}"
  EXCLUDE_FROM_DEFAULT
)
