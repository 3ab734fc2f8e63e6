# tests of the sim vehicle module
dwa3d_add_gtest(test_vehicle_mixer LABEL unit SOURCES test_mixer.cc LIBS dwa3d_sim_vehicle)
dwa3d_add_gtest(test_vehicle_hexarotor LABEL unit SOURCES test_hexarotor.cc LIBS dwa3d_sim_vehicle)
dwa3d_add_gtest(test_vehicle_disturbances LABEL unit SOURCES test_disturbances.cc
  LIBS dwa3d_sim_vehicle)
dwa3d_add_gtest(test_vehicle_command_file LABEL unit SOURCES test_command_file.cc
  LIBS dwa3d_sim_vehicle)
dwa3d_add_gtest(test_vehicle_model LABEL unit SOURCES test_model.cc LIBS dwa3d_sim_vehicle)
dwa3d_add_gtest(test_vehicle_flight LABEL integration SOURCES test_vehicle_sim.cc
  LIBS dwa3d_sim_vehicle)
dwa3d_add_gtest(test_vehicle_fly_cli LABEL integration SOURCES test_fly_cli.cc)
add_dependencies(test_vehicle_fly_cli dwa3d-sim)
