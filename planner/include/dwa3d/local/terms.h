// The DWA-3D building blocks, each a pure function tested on its own (as nav2's DWB critics).
// Frames: W (world, z up). Units: metres, seconds, radians. All functions are thread-safe.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <vector>

#include "dwa3d/local/dwa3d_params.h"
#include "dwa3d/types.h"

namespace dwa3d {

// The paper's pose prediction: yaw first, then x, y along the new yaw, z from v_z.
Pose PredictPose(const Pose& x, const Twist& v, double dt_s);

// Integer multiples k * step_size inside [lo, hi] (closed, 1e-9 tolerance), ascending.
std::vector<double> GridValues(double lo, double hi, double step_size);

// Candidate velocities: V_s intersected with V_d around `current`, on the parameter grid. Where
// `current` lies so far outside V_s that they do not meet (a gust), V_s's nearest edge.
// Ordered by v_x, then v_z, then w_z, ascending.
std::vector<Twist> CandidateVelocities(const Twist& current, const Dwa3dParams& p);

// Head_psi = 1 - |wrap(atan2(y_g - y', x_g - x') - yaw')| / pi, in [0, 1].
double HeadingYaw(const Pose& predicted, const Eigen::Vector3d& goal_W);

// Head_z = 1 - dz / max_dz, 1 when max_dz is 0. dz = |z_g - z'|.
double HeadingZ(double dz, double max_dz);

// theta_beam = atan2(v_z, v_x), 0 when both are 0.
double BeamElevation(const Twist& v);

// L_ij = r_search * rho_psi_i * rho_theta_j, with rho = 1 - lambda * |angle| / angle_max
// (rho = 1 when angle_max is 0).
double BeamRayLength(double psi_i, double theta_j, const Dwa3dParams& p);

// The beam's ray offsets psi_i in [-psi_max, psi_max] (step delta_psi, both ends included);
// likewise theta_j.
std::vector<double> BeamAngles(double max_rad, double step_rad);

// Distance to the first obstacle along a unit ray from origin_W, at most max_length_m; returns a
// negative number when the ray meets nothing within max_length_m.
using RayCastFn = std::function<double(const Eigen::Vector3d& origin_W,
                                       const Eigen::Vector3d& dir_W, double max_length_m)>;

// Distance from p_W to the centre of the nearest obstacle voxel when it is below max_m; any value
// >= max_m (+inf) otherwise. V_a's closest obstacle (Dwa3dParams::d_col_nearest).
using NearestFn = std::function<double(const Eigen::Vector3d& p_W, double max_m)>;

struct BeamResult {
  double dist_min_m = 0.0;  // starts at r_search; only rays that meet something lower it
  std::size_t rays_cast = 0;
  std::size_t rays_hit = 0;
};

// Algorithm "Distance term evaluation": casts the beam from the predicted pose, oriented by the
// predicted yaw and by theta_beam of the command.
BeamResult CastBeam(const Pose& predicted, const Twist& v, const Dwa3dParams& p,
                    const RayCastFn& cast);

// One ray of a beam and what it met, for display and inspection.
struct BeamRay {
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d dir_W = Eigen::Vector3d::UnitX();  // unit
  double length_m = 0.0;                             // L_ij
  double hit_m = -1.0;                               // distance to what it met; < 0: nothing
};

// The rays CastBeam casts (same order, same cast), each with its result.
std::vector<BeamRay> BeamRays(const Pose& predicted, const Twist& v, const Dwa3dParams& p,
                              const RayCastFn& cast);

// Not in the paper (see Dwa3dParams::swept_check): the body, an upright cylinder of radius
// R_drone and height H_drone, swept for prediction_dt_s along the arc that `v` flies from `from`
// (yaw turning while it moves, as the vehicle does; the yaw-first model of PredictPose is
// optimistic when turning away from an obstacle beside the drone). The arc is cut into chords of
// at most kSweepChord_s. Along each chord, lines parallel to it through a lattice over the body's
// silhouette (at most swept_spacing_m apart) are cast from where they leave the body for the
// chord's length: what the body newly covers, its front at the end included, and not what it
// covers already. `clear` when no ray meets anything; stops at the first hit.
inline constexpr double kSweepChord_s = 0.25;
struct SweepResult {
  bool clear = true;
  std::size_t rays_cast = 0;
};
SweepResult CastSweep(const Pose& from, const Twist& v, const Dwa3dParams& p,
                      const RayCastFn& cast);

// Dist = max(0, (dist_min - R_drone) / (r_search - R_drone)).
double DistanceTerm(double dist_min_m, const Dwa3dParams& p);

// V_a: sqrt(v_x^2 + v_z^2) <= sqrt(2 * d_col * a_max), a_max = min(a_max_x_mps2,
// a_max_z_mps2), from dist_min_m, the distance to the closest obstacle: d_col = max(0,
// dist_min_m - R_drone) with d_col_from_body, dist_min_m itself without.
bool Admissible(const Twist& v, double dist_min_m, const Dwa3dParams& p);
// How far V_a's d_col needs measuring for v: an obstacle this far or farther (R_drone with
// d_col_from_body, plus v's braking distance |v|^2 / (2 a_max), plus 1 cm) cannot make it
// inadmissible.
double DColReach(const Twist& v, const Dwa3dParams& p);

// Not in the paper (Dwa3dParams::predict_motion): the least horizontal clearance between the
// body (cylinder r_drone_m x h_drone_m) flying command v from `pose` and the moving obstacles,
// each where it will be at the same time, over MotionHorizon(p) at steps of control_period_s
// (from one step on). The body follows PredictPose up to prediction_dt_s, then flies straight
// on along the predicted heading at v (the beam's line). Obstacles that do not overlap the body
// vertically at a step do not count there. +inf when none counts; <= 0 means contact.
double MovingClearance(const Pose& pose, const Twist& v, const std::vector<MovingObstacle>& movers,
                       const Dwa3dParams& p);
// The same for the body that flies v for one control period, then brakes to a stop along its
// heading at min(a_max_x, a_max_z) and stays there: whether it can still stop clear of them.
double StoppingClearance(const Pose& pose, const Twist& v,
                         const std::vector<MovingObstacle>& movers, const Dwa3dParams& p);
// prediction_dt_s + r_search_m / v_max_x_mps: the time to reach the predicted pose and fly the
// beam's reach from it at full speed.
double MotionHorizon(const Dwa3dParams& p);

// Vel = v_x / v_max_x_mps if k_z > k_psi, or if k_psi > k_z and Head_psi > 0.5; otherwise 0.
double VelocityTerm(const Twist& v, double head_psi, const Dwa3dParams& p);

// G = alpha * (k_psi * Head_psi + k_z * Head_z) + beta * Dist + gamma * Vel.
double Objective(double head_psi, double head_z, double dist, double vel, const Dwa3dParams& p);

}  // namespace dwa3d
