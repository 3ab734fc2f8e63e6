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

# Fuzzing (tests/fuzz, tools/fuzz.sh): libFuzzer harnesses with ASan and UBSan, clang only, in a
# build folder of its own (CC=clang CXX=clang++ cmake -B build-fuzz -DDWA3D_FUZZ=ON). Every
# project target gets coverage instrumentation so that the fuzzer sees our parsers' branches.
# Without it the same harnesses link with a replay main and ctest replays their corpora.
option(DWA3D_FUZZ "Build the libFuzzer harnesses in tests/fuzz (clang only)" OFF)
if(DWA3D_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DWA3D_FUZZ needs clang: configure with CC=clang CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(planner)
add_subdirectory(sim)
add_subdirectory(tests)
add_subdirectory(tools)
