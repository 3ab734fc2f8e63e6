# The planner's map against real OS0-32 frames from the simulator (test_map_real_scans.cc), and
# how long it keeps the voxels a moving obstacle has left (test_map_ghosts.cc), and the moving
# obstacles tracked from them (test_motion_tracker.cc).
dwa3d_add_gtest(test_sim_map_integration LABEL integration
  SOURCES test_map_real_scans.cc test_map_ghosts.cc test_motion_tracker.cc
  LIBS dwa3d_sim_world dwa3d_sim_run dwa3d_test_support_planner)
