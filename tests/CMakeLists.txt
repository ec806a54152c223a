
# drogue eval on the fixture dataset of src/drogue/eval/testdata.
drogue_add_test(e2e eval_cli SRCS eval_cli_test.cc DEPS nlohmann_json::nlohmann_json)
if(TARGET test_e2e_eval_cli)
  add_dependencies(test_e2e_eval_cli drogue)
  target_compile_definitions(test_e2e_eval_cli PRIVATE DROGUE_EXE="$<TARGET_FILE:drogue>"
    DROGUE_EVAL_TESTDATA_DIR="${PROJECT_SOURCE_DIR}/src/drogue/eval/testdata")
endif()

# drogue match on OpenCV's Aloe sample pair (package opencv-doc) and a missing file.
drogue_add_test(e2e match_cli SRCS match_cli_test.cc DEPS nlohmann_json::nlohmann_json)
if(TARGET test_e2e_match_cli)
  add_dependencies(test_e2e_match_cli drogue)
  target_compile_definitions(test_e2e_match_cli PRIVATE DROGUE_EXE="$<TARGET_FILE:drogue>")
endif()

# drogue calib convert|show on the paper's Bouguet fixture and a bad file; drogue calibrate on
# OpenCV's sample chessboard pairs (package opencv-doc).
drogue_add_test(e2e calib_cli SRCS calib_cli_test.cc DEPS nlohmann_json::nlohmann_json)
if(TARGET test_e2e_calib_cli)
  add_dependencies(test_e2e_calib_cli drogue)
  target_compile_definitions(test_e2e_calib_cli PRIVATE DROGUE_EXE="$<TARGET_FILE:drogue>"
    DROGUE_CAMERA_TESTDATA_DIR="${PROJECT_SOURCE_DIR}/src/drogue/camera/testdata")
endif()

# drogue render: the smoke scenario on a small rig, a scenario file, bad input (exit 2).
drogue_add_test(e2e render_cli SRCS render_cli_test.cc DEPS drogue_dataset nlohmann_json::nlohmann_json)
if(TARGET test_e2e_render_cli)
  add_dependencies(test_e2e_render_cli drogue)
  target_compile_definitions(test_e2e_render_cli PRIVATE DROGUE_EXE="$<TARGET_FILE:drogue>")
endif()

# drogue experiment: a one-frame smoke experiment (--json) and an unknown method (exit 2).
drogue_add_test(e2e experiment_cli SRCS experiment_cli_test.cc DEPS nlohmann_json::nlohmann_json)
if(TARGET test_e2e_experiment_cli)
  add_dependencies(test_e2e_experiment_cli drogue)
  target_compile_definitions(test_e2e_experiment_cli PRIVATE DROGUE_EXE="$<TARGET_FILE:drogue>")
endif()

# drogue locate (detector, no box) and drogue track on a rendered smoke dataset; bad input.
drogue_add_test(e2e locate_cli SRCS locate_cli_test.cc DEPS drogue_dataset nlohmann_json::nlohmann_json)
if(TARGET test_e2e_locate_cli)
  add_dependencies(test_e2e_locate_cli drogue)
  target_compile_definitions(test_e2e_locate_cli PRIVATE DROGUE_EXE="$<TARGET_FILE:drogue>")
endif()

# Hostile files (issue 14): huge image headers, FIFOs and devices, stray output on failure,
# one stderr line. The timeout fails a reader that blocks on a FIFO.
drogue_add_test(e2e hostile_files SRCS hostile_files_test.cc DEPS drogue_dataset nlohmann_json::nlohmann_json)
if(TARGET test_e2e_hostile_files)
  add_dependencies(test_e2e_hostile_files drogue)
  target_compile_definitions(test_e2e_hostile_files PRIVATE DROGUE_EXE="$<TARGET_FILE:drogue>")
  set_tests_properties(e2e/hostile_files PROPERTIES TIMEOUT 300)
endif()

# Hostile numbers and sizes (issue 14, part B): strict numbers in every file format and flag,
# size and count limits of scenario files, datasets missing what a command needs (exit 2).
drogue_add_test(e2e hostile_numbers SRCS hostile_numbers_test.cc DEPS drogue_dataset)
if(TARGET test_e2e_hostile_numbers)
  add_dependencies(test_e2e_hostile_numbers drogue)
  target_compile_definitions(test_e2e_hostile_numbers PRIVATE DROGUE_EXE="$<TARGET_FILE:drogue>"
    DROGUE_CAMERA_TESTDATA_DIR="${PROJECT_SOURCE_DIR}/src/drogue/camera/testdata")
endif()

# drogue track's other inputs and outputs (issue 15): the overlay read back, EuRoC/ASL and
# two globs, videos played as if live with --realtime, live inputs that cannot be opened.
drogue_add_test(e2e track_inputs SRCS track_inputs_test.cc DEPS nlohmann_json::nlohmann_json ${OpenCV_LIBS})
if(TARGET test_e2e_track_inputs)
  add_dependencies(test_e2e_track_inputs drogue)
  target_compile_definitions(test_e2e_track_inputs PRIVATE DROGUE_EXE="$<TARGET_FILE:drogue>")
endif()

# The installable package (cmake/install.cmake): install into a prefix under the build tree,
# build the consumer project tests/install/ against it and run it on a smoke render of the
# installed tool. The tolerance is locate_cli_test's kCenterTolerancePx (stage 1 and
# stereo-model on a smoke frame).
add_test(NAME e2e/install COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
  -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
  -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install
  -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER} -DTOLERANCE_PX=0.2
  "-DSANITIZE_FLAGS=$<$<BOOL:${DROGUE_SANITIZE}>:-fsanitize=address,undefined>"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
