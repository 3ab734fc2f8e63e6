# tests of the sim vehicle module
dwa3d_add_gtest(test_sim_vehicle_unit LABEL unit
  SOURCES test_mixer.cc test_hexarotor.cc test_disturbances.cc test_command_file.cc test_model.cc
  LIBS dwa3d_sim_vehicle)
dwa3d_add_gtest(test_sim_vehicle_integration LABEL integration
  SOURCES test_vehicle_sim.cc test_fly_cli.cc LIBS dwa3d_sim_vehicle)
add_dependencies(test_sim_vehicle_integration dwa3d-sim)
