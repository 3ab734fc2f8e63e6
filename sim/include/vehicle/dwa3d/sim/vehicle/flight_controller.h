// PX4-like cascaded flight controller for the planner's commands.
//
// Input: VelocityCommand {vx forward in the heading frame, vz world up, wz yaw rate}; lateral
// velocity in the heading frame is always held at 0. Cascade, all at rate_hz:
//   velocity loop (2-DOF PI) -> desired acceleration_W -> tilt (<= max_tilt_rad) + collective
//   thrust -> attitude loop (PX4 quaternion P, reduced-attitude with yaw weight, yaw-rate feed-
//   forward) -> body-rate loop (PID, angular acceleration) -> torques (J alpha + w x J w).
// Yaw: while wz != 0 the heading setpoint follows the vehicle and wz is fed forward (PX4's
// offboard yaw-rate mode); with wz == 0 the last heading is held.
// Horizontal velocity loop: the forward speed command passes a first-order setpoint filter
// (vel_xy_setpoint_tau_s; an integral gain high enough to reject a 2 m/s gust in < 3 s would
// otherwise overshoot a step, PX4 gets the same from its setpoint smoothing), then
// a = a_ff + Kp (v_sp - v) + Ki int(v_sp - v), with v_sp = v_f * heading and a_ff its time
// derivative, which includes the centripetal term v_f * w_z: in a turn the velocity turns with
// the heading, as DWA-3D's motion model assumes, instead of drifting sideways. The vertical loop
// weights its setpoint in the proportional term (a = Kp (b r - v) + Ki int e).
//
// Frames: world W z up; body B x forward, y left, z up; heading frame H = W rotated by the yaw.
// Not thread-safe (it holds integrators); one per vehicle.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <numbers>

#include "dwa3d/sim/vehicle/mixer.h"

namespace dwa3d::sim::vehicle {

struct VelocityCommand {
  double vx_mps = 0.0;    // forward, heading frame
  double vz_mps = 0.0;    // up, world
  double wz_radps = 0.0;  // yaw rate about world z, counter-clockwise positive
  bool AllFinite() const;
};

// True rigid-body state of the body frame (origin and axes of the `hexarotor` body).
struct RigidBodyState {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // m/s
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();  // rad/s, body frame
};

// Gains in SI units. Defaults tuned on models/hexarotor_f550.xml (tests/sim/vehicle check the
// resulting step responses); attitude P and rate limits are PX4's defaults (MC_*_P, MC_*RATE_MAX).
struct FlightControllerConfig {
  double rate_hz = 250.0;  // PX4 runs attitude at 250 Hz on a Pixhawk 4; physics 1 kHz

  // Velocity loop: a = p (w r - v) + i int(r - v), 1/s and 1/s^2; integral limited to i_limit.
  double vel_xy_p = 3.0;
  double vel_xy_i = 3.0;
  double vel_xy_setpoint_tau_s = 0.3;
  double vel_xy_i_limit_mps2 = 3.0;
  double vel_z_p = 4.0;
  double vel_z_i = 4.0;
  double vel_z_setpoint_weight = 0.7;
  double vel_z_i_limit_mps2 = 3.0;

  // Acceleration limits. Horizontal 4.5 m/s^2 = Appendix A's limit at 25 deg tilt.
  double accel_xy_max_mps2 = 4.5;
  double accel_up_max_mps2 = 4.0;
  double accel_down_max_mps2 = 3.0;
  double max_tilt_rad = 25.0 * std::numbers::pi / 180.0;  // paper: max pitch 25 deg

  // Attitude loop (1/s): PX4 MC_ROLL_P = MC_PITCH_P = 6.5, MC_YAW_P = 2.8.
  double att_roll_pitch_p = 6.5;
  double att_yaw_p = 2.8;
  double max_yaw_error_rad = 0.5;  // a held heading stays this close to the actual yaw

  // Rate loop: angular acceleration = p e + i int e - d d(w)/dt (1/s, 1/s^2, -).
  double rate_roll_pitch_p = 20.0;
  double rate_roll_pitch_i = 10.0;
  double rate_roll_pitch_d = 0.1;
  double rate_yaw_p = 6.0;
  double rate_yaw_i = 1.0;
  double rate_i_limit_radps2 = 5.0;
  double max_rate_roll_pitch_radps = 220.0 * std::numbers::pi / 180.0;  // PX4 default
  double max_rate_yaw_radps = 200.0 * std::numbers::pi / 180.0;         // PX4 default

  // Throws std::invalid_argument naming the field.
  void Validate() const;
};

// What the controller assumes about the airframe (taken from the MuJoCo model).
struct AirframeInfo {
  double mass_kg = 3.65;
  Eigen::Vector3d inertia_B_kgm2{0.05, 0.05, 0.08};  // diagonal about the centre of mass
  double gravity_mps2 = 9.81;
  void Validate() const;
};

struct ControlOutput {
  Wrench wrench = Wrench::Zero();  // collective thrust N, torques N m (body, centre of mass)
  Eigen::Vector3d accel_W_setpoint = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB_setpoint = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_B_setpoint = Eigen::Vector3d::Zero();
};

class FlightController {
 public:
  FlightController(const FlightControllerConfig& config, const AirframeInfo& airframe);

  // Clears integrators and takes the current yaw as the yaw reference.
  void Reset(const RigidBodyState& state);

  // One controller period (1 / rate_hz). `command` must be finite (std::invalid_argument).
  ControlOutput Update(const RigidBodyState& state, const VelocityCommand& command);

  const FlightControllerConfig& config() const { return config_; }

 private:
  FlightControllerConfig config_;
  AirframeInfo airframe_;
  double dt_s_;
  double yaw_ref_rad_ = 0.0;
  Eigen::Vector2d vel_xy_integral_ = Eigen::Vector2d::Zero();
  double vx_filtered_mps_ = 0.0;  // the setpoint filter's forward speed
  double vel_z_integral_ = 0.0;
  Eigen::Vector3d rate_integral_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d previous_w_B_ = Eigen::Vector3d::Zero();
};

// Yaw (rad, ZYX convention) of a world-from-body rotation.
double YawOf(const Eigen::Quaterniond& q_WB);

}  // namespace dwa3d::sim::vehicle
