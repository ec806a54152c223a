
# drogue eval on the fixture dataset of src/drogue/eval/testdata.
drogue_add_test(e2e eval_cli SRCS eval_cli_test.cc DEPS nlohmann_json::nlohmann_json)
if(TARGET test_e2e_eval_cli)
  add_dependencies(test_e2e_eval_cli drogue)
  target_compile_definitions(test_e2e_eval_cli PRIVATE DROGUE_EXE="$<TARGET_FILE:drogue>"
    DROGUE_EVAL_TESTDATA_DIR="${PROJECT_SOURCE_DIR}/src/drogue/eval/testdata")
endif()
