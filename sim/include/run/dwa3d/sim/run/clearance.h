// ClearanceProbe: the true distance from the drone's collision geoms to every other geom, each
// physics step (MuJoCo 2.2 has no geom distance query, and the distances its convex collider
// reports for inflated margins are wrong by tens of centimetres away from contact).
//
// The drone's geoms are sampled into probe spheres in the body frame, 1 cm apart: box surfaces
// (also the bounding boxes of the drone's ellipsoids and meshes), capsules as spheres along their
// axis, cylinders as spheres of radius min(r, h/2) filling their core (rims rounded by that
// radius: 4 mm for a prop disc, 2 cm for the LiDAR). Each obstacle geom has an exact point
// distance: plane (one-sided: the solid below its rectangle, finite or not), sphere, capsule, box,
// cylinder, mesh (per triangle); ellipsoids use the lower bound (|p/s| - 1) min(s). The result is
// within about 2 cm of the true distance. Negative values mean penetration.
//
// Reads mjData's geom poses (after mj_step / mj_forward); no MuJoCo state is changed.
// Not thread-safe.
//
// ClearanceMonitor: the same distance every physics step without an exact evaluation at every
// step. The clearance cannot fall by more than the relative motion allows since the last exact
// evaluation: delta = (drone origin displacement) + bound_radius ||R - R0||_F + the largest
// displacement bound of a moving obstacle geom (centre displacement + rbound ||R - R0||_F).
// Between exact evaluations it reports the lower bound c0 - delta (never above the truth), and
// evaluates exactly again once delta exceeds tolerance_m; so it is within 2 tolerance_m of the
// exact value and below it. Where everything was beyond range_m + kFarMargin_m it reports
// range_m until delta could bring something into range.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <utility>
#include <vector>

namespace dwa3d::sim::run {

class ClearanceProbe {
 public:
  // `drone_body`: the root body of the vehicle; every geom in its subtree is the drone.
  ClearanceProbe(const mjModel& model, int drone_body);

  // Minimum distance (m) from the drone to any other geom, at most `range_m` (returned when
  // everything is farther).
  double Clearance(const mjData& data, double range_m) const;
  // The same minimum without culls: every probe against every obstacle (the reference that
  // tests/sim/run/test_clearance.cc compares Clearance with, bit for bit).
  double ClearanceByEveryProbe(const mjData& data, double range_m) const;

  std::size_t probe_count() const { return probes_B_.size(); }
  const mjModel& model() const { return model_; }
  int drone_body() const { return drone_body_; }
  double bound_radius_m() const { return bound_radius_m_; }
  const std::vector<int>& obstacles() const { return obstacles_; }

 private:
  struct Probe {
    Eigen::Vector3d p_B;
    double radius_m;
  };
  // The probes of one drone geom, [begin, end), inside a sphere (centre_B, radius_m) that also
  // holds their radii: a cull that keeps the minimum exact (distances are 1-Lipschitz).
  struct Cluster {
    std::size_t begin = 0, end = 0;
    Eigen::Vector3d centre_B = Eigen::Vector3d::Zero();
    double radius_m = 0.0;
  };
  // Distance from p_W to geom `geom` posed at (c_W, R_W).
  double Distance(int geom, const Eigen::Vector3d& c_W, const Eigen::Matrix3d& R_W,
                  const Eigen::Vector3d& p_W) const;

  const mjModel& model_;
  int drone_body_;
  std::vector<Probe> probes_B_;  // in the drone body's frame
  std::vector<Cluster> clusters_;
  double bound_radius_m_ = 0.0;  // every probe lies within this of the body origin
  std::vector<int> obstacles_;   // geoms that are not the drone's
  // A cull's allowance for rounding: far above it, far below a probe's 1 cm.
  static constexpr double kCullSlack_m = 1e-9;
  // Clearance's scratch: the obstacles by their lower bound, the probes in W, and which clusters'
  // are there.
  mutable std::vector<std::pair<double, int>> order_;
  mutable std::vector<Eigen::Vector3d> probes_W_;
  mutable std::vector<bool> cluster_W_;
};

class ClearanceMonitor {
 public:
  static constexpr double kFarMargin_m = 0.25;
  // `probe` is not owned and must outlive the monitor. tolerance_m 0: exact at every step.
  ClearanceMonitor(const ClearanceProbe& probe, double tolerance_m);

  // The clearance at this step, at most range_m; see the class comment.
  double Sample(const mjData& data, double range_m);

  std::size_t exact_evaluations() const { return exact_; }
  std::size_t samples() const { return samples_; }

 private:
  double MotionBound(const mjData& data) const;
  void Evaluate(const mjData& data, double range_m);

  const ClearanceProbe& probe_;
  double tolerance_m_;
  std::vector<int> moving_;  // obstacle geoms on bodies that move
  bool have_ = false;
  double c0_m_ = 0.0, range0_m_ = 0.0;
  Eigen::Vector3d o0_W_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R0_ = Eigen::Matrix3d::Identity();
  std::vector<Eigen::Vector3d> moving_p0_W_;
  std::vector<Eigen::Matrix3d> moving_R0_;
  std::size_t exact_ = 0, samples_ = 0;
};

}  // namespace dwa3d::sim::run
