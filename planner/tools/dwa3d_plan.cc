// dwa3d-plan: one DWA-3D planning cycle from a JSON case, without the simulator.
// Prints one JSON object on stdout; bad input exits 2 with one line on stderr and nothing on
// stdout.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "case_io.h"

// NOLINTNEXTLINE(bugprone-exception-escape): CLI11's set-up throws only on a programming error
int main(int argc, char** argv) {
  CLI::App app{"dwa3d-plan: run one DWA-3D planning cycle on a JSON planning case"};
  std::string case_path;
  bool candidates = false;
  bool parameters = false;
  auto* case_option = app.add_option("--case", case_path, "planning case (JSON)");
  app.add_flag("--parameters", parameters,
               "print the reference of every DWA-3D parameter (Markdown, docs/parameters.md)")
      ->excludes(case_option);
  app.add_flag("--candidates", candidates, "also print every evaluated candidate (\"evaluated\")");
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, as every refusal (CLI11's own exit() adds a second).
    std::cerr << "dwa3d-plan: " << e.what() << " (--help lists the options)\n";
    return 2;
  }
  if (parameters) {
    std::cout << dwa3d::io::ParameterReference();
    return 0;
  }
  if (case_path.empty()) {
    std::cerr << "dwa3d-plan: --case is required (--help lists the options)\n";
    return 2;
  }
  try {
    const dwa3d::io::PlanningCase c = dwa3d::io::LoadCase(case_path);
    const dwa3d::OccupancyMap map = dwa3d::io::BuildCaseMap(c.map);
    const dwa3d::Dwa3dPlanner planner(c.params);
    dwa3d::Evaluation evaluation;
    const dwa3d::Decision d =
        planner.Plan(c.pose, c.velocity, c.subgoal_W, map, candidates ? &evaluation : nullptr);
    const auto out =
        dwa3d::io::DecisionToJson(d, dwa3d::Validate(c.params), candidates ? &evaluation : nullptr);
    std::cout << out.dump(2) << "\n";
    return 0;
  } catch (const dwa3d::io::CaseError& e) {
    std::cerr << "dwa3d-plan: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dwa3d-plan: " << case_path << ": " << e.what() << "\n";
    return 2;
  }
}
