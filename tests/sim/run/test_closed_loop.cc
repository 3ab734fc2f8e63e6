// The closed loop end to end: the simulated hexarotor and OS0-32 fly the real planner library
// through the paper's wall scene. The vertical preset must fly over the wall, the lateral one
// beside it (section "Wall Scenario"), without touching anything.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "dwa3d/sim/run/recorder.h"
#include "dwa3d/sim/run/simulation.h"

namespace dwa3d::sim::run {
namespace {

namespace fs = std::filesystem;

// The 6 x 6 x 6 m arena (its nets as thin walls), the wall 1 m high x 1.5 m long x 0.3 m wide
// between start and goal, and the hexarotor.
fs::path WriteWallWorld(bool wall = true, const char* nets_body = "nets") {
  const fs::path model = fs::path(DWA3D_SOURCE_DIR) / "models" / "hexarotor_f550.xml";
  // One file per process: ctest runs these test cases in parallel.
  const fs::path file =
      fs::temp_directory_path() / ("dwa3d_wall_world_" + std::to_string(::getpid()) + ".xml");
  // MuJoCo 2.2 resolves <include> against the including file's folder, even absolute paths.
  std::ofstream(file)
      << R"(<mujoco model="wall_world">
  <include file=")"
      << fs::relative(model, file.parent_path()).string() << R"("/>
  <size nconmax="2000" njmax="4000"/>
  <worldbody>
)"
      << (wall
              ? R"(    <geom name="wall" type="box" pos="0 0 0.5" size="0.15 0.75 0.5" rgba="0.8 0.2 0.2 1"/>
)"
              : "")
      << "    <body name=\"" << nets_body << R"(">
      <geom name="net_n" type="box" pos="0 3.05 3" size="3.1 0.05 3"/>
      <geom name="net_s" type="box" pos="0 -3.05 3" size="3.1 0.05 3"/>
      <geom name="net_e" type="box" pos="3.05 0 3" size="0.05 3 3"/>
      <geom name="net_w" type="box" pos="-3.05 0 3" size="0.05 3 3"/>
    </body>
  </worldbody>
</mujoco>
)";
  return file;
}

SimulationConfig WallConfig(const Dwa3dParams& dwa) {
  SimulationConfig c;
  c.world_mjcf = WriteWallWorld();
  c.start_p_W = {-2.0, 0.0, 1.0};
  c.goals_W = {{2.0, 0.0, 1.0}};
  c.navigator.dwa = dwa;
  c.navigator.map.max_range_m = 8.0;
  c.navigator.global.variant = GlobalVariant::kNaive;
  c.navigator.global.bounds_W =
      Eigen::AlignedBox3d(Eigen::Vector3d(-2.9, -2.9, 0.1), Eigen::Vector3d(2.9, 2.9, 5.9));
  c.navigator.replan = ReplanPolicy::kNever;
  c.time_limit_s = 90.0;
  c.seed = 3;
  return c;
}

// Over the wall: above its footprint the drone's bottom (body origin - 0.15 m) is above the top.
struct Avoidance {
  bool over_footprint = false;
  double min_bottom_above_footprint = 1e9;
};

Avoidance Analyse(const RunResult& r) {
  Avoidance a;
  for (const TrajectorySample& s : r.trajectory) {
    const Eigen::Vector3d& p = s.truth.p_W;
    if (std::abs(p.x()) <= 0.15 && std::abs(p.y()) <= 0.75) {
      a.over_footprint = true;
      a.min_bottom_above_footprint = std::min(a.min_bottom_above_footprint, p.z() - 0.15);
    }
  }
  return a;
}

void PrintTrajectory(const RunResult& r) {
  for (std::size_t i = 0; i < r.trajectory.size(); i += 10) {
    const TrajectorySample& s = r.trajectory[i];
    std::cout << s.t_s << " p " << s.truth.p_W.transpose() << " " << ToString(s.state) << " cmd "
              << s.command.vx_mps << " " << s.command.vz_mps << " " << s.command.wz_radps << " exe "
              << s.executed.vx_mps << " " << s.executed.vz_mps << " " << s.executed.wz_radps
              << " clr " << s.clearance_m << "\n";
  }
}

TEST(ClosedLoop, WallVerticalPresetFliesOver) {
  Simulation sim(WallConfig(Dwa3dParams::Vertical()));
  const RunResult r = sim.Run();
  if (r.outcome != Outcome::kSuccess) PrintTrajectory(r);
  ASSERT_EQ(r.outcome, Outcome::kSuccess) << ToString(r.outcome) << ": " << r.reason;
  const Avoidance a = Analyse(r);
  EXPECT_TRUE(a.over_footprint);
  EXPECT_GT(a.min_bottom_above_footprint, 1.0);
  EXPECT_EQ(r.contacts, 0);
  EXPECT_GT(r.min_clearance_m, 0.0);
  RecordProperty("time_to_goal_s", std::to_string(r.time_to_goal_s));
  std::cout << "wall_vertical: " << ToString(r.outcome) << " t " << r.time_to_goal_s << " s, "
            << r.path_length_m << " m, min clearance " << r.min_clearance_m << " m, rtf "
            << r.real_time_factor() << "\n";
}

TEST(ClosedLoop, WallLateralPresetPassesBeside) {
  Simulation sim(WallConfig(Dwa3dParams::Lateral()));
  const RunResult r = sim.Run();
  ASSERT_EQ(r.outcome, Outcome::kSuccess) << ToString(r.outcome) << ": " << r.reason;
  EXPECT_FALSE(Analyse(r).over_footprint);
  EXPECT_EQ(r.contacts, 0);
  std::cout << "wall_lateral: " << ToString(r.outcome) << " t " << r.time_to_goal_s << " s, "
            << r.path_length_m << " m, min clearance " << r.min_clearance_m << " m, rtf "
            << r.real_time_factor() << "\n";
}

TEST(ClosedLoop, SameSeedGivesTheSameTrajectory) {
  SimulationConfig c = WallConfig(Dwa3dParams::Lateral());
  c.time_limit_s = 6.0;
  c.lidar.faults.range_noise = true;  // seeded: the same seed gives the same noise
  // Seeded odometry drift too: it reaches trajectory.csv directly (the estimated pose), whereas
  // range noise need not change any DWA-3D decision in a short run.
  c.localization.mode = sensors::LocalizationMode::kDrift;
  const RunResult a = Simulation(c).Run();
  const RunResult b = Simulation(c).Run();
  ASSERT_EQ(a.outcome, Outcome::kTimeout) << a.reason;
  EXPECT_TRUE(TrajectoryCsv(a) == TrajectoryCsv(b));
  c.seed = 4;
  EXPECT_FALSE(TrajectoryCsv(Simulation(c).Run()) == TrajectoryCsv(a))
      << "another seed, other noise and drift";
}

// The initial hover's scans go into the map outside a navigator cycle: their time is the row's map
// insertion, not the stage that runs them (the LiDAR's, or with drifting odometry the
// recording's), so the stage breakdown does not count the map as LiDAR.
TEST(ClosedLoop, HoverScansAreTimedAsMapInsertion) {
  for (const auto mode :
       {sensors::LocalizationMode::kGroundTruth, sensors::LocalizationMode::kDrift}) {
    SimulationConfig c = WallConfig(Dwa3dParams::Lateral());
    c.time_limit_s = 1.5;
    c.localization.mode = mode;
    const RunResult r = Simulation(c).Run();
    int hover_rows = 0, timed = 0;
    for (const TrajectorySample& s : r.trajectory) {
      if (s.t_s >= c.initial_hover_s - 1e-9) break;
      ++hover_rows;
      if (s.times.map_insert_s > 0) ++timed;
    }
    EXPECT_EQ(hover_rows, 10) << sensors::ToString(mode);
    EXPECT_EQ(timed, hover_rows) << sensors::ToString(mode);
  }
}

// Runs in one process do not depend on each other: each RRT* plan draws only on RNGs seeded
// from the run's seed (bench_loop flies two modes in one process; a batch could fly many).
TEST(ClosedLoop, RrtStarRunsInOneProcessDoNotDependOnEachOther) {
  SimulationConfig c = WallConfig(Dwa3dParams::Lateral());
  c.time_limit_s = 8.0;
  c.navigator.global.variant = GlobalVariant::kRrtStarSizeAware;
  c.navigator.global.max_iterations = 1500;
  const RunResult a = Simulation(c).Run();
  SimulationConfig other = c;
  other.seed = 5;
  Simulation(other).Run();
  const RunResult b = Simulation(c).Run();
  ASSERT_FALSE(a.paths.empty());
  ASSERT_EQ(a.paths.size(), b.paths.size());
  EXPECT_EQ(a.paths.front().waypoints_W, b.paths.front().waypoints_W);
  EXPECT_TRUE(TrajectoryCsv(a) == TrajectoryCsv(b));
}

// Records every look: when, and which events.
struct EventLog : RunObserver {
  double next = 0.0;
  std::vector<std::pair<double, unsigned>> looks;
  double NextTime_s() const override { return next; }
  void Observe(const RunView& view) override {
    looks.emplace_back(view.t_s, view.events);
    while (next <= view.t_s + 1e-9) next += 0.5;
  }
  std::vector<double> TimesOf(unsigned event) const {
    std::vector<double> t;
    for (const auto& [time, events] : looks) {
      if (events & event) t.push_back(time);
    }
    return t;
  }
};

TEST(ClosedLoop, ObserverSeesTheEventsAndChangesNothing) {
  SimulationConfig c = WallConfig(Dwa3dParams::Lateral());
  c.time_limit_s = 3.0;
  EventLog log;
  const RunResult watched = Simulation(c).Run(&log);
  EXPECT_TRUE(TrajectoryCsv(watched) == TrajectoryCsv(Simulation(c).Run()));
  // The wall is in the first LiDAR frame; navigation starts after the 1 s hover; the run ends
  // on its time limit, seen last.
  ASSERT_EQ(log.TimesOf(kEventFirstObstacle).size(), 1u);
  EXPECT_LT(log.TimesOf(kEventFirstObstacle)[0], 0.15);
  ASSERT_EQ(log.TimesOf(kEventStart).size(), 1u);
  EXPECT_NEAR(log.TimesOf(kEventStart)[0], c.initial_hover_s, 1e-6);
  ASSERT_EQ(log.TimesOf(kEventEnd).size(), 1u);
  EXPECT_EQ(log.looks.back().second & kEventEnd, kEventEnd);
  EXPECT_NEAR(log.looks.back().first, 3.0, 1e-6);
  EXPECT_TRUE(log.TimesOf(kEventGoalReached).empty());
  EXPECT_TRUE(log.TimesOf(kEventCollision).empty());
  // The looks it asked for: t = 0, 0.5, ..., 3 (the last with the end).
  int scheduled = 0;
  for (const auto& [t, events] : log.looks) {
    scheduled += std::abs(t / 0.5 - std::round(t / 0.5)) < 1e-6 ? 1 : 0;
  }
  EXPECT_EQ(scheduled, 7);
  EXPECT_EQ(EventNames(kEventStart | kEventEnd), (std::vector<std::string>{"start", "end"}));
  EXPECT_EQ(EventFromName("goal_reached"), static_cast<unsigned>(kEventGoalReached));
  EXPECT_EQ(EventFromName("landing"), 0u);

  // The arena shell and the floor are not obstacles.
  c.world_mjcf = WriteWallWorld(false, "arena");
  EventLog empty;
  Simulation(c).Run(&empty);
  EXPECT_TRUE(empty.TimesOf(kEventFirstObstacle).empty());
  c.world_mjcf = WriteWallWorld(false, "nets");  // the same nets, not named arena: obstacles
  EventLog nets;
  Simulation(c).Run(&nets);
  EXPECT_EQ(nets.TimesOf(kEventFirstObstacle).size(), 1u);
}

TEST(ClosedLoop, BadConfigIsRejected) {
  SimulationConfig c = WallConfig(Dwa3dParams{});
  c.goals_W.clear();
  EXPECT_THROW(Simulation{c}, std::invalid_argument);
  c = WallConfig(Dwa3dParams{});
  c.world_mjcf = "/nonexistent/world.xml";
  EXPECT_THROW(Simulation{c}, MujocoError);
  c = WallConfig(Dwa3dParams{});
  c.lidar_site = "nope";
  EXPECT_THROW(Simulation{c}, std::invalid_argument);
}

}  // namespace
}  // namespace dwa3d::sim::run
