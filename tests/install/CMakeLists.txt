# A project using the installed drogue package (the test e2e/install builds it against a
# fresh install prefix).
cmake_minimum_required(VERSION 3.25)
project(drogue_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(drogue 0.1 REQUIRED)
add_executable(locate_first_frame locate_first_frame.cc)
target_link_libraries(locate_first_frame PRIVATE drogue::drogue)
