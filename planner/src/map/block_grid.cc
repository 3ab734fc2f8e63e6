// The arithmetic below copies OctoMap 1.9's (OcTreeBaseImpl.hxx, OccupancyOcTreeBase.hxx,
// math/Vector3.h) type for type, float where it uses float and double where it uses double, so
// that every key and every log-odds comes out the same. This file is built with
// -ffp-contract=off: a fused multiply-add would round differently from OctoMap's build.
#include "map/block_grid.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "cpu.h"
#include "map/tree_key.h"

namespace dwa3d::map_internal {
namespace {

constexpr std::uint64_t kEmpty = ~std::uint64_t{0};

std::size_t Hash(std::uint64_t packed) {
  return static_cast<std::size_t>((packed * 0x9E3779B97F4A7C15ull) >> 20);
}

using map_internal::CoordToKeyChecked;  // the double overload (tree_key.h)
// OcTreeBaseImpl::coordToKeyChecked(const point3d&, OcTreeKey&).
inline bool CoordToKeyChecked(double resolution_factor, const Point3f& p, octomap::OcTreeKey* key) {
  for (unsigned i = 0; i < 3; ++i) {
    if (!CoordToKeyChecked(resolution_factor, p.x[i], &(*key)[i])) return false;
  }
  return true;
}
// OcTreeBaseImpl::coordToKey(double): unchecked, the int wraps into key_type.
inline octomap::key_type CoordToKey(double resolution_factor, double coordinate) {
  return static_cast<octomap::key_type>(FloorToInt(resolution_factor * coordinate) + kTreeMaxVal);
}
// OcTreeBaseImpl::keyToCoord(key_type).
inline double KeyToCoord(double resolution, octomap::key_type key) {
  return (double(static_cast<int>(key) - kTreeMaxVal) + 0.5) * resolution;
}
// Vector3::norm(): the squared length summed in float, the root in double.
inline double Norm(const float d[3]) {
  const float sq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  return std::sqrt(static_cast<double>(sq));
}
// Norm of end - origin, in float as computeUpdate takes it.
inline double RayLength(const Point3f& end, const Point3f& origin) {
  const float d[3] = {end.x[0] - origin.x[0], end.x[1] - origin.x[1], end.x[2] - origin.x[2]};
  return Norm(d);
}
// Insert's ray to `end`, `norm` from the origin: its key and length, once; its end voxel occupied
// where in range and keyed.
inline void SetRay(double resolution_factor, const Point3f& end, double norm, bool in_range,
                   RayEnd* ray) {
  ray->end = end;
  ray->length = static_cast<float>(norm);
  ray->keyed = CoordToKeyChecked(resolution_factor, end, &ray->key);
  ray->hit = in_range && ray->keyed;
}
inline bool SameKey(const octomap::OcTreeKey& a, const octomap::OcTreeKey& b) {
  return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

// OcTreeBaseImpl::computeRayKeys(origin, end, ray), split into its initialization phase
// (RayStart) and its incremental phase (RayWalk), which visits the keys instead of storing them.
struct RayLane {
  double t_max[3];
  double t_delta[3];
  double length;
  int key[3];  // current key (key_type arithmetic, kept in [0, 65536))
  int step[3];
  int key_end[3];
  std::uint64_t block_packed;  // the block `block` holds (a lookup cache for the walk)
  VoxelBlock* block;
};

// The initialization phase. Returns false when computeRayKeys would add no key (end out of range,
// or in the origin's voxel); otherwise the ray's first key is key_origin (the caller visits it).
inline bool RayStart(const TreeConstants& c, const Point3f& origin,
                     const octomap::OcTreeKey& key_origin, const RayEnd& ray, RayLane* lane) {
  if (!ray.keyed) return false;
  const octomap::OcTreeKey& key_end = ray.key;
  if (SameKey(key_origin, key_end)) return false;

  const Point3f& end = ray.end;
  float direction[3] = {end.x[0] - origin.x[0], end.x[1] - origin.x[1], end.x[2] - origin.x[2]};
  const float length = ray.length;
  for (float& d : direction) d /= length;
  lane->length = length;  // float, compared as double (as `dist_from_origin > length`)
  for (unsigned i = 0; i < 3; ++i) {
    lane->key[i] = key_origin[i];
    lane->key_end[i] = key_end[i];
    if (direction[i] > 0.0) {
      lane->step[i] = 1;
    } else if (direction[i] < 0.0) {
      lane->step[i] = -1;
    } else {
      lane->step[i] = 0;
    }
    if (lane->step[i] != 0) {
      double voxel_border = KeyToCoord(c.resolution, key_origin[i]);
      voxel_border += static_cast<float>(lane->step[i] * c.resolution * 0.5);
      lane->t_max[i] = (voxel_border - origin.x[i]) / direction[i];
      lane->t_delta[i] = c.resolution / std::fabs(direction[i]);
    } else {
      lane->t_max[i] = std::numeric_limits<double>::max();
      lane->t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  return true;
}

// The incremental phase for one ray, its state in registers (no lane memory): visit(k0, k1, k2)
// for each key added after key_origin.
template <class Visit>
inline void RayWalk(const RayLane& start, Visit&& visit) {
  double t0 = start.t_max[0], t1 = start.t_max[1], t2 = start.t_max[2];
  const double d0 = start.t_delta[0], d1 = start.t_delta[1], d2 = start.t_delta[2];
  const double length = start.length;
  int k0 = start.key[0], k1 = start.key[1], k2 = start.key[2];
  const int s0 = start.step[0], s1 = start.step[1], s2 = start.step[2];
  const int e0 = start.key_end[0], e1 = start.key_end[1], e2 = start.key_end[2];
  while (true) {
    const bool x_lt_y = t0 < t1;
    const bool along_x = x_lt_y & (t0 < t2);
    const bool along_y = !x_lt_y & (t1 < t2);
    const bool along_z = !(along_x | along_y);
    t0 = along_x ? t0 + d0 : t0;
    t1 = along_y ? t1 + d1 : t1;
    t2 = along_z ? t2 + d2 : t2;
    k0 = (k0 + (along_x ? s0 : 0)) & 0xFFFF;
    k1 = (k1 + (along_y ? s1 : 0)) & 0xFFFF;
    k2 = (k2 + (along_z ? s2 : 0)) & 0xFFFF;
    if ((k0 == e0) & (k1 == e1) & (k2 == e2)) return;
    const double m01 = t1 < t0 ? t1 : t0;  // std::min(std::min(t0, t1), t2), by value
    const double dist_from_origin = t2 < m01 ? t2 : m01;
    if (dist_from_origin > length) return;
    visit(k0, k1, k2);
  }
}

#if defined(__SSE2__)
// Two DenseWalks, one per lane of each SSE2 register, stepped together. Lane by lane the same
// operations as DenseWalk::Advance, with the axis choice as masks instead of a branch (it is as
// unpredictable as the ray's direction): each t_max gets t_delta or +0.0 added (t_max is >= 0 or
// DBL_MAX, which +0.0 leaves unchanged but for the sign of a zero, which no comparison sees), and
// the minimum is min_pd's (equal to std::min's but for which of two equal values it returns).
class DenseWalkPair {
 public:
  void Set(int lane, const DenseWalk& w) {
    auto put = [lane](__m128d* v, double x) {
      *v = lane == 0 ? _mm_move_sd(*v, _mm_set_sd(x)) : _mm_unpacklo_pd(*v, _mm_set_sd(x));
    };
    put(&t0_, w.t_max[0]);
    put(&t1_, w.t_max[1]);
    put(&t2_, w.t_max[2]);
    put(&d0_, w.t_delta[0]);
    put(&d1_, w.t_delta[1]);
    put(&d2_, w.t_delta[2]);
    put(&length_, w.length);
    for (int i = 0; i < 3; ++i) step_[lane][i] = w.step[i];
    at_[lane] = w.at;
    at_end_[lane] = w.at_end;
  }
  DenseWalk Get(int lane) const {
    auto get = [lane](__m128d v) { return _mm_cvtsd_f64(lane == 0 ? v : _mm_unpackhi_pd(v, v)); };
    DenseWalk w;
    w.t_max[0] = get(t0_);
    w.t_max[1] = get(t1_);
    w.t_max[2] = get(t2_);
    w.t_delta[0] = get(d0_);
    w.t_delta[1] = get(d1_);
    w.t_delta[2] = get(d2_);
    w.length = get(length_);
    for (int i = 0; i < 3; ++i) w.step[i] = step_[lane][i];
    w.at = at_[lane];
    w.at_end = at_end_[lane];
    return w;
  }
  // One step of both walks: bit i set where walk i goes on (at(i) is a key it adds).
  int Advance() {
    const __m128d c01 = _mm_cmplt_pd(t0_, t1_);
    const __m128d m0 = _mm_and_pd(c01, _mm_cmplt_pd(t0_, t2_));
    const __m128d m1 = _mm_andnot_pd(c01, _mm_cmplt_pd(t1_, t2_));
    const __m128d m2 = _mm_andnot_pd(_mm_or_pd(m0, m1), _mm_castsi128_pd(_mm_set1_epi32(-1)));
    const int x = _mm_movemask_pd(m0), y = _mm_movemask_pd(m1);
    for (int i = 0; i < 2; ++i) {
      const std::uint64_t xi = static_cast<std::uint64_t>((x >> i) & 1);
      const std::uint64_t yi = static_cast<std::uint64_t>((y >> i) & 1);
      at_[i] += (step_[i][0] & (0 - xi)) | (step_[i][1] & (0 - yi)) | (step_[i][2] & (xi + yi - 1));
    }
    t0_ = _mm_add_pd(t0_, _mm_and_pd(m0, d0_));
    t1_ = _mm_add_pd(t1_, _mm_and_pd(m1, d1_));
    t2_ = _mm_add_pd(t2_, _mm_and_pd(m2, d2_));
    const int past = _mm_movemask_pd(_mm_cmpgt_pd(_mm_min_pd(_mm_min_pd(t0_, t1_), t2_), length_));
    return ~past &
           (static_cast<int>(at_[0] != at_end_[0]) | (static_cast<int>(at_[1] != at_end_[1]) << 1));
  }
  std::uint64_t at(int lane) const { return at_[lane]; }

 private:
  __m128d t0_ = _mm_setzero_pd(), t1_ = t0_, t2_ = t0_, d0_ = t0_, d1_ = t0_, d2_ = t0_,
          length_ = t0_;
  std::uint64_t step_[2][3] = {};
  std::uint64_t at_[2] = {}, at_end_[2] = {};
};
#endif

#if defined(__x86_64__)
// DenseWalks in the lanes of AVX-512 registers, eight a register, for CPUs that have it
// (WideWalksSupported): lane by lane the same operations as DenseWalk::Advance, the axis choice as
// masks (each t_max gets t_delta added where its axis is chosen, else is left as it is), and the
// visits' bit tests gathered. A lane whose walk ends takes the next walk. Between calls the lanes
// wait here.
struct WideLanes {
  static constexpr int kGroups = 2;  // two registers' worth: one group's steps hide the other's
  alignas(64) double t[kGroups][3][8], d[kGroups][3][8], length[kGroups][8];
  alignas(64) std::uint64_t step[kGroups][3][8], at[kGroups][8], at_end[kGroups][8];
  unsigned live[kGroups] = {};  // bit i: lane i holds a walk
};

// Runs the walks [walks, walks + n) and those waiting in `lanes`, setting their voxels' bits in
// `seen` (and each changed word's bit in `marked`), until every walk given has started and,
// unless `last`, a lane is free for the next; with `last`, until every walk has ended.
__attribute__((target("avx512f"))) void WalkWide(WideLanes* lanes, const DenseWalk* walks,
                                                 std::size_t n, bool last, std::uint64_t* seen,
                                                 std::uint64_t* marked, std::uint64_t voxel_mask) {
  constexpr int G = WideLanes::kGroups;
  __m512d t0[G], t1[G], t2[G], d0[G], d1[G], d2[G], length[G];
  __m512i s0[G], s1[G], s2[G], at[G], at_end[G];
  unsigned live[G];
#pragma GCC unroll 2
  for (int g = 0; g < G; ++g) {
    t0[g] = _mm512_load_pd(lanes->t[g][0]);
    t1[g] = _mm512_load_pd(lanes->t[g][1]);
    t2[g] = _mm512_load_pd(lanes->t[g][2]);
    d0[g] = _mm512_load_pd(lanes->d[g][0]);
    d1[g] = _mm512_load_pd(lanes->d[g][1]);
    d2[g] = _mm512_load_pd(lanes->d[g][2]);
    length[g] = _mm512_load_pd(lanes->length[g]);
    s0[g] = _mm512_load_si512(lanes->step[g][0]);
    s1[g] = _mm512_load_si512(lanes->step[g][1]);
    s2[g] = _mm512_load_si512(lanes->step[g][2]);
    at[g] = _mm512_load_si512(lanes->at[g]);
    at_end[g] = _mm512_load_si512(lanes->at_end[g]);
    live[g] = lanes->live[g];
  }
  const __m512i mask = _mm512_set1_epi64(static_cast<long long>(voxel_mask));
  const __m512i low6 = _mm512_set1_epi64(63), one = _mm512_set1_epi64(1);
  std::size_t next = 0;
  constexpr unsigned kQueueFlush = 64;
  std::uint64_t queue[kQueueFlush + 8 * G];
  unsigned queued = 0;
  auto flush = [&] {
    for (unsigned q = 0; q < queued; ++q) {
      const std::uint64_t a = queue[q];
      seen[a >> 6] |= std::uint64_t{1} << (a & 63);
      marked[a >> 12] |= std::uint64_t{1} << ((a >> 6) & 63);
    }
    queued = 0;
  };
  while (true) {
    bool starved = false;  // a lane free and no walk left to give it
#pragma GCC unroll 2
    for (int g = 0; g < G; ++g) {
      unsigned empty = ~live[g] & 0xFFu;
      while (empty != 0 && next < n) {
        const DenseWalk& w = walks[next++];
        const auto k = static_cast<__mmask8>(empty & (0u - empty));
        empty &= empty - 1;
        t0[g] = _mm512_mask_mov_pd(t0[g], k, _mm512_set1_pd(w.t_max[0]));
        t1[g] = _mm512_mask_mov_pd(t1[g], k, _mm512_set1_pd(w.t_max[1]));
        t2[g] = _mm512_mask_mov_pd(t2[g], k, _mm512_set1_pd(w.t_max[2]));
        d0[g] = _mm512_mask_mov_pd(d0[g], k, _mm512_set1_pd(w.t_delta[0]));
        d1[g] = _mm512_mask_mov_pd(d1[g], k, _mm512_set1_pd(w.t_delta[1]));
        d2[g] = _mm512_mask_mov_pd(d2[g], k, _mm512_set1_pd(w.t_delta[2]));
        length[g] = _mm512_mask_mov_pd(length[g], k, _mm512_set1_pd(w.length));
        s0[g] = _mm512_mask_set1_epi64(s0[g], k, static_cast<long long>(w.step[0]));
        s1[g] = _mm512_mask_set1_epi64(s1[g], k, static_cast<long long>(w.step[1]));
        s2[g] = _mm512_mask_set1_epi64(s2[g], k, static_cast<long long>(w.step[2]));
        at[g] = _mm512_mask_set1_epi64(at[g], k, static_cast<long long>(w.at));
        at_end[g] = _mm512_mask_set1_epi64(at_end[g], k, static_cast<long long>(w.at_end));
        live[g] |= k;
      }
      starved |= empty != 0;
    }
    unsigned any_live = 0;
    for (int g = 0; g < G; ++g) any_live |= live[g];
    if (starved && (!last || any_live == 0)) break;
#pragma GCC unroll 2
    for (int g = 0; g < G; ++g) {
      // DenseWalk::Advance in every lane (the free lanes' results are masked off).
      const __mmask8 c01 = _mm512_cmp_pd_mask(t0[g], t1[g], _CMP_LT_OQ);
      const __mmask8 m0 = c01 & _mm512_cmp_pd_mask(t0[g], t2[g], _CMP_LT_OQ);
      const __mmask8 m1 =
          static_cast<__mmask8>(~c01) & _mm512_cmp_pd_mask(t1[g], t2[g], _CMP_LT_OQ);
      const auto m2 = static_cast<__mmask8>(~(m0 | m1));
      at[g] = _mm512_add_epi64(
          at[g], _mm512_mask_mov_epi64(_mm512_mask_mov_epi64(s2[g], m1, s1[g]), m0, s0[g]));
      t0[g] = _mm512_mask_add_pd(t0[g], m0, t0[g], d0[g]);
      t1[g] = _mm512_mask_add_pd(t1[g], m1, t1[g], d1[g]);
      t2[g] = _mm512_mask_add_pd(t2[g], m2, t2[g], d2[g]);
      // (maskz with all lanes: GCC 12's unmasked forms start from an "undefined" register, which
      // -Wmaybe-uninitialized reports.)
      const __m512d nearest =
          _mm512_maskz_min_pd(0xFF, _mm512_maskz_min_pd(0xFF, t0[g], t1[g]), t2[g]);
      const __mmask8 go =
          static_cast<__mmask8>(live[g]) &
          static_cast<__mmask8>(~(_mm512_cmp_pd_mask(nearest, length[g], _CMP_GT_OQ) |
                                  _mm512_cmpeq_epi64_mask(at[g], at_end[g])));
      // The visits: a bit test per lane. The unset ones are queued without a branch (whether a
      // step finds one is as unpredictable as the rays), then set a queue at a time.
      const __m512i index = _mm512_and_si512(at[g], mask);
      const __m512i words = _mm512_mask_i64gather_epi64(
          _mm512_setzero_si512(), go, _mm512_maskz_srli_epi64(0xFF, index, 6), seen, 8);
      const __m512i bits = _mm512_maskz_sllv_epi64(0xFF, one, _mm512_and_si512(index, low6));
      const __mmask8 unseen = _mm512_mask_testn_epi64_mask(go, words, bits);
      _mm512_storeu_si512(queue + queued, _mm512_maskz_compress_epi64(unseen, index));
      queued += static_cast<unsigned>(__builtin_popcount(unseen));
      live[g] = go;  // the lanes whose walks ended are free
    }
    if (queued >= kQueueFlush) flush();
  }
  flush();
#pragma GCC unroll 2
  for (int g = 0; g < G; ++g) {
    _mm512_store_pd(lanes->t[g][0], t0[g]);
    _mm512_store_pd(lanes->t[g][1], t1[g]);
    _mm512_store_pd(lanes->t[g][2], t2[g]);
    _mm512_store_pd(lanes->d[g][0], d0[g]);
    _mm512_store_pd(lanes->d[g][1], d1[g]);
    _mm512_store_pd(lanes->d[g][2], d2[g]);
    _mm512_store_pd(lanes->length[g], length[g]);
    _mm512_store_si512(lanes->step[g][0], s0[g]);
    _mm512_store_si512(lanes->step[g][1], s1[g]);
    _mm512_store_si512(lanes->step[g][2], s2[g]);
    _mm512_store_si512(lanes->at[g], at[g]);
    _mm512_store_si512(lanes->at_end[g], at_end[g]);
    lanes->live[g] = live[g];
  }
}

// RayStart for eight rays at a time, then DenseWalks' DenseWalk from each: the same float and
// double operations lane by lane (IEEE division and conversions are exact in every lane). Writes
// the walks of the rays [rays, rays + n) that have one to `out`, in order; returns their number.
__attribute__((target("avx512f"))) std::size_t StartWalksWide(const WalkFrame& f,
                                                              const RayEnd* rays, std::size_t n,
                                                              DenseWalk* out) {
  std::size_t walks = 0;
  for (std::size_t first = 0; first < n; first += 8) {
    const std::size_t m = std::min<std::size_t>(8, n - first);
    alignas(32) float end[3][8], length[8];
    unsigned has_walk = 0;
    for (std::size_t j = 0; j < 8; ++j) {
      const RayEnd& r = rays[first + std::min(j, m - 1)];  // lanes past n repeat the last ray
      for (int i = 0; i < 3; ++i) end[i][j] = r.end.x[i];
      length[j] = r.length;
      has_walk |= static_cast<unsigned>(j < m && r.keyed && !SameKey(r.key, f.key_origin)) << j;
    }
    if (has_walk == 0) continue;
    const __m256 len = _mm256_load_ps(length);
    alignas(64) double t_max[3][8], t_delta[3][8];
    alignas(64) std::uint64_t step[3][8];
    for (int i = 0; i < 3; ++i) {
      // direction[i] = (end - origin) / length, in float; its sign gives the step.
      const __m256 d_f =
          _mm256_div_ps(_mm256_sub_ps(_mm256_load_ps(end[i]), _mm256_set1_ps(f.origin.x[i])), len);
      const __m512d d = _mm512_maskz_cvtps_pd(0xFF, d_f);  // (maskz: see WalkWide)
      const __mmask8 up = _mm512_cmp_pd_mask(d, _mm512_setzero_pd(), _CMP_GT_OQ);
      const __mmask8 down = _mm512_cmp_pd_mask(d, _mm512_setzero_pd(), _CMP_LT_OQ);
      const __m512d border = _mm512_mask_mov_pd(_mm512_set1_pd(f.border_minus_origin[0][i]), up,
                                                _mm512_set1_pd(f.border_minus_origin[1][i]));
      const __m512d none = _mm512_set1_pd(std::numeric_limits<double>::max());
      const auto moves = static_cast<__mmask8>(up | down);
      _mm512_store_pd(t_max[i], _mm512_mask_div_pd(none, moves, border, d));
      _mm512_store_pd(t_delta[i], _mm512_mask_div_pd(none, moves, _mm512_set1_pd(f.resolution),
                                                     _mm512_abs_pd(d)));
      const int shift = f.StepShift(i);
      // +1, -1 or 0, times the axis' index stride (two's complement).
      const __m512i plus = _mm512_set1_epi64(static_cast<long long>(std::uint64_t{1} << shift));
      const __m512i minus = _mm512_set1_epi64(static_cast<long long>(~std::uint64_t{0} << shift));
      _mm512_store_si512(step[i],
                         _mm512_mask_mov_epi64(_mm512_maskz_mov_epi64(down, minus), up, plus));
    }
    for (unsigned h = has_walk; h != 0; h &= h - 1) {
      const int j = __builtin_ctz(h);
      const RayEnd& r = rays[first + static_cast<std::size_t>(j)];
      DenseWalk& w = out[walks++];
      for (int i = 0; i < 3; ++i) {
        w.t_max[i] = t_max[i][j];
        w.t_delta[i] = t_delta[i][j];
        w.step[i] = step[i][j];
      }
      w.length = r.length;
      w.at = f.at_origin;
      w.at_end = f.Index(r.key[0], r.key[1], r.key[2]);
    }
  }
  return walks;
}
#endif

inline void SetBits(const TreeConstants& c, VoxelBlock* b, std::size_t row, std::uint64_t bit,
                    float v) {
  auto put = [bit](std::uint64_t& word, bool on) { word = on ? (word | bit) : (word & ~bit); };
  put(b->occupied[row], v >= c.occupancy_log);
  put(b->at_min[row], v <= c.clamp_min_log);
  put(b->at_max[row], v >= c.clamp_max_log);
}

// updateNode(key, log_odds_update) on one voxel: the early abort at the clamping thresholds
// (updateNode; from the at_min / at_max bits, equal to its float comparisons), else a new node
// starts at 0 (OcTreeNode()), then add and clamp (updateNodeLogOdds). Returns true when the voxel
// changed.
inline bool UpdateVoxel(const TreeConstants& c, VoxelBlock* b, int row, int lx, float update) {
  const std::uint64_t bit = std::uint64_t{1} << lx;
  const auto r = static_cast<std::size_t>(row);
  float& v = b->log_odds[VoxelIndex(row, lx)];
  float value;
  if (b->known[r] & bit) {
    if ((update >= 0 && (b->at_max[r] & bit)) || (update <= 0 && (b->at_min[r] & bit))) {
      return false;
    }
    value = v;
  } else {
    value = 0.0f;
    b->known[r] |= bit;
  }
  value += update;
  if (value < c.clamp_min_log) {
    value = c.clamp_min_log;
  } else if (value > c.clamp_max_log) {
    value = c.clamp_max_log;
  }
  v = value;
  SetBits(c, b, r, bit, value);
  b->dirty[r] |= bit;
  return true;
}

#if defined(__x86_64__)
// UpdateVoxel on every voxel of `bits` in one row, none of them past its clamp for `update` (the
// caller's early abort): sixteen voxels a register, the same float operations lane by lane (a
// voxel not known starts at 0, the sum, the clamps as UpdateVoxel's comparisons), the bit rows
// set as SetBits sets them. Every voxel of `bits` changes.
__attribute__((target("avx512f"))) void UpdateRowWide(const TreeConstants& c, VoxelBlock* b,
                                                      int row, std::uint64_t bits, float update) {
  const auto r = static_cast<std::size_t>(row);
  const std::uint64_t known = b->known[r];
  float* v = &b->log_odds[VoxelIndex(row, 0)];
  const __m512 add = _mm512_set1_ps(update), lo = _mm512_set1_ps(c.clamp_min_log),
               hi = _mm512_set1_ps(c.clamp_max_log), occ = _mm512_set1_ps(c.occupancy_log);
  std::uint64_t occupied = 0, at_min = 0, at_max = 0;
  for (int q = 0; q < 4; ++q) {
    const auto m = static_cast<__mmask16>(bits >> (16 * q));
    if (m == 0) continue;
    const auto k = static_cast<__mmask16>(known >> (16 * q));
    __m512 x = _mm512_add_ps(_mm512_maskz_loadu_ps(static_cast<__mmask16>(m & k), v + 16 * q), add);
    const __mmask16 below = _mm512_cmp_ps_mask(x, lo, _CMP_LT_OQ);
    const __mmask16 above = static_cast<__mmask16>(~below & _mm512_cmp_ps_mask(x, hi, _CMP_GT_OQ));
    x = _mm512_mask_mov_ps(_mm512_mask_mov_ps(x, below, lo), above, hi);
    _mm512_mask_storeu_ps(v + 16 * q, m, x);
    occupied |= std::uint64_t{_mm512_cmp_ps_mask(x, occ, _CMP_GE_OQ)} << (16 * q);
    at_min |= std::uint64_t{_mm512_cmp_ps_mask(x, lo, _CMP_LE_OQ)} << (16 * q);
    at_max |= std::uint64_t{_mm512_cmp_ps_mask(x, hi, _CMP_GE_OQ)} << (16 * q);
  }
  b->known[r] = known | bits;
  b->occupied[r] = (b->occupied[r] & ~bits) | (occupied & bits);
  b->at_min[r] = (b->at_min[r] & ~bits) | (at_min & bits);
  b->at_max[r] = (b->at_max[r] & ~bits) | (at_max & bits);
  b->dirty[r] |= bits;
}
#endif

}  // namespace

inline void ScanInserter::UpdateHit(const TreeConstants& c, VoxelBlock* b,
                                    const octomap::OcTreeKey& k, BlockGrid* grid,
                                    std::size_t* updated) {
  const int row = RowOf(k), lx = LxOf(k);
  const auto r = static_cast<std::size_t>(row);
  const std::uint64_t bit = std::uint64_t{1} << lx;
  if ((b->known[r] & b->at_min[r] & bit) != 0) hit_in_free_.push_back(k);
  if (UpdateVoxel(c, b, row, lx, c.hit_log)) {
    grid->ListDirty(b);
    ++*updated;
  }
}

WalkFrame::WalkFrame(const TreeConstants& c, const Point3f& o, const octomap::OcTreeKey& ko,
                     const int box_lo[3], const int box_shift[3])
    : origin(o), key_origin(ko), resolution(c.resolution) {
  for (int i = 0; i < 3; ++i) {
    lo[i] = box_lo[i];
    shift[i] = box_shift[i];
    for (int up = 0; up < 2; ++up) {  // as RayStart computes them
      double voxel_border = KeyToCoord(c.resolution, key_origin[i]);
      voxel_border += static_cast<float>((up ? 1 : -1) * c.resolution * 0.5);
      border_minus_origin[up][i] = voxel_border - origin.x[i];
    }
  }
  at_origin = Index(key_origin[0], key_origin[1], key_origin[2]);
}

std::size_t StartWalks(const TreeConstants& c, const WalkFrame& f, const RayEnd* rays,
                       std::size_t n, bool wide, DenseWalk* out) {
#if defined(__x86_64__)
  if (wide && WideWalksSupported()) return StartWalksWide(f, rays, n, out);
#else
  (void)wide;
#endif
  std::size_t walks = 0;
  RayLane lane;
  for (std::size_t r = 0; r < n; ++r) {
    if (!RayStart(c, f.origin, f.key_origin, rays[r], &lane)) continue;
    DenseWalk* w = &out[walks++];
    for (int i = 0; i < 3; ++i) {
      w->t_max[i] = lane.t_max[i];
      w->t_delta[i] = lane.t_delta[i];
      w->step[i] = static_cast<std::uint64_t>(std::int64_t{lane.step[i]}) << f.StepShift(i);
    }
    w->length = lane.length;
    w->at = f.at_origin;
    w->at_end = f.Index(lane.key_end[0], lane.key_end[1], lane.key_end[2]);
  }
  return walks;
}

bool WideWalksSupported() { return internal::Avx512fSupported(); }

namespace {

// CloudToWorld for points [first, n), one at a time.
std::size_t CloudToWorldScalar(const float* p_S, std::size_t first, std::size_t n,
                               const double R[3][3], const double t[3], const double o_W[3],
                               double key_factor, double max_range_m, Point3f* out,
                               std::size_t kept, CloudCounts* counts) {
  for (std::size_t j = first; j < n; ++j) {
    const float* p = p_S + 3 * j;
    if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) {
      ++counts->dropped_nonfinite;
      continue;
    }
    const double x = p[0], y = p[1], z = p[2];
    double v[3];
    bool in = true;
    for (int i = 0; i < 3; ++i) {
      v[i] = ((R[i][0] * x + R[i][1] * y) + R[i][2] * z) + t[i];
      const double scaled = key_factor * v[i];
      in &= scaled >= -kTreeMaxVal && scaled < kTreeMaxVal;
    }
    if (!in) {
      ++counts->dropped_out_of_key_range;
      continue;
    }
    const double d0 = v[0] - o_W[0], d1 = v[1] - o_W[1], d2 = v[2] - o_W[2];
    if (std::sqrt((d0 * d0 + d1 * d1) + d2 * d2) > max_range_m) ++counts->beyond_max_range;
    out[kept++] = {{static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])}};
    ++counts->inserted;
  }
  return kept;
}

#if defined(__x86_64__)
// GCC 12's headers start unmasked AVX-512 conversions from an "undefined" register, which
// -Wmaybe-uninitialized reports; every lane here is written.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// Eight points at a time in AVX-512 registers: lane by lane the scalar operations (IEEE in every
// lane; this file is built without contraction), the kept points compacted in order.
__attribute__((target("avx512f"))) std::size_t CloudToWorldWide(
    const float* p_S, std::size_t n, const double R[3][3], const double t[3], const double o_W[3],
    double key_factor, double max_range_m, Point3f* out, CloudCounts* counts) {
  // x, y, z of eight interleaved points from 24 floats (a: the first 16, b: the last 8).
  const __m512i ix = _mm512_setr_epi32(0, 3, 6, 9, 12, 15, 18, 21, 0, 0, 0, 0, 0, 0, 0, 0);
  const __m512i iy = _mm512_setr_epi32(1, 4, 7, 10, 13, 16, 19, 22, 0, 0, 0, 0, 0, 0, 0, 0);
  const __m512i iz = _mm512_setr_epi32(2, 5, 8, 11, 14, 17, 20, 23, 0, 0, 0, 0, 0, 0, 0, 0);
  // Back to 24 interleaved floats from (x, y) in one register and z in another.
  const __m512i o0 = _mm512_setr_epi32(0, 8, 16, 1, 9, 17, 2, 10, 18, 3, 11, 19, 4, 12, 20, 5);
  const __m512i o1 = _mm512_setr_epi32(13, 21, 6, 14, 22, 7, 15, 23, 0, 0, 0, 0, 0, 0, 0, 0);
  __m512d r[3][3], tv[3], ov[3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r[i][j] = _mm512_set1_pd(R[i][j]);
    tv[i] = _mm512_set1_pd(t[i]);
    ov[i] = _mm512_set1_pd(o_W[i]);
  }
  const __m512d factor = _mm512_set1_pd(key_factor), lo = _mm512_set1_pd(-kTreeMaxVal),
                hi = _mm512_set1_pd(kTreeMaxVal), range = _mm512_set1_pd(max_range_m),
                zero = _mm512_setzero_pd();
  std::size_t kept = 0, j = 0;
  for (; j + 8 <= n; j += 8) {
    const float* p = p_S + 3 * j;
    const __m512 a = _mm512_loadu_ps(p);
    const __m512 b = _mm512_maskz_loadu_ps(0xFF, p + 16);
    const __m512d c[3] = {
        _mm512_cvtps_pd(_mm512_castps512_ps256(_mm512_permutex2var_ps(a, ix, b))),
        _mm512_cvtps_pd(_mm512_castps512_ps256(_mm512_permutex2var_ps(a, iy, b))),
        _mm512_cvtps_pd(_mm512_castps512_ps256(_mm512_permutex2var_ps(a, iz, b)))};
    __mmask8 finite = 0xFF;
    for (int i = 0; i < 3; ++i) {
      finite &= _mm512_cmp_pd_mask(_mm512_sub_pd(c[i], c[i]), zero, _CMP_EQ_OQ);
    }
    __m512d v[3];
    __mmask8 in = finite;
    for (int i = 0; i < 3; ++i) {
      v[i] = _mm512_add_pd(
          _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(r[i][0], c[0]), _mm512_mul_pd(r[i][1], c[1])),
                        _mm512_mul_pd(r[i][2], c[2])),
          tv[i]);
      const __m512d scaled = _mm512_mul_pd(factor, v[i]);
      in &= _mm512_cmp_pd_mask(scaled, lo, _CMP_GE_OQ) & _mm512_cmp_pd_mask(scaled, hi, _CMP_LT_OQ);
    }
    const __m512d d0 = _mm512_sub_pd(v[0], ov[0]), d1 = _mm512_sub_pd(v[1], ov[1]),
                  d2 = _mm512_sub_pd(v[2], ov[2]);
    const __m512d norm = _mm512_sqrt_pd(_mm512_add_pd(
        _mm512_add_pd(_mm512_mul_pd(d0, d0), _mm512_mul_pd(d1, d1)), _mm512_mul_pd(d2, d2)));
    const __mmask8 beyond = in & _mm512_cmp_pd_mask(norm, range, _CMP_GT_OQ);
    counts->dropped_nonfinite += static_cast<std::size_t>(8 - __builtin_popcount(finite));
    counts->dropped_out_of_key_range +=
        static_cast<std::size_t>(__builtin_popcount(finite) - __builtin_popcount(in));
    counts->beyond_max_range += static_cast<std::size_t>(__builtin_popcount(beyond));
    // Only values in the key range reach the conversion to float (beyond float's range UB).
    __m256 f[3];
    for (int i = 0; i < 3; ++i) f[i] = _mm512_cvtpd_ps(_mm512_maskz_mov_pd(in, v[i]));
    float* dst = out[kept].x;
    if (in == 0xFF) {
      const __m512 xy = _mm512_castpd_ps(_mm512_insertf64x4(
          _mm512_castpd256_pd512(_mm256_castps_pd(f[0])), _mm256_castps_pd(f[1]), 1));
      const __m512 zz = _mm512_castps256_ps512(f[2]);
      _mm512_storeu_ps(dst, _mm512_permutex2var_ps(xy, o0, zz));
      _mm512_mask_storeu_ps(dst + 16, 0xFF, _mm512_permutex2var_ps(xy, o1, zz));
      kept += 8;
    } else {
      alignas(32) float lanes[3][8];
      for (int i = 0; i < 3; ++i) _mm256_store_ps(lanes[i], f[i]);
      for (int k = 0; k < 8; ++k) {
        if ((in >> k) & 1) out[kept++] = {{lanes[0][k], lanes[1][k], lanes[2][k]}};
      }
    }
  }
  counts->inserted += kept;
  return CloudToWorldScalar(p_S, j, n, R, t, o_W, key_factor, max_range_m, out, kept, counts);
}
#pragma GCC diagnostic pop
#endif

}  // namespace

std::size_t CloudToWorld(const std::vector<Eigen::Vector3f>& points_S,
                         const Eigen::Isometry3d& X_WS, const Eigen::Vector3d& o_W_d,
                         double key_factor, double max_range_m, bool wide, Point3f* out,
                         CloudCounts* counts) {
  double R[3][3], t[3], o_W[3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R[i][j] = X_WS.linear()(i, j);
    t[i] = X_WS.translation()[i];
    o_W[i] = o_W_d[i];
  }
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float));  // x, y, z interleaved
  const float* p_S = points_S.empty() ? nullptr : points_S.data()->data();
  const std::size_t n = points_S.size();
#if defined(__x86_64__)
  if (wide && WideWalksSupported()) {
    return CloudToWorldWide(p_S, n, R, t, o_W, key_factor, max_range_m, out, counts);
  }
#endif
  return CloudToWorldScalar(p_S, 0, n, R, t, o_W, key_factor, max_range_m, out, 0, counts);
}

namespace {

// EightInRangeRays one ray at a time: Insert's own arithmetic.
bool EightInRangeRaysScalar(double resolution_factor, const Point3f* ends, const Point3f& origin,
                            double maxrange, RayEnd* out) {
  double norm[8];
  for (int j = 0; j < 8; ++j) {
    norm[j] = RayLength(ends[j], origin);
    if (!(maxrange < 0.0 || norm[j] <= maxrange)) return false;
  }
  for (int j = 0; j < 8; ++j) SetRay(resolution_factor, ends[j], norm[j], true, &out[j]);
  return true;
}

#if defined(__x86_64__)
// Lane by lane the same: Norm's float sum and double root, CoordToKeyChecked's |scaled| < 1e9,
// FloorToInt (the truncation, one less where it rounded up) and key range.
__attribute__((target("avx512f"))) bool EightInRangeRaysWide(double resolution_factor,
                                                             const Point3f* ends,
                                                             const Point3f& origin, double maxrange,
                                                             RayEnd* out) {
  const __m256i ix = _mm256_setr_epi32(0, 3, 6, 9, 12, 15, 18, 21);
  const float* p = ends[0].x;
  __m256 e[3], d[3];
  for (int i = 0; i < 3; ++i) {
    e[i] = _mm256_i32gather_ps(p + i, ix, 4);
    d[i] = _mm256_sub_ps(e[i], _mm256_set1_ps(origin.x[i]));
  }
  const __m256 sq =
      _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(d[0], d[0]), _mm256_mul_ps(d[1], d[1])),
                    _mm256_mul_ps(d[2], d[2]));
  const __m512d norm = _mm512_maskz_sqrt_pd(0xFF, _mm512_maskz_cvtps_pd(0xFF, sq));
  if (maxrange >= 0.0 && _mm512_cmp_pd_mask(norm, _mm512_set1_pd(maxrange), _CMP_LE_OQ) != 0xFF) {
    return false;
  }
  const __m512d factor = _mm512_set1_pd(resolution_factor);
  __mmask8 keyed = 0xFF;
  alignas(32) std::int32_t key[3][8];
  for (int i = 0; i < 3; ++i) {
    const __m512d scaled = _mm512_mul_pd(factor, _mm512_maskz_cvtps_pd(0xFF, e[i]));
    const __m512d magnitude = _mm512_castsi512_pd(
        _mm512_and_epi64(_mm512_castpd_si512(scaled), _mm512_set1_epi64(0x7FFFFFFFFFFFFFFF)));
    keyed &= _mm512_cmp_pd_mask(magnitude, _mm512_set1_pd(1e9), _CMP_LT_OQ);
    const __m512d truncated =
        _mm512_maskz_cvtepi32_pd(0xFF, _mm512_maskz_cvttpd_epi32(0xFF, scaled));
    const __mmask8 up = _mm512_cmp_pd_mask(truncated, scaled, _CMP_GT_OQ);
    const __m512d k =
        _mm512_add_pd(_mm512_mask_sub_pd(truncated, up, truncated, _mm512_set1_pd(1.0)),
                      _mm512_set1_pd(kTreeMaxVal));
    keyed &= _mm512_cmp_pd_mask(k, _mm512_setzero_pd(), _CMP_GE_OQ) &
             _mm512_cmp_pd_mask(k, _mm512_set1_pd(2.0 * kTreeMaxVal), _CMP_LT_OQ);
    _mm256_store_si256(reinterpret_cast<__m256i*>(key[i]), _mm512_maskz_cvttpd_epi32(0xFF, k));
  }
  alignas(32) float length[8];
  _mm256_store_ps(length, _mm512_maskz_cvtpd_ps(0xFF, norm));
  for (int j = 0; j < 8; ++j) {
    RayEnd& r = out[j];
    r.end = ends[j];
    r.length = length[j];
    r.keyed = (keyed >> j) & 1;
    r.hit = r.keyed;
    for (int i = 0; i < 3; ++i) r.key[i] = static_cast<octomap::key_type>(key[i][j]);
  }
  return true;
}
#endif

}  // namespace

bool EightInRangeRays(double resolution_factor, const Point3f* ends, const Point3f& origin,
                      double maxrange, bool wide, RayEnd* out) {
#if defined(__x86_64__)
  if (wide && WideWalksSupported()) {
    return EightInRangeRaysWide(resolution_factor, ends, origin, maxrange, out);
  }
#endif
  return EightInRangeRaysScalar(resolution_factor, ends, origin, maxrange, out);
}

// ---- BlockGrid ---------------------------------------------------------------------------------

BlockGrid::BlockGrid() { Clear(); }

void BlockGrid::Clear() {
  blocks_.clear();
  chunks_.clear();
  dirty_blocks_.clear();
  slot_key_.assign(1024, kEmpty);
  slot_block_.assign(1024, nullptr);
  slot_mask_ = 1023;
}

const VoxelBlock* BlockGrid::Find(std::uint64_t packed) const {
  for (std::size_t s = Hash(packed) & slot_mask_;; s = (s + 1) & slot_mask_) {
    if (slot_key_[s] == packed) return slot_block_[s];
    if (slot_key_[s] == kEmpty) return nullptr;
  }
}

VoxelBlock* BlockGrid::Find(std::uint64_t packed) {
  return const_cast<VoxelBlock*>(static_cast<const BlockGrid*>(this)->Find(packed));
}

void BlockGrid::Grow() {
  const std::size_t n = slot_key_.size() * 2;
  slot_key_.assign(n, kEmpty);
  slot_block_.assign(n, nullptr);
  slot_mask_ = n - 1;
  for (const auto& b : blocks_) {
    const std::uint64_t packed = PackBlock(b->bx, b->by, b->bz);
    std::size_t s = Hash(packed) & slot_mask_;
    while (slot_key_[s] != kEmpty) s = (s + 1) & slot_mask_;
    slot_key_[s] = packed;
    slot_block_[s] = b;
  }
}

VoxelBlock* BlockGrid::FindOrCreate(const octomap::OcTreeKey& key) {
  const std::uint64_t packed = BlockOf(key);
  std::size_t s = Hash(packed) & slot_mask_;
  for (;; s = (s + 1) & slot_mask_) {
    if (slot_key_[s] == packed) return slot_block_[s];
    if (slot_key_[s] == kEmpty) break;
  }
  if (chunks_.empty() || chunks_.back().size() == kChunkBlocks) {
    chunks_.emplace_back().reserve(kChunkBlocks);
  }
  VoxelBlock* block = &chunks_.back().emplace_back();  // value-initialized: all bits clear
  block->bx = static_cast<std::uint16_t>(key[0] >> kBlockShiftX);
  block->by = static_cast<std::uint16_t>(key[1] >> kBlockShiftYZ);
  block->bz = static_cast<std::uint16_t>(key[2] >> kBlockShiftYZ);
  blocks_.push_back(block);
  slot_key_[s] = packed;
  slot_block_[s] = block;
  if (2 * blocks_.size() > slot_key_.size()) Grow();  // load factor at most 1/2
  return block;
}

bool BlockGrid::LogOdds(const octomap::OcTreeKey& key, float* log_odds) const {
  const VoxelBlock* b = Find(BlockOf(key));
  if (b == nullptr) return false;
  const int row = RowOf(key), lx = LxOf(key);
  if (!((b->known[static_cast<std::size_t>(row)] >> lx) & 1u)) return false;
  *log_odds = b->log_odds[VoxelIndex(row, lx)];
  return true;
}

int BlockGrid::State(const octomap::OcTreeKey& key) const {
  const VoxelBlock* b = Find(BlockOf(key));
  if (b == nullptr) return 0;
  const auto row = static_cast<std::size_t>(RowOf(key));
  const int lx = LxOf(key);
  if (!((b->known[row] >> lx) & 1u)) return 0;
  return ((b->occupied[row] >> lx) & 1u) ? 2 : 1;
}

void BlockGrid::Set(const octomap::OcTreeKey& key, float log_odds, const TreeConstants& c,
                    bool dirty) {
  VoxelBlock* b = FindOrCreate(key);
  const auto row = static_cast<std::size_t>(RowOf(key));
  const int lx = LxOf(key);
  const std::uint64_t bit = std::uint64_t{1} << lx;
  b->log_odds[VoxelIndex(RowOf(key), lx)] = log_odds;
  b->known[row] |= bit;
  SetBits(c, b, row, bit, log_odds);
  if (dirty) {
    b->dirty[row] |= bit;
    ListDirty(b);
  }
}

std::size_t BlockGrid::KnownCount() const {
  std::size_t n = 0;
  for (const auto& b : blocks_) {
    for (std::uint64_t w : b->known) n += static_cast<std::size_t>(__builtin_popcountll(w));
  }
  return n;
}

std::size_t BlockGrid::OccupiedCount() const {
  std::size_t n = 0;
  for (const auto& b : blocks_) {
    for (std::uint64_t w : b->occupied) n += static_cast<std::size_t>(__builtin_popcountll(w));
  }
  return n;
}

void BlockGrid::BlockedBits(const octomap::OcTreeKey& lo, const std::array<int, 3>& size,
                            bool unknown_is_obstacle, std::vector<std::uint64_t>* bits) const {
  const long sx = std::max(0, size[0]), sy = std::max(0, size[1]), sz = std::max(0, size[2]);
  const std::size_t n = static_cast<std::size_t>(sx * sy * sz);
  bits->assign((n + 63) / 64, 0);
  if (n == 0) return;
  std::uint64_t* out = bits->data();
  const std::uint64_t unknown_word = unknown_is_obstacle ? ~std::uint64_t{0} : 0;
  const long key_end = 2L * kTreeMaxVal;
  const long bx0 = lo[0] >> kBlockShiftX;
  const long nbx = ((lo[0] + sx - 1) >> kBlockShiftX) - bx0 + 1;
  const int shift = lo[0] & 63;  // the box's first voxel within block bx0's rows
  // The blocks along x for the current (y, z) block row, and one row's words (+1 spare).
  std::vector<const VoxelBlock*> row_blocks(static_cast<std::size_t>(nbx));
  std::vector<std::uint64_t> row(static_cast<std::size_t>(nbx) + 1, 0);
  long cached_by = -1, cached_bz = -1;
  std::size_t i0 = 0;  // output bit of the current row's first voxel
  for (long z = 0; z < sz; ++z) {
    const long kz = lo[2] + z;
    for (long y = 0; y < sy; ++y, i0 += static_cast<std::size_t>(sx)) {
      const long ky = lo[1] + y;
      const bool row_in_range = ky < key_end && kz < key_end;
      if (row_in_range &&
          ((ky >> kBlockShiftYZ) != cached_by || (kz >> kBlockShiftYZ) != cached_bz)) {
        cached_by = ky >> kBlockShiftYZ;
        cached_bz = kz >> kBlockShiftYZ;
        for (long j = 0; j < nbx; ++j) {
          const long bx = bx0 + j;
          row_blocks[static_cast<std::size_t>(j)] =
              bx < static_cast<long>(kBlocksX)
                  ? Find(PackBlock(static_cast<std::uint32_t>(bx),
                                   static_cast<std::uint32_t>(cached_by),
                                   static_cast<std::uint32_t>(cached_bz)))
                  : nullptr;
        }
      }
      const auto r = static_cast<std::size_t>((ky & 7) | ((kz & 7) << 3));
      bool any = false;
      for (long j = 0; j < nbx; ++j) {
        const VoxelBlock* b = row_in_range ? row_blocks[static_cast<std::size_t>(j)] : nullptr;
        const std::uint64_t w =
            b != nullptr ? (b->occupied[r] | (unknown_word & ~b->known[r])) : unknown_word;
        row[static_cast<std::size_t>(j)] = w;
        any |= w != 0;
      }
      if (!any) continue;
      // Copy bits [shift, shift + sx) of `row` to output bits [i0, i0 + sx).
      for (long k = 0; k < sx; k += 64) {
        const long src = shift + k;
        const auto sw = static_cast<std::size_t>(src >> 6);
        const int so = static_cast<int>(src & 63);
        std::uint64_t w = row[sw] >> so;
        if (so != 0) w |= row[sw + 1] << (64 - so);
        const long len = std::min<long>(64, sx - k);
        if (len < 64) w &= (std::uint64_t{1} << len) - 1;
        const std::size_t dst = i0 + static_cast<std::size_t>(k);
        const int doff = static_cast<int>(dst & 63);
        out[dst >> 6] |= w << doff;
        if (doff != 0 && doff + len > 64) out[(dst >> 6) + 1] |= w >> (64 - doff);
      }
    }
  }
}

// ---- ScanInserter ------------------------------------------------------------------------------

std::size_t ScanInserter::Insert(const TreeConstants& c, const std::vector<Point3f>& cloud,
                                 const Point3f& origin, double maxrange, bool discretize,
                                 BlockGrid* grid) {
  if (++epoch_ == 0) {  // wrapped: no block may think its stale marks are current
    for (const auto& b : grid->blocks()) b->mark_epoch = 0;
    epoch_ = 1;
  }
  const std::uint32_t epoch = epoch_;
  hit_in_free_.clear();
  auto block_for = [&](const octomap::OcTreeKey& k) {
    VoxelBlock* b = grid->FindOrCreate(k);
    if (b->mark_epoch != epoch) {
      b->seen.fill(0);
      b->end_seen.fill(0);
      b->mark_epoch = epoch;
    }
    return b;
  };
  VoxelBlock* last_block = nullptr;
  std::uint64_t last_packed = kEmpty;
  auto cached_block_for = [&](const octomap::OcTreeKey& k) {
    const std::uint64_t packed = BlockOf(k);
    if (packed != last_packed) {
      last_block = block_for(k);
      last_packed = packed;
    }
    return last_block;
  };

  // computeDiscreteUpdate (discretize): each end point to its voxel centre (coordToKey,
  // keyToCoord), each voxel once; then computeUpdate's classification of each end (the centre,
  // or the point itself): within maxrange, a free ray to it and its voxel occupied (occupied
  // wins over free: marked before any free walk); beyond, a free ray to origin + direction *
  // maxrange. Discretized, duplicates of an end point have its centre, hence its class:
  // deduplicating within each class is deduplicating them all. In-range end points are
  // deduplicated with the grid's end_seen bits, the others in a small hash set.
  std::size_t cap = 1024;
  while (cap < 2 * cloud.size()) cap *= 2;
  if (end_table_.size() < cap) {
    end_table_.assign(cap, EndSlot{});
    end_gen_ = 0;
  }
  if (++end_gen_ == 0) {
    std::fill(end_table_.begin(), end_table_.end(), EndSlot{});
    end_gen_ = 1;
  }
  const std::size_t table_mask = end_table_.size() - 1;
  ray_ends_.clear();
  // A ray to `end`, `norm` from the origin (Norm of end - origin): its key and length, once.
  auto add_ray = [&](const Point3f& end, double norm, bool in_range) {
    SetRay(c.resolution_factor, end, norm, in_range, &ray_ends_.emplace_back());
  };
  const bool wide = wide_walks && WideWalksSupported();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
#if defined(__x86_64__)
    // Eight at a time where all eight are within range; else these eight one by one.
    if (wide && !discretize && i % 8 == 0 && i + 8 <= cloud.size()) {
      const std::size_t at = ray_ends_.size();
      ray_ends_.resize(at + 8);
      if (EightInRangeRays(c.resolution_factor, &cloud[i], origin, maxrange, true,
                           &ray_ends_[at])) {
        i += 7;
        continue;
      }
      ray_ends_.resize(at);
    }
#endif
    const Point3f& p = cloud[i];
    // The point's key, read only when discretized (each coordinate within the key range: the
    // caller's check).
    octomap::OcTreeKey k;
    if (discretize) {
      for (int i = 0; i < 3; ++i) k[i] = CoordToKey(c.resolution_factor, p.x[i]);
    }
    // keyToCoord(OcTreeKey): each coordinate rounded to float.
    const Point3f end = discretize ? Point3f{{static_cast<float>(KeyToCoord(c.resolution, k[0])),
                                              static_cast<float>(KeyToCoord(c.resolution, k[1])),
                                              static_cast<float>(KeyToCoord(c.resolution, k[2]))}}
                                   : p;
    const double norm = RayLength(end, origin);
    if (maxrange < 0.0 || norm <= maxrange) {
      if (discretize) {
        VoxelBlock* b = cached_block_for(k);
        std::uint64_t& end_seen = b->end_seen[static_cast<std::size_t>(RowOf(k))];
        const std::uint64_t end_bit = std::uint64_t{1} << LxOf(k);
        if (end_seen & end_bit) continue;
        end_seen |= end_bit;
      }
      add_ray(end, norm, true);
      continue;
    }
    if (discretize) {  // each beyond-range end voxel once
      const std::uint64_t packed =
          std::uint64_t{k[0]} | (std::uint64_t{k[1]} << 16) | (std::uint64_t{k[2]} << 32);
      bool fresh = true;
      for (std::size_t s = Hash(packed) & table_mask;; s = (s + 1) & table_mask) {
        EndSlot& slot = end_table_[s];
        if (slot.gen != end_gen_) {
          slot.gen = end_gen_;
          slot.key = packed;
          break;
        }
        if (slot.key == packed) {
          fresh = false;
          break;
        }
      }
      if (!fresh) continue;
    }
    // (p - origin).normalized(), then origin + direction * (float) maxrange.
    float dir[3] = {end.x[0] - origin.x[0], end.x[1] - origin.x[1], end.x[2] - origin.x[2]};
    const double len = Norm(dir);
    if (len > 0) {
      for (float& v : dir) v /= static_cast<float>(len);
    }
    const float range = static_cast<float>(maxrange);
    const Point3f far{
        {origin.x[0] + dir[0] * range, origin.x[1] + dir[1] * range, origin.x[2] + dir[2] * range}};
    add_ray(far, RayLength(far, origin), false);
  }

  std::size_t updated = 0;
  // A free voxel: updated once per scan, unless it is one of the scan's occupied voxels.
  auto visit_free = [&](RayLane* lane, int kx, int ky, int kz) {
    const std::uint64_t packed = PackBlock(static_cast<std::uint32_t>(kx >> kBlockShiftX),
                                           static_cast<std::uint32_t>(ky >> kBlockShiftYZ),
                                           static_cast<std::uint32_t>(kz >> kBlockShiftYZ));
    if (packed != lane->block_packed) {
      lane->block = block_for(octomap::OcTreeKey(static_cast<octomap::key_type>(kx),
                                                 static_cast<octomap::key_type>(ky),
                                                 static_cast<octomap::key_type>(kz)));
      lane->block_packed = packed;
    }
    VoxelBlock* b = lane->block;
    const int row = (ky & 7) | ((kz & 7) << 3), lx = kx & 63;
    std::uint64_t& seen = b->seen[static_cast<std::size_t>(row)];
    const std::uint64_t bit = std::uint64_t{1} << lx;
    if (seen & bit) return;  // occupied this scan, or already updated as free
    seen |= bit;
    if (UpdateVoxel(c, b, row, lx, c.miss_log)) {
      grid->ListDirty(b);
      ++updated;
    }
  };
  octomap::OcTreeKey key_origin;
  const bool origin_keyed = CoordToKeyChecked(c.resolution_factor, origin, &key_origin);
  if (origin_keyed && DenseWalks(c, origin, key_origin, grid, &updated)) return updated;
  // The occupied voxels, each once, marked before any free walk (until then seen means occupied).
  hits_.clear();
  for (const RayEnd& e : ray_ends_) {
    if (!e.hit) continue;
    VoxelBlock* bo = cached_block_for(e.key);
    std::uint64_t& seen = bo->seen[static_cast<std::size_t>(RowOf(e.key))];
    const std::uint64_t bit = std::uint64_t{1} << LxOf(e.key);
    if (!(seen & bit)) {
      seen |= bit;
      hits_.push_back(e.key);
    }
  }
  if (origin_keyed) {
    RayLane lane;
    for (const RayEnd& e : ray_ends_) {
      if (!RayStart(c, origin, key_origin, e, &lane)) continue;
      lane.block_packed = kEmpty;
      visit_free(&lane, key_origin[0], key_origin[1], key_origin[2]);
      RayWalk(lane, [&](int kx, int ky, int kz) { visit_free(&lane, kx, ky, kz); });
    }
  }
  for (const octomap::OcTreeKey& k : hits_) UpdateHit(c, block_for(k), k, grid, &updated);
  return updated;
}

// The free walks of Insert on a bitmap of the scan's bounding box instead of the blocks' seen bits:
// the same rays (RayStart), the same steps (RayWalk's arithmetic), the voxel tracked as its bit
// index. Each walk's voxels lie on its segment from the origin to its end, which lies in the box
// of the origin's and the ends' keys; two voxels of margin cover rounding. So the walk never
// leaves the box, and the index equals the end key's exactly when the key does. The free voxels
// are the union of the walks' voxels but the scan's occupied ones, whatever the order of the
// walks; they are listed as first seen, then updated. False, with nothing done, when the box does
// not fit (dense_limit_voxels, or the key range's edges, where the keys wrap).
bool ScanInserter::DenseWalks(const TreeConstants& c, const Point3f& origin,
                              const octomap::OcTreeKey& key_origin, BlockGrid* grid,
                              std::size_t* updated) {
  float lo_W[3], hi_W[3];
  for (int i = 0; i < 3; ++i) lo_W[i] = hi_W[i] = origin.x[i];
  for (const RayEnd& e : ray_ends_) {
    for (int i = 0; i < 3; ++i) {
      lo_W[i] = std::min(lo_W[i], e.end.x[i]);
      hi_W[i] = std::max(hi_W[i], e.end.x[i]);
    }
  }
  constexpr int kMargin = 2;
  int lo[3], shift[3];
  std::size_t voxels = 1;
  for (int i = 0; i < 3; ++i) {
    // coordToKey's floor is monotonic: every end's key lies in [key(lo), key(hi)].
    octomap::key_type a, b;
    if (!CoordToKeyChecked(c.resolution_factor, lo_W[i], &a) ||
        !CoordToKeyChecked(c.resolution_factor, hi_W[i], &b)) {
      return false;
    }
    long first = std::min<long>(a, key_origin[i]) - kMargin;
    const long last = std::max<long>(b, key_origin[i]) + kMargin;
    if (first < 0 || last >= 2L * kTreeMaxVal) return false;
    // x from a block's first voxel, and at least 64 wide: each word of the bitmap is then one row
    // of one block.
    if (i == 0) first &= ~long{63};
    lo[i] = static_cast<int>(first);
    shift[i] = i == 0 ? kBlockShiftX : 0;
    while ((1L << shift[i]) < last - first + 1) ++shift[i];
    voxels <<= shift[i];
    if (voxels > dense_limit_voxels) return false;
  }
  const std::size_t words = voxels / 64;
  if (dense_seen_.size() < words) dense_seen_.resize(words, 0);
  if (dense_marked_.size() < (words + 63) / 64) dense_marked_.resize((words + 63) / 64, 0);
  const WalkFrame frame(c, origin, key_origin, lo, shift);
  auto index = [&frame](const octomap::OcTreeKey& k) { return frame.Index(k[0], k[1], k[2]); };
  std::uint64_t* const seen = dense_seen_.data();
  std::uint64_t* const marked = dense_marked_.data();
  auto set = [seen, marked](std::uint64_t at) {
    seen[at >> 6] |= std::uint64_t{1} << (at & 63);
    marked[at >> 12] |= std::uint64_t{1} << ((at >> 6) & 63);
  };
  // The scan's occupied voxels, each once: never free (their keys are ends' keys: in the box), so
  // set during the walks, so that they are not taken for free ones, and cleared after.
  // Without a branch on the bit (whether another ray has hit the voxel already is as
  // unpredictable as the scene): every key written, the count moved on the fresh ones only.
  hits_.resize(ray_ends_.size());
  std::size_t fresh_hits = 0;
  for (const RayEnd& e : ray_ends_) {
    if (!e.hit) continue;
    const std::uint64_t at = index(e.key);
    std::uint64_t& word = seen[at >> 6];
    const std::uint64_t bit = std::uint64_t{1} << (at & 63);
    const std::size_t fresh = (word & bit) == 0 ? 1 : 0;
    word |= bit;
    marked[at >> 12] |= std::uint64_t{1} << ((at >> 6) & 63);
    hits_[fresh_hits] = e.key;
    fresh_hits += fresh;
  }
  hits_.resize(fresh_hits);

  const std::uint64_t at_origin = frame.at_origin;
  std::size_t next = 0;
  // The walks' starts, set up a batch at a time ahead of the walks: their divisions then overlap
  // one another instead of waiting on each walk's end.
  constexpr std::size_t kBatch = 128;
  DenseWalk batch[kBatch];
  std::size_t batch_size = 0, batch_next = 0;
  const bool wide = wide_walks && WideWalksSupported();
  auto refill = [&] {
    const std::size_t rays = std::min(kBatch, ray_ends_.size() - next);
    batch_size = StartWalks(c, frame, ray_ends_.data() + next, rays, wide, batch);
    batch_next = 0;
    next += rays;
  };
  // Sets `w` up on the next ray that has a walk (its first voxel, the origin's, visited).
  auto start = [&](DenseWalk* w) {
    while (batch_next == batch_size && next < ray_ends_.size()) refill();
    if (batch_next == batch_size) return false;
    *w = batch[batch_next++];
    set(at_origin);
    return true;
  };
  auto visit = [&](std::uint64_t at) {
    assert(at < voxels);  // no walk leaves the box; the mask keeps memory safe regardless
    at &= voxels - 1;
    // Written only when new: most visits find their bit set, and a store on every visit would
    // chain each load to the store before it (consecutive voxels share words).
    std::uint64_t& word = seen[at >> 6];
    const std::uint64_t bit = std::uint64_t{1} << (at & 63);
    if ((word & bit) == 0) {
      word |= bit;
      marked[at >> 12] |= std::uint64_t{1} << ((at >> 6) & 63);
    }
  };
  DenseWalk w;
#if defined(__x86_64__)
  if (wide) {
    WideLanes lanes;
    bool origin_seen = false;
    while (true) {
      refill();
      if (batch_size > 0 && !origin_seen) {  // every walk's first voxel
        origin_seen = true;
        set(at_origin);
      }
      const bool last = next == ray_ends_.size();
      WalkWide(&lanes, batch, batch_size, last, seen, marked, voxels - 1);
      if (last) break;
    }
  } else
#endif
  {
#if defined(__SSE2__)
    // Two walks at once, each refilled with the next ray when it ends, then the last alone. The
    // voxels visited, hence the set of free voxels, do not depend on the order of the walks.
    DenseWalkPair pair;  // a value whose address is never taken: its state stays in registers
    int live = 0;
    if (start(&w)) {
      pair.Set(0, w);
      live = 1;
      if (start(&w)) {
        pair.Set(1, w);
        live = 3;
      }
    }
    while (live == 3) {
      const int more = pair.Advance();
      if (more & 1) visit(pair.at(0));
      if (more & 2) visit(pair.at(1));
      if (more == 3) continue;
      for (int i = 0; i < 2; ++i) {
        if (more & (1 << i)) continue;
        if (start(&w)) {
          pair.Set(i, w);
        } else {
          live &= ~(1 << i);
        }
      }
    }
    if (live != 0) {
      w = pair.Get(live == 1 ? 0 : 1);
      while (w.Advance()) visit(w.at);
    }
#else
    while (start(&w)) {
      while (w.Advance()) visit(w.at);
    }
#endif
  }

  // The updates, word by word through the marked ones (a word is one row of one block). Their
  // order does not matter: each voxel is updated once, and the tree's sync sorts the dirty voxels
  // (OccupancyMap::SyncTree). The box's blocks are looked up once each, through a table over the
  // box; the bitmap goes back to zero as it is read.
  for (const octomap::OcTreeKey& k : hits_) {
    const std::uint64_t at = index(k);
    seen[at >> 6] &= ~(std::uint64_t{1} << (at & 63));
  }
  const int b_lo[3] = {lo[0] >> kBlockShiftX, lo[1] >> kBlockShiftYZ, lo[2] >> kBlockShiftYZ};
  const int b_n[3] = {1 << (shift[0] - kBlockShiftX),
                      ((lo[1] + (1 << shift[1]) - 1) >> kBlockShiftYZ) - b_lo[1] + 1,
                      ((lo[2] + (1 << shift[2]) - 1) >> kBlockShiftYZ) - b_lo[2] + 1};
  box_blocks_.assign(static_cast<std::size_t>(b_n[0]) * b_n[1] * b_n[2], nullptr);
  auto box_block = [&](int k0, int k1, int k2) {
    VoxelBlock*& block =
        box_blocks_[static_cast<std::size_t>((k0 >> kBlockShiftX) - b_lo[0]) +
                    static_cast<std::size_t>(b_n[0]) *
                        (static_cast<std::size_t>((k1 >> kBlockShiftYZ) - b_lo[1]) +
                         static_cast<std::size_t>(b_n[1]) *
                             static_cast<std::size_t>((k2 >> kBlockShiftYZ) - b_lo[2]))];
    if (block == nullptr) {
      block = grid->FindOrCreate(octomap::OcTreeKey(static_cast<octomap::key_type>(k0),
                                                    static_cast<octomap::key_type>(k1),
                                                    static_cast<octomap::key_type>(k2)));
    }
    return block;
  };
  const int word_shift_z = shift[1] + shift[0] - kBlockShiftX;
  const std::uint64_t mask_wx = (std::uint64_t{1} << (shift[0] - kBlockShiftX)) - 1;
  const std::uint64_t mask_y = (std::uint64_t{1} << shift[1]) - 1;
  const float update = c.miss_log;
  for (std::size_t m = 0; m < (words + 63) / 64; ++m) {
    for (std::uint64_t mw = marked[m]; mw != 0; mw &= mw - 1) {
      const std::size_t wi = 64 * m + static_cast<std::size_t>(__builtin_ctzll(mw));
      std::uint64_t bits = seen[wi];
      seen[wi] = 0;
      if (bits == 0) continue;
      const int bx = b_lo[0] + static_cast<int>(wi & mask_wx);
      const int k1 = lo[1] + static_cast<int>((wi >> (shift[0] - kBlockShiftX)) & mask_y);
      const int k2 = lo[2] + static_cast<int>(wi >> word_shift_z);
      VoxelBlock* const block = box_block(bx << kBlockShiftX, k1, k2);
      const int row = (k1 & 7) | ((k2 & 7) << 3);
      const auto r = static_cast<std::size_t>(row);
      // updateNode's early abort at the clamp, for the whole row at once (UpdateVoxel's own).
      bits &= ~(block->known[r] &
                ((update >= 0 ? block->at_max[r] : 0) | (update <= 0 ? block->at_min[r] : 0)));
      bool changed = false;
#if defined(__x86_64__)
      if (wide) {
        if (bits != 0) {
          UpdateRowWide(c, block, row, bits, update);
          *updated += static_cast<std::size_t>(__builtin_popcountll(bits));
          changed = true;
        }
        bits = 0;
      }
#endif
      for (; bits != 0; bits &= bits - 1) {
        if (UpdateVoxel(c, block, row, __builtin_ctzll(bits), update)) {
          changed = true;
          ++*updated;
        }
      }
      if (changed) grid->ListDirty(block);
    }
    marked[m] = 0;
  }
  for (const octomap::OcTreeKey& k : hits_)
    UpdateHit(c, box_block(k[0], k[1], k[2]), k, grid, updated);
  return true;
}

}  // namespace dwa3d::map_internal
