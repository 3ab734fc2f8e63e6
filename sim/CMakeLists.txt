# libdwa3d_sim: MuJoCo hexarotor, Embree OS0-32, closed loop, rendering. Each module below is its
# own static library so that modules build and test independently; dwa3d_sim links them all.
# Each has its own include directory, include/MODULE/dwa3d/sim/MODULE/, made public by its own
# library only: a module that includes another's header without linking it does not build, so the
# layering (core <- vehicle, sensors <- run <- world <- report, batch; run <- render) is the
# build's.
set(DWA3D_SIM_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(mujoco 2.2 REQUIRED)
find_package(embree 3.13 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)

add_library(dwa3d_sim_core src/mujoco_handle.cc src/atomic_file.cc src/input_file.cc)
target_include_directories(dwa3d_sim_core PUBLIC ${DWA3D_SIM_INCLUDE}/core)
# The render settings a scenario holds (plain structs): the world module reads them without
# linking the renderer and its EGL.
add_library(dwa3d_sim_render_config INTERFACE)
target_include_directories(dwa3d_sim_render_config INTERFACE ${DWA3D_SIM_INCLUDE}/render_config)
target_link_libraries(dwa3d_sim_render_config INTERFACE dwa3d::planner)
target_link_libraries(dwa3d_sim_core PUBLIC mujoco::mujoco Eigen3::Eigen)
dwa3d_target_options(dwa3d_sim_core)

add_subdirectory(src/vehicle)
add_subdirectory(src/sensors)
add_subdirectory(src/world)
add_subdirectory(src/run)
add_subdirectory(src/batch)
add_subdirectory(src/render)
add_subdirectory(src/report)
add_subdirectory(apps)
