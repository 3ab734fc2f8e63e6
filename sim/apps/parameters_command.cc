// dwa3d-sim parameters: the reference of the simulator's own scenario sections, generated from
// their structs' Serialize (param_info.h) as Markdown tables (docs/parameters.md; the planner's
// sections are dwa3d-plan --parameters). Exit 0.
#include <iostream>
#include <string>

#include "commands.h"
#include "dwa3d/param_info.h"
#include "dwa3d/sim/render/render_config.h"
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

// One table per obstacle type: each reads only its own keys.
std::string ObstacleTables() {
  std::string out;
  for (world::ObstacleType type : EnumValues<world::ObstacleType>::kAll) {
    world::Obstacle o;
    o.type = type;
    out += Table(std::string("`world.obstacles[]`, `type: ") + ToString(type) + "`", o) + "\n";
  }
  return out;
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
              << ObstacleTables()
              << Table(
                     "`world.moving_obstacles[]` (a cylinder; a box has `size_m` instead of "
                     "`radius_m` and `height_m`, a sphere no `height_m`)",
                     world::MovingObstacle{})
              << "\nBeside these: `world.mjcf_include`, an MJCF file of more bodies and geoms.\n\n"
              << Table("`world.cameras[]`", world::NamedCamera{}) << "\n"
              << Table("`start`", world::StartPose{})
              << "\n### `mission`\n\n`goals_W`: the goals in W, in order (required; `goal_W`: "
                 "one goal).\n\n"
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
              << Table("`faults.odometry_z_drift[]`", sensors::OdometryZDrift{}) << "\n"
              << Table("`faults.rangefinder_stuck[]`", sensors::TimeInterval{}) << "\n"
              << Table("`faults.planner_overruns[]`", sensors::PlannerOverrun{}) << "\n"
              << Table("`vehicle`", world::VehicleOptions{}) << "\n"
              << Table("`criteria`", world::Criteria{}) << "\n"
              << Table("`criteria.avoidance[]`", world::ExpectedAvoidance{}) << "\n"
              << Table("`snapshots`", render::SnapshotConfig{}) << "\n"
              << Table("`snapshots.overlays`", render::OverlayToggles{}) << "\n"
              << Table("`video`", render::VideoConfig{}) << "\n"
              << Table("`video.overlays`", render::VideoConfig{}.overlays);
    exit_code = 0;
  });
}

}  // namespace dwa3d::sim::apps
