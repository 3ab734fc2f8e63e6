// Sweep files: scenarios x a parameter grid x seeds (their expansion into runs: manifest.h).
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

}  // namespace dwa3d::sim::batch
