// Motor model and the Appendix A numbers it must agree with.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dwa3d/sim/vehicle/hexarotor.h"

namespace dwa3d::sim::vehicle {
namespace {

constexpr double kMass_kg = 3.65;
constexpr double kG = 9.81;

TEST(Motor, ThrustLimitsMatchAppendixA) {
  const MotorParams p;
  p.Validate();
  // 6.57 N per rotor at 25 deg tilt is ~50 % throttle (linear thrust curve): half of T_max.
  const double at_25deg = kMass_kg * kG / (6.0 * std::cos(25.0 * std::numbers::pi / 180.0));
  EXPECT_NEAR(at_25deg, 6.57, 0.02);  // 6.585 N with g = 9.81
  EXPECT_NEAR(at_25deg / p.thrust_max_N, 0.5, 0.01);
  // Level hover sits in the 40-50 % band; the motors can lift twice the weight.
  const double hover = kMass_kg * kG / 6.0;
  EXPECT_GT(hover / p.thrust_max_N, 0.40);
  EXPECT_LT(hover / p.thrust_max_N, 0.50);
  EXPECT_GT(6.0 * p.thrust_max_N / (kMass_kg * kG), 2.0);
}

TEST(Motor, FirstOrderLagWithStatedTimeConstant) {
  const MotorParams p;
  EXPECT_GE(p.time_constant_s, 0.020);
  EXPECT_LE(p.time_constant_s, 0.050);
  MotorBank bank(p);
  bank.SetSteadyThrust(2.0);
  const double w0 = bank.Speeds_radps()[0];
  const double w1 = std::sqrt(8.0 / p.k_f_N_s2);
  const int steps = static_cast<int>(std::lround(p.time_constant_s / 0.001));
  for (int i = 0; i < steps; ++i) bank.Step(RotorVector::Constant(8.0), 0.001);
  // After one time constant the speed has covered 1 - 1/e of the step.
  EXPECT_NEAR((bank.Speeds_radps()[0] - w0) / (w1 - w0), 1.0 - std::exp(-1.0), 1e-9);
  for (int i = 0; i < 1000; ++i) bank.Step(RotorVector::Constant(8.0), 0.001);
  EXPECT_NEAR(bank.Thrusts_N()[0], 8.0, 1e-6);
  // T = k_f w^2 and Q = k_m w^2 from the same speed.
  EXPECT_NEAR(bank.DragTorques_Nm()[0], p.TorquePerThrust_m() * 8.0, 1e-9);
}

TEST(Motor, CommandsClampedToLimits) {
  const MotorParams p;
  MotorBank bank(p);
  RotorVector cmd;
  cmd << -5.0, 0.0, 3.0, 13.14, 40.0, 1e9;
  for (int i = 0; i < 2000; ++i) bank.Step(cmd, 0.001);
  const RotorVector t = bank.Thrusts_N();
  EXPECT_TRUE((t.array() >= p.thrust_min_N).all());
  EXPECT_TRUE((t.array() <= p.thrust_max_N + 1e-9).all());
  EXPECT_NEAR(t[5], p.thrust_max_N, 1e-9);
  EXPECT_NEAR(t[0], p.thrust_min_N, 1e-9);
}

TEST(Geometry, F550LayoutIsSixtyDegreesAlternating) {
  const RotorGeometry g = F550Geometry();
  for (int i = 0; i < kNumRotors; ++i) {
    const Rotor& r = g[static_cast<size_t>(i)];
    EXPECT_NEAR(r.p_B.head<2>().norm(), 0.275, 1e-12);
    EXPECT_NEAR(std::atan2(r.p_B.y(), r.p_B.x()) * 180.0 / std::numbers::pi,
                std::remainder(30.0 + 60.0 * i, 360.0), 1e-9);
    EXPECT_EQ(r.spin, i % 2 == 0 ? 1 : -1);
  }
}

TEST(Params, ValidateRejectsBadValues) {
  MotorParams p;
  p.time_constant_s = NAN;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  p = MotorParams{};
  p.thrust_min_N = 20.0;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  DragParams d;
  d.k_ft_B_N_per_mps.x() = -1.0;
  EXPECT_THROW(d.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace dwa3d::sim::vehicle
