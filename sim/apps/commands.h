// Subcommands of dwa3d-sim. Each Add*Command registers its subcommand on `app`; when that
// subcommand runs, its callback stores the process exit code in `exit_code` (0 success,
// 1 a run that failed its criteria, 2 bad input).
#pragma once

#include <CLI/CLI.hpp>

namespace dwa3d::sim::apps {

void AddFlyCommand(CLI::App& app, int& exit_code);
void AddLidarCommand(CLI::App& app, int& exit_code);
void AddRunCommand(CLI::App& app, int& exit_code);
void AddRenderCommand(CLI::App& app, int& exit_code);
void AddSuiteCommand(CLI::App& app, int& exit_code);
void AddSweepCommand(CLI::App& app, int& exit_code);
void AddMergeCommand(CLI::App& app, int& exit_code);
void AddReportCommand(CLI::App& app, int& exit_code);
// The report step at the end of suite and sweep: writes DIR/report (report/report.h) and says
// where on stdout; a failure is one line on stderr and never changes the caller's exit code.
void WriteReportAtEnd(const std::string& dir, const char* command);
// Test only (hidden): crashes or hangs on purpose, for the sweep tests.
void AddTestFaultCommand(CLI::App& app, int& exit_code);

}  // namespace dwa3d::sim::apps
