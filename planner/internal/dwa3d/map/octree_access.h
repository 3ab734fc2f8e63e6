// The OctoMap tree behind an OccupancyMap, for the planner's own code (key arithmetic) and for
// the tests and benchmarks that compare the map with OctoMap itself. Not installed, not part of
// the API: other readers use OccupancyMap's keys, ForEachOccupiedLeaf() and Save().
#pragma once

#include <octomap/OcTree.h>

#include <cstddef>

#include "dwa3d/map/occupancy_map.h"

namespace dwa3d::internal {

struct OcTreeAccess {
  // Brought up to date first (kFast: the voxels changed since the last read, under a lock, so
  // concurrent readers are safe while nobody inserts).
  static const octomap::OcTree& Synced(const OccupancyMap& map) {
    map.SyncTree();
    return *map.tree_;
  }
  // For key arithmetic only (coordToKey, keyToCoord, resolution, depth): its nodes may be stale.
  static const octomap::OcTree& KeySpace(const OccupancyMap& map) { return *map.tree_; }
  // kFast: the free walks of a scan run on a bitmap of its box only where the box holds at most
  // this many voxels, else on the grid's own bits (the tests exercise both); no-op for kOctomap.
  static void SetDenseWalkLimit(OccupancyMap& map, std::size_t voxels);
  // kFast: the bitmap's walks eight at a time in AVX-512 registers where the CPU has them (on, the
  // default), or two at a time in SSE2 registers (off); the same voxels. No-op for kOctomap.
  static void SetWideWalks(OccupancyMap& map, bool on);
  // Whether this CPU runs the eight-at-a-time walks.
  static bool WideWalksSupported();
};

inline const octomap::OcTree& SyncedTree(const OccupancyMap& map) {
  return OcTreeAccess::Synced(map);
}
inline const octomap::OcTree& KeySpace(const OccupancyMap& map) {
  return OcTreeAccess::KeySpace(map);
}

}  // namespace dwa3d::internal
