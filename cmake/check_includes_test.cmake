# cmake -P check_includes_test.cmake
#
# The include check can fail: on the fixture tree of testdata/include_check (table.cmake), it
# must fail and report exactly the one upward include, low/low.cc -> drogue/high/high.h, and
# none of the allowed ones (a downward include, one through another module, a test's).
cmake_minimum_required(VERSION 3.25)

execute_process(
  COMMAND ${CMAKE_COMMAND}
          -DDROGUE_INCLUDE_TABLE=${CMAKE_CURRENT_LIST_DIR}/testdata/include_check/table.cmake
          -P ${CMAKE_CURRENT_LIST_DIR}/check_includes.cmake
  RESULT_VARIABLE result
  ERROR_VARIABLE errors)
if(result EQUAL 0)
  message(FATAL_ERROR "the include check passed a tree with an upward include:\n${errors}")
endif()
string(REGEX MATCHALL "[^\n]*: includes [^\n]*" reported "${errors}")
list(LENGTH reported count)
if(NOT count EQUAL 1 OR NOT reported MATCHES
   "/low/low\\.cc: includes \"drogue/high/high\\.h\", but drogue_low does not link drogue_high")
  message(FATAL_ERROR "expected only low/low.cc's include of drogue/high/high.h, got:\n${errors}")
endif()
message(STATUS "the include check reports the upward include and nothing else")
