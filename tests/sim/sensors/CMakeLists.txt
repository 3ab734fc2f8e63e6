# tests of the sim sensors module
dwa3d_add_gtest(test_sim_sensors_unit LABEL unit
  SOURCES test_embree_scene.cc test_lidar.cc test_rangefinder.cc test_odometry.cc
  LIBS dwa3d_sim_sensors)
dwa3d_add_gtest(test_sim_sensors_integration LABEL integration
  SOURCES test_lidar_mjray.cc test_lidar_command.cc LIBS dwa3d_sim_sensors)
add_dependencies(test_sim_sensors_integration dwa3d-sim)
