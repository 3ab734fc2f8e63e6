# world module: scenario files (YAML) and the MJCF world they describe.
add_library(dwa3d_sim_world STATIC
  yaml_archive.cc
  scenario_schema.cc
  scenario_overrides.cc
  world_builder.cc
)
target_link_libraries(dwa3d_sim_world PUBLIC dwa3d_sim_run dwa3d_sim_vehicle dwa3d_sim_sensors
  dwa3d_sim_render_config dwa3d::planner
  PRIVATE yaml-cpp)
target_include_directories(dwa3d_sim_world PUBLIC ${DWA3D_SIM_INCLUDE}/world)
dwa3d_target_options(dwa3d_sim_world)
