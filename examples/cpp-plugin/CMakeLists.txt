# examples/cpp-plugin — a C++ plugin (graze/plugin.hpp) built against an
# installed graze, gated in its own CI by graze_add_audit_test.
cmake_minimum_required(VERSION 3.20)
project(graze_example_cpp LANGUAGES CXX)

find_package(graze CONFIG REQUIRED)
enable_testing()

graze_add_plugin(example_cpp SOURCES plugin.cpp)
target_compile_options(example_cpp PRIVATE -ffp-contract=off -fno-fast-math)

graze_add_audit_test(example_cpp_plane PLUGIN example_cpp ROUTINES "plane/example_cpp.textbook/*"
                     GENERATOR plane/near-parallel COUNT 20000 FAIL_IF "crashes>0,timeouts>0,fpenv>0")
graze_add_audit_test(example_cpp_sphere PLUGIN example_cpp ROUTINES "sphere/example_cpp.geometric/f64"
                     GENERATOR sphere/far COUNT 20000 FAIL_IF "misclassified_rate.rate>0.05")

# The project's own cases (a JSON Lines file, `graze cases sphere/far` wrote
# this one): the same gate on given cases.
graze_add_audit_test(example_cpp_given PLUGIN example_cpp ROUTINES "sphere/example_cpp.geometric/f64"
                     CASES far-spheres.jsonl FAIL_IF "crashes>0,timeouts>0,bad_returns>0")
# Against a baseline: the earlier run's summary (here example_cpp_sphere's;
# in a project, a committed summary such as graze audit's GENERATOR.json),
# and conditions on the change (+/- values: new − old).
graze_add_audit_test(example_cpp_sphere_gate PLUGIN example_cpp ROUTINES "sphere/example_cpp.geometric/f64"
                     GENERATOR sphere/far COUNT 20000 BASELINE ${CMAKE_CURRENT_BINARY_DIR}/example_cpp_sphere.json
                     FAIL_IF "misclassified>+0,bits.max>+1")
set_tests_properties(example_cpp_sphere PROPERTIES FIXTURES_SETUP example_cpp_sphere_baseline)
set_tests_properties(example_cpp_sphere_gate PROPERTIES FIXTURES_REQUIRED example_cpp_sphere_baseline)
