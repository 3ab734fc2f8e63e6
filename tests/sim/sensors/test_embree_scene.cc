#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include "dwa3d/sim/sensors/embree_scene.h"
#include "test_models.h"

namespace dwa3d::sim::sensors {
namespace {

using testing::ExpectNoMujocoWarnings;
using testing::Mjcf;
using testing::RoomWalls;
constexpr double kTol_m = 1e-3;
constexpr double kFar_m = 1e3;

Eigen::Vector3d RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

TEST(EmbreeScene, BoxRoomRangesMatchAnalyticWithinAMillimetre) {
  const ModelPtr model = LoadModelString(Mjcf(RoomWalls()));
  const EmbreeScene scene(*model);
  EXPECT_EQ(scene.geom_count(), 6);
  const Eigen::Vector3d o(1.0, 0.5, 1.2);
  std::mt19937_64 rng(7);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d d = RandomUnit(rng);
    // Distance to the first interior face: x = +-5, y = +-4, z = 0 or 3.
    double expected = std::numeric_limits<double>::infinity();
    const Eigen::Vector3d lo(-5, -4, 0), hi(5, 4, 3);
    for (int a = 0; a < 3; ++a) {
      if (d[a] > 0) expected = std::min(expected, (hi[a] - o[a]) / d[a]);
      if (d[a] < 0) expected = std::min(expected, (lo[a] - o[a]) / d[a]);
    }
    const auto hit = scene.Cast(o, d, 0.0, kFar_m);
    ASSERT_TRUE(hit) << d.transpose();
    EXPECT_NEAR(hit->range_m, expected, kTol_m) << d.transpose();
  }
  const auto up = scene.Cast(o, Eigen::Vector3d::UnitZ(), 0.0, kFar_m);
  ASSERT_TRUE(up);
  EXPECT_EQ(GeomName(*model, up->geom_id), "ceiling");
  EXPECT_NEAR(std::abs(up->normal_W.z()), 1.0, 1e-6);
  ExpectNoMujocoWarnings();
}

// Nearest root of |o + t d - c|^2 = r^2 with t >= 0.
double SphereRange(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& c,
                   double r) {
  const Eigen::Vector3d oc = o - c;
  const double b = oc.dot(d), disc = b * b - (oc.squaredNorm() - r * r);
  if (disc < 0) return std::numeric_limits<double>::infinity();
  const double t0 = -b - std::sqrt(disc);
  return t0 >= 0 ? t0 : -b + std::sqrt(disc);
}

TEST(EmbreeScene, SphereRangesMatchAnalytic) {
  const ModelPtr model =
      LoadModelString(Mjcf(R"(<geom name="ball" type="sphere" pos="3 1 2" size="0.5"/>)"));
  const EmbreeScene scene(*model);
  const Eigen::Vector3d o(0.2, -0.3, 1.5), c(3, 1, 2);
  std::mt19937_64 rng(3);
  int hits = 0;
  for (int i = 0; i < 4000; ++i) {
    const Eigen::Vector3d d = ((c - o).normalized() + 0.2 * RandomUnit(rng)).normalized();
    const double expected = SphereRange(o, d, c, 0.5);
    const auto hit = scene.Cast(o, d, 0.0, kFar_m);
    if (!std::isfinite(expected)) {
      EXPECT_FALSE(hit) << d.transpose();
      continue;
    }
    ASSERT_TRUE(hit) << d.transpose();
    EXPECT_NEAR(hit->range_m, expected, kTol_m);
    ++hits;
  }
  EXPECT_GT(hits, 1000);  // the cone covers the sphere's edge: both cases are exercised
}

TEST(EmbreeScene, CylinderSideAndCapsMatchAnalytic) {
  // Axis along world z at (0, 3), radius 0.4, half-height 0.5, centre height 1.
  const ModelPtr model =
      LoadModelString(Mjcf(R"(<geom name="post" type="cylinder" pos="0 3 1" size="0.4 0.5"/>)"));
  const EmbreeScene scene(*model);
  const Eigen::Vector3d o(0.1, 0, 1.2);
  std::mt19937_64 rng(5);
  int side_hits = 0;
  for (int i = 0; i < 2000; ++i) {
    // Horizontal rays: range to the circle x^2 + (y-3)^2 = 0.16, in the plane z = 1.2.
    const double a = std::uniform_real_distribution<double>(1.4, 1.75)(rng);
    const Eigen::Vector3d d(std::cos(a), std::sin(a), 0.0);
    const Eigen::Vector2d o2(o.x(), o.y() - 3), d2(d.x(), d.y());
    const double b = o2.dot(d2), disc = b * b - (o2.squaredNorm() - 0.16);
    const auto hit = scene.Cast(o, d, 0.0, kFar_m);
    if (disc < 0) {
      EXPECT_FALSE(hit);
      continue;
    }
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->range_m, -b - std::sqrt(disc), kTol_m);
    ++side_hits;
  }
  EXPECT_GT(side_hits, 500);
  // Straight down onto the top cap (z = 1.5) and up onto the bottom cap (z = 0.5).
  const auto top = scene.Cast({0.2, 3.1, 4.0}, -Eigen::Vector3d::UnitZ(), 0.0, kFar_m);
  ASSERT_TRUE(top);
  EXPECT_NEAR(top->range_m, 2.5, kTol_m);
  const auto bottom = scene.Cast({0.2, 3.1, 0.0}, Eigen::Vector3d::UnitZ(), 0.0, kFar_m);
  ASSERT_TRUE(bottom);
  EXPECT_NEAR(bottom->range_m, 0.5, kTol_m);
  // Just outside the radius: a miss.
  EXPECT_FALSE(scene.Cast({0.41, 3.0, 4.0}, -Eigen::Vector3d::UnitZ(), 0.0, kFar_m));
}

TEST(EmbreeScene, CapsuleEllipsoidRotatedBoxAndMesh) {
  const ModelPtr model = LoadModelString(Mjcf(
      R"(<geom name="cap" type="capsule" pos="0 0 0" size="0.2 0.5"/>
         <geom name="egg" type="ellipsoid" pos="5 0 0" size="0.5 1 2"/>
         <geom name="tilted" type="box" pos="0 5 0" euler="0 0 0.7853981633974483"
               size="1 1 1"/>
         <geom name="tet" type="mesh" mesh="tet" pos="0 -5 0"/>)",
      R"(<mesh name="tet" vertex="0 0 0  1 0 0  0 1 0  0 0 1" face="0 2 1  0 1 3  0 3 2  1 2 3"/>)"));
  const EmbreeScene scene(*model);
  // Capsule: hemispherical cap reaches z = 0.7.
  auto hit = scene.Cast({0, 0, 3}, -Eigen::Vector3d::UnitZ(), 0.0, 10.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range_m, 3 - 0.7, kTol_m);
  EXPECT_EQ(GeomName(*model, hit->geom_id), "cap");
  hit = scene.Cast({0.1, -3, 0.6}, Eigen::Vector3d::UnitY(), 0.0, 10.0);  // cap, off axis
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range_m, 3 - std::sqrt(0.04 - 0.01 - 0.01), kTol_m);
  // Ellipsoid: semi-axis 2 along z, 0.5 along x.
  hit = scene.Cast({5, 0, 5}, -Eigen::Vector3d::UnitZ(), 0.0, 10.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range_m, 3.0, kTol_m);
  hit = scene.Cast({2, 0, 0}, Eigen::Vector3d::UnitX(), 0.0, 10.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range_m, 2.5, kTol_m);
  // Box turned 45 deg about z: its corner points at -x, at sqrt(2) from the centre.
  hit = scene.Cast({-3, 5, 0.3}, Eigen::Vector3d::UnitX(), 0.0, 10.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range_m, 3 - std::sqrt(2.0), kTol_m);
  // Tetrahedron: the face x + y + z = 1 seen along -z above (0.2, 0.2) in mesh coordinates.
  hit = scene.Cast({0.2, -5 + 0.2, 3}, -Eigen::Vector3d::UnitZ(), 0.0, 10.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range_m, 3 - 0.6, kTol_m);
  EXPECT_EQ(GeomName(*model, hit->geom_id), "tet");
  EXPECT_TRUE(scene.warnings().empty());
}

TEST(EmbreeScene, PlanesAreOneSidedAndFiniteWhereSized) {
  const ModelPtr model = LoadModelString(Mjcf(
      R"(<geom name="ground" type="plane" size="0 0 1"/>
         <geom name="pad" type="plane" pos="0 0 2" size="1 1 0.1"/>)"));
  const EmbreeScene scene(*model);
  auto hit = scene.Cast({30, -40, 1.5}, -Eigen::Vector3d::UnitZ(), 0.0, 10.0);  // infinite
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range_m, 1.5, kTol_m);
  EXPECT_FALSE(scene.Cast({30, -40, -1}, Eigen::Vector3d::UnitZ(), 0.0, 10.0));  // back face
  hit = scene.Cast({0.5, 0.5, 3}, -Eigen::Vector3d::UnitZ(), 0.0, 10.0);         // on the pad
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range_m, 1.0, kTol_m);
  hit = scene.Cast({1.5, 0.5, 3}, -Eigen::Vector3d::UnitZ(), 0.0, 10.0);  // beside it
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range_m, 3.0, kTol_m);
}

TEST(EmbreeScene, TnearAndTfarAreHonoured) {
  const ModelPtr model = LoadModelString(Mjcf(RoomWalls()));
  const EmbreeScene scene(*model);
  EXPECT_FALSE(scene.Cast({0, 0, 1}, Eigen::Vector3d::UnitX(), 0.0, 4.9));
  ASSERT_TRUE(scene.Cast({0, 0, 1}, Eigen::Vector3d::UnitX(), 0.0, 5.1));
  // Starting past the inner face, tnear skips it and the outer face (5.1) is found.
  const auto hit = scene.Cast({0, 0, 1}, Eigen::Vector3d::UnitX(), 5.05, 10.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range_m, 5.1, kTol_m);
}

TEST(EmbreeScene, EmptySceneHasNoReturns) {
  const ModelPtr model = LoadModelString("<mujoco><worldbody/></mujoco>");
  const EmbreeScene scene(*model);
  EXPECT_EQ(scene.geom_count(), 0);
  EXPECT_FALSE(scene.Cast({0, 0, 0}, Eigen::Vector3d::UnitX(), 0.0, kFar_m));
}

constexpr const char* kMovingXml = R"(
<mujoco>
  <worldbody>
    <geom name="ground" type="plane" size="0 0 1"/>
    <body name="crate" pos="3 0 1">
      <freejoint/>
      <geom name="crate_box" type="box" size="0.5 0.5 0.5" mass="1"/>
    </body>
    <body name="door" mocap="true" pos="0 3 1">
      <geom name="door_box" type="box" size="0.5 0.05 1"/>
    </body>
  </worldbody>
</mujoco>)";

TEST(EmbreeScene, BodyMovedBetweenScansIsSeenAtItsNewPlace) {
  const ModelPtr model = LoadModelString(kMovingXml);
  const DataPtr data = MakeData(*model);
  EmbreeScene scene(*model);
  EXPECT_EQ(scene.moving_body_count(), 2);
  const Eigen::Vector3d o(0, 0, 1);
  auto hit = scene.Cast(o, Eigen::Vector3d::UnitX(), 0.0, kFar_m);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range_m, 2.5, kTol_m);

  // Free body: 4 m further along x and turned 45 deg about z (its edge now faces the ray).
  data->qpos[0] = 7.0;
  data->qpos[3] = std::cos(M_PI / 8);
  data->qpos[6] = std::sin(M_PI / 8);
  // Mocap door moved from y = 3 to y = 6.
  data->mocap_pos[1] = 6.0;
  mj_forward(model.get(), data.get());
  scene.Update(*data);
  hit = scene.Cast(o, Eigen::Vector3d::UnitX(), 0.0, kFar_m);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range_m, 7.0 - 0.5 * std::sqrt(2.0), kTol_m);
  EXPECT_EQ(GeomName(*model, hit->geom_id), "crate_box");
  EXPECT_NEAR(std::abs(hit->normal_W.x()), std::sqrt(0.5), 1e-5);  // normal turned with the body
  hit = scene.Cast(o, Eigen::Vector3d::UnitY(), 0.0, kFar_m);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range_m, 6.0 - 0.05, kTol_m);
  ExpectNoMujocoWarnings();
}

TEST(EmbreeScene, NonFiniteBodyPoseIsRejectedByName) {
  const ModelPtr model = LoadModelString(kMovingXml);
  const DataPtr data = MakeData(*model);
  EmbreeScene scene(*model);
  mj_forward(model.get(), data.get());
  data->xpos[3 * mj_name2id(model.get(), mjOBJ_BODY, "crate")] = NAN;
  try {
    scene.Update(*data);
    FAIL() << "expected SceneError";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("'crate'"), std::string::npos) << e.what();
  }
}

constexpr const char* kDroneXml = R"(
<mujoco>
  <worldbody>
    <geom name="wall" type="box" pos="4 0 1" size="0.1 4 2"/>
    <body name="hexarotor" pos="0 0 1">
      <freejoint/>
      <geom name="frame" type="cylinder" size="0.1 0.03" mass="1"/>
      <body name="arm0" pos="0.2 0 0">
        <geom name="rotor0" type="cylinder" size="0.12 0.01" mass="0.05"/>
      </body>
      <site name="lidar_os0" pos="0 0 0.1"/>
    </body>
  </worldbody>
</mujoco>)";

TEST(EmbreeScene, DroneSubtreeIsExcluded) {
  const ModelPtr model = LoadModelString(kDroneXml);
  const EmbreeScene scene(*model);
  EXPECT_TRUE(scene.excluded_body_found());
  EXPECT_EQ(scene.geom_count(), 1);
  const auto hit = scene.Cast({0, 0, 1}, Eigen::Vector3d::UnitX(), 0.0, kFar_m);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range_m, 3.9, kTol_m);  // straight through frame and rotor to the wall
  // Control: without the exclusion the frame is hit first.
  const EmbreeScene all(*model, SceneConfig{""});
  EXPECT_EQ(all.geom_count(), 3);
  EXPECT_LT(all.Cast({0, 0, 1}, Eigen::Vector3d::UnitX(), 0.0, kFar_m)->range_m, 0.5);
}

void ExpectSceneErrorNaming(const mjModel& model, const std::string& needle) {
  try {
    EmbreeScene scene(model);
    FAIL() << "expected SceneError containing " << needle;
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(EmbreeScene, NonFiniteGeometryIsReportedByGeomName) {
  const ModelPtr model = LoadModelString(Mjcf(
      R"(<geom name="ball" type="sphere" pos="3 0 0" size="0.5"/>
         <geom name="tet" type="mesh" mesh="tet"/>)",
      R"(<mesh name="tet" vertex="0 0 0  1 0 0  0 1 0  0 0 1" face="0 2 1  0 1 3  0 3 2  1 2 3"/>)"));
  const int ball = mj_name2id(model.get(), mjOBJ_GEOM, "ball");
  model->geom_size[3 * ball] = std::numeric_limits<double>::infinity();
  ExpectSceneErrorNaming(*model, "'ball' (sphere): size is not finite");
  model->geom_size[3 * ball] = 0.0;
  ExpectSceneErrorNaming(*model, "'ball' (sphere): size must be positive");
  model->geom_size[3 * ball] = 0.5;
  model->mesh_vert[4] = std::numeric_limits<float>::quiet_NaN();
  ExpectSceneErrorNaming(*model, "'tet' (mesh): mesh vertex 1 is not finite");
}

TEST(EmbreeScene, DegenerateTrianglesAreDroppedAndReportedByGeomName) {
  const ModelPtr model = LoadModelString(Mjcf(
      R"(<geom name="tet" type="mesh" mesh="tet"/>)",
      R"(<mesh name="tet" vertex="0 0 0  1 0 0  0 1 0  0 0 1" face="0 2 1  0 1 3  0 3 2  1 2 3"/>)"));
  // Collapse one face onto an edge: set it to use the same vertex twice.
  model->mesh_face[3 * 3 + 2] = model->mesh_face[3 * 3 + 1];
  const EmbreeScene scene(*model);
  ASSERT_EQ(scene.warnings().size(), 1u);
  EXPECT_NE(scene.warnings()[0].find("'tet' (mesh): 1 degenerate"), std::string::npos)
      << scene.warnings()[0];
}

}  // namespace
}  // namespace dwa3d::sim::sensors

namespace dwa3d::sim::sensors {
namespace {

// The LiDAR casts each column's rays as Embree packets: every lane must give exactly what a
// single-ray cast gives (range, normal, geom), for every primitive kind, static and moving.
TEST(EmbreeScene, PacketsGiveExactlyTheSingleRayHits) {
  const ModelPtr model = LoadModelString(testing::Mjcf(
      R"(<geom name="floor" type="plane" size="0 0 1"/>
         <geom name="wall" type="box" pos="4 0 1" size="0.2 3 1"/>
         <geom name="ball" type="sphere" pos="-3 1 1" size="0.5"/>
         <geom name="post" type="cylinder" pos="0 -3 1" size="0.3 1"/>
         <geom name="cap" type="capsule" pos="-2 -2 1" size="0.2 0.5"/>
         <geom name="egg" type="ellipsoid" pos="2 3 1" size="0.5 1 0.7"/>
         <geom name="tet" type="mesh" mesh="tet" pos="-4 -4 0"/>
         <body name="door" mocap="true" pos="0 3 1">
           <geom name="door_box" type="box" size="0.5 0.05 1"/>
           <geom name="door_knob" type="cylinder" pos="0.3 -0.1 0" size="0.05 0.05"/>
         </body>)",
      R"(<mesh name="tet" vertex="0 0 0  1 0 0  0 1 0  0 0 1" face="0 2 1  0 1 3  0 3 2  1 2 3"/>)"));
  const DataPtr data = MakeData(*model);
  EmbreeScene scene(*model);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int compared = 0, hits = 0;
  std::set<int> geoms_hit;
  for (int trial = 0; trial < 400; ++trial) {
    if (trial % 50 == 0) {  // move and turn the door between packets
      data->mocap_pos[0] = 0.5 * u(rng);
      data->mocap_pos[1] = 3.0 + 0.5 * u(rng);
      const double a = u(rng);
      data->mocap_quat[0] = std::cos(a);
      data->mocap_quat[3] = std::sin(a);
      mj_forward(model.get(), data.get());
      scene.Update(*data);
    }
    const Eigen::Vector3d o(2.0 * u(rng), 2.0 * u(rng), 1.0 + 0.5 * u(rng));
    const int count = 1 + trial % EmbreeScene::kPacketSize;
    std::vector<Eigen::Vector3d> dirs;
    for (int i = 0; i < count; ++i) dirs.push_back(RandomUnit(rng));
    const double tnear = trial % 3 == 0 ? 0.3 : 0.0, tfar = trial % 5 == 0 ? 2.0 : 50.0;
    std::vector<std::optional<SceneHit>> packet(static_cast<size_t>(count));
    scene.CastPacket(o, dirs.data(), count, tnear, tfar, packet.data());
    for (int i = 0; i < count; ++i) {
      const auto single = scene.Cast(o, dirs[static_cast<size_t>(i)], tnear, tfar);
      const auto& p = packet[static_cast<size_t>(i)];
      ASSERT_EQ(single.has_value(), p.has_value()) << trial << " " << i;
      ++compared;
      if (!single) continue;
      ++hits;
      geoms_hit.insert(single->geom_id);
      EXPECT_EQ(single->range_m, p->range_m) << trial << " " << i;
      EXPECT_EQ(single->geom_id, p->geom_id) << trial << " " << i;
      EXPECT_EQ(single->normal_W, p->normal_W) << trial << " " << i;
    }
  }
  EXPECT_GT(compared, 3000);
  EXPECT_GT(hits, compared / 3);
  EXPECT_GE(geoms_hit.size(), 8u);  // every kind of primitive, the moving door included
  ExpectNoMujocoWarnings();
}

// The two shortcuts against their references, bit for bit: an unturned plane (here the world's
// infinite floor, a finite shelf off the origin and a finite deck on a mocap body) hit without the
// general primitive's transforms (SceneConfig::plane_fast_path false is the reference), and packets
// cast without normals (the same ranges and geoms, normal_W zero). Rays from above, below and on
// the planes, level ones among them (a direction's z of +0 and -0), near and far limits.
TEST(EmbreeScene, UnturnedPlaneShortcutAndPacketsWithoutNormalsGiveTheReferenceHitsBitForBit) {
  const ModelPtr model = LoadModelString(testing::Mjcf(
      R"(<geom name="floor" type="plane" size="0 0 1"/>
         <geom name="tilted" type="plane" pos="3 0 0.5" size="1 1 1" euler="0 0.3 0"/>
         <geom name="shelf" type="plane" pos="1.5 -1 0.8" size="0.7 0.5 1"/>
         <geom name="wall" type="box" pos="4 0 1" size="0.2 3 1"/>
         <geom name="post" type="cylinder" pos="0 -3 1" size="0.3 1"/>
         <body name="deck" mocap="true" pos="-2 2 1.5">
           <geom name="deck_plane" type="plane" size="1 0.5 1" contype="0" conaffinity="0"/>
         </body>)"));
  const DataPtr data = MakeData(*model);
  SceneConfig reference_config;
  reference_config.plane_fast_path = false;
  EmbreeScene fast(*model), reference(*model, reference_config);
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int compared = 0, floor_hits = 0, deck_hits = 0, shelf_hits = 0;
  const int floor = mj_name2id(model.get(), mjOBJ_GEOM, "floor");
  const int deck = mj_name2id(model.get(), mjOBJ_GEOM, "deck_plane");
  const int shelf = mj_name2id(model.get(), mjOBJ_GEOM, "shelf");
  for (int trial = 0; trial < 3000; ++trial) {
    if (trial % 100 == 0) {  // move and turn the deck
      data->mocap_pos[0] = -2.0 + 0.5 * u(rng);
      data->mocap_pos[2] = 1.5 + 0.3 * u(rng);
      const double a = 0.3 * u(rng);
      data->mocap_quat[0] = std::cos(a);
      data->mocap_quat[1] = std::sin(a);
      mj_kinematics(model.get(), data.get());  // poses only
      fast.Update(*data);
      reference.Update(*data);
    }
    const double z = trial % 7 == 0 ? 0.0 : (trial % 7 == 1 ? -0.5 : 2.0 * u(rng) + 1.0);
    const Eigen::Vector3d o(3.0 * u(rng), 3.0 * u(rng), z);
    const int count = 1 + trial % EmbreeScene::kPacketSize;
    std::vector<Eigen::Vector3d> dirs;
    for (int i = 0; i < count; ++i) {
      Eigen::Vector3d d = RandomUnit(rng);
      if (i % 5 == 1) d.z() = 0.0;
      if (i % 5 == 2) d.z() = -0.0;
      if (i % 5 == 3) d = Eigen::Vector3d(0.0, 0.0, -1.0);
      dirs.push_back(d.normalized());
    }
    const double tnear = trial % 3 == 0 ? 0.3 : 0.0, tfar = trial % 5 == 0 ? 2.0 : 50.0;
    std::vector<std::optional<SceneHit>> a(static_cast<size_t>(count)), b = a, c = a;
    fast.CastPacket(o, dirs.data(), count, tnear, tfar, a.data());
    reference.CastPacket(o, dirs.data(), count, tnear, tfar, b.data());
    fast.CastPacket(o, dirs.data(), count, tnear, tfar, c.data(), /*normals=*/false);
    for (int i = 0; i < count; ++i) {
      const auto& f = a[static_cast<size_t>(i)];
      const auto& r = b[static_cast<size_t>(i)];
      const auto& n = c[static_cast<size_t>(i)];
      // Single rays against single rays: where two surfaces tie (the post's foot on the floor)
      // a packet and a single ray may pick different ones, but the fast path and its reference
      // traverse alike.
      const auto single = fast.Cast(o, dirs[static_cast<size_t>(i)], tnear, tfar);
      const auto single_r = reference.Cast(o, dirs[static_cast<size_t>(i)], tnear, tfar);
      ASSERT_EQ(f.has_value(), r.has_value()) << trial << " " << i;
      ASSERT_EQ(n.has_value(), r.has_value()) << trial << " " << i;
      ASSERT_EQ(single.has_value(), single_r.has_value()) << trial << " " << i;
      ++compared;
      if (single) {
        EXPECT_EQ(single->range_m, single_r->range_m) << trial << " " << i;
        EXPECT_EQ(single->geom_id, single_r->geom_id) << trial << " " << i;
        EXPECT_EQ(single->normal_W, single_r->normal_W) << trial << " " << i;
      }
      if (!r) continue;
      floor_hits += r->geom_id == floor;
      deck_hits += r->geom_id == deck;
      shelf_hits += r->geom_id == shelf;
      for (const SceneHit* h : {&*f, &*n}) {
        EXPECT_EQ(h->range_m, r->range_m) << trial << " " << i;
        EXPECT_EQ(h->geom_id, r->geom_id) << trial << " " << i;
      }
      EXPECT_EQ(f->normal_W, r->normal_W) << trial << " " << i;
      EXPECT_EQ(n->normal_W, Eigen::Vector3d::Zero()) << trial << " " << i;
    }
  }
  EXPECT_GT(compared, 20000);
  EXPECT_GT(floor_hits, compared / 10);
  EXPECT_GT(deck_hits, 100);
  EXPECT_GT(shelf_hits, 100);
  ExpectNoMujocoWarnings();
}

}  // namespace
}  // namespace dwa3d::sim::sensors
