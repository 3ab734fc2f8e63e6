// Localization in the closed loop: with drifting odometry the navigator gets (and the trajectory
// records) the estimate, not the truth; the paper's height fusion with the downward rangefinder
// keeps the z error well below the odometry's own drift over a flat floor.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "dwa3d/sim/run/simulation.h"

namespace dwa3d::sim::run {
namespace {

namespace fs = std::filesystem;

// The hexarotor over its flat ground plane, nothing else.
fs::path WriteFlatWorld() {
  const fs::path model = fs::path(DWA3D_SOURCE_DIR) / "models" / "hexarotor_f550.xml";
  // One file per process: ctest runs each test in its own process, possibly in parallel.
  const fs::path file =
      fs::temp_directory_path() / ("dwa3d_flat_world_" + std::to_string(::getpid()) + ".xml");
  std::ofstream(file) << R"(<mujoco model="flat_world">
  <include file=")" << fs::relative(model, file.parent_path()).string()
                      << R"("/>
</mujoco>
)";
  return file;
}

// A short flight 3 m forward at 1 m over the floor, drift 0.1 m/sqrt(s) in z (5x the default,
// so that a few seconds show it).
SimulationConfig FlatConfig(sensors::LocalizationMode mode, bool fusion) {
  SimulationConfig c;
  c.world_mjcf = WriteFlatWorld();
  c.start_p_W = {0.0, 0.0, 1.0};
  c.goals_W = {{3.0, 0.0, 1.0}};
  c.navigator.dwa = Dwa3dParams::Lateral();
  c.navigator.map.max_range_m = 8.0;
  c.navigator.global.variant = GlobalVariant::kNaive;
  c.navigator.global.bounds_W =
      Eigen::AlignedBox3d(Eigen::Vector3d(-3, -3, 0.1), Eigen::Vector3d(6, 3, 4));
  c.navigator.replan = ReplanPolicy::kNever;
  c.initial_hover_s = 1.0;
  c.time_limit_s = 5.0;
  c.seed = 11;
  c.localization.mode = mode;
  c.localization.drift_z_m_per_sqrt_s = 0.1;
  c.localization.height_fusion = fusion;
  c.localization.fusion_weight = 0.3;
  return c;
}

struct ZError {
  double max_abs_m = 0.0;     // |z_est - z_true| over the navigating samples
  double max_growth_m = 0.0;  // |err(t) - err(t_first navigating sample)|
  double max_xy_m = 0.0;
};

ZError AnalyseZ(const RunResult& r, double hover_s) {
  ZError e;
  bool first = true;
  double err0 = 0.0;
  for (const TrajectorySample& s : r.trajectory) {
    if (s.t_s < hover_s - 1e-9) continue;
    const double err = s.X_WB_estimate.translation().z() - s.truth.p_W.z();
    if (first) err0 = err, first = false;
    e.max_abs_m = std::max(e.max_abs_m, std::abs(err));
    e.max_growth_m = std::max(e.max_growth_m, std::abs(err - err0));
    e.max_xy_m =
        std::max(e.max_xy_m, (s.X_WB_estimate.translation() - s.truth.p_W).head<2>().norm());
  }
  return e;
}

TEST(LocalizationLoop, GroundTruthRecordsTheTruth) {
  const RunResult r = Simulation(FlatConfig(sensors::LocalizationMode::kGroundTruth, true)).Run();
  ASSERT_NE(r.outcome, Outcome::kError) << r.reason;
  ASSERT_FALSE(r.trajectory.empty());
  for (const TrajectorySample& s : r.trajectory) {
    ASSERT_TRUE(s.X_WB_estimate.translation() == s.truth.p_W) << "t " << s.t_s;
    ASSERT_TRUE(s.X_WB_estimate.linear() == s.truth.q_WB.toRotationMatrix()) << "t " << s.t_s;
  }
}

TEST(LocalizationLoop, HeightFusionBoundsTheZDrift) {
  const SimulationConfig off_config = FlatConfig(sensors::LocalizationMode::kDrift, false);
  const RunResult off = Simulation(off_config).Run();
  const RunResult on = Simulation(FlatConfig(sensors::LocalizationMode::kDrift, true)).Run();
  ASSERT_NE(off.outcome, Outcome::kError) << off.reason;
  ASSERT_NE(on.outcome, Outcome::kError) << on.reason;
  ASSERT_GT(off.trajectory.size(), 40u);
  ASSERT_GT(on.trajectory.size(), 40u);
  const ZError e_off = AnalyseZ(off, off_config.initial_hover_s);
  const ZError e_on = AnalyseZ(on, off_config.initial_hover_s);
  std::cout << "z error, fusion off: max " << e_off.max_abs_m << " m, growth " << e_off.max_growth_m
            << " m; fusion on: max " << e_on.max_abs_m << " m, growth " << e_on.max_growth_m
            << " m; xy max " << e_off.max_xy_m << " m\n";
  // The estimate is what the trajectory records: it differs from the truth.
  EXPECT_GT(e_off.max_abs_m, 0.05);
  EXPECT_GT(e_off.max_xy_m, 0.0);
  // Fusion: the z error grows at about w = 0.3 times the odometry's rate after the hover.
  EXPECT_LT(e_on.max_growth_m, 0.5 * e_off.max_growth_m);
  EXPECT_LT(e_on.max_abs_m, e_off.max_abs_m);
}

TEST(LocalizationLoop, DriftIsSeeded) {
  SimulationConfig c = FlatConfig(sensors::LocalizationMode::kDrift, true);
  c.time_limit_s = 2.0;
  const RunResult a = Simulation(c).Run();
  const RunResult b = Simulation(c).Run();
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    ASSERT_TRUE(a.trajectory[i].X_WB_estimate.matrix() == b.trajectory[i].X_WB_estimate.matrix());
  }
  c.seed = 12;
  const RunResult d = Simulation(c).Run();
  EXPECT_FALSE(d.trajectory.back().X_WB_estimate.matrix() ==
               a.trajectory.back().X_WB_estimate.matrix());
}

}  // namespace
}  // namespace dwa3d::sim::run
