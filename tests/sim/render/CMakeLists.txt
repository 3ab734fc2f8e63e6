find_package(nlohmann_json 3 REQUIRED)
dwa3d_add_gtest(test_sim_render_unit LABEL unit SOURCES test_image.cc LIBS dwa3d_sim_render)
# Headless EGL rendering (Mesa llvmpipe here): the golden image, overlays where they belong,
# cameras, buffer limits (test_renderer.cc); snapshots and video in runs, EGL made unavailable,
# dwa3d-sim render (test_snapshots_cli.cc).
dwa3d_add_gtest(test_sim_render LABEL render SOURCES test_renderer.cc test_snapshots_cli.cc
  LIBS dwa3d_test_support nlohmann_json::nlohmann_json dwa3d_sim_render)
add_dependencies(test_sim_render dwa3d-sim)
