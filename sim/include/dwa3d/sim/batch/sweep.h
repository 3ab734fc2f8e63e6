// Sweep files and their manifest: scenarios x a parameter grid x seeds, expanded into a fixed,
// ordered list of runs before anything runs.
//
// Sweep file (YAML; paths relative to the file's folder):
//   name: str                        (required)
//   description: str
//   scenarios: [../wall_lateral.yaml, ...]              (required, at least one)
//   set: {key.path: value, ...}      every run; any `dwa3d-sim run --set` key
//   grid:                            axes, crossed (cartesian, the first axis slowest)
//     - dwa.r_search_m: [1.0, 1.25, 1.5]               one key: a plain axis
//     - {dwa.k_psi: [0.2, 0.3], dwa.k_z: [0.8, 0.7]}   several keys: zipped (equal lengths)
//   seeds: [1, 2, 3]  or  {first: 1, count: 50}        (default [1])
//   timeout_s: 600                   wall-clock watchdog per run
//
// Errors: SweepError, whose what() is "file:line: key.path: reason" (line 1-based), as for
// scenario files. A missing scenario file, or a run whose scenario does not accept its values,
// is reported at the sweep file's line that names it.
//
// Everything here is deterministic (no clocks, no randomness) and thread-compatible.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dwa3d/sim/world/scenario.h"

namespace dwa3d::sim::batch {

class SweepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SweepValue {
  std::string text;  // the value as `--set key=TEXT` takes it (YAML; lists and maps in flow style)
  int line = 0;      // in the sweep file, 1-based
};

struct SweepAxis {
  std::vector<std::string> keys;                // one, or several zipped
  std::vector<std::vector<SweepValue>> values;  // values[key][step], every key the same length
  std::size_t size() const { return values.empty() ? 0 : values.front().size(); }
};

struct SweepScenario {
  std::string path;            // as written in the sweep file
  std::filesystem::path file;  // resolved against the sweep file's folder
  int line = 0;
};

struct SweepFile {
  std::filesystem::path file;  // as given
  std::string content_hash;    // ContentHash of the file's bytes
  std::string name;
  std::string description;
  std::vector<SweepScenario> scenarios;
  std::vector<std::pair<std::string, SweepValue>> fixed;  // `set:`, in file order
  std::vector<SweepAxis> grid;
  std::vector<std::uint64_t> seeds = {1};
  double timeout_s = 600.0;
};

// Throws SweepError (also for an unreadable file or malformed YAML).
SweepFile LoadSweepFile(const std::filesystem::path& file);
// `source_name` stands for the file in messages; scenario paths resolve against `base_dir`.
SweepFile ParseSweepFile(const std::string& yaml_text, const std::string& source_name,
                         const std::filesystem::path& base_dir);

// FNV-1a 64 of the bytes, 16 lowercase hex digits: identifies file contents, not a secure hash.
std::string ContentHash(const std::string& bytes);
// ContentHash of a file's bytes; throws std::runtime_error when it cannot be read.
std::string FileContentHash(const std::filesystem::path& file);

// Applies `sets` ("key.path=value", exactly as `dwa3d-sim run --set`) and validates the scenario
// once with all of them: keys that must change together (dwa.k_psi and dwa.k_z sum to 1) would
// fail one at a time. Throws world::ScenarioError ("--set:1: key.path: reason").
world::Scenario ApplySets(world::Scenario scenario, const std::vector<std::string>& sets);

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
