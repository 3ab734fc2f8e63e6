dwa3d_add_gtest(test_dwa3d_terms LABEL unit SOURCES test_terms.cc LIBS dwa3d_planner)
dwa3d_add_gtest(test_dwa3d_params LABEL unit SOURCES test_params.cc LIBS dwa3d_planner
  dwa3d_test_support)
dwa3d_add_gtest(test_occupancy_map LABEL unit SOURCES test_occupancy_map.cc LIBS dwa3d_planner)
dwa3d_add_gtest(test_map_insertion LABEL unit SOURCES test_map_insertion.cc
  LIBS dwa3d_test_support_planner dwa3d_planner_internal)
dwa3d_add_gtest(test_dwa3d_planner LABEL unit SOURCES test_dwa3d_planner.cc LIBS dwa3d_planner)
dwa3d_add_gtest(test_dense_cast LABEL unit SOURCES test_dense_cast.cc
  LIBS dwa3d_test_support_planner)
dwa3d_add_gtest(test_clearance_grid LABEL unit SOURCES test_clearance_grid.cc
  LIBS dwa3d_planner_internal)
dwa3d_add_gtest(test_sweep_lines LABEL unit SOURCES test_sweep_lines.cc
  LIBS dwa3d_planner_internal)
dwa3d_add_gtest(test_navigator LABEL integration SOURCES test_navigator.cc
  LIBS dwa3d_test_support_planner)
dwa3d_add_gtest(test_height_fusion LABEL unit SOURCES test_height_fusion.cc LIBS dwa3d_planner)

# The JSON tools and their tests (built when nlohmann-json and CLI11 are present).
if(TARGET dwa3d_planner_io)
  find_package(nlohmann_json 3 REQUIRED)
  dwa3d_add_gtest(test_global_planner LABEL unit SOURCES test_global_planner.cc
    LIBS dwa3d_planner_io dwa3d_planner_internal)
  dwa3d_add_gtest(test_dwa3d_plan_cli LABEL integration SOURCES test_dwa3d_plan_cli.cc
    LIBS dwa3d_test_support nlohmann_json::nlohmann_json)
  add_dependencies(test_dwa3d_plan_cli dwa3d-plan)
  dwa3d_add_gtest(test_dwa3d_global_cli LABEL integration SOURCES test_dwa3d_global_cli.cc
    LIBS dwa3d_test_support nlohmann_json::nlohmann_json)
  add_dependencies(test_dwa3d_global_cli dwa3d-global)
endif()
