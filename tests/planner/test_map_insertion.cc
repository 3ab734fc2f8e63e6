// The fast map insertion against OctoMap's insertPointCloud (the kOctomap backend): random scans
// built to hit the corner cases, every voxel's log-odds compared bit for bit, in the grid and in
// the synced tree; the readers (OccupancyAt, BlockedBits) against the reference tree; the sync
// through pruning; files round trip; the backend parameter.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "dwa3d/map/occupancy_map.h"
#include "dwa3d/map/octree_access.h"
#include "dwa3d/test/map_compare.h"
#include "map/block_grid.h"
#include "map/tree_key.h"

namespace dwa3d {
namespace {

using testing::BlockedBitsMatchTree;
using testing::GridMatchesTree;
using testing::SameVoxelSets;
using testing::Voxels;

OccupancyMapParams WithBackend(OccupancyMapParams p, MapInsertion m) {
  p.insertion = m;
  return p;
}

struct Pair {
  explicit Pair(const OccupancyMapParams& p)
      : fast(WithBackend(p, MapInsertion::kFast)), ref(WithBackend(p, MapInsertion::kOctomap)) {}
  OccupancyMap fast;
  OccupancyMap ref;
};

// A random scan around a sensor pose: uniform points (some beyond the max range), points that
// share voxels, points on voxel borders (exact multiples of the resolution in W, pushed back to
// S), points straight along an axis, far (out of key range) and non-finite points.
std::vector<Eigen::Vector3f> RandomScan(std::mt19937_64& rng, const Eigen::Isometry3d& X_WS,
                                        double res, double max_range) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> kind(0, 9);
  std::vector<Eigen::Vector3f> pts;
  const int n = std::uniform_int_distribution<int>(1, 800)(rng);
  const Eigen::Isometry3d X_SW = X_WS.inverse();
  for (int i = 0; i < n; ++i) {
    const double reach = 1.6 * max_range;
    switch (kind(rng)) {
      case 0:  // a copy of an earlier point, or one a hair away (same voxel)
        if (!pts.empty()) {
          Eigen::Vector3f p =
              pts[std::uniform_int_distribution<std::size_t>(0, pts.size() - 1)(rng)];
          if (std::isfinite(p.x())) p.x() += static_cast<float>(1e-4 * u(rng));
          pts.push_back(p);
          break;
        }
        [[fallthrough]];
      case 1: {  // on voxel borders in W
        Eigen::Vector3d p_W = X_WS.translation() + reach * Eigen::Vector3d(u(rng), u(rng), u(rng));
        for (int a = 0; a < 3; ++a) {
          if (kind(rng) < 6) p_W[a] = std::round(p_W[a] / res) * res;
        }
        pts.push_back((X_SW * p_W).cast<float>());
        break;
      }
      case 2: {  // along a sensor axis or a diagonal
        Eigen::Vector3d d = Eigen::Vector3d::Zero();
        d[kind(rng) % 3] = u(rng) > 0 ? 1.0 : -1.0;
        if (kind(rng) < 3) d[(kind(rng) + 1) % 3] = 1.0;
        pts.push_back((reach * std::abs(u(rng)) * d).cast<float>());
        break;
      }
      case 3:
        if (kind(rng) == 0) {
          pts.emplace_back(std::numeric_limits<float>::quiet_NaN(), 0.f, 1.f);
        } else if (kind(rng) == 0) {
          pts.emplace_back(1e7f, 0.f, 0.f);  // beyond the key range
        } else {                             // far beyond the max range
          pts.push_back((30.0 * max_range * Eigen::Vector3d(u(rng), u(rng), u(rng))).cast<float>());
        }
        break;
      default:
        pts.push_back((reach * Eigen::Vector3d(u(rng), u(rng), u(rng))).cast<float>());
    }
  }
  return pts;
}

Eigen::Isometry3d RandomPose(std::mt19937_64& rng, double spread) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (std::uniform_int_distribution<int>(0, 3)(rng) != 0) {
    X.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  }
  X.translation() = spread * Eigen::Vector3d(u(rng), u(rng), u(rng));
  if (std::uniform_int_distribution<int>(0, 4)(rng) == 0) {  // an origin on a voxel border
    X.translation() = (X.translation() / 0.1).array().round() * 0.1;
  }
  return X;
}

void ExpectSame(const Pair& m, const char* when) {
  SCOPED_TRACE(when);
  const auto ref_voxels = Voxels(internal::SyncedTree(m.ref));
  ASSERT_TRUE(GridMatchesTree(m.fast, m.ref, ref_voxels));  // before any tree sync
  ASSERT_TRUE(SameVoxelSets(Voxels(internal::SyncedTree(m.fast)), ref_voxels, "synced tree"));
  EXPECT_EQ(internal::SyncedTree(m.fast).size(),
            internal::SyncedTree(m.ref).size());  // the same pruning, node for node
}

TEST(MapInsertion, RandomScansGiveTheReferenceLogOddsBitForBit) {
  std::mt19937_64 rng(20261215);
  const double resolutions[] = {0.1, 0.05, 0.2, 0.13, 0.25};
  // The free walks on a bitmap of the scan's box (the default limit), on the grid's own bits
  // (limit 0), or either, scan by scan (a limit some boxes pass).
  // On the bitmap, eight walks at a time in AVX-512 registers (where the CPU has them) or two.
  const std::size_t dense_limits[] = {std::size_t{1} << 27, 0, 40000};
  std::size_t hits_in_free = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const std::size_t dense_limit = dense_limits[trial % 3];
    const bool wide = (trial / 3) % 2 == 0;
    OccupancyMapParams p;
    p.discretize = trial % 4 >= 2;  // each walk limit with and without, within 12 trials
    SCOPED_TRACE("trial " + std::to_string(trial) + ", dense walk limit " +
                 std::to_string(dense_limit) + (wide ? ", wide" : ", two at a time") +
                 (p.discretize ? ", discretized" : ""));
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    p.resolution_m = resolutions[trial % 5];
    p.max_range_m = 0.5 + 4.0 * u01(rng);
    if (trial % 3 == 1) {  // other sensor models: fast clamping makes pruning common
      p.prob_hit = 0.55 + 0.4 * u01(rng);
      p.prob_miss = 0.1 + 0.35 * u01(rng);
      p.clamp_min = 0.3;
      p.clamp_max = 0.8;
      p.occupancy_threshold = 0.3 + 0.4 * u01(rng);
    }
    Pair m(p);
    internal::OcTreeAccess::SetDenseWalkLimit(m.fast, dense_limit);
    internal::OcTreeAccess::SetWideWalks(m.fast, wide);
    // Scans from a few nearby origins (so voxels see many updates and reach the clamps), some
    // far apart and at negative coordinates.
    const double spread = trial % 2 == 0 ? 1.0 : 40.0;
    for (int scan = 0; scan < 16; ++scan) {
      const Eigen::Isometry3d X_WS = RandomPose(rng, spread);
      const auto pts = RandomScan(rng, X_WS, p.resolution_m, p.max_range_m);
      // Every other scan also lists its returns from confidently free voxels (MotionTracker's
      // input): the same list from both backends, and the same map as without it.
      std::vector<octomap::OcTreeKey> in_free_fast, in_free_ref;
      const bool listed = scan % 2 == 1;
      const InsertStats a = m.fast.InsertScan(pts, X_WS, listed ? &in_free_fast : nullptr);
      const InsertStats b = m.ref.InsertScan(pts, X_WS, listed ? &in_free_ref : nullptr);
      ASSERT_EQ(a.inserted, b.inserted);
      ASSERT_EQ(a.beyond_max_range, b.beyond_max_range);
      ASSERT_EQ(in_free_fast, in_free_ref);
      hits_in_free += in_free_fast.size();
      if (scan % 6 == 5) {  // edits between scans, and a sync in the middle of the run
        const Eigen::Vector3d c = X_WS.translation();
        EXPECT_EQ(m.fast.MarkFreeIfUnknown(c, 0.4, c.z() - 0.5, c.z() + 0.5),
                  m.ref.MarkFreeIfUnknown(c, 0.4, c.z() - 0.5, c.z() + 0.5));
        const Eigen::Vector3d d = c + Eigen::Vector3d(0.5, 0.3, 0);  // into what it has seen
        EXPECT_EQ(m.fast.MarkFree(d, 0.4, d.z() - 0.15, d.z() + 0.15),
                  m.ref.MarkFree(d, 0.4, d.z() - 0.15, d.z() + 0.15));
        EXPECT_EQ(m.fast.SetOccupied(c + Eigen::Vector3d(0.3, 0, 0)),
                  m.ref.SetOccupied(c + Eigen::Vector3d(0.3, 0, 0)));
        EXPECT_EQ(m.fast.SetFree(c - Eigen::Vector3d(0.3, 0, 0)),
                  m.ref.SetFree(c - Eigen::Vector3d(0.3, 0, 0)));
        ExpectSame(m, "mid-run");
      }
    }
    ExpectSame(m, "end");
    // The readers against the reference tree, on boxes around the origins and at odd offsets.
    const octomap::OcTree& ref_tree = internal::SyncedTree(m.ref);
    for (int box = 0; box < 6; ++box) {
      const Eigen::Vector3d c = RandomPose(rng, spread).translation();
      const octomap::OcTreeKey k = ref_tree.coordToKey(c.x(), c.y(), c.z());
      std::uniform_int_distribution<int> side(1, 90);
      const std::array<int, 3> size = {side(rng), side(rng), side(rng)};
      const octomap::OcTreeKey lo(static_cast<octomap::key_type>(k[0] - size[0] / 2),
                                  static_cast<octomap::key_type>(k[1] - size[1] / 2),
                                  static_cast<octomap::key_type>(k[2] - size[2] / 2));
      for (bool unknown : {false, true}) {
        ASSERT_TRUE(BlockedBitsMatchTree(m.fast, ref_tree, lo, size, unknown));
        ASSERT_TRUE(BlockedBitsMatchTree(m.ref, ref_tree, lo, size, unknown));
      }
    }
    for (int q = 0; q < 2000; ++q) {
      const Eigen::Vector3d p_W = RandomPose(rng, spread + 3.0).translation();
      ASSERT_EQ(m.fast.occupancy(p_W), m.ref.occupancy(p_W));
    }
  }
  EXPECT_GT(hits_in_free, 100u) << "scans from nearby origins return from free voxels";
}

// The scan's range check (TreeKeyInRange, which skips the key) against OctoMap's
// coordToKeyChecked: coordinates on and around the key range's edges, at several resolutions.
TEST(MapInsertion, KeyRangeCheckIsOctomapsCoordToKeyChecked) {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const double res : {0.1, 0.05, 0.13, 0.25, 1.0 / 3.0}) {
    const octomap::OcTree tree(res);
    const double edge = 32768.0 * res;
    for (int i = 0; i < 20000; ++i) {
      Eigen::Vector3d p_W;
      for (int a = 0; a < 3; ++a) {
        const double e = (i + a) % 2 == 0 ? edge : -edge;
        switch ((i / 2 + a) % 4) {
          case 0:  // on an edge, or the next double either side
            p_W[a] = i % 3 == 0 ? e : std::nextafter(e, i % 3 == 1 ? 0.0 : 2 * e);
            break;
          case 1:  // within a voxel of an edge
            p_W[a] = e + res * u(rng);
            break;
          case 2:
            p_W[a] = 2.0 * edge * u(rng);
            break;
          default:
            p_W[a] = 1e-3 * u(rng);
        }
      }
      octomap::OcTreeKey key;
      ASSERT_EQ(map_internal::TreeKeyInRange(1.0 / tree.getResolution(), p_W),
                tree.coordToKeyChecked(p_W.x(), p_W.y(), p_W.z(), key))
          << "resolution " << res << ", point " << p_W.transpose();
    }
    for (const double bad : {std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::infinity(), -1e300}) {
      EXPECT_FALSE(map_internal::TreeKeyInRange(1.0 / res, {0.0, bad, 0.0}));
    }
  }
}

// The scan's points to W a block at a time (CloudToWorld, eight at a time in AVX-512 registers and
// one at a time) against InsertScan's reference reading (ForEachPointInW), Eigen's transform and
// norm: the same points
// kept, in order, float bits equal, and the same counts. Random poses and points, some not
// finite, some beyond the key range or its float, some at the key range's edges.
TEST(MapInsertion, CloudToWorldIsTheReferenceLoopBitForBit) {
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const float kNaN = std::numeric_limits<float>::quiet_NaN(),
              kInf = std::numeric_limits<float>::infinity();
  std::size_t kept_total = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double res = std::array{0.1, 0.05, 0.13, 0.25}[trial % 4];
    const double factor = 1.0 / res, edge = 32768.0 * res;
    Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
    q.normalize();
    Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
    if (trial % 5 != 0) X_WS.linear() = q.toRotationMatrix();
    X_WS.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng)) * (trial % 7 == 0 ? edge : 50.0);
    const Eigen::Vector3d origin_W = X_WS.translation();
    std::vector<Eigen::Vector3f> points(std::uniform_int_distribution<int>(0, 300)(rng));
    for (Eigen::Vector3f& p : points) {
      const double reach = std::array{0.5, 10.0, 40.0, 2.0 * edge, 1e30}[trial % 5];
      for (int i = 0; i < 3; ++i) p[i] = static_cast<float>(reach * u(rng));
      if (u(rng) > 0.95)
        p[std::uniform_int_distribution<int>(0, 2)(rng)] = u(rng) > 0 ? kNaN : kInf;
      if (u(rng) > 0.97) p[0] = -kInf;
    }
    // The reference: InsertScan's reading for the OctoMap path.
    std::vector<map_internal::Point3f> ref;
    std::vector<double> norms;
    map_internal::CloudCounts ref_counts;
    map_internal::ForEachPointInW(
        points, X_WS, factor, &ref_counts.dropped_nonfinite, &ref_counts.dropped_out_of_key_range,
        [&](const Eigen::Vector3d& p_W) {
          norms.push_back((p_W - origin_W).norm());
          ref.push_back({{static_cast<float>(p_W.x()), static_cast<float>(p_W.y()),
                          static_cast<float>(p_W.z())}});
          ++ref_counts.inserted;
        });
    // Mostly a max range equal to one point's norm: a norm or a coordinate a double's last bit
    // away from Eigen's then changes the count, where the floats would rarely show it.
    double max_range = trial % 6 == 0 ? -1.0 : 20.0 * std::abs(u(rng));
    if (trial % 6 > 1 && !norms.empty()) {
      max_range = norms[std::uniform_int_distribution<std::size_t>(0, norms.size() - 1)(rng)];
    }
    for (const double norm : norms) ref_counts.beyond_max_range += norm > max_range ? 1 : 0;
    for (const bool wide : {false, true}) {
      std::vector<map_internal::Point3f> out(points.size());
      map_internal::CloudCounts counts;
      const std::size_t kept = map_internal::CloudToWorld(points, X_WS, origin_W, factor, max_range,
                                                          wide, out.data(), &counts);
      ASSERT_EQ(kept, ref.size()) << "trial " << trial << (wide ? ", wide" : "");
      // (memcmp's pointers must not be null, even for no bytes: ref may be empty.)
      ASSERT_TRUE(kept == 0 ||
                  std::memcmp(out.data(), ref.data(), kept * sizeof(map_internal::Point3f)) == 0)
          << "trial " << trial << (wide ? ", wide" : "");
      EXPECT_EQ(counts.inserted, ref_counts.inserted);
      EXPECT_EQ(counts.dropped_nonfinite, ref_counts.dropped_nonfinite);
      EXPECT_EQ(counts.dropped_out_of_key_range, ref_counts.dropped_out_of_key_range);
      EXPECT_EQ(counts.beyond_max_range, ref_counts.beyond_max_range) << "trial " << trial;
    }
    kept_total += ref.size();
  }
  EXPECT_GT(kept_total, 20000u);
}

// Insert's rays to eight end points in range, eight at a time in AVX-512 registers, against one at
// a time (Insert's own arithmetic): the same answer, and each ray's end, length and key bit for
// bit. Random ends near and far, on voxel borders, at the key range's edges and past them, not
// finite, within and beyond the max range (negative: none).
TEST(MapInsertion, EightInRangeRaysAreInsertsRaysBitForBit) {
  if (!map_internal::WideWalksSupported()) GTEST_SKIP() << "this CPU has no AVX-512F";
  std::mt19937_64 rng(25122026);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int in_range = 0, keyed = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double res = std::array{0.1, 0.05, 0.13, 0.25}[trial % 4];
    const double edge = 32768.0 * res;
    const double maxrange = std::array{-1.0, 20.0, 200.0, 1e9}[(trial / 4) % 4];
    map_internal::Point3f origin;
    for (float& x : origin.x) x = static_cast<float>(trial % 3 == 0 ? edge * u(rng) : 5.0 * u(rng));
    map_internal::Point3f ends[8];
    for (map_internal::Point3f& e : ends) {
      for (int i = 0; i < 3; ++i) {
        double x = origin.x[i] + std::array{0.3, 10.0, 100.0}[(trial / 16) % 3] * u(rng);
        switch (std::uniform_int_distribution<int>(0, 40)(rng)) {
          case 0:
            x = std::round(x / res) * res;  // on a border
            break;
          case 1:
            x = (u(rng) > 0 ? edge : -edge) + res * u(rng);  // at the key range's edge
            break;
          case 2:
            x = std::numeric_limits<double>::infinity();
            break;
          case 3:
            x = std::numeric_limits<double>::quiet_NaN();
            break;
          case 4:
            x = 1e12 * u(rng);
            break;
          default:
            break;
        }
        e.x[i] = static_cast<float>(x);
      }
    }
    map_internal::RayEnd one[8], eight[8];
    const bool a = map_internal::EightInRangeRays(1.0 / res, ends, origin, maxrange, false, one);
    const bool b = map_internal::EightInRangeRays(1.0 / res, ends, origin, maxrange, true, eight);
    ASSERT_EQ(a, b) << "trial " << trial;
    if (!a) continue;
    ++in_range;
    for (int j = 0; j < 8; ++j) {
      ASSERT_EQ(std::memcmp(&one[j].end, &eight[j].end, sizeof(map_internal::Point3f)), 0);
      ASSERT_EQ(std::memcmp(&one[j].length, &eight[j].length, sizeof(float)), 0)
          << "trial " << trial << ", ray " << j;
      ASSERT_EQ(one[j].keyed, eight[j].keyed) << "trial " << trial << ", ray " << j;
      ASSERT_EQ(one[j].hit, eight[j].hit);
      if (!one[j].keyed) continue;
      ++keyed;
      for (int i = 0; i < 3; ++i) ASSERT_EQ(one[j].key[i], eight[j].key[i]) << "trial " << trial;
    }
  }
  EXPECT_GT(in_range, 3000);
  EXPECT_GT(keyed, 20000);
}

// The walks' start states, set up eight at a time in AVX-512 registers, against RayStart's one at a
// time, field by field and bit for bit: random rays from random origins (some on voxel borders,
// some along axes, some ending in the origin's voxel or out of the key range).
TEST(MapInsertion, WideWalkStartsAreRayStartsBitForBit) {
  if (!map_internal::WideWalksSupported()) GTEST_SKIP() << "this CPU has no AVX-512F";
  std::mt19937_64 rng(24122026);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::size_t walks_compared = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double res = std::array{0.1, 0.05, 0.13, 0.25}[trial % 4];
    map_internal::TreeConstants c;
    c.resolution = res;
    c.resolution_factor = 1. / res;
    const double spread = trial % 2 == 0 ? 2.0 : 300.0;
    auto point = [&](const map_internal::Point3f& near, double reach) {
      map_internal::Point3f p;
      for (int i = 0; i < 3; ++i) {
        double x = near.x[i] + reach * u(rng);
        if (trial % 3 == 0 && u(rng) > 0.5) x = std::round(x / res) * res;  // on a border
        p.x[i] = static_cast<float>(x);
      }
      return p;
    };
    const map_internal::Point3f origin = point({{0, 0, 0}}, spread);
    octomap::OcTreeKey key_origin;
    for (int i = 0; i < 3; ++i) {
      ASSERT_TRUE(
          map_internal::CoordToKeyChecked(c.resolution_factor, origin.x[i], &key_origin[i]));
    }
    std::vector<map_internal::RayEnd> rays(std::uniform_int_distribution<int>(1, 40)(rng));
    for (map_internal::RayEnd& r : rays) {
      r.end = point(
          origin, std::array{0.02, 0.3, 5.0, 40.0}[std::uniform_int_distribution<int>(0, 3)(rng)]);
      if (u(rng) > 0.8) r.end.x[std::uniform_int_distribution<int>(0, 2)(rng)] = origin.x[0];
      const float d[3] = {r.end.x[0] - origin.x[0], r.end.x[1] - origin.x[1],
                          r.end.x[2] - origin.x[2]};
      const float sq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      r.length = static_cast<float>(std::sqrt(double{sq}));
      r.keyed = u(rng) > -0.9;
      for (int i = 0; i < 3; ++i) {
        r.keyed &= map_internal::CoordToKeyChecked(c.resolution_factor, r.end.x[i], &r.key[i]);
      }
    }
    const int lo[3] = {100, 200, 300}, shift[3] = {12, 11, 10};
    const map_internal::WalkFrame frame(c, origin, key_origin, lo, shift);
    std::vector<map_internal::DenseWalk> one(rays.size()), eight(rays.size());
    const std::size_t n1 =
        map_internal::StartWalks(c, frame, rays.data(), rays.size(), false, one.data());
    const std::size_t n8 =
        map_internal::StartWalks(c, frame, rays.data(), rays.size(), true, eight.data());
    ASSERT_EQ(n1, n8) << "trial " << trial;
    for (std::size_t w = 0; w < n1; ++w) {
      ASSERT_EQ(std::memcmp(&one[w], &eight[w], sizeof(map_internal::DenseWalk)), 0)
          << "trial " << trial << ", walk " << w;
    }
    walks_compared += n1;
  }
  EXPECT_GT(walks_compared, 2000u);
}

TEST(MapInsertion, BlockedBitsAtTheEdgesOfTheKeyRange) {
  Pair m(OccupancyMapParams{});
  const Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 200; ++i) pts.emplace_back(0.01f * i, 0.5f, -0.3f);
  m.fast.InsertScan(pts, X);
  m.ref.InsertScan(pts, X);
  const std::array<std::array<int, 3>, 4> sizes = {{{1, 1, 1}, {64, 1, 1}, {130, 3, 2}, {0, 5, 5}}};
  const octomap::key_type top = 65535 - 40;
  for (const auto& size : sizes) {
    for (const octomap::OcTreeKey& lo :
         {octomap::OcTreeKey(32760, 32770, 32760), octomap::OcTreeKey(top, top, top),
          octomap::OcTreeKey(0, 0, 0), octomap::OcTreeKey(32704, 32768, 32765)}) {
      for (bool unknown : {false, true}) {
        ASSERT_TRUE(BlockedBitsMatchTree(m.fast, internal::SyncedTree(m.ref), lo, size, unknown));
      }
    }
  }
}

TEST(MapInsertion, SyncThroughPrunedNodesAndFilesRoundTrip) {
  OccupancyMapParams p;
  p.max_range_m = 4.0;
  Pair m(p);
  std::mt19937_64 rng(7);
  // The same dense scan many times: free space clamps, the tree prunes it into coarse leaves, and
  // later scans from elsewhere must expand them again.
  for (int scan = 0; scan < 14; ++scan) {
    const Eigen::Isometry3d X = RandomPose(rng, scan < 8 ? 0.0 : 1.5);
    std::vector<Eigen::Vector3f> pts;
    for (int i = 0; i < 40; ++i)
      for (int j = 0; j < 40; ++j)
        pts.emplace_back(3.0f, -1.0f + 0.05f * static_cast<float>(i),
                         -1.0f + 0.05f * static_cast<float>(j));
    m.fast.InsertScan(pts, X);
    m.ref.InsertScan(pts, X);
    if (scan % 3 == 0) ExpectSame(m, "pruning");
  }
  ExpectSame(m, "end");
  std::size_t coarse = 0;
  for (auto it = internal::SyncedTree(m.ref).begin_leafs();
       it != internal::SyncedTree(m.ref).end_leafs(); ++it)
    coarse += it.getDepth() < 16;
  EXPECT_GT(coarse, 0u) << "the scans should have made the tree prune";

  const auto dir = std::filesystem::temp_directory_path() /
                   ("dwa3d_map_insertion_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (const char* ext : {".ot", ".bt"}) {
    SCOPED_TRACE(ext);
    const auto file = dir / (std::string("map") + ext);
    m.fast.Save(file);
    Pair loaded(p);
    loaded.fast.Load(file);
    loaded.ref.Load(file);
    const auto saved = Voxels(internal::SyncedTree(m.fast));
    if (std::string(ext) == ".ot") {
      EXPECT_TRUE(SameVoxelSets(Voxels(internal::SyncedTree(loaded.fast)), saved, "loaded .ot"));
    }
    ExpectSame(loaded, "loaded");
    // Both go on inserting from the loaded tree (the grid filled from coarse leaves).
    for (int scan = 0; scan < 4; ++scan) {
      const Eigen::Isometry3d X = RandomPose(rng, 2.0);
      const auto pts = RandomScan(rng, X, p.resolution_m, p.max_range_m);
      loaded.fast.InsertScan(pts, X);
      loaded.ref.InsertScan(pts, X);
    }
    ExpectSame(loaded, "after loading and inserting");
  }
  std::filesystem::remove_all(dir);
}

TEST(MapInsertion, LoadRefusesMapsPastTheVoxelLimit) {
  // A tree whose root is one free leaf: 2^48 finest-level voxels (an .ot file written by hand:
  // header, then the root's log-odds and its child bits, none).
  const auto file = std::filesystem::temp_directory_path() /
                    ("dwa3d_map_huge_" + std::to_string(::getpid()) + ".ot");
  {
    std::ofstream out(file, std::ios::binary);
    out << "# Octomap OcTree file\nid OcTree\nsize 1\nres 0.1\ndata\n";
    const float log_odds = -2.0f;
    const char no_children = 0;
    out.write(reinterpret_cast<const char*>(&log_odds), sizeof log_odds);
    out.write(&no_children, 1);
  }
  OccupancyMap map;
  map.SetOccupied({1, 1, 1});
  try {
    map.Load(file);
    ADD_FAILURE() << "Load() took a map of 2^48 voxels";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("finest-level voxels"), std::string::npos) << e.what();
  }
  EXPECT_EQ(map.occupancy({1, 1, 1}), Occupancy::kOccupied);  // left as it was
  EXPECT_EQ(map.KnownVoxelCount(), 1u);
  std::filesystem::remove(file);
}

TEST(MapInsertion, BackendParameter) {
  MapInsertion m = MapInsertion::kFast;
  EXPECT_TRUE(ParseMapInsertion("octomap", &m));
  EXPECT_EQ(m, MapInsertion::kOctomap);
  EXPECT_TRUE(ParseMapInsertion("fast", &m));
  EXPECT_EQ(m, MapInsertion::kFast);
  EXPECT_FALSE(ParseMapInsertion("Fast", &m));
  EXPECT_STREQ(ToString(MapInsertion::kOctomap), "octomap");
  EXPECT_EQ(OccupancyMapParams{}.insertion, MapInsertion::kFast);
  OccupancyMapParams bad;
  bad.insertion = static_cast<MapInsertion>(7);
  ASSERT_EQ(bad.Validate().errors.size(), 1u);
  EXPECT_EQ(bad.Validate().errors[0].key, "insertion");
}

}  // namespace
}  // namespace dwa3d
