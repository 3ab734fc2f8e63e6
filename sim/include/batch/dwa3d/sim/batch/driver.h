// The sweep driver: what `dwa3d-sim sweep` does between reading its file and printing the result.
// It writes OUT/manifest.json (on --resume: checks that the one there is the same plan and shard),
// then flies each run of the shard that has no finished result in its own child process
// (batch::Child: stdin from /dev/null, the manifest's wall-clock watchdog, killed with the
// driver), up to `jobs` at a time:
//   OUT/runs/ID/scenario.yaml   the resolved scenario it flies (its sets and seed applied)
//   OUT/runs/ID/...             what the run program writes, run.log (stdout), stderr.log
//   OUT/runs/ID/result.json     its record, written atomically last: the run is finished
// and at the end OUT/results.csv, points.csv and sweep.json (results.h). A resumed driver reruns
// only the runs without a result.json, so one killed even with SIGKILL loses nothing and repeats
// nothing. One driver per folder: RunSweep holds an flock on OUT/.sweep.lock until it returns.
//
// Errors: DriverRefusal when the options or the folder cannot be used (nothing has run; the CLI
// exits 2); any other exception is an internal failure (the CLI exits 3). Not thread-safe; the
// listener is called on the caller's thread.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "dwa3d/sim/batch/manifest.h"
#include "dwa3d/sim/batch/results.h"

namespace dwa3d::sim::batch {

class DriverRefusal : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DriverOptions {
  std::filesystem::path out;  // the sweep's folder (created)
  int jobs = 1;               // runs at a time
  bool resume = false;        // finish the sweep in `out` (its manifest must be the same plan)
  Shard shard;
  bool plan_only = false;  // write or check the manifest and list the runs to do; run nothing
  // Each run executes `program argv0 run SCENARIO --out DIR`.
  std::filesystem::path program = "/proc/self/exe";
  std::string argv0 = "dwa3d-sim";

  // Throws DriverRefusal: jobs < 1, or a program that is not an executable file.
  void Validate() const;
};

// What the driver tells its caller while it works (all optional).
class DriverListener {
 public:
  virtual ~DriverListener() = default;
  // Once, before any run: the shard's runs (before.planned), those finished by an earlier driver
  // (counted in `before`), and the ones this driver runs, in order.
  virtual void Planned(const Manifest& /*manifest*/, const Accounting& /*before*/,
                       const std::vector<const PlannedRun*>& /*to_run*/) {}
  // A run ended, or could not start; `now` counts it.
  virtual void Ended(const PlannedRun& /*run*/, const RunRecord& /*record*/,
                     const Accounting& /*now*/) {}
  // Every pass of the scheduling loop (about every 50 ms while runs are active).
  virtual void Waiting(const Accounting& /*now*/) {}
};

struct DriverResult {
  // The shard's accounting as written into sweep.json; with plan_only, the runs finished before.
  Accounting accounting;
  std::size_t ran = 0;  // runs this driver started (or tried to)
};

// Plans and flies `manifest` (BuildManifest of `sweep`) into options.out. Validates the options
// first.
DriverResult RunSweep(const SweepFile& sweep, const Manifest& manifest,
                      const DriverOptions& options, DriverListener* listener = nullptr);

}  // namespace dwa3d::sim::batch
