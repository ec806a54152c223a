# cmake -DBUILD_DIR=build -DWORK_DIR=dir -DCONSUMER_DIR=tests/install [-DLAUNCHER=ccache]
#       -DTOLERANCE_PX=t -P install_test.cmake
#
# The installable package end to end: `cmake --install BUILD_DIR` into WORK_DIR/prefix,
# the consumer project CONSUMER_DIR configured and built against that prefix alone, a smoke
# dataset rendered by the installed `drogue`, and the consumer run on it (it checks its
# center against the ground truth within TOLERANCE_PX).
cmake_minimum_required(VERSION 3.25)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    string(JOIN " " command ${ARGN})
    message(FATAL_ERROR "${command}: exit ${code}\n${out}${err}")
  endif()
  set(run_out "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
set(launcher "")
if(LAUNCHER)
  set(launcher "-DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER}")
endif()
run(${CMAKE_COMMAND} -S "${CONSUMER_DIR}" -B "${WORK_DIR}/build" -DCMAKE_BUILD_TYPE=Release
    "-DCMAKE_PREFIX_PATH=${prefix}" ${launcher})
run(${CMAKE_COMMAND} --build "${WORK_DIR}/build")
run("${prefix}/bin/drogue" render --scenario smoke --out "${WORK_DIR}/smoke")
run("${WORK_DIR}/build/locate_first_frame" "${WORK_DIR}/smoke" ${TOLERANCE_PX})
message(STATUS "installed package: consumer's result ${run_out}")
