#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "dwa3d/sim/sensors/lidar.h"
#include "dwa3d/sim/sensors/lidar_json.h"
#include "test_models.h"

namespace dwa3d::sim::sensors {
namespace {

using testing::ExpectNoMujocoWarnings;
using testing::Mjcf;
using testing::RoomWalls;
constexpr double kRangeTol_m = 1e-3;
constexpr double kPi = std::numbers::pi;

// Range from o along unit d to the inside of the room x in [-5, 5], y in [-4, 4], z in [0, 3].
double RoomRange(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const Eigen::Vector3d lo(-5, -4, 0), hi(5, 4, 3);
  double t = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 1e-12) t = std::min(t, (hi[a] - o[a]) / d[a]);
    if (d[a] < -1e-12) t = std::min(t, (lo[a] - o[a]) / d[a]);
  }
  return t;
}

SensorMotion PoseAt(const Eigen::Vector3d& p_W, double yaw_rad = 0.0) {
  SensorMotion m;
  m.X_WS.translation() = p_W;
  m.X_WS.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return m;
}

class RoomTest : public ::testing::Test {
 protected:
  ModelPtr model_ = LoadModelString(Mjcf(RoomWalls()));
  EmbreeScene scene_{*model_};
  const SensorMotion motion_ = PoseAt({1.0, 0.5, 1.2}, 0.3);
  void TearDown() override { ExpectNoMujocoWarnings(); }
};

TEST_F(RoomTest, EveryRayHitsAndRangesMatchTheRoomWithinAMillimetre) {
  const LidarEmulator lidar(Os0Config{}, 1);
  const auto frame = lidar.Scan(scene_, motion_, 0.0);
  ASSERT_TRUE(frame);
  ASSERT_EQ(frame->points.size(), 32u * 1024u);  // closed room: one return per ray
  ASSERT_EQ(frame->range_image_m.size(), 32u * 1024u);
  for (const LidarPoint& p : frame->points) {
    const Eigen::Vector3d d_W = motion_.X_WS.linear() * lidar.BeamDirection_S(p.ring, p.column);
    ASSERT_NEAR(p.range_m, RoomRange(motion_.X_WS.translation(), d_W), kRangeTol_m);
    ASSERT_NEAR(p.p_S.cast<double>().norm(), p.range_m, 1e-5);
    ASSERT_EQ(frame->RangeAt(p.ring, p.column), p.range_m);
  }
  EXPECT_EQ(frame->X_WS.matrix(), motion_.X_WS.matrix());
}

TEST_F(RoomTest, NonFinitePoseOrStampIsRejected) {
  const LidarEmulator lidar(Os0Config{}, 1);
  SensorMotion bad = motion_;
  bad.X_WS.translation().x() = NAN;
  EXPECT_THROW(lidar.Scan(scene_, bad, 0.0), SensorConfigError);
  bad = motion_;
  bad.w_W.z() = INFINITY;
  EXPECT_THROW(lidar.Scan(scene_, bad, 0.0), SensorConfigError);
  EXPECT_THROW(lidar.Scan(scene_, motion_, NAN), SensorConfigError);
}

TEST_F(RoomTest, PointCountFollowsTheColumnCount) {
  for (int columns : {512, 1024, 2048}) {
    Os0Config config;
    config.columns = columns;
    const auto frame = LidarEmulator(config, 1).Scan(scene_, motion_, 0.0);
    ASSERT_TRUE(frame);
    EXPECT_EQ(frame->points.size(), 32u * static_cast<size_t>(columns));
    EXPECT_EQ(frame->columns, columns);
    EXPECT_EQ(frame->rings, 32);
  }
}

TEST_F(RoomTest, RingElevationsAndColumnAzimuthsFollowOusterConventions) {
  const LidarEmulator lidar(Os0Config{}, 1);
  const auto frame = lidar.Scan(scene_, PoseAt({1.0, 0.5, 1.2}), 0.0);
  ASSERT_TRUE(frame);
  for (const LidarPoint& p : frame->points) {
    const Eigen::Vector3d q = p.p_S.cast<double>();
    const double elevation_deg = std::asin(q.z() / q.norm()) * 180.0 / kPi;
    ASSERT_NEAR(elevation_deg, 45.0 - 90.0 * p.ring / 31.0, 1e-3) << "ring " << p.ring;
    // Column 0 looks back (-x, Ouster's connector side); the azimuth decreases (clockwise seen
    // from above) with the column.
    const double expected = kPi + 2 * kPi * (1.0 - p.column / 1024.0);
    const double diff = std::remainder(std::atan2(q.y(), q.x()) - expected, 2 * kPi);
    ASSERT_NEAR(diff, 0.0, 1e-5) << "column " << p.column;
  }
  EXPECT_NEAR(lidar.BeamDirection_S(0, 0).z(), std::sin(45.0 * kPi / 180), 1e-12);    // ring 0 top
  EXPECT_NEAR(lidar.BeamDirection_S(0, 0).x(), -std::cos(45.0 * kPi / 180), 1e-12);   // back
  EXPECT_NEAR(lidar.BeamDirection_S(0, 256).y(), std::cos(45.0 * kPi / 180), 1e-12);  // left
  EXPECT_NEAR(lidar.BeamDirection_S(0, 512).x(), std::cos(45.0 * kPi / 180), 1e-12);  // front
}

TEST_F(RoomTest, ColumnTimestampsSpanTheSweep) {
  for (double rate : {10.0, 20.0}) {
    Os0Config config;
    config.rate_hz = rate;
    const auto frame = LidarEmulator(config, 1).Scan(scene_, motion_, 2.0);
    ASSERT_TRUE(frame);
    EXPECT_EQ(frame->stamp_s, 2.0);
    for (const LidarPoint& p : frame->points) {
      ASSERT_NEAR(p.t_offset_s, p.column * (1.0 / rate) / 1024.0, 1e-7);
    }
    EXPECT_NEAR(frame->points.back().t_offset_s, (1.0 / rate) * 1023.0 / 1024.0, 1e-7);
  }
}

// The key of Validate()'s first error ("" when none).
std::string FirstErrorKey(const Os0Config& c) {
  const ValidationReport r = c.Validate();
  return r.ok() ? "" : r.errors.front().key;
}

TEST(Os0Config, RejectsModesTheSensorDoesNotHave) {
  Os0Config c;
  c.columns = 2048;
  c.rate_hz = 20;
  EXPECT_EQ(FirstErrorKey(c), "columns+rate_hz");
  EXPECT_THROW(LidarEmulator(c, 1), SensorConfigError);
  c.rate_hz = 10;
  EXPECT_EQ(FirstErrorKey(c), "");
  c.columns = 1000;
  EXPECT_EQ(FirstErrorKey(c), "columns");
  EXPECT_EQ(c.Validate().errors.front().reason, "must be 512, 1024 or 2048, got 1000");
  c = Os0Config{};
  c.rate_hz = 15;
  EXPECT_EQ(FirstErrorKey(c), "rate_hz");
  c = Os0Config{};
  c.min_range_m = NAN;
  EXPECT_EQ(FirstErrorKey(c), "min_range_m");
  c = Os0Config{};
  c.max_range_m = 0.2;
  EXPECT_EQ(FirstErrorKey(c), "max_range_m");
  c = Os0Config{};
  c.beams = BeamIntrinsics::Uniform(16);
  EXPECT_EQ(FirstErrorKey(c), "beams");
  c = Os0Config{};
  c.faults.dropout_probability = 1.5;
  EXPECT_EQ(FirstErrorKey(c), "faults.dropout_probability");
  c = Os0Config{};
  c.faults.dust.push_back({Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 1), 0.5});
  EXPECT_EQ(FirstErrorKey(c), "faults.dust.0.max_W");
  c = Os0Config{};
  c.faults.outages.push_back({2.0, 1.0});
  EXPECT_EQ(FirstErrorKey(c), "faults.outages.0.end_s");
  c = Os0Config{};
  c.faults.reduced_rates.push_back({0.0, 1.0, 0});
  EXPECT_EQ(FirstErrorKey(c), "faults.reduced_rates.0.keep_every_n");
  // Datasheet defaults.
  const Os0Config d;
  EXPECT_EQ(d.columns, 1024);
  EXPECT_EQ(d.rate_hz, 10.0);
  EXPECT_EQ(d.min_range_m, 0.3);
  EXPECT_EQ(d.max_range_m, 50.0);
  EXPECT_FALSE(d.motion_distortion);
  EXPECT_FALSE(d.faults.range_noise);
  EXPECT_EQ(d.faults.range_sigma_m, 0.015);
}

TEST(Lidar, NearBlindZoneBlocksAndMaxRangeCuts) {
  // Sensor inside a hollow-looking sphere of radius 0.2 m (rays exit its surface at 0.2 m).
  const ModelPtr inside = LoadModelString(
      Mjcf(RoomWalls() + R"(<geom name="bubble" type="sphere" pos="0 0 1" size="0.2"/>)"));
  const EmbreeScene blind(*inside);
  const auto frame = LidarEmulator(Os0Config{}, 1).Scan(blind, PoseAt({0, 0, 1}), 0.0);
  ASSERT_TRUE(frame);
  EXPECT_TRUE(frame->points.empty());  // 0.2 m < 0.3 m: no return, and the walls stay hidden

  // 60 m hall: the far walls are beyond 50 m.
  const ModelPtr hall = LoadModelString(Mjcf(
      R"(<geom name="far" type="box" pos="60 0 0" size="0.1 100 100"/>
         <geom name="near" type="box" pos="-10 0 0" size="0.1 100 100"/>)"));
  const EmbreeScene scene(*hall);
  Os0Config config;
  auto f50 = LidarEmulator(config, 1).Scan(scene, PoseAt({0, 0, 0}), 0.0);
  ASSERT_TRUE(f50);
  for (const LidarPoint& p : f50->points) ASSERT_LE(p.range_m, 50.0);
  // Ring 15 is 1.45 deg above horizontal; column 512 looks along +x (59.9 m), 0 along -x.
  EXPECT_EQ(f50->RangeAt(15, 512), 0.f);
  EXPECT_NEAR(f50->RangeAt(15, 0), 9.9 / std::cos(45.0 / 31 * kPi / 180), kRangeTol_m);
  config.max_range_m = 100;
  auto f100 = LidarEmulator(config, 1).Scan(scene, PoseAt({0, 0, 0}), 0.0);
  EXPECT_NEAR(f100->RangeAt(15, 512), 59.9 / std::cos(45.0 / 31 * kPi / 180), kRangeTol_m);
}

TEST(Lidar, BodyMovedBetweenScansIsSeenAtItsNewPlace) {
  const ModelPtr model = LoadModelString(Mjcf(RoomWalls() + R"(
      <body name="cart" pos="2 0 1.2"><freejoint/>
        <geom name="cart_box" type="box" size="0.2 0.2 0.2" mass="1"/></body>)"));
  const DataPtr data = MakeData(*model);
  EmbreeScene scene(*model);
  const LidarEmulator lidar(Os0Config{}, 1);
  const SensorMotion at = PoseAt({0, 0, 1.2});
  // Ring 15 and 16 straddle the horizontal; column 512 looks along +x, column 768 along -y.
  EXPECT_NEAR(lidar.Scan(scene, at, 0.0)->RangeAt(16, 512), 1.8 / std::cos(45.0 / 31 * kPi / 180),
              kRangeTol_m);
  data->qpos[0] = 0.0;
  data->qpos[1] = -3.0;
  mj_forward(model.get(), data.get());
  scene.Update(*data);
  const auto moved = lidar.Scan(scene, at, 0.1);
  EXPECT_NEAR(moved->RangeAt(16, 512), 5.0 / std::cos(45.0 / 31 * kPi / 180), kRangeTol_m);  // wall
  EXPECT_NEAR(moved->RangeAt(16, 768), 2.8 / std::cos(45.0 / 31 * kPi / 180), kRangeTol_m);
  ExpectNoMujocoWarnings();
}

TEST(Lidar, TheDroneNeverAppearsInItsOwnScan) {
  const ModelPtr model = LoadModelString(Mjcf(RoomWalls() + R"(
      <body name="hexarotor" pos="0 0 1.2"><freejoint/>
        <geom name="plate" type="cylinder" size="0.15 0.02" mass="1"/>
        <body name="arm" pos="0 0 0.02"><geom type="capsule" fromto="-0.3 0 0 0.3 0 0" size="0.02"
              mass="0.1"/>
          <body name="rotor"><geom type="cylinder" pos="0.3 0 0.1" size="0.12 0.005" mass="0.01"/>
          </body></body>
        <geom name="legs" type="box" pos="0 0 -0.2" size="0.2 0.2 0.01" mass="0.1"/>
        <site name="lidar_os0" pos="0 0 0.12"/>
      </body>)"));
  const DataPtr data = MakeData(*model);
  mj_forward(model.get(), data.get());
  const SensorMotion at = SiteMotion(*model, *data, "lidar_os0");
  Os0Config config;
  config.min_range_m = 0.0;  // no blind zone, so any self-hit would show
  const LidarEmulator lidar(config, 1);
  const auto frame = lidar.Scan(EmbreeScene(*model), at, 0.0);
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->points.size(), 32u * 1024u);
  for (const LidarPoint& p : frame->points) {
    const Eigen::Vector3d d_W = at.X_WS.linear() * lidar.BeamDirection_S(p.ring, p.column);
    ASSERT_NEAR(p.range_m, RoomRange(at.X_WS.translation(), d_W), kRangeTol_m);
  }
  // Control: with nothing excluded the frame's own geoms come back.
  const auto self = lidar.Scan(EmbreeScene(*model, SceneConfig{""}), at, 0.0);
  size_t near = 0;
  for (const LidarPoint& p : self->points) near += p.range_m < 0.5;
  EXPECT_GT(near, 100u);
}

TEST_F(RoomTest, MotionDistortionCastsEachColumnFromItsOwnPose) {
  SensorMotion spinning = PoseAt({1.0, 0.5, 1.2});
  spinning.w_W = Eigen::Vector3d(0, 0, 3.0);  // rad/s: 0.3 rad over one sweep
  spinning.v_W = Eigen::Vector3d(2.0, 0, 0);
  Os0Config config;
  config.motion_distortion = true;
  const LidarEmulator distorted(config, 1);
  const auto frame = distorted.Scan(scene_, spinning, 0.0);
  ASSERT_TRUE(frame);
  const LidarEmulator plain(Os0Config{}, 1);
  for (int c : {0, 300, 700, 1023}) {
    const double t = c * 0.1 / 1024;
    SensorMotion frozen;
    frozen.X_WS = spinning.At(t);
    const auto reference = plain.Scan(scene_, frozen, 0.0);
    for (int r = 0; r < 32; ++r) {
      ASSERT_NEAR(frame->RangeAt(r, c), reference->RangeAt(r, c), 1e-4) << r << "," << c;
    }
  }
  EXPECT_NEAR(spinning.At(0.1).translation().x(), 1.2, 1e-12);
  // Off, the same motion gives the scan from the stamp pose: late columns then differ.
  const auto undistorted = plain.Scan(scene_, spinning, 0.0);
  int differing = 0;
  for (int r = 0; r < 32; ++r) {
    differing += std::abs(undistorted->RangeAt(r, 1000) - frame->RangeAt(r, 1000)) > 0.01;
  }
  // Rings on the walls differ; floor and ceiling ranges do not change under yaw and horizontal
  // motion.
  EXPECT_GE(differing, 8);
}

// Residuals of a noisy frame against the noise-free one.
std::vector<double> Residuals(const LidarFrame& noisy, const LidarFrame& clean) {
  std::vector<double> out;
  for (size_t i = 0; i < clean.range_image_m.size(); ++i) {
    if (clean.range_image_m[i] > 0 && noisy.range_image_m[i] > 0) {
      out.push_back(static_cast<double>(noisy.range_image_m[i]) - clean.range_image_m[i]);
    }
  }
  return out;
}

TEST_F(RoomTest, RangeNoiseHasTheConfiguredMeanAndSigma) {
  Os0Config config;
  config.faults.range_noise = true;
  const auto noisy = LidarEmulator(config, 42).Scan(scene_, motion_, 0.5);
  const auto clean = LidarEmulator(Os0Config{}, 42).Scan(scene_, motion_, 0.5);
  const std::vector<double> e = Residuals(*noisy, *clean);
  ASSERT_GE(e.size(), 10000u);
  double mean = 0, var = 0;
  for (double x : e) mean += x;
  mean /= static_cast<double>(e.size());
  for (double x : e) var += (x - mean) * (x - mean);
  const double sigma = std::sqrt(var / static_cast<double>(e.size() - 1));
  const double n = static_cast<double>(e.size());
  EXPECT_NEAR(mean, 0.0, 4 * 0.015 / std::sqrt(n));
  EXPECT_NEAR(sigma, 0.015, 4 * 0.015 / std::sqrt(2 * n));  // 4 standard errors
}

bool SameFrame(const LidarFrame& a, const LidarFrame& b) {
  if (a.points.size() != b.points.size()) return false;
  for (size_t i = 0; i < a.points.size(); ++i) {
    if (a.points[i].p_S != b.points[i].p_S || a.points[i].range_m != b.points[i].range_m ||
        a.points[i].ring != b.points[i].ring || a.points[i].column != b.points[i].column) {
      return false;
    }
  }
  return a.range_image_m == b.range_image_m;
}

TEST_F(RoomTest, SameSeedGivesIdenticalOutputAndOtherSeedsDiffer) {
  Os0Config config;
  config.faults.range_noise = true;
  config.faults.dropout_probability = 0.05;
  config.faults.dust.push_back({{1.5, -1, 0}, {3, 1, 3}, 0.5});
  const auto a = LidarEmulator(config, 7).Scan(scene_, motion_, 1.0);
  const auto b = LidarEmulator(config, 7).Scan(scene_, motion_, 1.0);
  const auto other_seed = LidarEmulator(config, 8).Scan(scene_, motion_, 1.0);
  const auto other_stamp = LidarEmulator(config, 7).Scan(scene_, motion_, 1.1);
  EXPECT_TRUE(SameFrame(*a, *b));
  EXPECT_FALSE(SameFrame(*a, *other_seed));
  EXPECT_FALSE(SameFrame(*a, *other_stamp));
  // Streams are separate: switching dropouts off leaves the noise on surviving rays unchanged.
  Os0Config no_drop = config;
  no_drop.faults.dropout_probability = 0;
  const auto c = LidarEmulator(no_drop, 7).Scan(scene_, motion_, 1.0);
  for (size_t i = 0; i < a->range_image_m.size(); ++i) {
    if (a->range_image_m[i] > 0) {
      ASSERT_EQ(a->range_image_m[i], c->range_image_m[i]);
    }
  }
}

TEST_F(RoomTest, RandomDropoutsRemoveTheConfiguredFraction) {
  Os0Config config;
  config.faults.dropout_probability = 0.1;
  const auto frame = LidarEmulator(config, 3).Scan(scene_, motion_, 0.0);
  const double kept = static_cast<double>(frame->points.size()) / (32 * 1024);
  EXPECT_NEAR(kept, 0.9, 0.01);  // ~6 standard errors
}

TEST_F(RoomTest, GrazingReturnsAreDropped) {
  Os0Config config;
  config.faults.grazing_angle_rad = 70.0 * kPi / 180;
  config.faults.grazing_dropout_probability = 1.0;
  const LidarEmulator lidar(config, 3);
  const auto frame = lidar.Scan(scene_, motion_, 0.0);
  size_t grazing_expected = 0;
  for (int c = 0; c < 1024; ++c) {
    for (int r = 0; r < 32; ++r) {
      const Eigen::Vector3d o = motion_.X_WS.translation();
      const Eigen::Vector3d d = motion_.X_WS.linear() * lidar.BeamDirection_S(r, c);
      const Eigen::Vector3d p = o + RoomRange(o, d) * d;
      // Normal of the face hit: the axis on which p sits at the boundary.
      const Eigen::Vector3d lo(-5, -4, 0), hi(5, 4, 3);
      int axis = 0;
      for (int a = 0; a < 3; ++a) {
        if (std::abs(p[a] - lo[a]) < 1e-6 || std::abs(p[a] - hi[a]) < 1e-6) axis = a;
      }
      const bool grazing = std::abs(d[axis]) < std::cos(config.faults.grazing_angle_rad);
      grazing_expected += grazing;
      // Margin: rays within 0.01 deg of the threshold or of a room edge may go either way.
      if (std::abs(std::abs(d[axis]) - std::cos(config.faults.grazing_angle_rad)) > 2e-4) {
        EXPECT_EQ(frame->RangeAt(r, c) == 0.f, grazing) << r << "," << c;
      }
    }
  }
  EXPECT_GT(grazing_expected, 1000u);
  EXPECT_NEAR(static_cast<double>(frame->points.size()), 32.0 * 1024 - grazing_expected, 50);
}

TEST_F(RoomTest, DustGivesSpuriousShortReturnsInsideItsVolume) {
  Os0Config config;
  const DustVolume dust{{2.0, -3.5, 0.0}, {3.0, 3.5, 3.0}, 1.0};  // a 1 m thick curtain
  config.faults.dust.push_back(dust);
  const SensorMotion at = PoseAt({0, 0, 1.5});
  const LidarEmulator lidar(config, 11);
  const auto frame = lidar.Scan(scene_, at, 0.0);
  const auto clean = LidarEmulator(Os0Config{}, 11).Scan(scene_, at, 0.0);
  int crossing = 0, returned = 0;
  for (int c = 0; c < 1024; ++c) {
    for (int r = 0; r < 32; ++r) {
      const Eigen::Vector3d d = lidar.BeamDirection_S(r, c);
      const float range = frame->RangeAt(r, c), clean_range = clean->RangeAt(r, c);
      const Eigen::Vector3d p = at.X_WS.translation() + double{range} * d;
      if (range < clean_range) {
        ASSERT_GE(p.x(), 2.0 - 1e-6);  // short returns come from inside the curtain only
        ASSERT_LE(p.x(), 3.0 + 1e-6);
      } else {
        ASSERT_EQ(range, clean_range);
      }
      // Rays that cross the whole curtain (walls are behind it): expect 1 - exp(-path) returns.
      if (d.x() > 0.9 && std::abs(d.y()) < 0.3) {
        ++crossing;
        returned += range < clean_range;
      }
    }
  }
  ASSERT_GT(crossing, 300);
  // Path through the curtain is 1 / d.x in [1, 1.11]: returns fraction ~ 1 - exp(-1.05).
  EXPECT_NEAR(static_cast<double>(returned) / crossing, 1 - std::exp(-1.05), 0.07);
}

TEST_F(RoomTest, OutagesBlankColumnsAndReducedRateSkipsFrames) {
  Os0Config config;
  config.faults.outages.push_back({1.04, 2.0});  // from column 409.6 of the frame at 1.0 s
  const LidarEmulator lidar(config, 1);
  const auto partial = lidar.Scan(scene_, motion_, 1.0);
  ASSERT_TRUE(partial);
  EXPECT_EQ(partial->points.size(), 32u * 410u);
  for (const LidarPoint& p : partial->points) EXPECT_LT(p.column, 410);
  EXPECT_FALSE(lidar.Scan(scene_, motion_, 1.5));  // whole sweep out
  EXPECT_TRUE(lidar.Scan(scene_, motion_, 2.0));   // back

  Os0Config slow;
  slow.faults.reduced_rates.push_back({0.0, 1.0, 2});
  const LidarEmulator halved(slow, 1);
  EXPECT_TRUE(halved.Scan(scene_, motion_, 0.2));
  EXPECT_FALSE(halved.Scan(scene_, motion_, 0.3));
  EXPECT_TRUE(halved.Scan(scene_, motion_, 1.3));  // after the interval: full rate
}

const std::filesystem::path kData = std::filesystem::path(DWA3D_SOURCE_DIR) / "tests/data/sensors";

TEST(BeamIntrinsics, LoadsOusterMetadataAndUsesBeamOrigins) {
  const BeamIntrinsics b = LoadOusterBeamIntrinsics(kData / "os0-32_metadata.json");
  ASSERT_EQ(b.altitude_deg.size(), 32u);
  EXPECT_DOUBLE_EQ(b.altitude_deg[0], 45.0);
  EXPECT_DOUBLE_EQ(b.azimuth_deg[1], 1.41);
  EXPECT_DOUBLE_EQ(b.origin_to_beam_origin_m, 0.02767);

  Os0Config config;
  config.beams = b;
  const LidarEmulator lidar(config, 1);
  const ModelPtr model = LoadModelString(Mjcf(RoomWalls()));
  const EmbreeScene scene(*model);
  const SensorMotion at = PoseAt({1.0, 0.5, 1.2});
  const auto frame = lidar.Scan(scene, at, 0.0);
  ASSERT_EQ(frame->points.size(), 32u * 1024u);
  for (const LidarPoint& p : frame->points) {
    // Ouster's range-to-xyz in L: p = n (cos th, sin th, 0) + (r - n) dir; S negates x and y.
    const double th = 2 * kPi * (1.0 - p.column / 1024.0);
    const double az = th - b.azimuth_deg[p.ring] * kPi / 180,
                 phi = b.altitude_deg[p.ring] * kPi / 180;
    const double n = b.origin_to_beam_origin_m, r = p.range_m;
    const Eigen::Vector3d expected(-((r - n) * std::cos(az) * std::cos(phi) + n * std::cos(th)),
                                   -((r - n) * std::sin(az) * std::cos(phi) + n * std::sin(th)),
                                   (r - n) * std::sin(phi));
    ASSERT_LT((p.p_S.cast<double>() - expected).norm(), 1e-5);
    // ... and that point lies on the room's boundary.
    const Eigen::Vector3d q = at.X_WS * p.p_S.cast<double>();
    const double gap = std::min({5 - std::abs(q.x()), 4 - std::abs(q.y()), q.z(), 3 - q.z()});
    ASSERT_NEAR(gap, 0.0, kRangeTol_m) << q.transpose();
  }
}

std::filesystem::path WriteTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::path(::testing::TempDir()) / name;
  std::ofstream(path) << text;
  return path;
}

void ExpectConfigError(const std::function<void()>& f, const std::vector<std::string>& needles) {
  try {
    f();
    ADD_FAILURE() << "expected SensorConfigError";
  } catch (const SensorConfigError& e) {
    for (const auto& n : needles) {
      EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
    }
  }
}

TEST(BeamIntrinsics, BadMetadataNamesFileAndKey) {
  std::string angles = "[";
  for (int i = 0; i < 32; ++i) {
    if (i > 0) angles += ",";
    angles += std::to_string(40 - 2 * i);
  }
  angles += "]";
  std::string az = "[";
  for (int i = 0; i < 32; ++i) az += i ? ",0" : "0";
  az += "]";
  // The older flat layout loads too.
  const auto flat = WriteTemp("flat.json", "{\"beam_altitude_angles\": " + angles +
                                               ", \"beam_azimuth_angles\": " + az +
                                               ", \"lidar_origin_to_beam_origin_mm\": 27.67}");
  EXPECT_DOUBLE_EQ(LoadOusterBeamIntrinsics(flat).altitude_deg[31], -22.0);

  const auto missing = WriteTemp("missing.json", "{\"beam_altitude_angles\": " + angles + "}");
  ExpectConfigError([&] { LoadOusterBeamIntrinsics(missing); },
                    {"missing.json", "beam_azimuth_angles", "missing"});
  const auto syntax = WriteTemp("syntax.json", "{\n\"beam_altitude_angles\": [1, 2,\n}");
  ExpectConfigError([&] { LoadOusterBeamIntrinsics(syntax); }, {"syntax.json", "line 3"});
  const auto rising = WriteTemp("rising.json",
                                "{\"beam_altitude_angles\": [1, 2], "
                                "\"beam_azimuth_angles\": [0, 0], "
                                "\"lidar_origin_to_beam_origin_mm\": 0}");
  ExpectConfigError([&] { LoadOusterBeamIntrinsics(rising); }, {"rising.json", "ring 0"});
  const auto text = WriteTemp("text.json", "{\"beam_altitude_angles\": [1, \"x\"]}");
  ExpectConfigError([&] { LoadOusterBeamIntrinsics(text); }, {"beam_altitude_angles[1]"});
  ExpectConfigError([&] { LoadOusterBeamIntrinsics("/nonexistent/os0.json"); },
                    {"/nonexistent/os0.json"});
  // Two beams load but the OS0-32 emulator refuses them.
  const auto two = WriteTemp("two.json",
                             "{\"beam_altitude_angles\": [2, 1], "
                             "\"beam_azimuth_angles\": [0, 0], "
                             "\"lidar_origin_to_beam_origin_mm\": 0}");
  Os0Config c;
  c.beams = LoadOusterBeamIntrinsics(two);
  ExpectConfigError([&] { LidarEmulator(c, 1); }, {"lidar.beams", "32 beams"});
}

TEST(Os0ConfigJson, ReadsEveryFieldAndRejectsUnknownKeys) {
  const auto good = WriteTemp("cfg.json", R"({
    "columns": 512, "rate_hz": 20, "min_range_m": 0.5, "max_range_m": 40,
    "motion_distortion": true,
    "beam_metadata": ")" + (kData / "os0-32_metadata.json").string() +
                                              R"(",
    "faults": {"range_noise": true, "range_sigma_m": 0.03, "dropout_probability": 0.01,
               "grazing_angle_rad": 1.25, "grazing_dropout_probability": 0.5,
               "dust": [{"min_W": [0, 0, 0], "max_W": [1, 2, 3], "extinction_per_m": 0.2}],
               "outages": [{"start_s": 1, "end_s": 2}],
               "reduced_rates": [{"start_s": 0, "end_s": 5, "keep_every_n": 3}]}})");
  const Os0Config c = LoadOs0ConfigJson(good);
  EXPECT_EQ(c.columns, 512);
  EXPECT_EQ(c.rate_hz, 20);
  EXPECT_EQ(c.min_range_m, 0.5);
  EXPECT_TRUE(c.motion_distortion);
  EXPECT_DOUBLE_EQ(c.beams.origin_to_beam_origin_m, 0.02767);
  EXPECT_TRUE(c.faults.range_noise);
  EXPECT_EQ(c.faults.grazing_angle_rad, 1.25);
  ASSERT_EQ(c.faults.dust.size(), 1u);
  EXPECT_EQ(c.faults.dust[0].max_W.z(), 3.0);
  EXPECT_EQ(c.faults.reduced_rates[0].keep_every_n, 3);

  const auto unknown = WriteTemp("unknown.json", R"({"faults": {"dust": [{"min": [0,0,0]}]}})");
  ExpectConfigError([&] { LoadOs0ConfigJson(unknown); }, {"unknown.json", "faults.dust[0].min"});
  const auto invalid = WriteTemp("invalid.json", R"({"columns": 2048, "rate_hz": 20})");
  ExpectConfigError([&] { LoadOs0ConfigJson(invalid); }, {"invalid.json", "10 Hz"});
  const auto renamed = WriteTemp("renamed.json", R"({"faults": {"grazing_angle_deg": 75}})");
  ExpectConfigError([&] { LoadOs0ConfigJson(renamed); },
                    {"renamed.json", "faults.grazing_angle_deg", "renamed to grazing_angle_rad"});
  const auto partial = WriteTemp("partial.json", R"({"faults": {"outages": [{"start_s": 1}]}})");
  ExpectConfigError([&] { LoadOs0ConfigJson(partial); },
                    {"partial.json", "faults.outages[0].end_s", "missing"});
  const auto range = WriteTemp("range.json", R"({"faults": {"range_sigma_m": -1}})");
  ExpectConfigError([&] { LoadOs0ConfigJson(range); },
                    {"range.json", "faults.range_sigma_m", "must be >= 0, got -1"});
  const auto huge = WriteTemp("huge.json", R"({"max_range_m": 1e999})");
  ExpectConfigError([&] { LoadOs0ConfigJson(huge); }, {"huge.json", "1e999"});
}

}  // namespace
}  // namespace dwa3d::sim::sensors
