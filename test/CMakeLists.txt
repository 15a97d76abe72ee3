itk_module_test()

# One GoogleTest driver for the module's C++ tests: few heavy translation units, one link.
set(LinesOfCurvatureGTests
  itkSurfaceCurvatureMathGTest.cxx
  itkPrincipalCurvatureImageFilterGTest.cxx
  itkIsoSurfaceEvaluatorGTest.cxx
  )
CreateGoogleTestDriver(LinesOfCurvature "${LinesOfCurvature-Test_LIBRARIES}" "${LinesOfCurvatureGTests}")
