// NearestOccupied: the occupied voxels around a point, for V_a's closest obstacle (DWA-3D's
// d_col, Dwa3dParams::d_col_nearest). Private to the planner (dwa3d.cc); its tests hold it to a
// voxel-by-voxel scan of the map.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "dwa3d/map/occupancy_map.h"

namespace dwa3d::internal {

class NearestOccupied {
 public:
  // Voxels read each way from centre_W's: 12.7 m at 0.1 m, far beyond any braking distance
  // but absurd parameters' (which would otherwise read gigabytes a cycle).
  static constexpr long kMaxReach = 127;

  // The centres of the occupied voxels (OccupancyMap::BlockedBits without unknown space) within
  // radius_m of centre_W and at most kMaxReach voxels from its voxel on each axis; none for a
  // centre outside the tree or a radius that is negative or not finite. A copy: the map may
  // change afterwards.
  NearestOccupied(const OccupancyMap& map, const Eigen::Vector3d& centre_W, double radius_m);

  // The distance from p_W to the nearest centre kept, when it is below max_m; +inf otherwise.
  // Exact (the least of the same doubles, whatever the order) for every p_W and max_m with
  // |p_W - centre_W| + max_m <= min(radius_m, (kMaxReach - 1) resolution). Thread safety: const.
  double Distance(const Eigen::Vector3d& p_W, double max_m) const;

  std::size_t size() const { return kept_.size(); }

 private:
  struct Kept {
    double radius_m;  // |centre_W - centre_W_|
    Eigen::Vector3d centre_W;
  };
  Eigen::Vector3d centre_W_;
  std::vector<Kept> kept_;  // nearest to centre_W_ first
};

}  // namespace dwa3d::internal
