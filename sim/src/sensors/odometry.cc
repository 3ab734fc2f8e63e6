#include "dwa3d/sim/sensors/odometry.h"

#include <cmath>
#include <string>

#include "dwa3d/sim/sensors/faults.h"

namespace dwa3d::sim::sensors {
namespace {

void RequireIntensity(double v, const char* field) {
  if (!std::isfinite(v) || v < 0.0) {
    throw SensorConfigError(std::string("localization: ") + field + " must be finite and >= 0");
  }
}

}  // namespace

void LocalizationConfig::Validate() const {
  RequireIntensity(drift_xy_m_per_sqrt_s, "drift_xy_m_per_sqrt_s");
  RequireIntensity(drift_z_m_per_sqrt_s, "drift_z_m_per_sqrt_s");
  RequireIntensity(drift_yaw_rad_per_sqrt_s, "drift_yaw_rad_per_sqrt_s");
  if (!(fusion_weight >= 0.0 && fusion_weight <= 1.0)) {
    throw SensorConfigError("localization: fusion_weight must be in [0, 1]");
  }
}

OdometryEmulator::OdometryEmulator(const LocalizationConfig& config, std::uint64_t seed)
    : config_(config), rng_(StreamSeed(seed, "odometry/drift", 0.0)) {
  config_.Validate();
}

void OdometryEmulator::AdvanceTo(double t_s) {
  if (!std::isfinite(t_s) || t_s < t_s_) {
    throw SensorConfigError("odometry: time must be finite and not go backwards");
  }
  if (t_s == t_s_) return;
  const double sqrt_dt = std::sqrt(t_s - t_s_);
  // Always four draws, so a zero intensity on one axis leaves the others' draws unchanged.
  const double nx = StandardNormal(rng_), ny = StandardNormal(rng_);
  const double nz = StandardNormal(rng_), nyaw = StandardNormal(rng_);
  drift_.p_W += sqrt_dt * Eigen::Vector3d(config_.drift_xy_m_per_sqrt_s * nx,
                                          config_.drift_xy_m_per_sqrt_s * ny,
                                          config_.drift_z_m_per_sqrt_s * nz);
  drift_.yaw_rad += sqrt_dt * config_.drift_yaw_rad_per_sqrt_s * nyaw;
  t_s_ = t_s;
}

Eigen::Isometry3d OdometryEmulator::Estimate(const Eigen::Isometry3d& X_WB) const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(drift_.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
               X_WB.linear();
  X.translation() = X_WB.translation() + drift_.p_W;
  return X;
}

}  // namespace dwa3d::sim::sensors
