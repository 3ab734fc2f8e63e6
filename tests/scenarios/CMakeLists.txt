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
# The faults family: scenarios/faults/*.yaml (sensor and planner faults in the closed loop,
# docs/hardening.md "Faults"), results in build/runs/faults/<name>/.
file(GLOB DWA3D_FAULT_SCENARIOS CONFIGURE_DEPENDS ${DWA3D_SOURCE_DIR}/scenarios/faults/*.yaml)
foreach(scenario ${DWA3D_FAULT_SCENARIOS})
  get_filename_component(name ${scenario} NAME_WE)
  add_test(NAME scenario.faults.${name}
    COMMAND dwa3d-sim run ${scenario} --out ${CMAKE_BINARY_DIR}/runs/faults/${name})
  set_tests_properties(scenario.faults.${name} PROPERTIES LABELS scenario TIMEOUT 900
    FIXTURES_SETUP scenario_runs)
endforeach()

# Scenario-specific checks on those results (build/runs/<name>/summary.json, trajectory.csv).
dwa3d_add_gtest(test_scenario_results LABEL scenario FIXTURE scenario_runs
  SOURCES test_scenario_results.cc LIBS nlohmann_json::nlohmann_json)

# dwa3d-sim run as a user calls it (test_run_cli.cc); SIGKILL at 20 moments: run never leaves a
# partial or stale summary.json, and a killed and resumed sweep ends with the uninterrupted
# results (test_crash_consistency.cc, docs/hardening.md "Crash consistency").
dwa3d_add_gtest(test_scenarios_integration LABEL integration
  SOURCES test_run_cli.cc test_crash_consistency.cc
  LIBS dwa3d_test_support nlohmann_json::nlohmann_json TIMEOUT 600)
add_dependencies(test_scenarios_integration dwa3d-sim)

# Exactness: the fast paths (dense DWA-3D ray casts, block-grid map insertion) and the reference
# paths (OctoMap CastRay, OctoMap insertion) fly the same run, byte for byte: trajectory.csv,
# paths.json and the simulated fields of summary.json (tools/check_identical.py; the whole suite:
# tools/check_identical.py -j 2).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
foreach(name wall_lateral wall_vertical wall_lateral_rrt_star wall_vertical_rrt_star
             wall_lateral_rrt_star_size_aware wall_vertical_rrt_star_size_aware narrow_gaps)
  add_test(NAME identical.${name}
    COMMAND ${Python3_EXECUTABLE} ${DWA3D_SOURCE_DIR}/tools/check_identical.py
      ${DWA3D_SOURCE_DIR}/scenarios/${name}.yaml --sim $<TARGET_FILE:dwa3d-sim>)
  set_tests_properties(identical.${name} PROPERTIES LABELS scenario TIMEOUT 900)
endforeach()

