# tests of the sim sensors module
dwa3d_add_gtest(test_embree_scene LABEL unit SOURCES test_embree_scene.cc LIBS dwa3d_sim_sensors)
dwa3d_add_gtest(test_lidar LABEL unit SOURCES test_lidar.cc LIBS dwa3d_sim_sensors)
dwa3d_add_gtest(test_rangefinder LABEL unit SOURCES test_rangefinder.cc LIBS dwa3d_sim_sensors)
dwa3d_add_gtest(test_odometry LABEL unit SOURCES test_odometry.cc LIBS dwa3d_sim_sensors)
dwa3d_add_gtest(test_lidar_mjray LABEL integration SOURCES test_lidar_mjray.cc
  LIBS dwa3d_sim_sensors)
dwa3d_add_gtest(test_lidar_command LABEL integration SOURCES test_lidar_command.cc)
add_dependencies(test_lidar_command dwa3d-sim)
