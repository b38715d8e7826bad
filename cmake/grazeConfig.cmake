# grazeConfig.cmake — find_package(graze CONFIG REQUIRED) in a project that
# builds graze plugins (include/graze/plugin.h) and gates them in its CI:
#
#   graze::plugin                   the plugin headers (an interface target)
#   graze::graze                    the graze executable
#   graze_add_plugin(NAME SOURCES file...)
#       a plugin: a MODULE library linked to graze::plugin
#   graze_add_audit_test(NAME PLUGIN target ROUTINES pattern... GENERATOR name
#                        COUNT n [SEED s] [CASE_TIMEOUT seconds] [IN_PROCESS]
#                        FAIL_IF 'condition,...')
#       a ctest test that runs the campaign and fails when a condition holds
#       (graze diff's --fail-if language, on the run's own figures); the
#       summary is written to NAME.json in the build folder.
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
  cmake_parse_arguments(A "IN_PROCESS" "PLUGIN;GENERATOR;COUNT;SEED;CASE_TIMEOUT;FAIL_IF" "ROUTINES" ${ARGN})
  foreach(required PLUGIN GENERATOR COUNT FAIL_IF ROUTINES)
    if(NOT A_${required})
      message(FATAL_ERROR "graze_add_audit_test(${name}): ${required} is required")
    endif()
  endforeach()
  if(NOT A_SEED)
    set(A_SEED 1)
  endif()
  list(JOIN A_ROUTINES "," _routines)
  set(_extra)
  if(A_IN_PROCESS)
    list(APPEND _extra --in-process)
  endif()
  if(A_CASE_TIMEOUT)
    list(APPEND _extra --case-timeout ${A_CASE_TIMEOUT})
  endif()
  add_test(NAME ${name}
           COMMAND graze::graze run --plugin $<TARGET_FILE:${A_PLUGIN}> --routines ${_routines}
                   --generator ${A_GENERATOR} --count ${A_COUNT} --seed ${A_SEED} ${_extra}
                   --json ${CMAKE_CURRENT_BINARY_DIR}/${name}.json --fail-if ${A_FAIL_IF})
endfunction()
