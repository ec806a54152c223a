# cmake -DBUILD_DIR=build -DWORK_DIR=dir -DCONSUMER_DIR=tests/install [-DLAUNCHER=ccache]
#       [-DSANITIZE_FLAGS=-fsanitize=...] -DTOLERANCE_PX=t -P install_test.cmake
#
# The installable package end to end: `cmake --install BUILD_DIR` into WORK_DIR/prefix,
# the consumer project CONSUMER_DIR configured and built against that prefix alone and run
# (it renders a smoke dataset and checks its center against the ground truth within
# TOLERANCE_PX), then the installed `drogue locate` on the same frame, which must give the
# same center: the same code on the same pixels; then that it reads the installed model.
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
# A sanitized build's libraries need the consumer built with the same sanitizers.
run(${CMAKE_COMMAND} -S "${CONSUMER_DIR}" -B "${WORK_DIR}/build" -DCMAKE_BUILD_TYPE=Release
    "-DCMAKE_PREFIX_PATH=${prefix}" ${launcher} "-DCMAKE_CXX_FLAGS=${SANITIZE_FLAGS}"
    "-DCMAKE_EXE_LINKER_FLAGS=${SANITIZE_FLAGS}")
run(${CMAKE_COMMAND} --build "${WORK_DIR}/build")
set(smoke "${WORK_DIR}/smoke")
run("${WORK_DIR}/build/locate_first_frame" "${smoke}" ${TOLERANCE_PX})
set(consumer "${run_out}")
run("${prefix}/bin/drogue" locate --calib "${smoke}/calib.yaml" --left "${smoke}/left/000000.png"
    --right "${smoke}/right/000000.png")
foreach(i 0 1)
  string(JSON expected GET "${consumer}" center_px ${i})
  string(JSON found GET "${run_out}" center_px ${i})
  if(NOT expected STREQUAL found)
    message(FATAL_ERROR "the consumer found\n${consumer}the installed drogue locate\n${run_out}")
  endif()
endforeach()
# The installed tool reads the installed model (P/share/drogue), not the source tree's: with
# that copy damaged, detection fails naming it.
set(model "${prefix}/share/drogue/detector/drogue_boost.yaml.gz")
file(WRITE "${model}" "not a model")
execute_process(COMMAND "${prefix}/bin/drogue" locate --calib "${smoke}/calib.yaml"
                --left "${smoke}/left/000000.png" --right "${smoke}/right/000000.png"
                RESULT_VARIABLE code ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT code EQUAL 2 OR NOT err MATCHES "share/drogue/detector/drogue_boost.yaml.gz")
  message(FATAL_ERROR "the installed drogue did not read its installed model: exit ${code}\n${err}")
endif()
message(STATUS "installed package: ${consumer}")
