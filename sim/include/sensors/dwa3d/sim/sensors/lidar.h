// Ouster OS0-32 emulator: one 360 x 90 deg sweep of 32 channels per frame, cast on an EmbreeScene.
//
// Frames. S is Ouster's "sensor coordinate frame": x forward (away from the connector), y left,
// z up along the spin axis, origin at the lidar origin (the mounting site marks it; the housing's
// 36 mm offset of Ouster's lidar_to_sensor_transform is not modelled). Ouster's "lidar coordinate
// frame" L is S turned 180 deg about z: L's x points back, at the connector, where each frame
// starts. In L (as Ouster's manual, "Lidar Range to XYZ"): column m fires at encoder angle
// theta = 2 pi (1 - m / columns), t_offset = m * period / columns after the frame stamp; a beam
// with altitude phi and azimuth offset a starts at n (cos theta, sin theta, 0) and points along
// (cos(theta - a) cos phi, sin(theta - a) cos phi, sin phi); its range r is counted from the lidar
// origin, so the point is beam_origin + (r - n) * direction. Hence column 0 looks along -x_S,
// columns / 4 along +y_S, columns / 2 along +x_S. Ring 0 is the highest beam.
//
// Datasheet defaults (Ouster OS0 datasheet, Rev 06/07, "Optical performance"), as recalled; check
// them against the sheet of the unit being modelled:
//   - maximum range 50 m (80 % Lambertian target, > 90 % detection probability, 100 klx);
//   - minimum range 0.3 m ("minimum range for point cloud data"): a nearer surface blocks the beam
//     and gives no return (the near blind zone);
//   - range precision 1.5 cm (1 sigma, Lambertian; the sheet states +/-1.5 - 5 cm);
//   - 32 channels over a 90 deg vertical field of view, 512 / 1024 / 2048 columns, 10 or 20 Hz
//     (2048 columns only at 10 Hz).
//
// Thread safety: LidarEmulator is immutable after construction; Scan() is const and may run from
// several threads on one scene as long as nobody calls EmbreeScene::Update() meanwhile.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <vector>

#include "dwa3d/sim/sensors/embree_scene.h"
#include "dwa3d/sim/sensors/faults.h"

namespace dwa3d::sim::sensors {

inline constexpr int kOs0Channels = 32;

// Per-beam intrinsics, as in Ouster's sensor metadata.
struct BeamIntrinsics {
  std::vector<double> altitude_deg;  // one per ring, ring 0 highest (non-increasing)
  std::vector<double> azimuth_deg;   // azimuth offset of each ring, Ouster's sign
  double origin_to_beam_origin_m = 0.0;

  // `channels` rings spread uniformly over +fov/2 .. -fov/2, no azimuth offsets, no beam offset.
  static BeamIntrinsics Uniform(int channels = kOs0Channels, double vertical_fov_deg = 90.0);
  // Throws SensorConfigError.
  void Validate() const;
};

// Reads beam_altitude_angles, beam_azimuth_angles and lidar_origin_to_beam_origin_mm from an
// Ouster metadata JSON file (top level, or under "beam_intrinsics" as newer firmware writes it).
// Throws SensorConfigError naming the file and the key (or the line of a syntax error).
BeamIntrinsics LoadOusterBeamIntrinsics(const std::filesystem::path& json_path);

struct Os0Config {
  int columns = 1024;     // 512, 1024 or 2048
  double rate_hz = 10.0;  // 10 or 20 (2048 columns: 10 only)
  double min_range_m = 0.3;
  double max_range_m = 50.0;
  bool motion_distortion = false;  // cast each column from the sensor pose at its own time
  BeamIntrinsics beams = BeamIntrinsics::Uniform();
  LidarFaults faults;

  double period_s() const { return 1.0 / rate_hz; }
  int rings() const { return static_cast<int>(beams.altitude_deg.size()); }

  // The scalar fields once (param_info.h): the scenario's `sensors.lidar` keys and the LiDAR
  // config file's; beams come from a metadata file, faults from their own Serialize.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(ParamInfo{"columns", "", "columns per frame: 512, 1024 or 2048", 512.0, 2048.0},
             &columns);
    a->Visit(ParamInfo{"rate_hz", "Hz", "frames per second: 10 or 20 (2048 columns: 10 only)", 10.0,
                       20.0},
             &rate_hz);
    a->Visit(ParamInfo{"min_range_m", "m", "nearer surfaces block the beam: no return", 0.0},
             &min_range_m);
    a->Visit(ParamInfo{"max_range_m", "m", "farthest return (above min_range_m)", 0.0,
                       std::numeric_limits<double>::infinity(), true},
             &max_range_m);
    a->Visit(
        ParamInfo{"motion_distortion", "", "cast each column from the sensor pose at its own time"},
        &motion_distortion);
  }
  // Serialize's ranges, the OS0's modes, 32 valid beams, and the faults (keys "faults.*").
  ValidationReport Validate() const;
};

// Sensor pose at the frame stamp and its (constant over the sweep) velocity, both in W. The
// velocity is only used with motion distortion.
struct SensorMotion {
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // m/s, of S's origin
  Eigen::Vector3d w_W = Eigen::Vector3d::Zero();  // rad/s
  // Pose of S at `dt_s` after the stamp.
  Eigen::Isometry3d At(double dt_s) const;
};

struct LidarPoint {
  Eigen::Vector3f p_S;  // metres, in S at the column's own time (as the sensor reports it)
  float range_m;        // from the lidar origin (Ouster's convention)
  std::uint16_t ring;
  std::uint16_t column;
  float t_offset_s;  // column time after the frame stamp
  // Ground truth for the testbed (never given to the planner): the MuJoCo geom that returned
  // it; -1 for a dust return.
  std::int32_t geom_id = -1;
};

struct LidarFrame {
  double stamp_s = 0.0;                                    // time of column 0
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();  // sensor pose at stamp_s
  int rings = 0;
  int columns = 0;
  std::vector<LidarPoint> points;    // returns only, column by column, ring 0 first
  std::vector<float> range_image_m;  // rings x columns, row-major by ring; 0 = no return
  float RangeAt(int ring, int column) const {
    return range_image_m[static_cast<size_t>(ring) * static_cast<size_t>(columns) +
                         static_cast<size_t>(column)];
  }
};

class LidarEmulator {
 public:
  // Throws SensorConfigError when config.Validate() finds a problem. `seed` is the scenario seed.
  LidarEmulator(const Os0Config& config, std::uint64_t seed);

  // One frame stamped `stamp_s` (simulated time), cast on `scene` as it is now (call
  // EmbreeScene::Update first so moving bodies are where mjData has them; they stay put during
  // the sweep). Returns nullopt when the frame is not delivered: the whole sweep lies in an
  // outage, or a reduced rate skips it. Throws SensorConfigError on a non-finite stamp or pose.
  std::optional<LidarFrame> Scan(const EmbreeScene& scene, const SensorMotion& motion,
                                 double stamp_s) const;

  const Os0Config& config() const { return config_; }
  // Unit beam direction and beam origin in S for (ring, column).
  Eigen::Vector3d BeamDirection_S(int ring, int column) const;
  Eigen::Vector3d BeamOrigin_S(int column) const;

 private:
  Os0Config config_;
  std::uint64_t seed_;
  std::vector<Eigen::Vector3d> dir_S_;     // rings x columns, column-major (column, then ring)
  std::vector<Eigen::Vector3d> origin_S_;  // per column
};

// Pose and velocity of a MuJoCo site (after mj_forward). Throws SensorConfigError when the site
// does not exist or its pose is not finite.
SensorMotion SiteMotion(const mjModel& model, const mjData& data, const std::string& site_name);

}  // namespace dwa3d::sim::sensors
