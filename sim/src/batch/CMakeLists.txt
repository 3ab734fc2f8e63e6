# batch module: child processes, sweep files and manifests, shards, result tables
# (dwa3d-sim suite, sweep and merge).
# The program version that manifests record: the project's version and, when the source is a git
# checkout, `git describe` as of configure time.
set(DWA3D_VERSION "${PROJECT_VERSION}")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${DWA3D_SOURCE_DIR}/.git")
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12
    WORKING_DIRECTORY "${DWA3D_SOURCE_DIR}" OUTPUT_VARIABLE dwa3d_git_describe
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE dwa3d_git_rc)
  if(dwa3d_git_rc EQUAL 0)
    set(DWA3D_VERSION "${PROJECT_VERSION}+git.${dwa3d_git_describe}")
  endif()
endif()

add_library(dwa3d_sim_batch STATIC child_process.cc sweep_file.cc manifest.cc results.cc driver.cc)
target_link_libraries(dwa3d_sim_batch PUBLIC dwa3d_sim_core dwa3d_sim_world
  nlohmann_json::nlohmann_json PRIVATE yaml-cpp)
target_compile_definitions(dwa3d_sim_batch PRIVATE DWA3D_VERSION="${DWA3D_VERSION}")
target_include_directories(dwa3d_sim_batch PUBLIC ${DWA3D_SIM_INCLUDE}/batch)
dwa3d_target_options(dwa3d_sim_batch)
