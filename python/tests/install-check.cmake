# Installs the project into a fresh prefix and imports the installed linesofcurvature package from a
# neutral folder (so neither the build tree nor the sources can shadow it); run by CTest.
# Arguments: -DBUILD_DIR= -DPREFIX= -DPYTHON= -DPACKAGE_DIR= (the package's folder relative to the prefix).
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX}
  RESULT_VARIABLE installed OUTPUT_QUIET)
if(NOT installed EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${installed})")
endif()
set(ENV{PYTHONPATH} ${PREFIX}/${PACKAGE_DIR})
execute_process(COMMAND ${PYTHON} -P -c
  "import linesofcurvature as loc, numpy as np; assert loc.__file__.startswith('${PREFIX}'), loc.__file__; r = loc.curvature(np.zeros((4, 4, 4)), [[1, 1, 1]]); assert r['status'][0] == 'flat'; print('installed package at', loc.__file__)"
  WORKING_DIRECTORY ${PREFIX} RESULT_VARIABLE imported)
if(NOT imported EQUAL 0)
  message(FATAL_ERROR "the installed package does not import (${imported})")
endif()
