# libFuzzer targets (-DDROGUE_FUZZ=ON, clang only): see fuzz/README.md and scripts/fuzz.sh.
# The top-level CMakeLists.txt compiles everything with -fsanitize=fuzzer-no-link and the
# sanitizers; here each target gets libFuzzer's main.
function(drogue_add_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cc)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  drogue_set_warnings(fuzz_${name})
  drogue_record_includes(fuzz_${name} SOURCES fuzz_${name}.cc)
endfunction()

drogue_add_fuzzer(calibration drogue_camera)
drogue_add_fuzzer(scenario drogue_sim)
drogue_add_fuzzer(groundtruth drogue_dataset)
drogue_add_fuzzer(results drogue_dataset)
drogue_add_fuzzer(image drogue_util)
