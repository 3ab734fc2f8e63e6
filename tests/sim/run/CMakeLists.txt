dwa3d_add_gtest(test_sim_run_unit LABEL unit
  SOURCES test_clearance.cc test_criteria.cc test_mover.cc test_loop.cc test_recorder.cc
  LIBS dwa3d_sim_run)
dwa3d_add_gtest(test_sim_run_integration LABEL integration
  SOURCES test_closed_loop.cc test_localization_loop.cc LIBS dwa3d_sim_run TIMEOUT 900)
