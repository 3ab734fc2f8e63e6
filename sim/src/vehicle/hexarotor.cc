#include "dwa3d/sim/vehicle/hexarotor.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace dwa3d::sim::vehicle {
namespace {

void RequirePositive(double value, const char* name) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw std::invalid_argument(std::string(name) + " must be finite and > 0, got " +
                                std::to_string(value));
  }
}

}  // namespace

RotorGeometry F550Geometry() {
  constexpr double kArm_m = 0.275;
  constexpr double kHubZ_m = 0.05;
  RotorGeometry rotors;
  for (int i = 0; i < kNumRotors; ++i) {
    const double azimuth_rad = (30.0 + 60.0 * i) * std::numbers::pi / 180.0;
    rotors[static_cast<size_t>(i)].p_B =
        Eigen::Vector3d(kArm_m * std::cos(azimuth_rad), kArm_m * std::sin(azimuth_rad), kHubZ_m);
    rotors[static_cast<size_t>(i)].spin = (i % 2 == 0) ? 1 : -1;
  }
  return rotors;
}

void MotorParams::Validate() const {
  RequirePositive(k_f_N_s2, "motor.k_f_N_s2");
  RequirePositive(k_m_Nm_s2, "motor.k_m_Nm_s2");
  RequirePositive(time_constant_s, "motor.time_constant_s");
  RequirePositive(thrust_max_N, "motor.thrust_max_N");
  if (!std::isfinite(thrust_min_N) || thrust_min_N < 0.0 || thrust_min_N >= thrust_max_N) {
    throw std::invalid_argument("motor.thrust_min_N must be in [0, thrust_max_N), got " +
                                std::to_string(thrust_min_N));
  }
}

void DragParams::Validate() const {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(k_ft_B_N_per_mps[i]) || k_ft_B_N_per_mps[i] < 0.0) {
      throw std::invalid_argument("drag.k_ft_B_N_per_mps must be finite and >= 0");
    }
  }
}

MotorBank::MotorBank(const MotorParams& params) : params_(params) { params_.Validate(); }

void MotorBank::SetSteadyThrust(double thrust_N) {
  const double t = std::clamp(thrust_N, params_.thrust_min_N, params_.thrust_max_N);
  omega_radps_.setConstant(std::sqrt(t / params_.k_f_N_s2));
}

void MotorBank::Step(const RotorVector& thrust_cmd_N, double dt_s) {
  const double alpha = 1.0 - std::exp(-dt_s / params_.time_constant_s);
  for (int i = 0; i < kNumRotors; ++i) {
    const double t = std::clamp(thrust_cmd_N[i], params_.thrust_min_N, params_.thrust_max_N);
    const double omega_cmd = std::sqrt(t / params_.k_f_N_s2);
    omega_radps_[i] += alpha * (omega_cmd - omega_radps_[i]);
  }
}

RotorVector MotorBank::Thrusts_N() const {
  return params_.k_f_N_s2 * omega_radps_.array().square().matrix();
}

RotorVector MotorBank::DragTorques_Nm() const {
  return params_.k_m_Nm_s2 * omega_radps_.array().square().matrix();
}

}  // namespace dwa3d::sim::vehicle
