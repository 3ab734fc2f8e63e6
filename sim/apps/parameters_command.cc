// dwa3d-sim parameters: the reference of the simulator's own scenario sections, generated from
// their structs' Serialize (param_info.h) as Markdown tables (docs/parameters.md; the planner's
// sections are dwa3d-plan --parameters). Exit 0.
#include <iostream>
#include <string>

#include "commands.h"
#include "dwa3d/param_info.h"
#include "dwa3d/sim/sensors/faults.h"
#include "dwa3d/sim/sensors/lidar.h"
#include "dwa3d/sim/sensors/odometry.h"
#include "dwa3d/sim/sensors/rangefinder.h"
#include "dwa3d/sim/vehicle/disturbances.h"
#include "dwa3d/sim/world/scenario.h"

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
    // In the scenario's order. A list's table describes each of its elements.
    std::cout << Table("The top level", world::Scenario{})
              << "\nBeside these: `name` (required), `description` and `seed` (every random stream "
                 "derives from it).\n\n"
              << Table("`world.arena`", world::Arena{}) << "\n"
              << Table("`start`", world::StartPose{}) << "\n"
              << Table("`sensors.lidar` (also the LiDAR config file of `dwa3d-sim lidar`)",
                       sensors::Os0Config{})
              << "\nBeside these: `beam_metadata`, an Ouster metadata file (its 32 beams).\n\n"
              << Table("`sensors.lidar.faults`", sensors::LidarFaults{}) << "\n"
              << Table("`sensors.lidar.faults.dust[]`", sensors::DustVolume{}) << "\n"
              << Table("`sensors.lidar.faults.outages[]`", sensors::TimeInterval{}) << "\n"
              << Table("`sensors.lidar.faults.reduced_rates[]`", sensors::ReducedRate{}) << "\n"
              << Table("`sensors.rangefinder`", sensors::RangefinderConfig{}) << "\n"
              << Table("`wind`", vehicle::WindConfig{}) << "\n"
              << Table("`wind.gusts[]`", vehicle::DiscreteGust{}) << "\n"
              << Table("`wind.random`", vehicle::RandomGustConfig{}) << "\n"
              << Table("`wind.region`", vehicle::WindRegion{}) << "\n"
              << Table("`localization`", sensors::LocalizationConfig{}) << "\n"
              << Table("`faults.lidar_frozen[]`", sensors::LidarFrozen{}) << "\n"
              << Table("`faults.pose[]`", sensors::PoseFault{}) << "\n"
              << Table("`faults.rangefinder_stuck[]`", sensors::TimeInterval{}) << "\n"
              << Table("`faults.planner_overruns[]`", sensors::PlannerOverrun{}) << "\n"
              << Table("`criteria`", world::Criteria{})
              << "\nBeside these: `avoidance`, a list of `{obstacle: NAME, side: "
                 "over|under|beside|through}`.\n";
    exit_code = 0;
  });
}

}  // namespace dwa3d::sim::apps
