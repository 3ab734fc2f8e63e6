// Wind: a constant wind plus discrete "1-cos" gusts, as an air velocity in the world frame. The
// simulator turns it into a force through the body drag (DragParams): F = K_ft (v_wind - v).
//
// Gust model (MIL-F-8785C discrete gust, in time instead of distance): the gust velocity rises
// as A/2 (1 - cos(pi t'/rise_s)), holds A for hold_s, and decays by the mirror image. Gusts are
// either scripted (listed) or random: a Poisson train (exponential gaps of mean gap_mean_s),
// each with a uniform speed in [speed_min_mps, speed_max_mps], a uniform horizontal direction
// and uniform rise/hold times, drawn from std::mt19937_64 seeded with `seed`. Only simulated time
// drives the model, so a seed reproduces the same wind exactly.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

namespace dwa3d::sim::vehicle {

struct DiscreteGust {
  double start_s = 0.0;
  double rise_s = 0.5;  // > 0
  double hold_s = 1.0;  // >= 0 (may be +inf: the gust never ends)
  Eigen::Vector3d amplitude_W_mps = Eigen::Vector3d::Zero();
  void Validate() const;
};

// Gust air velocity at t_s (zero before start_s and after the decay). Pure.
Eigen::Vector3d GustVelocity_W(const DiscreteGust& gust, double t_s);

struct RandomGustConfig {
  bool enabled = false;
  std::uint64_t seed = 1;
  double speed_min_mps = 1.0;  // the tunnel scenario needs 1-3 m/s
  double speed_max_mps = 3.0;
  double rise_min_s = 0.5;
  double rise_max_s = 2.0;
  double hold_min_s = 1.0;
  double hold_max_s = 4.0;
  double gap_mean_s = 6.0;  // mean time from one gust's end to the next one's start
  void Validate() const;
};

// Where the wind blows: only while the vehicle's body origin is inside [min_W, max_W] (the
// tunnel's gusts at the junction with the main tunnel); everywhere when not enabled.
struct WindRegion {
  bool enabled = false;
  Eigen::Vector3d min_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_W = Eigen::Vector3d::Zero();
  bool Contains(const Eigen::Vector3d& p_W) const {
    return !enabled ||
           ((p_W.array() >= min_W.array()).all() && (p_W.array() <= max_W.array()).all());
  }
};

struct WindConfig {
  Eigen::Vector3d constant_W_mps = Eigen::Vector3d::Zero();
  std::vector<DiscreteGust> gusts;  // scripted; they add up
  RandomGustConfig random;
  WindRegion region;
  void Validate() const;  // throws std::invalid_argument naming the field
};

// Not thread-safe; one per simulation. Queries must come with non-decreasing t_s (the random
// train is drawn lazily in time order, so it does not depend on how often it is queried).
class WindModel {
 public:
  explicit WindModel(const WindConfig& config);
  Eigen::Vector3d Velocity_W(double t_s);

 private:
  DiscreteGust DrawGust(double after_s);

  WindConfig config_;
  std::mt19937_64 rng_;
  std::optional<DiscreteGust> random_gust_;
  double last_t_s_ = 0.0;
};

}  // namespace dwa3d::sim::vehicle
