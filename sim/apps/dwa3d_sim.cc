// dwa3d-sim: the simulator's command line. Usage errors exit 2.
#include <iostream>
#include <string>

#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"dwa3d-sim: software-in-the-loop testbed for the DWA-3D planner"};
  app.require_subcommand(1);
  int exit_code = 0;
  dwa3d::sim::apps::AddFlyCommand(app, exit_code);
  dwa3d::sim::apps::AddLidarCommand(app, exit_code);
  dwa3d::sim::apps::AddRunCommand(app, exit_code);
  dwa3d::sim::apps::AddRenderCommand(app, exit_code);
  dwa3d::sim::apps::AddSuiteCommand(app, exit_code);
  dwa3d::sim::apps::AddSweepCommand(app, exit_code);
  dwa3d::sim::apps::AddMergeCommand(app, exit_code);
  dwa3d::sim::apps::AddReportCommand(app, exit_code);
  dwa3d::sim::apps::AddParametersCommand(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    // One line (CLI11's own adds "Run with --help for more information.").
    std::string what = e.what();
    for (char& c : what) {
      if (c == '\n') c = ' ';
    }
    std::cerr << "dwa3d-sim: " << what << " (see --help)\n";
    return 2;
  }
  return exit_code;
}
