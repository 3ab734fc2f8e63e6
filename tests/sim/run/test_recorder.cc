// The run's files: names, headers, atomic writes, summary last.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "dwa3d/sim/run/recorder.h"

namespace dwa3d::sim::run {
namespace {

namespace fs = std::filesystem;

RunResult SmallRun() {
  RunResult r;
  r.outcome = Outcome::kSuccess;
  r.reason = "every goal reached";
  r.sim_time_s = 0.2;
  r.time_to_goal_s = 0.1;
  for (int i = 0; i < 3; ++i) {
    TrajectorySample s;
    s.t_s = 0.1 * i;
    s.truth.p_W = {0.1 * i, 0, 1};
    s.state = i == 0 ? NavigatorState::kWaitingForMap : NavigatorState::kTracking;
    s.times.dwa_s = 0.01 * i;
    s.times.global_plan_s = i == 1 ? 0.5 : 0.0;  // planned once
    r.trajectory.push_back(s);
  }
  r.paths.push_back({0.1, {{0, 0, 1}, {1, 0, 1}}});
  return r;
}

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Recorder, WritesEveryFileAndNoTemporaries) {
  const fs::path dir = fs::temp_directory_path() / "dwa3d_recorder_test";
  fs::remove_all(dir);
  WriteRun(dir, SmallRun(), {{"scenario.effective.yaml", "name: x\n"}});
  for (const char* f :
       {"summary.json", "trajectory.csv", "timing.csv", "paths.json", "scenario.effective.yaml"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++files;
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
  }
  EXPECT_EQ(files, 5);
  const std::string csv = Read(dir / "trajectory.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), TrajectoryCsvHeader());
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  const auto summary = nlohmann::json::parse(Read(dir / "summary.json"));
  EXPECT_EQ(summary["outcome"], "success");
  EXPECT_DOUBLE_EQ(summary["cycle_time_s"]["dwa3d"]["max"].get<double>(), 0.02);  // hover excluded
  // A stage's statistics cover the cycles it ran in: the one plan, not zeros around it.
  EXPECT_DOUBLE_EQ(summary["cycle_time_s"]["global_plan"]["median"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(summary["cycle_time_s"]["global_plan"]["mean"].get<double>(), 0.5);
  EXPECT_EQ(summary["cycle_time_s"]["global_plan"]["cycles"], 1);
  EXPECT_EQ(summary["cycle_time_s"]["dwa3d"]["cycles"], 2);
  EXPECT_EQ(summary["cycle_time_s"]["map_insertion"]["cycles"], 0);
  EXPECT_EQ(nlohmann::json::parse(Read(dir / "paths.json")).size(), 1u);
  fs::remove_all(dir);
}

// A run ended by an internal error (an exception inside the loop) or a divergence keeps the
// trajectory flown so far and says it is incomplete; finished runs say complete.
TEST(Recorder, ErrorAndDivergedRunsKeepTheirTrajectoryMarkedIncomplete) {
  const fs::path dir =
      fs::temp_directory_path() / ("dwa3d_recorder_error_" + std::to_string(::getpid()));
  for (const Outcome o : {Outcome::kError, Outcome::kDiverged, Outcome::kTimeout, Outcome::kStuck,
                          Outcome::kCollision, Outcome::kSuccess}) {
    fs::remove_all(dir);
    RunResult r = SmallRun();
    r.outcome = o;
    r.reason = "internal error at t=0.2 s: boom";
    WriteRun(dir, r, {});
    const auto summary = nlohmann::json::parse(Read(dir / "summary.json"));
    EXPECT_EQ(summary["outcome"], ToString(o));
    EXPECT_EQ(summary["complete"].get<bool>(), o != Outcome::kError && o != Outcome::kDiverged)
        << ToString(o);
    const std::string csv = Read(dir / "trajectory.csv");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4) << ToString(o);
  }
  fs::remove_all(dir);
}

TEST(Recorder, UnwritableFolderThrows) {
  EXPECT_THROW(WriteRun("/proc/dwa3d_cannot_write_here", SmallRun()), std::runtime_error);
}

TEST(Recorder, TrajectoryTextIsDeterministic) {
  EXPECT_EQ(TrajectoryCsv(SmallRun()), TrajectoryCsv(SmallRun()));
}

}  // namespace
}  // namespace dwa3d::sim::run
