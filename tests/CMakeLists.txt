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

graze_test(test_float float/test_format.cpp float/test_quadratic.cpp float/test_quadric.cpp float/test_polyhedron.cpp float/test_polygon.cpp float/test_implicit.cpp)
graze_test(test_exact exact/test_quadric_oracle.cpp exact/test_rounding.cpp exact/test_methods.cpp
           exact/test_polyhedron_oracle.cpp exact/test_polygon_oracle.cpp exact/test_implicit_oracle.cpp
           exact/test_filter.cpp exact/test_mesh_index.cpp)
graze_test(test_src src/test_case_io.cpp src/test_metrics.cpp src/test_runner.cpp src/test_cli.cpp src/test_hostile.cpp
           src/test_diff.cpp src/test_store.cpp src/test_plane.cpp src/test_shard.cpp src/test_slurm.cpp src/test_overview.cpp
           src/test_implicit.cpp src/test_transform.cpp src/test_scene.cpp src/test_render.cpp src/test_spawn.cpp src/test_box.cpp src/test_point_in_polygon.cpp src/test_ulpmap.cpp
           src/test_oracle_methods.cpp src/test_bvh.cpp)
add_dependencies(test_src graze)
if(GRAZE_FMA)  # the filter's own tests see the header as the oracle's units do
  set_source_files_properties(exact/test_filter.cpp PROPERTIES COMPILE_OPTIONS -mfma)
endif()
graze_test(test_fuzz fuzz/test_generators.cpp fuzz/test_search.cpp fuzz/test_mesh_file.cpp)

# Plugins for the plugin tests: one that misbehaves on purpose, and ones
# graze must refuse.
function(graze_test_plugin name)
  add_library(${name} MODULE ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/include)
  set_target_properties(${name} PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden)
  # They stand for code graze did not compile: never sanitized (UBSan would
  # turn the deliberate null store into an exit 1, not the SIGSEGV tested).
  if(GRAZE_SANITIZE)
    target_compile_options(${name} PRIVATE -fno-sanitize=all)
    target_link_options(${name} PRIVATE -fno-sanitize=all)
  endif()
endfunction()
graze_test_plugin(plugin_faulty plugins/faulty.c)
target_link_libraries(plugin_faulty PRIVATE m)
foreach(k 1 2 3 4 5)
  graze_test_plugin(plugin_bad${k} plugins/bad.c)
  target_compile_definitions(plugin_bad${k} PRIVATE BAD_KIND=${k})
endforeach()
graze_test_plugin(plugin_bad_none plugins/bad_none.c)
graze_test_plugin(plugin_torus plugins/torus.c)
graze_test_plugin(plugin_contracts plugins/contracts.c)
target_link_libraries(plugin_contracts PRIVATE m)
target_link_libraries(plugin_torus PRIVATE m)
graze_test_plugin(plugin_example_c ${PROJECT_SOURCE_DIR}/examples/c-plugin/plugin.c)
target_link_libraries(plugin_example_c PRIVATE m)
# The same plugin after its author's fix (the README's --baseline example).
graze_test_plugin(plugin_example_c_fixed ${PROJECT_SOURCE_DIR}/examples/c-plugin/plugin.c)
target_link_libraries(plugin_example_c_fixed PRIVATE m)
target_compile_definitions(plugin_example_c_fixed PRIVATE GRAZE_EXAMPLE_FIXED)
graze_test(test_plugin src/test_plugin.cpp)
add_dependencies(test_plugin graze plugin_faulty plugin_bad1 plugin_bad2 plugin_bad3 plugin_bad4 plugin_bad5
                 plugin_bad_none plugin_torus plugin_contracts)
target_compile_definitions(test_plugin PRIVATE GRAZE_PLUGIN_DIR="$<TARGET_FILE_DIR:plugin_faulty>"
                           GRAZE_WORKER_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}/workers")

# The library plugins (plugins/) on hand-stated cases.
graze_test(test_library_plugins src/test_library_plugins.cpp)
add_dependencies(test_library_plugins graze)
foreach(p IN LISTS GRAZE_LIBRARY_PLUGINS)
  add_dependencies(test_library_plugins graze_${p})
endforeach()
target_compile_definitions(test_library_plugins PRIVATE GRAZE_LIBRARY_PLUGIN_DIR="${PROJECT_BINARY_DIR}/plugins"
                           GRAZE_JS_PLUGIN_DIR="${PROJECT_SOURCE_DIR}/plugins/js")

# The installed package and the examples built against it, out of tree.
graze_test(test_package src/test_package.cpp)
add_dependencies(test_package graze)
target_compile_definitions(test_package PRIVATE GRAZE_BUILD_DIR="${PROJECT_BINARY_DIR}" GRAZE_CMAKE="${CMAKE_COMMAND}"
                                                GRAZE_CTEST="${CMAKE_CTEST_COMMAND}")

# The one test unit that includes CGAL's kernels: an independent cross-check
# of the oracle against CGAL::do_intersect in the exact kernel.
graze_test(test_exact_cgal exact/test_cgal_crosscheck.cpp exact/test_polyhedron_cgal.cpp
           exact/test_polygon_cgal.cpp exact/test_plane_cgal.cpp exact/test_implicit_cgal.cpp exact/test_real.cpp
           exact/test_box_rational.cpp)
target_link_libraries(test_exact_cgal PRIVATE CGAL::CGAL)
# CGAL's Sphere_3 (a boost::tuple) trips GCC 12's -Wmaybe-uninitialized in
# CGAL's own headers; silenced in the two units that build one.
set_source_files_properties(exact/test_cgal_crosscheck.cpp bench/bench_oracle.cpp PROPERTIES
                            COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
# CGAL's Algebraic_kernel_d_1 (Handle_with_policy) trips GCC 12's
# -Wuse-after-free in CGAL's own headers.
set_source_files_properties(exact/test_implicit_cgal.cpp PROPERTIES
                            COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-use-after-free>)
set_source_files_properties(bench/bench_oracle.cpp PROPERTIES
                            COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized;-Wno-use-after-free>")

if(GRAZE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(graze_bench bench/bench_oracle.cpp)
  set_target_properties(graze_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  target_link_libraries(graze_bench PRIVATE graze::core CGAL::CGAL PkgConfig::GRAZE_GMPXX benchmark::benchmark
                        ${GRAZE_ALLOCATOR})  # the campaigns' allocator (CMakeLists.txt)
  add_dependencies(graze_bench graze plugin_example_c)
  target_compile_definitions(graze_bench PRIVATE GRAZE_BINARY="$<TARGET_FILE:graze>"
                                                 GRAZE_EXAMPLE_PLUGIN="$<TARGET_FILE:plugin_example_c>")
endif()

# The HTML report in headless Chromium (Debian's chromium), where installed.
find_program(GRAZE_CHROMIUM NAMES chromium chromium-browser)
if(GRAZE_CHROMIUM)
  add_test(NAME report.html.chromium
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report/check_html.sh $<TARGET_FILE:graze> ${GRAZE_CHROMIUM})
  set_tests_properties(report.html.chromium PROPERTIES TIMEOUT 300)
endif()

# The layering (CMakeLists.txt): every include goes down.
add_test(NAME layers.includes COMMAND ${PROJECT_SOURCE_DIR}/tests/layers/check_includes.sh ${PROJECT_SOURCE_DIR})

# The worker packages (workers/js, workers/python) installed as a user
# installs them, and the example in each package's README run by graze.
add_test(NAME workers.packages COMMAND sh ${PROJECT_SOURCE_DIR}/tests/workers/packages.sh $<TARGET_FILE:graze>
                                       ${PROJECT_SOURCE_DIR})
# The front door's promises: the README at most 250 lines, every docs page
# linked from it or the docs index, every relative link resolving.
add_test(NAME docs.links COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/docs/check_links.py ${PROJECT_SOURCE_DIR})
# The commands the README shows as runnable, run (tests/docs/run_docs.sh).
add_test(NAME docs.readme_commands
         COMMAND ${PROJECT_SOURCE_DIR}/tests/docs/run_docs.sh $<TARGET_FILE:graze> ${PROJECT_SOURCE_DIR}/README.md)
# The tutorial's session, command by command as printed (its transcripts:
# each exit status as shown, its input files made from the `cat` shown).
add_test(NAME docs.tutorial_commands
         COMMAND ${PROJECT_SOURCE_DIR}/tests/docs/run_docs.sh $<TARGET_FILE:graze> ${PROJECT_SOURCE_DIR}/docs/tutorial.md)
set_tests_properties(docs.tutorial_commands PROPERTIES TIMEOUT 900)
