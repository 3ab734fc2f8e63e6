# The test support library (docs/testing.md): helpers shared by the test programs, included as
# "dwa3d/test/<name>.h".
#   dwa3d_test_support          running a program as a user would, temporary paths, CSV tables,
#                               the field names a Serialize visits
#   dwa3d_test_support_planner  an analytic box scene with an OS0-like scanner, voxel-for-voxel
#                               map comparison (needs the planner and GoogleTest)
add_library(dwa3d_test_support STATIC src/run_command.cc src/csv.cc)
target_include_directories(dwa3d_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
dwa3d_target_options(dwa3d_test_support)

add_library(dwa3d_test_support_planner INTERFACE)
target_include_directories(dwa3d_test_support_planner INTERFACE
  ${CMAKE_CURRENT_SOURCE_DIR}/planner/include)
target_link_libraries(dwa3d_test_support_planner INTERFACE dwa3d_planner_internal GTest::gtest)
