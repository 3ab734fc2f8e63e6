#include "dwa3d/sim/sensors/faults.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>

namespace dwa3d::sim::sensors {
namespace {

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// The ranges of `element`'s Serialize, below `key` ("dust.0"), and its interval rule.
template <class T>
void CheckElement(ValidationReport* report, const std::string& key, const T& element) {
  const ValidationReport ranges = RangeReport(element);
  report->Merge(key, ranges);
  if constexpr (requires { element.end_s; }) {
    if (ranges.ok() && element.end_s < element.start_s) {
      report->Error(key + ".end_s", "must not be before start_s");
    }
  }
}

template <class T>
void CheckList(ValidationReport* report, const char* list, const std::vector<T>& elements) {
  for (std::size_t i = 0; i < elements.size(); ++i) {
    CheckElement(report, std::string(list).append(".").append(std::to_string(i)), elements[i]);
  }
}

}  // namespace

ValidationReport LidarFaults::Validate() const {
  ValidationReport report = RangeReport(*this);
  CheckList(&report, "dust", dust);
  for (std::size_t i = 0; i < dust.size(); ++i) {
    if (dust[i].min_W.allFinite() && dust[i].max_W.allFinite() &&
        !(dust[i].max_W.array() > dust[i].min_W.array()).all()) {
      report.Error("dust." + std::to_string(i) + ".max_W", "must exceed min_W");
    }
  }
  CheckList(&report, "outages", outages);
  CheckList(&report, "reduced_rates", reduced_rates);
  return report;
}

ValidationReport LoopFaults::Validate() const {
  ValidationReport report;
  CheckList(&report, "lidar_frozen", lidar_frozen);
  CheckList(&report, "pose", pose);
  for (std::size_t i = 0; i < pose.size(); ++i) {
    if (pose[i].offset_W.allFinite() &&
        pose[i].offset_W.norm() > 100.0) {  // a jump, not a teleport
      report.Error("pose." + std::to_string(i) + ".offset_W", "must be at most 100 m long");
    }
  }
  CheckList(&report, "odometry_z_drift", odometry_z_drift);
  CheckList(&report, "rangefinder_stuck", rangefinder_stuck);
  CheckList(&report, "planner_overruns", planner_overruns);
  return report;
}

double OdometryZDriftAt(const std::vector<OdometryZDrift>& drifts, double t_s) {
  double z_m = 0.0;
  for (const OdometryZDrift& d : drifts) {
    z_m += d.rate_mps * std::clamp(t_s - d.start_s, 0.0, d.end_s - d.start_s);
  }
  return z_m;
}

std::uint64_t StreamSeed(std::uint64_t seed, std::string_view name, double stamp_s) {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a of the stream name
  for (char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return SplitMix64(SplitMix64(seed ^ h) ^ std::bit_cast<std::uint64_t>(stamp_s + 0.0));
}

double Uniform01(Mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double StandardNormal(Mt19937_64& rng) {
  const double u1 = 1.0 - Uniform01(rng);  // (0, 1]: log is finite
  const double u2 = Uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

double DustReturnRange(const DustVolume& volume, const Eigen::Vector3d& o_W,
                       const Eigen::Vector3d& d_W, double max_t, Mt19937_64& rng) {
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
