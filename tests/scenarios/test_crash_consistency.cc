// Crash consistency (docs/hardening.md, "Crash consistency"): `dwa3d-sim run` and `dwa3d-sim
// sweep` killed with SIGKILL at 20 moments drawn from a fixed seed, spread over a whole
// uninterrupted run's wall time (measured first, so the moments scale with the machine and the
// build, sanitized or not).
//   run:   the results folder never holds a partial or stale summary.json: after each kill it has
//          none, or the killed run's own complete one, or the previous run's with every other
//          file of that run untouched (the kill came before the run changed anything).
//   sweep: killed and resumed 20 times, it ends with the same results.csv and points.csv
//          (wall-clock columns aside) as an uninterrupted sweep.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "dwa3d/test/csv.h"
#include "dwa3d/test/run_command.h"

namespace {

namespace fs = std::filesystem;
using dwa3d::testing::CommandResult;
using dwa3d::testing::DeterministicColumns;
using dwa3d::testing::FreshTempPath;
using dwa3d::testing::RunCommand;
using dwa3d::testing::Slurp;
using Clock = std::chrono::steady_clock;

const fs::path kSimExe = fs::path(DWA3D_BIN_DIR) / "dwa3d-sim";
const fs::path kSource = DWA3D_SOURCE_DIR;
constexpr int kKills = 20;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Starts dwa3d-sim with `args` (stdin /dev/null, stdout and stderr to `log`).
pid_t Start(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> argv_s = {"dwa3d-sim"};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int in = ::open("/dev/null", O_RDONLY);
    const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0 || ::dup2(in, 0) < 0 || ::dup2(out, 1) < 0 || ::dup2(out, 2) < 0) {
      std::_Exit(127);
    }
    ::execv(kSimExe.c_str(), argv.data());
    std::_Exit(127);
  }
  return pid;
}

// Runs to the end; returns the exit code (-1: a signal).
int RunToEnd(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = Start(args, log);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

constexpr int kKilled = -9;

// Starts, SIGKILLs after `delay_s` (unless it ended before) and reaps: kKilled, or the exit code.
int KillAfter(const std::vector<std::string>& args, const fs::path& log, double delay_s) {
  const pid_t pid = Start(args, log);
  const auto t0 = Clock::now();
  int status = 0;
  pid_t reaped = 0;
  while ((reaped = ::waitpid(pid, &status, WNOHANG)) == 0 && Seconds(t0) < delay_s) {
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  if (reaped == 0) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
  }
  if (WIFSIGNALED(status)) return WTERMSIG(status) == SIGKILL ? kKilled : -WTERMSIG(status);
  return WEXITSTATUS(status);
}

// Kill moments from std::mt19937's portable sequence, over [0, 1.1 span_s] (past the end too: a
// process that ends first is not killed and does not count): uniform for even draws, log-uniform
// from 1 ms for odd ones, so that the short phases (the start, the results written at the end, a
// resumed sweep with little left) are hit too.
class KillMoments {
 public:
  explicit KillMoments(double span_s) : span_s_(span_s) {}
  double Next() {
    const double u = (rng_() % 10000) / 10000.0;
    const double hi = 1.1 * span_s_, lo = std::min(1e-3, hi);
    return draws_++ % 2 == 0 ? u * hi : lo * std::pow(hi / lo, u);
  }
  // What is left to do takes `span_s` now (a resumed sweep that ended by itself).
  void Rescale(double span_s) { span_s_ = span_s; }

 private:
  std::mt19937 rng_{16};
  double span_s_;
  int draws_ = 0;
};
constexpr int kMaxAttempts = 80;  // draws past the end do not count as kills

// Every regular file under `dir`: relative path -> inode, modification time and contents (a file
// rewritten with the same contents is a new inode: the atomic writer renames a new file in).
std::map<std::string, std::string> Files(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    struct stat st {};
    if (::stat(e.path().c_str(), &st) != 0) continue;
    out[fs::relative(e.path(), dir).string()] =
        std::to_string(st.st_ino) + " " + std::to_string(st.st_mtim.tv_sec) + "." +
        std::to_string(st.st_mtim.tv_nsec) + "\n" + Slurp(e.path());
  }
  return out;
}

TEST(CrashConsistency, RunKilledAtRandomMomentsNeverLeavesAPartialOrStaleSummary) {
  const fs::path work = FreshTempPath("crash_run");
  fs::create_directories(work);
  const std::string scenario = (kSource / "scenarios" / "wall_lateral.yaml").string();
  auto args = [&](const fs::path& out, int seed) {
    return std::vector<std::string>{"run",   scenario,         "--out",  out.string(),
                                    "--set", "time_limit_s=4", "--seed", std::to_string(seed)};
  };
  // The previous results every killed run finds in its folder.
  const fs::path previous = work / "previous";
  const auto t0 = Clock::now();
  const int code = RunToEnd(args(previous, 1000), work / "previous.log");
  const double span_s = Seconds(t0);
  ASSERT_TRUE(code == 0 || code == 1) << Slurp(work / "previous.log");
  ASSERT_TRUE(fs::exists(previous / "summary.json"));

  int none = 0, own = 0, untouched = 0, kills = 0, attempts = 0;
  KillMoments moments(span_s);
  for (; kills < kKills && attempts < kMaxAttempts; ++attempts) {
    const double at_s = moments.Next();
    SCOPED_TRACE("attempt " + std::to_string(attempts) + ", kill at " + std::to_string(at_s) +
                 " s of " + std::to_string(span_s) + " s");
    const fs::path out = work / "out";
    fs::remove_all(out);
    fs::copy(previous, out, fs::copy_options::recursive);
    const std::map<std::string, std::string> before = Files(out);
    const int seed = attempts + 1;
    const int end = KillAfter(args(out, seed), work / "kill.log", at_s);
    ASSERT_TRUE(end == kKilled || end == 0 || end == 1) << end << ": " << Slurp(work / "kill.log");
    kills += end == kKilled ? 1 : 0;
    if (!fs::exists(out / "summary.json")) {
      ++none;
      continue;
    }
    const nlohmann::json summary =
        nlohmann::json::parse(Slurp(out / "summary.json"), nullptr, /*allow_exceptions=*/false);
    ASSERT_FALSE(summary.is_discarded()) << "a partial summary.json:\n"
                                         << Slurp(out / "summary.json");
    ASSERT_TRUE(summary.contains("seed") && summary.contains("verdict")) << summary.dump();
    if (summary["seed"] == seed) {
      ++own;
      for (const char* f : {"trajectory.csv", "timing.csv", "paths.json", "world.xml"}) {
        EXPECT_TRUE(fs::exists(out / f)) << f;
      }
    } else {
      ASSERT_EQ(summary["seed"], 1000) << summary.dump();
      ++untouched;
      const std::map<std::string, std::string> after = Files(out);
      std::string changed;
      for (const auto& [name, file] : after) {
        if (!before.count(name) || before.at(name) != file) changed += " " + name;
      }
      for (const auto& [name, file] : before) {
        if (!after.count(name)) changed += " " + name + " (removed)";
      }
      EXPECT_EQ(changed, "") << "the previous run's summary.json beside files this run changed: "
                                "it looks valid but is stale";
    }
  }
  std::printf(
      "%d attempts, %d killed: %d left no summary, %d a complete one of their own, %d "
      "the previous run untouched (run: %.2f s)\n",
      attempts, kills, none, own, untouched, span_s);
  EXPECT_EQ(kills, kKills);
  fs::remove_all(work);
}

TEST(CrashConsistency, SweepKilledAndResumedAtRandomMomentsEndsWithTheUninterruptedResults) {
  const fs::path work = FreshTempPath("crash_sweep");
  fs::create_directories(work);
  // 4 runs of a short hop (two time limits: a failure and a pass), two at a time.
  const fs::path file = work / "sweep.yaml";
  std::ofstream(file) << "name: crash\nscenarios: ["
                      << (kSource / "tests" / "data" / "batch" / "tiny.yaml").string()
                      << "]\ngrid:\n  - time_limit_s: [3, 10]\nseeds: [1, 2]\ntimeout_s: 300\n";
  auto args = [&](const fs::path& out) {
    return std::vector<std::string>{"sweep", file.string(), "--out",   out.string(),
                                    "-j",    "2",           "--resume"};
  };
  const fs::path whole = work / "whole";
  const auto t0 = Clock::now();
  ASSERT_EQ(RunToEnd(args(whole), work / "whole.log"), 0) << Slurp(work / "whole.log");
  const double span_s = Seconds(t0);

  const fs::path out = work / "killed";
  int kills = 0, attempts = 0;
  KillMoments moments(span_s);
  for (; kills < kKills && attempts < kMaxAttempts; ++attempts) {
    const auto start = Clock::now();
    const int end = KillAfter(args(out), work / "kill.log", moments.Next());
    kills += end == kKilled ? 1 : 0;
    if (end != kKilled) moments.Rescale(Seconds(start));
    // Whatever the last kill left, the folder resumes (a driver refusing it would exit 2).
    ASSERT_TRUE(end == kKilled || end == 0) << "attempt " << attempts << ": " << end << "\n"
                                            << Slurp(work / "kill.log");
  }
  const CommandResult last =
      RunCommand(kSimExe, "sweep " + file.string() + " --out " + out.string() + " -j 2 --resume");
  ASSERT_EQ(last.exit_code, 0) << last.out << last.err;
  std::printf("%d attempts, %d drivers killed (sweep: %.2f s)\n", attempts, kills, span_s);
  EXPECT_EQ(kills, kKills);
  for (const char* table : {"results.csv", "points.csv"}) {
    EXPECT_EQ(DeterministicColumns(out / table), DeterministicColumns(whole / table)) << table;
  }
  const nlohmann::json a = nlohmann::json::parse(Slurp(out / "sweep.json"));
  EXPECT_TRUE(a["balanced"].get<bool>());
  EXPECT_EQ(a["planned"], 4);
  // No run folder holds more than one run's files: each trajectory is the uninterrupted one.
  for (const auto& e : fs::directory_iterator(whole / "runs")) {
    const fs::path mine = out / "runs" / e.path().filename();
    EXPECT_EQ(Slurp(mine / "trajectory.csv"), Slurp(e.path() / "trajectory.csv")) << mine;
    EXPECT_EQ(nlohmann::json::parse(Slurp(mine / "result.json"))["status"],
              nlohmann::json::parse(Slurp(e.path() / "result.json"))["status"])
        << mine;
  }
  fs::remove_all(work);
}

}  // namespace
