# The planner's tests, one program per label (each program's sources compile as unity units in
# CI's builds: GoogleTest's code once per unit, not once per file).
set(unit_sources test_terms.cc test_params.cc test_occupancy_map.cc test_map_insertion.cc
  test_dwa3d_planner.cc test_dense_cast.cc test_clearance_grid.cc test_sweep_lines.cc
  test_height_fusion.cc test_huge_pages.cc test_nearest_occupied.cc)
set(unit_libs dwa3d_planner dwa3d_test_support dwa3d_test_support_planner dwa3d_planner_internal)
set(integration_sources test_navigator.cc)
set(integration_libs dwa3d_test_support_planner)
# The JSON tools and their tests (built when nlohmann-json and CLI11 are present).
if(TARGET dwa3d_planner_io)
  find_package(nlohmann_json 3 REQUIRED)
  list(APPEND unit_sources test_global_planner.cc)
  list(APPEND unit_libs dwa3d_planner_io)
  list(APPEND integration_sources test_dwa3d_plan_cli.cc test_dwa3d_global_cli.cc)
  list(APPEND integration_libs dwa3d_test_support nlohmann_json::nlohmann_json)
endif()
dwa3d_add_gtest(test_planner_unit LABEL unit SOURCES ${unit_sources} LIBS ${unit_libs})
dwa3d_add_gtest(test_planner_integration LABEL integration SOURCES ${integration_sources}
  LIBS ${integration_libs})
if(TARGET dwa3d_planner_io)
  add_dependencies(test_planner_integration dwa3d-plan dwa3d-global)
endif()
# It compiles the nearest-neighbour grid's AVX-512 code (src/global/grid_nearest.h), which must
# repeat OMPL's distances: no fused multiply-adds, as in the planner's own build.
if(TARGET dwa3d_planner_io)
  set_source_files_properties(test_global_planner.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
endif()
