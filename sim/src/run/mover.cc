#include "dwa3d/sim/run/mover.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dwa3d::sim::run {
namespace {

void RequireScript(bool ok, const std::string& field, const std::string& reason) {
  if (!ok) throw std::invalid_argument("MoverScript." + field + ": " + reason);
}

}  // namespace

void MoverScript::Validate() const {
  RequireScript(waypoints_W.size() >= 2, "waypoints_W", "needs at least 2 waypoints");
  for (const auto& w : waypoints_W) RequireScript(w.allFinite(), "waypoints_W", "must be finite");
  RequireScript(std::isfinite(speed_mps) && speed_mps > 0, "speed_mps", "must be finite and > 0");
  RequireScript(std::isfinite(start_time_s) && start_time_s >= 0, "start_time_s", "must be >= 0");
  RequireScript(std::isfinite(drone_moving_speed_mps) && drone_moving_speed_mps > 0,
                "drone_moving_speed_mps", "must be finite and > 0");
  RequireScript(std::isfinite(blocking_distance_m) && blocking_distance_m > 0,
                "blocking_distance_m", "must be finite and > 0");
}

Mover::Mover(MoverScript script) : script_(std::move(script)) {
  script_.Validate();
  p_W_ = script_.waypoints_W.front();
  if (script_.start == MoverStart::kAtTime) start_t_ = script_.start_time_s;
}

double HorizontalDistanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                   const Eigen::Vector3d& b) {
  const Eigen::Vector2d ab = (b - a).head<2>();
  const Eigen::Vector2d ap = (p - a).head<2>();
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0 ? std::clamp(ap.dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (ap - u * ab).norm();
}

const Eigen::Vector3d& Mover::Advance(double t_s, const Eigen::Vector3d& drone_p_W,
                                      double drone_speed_xy_mps, const Eigen::Vector3d& goal_W) {
  const double dt = std::max(0.0, t_s - last_t_);
  last_t_ = t_s;
  if (stopped_) return p_W_;
  if (start_t_ < 0 && drone_speed_xy_mps > script_.drone_moving_speed_mps) {
    start_t_ = t_s + script_.start_time_s;
  }
  if (!started_) {
    if (start_t_ < 0 || t_s < start_t_) return p_W_;
    started_ = true;
    return p_W_;  // moves from the next step on
  }
  double budget_m = script_.speed_mps * dt;
  while (budget_m > 0 && segment_ + 1 < script_.waypoints_W.size()) {
    const Eigen::Vector3d to = script_.waypoints_W[segment_ + 1] - p_W_;
    const double d = to.norm();
    if (d <= budget_m) {
      p_W_ = script_.waypoints_W[segment_ + 1];
      budget_m -= d;
      ++segment_;
    } else {
      p_W_ += to * (budget_m / d);
      budget_m = 0;
    }
  }
  if (segment_ + 1 >= script_.waypoints_W.size()) stopped_ = true;
  if (script_.stop == MoverStop::kWhenBlockingPath &&
      HorizontalDistanceToSegment(p_W_, drone_p_W, goal_W) <= script_.blocking_distance_m) {
    stopped_ = true;
  }
  return p_W_;
}

const char* ToString(MoverStart s) { return s == MoverStart::kAtTime ? "time" : "drone_moves"; }

const char* ToString(MoverStop s) {
  return s == MoverStop::kOnArrival ? "arrival" : "blocking_path";
}

}  // namespace dwa3d::sim::run
