// Each DWA-3D term alone, against values computed by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "dwa3d/local/terms.h"
#include "dwa3d/test/constants.h"

namespace dwa3d {
namespace {

using dwa3d::testing::kDeg;
using dwa3d::testing::kPi;

TEST(PredictPose, YawFirstThenTranslationAlongNewYaw) {
  const Pose x{{1.0, 2.0, 3.0}, 0.0};
  const Pose p = PredictPose(x, {0.3, -0.1, 90 * kDeg}, 1.0);
  EXPECT_NEAR(p.yaw_rad, kPi / 2, 1e-12);
  EXPECT_NEAR(p.p_W.x(), 1.0, 1e-12);  // moved along the *new* yaw (+y), not along x
  EXPECT_NEAR(p.p_W.y(), 2.3, 1e-12);
  EXPECT_NEAR(p.p_W.z(), 2.9, 1e-12);
}

TEST(PredictPose, ScalesWithDt) {
  const Pose p = PredictPose({{0, 0, 0}, 0.0}, {0.2, 0.1, 0.0}, 0.5);
  EXPECT_NEAR(p.p_W.x(), 0.1, 1e-12);
  EXPECT_NEAR(p.p_W.z(), 0.05, 1e-12);
}

TEST(GridValues, ClosedIntervalWithTolerance) {
  const auto v = GridValues(0.1, 0.3, 0.05);  // 0.1..0.3 hit exactly despite rounding
  ASSERT_EQ(v.size(), 5u);
  EXPECT_NEAR(v.front(), 0.1, 1e-12);
  EXPECT_NEAR(v.back(), 0.3, 1e-12);
  EXPECT_EQ(GridValues(0.01, 0.04, 0.05).size(), 0u);  // no multiple inside
  EXPECT_EQ(GridValues(-0.1, 0.1, 0.05).size(), 5u);
  EXPECT_EQ(GridValues(0.3, 0.1, 0.05).size(), 0u);  // empty interval
}

TEST(CandidateVelocities, IntersectsMaxVelocitiesAndDynamicWindow) {
  Dwa3dParams p;  // steps 0.05, 0.05, 2.5 deg/s; window 0.1 s; acc 1, 1, 100 deg/s^2
  // From rest: v_x in [0, 0.1] (3), v_z in [-0.1, 0.1] (5), w_z in [-10, 10] deg/s (9).
  auto c = CandidateVelocities({0, 0, 0}, p);
  EXPECT_EQ(c.size(), 3u * 5u * 9u);
  // Near the limits V_s clips: v_x in [0.2, 0.3] (3), v_z in [0.2, 0.3] (3), w_z in [35, 45] (5).
  c = CandidateVelocities({0.3, 0.3, 45 * kDeg}, p);
  EXPECT_EQ(c.size(), 3u * 3u * 5u);
  for (const Twist& v : c) {
    EXPECT_GE(v.vx_mps, 0.2 - 1e-9);
    EXPECT_LE(v.vx_mps, 0.3 + 1e-9);
    EXPECT_LE(v.wz_radps, 45 * kDeg + 1e-9);
  }
  // A mid-range velocity gives the full window: 5 x 5 x 9.
  EXPECT_EQ(CandidateVelocities({0.15, 0.0, 0.0}, p).size(), 225u);
  // The horizon is a parameter: the paper's equation (Delta t = 1 s) opens the whole of V_s.
  p.window_horizon_s = 1.0;
  EXPECT_EQ(CandidateVelocities({0.15, 0.0, 0.0}, p).size(), 7u * 13u * 37u);
}

TEST(CandidateVelocities, PushedPastTheLimitsGivesTheNearestEdge) {
  Dwa3dParams
      p;  // v_max_x_mps 0.3: a gust at 0.45 m/s forward and 0.5 m/s down, yawing at 60 deg/s
  const auto c = CandidateVelocities({0.45, -0.5, 60 * kDeg}, p);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0].vx_mps, 0.3, 1e-12);
  EXPECT_NEAR(c[0].vz_mps, -0.3, 1e-12);
  EXPECT_NEAR(c[0].wz_radps, 45 * kDeg, 1e-12);
}

TEST(CandidateVelocities, AsPrintedPushedPastTheLimitsGivesNoWindow) {
  Dwa3dParams p;
  p.vs_nearest_edge = false;  // V_d and V_s as printed: [0.35, 0.55] misses [0, 0.3]
  EXPECT_TRUE(CandidateVelocities({0.45, -0.5, 60 * kDeg}, p).empty());
  EXPECT_TRUE(CandidateVelocities({0.45, 0, 0}, p).empty());
  const auto within = CandidateVelocities({0.35, 0, 0}, p);  // [0.25, 0.45]: reaches V_s
  const auto edge = CandidateVelocities({0.35, 0, 0}, Dwa3dParams{});
  ASSERT_EQ(within.size(), edge.size());
  for (std::size_t i = 0; i < within.size(); ++i) EXPECT_EQ(within[i].vx_mps, edge[i].vx_mps);
}

TEST(CandidateVelocities, NeverBackwards) {
  Dwa3dParams p;
  for (const Twist& v : CandidateVelocities({0.02, 0, 0}, p)) EXPECT_GE(v.vx_mps, 0.0);
}

TEST(HeadingYaw, HandValues) {
  const Eigen::Vector3d g(1.0, 0.0, 0.0);
  EXPECT_NEAR(HeadingYaw({{0, 0, 0}, 0.0}, g), 1.0, 1e-12);
  EXPECT_NEAR(HeadingYaw({{0, 0, 0}, kPi / 2}, g), 0.5, 1e-12);
  EXPECT_NEAR(HeadingYaw({{0, 0, 0}, kPi}, g), 0.0, 1e-12);
  EXPECT_NEAR(HeadingYaw({{0, 0, 0}, -kPi / 4}, g), 0.75, 1e-12);
  // Wrapping: yaw 350 deg and the goal at +10 deg are 20 deg apart, not 340.
  EXPECT_NEAR(HeadingYaw({{0, 0, 0}, 350 * kDeg}, {std::cos(10 * kDeg), std::sin(10 * kDeg), 0}),
              1.0 - 20.0 / 180.0, 1e-12);
  // Uses the predicted position: goal at (0, 1) seen from (0, 0) with yaw 90 deg.
  EXPECT_NEAR(HeadingYaw({{0, 0, 5}, kPi / 2}, {0, 1, 0}), 1.0, 1e-12);
}

TEST(HeadingZ, NormalisedByTheMaximum) {
  EXPECT_DOUBLE_EQ(HeadingZ(0.0, 0.4), 1.0);
  EXPECT_DOUBLE_EQ(HeadingZ(0.1, 0.4), 0.75);
  EXPECT_DOUBLE_EQ(HeadingZ(0.4, 0.4), 0.0);
  EXPECT_DOUBLE_EQ(HeadingZ(0.0, 0.0), 1.0);  // every candidate equally aligned
}

TEST(BeamElevation, ArgumentOfVxVz) {
  EXPECT_DOUBLE_EQ(BeamElevation({0, 0, 0.3}), 0.0);
  EXPECT_NEAR(BeamElevation({0.3, 0.3, 0}), kPi / 4, 1e-12);
  EXPECT_NEAR(BeamElevation({0.0, 0.2, 0}), kPi / 2, 1e-12);
  EXPECT_NEAR(BeamElevation({0.0, -0.2, 0}), -kPi / 2, 1e-12);
}

TEST(BeamRayLength, EquationNotTheListing) {
  Dwa3dParams p;  // r 1.5, lambda 0.5 / 0.75, beam 90 / 90 deg
  EXPECT_NEAR(BeamRayLength(0, 0, p), 1.5, 1e-12);
  EXPECT_NEAR(BeamRayLength(90 * kDeg, 0, p), 0.75, 1e-12);
  EXPECT_NEAR(BeamRayLength(0, 90 * kDeg, p), 0.375, 1e-12);
  EXPECT_NEAR(BeamRayLength(-45 * kDeg, 45 * kDeg, p), 1.5 * 0.75 * 0.625, 1e-12);
  p.psi_max_beam_rad = 0.0;  // degenerate beam: rho = 1, no division by zero
  EXPECT_NEAR(BeamRayLength(0, 0, p), 1.5, 1e-12);
}

TEST(BeamAngles, BothEndsIncluded) {
  const auto a = BeamAngles(90 * kDeg, 10 * kDeg);
  ASSERT_EQ(a.size(), 19u);
  EXPECT_NEAR(a.front(), -90 * kDeg, 1e-12);
  EXPECT_NEAR(a.back(), 90 * kDeg, 1e-12);
  const auto b = BeamAngles(25 * kDeg, 10 * kDeg);  // -25, -20, ..., 20, 25
  ASSERT_EQ(b.size(), 7u);
  EXPECT_NEAR(b.front(), -25 * kDeg, 1e-12);
  EXPECT_NEAR(b.back(), 25 * kDeg, 1e-12);
  EXPECT_EQ(BeamAngles(0.0, 10 * kDeg).size(), 1u);
}

// A plane x = wall_x as the only obstacle: distance along a unit ray from o.
RayCastFn PlaneX(double wall_x) {
  return [wall_x](const Eigen::Vector3d& o, const Eigen::Vector3d& d, double len) {
    if (d.x() <= 0.0) return -1.0;
    const double t = (wall_x - o.x()) / d.x();
    return (t >= 0.0 && t <= len) ? t : -1.0;
  };
}

TEST(CastBeam, NothingWithinReachLeavesRSearch) {
  Dwa3dParams p;
  const BeamResult r = CastBeam({{0, 0, 1}, 0.0}, {0.3, 0, 0}, p, PlaneX(10.0));
  EXPECT_DOUBLE_EQ(r.dist_min_m, 1.5);
  EXPECT_EQ(r.rays_cast, 19u * 19u);
  EXPECT_EQ(r.rays_hit, 0u);
}

TEST(CastBeam, ClosestHitOfTheBeam) {
  Dwa3dParams p;
  // Wall 1 m ahead: the central ray (L = 1.5) meets it at 1.0; oblique rays are longer to the
  // wall and shorter in reach, so the minimum is the central ray.
  const BeamResult r = CastBeam({{0, 0, 1}, 0.0}, {0.3, 0, 0}, p, PlaneX(1.0));
  EXPECT_NEAR(r.dist_min_m, 1.0, 1e-12);
  EXPECT_GT(r.rays_hit, 0u);
}

TEST(CastBeam, BeamTiltsWithTheMotionDirection) {
  Dwa3dParams p;
  // Climbing at 45 deg: the central ray points 45 deg up and meets the wall at 1/cos(45) = 1.414.
  // Rays below the axis are shorter but closer to the wall's normal; the closest one that still
  // reaches is 30 deg below the axis (15 deg up, L = 1.5 * (1 - 0.75 * 3 / 9) = 1.125): 1.0353.
  // The next (5 deg up, L = 1.0) falls short of its 1.0038.
  const BeamResult r = CastBeam({{0, 0, 1}, 0.0}, {0.2, 0.2, 0}, p, PlaneX(1.0));
  double expect = 1.5;
  for (int j = -9; j <= 9; ++j) {
    const double el = 45 * kDeg + j * 10 * kDeg;
    const double len = 1.5 * (1 - 0.75 * std::abs(j) / 9.0);
    if (std::cos(el) > 0 && 1.0 / std::cos(el) <= len)
      expect = std::min(expect, 1.0 / std::cos(el));
  }
  EXPECT_NEAR(r.dist_min_m, expect, 1e-12);
  EXPECT_NEAR(expect, 1.0 / std::cos(15 * kDeg), 1e-12);
}

TEST(CastBeam, BeamTurnsWithThePredictedYaw) {
  Dwa3dParams p;
  // Facing +y, the wall at x = 1 is to the right: only rays near -90 deg point toward +x, and the
  // -90 deg ray is 0.75 long, short of the wall, so nothing is hit.
  BeamResult r = CastBeam({{0, 0, 1}, kPi / 2}, {0.3, 0, 0}, p, PlaneX(1.0));
  EXPECT_DOUBLE_EQ(r.dist_min_m, 1.5);
  r = CastBeam({{0, 0, 1}, kPi / 2}, {0.3, 0, 0}, p, PlaneX(0.5));
  EXPECT_NEAR(r.dist_min_m, 0.5, 1e-12);  // the -90 deg ray, L 0.75, meets it at 0.5
}

// A vertical pole (infinite height) of radius r at (cx, cy): ray-circle intersection in xy.
RayCastFn Pole(double cx, double cy, double r) {
  return [=](const Eigen::Vector3d& o, const Eigen::Vector3d& d, double len) {
    const Eigen::Vector2d oc(o.x() - cx, o.y() - cy), dh(d.x(), d.y());
    const double a = dh.squaredNorm();
    if (oc.squaredNorm() <= r * r) return 0.0;
    if (a == 0.0) return -1.0;
    const double b = oc.dot(dh), c = oc.squaredNorm() - r * r, disc = b * b - a * c;
    if (disc < 0.0) return -1.0;
    const double t = (-b - std::sqrt(disc)) / a;
    return t >= 0.0 && t <= len ? t : -1.0;
  };
}

RayCastFn CeilingAt(double z) {
  return [z](const Eigen::Vector3d& o, const Eigen::Vector3d& d, double len) {
    if (d.z() <= 0.0) return -1.0;
    const double t = (z - o.z()) / d.z();
    return t >= 0.0 && t <= len ? t : -1.0;
  };
}

TEST(CastSweep, AnObstacleBesideThePathBehindThePredictedPose) {
  // Flying +x at 0.7 m/s: a pole whose surface is 0.35 m beside the centre line at x = 0.35 m is
  // behind the predicted pose (x = 0.7), so the paper's beam misses it, and the 0.4 m body hits it.
  Dwa3dParams p;
  p.r_search_m = 1.0;
  const Pose x{{0, 0, 1}, 0.0};
  const Twist v{0.7, 0, 0};
  const RayCastFn pole = Pole(0.35, 0.35 + 0.2, 0.2);
  const BeamResult beam = CastBeam(PredictPose(x, v, 1.0), v, p, pole);
  EXPECT_TRUE(Admissible(v, beam.dist_min_m, p));
  EXPECT_FALSE(CastSweep(x, v, p, pole).clear);
  EXPECT_FALSE(CastSweep(x, v, p, Pole(0.35, 0.2 + 0.39, 0.2)).clear);
  EXPECT_TRUE(CastSweep(x, v, p, Pole(0.35, 0.2 + 0.41, 0.2)).clear);  // 1 cm outside
  // The body's front at the end (x = 0.7 + 0.4) is swept too; beyond it is the beam's business.
  EXPECT_FALSE(CastSweep(x, v, p, Pole(1.09 + 0.2, 0.0, 0.2)).clear);
  EXPECT_TRUE(CastSweep(x, v, p, Pole(1.11 + 0.2, 0.0, 0.2)).clear);
  // What the body covers already is not swept: a pole inside it does not block moving away.
  EXPECT_TRUE(CastSweep(x, v, p, Pole(-0.3, 0.0, 0.05)).clear);
}

TEST(CastSweep, FollowsTheArcNotTheYawFirstChord) {
  // Turning right (away from a pole on the left) at 0.7 m/s: the yaw-first model leaves at the
  // new heading at once and clears it; the vehicle turns while it moves and does not.
  Dwa3dParams p;
  const Pose x{{0, 0, 1}, 0.0};
  const Twist v{0.7, 0, -0.5};
  const RayCastFn pole = Pole(0.45, 0.2 + 0.39 - 0.06, 0.2);
  // The yaw-first chord: straight from x along yaw -0.5 rad keeps more than 0.4 m from it.
  const Pose yaw_first = PredictPose(x, v, 1.0);
  const Eigen::Vector2d dir(std::cos(yaw_first.yaw_rad), std::sin(yaw_first.yaw_rad));
  const Eigen::Vector2d c(0.45, 0.53);
  const double s = std::clamp(c.dot(dir), 0.0, 0.7);
  EXPECT_GT((c - s * dir).norm() - 0.2, 0.4);
  EXPECT_FALSE(CastSweep(x, v, p, pole).clear);
}

TEST(CastSweep, ClimbSweepsTheDiscNotItsSquare) {
  Dwa3dParams p;
  const Pose x{{0, 0, 1}, 0.3};
  const Twist climb{0.0, 0.3, 0.0};
  // The top rises from 1.15 to 1.45 m.
  EXPECT_TRUE(CastSweep(x, climb, p, CeilingAt(1.5)).clear);
  EXPECT_FALSE(CastSweep(x, climb, p, CeilingAt(1.4)).clear);
  // A short post above the square's corner, 0.42 m from the axis, is outside the 0.4 m disc.
  const auto post = [](double cx, double cy, double r) {
    const RayCastFn pole = Pole(cx, cy, r);
    return RayCastFn([pole](const Eigen::Vector3d& o, const Eigen::Vector3d& d, double len) {
      const double t = pole(o, d, len);
      return t >= 0.0 && o.z() + t * d.z() >= 1.3 ? t : -1.0;  // the post starts at z = 1.3
    });
  };
  EXPECT_TRUE(CastSweep(x, climb, p, post(0.3, 0.3, 0.005)).clear);
  EXPECT_FALSE(CastSweep(x, climb, p, post(0.25, 0.25, 0.08)).clear);
}

TEST(CastSweep, RaysAtMostTheSpacingApartAndNoneWhenStill) {
  Dwa3dParams p;  // R 0.4, H 0.3, spacing 0.1: 9 across by 4 up, per chord of 0.25 s
  const SweepResult r = CastSweep({{0, 0, 1}, 0.0}, {0.3, 0, 0}, p, Pole(10, 10, 0.1));
  EXPECT_TRUE(r.clear);
  EXPECT_EQ(r.rays_cast, 4u * 9u * 4u);
  // A rotation in place sweeps nothing new (the body is a cylinder).
  EXPECT_EQ(CastSweep({{0, 0, 1}, 0.0}, {0, 0, 0.5}, p, Pole(0.5, 0, 0.2)).rays_cast, 0u);
  // A 0.1 m wide obstacle anywhere across the body's path is met (the body's front reaches
  // x = 0.49 or more at |y| <= 0.35, and leaves it at x = 0.4 or less).
  for (double y = -0.35; y <= 0.35; y += 0.07) {
    EXPECT_FALSE(CastSweep({{0, 0, 1}, 0.0}, {0.3, 0, 0}, p, Pole(0.45, y, 0.05)).clear) << y;
  }
}

TEST(DistanceTerm, NormalisedAndSaturated) {
  Dwa3dParams p;  // r_search 1.5, R 0.4
  EXPECT_DOUBLE_EQ(DistanceTerm(1.5, p), 1.0);
  EXPECT_NEAR(DistanceTerm(0.95, p), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(DistanceTerm(0.4, p), 0.0);
  EXPECT_DOUBLE_EQ(DistanceTerm(0.1, p), 0.0);
}

TEST(Admissible, BrakingDistance) {
  Dwa3dParams p;  // a_max = min(1, 1) = 1
  // d_col = 0.445 - 0.4 = 0.045: sqrt(2 * 0.045) = 0.3.
  EXPECT_TRUE(Admissible({0.3, 0.0, 0}, 0.4451, p));
  EXPECT_FALSE(Admissible({0.3, 0.0, 0}, 0.4449, p));
  EXPECT_FALSE(Admissible({0.2, 0.25, 0}, 0.4449, p));  // |(0.2, 0.25)| = 0.32
  EXPECT_TRUE(Admissible({0.0, 0.0, 0.5}, 0.0, p));     // hovering is always admissible
  EXPECT_FALSE(Admissible({0.05, 0.0, 0}, 0.3, p));     // obstacle inside R_drone
  p.a_max_z_mps2 = 0.5;                                 // the smaller acceleration counts
  EXPECT_FALSE(Admissible({0.3, 0.0, 0}, 0.4451, p));
}

TEST(Admissible, AsPrintedDColIsTheDistanceFromThePredictedPosition) {
  Dwa3dParams p;
  p.d_col_from_body = false;  // d_col = dist_min: sqrt(2 * 0.045) = 0.3
  EXPECT_TRUE(Admissible({0.3, 0.0, 0}, 0.0451, p));
  EXPECT_FALSE(Admissible({0.3, 0.0, 0}, 0.0449, p));
  EXPECT_TRUE(Admissible({0.05, 0.0, 0}, 0.3, p));  // inside R_drone, yet admissible as printed
}

TEST(AsPublished, EveryAdditionOffAndTheWindowOverDeltaT) {
  Dwa3dParams p = Dwa3dParams::Vertical();
  p.prediction_dt_s = 0.8;
  p.SetAsPublished();
  EXPECT_FALSE(p.swept_check);
  EXPECT_FALSE(p.vs_nearest_edge);
  EXPECT_FALSE(p.brake_to_stop);
  EXPECT_FALSE(p.d_col_from_body);
  EXPECT_EQ(p.window_horizon_s, 0.8);
  EXPECT_EQ(p.k_psi, 0.8) << "the preset's weights stay";
  EXPECT_TRUE(Validate(p).ok()) << Validate(p).Summary("as published");
}

TEST(VelocityTerm, DependsOnThePreset) {
  Dwa3dParams lateral = Dwa3dParams::Lateral();
  Dwa3dParams vertical = Dwa3dParams::Vertical();
  EXPECT_DOUBLE_EQ(VelocityTerm({0.15, 0, 0}, 0.1, lateral), 0.5);   // always when k_z > k_psi
  EXPECT_DOUBLE_EQ(VelocityTerm({0.15, 0, 0}, 0.6, vertical), 0.5);  // goal in front
  EXPECT_DOUBLE_EQ(VelocityTerm({0.15, 0, 0}, 0.5, vertical), 0.0);  // not strictly in front
  Dwa3dParams equal;
  equal.k_psi = equal.k_z = 0.5;
  EXPECT_DOUBLE_EQ(VelocityTerm({0.15, 0, 0}, 1.0, equal), 0.0);  // the paper's rule: neither case
}

TEST(Objective, WeightedSum) {
  Dwa3dParams p;  // 0.3 (0.2 hpsi + 0.8 hz) + 0.6 dist + 0.1 vel
  EXPECT_NEAR(Objective(1, 1, 1, 1, p), 1.0, 1e-12);
  EXPECT_NEAR(Objective(0.5, 0.25, 0.5, 1.0, p), 0.3 * (0.1 + 0.2) + 0.3 + 0.1, 1e-12);
}

TEST(WrapAngle, IntoMinusPiPi) {
  EXPECT_NEAR(WrapAngle(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(WrapAngle(-3 * kPi / 2), kPi / 2, 1e-12);
  EXPECT_NEAR(WrapAngle(0.1), 0.1, 1e-15);
}

TEST(Terms, MovingAndStoppingClearance) {
  const Dwa3dParams p;  // r_drone 0.4, h_drone 0.3, T 0.1 s, prediction 1 s, horizon 6 s
  EXPECT_DOUBLE_EQ(MotionHorizon(p), 1.0 + 1.5 / 0.3);
  const Pose pose{{0, 0, 1}, 0.0};
  MovingObstacle o;
  o.p_W = {3.0, 0.0, 1.0};
  o.radius_m = 0.2;
  o.z_min_m = 0.0;
  o.z_max_m = 2.0;
  const std::vector<MovingObstacle> movers = {o};
  // At rest 3 m apart: 3 - 0.2 - 0.4 either way.
  EXPECT_NEAR(MovingClearance(pose, {0, 0, 0}, movers, p), 2.4, 1e-12);
  EXPECT_NEAR(StoppingClearance(pose, {0, 0, 0}, movers, p), 2.4, 1e-12);
  // Flying at it at 0.3 m/s for the 6 s horizon ends 1.8 m on; stopping after one period (0.03 m,
  // then 0.045 m of braking at 1 m/s^2) ends 0.075 m on.
  EXPECT_NEAR(MovingClearance(pose, {0.3, 0, 0}, movers, p), 2.4 - 1.8, 1e-9);
  EXPECT_NEAR(StoppingClearance(pose, {0.3, 0, 0}, movers, p), 2.4 - 0.03 - 0.045, 1e-9);
  // Coming at the drone at 0.5 m/s, it reaches the hovering drone within the horizon.
  std::vector<MovingObstacle> coming = movers;
  coming[0].v_W = {-0.5, 0, 0};
  EXPECT_LT(StoppingClearance(pose, {0, 0, 0}, coming, p), 0.0);
  // Above the body, it never counts; no obstacle is +inf.
  std::vector<MovingObstacle> above = coming;
  above[0].z_min_m = 1.2;
  EXPECT_EQ(StoppingClearance(pose, {0, 0, 0}, above, p), std::numeric_limits<double>::infinity());
  EXPECT_EQ(MovingClearance(pose, {0.3, 0, 0}, {}, p), std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace dwa3d
