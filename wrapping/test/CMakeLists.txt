# Python tests of the ITK wrapping (run by an ITK Python build: itk_end_wrap_module adds this folder when
# BUILD_TESTING is on).  Debian's ITK has no wrapping, so they cannot run here; the pybind11 package's tests
# (python/tests) are what this project's test command runs.  The scripts make their own analytic volumes.
itk_python_expression_add_test(NAME itkPrincipalCurvatureImageFilterPythonNew
  EXPRESSION "f = itk.PrincipalCurvatureImageFilter.New()")
itk_python_expression_add_test(NAME itkCurvatureStreamlineSourcePythonNew
  EXPRESSION "s = itk.CurvatureStreamlineSource.New()")
itk_python_expression_add_test(NAME itkPolypCandidateFeatureCalculatorPythonNew
  EXPRESSION "c = itk.PolypCandidateFeatureCalculator.New()")

list(FIND ITK_WRAP_IMAGE_DIMS 3 _loc_has_3d)
if(_loc_has_3d GREATER -1)
  itk_python_add_test(NAME itkPrincipalCurvatureImageFilterPythonSphere
    COMMAND principal_curvature_test.py 10.0)
  itk_python_add_test(NAME itkCurvatureStreamlineSourcePythonTorus
    COMMAND curvature_streamline_source_test.py)
  itk_python_add_test(NAME itkColonPhantomImageSourcePython
    COMMAND colon_phantom_test.py ${ITK_TEST_OUTPUT_DIR}/LinesOfCurvaturePhantomTruth.json)
endif()
