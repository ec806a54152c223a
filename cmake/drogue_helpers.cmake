# drogue_add_module(NAME SRCS a.cc b.cc DEPS drogue_x ...)
# One static library per module, `drogue_NAME`, linked downward only: every drogue_x of DEPS
# must be a module added before this one (the order of the top-level CMakeLists.txt). The
# modules are listed in the global property DROGUE_MODULES, for the install (cmake/install.cmake).
function(drogue_add_module name)
  cmake_parse_arguments(ARG "" "" "SRCS;DEPS" ${ARGN})
  foreach(dep IN LISTS ARG_DEPS)
    if(dep MATCHES "^drogue_" AND NOT TARGET ${dep})
      message(FATAL_ERROR "drogue_${name} links ${dep}, which is not a module added before it "
                          "(modules are layers: see the top-level CMakeLists.txt)")
    endif()
  endforeach()
  add_library(drogue_${name} STATIC ${ARG_SRCS})
  target_include_directories(drogue_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                                   $<INSTALL_INTERFACE:include>)
  target_link_libraries(drogue_${name} PUBLIC ${ARG_DEPS})
  # Position-independent, so that the Python extension module (python/) can link it.
  set_target_properties(drogue_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  set_property(GLOBAL APPEND PROPERTY DROGUE_MODULES drogue_${name})
  drogue_set_warnings(drogue_${name})
  drogue_record_includes(drogue_${name} OWN ${name})
endfunction()

# drogue_add_test(MODULE NAME SRCS a_test.cc DEPS drogue_x ...)
# A GoogleTest executable registered with ctest as `MODULE/NAME`.
function(drogue_add_test module name)
  if(NOT DROGUE_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SRCS;DEPS" ${ARGN})
  set(target test_${module}_${name})
  add_executable(${target} ${ARG_SRCS})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    DROGUE_DATA_DIR="${DROGUE_DATA_DIR}"
    DROGUE_OPENCV_SAMPLES_DIR="${DROGUE_OPENCV_SAMPLES_DIR}")
  drogue_set_warnings(${target})
  add_test(NAME ${module}/${name} COMMAND ${target})
  drogue_record_includes(${target} SOURCES ${ARG_SRCS})
endfunction()

# drogue_record_includes(TARGET [OWN module] [SOURCES a.cc ...])
# Adds TARGET to the table of the include check (check_includes.cmake): its directory, the
# drogue_* targets it links and the files whose `#include "drogue/X/..."` lines must name OWN
# or a module it links, directly or not. Without SOURCES, every .h and .cc of the directory
# except the tests (*_test.cc), listed when the check runs.
function(drogue_record_includes target)
  cmake_parse_arguments(ARG "" "OWN" "SOURCES" ${ARGN})
  get_target_property(links ${target} LINK_LIBRARIES)
  list(FILTER links INCLUDE REGEX "^drogue_")
  list(TRANSFORM ARG_SOURCES PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/")
  string(JOIN " " sources ${ARG_SOURCES})
  string(JOIN " " links ${links})
  string(CONCAT entry
    "drogue_layer(${target} DIR \"${CMAKE_CURRENT_SOURCE_DIR}\" OWN ${ARG_OWN}\n"
    "  SOURCES ${sources}\n"
    "  DEPS ${links})\n")
  set_property(GLOBAL APPEND_STRING PROPERTY DROGUE_INCLUDE_TABLE "${entry}")
endfunction()

# drogue_add_include_check(): writes the table of drogue_record_includes and registers the
# check with ctest as `layers/includes`, and the check's own test on a fixture tree with an
# upward include as `layers/includes_check_fails_on_upward_include`. Call it last.
function(drogue_add_include_check)
  if(NOT DROGUE_BUILD_TESTS)
    return()
  endif()
  get_property(table GLOBAL PROPERTY DROGUE_INCLUDE_TABLE)
  set(table_file "${PROJECT_BINARY_DIR}/drogue_include_table.cmake")
  file(WRITE "${table_file}" "${table}")
  add_test(NAME layers/includes COMMAND ${CMAKE_COMMAND} -DDROGUE_INCLUDE_TABLE=${table_file}
    -P ${PROJECT_SOURCE_DIR}/cmake/check_includes.cmake)
  add_test(NAME layers/includes_check_fails_on_upward_include
    COMMAND ${CMAKE_COMMAND} -P ${PROJECT_SOURCE_DIR}/cmake/check_includes_test.cmake)
endfunction()

function(drogue_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(DROGUE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(DROGUE_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()
