#include "dwa3d/sim/sensors/lidar.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "dwa3d/sim/input_file.h"

namespace dwa3d::sim::sensors {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

bool InInterval(double t_s, double start_s, double end_s) { return t_s >= start_s && t_s < end_s; }

std::vector<double> ReadAngles(const nlohmann::json& obj, const std::string& key,
                               const std::string& file) {
  const std::string where = file + ": key '" + key + "'";
  if (!obj.contains(key)) throw SensorConfigError(where + " is missing");
  const nlohmann::json& a = obj.at(key);
  if (!a.is_array()) throw SensorConfigError(where + " must be an array of numbers");
  std::vector<double> out;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_number()) {
      throw SensorConfigError(file + ": key '" + key + "[" + std::to_string(i) +
                              "]' is not a number");
    }
    out.push_back(a[i].get<double>());
  }
  return out;
}

}  // namespace

BeamIntrinsics BeamIntrinsics::Uniform(int channels, double vertical_fov_deg) {
  BeamIntrinsics b;
  for (int i = 0; i < channels; ++i) {
    const double f = channels > 1 ? static_cast<double>(i) / (channels - 1) : 0.5;
    b.altitude_deg.push_back(vertical_fov_deg * (0.5 - f));
  }
  b.azimuth_deg.assign(static_cast<size_t>(channels), 0.0);
  return b;
}

void BeamIntrinsics::Validate() const {
  if (altitude_deg.empty()) throw SensorConfigError("beam_altitude_angles is empty");
  if (azimuth_deg.size() != altitude_deg.size()) {
    throw SensorConfigError(
        std::string("beam_azimuth_angles has ").append(std::to_string(azimuth_deg.size())) +
        " entries, beam_altitude_angles " + std::to_string(altitude_deg.size()));
  }
  for (size_t i = 0; i < altitude_deg.size(); ++i) {
    const std::string idx = std::string("[").append(std::to_string(i)) + "]";
    if (!std::isfinite(altitude_deg[i]) || std::abs(altitude_deg[i]) > 90.0) {
      throw SensorConfigError("beam_altitude_angles" + idx + " must be finite, in [-90, 90] deg");
    }
    if (!std::isfinite(azimuth_deg[i]) || std::abs(azimuth_deg[i]) > 180.0) {
      throw SensorConfigError("beam_azimuth_angles" + idx + " must be finite, in [-180, 180] deg");
    }
    if (i > 0 && altitude_deg[i] > altitude_deg[i - 1]) {
      throw SensorConfigError("beam_altitude_angles" + idx +
                              " is above the previous ring (ring 0 must be the highest)");
    }
  }
  if (!std::isfinite(origin_to_beam_origin_m) || origin_to_beam_origin_m < 0.0 ||
      origin_to_beam_origin_m > 1.0) {
    throw SensorConfigError("lidar_origin_to_beam_origin must be finite, in [0, 1000] mm");
  }
}

BeamIntrinsics LoadOusterBeamIntrinsics(const std::filesystem::path& json_path) {
  const std::string file = json_path.string();
  std::string in;
  try {
    in = ReadInputFile(json_path);  // capped (docs/hardening.md, "Limits")
  } catch (const InputFileError& e) {
    throw SensorConfigError(file + ": the beam metadata file: " + e.what());
  }
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw SensorConfigError(file + ": not valid JSON: " + e.what());
  }
  if (!root.is_object()) throw SensorConfigError(file + ": the top level must be an object");
  // Firmware 2.x and later nest the intrinsics under "beam_intrinsics".
  const nlohmann::json& obj =
      root.contains("beam_intrinsics") && root["beam_intrinsics"].is_object()
          ? root["beam_intrinsics"]
          : root;
  BeamIntrinsics b;
  b.altitude_deg = ReadAngles(obj, "beam_altitude_angles", file);
  b.azimuth_deg = ReadAngles(obj, "beam_azimuth_angles", file);
  const std::string key = "lidar_origin_to_beam_origin_mm";
  if (!obj.contains(key) || !obj[key].is_number()) {
    throw SensorConfigError(file + ": key '" + key + "' is missing or not a number");
  }
  b.origin_to_beam_origin_m = obj[key].get<double>() * 1e-3;
  try {
    b.Validate();
  } catch (const SensorConfigError& e) {
    throw SensorConfigError(file + ": " + e.what());
  }
  return b;
}

ValidationReport Os0Config::Validate() const {
  ValidationReport report = RangeReport(*this);
  if (report.ok()) {
    if (columns != 512 && columns != 1024 && columns != 2048) {
      report.Error("columns", "must be 512, 1024 or 2048, got " + std::to_string(columns));
    }
    if (rate_hz != 10.0 && rate_hz != 20.0) {
      report.Error("rate_hz", "must be 10 or 20, got " + ParamNumber(rate_hz));
    }
    if (columns == 2048 && rate_hz != 10.0) {
      report.Error("columns+rate_hz", "2048 columns run only at 10 Hz (as the OS0)");
    }
    if (max_range_m <= min_range_m) report.Error("max_range_m", "must exceed min_range_m");
  }
  try {
    beams.Validate();
    if (rings() != kOs0Channels) {
      report.Error("beams",
                   "the OS0-32 has 32 beams; the beam metadata has " + std::to_string(rings()));
    }
    if (max_range_m <= beams.origin_to_beam_origin_m) {
      report.Error("max_range_m", "must exceed lidar_origin_to_beam_origin");
    }
  } catch (const SensorConfigError& e) {
    report.Error("beams", e.what());
  }
  report.Merge("faults", faults.Validate());
  return report;
}

Eigen::Isometry3d SensorMotion::At(double dt_s) const {
  Eigen::Isometry3d X = X_WS;
  const double angle = w_W.norm() * dt_s;
  if (angle != 0.0) {
    X.linear() = Eigen::AngleAxisd(angle, w_W.normalized()).toRotationMatrix() * X_WS.linear();
  }
  X.translation() = X_WS.translation() + v_W * dt_s;
  return X;
}

LidarEmulator::LidarEmulator(const Os0Config& config, std::uint64_t seed)
    : config_(config), seed_(seed) {
  const ValidationReport report = config_.Validate();
  if (!report.ok()) throw SensorConfigError("lidar." + report.errors.front().ToString());
  const int rings = config_.rings(), columns = config_.columns;
  const double n = config_.beams.origin_to_beam_origin_m;
  for (int c = 0; c < columns; ++c) {
    // Ouster's formulas give L; S = Rz(pi) L negates x and y.
    const double theta = 2.0 * std::numbers::pi * (1.0 - static_cast<double>(c) / columns);
    origin_S_.emplace_back(-n * std::cos(theta), -n * std::sin(theta), 0.0);
    for (int r = 0; r < rings; ++r) {
      const double phi = config_.beams.altitude_deg[static_cast<size_t>(r)] * kDegToRad;
      const double az = theta - config_.beams.azimuth_deg[static_cast<size_t>(r)] * kDegToRad;
      dir_S_.emplace_back(-std::cos(az) * std::cos(phi), -std::sin(az) * std::cos(phi),
                          std::sin(phi));
    }
  }
}

Eigen::Vector3d LidarEmulator::BeamDirection_S(int ring, int column) const {
  return dir_S_[static_cast<size_t>(column) * static_cast<size_t>(config_.rings()) +
                static_cast<size_t>(ring)];
}

Eigen::Vector3d LidarEmulator::BeamOrigin_S(int column) const {
  return origin_S_[static_cast<size_t>(column)];
}

std::optional<LidarFrame> LidarEmulator::Scan(const EmbreeScene& scene, const SensorMotion& motion,
                                              double stamp_s) const {
  if (!std::isfinite(stamp_s) || !motion.X_WS.matrix().allFinite() || !motion.v_W.allFinite() ||
      !motion.w_W.allFinite()) {
    throw SensorConfigError("lidar scan: stamp, sensor pose and velocity must be finite");
  }
  const LidarFaults& faults = config_.faults;
  const long long frame_index = std::llround(stamp_s * config_.rate_hz);
  for (const ReducedRate& rr : faults.reduced_rates) {
    if (InInterval(stamp_s, rr.start_s, rr.end_s) && frame_index % rr.keep_every_n != 0) {
      return std::nullopt;
    }
  }
  const int rings = config_.rings(), columns = config_.columns;
  const double column_dt_s = config_.period_s() / columns;
  auto in_outage = [&](double t_s) {
    for (const TimeInterval& o : faults.outages) {
      if (InInterval(t_s, o.start_s, o.end_s)) return true;
    }
    return false;
  };
  bool any_column = false;
  for (int c = 0; c < columns && !any_column; ++c)
    any_column = !in_outage(stamp_s + c * column_dt_s);
  if (!any_column) return std::nullopt;

  // One stream per fault kind, seeded for this frame.
  Mt19937_64 noise_rng(StreamSeed(seed_, "lidar/range_noise", stamp_s));
  Mt19937_64 dropout_rng(StreamSeed(seed_, "lidar/dropout", stamp_s));
  Mt19937_64 grazing_rng(StreamSeed(seed_, "lidar/grazing", stamp_s));
  Mt19937_64 dust_rng(StreamSeed(seed_, "lidar/dust", stamp_s));
  const double cos_grazing = std::cos(faults.grazing_angle_rad);
  const bool grazing = faults.grazing_dropout_probability > 0.0;  // the only reader of normals
  const double n = config_.beams.origin_to_beam_origin_m;
  const double tfar_m = config_.max_range_m - n;

  LidarFrame frame;
  frame.stamp_s = stamp_s;
  frame.X_WS = motion.X_WS;
  frame.rings = rings;
  frame.columns = columns;
  frame.range_image_m.assign(static_cast<size_t>(rings) * static_cast<size_t>(columns), 0.f);
  frame.points.reserve(frame.range_image_m.size());
  std::vector<Eigen::Vector3d> dirs_W(static_cast<size_t>(rings));
  std::vector<std::optional<SceneHit>> hits(static_cast<size_t>(rings));
  for (int c = 0; c < columns; ++c) {
    const double t_offset_s = c * column_dt_s;
    if (in_outage(stamp_s + t_offset_s)) continue;
    const Eigen::Isometry3d X_WS = config_.motion_distortion ? motion.At(t_offset_s) : motion.X_WS;
    const Eigen::Vector3d o_W = X_WS * BeamOrigin_S(c);
    // The column's rays share one origin: Embree packets of kPacketSize (the same hits as Cast).
    for (int r = 0; r < rings; ++r)
      dirs_W[static_cast<size_t>(r)] = X_WS.linear() * BeamDirection_S(r, c);
    for (int r0 = 0; r0 < rings; r0 += EmbreeScene::kPacketSize) {
      scene.CastPacket(o_W, &dirs_W[static_cast<size_t>(r0)],
                       std::min(EmbreeScene::kPacketSize, rings - r0), 0.0, tfar_m,
                       &hits[static_cast<size_t>(r0)], grazing);
    }
    for (int r = 0; r < rings; ++r) {
      const Eigen::Vector3d& d_S = BeamDirection_S(r, c);
      const Eigen::Vector3d& d_W = dirs_W[static_cast<size_t>(r)];
      const std::optional<SceneHit>& hit = hits[static_cast<size_t>(r)];
      double t = hit ? hit->range_m : std::numeric_limits<double>::infinity();
      bool from_dust = false;
      for (const DustVolume& dust : faults.dust) {
        const double t_dust = DustReturnRange(dust, o_W, d_W, std::min(t, tfar_m), dust_rng);
        if (t_dust < t) {
          t = t_dust;
          from_dust = true;
        }
      }
      // Each enabled stream draws once per ray, hit or not, so the streams stay aligned.
      bool lost = false;
      if (faults.dropout_probability > 0.0) {
        lost |= Uniform01(dropout_rng) < faults.dropout_probability;
      }
      if (grazing) {
        const bool draw = Uniform01(grazing_rng) < faults.grazing_dropout_probability;
        lost |= draw && hit && !from_dust && std::abs(d_W.dot(hit->normal_W)) < cos_grazing;
      }
      const double noise_m =
          faults.range_noise ? faults.range_sigma_m * StandardNormal(noise_rng) : 0.0;
      if (lost || !std::isfinite(t)) continue;
      const double range_m = n + t + noise_m;
      if (range_m < config_.min_range_m || range_m > config_.max_range_m) continue;
      const Eigen::Vector3d p_S = BeamOrigin_S(c) + (range_m - n) * d_S;
      frame.points.push_back({p_S.cast<float>(), static_cast<float>(range_m),
                              static_cast<std::uint16_t>(r), static_cast<std::uint16_t>(c),
                              static_cast<float>(t_offset_s),
                              from_dust || !hit ? -1 : static_cast<std::int32_t>(hit->geom_id)});
      frame.range_image_m[static_cast<size_t>(r) * static_cast<size_t>(columns) +
                          static_cast<size_t>(c)] = static_cast<float>(range_m);
    }
  }
  return frame;
}

SensorMotion SiteMotion(const mjModel& model, const mjData& data, const std::string& site_name) {
  const int id = mj_name2id(&model, mjOBJ_SITE, site_name.c_str());
  if (id < 0) throw SensorConfigError("site '" + site_name + "' is not in the model");
  SensorMotion m;
  Eigen::Matrix3d R;
  for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = data.site_xmat[9 * id + i];
  m.X_WS.linear() = R;
  m.X_WS.translation() = Eigen::Map<const Eigen::Vector3d>(data.site_xpos + 3 * id);
  mjtNum vel[6];
  mj_objectVelocity(&model, &data, mjOBJ_SITE, id, vel, 0);  // world-aligned, at the site
  m.w_W = Eigen::Vector3d(vel[0], vel[1], vel[2]);
  m.v_W = Eigen::Vector3d(vel[3], vel[4], vel[5]);
  if (!m.X_WS.matrix().allFinite() || !m.v_W.allFinite() || !m.w_W.allFinite()) {
    throw SensorConfigError("site '" + site_name + "': pose or velocity is not finite");
  }
  return m;
}

}  // namespace dwa3d::sim::sensors
