// The Embree scene against MuJoCo's own mj_ray on every ray of one OS0-32 frame.
#include <gtest/gtest.h>

#include <cmath>

#include "dwa3d/sim/sensors/embree_scene.h"
#include "dwa3d/sim/sensors/lidar.h"
#include "test_models.h"

namespace dwa3d::sim::sensors {
namespace {

using testing::ExpectNoMujocoWarnings;
using testing::Mjcf;

// Every supported geom type, static and moving, rotated, partly out of the sensor's way.
const std::string kClutter = R"(
  <geom name="ground" type="plane" size="0 0 1"/>
  <geom name="wall_px" type="box" pos="8 0 2" size="0.1 8 2"/>
  <geom name="wall_ny" type="box" pos="0 -6 2" size="8 0.1 2" euler="0.1 0 0"/>
  <geom name="ball" type="sphere" pos="2 1 1.5" size="0.6"/>
  <geom name="pillar" type="cylinder" pos="-2 2 1" size="0.3 1" euler="0.3 0.2 0"/>
  <geom name="pipe" type="capsule" pos="0 3 2.5" size="0.2 1.5" euler="1.5707963 0 0.4"/>
  <geom name="egg" type="ellipsoid" pos="-3 -2 1" size="0.4 0.8 1.2" euler="0 0.5 0.5"/>
  <geom name="crate" type="box" pos="3 -3 0.5" size="0.5 0.7 0.5" euler="0 0 0.6"/>
  <geom name="rock" type="mesh" mesh="rock" pos="-4 3 0.5"/>
  <geom name="pad" type="plane" pos="0 0 3.5" size="3 3 0.1" euler="3.14159265 0 0"/>
  <body name="cart" pos="1 -2 1"><freejoint/>
    <geom name="cart_box" type="box" size="0.3 0.3 0.3" mass="1"/>
    <geom name="cart_ball" type="sphere" pos="0 0 0.5" size="0.2" mass="0.1"/>
  </body>)";
const std::string kRock =
    R"(<mesh name="rock" vertex="0 0 0  1 0 0  0 1 0  0 0 1  1 1 0.5  0.2 0.9 1.1"/>)";

// Fraction of one frame's rays (from X_WS) on which Embree and mj_ray agree: same hit or miss
// within 100 m, ranges within 1 mm. `hits` counts mj_ray's hits.
double Agreement(const mjModel& model, const mjData& data, const EmbreeScene& scene,
                 const Eigen::Isometry3d& X_WS, int& hits) {
  const LidarEmulator lidar(Os0Config{}, 1);
  const double kFar_m = 100.0;
  int rays = 0, agree = 0;
  hits = 0;
  for (int c = 0; c < 1024; ++c) {
    for (int r = 0; r < 32; ++r) {
      const Eigen::Vector3d d = X_WS.linear() * lidar.BeamDirection_S(r, c);
      const Eigen::Vector3d o = X_WS.translation();
      int geom = -1;
      const double mj = mj_ray(&model, &data, o.data(), d.data(), nullptr, 1, -1, &geom);
      const bool mj_hit = mj >= 0 && mj <= kFar_m;
      const auto hit = scene.Cast(o, d, 0.0, kFar_m);
      ++rays;
      hits += mj_hit;
      if (mj_hit != hit.has_value()) continue;
      if (mj_hit && std::abs(hit->range_m - mj) > 1e-3) continue;
      ++agree;
    }
  }
  return static_cast<double>(agree) / rays;
}

TEST(LidarVsMjRay, SameHitsAndRangesOnAFullFrame) {
  const ModelPtr model = LoadModelString(Mjcf(kClutter, kRock));
  const DataPtr data = MakeData(*model);
  // Move the free body to a turned pose before both casts.
  data->qpos[0] = -1.0;
  data->qpos[1] = -1.5;
  data->qpos[2] = 0.8;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  data->qpos[3] = q.w();
  data->qpos[4] = q.x();
  data->qpos[5] = q.y();
  data->qpos[6] = q.z();
  mj_forward(model.get(), data.get());
  EmbreeScene scene(*model);
  scene.Update(*data);

  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.translation() = Eigen::Vector3d(0.3, -0.2, 1.4);
  X_WS.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  int hits = 0;
  const double fraction = Agreement(*model, *data, scene, X_WS, hits);
  std::printf("clutter: agreement %.5f, %d hits of 32768\n", fraction, hits);
  EXPECT_GE(fraction, 0.999);
  EXPECT_GT(hits, 32768 / 2);  // the scene is not trivially empty
  ExpectNoMujocoWarnings();
}

TEST(LidarVsMjRay, SameHitsAndRangesInsideANonConvexTunnelMesh) {
  const ModelPtr model = LoadModelString(testing::TunnelMjcf());
  const DataPtr data = MakeData(*model);
  mj_forward(model.get(), data.get());
  const EmbreeScene scene(*model);
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.translation() = Eigen::Vector3d(2.0, 0.5, -0.5);
  X_WS.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  int hits = 0;
  const double fraction = Agreement(*model, *data, scene, X_WS, hits);
  std::printf("tunnel: agreement %.5f, %d hits of 32768\n", fraction, hits);
  EXPECT_GE(fraction, 0.999);
  EXPECT_GT(hits, 32000);  // inside the tube nearly every ray hits it or the road
  ExpectNoMujocoWarnings();
}

}  // namespace
}  // namespace dwa3d::sim::sensors
