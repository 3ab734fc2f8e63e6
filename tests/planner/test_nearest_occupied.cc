// NearestOccupied (planner/src/nearest_occupied.h), V_a's closest obstacle for DWA-3D's d_col:
// the same distance, bit for bit, as a scan of every voxel around the query point (the kept
// reference), on random maps at three resolutions.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "dwa3d/map/occupancy_map.h"
#include "nearest_occupied.h"

namespace dwa3d {
namespace {

// Every voxel whose centre lies within max_m of p_W, read one by one (OccupancyMap::occupancy).
double Reference(const OccupancyMap& map, const Eigen::Vector3d& p_W, double max_m) {
  octomap::OcTreeKey key;
  if (!map.KeyOf(p_W, &key)) return std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(std::ceil(max_m / map.resolution())) + 1;
  double best = max_m;
  for (int dx = -n; dx <= n; ++dx) {
    for (int dy = -n; dy <= n; ++dy) {
      for (int dz = -n; dz <= n; ++dz) {
        const octomap::OcTreeKey k(static_cast<octomap::key_type>(key[0] + dx),
                                   static_cast<octomap::key_type>(key[1] + dy),
                                   static_cast<octomap::key_type>(key[2] + dz));
        const Eigen::Vector3d c = map.CenterOf(k);
        if (map.occupancy(c) != Occupancy::kOccupied) continue;
        best = std::min(best, (c - p_W).norm());
      }
    }
  }
  return best < max_m ? best : std::numeric_limits<double>::infinity();
}

TEST(NearestOccupied, IsTheNearestOccupiedCentreAsAVoxelByVoxelScanFindsIt) {
  std::mt19937_64 rng(2512);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int found = 0, none = 0;
  for (int m = 0; m < 60; ++m) {
    const double res = m % 3 == 0 ? 0.05 : m % 3 == 1 ? 0.1 : 0.2;
    OccupancyMapParams mp;
    mp.resolution_m = res;
    OccupancyMap map(mp);
    const Eigen::Vector3d centre(4.0 * (u01(rng) - 0.5), 4.0 * (u01(rng) - 0.5), 1.0 + u01(rng));
    // Scattered voxels, some walls of them, some marked free again; unknown elsewhere.
    const double p_occ = 0.001 + 0.05 * u01(rng) * u01(rng);
    for (double x = -1.6; x <= 1.6; x += res) {
      for (double y = -1.6; y <= 1.6; y += res) {
        for (double z = -1.6; z <= 1.6; z += res) {
          const Eigen::Vector3d q = centre + Eigen::Vector3d(x, y, z);
          const bool wall = m % 4 == 0 && std::abs(x - 0.5) < 0.5 * res;
          if (wall || u01(rng) < p_occ) map.SetOccupied(q);
          if (u01(rng) < 0.01) map.SetFree(q);
        }
      }
    }
    const double radius = 1.5 * u01(rng);
    const internal::NearestOccupied nearest(map, centre, radius);
    for (int i = 0; i < 100; ++i) {
      // Queries whose reach lies within the radius, some at a voxel centre or on a boundary.
      const double max_m = (rng() % 10 == 0 ? 1.0 : u01(rng)) * radius;
      const double r = (radius - max_m) * u01(rng);
      Eigen::Vector3d dir(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5);
      if (dir.norm() < 1e-6) dir = Eigen::Vector3d::UnitX();
      Eigen::Vector3d p = centre + r * dir.normalized();
      if (rng() % 8 == 0)
        p = map.CenterOf([&] {
          octomap::OcTreeKey k;
          map.KeyOf(p, &k);
          return k;
        }());
      if ((p - centre).norm() + max_m > radius) continue;
      const double want = Reference(map, p, max_m);
      ASSERT_EQ(nearest.Distance(p, max_m), want) << "map " << m << " res " << res << " query " << i
                                                  << " p " << p.transpose() << " max " << max_m;
      found += std::isfinite(want);
      none += !std::isfinite(want);
    }
  }
  // Both outcomes, many times.
  EXPECT_GT(found, 1000);
  EXPECT_GT(none, 300);
}

TEST(NearestOccupied, KeepsNothingForABadCentreOrRadius) {
  OccupancyMap map;
  map.SetOccupied({0.05, 0.05, 1.05});
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d nan(std::nan(""), 0.0, 1.0);
  EXPECT_EQ(internal::NearestOccupied(map, nan, 1.0).size(), 0u);
  EXPECT_EQ(internal::NearestOccupied(map, {0, 0, 1}, -1.0).size(), 0u);
  EXPECT_EQ(internal::NearestOccupied(map, {0, 0, 1}, inf).size(), 0u);
  const internal::NearestOccupied one(map, {0.05, 0.05, 0.05}, 1.0);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_NEAR(one.Distance({0.05, 0.05, 0.05}, 1.01), 1.0, 1e-12);
  EXPECT_EQ(one.Distance({0.05, 0.05, 0.05}, 0.99), inf);  // beyond max_m
  // Any radius reads at most kMaxReach voxels each way: 12.7 m here.
  map.SetOccupied({10.05, 0.05, 1.05});
  map.SetOccupied({20.05, 0.05, 1.05});
  const internal::NearestOccupied far(map, {0.05, 0.05, 1.05}, 1e9);
  EXPECT_EQ(far.size(), 2u);  // itself and the one 10 m away
  EXPECT_NEAR(far.Distance({5.05, 0.05, 1.05}, 5.5), 5.0, 1e-9);
}

}  // namespace
}  // namespace dwa3d
