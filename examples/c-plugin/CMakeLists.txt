# examples/c-plugin — a C plugin built against an installed graze, gated in
# its own CI by graze_add_audit_test.
cmake_minimum_required(VERSION 3.20)
project(graze_example_c LANGUAGES C)

find_package(graze CONFIG REQUIRED)
enable_testing()

graze_add_plugin(example_c SOURCES plugin.c)
target_link_libraries(example_c PRIVATE m)
# The example is compared with graze's built-in routines to the bit, so it
# is compiled under graze's floating-point model (no contraction into FMAs).
target_compile_options(example_c PRIVATE -ffp-contract=off -fno-fast-math)

# The gates: no crash, hang or environment change, and the known failure
# rates of the textbook sphere on grazing rays stay where they are.
graze_add_audit_test(example_c_sphere PLUGIN example_c ROUTINES "sphere/example_c.textbook/*"
                     GENERATOR sphere/grazing COUNT 20000
                     FAIL_IF "crashes>0,timeouts>0,fpenv>0,misclassified_rate.rate>0.5")
graze_add_audit_test(example_c_mesh PLUGIN example_c ROUTINES "mesh/example_c.mt/*"
                     GENERATOR mesh/seams COUNT 3000
                     FAIL_IF "crashes>0,timeouts>0,fpenv>0,wrong_root>0")
