# the planner's map against real OS0-32 frames from the simulator
dwa3d_add_gtest(test_map_real_scans LABEL integration SOURCES test_map_real_scans.cc
  LIBS dwa3d_sim_world dwa3d_test_support_planner)
# how long the map keeps the voxels a moving obstacle has left
dwa3d_add_gtest(test_map_ghosts LABEL integration SOURCES test_map_ghosts.cc
  LIBS dwa3d_sim_world dwa3d_sim_run dwa3d_test_support_planner)
