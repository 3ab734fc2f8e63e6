// BlockedGrid: a dense, robot-centric mirror of an OccupancyMap's "blocked" voxels (occupied, or
// unknown when unknown_is_obstacle) over a key box, and OccupancyMap::castRay on it.
//
// castRay() here walks the same voxels in the same order with the same double arithmetic as
// OccupancyMap::castRay and returns the same distance, bit for bit: only the per-voxel lookup
// differs (one bit instead of an OcTree search). Voxels outside the box are read from the map
// (OccupancyMap::occupancyAt), so results never depend on the box, only the speed does.
//
// Frames: W. Units: metres. Ownership: refresh() keeps a pointer to the map, which must outlive
// the grid and must not change while the grid is read (refresh again after it changes).
// Thread safety: const members may be called from several threads at once.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "dwa3d/map/occupancy_map.h"

namespace dwa3d {

class BlockedGrid {
 public:
  // Mirrors the key box covering the world box [lo_W, hi_W] (clamped to the tree's key range and
  // to kMaxSide voxels a side; what is cut off is still read exactly, from the map) through
  // OccupancyMap::blockedBits. Non-finite corners leave the box empty (every read falls back).
  void refresh(const OccupancyMap& map, const Eigen::Vector3d& lo_W, const Eigen::Vector3d& hi_W,
               bool unknown_is_obstacle);

  // map.castRay(origin_W, dir_W, max_length_m, unknown_is_obstacle) as a distance: the hit's
  // distance_m, or -1 when it meets nothing. Needs a refresh() first.
  double castRay(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W,
                 double max_length_m) const {
    return walk<false>(origin_W, dir_W, max_length_m, 0.0);
  }

  // For a running minimum: castRay's value whenever that is < cut_m; otherwise castRay's value
  // or -1 (the walk stops once no voxel it has not reached can have its centre nearer than
  // cut_m). min(cut_m, result >= 0 ? result : cut_m) is therefore exactly what castRay gives.
  double castRayBelow(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W,
                      double max_length_m, double cut_m) const {
    return walk<true>(origin_W, dir_W, max_length_m, cut_m);
  }

  // Whether the voxel with this key is blocked (the box, or the map outside it).
  bool blocked(const octomap::OcTreeKey& key) const;

  const octomap::OcTreeKey& lo() const { return lo_; }
  const std::array<int, 3>& size() const { return size_; }  // voxels per axis (x, y, z)
  bool inBox(const octomap::OcTreeKey& key) const {
    return static_cast<unsigned>(key[0] - lo_[0]) < static_cast<unsigned>(size_[0]) &&
           static_cast<unsigned>(key[1] - lo_[1]) < static_cast<unsigned>(size_[1]) &&
           static_cast<unsigned>(key[2] - lo_[2]) < static_cast<unsigned>(size_[2]);
  }

  static constexpr int kMaxSide = 256;

 private:
  bool fallback(const octomap::OcTreeKey& key) const;
  template <bool kCut>
  double walk(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W, double max_length_m,
              double cut_m) const;

  const OccupancyMap* map_ = nullptr;
  const octomap::OcTree* tree_ = nullptr;
  bool unknown_is_obstacle_ = true;
  octomap::OcTreeKey lo_{0, 0, 0};
  std::array<int, 3> size_{0, 0, 0};
  std::vector<std::uint64_t> bits_;
  // A voxel's centre is within this of any point of it (half its diagonal), plus a margin far
  // above the walk's rounding: castRayBelow's stopping distance past the cut.
  double cut_slack_m_ = 0.0;
};

// The walk of OccupancyMap::castRay (planner/src/occupancy_map.cc), statement for statement,
// with the OcTree search replaced by a bit test and nothing computed for unblocked voxels (the
// reference computes their centre distance and discards it).
template <bool kCut>
inline double BlockedGrid::walk(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W,
                                double max_length_m, double cut_m) const {
  const double dir_norm = dir_W.norm();
  if (!origin_W.allFinite() || !dir_W.allFinite() || !std::isfinite(max_length_m) ||
      max_length_m < 0.0 || !(dir_norm > 0.0)) {
    return -1.0;
  }
  const Eigen::Vector3d dir = dir_W / dir_norm;
  const octomap::OcTree& tree = *tree_;
  octomap::OcTreeKey key;
  if (!tree.coordToKeyChecked(origin_W.x(), origin_W.y(), origin_W.z(), key)) {
    return unknown_is_obstacle_ ? 0.0 : -1.0;
  }
  const double res = tree.getResolution();
  int step[3];
  double t_max[3];
  double t_delta[3];
  for (int i = 0; i < 3; ++i) {
    const double centre = tree.keyToCoord(key[i]);
    if (dir[i] > 0.0) {
      step[i] = 1;
      t_max[i] = (centre + 0.5 * res - origin_W[i]) / dir[i];
      t_delta[i] = res / dir[i];
    } else if (dir[i] < 0.0) {
      step[i] = -1;
      t_max[i] = (centre - 0.5 * res - origin_W[i]) / dir[i];
      t_delta[i] = -res / dir[i];
    } else {
      step[i] = 0;
      t_max[i] = std::numeric_limits<double>::infinity();
      t_delta[i] = std::numeric_limits<double>::infinity();
    }
  }
  const double t_stop = max_length_m + res;
  double t_limit = t_stop;
  // Past t_limit every voxel's entry is beyond cut + half a diagonal: its centre is not nearer
  // than the cut, so it cannot lower a minimum that is already cut_m.
  if constexpr (kCut) t_limit = std::min(t_stop, cut_m + cut_slack_m_);
  const unsigned key_max = (1u << tree.getTreeDepth()) - 1u;

  // Box-relative coordinates and bit index; meaningful only while inside the box.
  int l[3] = {key[0] - lo_[0], key[1] - lo_[1], key[2] - lo_[2]};
  const std::ptrdiff_t stride[3] = {1, size_[0], static_cast<std::ptrdiff_t>(size_[0]) * size_[1]};
  std::ptrdiff_t idx = l[0] * stride[0] + l[1] * stride[1] + l[2] * stride[2];
  const std::ptrdiff_t istep[3] = {step[0] * stride[0], step[1] * stride[1], step[2] * stride[2]};
  const std::uint64_t* bits = bits_.data();

  // Every voxel the walk reads is entered at t <= t_limit, so it holds a point within t_limit of
  // the origin: at most `reach` voxels from the origin's on each axis. When that neighbourhood
  // lies in the box and off the tree's edges, no read falls back and the edge test never fires.
  const int reach = static_cast<int>(std::min(t_limit / res, 1e6)) + 2;
  bool unchecked = true;
  for (int i = 0; i < 3; ++i) {
    unchecked = unchecked && l[i] >= reach && l[i] + reach < size_[i] && key[i] >= reach &&
                static_cast<unsigned>(key[i] + reach) < key_max;
  }
  const auto blocked_at = [&](bool inside) {
    return inside ? ((bits[static_cast<std::size_t>(idx) >> 6] >> (idx & 63)) & 1u) != 0
                  : fallback(key);
  };
  const auto hit_at = [&](double* centre_dist) {
    const Eigen::Vector3d centre(tree.keyToCoord(key[0]), tree.keyToCoord(key[1]),
                                 tree.keyToCoord(key[2]));
    *centre_dist = (centre - origin_W).norm();
    return *centre_dist <= max_length_m;
  };
  // castRay's `t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2)`
  // without branches (the comparisons are as unpredictable as the ray's direction).
  const auto next_dim = [&t_max]() {
    const int c01 = t_max[0] < t_max[1], c02 = t_max[0] < t_max[2], c12 = t_max[1] < t_max[2];
    return 2 - 2 * (c01 & c02) - ((1 - c01) & c12);
  };

  double t_entry = 0.0;
  double centre_dist = 0.0;
  if (unchecked) {
    // The same walk on scalars: castRay's dim choice as masks (its comparisons are as
    // unpredictable as the ray's direction), t_max[dim] += t_delta[dim] as adding t_delta or
    // +0.0 (t_max is > 0 or +inf, which +0.0 leaves unchanged), the key rebuilt from the bit
    // index only at a blocked voxel.
    double tm0 = t_max[0], tm1 = t_max[1], tm2 = t_max[2];
    const double td0 = t_delta[0], td1 = t_delta[1], td2 = t_delta[2];
    const std::ptrdiff_t plane = stride[2];
    while (t_entry <= t_limit) {
      if (((bits[static_cast<std::size_t>(idx) >> 6] >> (idx & 63)) & 1u) != 0) {
        const std::ptrdiff_t lz = idx / plane, rem = idx % plane;
        key = octomap::OcTreeKey(static_cast<octomap::key_type>(lo_[0] + rem % size_[0]),
                                 static_cast<octomap::key_type>(lo_[1] + rem / size_[0]),
                                 static_cast<octomap::key_type>(lo_[2] + lz));
        if (hit_at(&centre_dist)) return centre_dist;
      }
      const bool c01 = tm0 < tm1, c02 = tm0 < tm2, c12 = tm1 < tm2;
      const bool s0 = c01 && c02;
      const bool s1 = !c01 && c12;
      t_entry = s0 ? tm0 : (s1 ? tm1 : tm2);
      idx += s0 ? istep[0] : (s1 ? istep[1] : istep[2]);
      tm0 += s0 ? td0 : 0.0;
      tm1 += s1 ? td1 : 0.0;
      tm2 += (!s0 && !s1) ? td2 : 0.0;
    }
    return -1.0;
  }
  const unsigned sx = static_cast<unsigned>(size_[0]), sy = static_cast<unsigned>(size_[1]),
                 sz = static_cast<unsigned>(size_[2]);
  while (t_entry <= t_limit) {
    const bool inside = static_cast<unsigned>(l[0]) < sx && static_cast<unsigned>(l[1]) < sy &&
                        static_cast<unsigned>(l[2]) < sz;
    if (blocked_at(inside) && hit_at(&centre_dist)) return centre_dist;
    const int dim = next_dim();
    if ((step[dim] < 0 && key[dim] == 0) || (step[dim] > 0 && key[dim] == key_max)) break;
    key[dim] = static_cast<octomap::key_type>(key[dim] + step[dim]);
    l[dim] += step[dim];
    idx += istep[dim];
    t_entry = t_max[dim];
    t_max[dim] += t_delta[dim];
  }
  return -1.0;
}

}  // namespace dwa3d
