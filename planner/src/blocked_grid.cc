#include "dwa3d/map/blocked_grid.h"

#include <algorithm>
#include <bit>
#if defined(__x86_64__)
#include <immintrin.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "cpu.h"
#include "dwa3d/map/octree_access.h"
#include "map/tree_key.h"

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

// The inner loop of CastRay's walk for a walk that needs no fallback and no edge test: the same
// t_max updates and the same axis choice, `t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) :
// (t_max[1] < t_max[2] ? 1 : 2)`, as masks instead of branches (the comparisons are as
// unpredictable as the ray's direction). t_max[dim] += t_delta[dim] becomes adding t_delta or
// +0.0 to each axis; t_max is > 0 or +inf, which +0.0 leaves unchanged. The voxel is tracked as
// its bit index only.
#if defined(__SSE2__)
class Lane {
 public:
  Lane(const double t_max[3], const double t_delta[3], const std::ptrdiff_t istep[3],
       std::uint64_t at, double t_limit)
      : t0_(_mm_set_sd(t_max[0])),
        t1_(_mm_set_sd(t_max[1])),
        t2_(_mm_set_sd(t_max[2])),
        d0_(_mm_set_sd(t_delta[0])),
        d1_(_mm_set_sd(t_delta[1])),
        d2_(_mm_set_sd(t_delta[2])),
        limit_(_mm_set_sd(t_limit)),
        steps_{static_cast<std::uint64_t>(istep[2]), static_cast<std::uint64_t>(istep[0]),
               static_cast<std::uint64_t>(istep[1]), static_cast<std::uint64_t>(istep[2])},
        at_(at) {}
  // Steps to the next voxel; false when it is entered past t_limit (the walk ends).
  bool advance() {
    const __m128d c01 = _mm_cmplt_sd(t0_, t1_);
    const __m128d c02 = _mm_cmplt_sd(t0_, t2_);
    const __m128d c12 = _mm_cmplt_sd(t1_, t2_);
    const __m128d m0 = _mm_and_pd(c01, c02);
    const __m128d m1 = _mm_andnot_pd(c01, c12);
    const __m128d m2 = _mm_andnot_pd(_mm_or_pd(m0, m1), _mm_castsi128_pd(_mm_set1_epi32(-1)));
    const __m128d entry =
        _mm_or_pd(_mm_or_pd(_mm_and_pd(m0, t0_), _mm_and_pd(m1, t1_)), _mm_and_pd(m2, t2_));
    at_ += steps_[(_mm_movemask_pd(m0) & 1) | ((_mm_movemask_pd(m1) & 1) << 1)];
    t0_ = _mm_add_sd(t0_, _mm_and_pd(m0, d0_));
    t1_ = _mm_add_sd(t1_, _mm_and_pd(m1, d1_));
    t2_ = _mm_add_sd(t2_, _mm_and_pd(m2, d2_));
    return _mm_comile_sd(entry, limit_) != 0;
  }
  std::uint64_t at() const { return at_; }

 private:
  __m128d t0_, t1_, t2_, d0_, d1_, d2_, limit_;
  std::uint64_t steps_[4];  // by (x chosen) | (y chosen) << 1: z, x, y
  std::uint64_t at_;
};
#else
class Lane {
 public:
  Lane(const double t_max[3], const double t_delta[3], const std::ptrdiff_t istep[3],
       std::uint64_t at, double t_limit)
      : t0_(t_max[0]),
        t1_(t_max[1]),
        t2_(t_max[2]),
        d0_(std::bit_cast<std::uint64_t>(t_delta[0])),
        d1_(std::bit_cast<std::uint64_t>(t_delta[1])),
        d2_(std::bit_cast<std::uint64_t>(t_delta[2])),
        limit_(t_limit),
        i0_(static_cast<std::uint64_t>(istep[0])),
        i1_(static_cast<std::uint64_t>(istep[1])),
        i2_(static_cast<std::uint64_t>(istep[2])),
        at_(at) {}
  bool advance() {
    const std::uint64_t c01 = t0_ < t1_, c02 = t0_ < t2_, c12 = t1_ < t2_;
    const std::uint64_t m0 = 0 - (c01 & c02);
    const std::uint64_t m1 = 0 - ((c01 ^ 1) & c12);
    const std::uint64_t m2 = ~(m0 | m1);
    const double entry = std::bit_cast<double>((std::bit_cast<std::uint64_t>(t0_) & m0) |
                                               (std::bit_cast<std::uint64_t>(t1_) & m1) |
                                               (std::bit_cast<std::uint64_t>(t2_) & m2));
    at_ += (i0_ & m0) | (i1_ & m1) | (i2_ & m2);
    t0_ += std::bit_cast<double>(d0_ & m0);
    t1_ += std::bit_cast<double>(d1_ & m1);
    t2_ += std::bit_cast<double>(d2_ & m2);
    return entry <= limit_;
  }
  std::uint64_t at() const { return at_; }

 private:
  double t0_, t1_, t2_;
  std::uint64_t d0_, d1_, d2_;
  double limit_;
  std::uint64_t i0_, i1_, i2_;
  std::uint64_t at_;
};
#endif

// dst's bit j |= src's bit j + k (src's bits outside it read 0).
void OrShifted(const std::vector<std::uint64_t>& src, std::ptrdiff_t k,
               std::vector<std::uint64_t>* dst) {
  const auto n = static_cast<std::ptrdiff_t>(src.size());
  const std::ptrdiff_t q = k >= 0 ? k / 64 : -((-k + 63) / 64);  // floor(k / 64)
  const auto r = static_cast<unsigned>(k - 64 * q);              // in [0, 64)
  auto word = [&](std::ptrdiff_t i) {
    return i >= 0 && i < n ? src[static_cast<std::size_t>(i)] : 0;
  };
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    std::uint64_t w = word(i + q) >> r;
    if (r != 0) w |= word(i + q + 1) << (64 - r);
    (*dst)[static_cast<std::size_t>(i)] |= w;
  }
}

}  // namespace

void BlockedGrid::Refresh(const OccupancyMap& map, const Eigen::Vector3d& lo_W,
                          const Eigen::Vector3d& hi_W, bool unknown_is_obstacle) {
  map_ = &map;
  tree_ =
      &internal::KeySpace(map);  // key arithmetic only: voxels come from BlockedBits / OccupancyAt
  unknown_is_obstacle_ = unknown_is_obstacle;
  const double res = tree_->getResolution();
  cut_slack_m_ = 0.5 * std::sqrt(3.0) * res + 1e-6;
  inv_res_ = 1.0 / res;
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
  map.BlockedBits(lo_, size_, unknown_is_obstacle, &bits_);
  for (int i = 0; i < 3; ++i) {
    lo_corner_W_[i] = tree_->keyToCoord(lo_[i]) - 0.5 * res;
  }
  // near_: bits_ dilated by the 3 x 3 x 3 cube, axis by axis (ProvenClear). On the flat index an
  // offset (dx, dy, dz) is dx + sx (dy + sy dz) wherever both voxels lie in the box; where a row
  // or plane wraps, the shifts only set more bits, which keeps the test conservative.
  const std::ptrdiff_t sx = size_[0], sxy = static_cast<std::ptrdiff_t>(size_[0]) * size_[1];
  near_ = bits_;
  std::vector<std::uint64_t> pass;
  for (const std::ptrdiff_t axis : {std::ptrdiff_t{1}, sx, sxy}) {
    pass = near_;
    OrShifted(pass, axis, &near_);
    OrShifted(pass, -axis, &near_);
  }
}

[[gnu::always_inline]] inline bool BlockedGrid::ProvenClear(const Origin& origin,
                                                            const Eigen::Vector3d& dir,
                                                            double t_limit_m) const {
  // A voxel u the walk enters holds (up to rounding) a point p of the segment [0, t_limit]. From p,
  // the line stays in the cube of voxels within 1 of u on every axis for a length >= 1 / |d_i|
  // each way along the axis i it leaves by: >= 3 in all when it leaves by one axis both ways,
  // >= 1 / |d_i| + 1 / |d_j| >= 2 sqrt(2) = 2.83 by two. Samples less than that apart, t = 0
  // and t_limit among them, put one inside that cube: near_ has its voxel's bit when u is
  // blocked. The samples lie within t_limit of the origin, hence in the box (the walk is
  // unchecked).
  constexpr double kStep = 2.7;  // voxels: 0.13 short of 2.83, far above the rounding
  const double t_vox = t_limit_m * inv_res_;
  if (!(t_vox >= 0.0) || t_vox > 1e4) return false;
  const std::uint64_t sx = static_cast<std::uint64_t>(size_[0]);
  const std::uint64_t sxy = sx * static_cast<std::uint64_t>(size_[1]);
  const std::uint64_t n_bits = sxy * static_cast<std::uint64_t>(size_[2]);
  const double* f = origin.at_vox.data();
  auto near = [&](double x, double y, double z) {
    // Truncation is the floor here (in the box the coordinates are >= 0); the bound is for safety.
    const auto at =
        static_cast<std::uint64_t>(static_cast<std::int64_t>(x) +
                                   static_cast<std::int64_t>(sx) * static_cast<std::int64_t>(y) +
                                   static_cast<std::int64_t>(sxy) * static_cast<std::int64_t>(z));
    return at >= n_bits || ((near_[at >> 6] >> (at & 63)) & 1u) != 0;
  };
  // The far end first: that is where obstacles lie.
  if (near(f[0] + t_vox * dir[0], f[1] + t_vox * dir[1], f[2] + t_vox * dir[2])) return false;
  // Then t = k kStep from k = K down to 1, by steps (their rounding, under 1e-9 voxels, is far
  // inside the slack), and t = 0, the origin's voxel, found once per origin. K kStep <= t_vox up
  // to rounding, which the 0.13 voxel of slack in kStep absorbs.
  const int k_far = static_cast<int>(t_vox * (1.0 / kStep));
  const double t_far = k_far * kStep;
  double x = f[0] + t_far * dir[0], y = f[1] + t_far * dir[1], z = f[2] + t_far * dir[2];
  const double step[3] = {kStep * dir[0], kStep * dir[1], kStep * dir[2]};
  for (int k = k_far; k >= 1; --k) {
    if (near(x, y, z)) return false;
    x -= step[0];
    y -= step[1];
    z -= step[2];
  }
  return !origin.near_blocked;
}

bool BlockedGrid::fallback(const octomap::OcTreeKey& key) const {
  const Occupancy o = map_->OccupancyAt(key);
  return o == Occupancy::kOccupied || (o == Occupancy::kUnknown && unknown_is_obstacle_);
}

bool BlockedGrid::AnyBit(const int lo[3], const int hi[3]) const {
  // Row by row; each x run is a few masked words.
  for (int z = lo[2]; z <= hi[2]; ++z) {
    for (int y = lo[1]; y <= hi[1]; ++y) {
      const std::uint64_t row =
          static_cast<std::uint64_t>(size_[0]) *
          (static_cast<std::uint64_t>(y) + static_cast<std::uint64_t>(size_[1]) * z);
      std::uint64_t a = row + static_cast<std::uint64_t>(lo[0]);
      const std::uint64_t b = row + static_cast<std::uint64_t>(hi[0]) + 1;  // exclusive
      while (a < b) {
        const std::uint64_t word = a >> 6, offset = a & 63;
        const std::uint64_t n = std::min<std::uint64_t>(64 - offset, b - a);
        const std::uint64_t mask = (n == 64 ? ~std::uint64_t{0} : ((std::uint64_t{1} << n) - 1))
                                   << offset;
        if (bits_[word] & mask) return true;
        a += n;
      }
    }
  }
  return false;
}

bool BlockedGrid::AnyBlocked(const Eigen::Vector3d& lo_W, const Eigen::Vector3d& hi_W,
                             const ClearCube& known) const {
  if (!lo_W.allFinite() || !hi_W.allFinite()) return true;
  octomap::OcTreeKey klo, khi;
  if (!map_internal::TreeKeyChecked(*tree_, lo_W, &klo) ||
      !map_internal::TreeKeyChecked(*tree_, hi_W, &khi)) {
    return true;
  }
  int a[3], b[3];
  bool within_known = known.radius >= 0;
  for (int i = 0; i < 3; ++i) {
    a[i] = std::min(klo[i], khi[i]) - lo_[i] - 1;  // one voxel more: points on a voxel's face
    b[i] = std::max(klo[i], khi[i]) - lo_[i] + 1;
    if (a[i] < 0 || b[i] >= size_[i]) return true;  // not all mirrored
    within_known = within_known && a[i] >= known.centre[i] - known.radius &&
                   b[i] <= known.centre[i] + known.radius;
  }
  return !within_known && AnyBit(a, b);
}

bool BlockedGrid::blocked(const octomap::OcTreeKey& key) const {
  return InBox(key) ? bit(BitIndex(key)) : fallback(key);
}

// OccupancyMap::CastRay (planner/src/occupancy_map.cc) up to its loop, statement for statement.
BlockedGrid::Origin BlockedGrid::origin(const Eigen::Vector3d& p_W, double clear_m) const {
  Origin o;
  o.p_W = p_W;
  o.finite = p_W.allFinite();
  o.in_tree = map_internal::TreeKeyChecked(*tree_, p_W, &o.key);
  o.clear_m = std::isfinite(clear_m) ? clear_m : 0.0;
  if (o.in_tree) {
    const long key_max = (1L << tree_->getTreeDepth()) - 1;
    o.max_reach = std::numeric_limits<long>::max();
    for (int i = 0; i < 3; ++i) o.at_vox[i] = (p_W[i] - lo_corner_W_[i]) * inv_res_;
    for (int i = 0; i < 3; ++i) {
      const long k = o.key[i], l = k - lo_[i];
      o.max_reach = std::min({o.max_reach, l, size_[i] - 1 - l, k, key_max - 1 - k});
    }
    if (o.max_reach >= 0) {
      const std::uint64_t at = BitIndex(o.key);
      o.near_blocked = ((near_[at >> 6] >> (at & 63)) & 1u) != 0;
    }
  }
  return o;
}

BlockedGrid::ClearCube BlockedGrid::ClearCubeAround(const Eigen::Vector3d& p_W,
                                                    double max_m) const {
  ClearCube cube;
  octomap::OcTreeKey key;
  if (!map_internal::TreeKeyChecked(*tree_, p_W, &key) || !InBox(key)) return cube;
  const std::array<int, 3> c = {key[0] - lo_[0], key[1] - lo_[1], key[2] - lo_[2]};
  const int k_max = static_cast<int>(std::min(std::max(0.0, max_m) * inv_res_, 1e4)) + 1;
  // The cube of L-infinity radius k around the voxel, row by row (x runs are masked words).
  const auto cube_clear = [&](int k) {
    for (int i = 0; i < 3; ++i) {
      if (c[i] - k < 0 || c[i] + k >= size_[i]) return false;  // not all in the box
    }
    const int a[3] = {c[0] - k, c[1] - k, c[2] - k}, b[3] = {c[0] + k, c[1] + k, c[2] + k};
    return !AnyBit(a, b);
  };
  int k = 0;
  while (k < k_max && cube_clear(k)) ++k;
  cube.centre = c;
  cube.radius = k - 1;  // cubes of radius < k are clear
  return cube;
}

double BlockedGrid::clearance(const ClearCube& cube) const {
  // Every blocked voxel is >= radius + 1 voxels away on some axis, so its centre is >= (radius
  // + 1) res from the cube's centre voxel's, which is within half a diagonal of the point.
  const double res = tree_->getResolution();
  return std::max(0.0, (cube.radius + 1) * res - 0.5 * std::sqrt(3.0) * res);
}

[[gnu::always_inline]] inline bool BlockedGrid::ProvedMiss(const Origin& origin,
                                                           const Eigen::Vector3d& dir_W,
                                                           double dir_norm2, double max_length_m,
                                                           double cut_m, double* t_limit,
                                                           bool* unchecked) const {
  const double res = tree_->getResolution();
  // Past t_limit every voxel is entered beyond cut + half a diagonal: its centre is not nearer
  // than the cut (the entry point lies in the voxel), so it cannot lower a minimum of cut_m.
  *t_limit = std::min(max_length_m + res, cut_m + cut_slack_m_);
  // Every voxel the walk reads holds a point within t_limit of the origin, so its centre is
  // within t_limit + half a diagonal (< t_limit + cut_slack): none is blocked when clear_m is
  // beyond that, and the walk would find nothing.
  if (*t_limit + cut_slack_m_ < origin.clear_m) return true;
  // Every voxel the walk reads is entered at t <= t_limit, so it holds a point within t_limit of
  // the origin: at most `reach` voxels from the origin's on each axis. When that neighbourhood
  // lies in the box and off the tree's edges (Origin::max_reach), no read falls back and the edge
  // test never fires.
  const long reach = static_cast<long>(std::min(*t_limit * inv_res_, 1e6)) + 2;
  *unchecked = reach <= origin.max_reach;
  // Walks that stay in the box and provably meet no blocked voxel return what the walk would.
  // The proof needs the direction only to far below its slack: a beam's is unit already.
  return *unchecked && ProvenClear(origin,
                                   std::abs(dir_norm2 - 1.0) < 1e-12
                                       ? dir_W
                                       : Eigen::Vector3d(dir_W / std::sqrt(dir_norm2)),
                                   *t_limit);
}

namespace {
// CastRay's input checks: false where it returns before looking at the map.
bool ValidRay(const BlockedGrid::Origin& origin, const Eigen::Vector3d& dir_W, double dir_norm2,
              double max_length_m) {
  return origin.finite && dir_W.allFinite() && std::isfinite(max_length_m) && max_length_m >= 0.0 &&
         dir_norm2 > 0.0;
}
}  // namespace

bool BlockedGrid::ProvenMiss(const Origin& origin, const Eigen::Vector3d& dir_W,
                             double max_length_m, double cut_m) const {
  const double dir_norm2 = dir_W.squaredNorm();
  if (!ValidRay(origin, dir_W, dir_norm2, max_length_m) || !origin.in_tree) return false;
  double t_limit = 0.0;
  bool unchecked = false;
  return ProvedMiss(origin, dir_W, dir_norm2, max_length_m, cut_m, &t_limit, &unchecked);
}

void BlockedGrid::ProvenMisses(const Origin& origin, const Eigen::Vector3d* dirs_W,
                               const double* lengths_m, std::size_t n, double cut_m,
                               std::uint64_t* proven, bool wide) const {
  std::fill(proven, proven + (n + 63) / 64, std::uint64_t{0});
  if (wide && internal::Avx512fSupported()) {
    ProvenMissesWide(origin, dirs_W, lengths_m, n, cut_m, proven);
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (ProvenMiss(origin, dirs_W[i], lengths_m[i], cut_m))
      proven[i / 64] |= std::uint64_t{1} << (i % 64);
  }
}

#if defined(__x86_64__)
namespace {
// (maskz with all lanes: GCC 12's unmasked forms start from an "undefined" register, which
// -Wmaybe-uninitialized reports.)

// The lanes of `m` whose bit `at` is set in the bitset `words`: the words gathered.
[[gnu::always_inline]] __attribute__((target("avx512f"))) inline __mmask8 BitsSetWide(
    const long long* words, __m512i at, __mmask8 m) {
  const __m512i word = _mm512_mask_i64gather_epi64(_mm512_setzero_si512(), m,
                                                   _mm512_maskz_srli_epi64(0xFF, at, 6), words, 8);
  const __m512i bit = _mm512_and_si512(
      _mm512_maskz_srlv_epi64(0xFF, word, _mm512_and_si512(at, _mm512_set1_epi64(63))),
      _mm512_set1_epi64(1));
  return _mm512_mask_test_epi64_mask(m, bit, bit);
}

// std::min(a, b) lane by lane: b where b < a, else a (NaN in b gives a, as std::min).
[[gnu::always_inline]] __attribute__((target("avx512f"))) inline __m512d MinWide(__m512d a,
                                                                                 __m512d b) {
  return _mm512_mask_mov_pd(a, _mm512_cmp_pd_mask(b, a, _CMP_LT_OQ), b);
}

// The lanes whose value is finite (NaN and +-inf fail).
[[gnu::always_inline]] __attribute__((target("avx512f"))) inline __mmask8 FiniteWide(__m512d v) {
  return _mm512_cmp_pd_mask(_mm512_abs_pd(v),
                            _mm512_set1_pd(std::numeric_limits<double>::infinity()), _CMP_LT_OQ);
}

// Eigen's squaredNorm of (x, y, z) lane by lane: (x x + y y) + z z.
[[gnu::always_inline]] __attribute__((target("avx512f"))) inline __m512d SquaredNormWide(
    __m512d x, __m512d y, __m512d z) {
  return _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(x, x), _mm512_mul_pd(y, y)),
                       _mm512_mul_pd(z, z));
}

// ProvedMiss's reach lane by lane from t_vox = t_limit * inv_res: (long) std::min(t_vox, 1e6) + 2
// (the truncation to int32 is exact for every t_vox the reach test can pass).
[[gnu::always_inline]] __attribute__((target("avx512f"))) inline __m512i ReachWide(__m512d t_vox) {
  const __m512d capped = MinWide(t_vox, _mm512_set1_pd(1e6));
  return _mm512_add_epi64(
      _mm512_maskz_cvtepi32_epi64(0xFF, _mm512_maskz_cvttpd_epi32(0xFF, capped)),
      _mm512_set1_epi64(2));
}

// Eight Vector3d from v (count <= 8 of them; the lanes past count are zero) as x, y and z: their
// 24 doubles in three loads, two permutes a coordinate.
[[gnu::always_inline]] __attribute__((target("avx512f"))) inline void LoadEightWide(
    const Eigen::Vector3d* v, std::size_t count, __m512d xyz[3]) {
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double));  // no padding between them
  const double* d = v->data();
  const std::size_t doubles = 3 * count;
  auto mask_of = [doubles](std::size_t from) {
    const std::size_t k = doubles > from ? std::min<std::size_t>(8, doubles - from) : 0;
    return static_cast<__mmask8>((1u << k) - 1u);
  };
  const __m512d v0 = _mm512_maskz_loadu_pd(mask_of(0), d);
  const __m512d v1 = _mm512_maskz_loadu_pd(mask_of(8), d + 8);
  const __m512d v2 = _mm512_maskz_loadu_pd(mask_of(16), d + 16);
  // v0 = x0 y0 z0 x1 y1 z1 x2 y2, v1 = z2 x3 y3 z3 x4 y4 z4 x5, v2 = y5 z5 x6 y6 z6 x7 y7 z7.
  const __m512i first[3] = {_mm512_set_epi64(0, 0, 15, 12, 9, 6, 3, 0),
                            _mm512_set_epi64(0, 0, 0, 13, 10, 7, 4, 1),
                            _mm512_set_epi64(0, 0, 0, 14, 11, 8, 5, 2)};
  const __m512i last[3] = {_mm512_set_epi64(13, 10, 5, 4, 3, 2, 1, 0),
                           _mm512_set_epi64(14, 11, 8, 4, 3, 2, 1, 0),
                           _mm512_set_epi64(15, 12, 9, 4, 3, 2, 1, 0)};
  for (int i = 0; i < 3; ++i) {
    xyz[i] = _mm512_permutex2var_pd(_mm512_permutex2var_pd(v0, first[i], v1), last[i], v2);
  }
}

// Lane::advance in the lanes of `m`: the axis choice as masks, the bit index moved by its axis's
// step, that axis's t_max by its t_delta (a masked add: t_max is > 0 or +inf). Returns the lanes
// whose new voxel is entered at or before `limit` (the walks that go on).
[[gnu::always_inline]] __attribute__((target("avx512f"))) inline __mmask8 AdvanceWide(
    __m512d t[3], const __m512d d[3], const __m512i step[3], __m512d limit, __m512i* at,
    __mmask8 m) {
  const __mmask8 c01 = _mm512_cmp_pd_mask(t[0], t[1], _CMP_LT_OQ);
  const __mmask8 m0 = c01 & _mm512_cmp_pd_mask(t[0], t[2], _CMP_LT_OQ);
  const __mmask8 m1 = static_cast<__mmask8>(~c01) & _mm512_cmp_pd_mask(t[1], t[2], _CMP_LT_OQ);
  const auto m2 = static_cast<__mmask8>(~(m0 | m1));
  const __m512d entry = _mm512_mask_mov_pd(_mm512_mask_mov_pd(t[2], m1, t[1]), m0, t[0]);
  *at = _mm512_add_epi64(
      *at, _mm512_mask_mov_epi64(_mm512_mask_mov_epi64(step[2], m1, step[1]), m0, step[0]));
  t[0] = _mm512_mask_add_pd(t[0], m0, t[0], d[0]);
  t[1] = _mm512_mask_add_pd(t[1], m1, t[1], d[1]);
  t[2] = _mm512_mask_add_pd(t[2], m2, t[2], d[2]);
  return m & _mm512_cmp_pd_mask(entry, limit, _CMP_LE_OQ);
}

// ProvenClear's near() in the lanes of `m`: those whose point (px, py, pz), in voxels from the
// box's lowest corner, lies in a voxel whose bit is set in `words` (near_), or past the box's
// n_bits voxels (sx and sxy: the box's row and plane sizes).
[[gnu::always_inline]] __attribute__((target("avx512f"))) inline __mmask8 NearBlockedWide(
    const long long* words, __m512i sx, __m512i sxy, __m512i n_bits, __m512d px, __m512d py,
    __m512d pz, __mmask8 m) {
  const __m512i ix = _mm512_maskz_cvtepi32_epi64(0xFF, _mm512_maskz_cvttpd_epi32(0xFF, px));
  const __m512i iy = _mm512_maskz_cvtepi32_epi64(0xFF, _mm512_maskz_cvttpd_epi32(0xFF, py));
  const __m512i iz = _mm512_maskz_cvtepi32_epi64(0xFF, _mm512_maskz_cvttpd_epi32(0xFF, pz));
  const __m512i at = _mm512_add_epi64(_mm512_add_epi64(ix, _mm512_maskz_mul_epi32(0xFF, sx, iy)),
                                      _mm512_maskz_mul_epi32(0xFF, sxy, iz));
  const __mmask8 in = m & _mm512_cmplt_epu64_mask(at, n_bits);
  return static_cast<__mmask8>((m & ~in) | BitsSetWide(words, at, in));
}
}  // namespace

// ProvedMiss and ProvenClear lane by lane: the same IEEE operations on the same values (this
// source builds without fused multiply-adds), std::min as its comparison, the truncations to
// int32 (every value truncated here is far inside its range: see ProvenClear), and the bit tests
// gathered. Lanes whose direction is not unit to 1e-12, or whose input is not finite, go one by
// one.
__attribute__((target("avx512f"))) void BlockedGrid::ProvenMissesWide(const Origin& origin,
                                                                      const Eigen::Vector3d* dirs_W,
                                                                      const double* lengths_m,
                                                                      std::size_t n, double cut_m,
                                                                      std::uint64_t* proven) const {
  if (!origin.finite || !origin.in_tree) return;  // ProvenMiss: false for each
  const __m512d res = _mm512_set1_pd(tree_->getResolution());
  const __m512d cut = _mm512_set1_pd(cut_m + cut_slack_m_);
  const __m512d slack = _mm512_set1_pd(cut_slack_m_);
  const __m512d clear_m = _mm512_set1_pd(origin.clear_m);
  const __m512d inv_res = _mm512_set1_pd(inv_res_);
  const __m512i max_reach = _mm512_set1_epi64(static_cast<long long>(origin.max_reach));
  constexpr double kStep = 2.7;  // as ProvenClear's
  const std::uint64_t sx = static_cast<std::uint64_t>(size_[0]);
  const std::uint64_t sxy = sx * static_cast<std::uint64_t>(size_[1]);
  const std::uint64_t n_bits = sxy * static_cast<std::uint64_t>(size_[2]);
  const __m512i vsx = _mm512_set1_epi64(static_cast<long long>(sx));
  const __m512i vsxy = _mm512_set1_epi64(static_cast<long long>(sxy));
  const __m512i vn = _mm512_set1_epi64(static_cast<long long>(n_bits));
  const long long* near_words = reinterpret_cast<const long long*>(near_.data());
  const __m512d f0 = _mm512_set1_pd(origin.at_vox[0]), f1 = _mm512_set1_pd(origin.at_vox[1]),
                f2 = _mm512_set1_pd(origin.at_vox[2]);
  for (std::size_t g = 0; g < n; g += 8) {
    const std::size_t count = std::min<std::size_t>(8, n - g);
    const auto lanes = static_cast<__mmask8>((1u << count) - 1u);
    __m512d xyz[3];
    LoadEightWide(dirs_W + g, count, xyz);
    const __m512d x = xyz[0], y = xyz[1], z = xyz[2];
    const __m512d length = _mm512_maskz_loadu_pd(lanes, lengths_m + g);
    const __mmask8 finite = FiniteWide(x) & FiniteWide(y) & FiniteWide(z) & FiniteWide(length) &
                            _mm512_cmp_pd_mask(length, _mm512_setzero_pd(), _CMP_GE_OQ);
    const __m512d norm2 = SquaredNormWide(x, y, z);
    const __mmask8 unit =
        lanes & finite &
        _mm512_cmp_pd_mask(_mm512_abs_pd(_mm512_sub_pd(norm2, _mm512_set1_pd(1.0))),
                           _mm512_set1_pd(1e-12), _CMP_LT_OQ);
    // ProvedMiss: t_limit = std::min(length + res, cut + slack), then the clearance's proof.
    const __m512d t_limit = MinWide(_mm512_add_pd(length, res), cut);
    const __mmask8 clear =
        unit & _mm512_cmp_pd_mask(_mm512_add_pd(t_limit, slack), clear_m, _CMP_LT_OQ);
    __mmask8 ok = 0;
    const __mmask8 rest = unit & static_cast<__mmask8>(~clear);
    if (rest != 0 && !origin.near_blocked) {  // else ProvenClear is false
      const __m512d t_vox = _mm512_mul_pd(t_limit, inv_res);
      // ProvenClear.
      ok = rest & _mm512_cmple_epi64_mask(ReachWide(t_vox), max_reach) &
           _mm512_cmp_pd_mask(t_vox, _mm512_setzero_pd(), _CMP_GE_OQ) &
           _mm512_cmp_pd_mask(t_vox, _mm512_set1_pd(1e4), _CMP_LE_OQ);
      const __m256i k_far =
          _mm512_maskz_cvttpd_epi32(0xFF, _mm512_mul_pd(t_vox, _mm512_set1_pd(1.0 / kStep)));
      const __m512d t_far =
          _mm512_mul_pd(_mm512_maskz_cvtepi32_pd(0xFF, k_far), _mm512_set1_pd(kStep));
      __m512d px = _mm512_add_pd(f0, _mm512_mul_pd(t_far, x));
      __m512d py = _mm512_add_pd(f1, _mm512_mul_pd(t_far, y));
      __m512d pz = _mm512_add_pd(f2, _mm512_mul_pd(t_far, z));
      const __m512d step_x = _mm512_mul_pd(_mm512_set1_pd(kStep), x);
      const __m512d step_y = _mm512_mul_pd(_mm512_set1_pd(kStep), y);
      const __m512d step_z = _mm512_mul_pd(_mm512_set1_pd(kStep), z);
      const __m512i k_far64 = _mm512_maskz_cvtepi32_epi64(0xFF, k_far);
      // Every sample's test is independent of the others' (no early exit: the gathers overlap).
      // The far end first, then from each lane's own k_far down to 1 (a lane joins when k
      // reaches its k_far).
      __mmask8 fail =
          NearBlockedWide(near_words, vsx, vsxy, vn, _mm512_add_pd(f0, _mm512_mul_pd(t_vox, x)),
                          _mm512_add_pd(f1, _mm512_mul_pd(t_vox, y)),
                          _mm512_add_pd(f2, _mm512_mul_pd(t_vox, z)), ok);
      alignas(32) int ks[8];
      _mm256_store_si256(reinterpret_cast<__m256i*>(ks), k_far);
      int k_max = 0;
      for (unsigned left = ok; left != 0; left &= left - 1) {
        k_max = std::max(k_max, ks[std::countr_zero(left)]);
      }
      for (int k = k_max; k >= 1; --k) {
        const __mmask8 live = ok & _mm512_cmpge_epi64_mask(k_far64, _mm512_set1_epi64(k));
        fail |= NearBlockedWide(near_words, vsx, vsxy, vn, px, py, pz, live);
        px = _mm512_mask_sub_pd(px, live, px, step_x);
        py = _mm512_mask_sub_pd(py, live, py, step_y);
        pz = _mm512_mask_sub_pd(pz, live, pz, step_z);
      }
      ok &= static_cast<__mmask8>(~fail);
    }
    std::uint64_t bits = static_cast<unsigned>(clear | ok);
    for (unsigned left = lanes & ~unit; left != 0; left &= left - 1) {
      const int i = std::countr_zero(left);
      if (ProvenMiss(origin, dirs_W[g + i], lengths_m[g + i], cut_m)) bits |= 1u << i;
    }
    // g is a multiple of 8: the group's bits lie in one word.
    proven[g / 64] |= bits << (g % 64);
  }
}
#else
void BlockedGrid::ProvenMissesWide(const Origin& origin, const Eigen::Vector3d* dirs_W,
                                   const double* lengths_m, std::size_t n, double cut_m,
                                   std::uint64_t* proven) const {
  ProvenMisses(origin, dirs_W, lengths_m, n, cut_m, proven, false);
}
#endif

// OccupancyMap::CastRay (planner/src/occupancy_map.cc) up to its loop, statement for statement
// (the origin's key looked up beforehand).
bool BlockedGrid::SetUp(const Origin& origin, const Eigen::Vector3d& dir_W, double max_length_m,
                        double cut_m, Walk* w, double* result) const {
  const Eigen::Vector3d& origin_W = origin.p_W;
  const double dir_norm2 = dir_W.squaredNorm();  // norm() is its square root: the same test
  if (!ValidRay(origin, dir_W, dir_norm2, max_length_m)) {
    *result = -1.0;
    return false;
  }
  const octomap::OcTree& tree = *tree_;
  if (!origin.in_tree) {
    *result = unknown_is_obstacle_ ? 0.0 : -1.0;
    return false;
  }
  const double res = tree.getResolution();
  if (ProvedMiss(origin, dir_W, dir_norm2, max_length_m, cut_m, &w->t_limit, &w->unchecked)) {
    *result = -1.0;
    return false;
  }
  const Eigen::Vector3d dir = dir_W / std::sqrt(dir_norm2);  // dir_W.norm(), as Eigen takes it
  w->key = origin.key;
  for (int i = 0; i < 3; ++i) {
    const double centre = tree.keyToCoord(w->key[i]);
    if (dir[i] > 0.0) {
      w->step[i] = 1;
      w->t_max[i] = (centre + 0.5 * res - origin_W[i]) / dir[i];
      w->t_delta[i] = res / dir[i];
    } else if (dir[i] < 0.0) {
      w->step[i] = -1;
      w->t_max[i] = (centre - 0.5 * res - origin_W[i]) / dir[i];
      w->t_delta[i] = -res / dir[i];
    } else {
      w->step[i] = 0;
      w->t_max[i] = std::numeric_limits<double>::infinity();
      w->t_delta[i] = std::numeric_limits<double>::infinity();
    }
  }
  w->origin_W = &origin_W;
  w->max_length_m = max_length_m;
  return true;
}

double BlockedGrid::WalkChecked(Walk& w) const {
  const octomap::OcTree& tree = *tree_;
  const unsigned key_max = (1u << tree.getTreeDepth()) - 1u;
  octomap::OcTreeKey& key = w.key;
  double* t_max = w.t_max;
  double t_entry = 0.0;
  while (t_entry <= w.t_limit) {
    if (blocked(key)) {
      const Eigen::Vector3d centre(tree.keyToCoord(key[0]), tree.keyToCoord(key[1]),
                                   tree.keyToCoord(key[2]));
      const double centre_dist = (centre - *w.origin_W).norm();
      if (centre_dist <= w.max_length_m) return centre_dist;
    }
    int dim = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    if ((w.step[dim] < 0 && key[dim] == 0) || (w.step[dim] > 0 && key[dim] == key_max)) break;
    key[dim] = static_cast<octomap::key_type>(key[dim] + w.step[dim]);
    t_entry = t_max[dim];
    t_max[dim] += w.t_delta[dim];
  }
  return -1.0;
}

double BlockedGrid::HitAt(const Eigen::Vector3d& origin_W, double max_length_m,
                          std::uint64_t at) const {
  const std::uint64_t sx = static_cast<std::uint64_t>(size_[0]);
  const std::uint64_t plane = sx * static_cast<std::uint64_t>(size_[1]);
  const std::uint64_t rem = at % plane;
  const octomap::OcTree& tree = *tree_;
  const Eigen::Vector3d centre(
      tree.keyToCoord(static_cast<octomap::key_type>(lo_[0] + rem % sx)),
      tree.keyToCoord(static_cast<octomap::key_type>(lo_[1] + rem / sx)),
      tree.keyToCoord(static_cast<octomap::key_type>(lo_[2] + at / plane)));
  const double centre_dist = (centre - origin_W).norm();
  return centre_dist <= max_length_m ? centre_dist : -1.0;
}

double BlockedGrid::CastRayBelow(const Origin& origin, const Eigen::Vector3d& dir_W,
                                 double max_length_m, double cut_m) const {
  Walk w;
  double result = -1.0;
  if (!SetUp(origin, dir_W, max_length_m, cut_m, &w, &result)) return result;
  return WalkOne(w);
}

double BlockedGrid::WalkOne(Walk& w) const {
  if (!w.unchecked) return WalkChecked(w);
  double result = -1.0;
  Lane lane(w.t_max, w.t_delta, BitSteps(w).data(), BitIndex(w.key), w.t_limit);
  do {
    if (bit(lane.at()) && (result = HitAt(*w.origin_W, w.max_length_m, lane.at())) >= 0.0)
      return result;
  } while (lane.advance());
  return -1.0;
}

void BlockedGrid::CastRaysBelow(const Origin& origin, const Eigen::Vector3d* dirs_W,
                                const double* lengths_m, const std::uint32_t* rays, std::size_t n,
                                double cut_m, double* results) const {
  if (internal::Avx512fSupported()) {
    CastRaysWide(origin, dirs_W, lengths_m, rays, n, cut_m, results);
    return;
  }
  std::size_t i = 0;
  for (; i + 1 < n; i += 2) {
    CastRayPairBelow(origin, dirs_W[rays[i]], lengths_m[rays[i]], dirs_W[rays[i + 1]],
                     lengths_m[rays[i + 1]], cut_m, &results[i], &results[i + 1]);
  }
  if (i < n) results[i] = CastRayBelow(origin, dirs_W[rays[i]], lengths_m[rays[i]], cut_m);
}

#if defined(__x86_64__)
// Lane::advance and WalkOne's loop in eight lanes: the same axis choice, t_max sums (a masked add
// instead of +0.0: t_max is > 0 or +inf), bit index steps and entry test lane by lane, the bit
// tests gathered, and the rare blocked voxel's distance (HitAt) one by one. A lane whose walk ends
// takes the next.
__attribute__((target("avx512f"))) void BlockedGrid::CastRaysWide(
    const Origin& origin, const Eigen::Vector3d* dirs_W, const double* lengths_m,
    const std::uint32_t* rays, std::size_t n, double cut_m, double* results) const {
  // Rays from an origin off the tree, near the box's edges or in a blocked voxel: one by one.
  if (!origin.finite || !origin.in_tree || origin.max_reach < 0 || bit(BitIndex(origin.key))) {
    for (std::size_t i = 0; i < n; ++i) {
      results[i] = CastRayBelow(origin, dirs_W[rays[i]], lengths_m[rays[i]], cut_m);
    }
    return;
  }
  const octomap::OcTree& tree = *tree_;
  const double res = tree.getResolution();
  // SetUp's constants: per axis, the origin voxel's borders less the origin, and the bit steps.
  __m512d border_hi[3], border_lo[3];
  __m512i stride[3], neg_stride[3];
  const std::int64_t strides[3] = {1, size_[0], static_cast<std::int64_t>(size_[0]) * size_[1]};
  for (int i = 0; i < 3; ++i) {
    const double centre = tree.keyToCoord(origin.key[i]);
    border_hi[i] = _mm512_set1_pd(centre + 0.5 * res - origin.p_W[i]);
    border_lo[i] = _mm512_set1_pd(centre - 0.5 * res - origin.p_W[i]);
    stride[i] = _mm512_set1_epi64(strides[i]);
    neg_stride[i] = _mm512_set1_epi64(-strides[i]);
  }
  const __m512d inf = _mm512_set1_pd(std::numeric_limits<double>::infinity());
  const __m512d zero = _mm512_setzero_pd();
  const __m512d vres = _mm512_set1_pd(res), neg_res = _mm512_set1_pd(-res);
  const __m512d cut = _mm512_set1_pd(cut_m + cut_slack_m_), slack = _mm512_set1_pd(cut_slack_m_);
  const __m512d clear_m = _mm512_set1_pd(origin.clear_m), inv_res = _mm512_set1_pd(inv_res_);
  const __m512i max_reach = _mm512_set1_epi64(static_cast<long long>(origin.max_reach));
  const double* d = dirs_W[0].data();  // Vector3d: 3 doubles each, no padding
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double));
  const std::uint64_t at_origin = BitIndex(origin.key);
  const long long* words = reinterpret_cast<const long long*>(bits_.data());

  constexpr std::size_t kChunk = 64;
  // The chunk's walks as arrays: t_max, t_delta and bit step per axis, t_limit, length.
  alignas(64) double wt[3][kChunk], wd[3][kChunk], wl[kChunk], wlen[kChunk];
  alignas(64) std::int64_t ws[3][kChunk];
  std::uint32_t queue[kChunk];  // the walks to run in lanes
  for (std::size_t c0 = 0; c0 < n; c0 += kChunk) {
    const std::size_t m = std::min(kChunk, n - c0);
    std::size_t queued = 0;
    // SetUp, eight rays at a time: lane by lane its operations (ProvenClear aside).
    for (std::size_t g = 0; g < m; g += 8) {
      const std::size_t count = std::min<std::size_t>(8, m - g);
      const auto lanes = static_cast<__mmask8>((1u << count) - 1u);
      alignas(64) std::int64_t idx[8] = {};
      alignas(64) double len[8] = {};
      for (std::size_t i = 0; i < count; ++i) {
        idx[i] = 3 * static_cast<std::int64_t>(rays[c0 + g + i]);
        len[i] = lengths_m[rays[c0 + g + i]];
      }
      const __m512i k3 = _mm512_load_si512(idx);
      const __m512d x = _mm512_mask_i64gather_pd(zero, lanes, k3, d, 8);
      const __m512d y = _mm512_mask_i64gather_pd(zero, lanes, k3, d + 1, 8);
      const __m512d z = _mm512_mask_i64gather_pd(zero, lanes, k3, d + 2, 8);
      const __m512d length = _mm512_load_pd(len);
      // ValidRay (the origin's part holds): a finite direction of non-zero norm, a finite
      // length >= 0.
      const __m512d norm2 = SquaredNormWide(x, y, z);
      const __mmask8 valid = lanes & FiniteWide(x) & FiniteWide(y) & FiniteWide(z) &
                             FiniteWide(length) & _mm512_cmp_pd_mask(length, zero, _CMP_GE_OQ) &
                             _mm512_cmp_pd_mask(norm2, zero, _CMP_GT_OQ);
      // ProvedMiss without ProvenClear: t_limit, the clearance's proof, and the reach.
      const __m512d t_limit = MinWide(_mm512_add_pd(length, vres), cut);
      const __mmask8 clear =
          valid & _mm512_cmp_pd_mask(_mm512_add_pd(t_limit, slack), clear_m, _CMP_LT_OQ);
      const __mmask8 walk =
          valid & static_cast<__mmask8>(~clear) &
          _mm512_cmple_epi64_mask(ReachWide(_mm512_mul_pd(t_limit, inv_res)), max_reach);
      // The rest of SetUp for the walks: the unit direction, each axis's step, t_max, t_delta.
      const __m512d norm = _mm512_maskz_sqrt_pd(0xFF, norm2);
      const __m512d dir[3] = {_mm512_maskz_div_pd(0xFF, x, norm),
                              _mm512_maskz_div_pd(0xFF, y, norm),
                              _mm512_maskz_div_pd(0xFF, z, norm)};
      for (int i = 0; i < 3; ++i) {
        const __mmask8 pos = _mm512_cmp_pd_mask(dir[i], zero, _CMP_GT_OQ);
        const __mmask8 neg = _mm512_cmp_pd_mask(dir[i], zero, _CMP_LT_OQ);
        const __m512d border = _mm512_mask_mov_pd(border_lo[i], pos, border_hi[i]);
        const __m512d num = _mm512_mask_mov_pd(neg_res, pos, vres);
        const __mmask8 moves = pos | neg;
        const __m512d t_max =
            _mm512_mask_mov_pd(inf, moves, _mm512_maskz_div_pd(0xFF, border, dir[i]));
        const __m512d t_delta =
            _mm512_mask_mov_pd(inf, moves, _mm512_maskz_div_pd(0xFF, num, dir[i]));
        const __m512i step =
            _mm512_maskz_mov_epi64(moves, _mm512_mask_mov_epi64(neg_stride[i], pos, stride[i]));
        _mm512_storeu_pd(&wt[i][g], t_max);
        _mm512_storeu_pd(&wd[i][g], t_delta);
        _mm512_storeu_si512(&ws[i][g], step);
      }
      _mm512_storeu_pd(&wl[g], t_limit);
      _mm512_storeu_pd(&wlen[g], length);
      for (std::size_t i = 0; i < count; ++i) {
        const bool walks = (walk >> i) & 1u;
        const bool one_by_one = !walks && ((valid & ~clear) >> i & 1u);  // a checked walk
        results[c0 + g + i] = -1.0;  // invalid input or the clearance's proof: SetUp's -1
        if (walks) {
          queue[queued++] = static_cast<std::uint32_t>(g + i);
        } else if (one_by_one) {
          const std::uint32_t r = rays[c0 + g + i];
          results[c0 + g + i] = CastRayBelow(origin, dirs_W[r], lengths_m[r], cut_m);
        }
      }
    }
    // The walks (WalkOne's first test, the origin's voxel, was made above: it is not blocked).
    __m512d t[3] = {zero, zero, zero}, dt[3] = {zero, zero, zero}, limit = zero;
    __m512i step[3] = {_mm512_setzero_si512(), _mm512_setzero_si512(), _mm512_setzero_si512()};
    __m512i at = _mm512_setzero_si512();
    std::uint32_t lane_walk[8] = {};
    unsigned live = 0;
    std::size_t next = 0;
    while (true) {
      for (unsigned empty = ~live & 0xFFu; empty != 0 && next < queued; empty &= empty - 1) {
        const int lane = std::countr_zero(empty);
        const auto k = static_cast<__mmask8>(1u << lane);
        const std::uint32_t w = queue[next++];
        lane_walk[lane] = w;
        for (int i = 0; i < 3; ++i) {
          t[i] = _mm512_mask_mov_pd(t[i], k, _mm512_set1_pd(wt[i][w]));
          dt[i] = _mm512_mask_mov_pd(dt[i], k, _mm512_set1_pd(wd[i][w]));
          step[i] = _mm512_mask_set1_epi64(step[i], k, static_cast<long long>(ws[i][w]));
        }
        limit = _mm512_mask_mov_pd(limit, k, _mm512_set1_pd(wl[w]));
        at = _mm512_mask_set1_epi64(at, k, static_cast<long long>(at_origin));
        live |= k;
      }
      if (live == 0) break;
      // The walks that go on test their new voxel.
      const __mmask8 more = AdvanceWide(t, dt, step, limit, &at, static_cast<__mmask8>(live));
      unsigned blocked = BitsSetWide(words, at, more);
      live = more;
      if (blocked != 0) {
        alignas(64) std::uint64_t ats[8];
        _mm512_store_si512(ats, at);
        for (; blocked != 0; blocked &= blocked - 1) {
          const int lane = std::countr_zero(blocked);
          const std::uint32_t w = lane_walk[lane];
          const double r = HitAt(origin.p_W, wlen[w], ats[lane]);
          if (r >= 0.0) {
            results[c0 + w] = r;
            live &= ~(1u << lane);
          }
        }
      }
    }
  }
}
#else
void BlockedGrid::CastRaysWide(const Origin& origin, const Eigen::Vector3d* dirs_W,
                               const double* lengths_m, const std::uint32_t* rays, std::size_t n,
                               double cut_m, double* results) const {
  (void)origin, (void)dirs_W, (void)lengths_m, (void)rays, (void)n, (void)cut_m, (void)results;
}
#endif

std::size_t BlockedGrid::FirstLineHit(const Eigen::Vector3d* origins_W, const double* clear_m,
                                      const double* lengths_m, std::size_t n,
                                      const Eigen::Vector3d& dir_W) const {
  if (internal::Avx512fSupported())
    return FirstLineHitWide(origins_W, clear_m, lengths_m, n, dir_W);
  for (std::size_t i = 0; i < n; ++i) {
    if (CastRayBelow(origin(origins_W[i], clear_m[i]), dir_W, lengths_m[i],
                     std::numeric_limits<double>::infinity()) >= 0.0) {
      return i;
    }
  }
  return n;
}

#if defined(__x86_64__)
// origin(), SetUp (cut at infinity, ProvenClear aside) and WalkOne in eight lanes, one line a lane:
// CoordToKeyChecked's scaling, floor and range, the key's centre and the box's reach, the start
// voxel's test, t_max per lane (the direction, its steps and t_delta are the lines' own, shared),
// then the walks as CastRaysWide's. Lanes with input off the common case (not finite, off the
// tree, a walk that leaves the box, a blocked start voxel) go one by one.
__attribute__((target("avx512f"))) std::size_t BlockedGrid::FirstLineHitWide(
    const Eigen::Vector3d* origins_W, const double* clear_m, const double* lengths_m, std::size_t n,
    const Eigen::Vector3d& dir_W) const {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  const double dir_norm2 = dir_W.squaredNorm();
  // SetUp's checks of the direction: every line returns -1.
  if (!dir_W.allFinite() || !(dir_norm2 > 0.0)) return n;
  const octomap::OcTree& tree = *tree_;
  const double res = tree.getResolution();
  const double factor = 1.0 / res;  // TreeKeyChecked's
  const Eigen::Vector3d dir = dir_W / std::sqrt(dir_norm2);
  // The lines' shared steps and t_delta, as SetUp sets them.
  const std::int64_t strides[3] = {1, size_[0], static_cast<std::int64_t>(size_[0]) * size_[1]};
  __m512i step[3];
  __m512d t_delta[3];
  __mmask8 pos[3], moves[3];
  for (int i = 0; i < 3; ++i) {
    const bool up = dir[i] > 0.0, down = dir[i] < 0.0;
    step[i] = _mm512_set1_epi64(up ? strides[i] : down ? -strides[i] : 0);
    t_delta[i] = _mm512_set1_pd(up ? res / dir[i] : down ? -res / dir[i] : kInfinity);
    pos[i] = up ? 0xFF : 0;
    moves[i] = up || down ? 0xFF : 0;
  }
  const __m512d zero = _mm512_setzero_pd(), inf = _mm512_set1_pd(kInfinity);
  const __m512d vfactor = _mm512_set1_pd(factor), vres = _mm512_set1_pd(res);
  const __m512d half_res = _mm512_set1_pd(0.5 * res), slack = _mm512_set1_pd(cut_slack_m_);
  const __m512d inv_res = _mm512_set1_pd(inv_res_);
  const __m512i one = _mm512_set1_epi64(1);
  const __m512i max_val = _mm512_set1_epi64(map_internal::kTreeMaxVal);
  const __m512i key_max = _mm512_set1_epi64((std::int64_t{1} << tree.getTreeDepth()) - 1);
  const __m512i sx = _mm512_set1_epi64(size_[0]), sy = _mm512_set1_epi64(size_[1]);
  const long long* words = reinterpret_cast<const long long*>(bits_.data());
  for (std::size_t g = 0; g < n; g += 8) {
    const std::size_t count = std::min<std::size_t>(8, n - g);
    const auto lanes = static_cast<__mmask8>((1u << count) - 1u);
    __m512d p[3];
    LoadEightWide(origins_W + g, count, p);
    const __m512d length = _mm512_maskz_loadu_pd(lanes, lengths_m + g);
    const __m512d clear_in = _mm512_maskz_loadu_pd(lanes, clear_m + g);
    // origin(): finite, and the key (CoordToKeyChecked: |f c| < 1e9, floor, + max_val, in range).
    __mmask8 common = lanes & FiniteWide(length) & _mm512_cmp_pd_mask(length, zero, _CMP_GE_OQ);
    __m512i key[3];
    for (int i = 0; i < 3; ++i) {
      const __m512d scaled = _mm512_mul_pd(vfactor, p[i]);
      common &= _mm512_cmp_pd_mask(_mm512_abs_pd(scaled), _mm512_set1_pd(1e9), _CMP_LT_OQ);
      const __m256i t = _mm512_maskz_cvttpd_epi32(0xFF, scaled);
      const __mmask8 rounded_up =
          _mm512_cmp_pd_mask(_mm512_maskz_cvtepi32_pd(0xFF, t), scaled, _CMP_GT_OQ);
      const __m512i floor =
          _mm512_mask_sub_epi64(_mm512_maskz_cvtepi32_epi64(0xFF, t), rounded_up,
                                _mm512_maskz_cvtepi32_epi64(0xFF, t), _mm512_set1_epi64(1));
      key[i] = _mm512_add_epi64(floor, max_val);
      common &= _mm512_cmpge_epi64_mask(key[i], _mm512_setzero_si512()) &
                _mm512_cmplt_epi64_mask(key[i], _mm512_add_epi64(max_val, max_val));
    }
    // The reach: min over the axes of the key's room in the box and in the tree.
    __m512i reach_max = _mm512_set1_epi64(std::numeric_limits<long long>::max());
    __m512i at = _mm512_setzero_si512();
    for (int i = 2; i >= 0; --i) {
      const __m512i l = _mm512_sub_epi64(key[i], _mm512_set1_epi64(lo_[i]));
      const __m512i room = _mm512_maskz_min_epi64(
          0xFF,
          _mm512_maskz_min_epi64(0xFF, l, _mm512_sub_epi64(_mm512_set1_epi64(size_[i] - 1), l)),
          _mm512_maskz_min_epi64(0xFF, key[i],
                                 _mm512_sub_epi64(_mm512_sub_epi64(key_max, one), key[i])));
      reach_max = _mm512_maskz_min_epi64(0xFF, reach_max, room);
      // BitIndex: x + sx (y + sy z), built from z down.
      at = i == 2 ? l : _mm512_add_epi64(l, _mm512_maskz_mul_epi32(0xFF, i == 1 ? sy : sx, at));
    }
    // SetUp with the cut at infinity: t_limit = length + res; the clearance's proof; the reach.
    const __m512d t_limit = _mm512_add_pd(length, vres);
    const __m512d clear = _mm512_maskz_mov_pd(FiniteWide(clear_in), clear_in);  // origin()'s
    const __mmask8 missed =
        common & _mm512_cmp_pd_mask(_mm512_add_pd(t_limit, slack), clear, _CMP_LT_OQ);
    __mmask8 walking =
        common & static_cast<__mmask8>(~missed) &
        _mm512_cmple_epi64_mask(ReachWide(_mm512_mul_pd(t_limit, inv_res)), reach_max);
    // The start voxel's test: a blocked one goes one by one (HitAt decides).
    walking &= static_cast<__mmask8>(~BitsSetWide(words, at, walking));
    const unsigned one_by_one = lanes & ~(walking | missed);
    // t_max per lane: (centre + 0.5 res - p) / dir or (centre - 0.5 res - p) / dir.
    __m512d t[3];
    for (int i = 0; i < 3; ++i) {
      const __m512d centre = _mm512_mul_pd(
          _mm512_add_pd(
              _mm512_maskz_cvtepi32_pd(
                  0xFF, _mm512_maskz_cvtepi64_epi32(0xFF, _mm512_sub_epi64(key[i], max_val))),
              _mm512_set1_pd(0.5)),
          vres);
      const __m512d border =
          pos[i] ? _mm512_add_pd(centre, half_res) : _mm512_sub_pd(centre, half_res);
      t[i] = moves[i]
                 ? _mm512_maskz_div_pd(0xFF, _mm512_sub_pd(border, p[i]), _mm512_set1_pd(dir[i]))
                 : inf;
    }
    // The walks, all eight lanes together, until every one has ended or met a blocked voxel.
    unsigned hit = 0;
    unsigned live = walking;
    while (live != 0) {
      const __mmask8 more =
          AdvanceWide(t, t_delta, step, t_limit, &at, static_cast<__mmask8>(live));
      unsigned blocked = BitsSetWide(words, at, more);
      live = more;
      if (blocked != 0) {
        alignas(64) std::uint64_t ats[8];
        alignas(64) double px[8], py[8], pz[8], len[8];
        _mm512_store_si512(ats, at);
        _mm512_store_pd(px, p[0]);
        _mm512_store_pd(py, p[1]);
        _mm512_store_pd(pz, p[2]);
        _mm512_store_pd(len, length);
        for (; blocked != 0; blocked &= blocked - 1) {
          const int lane = std::countr_zero(blocked);
          if (HitAt(Eigen::Vector3d(px[lane], py[lane], pz[lane]), len[lane], ats[lane]) >= 0.0) {
            hit |= 1u << lane;
            live &= ~(1u << lane);
          }
        }
      }
    }
    for (unsigned left = one_by_one; left != 0; left &= left - 1) {
      const int lane = std::countr_zero(left);
      if (hit != 0 && std::countr_zero(hit) < lane) break;  // a line before it hits
      const std::size_t i = g + static_cast<std::size_t>(lane);
      if (CastRayBelow(origin(origins_W[i], clear_m[i]), dir_W, lengths_m[i], kInfinity) >= 0.0) {
        hit |= 1u << lane;
      }
    }
    if (hit != 0) return g + static_cast<std::size_t>(std::countr_zero(hit));
  }
  return n;
}
#else
std::size_t BlockedGrid::FirstLineHitWide(const Eigen::Vector3d* origins_W, const double* clear_m,
                                          const double* lengths_m, std::size_t n,
                                          const Eigen::Vector3d& dir_W) const {
  (void)origins_W, (void)clear_m, (void)lengths_m, (void)dir_W;
  return n;
}
#endif

void BlockedGrid::CastRayPairBelow(const Origin& origin, const Eigen::Vector3d& dir_a,
                                   double length_a, const Eigen::Vector3d& dir_b, double length_b,
                                   double cut_m, double* result_a, double* result_b) const {
  Walk wa, wb;
  *result_a = *result_b = -1.0;
  const bool walk_a = SetUp(origin, dir_a, length_a, cut_m, &wa, result_a);
  const bool walk_b = SetUp(origin, dir_b, length_b, cut_m, &wb, result_b);
  if (!walk_a || !wa.unchecked || !walk_b || !wb.unchecked) {
    if (walk_a) *result_a = WalkOne(wa);
    if (walk_b) *result_b = WalkOne(wb);
    return;
  }
  Lane a(wa.t_max, wa.t_delta, BitSteps(wa).data(), BitIndex(wa.key), wa.t_limit);
  Lane b(wb.t_max, wb.t_delta, BitSteps(wb).data(), BitIndex(wb.key), wb.t_limit);
  double ra = bit(a.at()) ? HitAt(*wa.origin_W, wa.max_length_m, a.at()) : -1.0;
  double rb = bit(b.at()) ? HitAt(*wb.origin_W, wb.max_length_m, b.at()) : -1.0;
  bool live_a = ra < 0.0, live_b = rb < 0.0;
  // Both walks interleaved while both go on, then whichever is left alone.
  while (live_a && live_b) {
    const bool more_a = a.advance();
    const bool more_b = b.advance();
    live_a = more_a && !(bit(a.at()) && (ra = HitAt(*wa.origin_W, wa.max_length_m, a.at())) >= 0.0);
    live_b = more_b && !(bit(b.at()) && (rb = HitAt(*wb.origin_W, wb.max_length_m, b.at())) >= 0.0);
  }
  while (live_a && a.advance()) {
    if (bit(a.at()) && (ra = HitAt(*wa.origin_W, wa.max_length_m, a.at())) >= 0.0) break;
  }
  while (live_b && b.advance()) {
    if (bit(b.at()) && (rb = HitAt(*wb.origin_W, wb.max_length_m, b.at())) >= 0.0) break;
  }
  *result_a = ra;
  *result_b = rb;
}

}  // namespace dwa3d
