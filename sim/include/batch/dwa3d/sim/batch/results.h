// What a sweep keeps of each run, and the tables made from them.
//
// A run's record (RUN/result.json) is written once, atomically, when the run has ended: its
// presence is what makes a run finished for --resume and merge. The tables:
//   results.csv  one row per planned run: index, id, scenario, seed, the swept keys, status,
//                exit code, signal, outcome, verdict, metrics (SI units, names carry them),
//                avoidance.<obstacle> (observed), then the wall-clock columns (dwa3d_median_s,
//                dwa3d_max_s, real_time_factor, wall_s), then folder (relative to the sweep)
//   points.csv   one row per parameter point (scenario x grid step): runs per status, success
//                rate (pass / runs) with its Wilson 95 % interval, medians over the runs that
//                have the metric (time to goal: successful runs only), the most frequent
//                avoidance per obstacle, and the median DWA-3D cycle time (wall clock, last)
//   sweep.json   the accounting and the file list
// Everything but the wall-clock columns is the same for the same manifest on any machine.
// Functions are thread-compatible.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "dwa3d/sim/batch/child_process.h"
#include "dwa3d/sim/batch/manifest.h"

namespace dwa3d::sim::batch {

enum class RunStatus { kPass, kFail, kCrash, kTimeout, kError };
const char* ToString(RunStatus s);  // "pass", "fail", "crash", "timeout", "error"
bool ParseRunStatus(const std::string& text, RunStatus* out);

struct RunRecord {
  std::string id;
  RunStatus status = RunStatus::kError;
  int exit_code = -1;       // -1: it did not exit (a signal, the watchdog, not started)
  int signal = 0;           // crash: the signal that ended it; timeout: SIGKILL
  std::string reason;       // one line: why it is not a pass ("" for a pass)
  std::string stderr_tail;  // the last lines of its stderr (kept unless it passed)
  double wall_s = 0.0;      // wall clock, start to end
  std::string host;         // where it ran
  nlohmann::json metrics;   // from its summary.json (see Classify); an empty object without one
};

// The record of a `dwa3d-sim run` child that ended with `outcome`, given the summary.json it
// wrote (null when there is none or it does not parse):
//   pass: exit 0 and verdict "pass"; fail: exit 1 and verdict "fail"; crash: ended by a signal;
//   timeout: killed by the watchdog; error: anything else (bad input, internal error, no or an
//   inconsistent summary, not started).
RunRecord Classify(const PlannedRun& run, const ChildOutcome& outcome,
                   const nlohmann::json& summary);

// result.json: the record with the run's plan entry (scenario, params, seed) beside it.
nlohmann::json ToJson(const RunRecord& record, const PlannedRun& run);
// nullopt when the file is missing or is not a finished record of `run` (a run killed with its
// driver leaves none).
std::optional<RunRecord> ReadRecord(const std::filesystem::path& result_json,
                                    const PlannedRun& run);

// Wilson score interval for `successes` of `n` at z (1.96: 95 %); [0, 1] for n == 0.
struct Interval {
  double low = 0.0;
  double high = 1.0;
};
Interval WilsonInterval(std::size_t successes, std::size_t n, double z = 1.959963984540054);

// NaN for an empty list.
double Median(std::vector<double> values);

struct Accounting {
  std::size_t planned = 0;
  std::size_t pass = 0, fail = 0, crash = 0, timeout = 0, error = 0;
  std::size_t missing = 0;  // planned runs without a record
  bool Balanced() const { return missing == 0 && planned == pass + fail + crash + timeout + error; }
  std::size_t Abnormal() const { return crash + timeout + error; }
};

// "63 planned = 40 pass + 23 fail + 0 crash + 0 timeout + 0 error" (+ ", 2 missing").
std::string AccountingLine(const Accounting& a);

// Writes results.csv, points.csv and sweep.json into `out_dir` (each atomically) for the runs of
// `manifest` that `shard` holds, from `records` (by id). Throws std::runtime_error when it cannot
// write.
Accounting WriteSweepResults(const std::filesystem::path& out_dir, const Manifest& manifest,
                             const Shard& shard, const std::map<std::string, RunRecord>& records);

// "0007-wall_lateral-s1" -> "runs/0007-wall_lateral-s1": where a run's folder lies in a sweep's.
std::filesystem::path RunFolder(const PlannedRun& run);

// The program's version as configured (project version and git description).
std::string ProgramVersion();

}  // namespace dwa3d::sim::batch
