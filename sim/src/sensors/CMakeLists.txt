# sensors module (OS0-32 on Embree, rangefinder, faults): filled by its issue.
add_library(dwa3d_sim_sensors INTERFACE)
target_link_libraries(dwa3d_sim_sensors INTERFACE dwa3d_sim_core embree)
