#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "dwa3d/sim/run/mover.h"

namespace dwa3d::sim::run {
namespace {

constexpr double kDt = 0.001;

MoverScript Crossing() {
  MoverScript s;
  s.waypoints_W = {{0, -2, 0.5}, {0, 2, 0.5}};
  s.speed_mps = 0.3;
  return s;
}

// Advances with the drone at p (speed v) flying toward goal, until t_end.
void RunTo(Mover* m, double* t, double t_end, const Eigen::Vector3d& p, double v,
           const Eigen::Vector3d& goal) {
  while (*t < t_end - 1e-12) {
    *t += kDt;
    m->Advance(*t, p, v, goal);
  }
}

TEST(Mover, StartsAtItsTimeAndMovesAtItsSpeed) {
  MoverScript s = Crossing();
  s.start = MoverStart::kAtTime;
  s.start_time_s = 2.0;
  Mover m(s);
  double t = 0;
  RunTo(&m, &t, 1.99, {-3, 0, 1}, 0.0, {3, 0, 1});
  EXPECT_FALSE(m.started());
  EXPECT_EQ(m.position_W(), s.waypoints_W.front());
  RunTo(&m, &t, 4.0, {-3, 0, 1}, 0.0, {3, 0, 1});
  EXPECT_TRUE(m.started());
  EXPECT_NEAR(m.position_W().y(), -2.0 + 0.3 * 2.0, 2 * kDt * 0.3);
  EXPECT_DOUBLE_EQ(m.position_W().x(), 0.0);
}

TEST(Mover, WaitsForTheDroneThenStopsOnArrival) {
  MoverScript s = Crossing();
  s.start_time_s = 0.5;  // delay after the drone starts moving
  Mover m(s);
  double t = 0;
  RunTo(&m, &t, 3.0, {-3, 5, 1}, 0.05, {3, 5, 1});  // hovering: below the threshold
  EXPECT_FALSE(m.started());
  RunTo(&m, &t, 3.2, {-3, 5, 1}, 0.2, {3, 5, 1});
  EXPECT_FALSE(m.started());  // within the delay
  RunTo(&m, &t, 30.0, {-3, 5, 1}, 0.2, {3, 5, 1});
  EXPECT_TRUE(m.stopped());
  EXPECT_TRUE(m.position_W().isApprox(s.waypoints_W.back()));
  EXPECT_NEAR(m.start_time_s(), 3.0 + kDt + 0.5, 1e-9);
}

TEST(Mover, StopsWhenBlockingTheDronesPath) {
  MoverScript s = Crossing();
  s.stop = MoverStop::kWhenBlockingPath;
  s.blocking_distance_m = 0.2;
  Mover m(s);
  double t = 0;
  RunTo(&m, &t, 30.0, {-3, 0, 1}, 0.3, {3, 0, 1});
  EXPECT_TRUE(m.stopped());
  EXPECT_NEAR(m.position_W().y(), -0.2, 0.3 * kDt + 1e-9);  // stopped on entering the band
  const Eigen::Vector3d stopped_at = m.position_W();
  RunTo(&m, &t, 40.0, {-3, 0, 1}, 0.3, {3, 0, 1});
  EXPECT_EQ(m.position_W(), stopped_at);
}

TEST(Mover, FollowsEveryWaypoint) {
  MoverScript s;
  s.waypoints_W = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
  s.speed_mps = 1.0;
  s.start = MoverStart::kAtTime;
  Mover m(s);
  double t = 0;
  RunTo(&m, &t, 1.5, {5, 5, 0}, 0, {6, 6, 0});
  EXPECT_NEAR(m.position_W().x(), 1.0, 1e-9);
  EXPECT_NEAR(m.position_W().y(), 0.5 - kDt, 2 * kDt);
}

TEST(Mover, RejectsBadScripts) {
  MoverScript s = Crossing();
  s.waypoints_W.pop_back();
  EXPECT_THROW(Mover{s}, std::invalid_argument);
  s = Crossing();
  s.speed_mps = 0;
  EXPECT_THROW(Mover{s}, std::invalid_argument);
  s = Crossing();
  s.waypoints_W[1].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Mover{s}, std::invalid_argument);
}

TEST(Mover, HorizontalDistanceToSegment) {
  EXPECT_DOUBLE_EQ(HorizontalDistanceToSegment({0, 1, 9}, {-1, 0, 0}, {1, 0, 0}), 1.0);
  EXPECT_DOUBLE_EQ(HorizontalDistanceToSegment({3, 0, 0}, {-1, 0, 0}, {1, 0, 0}), 2.0);
  EXPECT_DOUBLE_EQ(HorizontalDistanceToSegment({0, 2, 0}, {0, 0, 0}, {0, 0, 5}), 2.0);
}

}  // namespace
}  // namespace dwa3d::sim::run
