// dwa3d-sim sweep and merge as a user runs them, on tests/data/batch/tiny.yaml (a few seconds a
// run): a crash and a hang (the test-only fault_runner.cc through --run-program) recorded as such
// while the others complete, no fault hooks in the product, SIGKILL of the driver then --resume,
// shards through GNU parallel merged into the unsharded result, bad sweep files, and
// tools/sweep_report.py on a sweep made here.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "dwa3d/test/csv.h"
#include "dwa3d/test/run_command.h"

namespace {

namespace fs = std::filesystem;
using dwa3d::testing::ColumnById;
using dwa3d::testing::CommandResult;
using dwa3d::testing::DeterministicColumns;
using dwa3d::testing::FreshTempDir;
using dwa3d::testing::RunCommand;
using dwa3d::testing::Slurp;

const fs::path kExe = fs::path(DWA3D_BIN_DIR) / "dwa3d-sim";
// Test only (tests/batch/fault_runner.cc): crashes or hangs the runs named in DWA3D_FAULT_RUNNER.
const fs::path kFaultRunner = fs::path(DWA3D_BIN_DIR) / "dwa3d_fault_runner";
const fs::path kData = fs::path(DWA3D_SOURCE_DIR) / "tests" / "data" / "batch";

// A sweep of tiny.yaml: time limits x seeds (3 s: a failure, 10 s: a pass).
fs::path WriteSweep(const fs::path& dir, const std::string& grid, const std::string& seeds,
                    double timeout_s) {
  const fs::path file = dir / "sweep.yaml";
  std::ofstream(file) << "name: cli\nscenarios: [" << (kData / "tiny.yaml").string() << "]\ngrid:\n"
                      << grid << "seeds: " << seeds << "\ntimeout_s: " << timeout_s << "\n";
  return file;
}

std::string Sweep(const fs::path& file, const fs::path& out, const std::string& extra = "") {
  return "sweep " + file.string() + " --out " + out.string() + " " + extra;
}

nlohmann::json Json(const fs::path& p) { return nlohmann::json::parse(Slurp(p)); }

// Processes whose command line mentions `text` (orphans of a killed driver would).
int ProcessesMentioning(const std::string& text) {
  int n = 0;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    if (std::stoi(name) == ::getpid()) continue;
    std::string cmd = Slurp(e.path() / "cmdline");
    std::replace(cmd.begin(), cmd.end(), '\0', ' ');
    std::string stat = Slurp(e.path() / "stat");
    if (stat.find(") Z") != std::string::npos) continue;  // a zombie holds no files
    if (cmd.find(text) != std::string::npos) ++n;
  }
  return n;
}

TEST(SweepCli, CrashAndHangAreRecordedWhileTheOthersComplete) {
  const fs::path dir = FreshTempDir("sweep_cli_faults");
  const fs::path file = WriteSweep(dir, "  - time_limit_s: [3, 10]\n", "[1, 2]", 20);
  ::setenv("DWA3D_FAULT_RUNNER", "0001-tiny-s2=crash,0002-tiny-s1=hang", 1);
  const CommandResult r =
      RunCommand(kExe, Sweep(file, dir / "out", "-j 2 --run-program " + kFaultRunner.string()));
  ::unsetenv("DWA3D_FAULT_RUNNER");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;  // complete, with abnormal runs
  const auto status = ColumnById(dir / "out" / "results.csv", "status");
  EXPECT_EQ(status, (std::map<std::string, std::string>{{"0000-tiny-s1", "fail"},
                                                        {"0001-tiny-s2", "crash"},
                                                        {"0002-tiny-s1", "timeout"},
                                                        {"0003-tiny-s2", "pass"}}))
      << r.out;
  const auto crash = Json(dir / "out" / "runs" / "0001-tiny-s2" / "result.json");
  EXPECT_EQ(crash["signal_name"], "SIGSEGV");
  EXPECT_NE(crash["stderr_tail"].get<std::string>().find("crashing on purpose"), std::string::npos);
  const auto hang = Json(dir / "out" / "runs" / "0002-tiny-s1" / "result.json");
  EXPECT_EQ(hang["signal_name"], "SIGKILL");
  EXPECT_NE(hang["stderr_tail"].get<std::string>().find("hanging on purpose"), std::string::npos);
  const auto summary = Json(dir / "out" / "sweep.json");
  EXPECT_TRUE(summary["balanced"].get<bool>());
  EXPECT_EQ(summary["planned"], 4);
  EXPECT_EQ(summary["crash"], 1);
  EXPECT_EQ(summary["timeout"], 1);
  EXPECT_NE(r.out.find("4 planned = 1 pass + 1 fail + 1 crash + 1 timeout + 0 error"),
            std::string::npos)
      << r.out;
  fs::remove_all(dir);
}

// The product has no fault hooks: no test-fault subcommand, and DWA3D_FAULT_RUNNER alone (or the
// old DWA3D_TEST_FAULTS) changes nothing; a --run-program that cannot run is bad input.
TEST(SweepCli, FaultsNeedTheTestRunnerAndABadRunProgramIsRefused) {
  const fs::path dir = FreshTempDir("sweep_cli_no_hooks");
  EXPECT_EQ(RunCommand(kExe, "test-fault crash").exit_code, 2);
  const fs::path file = WriteSweep(dir, "  - time_limit_s: [3]\n", "[1]", 60);
  ::setenv("DWA3D_FAULT_RUNNER", "0000-tiny-s1=crash", 1);
  ::setenv("DWA3D_TEST_FAULTS", "0000-tiny-s1=crash", 1);
  const CommandResult r = RunCommand(kExe, Sweep(file, dir / "out"));
  ::unsetenv("DWA3D_FAULT_RUNNER");
  ::unsetenv("DWA3D_TEST_FAULTS");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(ColumnById(dir / "out" / "results.csv", "status"),
            (std::map<std::string, std::string>{{"0000-tiny-s1", "fail"}}));
  for (const fs::path& bad : {dir / "none", dir / "sweep.yaml"}) {  // missing, not executable
    const CommandResult refused =
        RunCommand(kExe, Sweep(file, dir / "refused", "--run-program " + bad.string()));
    EXPECT_EQ(refused.exit_code, 2) << bad;
    EXPECT_NE(refused.err.find("--run-program " + bad.string() + ": not an executable file"),
              std::string::npos)
        << refused.err;
    EXPECT_FALSE(fs::exists(dir / "refused")) << bad;
  }
  fs::remove_all(dir);
}

TEST(SweepCli, SigkillOfTheDriverThenResumeLosesNothingAndRepeatsNothing) {
  const fs::path dir = FreshTempDir("sweep_cli_sigkill");
  const fs::path file = WriteSweep(dir, "  - time_limit_s: [3]\n", "[1, 2, 3, 4, 5, 6]", 120);
  const fs::path out = dir / "out";
  const pid_t driver = ::fork();
  ASSERT_GE(driver, 0);
  if (driver == 0) {
    const std::string log = (dir / "driver.log").string();
    if (!std::freopen(log.c_str(), "w", stdout)) std::_Exit(127);
    ::execl(kExe.c_str(), "dwa3d-sim", "sweep", file.c_str(), "--out", out.c_str(), "-j", "2",
            static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  // Kill it once some runs have finished, with others in flight.
  auto finished = [&out] {
    int n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out / "runs", ec)) {
      n += fs::exists(e.path() / "result.json") ? 1 : 0;
    }
    return n;
  };
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (finished() < 2 && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(::kill(driver, SIGKILL), 0);
  int wait_status = 0;
  ::waitpid(driver, &wait_status, 0);
  ASSERT_TRUE(WIFSIGNALED(wait_status));
  // Its children die with it (parent-death signal): nothing goes on writing into the folder.
  for (int i = 0; i < 500 && ProcessesMentioning(out.string()) > 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(ProcessesMentioning(out.string()), 0);
  std::map<std::string, std::string> before;
  for (const auto& e : fs::directory_iterator(out / "runs")) {
    if (fs::exists(e.path() / "result.json")) {
      before[e.path().filename().string()] = Slurp(e.path() / "result.json");
    }
  }
  ASSERT_GE(before.size(), 2u);
  ASSERT_LT(before.size(), 6u) << "the driver finished before it was killed";

  // Without --resume the folder is refused.
  const CommandResult again = RunCommand(kExe, Sweep(file, out, "-j 2"));
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("--resume"), std::string::npos) << again.err;

  const CommandResult resumed = RunCommand(kExe, Sweep(file, out, "-j 2 --resume"));
  EXPECT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  EXPECT_NE(resumed.out.find(std::to_string(before.size()) + " finished before, " +
                             std::to_string(6 - before.size()) + " to run"),
            std::string::npos)
      << resumed.out;
  // The runs finished before were not run again: their records are untouched.
  for (const auto& [id, text] : before) {
    EXPECT_EQ(Slurp(out / "runs" / id / "result.json"), text) << id;
  }
  const auto status = ColumnById(out / "results.csv", "status");
  EXPECT_EQ(status.size(), 6u);
  for (const auto& [id, s] : status) EXPECT_EQ(s, "fail") << id;
  const auto summary = Json(out / "sweep.json");
  EXPECT_TRUE(summary["balanced"].get<bool>());
  EXPECT_EQ(summary["fail"], 6);

  // A second resume has nothing to do.
  const CommandResult idle = RunCommand(kExe, Sweep(file, out, "--resume"));
  EXPECT_EQ(idle.exit_code, 0);
  EXPECT_NE(idle.out.find("6 finished before, 0 to run"), std::string::npos) << idle.out;
  // Its progress line counts the six, at no rate.
  EXPECT_NE(idle.out.find("progress: 6/6  pass 0  fail 6  crash 0  timeout 0  error 0  "
                          "0.0 runs/min  ETA 0m00s"),
            std::string::npos)
      << idle.out;
  fs::remove_all(dir);
}

TEST(SweepCli, ShardsThroughGnuParallelMergeIntoTheUnshardedResult) {
  if (std::system("command -v parallel >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "GNU parallel is not installed (tools/setup.sh installs it)";
  }
  const fs::path dir = FreshTempDir("sweep_cli_shards");
  const fs::path file = WriteSweep(
      dir, "  - {dwa.k_psi: [0.2, 0.7], dwa.k_z: [0.8, 0.3]}\n  - time_limit_s: [3, 10]\n", "[1]",
      120);
  const CommandResult whole = RunCommand(kExe, Sweep(file, dir / "whole", "-j 2"));
  ASSERT_EQ(whole.exit_code, 0) << whole.out << whole.err;
  const std::string parallel = "parallel --will-cite -j 2 " + kExe.string() + " sweep " +
                               file.string() + " --out " + (dir / "shard").string() +
                               "{} --shard {}/2 ::: 1 2";
  ASSERT_EQ(RunCommand("", parallel).exit_code, 0);
  const fs::path s1 = dir / "shard1", s2 = dir / "shard2";
  EXPECT_EQ(ColumnById(s1 / "results.csv", "id").size(), 2u);

  const CommandResult merged = RunCommand(
      kExe, "merge " + s1.string() + " " + s2.string() + " --out " + (dir / "merged").string());
  ASSERT_EQ(merged.exit_code, 0) << merged.out << merged.err;
  EXPECT_EQ(DeterministicColumns(dir / "merged" / "results.csv"),
            DeterministicColumns(dir / "whole" / "results.csv"));
  EXPECT_EQ(DeterministicColumns(dir / "merged" / "points.csv"),
            DeterministicColumns(dir / "whole" / "points.csv"));
  EXPECT_EQ(Json(dir / "merged" / "manifest.json")["runs"],
            Json(dir / "whole" / "manifest.json")["runs"]);
  for (const auto& [id, status] : ColumnById(dir / "whole" / "results.csv", "status")) {
    EXPECT_EQ(Slurp(dir / "merged" / "runs" / id / "trajectory.csv"),
              Slurp(dir / "whole" / "runs" / id / "trajectory.csv"))
        << id;
  }

  // A shard missing, a shard twice, an occupied --out: refused, nothing written.
  const CommandResult missing =
      RunCommand(kExe, "merge " + s1.string() + " --out " + (dir / "m2").string());
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_NE(missing.err.find("2 of 4 runs have no finished result"), std::string::npos)
      << missing.err;
  EXPECT_FALSE(fs::exists(dir / "m2" / "manifest.json"));
  const CommandResult twice = RunCommand(kExe, "merge " + s1.string() + " " + s2.string() + " " +
                                                   s1.string() + " --out " + (dir / "m3").string());
  EXPECT_EQ(twice.exit_code, 3);
  EXPECT_NE(twice.err.find("2 of 4 runs have a result in more than one folder"), std::string::npos)
      << twice.err;
  const CommandResult occupied = RunCommand(
      kExe, "merge " + s1.string() + " " + s2.string() + " --out " + (dir / "merged").string());
  EXPECT_EQ(occupied.exit_code, 2);
  const CommandResult other =
      RunCommand(kExe, "merge " + s1.string() + " " + (dir / "no_such").string() + " --out " +
                           (dir / "m4").string());
  EXPECT_EQ(other.exit_code, 2);
  fs::remove_all(dir);
}

TEST(SweepCli, MalformedSweepFilesExit2WithFileLineAndKeyAndWriteNothing) {
  int files = 0;
  for (const auto& e : fs::directory_iterator(kData / "bad")) {
    if (e.path().extension() != ".yaml") continue;
    ++files;
    // First line: "# expect: LINE: KEY...".
    std::string first;
    std::getline(std::ifstream(e.path()) >> std::ws, first);
    ASSERT_EQ(first.rfind("# expect: ", 0), 0u) << e.path();
    const std::string expected = e.path().string() + ":" + first.substr(10);
    const fs::path out = FreshTempDir("sweep_cli_bad_" + e.path().stem().string());
    const CommandResult r = RunCommand(kExe, Sweep(e.path(), out / "out"));
    EXPECT_EQ(r.exit_code, 2) << e.path() << ": " << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err << "wanted: " << expected;
    EXPECT_FALSE(fs::exists(out / "out")) << e.path();
    fs::remove_all(out);
  }
  EXPECT_GE(files, 6);
  const fs::path dir = FreshTempDir("sweep_cli_bad_args");
  const fs::path file = WriteSweep(dir, "  - time_limit_s: [3]\n", "[1]", 60);
  EXPECT_EQ(RunCommand(kExe, Sweep(file, dir / "o", "--shard 3/2")).exit_code, 2);
  EXPECT_EQ(RunCommand(kExe, Sweep(file, dir / "o", "-j 0")).exit_code, 2);
  EXPECT_EQ(RunCommand(kExe, Sweep(dir / "none.yaml", dir / "o")).exit_code, 2);
  fs::remove_all(dir);
}

// The first of these that imports matplotlib (Debian's python3-matplotlib), or "".
std::string PythonWithMatplotlib() {
  for (const char* py : {"/usr/bin/python3", "python3"}) {
    const std::string cmd = std::string(py) + " -c 'import matplotlib' >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return py;
  }
  return "";
}

TEST(SweepCli, ReportToolDrawsHeatmapsAndRanksTheWorstRuns) {
  const std::string python = PythonWithMatplotlib();
  if (python.empty()) GTEST_SKIP() << "python3-matplotlib is not installed (tools/setup.sh)";
  const fs::path dir = FreshTempDir("sweep_cli_report");
  const fs::path file = WriteSweep(
      dir, "  - {dwa.k_psi: [0.2, 0.7], dwa.k_z: [0.8, 0.3]}\n  - time_limit_s: [3, 10]\n", "[1]",
      120);
  ASSERT_EQ(RunCommand(kExe, Sweep(file, dir / "out", "-j 2")).exit_code, 0);
  const fs::path tool = fs::path(DWA3D_SOURCE_DIR) / "tools" / "sweep_report.py";
  const CommandResult r = RunCommand(
      python, tool.string() + " " + (dir / "out").string() + " --x dwa.k_psi --y time_limit_s");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const fs::path report = dir / "out" / "report";
  for (const char* png :
       {"success_rate.png", "time_to_goal_s.png", "min_clearance_m.png", "avoidance.post.png"}) {
    EXPECT_GT(fs::exists(report / png) ? fs::file_size(report / png) : 0, 1000u) << png;
  }
  const std::string worst = Slurp(report / "worst_runs.md");
  // The two failures first, each linked to its folder (relative to the report).
  const auto a = worst.find("](../runs/0000-tiny-s1/)");
  const auto b = worst.find("](../runs/0002-tiny-s1/)");
  const auto pass = worst.find("](../runs/0001-tiny-s1/)");
  EXPECT_NE(a, std::string::npos) << worst;
  EXPECT_NE(b, std::string::npos) << worst;
  EXPECT_TRUE(pass == std::string::npos || (pass > a && pass > b)) << worst;
  EXPECT_TRUE(fs::is_directory(report / "../runs/0000-tiny-s1"));
  // Bad arguments: a key that was not swept.
  EXPECT_EQ(RunCommand(python, tool.string() + " " + (dir / "out").string() +
                                   " --x dwa.nope --y time_limit_s")
                .exit_code,
            2);
  fs::remove_all(dir);
}

}  // namespace
