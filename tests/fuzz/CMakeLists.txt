# libFuzzer harnesses for every input parser (README.md here). With DWA3D_FUZZ (clang) each is a
# libFuzzer program (tools/fuzz.sh runs them); otherwise each links with replay_main.cc and ctest
# replays its corpus and its regression inputs: tests fuzz.replay.<harness>, labels unit and fuzz.
set(dwa3d_fuzz_harnesses
  "fuzz_scenario_yaml:dwa3d_sim_world"
  "fuzz_sweep_file:dwa3d_sim_batch"
  "fuzz_plan_case:dwa3d_planner_io"
  "fuzz_global_case:dwa3d_planner_io"
  "fuzz_command_csv:dwa3d_sim_vehicle"
  "fuzz_beam_metadata:dwa3d_sim_sensors"
  "fuzz_lidar_config:dwa3d_sim_sensors"
  "fuzz_mesh_stl:dwa3d_sim_world"
  "fuzz_mesh_obj:dwa3d_sim_world"
  "fuzz_mjcf_include:dwa3d_sim_world"
)
foreach(entry IN LISTS dwa3d_fuzz_harnesses)
  string(REPLACE ":" ";" entry "${entry}")
  list(GET entry 0 harness)
  list(GET entry 1 lib)
  if(NOT TARGET ${lib})
    continue()  # dwa3d_planner_io needs nlohmann-json and CLI11
  endif()
  if(DWA3D_FUZZ)
    add_executable(${harness} ${harness}.cc)
    target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${harness} ${harness}.cc replay_main.cc)
    add_test(NAME fuzz.replay.${harness}
      COMMAND ${harness} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${harness}
              ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${harness})
    set_tests_properties(fuzz.replay.${harness} PROPERTIES LABELS "unit;fuzz" TIMEOUT 300)
  endif()
  target_link_libraries(${harness} PRIVATE ${lib})
  target_compile_definitions(${harness} PRIVATE DWA3D_SOURCE_DIR="${DWA3D_SOURCE_DIR}")
  dwa3d_target_options(${harness})
endforeach()
