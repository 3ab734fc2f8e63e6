// BlockedGrid: a dense, robot-centric mirror of an OccupancyMap's "blocked" voxels (occupied, or
// unknown when unknown_is_obstacle) over a key box, and OccupancyMap::CastRay on it.
//
// CastRay() here walks the same voxels in the same order with the same double arithmetic as
// OccupancyMap::CastRay and returns the same distance, bit for bit: only the per-voxel lookup
// differs (one bit instead of an OcTree search). A ray whose walk stays in the box is first
// checked at points sampled along it against the blocked voxels dilated by one (near_); where
// that proves the walk would meet nothing, it returns -1 without walking. Voxels outside the box
// are read from the map (OccupancyMap::OccupancyAt), so results never depend on the box, only the
// speed does.
//
// Frames: W. Units: metres. Ownership: Refresh() keeps a pointer to the map, which must outlive
// the grid and must not change while the grid is read (refresh again after it changes).
// Thread safety: const members may be called from several threads at once.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "dwa3d/map/occupancy_map.h"

namespace dwa3d {

class BlockedGrid {
 public:
  // Mirrors the key box covering the world box [lo_W, hi_W] (clamped to the tree's key range and
  // to kMaxSide voxels a side; what is cut off is still read exactly, from the map) through
  // OccupancyMap::BlockedBits. Non-finite corners leave the box empty (every read falls back).
  void Refresh(const OccupancyMap& map, const Eigen::Vector3d& lo_W, const Eigen::Vector3d& hi_W,
               bool unknown_is_obstacle);

  // map.CastRay(origin_W, dir_W, max_length_m, unknown_is_obstacle) as a distance: the hit's
  // distance_m, or -1 when it meets nothing. Needs a Refresh() first.
  double CastRay(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W,
                 double max_length_m) const {
    return CastRayBelow(origin_W, dir_W, max_length_m, std::numeric_limits<double>::infinity());
  }

  // For a running minimum: CastRay's value whenever that is < cut_m; otherwise CastRay's value
  // or -1 (the walk stops once no voxel it has not reached can have its centre nearer than
  // cut_m). min(cut_m, result >= 0 ? result : cut_m) is therefore exactly what CastRay gives.
  double CastRayBelow(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W,
                      double max_length_m, double cut_m) const {
    return CastRayBelow(origin(origin_W), dir_W, max_length_m, cut_m);
  }

  // A ray origin with its voxel looked up once, for many rays from it (a beam).
  struct Origin {
    Eigen::Vector3d p_W;
    bool finite = false;
    bool in_tree = false;  // finite and inside the tree's key range
    octomap::OcTreeKey key;
    double clear_m = 0.0;  // no blocked voxel's centre is nearer to p_W than this
    // The largest number of voxels a walk may reach from key on every axis and still stay in the
    // box and off the tree's edges (-1: none).
    long max_reach = -1;
    std::array<double, 3> at_vox{0, 0, 0};  // p_W in voxels from the box's lowest corner
    bool near_blocked = true;  // p_W's voxel is within one of a blocked voxel (or not in the box)
  };
  // clear_m: a lower bound on the distance from p_W to every blocked voxel's centre (from
  // clearance(), less how far p_W lies from the point it was measured at); rays that cannot
  // reach that far return -1 without walking, exactly as their walk would.
  Origin origin(const Eigen::Vector3d& p_W, double clear_m = 0.0) const;

  // The largest cube of voxels around p_W's voxel verified empty in the box, up to a radius of
  // about max_m: its centre (voxels from the box's lowest corner) and L-infinity radius in voxels
  // (-1: none, p_W's voxel blocked or outside the box).
  struct ClearCube {
    std::array<int, 3> centre{0, 0, 0};
    int radius = -1;
  };
  ClearCube ClearCubeAround(const Eigen::Vector3d& p_W, double max_m) const;
  // A lower bound on the distance from the cube's point to the centre of every blocked voxel, in
  // the box or not (0 for no cube).
  double clearance(const ClearCube& cube) const;
  double clearance(const Eigen::Vector3d& p_W, double max_m) const {
    return clearance(ClearCubeAround(p_W, max_m));
  }
  double CastRayBelow(const Origin& origin, const Eigen::Vector3d& dir_W, double max_length_m,
                      double cut_m) const;

  // Whether CastRayBelow(origin, dir_W, max_length_m, cut_m) returns -1 by its proofs alone,
  // without a walk: the origin's clearance, or ProvenClear on a walk that stays in the box. False
  // for input it rejects (not finite, a zero direction, a negative length, an origin outside the
  // tree).
  bool ProvenMiss(const Origin& origin, const Eigen::Vector3d& dir_W, double max_length_m,
                  double cut_m) const;
  // ProvenMiss for rays i < n from one origin with one cut, as bit i % 64 of proven[i / 64]
  // ((n + 63) / 64 words, all written): eight at a time in AVX-512 registers where the CPU has
  // AVX-512F and `wide`, with the same IEEE operations lane by lane (for directions of unit length
  // to 1e-12, a beam's; the others one by one), else one by one. The same bits either way.
  void ProvenMisses(const Origin& origin, const Eigen::Vector3d* dirs_W, const double* lengths_m,
                    std::size_t n, double cut_m, std::uint64_t* proven, bool wide = true) const;

  // CastRayBelow(origin, dirs_W[k], lengths_m[k], cut_m) for each k = rays[i], i < n, into
  // results[i]: where the CPU has AVX-512F, the walks eight at a time in its registers (each the
  // same steps as CastRay's, lane by lane) and without ProvenClear's test, which ProvenMisses
  // has made (where it would hold, the walk gives the same); else two at a time
  // (CastRayPairBelow).
  void CastRaysBelow(const Origin& origin, const Eigen::Vector3d* dirs_W, const double* lengths_m,
                     const std::uint32_t* rays, std::size_t n, double cut_m, double* results) const;

  // The first i < n for which CastRayBelow(origin(origins_W[i], clear_m[i]), dir_W, lengths_m[i],
  // inf) meets a blocked voxel (>= 0), or n when none does: a sweep chord's lines, one direction
  // from many origins. Where the CPU has AVX-512F, eight lines at a time in its registers (each
  // line's origin, set-up and walk lane by lane; ProvenClear is not tried, its walk gives the
  // same); else one by one.
  std::size_t FirstLineHit(const Eigen::Vector3d* origins_W, const double* clear_m,
                           const double* lengths_m, std::size_t n,
                           const Eigen::Vector3d& dir_W) const;

  // CastRayBelow for two rays from one origin with one cut, walked side by side (a voxel walk is
  // a chain of dependent additions; two at once keep the CPU busy): *result_a, *result_b.
  void CastRayPairBelow(const Origin& origin, const Eigen::Vector3d& dir_a, double length_a,
                        const Eigen::Vector3d& dir_b, double length_b, double cut_m,
                        double* result_a, double* result_b) const;

  // False only when no voxel meeting the world box [lo_W, hi_W] (one voxel added around it) is
  // blocked: that key box lies in the mirror and none of its bits is set. A key box within
  // `known` (a cube this grid verified clear) is not read again.
  bool AnyBlocked(const Eigen::Vector3d& lo_W, const Eigen::Vector3d& hi_W,
                  const ClearCube& known) const;
  bool AnyBlocked(const Eigen::Vector3d& lo_W, const Eigen::Vector3d& hi_W) const {
    return AnyBlocked(lo_W, hi_W, ClearCube());
  }

  // Whether the voxel with this key is blocked (the box, or the map outside it).
  bool blocked(const octomap::OcTreeKey& key) const;

  const octomap::OcTreeKey& lo() const { return lo_; }
  const std::array<int, 3>& size() const { return size_; }  // voxels per axis (x, y, z)
  bool InBox(const octomap::OcTreeKey& key) const {
    return static_cast<unsigned>(key[0] - lo_[0]) < static_cast<unsigned>(size_[0]) &&
           static_cast<unsigned>(key[1] - lo_[1]) < static_cast<unsigned>(size_[1]) &&
           static_cast<unsigned>(key[2] - lo_[2]) < static_cast<unsigned>(size_[2]);
  }

  static constexpr int kMaxSide = 256;

 private:
  // A ray's walk, set up as CastRay sets it up.
  struct Walk {
    const Eigen::Vector3d* origin_W;
    double max_length_m;
    double t_limit;  // max_length + res, or less under a cut
    octomap::OcTreeKey key;
    int step[3];
    double t_max[3];
    double t_delta[3];
    bool unchecked;  // every voxel it can read is in the box and off the tree's edges
  };
  // SetUp's proofs for a valid ray (input checked, origin in the tree): sets *t_limit and
  // *unchecked as SetUp does and returns whether the walk is proven to meet nothing.
  bool ProvedMiss(const Origin& origin, const Eigen::Vector3d& dir_W, double dir_norm2,
                  double max_length_m, double cut_m, double* t_limit, bool* unchecked) const;
  void ProvenMissesWide(const Origin& origin, const Eigen::Vector3d* dirs_W,
                        const double* lengths_m, std::size_t n, double cut_m,
                        std::uint64_t* proven) const;
  // Returns false with *result set when CastRay returns before walking.
  bool SetUp(const Origin& origin, const Eigen::Vector3d& dir_W, double max_length_m, double cut_m,
             Walk* w, double* result) const;
  std::size_t FirstLineHitWide(const Eigen::Vector3d* origins_W, const double* clear_m,
                               const double* lengths_m, std::size_t n,
                               const Eigen::Vector3d& dir_W) const;
  void CastRaysWide(const Origin& origin, const Eigen::Vector3d* dirs_W, const double* lengths_m,
                    const std::uint32_t* rays, std::size_t n, double cut_m, double* results) const;
  // The walk set up in `w`: WalkChecked, or the lane walk on the bits where it is unchecked.
  double WalkOne(Walk& w) const;
  // The general walk: reads outside the box from the map, stops at the tree's edges.
  double WalkChecked(Walk& w) const;
  // Distance of the blocked voxel at bit index `at` when within reach; -1 otherwise.
  double HitAt(const Eigen::Vector3d& origin_W, double max_length_m, std::uint64_t at) const;
  bool fallback(const octomap::OcTreeKey& key) const;
  std::uint64_t BitIndex(const octomap::OcTreeKey& key) const {
    return static_cast<std::uint64_t>(key[0] - lo_[0]) +
           static_cast<std::uint64_t>(size_[0]) *
               (static_cast<std::uint64_t>(key[1] - lo_[1]) +
                static_cast<std::uint64_t>(size_[1]) * static_cast<std::uint64_t>(key[2] - lo_[2]));
  }
  // Bit index steps of the walk's axes.
  std::array<std::ptrdiff_t, 3> BitSteps(const Walk& w) const {
    return {w.step[0], w.step[1] * static_cast<std::ptrdiff_t>(size_[0]),
            w.step[2] * static_cast<std::ptrdiff_t>(size_[0]) * size_[1]};
  }
  // True only when the walk of this ray (unit direction dir, entering voxels up to t_limit_m, all
  // of them in the box) cannot meet a blocked voxel: points sampled along it all lie in voxels
  // with no blocked voxel within the ball that `near_` dilates by (see Refresh).
  bool ProvenClear(const Origin& origin, const Eigen::Vector3d& dir, double t_limit_m) const;
  // Whether any bit of the box-relative key box [a, b] (inclusive, inside the box) is set.
  bool AnyBit(const int a[3], const int b[3]) const;
  bool bit(std::uint64_t at) const { return ((bits_[at >> 6] >> (at & 63)) & 1u) != 0; }

  const OccupancyMap* map_ = nullptr;
  const octomap::OcTree* tree_ = nullptr;
  bool unknown_is_obstacle_ = true;
  octomap::OcTreeKey lo_{0, 0, 0};
  std::array<int, 3> size_{0, 0, 0};
  std::vector<std::uint64_t> bits_;
  std::vector<std::uint64_t> near_;       // bits_ dilated by one voxel on every axis (27 voxels)
  Eigen::Vector3d lo_corner_W_{0, 0, 0};  // the box's lowest corner (of voxel lo_)
  // A voxel's centre is within this of any point of it (half its diagonal), plus a margin far
  // above the walk's rounding: CastRayBelow's stopping distance past the cut.
  double cut_slack_m_ = 0.0;
  double inv_res_ = 0.0;  // for the conservative reach bound only
};

}  // namespace dwa3d
