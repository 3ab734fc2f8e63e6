// planner/src/huge_pages.h (large buffers on their own 2 MiB-aligned huge-page runs) and the map's
// blocks stored in chunks of them (BlockGrid): large and small vectors hold what they are given,
// and blocks keep their place and their contents as the map grows over many chunks.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "huge_pages.h"
#include "map/block_grid.h"

namespace dwa3d {
namespace {

TEST(HugePages, LargeBuffersLieOnAlignedRunsAndSmallOnesAsBefore) {
  using internal::HugeVector;
  using internal::kHugePage;
  // 8 MiB: mapped on its own at a 2 MiB boundary (on Linux; std::allocator elsewhere).
  HugeVector<double> big(std::size_t{1} << 20, 1.5);
#if defined(__linux__)
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(big.data()) % kHugePage, 0u);
#endif
  for (std::size_t i = 0; i < big.size(); i += 4099) ASSERT_EQ(big[i], 1.5);
  big[big.size() - 1] = 2.5;
  // Growth copies into a new run and frees the old one; the contents stay.
  big.resize(big.size() + 3 * kHugePage / sizeof(double), -1.0);
  EXPECT_EQ(big[(std::size_t{1} << 20) - 1], 2.5);
  EXPECT_EQ(big.back(), -1.0);
  // Just below and just above the threshold, and small: each holds its values.
  for (const std::size_t bytes : {kHugePage - 8, kHugePage, kHugePage + 8, std::size_t{64}}) {
    HugeVector<std::uint8_t> v(bytes, 7);
    EXPECT_EQ(v.front(), 7);
    EXPECT_EQ(v.back(), 7);
  }
  HugeVector<float> moved = HugeVector<float>(kHugePage, 3.0f);
  EXPECT_EQ(moved[kHugePage / 2], 3.0f);
}

TEST(HugePages, MapBlocksKeepTheirPlaceAcrossChunks) {
  map_internal::BlockGrid grid;
  std::vector<map_internal::VoxelBlock*> made;
  std::vector<octomap::OcTreeKey> keys;
  // Far more blocks than one chunk holds, at keys one block apart.
  for (int i = 0; i < 1500; ++i) {
    const octomap::OcTreeKey key(static_cast<octomap::key_type>(32768 + 64 * (i % 20)),
                                 static_cast<octomap::key_type>(32768 + 8 * ((i / 20) % 15)),
                                 static_cast<octomap::key_type>(32768 + 8 * (i / 300)));
    map_internal::VoxelBlock* b = grid.FindOrCreate(key);
    ASSERT_NE(b, nullptr);
    // A new block is all unknown.
    for (std::uint64_t w : b->known) ASSERT_EQ(w, 0u);
    for (std::uint64_t w : b->dirty) ASSERT_EQ(w, 0u);
    b->log_odds[static_cast<std::size_t>(i % 4096)] = static_cast<float>(i);
    b->known[static_cast<std::size_t>(i % 64)] = static_cast<std::uint64_t>(i) + 1;
    made.push_back(b);
    keys.push_back(key);
  }
  EXPECT_EQ(grid.BlockCount(), 1500u);
  for (std::size_t i = 0; i < made.size(); ++i) {
    ASSERT_EQ(grid.FindOrCreate(keys[i]), made[i]) << i;
    ASSERT_EQ(made[i]->log_odds[i % 4096], static_cast<float>(i));
    ASSERT_EQ(made[i]->known[i % 64], i + 1);
    ASSERT_EQ(grid.blocks()[i], made[i]);
  }
  grid.Clear();
  EXPECT_EQ(grid.BlockCount(), 0u);
  EXPECT_EQ(grid.Find(map_internal::BlockOf(keys[0])), nullptr);
}

}  // namespace
}  // namespace dwa3d
