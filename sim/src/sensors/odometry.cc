#include "dwa3d/sim/sensors/odometry.h"

#include <cmath>
#include <string>

#include "dwa3d/sim/sensors/faults.h"

namespace dwa3d::sim::sensors {

const char* ToString(LocalizationMode mode) {
  return mode == LocalizationMode::kDrift ? "drift" : "ground_truth";
}

ValidationReport LocalizationConfig::Validate() const { return RangeReport(*this); }

OdometryEmulator::OdometryEmulator(const LocalizationConfig& config, std::uint64_t seed)
    : config_(config), rng_(StreamSeed(seed, "odometry/drift", 0.0)) {
  const ValidationReport report = config_.Validate();
  if (!report.ok()) throw SensorConfigError("localization." + report.errors.front().ToString());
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
