// OccupancyMap: insertion from sensor-frame scans, occupancy queries, ray casting, files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "dwa3d/map/motion_tracker.h"
#include "dwa3d/map/occupancy_map.h"

namespace dwa3d {
namespace {

constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

Eigen::Isometry3d SensorPose(const Eigen::Vector3d& t, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = t;
  return X;
}

// A 2 m x 2 m wall of points, 2 m ahead of the sensor along its x axis.
std::vector<Eigen::Vector3f> WallCloud(float distance) {
  std::vector<Eigen::Vector3f> pts;
  for (int iy = -20; iy <= 20; ++iy)
    for (int iz = -20; iz <= 20; ++iz) pts.emplace_back(distance, 0.05f * iy, 0.05f * iz);
  return pts;
}

TEST(OccupancyMap, DefaultsAndValidation) {
  OccupancyMap map;
  EXPECT_DOUBLE_EQ(map.resolution(), 0.10);
  OccupancyMapParams bad;
  bad.resolution_m = std::nan("");
  EXPECT_THROW(OccupancyMap{bad}, std::invalid_argument);
  bad = {};
  bad.max_range_m = -1;
  ASSERT_FALSE(bad.Validate().ok());
  EXPECT_EQ(bad.Validate().errors[0].key, "max_range_m");
}

TEST(OccupancyMap, InsertScanInSensorFrameWithSensorPose) {
  OccupancyMap map;
  // Sensor at (1, 1, 1) facing +y: sensor x is world +y, so the wall lands at y = 3.
  const auto stats = map.InsertScan(WallCloud(2.0f), SensorPose({1, 1, 1}, M_PI / 2));
  EXPECT_EQ(stats.inserted, 41u * 41u);
  EXPECT_EQ(map.occupancy({1.0, 3.0, 1.0}), Occupancy::kOccupied);
  EXPECT_EQ(map.occupancy({1.0, 2.0, 1.0}), Occupancy::kFree);     // on the ray: cleared
  EXPECT_EQ(map.occupancy({1.0, 3.5, 1.0}), Occupancy::kUnknown);  // behind the wall
  EXPECT_EQ(map.occupancy({3.0, 1.0, 1.0}), Occupancy::kUnknown);  // never observed
}

TEST(OccupancyMap, NonFiniteAndFarPointsAreDroppedAndCounted) {
  OccupancyMap map;
  std::vector<Eigen::Vector3f> pts = {{kNaNf, 0, 0},
                                      {1, std::numeric_limits<float>::infinity(), 0},
                                      {1e7f, 0, 0},  // beyond the tree's +-3276.8 m key range
                                      {1, 0, 0}};
  const auto stats = map.InsertScan(pts, SensorPose({0, 0, 1}, 0));
  EXPECT_EQ(stats.dropped_nonfinite, 2u);
  EXPECT_EQ(stats.dropped_out_of_key_range, 1u);
  EXPECT_EQ(stats.inserted, 1u);
  EXPECT_EQ(map.occupancy({1.0, 0.0, 1.0}), Occupancy::kOccupied);

  // A non-finite sensor pose inserts nothing.
  Eigen::Isometry3d bad = SensorPose({0, 0, 1}, 0);
  bad.translation().x() = std::nan("");
  const auto none = map.InsertScan(WallCloud(2.0f), bad);
  EXPECT_EQ(none.inserted, 0u);
  EXPECT_EQ(none.dropped_nonfinite, 41u * 41u);
  EXPECT_EQ(map.occupancy({std::nan(""), 0.0, 0.0}), Occupancy::kUnknown);
}

TEST(OccupancyMap, MaxRangeClearsButDoesNotMark) {
  OccupancyMapParams params;
  params.max_range_m = 3.0;
  OccupancyMap map(params);
  const auto stats = map.InsertScan({{5.0f, 0.0f, 0.0f}}, SensorPose({0, 0, 1}, 0));
  EXPECT_EQ(stats.beyond_max_range, 1u);
  EXPECT_EQ(map.occupancy({5.0, 0.0, 1.0}), Occupancy::kUnknown);  // endpoint not marked
  EXPECT_EQ(map.occupancy({2.5, 0.0, 1.0}), Occupancy::kFree);     // cleared up to 3 m
  EXPECT_EQ(map.occupancy({3.5, 0.0, 1.0}), Occupancy::kUnknown);
}

TEST(OccupancyMap, CastRayReturnsDistanceToVoxelCentre) {
  OccupancyMap map;
  map.InsertScan(WallCloud(2.0f),
                 SensorPose({0.05, 0.05, 1.05}, 0));  // wall voxels centred x = 2.05
  const Eigen::Vector3d o(0.05, 0.05, 1.05);          // a voxel centre
  RayHit hit = map.CastRay(o, {1, 0, 0}, 5.0, true);
  ASSERT_EQ(hit.kind, RayHit::Kind::kOccupied);
  EXPECT_NEAR(hit.distance_m, 2.0, 1e-6);
  // Too short to reach the centre of the wall voxel.
  EXPECT_FALSE(map.CastRay(o, {1, 0, 0}, 1.95, true).hit());
  EXPECT_TRUE(map.CastRay(o, {2, 0, 0}, 2.01, true).hit());  // direction need not be unit
  // Backwards is unknown space: an obstacle only when unknown counts as one.
  hit = map.CastRay(o, {-1, 0, 0}, 1.0, true);
  ASSERT_EQ(hit.kind, RayHit::Kind::kUnknown);
  EXPECT_NEAR(hit.distance_m, 0.1, 1e-6);  // the first voxel behind the origin's own
  EXPECT_FALSE(map.CastRay(o, {-1, 0, 0}, 1.0, false).hit());
}

TEST(OccupancyMap, CastRayDiagonalAndOriginVoxel) {
  OccupancyMap map;
  ASSERT_TRUE(map.SetOccupied({1.05, 1.05, 1.05}));
  // Known free elsewhere along the diagonal, so unknown does not interfere.
  for (int i = 0; i < 10; ++i) map.SetFree({0.05 + 0.1 * i, 0.05 + 0.1 * i, 0.05 + 0.1 * i});
  ASSERT_TRUE(map.SetOccupied({1.05, 1.05, 1.05}));
  const RayHit hit = map.CastRay({0.05, 0.05, 0.05}, {1, 1, 1}, 3.0, false);
  ASSERT_EQ(hit.kind, RayHit::Kind::kOccupied);
  EXPECT_NEAR(hit.distance_m, std::sqrt(3.0), 1e-6);
  // From inside an occupied voxel the hit is that voxel.
  const RayHit inside = map.CastRay({1.02, 1.08, 1.05}, {0, 0, 1}, 1.0, false);
  ASSERT_EQ(inside.kind, RayHit::Kind::kOccupied);
  EXPECT_NEAR(inside.distance_m, std::hypot(0.03, 0.03), 1e-6);
}

TEST(OccupancyMap, CastRayRejectsBadInput) {
  OccupancyMap map;
  map.SetOccupied({0.55, 0.05, 0.05});
  EXPECT_FALSE(map.CastRay({std::nan(""), 0, 0}, {1, 0, 0}, 1, true).hit());
  EXPECT_FALSE(map.CastRay({0, 0, 0}, {0, 0, 0}, 1, true).hit());
  EXPECT_FALSE(map.CastRay({0, 0, 0}, {1, std::nan(""), 0}, 1, true).hit());
  EXPECT_FALSE(
      map.CastRay({0, 0, 0}, {1, 0, 0}, std::numeric_limits<double>::infinity(), true).hit());
  EXPECT_FALSE(map.SetOccupied({1e9, 0, 0}));
  EXPECT_FALSE(map.SetOccupied({0, std::nan(""), 0}));
}

// Coordinates far past the tree's cube are refused before OctoMap's int cast (undefined
// behaviour past 2^31 voxels; the sanitized build's float-cast-overflow check reports it).
TEST(OccupancyMap, FarCoordinatesAreRefusedBeforeTheKeyCast) {
  for (const MapInsertion insertion : {MapInsertion::kFast, MapInsertion::kOctomap}) {
    OccupancyMapParams params;
    params.insertion = insertion;
    OccupancyMap map(params);
    for (const double far : {1e10, -1e10, 1e300, -1e300}) {
      EXPECT_FALSE(map.SetOccupied({0, far, 0}));
      EXPECT_EQ(map.occupancy({far, 0, 1}), Occupancy::kUnknown);
      EXPECT_EQ(map.CastRay({0, 0, far}, {1, 0, 0}, 1, true).kind, RayHit::Kind::kUnknown);
      const InsertStats from_far = map.InsertScan(WallCloud(1.0f), SensorPose({far, 0, 1}, 0));
      EXPECT_EQ(from_far.inserted, 0u);
      const InsertStats to_far = map.InsertScan({Eigen::Vector3f(static_cast<float>(far), 0, 0)},
                                                SensorPose({0, 0, 1}, 0));
      EXPECT_EQ(to_far.inserted, 0u);
    }
  }
}

TEST(OccupancyMap, MovedObstacleIsClearedByLaterScans) {
  OccupancyMap map;
  const auto X = SensorPose({0, 0, 1}, 0);
  for (int i = 0; i < 3; ++i) map.InsertScan(WallCloud(1.0f), X);
  ASSERT_EQ(map.occupancy({1.0, 0.0, 1.0}), Occupancy::kOccupied);
  for (int i = 0; i < 10; ++i) map.InsertScan(WallCloud(3.0f), X);  // the wall moved back
  EXPECT_EQ(map.occupancy({1.0, 0.0, 1.0}), Occupancy::kFree);
  EXPECT_EQ(map.occupancy({3.0, 0.0, 1.0}), Occupancy::kOccupied);
}

// The drone's own volume: MarkFreeIfUnknown fills in only what is unknown; MarkFree clears the
// occupied voxels too. Both keep to the cylinder, and leave free voxels as they are.
TEST(OccupancyMap, MarkFreeClearsOccupiedVoxelsInTheCylinderOnly) {
  for (const MapInsertion insertion : {MapInsertion::kFast, MapInsertion::kOctomap}) {
    SCOPED_TRACE(ToString(insertion));
    OccupancyMapParams p;
    p.insertion = insertion;
    const Eigen::Vector3d axis(0.05, 0.05, 1.05);  // a voxel centre
    const Eigen::Vector3d inside = axis + Eigen::Vector3d(0.3, 0, 0);
    const Eigen::Vector3d above = axis + Eigen::Vector3d(0.3, 0, 0.2);  // beyond z_max
    const Eigen::Vector3d beside = axis + Eigen::Vector3d(0.5, 0, 0);   // beyond the radius
    const Eigen::Vector3d seen_free = axis + Eigen::Vector3d(0, 0.2, 0);
    for (const bool all : {false, true}) {
      OccupancyMap map(p);
      for (const auto& q : {inside, above, beside}) ASSERT_TRUE(map.SetOccupied(q));
      ASSERT_TRUE(map.SetFree(seen_free));
      const double lo = axis.z() - 0.15, hi = axis.z() + 0.15;
      const std::size_t n =
          all ? map.MarkFree(axis, 0.4, lo, hi) : map.MarkFreeIfUnknown(axis, 0.4, lo, hi);
      // The cylinder holds the voxels whose centres are within 0.4 m of the axis, 3 high; one is
      // seen free, one occupied, the rest unknown.
      std::size_t in_cylinder = 0;
      for (int i = -4; i <= 4; ++i) {
        for (int j = -4; j <= 4; ++j) in_cylinder += 0.1 * 0.1 * (i * i + j * j) <= 0.16 + 1e-9;
      }
      EXPECT_EQ(n, 3 * in_cylinder - 1 - (all ? 0 : 1));
      EXPECT_EQ(map.occupancy(inside), all ? Occupancy::kFree : Occupancy::kOccupied);
      EXPECT_EQ(map.occupancy(above), Occupancy::kOccupied);
      EXPECT_EQ(map.occupancy(beside), Occupancy::kOccupied);
      EXPECT_EQ(map.occupancy(seen_free), Occupancy::kFree);
      EXPECT_EQ(map.occupancy(axis), Occupancy::kFree);
      EXPECT_EQ(map.MarkFree(axis, 0.4, lo, hi), all ? 0u : 1u);  // what is left: `inside`
      EXPECT_EQ(map.MarkFree(axis, std::nan(""), lo, hi), 0u);
      EXPECT_EQ(map.MarkFree(axis, -1.0, lo, hi), 0u);
    }
  }
}

TEST(OccupancyMap, SaveAndLoadBtAndOt) {
  OccupancyMap map;
  map.InsertScan(WallCloud(2.0f), SensorPose({0, 0, 1}, 0));
  const auto dir = std::filesystem::temp_directory_path() / "dwa3d_map_test";
  std::filesystem::create_directories(dir);
  for (const char* name : {"map.bt", "map.ot"}) {
    map.Save(dir / name);
    OccupancyMap loaded;
    loaded.Load(dir / name);
    EXPECT_EQ(loaded.occupancy({2.0, 0.0, 1.0}), Occupancy::kOccupied) << name;
    EXPECT_EQ(loaded.occupancy({1.0, 0.0, 1.0}), Occupancy::kFree) << name;
    EXPECT_EQ(loaded.OccupiedVoxelCount(), map.OccupiedVoxelCount()) << name;
  }
  OccupancyMap other;
  EXPECT_THROW(other.Load(dir / "missing.bt"), std::runtime_error);
  EXPECT_THROW(map.Save(dir / "map.txt"), std::runtime_error);
  std::filesystem::remove_all(dir);
}

// MotionTracker's contract on a synthetic map: validated parameters, nothing from non-finite
// times, and a wall that appears in free space at 0.5 m/s (a box of voxels set occupied where
// the map held them free, its back freed behind it) is reported with that velocity once its motion
// spans half the window.
TEST(MotionTracker, ParametersTimeAndASyntheticMover) {
  EXPECT_THROW(MotionTracker(0.0, 1.0, 0.1), std::invalid_argument);
  EXPECT_THROW(MotionTracker(2.0, std::nan(""), 0.1), std::invalid_argument);
  OccupancyMap map;
  for (double x = 0.05; x < 3.0; x += 0.1)
    for (double y = -2.95; y < 3.0; y += 0.1)
      for (double z = 0.05; z < 2.0; z += 0.1) map.SetFree({x, y, z});
  MotionTracker tracker(2.0, 1.0, 0.1);
  std::vector<octomap::OcTreeKey> hits;
  tracker.Update(std::nan(""), hits, map);
  EXPECT_TRUE(tracker.obstacles().empty());
  for (int k = 0; k <= 20; ++k) {
    const double t = 0.1 * k, y0 = -1.0 + 0.5 * t;
    hits.clear();
    // The box's leading face (0.3 m wide in x, 1 m tall) enters the free voxels ahead of it.
    for (double x = 1.05; x < 1.35; x += 0.1)
      for (double z = 0.55; z < 1.5; z += 0.1) {
        octomap::OcTreeKey key;
        ASSERT_TRUE(map.KeyOf({x, y0, z}, &key));
        if (map.OccupancyAt(key) == Occupancy::kFree) {
          hits.push_back(key);
        }
        map.SetOccupied({x, y0, z});
        map.SetFree({x, y0 - 0.3, z});  // where its back was: seen through, free again
      }
    tracker.Update(t, hits, map);
    if (t < 0.45) {
      EXPECT_TRUE(tracker.obstacles().empty()) << t;
    }
  }
  ASSERT_EQ(tracker.obstacles().size(), 1u);
  const MovingObstacle& o = tracker.obstacles().front();
  EXPECT_NEAR(o.v_W.y(), 0.5, 0.05);
  EXPECT_NEAR(o.v_W.x(), 0.0, 0.02);
  EXPECT_EQ(o.v_W.z(), 0.0);
  EXPECT_NEAR(o.p_W.x(), 1.2, 0.06);
  EXPECT_LE(o.z_min_m, 0.5 + 1e-9);
  EXPECT_GE(o.z_max_m, 1.5 - 1e-9);
}

}  // namespace
}  // namespace dwa3d
