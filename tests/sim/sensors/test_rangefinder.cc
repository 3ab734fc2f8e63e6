#include <gtest/gtest.h>

#include <cmath>

#include "dwa3d/sim/sensors/rangefinder.h"
#include "test_models.h"

namespace dwa3d::sim::sensors {
namespace {

using testing::Mjcf;

Eigen::Isometry3d At(double z_m, double roll_rad = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.5, -0.3, z_m);
  X.linear() = Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return X;
}

class RangefinderTest : public ::testing::Test {
 protected:
  ModelPtr model_ = LoadModelString(Mjcf(R"(<geom name="ground" type="plane" size="0 0 1"/>)"));
  EmbreeScene scene_{*model_};
};

TEST_F(RangefinderTest, MeasuresHeightAboveGroundWithinItsLimits) {
  const Rangefinder rf(RangefinderConfig{}, 1);
  EXPECT_NEAR(*rf.Measure(scene_, At(1.5), 0.0), 1.5, 1e-3);
  EXPECT_NEAR(*rf.Measure(scene_, At(1.5, 0.5), 0.0), 1.5 / std::cos(0.5), 1e-3);  // tilted
  EXPECT_FALSE(rf.Measure(scene_, At(13.0), 0.0));                                 // beyond 12 m
  EXPECT_FALSE(rf.Measure(scene_, At(0.05), 0.0));      // inside the 0.1 m blind zone
  EXPECT_FALSE(rf.Measure(scene_, At(1.5, 3.0), 0.0));  // upside down: sky
}

TEST_F(RangefinderTest, NoiseHasTheConfiguredSigmaAndIsSeeded) {
  RangefinderConfig config;
  config.range_noise = true;
  config.range_sigma_m = 0.02;
  const Rangefinder rf(config, 9);
  const int n = 10000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double e = *rf.Measure(scene_, At(3.0), 0.01 * i) - 3.0;
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4 * 0.02 / std::sqrt(n));
  EXPECT_NEAR(sigma, 0.02, 4 * 0.02 / std::sqrt(2.0 * n));
  EXPECT_EQ(*rf.Measure(scene_, At(3.0), 4.2),
            *Rangefinder(config, 9).Measure(scene_, At(3.0), 4.2));
  EXPECT_NE(*rf.Measure(scene_, At(3.0), 4.2),
            *Rangefinder(config, 10).Measure(scene_, At(3.0), 4.2));
}

TEST_F(RangefinderTest, DropoutsAndValidation) {
  RangefinderConfig config;
  config.dropout_probability = 0.25;
  const Rangefinder rf(config, 2);
  int lost = 0;
  for (int i = 0; i < 4000; ++i) lost += !rf.Measure(scene_, At(2.0), 0.02 * i).has_value();
  EXPECT_NEAR(lost / 4000.0, 0.25, 0.03);

  Eigen::Isometry3d nan_pose = At(1.0);
  nan_pose.translation().z() = NAN;
  EXPECT_THROW(rf.Measure(scene_, nan_pose, 0.0), SensorConfigError);

  RangefinderConfig bad;
  bad.max_range_m = NAN;
  ASSERT_FALSE(bad.Validate().ok());
  EXPECT_EQ(bad.Validate().errors.front().key, "max_range_m");
  bad = RangefinderConfig{};
  bad.max_range_m = bad.min_range_m;
  EXPECT_EQ(bad.Validate().errors.front().ToString(), "max_range_m: must exceed min_range_m");
  bad = RangefinderConfig{};
  bad.direction_R = Eigen::Vector3d(0, 0, -2);
  EXPECT_EQ(bad.Validate().errors.front().key, "direction_R");
  bad.direction_R = Eigen::Vector3d(0, 0.6, -0.6);
  EXPECT_EQ(bad.Validate().errors.front().key, "direction_R");
  EXPECT_THROW(Rangefinder(bad, 0), SensorConfigError);
  bad.direction_R = Eigen::Vector3d(0, 0.6, -0.8);
  EXPECT_TRUE(bad.Validate().ok());
}

}  // namespace
}  // namespace dwa3d::sim::sensors
