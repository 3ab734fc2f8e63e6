// Sensor noise and faults for the OS0-32 emulator, and the seeded random streams they draw from.
//
// Everything here is off by default. All randomness derives from the scenario seed: each kind of
// fault has its own named stream, re-seeded per frame from (seed, stream name, frame stamp), so a
// frame's output depends only on the seed, the stamp and the scene, never on call history or on
// which other faults are on. Times are simulated seconds.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "dwa3d/param_info.h"
#include "dwa3d/sim/sensors/mt19937.h"
#include "dwa3d/validation.h"

namespace dwa3d::sim::sensors {

// Invalid sensor configuration or metadata; the message names the field (and file) and the reason.
class SensorConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Ouster OS0 datasheet range precision, Lambertian targets: 1.5 cm (1 sigma, best class of the
// stated "+/-1.5 - 5 cm"). See docs in lidar.h.
inline constexpr double kOs0RangeSigma_m = 0.015;

// Axis-aligned volume of airborne dust in W. Rays crossing it return early with probability
// 1 - exp(-extinction_per_m * path length inside), at an exponentially distributed depth (Beer-
// Lambert), as the spurious short returns seen in the Somport tunnel.
struct DustVolume {
  Eigen::Vector3d min_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_W = Eigen::Vector3d::Zero();
  double extinction_per_m = 0.0;

  // Each field once (param_info.h); Validate adds max_W > min_W in every component.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Required({"min_W", "m", "the volume's lowest corner, in W"}), &min_W);
    a->Visit(Required({"max_W", "m", "the volume's highest corner, in W"}), &max_W);
    a->Visit(Required({"extinction_per_m", "1/m",
                       "Beer-Lambert extinction: a ray returns early with probability 1 - "
                       "exp(-extinction_per_m * path length inside)",
                       0.0}),
             &extinction_per_m);
  }
};

// The two fields of every interval below, [start_s, end_s) in simulated time (the validators
// add end_s >= start_s).
template <class Archive>
void SerializeInterval(Archive* a, double* start_s, double* end_s) {
  a->Visit(Required({"start_s", "s", "simulated time the interval starts (included)"}), start_s);
  a->Visit(Required({"end_s", "s", "simulated time the interval ends (excluded)"}), end_s);
}

struct TimeInterval {
  double start_s = 0.0;
  double end_s = 0.0;

  template <class Archive>
  void Serialize(Archive* a) {
    SerializeInterval(a, &start_s, &end_s);
  }
};

// During [start_s, end_s) only frames whose index (round(stamp * rate_hz)) is a multiple of
// keep_every_n are delivered.
struct ReducedRate {
  double start_s = 0.0;
  double end_s = 0.0;
  int keep_every_n = 1;

  template <class Archive>
  void Serialize(Archive* a) {
    SerializeInterval(a, &start_s, &end_s);
    a->Visit(Required({"keep_every_n", "", "deliver every n-th frame", 1.0}), &keep_every_n);
  }
};

struct LidarFaults {
  bool range_noise = false;                 // Gaussian range noise with range_sigma_m
  double range_sigma_m = kOs0RangeSigma_m;  // 1 sigma
  double dropout_probability = 0.0;         // each return independently lost
  // Returns hitting a surface at more than grazing_angle_rad from its normal are lost with
  // grazing_dropout_probability (0: off).
  double grazing_angle_rad = 1.3962634015954636;  // 80 deg
  double grazing_dropout_probability = 0.0;
  std::vector<DustVolume> dust;
  std::vector<TimeInterval> outages;  // columns fired inside an outage give no returns
  std::vector<ReducedRate> reduced_rates;

  // The scalar fields once (param_info.h); the lists are read element by element with their
  // elements' Serialize, under the keys dust, outages and reduced_rates.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(ParamInfo{"range_noise", "", "Gaussian range noise with range_sigma_m"}, &range_noise);
    a->Visit(
        ParamInfo{"range_sigma_m", "m", "range noise, 1 sigma (the OS0 datasheet's 1.5 cm)", 0.0},
        &range_sigma_m);
    a->Visit(ParamInfo{"dropout_probability", "", "each return lost independently", 0.0, 1.0},
             &dropout_probability);
    a->Visit(ParamInfo{"grazing_angle_rad", "rad",
                       "returns hitting a surface farther than this from its normal may be lost",
                       0.0, kHalfPi, false, false, std::numeric_limits<double>::infinity(),
                       "grazing_angle_deg"},  // the LiDAR config file's key until it took radians
             &grazing_angle_rad);
    a->Visit(ParamInfo{"grazing_dropout_probability", "",
                       "the chance such a grazing return is lost (0: off)", 0.0, 1.0},
             &grazing_dropout_probability);
  }
  // Serialize's ranges, then each list element (keys "dust.0.max_W").
  ValidationReport Validate() const;

 private:
  static constexpr double kHalfPi = 1.5707963267948966;
};

// Faults of the closed loop around the sensors and the navigator (the scenario's top-level
// `faults` section; the LiDAR's own outages, dropouts and dust are LidarFaults). Intervals are
// [start_s, end_s) in simulated time; all off by default. What the navigator does about each:
// docs/hardening.md "Faults".
struct LidarFrozen {  // the last frame delivered before start_s is delivered again at each frame
  double start_s = 0.0;
  double end_s = 0.0;
  bool restamp = false;  // false: republished as is (its stamp frozen); true: stamped anew
  template <class Archive>
  void Serialize(Archive* a) {
    SerializeInterval(a, &start_s, &end_s);
    a->Visit(
        ParamInfo{"restamp", "", "false: republished as is (stamp frozen); true: stamped anew"},
        &restamp);
  }
};
struct PoseFault {  // the navigator's pose estimate (and the sensor poses it sees) corrupted
  double start_s = 0.0;
  double end_s = 0.0;
  bool nan = false;  // true: every component NaN; false: shifted by offset_W
  Eigen::Vector3d offset_W = Eigen::Vector3d::Zero();
  template <class Archive>
  void Serialize(Archive* a) {
    SerializeInterval(a, &start_s, &end_s);
    a->Visit(ParamInfo{"nan", "", "true: every component NaN; false: shifted by offset_W"}, &nan);
    a->Visit(
        ParamInfo{"offset_W", "m", "the shift, in W (at most 100 m long: a jump, not a teleport)"},
        &offset_W);
  }
};
// The odometry's z (before the height fusion, when there is one) drifts at rate_mps during
// [start_s, end_s), and keeps the error it reached after end_s: the paper's F-LOAM z drift
// ("Localization": it read 2 m instead of 1 m). Several intervals add up.
struct OdometryZDrift {
  double start_s = 0.0;
  double end_s = 0.0;
  double rate_mps = 0.0;
  template <class Archive>
  void Serialize(Archive* a) {
    SerializeInterval(a, &start_s, &end_s);
    a->Visit(
        ParamInfo{"rate_mps", "m/s", "the z error's rate (positive: reads too high)", -1.0, 1.0},
        &rate_mps);
  }
};
// The z error (m) the intervals have accumulated by t_s: rate times the part of [start_s, end_s)
// before t_s, summed in list order.
double OdometryZDriftAt(const std::vector<OdometryZDrift>& drifts, double t_s);
// A navigator cycle started inside overruns: its command reaches the drone late_cycles periods
// late (the previous command is held meanwhile), and the late_cycles - 1 cycles between are
// skipped (their LiDAR frames dropped); the next cycle starts when the late command arrives.
struct PlannerOverrun {
  double start_s = 0.0;
  double end_s = 0.0;
  int late_cycles = 1;
  template <class Archive>
  void Serialize(Archive* a) {
    SerializeInterval(a, &start_s, &end_s);
    a->Visit(ParamInfo{"late_cycles", "", "navigator periods the command arrives late", 1.0, 100.0},
             &late_cycles);
  }
};
// The lists are read element by element with their elements' Serialize, under the keys
// lidar_frozen, pose, odometry_z_drift, rangefinder_stuck and planner_overruns.
struct LoopFaults {
  std::vector<LidarFrozen> lidar_frozen;
  std::vector<PoseFault> pose;
  std::vector<OdometryZDrift> odometry_z_drift;
  std::vector<TimeInterval> rangefinder_stuck;  // each reading repeats the last one before
  std::vector<PlannerOverrun> planner_overruns;

  // Each element's ranges and rules (keys "pose.0.offset_W").
  ValidationReport Validate() const;
};

// Whether t_s lies in [start_s, end_s) of one of `intervals` (anything with start_s, end_s);
// the first such one, or null.
template <class T>
const T* ActiveAt(const std::vector<T>& intervals, double t_s) {
  for (const T& i : intervals) {
    if (t_s >= i.start_s && t_s < i.end_s) return &i;
  }
  return nullptr;
}

// 64-bit seed of stream `name` for the event at `stamp_s` (bit pattern of the double), derived
// from `seed` by FNV-1a and SplitMix64. Streams with different names are independent.
std::uint64_t StreamSeed(std::uint64_t seed, std::string_view name, double stamp_s);

// Portable draws (std distributions differ between standard libraries; these do not).
double Uniform01(Mt19937_64& rng);       // [0, 1)
double StandardNormal(Mt19937_64& rng);  // Box-Muller, two draws from rng

// Distance along a ray (origin o, unit direction d, up to max_t) at which dust in `volume` returns
// the ray, given `rng`; +inf when it passes. Draws exactly one number from `rng`.
double DustReturnRange(const DustVolume& volume, const Eigen::Vector3d& o_W,
                       const Eigen::Vector3d& d_W, double max_t, Mt19937_64& rng);

}  // namespace dwa3d::sim::sensors
