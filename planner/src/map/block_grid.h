// BlockGrid: the occupancy map's fast mirror of its OctoMap tree (private to the planner library).
//
// A sparse grid of 64 x 8 x 8-voxel blocks (x, y, z) addressed by OctoMap keys, in a hash map
// keyed by block coordinates. Per voxel: the log-odds as a float (what the tree's leaf holds);
// per row of 64 voxels along x, one bit per voxel in each of: known, occupied (log-odds >= the
// occupancy threshold, OctoMap's isNodeOccupied), at_min / at_max (log-odds <= / >= the clamping
// thresholds: updateNode's early abort, decided without touching the floats), dirty (changed
// since the tree was last brought up to date) and seen (visited by the scan being inserted). A
// row of 64 along x lets BlockedBits copy whole words. A block is 19,984 bytes (16 KiB of
// floats, 3.5 KiB of bits): 4.9 bytes a voxel.
//
// ScanInserter reproduces OcTree::insertPointCloud(cloud, origin, maxrange, lazy_eval = false,
// discretize) voxel for voxel and bit for bit (OccupancyOcTreeBase.hxx: computeDiscreteUpdate,
// computeUpdate, updateNode, updateNodeLogOdds; OcTreeBaseImpl.hxx: computeRayKeys), with the
// grid in place of the tree.
//
// Not thread-safe for writing; const members may run concurrently.
#pragma once

#include <octomap/octomap_types.h>  // OcTreeKey.h is not self-contained
// clang-format off
#include <octomap/OcTreeKey.h>

#include <Eigen/Geometry>
// clang-format on

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "huge_pages.h"

namespace dwa3d::map_internal {

inline constexpr int kBlockShiftX = 6;   // 64 voxels along x
inline constexpr int kBlockShiftYZ = 3;  // 8 along y and z
inline constexpr int kBlockRows = 64;    // rows of 64 voxels: row = ly + 8 lz
inline constexpr int kBlockVoxels = 64 * kBlockRows;
inline constexpr std::uint32_t kBlocksX = 65536u >> kBlockShiftX;

struct VoxelBlock {
  std::array<float, kBlockVoxels> log_odds;  // voxel lx + 64 (ly + 8 lz); valid where known
  std::array<std::uint64_t, kBlockRows> known;
  std::array<std::uint64_t, kBlockRows> occupied;  // these four are subsets of known
  std::array<std::uint64_t, kBlockRows> at_min;
  std::array<std::uint64_t, kBlockRows> at_max;
  std::array<std::uint64_t, kBlockRows> dirty;
  // Valid while mark_epoch is the scan's epoch: voxels the scan has updated or marked occupied,
  // and voxels holding one of its in-range end points (discretized: deduplicated by these).
  std::array<std::uint64_t, kBlockRows> seen;
  std::array<std::uint64_t, kBlockRows> end_seen;
  std::uint32_t mark_epoch = 0;
  bool listed_dirty = false;
  std::uint16_t bx = 0, by = 0, bz = 0;  // block coordinates (key >> shift)

  octomap::OcTreeKey Key(int row, int lx) const {
    return octomap::OcTreeKey(static_cast<octomap::key_type>((bx << kBlockShiftX) + lx),
                              static_cast<octomap::key_type>((by << kBlockShiftYZ) + (row & 7)),
                              static_cast<octomap::key_type>((bz << kBlockShiftYZ) + (row >> 3)));
  }
};

inline std::uint64_t PackBlock(std::uint32_t bx, std::uint32_t by, std::uint32_t bz) {
  return std::uint64_t{bx} | (std::uint64_t{by} << 10) | (std::uint64_t{bz} << 23);
}
inline std::uint64_t BlockOf(const octomap::OcTreeKey& k) {
  return PackBlock(k[0] >> kBlockShiftX, k[1] >> kBlockShiftYZ, k[2] >> kBlockShiftYZ);
}
inline int RowOf(const octomap::OcTreeKey& k) { return (k[1] & 7) | ((k[2] & 7) << 3); }
inline int LxOf(const octomap::OcTreeKey& k) { return k[0] & 63; }
// The index into VoxelBlock::log_odds of voxel lx of a row (both in [0, 64)).
inline std::size_t VoxelIndex(int row, int lx) {
  return static_cast<std::size_t>(lx) + 64 * static_cast<std::size_t>(row);
}

// The constants of the tree the grid mirrors (read from it: the same floats and doubles).
struct TreeConstants {
  double resolution = 0.1;
  double resolution_factor = 10.0;  // 1. / resolution, as OcTreeBaseImpl::setResolution
  float hit_log = 0.0f, miss_log = 0.0f;
  float clamp_min_log = 0.0f, clamp_max_log = 0.0f;
  float occupancy_log = 0.0f;
};

class BlockGrid {
 public:
  BlockGrid();

  void Clear();
  const VoxelBlock* Find(std::uint64_t packed) const;
  VoxelBlock* Find(std::uint64_t packed);
  VoxelBlock* FindOrCreate(const octomap::OcTreeKey& key);

  // Known voxel's log-odds; false where unknown.
  bool LogOdds(const octomap::OcTreeKey& key, float* log_odds) const;
  // 0 unknown, 1 free, 2 occupied.
  int State(const octomap::OcTreeKey& key) const;
  // Sets a voxel known with this value (bits from `c`'s thresholds); marks it dirty when `dirty`.
  void Set(const octomap::OcTreeKey& key, float log_odds, const TreeConstants& c, bool dirty);

  std::size_t KnownCount() const;
  std::size_t OccupiedCount() const;

  // See OccupancyMap::BlockedBits.
  void BlockedBits(const octomap::OcTreeKey& lo, const std::array<int, 3>& size,
                   bool unknown_is_obstacle, std::vector<std::uint64_t>* bits) const;

  // Calls f(key, log_odds) once for each dirty voxel, then clears the dirty state.
  template <class F>
  void DrainDirty(F&& f) {
    for (VoxelBlock* b : dirty_blocks_) {
      for (int r = 0; r < kBlockRows; ++r) {
        std::uint64_t w = b->dirty[static_cast<std::size_t>(r)];
        while (w != 0) {
          const int lx = __builtin_ctzll(w);
          w &= w - 1;
          f(b->Key(r, lx), b->log_odds[VoxelIndex(r, lx)]);
        }
        b->dirty[static_cast<std::size_t>(r)] = 0;
      }
      b->listed_dirty = false;
    }
    dirty_blocks_.clear();
  }
  bool HasDirty() const { return !dirty_blocks_.empty(); }
  void ListDirty(VoxelBlock* b) {
    if (!b->listed_dirty) {
      b->listed_dirty = true;
      dirty_blocks_.push_back(b);
    }
  }

  std::size_t BlockCount() const { return blocks_.size(); }
  const std::vector<VoxelBlock*>& blocks() const { return blocks_; }

 private:
  void Grow();

  // The blocks in creation order, stored in chunks of about 4 MiB on huge pages (huge_pages.h): a
  // new region of the map faults once per 2 MiB, not once per page.
  static constexpr std::size_t kChunkBlocks = 2 * internal::kHugePage / sizeof(VoxelBlock);
  std::vector<VoxelBlock*> blocks_;
  std::vector<internal::HugeVector<VoxelBlock>>
      chunks_;                           // each reserved once: its blocks never move
  std::vector<std::uint64_t> slot_key_;  // kEmpty where free
  std::vector<VoxelBlock*> slot_block_;
  std::size_t slot_mask_ = 0;
  std::vector<VoxelBlock*> dirty_blocks_;
};

// Whether this CPU runs ScanInserter's walks eight at a time (AVX-512F).
bool WideWalksSupported();

struct Point3f {
  float x[3];
};

// What CloudToWorld made of a scan's points.
struct CloudCounts {
  std::size_t inserted = 0, dropped_nonfinite = 0, dropped_out_of_key_range = 0,
              beyond_max_range = 0;
};

// The scan's points in W as OccupancyMap::InsertScan reads them, a block at a time without a
// branch per point: each finite point to X_WS * p_S in Eigen's operations (((R_i0 x + R_i1 y) +
// R_i2 z) + t_i, in double), kept where its key is in range (TreeKeyInRange), rounded to float
// into `out` in order; counted beyond max_range_m where (p_W - o_W).norm(), Eigen's, exceeds it.
// Eight points at a time in AVX-512 registers when `wide` and the CPU has them: the same floats.
// `out` holds points_S.size() points' room; returns the points kept.
std::size_t CloudToWorld(const std::vector<Eigen::Vector3f>& points_S,
                         const Eigen::Isometry3d& X_WS, const Eigen::Vector3d& o_W,
                         double key_factor, double max_range_m, bool wide, Point3f* out,
                         CloudCounts* counts);

// A ray of a scan: its end, and what computeRayKeys derives from it first (the end's key, false
// where out of range; the length from the origin as a float), found once as the scan is read.
struct RayEnd {
  Point3f end;
  octomap::OcTreeKey key;
  bool keyed = false;
  bool hit = false;  // keyed and within the max range: its end voxel is occupied
  float length = 0.0f;
};

// A free walk of ScanInserter's bitmap: computeRayKeys' state as RayStart sets it up, with the
// voxel tracked as its bit index in the scan's box (at += the chosen axis' index step). The same
// t_max arithmetic and the same axis choice as OctoMap's loop.
struct DenseWalk {
  double t_max[3], t_delta[3], length;
  std::uint64_t step[3];  // index steps (two's complement)
  std::uint64_t at, at_end;
  // One step of computeRayKeys' loop; false where it ends (the end key, or past the length), else
  // `at` is a key it adds.
  bool Advance() {
    const int dim =
        t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    at += step[dim];
    t_max[dim] += t_delta[dim];
    const double m01 = t_max[1] < t_max[0] ? t_max[1] : t_max[0];
    return at != at_end && !((t_max[2] < m01 ? t_max[2] : m01) > length);
  }
};

// The scan's box (its first key and log2 size per axis; voxel index x + (y << shift[0]) +
// (z << (shift[0] + shift[1])) from lo) and what RayStart derives from the origin alone.
struct WalkFrame {
  WalkFrame(const TreeConstants& c, const Point3f& origin, const octomap::OcTreeKey& key_origin,
            const int lo[3], const int shift[3]);
  std::uint64_t Index(int k0, int k1, int k2) const {
    return static_cast<std::uint64_t>(k0 - lo[0]) |
           (static_cast<std::uint64_t>(k1 - lo[1]) << StepShift(1)) |
           (static_cast<std::uint64_t>(k2 - lo[2]) << StepShift(2));
  }
  int StepShift(int axis) const {
    return axis == 0 ? 0 : (axis == 1 ? shift[0] : shift[0] + shift[1]);
  }

  Point3f origin;
  octomap::OcTreeKey key_origin;
  double resolution;
  double border_minus_origin[2][3];  // RayStart's (voxel_border - origin) for step -1, +1
  int lo[3], shift[3];
  std::uint64_t at_origin = 0;  // the origin's voxel, every walk's first
};

// ScanInserter::Insert's rays (not discretized) to the eight end points [ends, ends + 8), in order,
// when all eight lie within maxrange (or maxrange is negative): each end, its length and its key
// (undefined where not keyed), hit where keyed. False, with `out` undefined, where one lies
// beyond. Eight at a time in AVX-512 registers when `wide` and the CPU has them: the same rays.
bool EightInRangeRays(double resolution_factor, const Point3f* ends, const Point3f& origin,
                      double maxrange, bool wide, RayEnd* out);

// The walks of rays [rays, rays + n) that have one (computeRayKeys adds a key after the origin's),
// in order, written to `out`; returns their number. One ray at a time (RayStart), or eight at a
// time in AVX-512 registers when `wide` and the CPU has them: the same walks, bit for bit.
std::size_t StartWalks(const TreeConstants& c, const WalkFrame& f, const RayEnd* rays,
                       std::size_t n, bool wide, DenseWalk* out);

// Inserts scans into a BlockGrid exactly as OcTree::insertPointCloud(..., lazy_eval = false,
// discretize) would into the tree the grid mirrors. The free walks run on a bitmap of the
// scan's bounding box (DenseWalks: sixteen rays at a time in AVX-512 registers where the CPU has
// them, else two in SSE2 registers), else on the blocks' seen bits: the same set of free voxels,
// each updated once. Holds reusable scratch buffers.
class ScanInserter {
 public:
  // cloud: end points in W (floats, as the octomap::Pointcloud would hold them); origin: the
  // sensor origin in W (float); maxrange and discretize as insertPointCloud's (maxrange
  // negative: no limit; discretize: one ray per end voxel, to its centre, rather than one per
  // point). Changed voxels are marked dirty in `grid`. Returns the number of voxels updated.
  std::size_t Insert(const TreeConstants& c, const std::vector<Point3f>& cloud,
                     const Point3f& origin, double maxrange, bool discretize, BlockGrid* grid);
  // The voxels the last Insert() hit that were free at the lower clamp before it (seen empty
  // with full confidence), in the order their hits were applied.
  const std::vector<octomap::OcTreeKey>& hit_in_free() const { return hit_in_free_; }

  // The free walks run on a dense bitmap of the scan's bounding box (DenseWalks) when it holds at
  // most this many voxels, else on the blocks' seen bits. Both find the same free voxels and
  // update each once; tests lower the limit to exercise the second.
  std::size_t dense_limit_voxels = std::size_t{1} << 27;
  // DenseWalks' walks in AVX-512 registers (eight rays a register) where the CPU has them, else
  // two at a time (SSE2): the same voxels. Tests turn it off to compare the two.
  bool wide_walks = true;

 private:
  // The hit update of one of the scan's occupied voxels, listing it in hit_in_free_ when it was
  // at the lower clamp (defined, and only used, in block_grid.cc).
  inline void UpdateHit(const TreeConstants& c, VoxelBlock* b, const octomap::OcTreeKey& k,
                        BlockGrid* grid, std::size_t* updated);
  bool DenseWalks(const TreeConstants& c, const Point3f& origin,
                  const octomap::OcTreeKey& key_origin, BlockGrid* grid, std::size_t* updated);

  struct EndSlot {
    std::uint64_t key = 0;
    std::uint32_t gen = 0;
  };
  std::vector<EndSlot> end_table_;
  std::uint32_t end_gen_ = 0;
  std::vector<RayEnd> ray_ends_;          // where each ray's free walk ends
  std::vector<octomap::OcTreeKey> hits_;  // occupied voxels of this scan, each once
  std::vector<octomap::OcTreeKey> hit_in_free_;
  std::uint32_t epoch_ = 0;
  std::vector<std::uint64_t> dense_seen_;    // DenseWalks' bitmap: all zero between scans
  std::vector<std::uint64_t> dense_marked_;  // a bit per word of it set since: zero between scans
  std::vector<VoxelBlock*> box_blocks_;      // DenseWalks: the blocks of its box, as looked up
};

}  // namespace dwa3d::map_internal
