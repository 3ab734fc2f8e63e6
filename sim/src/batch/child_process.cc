#include "dwa3d/sim/batch/child_process.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <thread>

namespace dwa3d::sim::batch {
namespace {

// Only async-signal-safe calls between fork and exec: everything is prepared before the fork.
[[noreturn]] void ExecChild(const char* program, char* const* argv, const char* out_file,
                            const char* err_file, pid_t parent, int status_fd) {
  ::setpgid(0, 0);
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(127);  // the parent died before prctl took effect
  const int in = ::open("/dev/null", O_RDONLY);
  const int out = ::open(out_file, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int err = ::open(err_file, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (in < 0 || out < 0 || err < 0 || ::dup2(in, STDIN_FILENO) < 0 ||
      ::dup2(out, STDOUT_FILENO) < 0 || ::dup2(err, STDERR_FILENO) < 0) {
    const int e = errno;
    [[maybe_unused]] const auto n = ::write(status_fd, &e, sizeof e);
    ::_exit(127);
  }
  ::execv(program, argv);
  const int e = errno;
  [[maybe_unused]] const auto n = ::write(status_fd, &e, sizeof e);
  ::_exit(127);
}

}  // namespace

Child::Child(ChildSpec spec) : spec_(std::move(spec)), start_(std::chrono::steady_clock::now()) {
  outcome_.timeout_s = spec_.timeout_s;
  std::vector<std::string> args = spec_.args;
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string program = spec_.program.string();
  const std::string out = spec_.stdout_file.empty() ? "/dev/null" : spec_.stdout_file.string();
  const std::string err = spec_.stderr_file.empty() ? "/dev/null" : spec_.stderr_file.string();
  // The child reports a failed exec through this pipe; a successful exec closes it (O_CLOEXEC).
  int status_pipe[2];
  if (::pipe2(status_pipe, O_CLOEXEC) != 0) {
    done_ = true;
    outcome_.error = std::string("pipe: ") + std::strerror(errno);
    return;
  }
  const pid_t parent = ::getpid();
  std::fflush(nullptr);
  pid_ = ::fork();
  if (pid_ == 0) {
    ::close(status_pipe[0]);
    ExecChild(program.c_str(), argv.data(), out.c_str(), err.c_str(), parent, status_pipe[1]);
  }
  ::close(status_pipe[1]);
  if (pid_ < 0) {
    ::close(status_pipe[0]);
    done_ = true;
    outcome_.error = std::string("fork: ") + std::strerror(errno);
    return;
  }
  ::setpgid(pid_, pid_);  // as the child does: whichever runs first, no race with a kill
  int child_errno = 0;
  ssize_t n;
  while ((n = ::read(status_pipe[0], &child_errno, sizeof child_errno)) < 0 && errno == EINTR) {
  }
  ::close(status_pipe[0]);
  if (n == static_cast<ssize_t>(sizeof child_errno)) {
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    done_ = true;
    outcome_.error = "cannot start " + program + ": " + std::strerror(child_errno);
  }
}

Child::Child(Child&& other) noexcept
    : spec_(std::move(other.spec_)),
      pid_(other.pid_),
      done_(other.done_),
      killed_by_watchdog_(other.killed_by_watchdog_),
      start_(other.start_),
      outcome_(std::move(other.outcome_)) {
  other.pid_ = -1;
  other.done_ = true;
}

Child::~Child() {
  if (pid_ > 0 && !done_) {
    ::kill(-pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
}

void Child::Finish(int wait_status) {
  done_ = true;
  outcome_.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (killed_by_watchdog_) {
    outcome_.end = ChildEnd::kTimedOut;
    outcome_.signal = SIGKILL;
  } else if (WIFSIGNALED(wait_status)) {
    outcome_.end = ChildEnd::kSignaled;
    outcome_.signal = WTERMSIG(wait_status);
  } else {
    outcome_.end = ChildEnd::kExited;
    outcome_.exit_code = WEXITSTATUS(wait_status);
  }
  if (!spec_.stderr_file.empty()) outcome_.stderr_tail = TailOfFile(spec_.stderr_file);
}

bool Child::Poll() {
  if (done_) return true;
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    Finish(status);
    return true;
  }
  if (r < 0 && errno != EINTR) {  // not our child any more: nothing to wait for
    done_ = true;
    outcome_.error = std::string("waitpid: ") + std::strerror(errno);
    return true;
  }
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (spec_.timeout_s > 0 && elapsed_s > spec_.timeout_s && !killed_by_watchdog_) {
    killed_by_watchdog_ = true;
    ::kill(-pid_, SIGKILL);  // the whole group: nothing it started survives either
  }
  return false;
}

const ChildOutcome& Child::Wait() {
  while (!Poll()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return outcome_;
}

ChildOutcome RunChild(const ChildSpec& spec) {
  Child child(spec);
  return child.Wait();
}

std::string SignalName(int signal) {
  const char* abbrev = ::sigabbrev_np(signal);
  return abbrev ? std::string("SIG") + abbrev : "SIG" + std::to_string(signal);
}

std::string TailOfFile(const std::filesystem::path& file, std::size_t max_lines,
                       std::size_t max_bytes) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) return "";
  const std::streamoff size = in.tellg();
  // One byte before the window as well, to tell whether the window starts on a whole line.
  const std::streamoff from = size > static_cast<std::streamoff>(max_bytes)
                                  ? size - static_cast<std::streamoff>(max_bytes) - 1
                                  : 0;
  in.seekg(from);
  std::string text(static_cast<std::size_t>(size - from), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (from > 0) {  // keep whole lines only
    const auto nl = text.find('\n');
    text = nl == std::string::npos ? std::string() : text.substr(nl + 1);
  }
  std::size_t lines = 0;
  std::size_t pos = text.size();
  if (pos > 0 && text[pos - 1] == '\n') --pos;
  while (pos > 0) {
    const auto nl = text.rfind('\n', pos - 1);
    if (nl == std::string::npos) break;
    if (++lines == max_lines) return text.substr(nl + 1);
    pos = nl;
  }
  return text;
}

}  // namespace dwa3d::sim::batch
