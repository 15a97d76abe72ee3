# Builds the LinesOfCurvature module against an installed ITK that has no
# ITKModuleExternal.cmake (Debian's ITK 5.2).  itk-module.cmake stays the single list of
# dependencies: it is read here by a local itk_module() that records its arguments.  The
# few macros the module's own CMake files call (CreateGoogleTestDriver, itk_add_test) are
# defined with the meaning ITK gives them, and loc_add_module_library makes each of the
# module's two libraries (src/CMakeLists.txt).

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(CTest)

set(itk-module LinesOfCurvature)

macro(itk_module _name)
  cmake_parse_arguments(_lm "ENABLE_SHARED;EXCLUDE_FROM_DEFAULT" ""
    "DEPENDS;PRIVATE_DEPENDS;COMPILE_DEPENDS;TEST_DEPENDS;DESCRIPTION;FACTORY_NAMES" ${ARGN})
  set(${_name}_DEPENDS ${_lm_DEPENDS})
  set(${_name}_PRIVATE_DEPENDS ${_lm_PRIVATE_DEPENDS})
  set(${_name}_COMPILE_DEPENDS ${_lm_COMPILE_DEPENDS})
  set(${_name}_TEST_DEPENDS ${_lm_TEST_DEPENDS})
endmacro()
include(${CMAKE_CURRENT_SOURCE_DIR}/itk-module.cmake)

# ITKGoogleTest is a module of ITK's own build; an installed ITK uses the system GoogleTest.
set(_loc_itk_test_modules ${LinesOfCurvature_TEST_DEPENDS})
list(REMOVE_ITEM _loc_itk_test_modules ITKGoogleTest)

set(LinesOfCurvature_ITK_MODULES
  ${LinesOfCurvature_DEPENDS} ${LinesOfCurvature_PRIVATE_DEPENDS} ${LinesOfCurvature_COMPILE_DEPENDS})
find_package(ITK 5.2 REQUIRED COMPONENTS ${LinesOfCurvature_ITK_MODULES} ${_loc_itk_test_modules})
# The curvature library links its DEPENDS (and ITK's header-only Eigen) and nothing else; itk_module_config
# (ITK's ITKModuleAPI.cmake) gives their libraries and include folders with their own dependencies.
set(LinesOfCurvature_CORE_ITK_MODULES ${LinesOfCurvature_DEPENDS} ITKEigen3)
itk_module_config(_loc_core ${LinesOfCurvature_CORE_ITK_MODULES})
include(${ITK_USE_FILE})

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_RUNTIME_OUTPUT_DIRECTORY)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()
if(NOT CMAKE_LIBRARY_OUTPUT_DIRECTORY)
  set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
endif()
find_program(LOC_CCACHE ccache)
if(LOC_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${LOC_CCACHE})
endif()
add_compile_options(-Wall -Wextra)

set(LinesOfCurvature_INSTALL_INCLUDE_DIR ${CMAKE_INSTALL_INCLUDEDIR}/LinesOfCurvature)
set(LinesOfCurvature_INSTALL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/LinesOfCurvature)

# loc_add_module_library(<name> <sources...>): a library of the module, with the export header
# <name>Export.h (its <name>_EXPORT macro, as ITK's module machinery writes it), the include folders of the
# areas it uses, installation and export.  The curvature library (LinesOfCurvature) sees include/Core and
# links the ITK modules of its DEPENDS; the CAD library also sees include/CAD and links every module found.
macro(loc_add_module_library _name)
  add_library(${_name} ${ARGN})
  include(GenerateExportHeader)
  generate_export_header(${_name} EXPORT_FILE_NAME ${PROJECT_BINARY_DIR}/include/${_name}Export.h
    EXPORT_MACRO_NAME ${_name}_EXPORT)
  install(FILES ${PROJECT_BINARY_DIR}/include/${_name}Export.h DESTINATION ${LinesOfCurvature_INSTALL_INCLUDE_DIR})
  target_include_directories(${_name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include/Core>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${LinesOfCurvature_INSTALL_INCLUDE_DIR}>)
  if("${_name}" STREQUAL "LinesOfCurvature")
    target_include_directories(${_name} SYSTEM PUBLIC ${_loc_core_INCLUDE_DIRS})
    target_link_libraries(${_name} PUBLIC ${_loc_core_LIBRARIES})
    set(_loc_export LinesOfCurvatureTargets)
  else()
    target_include_directories(${_name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include/CAD>)
    target_include_directories(${_name} SYSTEM PUBLIC ${ITK_INCLUDE_DIRS})
    target_link_libraries(${_name} PUBLIC ${ITK_LIBRARIES})
    set(_loc_export LinesOfCurvatureCADTargets)
  endif()
  set_target_properties(${_name} PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  install(TARGETS ${_name} EXPORT ${_loc_export}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endmacro()

# CreateGoogleTestDriver(<kit> <libraries> <sources>): one GoogleTest executable
# <kit>GTestDriver whose tests are registered with CTest one by one.
macro(CreateGoogleTestDriver _kit _libs _sources)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(${_kit}GTestDriver ${_sources})
  target_link_libraries(${_kit}GTestDriver ${_libs} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${_kit}GTestDriver DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endmacro()

# itk_module_test(): in ITK's machinery it sets up the module's test libraries; here they are set below.
macro(itk_module_test)
endmacro()

# itk_add_test(NAME <name> COMMAND <command...>): a plain CTest test.
function(itk_add_test)
  add_test(${ARGN})
endfunction()

set(LinesOfCurvature-Test_LIBRARIES LinesOfCurvature LinesOfCurvatureCAD)

add_subdirectory(src)
# Both areas' headers are installed side by side into one folder, as ITK installs a module's headers.
install(DIRECTORY include/Core/ include/CAD/ DESTINATION ${LinesOfCurvature_INSTALL_INCLUDE_DIR}
  FILES_MATCHING PATTERN "*.h" PATTERN "*.hxx")

# One export file per library: find_package(LinesOfCurvature COMPONENTS Core) loads only the first.
install(EXPORT LinesOfCurvatureTargets NAMESPACE LinesOfCurvature::
  DESTINATION ${LinesOfCurvature_INSTALL_CMAKE_DIR})
install(EXPORT LinesOfCurvatureCADTargets NAMESPACE LinesOfCurvature::
  DESTINATION ${LinesOfCurvature_INSTALL_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/LinesOfCurvatureConfig.cmake.in
  ${PROJECT_BINARY_DIR}/LinesOfCurvatureConfig.cmake
  INSTALL_DESTINATION ${LinesOfCurvature_INSTALL_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/LinesOfCurvatureConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/LinesOfCurvatureConfig.cmake
  ${PROJECT_BINARY_DIR}/LinesOfCurvatureConfigVersion.cmake
  DESTINATION ${LinesOfCurvature_INSTALL_CMAKE_DIR})

option(LinesOfCurvature_BUILD_EXAMPLES "Build the polyp-cad command-line program (needs VTK)" ON)
if(LinesOfCurvature_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(BUILD_TESTING)
  add_subdirectory(test)
endif()

# The pybind11 Python package (python/): on when pybind11 and a Python 3 with NumPy are found.
option(LinesOfCurvature_BUILD_PYTHON "Build the linesofcurvature Python package (pybind11)" ON)
if(LinesOfCurvature_BUILD_PYTHON AND EXISTS ${PROJECT_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()
