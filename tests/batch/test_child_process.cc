// batch::Child with small shell commands: exit codes, a signal, the watchdog, stdin from
// /dev/null, stdout and stderr to files with the tail kept, a program that cannot start.
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "dwa3d/sim/batch/child_process.h"
#include "dwa3d/test/run_command.h"

namespace dwa3d::sim::batch {
namespace {

namespace fs = std::filesystem;

using dwa3d::testing::FreshTempDir;

using dwa3d::testing::Slurp;

ChildSpec Shell(const std::string& script, const fs::path& dir) {
  ChildSpec s;
  s.program = "/bin/sh";
  s.args = {"sh", "-c", script};
  s.stdout_file = dir / "out.log";
  s.stderr_file = dir / "err.log";
  return s;
}

TEST(BatchChild, ExitCodeStdoutAndStderrTail) {
  const fs::path dir = FreshTempDir("child_exit");
  const ChildOutcome r =
      RunChild(Shell("echo hello; for i in 1 2 3 4 5; do echo line$i >&2; done; exit 7", dir));
  EXPECT_EQ(r.end, ChildEnd::kExited);
  EXPECT_EQ(r.exit_code, 7);
  EXPECT_EQ(Slurp(dir / "out.log"), "hello\n");
  EXPECT_EQ(r.stderr_tail, "line1\nline2\nline3\nline4\nline5\n");
  EXPECT_EQ(TailOfFile(dir / "err.log", 2), "line4\nline5\n");
  EXPECT_EQ(TailOfFile(dir / "err.log", 20, 12), "line4\nline5\n") << "whole lines only";
  EXPECT_EQ(TailOfFile(dir / "none.log"), "");
  fs::remove_all(dir);
}

TEST(BatchChild, StdinIsEmpty) {
  const fs::path dir = FreshTempDir("child_stdin");
  // `cat` would wait forever on a terminal or an inherited pipe.
  ChildSpec spec = Shell("cat; echo done", dir);
  spec.timeout_s = 20;
  const ChildOutcome r = RunChild(spec);
  EXPECT_EQ(r.end, ChildEnd::kExited);
  EXPECT_EQ(Slurp(dir / "out.log"), "done\n");
  fs::remove_all(dir);
}

TEST(BatchChild, SignalIsACrash) {
  const fs::path dir = FreshTempDir("child_signal");
  const ChildOutcome r = RunChild(Shell("echo dying >&2; kill -SEGV $$", dir));
  EXPECT_EQ(r.end, ChildEnd::kSignaled);
  EXPECT_EQ(r.signal, SIGSEGV);
  EXPECT_EQ(SignalName(r.signal), "SIGSEGV");
  EXPECT_EQ(r.stderr_tail, "dying\n");
  fs::remove_all(dir);
}

TEST(BatchChild, WatchdogKillsTheWholeGroup) {
  const fs::path dir = FreshTempDir("child_hang");
  // A grandchild that would outlive a kill of the shell alone writes its pid first.
  ChildSpec spec = Shell("sleep 60 & echo $! > " + (dir / "grandchild").string() + "; wait", dir);
  spec.timeout_s = 0.5;
  const ChildOutcome r = RunChild(spec);
  EXPECT_EQ(r.end, ChildEnd::kTimedOut);
  EXPECT_EQ(r.signal, SIGKILL);
  EXPECT_EQ(r.timeout_s, 0.5);
  EXPECT_GE(r.wall_s, 0.5);
  const pid_t grandchild = std::stoi(Slurp(dir / "grandchild"));
  bool gone = false;
  for (int i = 0; i < 200 && !gone; ++i) {
    // A killed grandchild is reparented and reaped by init; until then it is a zombie.
    std::ifstream stat("/proc/" + std::to_string(grandchild) + "/stat");
    std::string line;
    gone = !stat || !std::getline(stat, line) || line.find(") Z") != std::string::npos;
    if (!gone) ::usleep(10000);
  }
  EXPECT_TRUE(gone) << "pid " << grandchild;
  fs::remove_all(dir);
}

TEST(BatchChild, ProgramThatCannotStart) {
  const fs::path dir = FreshTempDir("child_nostart");
  ChildSpec spec;
  spec.program = dir / "no_such_program";
  spec.args = {"x"};
  const ChildOutcome r = RunChild(spec);
  EXPECT_EQ(r.end, ChildEnd::kNotStarted);
  EXPECT_NE(r.error.find("no_such_program"), std::string::npos) << r.error;
  fs::remove_all(dir);
}

TEST(BatchChild, PollDoesNotBlock) {
  const fs::path dir = FreshTempDir("child_poll");
  Child child(Shell("sleep 0.3", dir));
  EXPECT_FALSE(child.Poll());
  EXPECT_EQ(child.Wait().end, ChildEnd::kExited);
  EXPECT_TRUE(child.Poll());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dwa3d::sim::batch
