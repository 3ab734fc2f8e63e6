// A sweep's manifest: its sweep file (sweep_file.h) expanded into a fixed, ordered list of runs
// before anything runs, checked against every scenario; its JSON (manifest.json), shards.
//
// Errors: SweepError ("file:line: key.path: reason", the sweep file's line that names the
// scenario or value at fault). Deterministic (no clocks, no randomness) and thread-compatible.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "dwa3d/sim/batch/sweep_file.h"
#include "dwa3d/sim/world/scenario.h"

namespace dwa3d::sim::batch {

struct PlannedRun {
  std::size_t index = 0;  // position in the manifest, 0-based
  std::string id;         // "<index, 4 digits>-<scenario file stem>-s<seed>": a folder name
  std::string scenario;   // as written in the sweep file
  std::string scenario_hash;
  std::size_t point = 0;  // parameter point (scenario x grid step) that its seeds share
  std::vector<std::pair<std::string, std::string>> params;  // swept keys and values, grid order
  std::uint64_t seed = 1;
  std::vector<std::string> sets;  // key=value for every fixed and swept key, fixed first
  bool operator==(const PlannedRun&) const = default;
};

struct Manifest {
  std::string sweep_name;
  std::string sweep_file;  // as given (informational: hosts differ)
  std::string sweep_hash;
  std::string program_version;
  double timeout_s = 600.0;
  std::vector<std::string> param_keys;  // the swept keys, grid order
  std::vector<PlannedRun> runs;         // scenario, then grid step, then seed
};

// Expands the sweep and checks that every scenario loads and accepts every point's values.
// Throws SweepError.
Manifest BuildManifest(const SweepFile& sweep, const std::string& program_version);

// The resolved scenario a run flies: its scenario file with the run's sets and seed applied.
// Throws world::ScenarioError, also when the file's contents no longer match the manifest.
world::Scenario ResolveScenario(const SweepFile& sweep, const PlannedRun& run);

// Same runs, parameters, scenario hashes, sweep hash and program version (sweep_file may
// differ). On false, *why names the first difference.
bool SamePlan(const Manifest& a, const Manifest& b, std::string* why);

// `--shard K/N`: run i belongs to shard K when i % N == K - 1 (K 1-based).
struct Shard {
  std::size_t index = 1;
  std::size_t count = 1;
  bool Contains(const PlannedRun& run) const { return run.index % count == index - 1; }
};
// "K/N" with 1 <= K <= N; throws std::invalid_argument.
Shard ParseShard(const std::string& text);

// manifest.json: the manifest and the shard of it that the folder holds.
nlohmann::json ToJson(const Manifest& manifest, const Shard& shard);
// Throws SweepError naming `source` when the JSON is not a manifest.
Manifest ManifestFromJson(const nlohmann::json& json, const std::string& source, Shard* shard);
// Reads a manifest.json; throws SweepError.
Manifest LoadManifest(const std::filesystem::path& file, Shard* shard);

}  // namespace dwa3d::sim::batch
