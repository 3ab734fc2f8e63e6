# tests of the sim world module: scenario files and the MJCF world builder
dwa3d_add_gtest(test_scenario LABEL unit SOURCES test_scenario.cc test_parameters.cc LIBS dwa3d_sim_world
  dwa3d_test_support)
dwa3d_add_gtest(test_world_builder LABEL unit SOURCES test_world_builder.cc LIBS dwa3d_sim_world)
