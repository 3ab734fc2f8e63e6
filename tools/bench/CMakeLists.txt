# DWA-3D: one planning cycle in a 6 x 6 x 3 m room; scene shared with the planner tests.
add_executable(bench_dwa3d bench_dwa3d.cc)
target_link_libraries(bench_dwa3d PRIVATE dwa3d_test_support_planner benchmark::benchmark)
dwa3d_target_options(bench_dwa3d)
# OS0-32 emulator (Embree vs mj_ray); scenes shared with the sensor tests.
add_executable(bench_lidar bench_lidar.cc)
target_link_libraries(bench_lidar PRIVATE dwa3d_sim_sensors benchmark::benchmark)
target_include_directories(bench_lidar PRIVATE ${DWA3D_SOURCE_DIR}/tests/sim/sensors)
dwa3d_target_options(bench_lidar)
# Vehicle: physics + controller steps per second at 1 kHz.
add_executable(bench_vehicle bench_vehicle.cc)
target_link_libraries(bench_vehicle PRIVATE dwa3d_sim_vehicle dwa3d_sim_world benchmark::benchmark)
target_compile_definitions(bench_vehicle PRIVATE DWA3D_SOURCE_DIR="${DWA3D_SOURCE_DIR}")
dwa3d_target_options(bench_vehicle)
# Global planning: time to a first solution, cost after 1 s.
if(TARGET dwa3d_planner_io)
  add_executable(bench_global bench_global.cc)
  target_link_libraries(bench_global PRIVATE dwa3d_planner_io benchmark::benchmark)
  target_compile_definitions(bench_global PRIVATE DWA3D_SOURCE_DIR="${DWA3D_SOURCE_DIR}")
  dwa3d_target_options(bench_global)
endif()
# Offscreen rendering: ms per 1280 x 720 frame with and without the voxel overlay.
add_executable(bench_render bench_render.cc)
target_link_libraries(bench_render PRIVATE dwa3d_sim_render dwa3d_sim_world benchmark::benchmark)
target_compile_definitions(bench_render PRIVATE DWA3D_SOURCE_DIR="${DWA3D_SOURCE_DIR}")
dwa3d_target_options(bench_render)
# The closed loop, stage by stage, fast paths against the reference paths (three scenes).
find_package(CLI11 REQUIRED)
add_executable(bench_loop bench_loop.cc)
target_link_libraries(bench_loop PRIVATE dwa3d_sim_world dwa3d_sim_run CLI11::CLI11)
target_compile_definitions(bench_loop PRIVATE DWA3D_SOURCE_DIR="${DWA3D_SOURCE_DIR}")
dwa3d_target_options(bench_loop)
# Map insertion: fast grid against OctoMap's insertPointCloud on real OS0-32 frames.
add_executable(bench_map bench_map.cc)
target_link_libraries(bench_map PRIVATE dwa3d_sim_world dwa3d_planner_internal benchmark::benchmark)
target_include_directories(bench_map PRIVATE ${DWA3D_SOURCE_DIR}/tests/sim/map)
target_compile_definitions(bench_map PRIVATE DWA3D_SOURCE_DIR="${DWA3D_SOURCE_DIR}")
dwa3d_target_options(bench_map)
