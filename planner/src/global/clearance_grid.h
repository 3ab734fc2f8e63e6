// ClearanceGrid (internal): a dense copy of the occupancy map over the planning volume, aligned
// with the map's voxels, with the Euclidean distance from every cell centre to the nearest
// obstacle centre (Felzenszwalb & Huttenlocher's exact squared distance transform). It makes
// RRT*'s thousands of validity checks O(1) lookups instead of octree searches.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "dwa3d/map/occupancy_map.h"
#include "huge_pages.h"

namespace dwa3d::internal {

class ClearanceGrid {
 public:
  // Covers `bounds_W` padded by `pad_m` (so obstacles just outside the bounds still count).
  // Obstacles: occupied voxels, and unknown ones when unknown_is_obstacle. With `window_W`, only
  // the cells of the same lattice within it (and one more around it) are filled: a query there
  // answers as on the whole grid when every obstacle that could change its answer lies in the
  // window too (a clearance compared with m is the same when the window reaches m + res past the
  // point); a point outside the window answers as outside the grid.
  ClearanceGrid(const OccupancyMap& map, const Eigen::AlignedBox3d& bounds_W, double pad_m,
                bool unknown_is_obstacle, const Eigen::AlignedBox3d* window_W = nullptr);

  bool inside(const Eigen::Vector3d& p_W) const;
  // Cells outside the grid count as obstacles.
  bool blocked(const Eigen::Vector3d& p_W) const;
  // Distance from the centre of p_W's cell to the nearest obstacle centre (0 when blocked,
  // +inf when the grid holds no obstacle).
  double clearance(const Eigen::Vector3d& p_W) const;
  // True when no cell the segment passes through is blocked (exact voxel traversal).
  bool LineOfSight(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) const;
  // True when every point of the segment is at least `radius_m` from every obstacle centre:
  // samples at most res/4 apart, each cell's clearance minus the worst case offset of a point
  // within its cell (half the cell diagonal) and between samples (half the spacing).
  bool SweptSphereClear(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W,
                        double radius_m) const;
  // The check for a single point with the same margin.
  bool SphereClear(const Eigen::Vector3d& p_W, double radius_m) const;

  double resolution() const { return res_; }

 private:
  bool CellOf(const Eigen::Vector3d& p_W, Eigen::Vector3i* c) const;
  // Of a cell of the window (coordinates on the whole grid).
  std::size_t index(const Eigen::Vector3i& c) const {
    const Eigen::Vector3i w = c - w0_;
    return (static_cast<std::size_t>(w.z()) * static_cast<std::size_t>(wn_.y()) +
            static_cast<std::size_t>(w.y())) *
               static_cast<std::size_t>(wn_.x()) +
           static_cast<std::size_t>(w.x());
  }

  double res_;
  Eigen::Vector3d origin_W_;  // corner of cell (0, 0, 0)
  Eigen::Vector3i n_;
  Eigen::Vector3i w0_ = Eigen::Vector3i::Zero(), wn_ = Eigen::Vector3i::Zero();  // the window
  HugeVector<std::uint8_t> blocked_;
  HugeVector<float> clearance_m_;
};

}  // namespace dwa3d::internal
