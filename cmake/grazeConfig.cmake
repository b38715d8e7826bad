# grazeConfig.cmake — find_package(graze CONFIG REQUIRED) in a project that
# builds graze plugins (include/graze/plugin.h) and gates them in its CI:
#
#   graze::plugin                   the plugin headers (an interface target)
#   graze::graze                    the graze executable
#   graze_add_plugin(NAME SOURCES file...)
#       a plugin: a MODULE library linked to graze::plugin
#   graze_add_audit_test(NAME PLUGIN target ROUTINES pattern...
#                        GENERATOR name COUNT n | CASES file
#                        [SEED s] [CASE_TIMEOUT seconds] [IN_PROCESS]
#                        [BASELINE summary.json] FAIL_IF 'condition,...')
#       a ctest test that runs the campaign (a generator's cases, or the
#       cases of a JSON Lines file) and fails when a condition holds (graze
#       diff's --fail-if language: on the run's own figures, or against
#       BASELINE, an earlier run's summary such as a graze audit's
#       GENERATOR.json, with +/- values new − old); the summary is written to
#       NAME.json in the build folder.
include_guard(GLOBAL)
get_filename_component(_graze_prefix "${CMAKE_CURRENT_LIST_DIR}/../../.." ABSOLUTE)

if(NOT TARGET graze::plugin)
  add_library(graze::plugin INTERFACE IMPORTED)
  set_target_properties(graze::plugin PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_graze_prefix}/include")
endif()
if(NOT TARGET graze::graze)
  add_executable(graze::graze IMPORTED)
  set_target_properties(graze::graze PROPERTIES IMPORTED_LOCATION "${_graze_prefix}/bin/graze")
endif()

function(graze_add_plugin name)
  cmake_parse_arguments(P "" "" "SOURCES" ${ARGN})
  if(NOT P_SOURCES)
    message(FATAL_ERROR "graze_add_plugin(${name}): no SOURCES")
  endif()
  add_library(${name} MODULE ${P_SOURCES})
  target_link_libraries(${name} PRIVATE graze::plugin)
  # Only the entry point is exported; the plugin's file is NAME.so.
  set_target_properties(${name} PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden
                                           VISIBILITY_INLINES_HIDDEN ON)
  get_property(_languages GLOBAL PROPERTY ENABLED_LANGUAGES)
  if("CXX" IN_LIST _languages)
    target_compile_features(${name} PRIVATE cxx_std_20)  # graze/plugin.hpp
  endif()
endfunction()

function(graze_add_audit_test name)
  cmake_parse_arguments(A "IN_PROCESS" "PLUGIN;GENERATOR;COUNT;CASES;SEED;CASE_TIMEOUT;BASELINE;FAIL_IF" "ROUTINES" ${ARGN})
  foreach(required PLUGIN FAIL_IF ROUTINES)
    if(NOT A_${required})
      message(FATAL_ERROR "graze_add_audit_test(${name}): ${required} is required")
    endif()
  endforeach()
  if(A_CASES AND (A_GENERATOR OR A_COUNT))
    message(FATAL_ERROR "graze_add_audit_test(${name}): give CASES, or GENERATOR and COUNT, not both")
  endif()
  if(NOT A_CASES AND NOT (A_GENERATOR AND A_COUNT))
    message(FATAL_ERROR "graze_add_audit_test(${name}): GENERATOR and COUNT (or CASES) are required")
  endif()
  if(NOT A_SEED)
    set(A_SEED 1)
  endif()
  list(JOIN A_ROUTINES "," _routines)
  set(_source)
  if(A_CASES)
    get_filename_component(_cases "${A_CASES}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    list(APPEND _source --cases ${_cases})
  else()
    list(APPEND _source --generator ${A_GENERATOR} --count ${A_COUNT} --seed ${A_SEED})
  endif()
  set(_extra)
  if(A_IN_PROCESS)
    list(APPEND _extra --in-process)
  endif()
  if(A_CASE_TIMEOUT)
    list(APPEND _extra --case-timeout ${A_CASE_TIMEOUT})
  endif()
  if(A_BASELINE)
    get_filename_component(_baseline "${A_BASELINE}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    list(APPEND _extra --baseline ${_baseline})
  endif()
  add_test(NAME ${name}
           COMMAND graze::graze run --plugin $<TARGET_FILE:${A_PLUGIN}> --routines ${_routines} ${_source} ${_extra}
                   --json ${CMAKE_CURRENT_BINARY_DIR}/${name}.json --fail-if ${A_FAIL_IF})
endfunction()
