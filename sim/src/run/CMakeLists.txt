# run module: the closed loop (vehicle + sensors + the planner library), metrics.
add_library(dwa3d_sim_run simulation.cc loop.cc clearance.cc recorder.cc criteria.cc mover.cc)
target_link_libraries(dwa3d_sim_run PUBLIC dwa3d_sim_vehicle dwa3d_sim_sensors dwa3d::planner
  nlohmann_json::nlohmann_json)
target_include_directories(dwa3d_sim_run PUBLIC ${DWA3D_SIM_INCLUDE}/run)
dwa3d_target_options(dwa3d_sim_run)
