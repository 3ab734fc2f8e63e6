// dwa3d-sim sweep FILE.yaml --out DIR [-j N] [--resume] [--shard K/N] [--plan-only]
// Expands a sweep file (batch/sweep.h) into DIR/manifest.json before anything runs, then flies
// each run of the shard that has no finished result in its own child process (batch::Child:
// stdin from /dev/null, a wall-clock watchdog, killed with the driver), up to N at a time:
//   DIR/runs/ID/scenario.yaml   the resolved scenario it flies (its sets and seed applied)
//   DIR/runs/ID/...             what `dwa3d-sim run` writes, run.log (stdout), stderr.log
//   DIR/runs/ID/result.json     its record, written atomically last: the run is finished
// then DIR/results.csv, points.csv and sweep.json (batch/results.h). --resume reruns only the
// runs without a result.json, so a driver killed even with SIGKILL loses nothing and repeats
// nothing.
// Exit 0: every run finished and is accounted for; 1: the same, but some crashed, timed out or
// hit an error; 2: bad input (file:line: key.path: reason; nothing written); 3: the accounting
// failed or an internal error.
// --run-program PATH: each run executes `PATH run SCENARIO --out DIR` in place of this
// dwa3d-sim (the sweep tests give it tests/batch/fault_runner.cc to force crashes and hangs).
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "commands.h"
#include "dwa3d/sim/atomic_file.h"
#include "dwa3d/sim/batch/child_process.h"
#include "dwa3d/sim/batch/results.h"
#include "dwa3d/sim/batch/sweep.h"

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

void Count(batch::Accounting* a, batch::RunStatus s) {
  switch (s) {
    case batch::RunStatus::kPass:
      ++a->pass;
      break;
    case batch::RunStatus::kFail:
      ++a->fail;
      break;
    case batch::RunStatus::kCrash:
      ++a->crash;
      break;
    case batch::RunStatus::kTimeout:
      ++a->timeout;
      break;
    case batch::RunStatus::kError:
      ++a->error;
      break;
  }
}

nlohmann::json ReadSummary(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return nullptr;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  return j.is_discarded() ? nlohmann::json(nullptr) : j;
}

struct Active {
  const batch::PlannedRun* run;
  std::unique_ptr<batch::Child> child;
};

int Sweep(const SweepOptions& o) {
  const std::string me = "dwa3d-sim sweep: ";
  batch::SweepFile sweep;
  batch::Manifest manifest;
  batch::Shard shard;
  fs::path program = "/proc/self/exe";
  try {
    if (o.jobs < 1) throw std::invalid_argument("-j " + std::to_string(o.jobs) + ": at least 1");
    shard = batch::ParseShard(o.shard);
    if (!o.run_program.empty()) {
      std::error_code ec;
      program = fs::absolute(o.run_program, ec);
      if (ec || !fs::is_regular_file(program, ec) || ::access(program.c_str(), X_OK) != 0) {
        throw std::invalid_argument("--run-program " + o.run_program + ": not an executable file");
      }
    }
    sweep = batch::LoadSweepFile(o.file);
    manifest = batch::BuildManifest(sweep, batch::ProgramVersion());
  } catch (const std::exception& e) {  // SweepError, invalid_argument
    std::cerr << me << e.what() << "\n";
    return 2;
  }

  const fs::path out = o.out;
  std::error_code ec;
  fs::create_directories(out / "runs", ec);
  if (ec) {
    std::cerr << me << out.string() << ": cannot create the folder\n";
    return 2;
  }
  // One driver per folder: a second one would run the same runs again.
  const int lock = ::open((out / ".sweep.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock < 0 || ::flock(lock, LOCK_EX | LOCK_NB) != 0) {
    std::cerr << me << out.string() << ": another sweep driver is using this folder\n";
    return 2;
  }
  const fs::path manifest_file = out / "manifest.json";
  try {
    if (fs::exists(manifest_file)) {
      batch::Shard old_shard;
      const batch::Manifest old = batch::LoadManifest(manifest_file, &old_shard);
      std::string why;
      if (!o.resume) {
        std::cerr << me << out.string()
                  << " already holds a sweep: --resume finishes it, or choose another --out\n";
        return 2;
      }
      if (!batch::SamePlan(old, manifest, &why)) {
        std::cerr << me << "cannot resume " << manifest_file.string() << ": " << why
                  << "; choose another --out\n";
        return 2;
      }
      if (old_shard.index != shard.index || old_shard.count != shard.count) {
        std::cerr << me << "cannot resume " << manifest_file.string() << ": it is shard "
                  << old_shard.index << "/" << old_shard.count << ", not " << o.shard << "\n";
        return 2;
      }
    } else {
      WriteFileAtomically(manifest_file, batch::ToJson(manifest, shard).dump(2) + "\n");
    }
  } catch (const std::exception& e) {
    std::cerr << me << e.what() << "\n";
    return 2;
  }

  std::vector<const batch::PlannedRun*> pending;
  std::map<std::string, batch::RunRecord> records;
  batch::Accounting acc;
  for (const batch::PlannedRun& r : manifest.runs) {
    if (!shard.Contains(r)) continue;
    ++acc.planned;
    if (auto rec = batch::ReadRecord(out / batch::RunFolder(r) / "result.json", r)) {
      Count(&acc, rec->status);
      records.emplace(r.id, std::move(*rec));
    } else {
      pending.push_back(&r);
    }
  }
  std::printf(
      "sweep %s: %zu runs planned (shard %s: %zu), %zu finished before, %zu to run, -j %d\n",
      manifest.sweep_name.c_str(), manifest.runs.size(), o.shard.c_str(), acc.planned,
      records.size(), pending.size(), o.jobs);
  std::fflush(stdout);
  if (o.plan_only) {
    for (const batch::PlannedRun* r : pending) std::printf("%s\n", r->id.c_str());
    return 0;
  }

  Progress progress(acc.planned, records.size(), o.progress_every_s);
  std::vector<Active> active;
  std::size_t next = 0;
  // Records a run that ended (or could not start) in its result.json.
  auto finish = [&](const batch::PlannedRun& run, const batch::ChildOutcome& outcome) {
    const fs::path dir = out / batch::RunFolder(run);
    batch::RunRecord rec = batch::Classify(run, outcome, ReadSummary(dir / "summary.json"));
    WriteFileAtomically(dir / "result.json", batch::ToJson(rec, run).dump(2) + "\n");
    Count(&acc, rec.status);
    if (rec.status != batch::RunStatus::kPass && rec.status != batch::RunStatus::kFail) {
      progress.Say(run.id + ": " + batch::ToString(rec.status) + " (" + rec.reason +
                   "); stderr: " + (dir / "stderr.log").string());
    }
    records.emplace(run.id, std::move(rec));
  };
  try {
    while (next < pending.size() || !active.empty()) {
      bool ended = false;
      while (static_cast<int>(active.size()) < o.jobs && next < pending.size()) {
        const batch::PlannedRun& run = *pending[next++];
        const fs::path dir = out / batch::RunFolder(run);
        fs::remove_all(dir);  // what a killed attempt left
        fs::create_directories(dir);
        const fs::path scenario = dir / "scenario.yaml";
        try {
          WriteFileAtomically(scenario,
                              world::EffectiveScenarioYaml(batch::ResolveScenario(sweep, run)));
        } catch (const world::ScenarioError& e) {  // e.g. the file changed since planning
          batch::ChildOutcome none;
          none.error = e.what();
          finish(run, none);
          ended = true;
          continue;
        }
        batch::ChildSpec spec;
        spec.program = program;
        spec.args = {o.run_program.empty() ? "dwa3d-sim" : program.string(), "run",
                     scenario.string(), "--out", dir.string()};
        spec.stdout_file = dir / "run.log";
        spec.stderr_file = dir / "stderr.log";
        spec.timeout_s = manifest.timeout_s;
        active.push_back({&run, std::make_unique<batch::Child>(spec)});
      }
      for (auto it = active.begin(); it != active.end();) {
        if (!it->child->Poll()) {
          ++it;
          continue;
        }
        finish(*it->run, it->child->outcome());
        it = active.erase(it);
        ended = true;
      }
      progress.Update(acc, false);
      if (!ended) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  } catch (const std::exception& e) {
    progress.End();
    std::cerr << me << "internal error: " << e.what() << "\n";
    return 3;
  }
  progress.Update(acc, true);
  progress.End();

  batch::Accounting final_acc;
  try {
    final_acc = batch::WriteSweepResults(out, manifest, shard, records);
  } catch (const std::exception& e) {
    std::cerr << me << "internal error: " << e.what() << "\n";
    return 3;
  }
  std::printf("sweep %s: %s\n", manifest.sweep_name.c_str(),
              batch::AccountingLine(final_acc).c_str());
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
