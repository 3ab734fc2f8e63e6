#include "dwa3d/map/blocked_grid.h"

#include <algorithm>

namespace dwa3d {
namespace {

// The key of coordinate c, clamped into [0, 2 tree_max_val): OctoMap's coordToKey (floor(c / res)
// + tree_max_val) on a coordinate clamped first, so that the int conversion cannot overflow.
long ClampedKey(double c, double res, long half) {
  const double limit = static_cast<double>(half + 1) * res;
  const double cc = std::clamp(c, -limit, limit);
  const long k = static_cast<long>(std::floor(cc / res)) + half;
  return std::clamp(k, 0L, 2 * half - 1);
}

}  // namespace

void BlockedGrid::refresh(const OccupancyMap& map, const Eigen::Vector3d& lo_W,
                          const Eigen::Vector3d& hi_W, bool unknown_is_obstacle) {
  map_ = &map;
  tree_ = &map.tree();
  unknown_is_obstacle_ = unknown_is_obstacle;
  const double res = tree_->getResolution();
  cut_slack_m_ = 0.5 * std::sqrt(3.0) * res + 1e-6;
  size_ = {0, 0, 0};
  lo_ = octomap::OcTreeKey(0, 0, 0);
  if (lo_W.allFinite() && hi_W.allFinite()) {
    const long half = 1L << (tree_->getTreeDepth() - 1);
    for (int i = 0; i < 3; ++i) {
      const long a = ClampedKey(std::min(lo_W[i], hi_W[i]), res, half);
      const long b = ClampedKey(std::max(lo_W[i], hi_W[i]), res, half);
      lo_[i] = static_cast<octomap::key_type>(a);
      size_[i] = static_cast<int>(std::min<long>(b - a + 1, kMaxSide));
    }
  }
  map.blockedBits(lo_, size_, unknown_is_obstacle, &bits_);
}

bool BlockedGrid::fallback(const octomap::OcTreeKey& key) const {
  const Occupancy o = map_->occupancyAt(key);
  return o == Occupancy::kOccupied || (o == Occupancy::kUnknown && unknown_is_obstacle_);
}

bool BlockedGrid::blocked(const octomap::OcTreeKey& key) const {
  if (!inBox(key)) return fallback(key);
  const std::size_t i =
      static_cast<std::size_t>(key[0] - lo_[0]) +
      static_cast<std::size_t>(size_[0]) * (static_cast<std::size_t>(key[1] - lo_[1]) +
                                            static_cast<std::size_t>(size_[1]) * (key[2] - lo_[2]));
  return ((bits_[i >> 6] >> (i & 63)) & 1u) != 0;
}

}  // namespace dwa3d
