# vehicle module: hexarotor motors, mixer, flight controller, wind, and the 1 kHz vehicle stepper.
add_library(dwa3d_sim_vehicle STATIC
  hexarotor.cc
  mixer.cc
  disturbances.cc
  flight_controller.cc
  vehicle_sim.cc
  command_file.cc
)
# The planner for its parameter descriptions only (param_info.h, validation.h: header-only).
target_link_libraries(dwa3d_sim_vehicle PUBLIC dwa3d_sim_core dwa3d::planner)
target_include_directories(dwa3d_sim_vehicle PUBLIC ${DWA3D_SIM_INCLUDE}/vehicle)
dwa3d_target_options(dwa3d_sim_vehicle)
