// The offscreen renderer on Mesa's llvmpipe (EGL surfaceless here): a golden image, overlays
// where they project, every camera, and the limits. Set DWA3D_UPDATE_GOLDEN=1 to rewrite the
// golden image (then look at it before committing it).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "dwa3d/sim/mujoco_handle.h"
#include "dwa3d/sim/render/renderer.h"

namespace dwa3d::sim::render {
namespace {

namespace fs = std::filesystem;

constexpr const char* kScene = R"(
<mujoco model="golden">
  <visual>
    <global offwidth="320" offheight="240"/>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.5 0.5 0.5"/>
  </visual>
  <worldbody>
    <light pos="0 0 6" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="5 5 0.1" rgba="0.45 0.45 0.5 1"/>
    <geom name="crate" type="box" pos="1.2 0.8 0.5" size="0.3 0.3 0.5" rgba="0.8 0.3 0.2 1"/>
    <geom name="pillar" type="cylinder" pos="-1.2 0.6 0.75" size="0.2 0.75"
          rgba="0.2 0.5 0.8 1"/>
    <camera name="golden" pos="0 -5 3" xyaxes="1 0 0 0 0.4472136 0.8944272"/>
  </worldbody>
</mujoco>)";

const Eigen::Vector3d kGoal(0.0, 0.0, 1.0);
const Eigen::Vector3d kSubgoal(0.6, -1.0, 1.2);
const Eigen::Vector3d kVoxel(-0.5, 1.5, 0.25);

Overlays SceneOverlays() {
  Overlays o;
  for (int i = 0; i <= 20; ++i) {  // a straight flight at 0.3 m, faster and faster
    o.trajectory_W.emplace_back(-2.0 + 0.2 * i, -1.5, 0.3);
    o.speed_mps.push_back(0.05 * i);
  }
  o.speed_max_mps = 1.0;
  o.global_path_W = {{-2, -1, 1.5}, {0, -0.5, 1.5}, {2, -1, 1.5}};
  o.subgoal_W = kSubgoal;
  o.goals_W = {kGoal};
  for (int i = 0; i < 5; ++i) o.voxels.push_back({kVoxel + Eigen::Vector3d(0.1 * i, 0, 0), 0.1});
  for (int i = 0; i < 50; ++i) o.lidar_points_W.emplace_back(1.0f, 0.5f, 0.1f + 0.02f * i);
  o.beam.push_back({{-1.5, -2.0, 2.0}, Eigen::Vector3d::UnitX(), 1.5, 1.0});  // met at 1 m
  return o;
}

struct Gl {
  ModelPtr model = LoadModelString(kScene, "golden.xml");
  DataPtr data = MakeData(*model);
  std::unique_ptr<EglContext> gl = EglContext::Create();  // the test fails if EGL is missing
  Renderer renderer{*model, *gl};
  Gl() { mj_forward(model.get(), data.get()); }
};

fs::path FailureDir() {
  const fs::path d = fs::path(DWA3D_BIN_DIR).parent_path() / "test-output" / "render";
  fs::create_directories(d);
  return d;
}

// The pixel's colour, and whether any pixel within `r` of it passes `pred`.
template <class P>
bool AnyNear(const RgbImage& im, const Eigen::Vector2d& px, int r, P pred) {
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      const int x = static_cast<int>(px.x()) + dx, y = static_cast<int>(px.y()) + dy;
      if (x >= 0 && y >= 0 && x < im.width && y < im.height && pred(im.at(x, y))) return true;
    }
  }
  return false;
}

TEST(Renderer, ReportsTheGlRendererItRunsOn) {
  Gl g;
  EXPECT_FALSE(g.renderer.gl_info().renderer.empty());
  EXPECT_TRUE(g.renderer.gl_info().platform == "surfaceless" ||
              g.renderer.gl_info().platform == "device");
  std::cout << "GL: " << g.renderer.gl_info().renderer << " (" << g.renderer.gl_info().platform
            << ")\n";
  EXPECT_EQ(g.renderer.buffer_width(), 320);
  EXPECT_EQ(g.renderer.buffer_height(), 240);
}

TEST(Renderer, GoldenSceneMatchesTheStoredImage) {
  Gl g;
  const RgbImage image = g.renderer.Render(*g.data, "golden", 320, 240, SceneOverlays(), "golden");
  EXPECT_GT(LuminanceStdDev(image), 15.0) << "the image is (nearly) blank";
  const fs::path golden = fs::path(DWA3D_SOURCE_DIR) / "tests/data/render/golden_scene.png";
  if (std::getenv("DWA3D_UPDATE_GOLDEN") != nullptr) {
    WritePng(golden, image);
    GTEST_SKIP() << "wrote " << golden;
  }
  const RgbImage expected = ReadPng(golden);
  const double rms = RmsDifference(image, expected);
  std::cout << "RMS difference to the golden image: " << rms << " / 255\n";
  if (rms > 10.0) {
    const fs::path dir = FailureDir();
    WritePng(dir / "golden_scene.actual.png", image);
    WritePng(dir / "golden_scene.diff.png", DifferenceImage(image, expected));
    ADD_FAILURE() << "RMS " << rms << " > 10 / 255; actual and difference images in " << dir;
  }
}

TEST(Renderer, OverlaysAppearWhereTheyProject) {
  Gl g;
  const RgbImage bare = g.renderer.Render(*g.data, "golden", 320, 240, Overlays{});
  const RgbImage im = g.renderer.Render(*g.data, "golden", 320, 240, SceneOverlays());
  auto at = [&](const Eigen::Vector3d& p) {
    const auto px = g.renderer.Project(p);
    EXPECT_TRUE(px.has_value());
    EXPECT_GE(px->x(), 0);
    EXPECT_LT(px->x(), 320);
    EXPECT_GE(px->y(), 0);
    EXPECT_LT(px->y(), 240);
    return *px;
  };
  const auto green = [](const std::uint8_t* p) { return p[1] > p[0] + 60 && p[1] > p[2] + 60; };
  const auto yellow = [](const std::uint8_t* p) {
    return p[0] > 150 && p[1] > 130 && p[2] < p[1] - 60;
  };
  const auto red = [](const std::uint8_t* p) { return p[0] > p[1] + 80 && p[0] > p[2] + 80; };
  EXPECT_TRUE(AnyNear(im, at(kGoal), 1, green)) << "the goal";
  EXPECT_FALSE(AnyNear(bare, at(kGoal), 1, green));
  EXPECT_TRUE(AnyNear(im, at(kSubgoal), 1, yellow)) << "the subgoal";
  EXPECT_TRUE(AnyNear(im, at({-1.5 + 0.5, -2.0, 2.0}), 2, red)) << "the beam ray that hit";
  // Where the trajectory, the path and a voxel are, the image changed.
  const auto changed = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d px = at(p);
    const std::uint8_t* a = im.at(static_cast<int>(px.x()), static_cast<int>(px.y()));
    const std::uint8_t* b = bare.at(static_cast<int>(px.x()), static_cast<int>(px.y()));
    return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) > 40;
  };
  EXPECT_TRUE(changed({0.0, -1.5, 0.3})) << "the trajectory";
  EXPECT_TRUE(changed({0.0, -0.5, 1.5})) << "the global path";
  EXPECT_TRUE(changed(kVoxel + Eigen::Vector3d(0.2, 0, 0))) << "a voxel";
  // Project agrees with the scene: the crate's top centre is crate-coloured.
  const Eigen::Vector2d crate = at({1.2, 0.8, 1.0});
  const std::uint8_t* c = bare.at(static_cast<int>(crate.x()), static_cast<int>(crate.y()) + 2);
  EXPECT_GT(c[0], c[2] + 40);
}

TEST(Renderer, SizeBeyondTheOffscreenBufferIsAnError) {
  Gl g;
  try {
    g.renderer.Render(*g.data, "golden", 640, 240, Overlays{});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("offscreen buffer 320x240"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(g.renderer.Render(*g.data, "golden", 0, 10, Overlays{}), std::invalid_argument);
}

TEST(Renderer, CamerasByName) {
  Gl g;
  EXPECT_THROW(g.renderer.CheckCamera("nope"), std::invalid_argument);
  EXPECT_THROW(g.renderer.CheckCamera("chase"), std::invalid_argument);    // no vehicle here
  EXPECT_THROW(g.renderer.CheckCamera("forward"), std::invalid_argument);  // no fpv camera
  for (const char* camera : {"top", "side", "golden"}) {
    const RgbImage im = g.renderer.Render(*g.data, camera, 320, 240, Overlays{});
    EXPECT_GT(LuminanceStdDev(im), 5.0) << camera;
  }
  // Top: +x to the right, +y up; side: +x to the right, +z up.
  g.renderer.Render(*g.data, "top", 320, 240, Overlays{});
  EXPECT_LT(g.renderer.Project({-1, 0, 0})->x(), g.renderer.Project({1, 0, 0})->x());
  EXPECT_GT(g.renderer.Project({0, -1, 0})->y(), g.renderer.Project({0, 1, 0})->y());
  g.renderer.Render(*g.data, "side", 320, 240, Overlays{});
  EXPECT_LT(g.renderer.Project({-1, 0, 1})->x(), g.renderer.Project({1, 0, 1})->x());
  EXPECT_GT(g.renderer.Project({0, 0, 0})->y(), g.renderer.Project({0, 0, 1})->y());
}

TEST(Renderer, VehicleCamerasFollowTheDrone) {
  const fs::path vehicle = fs::path(DWA3D_SOURCE_DIR) / "models/hexarotor_f550.xml";
  ModelPtr model = LoadModelFile(vehicle);
  DataPtr data = MakeData(*model);
  data->qpos[2] = 1.0;  // the free joint's z
  mj_forward(model.get(), data.get());
  const auto gl = EglContext::Create();
  Renderer renderer(*model, *gl);
  for (const char* camera : {"chase", "forward"}) {
    const RgbImage im = renderer.Render(*data, camera, 640, 360, Overlays{});
    EXPECT_GT(LuminanceStdDev(im), 3.0) << camera;
  }
  // The chase camera looks at the drone: its centre projects to the middle of the image.
  renderer.Render(*data, "chase", 640, 360, Overlays{});
  const auto px = renderer.Project({0, 0, 1});
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR(px->x(), 320, 2);
  EXPECT_NEAR(px->y(), 180, 2);
}

TEST(Renderer, OccupiedVoxelsComeFromTheMap) {
  OccupancyMap map;
  map.SetOccupied({0.05, 0.05, 0.05});
  map.SetOccupied({1.05, 0.05, 2.05});
  std::vector<Voxel> v = OccupiedVoxels(map);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_NEAR(v[0].size_m, 0.1, 1e-9);
  v = OccupiedVoxels(map, 1);  // capped: the lowest is kept
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NEAR(v[0].center_W.z(), 0.05, 1e-6);
}

}  // namespace
}  // namespace dwa3d::sim::render
