# A project outside the tree that uses the installed planner package, as a drone's own software
# would: configured by consumer_test.cmake (ctest planner.consumer) against an install prefix
# (-DCMAKE_PREFIX_PATH=<prefix>). Never added to the main build.
cmake_minimum_required(VERSION 3.25)
project(dwa3d_consumer LANGUAGES CXX)

find_package(dwa3d 0.1 REQUIRED)
message(STATUS "dwa3d ${dwa3d_VERSION} from ${dwa3d_DIR}")

add_executable(dwa3d_consumer main.cc)
target_link_libraries(dwa3d_consumer PRIVATE dwa3d::planner)
target_compile_options(dwa3d_consumer PRIVATE -Wall -Wextra -Wpedantic -Werror)
