find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per folder of the tree; each test discovered by ctest.
function(graze_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE graze::core GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE GRAZE_BINARY="$<TARGET_FILE:graze>"
                                             GRAZE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                             GRAZE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

graze_test(test_float float/test_format.cpp float/test_quadratic.cpp float/test_quadric.cpp float/test_polyhedron.cpp float/test_polygon.cpp)
graze_test(test_exact exact/test_quadric_oracle.cpp exact/test_rounding.cpp exact/test_methods.cpp
           exact/test_polyhedron_oracle.cpp exact/test_polygon_oracle.cpp)
graze_test(test_src src/test_case_io.cpp src/test_metrics.cpp src/test_runner.cpp src/test_cli.cpp
           src/test_diff.cpp src/test_store.cpp src/test_plane.cpp)
add_dependencies(test_src graze)
graze_test(test_fuzz fuzz/test_generators.cpp fuzz/test_search.cpp)

# The one test unit that includes CGAL's kernels: an independent cross-check
# of the oracle against CGAL::do_intersect in the exact kernel.
graze_test(test_exact_cgal exact/test_cgal_crosscheck.cpp exact/test_polyhedron_cgal.cpp
           exact/test_polygon_cgal.cpp exact/test_plane_cgal.cpp)
target_link_libraries(test_exact_cgal PRIVATE CGAL::CGAL)
# CGAL's Sphere_3 (a boost::tuple) trips GCC 12's -Wmaybe-uninitialized in
# CGAL's own headers; silenced in the two units that build one.
set_source_files_properties(exact/test_cgal_crosscheck.cpp bench/bench_oracle.cpp PROPERTIES
                            COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)

if(GRAZE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(graze_bench bench/bench_oracle.cpp)
  set_target_properties(graze_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  target_link_libraries(graze_bench PRIVATE graze::core CGAL::CGAL PkgConfig::GRAZE_GMPXX benchmark::benchmark)
endif()

# The HTML report in headless Chromium (Debian's chromium), where installed.
find_program(GRAZE_CHROMIUM NAMES chromium chromium-browser)
if(GRAZE_CHROMIUM)
  add_test(NAME report.html.chromium
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report/check_html.sh $<TARGET_FILE:graze> ${GRAZE_CHROMIUM})
  set_tests_properties(report.html.chromium PROPERTIES TIMEOUT 300)
endif()
