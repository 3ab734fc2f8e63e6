// dwa3d-sim run as a user runs it: exit codes, the results folder, determinism across processes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "dwa3d/test/run_command.h"

namespace {

namespace fs = std::filesystem;
using dwa3d::testing::CommandResult;
using dwa3d::testing::FreshTempPath;
using dwa3d::testing::RunCommand;
using dwa3d::testing::Slurp;

const fs::path kExe = fs::path(DWA3D_BIN_DIR) / "dwa3d-sim";
const fs::path kScenarios = fs::path(DWA3D_SOURCE_DIR) / "scenarios";
const fs::path kBad = fs::path(DWA3D_SOURCE_DIR) / "tests" / "data" / "scenarios" / "bad";

fs::path OutDir(const std::string& name) { return FreshTempPath("run_cli_" + name); }

TEST(RunCli, BadScenarioFilesExit2WithFileAndLineAndWriteNothing) {
  int files = 0;
  for (const auto& e : fs::directory_iterator(kBad)) {
    if (e.path().extension() != ".yaml") continue;
    ++files;
    const fs::path out = OutDir("bad");
    const CommandResult r = RunCommand(kExe, "run " + e.path().string() + " --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << e.path() << ": " << r.err;
    EXPECT_NE(r.err.find(e.path().string() + ":"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out / "summary.json")) << e.path();
  }
  EXPECT_GE(files, 20);
}

// A world of 2950 boxes (within the geom limit, docs/hardening.md) flies: 10,000 were an internal
// error (MuJoCo's contact buffer and stack), and summary.json reports the peak memory.
TEST(RunCli, AWorldOfAlmostThreeThousandBoxesRunsAndReportsItsPeakMemory) {
  const fs::path dir = OutDir("boxes");
  fs::create_directories(dir);
  std::string yaml =
      "name: ten_thousand_boxes\ntime_limit_s: 1\nworld:\n"
      "  arena: {type: box, min_W: [-21, -21, 0], max_W: [21, 21, 4]}\n  obstacles:\n";
  for (int i = 0; i < 50; ++i) {
    for (int j = 0; j < 59; ++j) {
      char line[128];
      std::snprintf(line, sizeof line,
                    "  - {name: b%d, type: box, pos_W: [%.1f, %.1f, 3.8], size_m: [.1, .1, .1]}\n",
                    i * 59 + j, -19.8 + 0.8 * i, -19.8 + 0.6 * j);
      yaml += line;
    }
  }
  yaml += "start: {pos_W: [0, 0, 1]}\nmission: {goal_W: [2, 0, 1]}\n";
  { std::ofstream(dir / "boxes.yaml") << yaml; }
  const CommandResult r =
      RunCommand(kExe, "run " + (dir / "boxes.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.exit_code << ": " << r.err;
  const auto summary = nlohmann::json::parse(Slurp(dir / "out" / "summary.json"));
  EXPECT_GT(summary["peak_memory_mb"].get<double>(), 10.0);
  fs::remove_all(dir);
}

TEST(RunCli, BadOverrideExits2) {
  const CommandResult r =
      RunCommand(kExe, "run " + (kScenarios / "wall_lateral.yaml").string() + " --out " +
                           OutDir("set").string() + " --set dwa.k_z=1.5");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--set:1: dwa"), std::string::npos) << r.err;
}

TEST(RunCli, FailedCriteriaExit1WithACompleteResultsFolder) {
  // Three simulated seconds cannot reach the goal: a timeout, judged as failed.
  const fs::path out = OutDir("timeout");
  const CommandResult r = RunCommand(kExe, "run " + (kScenarios / "wall_lateral.yaml").string() +
                                               " --out " + out.string() + " --set time_limit_s=3");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  for (const char* f : {"summary.json", "trajectory.csv", "timing.csv", "paths.json", "world.xml",
                        "world.json", "scenario.effective.yaml"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  const auto summary = nlohmann::json::parse(Slurp(out / "summary.json"));
  EXPECT_EQ(summary["outcome"], "timeout");
  EXPECT_EQ(summary["verdict"], "fail");
  EXPECT_TRUE(summary["complete"].get<bool>());
  // The effective scenario reproduces the run: it carries the override.
  EXPECT_NE(Slurp(out / "scenario.effective.yaml").find("time_limit_s: 3"), std::string::npos);
}

// The physics blows up mid-flight (tests/data/scenarios/faults/diverging_world.xml): the run is
// reported as diverged, exits 1, and keeps its partial trajectory in a folder marked incomplete.
TEST(RunCli, ADivergingRunIsReportedWithItsPartialTrajectoryMarkedIncomplete) {
  const fs::path out = OutDir("diverged");
  const CommandResult r = RunCommand(
      kExe,
      "run " +
          (fs::path(DWA3D_SOURCE_DIR) / "tests/data/scenarios/faults/diverging.yaml").string() +
          " --out " + out.string());
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("FAIL (diverged)"), std::string::npos) << r.out;
  const auto summary = nlohmann::json::parse(Slurp(out / "summary.json"));
  EXPECT_EQ(summary["outcome"], "diverged");
  EXPECT_NE(summary["reason"].get<std::string>().find("mjWARN_BADQACC"), std::string::npos);
  EXPECT_FALSE(summary["complete"].get<bool>());
  const double t_end = summary["sim_time_s"].get<double>();
  EXPECT_GT(t_end, 1.5);  // mid-flight, after the initial hover
  EXPECT_LT(t_end, 20.0);
  // The trajectory up to the divergence: one row per 0.1 s cycle.
  const std::string csv = Slurp(out / "trajectory.csv");
  const auto rows = std::count(csv.begin(), csv.end(), '\n') - 1;
  EXPECT_NEAR(static_cast<double>(rows), t_end / 0.1, 2.0);
}

TEST(RunCli, SameScenarioAndSeedGiveByteIdenticalTrajectoriesInTwoProcesses) {
  // 8 s: the seeds' noise first changes a command at t = 6.6 s (with a ray per return).
  const std::string args = "run " + (kScenarios / "wall_lateral.yaml").string() +
                           " --set time_limit_s=8 --set sensors.lidar.faults.range_noise=true";
  const fs::path a = OutDir("det_a"), b = OutDir("det_b"), c = OutDir("det_c");
  ASSERT_EQ(RunCommand(kExe, args + " --out " + a.string()).exit_code, 1);
  ASSERT_EQ(RunCommand(kExe, args + " --out " + b.string()).exit_code, 1);
  ASSERT_EQ(RunCommand(kExe, args + " --seed 9 --out " + c.string()).exit_code, 1);
  const std::string ta = Slurp(a / "trajectory.csv");
  EXPECT_GT(ta.size(), 1000u);
  EXPECT_TRUE(ta == Slurp(b / "trajectory.csv"));
  EXPECT_FALSE(ta == Slurp(c / "trajectory.csv")) << "another seed, other LiDAR noise";
}

}  // namespace

namespace {

TEST(SuiteCli, TableJunitAndExitCode) {
  const fs::path in = OutDir("suite_in"), out = OutDir("suite_out");
  fs::create_directories(in);
  fs::copy_file(kScenarios / "wall_lateral.yaml", in / "wall_lateral.yaml");
  fs::copy_file(kBad / "negative_radius.yaml", in / "negative_radius.yaml");
  const CommandResult r =
      RunCommand(kExe, "suite " + in.string() + " --out " + out.string() + " --set time_limit_s=2");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("2 scenarios: 0 passed, 2 failed"), std::string::npos) << r.out;
  const std::string junit = Slurp(out / "junit.xml");
  EXPECT_NE(junit.find("tests=\"2\" failures=\"2\""), std::string::npos) << junit;
  EXPECT_NE(junit.find("name=\"wall_lateral\""), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "wall_lateral" / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "wall_lateral" / "run.log"));
  EXPECT_EQ(nlohmann::json::parse(Slurp(out / "suite.json")).size(), 2u);
  // The report at the end: the table, the run that flew linked to its page; the scenario that
  // could not start has no page. It changes no exit code.
  EXPECT_TRUE(fs::exists(out / "report" / "index.html")) << r.out << r.err;
  EXPECT_TRUE(fs::exists(out / "report" / "runs" / "wall_lateral" / "index.html"));
  EXPECT_FALSE(fs::exists(out / "report" / "runs" / "negative_radius"));
  EXPECT_NE(Slurp(out / "report" / "data.js").find("\"link\":\"runs/wall_lateral/index.html\""),
            std::string::npos);
  EXPECT_EQ(RunCommand(kExe, "suite /nonexistent --out " + out.string()).exit_code, 2);
}

TEST(SuiteCli, NoReportWritesNone) {
  const fs::path in = OutDir("suite_nr_in"), out = OutDir("suite_nr_out");
  fs::create_directories(in);
  fs::copy_file(kBad / "negative_radius.yaml", in / "negative_radius.yaml");
  const CommandResult r =
      RunCommand(kExe, "suite " + in.string() + " --out " + out.string() + " --no-report");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_TRUE(fs::exists(out / "suite.json"));
  EXPECT_FALSE(fs::exists(out / "report"));
}

}  // namespace
