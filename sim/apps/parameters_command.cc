// dwa3d-sim parameters: the reference of the simulator's own scenario sections, generated from
// their structs' Serialize (param_info.h) as Markdown tables (docs/parameters.md; the planner's
// sections are dwa3d-plan --parameters). Exit 0.
#include <iostream>
#include <string>

#include "commands.h"
#include "dwa3d/param_info.h"
#include "dwa3d/sim/sensors/odometry.h"

namespace dwa3d::sim::apps {
namespace {

template <class Params>
std::string Table(const std::string& heading, Params params) {
  MarkdownRows rows;
  params.Serialize(&rows);
  return "### " + heading +
         "\n\n| key | unit | default | range | meaning |\n|---|---|---|---|---|\n" + rows.rows;
}

}  // namespace

void AddParametersCommand(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "parameters", "print the reference of the simulator's scenario sections (Markdown)");
  cmd->callback([&exit_code] {
    std::cout << Table("`localization` (scenario)", sensors::LocalizationConfig{});
    exit_code = 0;
  });
}

}  // namespace dwa3d::sim::apps
