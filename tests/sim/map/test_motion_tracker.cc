// MotionTracker on real OS0-32 frames (Embree LiDAR emulator, the scenario's range noise on): the
// paper's robot (a 0.25 m cylinder) and a 0.5 m box crossing 3 m ahead of a hovering sensor at
// 0.3 and 0.5 m/s are tracked with their velocity; a static arena scanned from a sensor that flies
// through it, and from one that hovers, yields no moving obstacle at all.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "dwa3d/map/motion_tracker.h"
#include "dwa3d/sim/run/mover.h"
#include "real_scans.h"

namespace dwa3d {
namespace {

namespace sim = dwa3d::sim;

struct TrackStats {
  int scans_moving = 0;   // scans while the obstacle moves, 1.5 s after it starts
  int scans_tracked = 0;  // of those, with one obstacle reported at it
  int false_reports = 0;  // obstacles reported away from it, over every scan
  double worst_speed_error_mps = 0.0;
  double worst_heading_error_rad = 0.0;
  double worst_miss_m = 0.0;  // the true centre outside the reported radius, by this much
};

struct Setup {
  double speed_mps = 0.3;
  sim::world::ObstacleType shape = sim::world::ObstacleType::kCylinder;
  bool obstacle = true;           // false: the arena alone
  double sensor_speed_mps = 0.0;  // the sensor flies along +x at this speed
};

TrackStats Track(const Setup& setup) {
  sim::world::Scenario scenario =
      sim::world::LoadScenario(DWA3D_SOURCE_DIR "/scenarios/moving_obstacle_continue.yaml");
  scenario.sensors.lidar.faults.range_noise = true;
  sim::world::MovingObstacle& o = scenario.world.moving_obstacles.front();
  o.shape = setup.shape;
  o.size_m = Eigen::Vector3d(0.5, 0.5, o.height_m);
  o.script.speed_mps = setup.speed_mps;
  o.script.waypoints_W = {{0.6, -2.2, 0.8}, {0.6, 2.2, 0.8}};
  o.script.start = sim::run::MoverStart::kAtTime;
  o.script.start_time_s = 1.0;
  o.script.stop = sim::run::MoverStop::kOnArrival;
  if (!setup.obstacle) o.script.waypoints_W = {{2.8, 2.8, 0.8}, {2.8, 2.8 + 1e-3, 0.8}};
  testing::MoverWorld world(scenario, DWA3D_SOURCE_DIR "/models/hexarotor_f550.xml");
  const sim::run::SimulationConfig& config = world.config;
  OccupancyMap map(config.navigator.map);
  const NavigatorParams& nav = config.navigator;
  MotionTracker tracker(nav.motion_memory_s, nav.motion_window_s, nav.motion_min_speed_mps);

  const double travel_s =
      (o.script.waypoints_W.back() - o.script.waypoints_W.front()).norm() / setup.speed_mps;
  const double end_s = setup.obstacle ? o.script.start_time_s + travel_s : 8.0;
  TrackStats stats;
  std::vector<octomap::OcTreeKey> hit_in_free;
  for (int k = 0; k * 0.1 < end_s; ++k) {
    const double t_s = k * 0.1;
    sim::sensors::SensorMotion motion;
    motion.X_WS.translation() =
        config.start_p_W + Eigen::Vector3d(setup.sensor_speed_mps * t_s, 0, 0.113);
    motion.v_W = Eigen::Vector3d(setup.sensor_speed_mps, 0, 0);
    Eigen::Vector3d c_W;
    const auto frame = world.Scan(t_s, motion, &c_W);
    if (!frame) continue;
    std::vector<Eigen::Vector3f> points_S;
    for (const auto& p : frame->points) points_S.push_back(p.p_S);
    map.InsertScan(points_S, frame->X_WS, &hit_in_free);
    tracker.Update(t_s, hit_in_free, map);

    const double moving_for_s = t_s - o.script.start_time_s;
    // Judged once the voxels it has moved into (memory_s) span its body and a window's fit.
    const bool judged = setup.obstacle &&
                        moving_for_s >= nav.motion_memory_s + nav.motion_window_s &&
                        moving_for_s < travel_s;
    int at_it = 0;
    for (const MovingObstacle& m : tracker.obstacles()) {
      const double off = (m.p_W - c_W).head<2>().norm();
      if (!setup.obstacle || off > 1.0) {
        ++stats.false_reports;
        continue;
      }
      ++at_it;
      if (!judged) continue;
      const Eigen::Vector2d v_true =
          (o.script.waypoints_W.back() - o.script.waypoints_W.front()).head<2>().normalized() *
          setup.speed_mps;
      const Eigen::Vector2d v = m.v_W.head<2>();
      stats.worst_speed_error_mps =
          std::max(stats.worst_speed_error_mps, std::abs(v.norm() - v_true.norm()));
      stats.worst_heading_error_rad =
          std::max(stats.worst_heading_error_rad,
                   std::abs(std::atan2(v.x() * v_true.y() - v.y() * v_true.x(), v.dot(v_true))));
      stats.worst_miss_m = std::max(stats.worst_miss_m, off - m.radius_m);
    }
    if (judged) {
      ++stats.scans_moving;
      if (at_it == 1) ++stats.scans_tracked;
    }
  }
  std::printf(
      "tracked in %d of %d scans; worst speed error %.3f m/s, heading error %.3f rad, centre "
      "beyond the radius by %.3f m; %d false reports\n",
      stats.scans_tracked, stats.scans_moving, stats.worst_speed_error_mps,
      stats.worst_heading_error_rad, stats.worst_miss_m, stats.false_reports);
  return stats;
}

void ExpectTracked(const TrackStats& s) {
  EXPECT_GT(s.scans_moving, 10);
  EXPECT_GE(s.scans_tracked, s.scans_moving * 9 / 10);
  EXPECT_LE(s.worst_speed_error_mps, 0.1);
  EXPECT_LE(s.worst_heading_error_rad, 0.3);
  EXPECT_LE(s.worst_miss_m, 0.1);
  EXPECT_EQ(s.false_reports, 0);
}

TEST(MotionTracker, PaperRobotAt03IsTrackedWithItsVelocity) {
  ExpectTracked(Track({.speed_mps = 0.3}));
}

TEST(MotionTracker, BoxAt05IsTrackedWithItsVelocity) {
  ExpectTracked(Track({.speed_mps = 0.5, .shape = sim::world::ObstacleType::kBox}));
}

// Range noise makes surfaces flicker, and a sensor that moves sees them anew: none of it moves.
TEST(MotionTracker, StaticArenaHasNoMovingObstacle) {
  for (double sensor_speed : {0.0, 0.3}) {
    SCOPED_TRACE(sensor_speed);
    const TrackStats s = Track({.obstacle = false, .sensor_speed_mps = sensor_speed});
    EXPECT_EQ(s.false_reports, 0);
  }
}

}  // namespace
}  // namespace dwa3d
