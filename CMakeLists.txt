cmake_minimum_required(VERSION 3.25)
project(dwa3d_sitl VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# Every program lands in build/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(DWA3D_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

include(planner/cmake/Dwa3dCompileOptions.cmake)
enable_testing()

add_subdirectory(planner)
add_subdirectory(sim)
add_subdirectory(tests)
add_subdirectory(tools)
