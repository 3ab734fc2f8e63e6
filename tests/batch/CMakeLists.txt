# tests of the batch module (sim/src/batch) and of dwa3d-sim sweep / merge
find_package(nlohmann_json 3 REQUIRED)
dwa3d_add_gtest(test_batch LABEL unit SOURCES test_batch.cc LIBS dwa3d_sim_batch)
dwa3d_add_gtest(test_child_process LABEL unit SOURCES test_child_process.cc LIBS dwa3d_sim_batch)
dwa3d_add_gtest(test_sweep_cli LABEL integration SOURCES test_sweep_cli.cc
  LIBS nlohmann_json::nlohmann_json TIMEOUT 600)
add_dependencies(test_sweep_cli dwa3d-sim)
