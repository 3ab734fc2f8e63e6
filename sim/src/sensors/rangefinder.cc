#include "dwa3d/sim/sensors/rangefinder.h"

#include <cmath>
#include <string>
#include <utility>

namespace dwa3d::sim::sensors {

ValidationReport RangefinderConfig::Validate() const {
  ValidationReport report = RangeReport(*this);
  if (report.ok() && max_range_m <= min_range_m)
    report.Error("max_range_m", "must exceed min_range_m");
  if (report.ok() && std::abs(direction_R.norm() - 1.0) > 1e-6) {
    report.Error("direction_R",
                 "must be a unit vector, got length " + ParamNumber(direction_R.norm()));
  }
  return report;
}

Rangefinder::Rangefinder(const RangefinderConfig& config, std::uint64_t seed)
    : config_(config), seed_(seed) {
  const ValidationReport report = config_.Validate();
  if (!report.ok()) throw SensorConfigError("rangefinder." + report.errors.front().ToString());
}

std::optional<double> Rangefinder::Measure(const EmbreeScene& scene, const Eigen::Isometry3d& X_WR,
                                           double stamp_s) const {
  if (!std::isfinite(stamp_s) || !X_WR.matrix().allFinite()) {
    throw SensorConfigError("rangefinder: stamp and pose must be finite");
  }
  Mt19937_64 noise_rng(StreamSeed(seed_, "rangefinder/range_noise", stamp_s));
  Mt19937_64 dropout_rng(StreamSeed(seed_, "rangefinder/dropout", stamp_s));
  const double noise_m =
      config_.range_noise ? config_.range_sigma_m * StandardNormal(noise_rng) : 0.0;
  const bool lost =
      config_.dropout_probability > 0.0 && Uniform01(dropout_rng) < config_.dropout_probability;
  const std::optional<SceneHit> hit =
      scene.Cast(X_WR.translation(), X_WR.linear() * config_.direction_R, 0.0, config_.max_range_m);
  if (!hit || lost) return std::nullopt;
  const double range_m = hit->range_m + noise_m;
  if (range_m < config_.min_range_m || range_m > config_.max_range_m) return std::nullopt;
  return range_m;
}

}  // namespace dwa3d::sim::sensors
