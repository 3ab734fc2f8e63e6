// The dense cast backend (BlockedGrid, CastBackend::kDense) against its reference
// (OccupancyMap::CastRay, CastBackend::kOctomap): single rays bit for bit, with cuts and with
// boxes that do not hold the ray, and whole planning cycles over random maps, poses, velocities
// and parameters, whose Decision and every Evaluation record must be identical.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "dwa3d/local/dwa3d.h"
#include "dwa3d/map/blocked_grid.h"
#include "dwa3d/map/octree_access.h"
#include "dwa3d/navigator.h"
#include "dwa3d/test/box_scene.h"
#include "dwa3d/test/constants.h"

namespace dwa3d {
namespace {

using dwa3d::testing::kDeg;
using dwa3d::testing::kPi;

double RefCast(const OccupancyMap& map, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
               double len, bool unknown_blocks) {
  const RayHit hit = map.CastRay(o, d, len, unknown_blocks);
  return hit.hit() ? hit.distance_m : -1.0;
}

// A random map around centre_W: `kind` picks dense clutter, walls, sparse points, an unknown
// world with a free bubble, or nothing at all. Voxels are set by key, so every state is exact.
struct RandomMap {
  std::unique_ptr<OccupancyMap> map;
  std::string kind;
};

RandomMap MakeRandomMap(std::mt19937_64& rng, double res, const Eigen::Vector3d& centre_W,
                        int half_side) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  OccupancyMapParams mp;
  mp.resolution_m = res;
  RandomMap out;
  out.map = std::make_unique<OccupancyMap>(mp);
  OccupancyMap& map = *out.map;
  const octomap::OcTree& tree = internal::SyncedTree(map);
  const octomap::OcTreeKey c = tree.coordToKey(centre_W.x(), centre_W.y(), centre_W.z());
  const auto centre_of = [&tree](int kx, int ky, int kz) {
    return Eigen::Vector3d(tree.keyToCoord(static_cast<octomap::key_type>(kx)),
                           tree.keyToCoord(static_cast<octomap::key_type>(ky)),
                           tree.keyToCoord(static_cast<octomap::key_type>(kz)));
  };
  const int kind = static_cast<int>(rng() % 5);
  const double p_occ = 0.002 + 0.12 * u01(rng) * u01(rng);
  const double p_unknown = kind == 0 ? 0.25 * u01(rng) * u01(rng) : 0.01 * u01(rng);
  // Walls: planes through random points near the centre, random normals (axis-aligned half of
  // the time), half a voxel thick.
  struct Plane {
    Eigen::Vector3d n, p;
  };
  std::vector<Plane> planes;
  const int n_planes = kind == 1 ? 1 + static_cast<int>(rng() % 3) : 0;
  for (int i = 0; i < n_planes; ++i) {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    if (rng() % 2) {
      n[static_cast<int>(rng() % 3)] = 1.0;
    } else {
      n = Eigen::Vector3d(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5).normalized();
    }
    const Eigen::Vector3d p =
        centre_W +
        half_side * res * Eigen::Vector3d(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5);
    planes.push_back({n, p});
  }
  const int bubble = std::max(2, half_side / 2);
  for (int dz = -half_side; dz <= half_side; ++dz) {
    for (int dy = -half_side; dy <= half_side; ++dy) {
      for (int dx = -half_side; dx <= half_side; ++dx) {
        const int kx = c[0] + dx, ky = c[1] + dy, kz = c[2] + dz;
        const Eigen::Vector3d p = centre_of(kx, ky, kz);
        const double r = u01(rng);
        switch (kind) {
          case 0:  // dense clutter
            if (r < p_occ * 3.0) {
              map.SetOccupied(p);
            } else if (r > p_unknown) {
              map.SetFree(p);
            }
            break;
          case 1: {  // walls
            bool wall = false;
            for (const Plane& pl : planes) wall = wall || std::abs(pl.n.dot(p - pl.p)) < 0.5 * res;
            if (wall && r > 0.05) {
              map.SetOccupied(p);
            } else if (r > p_unknown) {
              map.SetFree(p);
            }
            break;
          }
          case 2:  // sparse points
            if (r < p_occ * 0.2) {
              map.SetOccupied(p);
            } else if (r > p_unknown) {
              map.SetFree(p);
            }
            break;
          case 3:  // unknown world, a free bubble with a few obstacles
            if (std::abs(dx) <= bubble && std::abs(dy) <= bubble && std::abs(dz) <= bubble) {
              if (r < p_occ) {
                map.SetOccupied(p);
              } else {
                map.SetFree(p);
              }
            }
            break;
          default:  // nothing known
            break;
        }
      }
    }
  }
  static const char* const kNames[] = {"clutter", "walls", "sparse", "bubble", "empty"};
  out.kind = kNames[kind];
  return out;
}

// A coordinate near x, sometimes exactly on a voxel border or centre.
double Snap(std::mt19937_64& rng, double x, double res) {
  switch (rng() % 4) {
    case 0:
      return std::round(x / res) * res;  // border
    case 1:
      return (std::floor(x / res) + 0.5) * res;  // centre
    default:
      return x;
  }
}

Eigen::Vector3d RandomDir(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Vector3d d(u(rng), u(rng), u(rng));
  switch (rng() % 6) {
    case 0:  // an axis
      d = Eigen::Vector3d::Zero();
      d[static_cast<int>(rng() % 3)] = rng() % 2 ? 1.0 : -1.0;
      break;
    case 1:  // in a coordinate plane
      d[static_cast<int>(rng() % 3)] = 0.0;
      break;
    case 2:  // a diagonal
      d = Eigen::Vector3d(rng() % 2 ? 1.0 : -1.0, rng() % 2 ? 1.0 : -1.0, rng() % 2 ? 1.0 : -1.0);
      break;
    default:
      break;
  }
  if (rng() % 3 == 0) d *= 0.1 + 3.0 * std::abs(u(rng));  // not unit
  return d;
}

TEST(DenseCast, SingleRaysMatchCastRayBitForBit) {
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double resolutions[] = {0.05, 0.1, 0.15, 0.2, 0.3};
  int hits = 0, rays = 0;
  for (int m = 0; m < 40; ++m) {
    const double res = resolutions[m % 5];
    const Eigen::Vector3d centre(20.0 * (u01(rng) - 0.5), 20.0 * (u01(rng) - 0.5),
                                 20.0 * (u01(rng) - 0.5));
    const RandomMap rm = MakeRandomMap(rng, res, centre, 10);
    for (bool unknown_blocks : {true, false}) {
      BlockedGrid grid;
      const double half = 10 * res;
      grid.Refresh(*rm.map, centre.array() - half, centre.array() + half, unknown_blocks);
      for (int i = 0; i < 300; ++i) {
        Eigen::Vector3d o =
            centre + 1.2 * half * Eigen::Vector3d(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5);
        for (int k = 0; k < 3; ++k) o[k] = Snap(rng, o[k], res);
        const Eigen::Vector3d d = RandomDir(rng);
        const double len = rng() % 10 == 0 ? 0.0 : 2.0 * half * u01(rng);
        const double ref = RefCast(*rm.map, o, d, len, unknown_blocks);
        ASSERT_EQ(grid.CastRay(o, d, len), ref)
            << rm.kind << " res " << res << " o " << o.transpose() << " d " << d.transpose()
            << " len " << len;
        const double cut = (len + res) * u01(rng);
        const double below = grid.CastRayBelow(o, d, len, cut);
        if (ref >= 0.0 && ref < cut) {
          ASSERT_EQ(below, ref) << "cut " << cut;
        } else {
          ASSERT_TRUE(below == -1.0 || below == ref) << "cut " << cut << " " << below;
        }
        // With the free space around a nearby point (as Plan() gives each beam origin).
        const Eigen::Vector3d near = o + 0.3 * res * Eigen::Vector3d(u01(rng), u01(rng), u01(rng));
        const BlockedGrid::Origin with_clearance =
            grid.origin(o, grid.clearance(near, 2.0 * half) - (o - near).norm());
        ASSERT_EQ(grid.CastRayBelow(with_clearance, d, len, 1e9), ref);
        const double below_clear = grid.CastRayBelow(with_clearance, d, len, cut);
        ASSERT_TRUE(below_clear == (ref >= 0.0 && ref < cut ? ref : below_clear) &&
                    (below_clear == -1.0 || below_clear == ref));
        if (ref >= 0.0) {
          // The tightest cuts: just above the hit (a grazed voxel is entered up to ~0.7 voxel
          // past its centre's distance), and exactly at it (nothing to find below).
          ASSERT_EQ(grid.CastRayBelow(o, d, len, std::nextafter(ref, 1e9)), ref)
              << rm.kind << " res " << res << " o " << o.transpose() << " d " << d.transpose()
              << " len " << len;
          const double at = grid.CastRayBelow(o, d, len, ref);
          ASSERT_TRUE(at == -1.0 || at == ref);
        }
        ++rays;
        hits += ref >= 0.0;
      }
    }
  }
  EXPECT_GT(hits, rays / 10);  // the maps do block rays
  EXPECT_LT(hits, rays - rays / 10);
}

// Rays that stay in the box are first tested against the blocked voxels dilated around points
// sampled along them (BlockedGrid::ProvenClear), and only walked where that cannot rule a hit
// out. Rays aimed within 1.5 voxels of one or two isolated blocked voxels graze their faces,
// edges and corners, between the samples too: wherever the dilation or the sampling were short
// of the bound, a grazing ray would be said to miss a voxel that its walk enters.
TEST(DenseCast, RaysGrazingIsolatedVoxelsMatchCastRayBitForBit) {
  std::mt19937_64 rng(20261223);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int hits = 0, rays = 0;
  for (int m = 0; m < 24; ++m) {
    const double res = m % 3 == 0 ? 0.05 : (m % 3 == 1 ? 0.1 : 0.2);
    OccupancyMapParams mp;
    mp.resolution_m = res;
    OccupancyMap map(mp);
    const Eigen::Vector3d centre(10.0 * (u01(rng) - 0.5), 10.0 * (u01(rng) - 0.5), u01(rng));
    const octomap::OcTree& tree = internal::SyncedTree(map);
    std::vector<Eigen::Vector3d> blocked;
    const int n_blocked = 1 + static_cast<int>(rng() % 2);
    for (int b = 0; b < n_blocked; ++b) {
      const Eigen::Vector3d p = centre + 3.0 * res * Eigen::Vector3d(u01(rng), u01(rng), u01(rng));
      const octomap::OcTreeKey k = tree.coordToKey(p.x(), p.y(), p.z());
      blocked.emplace_back(tree.keyToCoord(k[0]), tree.keyToCoord(k[1]), tree.keyToCoord(k[2]));
      map.SetOccupied(blocked.back());
    }
    BlockedGrid grid;
    const double half = 40 * res;  // every walk below stays in the box
    grid.Refresh(map, centre.array() - half, centre.array() + half, /*unknown_is_obstacle=*/false);
    for (int i = 0; i < 4000; ++i) {
      const Eigen::Vector3d& target_voxel = blocked[rng() % blocked.size()];
      const Eigen::Vector3d target =
          target_voxel +
          1.5 * res *
              Eigen::Vector3d(2.0 * u01(rng) - 1.0, 2.0 * u01(rng) - 1.0, 2.0 * u01(rng) - 1.0);
      Eigen::Vector3d o = target + (3.0 + 12.0 * u01(rng)) * res * RandomDir(rng).normalized();
      for (int k = 0; k < 3; ++k) o[k] = Snap(rng, o[k], res);
      const Eigen::Vector3d d = target - o;
      if (!(d.norm() > 0.0)) continue;
      // Ends before, in and past the voxel.
      const double len = std::max(0.0, d.norm() + (4.0 * u01(rng) - 1.5) * res);
      const double ref = RefCast(map, o, d, len, false);
      ASSERT_EQ(grid.CastRay(o, d, len), ref)
          << "res " << res << " o " << o.transpose() << " d " << d.transpose() << " len " << len;
      ++rays;
      hits += ref >= 0.0;
    }
  }
  EXPECT_GT(hits, rays / 10);
  EXPECT_LT(hits, rays - rays / 10);
}

// Map m of a series of random grids: its resolution (0.2 m one in three, else 0.1 m), a random
// centre, unknown space blocking in odd maps, the map around the centre, and a grid over
// [centre - lo res, centre + hi res].
struct GridCase {
  double res;
  Eigen::Vector3d centre;
  bool unknown_blocks;
  RandomMap rm;
  BlockedGrid grid;
};

GridCase MakeGridCase(std::mt19937_64& rng, int m, int lo, int hi) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double res = m % 3 ? 0.1 : 0.2;
  const Eigen::Vector3d centre(4.0 * u01(rng), -4.0 * u01(rng), u01(rng));
  GridCase g{res, centre, m % 2 == 1, MakeRandomMap(rng, res, centre, 7), BlockedGrid()};
  g.grid.Refresh(*g.rm.map, centre.array() - lo * res, centre.array() + hi * res, g.unknown_blocks);
  return g;
}

// For the eight-at-a-time tests: a random map at one of five resolutions around a random centre,
// its grid over +-half_side voxels (6 to 15), unknown voxels blocking or not.
struct WideCase {
  double res, half;  // m: the voxel and the grid's half side
  Eigen::Vector3d centre;
  bool unknown_blocks;
  RandomMap rm;
  BlockedGrid grid;
};
WideCase MakeWideCase(std::mt19937_64& rng, int m) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double resolutions[] = {0.05, 0.1, 0.15, 0.2, 0.3};
  const double res = resolutions[m % 5];
  const Eigen::Vector3d centre(20.0 * (u01(rng) - 0.5), 20.0 * (u01(rng) - 0.5),
                               20.0 * (u01(rng) - 0.5));
  const int half_side = 6 + static_cast<int>(rng() % 10);
  WideCase c{
      res,          half_side * res, centre, false, MakeRandomMap(rng, res, centre, half_side),
      BlockedGrid()};
  c.unknown_blocks = rng() % 2 == 0;
  c.grid.Refresh(*c.rm.map, centre.array() - c.half, centre.array() + c.half, c.unknown_blocks);
  return c;
}

// A point within +-0.5 extent of `centre` on each axis, its coordinates sometimes on a voxel's
// border or centre.
Eigen::Vector3d PointNear(std::mt19937_64& rng, const Eigen::Vector3d& centre, double extent,
                          double res) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Eigen::Vector3d p =
      centre + extent * Eigen::Vector3d(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5);
  for (int k = 0; k < 3; ++k) p[k] = Snap(rng, p[k], res);
  return p;
}

TEST(DenseCast, ClearanceIsALowerBoundOnTheDistanceToEveryBlockedVoxel) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int positive = 0;
  for (int m = 0; m < 30; ++m) {
    const GridCase g = MakeGridCase(rng, m, 5, 6);
    const auto& [res, centre, unknown_blocks, rm, grid] = g;
    const octomap::OcTree& tree = internal::SyncedTree(*rm.map);
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector3d p =
          centre + 8 * res * Eigen::Vector3d(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5);
      const double clear = grid.clearance(p, 3.0);
      positive += clear > 0.0;
      const octomap::OcTreeKey k = tree.coordToKey(p.x(), p.y(), p.z());
      for (int dz = -12; dz <= 12; ++dz) {
        for (int dy = -12; dy <= 12; ++dy) {
          for (int dx = -12; dx <= 12; ++dx) {
            const octomap::OcTreeKey b(static_cast<octomap::key_type>(k[0] + dx),
                                       static_cast<octomap::key_type>(k[1] + dy),
                                       static_cast<octomap::key_type>(k[2] + dz));
            const Occupancy o = rm.map->OccupancyAt(b);
            if (o == Occupancy::kFree || (o == Occupancy::kUnknown && !unknown_blocks)) continue;
            const Eigen::Vector3d c(tree.keyToCoord(b[0]), tree.keyToCoord(b[1]),
                                    tree.keyToCoord(b[2]));
            ASSERT_GE((c - p).norm(), clear) << rm.kind << " " << p.transpose();
          }
        }
      }
    }
  }
  EXPECT_GT(positive, 50);
}

// AnyBlocked given a cube ClearCubeAround verified (the sweep's chords near the pose) answers as
// without it; the cube itself holds no blocked voxel.
TEST(DenseCast, AnyBlockedWithAClearCubeAsWithout) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int skipped = 0, blocked = 0;
  for (int m = 0; m < 30; ++m) {
    const GridCase g = MakeGridCase(rng, m, 9, 10);
    const auto& [res, centre, unknown_blocks, rm, grid] = g;
    const octomap::OcTree& tree = internal::SyncedTree(*rm.map);
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector3d p =
          centre + 8 * res * Eigen::Vector3d(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5);
      const double max_m = 6.0 * res * u01(rng);
      const BlockedGrid::ClearCube cube = grid.ClearCubeAround(p, max_m);
      EXPECT_EQ(grid.clearance(cube), grid.clearance(p, max_m)) << "radius " << cube.radius;
      for (int dz = -cube.radius; dz <= cube.radius; ++dz) {
        for (int dy = -cube.radius; dy <= cube.radius; ++dy) {
          for (int dx = -cube.radius; dx <= cube.radius; ++dx) {
            const octomap::OcTreeKey k(
                static_cast<octomap::key_type>(grid.lo()[0] + cube.centre[0] + dx),
                static_cast<octomap::key_type>(grid.lo()[1] + cube.centre[1] + dy),
                static_cast<octomap::key_type>(grid.lo()[2] + cube.centre[2] + dz));
            ASSERT_FALSE(grid.blocked(k)) << rm.kind;
          }
        }
      }
      for (int b = 0; b < 30; ++b) {
        const Eigen::Vector3d a =
            p + 4 * res * Eigen::Vector3d(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5);
        const Eigen::Vector3d c = a + 3 * res * Eigen::Vector3d(u01(rng), u01(rng), u01(rng));
        const bool want = grid.AnyBlocked(a, c);
        ASSERT_EQ(grid.AnyBlocked(a, c, cube), want) << rm.kind << " " << a.transpose();
        blocked += want;
        // Within the cube: the box's keys, one voxel more each way, inside it.
        const octomap::OcTreeKey ka = tree.coordToKey(a.x(), a.y(), a.z());
        const octomap::OcTreeKey kc = tree.coordToKey(c.x(), c.y(), c.z());
        bool within = cube.radius >= 0;
        for (int ax = 0; ax < 3; ++ax) {
          const int lo = ka[ax] - grid.lo()[ax] - 1, hi = kc[ax] - grid.lo()[ax] + 1;
          within =
              within && lo >= cube.centre[ax] - cube.radius && hi <= cube.centre[ax] + cube.radius;
        }
        skipped += within;
      }
    }
  }
  EXPECT_GT(skipped, 300);
  EXPECT_GT(blocked, 300);
}

// BlockedGrid::ProvenMisses, the beam's proofs eight at a time (AVX-512 where the CPU has it),
// against ProvenMiss one by one: the same bits for beams of unit directions, random unit and
// non-unit directions, bad input and every kind of cut; and every ray proven is one whose walk
// meets nothing below the cut (CastRay's own value, from the map).
TEST(DenseCast, ProvenMissesEightAtATimeAreProvenMissOneByOne) {
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  long rays = 0, proven_rays = 0;
  for (int m = 0; m < 200; ++m) {
    const WideCase c = MakeWideCase(rng, m);
    for (int b = 0; b < 10; ++b) {
      const Eigen::Vector3d o = PointNear(rng, c.centre, 1.3 * c.half, c.res);
      const double clear = rng() % 3 == 0 ? 0.0 : c.grid.clearance(o, 2.0 * c.half);
      const BlockedGrid::Origin origin = c.grid.origin(o, clear - (rng() % 2 ? 0.0 : 0.5 * c.res));
      const std::size_t n = 1 + rng() % 400;
      std::vector<Eigen::Vector3d> dirs(n);
      std::vector<double> lengths(n);
      const double psi = 2.0 * kPi * u01(rng), theta = kPi * (u01(rng) - 0.5);
      const int beam = static_cast<int>(rng() % 3);  // 0: a beam, 1: random unit, 2: anything
      for (std::size_t i = 0; i < n; ++i) {
        const double a = psi + (static_cast<double>(i % 19) - 9.0) * 10.0 * kDeg;
        const double e = theta + (static_cast<double>(i / 19 % 19) - 9.0) * 10.0 * kDeg;
        if (beam == 0) {
          dirs[i] =
              Eigen::Vector3d(std::cos(a) * std::cos(e), std::sin(a) * std::cos(e), std::sin(e));
        } else {
          dirs[i] = RandomDir(rng);
          if (beam == 1 || rng() % 2 == 0) dirs[i].normalize();
        }
        lengths[i] = 1.5 * c.half * u01(rng);
        if (beam == 2) {
          switch (rng() % 12) {
            case 0:
              lengths[i] = 0.0;
              break;
            case 1:
              lengths[i] = -c.res;
              break;
            case 2:
              lengths[i] = rng() % 2 ? inf : nan;
              break;
            case 3:
              dirs[i][static_cast<int>(rng() % 3)] = rng() % 2 ? inf : nan;
              break;
            case 4:
              dirs[i] = Eigen::Vector3d::Zero();
              break;
            default:
              break;
          }
        }
      }
      const double cuts[] = {inf, 0.0, c.half * u01(rng), 0.3 * c.half * u01(rng), -c.res};
      for (const double cut : cuts) {
        std::vector<std::uint64_t> wide((n + 63) / 64, ~std::uint64_t{0});
        std::vector<std::uint64_t> one_by_one((n + 63) / 64, ~std::uint64_t{0});
        c.grid.ProvenMisses(origin, dirs.data(), lengths.data(), n, cut, wide.data(), true);
        c.grid.ProvenMisses(origin, dirs.data(), lengths.data(), n, cut, one_by_one.data(), false);
        for (std::size_t i = 0; i < n; ++i) {
          const bool w = (wide[i / 64] >> (i % 64)) & 1u;
          const bool s = (one_by_one[i / 64] >> (i % 64)) & 1u;
          ASSERT_EQ(w, s) << c.rm.kind << " res " << c.res << " ray " << i << " of " << n << " o "
                          << o.transpose() << " d " << dirs[i].transpose() << " len " << lengths[i]
                          << " cut " << cut;
          ASSERT_EQ(s, c.grid.ProvenMiss(origin, dirs[i], lengths[i], cut));
          if (s) {
            ASSERT_EQ(c.grid.CastRayBelow(origin, dirs[i], lengths[i], cut), -1.0);
            const double ref = RefCast(*c.rm.map, o, dirs[i], lengths[i], c.unknown_blocks);
            ASSERT_TRUE(ref == -1.0 || ref >= cut)
                << "proven, but the walk meets a voxel at " << ref << " below the cut " << cut;
          }
          ++rays;
          proven_rays += s;
        }
      }
    }
  }
  // Both outcomes, in numbers (rays proven and rays walked).
  EXPECT_GT(proven_rays, rays / 5);
  EXPECT_LT(proven_rays, rays - rays / 5);
}

// BlockedGrid::CastRaysBelow, the beam's walks eight at a time (AVX-512 where the CPU has it),
// against CastRayBelow ray by ray: the same value for every ray, with every kind of cut, rays that
// leave the box (walked one by one from the map), bad input, and rays whose walk ends at once.
TEST(DenseCast, CastRaysBelowIsCastRayBelowRayByRay) {
  std::mt19937_64 rng(20261226);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double inf = std::numeric_limits<double>::infinity();
  long rays = 0, hits = 0;
  for (int m = 0; m < 150; ++m) {
    const WideCase c = MakeWideCase(rng, m);
    for (int b = 0; b < 8; ++b) {
      const Eigen::Vector3d o = PointNear(rng, c.centre, 1.3 * c.half, c.res);
      const double clear = rng() % 3 == 0 ? 0.0 : c.grid.clearance(o, 2.0 * c.half);
      const BlockedGrid::Origin origin = c.grid.origin(o, clear);
      const std::size_t n = 1 + rng() % 150;
      std::vector<Eigen::Vector3d> dirs(n);
      std::vector<double> lengths(n);
      for (std::size_t i = 0; i < n; ++i) {
        dirs[i] = RandomDir(rng);
        if (rng() % 4 != 0) dirs[i].normalize();
        lengths[i] = rng() % 20 == 0 ? 0.0 : 2.0 * c.half * u01(rng);
        if (rng() % 40 == 0) dirs[i] = Eigen::Vector3d::Zero();
        if (rng() % 40 == 0) lengths[i] = rng() % 2 ? inf : -c.res;
      }
      // Every ray, or a random subset in order (a beam's rays not proven).
      std::vector<std::uint32_t> which;
      for (std::size_t i = 0; i < n; ++i) {
        if (b % 2 == 0 || rng() % 3 == 0) which.push_back(static_cast<std::uint32_t>(i));
      }
      const double cuts[] = {inf, 0.0, c.half * u01(rng), 0.3 * c.half * u01(rng)};
      for (const double cut : cuts) {
        std::vector<double> got(which.size(), 7.0);
        c.grid.CastRaysBelow(origin, dirs.data(), lengths.data(), which.data(), which.size(), cut,
                             got.data());
        for (std::size_t i = 0; i < which.size(); ++i) {
          const std::uint32_t k = which[i];
          const double want = c.grid.CastRayBelow(origin, dirs[k], lengths[k], cut);
          const double ref = RefCast(*c.rm.map, o, dirs[k], lengths[k], c.unknown_blocks);
          // Both are CastRay's value below the cut, and -1 or CastRay's value above it.
          if (ref >= 0.0 && ref < cut) {
            ASSERT_EQ(got[i], ref)
                << c.rm.kind << " res " << c.res << " ray " << k << " o " << o.transpose() << " d "
                << dirs[k].transpose() << " len " << lengths[k] << " cut " << cut;
          } else {
            ASSERT_TRUE(got[i] == -1.0 || got[i] == ref) << got[i] << " " << ref;
          }
          // The same walk as CastRayBelow's: the same value (where its proof holds, the walk
          // meets nothing either).
          ASSERT_EQ(got[i], want) << "cut " << cut;
          ++rays;
          hits += ref >= 0.0 && ref < cut;
        }
      }
    }
  }
  EXPECT_GT(hits, rays / 10);  // the maps do block rays below the cuts
  EXPECT_LT(hits, rays - rays / 10);
}

// BlockedGrid::FirstLineHit, a sweep chord's lines eight at a time (AVX-512 where the CPU has it),
// against its definition, line by line with CastRayBelow: the same first line, with lines that
// start in blocked voxels, leave the box or the tree, and bad input.
TEST(DenseCast, FirstLineHitIsTheFirstLineCastRayBelowHits) {
  std::mt19937_64 rng(20261227);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  int chords = 0, hit_chords = 0, lines_checked = 0;
  for (int m = 0; m < 150; ++m) {
    const WideCase c = MakeWideCase(rng, m);
    for (int chord = 0; chord < 40; ++chord) {
      // A chord: one direction, lines from origins scattered around a point, short or long.
      Eigen::Vector3d dir = RandomDir(rng);
      if (rng() % 30 == 0) dir = Eigen::Vector3d::Zero();
      if (rng() % 30 == 0) dir.x() = rng() % 2 ? inf : nan;
      const Eigen::Vector3d at =
          c.centre + 1.4 * c.half * Eigen::Vector3d(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5);
      const double spread = (rng() % 2 ? 0.5 : 3.0) * c.res;
      const double length = (rng() % 2 ? 0.8 : 4.0) * c.res * u01(rng);
      const std::size_t n = 1 + rng() % 70;
      std::vector<Eigen::Vector3d> origins(n);
      std::vector<double> clear(n), lengths(n);
      const double clear_at = rng() % 3 == 0 ? 0.0 : c.grid.clearance(at, 2.0 * c.half);
      for (std::size_t i = 0; i < n; ++i) {
        origins[i] = at + spread * Eigen::Vector3d(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5);
        for (int k = 0; k < 3; ++k) origins[i][k] = Snap(rng, origins[i][k], c.res);
        clear[i] = clear_at - (origins[i] - at).norm();
        lengths[i] = length;
        switch (rng() % 60) {
          case 0:
            origins[i].y() = nan;
            break;
          case 1:
            origins[i].z() = 1e7;  // off the tree
            break;
          case 2:
            lengths[i] = rng() % 2 ? inf : -c.res;
            break;
          case 3:
            clear[i] = rng() % 2 ? inf : nan;
            break;
          default:
            break;
        }
      }
      std::size_t want = n;
      for (std::size_t i = 0; i < n && want == n; ++i) {
        if (c.grid.CastRayBelow(c.grid.origin(origins[i], clear[i]), dir, lengths[i], inf) >= 0.0) {
          want = i;
        }
        ++lines_checked;
      }
      ASSERT_EQ(c.grid.FirstLineHit(origins.data(), clear.data(), lengths.data(), n, dir), want)
          << c.rm.kind << " res " << c.res << " chord " << chord << " of map " << m << ", " << n
          << " lines, dir " << dir.transpose() << " length " << length;
      ++chords;
      hit_chords += want < n;
    }
  }
  EXPECT_GT(hit_chords, chords / 10);  // both outcomes, in numbers
  EXPECT_LT(hit_chords, chords - chords / 10);
  EXPECT_GT(lines_checked, 50000);
}

TEST(DenseCast, RaysLeavingTheBoxFallBackToTheMap) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int m = 0; m < 20; ++m) {
    const double res = m % 2 ? 0.1 : 0.25;
    const Eigen::Vector3d centre(-3.0 + u01(rng), 2.0 * u01(rng), -1.0 - u01(rng));
    const RandomMap rm = MakeRandomMap(rng, res, centre, 8);
    for (bool unknown_blocks : {true, false}) {
      for (int b = 0; b < 4; ++b) {
        // A small box, a box beside the rays, one voxel, and none at all.
        BlockedGrid grid;
        const Eigen::Vector3d off = 8 * res * Eigen::Vector3d(u01(rng), u01(rng), u01(rng));
        if (b == 0)
          grid.Refresh(*rm.map, centre.array() - 2 * res, centre.array() + 2 * res, unknown_blocks);
        if (b == 1) grid.Refresh(*rm.map, centre + off, centre + 2 * off, unknown_blocks);
        if (b == 2) grid.Refresh(*rm.map, centre, centre, unknown_blocks);
        if (b == 3) {
          const double nan = std::numeric_limits<double>::quiet_NaN();
          grid.Refresh(*rm.map, Eigen::Vector3d::Constant(nan), centre, unknown_blocks);
          EXPECT_EQ(grid.size()[0], 0);
        }
        for (int i = 0; i < 200; ++i) {
          const Eigen::Vector3d o =
              centre + 6 * res * Eigen::Vector3d(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5);
          const Eigen::Vector3d d = RandomDir(rng);
          const double len = 10 * res * u01(rng);
          ASSERT_EQ(grid.CastRay(o, d, len), RefCast(*rm.map, o, d, len, unknown_blocks))
              << "box " << b << " o " << o.transpose() << " d " << d.transpose();
          const octomap::OcTreeKey key =
              internal::SyncedTree(*rm.map).coordToKey(o.x(), o.y(), o.z());
          const Occupancy occ = rm.map->OccupancyAt(key);
          ASSERT_EQ(grid.blocked(key),
                    occ == Occupancy::kOccupied || (unknown_blocks && occ == Occupancy::kUnknown));
        }
      }
    }
  }
}

TEST(DenseCast, TheTreeEdgeAndBadInputAsCastRay) {
  OccupancyMap map;  // 0.1 m: keys cover [-3276.8, 3276.8) m
  const double edge = 3276.8;
  for (double x = edge - 1.0; x < edge; x += 0.1) {
    map.SetFree({x + 0.05, 0.05, 0.05});
    map.SetFree({-x - 0.05, 0.05, 0.05});
  }
  map.SetOccupied({-edge + 0.05, 0.05, 0.05});
  for (bool unknown_blocks : {true, false}) {
    BlockedGrid grid;
    grid.Refresh(map, {-edge - 5, -1, -1}, {-edge + 2, 1, 1}, unknown_blocks);
    BlockedGrid far;
    far.Refresh(map, {edge - 2, -1, -1}, {edge + 5, 1, 1}, unknown_blocks);
    const double inf = std::numeric_limits<double>::infinity();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const struct {
      Eigen::Vector3d o, d;
      double len;
    } rays[] = {
        {{edge - 0.55, 0.05, 0.05}, {1, 0, 0}, 3.0},     // walks off the tree: the edge stops it
        {{edge - 0.55, 0.05, 0.05}, {1, 0.01, 0}, 3.0},  // likewise, not along an axis
        {{-edge + 0.55, 0.05, 0.05}, {-1, 0, 0}, 3.0},   // meets the occupied edge voxel
        {{-edge + 0.55, 0.05, 0.05}, {-1, 0, 0}, 0.4},   // stops short of it
        {{edge + 1.0, 0.05, 0.05}, {-1, 0, 0}, 3.0},     // origin off the tree
        {{0.05, 0.05, 0.05}, {0, 0, 0}, 1.0},            // zero direction
        {{nan, 0.05, 0.05}, {1, 0, 0}, 1.0},
        {{0.05, 0.05, 0.05}, {1, 0, 0}, inf},
        {{0.05, 0.05, 0.05}, {1, 0, 0}, -1.0},
        {{0.05, 0.05, 0.05}, {inf, 0, 0}, 1.0},
    };
    for (const auto& r : rays) {
      const double ref = RefCast(map, r.o, r.d, r.len, unknown_blocks);
      EXPECT_EQ(grid.CastRay(r.o, r.d, r.len), ref) << r.o.transpose() << " " << r.len;
      EXPECT_EQ(far.CastRay(r.o, r.d, r.len), ref) << r.o.transpose() << " " << r.len;
    }
  }
}

void ExpectSameDecision(const Decision& a, const Decision& b, const std::string& what) {
  EXPECT_EQ(a.command.vx_mps, b.command.vx_mps) << what;
  EXPECT_EQ(a.command.vz_mps, b.command.vz_mps) << what;
  EXPECT_EQ(a.command.wz_radps, b.command.wz_radps) << what;
  EXPECT_EQ(a.emergency_brake, b.emergency_brake) << what;
  EXPECT_EQ(a.score, b.score) << what;
  EXPECT_EQ(a.terms.head_psi, b.terms.head_psi) << what;
  EXPECT_EQ(a.terms.head_z, b.terms.head_z) << what;
  EXPECT_EQ(a.terms.dist, b.terms.dist) << what;
  EXPECT_EQ(a.terms.vel, b.terms.vel) << what;
  EXPECT_EQ(a.dist_min_m, b.dist_min_m) << what;
  EXPECT_EQ(a.predicted.p_W, b.predicted.p_W) << what;
  EXPECT_EQ(a.predicted.yaw_rad, b.predicted.yaw_rad) << what;
  EXPECT_EQ(a.candidates, b.candidates) << what;
  EXPECT_EQ(a.admissible, b.admissible) << what;
  EXPECT_EQ(a.rays_cast, b.rays_cast) << what;
}

// Returns the number of candidates whose records differ (each reported).
int CompareEvaluations(const Evaluation& a, const Evaluation& b, const std::string& what) {
  EXPECT_EQ(a.candidates.size(), b.candidates.size()) << what;
  int bad = 0;
  for (std::size_t i = 0; i < std::min(a.candidates.size(), b.candidates.size()); ++i) {
    const CandidateEvaluation& x = a.candidates[i];
    const CandidateEvaluation& y = b.candidates[i];
    const bool same = x.v.vx_mps == y.v.vx_mps && x.v.vz_mps == y.v.vz_mps &&
                      x.v.wz_radps == y.v.wz_radps && x.admissible == y.admissible &&
                      x.dist_min_m == y.dist_min_m && x.terms.head_psi == y.terms.head_psi &&
                      x.terms.head_z == y.terms.head_z && x.terms.dist == y.terms.dist &&
                      x.terms.vel == y.terms.vel && x.g == y.g;
    if (!same) {
      ADD_FAILURE() << what << " candidate " << i << " (" << x.v.vx_mps << ", " << x.v.vz_mps
                    << ", " << x.v.wz_radps << "): dense dist_min " << x.dist_min_m
                    << " admissible " << x.admissible << " g " << x.g << "; octomap "
                    << y.dist_min_m << " " << y.admissible << " " << y.g;
      ++bad;
    }
  }
  return bad;
}

struct CycleStats {
  int cases = 0;
  int admissible = 0;
  int inadmissible = 0;
  int brakes = 0;
  int short_beams = 0;  // candidates whose beam met something
};

// One random planning cycle on both backends, compared record by record.
void RunRandomCycle(std::mt19937_64& rng, bool table_params, CycleStats* stats) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Dwa3dParams p = rng() % 2 ? Dwa3dParams::Vertical() : Dwa3dParams::Lateral();
  p.unknown_is_obstacle = rng() % 2;
  p.swept_check = rng() % 2;
  const double resolutions[] = {0.1, 0.15, 0.2, 0.25};
  double res = resolutions[rng() % 4];
  if (!table_params) {
    // Coarser beams and windows keep the reference affordable over many cycles.
    p.delta_psi_rad = (15.0 + 30.0 * u01(rng)) * kDeg;
    p.delta_theta_rad = (15.0 + 30.0 * u01(rng)) * kDeg;
    p.psi_max_beam_rad = (rng() % 3 ? 90.0 : 30.0 + 60.0 * u01(rng)) * kDeg;
    p.theta_max_beam_rad = (rng() % 3 ? 90.0 : 30.0 + 60.0 * u01(rng)) * kDeg;
    p.v_step_x_mps = 0.1;
    p.v_step_z_mps = 0.1;
    p.w_step_z_radps = (5.0 + 5.0 * u01(rng)) * kDeg;
    p.v_max_x_mps = 0.2 + 0.6 * u01(rng);
    p.v_max_z_mps = 0.2 + 0.4 * u01(rng);
    p.a_max_x_mps2 = 0.5 + 1.5 * u01(rng);
    p.a_max_z_mps2 = 0.5 + 1.5 * u01(rng);
    p.r_drone_m = 0.15 + 0.25 * u01(rng);
    p.h_drone_m = 0.1 + 0.3 * u01(rng);
    p.r_search_m = p.r_drone_m + 0.2 + (res >= 0.15 ? 1.1 : 0.5) * u01(rng);
    p.swept_spacing_m = 0.05 + 0.15 * u01(rng);
    p.prediction_dt_s = 0.3 + 0.9 * u01(rng);
  } else {
    res = 0.1;
  }
  const Eigen::Vector3d base(12.0 * (u01(rng) - 0.5), 12.0 * (u01(rng) - 0.5),
                             6.0 * (u01(rng) - 0.5));
  Pose pose{base, (2.0 * u01(rng) - 1.0) * kPi};
  for (int k = 0; k < 3; ++k) pose.p_W[k] = Snap(rng, pose.p_W[k], res);
  if (rng() % 5 == 0) pose.yaw_rad = static_cast<double>(rng() % 8) * 0.25 * kPi;  // axis rays
  Twist current{-0.1 + 0.6 * u01(rng), 0.5 * (u01(rng) - 0.5), 1.2 * (u01(rng) - 0.5)};
  if (rng() % 4 == 0) current = {0.5 * p.v_max_x_mps, 0.0, 0.0};
  const Eigen::Vector3d goal =
      pose.p_W + Eigen::Vector3d(3.0 * (u01(rng) - 0.5), 3.0 * (u01(rng) - 0.5), u01(rng) - 0.5);

  const double reach =
      p.r_search_m + std::max(p.v_max_x_mps, p.v_max_z_mps) * p.prediction_dt_s + 0.3;
  const int half_side = static_cast<int>(std::ceil(reach / res)) - static_cast<int>(rng() % 3);
  const RandomMap rm = MakeRandomMap(rng, res, pose.p_W, half_side);

  Dwa3dParams dense_p = p, octomap_p = p;
  dense_p.cast_backend = CastBackend::kDense;
  octomap_p.cast_backend = CastBackend::kOctomap;
  ASSERT_TRUE(Validate(p).ok()) << Validate(p).Summary("Dwa3dParams");
  const Dwa3dPlanner dense(dense_p), reference(octomap_p);
  RayHorizon horizon{goal, p.r_drone_m};
  const RayHorizon* h = rng() % 3 == 0 ? &horizon : nullptr;

  Evaluation ed, er;
  const Decision dd = dense.Plan(pose, current, goal, *rm.map, &ed, h);
  const Decision dr = reference.Plan(pose, current, goal, *rm.map, &er, h);
  const std::string what = std::string(rm.kind) + " res " + std::to_string(res) + " pose " +
                           std::to_string(pose.p_W.x()) + "," + std::to_string(pose.p_W.y()) + "," +
                           std::to_string(pose.p_W.z()) + " yaw " + std::to_string(pose.yaw_rad) +
                           (h ? " horizon" : "") +
                           (p.unknown_is_obstacle ? " unknown-blocks" : "") +
                           (p.swept_check ? " swept" : "");
  ExpectSameDecision(dd, dr, what);
  ASSERT_EQ(CompareEvaluations(ed, er, what), 0);
  ++stats->cases;
  stats->brakes += dd.emergency_brake;
  for (const CandidateEvaluation& c : er.candidates) {
    stats->admissible += c.admissible;
    stats->inadmissible += !c.admissible;
    stats->short_beams += c.dist_min_m < p.r_search_m;
  }
}

TEST(DenseCast, PlanningCyclesMatchTheReferenceOnRandomMaps) {
  std::mt19937_64 rng(4242);
  CycleStats stats;
  for (int i = 0; i < 1200; ++i) {
    RunRandomCycle(rng, /*table_params=*/false, &stats);
    if (HasFatalFailure() || HasFailure()) FAIL() << "at cycle " << i;
  }
  // The random worlds exercise both outcomes of every test.
  EXPECT_EQ(stats.cases, 1200);
  EXPECT_GT(stats.admissible, 1000);
  EXPECT_GT(stats.inadmissible, 1000);
  EXPECT_GT(stats.short_beams, 1000);
  EXPECT_GT(stats.brakes, 10);
  EXPECT_LT(stats.brakes, 1100);
}

TEST(DenseCast, PlanningCyclesMatchTheReferenceAtTheTablesParameters) {
  std::mt19937_64 rng(99);
  CycleStats stats;
  for (int i = 0; i < 12; ++i) {
    RunRandomCycle(rng, /*table_params=*/true, &stats);
    if (HasFatalFailure() || HasFailure()) FAIL() << "at cycle " << i;
  }
  EXPECT_GT(stats.short_beams, 100);
}

TEST(DenseCast, BeamRaysMatchTheReference) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int i = 0; i < 20; ++i) {
    const Pose predicted{{u01(rng), -u01(rng), 1.0 + u01(rng)}, 2.0 * kPi * u01(rng)};
    const RandomMap rm = MakeRandomMap(rng, 0.1, predicted.p_W, 16);
    Dwa3dParams p;
    p.unknown_is_obstacle = i % 2;
    Dwa3dParams q = p;
    q.cast_backend = CastBackend::kOctomap;
    const Dwa3dPlanner dense(p), reference(q);
    const Twist v{0.2, 0.1 * (u01(rng) - 0.5), 0.3};
    RayHorizon horizon{predicted.p_W + Eigen::Vector3d(0.5, 0.2, 0.0), p.r_drone_m};
    const RayHorizon* h = i % 3 == 0 ? &horizon : nullptr;
    const auto a = dense.BeamRays(predicted, v, *rm.map, h);
    const auto b = reference.BeamRays(predicted, v, *rm.map, h);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      ASSERT_EQ(a[k].origin_W, b[k].origin_W);
      ASSERT_EQ(a[k].dir_W, b[k].dir_W);
      ASSERT_EQ(a[k].length_m, b[k].length_m);
      ASSERT_EQ(a[k].hit_m, b[k].hit_m) << rm.kind << " ray " << k;
    }
  }
}

// The navigator with either backend: the same outputs cycle by cycle (Update() and ChosenBeam()),
// on the final approach (the goal horizon limits the rays) and with the sweep.
TEST(DenseCast, NavigatorBackendsFlyTheSameMission) {
  testing::BoxScene scene;
  scene.obstacles = {{{1.0, -0.4, 0.0}, {1.3, 0.5, 1.6}}, {{0.2, 0.9, 0.0}, {0.6, 1.3, 3.0}}};
  NavigatorParams params;
  params.map.max_range_m = 6.0;
  params.global.variant = GlobalVariant::kNaive;
  params.global.bounds_W =
      Eigen::AlignedBox3d(Eigen::Vector3d(-2.9, -2.9, 0.1), Eigen::Vector3d(2.9, 2.9, 2.9));
  NavigatorParams reference_params = params;
  reference_params.dwa.cast_backend = CastBackend::kOctomap;
  const Eigen::Vector3d goal(2.0, 0.3, 1.2);
  Navigator dense(params, {goal}), reference(reference_params, {goal});
  Pose pose{{-1.0, 0.0, 1.0}, 0.2};
  Twist v;
  int final_approach_beams = 0;
  for (int k = 0; k < 40; ++k) {
    const Eigen::Isometry3d X_WB = testing::PoseXYZYaw(pose.p_W, pose.yaw_rad);
    PointCloud cloud;
    if (k % 2 == 0) {
      cloud = scene.scan(testing::PoseXYZYaw(pose.p_W + Eigen::Vector3d(0, 0, 0.1), pose.yaw_rad),
                         32, 512, 6.0);
      cloud.stamp_s = 0.1 * k;  // a repeated stamp is a frozen sensor to the navigator
    }
    const NavigatorOutput a = dense.Update(0.1 * k, X_WB, v, k % 2 == 0 ? &cloud : nullptr);
    const NavigatorOutput b = reference.Update(0.1 * k, X_WB, v, k % 2 == 0 ? &cloud : nullptr);
    ASSERT_EQ(a.state, b.state) << "cycle " << k;
    ExpectSameDecision(a.dwa, b.dwa, "cycle " + std::to_string(k));
    const auto beam_a = dense.ChosenBeam(), beam_b = reference.ChosenBeam();
    ASSERT_EQ(beam_a.size(), beam_b.size()) << "cycle " << k;
    for (std::size_t i = 0; i < beam_a.size(); ++i) {
      ASSERT_EQ(beam_a[i].hit_m, beam_b[i].hit_m) << "cycle " << k << " ray " << i;
      ASSERT_EQ(beam_a[i].length_m, beam_b[i].length_m);
    }
    final_approach_beams += !beam_a.empty() && a.waypoint_index + 1 == dense.path().size();
    // Fly the command for T (a kinematic drone).
    v = a.command;
    pose.yaw_rad += v.wz_radps * 0.1;
    pose.p_W += Eigen::Vector3d(v.vx_mps * 0.1 * std::cos(pose.yaw_rad),
                                v.vx_mps * 0.1 * std::sin(pose.yaw_rad), v.vz_mps * 0.1);
    if (HasFailure()) FAIL() << "at cycle " << k;
  }
  EXPECT_GT(final_approach_beams, 10);
}

TEST(CastBackend, NamesRoundTrip) {
  for (CastBackend b : {CastBackend::kDense, CastBackend::kOctomap}) {
    CastBackend parsed = b == CastBackend::kDense ? CastBackend::kOctomap : CastBackend::kDense;
    ASSERT_TRUE(ParseCastBackend(ToString(b), &parsed));
    EXPECT_EQ(parsed, b);
  }
  CastBackend b = CastBackend::kDense;
  EXPECT_FALSE(ParseCastBackend("Dense", &b));
  EXPECT_EQ(Dwa3dParams{}.cast_backend, CastBackend::kDense);
  Dwa3dParams p;
  p.cast_backend = static_cast<CastBackend>(7);
  EXPECT_FALSE(Validate(p).ok());
}

}  // namespace
}  // namespace dwa3d
