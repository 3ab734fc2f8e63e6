# dwa3d-sim: one program, one subcommand per file (*_command.cc), registered in dwa3d_sim.cc.
add_executable(dwa3d-sim
  dwa3d_sim.cc
  fly_command.cc
  lidar_command.cc
  run_command.cc
  render_command.cc
  suite_command.cc
  sweep_command.cc
  merge_command.cc
  report_command.cc
  test_fault_command.cc
)
target_link_libraries(dwa3d-sim PRIVATE dwa3d_sim_vehicle dwa3d_sim_sensors dwa3d_sim_world
  dwa3d_sim_run dwa3d_sim_batch dwa3d_sim_render dwa3d_sim_report CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(dwa3d-sim PRIVATE DWA3D_SOURCE_DIR="${DWA3D_SOURCE_DIR}")
target_include_directories(dwa3d-sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
dwa3d_target_options(dwa3d-sim)
