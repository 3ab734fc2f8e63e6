// The MJCF world: every obstacle kind compiles in MuJoCo without warnings, geoms land where the
// scenario says, moving obstacles are mocap bodies, and ToSimulationConfig fills the runner's
// configuration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "dwa3d/sim/mujoco_handle.h"
#include "dwa3d/sim/world/world_builder.h"

namespace dwa3d::sim::world {
namespace {

namespace fs = std::filesystem;
const fs::path kSourceDir = DWA3D_SOURCE_DIR;
const fs::path kVehicle = kSourceDir / "models/hexarotor_f550.xml";

// A binary STL unit cube centred at the origin (12 triangles).
void WriteCubeStl(const fs::path& path) {
  const float v[8][3] = {{-0.5f, -0.5f, -0.5f}, {0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, -0.5f},
                         {-0.5f, 0.5f, -0.5f},  {-0.5f, -0.5f, 0.5f}, {0.5f, -0.5f, 0.5f},
                         {0.5f, 0.5f, 0.5f},    {-0.5f, 0.5f, 0.5f}};
  const int f[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                        {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  std::ofstream out(path, std::ios::binary);
  char header[80] = {};
  out.write(header, 80);
  const std::uint32_t n = 12;
  out.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : f) {
    const float normal[3] = {0, 0, 0};
    out.write(reinterpret_cast<const char*>(normal), 12);
    for (int k = 0; k < 3; ++k) out.write(reinterpret_cast<const char*>(v[t[k]]), 12);
    const std::uint16_t attr = 0;
    out.write(reinterpret_cast<const char*>(&attr), 2);
  }
}

struct Compiled {
  ModelPtr model;
  DataPtr data;
};

// Writes the world next to a temporary folder, loads it as the runner does, runs mj_forward and
// a few steps, and fails on any MuJoCo warning.
Compiled Compile(const Scenario& s, const fs::path& dir) {
  fs::create_directories(dir);
  const fs::path file = dir / "world.xml";
  { std::ofstream(file) << BuildWorldMjcf(s, kVehicle); }
  TakeMujocoWarnings();
  Compiled c;
  c.model = LoadModelFile(file);
  c.data = MakeData(*c.model);
  mj_forward(c.model.get(), c.data.get());
  for (int i = 0; i < 10; ++i) mj_step(c.model.get(), c.data.get());
  EXPECT_TRUE(TakeMujocoWarnings().empty());
  EXPECT_TRUE(ActiveWarnings(*c.data).empty());
  return c;
}

Eigen::Vector3d GeomPos(const Compiled& c, const std::string& name) {
  const int id = mj_name2id(c.model.get(), mjOBJ_GEOM, name.c_str());
  EXPECT_GE(id, 0) << name;
  if (id < 0) return Eigen::Vector3d::Constant(NAN);
  return Eigen::Map<const Eigen::Vector3d>(c.data->geom_xpos + 3 * id);
}

const char* kAllKinds = R"(name: all_kinds
world:
  arena: {type: box, min_W: [-5, -5, 0], max_W: [25, 5, 6]}
  obstacles:
    - {name: b, type: box, pos_W: [1, 0, 0.5], yaw_rad: 0.3, size_m: [1, 0.5, 1]}
    - {name: c, type: cylinder, pos_W: [2, 1, 0.5], radius_m: 0.2, height_m: 1}
    - {name: s, type: sphere, pos_W: [3, 0, 2], radius_m: 0.3}
    - {name: w, type: wall, pos_W: [4, 0, 0], yaw_rad: 1.5707963267948966, length_m: 1.5, thickness_m: 0.3, height_m: 1}
    - {name: r, type: ring, pos_W: [5, 0, 1.5], radius_m: 0.7, tube_radius_m: 0.05, axis_W: [1, 0, 0], segments: 16}
    - {name: p, type: pipe, from_W: [6, -1, 0.1], to_W: [6, 1, 0.1], radius_m: 0.1}
    - {name: sl, type: slope, pos_W: [8, 0, 0.2], size_m: [4, 3, 0.1], pitch_rad: -0.1}
    - {name: room, type: room, pos_W: [15, 0, 0], size_m: [4, 3, 2.5], thickness_m: 0.2, door_side: "-x", door_width_m: 1, door_height_m: 2}
    - {name: m, type: mesh, pos_W: [20, 2, 1], file: cube.stl, scale: [2, 1, 1]}
  moving_obstacles:
    - {name: robot, shape: cylinder, radius_m: 0.2, height_m: 1.2, waypoints_W: [[3, 1.5, 0.6], [3, -1.5, 0.6]]}
    - {name: crate, shape: box, size_m: [0.5, 0.5, 0.5], waypoints_W: [[10, 1.5, 0.25], [10, -1.5, 0.25]]}
start: {pos_W: [-4, 0, 1]}
mission: {goal_W: [22, 0, 1]}
)";

class WorldBuilder : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dwa3d_test_world_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    WriteCubeStl(dir_ / "cube.stl");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(WorldBuilder, EveryObstacleKindCompilesWhereTheScenarioSays) {
  const Scenario s = ParseScenario(kAllKinds, "all.yaml", dir_);
  const Compiled c = Compile(s, dir_);
  const mjModel& m = *c.model;
  // The vehicle and its ground come from the include, once.
  EXPECT_GE(mj_name2id(&m, mjOBJ_BODY, "hexarotor"), 0);
  EXPECT_GE(mj_name2id(&m, mjOBJ_GEOM, "ground"), 0);
  EXPECT_GE(mj_name2id(&m, mjOBJ_SITE, "lidar_os0"), 0);
  EXPECT_DOUBLE_EQ(m.opt.timestep, 0.001);

  EXPECT_TRUE(GeomPos(c, "b").isApprox(Eigen::Vector3d(1, 0, 0.5)));
  EXPECT_TRUE(GeomPos(c, "c").isApprox(Eigen::Vector3d(2, 1, 0.5)));
  EXPECT_TRUE(GeomPos(c, "s").isApprox(Eigen::Vector3d(3, 0, 2)));
  EXPECT_TRUE(GeomPos(c, "w").isApprox(Eigen::Vector3d(4, 0, 0.5)));  // base at z = 0
  EXPECT_TRUE(GeomPos(c, "p").isApprox(Eigen::Vector3d(6, 0, 0.1)));
  EXPECT_TRUE(GeomPos(c, "sl").isApprox(Eigen::Vector3d(8, 0, 0.2)));
  EXPECT_TRUE(GeomPos(c, "m").isApprox(Eigen::Vector3d(20, 2, 1), 1e-6));

  // Box size and yaw; wall turned across x: 1.5 m along y, 0.3 m along x.
  const int b = mj_name2id(&m, mjOBJ_GEOM, "b");
  EXPECT_TRUE(Eigen::Map<const Eigen::Vector3d>(m.geom_size + 3 * b)
                  .isApprox(Eigen::Vector3d(0.5, 0.25, 0.5)));
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_b(c.data->geom_xmat +
                                                                           9 * b);
  EXPECT_NEAR(std::atan2(R_b(1, 0), R_b(0, 0)), 0.3, 1e-9);
  const int w = mj_name2id(&m, mjOBJ_GEOM, "w");
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_w(c.data->geom_xmat +
                                                                           9 * w);
  const Eigen::Vector3d ext_W =
      (R_w.cwiseAbs() * Eigen::Map<const Eigen::Vector3d>(m.geom_size + 3 * w));
  EXPECT_TRUE(ext_W.isApprox(Eigen::Vector3d(0.15, 0.75, 0.5)));

  // Ring: 16 capsules at 0.7 m from its centre, in the plane x = 5.
  for (int k = 0; k < 16; ++k) {
    const Eigen::Vector3d p = GeomPos(c, "r_" + std::to_string(k));
    EXPECT_NEAR(p.x(), 5.0, 1e-9);
    EXPECT_NEAR((p - Eigen::Vector3d(5, 0, 1.5)).norm(), 0.7 * std::cos(M_PI / 16), 1e-9);
  }
  EXPECT_LT(mj_name2id(&m, mjOBJ_GEOM, "r_16"), 0);

  // Room: walls around the inner 4 x 3 m and a door in the -x wall: the door's centre is free.
  double min_dist = 1e9;
  for (int g = 0; g < m.ngeom; ++g) {
    const char* name = mj_id2name(&m, mjOBJ_GEOM, g);
    if (!name || std::strncmp(name, "room_", 5) != 0) continue;
    const Eigen::Vector3d door(15 - 2 - 0.1, 0, 1.0);
    const Eigen::Vector3d p = Eigen::Map<const Eigen::Vector3d>(c.data->geom_xpos + 3 * g);
    const Eigen::Vector3d h = Eigen::Map<const Eigen::Vector3d>(m.geom_size + 3 * g);
    const Eigen::Vector3d d = ((door - p).cwiseAbs() - h).cwiseMax(0.0);
    min_dist = std::min(min_dist, d.norm());
  }
  EXPECT_NEAR(min_dist, 0.5, 1e-9);  // half the 1 m door width to the jambs

  // Moving obstacles: mocap bodies at their first waypoint.
  const int robot = mj_name2id(&m, mjOBJ_BODY, "robot");
  ASSERT_GE(robot, 0);
  EXPECT_GE(m.body_mocapid[robot], 0);
  EXPECT_TRUE(GeomPos(c, "robot").isApprox(Eigen::Vector3d(3, 1.5, 0.6)));
  EXPECT_GE(m.body_mocapid[mj_name2id(&m, mjOBJ_BODY, "crate")], 0);

  // Arena shell outside the volume.
  EXPECT_NEAR(GeomPos(c, "arena_+x").x(), 25.05, 1e-9);
  EXPECT_NEAR(GeomPos(c, "arena_ceiling").z(), 6.05, 1e-9);
  EXPECT_EQ(m.nconmax, m.njmax);  // a contact makes at least one row
}

// More contacts than the buffer holds (a vehicle whose geoms had a 2 m margin, in the ring) are
// MuJoCo's warning, which ends a run (VehicleSim::CheckStep), not a silent loss of contacts.
TEST_F(WorldBuilder, ContactsBeyondTheBufferAreAWarning) {
  const Scenario s = ParseScenario(kAllKinds, "all.yaml", dir_);
  Compiled c = Compile(s, dir_);
  mjModel& m = *c.model;
  const int drone = mj_name2id(&m, mjOBJ_BODY, "hexarotor");
  for (int g = 0; g < m.ngeom; ++g) {
    if (m.geom_bodyid[g] == drone) m.geom_margin[g] = m.geom_gap[g] = 2.0;
  }
  // Drone body origin is qpos[0..2] of its free joint: put it in the ring.
  const int j = m.body_jntadr[drone];
  c.data->qpos[m.jnt_qposadr[j] + 0] = 5.0;
  c.data->qpos[m.jnt_qposadr[j] + 1] = 0.0;
  c.data->qpos[m.jnt_qposadr[j] + 2] = 1.5;
  TakeMujocoWarnings();
  mj_forward(&m, c.data.get());
  EXPECT_EQ(c.data->ncon, m.nconmax);
  const std::vector<std::string> warnings = ActiveWarnings(*c.data);
  EXPECT_NE(std::find(warnings.begin(), warnings.end(), "mjWARN_CONTACTFULL"), warnings.end());
  TakeMujocoWarnings();
}

// The contacts and constraint rows (nconmax and njmax, 400: MuJoCo 2.2 allocates njmax^2 doubles
// in every mjData) hold far more than a first touch needs: the drone level with its body's
// origin 5 cm below the floor, every low geom in contact, and the drone cut through by the wall.
TEST_F(WorldBuilder, ConstraintRowsHoldTheDroneSunkIntoTheFloor) {
  const Scenario s = ParseScenario(kAllKinds, "all.yaml", dir_);
  Compiled c = Compile(s, dir_);
  mjModel& m = *c.model;
  const int drone = mj_name2id(&m, mjOBJ_BODY, "hexarotor");
  const int q = m.jnt_qposadr[m.body_jntadr[drone]];
  EXPECT_EQ(m.njmax, 400);
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(-4, 0, -0.05), Eigen::Vector3d(4, 0, 0.5)}) {
    mj_resetData(&m, c.data.get());
    for (int i = 0; i < 3; ++i) c.data->qpos[q + i] = p[i];
    TakeMujocoWarnings();
    mj_forward(&m, c.data.get());
    EXPECT_GT(c.data->ncon, 30) << p.transpose();
    EXPECT_LE(c.data->nefc, m.njmax) << p.transpose();
    EXPECT_TRUE(ActiveWarnings(*c.data).empty()) << p.transpose();
    EXPECT_TRUE(TakeMujocoWarnings().empty()) << p.transpose();
  }
}

// Large worlds compile and step: MuJoCo's stack grows with the obstacle bodies squared (its
// broadphase takes a slot per body pair), so 10^4 boxes, and the most geoms and bodies a world
// may have, run instead of overflowing it. One geom past the limit is refused.
std::string ManyObstacles(int rings, int boxes) {
  std::ostringstream y;
  y << "name: many\nworld:\n  arena: {type: box, min_W: [-21, -21, 0], max_W: [21, 21, 5]}\n"
    << "  obstacles:\n";
  for (int i = 0; i < rings + boxes; ++i) {
    y << "  - {name: " << (i < rings ? "r" : "b") << i << ", pos_W: [" << -19.8 + 0.4 * (i / 100)
      << ", " << -19.8 + 0.4 * (i % 100) << ", 4.5], "
      << (i < rings ? "type: ring, radius_m: 0.1, tube_radius_m: 0.02, axis_W: [0, 0, 1], "
                      "segments: 6}\n"
                    : "type: box, size_m: [0.1, 0.1, 0.1]}\n");
  }
  y << "start: {pos_W: [0, 0, 1]}\nmission: {goal_W: [2, 0, 1]}\n";
  return y.str();
}

TEST_F(WorldBuilder, LargeWorldsCompileAndStep) {
  const Compiled boxes = Compile(ParseScenario(ManyObstacles(0, 10000), "boxes.yaml", dir_), dir_);
  EXPECT_EQ(boxes.model->ngeom - mj_name2id(boxes.model.get(), mjOBJ_GEOM, "b0"), 10000);
  // 1999 rings of 6 segments and 8001 boxes: 10^4 obstacles, 19995 + 5 geoms (the limit).
  const Compiled most = Compile(ParseScenario(ManyObstacles(1999, 8001), "most.yaml", dir_), dir_);
  EXPECT_GT(most.model->nbody, 10000);
  try {
    BuildWorldMjcf(ParseScenario(ManyObstacles(2000, 8000), "over.yaml", dir_), kVehicle);
    FAIL() << "a world of 20005 geoms was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("the world has 20005 geoms, more than the limit of 20000"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(WorldBuilder, WallScenarioAndTunnelCompile) {
  const Scenario wall = LoadScenario(kSourceDir / "scenarios/wall_vertical.yaml");
  const Compiled c = Compile(wall, dir_);
  EXPECT_TRUE(GeomPos(c, "wall").isApprox(Eigen::Vector3d(0, 0, 0.5)));
  const Scenario tunnel = ParseScenario(
      "name: t\nworld: {arena: {type: tunnel, min_W: [0, -2, 0], max_W: [40, 2, 4]}}\n"
      "start: {pos_W: [1, 0, 1]}\nmission: {goal_W: [39, 0, 1]}\n",
      "t.yaml", dir_);
  const Compiled t = Compile(tunnel, dir_ / "t");
  EXPECT_LT(mj_name2id(t.model.get(), mjOBJ_GEOM, "arena_+x"), 0);  // open ends
  EXPECT_NEAR(GeomPos(t, "arena_+y").y(), 2.05, 1e-9);
}

TEST_F(WorldBuilder, LoadsFromMemoryToo) {
  const Scenario wall = LoadScenario(kSourceDir / "scenarios/wall_lateral.yaml");
  TakeMujocoWarnings();
  const ModelPtr m = LoadModelString(BuildWorldMjcf(wall, kVehicle), "wall_lateral.xml");
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_GEOM, "wall"), 0);
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_BODY, "hexarotor"), 0);
  EXPECT_TRUE(TakeMujocoWarnings().empty());
}

TEST_F(WorldBuilder, IncludesTheScenarioMjcf) {
  {
    std::ofstream(dir_ / "extra.xml")
        << "<mujoco><worldbody><geom name=\"pillar\" type=\"box\" "
           "pos=\"1 1 1\" size=\"0.1 0.1 1\"/></worldbody></mujoco>\n";
  }
  const Scenario s =
      ParseScenario("name: inc\nworld: {mjcf_include: extra.xml}\nmission: {goal_W: [2, 0, 1]}\n",
                    "i.yaml", dir_);
  const Compiled c = Compile(s, dir_);
  EXPECT_TRUE(GeomPos(c, "pillar").isApprox(Eigen::Vector3d(1, 1, 1)));
}

TEST_F(WorldBuilder, ScenarioCamerasAndTheOffscreenBuffer) {
  const Scenario s = ParseScenario(R"(name: cams
world:
  cameras:
    - {name: corner, pos_W: [2, -2, 3], lookat_W: [0, 0, 1], fovy_deg: 50}
    - {name: overhead, pos_W: [0, 0, 5], lookat_W: [0, 0, 0]}
mission: {goal_W: [1, 0, 1]}
snapshots: {enabled: true, cameras: [corner, top], width: 1920, height: 1080, every_s: 2}
video: {camera: overhead, width: 640, height: 480, fps: 30}
)",
                                   "cams.yaml", ".");
  EXPECT_TRUE(ParseScenario(EffectiveScenarioYaml(s), "e.yaml", ".") == s);
  EXPECT_EQ(s.snapshots.cameras, (std::vector<std::string>{"corner", "top"}));
  EXPECT_DOUBLE_EQ(s.video.fps, 30.0);
  const Compiled c = Compile(s, dir_ / "cams");
  EXPECT_EQ(c.model->vis.global.offwidth, 1920);  // the largest frame asked for
  EXPECT_EQ(c.model->vis.global.offheight, 1080);
  for (const auto& cam : s.world.cameras) {
    const int id = mj_name2id(c.model.get(), mjOBJ_CAMERA, cam.name.c_str());
    ASSERT_GE(id, 0) << cam.name;
    // A MuJoCo camera looks along its -z axis: toward lookat_W.
    const double* R = c.data->cam_xmat + 9 * id;
    const Eigen::Vector3d minus_z(-R[2], -R[5], -R[8]);
    EXPECT_TRUE(minus_z.isApprox((cam.lookat_W - cam.pos_W).normalized(), 1e-9)) << cam.name;
    EXPECT_TRUE(Eigen::Map<const Eigen::Vector3d>(c.data->cam_xpos + 3 * id).isApprox(cam.pos_W));
    EXPECT_NEAR(c.model->cam_fovy[id], cam.fovy_deg, 1e-9);
  }
}

TEST_F(WorldBuilder, MissingVehicleModelIsAnError) {
  const Scenario s = ParseScenario("name: x\nmission: {goal_W: [1, 0, 1]}\n", "x.yaml", dir_);
  EXPECT_THROW(BuildWorldMjcf(s, dir_ / "nope.xml"), ScenarioError);
}

TEST_F(WorldBuilder, SimulationConfigFromScenario) {
  Scenario s = LoadScenario(kSourceDir / "scenarios/wall_vertical.yaml");
  ApplyOverride(&s, "seed=7");
  ApplyOverride(&s, "wind.constant_W_mps=[0.5, 0, 0]");
  ApplyOverride(&s, "sensors.lidar.columns=512");
  const run::SimulationConfig c = ToSimulationConfig(s, dir_ / "world.xml");
  EXPECT_EQ(c.world_mjcf, dir_ / "world.xml");
  EXPECT_EQ(c.start_p_W, s.start.pos_W);
  EXPECT_EQ(c.goals_W, s.goals_W);
  EXPECT_EQ(c.seed, 7u);
  EXPECT_EQ(c.navigator.global.seed, 7u);
  EXPECT_EQ(c.vehicle.wind.random.seed, sensors::StreamSeed(7, "wind", 0.0));
  EXPECT_EQ(c.navigator.global.variant, GlobalVariant::kNaive);
  EXPECT_DOUBLE_EQ(c.navigator.dwa.k_psi, 0.8);
  EXPECT_EQ(c.navigator.global.bounds_W.min(), Eigen::Vector3d(-3, -3, 0));
  EXPECT_EQ(c.navigator.global.bounds_W.max(), Eigen::Vector3d(3, 3, 6));
  EXPECT_EQ(c.vehicle.wind.constant_W_mps, Eigen::Vector3d(0.5, 0, 0));
  EXPECT_EQ(c.lidar.columns, 512);
  EXPECT_EQ(c.rangefinder.direction_R, run::SimulationConfig().rangefinder.direction_R);
  EXPECT_DOUBLE_EQ(c.initial_hover_s, s.initial_hover_s);
  EXPECT_DOUBLE_EQ(c.time_limit_s, 60.0);
  EXPECT_DOUBLE_EQ(c.navigator_period_s, 0.1);
  EXPECT_TRUE(c.navigator.Validate().ok());
  EXPECT_NO_THROW(c.vehicle.Validate());
  EXPECT_NO_THROW(c.lidar.Validate());
  EXPECT_EQ(c.localization.mode, sensors::LocalizationMode::kGroundTruth);

  // The localization section reaches the runner unchanged.
  ApplyOverride(&s,
                "localization={mode: drift, drift_z_m_per_sqrt_s: 0.05, height_fusion: false, "
                "fusion_weight: 0.6}");
  const run::SimulationConfig d = ToSimulationConfig(s, dir_ / "world.xml");
  EXPECT_EQ(d.localization.mode, sensors::LocalizationMode::kDrift);
  EXPECT_DOUBLE_EQ(d.localization.drift_z_m_per_sqrt_s, 0.05);
  EXPECT_DOUBLE_EQ(d.localization.drift_xy_m_per_sqrt_s, 0.005);
  EXPECT_FALSE(d.localization.height_fusion);
  EXPECT_DOUBLE_EQ(d.localization.fusion_weight, 0.6);
  EXPECT_THROW(ApplyOverride(&s, "localization.drift_z_m_per_sqrt_s=.inf"), ScenarioError);

  const run::PassCriteria p = ToPassCriteria(s);
  ASSERT_EQ(p.avoidance.size(), 1u);
  EXPECT_EQ(p.avoidance[0].expected, run::Avoidance::kOver);
  EXPECT_FALSE(p.avoidance[0].box_W);
  EXPECT_DOUBLE_EQ(p.time_limit_s, 60.0);
  EXPECT_DOUBLE_EQ(p.drone_half_height_m, 0.15);
}

}  // namespace
}  // namespace dwa3d::sim::world
