# A downstream project that uses the installed LinesOfCurvature package.
cmake_minimum_required(VERSION 3.16.3)
project(LinesOfCurvatureConsumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(LinesOfCurvature REQUIRED)
add_executable(consumer consumer.cxx)
target_link_libraries(consumer LinesOfCurvature::LinesOfCurvature)
