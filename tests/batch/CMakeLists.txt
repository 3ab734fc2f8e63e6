# tests of the batch module (sim/src/batch) and of dwa3d-sim sweep / merge
find_package(nlohmann_json 3 REQUIRED)
dwa3d_add_gtest(test_batch_unit LABEL unit
  SOURCES test_batch.cc test_child_process.cc test_driver.cc
  LIBS dwa3d_sim_batch dwa3d_test_support)

# Test only: the program test_sweep_cli gives `dwa3d-sim sweep --run-program` to make chosen runs
# crash or hang (docs/testing.md); every other run goes on to dwa3d-sim.
add_executable(dwa3d_fault_runner fault_runner.cc)
target_compile_definitions(dwa3d_fault_runner PRIVATE DWA3D_SIM="$<TARGET_FILE:dwa3d-sim>")
dwa3d_target_options(dwa3d_fault_runner)
add_dependencies(dwa3d_fault_runner dwa3d-sim)

dwa3d_add_gtest(test_sweep_cli LABEL integration SOURCES test_sweep_cli.cc
  LIBS dwa3d_test_support nlohmann_json::nlohmann_json TIMEOUT 600)
add_dependencies(test_sweep_cli dwa3d-sim dwa3d_fault_runner)
