# tests of the sim world module: scenario files and the MJCF world builder
dwa3d_add_gtest(test_sim_world_unit LABEL unit
  SOURCES test_scenario.cc test_parameters.cc test_world_builder.cc
  LIBS dwa3d_sim_world dwa3d_test_support)
