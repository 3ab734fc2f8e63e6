#include <gtest/gtest.h>

#include "dwa3d/sim/run/criteria.h"

namespace dwa3d::sim::run {
namespace {

// A straight flight at 10 Hz along x from x = -2 to 2, at heights z(x).
template <class Z>
RunResult FlownRun(Z z_of_x, double y = 0.0) {
  RunResult r;
  r.outcome = Outcome::kSuccess;
  r.time_to_goal_s = 10.0;
  r.min_clearance_m = 0.5;
  for (int i = 0; i <= 100; ++i) {
    TrajectorySample s;
    s.t_s = 0.1 * i;
    const double x = -2.0 + 0.04 * i;
    s.truth.p_W = Eigen::Vector3d(x, y, z_of_x(x));
    r.trajectory.push_back(s);
  }
  return r;
}

const Eigen::AlignedBox3d kWall(Eigen::Vector3d(-0.15, -0.75, 0), Eigen::Vector3d(0.15, 0.75, 1));
const Eigen::AlignedBox3d kRing(Eigen::Vector3d(-0.05, -0.85, 0.35),
                                Eigen::Vector3d(0.05, 0.85, 2.05));

TEST(ObservedAvoidance, OverUnderBesideThroughNone) {
  const auto hop = [](double x) { return std::abs(x) < 0.6 ? 1.3 : 1.0; };
  EXPECT_EQ(ObservedAvoidance(FlownRun(hop), kWall, 0.15), Avoidance::kOver);
  // Grazing the top with the drone's bottom below it is not "over".
  EXPECT_EQ(ObservedAvoidance(FlownRun([](double) { return 1.1; }), kWall, 0.15), Avoidance::kNone);
  const Eigen::AlignedBox3d pipe(Eigen::Vector3d(-0.1, -3, 1.5), Eigen::Vector3d(0.1, 3, 1.7));
  EXPECT_EQ(ObservedAvoidance(FlownRun([](double) { return 1.0; }), pipe, 0.15), Avoidance::kUnder);
  EXPECT_EQ(ObservedAvoidance(FlownRun([](double) { return 1.0; }, 1.2), kWall, 0.15),
            Avoidance::kBeside);
  EXPECT_EQ(ObservedAvoidance(FlownRun([](double) { return 1.2; }), kRing, 0.15),
            Avoidance::kThrough);
  EXPECT_EQ(ObservedAvoidance(FlownRun([](double) { return 1.2; }, 1.4), kRing, 0.15),
            Avoidance::kBeside);
  // Never on both sides: none.
  RunResult half = FlownRun([](double) { return 1.0; }, 2.0);
  half.trajectory.resize(40);
  EXPECT_EQ(ObservedAvoidance(half, kWall, 0.15), Avoidance::kNone);
}

TEST(Judge, EachCriterionFailsOnItsOwn) {
  PassCriteria c;
  c.last_goal_W = Eigen::Vector3d(2, 0, 1);
  c.avoidance.push_back({"wall", Avoidance::kBeside, kWall});
  const RunResult beside = FlownRun([](double) { return 1.0; }, 1.2);
  c.last_goal_W = beside.trajectory.back().truth.p_W;
  Verdict v = Judge(c, beside);
  EXPECT_TRUE(v.pass) << (v.failures.empty() ? "" : v.failures.front());
  ASSERT_EQ(v.observed.size(), 1u);
  EXPECT_EQ(v.observed[0], Avoidance::kBeside);

  RunResult r = beside;
  r.contacts = 3;
  EXPECT_FALSE(Judge(c, r).pass);
  r = beside;
  r.outcome = Outcome::kStuck;
  EXPECT_FALSE(Judge(c, r).pass);
  r = beside;
  r.time_to_goal_s = 500;
  EXPECT_FALSE(Judge(c, r).pass);
  r = beside;
  r.trajectory.back().truth.p_W.x() += 1.0;
  EXPECT_FALSE(Judge(c, r).pass);
  PassCriteria tight = c;
  tight.min_clearance_m = 0.6;
  EXPECT_FALSE(Judge(tight, beside).pass);
  PassCriteria over = c;
  over.avoidance[0].expected = Avoidance::kOver;
  v = Judge(over, beside);
  EXPECT_FALSE(v.pass);
  ASSERT_EQ(v.failures.size(), 1u);
  EXPECT_NE(v.failures[0].find("wall"), std::string::npos);
  PassCriteria missing = c;
  missing.avoidance[0].box_W.reset();
  EXPECT_FALSE(Judge(missing, beside).pass);
}

// A scenario that reproduces a failure on purpose passes when the run ends so, and only then;
// the goal radius and the time limit do not apply to it.
TEST(Judge, AnExpectedFailureOutcomePassesOnlyWhenTheRunEndsSo) {
  PassCriteria c;
  c.outcome = Outcome::kStuck;
  c.last_goal_W = Eigen::Vector3d(20, 0, 1);  // far from where the flight ends
  c.time_limit_s = 1.0;
  RunResult r = FlownRun([](double) { return 1.0; });
  r.outcome = Outcome::kStuck;
  r.time_to_goal_s = 5.0;
  const Verdict v = Judge(c, r);
  EXPECT_TRUE(v.pass) << (v.failures.empty() ? "" : v.failures.front());
  r.contacts = 1;  // stuck, but after touching: still a failure
  EXPECT_FALSE(Judge(c, r).pass);
  r.contacts = 0;
  for (Outcome other : {Outcome::kSuccess, Outcome::kCollision, Outcome::kTimeout}) {
    r.outcome = other;
    const Verdict w = Judge(c, r);
    EXPECT_FALSE(w.pass);
    ASSERT_FALSE(w.failures.empty());
    EXPECT_NE(w.failures[0].find("(expected stuck)"), std::string::npos) << w.failures[0];
  }
}

}  // namespace
}  // namespace dwa3d::sim::run
