# GTest suites. Every ctest test carries one label: unit, integration, scenario, render, browser
# (tests/report: the report in headless chromium) or lint.
find_package(GTest REQUIRED)
include(GoogleTest)

# dwa3d_add_gtest(NAME LABEL <label> SOURCES <files...> LIBS <targets...> [TIMEOUT s])
function(dwa3d_add_gtest name)
  # FIXTURE: a ctest fixture every discovered test requires (runs after its setup tests).
  cmake_parse_arguments(ARG "" "LABEL;TIMEOUT;FIXTURE" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_LABEL MATCHES "^(unit|integration|scenario|render)$")
    message(FATAL_ERROR "${name}: LABEL must be unit, integration, scenario or render")
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    DWA3D_SOURCE_DIR="${DWA3D_SOURCE_DIR}" DWA3D_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  dwa3d_target_options(${name})
  set(fixture)
  if(ARG_FIXTURE)
    set(fixture FIXTURES_REQUIRED ${ARG_FIXTURE})
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS ${ARG_LABEL} TIMEOUT ${ARG_TIMEOUT} ${fixture})
endfunction()

add_subdirectory(support)
add_subdirectory(planner)
add_subdirectory(sim)
add_subdirectory(scenarios)
add_subdirectory(batch)
add_subdirectory(figures)
add_subdirectory(report)
add_subdirectory(fuzz)
add_subdirectory(bad_inputs)
add_subdirectory(install)

# The installed planner package (planner/cmake/Dwa3dInstall.cmake) used by a project outside the
# tree: tests/planner/consumer, built against `cmake --install build/planner` in a scratch prefix.
get_target_property(_dwa3d_planner_bin dwa3d_planner BINARY_DIR)
add_test(NAME planner.consumer COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
  -DPLANNER_BUILD_DIR=${_dwa3d_planner_bin} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/planner_consumer
  -DCXX=${CMAKE_CXX_COMPILER} -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
  -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -DGENERATOR=${CMAKE_GENERATOR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/planner/consumer/consumer_test.cmake)
set_tests_properties(planner.consumer PROPERTIES LABELS integration TIMEOUT 300)

# Lint: every C++ source formatted by .clang-format (tools/check_format.sh --fix repairs it).
add_test(NAME lint.format COMMAND bash ${DWA3D_SOURCE_DIR}/tools/check_format.sh)
set_tests_properties(lint.format PROPERTIES LABELS lint TIMEOUT 300)
# Lint: docs/parameters.md's tables are what the structs' Serialize say (dwa3d-plan --parameters,
# dwa3d-sim parameters).
if(TARGET dwa3d-plan)
  add_test(NAME lint.parameters COMMAND bash ${DWA3D_SOURCE_DIR}/tools/check_parameters_doc.sh
    $<TARGET_FILE:dwa3d-plan> $<TARGET_FILE:dwa3d-sim>)
  set_tests_properties(lint.parameters PROPERTIES LABELS lint TIMEOUT 60)
endif()
