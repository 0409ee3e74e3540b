cmake_minimum_required(VERSION 3.22)
project(tactigrasp VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(TG_BUILD_TESTS "Build the GoogleTest suites" ON)
option(TG_BUILD_BENCH "Build the benchmarks in bench/" ON)

# ---- dependencies (Debian packages, see cmake/install-deps.sh) ----------------------
# The libraries' list is shared with the package config (cmake/tactigraspDependencies.cmake).
list(PREPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
macro(tg_dependency)
  find_package(${ARGV} REQUIRED)
endmacro()
macro(tg_pkg_config prefix module)
  pkg_check_modules(${prefix} REQUIRED IMPORTED_TARGET ${module})
endmacro()
# MPI is optional: found (Debian's libopenmpi-dev), the batch commands shard their work over
# the ranks of `mpirun -np N` (src/core/ranks.cpp, docs/cluster.md); without it they run as
# one process.
# MPI's C API from C++ (the CXX component, without MPI's deprecated C++ bindings), which a
# consumer of the package finds in a C++-only project too.
set(MPI_CXX_SKIP_MPICXX TRUE)
find_package(MPI COMPONENTS CXX QUIET)
option(TG_WITH_MPI "Shard the batch commands over MPI ranks (needs an MPI library)" ${MPI_CXX_FOUND})
include(cmake/tactigraspDependencies.cmake)
find_package(CLI11 REQUIRED)  # the command line only
add_library(tg_libsvm INTERFACE)
target_link_libraries(tg_libsvm INTERFACE libsvm::libsvm)

set(TG_WARNINGS -Wall -Wextra -Wpedantic)

# Sanitizers for the whole build (library, tests, CLI): e.g. -DTG_SANITIZE=address,undefined
# (`make test-asan`). Any report aborts the process (no recovery), so ctest sees a failure.
set(TG_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for every target (empty: none)")
# libFuzzer targets in fuzz/ (clang only): the library gets ASan+UBSan and the fuzzer's
# coverage instrumentation; `make fuzz` builds and runs them.
option(TG_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
if(TG_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TG_BUILD_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang)")
  endif()
  if(TG_SANITIZE STREQUAL "")
    set(TG_SANITIZE address,undefined)
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(NOT TG_SANITIZE STREQUAL "")
  add_compile_options(-fsanitize=${TG_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${TG_SANITIZE})
endif()

# tg_module(NAME DEPS ...): a static library from src/NAME/*.cpp with the public headers
# in include/tactigrasp/NAME/. Modules may only depend on those before them (DESIGN.md).
set(TG_MODULES "")
function(tg_module name)
  cmake_parse_arguments(M "" "" "DEPS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  if(NOT srcs)
    message(STATUS "module ${name}: no sources yet, skipped")
    return()
  endif()
  add_library(tg_${name} STATIC ${srcs})
  target_include_directories(tg_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(tg_${name} PUBLIC ${M_DEPS})
  target_compile_options(tg_${name} PRIVATE ${TG_WARNINGS})
  set_target_properties(tg_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  set(TG_MODULES ${TG_MODULES} tg_${name} PARENT_SCOPE)
endfunction()

tg_module(core      DEPS Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json SQLite::SQLite3 OpenMP::OpenMP_CXX)
# Wrench-space quality works on wrench sets alone: no hand, mesh or collision library.
tg_module(quality   DEPS tg_core)
tg_module(geometry  DEPS tg_core)
tg_module(hand      DEPS tg_geometry urdfdom::urdfdom_model)
tg_module(collision DEPS tg_hand fcl)
tg_module(sim       DEPS tg_collision tg_quality)
tg_module(physics   DEPS tg_sim PkgConfig::ODE)
# Learning labels grasps with the wrench-space quality, and the planner scores with it.
tg_module(learning  DEPS tg_sim tg_libsvm xgboost::xgboost)
tg_module(planning  DEPS tg_sim NLopt::nlopt Ceres::ceres)
# The experience database's query side indexes bag-of-words features; it needs no optimiser.
tg_module(experience DEPS tg_learning)
# The closed loop of the paper's Fig. 2 joins experience, planning and the lift test.
tg_module(pipeline  DEPS tg_experience tg_planning tg_physics)
# Datasets, the experience builder (Algorithm 2), every experiment and benchmark.
tg_module(experiments DEPS tg_pipeline)
# The 3-D viewer pages (one HTML file each) of grasps, patches, plans, lifts and trials.
tg_module(viz DEPS tg_experiments)
if(TG_WITH_MPI)
  target_link_libraries(tg_core PRIVATE MPI::MPI_CXX)
  target_compile_definitions(tg_core PRIVATE TG_HAVE_MPI)
endif()
# CGAL is a private dependency of geometry (mesh I/O) so its heavy headers stay there.
target_link_libraries(tg_geometry PRIVATE CGAL::CGAL)

add_library(tactigrasp INTERFACE)
target_link_libraries(tactigrasp INTERFACE ${TG_MODULES})
target_compile_features(tactigrasp INTERFACE cxx_std_20)  # the public headers are C++20
add_library(tactigrasp::tactigrasp ALIAS tactigrasp)

# ---- the command-line tool -----------------------------------------------------------
# The commands in a static library of their own, apart from main().
file(GLOB cli_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.cpp)
list(FILTER cli_srcs EXCLUDE REGEX "/main\\.cpp$")
add_library(tg_cli STATIC ${cli_srcs})
target_link_libraries(tg_cli PUBLIC tactigrasp::tactigrasp CLI11::CLI11)
target_include_directories(tg_cli PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_options(tg_cli PRIVATE ${TG_WARNINGS})
add_executable(tactigrasp_cli ${PROJECT_SOURCE_DIR}/src/cli/main.cpp)
set_target_properties(tactigrasp_cli PROPERTIES OUTPUT_NAME tactigrasp)
target_link_libraries(tactigrasp_cli PRIVATE tg_cli)
target_compile_options(tactigrasp_cli PRIVATE ${TG_WARNINGS})

# ---- the Python package (python/): pybind11 for Debian's /usr/bin/python3, whatever python3
# comes first on PATH (its numpy and pytest are the ones the package is built and tested with).
set(TG_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter the bindings are built for and tested with")
set(Python_EXECUTABLE ${TG_PYTHON})
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
option(TG_BUILD_PYTHON "Build the Python package (needs pybind11-dev, python3-dev)" ${pybind11_FOUND})

# MuJoCo is optional and for validation only: found (Debian's libmujoco-dev), the lift test's
# scene is rebuilt in it (bench/mujoco_scene.cpp) for the cross-check of the ODE lift test
# (bench/mujoco_crosscheck.cpp, tests/mujoco); the product keeps ODE.
find_package(mujoco QUIET)
option(TG_WITH_MUJOCO "Build the MuJoCo cross-check of the lift test (needs libmujoco-dev)" ${mujoco_FOUND})
if(TG_WITH_MUJOCO)
  find_package(mujoco REQUIRED)
  add_library(tg_mujoco_scene STATIC bench/mujoco_scene.cpp)
  target_link_libraries(tg_mujoco_scene PUBLIC tactigrasp::tactigrasp mujoco::mujoco PRIVATE CGAL::CGAL)
  target_include_directories(tg_mujoco_scene PUBLIC ${PROJECT_SOURCE_DIR}/bench)
  target_compile_options(tg_mujoco_scene PRIVATE ${TG_WARNINGS})
endif()

if(TG_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(TG_BUILD_FUZZ OR TG_BUILD_TESTS)
  add_subdirectory(fuzz)  # after tests: the replay tests need enable_testing()
endif()
if(TG_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# The data directory in the build tree, the install and the exported package.
include(cmake/package.cmake)
if(TG_BUILD_PYTHON)
  add_subdirectory(python)  # after package.cmake: the package finds the data directory
endif()
