// Checks on the scenario suite's results beyond each run's own pass/fail criteria: what the
// moving obstacles did, the logged clearance, and the outputs every run must have. Runs after
// the scenario.* tests (ctest fixture scenario_runs), reading build/runs/<name>/.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

fs::path RunFile(const std::string& name, const char* file) {
  return fs::path(DWA3D_BIN_DIR) / ".." / "runs" / name / file;
}

nlohmann::json Summary(const std::string& name) {
  const fs::path p = RunFile(name, "summary.json");
  std::ifstream in(p);
  if (!in) ADD_FAILURE() << "no " << p << " (did scenario." << name << " run?)";
  return in ? nlohmann::json::parse(in) : nlohmann::json::object();
}

TEST(MovingObstacleStop, TheRobotStartsAfterTheDroneMovesAndStopsOnItsPath) {
  const nlohmann::json s = Summary("moving_obstacle_stop");
  ASSERT_TRUE(s.contains("moving_obstacles"));
  const auto& robot = s["moving_obstacles"].at(0);
  EXPECT_EQ(robot["name"], "robot");
  ASSERT_FALSE(robot["start_t_s"].is_null());
  EXPECT_GT(robot["start_t_s"].get<double>(), 1.0);  // after the initial hover
  EXPECT_TRUE(robot["stopped"].get<bool>());
  // Stopped across the start-goal line (y = 0), not at its last waypoint (y = 2.4).
  EXPECT_LT(std::abs(robot["final_W"][1].get<double>()), 0.3);
  EXPECT_EQ(s["outcome"], "success");
  EXPECT_EQ(s["contacts"], 0);
}

TEST(MovingObstacleContinue, TheRobotCrossesTheWholePathAndTheDroneStillArrives) {
  const nlohmann::json s = Summary("moving_obstacle_continue");
  const auto& robot = s["moving_obstacles"].at(0);
  EXPECT_TRUE(robot["stopped"].get<bool>());
  EXPECT_NEAR(robot["final_W"][1].get<double>(), 2.4, 1e-9);  // its last waypoint
  EXPECT_EQ(s["outcome"], "success");
  EXPECT_EQ(s["contacts"], 0);
}

TEST(NarrowGaps, DwaDodgesTheHiddenColumnThePlanRunsIntoAndThreadsAGap) {
  // The scene's hidden column at (-0.05, 0), radius 0.2 m; the second row's middle gap between
  // b_right (y = -0.85) and b_left (y = 0.85) at x = 1.4; R_drone 0.4 m.
  const double hx = -0.05, hy = 0.0;
  const nlohmann::json s = Summary("narrow_gaps");
  EXPECT_EQ(s["outcome"], "success");
  EXPECT_EQ(s["contacts"], 0);
  EXPECT_EQ(s["replans"], 1);  // planned once, while the column was hidden
  std::ifstream paths_in(RunFile("narrow_gaps", "paths.json"));
  ASSERT_TRUE(paths_in);
  const nlohmann::json paths = nlohmann::json::parse(paths_in);
  ASSERT_EQ(paths.size(), 1u);
  double plan_clearance = 1e9;
  const auto& w = paths[0]["waypoints"];
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    const double ax = w[i][0], ay = w[i][1];
    const double dx = w[i + 1][0].get<double>() - ax, dy = w[i + 1][1].get<double>() - ay;
    const double u = std::clamp(((hx - ax) * dx + (hy - ay) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
    plan_clearance = std::min(plan_clearance, std::hypot(ax + u * dx - hx, ay + u * dy - hy) - 0.2);
  }
  EXPECT_LT(plan_clearance, 0.4) << "the plan must run the drone into the hidden column";
  // The flown path crosses x = 1.4 inside the middle gap.
  std::ifstream traj(RunFile("narrow_gaps", "trajectory.csv"));
  ASSERT_TRUE(traj);
  std::string line;
  std::getline(traj, line);  // header: t,x,y,...
  double prev_x = -10, crossing_y = 1e9;
  while (std::getline(traj, line)) {
    std::istringstream row(line);
    std::string t, x, y;
    std::getline(row, t, ',');
    std::getline(row, x, ',');
    std::getline(row, y, ',');
    const double px = std::stod(x), py = std::stod(y);
    if (prev_x < 1.4 && px >= 1.4 && crossing_y > 1e8) crossing_y = py;
    prev_x = px;
  }
  EXPECT_LT(std::abs(crossing_y), 0.85) << "not between b_right and b_left";
}

TEST(ScenarioResults, EveryRunHasItsFilesAndConsistentClearanceTimes) {
  int seen = 0;
  for (const auto& scenario : fs::directory_iterator(fs::path(DWA3D_SOURCE_DIR) / "scenarios")) {
    if (scenario.path().extension() != ".yaml") continue;
    const std::string name = scenario.path().stem().string();
    SCOPED_TRACE(name);
    for (const char* f : {"summary.json", "trajectory.csv", "timing.csv", "paths.json",
                          "scenario.effective.yaml", "world.xml"}) {
      EXPECT_TRUE(fs::exists(RunFile(name, f))) << f;
    }
    const nlohmann::json s = Summary(name);
    const auto& below = s["time_below_clearance_s"];
    ASSERT_TRUE(below.is_object());
    // Monotone in the threshold, and within the run's simulated time.
    EXPECT_LE(below["0.10"].get<double>(), below["0.20"].get<double>());
    EXPECT_LE(below["0.20"].get<double>(), below["0.30"].get<double>());
    EXPECT_LE(below["0.30"].get<double>(), below["0.50"].get<double>());
    EXPECT_LE(below["0.50"].get<double>(), s["sim_time_s"].get<double>() + 1e-9);
    if (s["min_clearance_m"].get<double>() >= 0.1) {
      EXPECT_EQ(below["0.10"].get<double>(), 0.0);
    }
    ++seen;
  }
  EXPECT_GE(seen, 16);
}

// The faults family (scenarios/faults/*.yaml, docs/hardening.md "Faults"): trajectory.csv rows.
struct Row {
  double t, speed_xy, cmd_vx, cmd_vz, cmd_wz, est_x, x, z, est_z;
  std::string state;
  bool Hover() const { return cmd_vx == 0.0 && cmd_vz == 0.0 && cmd_wz == 0.0; }
};

std::vector<Row> Trajectory(const std::string& name) {
  std::ifstream in(RunFile(name, "trajectory.csv"));
  EXPECT_TRUE(in) << name;
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::istringstream h(line); std::getline(h, line, ',');) header.push_back(line);
  auto column = [&header](const char* n) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), n) - header.begin());
  };
  const std::size_t t = column("t"), vx = column("vx"), vy = column("vy"), cvx = column("cmd_vx"),
                    cvz = column("cmd_vz"), cwz = column("cmd_wz"), ex = column("est_x"),
                    st = column("state"), x = column("x"), z = column("z"), ez = column("est_z");
  EXPECT_LT(st, header.size()) << name;
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    for (std::istringstream r(line); std::getline(r, line, ',');) f.push_back(line);
    if (f.size() != header.size()) {
      ADD_FAILURE() << name << ": a row of " << f.size() << " fields";
      break;
    }
    rows.push_back({std::stod(f[t]), std::hypot(std::stod(f[vx]), std::stod(f[vy])),
                    std::stod(f[cvx]), std::stod(f[cvz]), std::stod(f[cwz]), std::stod(f[ex]),
                    std::stod(f[x]), std::stod(f[z]), std::stod(f[ez]), f[st]});
  }
  return rows;
}

// Every fault flight but door_drift_no_fusion, which reproduces the paper's drift failure on
// purpose (criteria.outcome: stuck; its own test below).
TEST(Faults, EveryFaultFlightReachesTheGoalUntouchedOnFiniteCommands) {
  int seen = 0;
  for (const auto& f :
       fs::directory_iterator(fs::path(DWA3D_SOURCE_DIR) / "scenarios" / "faults")) {
    if (f.path().extension() != ".yaml") continue;
    const std::string name = "faults/" + f.path().stem().string();
    SCOPED_TRACE(name);
    const nlohmann::json s = Summary(name);
    EXPECT_EQ(s["verdict"], "pass");
    EXPECT_EQ(s["outcome"], name == "faults/door_drift_no_fusion" ? "stuck" : "success");
    EXPECT_EQ(s["contacts"], 0);
    EXPECT_EQ(s["plans_ended_by_time_limit"], 0);
    const std::vector<Row> rows = Trajectory(name);
    EXPECT_GT(rows.size(), 20u);
    for (const Row& r : rows) {
      ASSERT_TRUE(std::isfinite(r.cmd_vx) && std::isfinite(r.cmd_vz) && std::isfinite(r.cmd_wz))
          << "t = " << r.t;
    }
    ++seen;
  }
  EXPECT_GE(seen, 9);
}

// Frames stop (outage) or repeat (frozen) over [8, 10) s, beside the wall: after the 0.5 s scan
// timeout the drone hovers, braked to a stop within a second, and flies on once fresh frames
// return.
TEST(Faults, StaleLidarMeansHoverThenResume) {
  for (const char* name :
       {"faults/lidar_outage", "faults/lidar_frozen", "faults/lidar_frozen_restamped"}) {
    SCOPED_TRACE(name);
    const std::vector<Row> rows = Trajectory(name);
    double first_stale = -1.0, last_stale = -1.0;
    int stale = 0;
    bool resumed = false;
    for (const Row& r : rows) {
      if (r.state == "sensor_stale") {
        ++stale;
        if (first_stale < 0) first_stale = r.t;
        last_stale = r.t;
        EXPECT_TRUE(r.Hover()) << "t = " << r.t;
        if (r.t >= first_stale + 1.0) {
          EXPECT_LT(r.speed_xy, 0.1) << "t = " << r.t;
        }
      }
      resumed = resumed || (r.t > 10.0 && r.state == "tracking" && r.cmd_vx > 0.0);
    }
    EXPECT_GE(first_stale, 8.35);  // not before the timeout (the last frame accepted: 7.9 s)
    EXPECT_LE(first_stale, 8.0 + 0.7);
    EXPECT_LE(last_stale, 10.0 + 0.2);  // fresh frames end it at once
    EXPECT_GE(stale, 12);               // 1.5 s of 0.1 s cycles, give or take
    EXPECT_TRUE(resumed);
  }
}

// The pose estimate is NaN over [8, 9) s: refused at once (hover on every such cycle), and the
// drone flies on after.
TEST(Faults, NanPoseIsRefusedAtOnceAndTheFlightGoesOn) {
  const std::vector<Row> rows = Trajectory("faults/pose_nan");
  int nan_rows = 0;
  for (const Row& r : rows) {
    if (std::isnan(r.est_x)) {
      ++nan_rows;
      EXPECT_EQ(r.state, "sensor_stale") << "t = " << r.t;
      EXPECT_TRUE(r.Hover()) << "t = " << r.t;
    } else {
      EXPECT_NE(r.state, "sensor_stale") << "t = " << r.t;
    }
  }
  EXPECT_GE(nan_rows, 9);
}

// Commands 2 periods late over [7.5, 10.5) s, every other cycle skipped: the command the drone
// holds changes at most every other cycle there.
TEST(Faults, OverrunningCyclesHoldEachCommandForTwoPeriods) {
  const std::vector<Row> rows = Trajectory("faults/planner_overrun");
  int inside = 0, changes = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].t < 7.6 || rows[i].t >= 10.5) continue;
    ++inside;
    const Row& a = rows[i - 1];
    const Row& b = rows[i];
    const bool changed = a.cmd_vx != b.cmd_vx || a.cmd_vz != b.cmd_vz || a.cmd_wz != b.cmd_wz;
    changes += changed ? 1 : 0;
    if (changed && i >= 2 && rows[i - 1].t >= 7.6) {
      const Row& z = rows[i - 2];
      EXPECT_TRUE(z.cmd_vx == a.cmd_vx && z.cmd_vz == a.cmd_vz && z.cmd_wz == a.cmd_wz)
          << "two changes in a row at t = " << b.t;
    }
  }
  EXPECT_GE(inside, 25);
  EXPECT_GT(changes, 3);
  EXPECT_LE(changes, inside / 2 + 1);
}

// The paper's drift experiment (odometry z 1 m too high by t = 12 s; the door at x = 5 m).
// Without the fusion the drone sinks with its estimate onto the floor it maps 1 m too high, passes
// the door (it does not stay shut here: docs/decisions.md "The blocked door") and is stuck above
// the goal; with the fusion only w = 0.3 of the drift stays and it arrives.
TEST(Faults, DoorDriftWithoutTheFusionEndsOneMetreOffAndWithItAThirdOfThat) {
  const std::vector<Row> off = Trajectory("faults/door_drift_no_fusion");
  const std::vector<Row> on = Trajectory("faults/door_drift_fusion");
  ASSERT_FALSE(off.empty());
  ASSERT_FALSE(on.empty());
  double max_x = 0.0, min_z = 10.0;
  for (const Row& r : off) {
    max_x = std::max(max_x, r.x);
    if (r.t > 20.0) min_z = std::min(min_z, r.z);
  }
  EXPECT_GT(max_x, 6.0);  // through the door
  EXPECT_GT(min_z, 0.5);  // held up by the floor it maps too high, not on the true floor
  EXPECT_NEAR(off.back().est_z - off.back().z, 1.0, 0.15);
  EXPECT_NEAR(on.back().est_z - on.back().z, 0.3, 0.1);
  EXPECT_EQ(Summary("faults/door_drift_fusion")["outcome"], "success");
}

}  // namespace
