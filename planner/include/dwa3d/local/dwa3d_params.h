// Dwa3dParams: every DWA-3D parameter, with the defaults of the paper's Table "Main DWA
// parameters summary" (lateral-avoidance preset). SI units: metres, seconds, radians; each name
// carries its unit (Serialize below: the one list of keys, units, ranges and meanings).
#pragma once

#include <string>
#include <vector>

#include "dwa3d/param_info.h"
#include "dwa3d/validation.h"

namespace dwa3d {

inline constexpr double kDegToRad = 0.017453292519943295;

// How Dwa3dPlanner::Plan(..., const OccupancyMap&, ...) casts its rays. Both give the same
// decision and evaluation record, bit for bit (tests/planner/test_dense_cast.cc).
enum class CastBackend {
  kDense,    // BlockedGrid: a dense bitset of the map around the vehicle, filled once per Plan()
  kOctomap,  // OccupancyMap::CastRay per ray (an OcTree search per voxel): the reference
};
const char* ToString(CastBackend b);                               // "dense", "octomap"
bool ParseCastBackend(const std::string& text, CastBackend* out);  // false for other text

template <>
struct EnumValues<CastBackend> {
  static constexpr CastBackend kAll[] = {CastBackend::kDense, CastBackend::kOctomap};
};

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
  double v_step_x_mps = 0.05;
  double v_step_z_mps = 0.05;
  double w_step_z_radps = 2.5 * kDegToRad;

  // Limits (V_s) and accelerations (V_d).
  double v_max_x_mps = 0.3;
  double v_max_z_mps = 0.3;
  double w_max_z_radps = 45.0 * kDegToRad;
  double a_max_x_mps2 = 1.0;
  double a_max_z_mps2 = 1.0;
  double w_acc_max_z_radps2 = 100.0 * kDegToRad;

  double r_drone_m = 0.4;           // radius of the vehicle
  double h_drone_m = 0.3;           // height of the vehicle
  bool unknown_is_obstacle = true;  // the paper treats unknown voxels as obstacles

  // Not in the paper: a candidate is admissible only if the body, swept along the arc the
  // command flies for prediction_dt_s, meets nothing (CastSweep). The paper's beam looks only
  // from the predicted pose, forward: an obstacle the drone passes within prediction_dt_s,
  // beside it and behind the predicted pose, is never seen (docs/decisions.md, "Swept body").
  bool swept_check = true;
  double swept_spacing_m = 0.1;  // ray lattice spacing; at most the map's voxel size

  // Not in the paper: a velocity farther outside V_s than the window reaches (a gust, an
  // overshoot) gets V_s's nearest edge; false: V_d and V_s as printed, whose intersection is
  // then empty.
  bool vs_nearest_edge = true;
  // Not in the paper: with nothing admissible, the command is a stop and the vehicle's
  // controller brakes; false: the window's command nearest a stop (each component).
  bool brake_to_stop = true;
  // Not in the paper: V_a's d_col is the closest obstacle's distance less r_drone, the clearance
  // of the body; false: the paper's "euclidean distance from the predicted drone position to its
  // closest obstacle" itself.
  bool d_col_from_body = true;
  // V_a's d_col is measured to the closest obstacle in any direction: the nearest occupied
  // voxel's centre to the predicted position, or the beam's closest hit when nearer (the paper's
  // "euclidean distance from the predicted drone position to its closest obstacle"; unknown space
  // counts along the beam only, where unknown_is_obstacle says). false: the beam's closest hit
  // only, whose short side rays miss a voxel beside a climbing body (versions before 2026-12-25).
  bool d_col_nearest = true;
  // Not in the paper: obstacles that move (the navigator's MotionTracker) count where they will
  // be. A candidate is admissible only if the drone, flying it for one control period and then
  // braking at a_max, stays clear of every moving obstacle moving on at its velocity over
  // MotionHorizon() (StoppingClearance): V_a's "able to brake before the obstacle" for an
  // obstacle that keeps moving. When no candidate is admissible but some are only for the moving
  // obstacles, the one that keeps farthest from them flying on (MovingClearance) is flown
  // (Decision::evading). The paper's DWA-3D sees obstacles only as mapped.
  bool predict_motion = true;

  // Not in the paper: how rays are cast on an OccupancyMap (same results, different speed).
  CastBackend cast_backend = CastBackend::kDense;

  // The Table's two avoidance presets (all other values as the defaults).
  static Dwa3dParams Lateral();   // k_psi 0.2, k_z 0.8
  static Dwa3dParams Vertical();  // k_psi 0.8, k_z 0.2
  // DWA-3D as printed: every addition above off (swept_check, vs_nearest_edge, brake_to_stop,
  // d_col_from_body, predict_motion) and the dynamic window over the paper's Delta t
  // (window_horizon_s = prediction_dt_s). The navigator's own addition is
  // NavigatorParams::goal_horizon.
  void SetAsPublished();

  // Every field once: its key, unit, range and meaning (param_info.h). Validate() checks the
  // ranges and limits given here, then what involves several fields.
  template <class Archive>
  void Serialize(Archive* a) {
    constexpr double kPi = 3.141592653589793;
    a->Visit({.name = "alpha",
              .unit = "",
              .doc = "objective weight of the heading terms "
                     "(alpha + beta + gamma = 1)",
              .min = 0,
              .max = 1},
             &alpha);
    a->Visit({.name = "beta",
              .unit = "",
              .doc = "objective weight of the distance term",
              .min = 0,
              .max = 1},
             &beta);
    a->Visit({.name = "gamma",
              .unit = "",
              .doc = "objective weight of the velocity term",
              .min = 0,
              .max = 1},
             &gamma);
    a->Visit({.name = "k_psi",
              .unit = "",
              .doc = "weight of the yaw heading term Head_psi (k_psi + k_z = 1; k_psi > k_z: "
                     "keep the heading, avoid vertically, the vertical preset)",
              .min = 0,
              .max = 1},
             &k_psi);
    a->Visit({.name = "k_z",
              .unit = "",
              .doc = "weight of the height heading term Head_z (k_z > k_psi: keep the height, "
                     "avoid laterally, the lateral preset)",
              .min = 0,
              .max = 1},
             &k_z);
    a->Visit({.name = "control_period_s",
              .unit = "s",
              .doc = "T, the control period",
              .min = 0,
              .min_exclusive = true,
              .limit = 10},
             &control_period_s);
    a->Visit({.name = "prediction_dt_s",
              .unit = "s",
              .doc = "Delta t of the pose prediction "
                     "(> T)",
              .min = 0,
              .min_exclusive = true,
              .limit = 100},
             &prediction_dt_s);
    a->Visit({.name = "window_horizon_s",
              .unit = "s",
              .doc = "horizon of the dynamic window "
                     "V_d (T in the authors' code)",
              .min = 0,
              .min_exclusive = true,
              .limit = 100},
             &window_horizon_s);
    a->Visit({.name = "r_search_m",
              .unit = "m",
              .doc = "length of the distance term's beam "
                     "rays (> r_drone_m)",
              .min = 0,
              .min_exclusive = true,
              .limit = 100},
             &r_search_m);
    a->Visit({.name = "lambda_psi",
              .unit = "",
              .doc = "beam ray length falloff with yaw",
              .min = 0,
              .max = 1},
             &lambda_psi);
    a->Visit({.name = "lambda_theta",
              .unit = "",
              .doc = "beam ray length falloff with pitch",
              .min = 0,
              .max = 1},
             &lambda_theta);
    a->Visit({.name = "psi_max_beam_rad",
              .unit = "rad",
              .doc = "half-width of the beam in yaw",
              .min = 0,
              .max = kPi + 1e-12},
             &psi_max_beam_rad);
    a->Visit({.name = "theta_max_beam_rad",
              .unit = "rad",
              .doc = "half-height of the beam in "
                     "pitch",
              .min = 0,
              .max = kPi + 1e-12},
             &theta_max_beam_rad);
    a->Visit({.name = "delta_psi_rad",
              .unit = "rad",
              .doc = "yaw step between beam rays",
              .min = 0,
              .min_exclusive = true},
             &delta_psi_rad);
    a->Visit({.name = "delta_theta_rad",
              .unit = "rad",
              .doc = "pitch step between beam rays",
              .min = 0,
              .min_exclusive = true},
             &delta_theta_rad);
    a->Visit({.name = "v_step_x_mps",
              .unit = "m/s",
              .doc = "forward velocity step of the "
                     "search",
              .min = 0,
              .min_exclusive = true,
              .old_name = "v_step_x"},
             &v_step_x_mps);
    a->Visit({.name = "v_step_z_mps",
              .unit = "m/s",
              .doc = "vertical velocity step of the "
                     "search",
              .min = 0,
              .min_exclusive = true,
              .old_name = "v_step_z"},
             &v_step_z_mps);
    a->Visit({.name = "w_step_z_radps",
              .unit = "rad/s",
              .doc = "yaw rate step of the search",
              .min = 0,
              .min_exclusive = true,
              .old_name = "w_step_z"},
             &w_step_z_radps);
    a->Visit({.name = "v_max_x_mps",
              .unit = "m/s",
              .doc = "V_s: the largest forward velocity",
              .min = 0,
              .min_exclusive = true,
              .limit = 100,
              .old_name = "v_max_x"},
             &v_max_x_mps);
    a->Visit({.name = "v_max_z_mps",
              .unit = "m/s",
              .doc = "V_s: the largest vertical speed",
              .min = 0,
              .min_exclusive = true,
              .limit = 100,
              .old_name = "v_max_z"},
             &v_max_z_mps);
    a->Visit({.name = "w_max_z_radps",
              .unit = "rad/s",
              .doc = "V_s: the largest yaw rate",
              .min = 0,
              .min_exclusive = true,
              .limit = 100,
              .old_name = "w_max_z"},
             &w_max_z_radps);
    a->Visit({.name = "a_max_x_mps2",
              .unit = "m/s^2",
              .doc = "V_d: the largest forward "
                     "acceleration",
              .min = 0,
              .min_exclusive = true,
              .limit = 1000,
              .old_name = "a_max_x"},
             &a_max_x_mps2);
    a->Visit({.name = "a_max_z_mps2",
              .unit = "m/s^2",
              .doc = "V_d: the largest vertical "
                     "acceleration",
              .min = 0,
              .min_exclusive = true,
              .limit = 1000,
              .old_name = "a_max_z"},
             &a_max_z_mps2);
    a->Visit({.name = "w_acc_max_z_radps2",
              .unit = "rad/s^2",
              .doc = "V_d: the largest yaw "
                     "acceleration",
              .min = 0,
              .min_exclusive = true,
              .limit = 1000,
              .old_name = "w_acc_max_z"},
             &w_acc_max_z_radps2);
    a->Visit({.name = "r_drone_m",
              .unit = "m",
              .doc = "R_drone, the vehicle's radius",
              .min = 0,
              .min_exclusive = true,
              .limit = 10},
             &r_drone_m);
    a->Visit({.name = "h_drone_m",
              .unit = "m",
              .doc = "H_drone, the vehicle's height",
              .min = 0,
              .min_exclusive = true,
              .limit = 10},
             &h_drone_m);
    a->Visit({.name = "unknown_is_obstacle",
              .unit = "",
              .doc = "unknown voxels stop beam rays "
                     "(the paper)"},
             &unknown_is_obstacle);
    a->Visit({.name = "swept_check",
              .unit = "",
              .doc = "not in the paper: a candidate's swept "
                     "body must meet nothing"},
             &swept_check);
    a->Visit({.name = "swept_spacing_m",
              .unit = "m",
              .doc = "ray lattice spacing of the swept "
                     "check (at most the voxel size)",
              .min = 0,
              .min_exclusive = true,
              .limit = 10},
             &swept_spacing_m);
    a->Visit({.name = "vs_nearest_edge",
              .unit = "",
              .doc = "not in the paper: a velocity past V_s gets V_s's nearest edge "
                     "(false: the window is then empty)"},
             &vs_nearest_edge);
    a->Visit({.name = "brake_to_stop",
              .unit = "",
              .doc = "not in the paper: nothing admissible commands a stop (false: the "
                     "window's command nearest a stop)"},
             &brake_to_stop);
    a->Visit({.name = "d_col_from_body",
              .unit = "",
              .doc = "not in the paper: V_a's d_col is the closest obstacle's distance less "
                     "r_drone (false: the distance from the predicted position, as printed)"},
             &d_col_from_body);
    a->Visit({.name = "d_col_nearest",
              .unit = "",
              .doc = "V_a's d_col to the nearest occupied voxel in any direction, or the beam's "
                     "hit when nearer (the paper's closest obstacle; false: the beam's hit only)"},
             &d_col_nearest);
    a->Visit({.name = "predict_motion",
              .unit = "",
              .doc = "not in the paper: a command must let the drone brake clear of the "
                     "tracked moving obstacles as they move on (false: obstacles as mapped)"},
             &predict_motion);
    a->Visit({.name = "cast_backend",
              .unit = "",
              .doc = "not in the paper: how rays are cast "
                     "(dense: the fast path; octomap: the reference; the same results)"},
             &cast_backend);
  }
};

// Hard errors: non-finite values, values outside the Table's ranges, weights not summing to 1
// (within 1e-6). Warnings: the Appendix A inequalities and the Table's r_search restrictions.
ValidationReport Validate(const Dwa3dParams& p);

}  // namespace dwa3d
