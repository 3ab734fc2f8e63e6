// The key of a point in W, for every caller of OcTree::coordToKeyChecked. OctoMap casts
// floor(coordinate / resolution) to int before it checks the range: a coordinate past about
// 2^31 voxels (or not finite) is undefined behaviour (UBSan's float-cast-overflow), so the
// magnitude is checked first. Points the tree can hold pass unchanged (|scaled| < 2^15).
#pragma once

#include <octomap/OcTree.h>

#include <Eigen/Core>
#include <cmath>

namespace dwa3d::map_internal {

// True when the scaled coordinate fits in an int with room to spare (NaN and inf fail).
inline bool ScaledCoordinateFitsInt(double resolution_factor, double coordinate) {
  return std::abs(resolution_factor * coordinate) < 1e9;
}

inline bool TreeKeyChecked(const octomap::OcTree& tree, const Eigen::Vector3d& p_W,
                           octomap::OcTreeKey* key) {
  const double factor = 1.0 / tree.getResolution();
  for (int i = 0; i < 3; ++i) {
    if (!ScaledCoordinateFitsInt(factor, p_W[i])) return false;
  }
  return tree.coordToKeyChecked(p_W.x(), p_W.y(), p_W.z(), *key);
}

}  // namespace dwa3d::map_internal
