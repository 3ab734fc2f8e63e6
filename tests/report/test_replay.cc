// OccupiedVoxelKeys (replay.bin's map samples) against a voxel-by-voxel reading of the map,
// pruned blocks included, and ObserverList's fan-out.
#include <gtest/gtest.h>

#include "dwa3d/sim/report/replay.h"

namespace dwa3d::sim::report {
namespace {

std::uint64_t Pack(unsigned x, unsigned y, unsigned z) {
  return (static_cast<std::uint64_t>(x) << 32) | (static_cast<std::uint64_t>(y) << 16) | z;
}

TEST(Replay, OccupiedVoxelKeysExpandsPrunedLeavesExactly) {
  for (MapInsertion insertion : {MapInsertion::kFast, MapInsertion::kOctomap}) {
    SCOPED_TRACE(ToString(insertion));
    OccupancyMapParams params;
    params.insertion = insertion;
    OccupancyMap map(params);
    auto set = [&](unsigned x, unsigned y, unsigned z, bool occupied) {
      const Eigen::Vector3d p_W = map.CenterOf(
          octomap::OcTreeKey(static_cast<octomap::key_type>(x), static_cast<octomap::key_type>(y),
                             static_cast<octomap::key_type>(z)));
      ASSERT_TRUE(occupied ? map.SetOccupied(p_W) : map.SetFree(p_W));
    };
    const unsigned o = 32768;
    for (unsigned x = 0; x < 4; ++x)  // a 4x4x4 block aligned to 4: pruned to one leaf
      for (unsigned y = 0; y < 4; ++y)
        for (unsigned z = 0; z < 4; ++z) set(o + 8 + x, o + y, o + z, true);
    for (unsigned x = 0; x < 2; ++x)  // 2x2x2 aligned to 2, on the negative side
      for (unsigned y = 0; y < 2; ++y)
        for (unsigned z = 0; z < 2; ++z) set(o - 6 + x, o - 4 + y, o + 2 + z, true);
    set(o + 1, o + 1, o + 1, true);  // single voxels, and free ones beside them
    set(o - 1, o + 5, o + 3, true);
    set(o + 2, o + 1, o + 1, false);
    set(o + 3, o + 3, o + 3, false);
    bool pruned = false;
    map.ForEachOccupiedLeaf([&](const OccupiedLeaf& leaf) { pruned = pruned || leaf.cells > 1; });
    ASSERT_TRUE(pruned) << "the test needs pruned occupied leaves";
    std::vector<std::uint64_t> expected;
    for (unsigned x = o - 16; x < o + 16; ++x)
      for (unsigned y = o - 16; y < o + 16; ++y)
        for (unsigned z = o - 16; z < o + 16; ++z) {
          const octomap::OcTreeKey key(static_cast<octomap::key_type>(x),
                                       static_cast<octomap::key_type>(y),
                                       static_cast<octomap::key_type>(z));
          if (map.OccupancyAt(key) == Occupancy::kOccupied) expected.push_back(Pack(x, y, z));
        }
    EXPECT_EQ(expected.size(), 64u + 8u + 2u);
    EXPECT_EQ(OccupiedVoxelKeys(map), expected);
  }
}

struct Counter : run::RunObserver {
  double next = 0;
  int seen = 0;
  double NextTime_s() const override { return next; }
  void Observe(const run::RunView&) override { ++seen; }
};

TEST(Replay, ObserverListCallsEachAndWantsTheEarliestTime) {
  Counter a, b;
  a.next = 2.0;
  b.next = 0.5;
  ObserverList list({&a, &b});
  EXPECT_EQ(list.NextTime_s(), 0.5);
  list.Observe(run::RunView{});
  EXPECT_EQ(a.seen, 1);
  EXPECT_EQ(b.seen, 1);
}

}  // namespace
}  // namespace dwa3d::sim::report
