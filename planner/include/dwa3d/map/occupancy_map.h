// OccupancyMap: an OctoMap occupancy tree built online from LiDAR scans.
//
// Frames: scans arrive in the sensor frame S with the sensor pose X_WS; everything else is in the
// world frame W. Units: metres. Not thread-safe: one thread inserts and queries (reads from
// several threads are safe while nobody inserts).
#pragma once

#include <octomap/OcTree.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace dwa3d {

struct OccupancyMapParams {
  double resolution_m = 0.10;  // voxel edge (the paper's 10 cm)
  double max_range_m = 20.0;   // insertion range: longer rays clear free space up to here only
  double prob_hit = 0.7;       // OctoMap's sensor model
  double prob_miss = 0.4;
  double clamp_min = 0.1192;  // OctoMap's default clamping thresholds
  double clamp_max = 0.971;
  double occupancy_threshold = 0.5;

  // Empty when valid; otherwise one message per bad field, naming it.
  std::vector<std::string> Validate() const;
};

enum class Occupancy { kFree, kOccupied, kUnknown };

struct InsertStats {
  std::size_t inserted = 0;           // points that reached OctoMap
  std::size_t dropped_nonfinite = 0;  // NaN/inf coordinates (OctoMap's coordToKey is UB on them)
  std::size_t dropped_out_of_key_range = 0;  // beyond the tree's addressable cube
  std::size_t beyond_max_range = 0;          // inserted as free space only, up to max_range_m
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
  InsertStats insertScan(const std::vector<Eigen::Vector3f>& points_S,
                         const Eigen::Isometry3d& X_WS);

  // Occupancy of the voxel containing p_W (unknown for non-finite or out-of-range points).
  Occupancy occupancy(const Eigen::Vector3d& p_W) const;

  // Marks the voxel containing p_W as occupied / free with full confidence (clamped). Returns
  // false for non-finite or out-of-range points. For building maps from known geometry.
  bool setOccupied(const Eigen::Vector3d& p_W);
  bool setFree(const Eigen::Vector3d& p_W);

  // Marks free every *unknown* voxel whose centre lies in the vertical cylinder of radius_m
  // around axis_W between z_min_m and z_max_m (observed voxels keep their state). For space the
  // drone occupies or has flown through, which its sensor may never see. Returns the count.
  std::size_t markFreeIfUnknown(const Eigen::Vector3d& axis_W, double radius_m, double z_min_m,
                                double z_max_m);

  // Walks the voxels along the ray from origin_W in direction dir_W (need not be unit) and
  // returns the first occupied voxel, or the first unknown one when unknown_is_obstacle, whose
  // centre lies within max_length_m of the origin. The voxel containing the origin counts.
  // Non-finite input or a zero direction returns kNothing.
  RayHit castRay(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W, double max_length_m,
                 bool unknown_is_obstacle) const;

  // The state of the voxel with this key: what castRay reads (occupied at or above the
  // occupancy threshold; unknown where the tree holds no node).
  Occupancy occupancyAt(const octomap::OcTreeKey& key) const;

  // For fast readers (DWA-3D's dense beam cast): one bit per voxel of the key box
  // [lo, lo + size) on each axis, x fastest, then y, then z (bit i is bit i % 64 of word i / 64),
  // set where occupancyAt() is kOccupied, or kUnknown when unknown_is_obstacle. Keys past the
  // tree's range read unknown. `bits` is resized to ceil(size_x size_y size_z / 64) words.
  void blockedBits(const octomap::OcTreeKey& lo, const std::array<int, 3>& size,
                   bool unknown_is_obstacle, std::vector<std::uint64_t>* bits) const;

  // .bt stores occupancy only (binary); .ot stores the full tree. Both throw std::runtime_error
  // naming the file on failure; load() keeps this map's insertion parameters.
  void save(const std::filesystem::path& path) const;
  void load(const std::filesystem::path& path);

  double resolution() const;
  std::size_t occupiedVoxelCount() const;
  const octomap::OcTree& tree() const { return *tree_; }
  const OccupancyMapParams& params() const { return params_; }

 private:
  bool keyFor(const Eigen::Vector3d& p_W, octomap::OcTreeKey* key) const;
  void applyParams();

  OccupancyMapParams params_;
  std::unique_ptr<octomap::OcTree> tree_;
};

}  // namespace dwa3d
