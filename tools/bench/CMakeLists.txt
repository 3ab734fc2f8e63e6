add_executable(bench_dwa3d bench_dwa3d.cc)
target_link_libraries(bench_dwa3d PRIVATE dwa3d_planner benchmark::benchmark)
dwa3d_target_options(bench_dwa3d)
