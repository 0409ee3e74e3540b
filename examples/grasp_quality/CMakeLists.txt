# A program that uses the installed tactigrasp package:
#   cmake -S examples/grasp_quality -B build-example -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-example && build-example/grasp_quality [object]
cmake_minimum_required(VERSION 3.22)
project(grasp_quality LANGUAGES CXX)

find_package(tactigrasp REQUIRED)

add_executable(grasp_quality main.cpp)
target_link_libraries(grasp_quality PRIVATE tactigrasp::tactigrasp)
# Where to look for the hand and the objects unless TACTIGRASP_DATA_DIR says otherwise:
# the data directory of the install find_package found.
target_compile_definitions(grasp_quality PRIVATE TACTIGRASP_DATA_HINT="${tactigrasp_DATA_DIR}")
