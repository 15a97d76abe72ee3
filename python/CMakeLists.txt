# The `linesofcurvature` Python package: pybind11 bindings over the module's library, built against the
# same (Debian) ITK.  Added from src/cmake/LinesOfCurvatureStandalone.cmake when pybind11 and a Python 3
# interpreter with NumPy are found.  The interpreter is Debian's /usr/bin/python3 unless Python_EXECUTABLE
# names another one (the pyenv python3 first on PATH here has no NumPy).
#
# Build tree:  PYTHONPATH=<build>/python python3 -c "import linesofcurvature"
# Install:     <prefix>/${LinesOfCurvature_PYTHON_INSTALL_DIR}/linesofcurvature

if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the linesofcurvature package")
endif()
find_package(Python 3.7 COMPONENTS Interpreter Development.Module)
if(NOT Python_FOUND)
  message(STATUS "linesofcurvature Python package: off (no Python 3 interpreter with development files)")
  return()
endif()
execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy" RESULT_VARIABLE _loc_numpy OUTPUT_QUIET ERROR_QUIET)
if(NOT _loc_numpy EQUAL 0)
  message(STATUS "linesofcurvature Python package: off (${Python_EXECUTABLE} has no numpy)")
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "linesofcurvature Python package: off (pybind11 not found)")
  return()
endif()
message(STATUS "linesofcurvature Python package: on (${Python_EXECUTABLE}, pybind11 ${pybind11_VERSION})")

set(LOC_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/linesofcurvature)
pybind11_add_module(_linesofcurvature MODULE NO_EXTRAS linesofcurvature_module.cxx)
target_link_libraries(_linesofcurvature PRIVATE LinesOfCurvatureCAD)
set_target_properties(_linesofcurvature PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${LOC_PYTHON_PACKAGE_DIR})
# The pure-Python part is copied beside the compiled module, so the build tree's python/ folder is importable.
configure_file(linesofcurvature/__init__.py ${LOC_PYTHON_PACKAGE_DIR}/__init__.py COPYONLY)

set(LinesOfCurvature_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages"
  CACHE STRING "Where the linesofcurvature package is installed, relative to the prefix")
# Relative RPATH: the installed module finds the installed libraries of the module whatever the prefix.
file(RELATIVE_PATH _loc_rpath /prefix/${LinesOfCurvature_PYTHON_INSTALL_DIR}/linesofcurvature /prefix/${CMAKE_INSTALL_LIBDIR})
set_target_properties(_linesofcurvature PROPERTIES INSTALL_RPATH "$ORIGIN/${_loc_rpath}")
install(TARGETS _linesofcurvature LIBRARY DESTINATION ${LinesOfCurvature_PYTHON_INSTALL_DIR}/linesofcurvature)
install(FILES linesofcurvature/__init__.py DESTINATION ${LinesOfCurvature_PYTHON_INSTALL_DIR}/linesofcurvature)

if(BUILD_TESTING)
  # unittest (pytest is not installed here); the tests find the command-line program and the test-volume
  # writer through the environment.
  set(_loc_python_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "LOC_TEST_WORKDIR=${CMAKE_CURRENT_BINARY_DIR}/work")
  if(TARGET polyp-cad)
    list(APPEND _loc_python_env "LOC_POLYP_CAD=$<TARGET_FILE:polyp-cad>")
  endif()
  if(TARGET itkMakeTestVolume)
    list(APPEND _loc_python_env "LOC_MAKE_TEST_VOLUME=$<TARGET_FILE:itkMakeTestVolume>")
  endif()
  itk_add_test(NAME pythonLinesOfCurvature
    COMMAND ${Python_EXECUTABLE} -m unittest discover -v -s ${CMAKE_CURRENT_SOURCE_DIR}/tests -p "test_*.py")
  itk_add_test(NAME pythonReadmeExample
    COMMAND ${Python_EXECUTABLE} -P ${CMAKE_CURRENT_SOURCE_DIR}/README-example.py)
  # The installed package: installed into a fresh prefix, imported from there (not from the build tree).
  itk_add_test(NAME pythonInstalledPackage
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install-test
      -DPYTHON=${Python_EXECUTABLE} -DPACKAGE_DIR=${LinesOfCurvature_PYTHON_INSTALL_DIR}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/install-check.cmake)
  set_tests_properties(pythonLinesOfCurvature pythonReadmeExample PROPERTIES
    ENVIRONMENT "${_loc_python_env}" LABELS python)
  set_tests_properties(pythonInstalledPackage PROPERTIES LABELS python)
endif()
