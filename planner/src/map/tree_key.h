// The key of a point in W, for every caller of OcTree::coordToKeyChecked. OctoMap casts
// floor(coordinate / resolution) to int before it checks the range: a coordinate past about
// 2^31 voxels (or not finite) is undefined behaviour (UBSan's float-cast-overflow), so the
// magnitude is checked first. Points the tree can hold pass unchanged (|scaled| < 2^15).
#pragma once

#include <octomap/OcTree.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <vector>

namespace dwa3d::map_internal {

// True when the scaled coordinate fits in an int with room to spare (NaN and inf fail).
inline bool ScaledCoordinateFitsInt(double resolution_factor, double coordinate) {
  return std::abs(resolution_factor * coordinate) < 1e9;
}

inline constexpr int kTreeMaxVal = 32768;  // OcTree's tree_max_val (its depth is always 16)

// (int) floor(x) for |x| < 2^31: the truncation, one less where it rounded up. Equal to the
// library's floor, without its emulation on CPUs before SSE4.1 (the build's baseline).
inline int FloorToInt(double x) {
  const int t = static_cast<int>(x);
  return t - static_cast<int>(static_cast<double>(t) > x);
}

// OcTreeBaseImpl::coordToKeyChecked(double, key_type&), inline, the magnitude checked first.
inline bool CoordToKeyChecked(double resolution_factor, double coordinate, octomap::key_type* key) {
  if (!ScaledCoordinateFitsInt(resolution_factor, coordinate)) return false;
  const int scaled = FloorToInt(resolution_factor * coordinate) + kTreeMaxVal;
  if (scaled >= 0 && static_cast<unsigned>(scaled) < 2u * kTreeMaxVal) {
    *key = static_cast<octomap::key_type>(scaled);
    return true;
  }
  return false;
}

// Whether coordToKeyChecked(x, y, z, key) succeeds, without the key: floor(f c) lies in
// [-tree_max_val, tree_max_val) exactly when f c does (NaN fails). `factor` is the tree's
// 1. / resolution.
inline bool TreeKeyInRange(double factor, const Eigen::Vector3d& p_W) {
  bool in = true;
  for (int i = 0; i < 3; ++i) {
    const double scaled = factor * p_W[i];
    in &= scaled >= -kTreeMaxVal && scaled < kTreeMaxVal;
  }
  return in;
}

// OccupancyMap::InsertScan's reading of a scan's points (the OctoMap path, and the reference of
// the fast path's CloudToWorld): each finite point to X_WS * p_S in Eigen's arithmetic, visit(p_W)
// in order where its key is in range; the points not finite and those out of range counted.
template <class Visit>
void ForEachPointInW(const std::vector<Eigen::Vector3f>& points_S, const Eigen::Isometry3d& X_WS,
                     double key_factor, std::size_t* nonfinite, std::size_t* out_of_key_range,
                     Visit&& visit) {
  for (const Eigen::Vector3f& p_S : points_S) {
    if (!p_S.allFinite()) {
      ++*nonfinite;
      continue;
    }
    const Eigen::Vector3d p_W = X_WS * p_S.cast<double>();
    if (!TreeKeyInRange(key_factor, p_W)) {
      ++*out_of_key_range;
      continue;
    }
    visit(p_W);
  }
}

// OcTreeBaseImpl::coordToKeyChecked(x, y, z, key); resolution_factor is 1. / resolution, as
// OcTreeBaseImpl::setResolution computes it.
inline bool TreeKeyChecked(const octomap::OcTree& tree, const Eigen::Vector3d& p_W,
                           octomap::OcTreeKey* key) {
  const double factor = 1.0 / tree.getResolution();
  for (int i = 0; i < 3; ++i) {
    if (!CoordToKeyChecked(factor, p_W[i], &(*key)[i])) return false;
  }
  return true;
}

}  // namespace dwa3d::map_internal
