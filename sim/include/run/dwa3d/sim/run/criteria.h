// Pass/fail of a finished run against a scenario's criteria, and the avoidance actually flown
// around a named obstacle (over, under, beside, through), judged from the true trajectory.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "dwa3d/sim/run/simulation.h"

namespace dwa3d::sim::run {

enum class Avoidance { kNone, kOver, kUnder, kBeside, kThrough };
const char* ToString(Avoidance a);

struct PassCriteria {
  Outcome outcome = Outcome::kSuccess;  // the run must end so; goal and time apply to a success
  double goal_radius_m = 0.3;           // the run must end this close to the last goal
  std::optional<Eigen::Vector3d> last_goal_W;
  bool no_collision = true;
  double min_clearance_m = 0.0;
  double time_limit_s = 120.0;  // to the last goal, from the start of navigation
  struct AvoidanceCheck {
    std::string obstacle;
    Avoidance expected = Avoidance::kBeside;
    std::optional<Eigen::AlignedBox3d> box_W;  // the obstacle's; a check without one fails
  };
  std::vector<AvoidanceCheck> avoidance;
  double drone_half_height_m = 0.15;  // body origin to the drone's bottom / top
};

struct Verdict {
  bool pass = false;
  std::vector<std::string> failures;  // one line per criterion not met
  std::vector<Avoidance> observed;    // per criteria.avoidance entry
};

// Through: the drone's centre entered the obstacle's bounding box (a ring, a window's frame) and
// it was on both sides of the box along one axis. Otherwise over: above the obstacle's footprint
// the drone's bottom stayed above its top (and it was above the footprint at some time); under: its
// top stayed below the obstacle's bottom there; beside: it never was above or below the footprint;
// none: it never came near.
Avoidance ObservedAvoidance(const RunResult& r, const Eigen::AlignedBox3d& box_W,
                            double drone_half_height_m);

Verdict Judge(const PassCriteria& criteria, const RunResult& r);

// World box around every geom whose name is `name` or starts with `name` + "_" (multi-geom
// obstacles), at the poses in `data` (after mj_forward). nullopt when there is none.
std::optional<Eigen::AlignedBox3d> GeomBox_W(const mjModel& model, const mjData& data,
                                             const std::string& name);

}  // namespace dwa3d::sim::run
