#include "dwa3d/sim/vehicle/disturbances.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace dwa3d::sim::vehicle {
namespace {

double Ramp(double x) { return 0.5 * (1.0 - std::cos(std::numbers::pi * x)); }  // x in [0, 1]

// max_key: must be >= min_key.
void MinMax(ValidationReport* r, double min, double max, const char* max_key, const char* min_key) {
  if (max < min) r->Error(max_key, std::string("must be >= ") + min_key);
}

}  // namespace

Eigen::Vector3d GustVelocity_W(const DiscreteGust& gust, double t_s) {
  const double t = t_s - gust.start_s;
  if (t <= 0.0) return Eigen::Vector3d::Zero();
  if (t < gust.rise_s) return Ramp(t / gust.rise_s) * gust.amplitude_W_mps;
  const double decay = t - gust.rise_s - gust.hold_s;
  if (decay <= 0.0) return gust.amplitude_W_mps;
  if (decay < gust.rise_s) return (1.0 - Ramp(decay / gust.rise_s)) * gust.amplitude_W_mps;
  return Eigen::Vector3d::Zero();
}

ValidationReport WindConfig::Validate() const {
  ValidationReport report = RangeReport(*this);
  if (report.ok() && constant_W_mps.norm() > kMaxWind_mps) {
    report.Error("constant_W_mps", "must be at most 50 m/s (the wind limit)");
  }
  for (std::size_t i = 0; i < gusts.size(); ++i) {
    const std::string key = "gusts." + std::to_string(i);
    const ValidationReport g = RangeReport(gusts[i]);
    report.Merge(key, g);
    if (g.ok() && gusts[i].amplitude_W_mps.norm() > kMaxWind_mps) {
      report.Error(key + ".amplitude_W_mps", "must be at most 50 m/s (the wind limit)");
    }
  }
  ValidationReport r = RangeReport(random);
  if (r.ok()) {
    MinMax(&r, random.speed_min_mps, random.speed_max_mps, "speed_max_mps", "speed_min_mps");
    MinMax(&r, random.rise_min_s, random.rise_max_s, "rise_max_s", "rise_min_s");
    MinMax(&r, random.hold_min_s, random.hold_max_s, "hold_max_s", "hold_min_s");
  }
  report.Merge("random", r);
  ValidationReport region_report = RangeReport(region);
  if (region_report.ok() && region.enabled &&
      !(region.min_W.array() < region.max_W.array()).all()) {
    region_report.Error("max_W", "must be above min_W in every component");
  }
  report.Merge("region", region_report);
  return report;
}

WindModel::WindModel(const WindConfig& config) : config_(config), rng_(config.random.seed) {
  const ValidationReport report = config_.Validate();
  if (!report.ok()) throw std::invalid_argument("wind." + report.errors.front().ToString());
  if (config_.random.enabled) random_gust_ = DrawGust(0.0);
}

DiscreteGust WindModel::DrawGust(double after_s) {
  const RandomGustConfig& r = config_.random;
  std::exponential_distribution<double> gap(1.0 / r.gap_mean_s);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  DiscreteGust g;
  // Fixed draw order: gap, speed, direction, rise, hold.
  g.start_s = after_s + gap(rng_);
  const double speed = r.speed_min_mps + (r.speed_max_mps - r.speed_min_mps) * unit(rng_);
  const double heading = 2.0 * std::numbers::pi * unit(rng_);
  g.amplitude_W_mps = speed * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0.0);
  g.rise_s = r.rise_min_s + (r.rise_max_s - r.rise_min_s) * unit(rng_);
  g.hold_s = r.hold_min_s + (r.hold_max_s - r.hold_min_s) * unit(rng_);
  return g;
}

Eigen::Vector3d WindModel::Velocity_W(double t_s) {
  if (!std::isfinite(t_s) || t_s < last_t_s_) {
    throw std::invalid_argument("WindModel: time must be finite and non-decreasing");
  }
  last_t_s_ = t_s;
  Eigen::Vector3d v = config_.constant_W_mps;
  for (const DiscreteGust& g : config_.gusts) v += GustVelocity_W(g, t_s);
  if (random_gust_) {
    // Move past finished gusts; each new gap starts where the previous gust ended.
    while (t_s >= random_gust_->start_s + 2.0 * random_gust_->rise_s + random_gust_->hold_s) {
      random_gust_ =
          DrawGust(random_gust_->start_s + 2.0 * random_gust_->rise_s + random_gust_->hold_s);
    }
    v += GustVelocity_W(*random_gust_, t_s);
  }
  return v;
}

}  // namespace dwa3d::sim::vehicle
