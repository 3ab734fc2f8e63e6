// The paper's height fusion against hand-computed sequences:
//   z_k = z_{k-1} + w (z_odo_k - z_odo_{k-1}) + (1 - w)(h_k - h_{k-1}).
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "dwa3d/localization/height_fusion.h"
#include "dwa3d/test/constants.h"

namespace dwa3d {
namespace {

using dwa3d::testing::kInf;

HeightFusion Make(double w, double max_step_m = kInf) {
  HeightFusionParams p;
  p.odometry_weight = w;
  p.max_step_m = max_step_m;
  return HeightFusion(p);
}

// Odometry z drifts up by 0.1 per step while the drone climbs 0.2 per step (h: 1.0, 1.2, 1.4).
struct Sequence {
  double z_odo[3] = {1.0, 1.3, 1.6};
  double h[3] = {1.0, 1.2, 1.4};
};

TEST(HeightFusion, WeightZeroFollowsTheRangefinderIncrements) {
  HeightFusion f = Make(0.0);
  const Sequence s;
  EXPECT_DOUBLE_EQ(f.Update(s.z_odo[0], s.h[0]), 1.0);
  EXPECT_EQ(f.last_step(), HeightFusionStep::kInitialised);
  EXPECT_DOUBLE_EQ(f.Update(s.z_odo[1], s.h[1]), 1.2);
  EXPECT_EQ(f.last_step(), HeightFusionStep::kFused);
  EXPECT_DOUBLE_EQ(f.Update(s.z_odo[2], s.h[2]), 1.4);
}

TEST(HeightFusion, WeightOneFollowsTheOdometry) {
  HeightFusion f = Make(1.0);
  const Sequence s;
  f.Update(s.z_odo[0], s.h[0]);
  EXPECT_DOUBLE_EQ(f.Update(s.z_odo[1], s.h[1]), 1.3);
  EXPECT_DOUBLE_EQ(f.Update(s.z_odo[2], s.h[2]), 1.6);
}

TEST(HeightFusion, WeightPointThreeMixesTheIncrements) {
  HeightFusion f = Make(0.3);
  const Sequence s;
  f.Update(s.z_odo[0], s.h[0]);
  // 1.0 + 0.3 * 0.3 + 0.7 * 0.2 = 1.23; then 1.23 + 0.23 = 1.46.
  EXPECT_NEAR(f.Update(s.z_odo[1], s.h[1]), 1.23, 1e-12);
  EXPECT_NEAR(f.Update(s.z_odo[2], s.h[2]), 1.46, 1e-12);
  EXPECT_NEAR(f.z_m(), 1.46, 1e-12);
}

TEST(HeightFusion, MissingReadingUsesOdometryAndReanchors) {
  HeightFusion f = Make(0.3);
  f.Update(1.0, 1.0);
  EXPECT_NEAR(f.Update(1.3, 1.2), 1.23, 1e-12);
  // No reading: odometry increment only (+0.3).
  EXPECT_NEAR(f.Update(1.6, std::nullopt), 1.53, 1e-12);
  EXPECT_EQ(f.last_step(), HeightFusionStep::kNoReading);
  // First reading after the gap: re-anchors (odometry only, +0.1); h is never differenced across
  // the gap (1.2 -> 5.0 would otherwise add 0.7 * 3.8).
  EXPECT_NEAR(f.Update(1.7, 5.0), 1.63, 1e-12);
  EXPECT_EQ(f.last_step(), HeightFusionStep::kReanchored);
  // Then fused again: 1.63 + 0.3 * 0.1 + 0.7 * 0.2 = 1.80.
  EXPECT_NEAR(f.Update(1.8, 5.2), 1.80, 1e-12);
  EXPECT_EQ(f.last_step(), HeightFusionStep::kFused);
  // A non-finite height is no reading.
  EXPECT_NEAR(f.Update(1.9, std::numeric_limits<double>::quiet_NaN()), 1.90, 1e-12);
  EXPECT_EQ(f.last_step(), HeightFusionStep::kNoReading);
}

TEST(HeightFusion, FloorStepWithThePlainFormulaLeavesAnError) {
  // Hovering at z = 1 over a floor that rises 0.5 m (a step): h drops 1.0 -> 0.5.
  HeightFusion f = Make(0.3);
  f.Update(1.0, 1.0);
  f.Update(1.0, 1.0);
  EXPECT_NEAR(f.Update(1.0, 0.5), 1.0 - 0.7 * 0.5, 1e-12);  // -(1 - w) * step, kept
  EXPECT_NEAR(f.Update(1.0, 0.5), 0.65, 1e-12);
}

TEST(HeightFusion, FloorStepIsRejectedAboveMaxStep) {
  HeightFusion f = Make(0.3, 0.1);
  f.Update(1.0, 1.0);
  EXPECT_NEAR(f.Update(1.02, 1.0), 1.0 + 0.3 * 0.02, 1e-12);
  EXPECT_NEAR(f.Update(1.02, 0.5), 1.006, 1e-12);  // step: odometry only (+0)
  EXPECT_EQ(f.last_step(), HeightFusionStep::kFloorStep);
  // Re-anchored on the new floor: climbing 0.1 now reads as 0.1.
  EXPECT_NEAR(f.Update(1.12, 0.6), 1.106, 1e-12);
  EXPECT_EQ(f.last_step(), HeightFusionStep::kFused);
  // A small step (0.05 < max_step_m) still biases by -(1 - w) * 0.05.
  EXPECT_NEAR(f.Update(1.12, 0.55), 1.106 - 0.035, 1e-12);
}

TEST(HeightFusion, ParamsAreValidated) {
  HeightFusionParams p;
  EXPECT_TRUE(p.Validate().ok());
  p.odometry_weight = 1.5;
  ASSERT_EQ(p.Validate().errors.size(), 1u);
  EXPECT_EQ(p.Validate().errors[0].key, "odometry_weight");
  EXPECT_THROW(HeightFusion{p}, std::invalid_argument);
  p = {};
  p.max_step_m = 0.0;
  ASSERT_EQ(p.Validate().errors.size(), 1u);
  EXPECT_EQ(p.Validate().errors[0].key, "max_step_m");
  p.max_step_m = kInf;
  EXPECT_TRUE(p.Validate().ok());
  HeightFusion f;
  EXPECT_THROW(f.Update(std::numeric_limits<double>::quiet_NaN(), 1.0), std::invalid_argument);
}

TEST(HeightFusion, ResetStartsAgain) {
  HeightFusion f = Make(0.3);
  f.Update(1.0, 1.0);
  f.Update(2.0, 1.0);
  f.Reset();
  EXPECT_EQ(f.last_step(), HeightFusionStep::kNone);
  EXPECT_DOUBLE_EQ(f.Update(7.0, 1.0), 7.0);
}

}  // namespace
}  // namespace dwa3d
