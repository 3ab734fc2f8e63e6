# The installed dwa3d-sim finds its default model in PREFIX/share/dwa3d/models from any working
# directory (cmake --install into a temporary prefix; docs/testing.md).
add_test(NAME install.default_model
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR} ${DWA3D_SOURCE_DIR})
set_tests_properties(install.default_model PROPERTIES LABELS integration TIMEOUT 300)
