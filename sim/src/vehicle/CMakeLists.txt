# vehicle module (hexarotor, mixer, flight controller, disturbances): filled by its issue.
add_library(dwa3d_sim_vehicle INTERFACE)
target_link_libraries(dwa3d_sim_vehicle INTERFACE dwa3d_sim_core)
