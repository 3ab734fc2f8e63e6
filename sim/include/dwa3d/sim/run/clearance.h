// ClearanceProbe: the true distance from the drone's collision geoms to every other geom, each
// physics step (MuJoCo 2.2 has no geom distance query, and the distances its convex collider
// reports for inflated margins are wrong by tens of centimetres away from contact).
//
// The drone's geoms are sampled into probe spheres in the body frame, 1 cm apart: box surfaces
// (also the bounding boxes of the drone's ellipsoids and meshes), capsules as spheres along their
// axis, cylinders as spheres of radius min(r, h/2) filling their core (rims rounded by that
// radius: 4 mm for a prop disc, 2 cm for the LiDAR). Each obstacle geom has an exact point
// distance: plane (one-sided, finite or not), sphere, capsule, box, cylinder, mesh (per
// triangle); ellipsoids use the lower bound (|p/s| - 1) min(s). The result is within about 2 cm
// of the true distance. Negative values mean penetration.
//
// Reads mjData's geom poses (after mj_step / mj_forward); no MuJoCo state is changed.
// Not thread-safe.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <vector>

namespace dwa3d::sim::run {

class ClearanceProbe {
 public:
  // `drone_body`: the root body of the vehicle; every geom in its subtree is the drone.
  ClearanceProbe(const mjModel& model, int drone_body);

  // Minimum distance (m) from the drone to any other geom, at most `range_m` (returned when
  // everything is farther).
  double Clearance(const mjData& data, double range_m) const;

  std::size_t probe_count() const { return probes_B_.size(); }

 private:
  struct Probe {
    Eigen::Vector3d p_B;
    double radius_m;
  };
  double Distance(const mjData& data, int geom, const Eigen::Vector3d& p_W) const;

  const mjModel& model_;
  int drone_body_;
  std::vector<Probe> probes_B_;  // in the drone body's frame
  double bound_radius_m_ = 0.0;  // every probe lies within this of the body origin
  std::vector<int> obstacles_;   // geoms that are not the drone's
};

}  // namespace dwa3d::sim::run
