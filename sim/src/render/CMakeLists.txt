# render module: headless EGL offscreen rendering (MuJoCo mjr), overlays, PNG images, snapshots.
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(PNG REQUIRED)
add_library(dwa3d_sim_render egl_context.cc image.cc renderer.cc run_renderer.cc)
target_link_libraries(dwa3d_sim_render PUBLIC dwa3d_sim_core dwa3d_sim_run dwa3d_sim_render_config
  dwa3d::planner nlohmann_json::nlohmann_json
  PRIVATE OpenGL::EGL OpenGL::OpenGL PNG::PNG)
target_include_directories(dwa3d_sim_render PUBLIC ${DWA3D_SIM_INCLUDE}/render)
# Its Impl holds anonymous-namespace types, which GCC's subobject-linkage check misreads once the
# file is included into a unity source.
set_source_files_properties(run_renderer.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
dwa3d_target_options(dwa3d_sim_render)
