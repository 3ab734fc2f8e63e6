// The global planner's ClearanceGrid against a brute force: every cell's obstacle state read
// voxel by voxel from the map, and its clearance as the least distance to any obstacle cell,
// on random maps (inside the tree's key range, where the grid copies the map's bitset, and at
// its edge, where it reads cell by cell).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "global/clearance_grid.h"

namespace dwa3d::internal {
namespace {

TEST(ClearanceGrid, EveryCellMatchesABruteForceOnRandomMaps) {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int obstacles = 0, finite = 0;
  for (int m = 0; m < 12; ++m) {
    const double res = m % 2 ? 0.1 : 0.2;
    OccupancyMapParams mp;
    mp.resolution_m = res;
    OccupancyMap map(mp);
    // At m % 4 == 3 the bounds reach past the tree's lowest key (-3276.8 m at 0.1 m).
    const Eigen::Vector3d lo = m % 4 == 3 ? Eigen::Vector3d(-32768.0 * res + res, -1.0, 0.0)
                                          : Eigen::Vector3d(10.0 * u01(rng) - 5.0, -1.0, 0.0);
    const Eigen::Vector3d size(14 * res, 11 * res, 9 * res);
    const double p_occ = 0.01 + 0.05 * u01(rng), p_free = 0.5 + 0.4 * u01(rng);
    for (double z = lo.z() - 3 * res; z < lo.z() + size.z() + 3 * res; z += res) {
      for (double y = lo.y() - 3 * res; y < lo.y() + size.y() + 3 * res; y += res) {
        for (double x = lo.x() - 3 * res; x < lo.x() + size.x() + 3 * res; x += res) {
          const Eigen::Vector3d p(x + 0.5 * res, y + 0.5 * res, z + 0.5 * res);
          const double r = u01(rng);
          if (r < p_occ) {
            map.SetOccupied(p);
          } else if (r < p_free) {
            map.SetFree(p);
          }
        }
      }
    }
    for (const bool unknown_is_obstacle : {false, true}) {
      const Eigen::AlignedBox3d bounds(lo, lo + size);
      const double pad = 2 * res;
      const ClearanceGrid grid(map, bounds, pad, unknown_is_obstacle);
      // The cells: the padded bounds on the voxel lattice, as the grid lays them out.
      const Eigen::Vector3d g0 = ((lo.array() - pad) / res).floor() * res;
      const Eigen::Vector3d g1 = ((lo + size).array() + pad) / res;
      const Eigen::Vector3i n = ((g1.array().ceil() * res - g0.array()) / res).round().cast<int>();
      std::vector<Eigen::Vector3d> centres, blocked;
      for (int z = 0; z < n.z(); ++z) {
        for (int y = 0; y < n.y(); ++y) {
          for (int x = 0; x < n.x(); ++x) {
            const Eigen::Vector3d c = g0 + (Eigen::Vector3d(x, y, z).array() + 0.5).matrix() * res;
            const Occupancy o = map.occupancy(c);
            centres.push_back(c);
            if (o == Occupancy::kOccupied || (unknown_is_obstacle && o == Occupancy::kUnknown)) {
              blocked.push_back(c);
            }
          }
        }
      }
      for (const Eigen::Vector3d& c : centres) {
        double best = std::numeric_limits<double>::infinity();
        for (const Eigen::Vector3d& b : blocked) {
          const Eigen::Vector3d d = ((c - b) / res).array().round();
          best = std::min(best, d.squaredNorm());
        }
        const double want = std::isinf(best) ? best : static_cast<float>(std::sqrt(best) * res);
        ASSERT_TRUE(grid.inside(c));
        ASSERT_EQ(grid.blocked(c), best == 0.0) << "map " << m << " at " << c.transpose();
        ASSERT_EQ(grid.clearance(c), want) << "map " << m << " at " << c.transpose();
        finite += std::isfinite(want) && want > 0.0;
      }
      obstacles += static_cast<int>(blocked.size());
    }
  }
  EXPECT_GT(obstacles, 100);
  EXPECT_GT(finite, 1000);
}

// Long lines with few obstacles (long lower envelopes, intersections far from the cells, equal
// distances from several obstacles on the symmetric lattice), and a grid with none at all.
TEST(ClearanceGrid, LongSparseLinesAndAnEmptyGridMatchABruteForce) {
  std::mt19937_64 rng(7);
  const double res = 0.1;
  for (int m = 0; m < 6; ++m) {
    OccupancyMapParams mp;
    mp.resolution_m = res;
    OccupancyMap map(mp);
    const Eigen::Vector3d lo(-3.0, -1.0, 0.0);
    const Eigen::Vector3i n(90 - 10 * m, 12 + m, 6 + m);  // before the padding
    const int obstacles = m == 5 ? 0 : 1 + 3 * m;
    std::uniform_int_distribution<int> ux(0, n.x() - 1), uy(0, n.y() - 1), uz(0, n.z() - 1);
    std::vector<Eigen::Vector3i> cells;
    for (int i = 0; i < obstacles; ++i) {
      // Pairs mirrored about a cell centre give equal distances (ties) between them.
      const Eigen::Vector3i c(ux(rng), uy(rng), uz(rng));
      cells.push_back(c);
      if (i % 2 == 1) cells.push_back(Eigen::Vector3i(n.x() - 1 - c.x(), c.y(), c.z()));
    }
    for (const Eigen::Vector3i& c : cells) {
      map.SetOccupied(lo + (c.cast<double>().array() + 0.5).matrix() * res);
    }
    const Eigen::AlignedBox3d bounds(lo, lo + n.cast<double>() * res);
    const ClearanceGrid grid(map, bounds, 0.0, /*unknown_is_obstacle=*/false);
    for (int z = 0; z < n.z(); ++z) {
      for (int y = 0; y < n.y(); ++y) {
        for (int x = 0; x < n.x(); ++x) {
          double best = std::numeric_limits<double>::infinity();
          for (const Eigen::Vector3i& c : cells) {
            best = std::min(best, (Eigen::Vector3i(x, y, z) - c).cast<double>().squaredNorm());
          }
          const double want = std::isinf(best) ? best : static_cast<float>(std::sqrt(best) * res);
          const Eigen::Vector3d p = lo + (Eigen::Vector3d(x, y, z).array() + 0.5).matrix() * res;
          ASSERT_EQ(grid.clearance(p), want)
              << "map " << m << " cell " << x << " " << y << " " << z;
        }
      }
    }
  }
}

// A window of the grid answers every check of a motion as the whole grid does when it reaches the
// checks' radius plus 4 cells past the motion (GlobalPlanner::PathValid's windows): random maps at
// two resolutions, random segments (short and long, level and steep, some leaving the grid),
// random radii; and each clearance the same wherever it is below the radius plus a cell.
TEST(ClearanceGrid, AWindowAnswersAMotionsChecksAsTheWholeGrid) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int compared = 0, clear = 0, not_clear = 0;
  for (int m = 0; m < 8; ++m) {
    const double res = m % 2 ? 0.1 : 0.2;
    OccupancyMapParams mp;
    mp.resolution_m = res;
    OccupancyMap map(mp);
    const Eigen::Vector3d lo(-2.0, -1.5, 0.0), size(4.0, 3.0, 2.0);
    for (int i = 0; i < 60; ++i) {
      const Eigen::Vector3d p =
          lo + size.cwiseProduct(Eigen::Vector3d(u01(rng), u01(rng), u01(rng)));
      map.SetOccupied(p);
    }
    for (double z = lo.z(); z < lo.z() + size.z(); z += res) {
      for (double y = lo.y(); y < lo.y() + size.y(); y += res) {
        for (double x = lo.x(); x < lo.x() + size.x(); x += res) {
          if (u01(rng) < 0.7)
            map.SetFree(Eigen::Vector3d(x, y, z) + Eigen::Vector3d::Constant(0.5 * res));
        }
      }
    }
    const Eigen::AlignedBox3d bounds(lo, lo + size);
    for (const bool unknown_is_obstacle : {false, true}) {
      const ClearanceGrid whole(map, bounds, 0.3, unknown_is_obstacle);
      for (int k = 0; k < 150; ++k) {
        const double r = 0.1 + 0.5 * u01(rng);
        auto point = [&] {  // a little past the bounds now and then
          return Eigen::Vector3d(lo +
                                 (size + Eigen::Vector3d::Constant(0.6))
                                     .cwiseProduct(Eigen::Vector3d(u01(rng), u01(rng), u01(rng))) -
                                 Eigen::Vector3d::Constant(0.3));
        };
        const Eigen::Vector3d a = point();
        const Eigen::Vector3d b = k % 3 == 0 ? a + 0.3 * (point() - a) : point();
        Eigen::AlignedBox3d window(a.cwiseMin(b), a.cwiseMax(b));
        window.min().array() -= r + 4.0 * res;
        window.max().array() += r + 4.0 * res;
        const ClearanceGrid part(map, bounds, 0.3, unknown_is_obstacle, &window);
        const bool swept = whole.SweptSphereClear(a, b, r);
        ASSERT_EQ(part.SweptSphereClear(a, b, r), swept) << m << " " << k;
        ASSERT_EQ(part.LineOfSight(a, b), whole.LineOfSight(a, b)) << m << " " << k;
        ASSERT_EQ(part.SphereClear(a, r), whole.SphereClear(a, r)) << m << " " << k;
        ASSERT_EQ(part.SphereClear(b, r), whole.SphereClear(b, r)) << m << " " << k;
        ASSERT_EQ(part.blocked(a), whole.blocked(a)) << m << " " << k;
        ASSERT_EQ(part.inside(b), whole.inside(b)) << m << " " << k;
        for (int i = 0; i <= 20; ++i) {
          const Eigen::Vector3d p = a + (b - a) * (i / 20.0);
          if (whole.clearance(p) < r + res) {
            ASSERT_EQ(part.clearance(p), whole.clearance(p));
          }
        }
        ++compared;
        (swept ? clear : not_clear) += 1;
      }
    }
  }
  EXPECT_EQ(compared, 8 * 2 * 150);
  EXPECT_GT(clear, 200);
  EXPECT_GT(not_clear, 200);
}

}  // namespace
}  // namespace dwa3d::internal
