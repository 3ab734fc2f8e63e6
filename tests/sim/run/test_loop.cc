// The closed loop's parts (loop.h), each alone: the sensor schedule, the LiDAR and rangefinder
// feeds with their faults, the estimator, the command link with planner overruns, the movers,
// physics with clearance and contacts, and the metrics, progress and events of each cycle.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "dwa3d/sim/mujoco_handle.h"
#include "dwa3d/sim/run/loop.h"

namespace dwa3d::sim::run {
namespace {

namespace fs = std::filesystem;

TEST(SensorSchedule, WholeStepsPerPeriod) {
  const SensorSchedule s(0.1, 1.0 / 15.0, 1.0 / 1500.0);
  EXPECT_EQ(s.physics_per_nav, 150);
  EXPECT_EQ(s.physics_per_lidar, 100);
  EXPECT_TRUE(s.NavigatorAt(0) && s.NavigatorAt(300) && !s.NavigatorAt(100));
  EXPECT_TRUE(s.LidarAt(0) && s.LidarAt(100) && !s.LidarAt(150));
  try {
    SensorSchedule(0.1005, 0.1, 0.001);
    FAIL() << "a period of 100.5 steps was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "SimulationConfig.navigator_period_s: must be a whole number of physics "
                 "steps");
  }
  EXPECT_THROW(SensorSchedule(0.1, 0.0001, 0.001), std::invalid_argument);  // under one step
}

sensors::LidarFrame Frame(double stamp_s, float x, int geom = 3) {
  sensors::LidarFrame f;
  f.stamp_s = stamp_s;
  f.X_WS.translation() = Eigen::Vector3d(stamp_s, 0, 1);
  sensors::LidarPoint p{};
  p.p_S = Eigen::Vector3f(x, 0, 0);
  p.geom_id = geom;
  f.points = {p};
  return f;
}

TEST(LidarFeed, FreshFramesAsTheyCome) {
  LidarFeed feed({});
  const sensors::LidarFrame f = Frame(0.5, 2.0f);
  EXPECT_TRUE(feed.NeedsScan(0.5));
  const auto cloud = feed.Deliver(&f, 0.5);
  ASSERT_TRUE(cloud);
  EXPECT_EQ(cloud->stamp_s, 0.5);
  EXPECT_TRUE(cloud->X_WS.isApprox(f.X_WS));
  ASSERT_EQ(cloud->points_S.size(), 1u);
  EXPECT_EQ(cloud->points_S[0], Eigen::Vector3f(2, 0, 0));
  EXPECT_FALSE(feed.Deliver(nullptr, 0.6));  // an outage: no frame
}

TEST(LidarFeed, AFrozenLidarRepeatsTheLastFrameBeforeTheFault) {
  for (const bool restamp : {false, true}) {
    LidarFeed feed({{1.0, 2.0, restamp}});
    const sensors::LidarFrame before = Frame(0.9, 1.0f);
    ASSERT_TRUE(feed.Deliver(&before, 0.9));
    EXPECT_FALSE(feed.NeedsScan(1.5));  // held: nothing to scan
    const auto repeated = feed.Deliver(nullptr, 1.5);
    ASSERT_TRUE(repeated);
    EXPECT_EQ(repeated->points_S[0], Eigen::Vector3f(1, 0, 0));
    EXPECT_EQ(repeated->stamp_s, restamp ? 1.5 : 0.9);
    EXPECT_TRUE(repeated->X_WS.isApprox(before.X_WS));
    EXPECT_TRUE(feed.NeedsScan(2.0));  // [start, end): over at end_s
    const sensors::LidarFrame after = Frame(2.0, 3.0f);
    EXPECT_EQ(feed.Deliver(&after, 2.0)->points_S[0], Eigen::Vector3f(3, 0, 0));
  }
  // A fault from the start has no frame to repeat: the LiDAR is scanned.
  LidarFeed from_start({{0.0, 2.0, false}});
  EXPECT_TRUE(from_start.NeedsScan(0.0));
}

TEST(RangeFeed, AStuckRangefinderRepeatsTheLastReadingBeforeIt) {
  RangeFeed feed({{1.0, 2.0}});
  EXPECT_EQ(feed.Deliver(0.8, 0.5), 0.8);
  EXPECT_EQ(feed.Deliver(std::nullopt, 0.9), std::nullopt);  // no return, also repeated
  EXPECT_EQ(feed.Deliver(0.7, 1.0), std::nullopt);
  EXPECT_EQ(feed.Deliver(0.7, 2.0), 0.7);
  RangeFeed from_start({{0.0, 1.0}});
  EXPECT_EQ(from_start.Deliver(0.6, 0.0), 0.6);  // nothing before it to repeat
  EXPECT_EQ(from_start.Deliver(0.5, 0.1), 0.6);
}

Eigen::Isometry3d Pose(double x, double y, double z, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

TEST(Estimator, GroundTruthIsTheTruePose) {
  Estimator e({}, Eigen::Vector3d(0, 0, -1), {}, 7);
  EXPECT_FALSE(e.drifts());
  const Eigen::Isometry3d X_WB = Pose(1, 2, 3, 0.4);
  const PoseEstimate est = e.Estimate(1.0, X_WB, 2.9, nullptr, true);
  EXPECT_TRUE(est.X_WB.matrix() == X_WB.matrix());
  EXPECT_FALSE(est.corrects());
  const Eigen::Isometry3d X_WS = Pose(1, 2, 3.1, 0.4);
  EXPECT_TRUE(est.Correct(X_WS).matrix() == X_WS.matrix());
}

TEST(Estimator, PoseFaultsWhileNavigatingOnly) {
  sensors::PoseFault jump{1.0, 2.0, false, Eigen::Vector3d(0.5, 0, 0)};
  sensors::PoseFault nan{3.0, 4.0, true, Eigen::Vector3d::Zero()};
  Estimator e({}, Eigen::Vector3d(0, 0, -1), {jump, nan}, 7);
  const Eigen::Isometry3d X_WB = Pose(1, 2, 3, 0.4);
  EXPECT_FALSE(e.Estimate(1.5, X_WB, std::nullopt, nullptr, false).corrects());
  const PoseEstimate jumped = e.Estimate(1.5, X_WB, std::nullopt, nullptr, true);
  ASSERT_TRUE(jumped.corrects());
  EXPECT_TRUE(jumped.X_WB.translation().isApprox(Eigen::Vector3d(1.5, 2, 3)));
  EXPECT_TRUE(jumped.X_WB.linear().isApprox(X_WB.linear()));
  // The sensor poses move with the estimate: the body's own pose maps to the estimate.
  EXPECT_TRUE(jumped.Correct(X_WB).isApprox(jumped.X_WB));
  EXPECT_TRUE((jumped.C_W * X_WB).isApprox(jumped.X_WB));
  const PoseEstimate lost = e.Estimate(3.5, X_WB, std::nullopt, nullptr, true);
  EXPECT_TRUE(lost.X_WB.matrix().topRows<3>().array().isNaN().all());
  EXPECT_FALSE(e.Estimate(4.0, X_WB, std::nullopt, nullptr, true).corrects());  // over
}

// The odometry's z drift fault: rate times the time spent in its interval, kept after it; added
// before the height fusion, which keeps only its weight's share of it.
TEST(Estimator, OdometryZDriftAddsUpInItsIntervalAndTheFusionKeepsItsShare) {
  const std::vector<sensors::OdometryZDrift> drift = {{2.0, 12.0, 0.1}};
  const Eigen::Isometry3d X_WB = Pose(1, 2, 1.0, 0.4);
  const Eigen::Isometry3d X_WR = Pose(1, 2, 0.95, 0.4);
  sensors::LocalizationConfig fused;
  fused.mode = sensors::LocalizationMode::kDrift;
  fused.drift_xy_m_per_sqrt_s = fused.drift_z_m_per_sqrt_s = fused.drift_yaw_rad_per_sqrt_s = 0;
  Estimator truth({}, Eigen::Vector3d(0, 0, -1), {}, 7, drift);
  Estimator fusion(fused, Eigen::Vector3d(0, 0, -1), {}, 7, drift);
  EXPECT_TRUE(truth.drifts());
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.1 * k;
    const double expected = 0.1 * std::clamp(t - 2.0, 0.0, 10.0);
    const PoseEstimate a = truth.Estimate(t, X_WB, 0.95, &X_WR, true);
    EXPECT_NEAR(a.X_WB.translation().z() - 1.0, expected, 1e-12) << t;
    EXPECT_TRUE(a.X_WB.linear().isApprox(X_WB.linear()));
    EXPECT_TRUE(a.Correct(X_WB).isApprox(a.X_WB, 1e-12));  // the sensors move with it
    const PoseEstimate b = fusion.Estimate(t, X_WB, 0.95, &X_WR, true);
    EXPECT_NEAR(b.X_WB.translation().z() - 1.0, fused.fusion_weight * expected, 1e-9) << t;
  }
  EXPECT_DOUBLE_EQ(sensors::OdometryZDriftAt({{0, 1, 0.5}, {0.5, 2, -1}}, 1.5), 0.5 - 1.0);
}

// The z error of the estimate over 60 s hovering at 1 m over a flat floor, with and without the
// height fusion of a rangefinder that sees the floor.
double MaxZError(bool fusion) {
  sensors::LocalizationConfig loc;
  loc.mode = sensors::LocalizationMode::kDrift;
  loc.drift_z_m_per_sqrt_s = 0.05;
  loc.height_fusion = fusion;
  Estimator e(loc, Eigen::Vector3d(0, 0, -1), {}, 3);
  EXPECT_TRUE(e.drifts());
  const Eigen::Isometry3d X_WB = Pose(0, 0, 1.0, 0.0);
  const Eigen::Isometry3d X_WR = Pose(0, 0, 0.95, 0.0);  // 5 cm below the body origin
  double worst = 0.0;
  for (int k = 1; k <= 600; ++k) {
    const PoseEstimate est = e.Estimate(0.1 * k, X_WB, 0.95, &X_WR, true);
    EXPECT_TRUE(est.Correct(X_WB).isApprox(est.X_WB, 1e-9));
    worst = std::max(worst, std::abs(est.X_WB.translation().z() - 1.0));
  }
  return worst;
}

TEST(Estimator, HeightFusionHoldsTheDriftingHeight) {
  const double drifting = MaxZError(false), fused = MaxZError(true);
  EXPECT_GT(drifting, 0.1);
  EXPECT_LT(fused, drifting / 2);  // w = 0.3 of the odometry's increments
}

TEST(Estimator, BodyHeightFromTheRangefinder) {
  // Level: the floor 0.95 m below the sensor, the body origin 5 cm above the sensor.
  EXPECT_DOUBLE_EQ(
      BodyHeightAboveFloor(0.95, Eigen::Vector3d(0, 0, -1), Pose(0, 0, 0.95, 0), {0, 0, 1.0}), 1.0);
  // Pitched by 60 degrees: the ray is slanted, the height its vertical part.
  Eigen::Isometry3d X_WR = Pose(0, 0, 1.0, 0);
  X_WR.linear() = Eigen::AngleAxisd(M_PI / 3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_NEAR(BodyHeightAboveFloor(2.0, Eigen::Vector3d(0, 0, -1), X_WR, {0, 0, 1.0}), 1.0, 1e-12);
}

Twist Command(double vx) {
  Twist t;
  t.vx_mps = vx;
  return t;
}

TEST(CommandLink, CommandsFlyAtOnceWithoutOverruns) {
  CommandLink link({}, 100);
  EXPECT_EQ(link.flown().vx_mps, 0.0);
  link.Send(Command(1.0), 0.5, 500);
  EXPECT_EQ(link.flown().vx_mps, 1.0);
  EXPECT_FALSE(link.PlannerBusy(600));
}

TEST(CommandLink, AnOverrunningCycleArrivesLateAndSkipsTheCyclesBetween) {
  CommandLink link({{1.0, 1.05, 3}}, 100);
  link.Send(Command(0.5), 0.9, 900);
  link.Send(Command(1.0), 1.0, 1000);   // overruns: due at step 1300
  EXPECT_EQ(link.flown().vx_mps, 0.5);  // the previous command is held
  for (long step = 1100; step < 1300; step += 100) {
    EXPECT_TRUE(link.PlannerBusy(step));
    link.DeliverDue(step);
    EXPECT_EQ(link.flown().vx_mps, 0.5);
  }
  EXPECT_FALSE(link.PlannerBusy(1300));
  link.DeliverDue(1300);
  EXPECT_EQ(link.flown().vx_mps, 1.0);
  link.Send(Command(2.0), 1.3, 1300);  // past the fault: at once
  EXPECT_EQ(link.flown().vx_mps, 2.0);
}

TEST(MoverStage, MovesAndRecordsEachMover) {
  SimulationConfig::MovingBody door;
  door.body = "door";
  door.script.waypoints_W = {{2, 0, 1}, {2, 1, 1}};
  door.script.speed_mps = 0.5;
  door.script.start = MoverStart::kAtTime;
  door.script.start_time_s = 1.0;
  MoverStage movers({door});
  ASSERT_FALSE(movers.empty());
  ASSERT_EQ(movers.records().size(), 1u);
  EXPECT_EQ(movers.records()[0].body, "door");
  EXPECT_EQ(movers.records()[0].start_t_s, -1.0);
  const Eigen::Vector3d drone(0, 0, 1), goal(5, 0, 1);
  EXPECT_TRUE(movers.Advance(0.5, drone, 0.0, goal)[0].isApprox(Eigen::Vector3d(2, 0, 1)));
  Eigen::Vector3d p;
  for (int k = 51; k <= 200; ++k) p = movers.Advance(0.01 * k, drone, 0.0, goal)[0];
  EXPECT_NEAR(p.y(), 0.5, 0.01);  // 1 s at 0.5 m/s
  const RunResult::MoverRecord& rec = movers.records()[0];
  EXPECT_EQ(rec.start_t_s, 1.0);
  EXPECT_FALSE(rec.stopped);
  EXPECT_TRUE(rec.final_W.isApprox(p));
  EXPECT_DOUBLE_EQ(rec.min_distance_xy_m, 2.0);
  EXPECT_TRUE(MoverStage({}).empty());
}

// The hexarotor hovering at (0, 0, 1) with `obstacles` (MJCF geoms).
fs::path WriteWorld(const std::string& obstacles) {
  const fs::path model = fs::path(DWA3D_SOURCE_DIR) / "models" / "hexarotor_f550.xml";
  const fs::path file =
      fs::temp_directory_path() / ("dwa3d_loop_world_" + std::to_string(::getpid()) + ".xml");
  std::ofstream(file) << "<mujoco><include file=\""
                      << fs::relative(model, file.parent_path()).string() << "\"/><worldbody>"
                      << obstacles << "</worldbody></mujoco>";
  return file;
}

struct Flight {
  std::unique_ptr<vehicle::VehicleSim> vehicle;
  std::unique_ptr<ClearanceProbe> probe;
  std::vector<char> is_drone_geom;
};

Flight Hover(const std::string& obstacles, const Eigen::Vector3d& p_W) {
  ModelPtr model = LoadModelFile(WriteWorld(obstacles));
  const int body = mj_name2id(model.get(), mjOBJ_BODY, "hexarotor");
  Flight f;
  for (int g = 0; g < model->ngeom; ++g) {
    f.is_drone_geom.push_back(model->body_rootid[model->geom_bodyid[g]] == body);
  }
  f.vehicle = std::make_unique<vehicle::VehicleSim>(std::move(model), vehicle::VehicleSimConfig{});
  f.vehicle->ResetToHover(p_W, 0.0);
  f.probe = std::make_unique<ClearanceProbe>(f.vehicle->model(), body);
  return f;
}

TEST(PhysicsStage, StepsAndMeasuresTheClearance) {
  Flight f = Hover("<geom type='box' pos='1.2 0 1' size='0.5 2 2'/>", {0, 0, 1});
  PhysicsStage physics(f.vehicle.get(), *f.probe, 0.0, 5.0, f.is_drone_geom);
  for (int k = 0; k < 100; ++k) {
    ASSERT_TRUE(physics.Step(Twist{}));
    const PhysicsStage::Contact c = physics.Measure();
    // The wall to the prop tip (nearer than the floor, 0.85 m below the skids).
    EXPECT_NEAR(c.clearance_m, 0.7 - (0.238157 + 0.125), 0.03);
    EXPECT_FALSE(c.touching);
  }
  EXPECT_NEAR(f.vehicle->time_s(), 100 * f.vehicle->timestep_s(), 1e-12);
}

TEST(PhysicsStage, ADroneInsideAnObstacleTouchesIt) {
  Flight f = Hover("<geom type='box' pos='0.3 0 1' size='0.1 0.5 0.5'/>", {0, 0, 1});
  PhysicsStage physics(f.vehicle.get(), *f.probe, 0.0, 5.0, f.is_drone_geom);
  ASSERT_TRUE(physics.Step(Twist{}));
  const PhysicsStage::Contact c = physics.Measure();
  EXPECT_LT(c.clearance_m, 0.0);  // a penetration
  EXPECT_TRUE(c.touching);
  EXPECT_TRUE(DroneTouches(f.vehicle->data(), f.is_drone_geom));
  std::vector<char> nothing_is_the_drone(f.is_drone_geom.size(), 0);
  EXPECT_FALSE(DroneTouches(f.vehicle->data(), nothing_is_the_drone));
}

TEST(RunMetrics, PathSpeedAndClearance) {
  RunResult r;
  RunMetrics metrics(&r, 2.0, {0, 0, 1});
  EXPECT_EQ(r.min_clearance_m, 2.0);
  ASSERT_EQ(r.time_below_clearance_s.size(), std::size(kClearanceThresholds_m));
  vehicle::RigidBodyState x;
  x.p_W = {0, 0, 2};  // climbing before navigating: not path
  metrics.OnCycle(x, false);
  x.p_W = {3, 4, 2};
  x.v_W = {0.6, 0.8, 0};
  metrics.OnCycle(x, true);
  x.v_W = {0, 0, 0};
  metrics.OnCycle(x, true);
  metrics.OnStep(0.25, 0.01);
  metrics.OnStep(0.15, 0.01);
  EXPECT_EQ(metrics.TakeCycleClearance(), 0.15);
  EXPECT_EQ(metrics.TakeCycleClearance(), 2.0);  // reset to the range
  metrics.Finish();
  EXPECT_DOUBLE_EQ(r.path_length_m, 5.0);
  EXPECT_DOUBLE_EQ(r.max_speed_xy_mps, 1.0);
  EXPECT_DOUBLE_EQ(r.mean_speed_xy_mps, 0.5);
  EXPECT_EQ(r.min_clearance_m, 0.15);
  EXPECT_EQ(r.time_below_clearance_s[0], 0.0);   // < 0.1 m
  EXPECT_EQ(r.time_below_clearance_s[1], 0.01);  // < 0.2 m
  EXPECT_EQ(r.time_below_clearance_s[2], 0.02);  // < 0.3 m
}

TEST(RunMetrics, ReplansAndBrakesAndEachNewPathOnce) {
  RunResult r;
  RunMetrics metrics(&r, 2.0, {0, 0, 1});
  NavigatorOutput out;
  out.replanned = true;
  out.plan_iterations = 500;
  const std::vector<Eigen::Vector3d> path = {{0, 0, 1}, {5, 0, 1}};
  metrics.OnOutput(out, path, 1.0);
  metrics.OnOutput(out, path, 2.0);  // the same path again: not a new one
  out.state = NavigatorState::kEmergencyBrake;
  out.replanned = false;
  metrics.OnOutput(out, {{0, 0, 1}, {5, 1, 1}}, 3.0);
  EXPECT_EQ(r.replans, 2);
  EXPECT_EQ(r.emergency_brakes, 1);
  ASSERT_EQ(r.paths.size(), 1u);
  EXPECT_EQ(r.paths[0].t_s, 1.0);
  EXPECT_EQ(r.paths[0].iterations, 500u);
}

TEST(ProgressWatch, StuckAfterNoProgressAndMeasuredAfreshAtEachGoal) {
  ProgressWatch p(2.0);
  EXPECT_FALSE(p.Stuck(0.0, 10.0));
  EXPECT_FALSE(p.Stuck(1.0, 9.95));  // under 0.1 m: no progress
  EXPECT_FALSE(p.Stuck(2.0, 9.95));
  EXPECT_TRUE(p.Stuck(2.1, 9.95));
  EXPECT_FALSE(p.Stuck(2.2, 9.8));  // progress again
  EXPECT_FALSE(p.OnGoalIndex(0));
  EXPECT_TRUE(p.OnGoalIndex(1));
  EXPECT_EQ(p.goal_index(), 1u);
  EXPECT_FALSE(p.Stuck(4.3, 20.0));  // farther, but the first distance to the new goal
  EXPECT_EQ(p.CurrentGoal(2), 1u);
  p.OnGoalIndex(2);  // all reached: the last goal stays current
  EXPECT_EQ(p.CurrentGoal(2), 1u);
}

TEST(EventTracker, EachEventOnceWhereItHappens) {
  EventTracker events({0, 0, 0, 1});  // geom 3 is an obstacle
  events.OnFrame(Frame(0.1, 1.0f, 1));
  EXPECT_EQ(events.pending(), 0u);
  events.OnFrame(Frame(0.2, 1.0f, 3));
  events.OnFrame(Frame(0.3, 1.0f, 3));
  EXPECT_EQ(events.Take(), unsigned{kEventFirstObstacle});
  events.OnFrame(Frame(0.4, 1.0f, 3));
  EXPECT_EQ(events.Take(), 0u);  // first only
  NavigatorOutput out;
  events.OnOutput(out, false, 2);
  EXPECT_EQ(events.Take(), unsigned{kEventStart});
  out.state = NavigatorState::kEmergencyBrake;
  events.OnOutput(out, false, 2);
  events.OnOutput(out, false, 2);  // still braking: entered once
  EXPECT_EQ(events.Take(), unsigned{kEventEmergencyBrake});
  out.state = NavigatorState::kTracking;
  out.goal_index = 1;
  events.OnOutput(out, true, 2);
  EXPECT_EQ(events.Take(), unsigned{kEventGoalReached});
  out.goal_index = 2;  // the mission's end: reported by the run's outcome
  events.OnOutput(out, true, 2);
  EXPECT_EQ(events.Take(), 0u);
  events.Add(kEventEnd);
  EXPECT_EQ(events.Take(), unsigned{kEventEnd});
}

}  // namespace
}  // namespace dwa3d::sim::run
