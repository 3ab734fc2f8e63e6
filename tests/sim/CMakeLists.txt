dwa3d_add_gtest(test_sim_unit LABEL unit SOURCES test_mujoco_handle.cc test_files.cc
  LIBS dwa3d_sim_core)
add_subdirectory(vehicle)
add_subdirectory(sensors)
add_subdirectory(run)
add_subdirectory(world)
add_subdirectory(render)
add_subdirectory(map)
