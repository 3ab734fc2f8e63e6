// Subcommands of dwa3d-sim. Each Add*Command registers its subcommand on `app`; when that
// subcommand runs, its callback stores the process exit code in `exit_code` (0 success,
// 1 a run that failed its criteria, 2 bad input).
#pragma once

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>

namespace dwa3d::sim::world {
struct Scenario;
}  // namespace dwa3d::sim::world

namespace dwa3d::sim::apps {

// One line for stderr: MuJoCo's and CLI11's messages may span several.
inline std::string OneLine(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (char& c : s) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  return s;
}

// --seed's check: digits only, at most 2^64 - 1 (CLI11 alone wraps "-1" and saturates past 2^64).
inline CLI::Validator SeedText() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
        if (text.empty() || text[0] == '-' || text[0] == '+' || r.ec != std::errc() ||
            r.ptr != text.data() + text.size()) {
          return "must be an integer in [0, 2^64 - 1], got '" + text + "'";
        }
        return std::string();
      },
      "SEED");
}

// A finite number check for options CLI11 would take as nan or inf.
inline CLI::Validator FiniteNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0;
        const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
        if (r.ec != std::errc() || r.ptr != text.data() + text.size() || !std::isfinite(v)) {
          return "must be a finite number, got '" + text + "'";
        }
        return std::string();
      },
      "NUMBER");
}

void AddFlyCommand(CLI::App& app, int& exit_code);
void AddLidarCommand(CLI::App& app, int& exit_code);
void AddRunCommand(CLI::App& app, int& exit_code);
void AddRenderCommand(CLI::App& app, int& exit_code);
void AddSuiteCommand(CLI::App& app, int& exit_code);
void AddSweepCommand(CLI::App& app, int& exit_code);
void AddMergeCommand(CLI::App& app, int& exit_code);
void AddReportCommand(CLI::App& app, int& exit_code);
void AddParametersCommand(CLI::App& app, int& exit_code);
// The report step at the end of suite and sweep: writes DIR/report (report/report.h) and says
// where on stdout; a failure is one line on stderr and never changes the caller's exit code.
void WriteReportAtEnd(const std::string& dir, const char* command);
// Where a MuJoCo error compiling the scenario's world comes from, as one stderr line: the
// vehicle (compiled alone), the MJCF include (the world compiles without it), a mesh (named in
// the message), else the world (run_command.cc).
// The default vehicle model, hexarotor_f550.xml: first where an installed dwa3d-sim has it,
// <exe_dir>/../share/dwa3d/models/ (the program from /proc/self/exe), then in the source tree
// it was built from (DWA3D_SOURCE_DIR/models/). Throws std::runtime_error naming the places tried.
std::string DefaultVehicleModel();
// Sets *model to DefaultVehicleModel() unless `option` was given on `cmd`. False, after printing
// "dwa3d-sim <command>: <reason>" on stderr, when there is none (the caller exits 2).
bool DefaultModelUnlessGiven(const CLI::App& cmd, const char* option, const char* command,
                             std::string* model);
// "file:line: key: <problem>: <what>" for an error about the built world: the key is the MJCF
// include, a mesh obstacle's file or the world; --vehicle when MuJoCo refuses that file alone.
std::string LocateWorldError(const world::Scenario& scenario, const std::string& vehicle,
                             const std::string& what,
                             const std::string& problem = "MuJoCo cannot load the world");

}  // namespace dwa3d::sim::apps
