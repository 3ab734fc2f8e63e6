dwa3d_add_gtest(test_clearance LABEL unit SOURCES test_clearance.cc LIBS dwa3d_sim_run)
dwa3d_add_gtest(test_criteria LABEL unit SOURCES test_criteria.cc LIBS dwa3d_sim_run)
dwa3d_add_gtest(test_mover LABEL unit SOURCES test_mover.cc LIBS dwa3d_sim_run)
dwa3d_add_gtest(test_loop LABEL unit SOURCES test_loop.cc LIBS dwa3d_sim_run)
dwa3d_add_gtest(test_recorder LABEL unit SOURCES test_recorder.cc LIBS dwa3d_sim_run)
dwa3d_add_gtest(test_closed_loop LABEL integration SOURCES test_closed_loop.cc LIBS dwa3d_sim_run
  TIMEOUT 900)
dwa3d_add_gtest(test_localization_loop LABEL integration SOURCES test_localization_loop.cc
  LIBS dwa3d_sim_run)
