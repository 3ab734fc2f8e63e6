// Navigator on recorded-style inputs: a kinematic drone (each command held for T) flying in an
// analytic box scene scanned by an OS0-like sensor, so every input is reproducible.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dwa3d/map/octree_access.h"
#include "dwa3d/navigator.h"
#include "dwa3d/test/box_scene.h"

namespace dwa3d {
namespace {

using testing::BoxScene;
using testing::PoseXYZYaw;

constexpr double kT = 0.1;

NavigatorParams Params(GlobalVariant variant, ReplanPolicy replan = ReplanPolicy::kNever) {
  NavigatorParams p;
  p.map.max_range_m = 6.0;
  p.global.variant = variant;
  p.global.max_iterations = 1500;
  p.global.safety_distance_m = 0.4;
  p.global.bounds_W =
      Eigen::AlignedBox3d(Eigen::Vector3d(-2.9, -2.9, 0.1), Eigen::Vector3d(2.9, 2.9, 2.9));
  p.replan = replan;
  return p;
}

struct Record {
  double t;
  Eigen::Vector3d p_W;
  double yaw_rad;
  NavigatorOutput out;
  std::vector<Eigen::Vector3d> path;
};

// Flies the mission for at most max_s simulated seconds; scans at 5 Hz. `before_cycle` may change
// the scene (a new obstacle appears).
template <typename Hook>
std::vector<Record> Fly(Navigator& nav, BoxScene& scene, Pose start, double max_s,
                        Hook before_cycle) {
  // Takeoff: the column below the start was flown through, so it is free (the sim does the same).
  nav.MarkTakeoffArea(start.p_W, nav.params().dwa.r_drone_m, 0.0, start.p_W.z());
  Pose pose = start;
  Twist v;
  std::vector<Record> log;
  for (int k = 0; k * kT <= max_s; ++k) {
    const double t = k * kT;
    before_cycle(t, scene);
    const Eigen::Isometry3d X_WB = PoseXYZYaw(pose.p_W, pose.yaw_rad);
    PointCloud cloud;
    const bool scan = k % 2 == 0;  // 1024 columns as the OS0-32: sparser scans leave unknown
                                   // holes that DWA-3D (unknown as obstacle) must respect
    if (scan) {
      cloud = scene.scan(PoseXYZYaw(pose.p_W + Eigen::Vector3d(0, 0, 0.1), pose.yaw_rad), 32, 1024,
                         8.0);
      cloud.stamp_s = t;
    }
    const NavigatorOutput out = nav.Update(t, X_WB, v, scan ? &cloud : nullptr);
    log.push_back({t, pose.p_W, pose.yaw_rad, out, nav.path()});
    if (nav.MissionComplete()) break;
    v = out.command;
    pose = PredictPose(pose, v, kT);
  }
  return log;
}

std::vector<Record> Fly(Navigator& nav, BoxScene& scene, Pose start, double max_s) {
  return Fly(nav, scene, start, max_s, [](double, BoxScene&) {});
}

TEST(Navigator, RejectsBadMissions) {
  EXPECT_THROW(Navigator(Params(GlobalVariant::kNaive), {}), std::invalid_argument);
  EXPECT_THROW(Navigator(Params(GlobalVariant::kNaive), {{0, std::nan(""), 1}}),
               std::invalid_argument);
  NavigatorParams bad = Params(GlobalVariant::kNaive);
  bad.acceptance_radius_m = 0;
  EXPECT_THROW(Navigator(bad, {{1, 0, 1}}), std::invalid_argument);
  bad = Params(GlobalVariant::kNaive);
  bad.dwa.alpha = 0.9;
  try {
    Navigator(bad, {{1, 0, 1}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dwa.alpha+beta+gamma"), std::string::npos) << e.what();
  }
}

TEST(Navigator, WaitsForTheMapThenHoversAtTheGoal) {
  BoxScene scene;
  Navigator nav(Params(GlobalVariant::kNaive), {{1.5, 0.5, 1.2}});
  const NavigatorOutput waiting = nav.Update(0.0, PoseXYZYaw({-1.5, 0, 1}, 0), {}, nullptr);
  EXPECT_EQ(waiting.state, NavigatorState::kWaitingForMap);
  EXPECT_EQ(waiting.command.vx_mps, 0.0);
  const auto log = Fly(nav, scene, {{-1.5, 0, 1}, 0.0}, 60.0);
  ASSERT_TRUE(nav.MissionComplete()) << "last position " << log.back().p_W.transpose();
  EXPECT_EQ(log.back().out.state, NavigatorState::kGoalReached);
  EXPECT_LE((log.back().p_W - Eigen::Vector3d(1.5, 0.5, 1.2)).norm(), 0.2);
  // Once there, it hovers and stays reached.
  for (int i = 1; i <= 5; ++i) {
    const NavigatorOutput out =
        nav.Update(log.back().t + i * kT, PoseXYZYaw(log.back().p_W, 0.0), {}, nullptr);
    EXPECT_EQ(out.state, NavigatorState::kGoalReached);
    EXPECT_EQ(out.command.vx_mps, 0.0);
    EXPECT_EQ(out.command.vz_mps, 0.0);
    EXPECT_EQ(out.command.wz_radps, 0.0);
  }
  for (const Record& r : log) EXPECT_NE(r.out.state, NavigatorState::kEmergencyBrake) << r.t;
}

// The vertical preset hovering 0.31 m before a goal that lies 1 m before a wall (the
// wall_vertical_rrt_star_size_aware finding): with the paper's full beam, climbing in place (an
// empty, upward beam, Dist = 1) outscores hovering in front of the wall, and the drone rose above
// the goal; with the goal horizon it does not climb, and it flies on to the goal.
TEST(Navigator, GoalHorizonKeepsTheVerticalPresetFromClimbingAwayFromTheGoal) {
  const Eigen::Vector3d goal(2.0, 0, 1.0);
  const Eigen::Vector3d p_W = goal - Eigen::Vector3d(0.31, 0, 0);
  for (const bool horizon : {true, false}) {
    SCOPED_TRACE(horizon ? "goal_horizon on" : "goal_horizon off");
    BoxScene scene;  // the room's +x wall is at x = 3
    NavigatorParams p = Params(GlobalVariant::kNaive);
    p.dwa = Dwa3dParams::Vertical();
    p.goal_horizon = horizon;
    Navigator nav(p, {goal});
    // The space around it was flown through and seen on the way (the OS0-32's +-45 deg leaves the
    // cone above unobserved from here).
    nav.MarkTakeoffArea(p_W, 1.2, 0.2, 2.5);
    NavigatorOutput out;
    for (int k = 0; k < 5; ++k) {  // hovering there, scanning
      PointCloud cloud =
          scene.scan(PoseXYZYaw(p_W + Eigen::Vector3d(0, 0, 0.1), 0.0), 32, 1024, 8.0);
      cloud.stamp_s = k * kT;
      out = nav.Update(k * kT, PoseXYZYaw(p_W, 0.0), {}, &cloud);
    }
    ASSERT_FALSE(out.dwa.emergency_brake);
    if (horizon) {
      EXPECT_LE(out.command.vz_mps, 0.0);
      EXPECT_GT(out.command.vx_mps, 0.0);
    } else {
      EXPECT_GT(out.command.vz_mps, 0.0);  // the paper's beam: climb in place
    }
  }
}

TEST(Navigator, ChosenBeamIsTheBeamOfTheChosenCommand) {
  BoxScene scene;  // the room's +x wall is at x = 3
  Navigator nav(Params(GlobalVariant::kNaive), {Eigen::Vector3d(2.5, 0, 1.0)});
  EXPECT_TRUE(nav.ChosenBeam().empty());  // no update yet
  const Eigen::Vector3d p_W(1.6, 0, 1.0);
  NavigatorOutput out;
  for (int k = 0; k < 3; ++k) {
    PointCloud cloud = scene.scan(PoseXYZYaw(p_W, 0.0), 32, 1024, 8.0);
    cloud.stamp_s = k * kT;
    out = nav.Update(k * kT, PoseXYZYaw(p_W, 0.0), {}, &cloud);
  }
  ASSERT_EQ(out.state, NavigatorState::kTracking);
  const std::vector<BeamRay> beam = nav.ChosenBeam();
  const Dwa3dParams& d = nav.params().dwa;
  EXPECT_EQ(beam.size(), BeamAngles(d.psi_max_beam_rad, d.delta_psi_rad).size() *
                             BeamAngles(d.theta_max_beam_rad, d.delta_theta_rad).size());
  // Its nearest hit is the decision's dist_min, and every ray starts at the predicted pose.
  double nearest = d.r_search_m;
  for (const BeamRay& r : beam) {
    EXPECT_TRUE(r.origin_W.isApprox(out.dwa.predicted.p_W));
    EXPECT_NEAR(r.dir_W.norm(), 1.0, 1e-12);
    if (r.hit_m >= 0) nearest = std::min(nearest, r.hit_m);
  }
  EXPECT_DOUBLE_EQ(nearest, out.dwa.dist_min_m);
  EXPECT_LT(nearest, d.r_search_m);  // the wall 1.4 m ahead is within the beam's reach
}

// A stray return inside the drone's body (range noise in front of a column: narrow_gaps' seed 38
// with sensor noise at 7753db8): left occupied, the voxel lies within R_drone of every predicted
// position the window from rest reaches (0.1 m), d_col is 0 for every moving command, and DWA-3D
// can only turn on the spot. Marked free with the rest of the body's volume, the drone flies on.
TEST(Navigator, AStrayReturnInsideTheBodyDoesNotFreezeTheDrone) {
  const Eigen::Vector3d p_W(-1.45, 0.05, 1.05);  // voxel centres at odd multiples of 5 cm
  const Eigen::Vector3d stray_W = p_W + Eigen::Vector3d(0, 0.3, 0);
  for (const bool clear_occupied : {true, false}) {
    SCOPED_TRACE(clear_occupied ? "clear_own_volume_occupied on" : "off");
    BoxScene scene;  // the room's +x wall is at x = 3
    NavigatorParams p = Params(GlobalVariant::kNaive);
    p.clear_own_volume_occupied = clear_occupied;
    Navigator nav(p, {Eigen::Vector3d(1.5, 0.05, 1.05)});
    nav.MarkTakeoffArea(p_W, p.dwa.r_drone_m, 0.0, p_W.z());
    const Eigen::Isometry3d X_WS = PoseXYZYaw(p_W + Eigen::Vector3d(0, 0, 0.1), 0.0);
    NavigatorOutput out;
    // Hovering there, scanning, the stray return in every scan (k + 1 times, so that no scan
    // has the last one's pose and point count: a frozen driver's repeat, refused).
    for (int k = 0; k < 5; ++k) {
      PointCloud cloud = scene.scan(X_WS, 32, 1024, 8.0);
      cloud.points_S.insert(cloud.points_S.end(), k + 1, (X_WS.inverse() * stray_W).cast<float>());
      cloud.stamp_s = k * kT;
      out = nav.Update(k * kT, PoseXYZYaw(p_W, 0.0), {}, &cloud);
    }
    ASSERT_EQ(out.state, NavigatorState::kTracking);
    if (clear_occupied) {
      EXPECT_EQ(nav.map().occupancy(stray_W), Occupancy::kFree);
      EXPECT_GT(out.command.vx_mps, 0.0);
    } else {
      EXPECT_EQ(nav.map().occupancy(stray_W), Occupancy::kOccupied);
      EXPECT_EQ(out.command.vx_mps, 0.0);  // only a turn on the spot is admissible
      EXPECT_EQ(out.command.vz_mps, 0.0);
    }
  }
}

TEST(Navigator, KeepsTheLastEvaluationOnlyWhenAsked) {
  BoxScene scene;
  Navigator plain(Params(GlobalVariant::kNaive), {Eigen::Vector3d(2.5, 0, 1.0)});
  Navigator kept(Params(GlobalVariant::kNaive), {Eigen::Vector3d(2.5, 0, 1.0)});
  kept.SetKeepEvaluation(true);
  const Eigen::Vector3d p_W(1.6, 0, 1.0);
  NavigatorOutput a, b;
  for (int k = 0; k < 3; ++k) {
    PointCloud cloud = scene.scan(PoseXYZYaw(p_W, 0.0), 32, 1024, 8.0);
    cloud.stamp_s = k * kT;
    a = plain.Update(k * kT, PoseXYZYaw(p_W, 0.0), {}, &cloud);
    b = kept.Update(k * kT, PoseXYZYaw(p_W, 0.0), {}, &cloud);
  }
  EXPECT_EQ(plain.LastEvaluation(), nullptr);
  ASSERT_NE(kept.LastEvaluation(), nullptr);
  // Recording changes nothing: the same command and score.
  EXPECT_EQ(a.command.vx_mps, b.command.vx_mps);
  EXPECT_EQ(a.command.vz_mps, b.command.vz_mps);
  EXPECT_EQ(a.command.wz_radps, b.command.wz_radps);
  EXPECT_EQ(a.dwa.score, b.dwa.score);
  const Evaluation& e = *kept.LastEvaluation();
  EXPECT_EQ(e.candidates.size(), b.dwa.candidates);
  // The chosen command is one of the candidates, admissible, with the decision's G.
  bool found = false;
  for (const CandidateEvaluation& c : e.candidates) {
    if (c.v.vx_mps == b.command.vx_mps && c.v.vz_mps == b.command.vz_mps &&
        c.v.wz_radps == b.command.wz_radps) {
      found = true;
      EXPECT_TRUE(c.admissible);
      EXPECT_EQ(c.g, b.dwa.score);
    }
  }
  EXPECT_TRUE(found);
}

TEST(Navigator, TwoGoalMissionThereAndBack) {
  BoxScene scene;
  scene.obstacles.push_back({{-0.3, -0.3, 0.0}, {0.3, 0.3, 3.0}});  // a pillar on the way
  const Eigen::Vector3d room(2.0, 0.0, 1.0), home(-2.0, 0.0, 1.0);
  Navigator nav(Params(GlobalVariant::kRrtStarSizeAware), {room, home});
  const auto log = Fly(nav, scene, {{-2.0, 0.0, 1.0}, 0.0}, 150.0);
  ASSERT_TRUE(nav.MissionComplete()) << "last position " << log.back().p_W.transpose();
  // Goals are reached in order: the index only grows, and each goal was visited.
  std::size_t index = 0;
  bool visited_room = false;
  for (const Record& r : log) {
    EXPECT_GE(r.out.goal_index, index);
    index = r.out.goal_index;
    visited_room = visited_room || (r.p_W - room).norm() <= 0.2;
    // The pillar is never touched: it is 0.3 m in half-width, the drone 0.4 m in radius.
    EXPECT_GT(std::max(std::abs(r.p_W.x()), std::abs(r.p_W.y())), 0.3 + 0.4 - 0.1) << r.t;
  }
  EXPECT_TRUE(visited_room);
  EXPECT_EQ(index, 2u);
}

TEST(Navigator, WaypointSwitching) {
  BoxScene scene;
  scene.obstacles.push_back({{-0.2, -0.8, 0.0}, {0.1, 0.7, 2.9}});  // wall to go round
  Navigator nav(Params(GlobalVariant::kRrtStarSizeAware), {{2.0, 0.0, 1.0}});
  const auto log = Fly(nav, scene, {{-2.0, 0.0, 1.0}, 0.0}, 80.0);
  ASSERT_TRUE(nav.MissionComplete());
  const std::vector<Eigen::Vector3d>& path = log.front().path;
  ASSERT_GE(path.size(), 3u) << "the wall needs at least one intermediate waypoint";
  std::size_t switches = 0;
  for (std::size_t i = 1; i < log.size(); ++i) {
    const Record& r = log[i];
    if (r.out.state == NavigatorState::kGoalReached) break;
    ASSERT_EQ(r.path, path) << "no replanning with policy never";
    const std::size_t prev = log[i - 1].out.waypoint_index;
    ASSERT_GE(r.out.waypoint_index, prev);
    EXPECT_EQ(r.out.subgoal_W, path[r.out.waypoint_index]);
    for (std::size_t w = std::max<std::size_t>(prev, 1); w < r.out.waypoint_index; ++w) {
      // Each switch: within the acceptance radius, already closer to the next waypoint than the
      // passed one is, or beyond the end of the segment leading to it.
      const bool reached = (r.p_W - path[w]).norm() <= 0.3;
      const bool passed = (r.p_W - path[w + 1]).norm() < (path[w] - path[w + 1]).norm();
      const Eigen::Vector3d d = path[w] - path[w - 1];
      const bool beyond = (r.p_W - path[w - 1]).dot(d) >= d.squaredNorm();
      EXPECT_TRUE(reached || passed || beyond) << "switch past waypoint " << w << " at t " << r.t;
      ++switches;
    }
  }
  EXPECT_EQ(switches, path.size() - 2);  // from waypoint 1 to the last one
}

TEST(Navigator, ReplansWhenANewObstacleCutsThePath) {
  for (ReplanPolicy policy : {ReplanPolicy::kWhenInvalid, ReplanPolicy::kNever}) {
    BoxScene scene;
    Navigator nav(Params(GlobalVariant::kRrtStar, policy), {{2.2, 0.0, 1.0}});
    std::vector<Eigen::Vector3d> first_path;
    bool replanned_after_wall = false;
    const auto log = Fly(nav, scene, {{-2.2, 0.0, 1.0}, 0.0}, 90.0, [&](double t, BoxScene& s) {
      if (t == 3.0) {
        first_path = nav.path();
        s.obstacles.push_back({{0.5, -1.2, 0.0}, {0.8, 1.2, 2.9}});  // a wall appears ahead
      }
    });
    for (const Record& r : log) {
      if (r.t > 3.0 && r.out.replanned) replanned_after_wall = true;
    }
    if (policy == ReplanPolicy::kNever) {
      EXPECT_FALSE(replanned_after_wall);
      continue;
    }
    ASSERT_TRUE(replanned_after_wall);
    // The new path goes round the wall: no segment sample inside it.
    const std::vector<Eigen::Vector3d>& path = nav.path().empty() ? log.back().path : nav.path();
    for (std::size_t i = 1; i < path.size(); ++i) {
      for (int k = 0; k <= 100; ++k) {
        const Eigen::Vector3d p = path[i - 1] + (path[i] - path[i - 1]) * (k / 100.0);
        EXPECT_FALSE(p.x() > 0.5 && p.x() < 0.8 && std::abs(p.y()) < 1.2) << p.transpose();
      }
    }
    EXPECT_NE(path, first_path);
    EXPECT_TRUE(nav.MissionComplete());
  }
}

TEST(Navigator, NoPathHoversAndSaysSo) {
  BoxScene scene;
  scene.obstacles.push_back({{1.0, -3.0, 0.0}, {1.3, 3.0, 3.0}});  // wall across the room
  Navigator nav(Params(GlobalVariant::kRrtStarSizeAware), {{2.2, 0.0, 1.0}});
  nav.MarkTakeoffArea({-2, 0, 1}, 0.4, 0.0, 1.0);
  PointCloud cloud = scene.scan(PoseXYZYaw({-2, 0, 1.1}, 0), 32, 256, 8.0);
  NavigatorOutput out = nav.Update(0.0, PoseXYZYaw({-2, 0, 1}, 0), {}, &cloud);
  // The wall's face is seen but what lies behind it is unknown, so RRT* plans through unknown
  // space... only if it can get there: it cannot pass the wall.
  EXPECT_EQ(out.state, NavigatorState::kNoPath);
  EXPECT_EQ(out.command.vx_mps, 0.0);
  EXPECT_TRUE(nav.path().empty());
}

// Stale and non-finite inputs (NavigatorParams::scan_timeout_s; docs/hardening.md "Faults").
// A drone flying in the room toward a goal, scanned every cycle; `scan(k)` says whether cycle k
// gets a fresh frame.
class StaleInputs : public ::testing::Test {
 protected:
  StaleInputs() : nav_(Params(GlobalVariant::kNaive), {{2.0, 0.0, 1.0}}) {
    nav_.MarkTakeoffArea(pose_.p_W, 0.4, 0.0, pose_.p_W.z());
  }
  PointCloud Scan(double t) const {
    PointCloud c = scene_.scan(PoseXYZYaw(pose_.p_W + Eigen::Vector3d(0, 0, 0.1), pose_.yaw_rad),
                               32, 512, 8.0);
    c.stamp_s = t;
    return c;
  }
  // One cycle with a fresh frame (or the given cloud, or none); the kinematic drone flies on.
  NavigatorOutput Cycle(int k, const PointCloud* cloud, bool fresh) {
    const double t = k * kT;
    PointCloud own;
    if (fresh) own = Scan(t);
    const NavigatorOutput out =
        nav_.Update(t, PoseXYZYaw(pose_.p_W, pose_.yaw_rad), v_, fresh ? &own : cloud);
    v_ = out.command;
    pose_ = PredictPose(pose_, v_, kT);
    return out;
  }
  static bool IsHover(const Twist& c) {
    return c.vx_mps == 0.0 && c.vz_mps == 0.0 && c.wz_radps == 0.0;
  }

  BoxScene scene_;
  Navigator nav_;
  Pose pose_{{-2.0, 0.0, 1.0}, 0.0};
  Twist v_;
};

TEST_F(StaleInputs, NoFreshScanForTheTimeoutMeansHoverThenItResumes) {
  int k = 0;
  for (; k < 15; ++k) Cycle(k, nullptr, true);
  ASSERT_GT(v_.vx_mps, 0.0) << "flying toward the goal";
  const std::vector<Eigen::Vector3d> path = nav_.path();
  const int last_scan = k - 1;
  // Within the timeout the navigator flies on the map it has; past it, it hovers.
  for (; k < 30; ++k) {
    const NavigatorOutput out = Cycle(k, nullptr, false);
    if (k * kT - last_scan * kT <= nav_.params().scan_timeout_s) {
      EXPECT_NE(out.state, NavigatorState::kSensorStale) << k;
    } else {
      EXPECT_EQ(out.state, NavigatorState::kSensorStale) << k;
      EXPECT_TRUE(IsHover(out.command)) << k;
    }
  }
  // Fresh frames again: it resumes on the same path, with a command that moves it.
  const NavigatorOutput back = Cycle(k++, nullptr, true);
  EXPECT_EQ(back.state, NavigatorState::kTracking);
  EXPECT_EQ(nav_.path(), path);
  for (int i = 0; i < 5; ++i) Cycle(k++, nullptr, true);
  EXPECT_GT(v_.vx_mps, 0.0);
}

TEST_F(StaleInputs, RepeatedFramesAreRefusedAndGoStale) {
  int k = 0;
  for (; k < 10; ++k) Cycle(k, nullptr, true);
  // A frozen driver: the last frame again, as is (its stamp frozen) or stamped anew.
  PointCloud frozen = Scan(k * kT);
  NavigatorOutput out = Cycle(k++, &frozen, false);
  EXPECT_FALSE(out.cloud_rejected) << "a new frame the first time";
  for (const bool restamp : {false, true}) {
    SCOPED_TRACE(restamp ? "restamped" : "stamp frozen");
    for (int i = 0; i < 8; ++i, ++k) {
      if (restamp) frozen.stamp_s = k * kT;
      out = Cycle(k, &frozen, false);
      EXPECT_TRUE(out.cloud_rejected) << k;
      EXPECT_EQ(out.insert.inserted, 0u);
    }
    EXPECT_EQ(out.state, NavigatorState::kSensorStale);
    EXPECT_TRUE(IsHover(out.command));
  }
  // An older stamp is refused too.
  PointCloud old = Scan(0.0);
  EXPECT_TRUE(Cycle(k++, &old, false).cloud_rejected);
  EXPECT_EQ(Cycle(k++, nullptr, true).state, NavigatorState::kTracking);
}

TEST_F(StaleInputs, NonFiniteInputsAreRefusedAtTheBoundaryAndNeverPoisonTheMap) {
  int k = 0;
  for (; k < 10; ++k) Cycle(k, nullptr, true);
  const std::vector<Eigen::Vector3d> path = nav_.path();
  const std::size_t nodes = internal::SyncedTree(nav_.map()).size();
  const double nan = std::nan("");
  Eigen::Isometry3d bad_pose = PoseXYZYaw(pose_.p_W, pose_.yaw_rad);
  bad_pose.translation().x() = nan;
  PointCloud bad_cloud = Scan(k * kT);
  bad_cloud.X_WS.matrix().setConstant(nan);  // the sensor pose carries the estimate's NaN
  PointCloud bad_stamp = Scan(k * kT);
  bad_stamp.stamp_s = std::numeric_limits<double>::infinity();
  Twist bad_velocity;
  bad_velocity.wz_radps = nan;
  const RangeReading bad_range{{nan, 0, 1}, 1.0};
  for (int i = 0; i < 3; ++i, ++k) {
    NavigatorOutput out = nav_.Update(k * kT, bad_pose, v_, &bad_cloud, &bad_range);
    EXPECT_TRUE(out.pose_rejected);
    EXPECT_TRUE(out.cloud_rejected);
    EXPECT_EQ(out.state, NavigatorState::kSensorStale);
    EXPECT_TRUE(IsHover(out.command));
    out = nav_.Update(k * kT + 0.01, PoseXYZYaw(pose_.p_W, 0), bad_velocity, &bad_stamp);
    EXPECT_TRUE(out.pose_rejected);
    EXPECT_TRUE(out.cloud_rejected);
    EXPECT_TRUE(IsHover(out.command));
    out = nav_.Update(nan, PoseXYZYaw(pose_.p_W, 0), v_, nullptr);
    EXPECT_TRUE(out.pose_rejected);
    EXPECT_TRUE(IsHover(out.command));
  }
  EXPECT_EQ(internal::SyncedTree(nav_.map()).size(), nodes) << "nothing of them reached the map";
  EXPECT_EQ(nav_.path(), path);
  // A finite pose and a fresh frame: it flies on.
  EXPECT_EQ(Cycle(k++, nullptr, true).state, NavigatorState::kTracking);
}

TEST(Navigator, ScanTimeoutMustBePositive) {
  for (const double bad : {0.0, -1.0, std::nan("")}) {
    NavigatorParams p = Params(GlobalVariant::kNaive);
    p.scan_timeout_s = bad;
    EXPECT_THROW(Navigator(p, {{1, 0, 1}}), std::invalid_argument) << bad;
  }
}

}  // namespace
}  // namespace dwa3d
