// Voxel-for-voxel comparison of occupancy maps (fast insertion against the OctoMap reference).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "dwa3d/map/occupancy_map.h"
#include "dwa3d/map/octree_access.h"

namespace dwa3d::testing {

inline std::uint64_t PackKey(const octomap::OcTreeKey& k) {
  return std::uint64_t{k[0]} | (std::uint64_t{k[1]} << 16) | (std::uint64_t{k[2]} << 32);
}
inline octomap::OcTreeKey UnpackKey(std::uint64_t p) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(p & 0xFFFF),
                            static_cast<octomap::key_type>((p >> 16) & 0xFFFF),
                            static_cast<octomap::key_type>((p >> 32) & 0xFFFF));
}
inline std::uint32_t Bits(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// Every finest-level voxel of `tree` (coarse leaves expanded) -> the bits of its log-odds.
inline std::unordered_map<std::uint64_t, std::uint32_t> Voxels(const octomap::OcTree& tree) {
  std::unordered_map<std::uint64_t, std::uint32_t> out;
  const unsigned depth = tree.getTreeDepth();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const octomap::OcTreeKey lo = it.getIndexKey();
    const unsigned n = 1u << (depth - it.getDepth());
    for (unsigned z = 0; z < n; ++z)
      for (unsigned y = 0; y < n; ++y)
        for (unsigned x = 0; x < n; ++x)
          out[PackKey(octomap::OcTreeKey(
              static_cast<octomap::key_type>(lo[0] + x), static_cast<octomap::key_type>(lo[1] + y),
              static_cast<octomap::key_type>(lo[2] + z)))] = Bits(it->getLogOdds());
  }
  return out;
}

inline ::testing::AssertionResult SameVoxelSets(
    const std::unordered_map<std::uint64_t, std::uint32_t>& a,
    const std::unordered_map<std::uint64_t, std::uint32_t>& b, const char* what) {
  if (a.size() != b.size()) {
    return ::testing::AssertionFailure()
           << what << ": " << a.size() << " voxels against " << b.size();
  }
  std::size_t bad = 0;
  std::ostringstream first;
  for (const auto& [k, v] : a) {
    const auto it = b.find(k);
    if (it == b.end() || it->second != v) {
      if (bad++ == 0) {
        const auto key = UnpackKey(k);
        first << " first at key (" << key[0] << ", " << key[1] << ", " << key[2] << "): bits " << v
              << " against " << (it == b.end() ? std::string("none") : std::to_string(it->second));
      }
    }
  }
  if (bad != 0)
    return ::testing::AssertionFailure() << what << ": " << bad << " differ;" << first.str();
  return ::testing::AssertionSuccess();
}

// The grid of `fast` (LogOddsAt, OccupancyAt, KnownVoxelCount, OccupiedVoxelCount; read before
// any tree sync) against `ref`'s tree, every voxel, exact float bits.
inline ::testing::AssertionResult GridMatchesTree(
    const OccupancyMap& fast, const OccupancyMap& ref,
    const std::unordered_map<std::uint64_t, std::uint32_t>& ref_voxels) {
  if (fast.KnownVoxelCount() != ref_voxels.size()) {
    return ::testing::AssertionFailure() << "grid knows " << fast.KnownVoxelCount()
                                         << " voxels, the reference tree " << ref_voxels.size();
  }
  const float occ = internal::SyncedTree(ref).getOccupancyThresLog();
  std::size_t occupied = 0;
  for (const auto& [k, v] : ref_voxels) {
    const auto key = UnpackKey(k);
    float lo = 0;
    if (!fast.LogOddsAt(key, &lo) || Bits(lo) != v) {
      return ::testing::AssertionFailure() << "grid log-odds differ at key (" << key[0] << ", "
                                           << key[1] << ", " << key[2] << ")";
    }
    float ref_v;
    std::memcpy(&ref_v, &v, sizeof ref_v);
    const Occupancy want = ref_v >= occ ? Occupancy::kOccupied : Occupancy::kFree;
    occupied += want == Occupancy::kOccupied;
    if (fast.OccupancyAt(key) != want || ref.OccupancyAt(key) != want) {
      return ::testing::AssertionFailure()
             << "OccupancyAt differs at key (" << key[0] << ", " << key[1] << ", " << key[2] << ")";
    }
  }
  if (fast.OccupiedVoxelCount() != occupied || ref.OccupiedVoxelCount() != occupied) {
    return ::testing::AssertionFailure()
           << "OccupiedVoxelCount " << fast.OccupiedVoxelCount() << " / "
           << ref.OccupiedVoxelCount() << " against " << occupied;
  }
  return ::testing::AssertionSuccess();
}

// BlockedBits of `map` for the box against a per-voxel reading of `tree` (search, as the
// reference implementation did).
inline ::testing::AssertionResult BlockedBitsMatchTree(const OccupancyMap& map,
                                                       const octomap::OcTree& tree,
                                                       const octomap::OcTreeKey& lo,
                                                       const std::array<int, 3>& size,
                                                       bool unknown_is_obstacle) {
  std::vector<std::uint64_t> bits;
  map.BlockedBits(lo, size, unknown_is_obstacle, &bits);
  const std::size_t n = static_cast<std::size_t>(std::max(0, size[0])) *
                        static_cast<std::size_t>(std::max(0, size[1])) *
                        static_cast<std::size_t>(std::max(0, size[2]));
  if (bits.size() != (n + 63) / 64) {
    return ::testing::AssertionFailure() << bits.size() << " words for " << n << " voxels";
  }
  std::size_t i = 0;
  for (int z = 0; z < size[2]; ++z) {
    for (int y = 0; y < size[1]; ++y) {
      for (int x = 0; x < size[0]; ++x, ++i) {
        const long kx = lo[0] + x, ky = lo[1] + y, kz = lo[2] + z;
        bool want = unknown_is_obstacle;
        if (kx < 65536 && ky < 65536 && kz < 65536) {
          const octomap::OcTreeNode* node = tree.search(octomap::OcTreeKey(
              static_cast<octomap::key_type>(kx), static_cast<octomap::key_type>(ky),
              static_cast<octomap::key_type>(kz)));
          if (node != nullptr) want = tree.isNodeOccupied(node);
        }
        const bool got = (bits[i / 64] >> (i % 64)) & 1u;
        if (got != want) {
          return ::testing::AssertionFailure()
                 << "bit " << i << " (key " << kx << ", " << ky << ", " << kz << ") is " << got;
        }
      }
    }
  }
  if (n % 64 != 0 && (bits.back() >> (n % 64)) != 0) {
    return ::testing::AssertionFailure() << "bits past the box are set";
  }
  return ::testing::AssertionSuccess();
}

}  // namespace dwa3d::testing
