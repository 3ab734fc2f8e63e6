// The fast map insertion against OctoMap's on real OS0-32 frames (Embree LiDAR emulator, the
// scenario's noise and dust) in the wall arena and the tunnel: 50 scans each, a ray per return and
// discretized, every voxel's log-odds compared bit for bit in the grid and in the synced tree, the
// readers, and each scan's returns from confidently free voxels (MotionTracker's input).
#include <gtest/gtest.h>

#include "dwa3d/map/octree_access.h"
#include "dwa3d/test/map_compare.h"
#include "real_scans.h"

namespace dwa3d {
namespace {

void ExpectSameMaps(const testing::RealScans& scans, bool discretize) {
  SCOPED_TRACE(discretize ? "discretized" : "a ray per return");
  ASSERT_EQ(scans.X_WS.size(), 50u);
  OccupancyMapParams p = scans.map;
  p.discretize = discretize;
  p.insertion = MapInsertion::kFast;
  OccupancyMap fast(p);
  p.insertion = MapInsertion::kOctomap;
  OccupancyMap ref(p);
  std::size_t points = 0, hits_in_free = 0;
  for (std::size_t i = 0; i < scans.X_WS.size(); ++i) {
    std::vector<octomap::OcTreeKey> in_free_fast, in_free_ref;
    const InsertStats a = fast.InsertScan(scans.points_S[i], scans.X_WS[i], &in_free_fast);
    const InsertStats b = ref.InsertScan(scans.points_S[i], scans.X_WS[i], &in_free_ref);
    ASSERT_EQ(a.inserted, b.inserted);
    ASSERT_EQ(in_free_fast, in_free_ref) << "scan " << i;
    hits_in_free += in_free_fast.size();
    points += a.inserted;
    if (i == 24) {  // halfway: compare, and sync the fast tree once mid-run
      const auto ref_voxels = testing::Voxels(internal::SyncedTree(ref));
      ASSERT_TRUE(testing::GridMatchesTree(fast, ref, ref_voxels));
      ASSERT_TRUE(
          testing::SameVoxelSets(testing::Voxels(internal::SyncedTree(fast)), ref_voxels, "tree"));
    }
  }
  EXPECT_GT(points, 50u * 10000u) << "real frames have tens of thousands of returns";
  EXPECT_GT(hits_in_free, 0u) << "range noise returns from voxels seen free";
  const auto ref_voxels = testing::Voxels(internal::SyncedTree(ref));
  EXPECT_GT(ref_voxels.size(), 50000u);
  ASSERT_TRUE(testing::GridMatchesTree(fast, ref, ref_voxels));
  ASSERT_TRUE(
      testing::SameVoxelSets(testing::Voxels(internal::SyncedTree(fast)), ref_voxels, "tree"));
  EXPECT_EQ(internal::SyncedTree(fast).size(), internal::SyncedTree(ref).size());
  // DWA-3D's box (84^3 voxels) around a few poses.
  for (std::size_t i = 0; i < scans.X_WS.size(); i += 10) {
    const Eigen::Vector3d c = scans.X_WS[i].translation();
    const octomap::OcTreeKey k = internal::SyncedTree(ref).coordToKey(c.x(), c.y(), c.z());
    const octomap::OcTreeKey lo(static_cast<octomap::key_type>(k[0] - 42),
                                static_cast<octomap::key_type>(k[1] - 42),
                                static_cast<octomap::key_type>(k[2] - 42));
    for (bool unknown : {false, true}) {
      ASSERT_TRUE(testing::BlockedBitsMatchTree(fast, internal::SyncedTree(ref), lo, {84, 84, 84},
                                                unknown));
    }
  }
}

TEST(MapRealScans, WallArenaFastEqualsOctomap) {
  const testing::RealScans scans = testing::WallArenaScans(DWA3D_SOURCE_DIR, 50);
  for (bool discretize : {false, true}) ExpectSameMaps(scans, discretize);
}

TEST(MapRealScans, TunnelFastEqualsOctomap) {
  const testing::RealScans scans = testing::TunnelScans(DWA3D_SOURCE_DIR, 50);
  for (bool discretize : {false, true}) ExpectSameMaps(scans, discretize);
}

}  // namespace
}  // namespace dwa3d
