// Mixer: effectiveness matrix against a hand derivation, exact allocation when unsaturated, and
// the PX4 priorities (roll/pitch, then thrust, then yaw) with thrusts always within limits.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dwa3d/sim/vehicle/mixer.h"

namespace dwa3d::sim::vehicle {
namespace {

constexpr double kC = 0.016;  // k_m / k_f of MotorParams defaults, m

TEST(Mixer, EffectivenessMatchesHandDerivation) {
  // Rotor i at azimuth 30 + 60 (i-1) deg, arm L: x = L cos, y = L sin. Column i is
  // [1, y_i, -x_i, -spin_i c] with spins + - + - + -.
  const double l = 0.275;
  const double s = l * 0.5;                 // L sin 30
  const double k = l * std::sqrt(3.0) / 2;  // L cos 30
  EffectivenessMatrix expected;
  // clang-format off
  expected <<   1,   1,   1,   1,   1,   1,
                s,   l,   s,  -s,  -l,  -s,
               -k,   0,   k,   k,   0,  -k,
              -kC,  kC, -kC,  kC, -kC,  kC;
  // clang-format on
  const MotorParams motor;
  ASSERT_NEAR(motor.TorquePerThrust_m(), kC, 1e-12);
  const EffectivenessMatrix b = ComputeEffectiveness(F550Geometry(), motor.TorquePerThrust_m());
  EXPECT_TRUE(b.isApprox(expected, 1e-12)) << b;
  // Hub height does not enter (thrust is along z_B).
  RotorGeometry raised = F550Geometry();
  for (Rotor& r : raised) r.p_B.z() += 0.3;
  EXPECT_TRUE(ComputeEffectiveness(raised, kC).isApprox(expected, 1e-12));
}

TEST(Mixer, ReproducesUnsaturatedWrenchExactly) {
  const MotorParams motor;
  const Mixer mixer(F550Geometry(), motor);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> thrust(20.0, 50.0), torque(-1.0, 1.0), yaw(-0.2, 0.2);
  for (int n = 0; n < 1000; ++n) {
    const Wrench w(thrust(rng), torque(rng), torque(rng), yaw(rng));
    const Allocation a = mixer.Allocate(w);
    ASSERT_FALSE(a.Saturated()) << w.transpose();
    EXPECT_NEAR((a.achieved - w).norm(), 0.0, 1e-9);
    EXPECT_NEAR((mixer.effectiveness() * a.thrusts_N - w).norm(), 0.0, 1e-9);
  }
  // Hover: equal thrusts, weight / 6 each.
  const Allocation hover = mixer.Allocate(Wrench(3.65 * 9.81, 0, 0, 0));
  for (int i = 0; i < kNumRotors; ++i) EXPECT_NEAR(hover.thrusts_N[i], 3.65 * 9.81 / 6, 1e-9);
}

TEST(Mixer, YawIsGivenUpBeforeRollPitchAndThrust) {
  const MotorParams motor;
  const Mixer mixer(F550Geometry(), motor);
  // Hover thrust, moderate roll, far too much yaw: roll and thrust exact, yaw reduced.
  const Allocation a = mixer.Allocate(Wrench(35.8, 0.5, 0.0, 5.0));
  EXPECT_DOUBLE_EQ(a.roll_pitch_scale, 1.0);
  EXPECT_FALSE(a.thrust_limited);
  EXPECT_LT(a.yaw_scale, 1.0);
  EXPECT_GT(a.yaw_scale, 0.0);
  EXPECT_NEAR(a.achieved[0], 35.8, 1e-9);
  EXPECT_NEAR(a.achieved[1], 0.5, 1e-9);
  EXPECT_NEAR(a.achieved[3], 5.0 * a.yaw_scale, 1e-9);
  // Some rotor sits on a limit: yaw was reduced only as far as needed.
  EXPECT_TRUE((a.thrusts_N.array() <= motor.thrust_min_N + 1e-9).any() ||
              (a.thrusts_N.array() >= motor.thrust_max_N - 1e-9).any());
}

TEST(Mixer, CollectiveMovesToKeepRollPitch) {
  const MotorParams motor;
  const Mixer mixer(F550Geometry(), motor);
  // Near-maximum collective plus pitch: pitch delivered in full, collective reduced.
  const Allocation high = mixer.Allocate(Wrench(78.0, 0.0, 1.5, 0.0));
  EXPECT_DOUBLE_EQ(high.roll_pitch_scale, 1.0);
  EXPECT_TRUE(high.thrust_limited);
  EXPECT_LT(high.achieved[0], 78.0);
  EXPECT_NEAR(high.achieved[2], 1.5, 1e-9);
  // Near-zero collective plus roll: collective raised to make room.
  const Allocation low = mixer.Allocate(Wrench(1.0, 1.0, 0.0, 0.0));
  EXPECT_TRUE(low.thrust_limited);
  EXPECT_GT(low.achieved[0], 1.0);
  EXPECT_NEAR(low.achieved[1], 1.0, 1e-9);
}

TEST(Mixer, RollPitchScaledWhenInfeasible) {
  const MotorParams motor;
  const Mixer mixer(F550Geometry(), motor);
  // Roll torque beyond what any collective allows: direction kept, magnitude scaled.
  const Allocation a = mixer.Allocate(Wrench(40.0, 6.0, 3.0, 0.1));
  EXPECT_LT(a.roll_pitch_scale, 1.0);
  EXPECT_NEAR(a.achieved[1] / a.achieved[2], 2.0, 1e-9);
  EXPECT_NEAR(a.achieved[1], 6.0 * a.roll_pitch_scale, 1e-9);
  EXPECT_DOUBLE_EQ(a.yaw_scale, 0.0);  // no room left for yaw
}

TEST(Mixer, ThrustsNeverLeaveLimits) {
  const MotorParams motor;
  const Mixer mixer(F550Geometry(), motor);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> thrust(-50.0, 150.0), torque(-20.0, 20.0);
  for (int n = 0; n < 20000; ++n) {
    const Allocation a = mixer.Allocate(Wrench(thrust(rng), torque(rng), torque(rng), torque(rng)));
    ASSERT_TRUE((a.thrusts_N.array() >= motor.thrust_min_N).all()) << a.thrusts_N.transpose();
    ASSERT_TRUE((a.thrusts_N.array() <= motor.thrust_max_N).all()) << a.thrusts_N.transpose();
  }
}

TEST(Mixer, RejectsBadInput) {
  const MotorParams motor;
  const Mixer mixer(F550Geometry(), motor);
  EXPECT_THROW(mixer.Allocate(Wrench(NAN, 0, 0, 0)), std::invalid_argument);
  RotorGeometry flat;  // all rotors at the origin: no roll/pitch authority
  EXPECT_THROW(Mixer(flat, motor), std::invalid_argument);
}

}  // namespace
}  // namespace dwa3d::sim::vehicle
