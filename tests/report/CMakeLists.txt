# dwa3d-sim report: the CLI (bad input, atomic output, the replay file) and the pages in a real
find_package(nlohmann_json 3 REQUIRED)
# browser (label browser; skipped, exit 77, only without chromium or tools/report/node_modules).
dwa3d_add_gtest(test_report_cli LABEL integration SOURCES test_report_cli.cc
  LIBS dwa3d_test_support nlohmann_json::nlohmann_json)
add_dependencies(test_report_cli dwa3d-sim)

add_test(NAME report.browser
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.sh $<TARGET_FILE:dwa3d-sim>
    ${DWA3D_SOURCE_DIR} ${CMAKE_BINARY_DIR}/report_browser)
set_tests_properties(report.browser PROPERTIES LABELS browser TIMEOUT 600 SKIP_RETURN_CODE 77)

dwa3d_add_gtest(test_replay LABEL unit SOURCES test_replay.cc LIBS dwa3d_sim_report)
