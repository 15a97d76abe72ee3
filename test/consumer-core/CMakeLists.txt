# A downstream project that uses only the curvature library of the installed LinesOfCurvature package:
# it must configure, build and link without GDCM, DCMTK or the CAD library (test/consumer/run.sh checks
# the link line and the program's shared libraries).
cmake_minimum_required(VERSION 3.16.3)
project(LinesOfCurvatureCoreConsumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(LinesOfCurvature REQUIRED COMPONENTS Core)
add_executable(consumer-core consumer.cxx)
target_link_libraries(consumer-core LinesOfCurvature::LinesOfCurvature)
