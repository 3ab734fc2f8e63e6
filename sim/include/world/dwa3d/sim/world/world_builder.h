// Scenario -> MJCF world, and Scenario -> the closed-loop runner's configuration.
//
// The world document includes the vehicle model (which brings <option>, <visual>, the defaults
// and the `ground` plane at z = 0) and adds, in W:
//   - each static obstacle as a static body named after it: a single-geom obstacle's geom has
//     the obstacle's name; multi-geom ones (ring: capsules, room: boxes) are "<name>_<k>";
//   - each moving obstacle as a mocap body and geom named after it, at its first waypoint;
//   - the arena shell: body "arena", geoms "arena_+x", "arena_-x", "arena_+y", "arena_-y",
//     "arena_ceiling" (tunnel: no x walls), outside the arena volume;
//   - the scenario's optional MJCF include;
//   - <size nconmax njmax>: room for every drone geom touching every world geom at once (even
//     with 2 m contact margins on the drone, as a test checks).
#pragma once

#include <filesystem>
#include <string>

#include "dwa3d/sim/run/criteria.h"
#include "dwa3d/sim/run/simulation.h"
#include "dwa3d/sim/world/scenario.h"

namespace dwa3d::sim::world {

// A complete MJCF document, loadable from any folder (LoadModelFile or LoadModelString): the
// vehicle model and the scenario's include are referenced by their absolute paths (written as
// "../" x 48 + the path, since MuJoCo 2.2 prepends the model's folder to <include> paths), meshes
// by absolute paths. Relative asset paths inside an included file resolve against the folder
// the world is loaded from (MuJoCo's rule). Throws ScenarioError when the vehicle file is missing.
std::string BuildWorldMjcf(const Scenario& scenario,
                           const std::filesystem::path& vehicle_model_file);

// The runner's configuration for `scenario` flown in `world_mjcf_file` (from BuildWorldMjcf):
// start pose, goals, navigator (bounds = the arena, seed = the scenario seed), vehicle (controller
// rate, wind), lidar, seed, time limit, navigator period = dwa.control_period_s.
run::SimulationConfig ToSimulationConfig(const Scenario& scenario,
                                         const std::filesystem::path& world_mjcf_file);

// The criteria (each avoidance check's box_W is left empty: run::GeomBox_W finds the named
// obstacle in the compiled world; drone half height = dwa.h_drone_m / 2).
run::PassCriteria ToPassCriteria(const Scenario& scenario);

// What MuJoCo 2.2 cannot read in an MJCF file that it would otherwise take (the vehicle model,
// world.mjcf_include): "line N: file=\"X\": ..." for a file attribute shorter than 3
// characters (its parser throws std::out_of_range out of mj_loadXML and leaks its model, found
// by fuzz_mjcf_include; docs/hardening.md). "" when there is none or the file cannot be read
// (MuJoCo then says why).
std::string MjcfFileProblem(const std::filesystem::path& mjcf_file);

// `text` with &, <, > and " escaped for an XML attribute value.
std::string XmlEscape(const std::string& text);

}  // namespace dwa3d::sim::world
