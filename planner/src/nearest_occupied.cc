#include "nearest_occupied.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace dwa3d::internal {

NearestOccupied::NearestOccupied(const OccupancyMap& map, const Eigen::Vector3d& centre_W,
                                 double radius_m)
    : centre_W_(centre_W) {
  octomap::OcTreeKey key;
  if (!std::isfinite(radius_m) || radius_m < 0.0 || !map.KeyOf(centre_W, &key)) return;
  // The key box around centre_W's voxel that holds every centre within radius_m, at most
  // kMaxReach voxels each way (and clamped to the tree's keys): bounded work for any radius.
  const long n = std::min<long>(
      static_cast<long>(std::ceil(std::min(radius_m, 1e6) / map.resolution())) + 1, kMaxReach);
  octomap::OcTreeKey lo;
  std::array<int, 3> size{};
  for (int i = 0; i < 3; ++i) {
    const long a = std::max(0L, static_cast<long>(key[i]) - n);
    const long b = std::min(65535L, static_cast<long>(key[i]) + n);
    lo[i] = static_cast<octomap::key_type>(a);
    size[i] = static_cast<int>(b - a + 1);
  }
  std::vector<std::uint64_t> bits;
  map.BlockedBits(lo, size, /*unknown_is_obstacle=*/false, &bits);
  std::size_t i = 0;
  for (int z = 0; z < size[2]; ++z) {
    for (int y = 0; y < size[1]; ++y) {
      for (int x = 0; x < size[0]; ++x, ++i) {
        if (((bits[i >> 6] >> (i & 63)) & 1u) == 0) continue;
        const octomap::OcTreeKey k(static_cast<octomap::key_type>(lo[0] + x),
                                   static_cast<octomap::key_type>(lo[1] + y),
                                   static_cast<octomap::key_type>(lo[2] + z));
        const Eigen::Vector3d c = map.CenterOf(k);
        const double r = (c - centre_W).norm();
        if (r <= radius_m) kept_.push_back({r, c});
      }
    }
  }
  std::sort(kept_.begin(), kept_.end(),
            [](const Kept& a, const Kept& b) { return a.radius_m < b.radius_m; });
}

double NearestOccupied::Distance(const Eigen::Vector3d& p_W, double max_m) const {
  // |c - p| >= | |c - centre| - |p - centre| |: centres that far cannot beat the best so far.
  // Squared distances compare as the distances do, and the root of the least is the least root.
  const double r0 = (p_W - centre_W_).norm();
  double best = max_m, best2 = max_m * max_m;
  for (const Kept& k : kept_) {
    if (k.radius_m - r0 >= best) break;  // and every one after it
    if (r0 - k.radius_m >= best) continue;
    const double d2 = (k.centre_W - p_W).squaredNorm();
    if (d2 < best2) {
      best2 = d2;
      best = std::sqrt(d2);
    }
  }
  return best < max_m ? best : std::numeric_limits<double>::infinity();
}

}  // namespace dwa3d::internal
