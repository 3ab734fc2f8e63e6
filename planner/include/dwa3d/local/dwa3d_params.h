// Dwa3dParams: every DWA-3D parameter, with the defaults of the paper's Table "Main DWA
// parameters summary" (lateral-avoidance preset). SI units: metres, seconds, radians.
#pragma once

#include <string>
#include <vector>

namespace dwa3d {

inline constexpr double kDegToRad = 0.017453292519943295;

// How Dwa3dPlanner::plan(..., const OccupancyMap&, ...) casts its rays. Both give the same
// decision and evaluation record, bit for bit (tests/planner/test_dense_cast.cc).
enum class CastBackend {
  kDense,    // BlockedGrid: a dense bitset of the map around the vehicle, filled once per plan()
  kOctomap,  // OccupancyMap::castRay per ray (an OcTree search per voxel): the reference
};
const char* ToString(CastBackend b);                               // "dense", "octomap"
bool ParseCastBackend(const std::string& text, CastBackend* out);  // false for other text

struct Dwa3dParams {
  // Objective weights, alpha + beta + gamma = 1.
  double alpha = 0.3;  // heading
  double beta = 0.6;   // distance
  double gamma = 0.1;  // velocity
  // Avoidance preference, k_psi + k_z = 1. k_z > k_psi: lateral avoidance (default).
  double k_psi = 0.2;
  double k_z = 0.8;

  double control_period_s = 0.1;  // T
  double prediction_dt_s = 1.0;   // the paper's Delta t for the pose prediction (10 T)
  // Horizon of the dynamic window V_d: velocities reachable within this time. The authors' code
  // and the original DWA use T; the paper's equation writes Delta t.
  double window_horizon_s = 0.1;

  // Distance term beam.
  double r_search_m = 1.5;
  double lambda_psi = 0.5;
  double lambda_theta = 0.75;
  double psi_max_beam_rad = 90.0 * kDegToRad;
  double theta_max_beam_rad = 90.0 * kDegToRad;
  double delta_psi_rad = 10.0 * kDegToRad;
  double delta_theta_rad = 10.0 * kDegToRad;

  // Discretisation of the search space.
  double v_step_x = 0.05;             // m/s
  double v_step_z = 0.05;             // m/s
  double w_step_z = 2.5 * kDegToRad;  // rad/s

  // Limits (V_s) and accelerations (V_d).
  double v_max_x = 0.3;                    // m/s
  double v_max_z = 0.3;                    // m/s
  double w_max_z = 45.0 * kDegToRad;       // rad/s
  double a_max_x = 1.0;                    // m/s^2
  double a_max_z = 1.0;                    // m/s^2
  double w_acc_max_z = 100.0 * kDegToRad;  // rad/s^2

  double r_drone_m = 0.4;           // radius of the vehicle
  double h_drone_m = 0.3;           // height of the vehicle
  bool unknown_is_obstacle = true;  // the paper treats unknown voxels as obstacles

  // Not in the paper: a candidate is admissible only if the body, swept along the arc the
  // command flies for prediction_dt_s, meets nothing (CastSweep). The paper's beam looks only
  // from the predicted pose, forward: an obstacle the drone passes within prediction_dt_s,
  // beside it and behind the predicted pose, is never seen (docs/decisions.md, "Swept body").
  bool swept_check = true;
  double swept_spacing_m = 0.1;  // ray lattice spacing; at most the map's voxel size

  // Not in the paper: how rays are cast on an OccupancyMap (same results, different speed).
  CastBackend cast_backend = CastBackend::kDense;

  // The Table's two avoidance presets (all other values as the defaults).
  static Dwa3dParams Lateral();   // k_psi 0.2, k_z 0.8
  static Dwa3dParams Vertical();  // k_psi 0.8, k_z 0.2
};

struct ValidationReport {
  std::vector<std::string> errors;    // hard errors: "<field>: <reason>"
  std::vector<std::string> warnings;  // Appendix A and Table inequalities not met, each named
  bool ok() const { return errors.empty(); }
};

// Hard errors: non-finite values, values outside the Table's ranges, weights not summing to 1
// (within 1e-6). Warnings: the Appendix A inequalities and the Table's r_search restrictions.
ValidationReport Validate(const Dwa3dParams& p);

}  // namespace dwa3d
