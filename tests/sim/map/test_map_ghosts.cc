// Ghosts: how long the map keeps the voxels a moving obstacle has left. The paper's moving robot
// (scenarios/moving_obstacle_continue.yaml: a 0.25 m cylinder crossing at 0.3 m/s) and a box
// crossing at 0.5 m/s are scanned by a hovering OS0-32 (Embree emulator, the scenario's noise) at
// 10 Hz. A voxel is a ghost from the first scan whose rays pass through it after the obstacle has
// left it, until it reads free. Every ghost must clear within 5 scans (0.5 s).
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>

#include "dwa3d/sim/run/mover.h"
#include "real_scans.h"

namespace dwa3d {
namespace {

namespace sim = dwa3d::sim;

struct GhostStats {
  int tracked = 0;                 // voxels the map held occupied when the obstacle left them
  int seen = 0;                    // of those, seen through afterwards while still left
  int uncleared = 0;               // seen through but still occupied when the run ended
  int max_scans = 0;               // see-through scans until free, the worst cleared voxel
  std::vector<int> scans_to_free;  // per cleared voxel, sorted
};

// Distance from p to the obstacle's volume (0 inside).
double DistanceTo(const sim::world::MovingObstacle& o, const Eigen::Vector3d& c_W,
                  const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d d = p_W - c_W;
  if (o.shape == sim::world::ObstacleType::kBox) {
    const Eigen::Vector3d out = (d.cwiseAbs() - 0.5 * o.size_m).cwiseMax(0.0);
    return out.norm();
  }
  const double r = std::max(0.0, std::hypot(d.x(), d.y()) - o.radius_m);
  const double h = std::max(0.0, std::abs(d.z()) - 0.5 * o.height_m);
  return std::hypot(r, h);
}

GhostStats MeasureGhosts(const std::string& scenario_name, double speed_mps,
                         sim::world::ObstacleType shape, bool discretize = false) {
  sim::world::Scenario scenario =
      sim::world::LoadScenario(DWA3D_SOURCE_DIR "/scenarios/" + scenario_name + ".yaml");
  EXPECT_EQ(scenario.world.moving_obstacles.size(), 1u);
  sim::world::MovingObstacle& o = scenario.world.moving_obstacles.front();
  o.shape = shape;
  o.size_m = Eigen::Vector3d(0.5, 0.5, o.height_m);
  o.script.speed_mps = speed_mps;
  o.script.start = sim::run::MoverStart::kAtTime;
  o.script.start_time_s = 1.0;  // let the map see the obstacle at rest first
  o.script.stop = sim::run::MoverStop::kOnArrival;
  testing::MoverWorld world(scenario, DWA3D_SOURCE_DIR "/models/hexarotor_f550.xml");
  const sim::run::SimulationConfig& config = world.config;
  OccupancyMapParams map_params = config.navigator.map;
  map_params.discretize = discretize;
  OccupancyMap map(map_params);
  octomap::OcTree rays(config.navigator.map.resolution_m);  // for computeRayKeys only

  sim::sensors::SensorMotion motion;  // hovering at the start, facing the crossing
  motion.X_WS.translation() = config.start_p_W + Eigen::Vector3d(0, 0, 0.113);
  const double scan_period_s = 0.1;
  const double travel_s =
      (o.script.waypoints_W.back() - o.script.waypoints_W.front()).norm() / speed_mps;
  const int scans = static_cast<int>((o.script.start_time_s + travel_s + 2.0) / scan_period_s);

  struct Track {
    bool left = false;  // the obstacle has left it while the map held it occupied
    int seen = 0;       // see-through scans since
    bool cleared = false;
  };
  std::map<octomap::OcTreeKey, Track,
           bool (*)(const octomap::OcTreeKey&, const octomap::OcTreeKey&)>
      tracks([](const octomap::OcTreeKey& a, const octomap::OcTreeKey& b) {
        return std::lexicographical_compare(&a[0], &a[0] + 3, &b[0], &b[0] + 3);
      });
  // Beyond half a voxel diagonal plus the range noise (3 sigma), no return of the obstacle lands.
  const double half_diag_m = 0.5 * std::sqrt(3.0) * config.navigator.map.resolution_m +
                             3.0 * config.lidar.faults.range_sigma_m;
  GhostStats stats;
  octomap::KeyRay ray;
  for (int k = 0; k < scans; ++k) {
    const double t_s = k * scan_period_s;
    Eigen::Vector3d c_W;
    const auto frame = world.Scan(t_s, motion, &c_W);
    EXPECT_TRUE(frame.has_value());
    if (!frame) continue;
    std::vector<Eigen::Vector3f> points_S;
    for (const auto& p : frame->points) points_S.push_back(p.p_S);
    map.InsertScan(points_S, frame->X_WS);

    // The voxels this scan's rays passed through (not their end voxels), near the track.
    std::set<octomap::OcTreeKey, decltype(tracks.key_comp())> passed(tracks.key_comp());
    const Eigen::Vector3d o_W = frame->X_WS.translation();
    for (const auto& p : points_S) {
      const Eigen::Vector3d e_W = frame->X_WS * p.cast<double>();
      if ((e_W.x() - c_W.x()) * (o_W.x() - c_W.x()) > 0 &&
          std::min(std::abs(e_W.x() - c_W.x()), std::abs(o_W.x() - c_W.x())) > 0.6)
        continue;  // the ray never comes near the obstacle's line
      if (!rays.computeRayKeys({float(o_W.x()), float(o_W.y()), float(o_W.z())},
                               {float(e_W.x()), float(e_W.y()), float(e_W.z())}, ray))
        continue;
      for (const auto& key : ray) {
        const octomap::point3d v = rays.keyToCoord(key);
        if (std::abs(v.x() - c_W.x()) < 0.6) passed.insert(key);
      }
    }
    // Voxels the obstacle has left (beyond a voxel's half diagonal) that the map holds occupied
    // start a track; a track counts see-through scans until the voxel reads free.
    for (const auto& key : passed) {
      const octomap::point3d v = rays.keyToCoord(key);
      const Eigen::Vector3d v_W(v.x(), v.y(), v.z());
      auto it = tracks.find(key);
      if (it == tracks.end()) continue;
      Track& tr = it->second;
      if (!tr.left || tr.cleared) continue;
      if (DistanceTo(o, c_W, v_W) <= half_diag_m) continue;  // the obstacle is back
      ++tr.seen;
      if (map.OccupancyAt(key) != Occupancy::kOccupied) {
        tr.cleared = true;
        stats.scans_to_free.push_back(tr.seen);
      }
    }
    // Start tracks: occupied voxels within the obstacle's reach that it does not touch now.
    const double reach_m = 0.5 * std::max(o.size_m.x(), 2 * o.radius_m) + 0.3;
    for (double x = c_W.x() - reach_m; x <= c_W.x() + reach_m; x += 0.1) {
      for (double y = -2.7; y <= 2.7; y += 0.1) {
        for (double z = 0.05; z <= c_W.z() + 0.5 * o.height_m + 0.2; z += 0.1) {
          const octomap::OcTreeKey key = rays.coordToKey(x, y, z);
          const octomap::point3d c = rays.keyToCoord(key);
          const Eigen::Vector3d cv_W(c.x(), c.y(), c.z());
          if (map.OccupancyAt(key) != Occupancy::kOccupied) continue;
          if (DistanceTo(o, c_W, cv_W) <= half_diag_m) continue;
          if (cv_W.z() < 0.15) continue;  // the floor
          Track& tr = tracks[key];
          if (!tr.left) ++stats.tracked;
          tr.left = true;
        }
      }
    }
  }
  for (const auto& [key, tr] : tracks) {
    if (tr.seen > 0) ++stats.seen;
    if (tr.seen > 0 && !tr.cleared) ++stats.uncleared;
  }
  for (int s : stats.scans_to_free) stats.max_scans = std::max(stats.max_scans, s);
  std::sort(stats.scans_to_free.begin(), stats.scans_to_free.end());
  return stats;
}

void Report(const char* what, const GhostStats& s) {
  const auto& v = s.scans_to_free;
  const auto at = [&](double q) {
    return v.empty() ? 0 : v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
  };
  std::printf(
      "%s: %d ghost voxels, %d seen through, scans to free: median %d, p95 %d, max %d, "
      "never cleared %d\n",
      what, s.tracked, s.seen, at(0.5), at(0.95), s.max_scans, s.uncleared);
}

// The bound: every ghost seen through reads free within 5 scans (0.5 s at 10 Hz).
void ExpectClearedWithinFiveScans(const GhostStats& s) {
  EXPECT_GT(s.seen, 20);
  EXPECT_EQ(s.uncleared, 0);
  EXPECT_LE(s.max_scans, 5);
}

TEST(MapGhosts, PaperRobotAt03ClearsWithinFiveScans) {
  const GhostStats s =
      MeasureGhosts("moving_obstacle_continue", 0.3, sim::world::ObstacleType::kCylinder);
  Report("cylinder 0.3 m/s", s);
  ExpectClearedWithinFiveScans(s);
}

// OctoMap's discretized insertion casts one ray per end voxel, to its centre: from a hovering
// sensor always the same rays, and voxels between them are never cleared.
TEST(MapGhosts, DiscretizedRaysNeverClearSomeVoxels) {
  const GhostStats s = MeasureGhosts("moving_obstacle_continue", 0.3,
                                     sim::world::ObstacleType::kCylinder, /*discretize=*/true);
  Report("cylinder 0.3 m/s, discretized", s);
  EXPECT_GT(s.uncleared, 20);
}

TEST(MapGhosts, BoxAt05ClearsWithinFiveScans) {
  const GhostStats s =
      MeasureGhosts("moving_obstacle_continue", 0.5, sim::world::ObstacleType::kBox);
  Report("box 0.5 m/s", s);
  ExpectClearedWithinFiveScans(s);
}

}  // namespace
}  // namespace dwa3d
