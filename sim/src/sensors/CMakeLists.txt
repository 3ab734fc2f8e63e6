# sensors module: OS0-32 LiDAR emulator on Embree 3, rangefinder, noise and faults.
add_library(dwa3d_sim_sensors
  embree_scene.cc
  faults.cc
  lidar.cc
  lidar_json.cc
  mt19937.cc
  odometry.cc
  rangefinder.cc
)
# The planner for its parameter descriptions only (param_info.h, validation.h: header-only).
target_link_libraries(dwa3d_sim_sensors PUBLIC dwa3d_sim_core dwa3d::planner embree
  nlohmann_json::nlohmann_json)
target_include_directories(dwa3d_sim_sensors PUBLIC ${DWA3D_SIM_INCLUDE}/sensors)
# Its scene types live in an anonymous namespace, which GCC's subobject-linkage check misreads
# once the file is included into a unity source.
# -ffp-contract=off: the unturned-plane shortcut repeats the general primitive's arithmetic, and a
# fused multiply-add in one of them only (a build for a CPU with FMA) would round differently.
set_source_files_properties(embree_scene.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON
  COMPILE_OPTIONS -ffp-contract=off)
dwa3d_target_options(dwa3d_sim_sensors)
