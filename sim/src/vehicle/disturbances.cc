#include "dwa3d/sim/vehicle/disturbances.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace dwa3d::sim::vehicle {
namespace {

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

double Ramp(double x) { return 0.5 * (1.0 - std::cos(std::numbers::pi * x)); }  // x in [0, 1]

}  // namespace

void DiscreteGust::Validate() const {
  Require(std::isfinite(start_s) && start_s >= 0.0, "gust start_s must be finite and >= 0");
  Require(std::isfinite(rise_s) && rise_s > 0.0, "gust rise_s must be finite and > 0");
  Require(!std::isnan(hold_s) && hold_s >= 0.0, "gust hold_s must be >= 0");
  Require(amplitude_W_mps.allFinite(), "gust amplitude must be finite");
}

Eigen::Vector3d GustVelocity_W(const DiscreteGust& gust, double t_s) {
  const double t = t_s - gust.start_s;
  if (t <= 0.0) return Eigen::Vector3d::Zero();
  if (t < gust.rise_s) return Ramp(t / gust.rise_s) * gust.amplitude_W_mps;
  const double decay = t - gust.rise_s - gust.hold_s;
  if (decay <= 0.0) return gust.amplitude_W_mps;
  if (decay < gust.rise_s) return (1.0 - Ramp(decay / gust.rise_s)) * gust.amplitude_W_mps;
  return Eigen::Vector3d::Zero();
}

void RandomGustConfig::Validate() const {
  Require(std::isfinite(speed_min_mps) && speed_min_mps >= 0.0 && std::isfinite(speed_max_mps) &&
              speed_max_mps >= speed_min_mps,
          "random gusts: need 0 <= speed_min_mps <= speed_max_mps, finite");
  Require(std::isfinite(rise_min_s) && rise_min_s > 0.0 && std::isfinite(rise_max_s) &&
              rise_max_s >= rise_min_s,
          "random gusts: need 0 < rise_min_s <= rise_max_s, finite");
  Require(std::isfinite(hold_min_s) && hold_min_s >= 0.0 && std::isfinite(hold_max_s) &&
              hold_max_s >= hold_min_s,
          "random gusts: need 0 <= hold_min_s <= hold_max_s, finite");
  Require(std::isfinite(gap_mean_s) && gap_mean_s > 0.0, "random gusts: gap_mean_s must be > 0");
}

void WindConfig::Validate() const {
  Require(constant_W_mps.allFinite(), "wind: constant wind must be finite");
  for (const DiscreteGust& g : gusts) g.Validate();
  random.Validate();
  if (region.enabled) {
    Require(region.min_W.allFinite() && region.max_W.allFinite() &&
                (region.min_W.array() < region.max_W.array()).all(),
            "wind.region: min_W must be finite and below max_W");
  }
}

WindModel::WindModel(const WindConfig& config) : config_(config), rng_(config.random.seed) {
  config_.Validate();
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
