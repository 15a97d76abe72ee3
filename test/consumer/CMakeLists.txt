# A downstream project that uses the whole installed LinesOfCurvature package: the curvature library and
# the CT-colonography CAD library.
cmake_minimum_required(VERSION 3.16.3)
project(LinesOfCurvatureConsumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(LinesOfCurvature REQUIRED)
add_executable(consumer consumer.cxx)
target_link_libraries(consumer LinesOfCurvature::LinesOfCurvatureCAD)
