# dwa3d-sim: one program, one subcommand per file (*_command.cc), registered in dwa3d_sim.cc.
add_executable(dwa3d-sim
  dwa3d_sim.cc
  default_model.cc
  fly_command.cc
  lidar_command.cc
  run_command.cc
  render_command.cc
  suite_command.cc
  sweep_command.cc
  merge_command.cc
  report_command.cc
  parameters_command.cc
)
target_link_libraries(dwa3d-sim PRIVATE dwa3d_sim_vehicle dwa3d_sim_sensors dwa3d_sim_world
  dwa3d_sim_run dwa3d_sim_batch dwa3d_sim_render dwa3d_sim_report CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(dwa3d-sim PRIVATE DWA3D_SOURCE_DIR="${DWA3D_SOURCE_DIR}")
target_include_directories(dwa3d-sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
dwa3d_target_options(dwa3d-sim)

# Installed layout: PREFIX/bin/dwa3d-sim finds its model in PREFIX/share/dwa3d/models
# (DefaultVehicleModel, default_model.cc); the relative paths are fixed for that reason. The
# link path stays in the installed RPATH so that a MuJoCo outside the system folders is found.
set_target_properties(dwa3d-sim PROPERTIES INSTALL_RPATH_USE_LINK_PATH TRUE)
install(TARGETS dwa3d-sim RUNTIME DESTINATION bin)
install(DIRECTORY ${DWA3D_SOURCE_DIR}/models/ DESTINATION share/dwa3d/models)
