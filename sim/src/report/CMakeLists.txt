# report module: the replay recorder (a run observer), the world as JSON, and the static report
# site of a run, suite or sweep folder (dwa3d-sim report).
add_library(dwa3d_sim_report replay.cc report.cc)
target_link_libraries(dwa3d_sim_report PUBLIC dwa3d_sim_core dwa3d_sim_run dwa3d_sim_world
  dwa3d::planner nlohmann_json::nlohmann_json)
target_include_directories(dwa3d_sim_report PUBLIC ${DWA3D_SIM_INCLUDE}/report)
dwa3d_target_options(dwa3d_sim_report)
