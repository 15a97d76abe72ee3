# ITK Python wrapping of the module (used when the module is built inside an ITK build with
# ITK_WRAP_PYTHON on; Debian's ITK has no wrapping, so these files cannot be exercised here).
#
# Wrapped (3-D; pixel types as ITK wraps them): PrincipalCurvatureImageFilter, ShapeIndexImageFilter,
# CurvednessImageFilter, ColonPhantomImageSource, CurvatureStreamlineSource + StreamlineSet,
# PolypCandidateDetector, PolypCandidateFeatureCalculator, PolypCadFilter.  Plain structs and std::vector
# results (streamline points, candidate lists, CAD results) have no ITK-wrapped type; the pybind11 package
# in python/ returns those as NumPy arrays and dicts.  wrapping/test/ holds the Python tests.
itk_wrap_module(LinesOfCurvature)
# StreamlineSet is used by the streamline source and the feature calculator: wrap it first.
set(WRAPPER_SUBMODULE_ORDER itkStreamlineSet)
itk_auto_load_submodules()
itk_end_wrap_module()
