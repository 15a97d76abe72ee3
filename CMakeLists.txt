cmake_minimum_required(VERSION 3.16.3)
# C is enabled as well as C++: ITK's exported configuration probes C compilers.
project(LinesOfCurvature VERSION 0.1.0 LANGUAGES C CXX)

# The module's two libraries (src/CMakeLists.txt) and the folders of its two areas' headers.
set(LinesOfCurvature_LIBRARIES LinesOfCurvature LinesOfCurvatureCAD)
set(LinesOfCurvature_INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include/Core ${CMAKE_CURRENT_SOURCE_DIR}/include/CAD)

if(NOT ITK_SOURCE_DIR)
  find_package(ITK 5.2 REQUIRED)
  list(APPEND CMAKE_MODULE_PATH ${ITK_CMAKE_DIR})
  if(EXISTS "${ITK_CMAKE_DIR}/ITKModuleExternal.cmake")
    # An ITK build tree (or an install that ships the remote-module machinery).
    include(ITKModuleExternal)
  else()
    # An installed ITK without ITKModuleExternal (Debian's libinsighttoolkit5-dev):
    # our own small driver (src/cmake/) reads itk-module.cmake and defines the few macros used below.
    include(${CMAKE_CURRENT_SOURCE_DIR}/src/cmake/LinesOfCurvatureStandalone.cmake)
  endif()
else()
  # Inside an ITK source tree, as a remote module.
  set(ITK_DIR ${CMAKE_BINARY_DIR})
  itk_module_impl()
endif()
