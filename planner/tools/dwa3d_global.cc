// dwa3d-global: one global plan (naive, RRT*, size-aware RRT*) from a JSON case, without the
// simulator. Prints one JSON object on stdout, status "ok" or "no_path" (exit 0 for both); bad
// input exits 2 with one line on stderr and nothing on stdout.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "case_io.h"

// NOLINTNEXTLINE(bugprone-exception-escape): CLI11's set-up throws only on a programming error
int main(int argc, char** argv) {
  CLI::App app{"dwa3d-global: plan one global path on a JSON case"};
  std::string case_path;
  bool no_timing = false;
  app.add_option("--case", case_path, "global planning case (JSON)")->required();
  app.add_flag("--no-timing", no_timing,
               "leave out planning_time_s (wall-clock), so that reruns are byte-identical");
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, as every refusal (CLI11's own exit() adds a second).
    std::cerr << "dwa3d-global: " << e.what() << " (--help lists the options)\n";
    return 2;
  }
  try {
    const dwa3d::io::GlobalCase c = dwa3d::io::LoadGlobalCase(case_path);
    dwa3d::SeedOmpl(c.planner.seed);  // before any OMPL object exists
    const dwa3d::OccupancyMap map = dwa3d::io::BuildCaseMap(c.map);
    const auto planner = dwa3d::MakeGlobalPlanner(c.planner);
    const dwa3d::GlobalPath path = planner->Plan(map, c.start_W, c.goal_W);
    if (path.ended_by == dwa3d::Termination::kTimeLimit) {
      // The wall clock chose this path: say so (the output's "ended_by" says it too).
      std::cerr << "dwa3d-global: warning: " << case_path << ": planner.time_limit_s ("
                << c.planner.time_limit_s << " s of wall-clock time) ended the search after "
                << path.iterations << " iterations"
                << (c.planner.max_iterations > 0
                        ? " of max_iterations " + std::to_string(c.planner.max_iterations)
                        : std::string())
                << ": another run may give another path\n";
    }
    std::cout << dwa3d::io::GlobalPathToJson(path, !no_timing).dump(2) << "\n";
    return 0;
  } catch (const dwa3d::io::CaseError& e) {
    std::cerr << "dwa3d-global: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dwa3d-global: " << case_path << ": " << e.what() << "\n";
    return 2;
  }
}
