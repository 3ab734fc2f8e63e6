// LiDAR odometry emulator (F-LOAM-like): the true body pose corrupted by a seeded random-walk
// drift in x, y, z and yaw, advanced in simulated time only. Roll and pitch stay true (the
// autopilot's IMU keeps them). The paper measured z errors up to about 0.2 m with F-LOAM; the
// default z intensity, 0.02 m/sqrt(s), gives a 1-sigma z drift of 0.2 m after 100 s.
//
// Drift model: d(t) = sigma * W(t) per axis (W a standard Wiener process), so the spread of d grows
// like sigma * sqrt(t). The estimate is
//   p_WB_odo = p_WB + d_p_W,   R_WB_odo = Rz(d_yaw) * R_WB.
// Draws come from one Mt19937_64 stream (std::mt19937_64's sequence), seeded once from (seed,
// "odometry/drift"), three normal deviates per axis step in the order x, y, z, yaw; the drift at a
// time depends on the times AdvanceTo was called with (a Wiener process sampled there), which the
// loop fixes.
//
// Not thread-safe. Units: metres, radians, seconds; frame W (z up), B the body.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>

#include "dwa3d/param_info.h"
#include "dwa3d/sim/sensors/mt19937.h"
#include "dwa3d/validation.h"

namespace dwa3d::sim::sensors {

enum class LocalizationMode { kGroundTruth, kDrift };
const char* ToString(LocalizationMode mode);  // "ground_truth", "drift"

// The closed loop's localization (the scenario's `localization:` section). kDrift: this emulator;
// with height_fusion, the paper's fusion with the downward rangefinder
// (dwa3d/localization/height_fusion.h, odometry_weight = fusion_weight).
struct LocalizationConfig {
  LocalizationMode mode = LocalizationMode::kGroundTruth;
  double drift_xy_m_per_sqrt_s = 0.005;  // random-walk intensity, per axis
  double drift_z_m_per_sqrt_s = 0.02;
  double drift_yaw_rad_per_sqrt_s = 0.001;
  bool height_fusion = true;
  double fusion_weight = 0.3;  // w in [0, 1]

  // Every field once (param_info.h): the scenario's `localization` keys, their ranges, and the
  // generated reference (docs/parameters.md). The drift ranges are a choice: 1 m/sqrt(s) is 50x
  // the default, far past any LiDAR odometry worth flying.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(ParamInfo{"mode", "",
                       "ground_truth: the navigator gets the true pose; drift: this "
                       "emulator's estimate"},
             &mode);
    a->Visit(ParamInfo{"drift_xy_m_per_sqrt_s", "m/sqrt(s)",
                       "random-walk intensity of the x and the y drift, each", 0.0, 1.0},
             &drift_xy_m_per_sqrt_s);
    a->Visit(
        ParamInfo{"drift_z_m_per_sqrt_s", "m/sqrt(s)",
                  "random-walk intensity of the z drift (0.2 m at 1 sigma after 100 s)", 0.0, 1.0},
        &drift_z_m_per_sqrt_s);
    a->Visit(ParamInfo{"drift_yaw_rad_per_sqrt_s", "rad/sqrt(s)",
                       "random-walk intensity of the yaw drift", 0.0, 1.0},
             &drift_yaw_rad_per_sqrt_s);
    a->Visit(ParamInfo{"height_fusion", "",
                       "drift: fuse z with the downward rangefinder (the paper's height fusion)"},
             &height_fusion);
    a->Visit(
        ParamInfo{"fusion_weight", "", "w: the odometry's share of each z increment", 0.0, 1.0},
        &fusion_weight);
  }
  // The ranges of Serialize; keys as there.
  ValidationReport Validate() const;
};

struct OdometryDrift {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // m
  double yaw_rad = 0.0;
};

class OdometryEmulator {
 public:
  // Throws SensorConfigError when config.Validate() finds a problem. The drift is zero at t = 0.
  OdometryEmulator(const LocalizationConfig& config, std::uint64_t seed);

  // Advances the random walk to t_s (simulated time). t_s equal to the last time draws nothing;
  // throws SensorConfigError when t_s is not finite or goes backwards.
  void AdvanceTo(double t_s);

  // The odometry's pose for the true X_WB at the current time.
  Eigen::Isometry3d Estimate(const Eigen::Isometry3d& X_WB) const;

  const OdometryDrift& drift() const { return drift_; }
  double time_s() const { return t_s_; }

 private:
  LocalizationConfig config_;
  Mt19937_64 rng_;
  OdometryDrift drift_;
  double t_s_ = 0.0;
};

}  // namespace dwa3d::sim::sensors

namespace dwa3d {
template <>
struct EnumValues<sim::sensors::LocalizationMode> {
  static constexpr sim::sensors::LocalizationMode kAll[] = {
      sim::sensors::LocalizationMode::kGroundTruth, sim::sensors::LocalizationMode::kDrift};
};
}  // namespace dwa3d
