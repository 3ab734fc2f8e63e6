// dwa3d-sim sweep FILE.yaml --out DIR [-j N] [--resume] [--shard K/N] [--plan-only]
// Reads the sweep file (batch/sweep_file.h, batch/manifest.h), runs it with the sweep driver
// (batch/driver.h: the manifest, the child processes, result.json per run, the result tables),
// draws its progress and writes the report. Exit 0: every run finished and is accounted for; 1: the
// same, but some crashed, timed out or hit an error; 2: bad input (file:line: key.path: reason;
// nothing written); 3: the accounting failed or an internal error.
// --run-program PATH: each run executes `PATH run SCENARIO --out DIR` in place of this
// dwa3d-sim (the sweep tests give it tests/batch/fault_runner.cc to force crashes and hangs).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "dwa3d/sim/batch/driver.h"
#include "dwa3d/sim/batch/manifest.h"
#include "dwa3d/sim/batch/results.h"

namespace dwa3d::sim::apps {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct SweepOptions {
  std::string file;
  std::string out;
  int jobs = 1;
  bool resume = false;
  std::string shard = "1/1";
  bool plan_only = false;
  double progress_every_s = 30.0;  // plain progress lines when stdout is not a terminal
  bool no_report = false;
  std::string run_program;  // empty: this program (/proc/self/exe)
};

std::string Duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, t / 60 % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  }
  return buf;
}

// A bar redrawn in place on a terminal; a plain line every `every_s` otherwise. Rate and ETA
// count only the runs finished by this driver (wall clock).
class Progress {
 public:
  Progress(std::size_t total, std::size_t done_before, double every_s)
      : tty_(::isatty(STDOUT_FILENO) != 0),
        total_(total),
        before_(done_before),
        every_s_(every_s),
        start_(Clock::now()),
        last_(start_) {}

  void Update(const batch::Accounting& a, bool force) {
    const auto now = Clock::now();
    const double since_s = std::chrono::duration<double>(now - last_).count();
    if (!force && since_s < (tty_ ? 0.5 : every_s_)) return;
    last_ = now;
    const std::size_t done = a.pass + a.fail + a.crash + a.timeout + a.error;
    const std::size_t now_done = done - before_;
    const double elapsed_s = std::chrono::duration<double>(now - start_).count();
    const double per_min = elapsed_s > 0 ? 60.0 * static_cast<double>(now_done) / elapsed_s : 0;
    const double eta_s =
        now_done ? static_cast<double>(total_ - done) * elapsed_s / static_cast<double>(now_done)
                 : std::nan("");
    char line[256];
    std::snprintf(line, sizeof line,
                  "%zu/%zu  pass %zu  fail %zu  crash %zu  timeout %zu  error %zu  %.1f runs/min  "
                  "ETA %s",
                  done, total_, a.pass, a.fail, a.crash, a.timeout, a.error, per_min,
                  done == total_ ? "0m00s" : Duration(eta_s).c_str());
    if (tty_) {
      constexpr int kWidth = 24;
      const int filled = total_ ? static_cast<int>(kWidth * done / total_) : kWidth;
      std::printf("\r\033[K[%s%s] %s", std::string(filled, '#').c_str(),
                  std::string(kWidth - filled, '.').c_str(), line);
      drawn_ = true;
    } else {
      std::printf("progress: %s\n", line);
    }
    std::fflush(stdout);
  }

  // A line of its own, above the bar.
  void Say(const std::string& text) {
    if (tty_ && drawn_) std::printf("\r\033[K");
    std::printf("%s\n", text.c_str());
    drawn_ = false;
    std::fflush(stdout);
  }

  void End() {
    if (tty_ && drawn_) std::printf("\n");
    drawn_ = false;
  }

 private:
  bool tty_;
  std::size_t total_, before_;
  double every_s_;
  Clock::time_point start_, last_;
  bool drawn_ = false;
};

// The driver's progress, drawn (Progress) and reported line by line.
class ProgressListener : public batch::DriverListener {
 public:
  explicit ProgressListener(const SweepOptions& o) : o_(o) {}

  void Planned(const batch::Manifest& manifest, const batch::Accounting& before,
               const std::vector<const batch::PlannedRun*>& to_run) override {
    const std::size_t done =
        before.pass + before.fail + before.crash + before.timeout + before.error;
    std::printf(
        "sweep %s: %zu runs planned (shard %s: %zu), %zu finished before, %zu to run, -j %d\n",
        manifest.sweep_name.c_str(), manifest.runs.size(), o_.shard.c_str(), before.planned, done,
        to_run.size(), o_.jobs);
    if (o_.plan_only) {
      for (const batch::PlannedRun* r : to_run) std::printf("%s\n", r->id.c_str());
    }
    std::fflush(stdout);
    progress_ = std::make_unique<Progress>(before.planned, done, o_.progress_every_s);
    last_ = before;  // what End reports when nothing is left to run
  }
  void Ended(const batch::PlannedRun& run, const batch::RunRecord& rec,
             const batch::Accounting&) override {
    if (rec.status != batch::RunStatus::kPass && rec.status != batch::RunStatus::kFail) {
      progress_->Say(
          run.id + ": " + batch::ToString(rec.status) + " (" + rec.reason +
          "); stderr: " + (fs::path(o_.out) / batch::RunFolder(run) / "stderr.log").string());
    }
  }
  void Waiting(const batch::Accounting& now) override {
    progress_->Update(now, false);
    last_ = now;
  }
  void End() {
    if (!progress_) return;
    progress_->Update(last_, true);
    progress_->End();
  }
  void Abort() {
    if (progress_) progress_->End();
  }

 private:
  const SweepOptions& o_;
  std::unique_ptr<Progress> progress_;
  batch::Accounting last_;
};

int Sweep(const SweepOptions& o) {
  const std::string me = "dwa3d-sim sweep: ";
  batch::SweepFile sweep;
  batch::Manifest manifest;
  batch::DriverOptions driver;
  try {
    if (o.jobs < 1) throw std::invalid_argument("-j " + std::to_string(o.jobs) + ": at least 1");
    driver.out = o.out;
    driver.jobs = o.jobs;
    driver.resume = o.resume;
    driver.plan_only = o.plan_only;
    driver.shard = batch::ParseShard(o.shard);
    if (!o.run_program.empty()) {
      std::error_code ec;
      driver.program = fs::absolute(o.run_program, ec);
      driver.argv0 = driver.program.string();
      try {
        if (ec) throw batch::DriverRefusal("not a path");
        driver.Validate();  // here only the program can be wrong
      } catch (const batch::DriverRefusal&) {
        throw std::invalid_argument("--run-program " + o.run_program + ": not an executable file");
      }
    }
    sweep = batch::LoadSweepFile(o.file);
    manifest = batch::BuildManifest(sweep, batch::ProgramVersion());
  } catch (const std::exception& e) {  // SweepError, invalid_argument
    std::cerr << me << e.what() << "\n";
    return 2;
  }

  ProgressListener listener(o);
  batch::Accounting final_acc;
  try {
    final_acc = batch::RunSweep(sweep, manifest, driver, &listener).accounting;
  } catch (const batch::DriverRefusal& e) {
    listener.Abort();
    std::cerr << me << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    listener.Abort();
    std::cerr << me << "internal error: " << e.what() << "\n";
    return 3;
  }
  if (o.plan_only) return 0;
  listener.End();
  std::printf("sweep %s: %s\n", manifest.sweep_name.c_str(),
              batch::AccountingLine(final_acc).c_str());
  const fs::path out = o.out;
  std::printf("results: %s, %s\n", (out / "results.csv").string().c_str(),
              (out / "points.csv").string().c_str());
  // The report never changes the exit code: a failure to write it is one line on stderr.
  if (!o.no_report) WriteReportAtEnd(out.string(), "sweep");
  if (!final_acc.Balanced()) {
    std::cerr << me << "ACCOUNTING FAILED: " << batch::AccountingLine(final_acc)
              << "; the results are incomplete\n";
    return 3;
  }
  return final_acc.Abnormal() ? 1 : 0;
}

}  // namespace

void AddSweepCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd =
      app.add_subcommand("sweep", "fly scenarios x a parameter grid x seeds, resumably");
  cmd->add_option("file", o->file, "sweep file (YAML)")->required();
  cmd->add_option("--out", o->out, "results folder")->required();
  cmd->add_option("-j,--jobs", o->jobs, "runs at a time")->capture_default_str();
  cmd->add_flag("--resume", o->resume, "finish a sweep in --out: rerun only unfinished runs");
  cmd->add_option("--shard", o->shard, "run only shard K of N (runs with index % N == K - 1)")
      ->capture_default_str();
  cmd->add_flag("--plan-only", o->plan_only,
                "write the manifest and list the runs to do, run nothing");
  cmd->add_option("--progress-every-s", o->progress_every_s,
                  "seconds between progress lines when stdout is not a terminal")
      ->check(FiniteNumber())
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--no-report", o->no_report, "do not write OUT/report (dwa3d-sim report)");
  cmd->add_option("--run-program", o->run_program,
                  "program each run executes as PATH run SCENARIO --out DIR (default: this "
                  "dwa3d-sim)");
  cmd->callback([o, &exit_code] { exit_code = Sweep(*o); });
}

}  // namespace dwa3d::sim::apps
