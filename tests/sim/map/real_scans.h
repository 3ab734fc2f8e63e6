// Real OS0-32 frames for the map tests and benchmarks: the scenario's world (world builder ->
// MuJoCo -> Embree), its LiDAR configuration (noise, dust) and seed, and sensor poses along a
// path through the arena (start, the scenario's goals; `via_W` inserted after the start); and a
// world whose moving obstacle the test drives (MoverWorld).
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dwa3d/map/occupancy_map.h"
#include "dwa3d/sim/mujoco_handle.h"
#include "dwa3d/sim/run/mover.h"
#include "dwa3d/sim/sensors/embree_scene.h"
#include "dwa3d/sim/sensors/lidar.h"
#include "dwa3d/sim/world/scenario.h"
#include "dwa3d/sim/world/world_builder.h"

namespace dwa3d::testing {

struct RealScans {
  std::string name;
  OccupancyMapParams map;  // the scenario's map parameters
  std::vector<Eigen::Isometry3d> X_WS;
  std::vector<std::vector<Eigen::Vector3f>> points_S;
};

inline RealScans MakeRealScans(const std::filesystem::path& source_dir, const std::string& name,
                               int count, const std::vector<Eigen::Vector3d>& via_W = {}) {
  namespace sim = dwa3d::sim;
  const sim::world::Scenario scenario =
      sim::world::LoadScenario(source_dir / "scenarios" / (name + ".yaml"));
  const auto vehicle = source_dir / "models/hexarotor_f550.xml";
  const std::string mjcf = sim::world::BuildWorldMjcf(scenario, vehicle);
  const sim::run::SimulationConfig config = sim::world::ToSimulationConfig(scenario, "world.xml");
  sim::ModelPtr model = sim::LoadModelString(mjcf);
  sim::DataPtr data = sim::MakeData(*model);
  mj_forward(model.get(), data.get());
  if (!sim::TakeMujocoWarnings().empty() || !sim::ActiveWarnings(*data).empty()) {
    throw std::runtime_error(name + ": MuJoCo warned while building the world");
  }
  sim::sensors::SceneConfig scene_config;
  scene_config.excluded_root_body = config.vehicle_body;
  sim::sensors::EmbreeScene scene(*model, scene_config);
  scene.Update(*data);
  const sim::sensors::LidarEmulator lidar(config.lidar, config.seed);

  std::vector<Eigen::Vector3d> path = {config.start_p_W};
  path.insert(path.end(), via_W.begin(), via_W.end());
  path.insert(path.end(), config.goals_W.begin(), config.goals_W.end());
  std::vector<double> along = {0.0};
  for (std::size_t i = 1; i < path.size(); ++i)
    along.push_back(along.back() + (path[i] - path[i - 1]).norm());
  RealScans out;
  out.name = name;
  out.map = config.navigator.map;
  constexpr double kLidarAboveBody_m = 0.113;  // site lidar_os0 in models/hexarotor_f550.xml
  std::size_t seg = 1;
  for (int k = 0; k < count; ++k) {
    const double s = along.back() * (k + 0.5) / count;
    while (seg + 1 < path.size() && along[seg] < s) ++seg;
    const Eigen::Vector3d d = path[seg] - path[seg - 1];
    const double f = (s - along[seg - 1]) / std::max(1e-9, along[seg] - along[seg - 1]);
    sim::sensors::SensorMotion motion;
    motion.X_WS.linear() =
        Eigen::AngleAxisd(std::atan2(d.y(), d.x()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    motion.X_WS.translation() = path[seg - 1] + f * d + Eigen::Vector3d(0, 0, kLidarAboveBody_m);
    motion.v_W = 0.5 * d.normalized();
    const auto frame = lidar.Scan(scene, motion, 0.1 * k);
    if (!frame) continue;
    std::vector<Eigen::Vector3f> pts;
    pts.reserve(frame->points.size());
    for (const auto& p : frame->points) pts.push_back(p.p_S);
    out.X_WS.push_back(frame->X_WS);
    out.points_S.push_back(std::move(pts));
  }
  return out;
}

// Paths: around the wall (the straight line grazes its top), along the tunnel's axis.
inline RealScans WallArenaScans(const std::filesystem::path& source_dir, int count) {
  return MakeRealScans(source_dir, "wall_lateral", count, {Eigen::Vector3d(0.0, 1.3, 1.3)});
}
inline RealScans TunnelScans(const std::filesystem::path& source_dir, int count) {
  return MakeRealScans(source_dir, "tunnel", count);
}

// A scenario's world whose one moving obstacle is driven by hand (the ghost and tracker tests):
// its MuJoCo model, Embree scene, LiDAR (configuration, noise and seed) and the obstacle's script.
struct MoverWorld {
  explicit MoverWorld(const sim::world::Scenario& scenario, const std::filesystem::path& vehicle)
      : config(sim::world::ToSimulationConfig(scenario, "world.xml")),
        model(sim::LoadModelString(sim::world::BuildWorldMjcf(scenario, vehicle))),
        data(sim::MakeData(*model)),
        mocap(model->body_mocapid[mj_name2id(model.get(), mjOBJ_BODY,
                                             config.movers.front().body.c_str())]),
        scene(*model, SceneConfigOf(config)),
        lidar(config.lidar, config.seed),
        mover(scenario.world.moving_obstacles.front().script) {}

  // The obstacle moved to where its script has it at t_s, then a frame from `motion`. c_W: the
  // obstacle's centre.
  std::optional<sim::sensors::LidarFrame> Scan(double t_s, const sim::sensors::SensorMotion& motion,
                                               Eigen::Vector3d* c_W) {
    *c_W = mover.Advance(t_s, motion.X_WS.translation(), 0.0, {0, 0, 0});
    for (int i = 0; i < 3; ++i) data->mocap_pos[3 * mocap + i] = (*c_W)[i];
    mj_kinematics(model.get(), data.get());
    scene.Update(*data);
    return lidar.Scan(scene, motion, t_s);
  }

  static sim::sensors::SceneConfig SceneConfigOf(const sim::run::SimulationConfig& c) {
    sim::sensors::SceneConfig scene_config;
    scene_config.excluded_root_body = c.vehicle_body;
    return scene_config;
  }

  const sim::run::SimulationConfig config;
  sim::ModelPtr model;
  sim::DataPtr data;
  const int mocap;
  sim::sensors::EmbreeScene scene;
  const sim::sensors::LidarEmulator lidar;
  sim::run::Mover mover;
};

}  // namespace dwa3d::testing
