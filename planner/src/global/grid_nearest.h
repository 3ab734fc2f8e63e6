// Exact nearest neighbours of points in R^3 on a uniform grid of buckets: the answers of OMPL's
// default for RRT* (NearestNeighborsGNATNoThreadSafety), found by visiting only the buckets that
// can hold them, or, for a k of an eighth of the points or more (RRT*'s k_rrt ln n is a sixth of
// a tree of 3 000 vertices, and more of a smaller one), from every point's distance at once.
// Private to the planner (global_planner.cc).
//
// T is a pointer to anything with a `state` member that is an ompl::base::State* of a
// RealVectorStateSpace of dimension 3 (RRT*'s Motion*). Distances are computed as
// RealVectorStateSpace::distance computes them, term by term, so every comparison is the one
// GNAT makes. Results are sorted by distance; equal distances by the order of insertion. GNAT
// orders those by where its tree stores the points, so within a tie (points on points: RRT*'s
// goal samples) the order, and where k cuts the tie which of it are returned, may differ.
//
// Thread safety: none (queries reuse scratch space), as GNATNoThreadSafety.
#pragma once

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/util/Exception.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "cpu.h"

namespace dwa3d::internal {

// RealVectorStateSpace::distance between two states of a 3D space, operation for operation.
inline double RealVectorDistance3(const double* a, const double* b) {
  double dist = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double diff = a[i] - b[i];
    dist += diff * diff;
  }
  return std::sqrt(dist);
}

// Sorts `v` as std::sort does, by (distance, index); `scratch` is working space. RRT*'s k
// (hundreds of neighbours) makes the comparisons' mispredictions most of a query: above 64 entries,
// a stable radix sort on the distances' bits (which order as distances >= 0 do), skipping the
// bytes that every entry shares, then each run of equal distances by index.
inline void SortByDistance(std::vector<std::pair<double, int>>* v,
                           std::vector<std::pair<double, int>>* scratch) {
  const std::size_t n = v->size();
  if (n < 64) {
    std::sort(v->begin(), v->end());
    return;
  }
  std::array<std::array<std::uint32_t, 256>, 8> count{};
  for (const auto& [d, index] : *v) {
    if (!(d >= 0.0)) {  // NaN or negative (never a distance): the comparison sort's order
      std::sort(v->begin(), v->end());
      return;
    }
    const auto key = std::bit_cast<std::uint64_t>(d);
    for (int b = 0; b < 8; ++b) ++count[b][(key >> (8 * b)) & 0xFF];
  }
  scratch->resize(n);
  const auto first = std::bit_cast<std::uint64_t>(v->front().first);
  std::vector<std::pair<double, int>>* from = v;
  std::vector<std::pair<double, int>>* to = scratch;
  for (int b = 0; b < 8; ++b) {
    std::array<std::uint32_t, 256>& c = count[b];
    if (c[(first >> (8 * b)) & 0xFF] == n) continue;  // every key has this byte
    std::uint32_t sum = 0;
    for (std::uint32_t& x : c) sum += std::exchange(x, sum);
    for (const auto& e : *from) {
      (*to)[c[(std::bit_cast<std::uint64_t>(e.first) >> (8 * b)) & 0xFF]++] = e;
    }
    std::swap(from, to);
  }
  if (from != v) v->swap(*scratch);
  for (std::size_t i = 0; i + 1 < n;) {
    std::size_t j = i + 1;
    while (j < n && (*v)[j].first == (*v)[i].first) ++j;
    if (j - i > 1) {
      std::sort(v->begin() + static_cast<std::ptrdiff_t>(i),
                v->begin() + static_cast<std::ptrdiff_t>(j));
    }
    i = j;
  }
}

template <typename T>
class GridNearestNeighbors : public ompl::NearestNeighbors<T> {
 public:
  // Buckets cover `bounds_W` (points outside it go to the nearest edge bucket, still exact).
  explicit GridNearestNeighbors(const Eigen::AlignedBox3d& bounds_W)
      : lo_(bounds_W.min()), extent_((bounds_W.max() - bounds_W.min()).cwiseMax(1e-9)) {
    Rebuild(kMinCapacity);
  }

  bool reportsSortedResults() const override { return true; }
  void clear() override {
    points_.clear();
    for (auto& c : coords_) c.clear();
    Rebuild(kMinCapacity);
  }
  void add(const T& data) override {
    Point p;
    const double* v = Coords(data);
    p.x = {v[0], v[1], v[2]};
    p.data = data;
    points_.push_back(p);
    for (int i = 0; i < 3; ++i) coords_[i].push_back(v[i]);
    if (points_.size() > capacity_) {
      Rebuild(2 * capacity_);
    } else {
      Link(static_cast<int>(points_.size()) - 1);
    }
  }
  bool remove(const T& data) override {
    for (std::size_t i = 0; i < points_.size(); ++i) {
      if (points_[i].data != data) continue;
      points_.erase(points_.begin() + static_cast<std::ptrdiff_t>(i));
      for (auto& c : coords_) c.erase(c.begin() + static_cast<std::ptrdiff_t>(i));
      Rebuild(capacity_);
      return true;
    }
    return false;
  }
  T nearest(const T& data) const override {
    if (points_.empty()) {
      throw ompl::Exception("No elements found in nearest neighbors data structure");
    }
    SearchK(Coords(data), 1);
    return points_[near_.front().second].data;
  }
  void nearestK(const T& data, std::size_t k, std::vector<T>& nbh) const override {
    nbh.clear();
    if (k == 0 || points_.empty()) return;
    // RRT*'s k (k_rrt ln n) is a sixth of a 3 000-vertex tree or more: every point at once.
    if (search_all && 8 * k >= points_.size() && SearchAll(Coords(data), k)) {
      nbh.reserve(near_.size());
      for (const auto& [d, index] : near_) nbh.push_back(points_[index].data);
      return;
    }
    SearchK(Coords(data), k);
    Sorted(nbh);
  }
  void nearestR(const T& data, double radius, std::vector<T>& nbh) const override {
    nbh.clear();
    if (points_.empty()) return;
    const double* q = Coords(data);
    near_.clear();
    // Every bucket that holds a point within radius (cells taken as below, with the margin).
    std::array<int, 3> lo, hi;
    for (int i = 0; i < 3; ++i) {
      lo[i] = CellOf(q[i] - radius - kMargin, i);
      hi[i] = CellOf(q[i] + radius + kMargin, i);
    }
    for (int x = lo[0]; x <= hi[0]; ++x) {
      for (int y = lo[1]; y <= hi[1]; ++y) {
        for (int z = lo[2]; z <= hi[2]; ++z) {
          ForEachIn(x, y, z, [&](int i) {
            const double d = Distance(q, points_[i].x.data());
            if (d <= radius) near_.emplace_back(d, i);
          });
        }
      }
    }
    Sorted(nbh);
  }
  std::size_t size() const override { return points_.size(); }
  // k-nearest queries for a k of at least an eighth of the points take SearchAll; tests turn it
  // off to compare it with the shells' search (the same answers, ties in the same order).
  bool search_all = true;
  // SearchAll eight points at a time in AVX-512 registers where the CPU has them; tests turn it
  // off to compare the two (the same answers).
  bool wide = true;
  void list(std::vector<T>& data) const override {
    data.clear();
    data.reserve(points_.size());
    for (const Point& p : points_) data.push_back(p.data);
  }

 private:
  struct Point {
    std::array<double, 3> x;
    T data;
    int next = -1;  // the next point in the same bucket
  };
  static constexpr std::size_t kMinCapacity = 256;
  // Slack for rounding in bucket assignment and the bound below: far above the error of either
  // (coordinates of at most 10^4 m, 2^-52 relative), far below any distance that matters.
  static constexpr double kMargin = 1e-6;

  static const double* Coords(const T& data) {
    return data->state->template as<ompl::base::RealVectorStateSpace::StateType>()->values;
  }
  static double Distance(const double* a, const double* b) { return RealVectorDistance3(a, b); }

  int CellOf(double v, int axis) const {
    const double f = std::floor((v - lo_[axis]) * inv_cell_[axis]);
    if (!(f >= 0.0)) return 0;  // below, or NaN
    return f >= dims_[axis] - 1 ? dims_[axis] - 1 : static_cast<int>(f);
  }
  std::size_t Cell(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0] + x;
  }
  // Calls visit(index) for every point in bucket (x, y, z).
  template <class Visit>
  void ForEachIn(int x, int y, int z, Visit&& visit) const {
    for (int i = head_[Cell(x, y, z)]; i >= 0; i = points_[i].next) visit(i);
  }
  void Link(int index) {
    Point& p = points_[index];
    int& head = head_[Cell(CellOf(p.x[0], 0), CellOf(p.x[1], 1), CellOf(p.x[2], 2))];
    p.next = head;
    head = index;
  }
  // About two points per bucket at `capacity` points, the buckets as near cubes as the bounds
  // allow. Deterministic: the same points in the same order give the same buckets.
  void Rebuild(std::size_t capacity) {
    capacity_ = capacity;
    const double buckets = 0.5 * static_cast<double>(capacity);
    double side = std::cbrt(extent_.prod() / buckets);
    auto count = [&] {
      double n = 1.0;
      for (int i = 0; i < 3; ++i) n *= std::ceil(extent_[i] / side);
      return n;
    };
    while (count() > 4.0 * buckets) side *= 1.25;  // a flat box: its thin axis gets one bucket
    for (int i = 0; i < 3; ++i) {
      dims_[i] = static_cast<int>(std::ceil(extent_[i] / side));
      inv_cell_[i] = dims_[i] / extent_[i];
      cell_[i] = extent_[i] / dims_[i];
    }
    head_.assign(static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2], -1);
    for (int i = 0; i < static_cast<int>(points_.size()); ++i) Link(i);
  }

  // Calls visit(index) for every point in the buckets at Chebyshev distance r from c.
  template <class Visit>
  void VisitShell(const std::array<int, 3>& c, int r, Visit&& visit) const {
    const int x0 = std::max(c[0] - r, 0), x1 = std::min(c[0] + r, dims_[0] - 1);
    const int y0 = std::max(c[1] - r, 0), y1 = std::min(c[1] + r, dims_[1] - 1);
    const int z0 = std::max(c[2] - r, 0), z1 = std::min(c[2] + r, dims_[2] - 1);
    auto bucket = [&](int x, int y, int z) { ForEachIn(x, y, z, visit); };
    for (int x = x0; x <= x1; ++x) {
      for (int y = y0; y <= y1; ++y) {
        if (std::abs(x - c[0]) == r || std::abs(y - c[1]) == r) {
          for (int z = z0; z <= z1; ++z) bucket(x, y, z);
        } else {  // inside the shell's xy square: only its top and bottom (r >= 1)
          if (c[2] - r >= 0) bucket(x, y, c[2] - r);
          if (c[2] + r < dims_[2]) bucket(x, y, c[2] + r);
        }
      }
    }
  }
  // A lower bound on the distance from q to any point outside the buckets within Chebyshev
  // distance r of c: the nearest face of that block that has buckets beyond it (less the
  // margin); infinity when the block covers the grid.
  double Beyond(const double* q, const std::array<int, 3>& c, int r) const {
    double bound = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
      if (c[i] - r > 0) bound = std::min(bound, q[i] - (lo_[i] + (c[i] - r) * cell_[i]));
      if (c[i] + r < dims_[i] - 1) {
        bound = std::min(bound, lo_[i] + (c[i] + r + 1) * cell_[i] - q[i]);
      }
    }
    return bound - kMargin;
  }
  // Leaves in near_ the k nearest points to q (all when there are fewer), unordered: shell by
  // shell outwards from q's bucket, keeping the k nearest so far, until no bucket left can hold
  // a nearer one.
  void SearchK(const double* q, std::size_t k) const {
    std::array<int, 3> c;
    for (int i = 0; i < 3; ++i) c[i] = CellOf(q[i], i);
    near_.clear();
    const int max_r =
        std::max({c[0], dims_[0] - 1 - c[0], c[1], dims_[1] - 1 - c[1], c[2], dims_[2] - 1 - c[2]});
    for (int r = 0; r <= max_r; ++r) {
      VisitShell(c, r, [&](int i) { near_.emplace_back(Distance(q, points_[i].x.data()), i); });
      if (near_.size() < k) continue;
      KeepNearest(k);
      if (near_[k - 1].first < Beyond(q, c, r)) return;
    }
    if (near_.size() > k) KeepNearest(k);
  }
  // Leaves in near_ the k nearest points to q sorted by (distance, insertion index), from every
  // point's distance: bucketed linearly over [min, max] distance (a monotone map, so every pair
  // in a lower bucket is smaller), the buckets up to the one that holds the k-th spread in bucket
  // order (by index within one), then sorted by insertion (nearly sorted already) and cut to k.
  // False, with near_ undefined, where a distance is NaN or infinite (the shells' path then).
  bool SearchAll(const double* q, std::size_t k) const {
#if defined(__x86_64__)
    if (wide && Avx512fSupported()) return SearchAllWide(q, k);
#endif
    const std::size_t n = points_.size();
    dist_.resize(n);
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
    std::size_t i = 0;
#if defined(__SSE2__)
    // Two at a time: Distance's operations in its order, lane by lane (IEEE in every lane).
    {
      const __m128d q0 = _mm_set1_pd(q[0]), q1 = _mm_set1_pd(q[1]), q2 = _mm_set1_pd(q[2]);
      __m128d vlo = _mm_set1_pd(lo), vhi = _mm_set1_pd(hi), bad = _mm_setzero_pd();
      const __m128d max = _mm_set1_pd(std::numeric_limits<double>::max());
      for (; i + 2 <= n; i += 2) {
        const __m128d d0 = _mm_sub_pd(q0, _mm_loadu_pd(coords_[0].data() + i));
        const __m128d d1 = _mm_sub_pd(q1, _mm_loadu_pd(coords_[1].data() + i));
        const __m128d d2 = _mm_sub_pd(q2, _mm_loadu_pd(coords_[2].data() + i));
        const __m128d d = _mm_sqrt_pd(
            _mm_add_pd(_mm_add_pd(_mm_mul_pd(d0, d0), _mm_mul_pd(d1, d1)), _mm_mul_pd(d2, d2)));
        _mm_storeu_pd(dist_.data() + i, d);
        bad = _mm_or_pd(bad, _mm_cmpnle_pd(d, max));  // NaN or infinite
        vlo = _mm_min_pd(vlo, d);
        vhi = _mm_max_pd(vhi, d);
      }
      if (_mm_movemask_pd(bad) != 0) return false;
      alignas(16) double l[2], h[2];
      _mm_store_pd(l, vlo);
      _mm_store_pd(h, vhi);
      lo = std::min(l[0], l[1]);
      hi = std::max(h[0], h[1]);
    }
#endif
    for (; i < n; ++i) {
      const double d = Distance(q, points_[i].x.data());
      if (!(d <= std::numeric_limits<double>::max())) return false;  // NaN or infinite
      dist_[i] = d;
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    const Buckets bk = MakeBuckets(n, lo, hi);
    if (!std::isfinite(bk.scale)) return false;  // a range too small to divide by
    bucket_.resize(n);
    start_.assign(bk.count + 1, 0);
    for (std::size_t j = 0; j < n; ++j) {
      const double b = (dist_[j] - lo) * bk.scale;
      const auto bj = static_cast<std::uint32_t>(b >= bk.top ? bk.top : b);
      bucket_[j] = bj;
      ++start_[bj + 1];
    }
    const Kept kept_buckets = KeepBuckets(bk.count, k);
    const std::size_t last = kept_buckets.last, total = kept_buckets.total;
    near_.resize(total);
    for (std::size_t j = 0; j < n; ++j) {
      const std::uint32_t b = bucket_[j];
      if (b <= last) near_[start_[b]++] = {dist_[j], static_cast<int>(j)};
    }
    SortKept(kept_buckets, k);
    return true;
  }
#if defined(__x86_64__)
  // SearchAll in AVX-512 registers, eight points at a time: the same distances (Distance's
  // operations lane by lane; this header's includer is built without contraction), the same
  // buckets, and only the points of the buckets kept spread in bucket order. The same near_.
  __attribute__((target("avx512f"))) bool SearchAllWide(const double* q, std::size_t k) const {
    const std::size_t n = points_.size();
    dist_.resize(n + 8);
    bucket_.resize(n + 8);
    double* const dist = dist_.data();
    const double* const x = coords_[0].data();
    const double* const y = coords_[1].data();
    const double* const z = coords_[2].data();
    const __m512d q0 = _mm512_set1_pd(q[0]), q1 = _mm512_set1_pd(q[1]), q2 = _mm512_set1_pd(q[2]);
    const __m512d max = _mm512_set1_pd(std::numeric_limits<double>::max());
    __m512d vlo = _mm512_set1_pd(std::numeric_limits<double>::infinity());
    __m512d vhi = _mm512_setzero_pd();
    __mmask8 bad = 0;
    // The lanes of points [i, i + 8) that exist.
    auto lanes = [n](std::size_t i) {
      return static_cast<__mmask8>(n - i >= 8 ? 0xFF : (1u << (n - i)) - 1);
    };
    for (std::size_t i = 0; i < n; i += 8) {
      const __mmask8 m = lanes(i);
      const __m512d d0 = _mm512_sub_pd(q0, _mm512_maskz_loadu_pd(m, x + i));
      const __m512d d1 = _mm512_sub_pd(q1, _mm512_maskz_loadu_pd(m, y + i));
      const __m512d d2 = _mm512_sub_pd(q2, _mm512_maskz_loadu_pd(m, z + i));
      const __m512d d = _mm512_maskz_sqrt_pd(
          0xFF, _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(d0, d0), _mm512_mul_pd(d1, d1)),
                              _mm512_mul_pd(d2, d2)));
      _mm512_storeu_pd(dist + i, d);
      bad |= static_cast<__mmask8>(m & _mm512_cmp_pd_mask(d, max, _CMP_NLE_UQ));
      vlo = _mm512_mask_min_pd(vlo, m, vlo, d);
      vhi = _mm512_mask_max_pd(vhi, m, vhi, d);
    }
    if (bad != 0) return false;  // NaN or infinite: the shells' path
    alignas(64) double l[8], h[8];
    _mm512_store_pd(l, vlo);
    _mm512_store_pd(h, vhi);
    const double lo = *std::min_element(l, l + 8), hi = *std::max_element(h, h + 8);
    const Buckets bk = MakeBuckets(n, lo, hi);
    if (!std::isfinite(bk.scale)) return false;  // a range too small to divide by
    std::uint32_t* const bucket = bucket_.data();
    const __m512d vlo_b = _mm512_set1_pd(lo), vscale = _mm512_set1_pd(bk.scale),
                  vtop = _mm512_set1_pd(bk.top);
    for (std::size_t i = 0; i < n; i += 8) {
      const __m512d b = _mm512_mul_pd(_mm512_sub_pd(_mm512_loadu_pd(dist + i), vlo_b), vscale);
      const __m512d capped = _mm512_mask_mov_pd(b, _mm512_cmp_pd_mask(b, vtop, _CMP_GE_OQ), vtop);
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(bucket + i),
                          _mm512_maskz_cvttpd_epu32(0xFF, capped));
    }
    start_.assign(bk.count + 1, 0);
    for (std::size_t j = 0; j < n; ++j) ++start_[bucket[j] + 1];
    const Kept kept_buckets = KeepBuckets(bk.count, k);
    const std::size_t last = kept_buckets.last, total = kept_buckets.total;
    // The points of the buckets kept, in order (compressed eight at a time), then spread.
    kept_.resize(total + 16);
    std::uint32_t* const kept = kept_.data();
    std::size_t n_kept = 0;
    const __m256i vlast = _mm256_set1_epi32(static_cast<int>(last));
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    for (std::size_t i = 0; i < n; i += 8) {
      const __m256i b = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(bucket + i));
      // b <= last, unsigned (both below 2^31): not (b > last).
      const auto in = static_cast<__mmask8>(
          lanes(i) & ~_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(b, vlast))));
      const __m512i idx =
          _mm512_castsi256_si512(_mm256_add_epi32(lane, _mm256_set1_epi32(static_cast<int>(i))));
      _mm512_mask_compressstoreu_epi32(kept + n_kept, static_cast<__mmask16>(in), idx);
      n_kept += static_cast<std::size_t>(__builtin_popcount(in));
    }
    near_.resize(total);
    for (std::size_t j = 0; j < n_kept; ++j) {
      const std::uint32_t p = kept[j];
      near_[start_[bucket[p]]++] = {dist[p], static_cast<int>(p)};
    }
    SortKept(kept_buckets, k);
    return true;
  }
#endif
  // SearchAll's buckets: `count` of them (a power of two, at least the points' number), linear
  // over [lo, hi] distance at `scale` buckets a metre, the last one, `top`, taking what rounds
  // past it. Not finite where the range is too small to divide by.
  struct Buckets {
    std::size_t count;
    double scale, top;
  };
  static Buckets MakeBuckets(std::size_t n, double lo, double hi) {
    Buckets b{64, 0.0, 0.0};
    while (b.count < n) b.count *= 2;
    b.scale = hi > lo ? static_cast<double>(b.count) / (hi - lo) : 0.0;
    b.top = static_cast<double>(b.count - 1);
    return b;
  }
  // SearchAll's buckets kept: [0, last], `total` points, at most `crowded` in one of them.
  struct Kept {
    std::size_t last, total, crowded;
  };
  // From start_[b + 1] = bucket b's count: the buckets up to the one that holds the k-th point,
  // and start_[b] turned into bucket b's first place (for b <= last).
  Kept KeepBuckets(std::size_t buckets, std::size_t k) const {
    Kept kept{0, start_[1], start_[1]};
    while (kept.total < k && kept.last + 1 < buckets) {
      kept.total += start_[++kept.last + 1];
      kept.crowded = std::max(kept.crowded, start_[kept.last + 1]);
    }
    for (std::size_t b = 1; b <= kept.last + 1; ++b) start_[b] += start_[b - 1];
    return kept;
  }
  // near_, spread in bucket order (by index within a bucket), sorted by (distance, index) and cut
  // to k: an insertion sort (nearly sorted already), or std::sort where a bucket is crowded
  // (distances bunched against the range's outlier: no quadratic sort).
  void SortKept(const Kept& kept, std::size_t k) const {
    if (kept.crowded > 64) {
      std::sort(near_.begin(), near_.end());
    } else {
      for (std::size_t j = 1; j < kept.total; ++j) {
        const std::pair<double, int> e = near_[j];
        std::size_t m = j;
        for (; m > 0 && e < near_[m - 1]; --m) near_[m] = near_[m - 1];
        near_[m] = e;
      }
    }
    near_.resize(std::min(k, kept.total));
  }
  // Keeps the k smallest (distance, insertion index) pairs, the largest of them last.
  void KeepNearest(std::size_t k) const {
    std::nth_element(near_.begin(), near_.begin() + static_cast<std::ptrdiff_t>(k - 1),
                     near_.end());
    near_.resize(k);
  }
  void Sorted(std::vector<T>& nbh) const {
    SortByDistance(&near_, &radix_);
    nbh.reserve(near_.size());
    for (const auto& [d, index] : near_) nbh.push_back(points_[index].data);
  }
  Eigen::Vector3d lo_, extent_;
  std::array<int, 3> dims_{1, 1, 1};
  std::array<double, 3> inv_cell_{}, cell_{};
  std::size_t capacity_ = 0;
  std::vector<Point> points_;
  std::vector<int> head_;  // the last point added to each bucket, or -1
  mutable std::vector<std::pair<double, int>> near_;
  mutable std::vector<std::pair<double, int>> radix_;  // SortByDistance's scratch
  std::array<std::vector<double>, 3> coords_;  // points_' coordinates by axis, for SearchAll
  mutable std::vector<double> dist_;           // SearchAll's scratch
  mutable std::vector<std::uint32_t> bucket_;
  mutable std::vector<std::uint32_t> kept_;  // SearchAllWide: the indices of the buckets kept
  mutable std::vector<std::size_t> start_;
};

}  // namespace dwa3d::internal
