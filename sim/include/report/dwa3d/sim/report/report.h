// dwa3d-sim report: a static site in DIR/report/ (index.html) for a run, suite or sweep folder,
// that opens from file:// with no server and no network.
//
// Each page is index.html plus data.js (the page's data as one JSON object, `window.DWA3D_PAGE`),
// and the shared scripts in assets/: pages.js and report.css (tools/report/src, plain files) and
// replay.js (tools/report/dist: three.js and the viewer bundled by esbuild into one classic
// script; tools/setup.sh builds it). A run page with a recorded replay (replay.bin) also loads
// replay_data.js (replay.bin as base64). Scripts load through <script src>, which file:// allows
// (fetch() and ES modules it does not).
//
//   run:   summary, failed criteria, effective scenario, the figures of tools/figures.py (made
//          into the report when python3 can, else skipped with a note), the snapshots (linked in
//          place), and the 3D replay (world.json, or the world exported from world.xml; the
//          trajectory, paths, goals; with replay.bin the voxels, LiDAR, beam and candidates).
//   suite: the table, failures first, each row a link to a page of that run (runs/NAME/).
//   sweep: the accounting, heatmaps of the success rate over two swept keys, the worst runs,
//          every run linked to its page (runs/ID/); no replays (dwa3d-sim report RUN_DIR).
//
// The site is built in a temporary folder beside DIR/report and renamed into place; PNG files and
// worst_runs.md that tools/sweep_report.py left in the old DIR/report are carried over.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace dwa3d::sim::report {

// Bad input: what() is "FILE: reason" (not a run/suite/sweep folder, a run still in progress, a
// truncated or malformed file). Nothing was written.
class ReportInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ReportOptions {
  std::filesystem::path assets_dir;      // tools/report of the source tree (src/, dist/)
  bool figures = true;                   // run tools/figures.py for a run's page (python3)
  std::filesystem::path figures_script;  // tools/figures.py
};

struct ReportResult {
  std::string kind;  // "run", "suite" or "sweep"
  std::filesystem::path index;
  std::uintmax_t bytes = 0;  // the whole site
  std::string notes;         // what was left out and why (no viewer bundle, no figures), or ""
};

// Throws ReportInputError for bad input, std::runtime_error when writing fails (no half-written
// report is left behind either way).
ReportResult WriteReport(const std::filesystem::path& dir, const ReportOptions& options);

}  // namespace dwa3d::sim::report
