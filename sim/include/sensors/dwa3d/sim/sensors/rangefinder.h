// Downward 1D LiDAR (rangefinder): one ray on the same EmbreeScene as the OS0-32, for the paper's
// height fusion.
//
// The beam leaves the origin of frame R (the `rangefinder` site) along `direction_R`. Defaults
// are a generic small 1D LiDAR (0.1 - 12 m), an assumption and not the paper's datasheet: set them
// from the unit's sheet. X_WR comes from SiteMotion(model, data, "rangefinder").X_WS (lidar.h).
// Noise and dropouts are off by default and draw from their own seeded streams, re-seeded per
// measurement from (seed, stream, stamp). Thread safety: Measure() is const.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <optional>

#include "dwa3d/param_info.h"
#include "dwa3d/sim/sensors/embree_scene.h"
#include "dwa3d/sim/sensors/faults.h"

namespace dwa3d::sim::sensors {

struct RangefinderConfig {
  double min_range_m = 0.1;  // nearer surfaces block the beam and give no reading
  double max_range_m = 12.0;
  Eigen::Vector3d direction_R = -Eigen::Vector3d::UnitZ();  // unit after Validate's check
  bool range_noise = false;
  double range_sigma_m = 0.02;  // 1 sigma
  double dropout_probability = 0.0;

  // Every field once (param_info.h): the scenario's `sensors.rangefinder` keys, their ranges and
  // the generated reference.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(ParamInfo{"min_range_m", "m", "nearer surfaces block the beam: no reading", 0.0},
             &min_range_m);
    a->Visit(ParamInfo{"max_range_m", "m", "farthest reading (above min_range_m)", 0.0, kInf, true},
             &max_range_m);
    a->Visit(ParamInfo{"direction_R", "", "the beam's unit direction in the rangefinder frame R",
                       -1.0, 1.0},
             &direction_R);
    a->Visit(ParamInfo{"range_noise", "", "Gaussian range noise with range_sigma_m"}, &range_noise);
    a->Visit(ParamInfo{"range_sigma_m", "m", "range noise, 1 sigma", 0.0}, &range_sigma_m);
    a->Visit(ParamInfo{"dropout_probability", "", "each reading lost independently", 0.0, 1.0},
             &dropout_probability);
  }
  // Serialize's ranges, max_range_m > min_range_m and a unit direction_R.
  ValidationReport Validate() const;

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
};

class Rangefinder {
 public:
  // Throws SensorConfigError when config.Validate() finds a problem.
  Rangefinder(const RangefinderConfig& config, std::uint64_t seed);
  // Range in metres at `stamp_s` from pose X_WR, or nullopt (nothing within the limits, or a
  // dropout). Throws SensorConfigError on a non-finite stamp or pose.
  std::optional<double> Measure(const EmbreeScene& scene, const Eigen::Isometry3d& X_WR,
                                double stamp_s) const;
  const RangefinderConfig& config() const { return config_; }

 private:
  RangefinderConfig config_;
  std::uint64_t seed_;
};

}  // namespace dwa3d::sim::sensors
