cmake_minimum_required(VERSION 3.20)
project(graze VERSION 0.1.0 LANGUAGES CXX)

# Release unless told otherwise: CGAL warns (and is slow) in Debug.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRAZE_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(GRAZE_BUILD_BENCH "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

find_package(PkgConfig REQUIRED)
pkg_check_modules(GRAZE_GMPXX REQUIRED IMPORTED_TARGET gmpxx)
pkg_check_modules(GRAZE_MPFR REQUIRED IMPORTED_TARGET mpfr)
find_package(CGAL 5.5 REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)

# The floating-point model is part of the experiment: no fast-math, no silent
# FMA contraction (a routine that wants an FMA calls std::fma), C++20.
add_library(graze_fpmodel INTERFACE)
add_library(graze::fpmodel ALIAS graze_fpmodel)
target_compile_features(graze_fpmodel INTERFACE cxx_std_20)
target_compile_options(graze_fpmodel INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off -fno-fast-math -Wall -Wextra>)

# float/: header-only templates on the scalar type.
add_library(graze_float INTERFACE)
add_library(graze::float ALIAS graze_float)
target_include_directories(graze_float INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(graze_float INTERFACE graze::fpmodel glm::glm)

# exact/: the oracle. The only place that includes CGAL, in few units, behind
# an interface of plain structs (exact/oracle.hpp).
add_library(graze_exact STATIC
  exact/quadric.cpp
  exact/polyhedron.cpp
  exact/polygon.cpp
  exact/intermediates.cpp
  exact/numbers.cpp)
add_library(graze::exact ALIAS graze_exact)
target_include_directories(graze_exact PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(graze_exact
  PUBLIC graze::fpmodel
  PRIVATE CGAL::CGAL PkgConfig::GRAZE_GMPXX PkgConfig::GRAZE_MPFR)

# src/ + fuzz/ generators: the model, case I/O, registry, metrics, runner.
add_library(graze_core STATIC
  src/case.cpp
  src/hexfloat.cpp
  src/registry.cpp
  src/metrics.cpp
  src/runner.cpp
  src/replay.cpp
  src/diff.cpp
  fuzz/rng.cpp
  fuzz/generators.cpp
  fuzz/generators_polyhedron.cpp
  fuzz/generators_polygon.cpp
  fuzz/search.cpp)
add_library(graze::core ALIAS graze_core)
target_include_directories(graze_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(graze_core PUBLIC graze::float graze::exact nlohmann_json::nlohmann_json)

add_executable(graze src/main.cpp)
target_link_libraries(graze PRIVATE graze::core CLI11::CLI11)

if(GRAZE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
