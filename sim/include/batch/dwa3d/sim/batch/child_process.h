// One child process of a batch (`dwa3d-sim suite`, `dwa3d-sim sweep`): fork + exec (of this
// program by default), stdin from /dev/null, stdout and stderr to files, its own process group,
// killed when the parent dies (PR_SET_PDEATHSIG, so an orphan cannot go on writing into a run
// folder that a resumed batch reruns), and a wall-clock watchdog.
//
// Not thread-safe, and bound to the thread that starts it: the parent-death signal follows that
// thread, so start, poll and wait from one thread (the batch drivers are single-threaded).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace dwa3d::sim::batch {

struct ChildSpec {
  std::filesystem::path program = "/proc/self/exe";  // this program, by default
  std::vector<std::string> args;                     // argv, argv[0] first
  std::filesystem::path stdout_file;                 // created or truncated; empty: /dev/null
  std::filesystem::path stderr_file;                 // created or truncated; empty: /dev/null
  double timeout_s = 0.0;                            // wall clock from the start; <= 0: no watchdog
};

enum class ChildEnd {
  kExited,      // exit_code holds its status
  kSignaled,    // a signal it did not get from the watchdog ended it (signal)
  kTimedOut,    // the watchdog killed it (SIGKILL to its process group)
  kNotStarted,  // fork or exec failed (error says why)
};

struct ChildOutcome {
  ChildEnd end = ChildEnd::kNotStarted;
  int exit_code = -1;
  int signal = 0;
  double wall_s = 0.0;      // start to end, wall clock
  double timeout_s = 0.0;   // the watchdog's limit (ChildSpec::timeout_s)
  std::string stderr_tail;  // TailOfFile(stderr_file)
  std::string error;
};

class Child {
 public:
  // Starts the child; a failure to start shows as kNotStarted once Poll() returns true.
  explicit Child(ChildSpec spec);
  ~Child();  // a child still running is killed and reaped
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  Child(Child&& other) noexcept;
  Child& operator=(Child&&) = delete;

  // Non-blocking; kills the child when its watchdog expires. True once it has ended.
  bool Poll();
  // Blocks until the end (polling every 20 ms, so the watchdog still works).
  const ChildOutcome& Wait();
  const ChildOutcome& outcome() const { return outcome_; }
  const ChildSpec& spec() const { return spec_; }

 private:
  void Finish(int wait_status);

  ChildSpec spec_;
  pid_t pid_ = -1;
  bool done_ = false;
  bool killed_by_watchdog_ = false;
  std::chrono::steady_clock::time_point start_;
  ChildOutcome outcome_;
};

// Starts the child and waits for it.
ChildOutcome RunChild(const ChildSpec& spec);

// "SIGSEGV" for SIGSEGV; "SIG<n>" for numbers without a name.
std::string SignalName(int signal);

// The last `max_lines` lines of a file, at most `max_bytes` of them; "" when it cannot be read.
std::string TailOfFile(const std::filesystem::path& file, std::size_t max_lines = 20,
                       std::size_t max_bytes = 4096);

}  // namespace dwa3d::sim::batch
