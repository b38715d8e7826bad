cmake_minimum_required(VERSION 3.20)
project(graze VERSION 0.2.0 LANGUAGES C CXX)

# Release unless told otherwise: CGAL warns (and is slow) in Debug.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRAZE_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(GRAZE_BUILD_BENCH "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(GRAZE_FUZZ "Build the libFuzzer harnesses (clang; see fuzz/build.sh)" OFF)
option(GRAZE_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer (bootstrap.sh test runs the suite so)" OFF)
if(GRAZE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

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
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)

# The floating-point model is part of the experiment: no fast-math, no silent
# FMA contraction (a routine that wants an FMA calls std::fma), C++20.
add_library(graze_fpmodel INTERFACE)
add_library(graze::fpmodel ALIAS graze_fpmodel)
target_compile_features(graze_fpmodel INTERFACE cxx_std_20)
target_compile_options(graze_fpmodel INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off -fno-fast-math -Wall -Wextra>)
# GCC 12.2's SLP vectorizer at -O3 miscompiles (double)(float)x over an
# array of three-double points: the last points' x and y are left unrounded
# (66 points: points 64 and 65), so a mesh case's f32 inputs, and the exact
# reference computed on them, were not what an f32 routine saw. Checked by
# running the pattern at configure time with the build's flags; where it
# fails, SLP vectorization is off for everything graze builds.
include(CheckCXXSourceRuns)
set(CMAKE_REQUIRED_FLAGS "-O3 -ffp-contract=off -fno-fast-math")
check_cxx_source_runs([=[
  #include <array>
  #include <vector>
  __attribute__((noinline)) void round_all(std::vector<std::array<double, 3>>& w) {
    for (auto& v : w)
      for (double& x : v) x = static_cast<double>(static_cast<float>(x));
  }
  int main() {
    std::vector<std::array<double, 3>> w(66);
    for (int i = 0; i < 66; ++i)
      for (int k = 0; k < 3; ++k) w[i][k] = -0x1.d77d0a3fcf4fp+0 * (1 + i * 0.001 + k * 0.0001);
    round_all(w);
    for (const auto& v : w)
      for (double x : v)
        if (static_cast<double>(static_cast<float>(x)) != x) return 1;
    return 0;
  }]=] GRAZE_SLP_ROUNDS_RIGHT)
unset(CMAKE_REQUIRED_FLAGS)
if(NOT GRAZE_SLP_ROUNDS_RIGHT AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  message(STATUS "graze: this GCC's SLP vectorizer leaves values of (double)(float)x loops unrounded: -fno-tree-slp-vectorize")
  target_compile_options(graze_fpmodel INTERFACE -fno-tree-slp-vectorize)
endif()

# float/: header-only templates on the scalar type.
add_library(graze_float INTERFACE)
add_library(graze::float ALIAS graze_float)
target_include_directories(graze_float INTERFACE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(graze_float INTERFACE graze::fpmodel glm::glm)

# exact/: the oracle. The only place that includes CGAL, in few units, behind
# an interface of plain structs (exact/oracle.hpp).
add_library(graze_exact STATIC
  exact/quadric.cpp
  exact/polyhedron.cpp
  exact/polygon.cpp
  exact/polygon_filtered.cpp
  exact/mesh.cpp
  exact/mesh_index.cpp
  exact/plane.cpp
  exact/implicit.cpp
  exact/mesh_file.cpp
  exact/intermediates.cpp
  exact/numbers.cpp
  exact/affine.cpp
  exact/real.cpp
  exact/filter.cpp
  exact/predicates.cpp
  exact/point_in_polygon.cpp)
add_library(graze::exact ALIAS graze_exact)
# The filters' error-free products (exact/filter.hpp: 2Prod) by one fused
# multiply-add where the machine that builds graze has the instruction (it
# runs where it is built: bootstrap.sh), by Dekker's splitting elsewhere;
# both are exact, so every answer is the same, and the FMA is only ever the
# explicit one (-ffp-contract=off stays). Measured: the filtered sphere and
# quadric oracles some 20% faster (README, benchmarks). GRAZE_FMA=OFF
# builds the portable form.
set(CMAKE_REQUIRED_FLAGS -mfma)
check_cxx_source_runs([=[
  int main() {
    volatile double a = 1 + 0x1p-30, b = 1 - 0x1p-30;
    const double p = a * b;
    return __builtin_fma(a, b, -p) == -0x1p-60 ? 0 : 1;
  }]=] GRAZE_HOST_HAS_FMA)
unset(CMAKE_REQUIRED_FLAGS)
option(GRAZE_FMA "The filters' 2Prod by the FMA instruction (default: when the build machine has it)" ${GRAZE_HOST_HAS_FMA})
if(GRAZE_FMA)
  target_compile_options(graze_exact PRIVATE -mfma)
endif()
target_include_directories(graze_exact PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(graze_exact
  PUBLIC graze::fpmodel
  PRIVATE CGAL::CGAL PkgConfig::GRAZE_GMPXX PkgConfig::GRAZE_MPFR)

# The layers, each a library that links only the ones below it, so that a
# call from a layer into one above it is a link error (and
# tests/layers/check_includes.sh makes an include upwards a test failure):
#   graze_model     src/      cases, the families, the routine registry,
#                             one case evaluated (oracle, routines, judgement)
#   graze_gen       gen/      generators (registered under their family's
#                             name), transforms, the RNG, search and shrink
#   graze_campaign  campaign/ runs, figures, the store, shards, diff, replay
#   graze_host      host/     the plugin host and worker protocol (beside the
#                             campaign: it links the model only)
#   graze_report    reports/  reports from summaries and the store
#   graze::core     all of them, for the executable, the harnesses and tests
add_library(graze_model STATIC
  src/families/quadratic.cpp
  src/families/sphere.cpp
  src/families/quadric.cpp
  src/families/polygon.cpp
  src/families/mesh.cpp
  src/families/polyhedron.cpp
  src/families/box.cpp
  src/families/point_in_polygon.cpp
  src/families/plane.cpp
  src/families/scene.cpp
  src/families/spawn.cpp
  src/families/implicit.cpp
  src/families/strategies.cpp
  src/families/family_list.cpp
  src/case.cpp
  src/hexfloat.cpp
  src/routines.cpp
  src/judgement.cpp
  src/evaluate.cpp)
target_include_directories(graze_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(graze_model PUBLIC graze::float graze::exact nlohmann_json::nlohmann_json Threads::Threads)

add_library(graze_gen STATIC
  gen/rng.cpp
  gen/generators.cpp
  gen/generators_quadric.cpp
  gen/generators_polygon.cpp
  gen/generators_polyhedron.cpp
  gen/generators_box.cpp
  gen/generators_pip.cpp
  gen/generators_plane.cpp
  gen/generators_scene.cpp
  gen/generators_implicit.cpp
  gen/transforms.cpp
  gen/search.cpp)
target_link_libraries(graze_gen PUBLIC graze_model)

add_library(graze_campaign STATIC
  campaign/stats.cpp
  campaign/stats_serialise.cpp
  campaign/runner.cpp
  campaign/replay.cpp
  campaign/diff.cpp
  campaign/shard.cpp
  campaign/store.cpp
  campaign/reproducers.cpp)
target_link_libraries(graze_campaign PUBLIC graze_gen SQLite::SQLite3)

add_library(graze_host STATIC host/fpenv.cpp host/library.cpp host/wire.cpp host/worker.cpp host/plugin.cpp)
# Workers in other languages (workers/python, workers/js: docs/protocol.md)
# find the reference modules here.
set_source_files_properties(host/plugin.cpp PROPERTIES COMPILE_DEFINITIONS "GRAZE_WORKERS_DIR=\"${PROJECT_SOURCE_DIR}/workers\"")
target_link_libraries(graze_host PUBLIC graze_model ${CMAKE_DL_LIBS})

add_library(graze_report STATIC
  reports/report.cpp
  reports/table.cpp
  reports/overview.cpp)
target_link_libraries(graze_report PUBLIC graze_campaign)
# GCC 12 at -O3 warns of an overlapping memcpy inside std::string's own
# replace, inlined into the table writer's appends (-Wrestrict, GCC bug
# 105329, a false positive in libstdc++'s headers): silenced in that unit.
set_source_files_properties(reports/table.cpp PROPERTIES COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
# The report's CSS, a file of its own, compiled in (one self-contained HTML).
set(GRAZE_REPORT_CSS_HPP ${PROJECT_BINARY_DIR}/generated/reports/report_css.hpp)
add_custom_command(OUTPUT ${GRAZE_REPORT_CSS_HPP}
  COMMAND ${CMAKE_COMMAND} -DIN=${PROJECT_SOURCE_DIR}/reports/resources/report.css -DOUT=${GRAZE_REPORT_CSS_HPP}
          -DNAME=kReportCss -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/reports/resources/report.css ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding reports/resources/report.css")
target_sources(graze_report PRIVATE ${GRAZE_REPORT_CSS_HPP})
target_include_directories(graze_report PRIVATE ${PROJECT_BINARY_DIR}/generated)

add_library(graze_core INTERFACE)
add_library(graze::core ALIAS graze_core)
target_link_libraries(graze_core INTERFACE graze_report graze_campaign graze_host graze_gen graze_model)

# The plugin headers, as the installed package names them.
add_library(graze_plugin_headers INTERFACE)
add_library(graze::plugin ALIAS graze_plugin_headers)
target_include_directories(graze_plugin_headers INTERFACE ${PROJECT_SOURCE_DIR}/include)

# `graze render` writes PNG images (libpng): in the executable only, so that
# the installed library asks nothing more of the projects that link it.
find_package(PNG REQUIRED)
add_executable(graze cli/main.cpp cli/common.cpp cli/image.cpp cli/render.cpp cli/ulpmap.cpp
  cli/cmd_list.cpp cli/cmd_classify.cpp cli/cmd_run.cpp cli/cmd_audit.cpp cli/cmd_cases.cpp cli/cmd_replay.cpp
  cli/cmd_render.cpp cli/cmd_ulpmap.cpp cli/cmd_search.cpp cli/cmd_shrink.cpp cli/cmd_diff.cpp cli/cmd_merge.cpp cli/cmd_report.cpp)
target_link_libraries(graze PRIVATE graze::core CLI11::CLI11 PNG::PNG)

# The allocator of the executables that run campaigns: the exact stages'
# GMP integers allocate and free per operation, and glibc's malloc was a
# fifth to a third of a boundary campaign's time (perf); mimalloc (Debian's
# libmimalloc-dev, thread-local heaps; gperftools' tcmalloc, tried too, was
# slower than glibc on a cheap two-thread campaign in one session) replaces it. Not under the
# sanitizers, which bring their own allocator; linked whether or not a
# symbol asks for it (--no-as-needed), so that it is the process's malloc.
set(GRAZE_ALLOCATOR "")
if(NOT GRAZE_SANITIZE AND NOT GRAZE_FUZZ AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  find_library(GRAZE_MIMALLOC mimalloc)
  if(GRAZE_MIMALLOC)
    set(GRAZE_ALLOCATOR "-Wl,--no-as-needed" ${GRAZE_MIMALLOC} "-Wl,--as-needed")
  else()
    message(WARNING "mimalloc not found (libmimalloc-dev): graze runs on glibc's malloc")
  endif()
endif()
target_link_libraries(graze PRIVATE ${GRAZE_ALLOCATOR})

# The package other projects build plugins against: cmake --install build
# --prefix P gives P/bin/graze, P/include/graze/plugin.h(pp) and
# find_package(graze CONFIG) with graze::plugin, graze_add_plugin and
# graze_add_audit_test (cmake/grazeConfig.cmake).
include(CMakePackageConfigHelpers)
install(TARGETS graze RUNTIME DESTINATION bin)
install(FILES include/graze/plugin.h include/graze/plugin.hpp DESTINATION include/graze)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/grazeConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES cmake/grazeConfig.cmake ${PROJECT_BINARY_DIR}/grazeConfigVersion.cmake DESTINATION lib/cmake/graze)

# fuzz/: libFuzzer harnesses (every fuzz/fuzz_<name>.cpp, with its seed
# corpus in fuzz/corpus/<name>), each also built as a replay binary that
# runs saved inputs without libFuzzer. fuzz/build.sh finds them the same way.
file(GLOB GRAZE_FUZZ_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/fuzz/fuzz_*.cpp)
set(GRAZE_FUZZERS)
foreach(src IN LISTS GRAZE_FUZZ_SOURCES)
  get_filename_component(f ${src} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" f ${f})
  list(APPEND GRAZE_FUZZERS ${f})
endforeach()
foreach(f IN LISTS GRAZE_FUZZERS)
  if(GRAZE_FUZZ)
    add_executable(fuzz_${f} fuzz/fuzz_${f}.cpp)
    target_link_libraries(fuzz_${f} PRIVATE graze::core)
    target_link_options(fuzz_${f} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()

add_subdirectory(plugins)

if(GRAZE_BUILD_TESTS)
  enable_testing()
  foreach(f IN LISTS GRAZE_FUZZERS)
    add_executable(fuzz_${f}_replay fuzz/fuzz_${f}.cpp fuzz/replay_main.cpp)
    target_link_libraries(fuzz_${f}_replay PRIVATE graze::core)
    add_test(NAME fuzz.${f}.corpus COMMAND fuzz_${f}_replay ${PROJECT_SOURCE_DIR}/fuzz/corpus/${f})
  endforeach()
  # A short real libFuzzer run of every harness, where clang is installed.
  find_program(GRAZE_CLANGXX clang++)
  if(GRAZE_CLANGXX AND NOT GRAZE_FUZZ AND NOT GRAZE_SANITIZE)  # sanitized already: the fuzz smoke is the plain build's
    add_test(NAME fuzz.libfuzzer.smoke
             COMMAND ${PROJECT_SOURCE_DIR}/fuzz/smoke.sh ${PROJECT_BINARY_DIR}/fuzz-clang 10)
    set_tests_properties(fuzz.libfuzzer.smoke PROPERTIES TIMEOUT 1200 RUN_SERIAL TRUE)
  endif()
  add_subdirectory(tests)
endif()
