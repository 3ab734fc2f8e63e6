// dwa3d-sim lidar: casts one OS0-32 frame from a given sensor pose on an MJCF model's geoms and
// writes the point cloud (sensor frame) as CSV. Bad input: a message on stderr and exit code 2,
// with no output file written.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "dwa3d/sim/atomic_file.h"
#include "dwa3d/sim/mujoco_handle.h"
#include "dwa3d/sim/sensors/embree_scene.h"
#include "dwa3d/sim/sensors/lidar.h"
#include "dwa3d/sim/sensors/lidar_json.h"

namespace dwa3d::sim::apps {
namespace {

struct LidarOptions {
  std::string model;
  std::vector<double> pose;  // x y z roll pitch yaw
  std::string out;
  std::optional<int> columns;
  std::string config;
  std::string beams;
  std::string range_image;
  std::uint64_t seed = 0;
  double stamp_s = 0.0;
  std::string exclude_body = "hexarotor";
};

class LidarInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Atomic write; a file that cannot be written is bad input (a wrong --out).
void WriteAtomically(const std::filesystem::path& path, const std::string& text) {
  try {
    WriteFileAtomically(path, text);
  } catch (const std::runtime_error& e) {
    throw LidarInputError(e.what());
  }
}

std::string CloudCsv(const sensors::LidarFrame& frame) {
  std::string s = "x,y,z,range,ring,column,t_offset\n";
  s.reserve(frame.points.size() * 64);
  char line[160];
  for (const sensors::LidarPoint& p : frame.points) {
    // + 0.0 turns -0 into 0.
    std::snprintf(line, sizeof line, "%.6f,%.6f,%.6f,%.6f,%u,%u,%.9f\n", p.p_S.x() + 0.0,
                  p.p_S.y() + 0.0, p.p_S.z() + 0.0, double{p.range_m}, unsigned{p.ring},
                  unsigned{p.column}, double{p.t_offset_s});
    s += line;
  }
  return s;
}

// One row per ring (ring 0 first), one value per column; 0 where there was no return.
std::string RangeImageCsv(const sensors::LidarFrame& frame) {
  std::string s;
  char value[32];
  for (int r = 0; r < frame.rings; ++r) {
    for (int c = 0; c < frame.columns; ++c) {
      std::snprintf(value, sizeof value, c ? ",%.6f" : "%.6f", frame.RangeAt(r, c));
      s += value;
    }
    s += '\n';
  }
  return s;
}

int RunLidar(const LidarOptions& opt) {
  if (opt.pose.size() != 6) throw LidarInputError("--pose needs 6 numbers: x y z roll pitch yaw");
  for (double v : opt.pose) {
    if (!std::isfinite(v)) throw LidarInputError("--pose: every value must be finite");
  }
  // Embree works in floats: positions past the coordinate limit (docs/hardening.md) are refused.
  for (int i = 0; i < 3; ++i) {
    if (std::abs(opt.pose[i]) > 1e4) {
      throw LidarInputError("--pose: x, y and z must be within +-1e4 m");
    }
    if (std::abs(opt.pose[i + 3]) > 100.0) {
      throw LidarInputError("--pose: roll, pitch and yaw must be within +-100 rad");
    }
  }
  if (std::abs(opt.stamp_s) > 1e6) throw LidarInputError("--stamp: must be within +-1e6 s");
  // Both outputs' folders before any work, so that a refusal writes neither.
  for (const std::string& f : {opt.out, opt.range_image}) {
    const std::filesystem::path p(f);
    std::error_code ec;
    if (!f.empty() && !std::filesystem::is_directory(
                          p.has_parent_path() ? p.parent_path() : std::filesystem::path("."), ec)) {
      throw LidarInputError(f + ": the output folder does not exist");
    }
  }
  sensors::Os0Config config =
      opt.config.empty() ? sensors::Os0Config{} : sensors::LoadOs0ConfigJson(opt.config);
  if (!opt.beams.empty()) config.beams = sensors::LoadOusterBeamIntrinsics(opt.beams);
  if (opt.columns) config.columns = *opt.columns;
  const sensors::LidarEmulator lidar(config, opt.seed);  // validates

  const ModelPtr model = LoadModelFile(opt.model);
  for (const std::string& w : TakeMujocoWarnings()) {
    std::cerr << opt.model << ": MuJoCo warning: " << w << "\n";
  }
  const DataPtr data = MakeData(*model);
  mj_forward(model.get(), data.get());
  sensors::SceneConfig scene_config;
  scene_config.excluded_root_body = opt.exclude_body;
  std::optional<sensors::EmbreeScene> built;
  try {
    built.emplace(*model, scene_config);
  } catch (const sensors::SceneError& e) {
    throw LidarInputError(opt.model + ": the LiDAR cannot see the world: " + e.what());
  }
  sensors::EmbreeScene& scene = *built;
  scene.Update(*data);
  for (const std::string& w : scene.warnings()) std::cerr << opt.model << ": " << w << "\n";

  sensors::SensorMotion motion;
  motion.X_WS.translation() = Eigen::Vector3d(opt.pose[0], opt.pose[1], opt.pose[2]);
  motion.X_WS.linear() = (Eigen::AngleAxisd(opt.pose[5], Eigen::Vector3d::UnitZ()) *
                          Eigen::AngleAxisd(opt.pose[4], Eigen::Vector3d::UnitY()) *
                          Eigen::AngleAxisd(opt.pose[3], Eigen::Vector3d::UnitX()))
                             .toRotationMatrix();
  const std::optional<sensors::LidarFrame> frame = lidar.Scan(scene, motion, opt.stamp_s);
  if (!frame) {
    throw LidarInputError("the configured faults deliver no frame at stamp " +
                          std::to_string(opt.stamp_s) + " s");
  }
  // Render both before writing either, so that an error leaves no partial output.
  const std::string cloud = CloudCsv(*frame);
  const std::string image = opt.range_image.empty() ? "" : RangeImageCsv(*frame);
  WriteAtomically(opt.out, cloud);
  if (!opt.range_image.empty()) WriteAtomically(opt.range_image, image);
  std::cout << "wrote " << frame->points.size() << " points of " << frame->rings * frame->columns
            << " rays to " << opt.out << "\n";
  return 0;
}

}  // namespace

void AddLidarCommand(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<LidarOptions>();
  CLI::App* cmd = app.add_subcommand(
      "lidar", "Cast one Ouster OS0-32 frame from a sensor pose and write the cloud as CSV");
  cmd->add_option("--model", opt->model, "MJCF model file (as MuJoCo loads it)")->required();
  cmd->add_option("--pose", opt->pose,
                  "sensor pose in the world frame: x y z (m) roll pitch yaw (rad, R = Rz Ry Rx)")
      ->required()
      ->expected(6);
  cmd->add_option("--out", opt->out, "output CSV: x,y,z,range,ring,column,t_offset")->required();
  cmd->add_option("--columns", opt->columns, "columns per frame: 512, 1024 or 2048");
  cmd->add_option("--config", opt->config,
                  "LiDAR configuration JSON (columns, rate_hz, min_range_m, max_range_m, "
                  "motion_distortion, beam_metadata, faults)");
  cmd->add_option("--beams", opt->beams, "Ouster sensor metadata JSON with the beam angles");
  cmd->add_option("--range-image", opt->range_image, "also write the range image as CSV");
  cmd->add_option("--seed", opt->seed, "seed of the noise and fault streams")
      ->check(SeedText())
      ->capture_default_str();
  cmd->add_option("--stamp", opt->stamp_s, "frame time (s)")
      ->check(FiniteNumber())
      ->capture_default_str();
  cmd->add_option("--exclude-body", opt->exclude_body,
                  "root body whose subtree the sensor does not see (\"\" for none)")
      ->capture_default_str();
  cmd->callback([opt, &exit_code] {
    try {
      exit_code = RunLidar(*opt);
    } catch (const std::exception& e) {
      std::cerr << "dwa3d-sim lidar: " << OneLine(e.what()) << "\n";
      exit_code = 2;
    }
  });
}

}  // namespace dwa3d::sim::apps
