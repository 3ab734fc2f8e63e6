// The sweep driver (batch/driver.h) alone, with a stand-in run program (a shell script) instead of
// dwa3d-sim: every run of the shard flown once and recorded, resume reruns only the unfinished,
// the folder's plan and shard are checked, one driver per folder, crashes and hangs recorded,
// --plan-only runs nothing. Nothing here flies; tests/batch/test_sweep_cli.cc flies the CLI.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "dwa3d/sim/batch/driver.h"
#include "dwa3d/test/run_command.h"

namespace dwa3d::sim::batch {
namespace {

namespace fs = std::filesystem;
const fs::path kBatchData = fs::path(DWA3D_SOURCE_DIR) / "tests" / "data" / "batch";

// `program run SCENARIO --out DIR`: appends DIR's name to calls.log, then does what the line
// "ID action" of behaviour.txt says (default pass): pass / fail (a summary.json with that
// verdict, exit 0 / 1), crash (SIGSEGV), hang (until killed).
constexpr const char* kRunProgram = R"(#!/bin/sh
here=$(dirname "$0")
id=$(basename "$4")
echo "$id" >> "$here/calls.log"
action=$(sed -n "s/^$id //p" "$here/behaviour.txt" 2>/dev/null)
case "$action" in
  fail) echo '{"verdict": "fail", "outcome": "timeout"}' > "$4/summary.json"; exit 1 ;;
  crash) kill -SEGV $$ ;;
  hang) exec sleep 600 ;;
  *) echo '{"verdict": "pass", "outcome": "success"}' > "$4/summary.json"; exit 0 ;;
esac
)";

using dwa3d::testing::Slurp;

std::vector<std::string> Lines(const fs::path& p) {
  std::vector<std::string> lines;
  std::ifstream in(p);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::string Refusal(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const DriverRefusal& e) {
    return e.what();
  }
  return "(no DriverRefusal)";
}

struct Recorder : DriverListener {
  int planned = 0;
  std::size_t to_run = 0, before_done = 0;
  std::vector<std::string> ended;
  void Planned(const Manifest&, const Accounting& before,
               const std::vector<const PlannedRun*>& runs) override {
    ++planned;
    to_run = runs.size();
    before_done = before.pass + before.fail + before.crash + before.timeout + before.error;
  }
  void Ended(const PlannedRun& run, const RunRecord& rec, const Accounting&) override {
    ended.push_back(run.id + " " + ToString(rec.status));
  }
};

class Driver : public ::testing::Test {
 protected:
  Driver()
      : dir_(fs::temp_directory_path() /
             ("dwa3d_driver_" + std::to_string(::getpid()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "bin");
    program_ = dir_ / "bin" / "run.sh";
    std::ofstream(program_) << kRunProgram;
    fs::permissions(program_, fs::perms::owner_all);
    sweep_ = ParseSweepFile("name: four\nscenarios: [tiny.yaml]\nseeds: {first: 1, count: 4}\n",
                            "sweep.yaml", kBatchData);
    manifest_ = BuildManifest(sweep_, "test");
    options_.out = dir_ / "out";
    options_.jobs = 2;
    options_.program = program_;
    options_.argv0 = program_.string();
  }
  ~Driver() override { fs::remove_all(dir_); }

  void Behave(const std::string& lines) { std::ofstream(dir_ / "bin" / "behaviour.txt") << lines; }
  std::vector<std::string> Calls() const { return Lines(dir_ / "bin" / "calls.log"); }
  const std::string& Id(std::size_t i) const { return manifest_.runs.at(i).id; }

  fs::path dir_, program_;
  SweepFile sweep_;
  Manifest manifest_;
  DriverOptions options_;
};

TEST_F(Driver, FliesEveryRunOnceAndRecordsEach) {
  Behave(Id(1) + " fail\n");
  Recorder rec;
  const DriverResult r = RunSweep(sweep_, manifest_, options_, &rec);
  EXPECT_EQ(r.ran, 4u);
  EXPECT_EQ(r.accounting.planned, 4u);
  EXPECT_EQ(r.accounting.pass, 3u);
  EXPECT_EQ(r.accounting.fail, 1u);
  EXPECT_TRUE(r.accounting.Balanced());
  EXPECT_EQ(Calls().size(), 4u);
  EXPECT_EQ(rec.planned, 1);
  EXPECT_EQ(rec.to_run, 4u);
  EXPECT_EQ(rec.ended.size(), 4u);
  for (const PlannedRun& run : manifest_.runs) {
    const fs::path folder = options_.out / RunFolder(run);
    EXPECT_TRUE(ReadRecord(folder / "result.json", run).has_value()) << run.id;
    // The scenario it flew: the manifest's, with its seed applied.
    EXPECT_NE(Slurp(folder / "scenario.yaml").find("seed: " + std::to_string(run.seed)),
              std::string::npos);
  }
  for (const char* f : {"manifest.json", "results.csv", "points.csv", "sweep.json"}) {
    EXPECT_TRUE(fs::exists(options_.out / f)) << f;
  }
}

TEST_F(Driver, ResumeRerunsOnlyTheUnfinishedRuns) {
  RunSweep(sweep_, manifest_, options_);
  // A driver killed mid-run leaves that run without result.json (and maybe half its files).
  fs::remove(options_.out / RunFolder(manifest_.runs[2]) / "result.json");
  EXPECT_NE(Refusal([&] { RunSweep(sweep_, manifest_, options_); }).find("already holds a sweep"),
            std::string::npos);
  options_.resume = true;
  Recorder rec;
  const DriverResult r = RunSweep(sweep_, manifest_, options_, &rec);
  EXPECT_EQ(r.ran, 1u);
  EXPECT_EQ(rec.before_done, 3u);
  EXPECT_EQ(r.accounting.pass, 4u);
  const std::vector<std::string> calls = Calls();
  ASSERT_EQ(calls.size(), 5u);
  EXPECT_EQ(calls.back(), Id(2));
  EXPECT_EQ(RunSweep(sweep_, manifest_, options_).ran, 0u);  // nothing left: nothing repeated
}

TEST_F(Driver, ResumeRefusesAnotherPlanOrAnotherShard) {
  RunSweep(sweep_, manifest_, options_);
  options_.resume = true;
  const SweepFile other =
      ParseSweepFile("name: four\nscenarios: [tiny.yaml]\nseeds: {first: 2, count: 4}\n",
                     "sweep.yaml", kBatchData);
  EXPECT_NE(Refusal([&] {
              RunSweep(other, BuildManifest(other, "test"), options_);
            }).find("cannot resume"),
            std::string::npos);
  options_.shard = {1, 2};
  EXPECT_NE(
      Refusal([&] { RunSweep(sweep_, manifest_, options_); }).find("it is shard 1/1, not 1/2"),
      std::string::npos);
  EXPECT_EQ(Calls().size(), 4u);
}

TEST_F(Driver, AShardFliesItsRunsOnly) {
  options_.shard = {2, 2};
  const DriverResult r = RunSweep(sweep_, manifest_, options_);
  EXPECT_EQ(r.accounting.planned, 2u);
  std::vector<std::string> calls = Calls();
  std::sort(calls.begin(), calls.end());  // two at a time: either may start writing first
  EXPECT_EQ(calls, (std::vector<std::string>{Id(1), Id(3)}));
}

TEST_F(Driver, OneDriverPerFolder) {
  fs::create_directories(options_.out);
  const int fd = ::open((options_.out / ".sweep.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  EXPECT_NE(Refusal([&] {
              RunSweep(sweep_, manifest_, options_);
            }).find("another sweep driver is using this folder"),
            std::string::npos);
  ::close(fd);
  EXPECT_TRUE(Calls().empty());
  EXPECT_FALSE(fs::exists(options_.out / "manifest.json"));
}

TEST_F(Driver, CrashesAndHangsAreRecordedWhileTheOthersFinish) {
  Behave(Id(0) + " crash\n" + Id(3) + " hang\n");
  manifest_.timeout_s = 1.0;  // the watchdog
  Recorder rec;
  const DriverResult r = RunSweep(sweep_, manifest_, options_, &rec);
  EXPECT_EQ(r.accounting.crash, 1u);
  EXPECT_EQ(r.accounting.timeout, 1u);
  EXPECT_EQ(r.accounting.pass, 2u);
  EXPECT_TRUE(r.accounting.Balanced());
  const auto crashed =
      ReadRecord(options_.out / RunFolder(manifest_.runs[0]) / "result.json", manifest_.runs[0]);
  ASSERT_TRUE(crashed.has_value());
  EXPECT_EQ(crashed->status, RunStatus::kCrash);
  EXPECT_EQ(crashed->signal, SIGSEGV);
}

TEST_F(Driver, PlanOnlyWritesTheManifestAndRunsNothing) {
  options_.plan_only = true;
  Recorder rec;
  const DriverResult r = RunSweep(sweep_, manifest_, options_, &rec);
  EXPECT_EQ(r.ran, 0u);
  EXPECT_EQ(rec.to_run, 4u);
  EXPECT_TRUE(fs::exists(options_.out / "manifest.json"));
  EXPECT_TRUE(Calls().empty());
}

TEST_F(Driver, BadOptionsAreRefusedBeforeAnythingIsWritten) {
  options_.jobs = 0;
  EXPECT_NE(
      Refusal([&] { RunSweep(sweep_, manifest_, options_); }).find("jobs: must be at least 1"),
      std::string::npos);
  options_.jobs = 1;
  options_.program = dir_ / "bin" / "behaviour.txt";  // not executable
  Behave("");
  EXPECT_NE(Refusal([&] { RunSweep(sweep_, manifest_, options_); }).find("not an executable file"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(options_.out));
}

}  // namespace
}  // namespace dwa3d::sim::batch
