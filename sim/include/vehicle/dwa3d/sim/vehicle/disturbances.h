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
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "dwa3d/param_info.h"
#include "dwa3d/validation.h"

namespace dwa3d::sim::vehicle {

// The limit of every wind speed: the constant wind, each gust, the random gusts (a choice,
// docs/hardening.md "Limits": past any flyable weather).
inline constexpr double kMaxWind_mps = 50.0;

struct DiscreteGust {
  double start_s = 0.0;
  double rise_s = 0.5;  // > 0
  double hold_s = 1.0;  // >= 0 (may be +inf: the gust never ends)
  Eigen::Vector3d amplitude_W_mps = Eigen::Vector3d::Zero();

  // Every field once (param_info.h): a `wind.gusts` element; Validate adds the speed limit.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Required({"start_s", "s", "simulated time the gust starts to rise", 0.0}), &start_s);
    a->Visit(ParamInfo{"rise_s", "s", "time of the 1-cos rise (and of the decay)", 0.0, kInf, true},
             &rise_s);
    ParamInfo hold{"hold_s", "s", "time at full amplitude (.inf: the gust never ends)", 0.0};
    hold.infinity_ok = true;
    a->Visit(hold, &hold_s);
    a->Visit(Required({"amplitude_W_mps", "m/s",
                       "the gust's air velocity at full amplitude, in W (at most 50 m/s long)"}),
             &amplitude_W_mps);
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
};

// Gust air velocity at t_s (zero before start_s and after the decay). Pure.
Eigen::Vector3d GustVelocity_W(const DiscreteGust& gust, double t_s);

struct RandomGustConfig {
  bool enabled = false;
  std::uint64_t seed = 1;      // the scenario's seed, not a key
  double speed_min_mps = 1.0;  // the tunnel scenario needs 1-3 m/s
  double speed_max_mps = 3.0;
  double rise_min_s = 0.5;
  double rise_max_s = 2.0;
  double hold_min_s = 1.0;
  double hold_max_s = 4.0;
  double gap_mean_s = 6.0;  // mean time from one gust's end to the next one's start

  // Every field but the seed once (param_info.h): `wind.random`; Validate adds min <= max.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(ParamInfo{"enabled", "", "a Poisson train of random horizontal gusts"}, &enabled);
    a->Visit(
        ParamInfo{"speed_min_mps", "m/s",
                  "the lowest speed of a random gust (uniform in [min, max])", 0.0, kMaxWind_mps},
        &speed_min_mps);
    a->Visit(
        ParamInfo{"speed_max_mps", "m/s", "the highest speed of a random gust", 0.0, kMaxWind_mps},
        &speed_max_mps);
    a->Visit(
        ParamInfo{"rise_min_s", "s", "the shortest rise of a random gust (uniform in [min, max])",
                  0.0, kInf, true},
        &rise_min_s);
    a->Visit(ParamInfo{"rise_max_s", "s", "the longest rise of a random gust", 0.0, kInf, true},
             &rise_max_s);
    a->Visit(ParamInfo{"hold_min_s", "s",
                       "the shortest hold of a random gust (uniform in [min, max])", 0.0},
             &hold_min_s);
    a->Visit(ParamInfo{"hold_max_s", "s", "the longest hold of a random gust", 0.0}, &hold_max_s);
    a->Visit(ParamInfo{"gap_mean_s", "s", "mean time from one gust's end to the next one's start",
                       0.0, kInf, true},
             &gap_mean_s);
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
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

  // Every field once (param_info.h): `wind.region`; Validate adds min_W < max_W when enabled.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(ParamInfo{"enabled", "", "the wind blows only inside the box"}, &enabled);
    a->Visit(ParamInfo{"min_W", "m", "the box's lowest corner, in W"}, &min_W);
    a->Visit(ParamInfo{"max_W", "m", "the box's highest corner, in W"}, &max_W);
  }
};

// The scenario's `wind` section: constant_W_mps below, and the lists and sections `gusts`
// (DiscreteGust), `random` and `region`, each by its own Serialize.
struct WindConfig {
  Eigen::Vector3d constant_W_mps = Eigen::Vector3d::Zero();
  std::vector<DiscreteGust> gusts;  // scripted; they add up
  RandomGustConfig random;
  WindRegion region;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(
        ParamInfo{"constant_W_mps", "m/s", "the constant air velocity, in W (at most 50 m/s long)"},
        &constant_W_mps);
  }
  // Every part's ranges and rules, and the speed limit (keys "gusts.0.amplitude_W_mps",
  // "random.speed_max_mps").
  ValidationReport Validate() const;
};

// Not thread-safe; one per simulation. Queries must come with non-decreasing t_s (the random
// train is drawn lazily in time order, so it does not depend on how often it is queried).
class WindModel {
 public:
  // Throws std::invalid_argument when config.Validate() finds a problem.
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
