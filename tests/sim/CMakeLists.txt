dwa3d_add_gtest(test_mujoco_handle LABEL unit SOURCES test_mujoco_handle.cc LIBS dwa3d_sim_core)
add_subdirectory(vehicle)
add_subdirectory(sensors)
