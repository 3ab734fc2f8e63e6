// Dwa3dPlanner: selection, tie-breaking, the emergency brake, the evaluation record, and the
// behaviours the paper describes on small maps.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dwa3d/local/dwa3d.h"
#include "dwa3d/test/constants.h"

namespace dwa3d {
namespace {

using dwa3d::testing::kDeg;

// A map with a known-free box and optional occupied boxes (voxel centres at 0.05 + 0.1 k).
struct MapBuilder {
  OccupancyMap map;
  MapBuilder& FreeBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    ForEach(lo, hi, [this](const Eigen::Vector3d& p) { map.SetFree(p); });
    return *this;
  }
  MapBuilder& OccupiedBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    ForEach(lo, hi, [this](const Eigen::Vector3d& p) { map.SetOccupied(p); });
    return *this;
  }
  template <typename F>
  static void ForEach(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, F f) {
    for (double x = lo.x() + 0.05; x < hi.x(); x += 0.1)
      for (double y = lo.y() + 0.05; y < hi.y(); y += 0.1)
        for (double z = lo.z() + 0.05; z < hi.z(); z += 0.1) f({x, y, z});
  }
};

OccupancyMap OpenRoom() {
  MapBuilder b;
  b.FreeBox({-4, -4, 0}, {6, 4, 3});
  return std::move(b.map);
}

TEST(Dwa3dPlanner, RejectsInvalidParams) {
  Dwa3dParams p;
  p.alpha = 0.9;
  EXPECT_THROW(Dwa3dPlanner{p}, std::invalid_argument);
}

TEST(Dwa3dPlanner, OpenSpaceGoalAheadFliesStraightAtTheHighestReachableSpeed) {
  const OccupancyMap map = OpenRoom();
  const Dwa3dPlanner planner(Dwa3dParams{});
  Evaluation eval;
  const Decision d = planner.Plan({{0, 0, 1}, 0.0}, {0.15, 0, 0}, {4, 0, 1}, map, &eval);
  EXPECT_FALSE(d.emergency_brake);
  EXPECT_NEAR(d.command.vx_mps, 0.25, 1e-9);
  EXPECT_DOUBLE_EQ(d.command.vz_mps, 0.0);
  EXPECT_DOUBLE_EQ(d.command.wz_radps, 0.0);
  EXPECT_EQ(d.candidates, 225u);
  EXPECT_EQ(d.admissible, 225u);
  EXPECT_GT(d.rays_cast, 225u * 361u);  // the beams and the sweeps
  EXPECT_DOUBLE_EQ(d.dist_min_m, 1.5);
  // G = 0.3 (0.2 * 1 + 0.8 * 1) + 0.6 * 1 + 0.1 * 0.25 / 0.3
  EXPECT_NEAR(d.score, 0.3 + 0.6 + 0.1 * 0.25 / 0.3, 1e-12);
  ASSERT_EQ(eval.candidates.size(), 225u);
  // The record agrees with the decision, and no candidate beats the chosen one.
  for (const CandidateEvaluation& c : eval.candidates) {
    EXPECT_LE(c.g, d.score + kScoreTieTolerance);
    EXPECT_TRUE(c.admissible);
  }
}

TEST(Dwa3dPlanner, WithoutTheSweepOnlyThePapersBeamsAreCast) {
  Dwa3dParams p;
  p.swept_check = false;
  const Dwa3dPlanner planner(p);
  const Decision d = planner.Plan({{0, 0, 1}, 0.0}, {0.15, 0, 0}, {4, 0, 1}, OpenRoom());
  EXPECT_EQ(d.rays_cast, 225u * 361u);
  EXPECT_NEAR(d.command.vx_mps, 0.25, 1e-9);
}

TEST(Dwa3dPlanner, SweptCheckRejectsPassingTooCloseBesideAnObstacle) {
  // At 0.7 m/s along +x, 0.05 m right of y = 0, a column with its near face at y = 0.3 m and
  // x = 0.4-0.6 m is behind the predicted pose of going straight (x = 0.7), so the paper's beams
  // never see it, yet the body (0.4 m) sweeps it. A yaw-rate window of +-45 deg/s leaves room to
  // turn away.
  MapBuilder b;
  b.FreeBox({-4, -4, 0}, {6, 4, 3});
  b.OccupiedBox({0.4, 0.3, 0.0}, {0.6, 0.5, 2.5});
  Dwa3dParams p;
  p.v_max_x_mps = 0.75;
  p.r_search_m = 1.0;
  p.w_acc_max_z_radps2 = 450 * kDeg;
  const Pose x{{0, -0.05, 1}, 0.0};
  const Twist current{0.7, 0, 0};
  const RayCastFn cast = [&b](const Eigen::Vector3d& o, const Eigen::Vector3d& d, double len) {
    const RayHit hit = b.map.CastRay(o, d, len, true);
    return hit.hit() ? hit.distance_m : -1.0;
  };
  p.swept_check = false;
  const Decision paper = Dwa3dPlanner(p).Plan(x, current, {4, -0.05, 1}, b.map);
  ASSERT_FALSE(paper.emergency_brake);
  EXPECT_FALSE(CastSweep(x, paper.command, p, cast).clear);
  p.swept_check = true;
  const Decision swept = Dwa3dPlanner(p).Plan(x, current, {4, -0.05, 1}, b.map);
  ASSERT_FALSE(swept.emergency_brake);
  EXPECT_TRUE(CastSweep(x, swept.command, p, cast).clear);
  EXPECT_LT(swept.command.wz_radps, 0.0);  // turns away, to the right
}

TEST(Dwa3dPlanner, EvaluationRecordIsOptionalAndIdentical) {
  const OccupancyMap map = OpenRoom();
  const Dwa3dPlanner planner(Dwa3dParams{});
  Evaluation eval;
  const Decision a = planner.Plan({{0, 0, 1}, 0.3}, {0.1, 0.05, 0.1}, {3, 2, 2}, map, &eval);
  const Decision b = planner.Plan({{0, 0, 1}, 0.3}, {0.1, 0.05, 0.1}, {3, 2, 2}, map);
  EXPECT_EQ(a.command.vx_mps, b.command.vx_mps);
  EXPECT_EQ(a.command.vz_mps, b.command.vz_mps);
  EXPECT_EQ(a.command.wz_radps, b.command.wz_radps);
  EXPECT_EQ(a.score, b.score);
  EXPECT_EQ(eval.candidates.size(), a.candidates);
}

TEST(Dwa3dPlanner, HeadZNormalisedOverAdmissibleCandidates) {
  const OccupancyMap map = OpenRoom();
  const Dwa3dPlanner planner(Dwa3dParams{});
  Evaluation eval;
  // Goal 1 m above: v_z in [-0.1, 0.1] predicts z' in [0.9, 1.1]; max dz = 1.1.
  planner.Plan({{0, 0, 1}, 0.0}, {0.15, 0, 0}, {4, 0, 2}, map, &eval);
  for (const CandidateEvaluation& c : eval.candidates) {
    const double dz = std::abs(2.0 - (1.0 + c.v.vz_mps));
    EXPECT_NEAR(c.terms.head_z, 1.0 - dz / 1.1, 1e-9);
  }
}

TEST(Dwa3dPlanner, TieBreakOrder) {
  EXPECT_TRUE(PreferOnTie({0.1, 0.0, 0.0}, {0.1, 0.0, 0.1}));     // smaller |w_z|
  EXPECT_TRUE(PreferOnTie({0.1, 0.0, -0.1}, {0.1, 0.05, 0.1}));   // then smaller |v_z|
  EXPECT_TRUE(PreferOnTie({0.2, 0.05, 0.1}, {0.1, 0.05, 0.1}));   // then larger v_x
  EXPECT_TRUE(PreferOnTie({0.1, 0.0, 0.1}, {0.1, 0.0, -0.1}));    // then left
  EXPECT_TRUE(PreferOnTie({0.1, 0.05, 0.0}, {0.1, -0.05, 0.0}));  // then up
  EXPECT_FALSE(PreferOnTie({0.1, 0.0, 0.0}, {0.1, 0.0, 0.0}));
}

TEST(Dwa3dPlanner, TiesAreBrokenTowardNoTurn) {
  // Head_psi is the only term that differs between +w_z and -w_z when the goal is straight
  // ahead, and it is symmetric: w_z = 0 wins. With Vel off (k equal), every v_x ties except by
  // heading; the largest v_x is preferred.
  Dwa3dParams p;
  p.k_psi = 0.5;
  p.k_z = 0.5;
  const Dwa3dPlanner planner(p);
  const Decision d = planner.Plan({{0, 0, 1}, 0.0}, {0.15, 0, 0}, {40, 0, 1}, OpenRoom());
  EXPECT_DOUBLE_EQ(d.command.wz_radps, 0.0);
  EXPECT_DOUBLE_EQ(d.command.vz_mps, 0.0);
}

TEST(Dwa3dPlanner, EmergencyBrakeWhenNothingIsAdmissible) {
  // Everything unknown (treated as an obstacle) means every beam hits at the origin: only
  // standing still would be admissible, and standing still is not reachable from 0.3 m/s. The
  // command is a stop, not the window's nearest command (0.2, 0.1, ...), which a lagging vehicle
  // would follow at a fraction of a_max.
  OccupancyMap unknown;
  const Dwa3dPlanner planner(Dwa3dParams{});
  const Decision d = planner.Plan({{0, 0, 1}, 0.0}, {0.3, 0.2, 0.5}, {4, 0, 1}, unknown);
  EXPECT_TRUE(d.emergency_brake);
  EXPECT_EQ(d.admissible, 0u);
  EXPECT_EQ(d.command.vx_mps, 0.0);
  EXPECT_EQ(d.command.vz_mps, 0.0);
  EXPECT_EQ(d.command.wz_radps, 0.0);
}

TEST(Dwa3dPlanner, AsPrintedNothingAdmissibleGivesTheWindowsCommandNearestAStop) {
  OccupancyMap unknown;
  Dwa3dParams p;
  p.brake_to_stop = false;
  const Decision d = Dwa3dPlanner(p).Plan({{0, 0, 1}, 0.0}, {0.3, 0.2, 0.5}, {4, 0, 1}, unknown);
  EXPECT_TRUE(d.emergency_brake);
  EXPECT_EQ(d.admissible, 0u);
  EXPECT_NEAR(d.command.vx_mps, 0.2, 1e-12);  // each component a_max T closer to 0
  EXPECT_NEAR(d.command.vz_mps, 0.1, 1e-12);
  double wz = 1e9;  // the window's yaw rate nearest 0, on the step grid
  for (const Twist& v : CandidateVelocities({0.3, 0.2, 0.5}, p))
    if (std::abs(v.wz_radps) < std::abs(wz)) wz = v.wz_radps;
  EXPECT_EQ(d.command.wz_radps, wz);
  EXPECT_NEAR(wz, 0.5 - 100 * kDegToRad * 0.1, p.w_step_z_radps);
}

TEST(Dwa3dPlanner, NonFiniteInputNeverGivesANonFiniteCommand) {
  const OccupancyMap map = OpenRoom();
  const Dwa3dPlanner planner(Dwa3dParams{});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Decision& d : {planner.Plan({{nan, 0, 1}, 0.0}, {0.1, 0, 0}, {4, 0, 1}, map),
                            planner.Plan({{0, 0, 1}, nan}, {0.1, 0, 0}, {4, 0, 1}, map),
                            planner.Plan({{0, 0, 1}, 0.0}, {nan, 0, 0}, {4, 0, 1}, map),
                            planner.Plan({{0, 0, 1}, 0.0}, {0.1, 0, 0}, {4, nan, 1}, map)}) {
    EXPECT_TRUE(d.emergency_brake);
    EXPECT_TRUE(std::isfinite(d.command.vx_mps) && std::isfinite(d.command.vz_mps) &&
                std::isfinite(d.command.wz_radps));
  }
}

// A wall 3 m wide across the path, 1.2 m ahead, floor to 1.6 m, in a room free elsewhere.
OccupancyMap WallAhead() {
  MapBuilder b;
  b.FreeBox({-4, -4, 0}, {6, 4, 3});
  b.OccupiedBox({1.2, -1.5, 0.0}, {1.4, 1.5, 1.6});
  return std::move(b.map);
}

TEST(Dwa3dPlanner, WallAheadVerticalPresetClimbsRatherThanTurns) {
  const OccupancyMap map = WallAhead();
  const Dwa3dPlanner planner(Dwa3dParams::Vertical());
  const Decision d = planner.Plan({{0, 0, 1}, 0.0}, {0.2, 0, 0}, {4, 0, 1}, map);
  EXPECT_FALSE(d.emergency_brake);
  EXPECT_GT(d.command.vz_mps, 0.0);
  EXPECT_DOUBLE_EQ(d.command.wz_radps, 0.0);
}

// The paper's wall scenario flown kinematically: each command held for T and taken as the next
// current velocity. Wall 1 m high, 1.5 m long, 0.3 m thick, 2 m ahead; start and goal 0.7 m up.
struct Flight {
  double z_max = 0.0;
  double y_abs_max = 0.0;
  bool reached = false;
  bool braked = false;
};

Flight FlyPastWall(const Dwa3dParams& params) {
  MapBuilder b;
  b.FreeBox({-1, -3, 0}, {6, 3, 3});
  b.OccupiedBox({2.0, -0.75, 0.0}, {2.3, 0.75, 1.0});
  const Dwa3dPlanner planner(params);
  Pose x{{0, 0, 0.7}, 0.0};
  Twist v;
  const Eigen::Vector3d goal(4.5, 0, 0.7);
  Flight f;
  for (int k = 0; k < 400 && !f.reached; ++k) {
    const Decision d = planner.Plan(x, v, goal, b.map);
    f.braked |= d.emergency_brake;
    v = d.command;
    x = PredictPose(x, v, params.control_period_s);
    f.z_max = std::max(f.z_max, x.p_W.z());
    f.y_abs_max = std::max(f.y_abs_max, std::abs(x.p_W.y()));
    f.reached = (x.p_W - goal).norm() < 0.2;
  }
  return f;
}

TEST(Dwa3dPlanner, WallScenarioVerticalPresetFliesOver) {
  const Flight f = FlyPastWall(Dwa3dParams::Vertical());
  EXPECT_TRUE(f.reached);
  EXPECT_FALSE(f.braked);
  EXPECT_GT(f.z_max, 1.0 + 0.3);  // clears the wall's top by more than the drone's half height
  EXPECT_LT(f.y_abs_max, 0.3);    // and never goes round it
}

TEST(Dwa3dPlanner, WallScenarioLateralPresetGoesBeside) {
  const Flight f = FlyPastWall(Dwa3dParams::Lateral());
  EXPECT_TRUE(f.reached);
  EXPECT_FALSE(f.braked);
  EXPECT_GT(f.y_abs_max, 0.75 + 0.4);  // past the wall's end by more than R_drone
  EXPECT_LT(f.z_max, 0.75);            // keeping the goal's height
}

TEST(Dwa3dPlanner, ObstacleInsideRadiusAheadNeverYieldsForwardMotion) {
  MapBuilder b;
  b.FreeBox({-4, -4, 0}, {6, 4, 3});
  b.OccupiedBox({0.3, -1.0, 0.0}, {0.5, 1.0, 2.5});  // 0.3 m ahead: inside R_drone = 0.4
  const Dwa3dPlanner planner(Dwa3dParams{});
  for (double yaw_rate : {-0.2, 0.0, 0.2}) {
    for (double vx : {0.0, 0.1, 0.3}) {
      const Decision d = planner.Plan({{0, 0, 1}, 0.0}, {vx, 0, yaw_rate}, {4, 0, 1}, b.map);
      if (!d.emergency_brake) {
        EXPECT_DOUBLE_EQ(d.command.vx_mps, 0.0) << "vx " << vx << " wz " << yaw_rate;
      } else {
        EXPECT_LE(d.command.vx_mps, std::max(0.0, vx - 0.1) + 1e-12);
      }
    }
  }
}

TEST(Dwa3dPlanner, GoalBehindTurnsTheShortWayRound) {
  const OccupancyMap map = OpenRoom();
  const Dwa3dPlanner planner(Dwa3dParams{});
  // Goal behind and to the left (150 deg): turn left (w_z > 0) at the fastest reachable rate.
  Decision d = planner.Plan({{0, 0, 1}, 0.0}, {0, 0, 0},
                            {-3 * std::cos(30 * kDeg), 3 * std::sin(30 * kDeg), 1}, map);
  EXPECT_NEAR(d.command.wz_radps, 10 * kDeg, 1e-9);
  // Behind and to the right (-150 deg): turn right.
  d = planner.Plan({{0, 0, 1}, 0.0}, {0, 0, 0},
                   {-3 * std::cos(30 * kDeg), -3 * std::sin(30 * kDeg), 1}, map);
  EXPECT_NEAR(d.command.wz_radps, -10 * kDeg, 1e-9);
  // Across the +-pi seam: yaw 170 deg, goal at -170 deg is 20 deg to the left.
  d = planner.Plan({{0, 0, 1}, 170 * kDeg}, {0, 0, 0},
                   {3 * std::cos(-170 * kDeg), 3 * std::sin(-170 * kDeg), 1}, map);
  EXPECT_GT(d.command.wz_radps, 0.0);
}

TEST(Dwa3dPlanner, UnknownSpaceSwitch) {
  // Only a narrow free corridor is known; with unknown as free the planner flies on.
  MapBuilder b;
  b.FreeBox({-0.5, -0.3, 0.7}, {0.5, 0.3, 1.3});
  Dwa3dParams p;
  const Decision blocked = Dwa3dPlanner(p).Plan({{0, 0, 1}, 0.0}, {0.1, 0, 0}, {4, 0, 1}, b.map);
  p.unknown_is_obstacle = false;
  const Decision open = Dwa3dPlanner(p).Plan({{0, 0, 1}, 0.0}, {0.1, 0, 0}, {4, 0, 1}, b.map);
  EXPECT_LT(blocked.dist_min_m, 0.5);
  EXPECT_DOUBLE_EQ(open.dist_min_m, 1.5);
  EXPECT_GT(open.command.vx_mps, 0.1);
}

// Moving obstacles (Dwa3dParams::predict_motion). A robot (0.3 m in radius) crossing from the
// right at 0.3 m/s along x = 0.765 m: from 0.3 m/s the drone flies 0.03 m in a period and brakes
// in 0.045 m, within reach of its path (0.3 + 0.4 m); from 0.25 m/s it stops 0.056 m on, clear.
MovingObstacle CrossingRobot() {
  MovingObstacle o;
  o.p_W = {0.765, -1.0, 0.8};
  o.v_W = {0.0, 0.3, 0.0};
  o.radius_m = 0.3;
  o.z_min_m = 0.0;
  o.z_max_m = 1.6;
  return o;
}

TEST(Dwa3dPlanner, AMovingObstacleCountsWhereItWillBe) {
  const OccupancyMap map = OpenRoom();
  const Dwa3dPlanner planner(Dwa3dParams{});
  const std::vector<MovingObstacle> movers = {CrossingRobot()};
  const Pose pose{{0, 0, 1}, 0.0};
  const Twist current{0.3, 0, 0};
  Evaluation eval;
  const Decision d = planner.Plan(pose, current, {4, 0, 1}, map, &eval, nullptr, &movers);
  EXPECT_FALSE(d.emergency_brake);
  EXPECT_FALSE(d.evading);
  EXPECT_LT(d.admissible, d.candidates);
  // Every admissible command can still stop clear of the robot; the straight one at full speed
  // cannot, and is not chosen.
  for (const CandidateEvaluation& c : eval.candidates) {
    if (c.admissible) {
      EXPECT_GT(StoppingClearance(pose, c.v, movers, planner.params()), 0.0);
    }
  }
  EXPECT_LE(StoppingClearance(pose, {0.3, 0, 0}, movers, planner.params()), 0.0);
  EXPECT_FALSE(d.command.vx_mps == 0.3 && d.command.wz_radps == 0.0 && d.command.vz_mps == 0.0);
  // Without prediction (as printed), or with no obstacle, the robot changes nothing.
  const Decision none = planner.Plan(pose, current, {4, 0, 1}, map);
  Dwa3dParams off;
  off.predict_motion = false;
  const Decision ignored =
      Dwa3dPlanner(off).Plan(pose, current, {4, 0, 1}, map, nullptr, nullptr, &movers);
  const std::vector<MovingObstacle> empty;
  const Decision no_movers = planner.Plan(pose, current, {4, 0, 1}, map, nullptr, nullptr, &empty);
  for (const Decision* x : {&ignored, &no_movers}) {
    EXPECT_EQ(x->command.vx_mps, none.command.vx_mps);
    EXPECT_EQ(x->command.vz_mps, none.command.vz_mps);
    EXPECT_EQ(x->command.wz_radps, none.command.wz_radps);
    EXPECT_EQ(x->score, none.score);
    EXPECT_EQ(x->admissible, none.admissible);
    EXPECT_EQ(x->moving_clearance_m, std::numeric_limits<double>::infinity());
  }
  EXPECT_EQ(none.admissible, none.candidates);
}

TEST(Dwa3dPlanner, MovingObstaclesGiveTheSameDecisionOnBothBackends) {
  const OccupancyMap map = OpenRoom();
  Dwa3dParams dense, reference;
  reference.cast_backend = CastBackend::kOctomap;
  const std::vector<MovingObstacle> movers = {CrossingRobot()};
  for (const Twist& current : {Twist{0.3, 0, 0}, Twist{0.1, 0.1, 0.2}, Twist{0, 0, 0}}) {
    Evaluation a, b;
    const Pose pose{{0, 0, 1}, 0.0};
    const Decision x =
        Dwa3dPlanner(dense).Plan(pose, current, {4, 0, 1}, map, &a, nullptr, &movers);
    const Decision y =
        Dwa3dPlanner(reference).Plan(pose, current, {4, 0, 1}, map, &b, nullptr, &movers);
    EXPECT_EQ(x.command.vx_mps, y.command.vx_mps);
    EXPECT_EQ(x.command.wz_radps, y.command.wz_radps);
    EXPECT_EQ(x.command.vz_mps, y.command.vz_mps);
    EXPECT_EQ(x.admissible, y.admissible);
    EXPECT_EQ(x.moving_clearance_m, y.moving_clearance_m);
    ASSERT_EQ(a.candidates.size(), b.candidates.size());
    for (std::size_t i = 0; i < a.candidates.size(); ++i) {
      EXPECT_EQ(a.candidates[i].admissible, b.candidates[i].admissible);
      EXPECT_EQ(a.candidates[i].g, b.candidates[i].g);
    }
  }
}

TEST(Dwa3dPlanner, WhenNoCommandCanStopClearItEvadesRatherThanBrakes) {
  // The robot comes straight at the hovering drone from the right, 0.9 m away: stopping is hit,
  // so the command that keeps farthest from it is flown instead of a stop.
  const OccupancyMap map = OpenRoom();
  const Dwa3dPlanner planner(Dwa3dParams{});
  MovingObstacle o = CrossingRobot();
  o.p_W = {0.0, -0.9, 0.8};
  o.v_W = {0.0, 0.5, 0.0};
  const std::vector<MovingObstacle> movers = {o};
  const Pose pose{{0, 0, 1}, 0.0};
  const Decision d = planner.Plan(pose, {0, 0, 0}, {4, 0, 1}, map, nullptr, nullptr, &movers);
  EXPECT_EQ(d.admissible, 0u);
  EXPECT_TRUE(d.evading);
  EXPECT_FALSE(d.emergency_brake);
  // The most clearance among the window's commands: the fastest forward one.
  EXPECT_NEAR(d.command.vx_mps, 0.1, 1e-9);
  double best = -std::numeric_limits<double>::infinity();
  for (const Twist& v : CandidateVelocities({0, 0, 0}, planner.params())) {
    best = std::max(best, MovingClearance(pose, v, movers, planner.params()));
  }
  EXPECT_EQ(d.moving_clearance_m, best);
}

// The vertical-beam trap (docs/decisions.md, "DWA-3D's limits, measured"): a column's voxels 0.3 m
// to the left of the drone's centre, inside R_drone. At r_search 1 m a climb's or a descent's
// beam has side rays r_search (1 - lambda_theta) = 0.25 m long, which miss it: with d_col the
// beam's hit, climbs and descents are admissible, and the drone bobs in place. V_a's
// closest obstacle in any direction (d_col_nearest, the paper's d_col) admits only commands whose
// predicted body clears the column by their braking distance, and no climb or descent.
TEST(Dwa3dPlanner, DColIsTheClosestObstacleInAnyDirectionNotOnlyTheBeams) {
  MapBuilder b;
  b.FreeBox({-3, -3, 0}, {3, 3, 3});
  b.OccupiedBox({0.0, 0.3, 0.0}, {0.1, 0.4, 3.0});  // centres (0.05, 0.35, z)
  const Pose pose{{0.05, 0.05, 1.05}, 0.0};
  for (const bool nearest : {true, false}) {
    Dwa3dParams p;
    p.r_search_m = 1.0;
    p.d_col_nearest = nearest;
    const Dwa3dPlanner planner(p);
    Evaluation eval;
    const Decision d = planner.Plan(pose, {0, 0, 0}, {2, 0, 1.05}, b.map, &eval);
    int vertical = 0, vertical_admissible = 0, admissible = 0;
    for (const CandidateEvaluation& c : eval.candidates) {
      const bool is_vertical = c.v.vx_mps == 0.0 && c.v.vz_mps != 0.0;
      vertical += is_vertical;
      vertical_admissible += is_vertical && c.admissible;
      admissible += c.admissible;
      const double speed2 = c.v.vx_mps * c.v.vx_mps + c.v.vz_mps * c.v.vz_mps;
      if (!nearest || !c.admissible || speed2 == 0.0) continue;  // turning on the spot: a stop
      // Admitted and moving: the predicted position clears every column voxel's centre by
      // R_drone and the braking distance.
      const Eigen::Vector3d o = PredictPose(pose, c.v, p.prediction_dt_s).p_W;
      for (double z = 0.05; z < 3.0; z += 0.1) {
        ASSERT_GE((Eigen::Vector3d(0.05, 0.35, z) - o).norm() - p.r_drone_m,
                  speed2 / (2.0 * p.a_max_x_mps2) - 1e-12);
      }
    }
    ASSERT_GT(vertical, 10);
    if (nearest) {
      EXPECT_EQ(vertical_admissible, 0);
      EXPECT_GT(admissible, 0);
      EXPECT_FALSE(d.emergency_brake);
      EXPECT_EQ(d.command.vz_mps, 0.0);
    } else {
      EXPECT_GT(vertical_admissible, 0);  // the trap
    }
  }
}

}  // namespace
}  // namespace dwa3d
