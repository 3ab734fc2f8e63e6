# tools/figures.py on a run flown here (label integration): dwa3d-sim run flies
# tests/data/figures/short_wall.yaml into build/tests/figures/work/run, then test_figures.py checks
# the figures and the comparison table made from it, from a suite-like folder, and bad input.
add_test(NAME figures.from_fresh_run
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_figures.sh $<TARGET_FILE_DIR:dwa3d-sim>
          ${DWA3D_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(figures.from_fresh_run PROPERTIES LABELS integration TIMEOUT 300)

# tools/fidelity_report.py (docs/fidelity.md) on a sweep folder made up by the test, whose every
# cell is known; nothing flies (label unit).
add_test(NAME figures.fidelity_report
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_fidelity_report.py ${DWA3D_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/fidelity_work)
set_tests_properties(figures.fidelity_report PROPERTIES LABELS unit TIMEOUT 120)
