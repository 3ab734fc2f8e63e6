# libdwa3d_planner: what a real drone runs. Depends on Eigen, OctoMap and OMPL only.
# Builds on its own (cmake -S planner -B build-planner) or as part of the whole project.
cmake_minimum_required(VERSION 3.25)
set(DWA3D_PLANNER_VERSION 0.1.0)  # the installed package's version (cmake/Dwa3dInstall.cmake)
if(PROJECT_IS_TOP_LEVEL OR NOT DEFINED PROJECT_NAME)
  project(dwa3d_planner VERSION ${DWA3D_PLANNER_VERSION} LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  include(cmake/Dwa3dCompileOptions.cmake)
endif()

# The installed package's dwa3dConfig.cmake finds the same three (cmake/dwa3dConfig.cmake.in):
# keep the two lists alike.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(octomap 1.9 REQUIRED)  # imported targets octomap and octomath
find_package(ompl 1.5 REQUIRED CONFIG)
include(${CMAKE_CURRENT_LIST_DIR}/cmake/OmplTarget.cmake)

add_library(dwa3d_planner
  src/occupancy_map.cc
  src/blocked_grid.cc
  src/map/block_grid.cc
  src/motion_tracker.cc
  src/dwa3d_params.cc
  src/terms.cc
  src/dwa3d.cc
  src/nearest_occupied.cc
  src/global/clearance_grid.cc
  src/global/global_planner.cc
  src/navigator.cc
  src/localization/height_fusion.cc
)
add_library(dwa3d::planner ALIAS dwa3d_planner)
set_target_properties(dwa3d_planner PROPERTIES EXPORT_NAME planner)
target_include_directories(dwa3d_planner
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/internal)
# The fast map insertion repeats OctoMap's float arithmetic exactly, the global planner's
# nearest neighbours (src/global/grid_nearest.h) OMPL's distances, and DWA-3D's proofs
# (BlockedGrid::ProvenMisses) their one-at-a-time arithmetic, in AVX-512 code where the CPU has
# it: no fused multiply-adds.
set_source_files_properties(src/map/block_grid.cc src/global/global_planner.cc src/blocked_grid.cc
  PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_link_libraries(dwa3d_planner PUBLIC Eigen3::Eigen octomap dwa3d::ompl)
dwa3d_target_options(dwa3d_planner)
if(DWA3D_SANITIZE)
  # An installed sanitized (static) library needs the sanitizer runtimes in whatever links it.
  target_link_options(dwa3d_planner INTERFACE $<INSTALL_INTERFACE:-fsanitize=${_dwa3d_sanitize}>)
endif()
include(${CMAKE_CURRENT_LIST_DIR}/cmake/Dwa3dInstall.cmake)
# The OcTree behind the map, for the planner's tests and benchmarks only (never installed).
add_library(dwa3d_planner_internal INTERFACE)
# (and the library's private headers, src/, for the tests of its internals).
target_include_directories(dwa3d_planner_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/internal
  ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dwa3d_planner_internal INTERFACE dwa3d_planner)

# The command-line tools parse JSON; they are built when nlohmann-json and CLI11 are present
# (tools/setup.sh installs both). The library itself never needs them.
find_package(nlohmann_json 3 QUIET)
find_package(CLI11 QUIET)
if(nlohmann_json_FOUND AND CLI11_FOUND)
  add_library(dwa3d_planner_io tools/case_io.cc)
  target_include_directories(dwa3d_planner_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tools)
  target_link_libraries(dwa3d_planner_io PUBLIC dwa3d_planner nlohmann_json::nlohmann_json)
  dwa3d_target_options(dwa3d_planner_io)

  add_executable(dwa3d-plan tools/dwa3d_plan.cc)
  target_link_libraries(dwa3d-plan PRIVATE dwa3d_planner_io CLI11::CLI11)
  dwa3d_target_options(dwa3d-plan)

  add_executable(dwa3d-global tools/dwa3d_global.cc)
  target_link_libraries(dwa3d-global PRIVATE dwa3d_planner_io CLI11::CLI11)
  dwa3d_target_options(dwa3d-global)
else()
  message(STATUS "dwa3d planner: nlohmann-json or CLI11 not found; skipping dwa3d-plan and dwa3d-global")
endif()
