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

}  // namespace
