// dwa3d-sim report DIR [--no-figures] [--assets DIR]
// Writes DIR/report/index.html, a static site for a run, suite or sweep folder (report/report.h).
// Exit 0: written; 2: bad input (one line naming the file; nothing written); 3: internal error.
#include <cstdio>
#include <iostream>
#include <string>

#include "commands.h"
#include "dwa3d/sim/report/report.h"

namespace dwa3d::sim::apps {
namespace {

namespace fs = std::filesystem;

struct ReportCliOptions {
  std::string dir;
  bool no_figures = false;
  std::string assets = (fs::path(DWA3D_SOURCE_DIR) / "tools" / "report").string();
};

report::ReportOptions Options(const std::string& assets, bool figures) {
  report::ReportOptions o;
  o.assets_dir = assets;
  o.figures = figures;
  o.figures_script = fs::path(DWA3D_SOURCE_DIR) / "tools" / "figures.py";
  return o;
}

int Report(const ReportCliOptions& o) {
  try {
    const report::ReportResult r = report::WriteReport(o.dir, Options(o.assets, !o.no_figures));
    std::printf("report (%s): %s (%.1f MB)\n", r.kind.c_str(), r.index.string().c_str(),
                static_cast<double>(r.bytes) / 1e6);
    if (!r.notes.empty()) std::printf("  notes: %s\n", r.notes.c_str());
    return 0;
  } catch (const report::ReportInputError& e) {
    std::cerr << "dwa3d-sim report: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dwa3d-sim report: internal error: " << e.what() << "\n";
    return 3;
  }
}

}  // namespace

void WriteReportAtEnd(const std::string& dir, const char* command) {
  try {
    const report::ReportResult r =
        report::WriteReport(dir, Options((fs::path(DWA3D_SOURCE_DIR) / "tools" / "report").string(),
                                         /*figures=*/false));
    std::printf("report: %s\n", r.index.string().c_str());
  } catch (const std::exception& e) {
    std::cerr << "dwa3d-sim " << command << ": report not written: " << e.what() << "\n";
  }
}

void AddReportCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<ReportCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "report", "write DIR/report/index.html: a static site for a run, suite or sweep folder");
  cmd->add_option("dir", options->dir, "run, suite or sweep folder")->required();
  cmd->add_flag("--no-figures", options->no_figures, "a run's page without tools/figures.py");
  cmd->add_option("--assets", options->assets, "the report's front-end (tools/report)")
      ->capture_default_str();
  cmd->callback([options, &exit_code] { exit_code = Report(*options); });
}

}  // namespace dwa3d::sim::apps
