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
