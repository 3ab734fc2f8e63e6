#include "dwa3d/sim/vehicle/flight_controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace dwa3d::sim::vehicle {
namespace {

void RequireControllerPositive(double value, const char* name) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw std::invalid_argument(std::string("controller.") + name + " must be finite and > 0");
  }
}

void RequireControllerNonNegative(double value, const char* name) {
  if (!std::isfinite(value) || value < 0.0) {
    throw std::invalid_argument(std::string("controller.") + name + " must be finite and >= 0");
  }
}

double WrapPi(double angle_rad) { return std::remainder(angle_rad, 2.0 * std::numbers::pi); }

Eigen::Vector2d ClampNorm(const Eigen::Vector2d& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm ? Eigen::Vector2d(v * (max_norm / n)) : v;
}

// Desired attitude whose body z is `body_z_W` and whose heading is `yaw_rad` (PX4
// bodyzToAttitude, z up).
Eigen::Quaterniond AttitudeFromBodyZ(const Eigen::Vector3d& body_z_W, double yaw_rad) {
  const Eigen::Vector3d y_c(-std::sin(yaw_rad), std::cos(yaw_rad), 0.0);
  const Eigen::Vector3d body_x = y_c.cross(body_z_W).normalized();
  const Eigen::Vector3d body_y = body_z_W.cross(body_x);
  Eigen::Matrix3d r;
  r << body_x, body_y, body_z_W;
  return Eigen::Quaterniond(r).normalized();
}

}  // namespace

bool VelocityCommand::AllFinite() const {
  return std::isfinite(vx_mps) && std::isfinite(vz_mps) && std::isfinite(wz_radps);
}

double YawOf(const Eigen::Quaterniond& q_WB) {
  const Eigen::Matrix3d r = q_WB.toRotationMatrix();
  return std::atan2(r(1, 0), r(0, 0));
}

void FlightControllerConfig::Validate() const {
  RequireControllerPositive(rate_hz, "rate_hz");
  RequireControllerPositive(vel_xy_p, "vel_xy_p");
  RequireControllerNonNegative(vel_xy_i, "vel_xy_i");
  RequireControllerNonNegative(vel_xy_i_limit_mps2, "vel_xy_i_limit_mps2");
  RequireControllerPositive(vel_z_p, "vel_z_p");
  RequireControllerNonNegative(vel_z_i, "vel_z_i");
  RequireControllerNonNegative(vel_z_i_limit_mps2, "vel_z_i_limit_mps2");
  RequireControllerNonNegative(vel_xy_setpoint_tau_s, "vel_xy_setpoint_tau_s");
  if (!(vel_z_setpoint_weight >= 0.0 && vel_z_setpoint_weight <= 1.0)) {
    throw std::invalid_argument("controller.vel_z_setpoint_weight must be in [0, 1]");
  }
  RequireControllerPositive(accel_xy_max_mps2, "accel_xy_max_mps2");
  RequireControllerPositive(accel_up_max_mps2, "accel_up_max_mps2");
  RequireControllerPositive(accel_down_max_mps2, "accel_down_max_mps2");
  RequireControllerPositive(max_tilt_rad, "max_tilt_rad");
  if (max_tilt_rad >= std::numbers::pi / 2.0) {
    throw std::invalid_argument("controller.max_tilt_rad must be below 90 deg");
  }
  RequireControllerPositive(att_roll_pitch_p, "att_roll_pitch_p");
  RequireControllerPositive(att_yaw_p, "att_yaw_p");
  RequireControllerPositive(max_yaw_error_rad, "max_yaw_error_rad");
  RequireControllerPositive(rate_roll_pitch_p, "rate_roll_pitch_p");
  RequireControllerNonNegative(rate_roll_pitch_i, "rate_roll_pitch_i");
  RequireControllerNonNegative(rate_roll_pitch_d, "rate_roll_pitch_d");
  RequireControllerPositive(rate_yaw_p, "rate_yaw_p");
  RequireControllerNonNegative(rate_yaw_i, "rate_yaw_i");
  RequireControllerNonNegative(rate_i_limit_radps2, "rate_i_limit_radps2");
  RequireControllerPositive(max_rate_roll_pitch_radps, "max_rate_roll_pitch_radps");
  RequireControllerPositive(max_rate_yaw_radps, "max_rate_yaw_radps");
}

void AirframeInfo::Validate() const {
  if (!std::isfinite(mass_kg) || mass_kg <= 0.0 || !inertia_B_kgm2.allFinite() ||
      (inertia_B_kgm2.array() <= 0.0).any() || !std::isfinite(gravity_mps2) ||
      gravity_mps2 <= 0.0) {
    throw std::invalid_argument("airframe: mass, inertia and gravity must be finite and > 0");
  }
}

FlightController::FlightController(const FlightControllerConfig& config,
                                   const AirframeInfo& airframe)
    : config_(config), airframe_(airframe), dt_s_(1.0 / config.rate_hz) {
  config_.Validate();
  airframe_.Validate();
}

void FlightController::Reset(const RigidBodyState& state) {
  yaw_ref_rad_ = YawOf(state.q_WB);
  vel_xy_integral_.setZero();
  {
    const double yaw = YawOf(state.q_WB);
    vx_filtered_mps_ = std::cos(yaw) * state.v_W.x() + std::sin(yaw) * state.v_W.y();
  }
  vel_z_integral_ = 0.0;
  rate_integral_.setZero();
  previous_w_B_ = state.w_B;
}

ControlOutput FlightController::Update(const RigidBodyState& state,
                                       const VelocityCommand& command) {
  if (!command.AllFinite()) throw std::invalid_argument("FlightController: non-finite command");
  const FlightControllerConfig& c = config_;
  const double g = airframe_.gravity_mps2;
  ControlOutput out;

  // Velocity setpoint in the world: the filtered forward speed along the current heading, no
  // sideways motion; a_ff_xy is its derivative (speed change along the heading, and the heading
  // turning at the measured yaw rate).
  const double yaw = YawOf(state.q_WB);
  const Eigen::Vector2d heading(std::cos(yaw), std::sin(yaw));
  const Eigen::Vector2d left(-heading.y(), heading.x());
  const double k =
      c.vel_xy_setpoint_tau_s > 0 ? 1.0 - std::exp(-dt_s_ / c.vel_xy_setpoint_tau_s) : 1.0;
  const double dvx = k * (command.vx_mps - vx_filtered_mps_);
  vx_filtered_mps_ += dvx;
  const double yaw_rate = (state.q_WB * state.w_B).z();
  const Eigen::Vector2d v_xy = state.v_W.head<2>();
  const Eigen::Vector2d v_sp_xy = vx_filtered_mps_ * heading;
  // The turn term keeps the velocity the vehicle has turning with its heading.
  const Eigen::Vector2d a_ff_xy = (dvx / dt_s_) * heading + heading.dot(v_xy) * yaw_rate * left;

  // Vertical first: it sets how much tilt the horizontal acceleration may use (PX4 order).
  const double e_z = command.vz_mps - state.v_W.z();
  double a_z = c.vel_z_p * (c.vel_z_setpoint_weight * command.vz_mps - state.v_W.z()) +
               c.vel_z_i * vel_z_integral_;
  const double a_z_clamped = std::clamp(a_z, -c.accel_down_max_mps2, c.accel_up_max_mps2);
  if (a_z == a_z_clamped || (a_z > a_z_clamped) != (e_z > 0.0)) {  // conditional integration
    vel_z_integral_ = std::clamp(vel_z_integral_ + e_z * dt_s_, -c.vel_z_i_limit_mps2 / c.vel_z_i,
                                 c.vel_z_i_limit_mps2 / c.vel_z_i);
  }
  a_z = a_z_clamped;

  const Eigen::Vector2d e_xy = v_sp_xy - v_xy;
  const Eigen::Vector2d a_xy_raw = a_ff_xy + c.vel_xy_p * e_xy + c.vel_xy_i * vel_xy_integral_;
  const double a_xy_max = std::min(c.accel_xy_max_mps2, (g + a_z) * std::tan(c.max_tilt_rad));
  const Eigen::Vector2d a_xy = ClampNorm(a_xy_raw, a_xy_max);
  if (a_xy_raw.norm() <= a_xy_max || a_xy_raw.dot(e_xy) < 0.0) {
    const double limit = c.vel_xy_i > 0.0 ? c.vel_xy_i_limit_mps2 / c.vel_xy_i : 0.0;
    vel_xy_integral_ = (vel_xy_integral_ + e_xy * dt_s_).cwiseMax(-limit).cwiseMin(limit);
  }
  out.accel_W_setpoint << a_xy, a_z;

  // Thrust direction and collective thrust (projected on the current body z).
  const Eigen::Vector3d force_W =
      airframe_.mass_kg * (out.accel_W_setpoint + g * Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d body_z_sp = force_W.normalized();
  const Eigen::Matrix3d r_WB = state.q_WB.toRotationMatrix();
  out.wrench[0] = std::max(0.0, force_W.dot(r_WB.col(2)));

  // Yaw: while a rate is commanded the heading setpoint follows the vehicle and the rate is fed
  // forward (PX4 offboard yaw-rate mode: no accumulated yaw error, no rate overshoot); with no
  // rate commanded the last heading is held, never farther than max_yaw_error_rad away.
  if (command.wz_radps != 0.0) {
    yaw_ref_rad_ = yaw;
  } else {
    const double yaw_error = WrapPi(yaw_ref_rad_ - yaw);
    if (std::abs(yaw_error) > c.max_yaw_error_rad) {
      yaw_ref_rad_ = WrapPi(yaw + std::copysign(c.max_yaw_error_rad, yaw_error));
    }
  }
  const Eigen::Quaterniond q_sp = AttitudeFromBodyZ(body_z_sp, yaw_ref_rad_);
  out.q_WB_setpoint = q_sp;

  // Attitude loop (PX4 AttitudeControl): tilt first, then yaw with weight yaw_p / roll_pitch_p;
  // the gain on the blended error is roll_pitch_p on all axes, so yaw sees exactly yaw_p.
  const Eigen::Quaterniond q = state.q_WB.normalized();
  const Eigen::Vector3d e_z_cur = r_WB.col(2);
  const Eigen::Vector3d e_z_sp = q_sp.toRotationMatrix().col(2);
  Eigen::Quaterniond q_red = Eigen::Quaterniond::FromTwoVectors(e_z_cur, e_z_sp) * q;
  Eigen::Quaterniond q_mix = q_red.inverse() * q_sp;  // a rotation about body z only
  if (q_mix.w() < 0.0) q_mix.coeffs() = -q_mix.coeffs();
  const double yaw_w = std::clamp(c.att_yaw_p / c.att_roll_pitch_p, 0.0, 1.0);
  const double half_angle = yaw_w * std::atan2(q_mix.z(), q_mix.w());
  const Eigen::Quaterniond q_target =
      q_red * Eigen::Quaterniond(std::cos(half_angle), 0.0, 0.0, std::sin(half_angle));
  Eigen::Quaterniond q_err = q.inverse() * q_target;
  if (q_err.w() < 0.0) q_err.coeffs() = -q_err.coeffs();
  const Eigen::Vector3d att_gain(c.att_roll_pitch_p, c.att_roll_pitch_p, c.att_roll_pitch_p);
  Eigen::Vector3d w_sp = 2.0 * q_err.vec().cwiseProduct(att_gain);
  // Yaw-rate feedforward about world z, expressed in the body.
  w_sp += r_WB.transpose().col(2) * command.wz_radps;
  w_sp.x() = std::clamp(w_sp.x(), -c.max_rate_roll_pitch_radps, c.max_rate_roll_pitch_radps);
  w_sp.y() = std::clamp(w_sp.y(), -c.max_rate_roll_pitch_radps, c.max_rate_roll_pitch_radps);
  w_sp.z() = std::clamp(w_sp.z(), -c.max_rate_yaw_radps, c.max_rate_yaw_radps);
  out.w_B_setpoint = w_sp;

  // Rate loop: angular acceleration, then torque with the gyroscopic term.
  const Eigen::Vector3d p(c.rate_roll_pitch_p, c.rate_roll_pitch_p, c.rate_yaw_p);
  const Eigen::Vector3d i(c.rate_roll_pitch_i, c.rate_roll_pitch_i, c.rate_yaw_i);
  const Eigen::Vector3d d(c.rate_roll_pitch_d, c.rate_roll_pitch_d, 0.0);
  const Eigen::Vector3d e_w = w_sp - state.w_B;
  const Eigen::Vector3d w_dot = (state.w_B - previous_w_B_) / dt_s_;
  previous_w_B_ = state.w_B;
  for (int k = 0; k < 3; ++k) {
    if (i[k] > 0.0) {
      const double limit = c.rate_i_limit_radps2 / i[k];
      rate_integral_[k] = std::clamp(rate_integral_[k] + e_w[k] * dt_s_, -limit, limit);
    }
  }
  const Eigen::Vector3d alpha =
      p.cwiseProduct(e_w) + i.cwiseProduct(rate_integral_) - d.cwiseProduct(w_dot);
  const Eigen::Vector3d j = airframe_.inertia_B_kgm2;
  out.wrench.tail<3>() = j.cwiseProduct(alpha) + state.w_B.cross(j.cwiseProduct(state.w_B));
  return out;
}

}  // namespace dwa3d::sim::vehicle
