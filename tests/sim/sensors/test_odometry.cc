// The LiDAR odometry emulator: seeded, reproducible random-walk drift whose spread grows like
// sigma * sqrt(t).
#include <gtest/gtest.h>

#include <cmath>
#include <concepts>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "dwa3d/sim/sensors/faults.h"
#include "dwa3d/sim/sensors/odometry.h"

namespace dwa3d::sim::sensors {
namespace {

LocalizationConfig Drift() {
  LocalizationConfig c;
  c.mode = LocalizationMode::kDrift;
  return c;
}

OdometryDrift DriftAt(const LocalizationConfig& c, std::uint64_t seed, double t_end_s) {
  OdometryEmulator odo(c, seed);
  for (int k = 1; k * 0.1 <= t_end_s + 1e-9; ++k) odo.AdvanceTo(k * 0.1);
  return odo.drift();
}

Eigen::Isometry3d SomePose() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(1, 2, 3);
  return X;
}

TEST(Odometry, SameSeedSameDriftOtherSeedOther) {
  const OdometryDrift a = DriftAt(Drift(), 7, 10.0);
  const OdometryDrift b = DriftAt(Drift(), 7, 10.0);
  const OdometryDrift c = DriftAt(Drift(), 8, 10.0);
  EXPECT_EQ(a.p_W, b.p_W);
  EXPECT_EQ(a.yaw_rad, b.yaw_rad);
  EXPECT_NE(a.p_W, c.p_W);
  EXPECT_NE(a.yaw_rad, c.yaw_rad);
}

TEST(Odometry, ZeroDriftIsTheTruthAndStartsAtZero) {
  LocalizationConfig c = Drift();
  OdometryEmulator fresh(c, 3);
  const Eigen::Isometry3d X = SomePose();
  EXPECT_TRUE(fresh.Estimate(X).isApprox(X, 0.0));
  c.drift_xy_m_per_sqrt_s = c.drift_z_m_per_sqrt_s = c.drift_yaw_rad_per_sqrt_s = 0.0;
  OdometryEmulator odo(c, 3);
  for (int k = 1; k <= 100; ++k) odo.AdvanceTo(k * 0.1);
  EXPECT_EQ(odo.drift().p_W, Eigen::Vector3d::Zero());
  EXPECT_EQ(odo.drift().yaw_rad, 0.0);
  EXPECT_TRUE(odo.Estimate(X).matrix() == X.matrix());
}

TEST(Odometry, EstimateAddsThePositionDriftAndYawsAboutZ) {
  OdometryEmulator odo(Drift(), 5);
  odo.AdvanceTo(50.0);
  const Eigen::Isometry3d X = SomePose();
  const Eigen::Isometry3d E = odo.Estimate(X);
  EXPECT_TRUE(E.translation().isApprox(X.translation() + odo.drift().p_W, 1e-12));
  const Eigen::Matrix3d dR = E.linear() * X.linear().transpose();
  EXPECT_NEAR(std::atan2(dR(1, 0), dR(0, 0)), odo.drift().yaw_rad, 1e-12);
  EXPECT_NEAR(dR(2, 2), 1.0, 1e-12);  // roll and pitch untouched
}

// Over 400 seeds the sample standard deviation of the z drift at t is sigma_z sqrt(t) within
// sampling tolerance (relative s.e. ~ 1/sqrt(2 n) = 3.5 %; 12 % allowed), and xy / yaw likewise.
TEST(Odometry, SpreadGrowsLikeSqrtT) {
  const LocalizationConfig c = Drift();
  const int n = 400;
  for (double t : {1.0, 4.0, 16.0}) {
    double zz = 0, xx = 0, yy = 0;
    for (int seed = 1; seed <= n; ++seed) {
      const OdometryDrift d = DriftAt(c, static_cast<std::uint64_t>(seed), t);
      zz += d.p_W.z() * d.p_W.z();
      xx += d.p_W.x() * d.p_W.x();
      yy += d.yaw_rad * d.yaw_rad;
    }
    EXPECT_NEAR(std::sqrt(zz / n), c.drift_z_m_per_sqrt_s * std::sqrt(t),
                0.12 * c.drift_z_m_per_sqrt_s * std::sqrt(t))
        << "t " << t;
    EXPECT_NEAR(std::sqrt(xx / n), c.drift_xy_m_per_sqrt_s * std::sqrt(t),
                0.12 * c.drift_xy_m_per_sqrt_s * std::sqrt(t))
        << "t " << t;
    EXPECT_NEAR(std::sqrt(yy / n), c.drift_yaw_rad_per_sqrt_s * std::sqrt(t),
                0.12 * c.drift_yaw_rad_per_sqrt_s * std::sqrt(t))
        << "t " << t;
  }
}

TEST(Odometry, TimeIsSimulatedAndMonotonic) {
  OdometryEmulator odo(Drift(), 1);
  odo.AdvanceTo(1.0);
  const OdometryDrift d = odo.drift();
  odo.AdvanceTo(1.0);  // same time: no draw
  EXPECT_EQ(odo.drift().p_W, d.p_W);
  EXPECT_THROW(odo.AdvanceTo(0.5), SensorConfigError);
  EXPECT_THROW(odo.AdvanceTo(std::numeric_limits<double>::quiet_NaN()), SensorConfigError);
}

TEST(Odometry, ConfigIsValidated) {
  EXPECT_TRUE(Drift().Validate().ok());
  LocalizationConfig c = Drift();
  c.drift_z_m_per_sqrt_s = -1;
  ASSERT_EQ(c.Validate().errors.size(), 1u);
  EXPECT_EQ(c.Validate().errors[0].key, "drift_z_m_per_sqrt_s");
  EXPECT_EQ(c.Validate().errors[0].reason, "must be in [0, 1], got -1");
  c = Drift();
  c.drift_xy_m_per_sqrt_s = std::numeric_limits<double>::infinity();
  EXPECT_EQ(c.Validate().errors.at(0).key, "drift_xy_m_per_sqrt_s");
  try {
    OdometryEmulator(c, 1);
    FAIL() << "an infinite drift was accepted";
  } catch (const SensorConfigError& e) {
    EXPECT_STREQ(e.what(), "localization.drift_xy_m_per_sqrt_s: must be a finite number");
  }
  c = Drift();
  c.fusion_weight = 1.1;
  EXPECT_EQ(c.Validate().errors.at(0).key, "fusion_weight");
}

// The sensors' generator (odometry drift, LiDAR and rangefinder noise) is std::mt19937_64's
// sequence, word for word, over many blocks of 312 and seeds at and beside the edges.
TEST(Mt19937_64, IsStdMt19937_64WordForWord) {
  static_assert(std::uniform_random_bit_generator<Mt19937_64>);
  std::mt19937_64 seeds(123);
  std::vector<std::uint64_t> tried = {0, 1, 5489, ~std::uint64_t{0}, std::uint64_t{1} << 63};
  for (int i = 0; i < 20; ++i) tried.push_back(seeds());
  for (const std::uint64_t seed : tried) {
    std::mt19937_64 reference(seed);
    Mt19937_64 fast(seed);
    for (int i = 0; i < 100000; ++i)
      ASSERT_EQ(fast(), reference()) << "seed " << seed << " draw " << i;
  }
  Mt19937_64 default_seeded;
  std::mt19937_64 reference;
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(default_seeded(), reference()) << i;
  // The draws built on it, against the same draws from std::mt19937_64.
  Mt19937_64 a(42);
  std::mt19937_64 b(42);
  for (int i = 0; i < 1000; ++i) {
    const double u1 = 1.0 - static_cast<double>(b() >> 11) * 0x1.0p-53;
    const double u2 = static_cast<double>(b() >> 11) * 0x1.0p-53;
    ASSERT_EQ(StandardNormal(a),
              std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2));
    ASSERT_EQ(Uniform01(a), static_cast<double>(b() >> 11) * 0x1.0p-53);
  }
}

}  // namespace
}  // namespace dwa3d::sim::sensors
