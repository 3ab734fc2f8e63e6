// OccupancyMap: an OctoMap occupancy tree built online from LiDAR scans.
//
// Frames: scans arrive in the sensor frame S with the sensor pose X_WS; everything else is in the
// world frame W. Units: metres. Not thread-safe: one thread inserts and queries (reads from
// several threads are safe while nobody inserts or sets voxels).
//
// The OctoMap tree is the map of record (saved, planned on, drawn, read by CastRay). Insertion
// backends:
//   kFast     a sparse block grid beside the tree holds every voxel the tree knows (log-odds,
//             occupied/known bits); InsertScan updates the grid, bit for bit as OctoMap's
//             insertPointCloud would the tree, and remembers the changed voxels; the tree is
//             brought up to date (under a lock) the next time it is read: CastRay(), Save(),
//             ForEachOccupiedLeaf(). The fast readers (occupancy, OccupancyAt, BlockedBits, the
//             counts) read the grid and never wait for the tree.
//   kOctomap  the reference, the code this replaced: InsertScan calls OcTree::insertPointCloud
//             and every reader searches the tree (no grid).
// Both give the same tree and the same readings, voxel for voxel
// (tests/planner/test_map_insertion.cc, tests/sim/map/test_map_real_scans.cc). The tree itself
// stays inside the planner (dwa3d/map/octree_access.h, not installed, is for its tests).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dwa3d/param_info.h"
#include "dwa3d/validation.h"

// (after <cstdint> and <cstddef>: OcTreeKey.h uses their types without including them)
#include <octomap/OcTreeKey.h>

namespace octomap {
class OcTree;
}

namespace dwa3d {

namespace internal {
struct OcTreeAccess;  // the tree itself, for the planner's code and tests (planner/internal)
}

enum class MapInsertion { kFast, kOctomap };  // text: "fast", "octomap"
const char* ToString(MapInsertion m);
bool ParseMapInsertion(const std::string& text, MapInsertion* out);

struct OccupancyMapParams {
  double resolution_m = 0.10;  // voxel edge (the paper's 10 cm)
  double max_range_m = 20.0;   // insertion range: longer rays clear free space up to here only
  double prob_hit = 0.7;       // OctoMap's sensor model
  double prob_miss = 0.4;
  double clamp_min = 0.1192;  // OctoMap's default
  // Below OctoMap's 0.971: logit(0.88) < 5 |logit(prob_miss)|, so a voxel an obstacle has left
  // reads free after at most 5 rays through it, 0.5 s at 10 Hz (docs/decisions.md, "Ghosts").
  double clamp_max = 0.88;
  double occupancy_threshold = 0.5;
  // false: one free ray per return, to the point itself (octomap_server's insertScan); true:
  // OctoMap's discretized insertion, one ray per end voxel, to its centre. Discretized rays from
  // a hovering sensor leave voxels between them that no ray ever clears (test_map_ghosts.cc).
  bool discretize = false;
  MapInsertion insertion = MapInsertion::kFast;  // see the class comment

  // Empty when valid; otherwise one message per bad field, naming it.
  ValidationReport Validate() const;

  // Every field once (param_info.h); Validate() checks these ranges, then that
  // clamp_min < occupancy_threshold < clamp_max.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit({.name = "resolution_m",
              .unit = "m",
              .doc = "voxel edge (the paper's 10 cm)",
              .min = 0.01,
              .max = 2},
             &resolution_m);
    a->Visit({.name = "max_range_m",
              .unit = "m",
              .doc = "insertion range: longer rays clear "
                     "free space up to here only",
              .min = 0,
              .min_exclusive = true},
             &max_range_m);
    a->Visit({.name = "prob_hit",
              .unit = "",
              .doc = "OctoMap's sensor model: an end point",
              .min = 0.5,
              .max = 1,
              .min_exclusive = true,
              .max_exclusive = true},
             &prob_hit);
    a->Visit({.name = "prob_miss",
              .unit = "",
              .doc = "OctoMap's sensor model: a voxel a ray "
                     "passes",
              .min = 0,
              .max = 0.5,
              .min_exclusive = true,
              .max_exclusive = true},
             &prob_miss);
    a->Visit({.name = "clamp_min",
              .unit = "",
              .doc = "OctoMap's lower clamping threshold",
              .min = 0,
              .max = 0.5,
              .min_exclusive = true,
              .max_exclusive = true},
             &clamp_min);
    a->Visit({.name = "clamp_max",
              .unit = "",
              .doc = "OctoMap's upper clamping threshold (its default 0.971): how many "
                     "misses an occupied voxel takes to read free",
              .min = 0.5,
              .max = 1,
              .min_exclusive = true,
              .max_exclusive = true},
             &clamp_max);
    a->Visit({.name = "occupancy_threshold",
              .unit = "",
              .doc = "occupied at or above this "
                     "probability (between clamp_min and clamp_max)",
              .min = 0,
              .max = 1,
              .min_exclusive = true,
              .max_exclusive = true},
             &occupancy_threshold);
    a->Visit({.name = "discretize",
              .unit = "",
              .doc = "one free ray per end voxel, to its centre (OctoMap's discretized "
                     "insertion), rather than one per return"},
             &discretize);
    a->Visit({.name = "insertion",
              .unit = "",
              .doc = "not in the paper: fast (the block grid) "
                     "or octomap (insertPointCloud, the reference); the same map"},
             &insertion);
  }
};

template <>
struct EnumValues<MapInsertion> {
  static constexpr MapInsertion kAll[] = {MapInsertion::kFast, MapInsertion::kOctomap};
};

enum class Occupancy { kFree, kOccupied, kUnknown };

struct InsertStats {
  std::size_t inserted = 0;           // points that reached OctoMap
  std::size_t dropped_nonfinite = 0;  // NaN/inf coordinates (OctoMap's coordToKey is UB on them)
  std::size_t dropped_out_of_key_range = 0;  // beyond the tree's addressable cube
  std::size_t beyond_max_range = 0;          // inserted as free space only, up to max_range_m
};

// One occupied leaf of the map of record: a cube of cells x cells x cells voxels (1 for a voxel,
// a power of two where OctoMap pruned eight equal children into one), centred at center_W, edge
// size_m; its voxels have the keys [key_lo, key_lo + cells) on each axis.
struct OccupiedLeaf {
  Eigen::Vector3d center_W;
  double size_m = 0.0;
  octomap::OcTreeKey key_lo;
  int cells = 1;
};

// What a cast ray met first.
struct RayHit {
  enum class Kind { kNothing, kOccupied, kUnknown } kind = Kind::kNothing;
  double distance_m = 0.0;  // origin to the centre of the voxel met (valid unless kNothing)
  bool hit() const { return kind != Kind::kNothing; }
};

class OccupancyMap {
 public:
  // Throws std::invalid_argument when params.Validate() fails.
  explicit OccupancyMap(const OccupancyMapParams& params = {});
  OccupancyMap(const OccupancyMap&) = delete;
  OccupancyMap& operator=(const OccupancyMap&) = delete;
  OccupancyMap(OccupancyMap&&) noexcept;
  OccupancyMap& operator=(OccupancyMap&&) noexcept;
  ~OccupancyMap();

  // Inserts one scan: free space along each ray from the sensor origin, endpoints occupied.
  // Non-finite points and points outside the tree's key range are dropped and counted. A
  // non-finite X_WS inserts nothing (every point is counted as dropped_nonfinite).
  // hit_in_free, when not null, receives the voxels the scan marks occupied that were free at
  // the lower clamp before it (seen empty with full confidence), sorted by x, y, z key: where
  // something has moved into space seen empty (MotionTracker). Both insertion backends give the
  // same list.
  InsertStats InsertScan(const std::vector<Eigen::Vector3f>& points_S,
                         const Eigen::Isometry3d& X_WS,
                         std::vector<octomap::OcTreeKey>* hit_in_free = nullptr);

  // Occupancy of the voxel containing p_W (unknown for non-finite or out-of-range points).
  Occupancy occupancy(const Eigen::Vector3d& p_W) const;

  // Marks the voxel containing p_W as occupied / free with full confidence (clamped). Returns
  // false for non-finite or out-of-range points. For building maps from known geometry.
  bool SetOccupied(const Eigen::Vector3d& p_W);
  bool SetFree(const Eigen::Vector3d& p_W);

  // Marks free every *unknown* voxel whose centre lies in the vertical cylinder of radius_m
  // around axis_W between z_min_m and z_max_m (observed voxels keep their state). For space the
  // drone occupies or has flown through, which its sensor may never see. Returns the count.
  std::size_t MarkFreeIfUnknown(const Eigen::Vector3d& axis_W, double radius_m, double z_min_m,
                                double z_max_m);
  // The same cylinder, every voxel in it marked free, the occupied ones too (with full
  // confidence, as SetFree). For space known to be empty: the volume the drone's body occupies.
  // Returns the count of voxels that were not free before.
  std::size_t MarkFree(const Eigen::Vector3d& axis_W, double radius_m, double z_min_m,
                       double z_max_m);

  // Walks the voxels along the ray from origin_W in direction dir_W (need not be unit) and
  // returns the first occupied voxel, or the first unknown one when unknown_is_obstacle, whose
  // centre lies within max_length_m of the origin. The voxel containing the origin counts.
  // Non-finite input or a zero direction returns kNothing.
  RayHit CastRay(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W, double max_length_m,
                 bool unknown_is_obstacle) const;

  // The state of the voxel with this key: what CastRay reads (occupied at or above the
  // occupancy threshold; unknown where the tree holds no node). kFast reads the grid (no sync).
  Occupancy OccupancyAt(const octomap::OcTreeKey& key) const;

  // The log-odds the map holds for the voxel with this key (the tree's leaf value, also before
  // the tree is synced); false where unknown. kFast reads the grid, kOctomap the tree.
  bool LogOddsAt(const octomap::OcTreeKey& key, float* log_odds) const;

  // For fast readers (DWA-3D's dense beam cast): one bit per voxel of the key box
  // [lo, lo + size) on each axis, x fastest, then y, then z (bit i is bit i % 64 of word i / 64),
  // set where OccupancyAt() is kOccupied, or kUnknown when unknown_is_obstacle. Keys past the
  // tree's range read unknown. `bits` is resized to ceil(size_x size_y size_z / 64) words.
  void BlockedBits(const octomap::OcTreeKey& lo, const std::array<int, 3>& size,
                   bool unknown_is_obstacle, std::vector<std::uint64_t>* bits) const;

  // .bt stores occupancy only (binary); .ot stores the full tree. Both throw std::runtime_error
  // naming the file on failure; Load() keeps this map's insertion parameters. kFast: Load()
  // fills the grid from the tree's leaves (coarse leaves expanded) and throws std::runtime_error,
  // leaving the map as it was, when the file holds more than kMaxLoadedVoxels such voxels.
  void Save(const std::filesystem::path& path) const;
  void Load(const std::filesystem::path& path);
  static constexpr std::size_t kMaxLoadedVoxels = std::size_t{1} << 25;  // ~4.9 bytes each

  double resolution() const;
  std::size_t OccupiedVoxelCount() const;  // finest-level voxels (coarse leaves count all theirs)
  std::size_t KnownVoxelCount() const;     // finest-level voxels the tree knows
  // Calls visit() for every occupied leaf of the tree, in the tree's order, after bringing the
  // tree up to date (kFast: the voxels changed since the last read, under a lock, so concurrent
  // readers are safe while nobody inserts). For drawing and recording the map; Save() exports it.
  void ForEachOccupiedLeaf(const std::function<void(const OccupiedLeaf&)>& visit) const;

  // The key of the voxel containing p_W; false for non-finite points and points outside the
  // tree's key range. CenterOf() is the centre of the voxel with that key.
  bool KeyOf(const Eigen::Vector3d& p_W, octomap::OcTreeKey* key) const;
  Eigen::Vector3d CenterOf(const octomap::OcTreeKey& key) const;
  const OccupancyMapParams& params() const { return params_; }

 private:
  friend struct internal::OcTreeAccess;

  struct Mirror;  // the block grid, the scan scratch and the sync state (occupancy_map.cc)

  void ApplyParams();
  void SyncTree() const;  // kFast: dirty grid voxels -> tree
  void SetVoxel(const octomap::OcTreeKey& key, float log_odds);
  std::size_t MarkCylinderFree(const Eigen::Vector3d& axis_W, double radius_m, double z_min_m,
                               double z_max_m, bool occupied_too);
  void RebuildGrid();

  OccupancyMapParams params_;
  std::unique_ptr<octomap::OcTree> tree_;
  std::unique_ptr<Mirror> mirror_;
};

}  // namespace dwa3d
