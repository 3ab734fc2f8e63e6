find_package(nlohmann_json 3 REQUIRED)
# The scenario suite: every scenarios/*.yaml flown closed loop by dwa3d-sim run (label scenario).
# Its results land in build/runs/<name>/.
file(GLOB DWA3D_SCENARIOS CONFIGURE_DEPENDS ${DWA3D_SOURCE_DIR}/scenarios/*.yaml)
foreach(scenario ${DWA3D_SCENARIOS})
  get_filename_component(name ${scenario} NAME_WE)
  add_test(NAME scenario.${name}
    COMMAND dwa3d-sim run ${scenario} --out ${CMAKE_BINARY_DIR}/runs/${name})
  set_tests_properties(scenario.${name} PROPERTIES LABELS scenario TIMEOUT 900
    FIXTURES_SETUP scenario_runs)
endforeach()

# Scenario-specific checks on those results (build/runs/<name>/summary.json, trajectory.csv).
dwa3d_add_gtest(test_scenario_results LABEL scenario FIXTURE scenario_runs
  SOURCES test_scenario_results.cc LIBS nlohmann_json::nlohmann_json)

dwa3d_add_gtest(test_run_cli LABEL integration SOURCES test_run_cli.cc
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_run_cli dwa3d-sim)
