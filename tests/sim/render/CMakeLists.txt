find_package(nlohmann_json 3 REQUIRED)
dwa3d_add_gtest(test_image LABEL unit SOURCES test_image.cc LIBS dwa3d_sim_render)
# Headless EGL rendering (Mesa llvmpipe here): the golden image, overlays where they belong,
# cameras, buffer limits.
dwa3d_add_gtest(test_renderer LABEL render SOURCES test_renderer.cc LIBS dwa3d_sim_render)
# Snapshots and video in runs, EGL made unavailable, dwa3d-sim render.
dwa3d_add_gtest(test_snapshots_cli LABEL render SOURCES test_snapshots_cli.cc
  LIBS dwa3d_test_support nlohmann_json::nlohmann_json dwa3d_sim_render)
add_dependencies(test_snapshots_cli dwa3d-sim)
