#include "dwa3d/sim/sensors/faults.h"

#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace dwa3d::sim::sensors {
namespace {

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

void RequireFinite(double v, const std::string& field) {
  if (!std::isfinite(v)) throw SensorConfigError(field + " must be finite");
}

void RequireProbability(double p, const std::string& field) {
  RequireFinite(p, field);
  if (p < 0.0 || p > 1.0) throw SensorConfigError(field + " must be in [0, 1]");
}

void RequireInterval(double start_s, double end_s, const std::string& field) {
  RequireFinite(start_s, field + ".start_s");
  RequireFinite(end_s, field + ".end_s");
  if (end_s < start_s) throw SensorConfigError(field + ": end_s must not be before start_s");
}

}  // namespace

void LidarFaults::Validate() const {
  RequireFinite(range_sigma_m, "range_sigma_m");
  if (range_sigma_m < 0.0) throw SensorConfigError("range_sigma_m must not be negative");
  RequireProbability(dropout_probability, "dropout_probability");
  RequireFinite(grazing_angle_rad, "grazing_angle_rad");
  if (grazing_angle_rad < 0.0 || grazing_angle_rad > std::numbers::pi / 2) {
    throw SensorConfigError("grazing_angle_rad must be in [0, pi/2]");
  }
  RequireProbability(grazing_dropout_probability, "grazing_dropout_probability");
  for (size_t i = 0; i < dust.size(); ++i) {
    const std::string f = std::string("dust[").append(std::to_string(i)) + "]";
    if (!dust[i].min_W.allFinite() || !dust[i].max_W.allFinite()) {
      throw SensorConfigError(f + ": min and max must be finite");
    }
    if ((dust[i].max_W.array() < dust[i].min_W.array()).any()) {
      throw SensorConfigError(f + ": max must not be below min");
    }
    RequireFinite(dust[i].extinction_per_m, f + ".extinction_per_m");
    if (dust[i].extinction_per_m < 0.0) {
      throw SensorConfigError(f + ".extinction_per_m must not be negative");
    }
  }
  for (size_t i = 0; i < outages.size(); ++i) {
    RequireInterval(outages[i].start_s, outages[i].end_s,
                    std::string("outages[").append(std::to_string(i)) + "]");
  }
  for (size_t i = 0; i < reduced_rates.size(); ++i) {
    const std::string f = std::string("reduced_rates[").append(std::to_string(i)) + "]";
    RequireInterval(reduced_rates[i].start_s, reduced_rates[i].end_s, f);
    if (reduced_rates[i].keep_every_n < 1) {
      throw SensorConfigError(f + ".keep_every_n must be at least 1");
    }
  }
}

void LoopFaults::Validate() const {
  auto name = [](const char* list, size_t i) {
    return std::string(list).append("[").append(std::to_string(i)).append("]");
  };
  for (size_t i = 0; i < lidar_frozen.size(); ++i) {
    RequireInterval(lidar_frozen[i].start_s, lidar_frozen[i].end_s, name("lidar_frozen", i));
  }
  for (size_t i = 0; i < pose.size(); ++i) {
    RequireInterval(pose[i].start_s, pose[i].end_s, name("pose", i));
    if (!pose[i].offset_W.allFinite()) {
      throw SensorConfigError(name("pose", i) + ".offset_W must be finite");
    }
    if (pose[i].offset_W.norm() > 100.0) {  // a choice: a jump, not a teleport
      throw SensorConfigError(name("pose", i) + ".offset_W must be at most 100 m long");
    }
  }
  for (size_t i = 0; i < rangefinder_stuck.size(); ++i) {
    RequireInterval(rangefinder_stuck[i].start_s, rangefinder_stuck[i].end_s,
                    name("rangefinder_stuck", i));
  }
  for (size_t i = 0; i < planner_overruns.size(); ++i) {
    const std::string f = name("planner_overruns", i);
    RequireInterval(planner_overruns[i].start_s, planner_overruns[i].end_s, f);
    if (planner_overruns[i].late_cycles < 1 || planner_overruns[i].late_cycles > 100) {
      throw SensorConfigError(f + ".late_cycles must be in [1, 100]");
    }
  }
}

std::uint64_t StreamSeed(std::uint64_t seed, std::string_view name, double stamp_s) {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a of the stream name
  for (char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return SplitMix64(SplitMix64(seed ^ h) ^ std::bit_cast<std::uint64_t>(stamp_s + 0.0));
}

double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double StandardNormal(std::mt19937_64& rng) {
  const double u1 = 1.0 - Uniform01(rng);  // (0, 1]: log is finite
  const double u2 = Uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

double DustReturnRange(const DustVolume& volume, const Eigen::Vector3d& o_W,
                       const Eigen::Vector3d& d_W, double max_t, std::mt19937_64& rng) {
  const double u = Uniform01(rng);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (volume.extinction_per_m <= 0.0) return kInf;
  // Slab clip of [0, max_t] against the box.
  double t0 = 0.0, t1 = max_t;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d_W[i]) < 1e-12) {
      if (o_W[i] < volume.min_W[i] || o_W[i] > volume.max_W[i]) return kInf;
      continue;
    }
    double ta = (volume.min_W[i] - o_W[i]) / d_W[i], tb = (volume.max_W[i] - o_W[i]) / d_W[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 >= t1) return kInf;
  const double depth = -std::log(1.0 - u) / volume.extinction_per_m;
  return t0 + depth < t1 ? t0 + depth : kInf;
}

}  // namespace dwa3d::sim::sensors
