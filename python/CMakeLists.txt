# The Python module `drogue` (pybind11): build/python/drogue.cpython-*.so, imported with
# PYTHONPATH=build/python. A leaf like exe/: it links the run-time pipeline, the simulator
# and the evaluation.
pybind11_add_module(drogue_python MODULE NO_EXTRAS drogue_module.cc)
set_target_properties(drogue_python PROPERTIES OUTPUT_NAME drogue
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(drogue_python PRIVATE drogue_eval drogue_sim drogue_pipeline drogue_dataset
  drogue_center drogue_camera drogue_util glog::glog)
drogue_set_warnings(drogue_python)
drogue_record_includes(drogue_python OWN python)

# pytest on the module, from ctest (tests/test_drogue.py renders its own small datasets);
# nothing is written into the source tree (no .pytest_cache, no __pycache__).
if(DROGUE_BUILD_TESTS)
  add_test(NAME python/bindings
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set(python_environment
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;DROGUE_EXE=$<TARGET_FILE:drogue>")
  if(DROGUE_SANITIZE)
    # The interpreter is not sanitized: the ASan runtime must be loaded first, with the C++
    # runtime (ASan intercepts its exceptions at start-up), and the interpreter's own
    # allocations alive at exit are not our leaks.
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
      OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
      OUTPUT_VARIABLE cxx_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND python_environment "LD_PRELOAD=${asan_runtime}:${cxx_runtime}"
      "ASAN_OPTIONS=detect_leaks=0")
  endif()
  set_tests_properties(python/bindings PROPERTIES ENVIRONMENT "${python_environment}")
endif()
