// Writes a run's results into its folder, each file atomically (a temporary file in the same
// folder, then rename), summary.json last: a folder whose summary.json exists holds a complete
// run, and an interrupted run never leaves one that looks complete.
//   summary.json    outcome, reason, metrics, stage times (mean, median, p95, max)
//   trajectory.csv  one row per navigator cycle (see TrajectoryCsvHeader()); simulated quantities
//                   only, so the same scenario and seed give a byte-identical file
//   timing.csv      the wall-clock time of each cycle's stages (map insertion, global plan,
//                   DWA-3D): kept apart because it differs from run to run
//   paths.json      every global path and when it was made
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "dwa3d/sim/run/simulation.h"

namespace dwa3d::sim::run {

std::string TrajectoryCsvHeader();
std::string TrajectoryCsv(const RunResult& r);  // deterministic text: fixed precision
std::string TimingCsv(const RunResult& r);
nlohmann::json SummaryJson(const RunResult& r);
nlohmann::json PathsJson(const RunResult& r);

// Removes out_dir/summary.json, the mark of a finished run (written last), before a run changes
// anything in `out_dir`: a run killed midway then leaves no summary.json, rather than the previous
// run's beside its own files. Throws std::runtime_error when it cannot.
void InvalidateRun(const std::filesystem::path& out_dir);

// Creates `out_dir` if needed and writes (each atomically; std::runtime_error naming the file
// when one cannot be written) the files (and `extra` files first, e.g. the effective
// scenario), summary.json last, with `summary_extra`'s keys (an object) added to it.
void WriteRun(const std::filesystem::path& out_dir, const RunResult& r,
              const std::vector<std::pair<std::string, std::string>>& extra = {},
              const nlohmann::json& summary_extra = {});

}  // namespace dwa3d::sim::run
