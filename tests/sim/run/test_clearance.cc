// ClearanceProbe against distances worked out by hand for the F550 model.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "dwa3d/sim/mujoco_handle.h"
#include "dwa3d/sim/run/clearance.h"

namespace dwa3d::sim::run {
namespace {

namespace fs = std::filesystem;

struct World {
  ModelPtr model;
  DataPtr data;
  int body = -1;
};

// The hexarotor at (0, 0, 1), level, with `obstacles` (MJCF geoms) and `assets`.
World Make(const std::string& obstacles, double yaw = 0.0, const std::string& assets = "") {
  const fs::path model = fs::path(DWA3D_SOURCE_DIR) / "models" / "hexarotor_f550.xml";
  // One file per process: ctest runs these test cases in parallel.
  const fs::path file =
      fs::temp_directory_path() / ("dwa3d_clearance_world_" + std::to_string(::getpid()) + ".xml");
  std::ofstream(file) << "<mujoco><include file=\""
                      << fs::relative(model, file.parent_path()).string() << "\"/><asset>" << assets
                      << "</asset><worldbody>" << obstacles << "</worldbody></mujoco>";
  World w;
  w.model = LoadModelFile(file);
  w.data = MakeData(*w.model);
  w.body = mj_name2id(w.model.get(), mjOBJ_BODY, "hexarotor");
  const int q = w.model->jnt_qposadr[w.model->body_jntadr[w.body]];
  w.data->qpos[q + 2] = 1.0;
  w.data->qpos[q + 3] = std::cos(yaw / 2);
  w.data->qpos[q + 6] = std::sin(yaw / 2);
  mj_forward(w.model.get(), w.data.get());
  return w;
}

// Prop 1 tip: hub at (0.238157, 0.1375), radius 0.125; its far point along +x is at
// x = 0.238157 + 0.125 = 0.363157 (the disc's own point nearest a wall at x > 0).
constexpr double kPropTipX = 0.238157 + 0.125;

TEST(ClearanceProbe, BoxWallAhead) {
  World w = Make("<geom type='box' pos='1.5 0 1' size='0.5 2 2'/>");
  const ClearanceProbe probe(*w.model, w.body);
  EXPECT_GT(probe.probe_count(), 100u);
  EXPECT_NEAR(probe.Clearance(*w.data, 5.0), 1.0 - kPropTipX, 0.01);
}

TEST(ClearanceProbe, GroundBelowTheSkids) {
  World w = Make("");  // only the model's ground plane
  const ClearanceProbe probe(*w.model, w.body);
  EXPECT_NEAR(probe.Clearance(*w.data, 5.0), 1.0 - 0.15, 0.005);  // skid bottom at z = -0.15
  EXPECT_DOUBLE_EQ(probe.Clearance(*w.data, 0.5), 0.5);           // capped at the range
}

TEST(ClearanceProbe, SphereCylinderCapsuleAndPenetration) {
  // A sphere above the LiDAR (its top at z = 1 + 0.113 + 0.037 = 1.15): 0.2 m gap.
  World w = Make("<geom type='sphere' pos='0 0 1.45' size='0.1'/>");
  EXPECT_NEAR(ClearanceProbe(*w.model, w.body).Clearance(*w.data, 5.0), 0.2, 0.02);
  // A vertical cylinder beside prop 2 (hub at y = 0.275, tip at 0.4): 0.3 m gap.
  w = Make("<geom type='cylinder' pos='0 0.8 1' size='0.1 1'/>");
  EXPECT_NEAR(ClearanceProbe(*w.model, w.body).Clearance(*w.data, 5.0), 0.3, 0.01);
  // A capsule through the hub: negative.
  w = Make("<geom type='capsule' fromto='-1 0 1 1 0 1' size='0.02'/>");
  EXPECT_LT(ClearanceProbe(*w.model, w.body).Clearance(*w.data, 5.0), 0.0);
}

TEST(ClearanceProbe, FollowsTheDronesYaw) {
  // Turned 30 deg, prop 6's hub (azimuth -30 deg) points straight at the wall: its tip is at
  // 0.275 + 0.125 = 0.4 m.
  World w = Make("<geom type='box' pos='1.5 0 1' size='0.5 2 2'/>", 30.0 * M_PI / 180.0);
  EXPECT_NEAR(ClearanceProbe(*w.model, w.body).Clearance(*w.data, 5.0), 1.0 - 0.4, 0.01);
}

// Clearance culls obstacles and probe clusters and visits the obstacles nearest first; that must
// not change its value. Against every probe and every obstacle, bit for bit, over random worlds
// (every geom type, turned at random) and random poses of the drone, near and far.
TEST(ClearanceProbe, CullsAndOrderGiveTheMinimumOverEveryProbeBitForBit) {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u(-1.0, 1.0), size(0.05, 0.6);
  auto quat = [&] {
    std::normal_distribution<double> n;
    double q[4] = {n(rng), n(rng), n(rng), n(rng)};
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    std::ostringstream s;
    s << q[0] / norm << ' ' << q[1] / norm << ' ' << q[2] / norm << ' ' << q[3] / norm;
    return s.str();
  };
  int compared = 0, below_range = 0;
  for (int world = 0; world < 8; ++world) {
    std::ostringstream geoms;
    const char* types[] = {"box", "sphere", "capsule", "cylinder", "ellipsoid", "mesh"};
    for (int k = 0; k < 14; ++k) {
      const std::string type = types[k % 6];
      geoms << "<geom type='" << type << "' pos='" << 2.0 * u(rng) << ' ' << 2.0 * u(rng) << ' '
            << 1.0 + u(rng) << "' quat='" << quat() << "'";
      if (type == "mesh") {
        geoms << " mesh='tet'/>";
      } else {
        geoms << " size='" << size(rng) << ' ' << size(rng) << ' ' << size(rng) << "'/>";
      }
    }
    // A finite plane, turned, besides the model's infinite ground.
    geoms << "<geom type='plane' pos='0 0 2.5' size='1 1 0.1' quat='" << quat() << "'/>";
    World w =
        Make(geoms.str(), 0.0, "<mesh name='tet' vertex='0 0 0  0.4 0 0  0 0.3 0  0 0 0.5'/>");
    const ClearanceProbe probe(*w.model, w.body);
    const int q = w.model->jnt_qposadr[w.model->body_jntadr[w.body]];
    for (int pose = 0; pose < 40; ++pose) {
      w.data->qpos[q + 0] = 2.0 * u(rng);
      w.data->qpos[q + 1] = 2.0 * u(rng);
      w.data->qpos[q + 2] = 1.0 + u(rng);
      std::normal_distribution<double> n;
      double r[4] = {n(rng), n(rng), n(rng), n(rng)};
      const double norm = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
      for (int i = 0; i < 4; ++i) w.data->qpos[q + 3 + i] = r[i] / norm;
      mj_forward(w.model.get(), w.data.get());
      for (const double range : {0.05, 0.3, 1.0, 5.0}) {
        const double fast = probe.Clearance(*w.data, range);
        ASSERT_EQ(fast, probe.ClearanceByEveryProbe(*w.data, range))
            << "world " << world << " pose " << pose << " range " << range;
        ++compared;
        below_range += fast < range;
      }
    }
  }
  EXPECT_EQ(compared, 8 * 40 * 4);
  EXPECT_GT(below_range, compared / 2);  // most comparisons are of a real minimum, not the cap
}

// The monitor against the exact probe at every step of a flight past a static box, a cylinder and
// a moving (mocap) box, turning as it goes: never above the exact clearance, within twice its
// tolerance below it, and exact where it evaluated; beyond range it reports range exactly.
TEST(ClearanceMonitor, BoundedBelowTheExactValueAtEveryStep) {
  World w = Make(
      "<geom type='box' pos='1.0 0.9 1' size='0.3 0.3 1'/>"
      "<geom type='cylinder' pos='2.0 -0.8 1' size='0.2 1'/>"
      "<body name='mover' mocap='true' pos='3 2 1'><geom type='box' size='0.2 0.2 0.2'/></body>");
  const ClearanceProbe probe(*w.model, w.body);
  constexpr double kTol = 0.005, kRange = 1.0;
  ClearanceMonitor monitor(probe, kTol);
  ClearanceMonitor exact_every_step(probe, 0.0);
  const int q = w.model->jnt_qposadr[w.model->body_jntadr[w.body]];
  const int mocap = w.model->body_mocapid[mj_name2id(w.model.get(), mjOBJ_BODY, "mover")];
  double worst_below = 0.0, min_monitor = 1e9, min_exact = 1e9;
  for (int step = 0; step <= 12000; ++step) {  // 12 s at 1 kHz: 0.3 m/s along x, yawing
    const double t = 1e-3 * step;
    const double yaw = 0.6 * std::sin(0.5 * t);
    w.data->qpos[q + 0] = -0.5 + 0.3 * t;
    w.data->qpos[q + 1] = 0.2 * std::sin(0.3 * t);
    w.data->qpos[q + 3] = std::cos(yaw / 2);
    w.data->qpos[q + 6] = std::sin(yaw / 2);
    w.data->mocap_pos[3 * mocap + 1] = 2.0 - 0.4 * t;  // crossing the path at 0.4 m/s
    mj_forward(w.model.get(), w.data.get());
    const double exact = probe.Clearance(*w.data, kRange);
    const double m = monitor.Sample(*w.data, kRange);
    ASSERT_EQ(exact_every_step.Sample(*w.data, kRange), exact);
    ASSERT_LE(m, exact + 1e-12) << "t=" << t;
    ASSERT_GE(m, exact - 2 * kTol) << "t=" << t;
    if (exact >= kRange) {
      ASSERT_EQ(m, kRange) << "t=" << t;
    }
    worst_below = std::max(worst_below, exact - m);
    min_monitor = std::min(min_monitor, m);
    min_exact = std::min(min_exact, exact);
  }
  EXPECT_LE(min_exact - min_monitor, 2 * kTol);  // the minimum is never missed
  EXPECT_GE(min_exact, min_monitor);
  EXPECT_GT(worst_below, 0.0);
  // Far fewer exact evaluations than steps.
  EXPECT_LT(monitor.exact_evaluations(), monitor.samples() / 5);
  EXPECT_EQ(exact_every_step.exact_evaluations(), exact_every_step.samples());
}

}  // namespace
}  // namespace dwa3d::sim::run
