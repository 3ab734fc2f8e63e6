// Checks on the scenario suite's results beyond each run's own pass/fail criteria: what the
// moving obstacles did, the logged clearance, and the outputs every run must have. Runs after
// the scenario.* tests (ctest fixture scenario_runs), reading build/runs/<name>/.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace {

namespace fs = std::filesystem;

nlohmann::json Summary(const std::string& name) {
  const fs::path p = fs::path(DWA3D_BIN_DIR) / ".." / "runs" / name / "summary.json";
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

TEST(ScenarioResults, EveryRunHasItsFilesAndConsistentClearanceTimes) {
  const fs::path runs = fs::path(DWA3D_BIN_DIR) / ".." / "runs";
  int seen = 0;
  for (const auto& scenario : fs::directory_iterator(fs::path(DWA3D_SOURCE_DIR) / "scenarios")) {
    if (scenario.path().extension() != ".yaml") continue;
    const std::string name = scenario.path().stem().string();
    SCOPED_TRACE(name);
    for (const char* f : {"summary.json", "trajectory.csv", "timing.csv", "paths.json",
                          "scenario.effective.yaml", "world.xml"}) {
      EXPECT_TRUE(fs::exists(runs / name / f)) << f;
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
  EXPECT_GE(seen, 15);
}

}  // namespace
