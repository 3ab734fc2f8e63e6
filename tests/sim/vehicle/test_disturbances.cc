// Wind model: the 1-cos gust shape, seeded reproducibility, and validation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "dwa3d/sim/vehicle/disturbances.h"

namespace dwa3d::sim::vehicle {
namespace {

TEST(Gust, OneMinusCosineShape) {
  DiscreteGust g;
  g.start_s = 1.0;
  g.rise_s = 0.5;
  g.hold_s = 2.0;
  g.amplitude_W_mps = Eigen::Vector3d(2.0, 0.0, 0.0);
  EXPECT_EQ(GustVelocity_W(g, 0.5).x(), 0.0);
  EXPECT_NEAR(GustVelocity_W(g, 1.25).x(), 1.0, 1e-12);  // half-way up: A / 2
  EXPECT_NEAR(GustVelocity_W(g, 1.5).x(), 2.0, 1e-12);
  EXPECT_NEAR(GustVelocity_W(g, 3.0).x(), 2.0, 1e-12);   // holding
  EXPECT_NEAR(GustVelocity_W(g, 3.75).x(), 1.0, 1e-12);  // half-way down
  EXPECT_EQ(GustVelocity_W(g, 4.1).x(), 0.0);
}

TEST(Wind, ConstantPlusScriptedGustsAdd) {
  WindConfig c;
  c.constant_W_mps = Eigen::Vector3d(0.5, 0.0, 0.0);
  DiscreteGust g;
  g.start_s = 0.0;
  g.rise_s = 0.1;
  g.hold_s = INFINITY;
  g.amplitude_W_mps = Eigen::Vector3d(0.0, 1.0, 0.0);
  c.gusts = {g, g};
  WindModel wind(c);
  EXPECT_TRUE(wind.Velocity_W(100.0).isApprox(Eigen::Vector3d(0.5, 2.0, 0.0)));
}

std::vector<Eigen::Vector3d> Sample(std::uint64_t seed, double period_s) {
  WindConfig c;
  c.random.enabled = true;
  c.random.seed = seed;
  WindModel wind(c);
  std::vector<Eigen::Vector3d> out;
  // Powers of two keep k * period_s exact, so both rates query identical times.
  const int every = static_cast<int>(std::lround(0.125 / period_s));
  for (int k = 0; k <= static_cast<int>(std::lround(120.0 / period_s)); ++k) {
    const Eigen::Vector3d v = wind.Velocity_W(k * period_s);
    if (k % every == 0) out.push_back(v);
  }
  return out;
}

TEST(Wind, RandomGustsReproducibleFromSeedAtAnyQueryRate) {
  const auto a = Sample(3, 0.125);
  const auto b = Sample(3, 1.0 / 1024.0);  // queried 128x more often: same wind
  const auto c = Sample(4, 0.125);
  ASSERT_EQ(a.size(), b.size());
  double max_speed = 0.0;
  bool differs = false;
  int gusty = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i], b[i]) << "sample " << i;
    differs = differs || a[i] != c[i];
    max_speed = std::max(max_speed, a[i].norm());
    gusty += a[i].norm() > 0.0;
    EXPECT_EQ(a[i].z(), 0.0);
  }
  EXPECT_TRUE(differs);
  EXPECT_LE(max_speed, 3.0 + 1e-12);  // speeds in [1, 3] m/s
  EXPECT_GE(max_speed, 1.0);
  EXPECT_GT(gusty, 50);  // two minutes of gusts with ~6 s gaps
}

// "key: reason" of Validate()'s first error ("" when none).
std::string FirstError(const WindConfig& c) {
  const ValidationReport r = c.Validate();
  return r.ok() ? "" : r.errors.front().ToString();
}

TEST(Wind, ValidateAndTimeOrder) {
  WindConfig c;
  c.constant_W_mps.x() = NAN;
  EXPECT_EQ(FirstError(c), "constant_W_mps: must be a finite number (component 0)");
  c.constant_W_mps = Eigen::Vector3d(40, 40, 0);  // 56.6 m/s
  EXPECT_EQ(FirstError(c), "constant_W_mps: must be at most 50 m/s (the wind limit)");
  c = WindConfig{};
  c.random.speed_min_mps = 4.0;  // above the maximum
  EXPECT_EQ(FirstError(c), "random.speed_max_mps: must be >= speed_min_mps");
  EXPECT_THROW(WindModel{c}, std::invalid_argument);
  c = WindConfig{};
  DiscreteGust g;
  g.rise_s = 0.0;
  c.gusts.push_back(g);
  EXPECT_EQ(FirstError(c), "gusts.0.rise_s: must be > 0, got 0");
  c.gusts[0].rise_s = 1.0;
  c.gusts[0].hold_s = std::numeric_limits<double>::infinity();  // a gust that never ends
  EXPECT_EQ(FirstError(c), "");
  c.gusts[0].hold_s = NAN;
  EXPECT_EQ(FirstError(c), "gusts.0.hold_s: must be a number or +inf");
  c.gusts[0].hold_s = 1.0;
  c.gusts[0].amplitude_W_mps = Eigen::Vector3d(0, 0, 51);
  EXPECT_EQ(FirstError(c), "gusts.0.amplitude_W_mps: must be at most 50 m/s (the wind limit)");
  c = WindConfig{};
  c.region.enabled = true;  // min_W = max_W = 0
  EXPECT_EQ(FirstError(c), "region.max_W: must be above min_W in every component");
  WindModel ok{WindConfig{}};
  ok.Velocity_W(2.0);
  EXPECT_THROW(ok.Velocity_W(1.0), std::invalid_argument);
}

}  // namespace
}  // namespace dwa3d::sim::vehicle
