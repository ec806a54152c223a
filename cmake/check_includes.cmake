# cmake -DDROGUE_INCLUDE_TABLE=table.cmake -P check_includes.cmake
#
# The layering check: every `#include "drogue/X/..."` of a target's files must name the
# target's own module or a module the target links, directly or through other modules (a
# header of a module not linked compiles, since the include path is all of src/, but breaks
# the layers). The table (written by drogue_add_include_check) holds one
#   drogue_layer(TARGET DIR dir OWN module SOURCES files... DEPS drogue_x...)
# per module, test and executable; without SOURCES, the files are the .h and .cc of DIR except
# the tests (*_test.cc), which are checked against their own test target's links.
# Prints every violation to stderr and fails if there is one.
cmake_minimum_required(VERSION 3.25)

if(NOT DEFINED DROGUE_INCLUDE_TABLE)
  message(FATAL_ERROR "usage: cmake -DDROGUE_INCLUDE_TABLE=table.cmake -P check_includes.cmake")
endif()

set(targets "")
function(drogue_layer target)
  cmake_parse_arguments(ARG "" "DIR;OWN" "SOURCES;DEPS" ${ARGN})
  set(targets ${targets} ${target} PARENT_SCOPE)
  set(${target}_dir "${ARG_DIR}" PARENT_SCOPE)
  set(${target}_own "${ARG_OWN}" PARENT_SCOPE)
  set(${target}_sources "${ARG_SOURCES}" PARENT_SCOPE)
  set(${target}_deps "${ARG_DEPS}" PARENT_SCOPE)
endfunction()
include("${DROGUE_INCLUDE_TABLE}")

# The modules (drogue_x) reachable from `start` through the table's DEPS.
function(linked_closure start out)
  set(closure "")
  set(pending ${start})
  while(pending)
    list(POP_FRONT pending target)
    if(NOT target IN_LIST closure)
      list(APPEND closure ${target})
      list(APPEND pending ${${target}_deps})
    endif()
  endwhile()
  set(${out} ${closure} PARENT_SCOPE)
endfunction()

set(violations 0)
foreach(target IN LISTS targets)
  set(files ${${target}_sources})
  if(NOT files)
    file(GLOB files "${${target}_dir}/*.h" "${${target}_dir}/*.cc")
    list(FILTER files EXCLUDE REGEX "_test\\.cc$")
  endif()
  linked_closure("${${target}_deps}" closure)
  list(TRANSFORM closure REPLACE "^drogue_" "" OUTPUT_VARIABLE allowed)
  list(APPEND allowed ${${target}_own})
  foreach(file IN LISTS files)
    file(STRINGS "${file}" includes REGEX "^[ \t]*#[ \t]*include[ \t]*\"drogue/")
    foreach(line IN LISTS includes)
      string(REGEX MATCH "\"drogue/([A-Za-z0-9_]+)/[^\"]*\"" header "${line}")
      if(NOT CMAKE_MATCH_1 IN_LIST allowed)
        message(NOTICE "${file}: includes ${header}, but ${target} does not link "
                       "drogue_${CMAKE_MATCH_1} (it may include: ${allowed})")
        math(EXPR violations "${violations} + 1")
      endif()
    endforeach()
  endforeach()
endforeach()

list(LENGTH targets checked)
if(violations GREATER 0)
  message(FATAL_ERROR "${violations} include(s) of a module not linked")
endif()
message(STATUS "includes of ${checked} targets name only modules they link")
