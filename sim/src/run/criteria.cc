#include "dwa3d/sim/run/criteria.h"

#include <cmath>
#include <cstring>

namespace dwa3d::sim::run {

const char* ToString(Avoidance a) {
  switch (a) {
    case Avoidance::kNone:
      return "none";
    case Avoidance::kOver:
      return "over";
    case Avoidance::kUnder:
      return "under";
    case Avoidance::kBeside:
      return "beside";
    case Avoidance::kThrough:
      return "through";
  }
  return "?";
}

Avoidance ObservedAvoidance(const RunResult& r, const Eigen::AlignedBox3d& box, double half_h) {
  bool above_footprint = false, all_over = true, all_under = true, inside = false;
  // Beside: the drone was on both sides of the obstacle along x or y, never over its footprint.
  bool below_x = false, beyond_x = false, below_y = false, beyond_y = false;
  for (const TrajectorySample& s : r.trajectory) {
    const Eigen::Vector3d& p = s.truth.p_W;
    below_x = below_x || p.x() < box.min().x();
    beyond_x = beyond_x || p.x() > box.max().x();
    below_y = below_y || p.y() < box.min().y();
    beyond_y = beyond_y || p.y() > box.max().y();
    const bool in_footprint = p.x() >= box.min().x() && p.x() <= box.max().x() &&
                              p.y() >= box.min().y() && p.y() <= box.max().y();
    if (!in_footprint) continue;
    inside = inside || (p.z() >= box.min().z() && p.z() <= box.max().z());
    above_footprint = true;
    all_over = all_over && p.z() - half_h > box.max().z();
    all_under = all_under && p.z() + half_h < box.min().z();
  }
  const bool crossed = (below_x && beyond_x) || (below_y && beyond_y);
  if (inside && crossed) return Avoidance::kThrough;
  if (above_footprint)
    return all_over ? Avoidance::kOver : all_under ? Avoidance::kUnder : Avoidance::kNone;
  return crossed ? Avoidance::kBeside : Avoidance::kNone;
}

Verdict Judge(const PassCriteria& c, const RunResult& r) {
  Verdict v;
  if (r.outcome != c.outcome) {
    v.failures.push_back(std::string("outcome ") + ToString(r.outcome) + ": " + r.reason +
                         (c.outcome == Outcome::kSuccess
                              ? std::string()
                              : std::string(" (expected ") + ToString(c.outcome) + ")"));
  }
  const bool success = r.outcome == Outcome::kSuccess && c.outcome == Outcome::kSuccess;
  if (success && c.last_goal_W && !r.trajectory.empty()) {
    const double d = (r.trajectory.back().truth.p_W - *c.last_goal_W).norm();
    if (d > c.goal_radius_m) {
      v.failures.push_back("ended " + std::to_string(d) + " m from the goal (radius " +
                           std::to_string(c.goal_radius_m) + " m)");
    }
  }
  if (c.no_collision && r.contacts > 0) v.failures.push_back("the drone touched an obstacle");
  if (r.min_clearance_m < c.min_clearance_m) {
    v.failures.push_back("minimum clearance " + std::to_string(r.min_clearance_m) + " m < " +
                         std::to_string(c.min_clearance_m) + " m");
  }
  if (success && r.time_to_goal_s > c.time_limit_s) {
    v.failures.push_back("time to goal " + std::to_string(r.time_to_goal_s) + " s > " +
                         std::to_string(c.time_limit_s) + " s");
  }
  for (const PassCriteria::AvoidanceCheck& a : c.avoidance) {
    if (!a.box_W) {
      v.observed.push_back(Avoidance::kNone);
      v.failures.push_back("no obstacle '" + a.obstacle + "' to judge the avoidance of");
      continue;
    }
    v.observed.push_back(ObservedAvoidance(r, *a.box_W, c.drone_half_height_m));
    if (v.observed.back() != a.expected) {
      v.failures.push_back(std::string("expected to pass ") + ToString(a.expected) + " " +
                           a.obstacle + ", flew " + ToString(v.observed.back()));
    }
  }
  v.pass = v.failures.empty();
  return v;
}

std::optional<Eigen::AlignedBox3d> GeomBox_W(const mjModel& m, const mjData& d,
                                             const std::string& name) {
  std::optional<Eigen::AlignedBox3d> box;
  for (int g = 0; g < m.ngeom; ++g) {
    const char* n = mj_id2name(&m, mjOBJ_GEOM, g);
    if (!n) continue;
    const std::string s(n);
    if (s != name && s.rfind(name + "_", 0) != 0) continue;
    // Half extents of the geom's bounding box in W: |R| * aabb half sizes (MuJoCo 2.2 has
    // geom_rbound only, so use the type's own extents).
    const mjtNum* size = m.geom_size + 3 * g;
    Eigen::Vector3d half;
    switch (m.geom_type[g]) {
      case mjGEOM_SPHERE:
        half.setConstant(size[0]);
        break;
      case mjGEOM_CAPSULE:
        half = Eigen::Vector3d(size[0], size[0], size[0] + size[1]);
        break;
      case mjGEOM_CYLINDER:
        half = Eigen::Vector3d(size[0], size[0], size[1]);
        break;
      case mjGEOM_BOX:
      case mjGEOM_ELLIPSOID:
        half = Eigen::Vector3d(size[0], size[1], size[2]);
        break;
      default:
        half.setConstant(m.geom_rbound[g]);
    }
    Eigen::Matrix3d R;
    const mjtNum* x = d.geom_xmat + 9 * g;
    R << x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8];
    const Eigen::Vector3d c(d.geom_xpos[3 * g], d.geom_xpos[3 * g + 1], d.geom_xpos[3 * g + 2]);
    const Eigen::Vector3d e = R.cwiseAbs() * half;
    const Eigen::AlignedBox3d b(c - e, c + e);
    box = box ? box->merged(b) : b;
  }
  return box;
}

}  // namespace dwa3d::sim::run
