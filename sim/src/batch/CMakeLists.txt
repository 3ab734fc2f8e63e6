# batch module: child processes, sweep files and manifests, shards, result tables
# (dwa3d-sim suite, sweep and merge).
# The program version that manifests record: the project's version and, when the source is a git
# checkout, `git describe` as of the build (version.cmake, run by every build).
find_package(Git QUIET)
set(dwa3d_version_h "${CMAKE_CURRENT_BINARY_DIR}/generated/dwa3d_version.h")
add_custom_target(dwa3d_version
  COMMAND "${CMAKE_COMMAND}" "-DVERSION=${PROJECT_VERSION}" "-DSOURCE_DIR=${DWA3D_SOURCE_DIR}"
    "-DGIT=${GIT_EXECUTABLE}" "-DOUT=${dwa3d_version_h}"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/version.cmake"
  BYPRODUCTS "${dwa3d_version_h}" VERBATIM)

add_library(dwa3d_sim_batch STATIC child_process.cc sweep_file.cc manifest.cc results.cc driver.cc)
target_link_libraries(dwa3d_sim_batch PUBLIC dwa3d_sim_core dwa3d_sim_world
  nlohmann_json::nlohmann_json PRIVATE yaml-cpp)
add_dependencies(dwa3d_sim_batch dwa3d_version)
target_include_directories(dwa3d_sim_batch PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_include_directories(dwa3d_sim_batch PUBLIC ${DWA3D_SIM_INCLUDE}/batch)
dwa3d_target_options(dwa3d_sim_batch)
