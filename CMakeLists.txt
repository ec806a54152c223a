cmake_minimum_required(VERSION 3.25)
project(drogue VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DROGUE_WERROR "Treat compiler warnings as errors" OFF)
option(DROGUE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DROGUE_BUILD_TESTS "Build the unit and end-to-end tests" ON)
option(DROGUE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(DROGUE_BUILD_PYTHON "Build the Python module drogue (pybind11, numpy)" ON)
option(DROGUE_FUZZ "Build the libFuzzer targets of fuzz/ (clang only; scripts/fuzz.sh)" OFF)

# The same list is found again by the installed drogueConfig.cmake (cmake/install.cmake).
set(DROGUE_OPENCV_COMPONENTS core imgproc imgcodecs videoio video calib3d features2d tracking
  xobjdetect ximgproc ml)
find_package(OpenCV 4.6 REQUIRED COMPONENTS ${DROGUE_OPENCV_COMPONENTS})
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
if(DROGUE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()
if(DROGUE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
if(DROGUE_BUILD_PYTHON)
  # Debian's interpreter (the one python3-numpy and python3-pytest install for), ahead of any
  # other python3 on PATH.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.10 CONFIG REQUIRED)
endif()

include(cmake/drogue_helpers.cmake)

# Fuzzing: every file instrumented for libFuzzer's coverage and checked by ASan and UBSan
# (UB aborts, so libFuzzer sees it as a crash); fuzz/ adds libFuzzer's main to its targets.
if(DROGUE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DROGUE_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where tests find committed assets and OpenCV's sample data.
set(DROGUE_DATA_DIR "${PROJECT_SOURCE_DIR}/data")
set(DROGUE_OPENCV_SAMPLES_DIR "/usr/share/doc/opencv-doc/examples/data" CACHE PATH
    "OpenCV sample data (Debian package opencv-doc)")

# Modules are layers: each links only to the ones added before it (drogue_add_module checks
# it; the test layers/includes checks that each includes only headers of modules it links).
# The run-time pipeline first, then the leaves that know the ground truth or use everything:
# the simulator, detector training, evaluation and the command.
add_subdirectory(src/drogue/util)
add_subdirectory(src/drogue/camera)
add_subdirectory(src/drogue/dataset)
add_subdirectory(src/drogue/detect)
add_subdirectory(src/drogue/track)
add_subdirectory(src/drogue/match)
add_subdirectory(src/drogue/depth)
add_subdirectory(src/drogue/center)
add_subdirectory(src/drogue/pipeline)
add_subdirectory(src/drogue/sim)
add_subdirectory(src/drogue/training)
add_subdirectory(src/drogue/eval)
add_subdirectory(src/drogue/exe)
if(DROGUE_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(DROGUE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(DROGUE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(DROGUE_FUZZ)
  add_subdirectory(fuzz)
endif()
drogue_add_include_check()
include(cmake/install.cmake)

# `cmake --graphviz=drogue.dot build` draws the module graph (cmake/CMakeGraphVizOptions.cmake).
configure_file(cmake/CMakeGraphVizOptions.cmake CMakeGraphVizOptions.cmake COPYONLY)
