#include "clearance_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "dwa3d/global/global_planner.h"

namespace dwa3d::internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// "No obstacle" as a large finite squared distance keeps the parabola arithmetic finite.
constexpr double kFar = 1e12;

// 1D squared distance transform (Felzenszwalb & Huttenlocher 2012): f in, result in f.
void Edt1d(std::vector<double>& f, std::vector<double>& d, std::vector<int>& v,
           std::vector<double>& z) {
  const int n = static_cast<int>(f.size());
  auto F = [&f](int i) { return f[static_cast<size_t>(i)]; };
  auto V = [&v](int i) -> int& { return v[static_cast<size_t>(i)]; };
  auto Z = [&z](int i) -> double& { return z[static_cast<size_t>(i)]; };
  int k = 0;
  V(0) = 0;
  Z(0) = -kInf;
  Z(1) = kInf;
  for (int q = 1; q < n; ++q) {
    double s = ((F(q) + q * q) - (F(V(k)) + V(k) * V(k))) / (2.0 * (q - V(k)));
    while (s <= Z(k)) {
      --k;
      s = ((F(q) + q * q) - (F(V(k)) + V(k) * V(k))) / (2.0 * (q - V(k)));
    }
    ++k;
    V(k) = q;
    Z(k) = s;
    Z(k + 1) = kInf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (Z(k + 1) < q) ++k;
    d[static_cast<size_t>(q)] = (q - V(k)) * (q - V(k)) + F(V(k));
  }
  f.swap(d);
}

}  // namespace

ClearanceGrid::ClearanceGrid(const OccupancyMap& map, const Eigen::AlignedBox3d& bounds_W,
                             double pad_m, bool unknown_is_obstacle,
                             const Eigen::AlignedBox3d* window_W)
    : res_(map.resolution()) {
  // Align cells with OctoMap's voxels: voxel k spans [k res, (k + 1) res).
  const Eigen::Vector3d lo = ((bounds_W.min().array() - pad_m) / res_).floor() * res_;
  const Eigen::Vector3d hi = ((bounds_W.max().array() + pad_m) / res_).ceil() * res_;
  origin_W_ = lo;
  // Counted in double first: a cast of a huge or non-finite count to int is undefined.
  const Eigen::Array3d cells = ((hi - lo) / res_).array().round().max(1.0);
  if (!cells.allFinite() || cells.prod() > kMaxGridCells) {
    throw std::invalid_argument("the planning bounds span too many grid cells at this resolution");
  }
  n_ = cells.cast<int>();
  wn_ = n_;
  if (window_W != nullptr) {
    // The window's cells on this lattice, one more on each side, within the grid.
    const Eigen::Array3d a = ((window_W->min() - origin_W_) / res_).array().floor() - 1.0;
    const Eigen::Array3d b = ((window_W->max() - origin_W_) / res_).array().floor() + 1.0;
    const Eigen::Array3d lo_c = a.max(0.0), hi_c = b.min(n_.cast<double>().array() - 1.0);
    if (!lo_c.allFinite() || !hi_c.allFinite() || (hi_c < lo_c).any()) {
      wn_.setZero();
    } else {
      w0_ = lo_c.cast<int>();
      wn_ = (hi_c - lo_c + 1.0).cast<int>();
    }
  }
  const std::size_t total = static_cast<std::size_t>(wn_.x()) * static_cast<std::size_t>(wn_.y()) *
                            static_cast<std::size_t>(wn_.z());
  if (total == 0) return;
  blocked_.assign(total, 0);
  HugeVector<double> sq(total, kFar);
  // Cell (x, y, z) is OctoMap's voxel key0 + (x, y, z): its centre lies half a cell inside it, far
  // from rounding. Where the corners confirm that, the blocked voxels come as one bitset from the
  // map (OccupancyMap::BlockedBits, x fastest, as index()); else, at the tree's edges, cell by
  // cell.
  const auto centre = [&](const Eigen::Vector3i& c) -> Eigen::Vector3d {
    return origin_W_ + (c.cast<double>().array() + 0.5).matrix() * res_;
  };
  octomap::OcTreeKey key0, key1;
  bool keyed = map.KeyOf(centre(w0_), &key0) &&
               map.KeyOf(centre(w0_ + wn_ - Eigen::Vector3i::Ones()), &key1);
  for (int i = 0; i < 3 && keyed; ++i) keyed = key1[i] - key0[i] == wn_[i] - 1;
  if (keyed) {
    std::vector<std::uint64_t> bits;
    map.BlockedBits(key0, {wn_.x(), wn_.y(), wn_.z()}, unknown_is_obstacle, &bits);
    for (std::size_t i = 0; i < total; ++i) {
      if ((bits[i >> 6] >> (i & 63)) & 1u) {
        blocked_[i] = 1;
        sq[i] = 0.0;
      }
    }
  } else {
    for (int z = w0_.z(); z < w0_.z() + wn_.z(); ++z) {
      for (int y = w0_.y(); y < w0_.y() + wn_.y(); ++y) {
        for (int x = w0_.x(); x < w0_.x() + wn_.x(); ++x) {
          const Occupancy o = map.occupancy(centre({x, y, z}));
          const bool b =
              o == Occupancy::kOccupied || (unknown_is_obstacle && o == Occupancy::kUnknown);
          const std::size_t i = index({x, y, z});
          blocked_[i] = b ? 1 : 0;
          if (b) sq[i] = 0.0;
        }
      }
    }
  }
  // Separable transform along x, then y, then z.
  const int longest = wn_.maxCoeff();
  std::vector<double> f(static_cast<size_t>(longest)), d(static_cast<size_t>(longest)),
      z(static_cast<size_t>(longest) + 1);
  std::vector<int> v(static_cast<size_t>(longest));
  for (int axis = 0; axis < 3; ++axis) {
    const int len = wn_[axis];
    f.resize(static_cast<size_t>(len));
    d.resize(static_cast<size_t>(len));
    // The lines in memory order (the inner loop on the lower of the other two axes), so that
    // neighbouring lines share cache lines; each line's transform is independent of the order.
    const int a1 = axis == 0 ? 1 : 0, a2 = axis == 2 ? 1 : 2;
    const std::size_t stride[3] = {1, static_cast<std::size_t>(wn_.x()),
                                   static_cast<std::size_t>(wn_.x()) * wn_.y()};
    for (int j = 0; j < wn_[a2]; ++j) {
      for (int i = 0; i < wn_[a1]; ++i) {
        double* line = sq.data() + static_cast<std::size_t>(i) * stride[a1] +
                       static_cast<std::size_t>(j) * stride[a2];
        const std::size_t step = stride[axis];
        // A line of one value, all obstacle (0) or none (kFar), transforms to itself: skipped.
        bool uniform = line[0] == 0.0 || line[0] == kFar;
        for (int q = 0; q < len; ++q) {
          const double value = line[static_cast<std::size_t>(q) * step];
          f[static_cast<size_t>(q)] = value;
          uniform = uniform && value == line[0];
        }
        if (uniform) continue;
        Edt1d(f, d, v, z);
        for (int q = 0; q < len; ++q)
          line[static_cast<std::size_t>(q) * step] = f[static_cast<size_t>(q)];
      }
    }
  }
  clearance_m_.resize(total);
  for (std::size_t i = 0; i < total; ++i) {
    clearance_m_[i] = sq[i] >= 0.5 * kFar ? std::numeric_limits<float>::infinity()
                                          : static_cast<float>(std::sqrt(sq[i]) * res_);
  }
}

bool ClearanceGrid::CellOf(const Eigen::Vector3d& p_W, Eigen::Vector3i* c) const {
  if (!p_W.allFinite()) return false;
  const Eigen::Vector3d f = ((p_W - origin_W_) / res_).array().floor();
  if ((f.array() < 0).any() || (f.array() >= n_.cast<double>().array()).any()) return false;
  *c = f.cast<int>();
  return (c->array() >= w0_.array()).all() && (c->array() < (w0_ + wn_).array()).all();
}

bool ClearanceGrid::inside(const Eigen::Vector3d& p_W) const {
  Eigen::Vector3i c;
  return CellOf(p_W, &c);
}

bool ClearanceGrid::blocked(const Eigen::Vector3d& p_W) const {
  Eigen::Vector3i c;
  return !CellOf(p_W, &c) || blocked_[index(c)] != 0;
}

double ClearanceGrid::clearance(const Eigen::Vector3d& p_W) const {
  Eigen::Vector3i c;
  if (!CellOf(p_W, &c)) return 0.0;
  return clearance_m_[index(c)];
}

bool ClearanceGrid::SphereClear(const Eigen::Vector3d& p_W, double radius_m) const {
  const double half_diag = 0.5 * std::sqrt(3.0) * res_;
  return clearance(p_W) >= radius_m + half_diag;
}

bool ClearanceGrid::SweptSphereClear(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W,
                                     double radius_m) const {
  const double len = (b_W - a_W).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(len / (0.25 * res_))));
  const double spacing = len / steps;
  const double margin = radius_m + 0.5 * std::sqrt(3.0) * res_ + 0.5 * spacing;
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector3d p = a_W + (b_W - a_W) * (static_cast<double>(i) / steps);
    if (clearance(p) < margin) return false;
  }
  return true;
}

bool ClearanceGrid::LineOfSight(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) const {
  Eigen::Vector3i c, end;
  if (!CellOf(a_W, &c) || !CellOf(b_W, &end)) return false;
  const Eigen::Vector3d d = b_W - a_W;
  int step[3];
  double t_max[3], t_delta[3];
  for (int i = 0; i < 3; ++i) {
    const double lo = origin_W_[i] + c[i] * res_;
    if (d[i] > 0) {
      step[i] = 1;
      t_max[i] = (lo + res_ - a_W[i]) / d[i];
      t_delta[i] = res_ / d[i];
    } else if (d[i] < 0) {
      step[i] = -1;
      t_max[i] = (lo - a_W[i]) / d[i];
      t_delta[i] = -res_ / d[i];
    } else {
      step[i] = 0;
      t_max[i] = t_delta[i] = kInf;
    }
  }
  // t runs from 0 (a) to 1 (b); visit every cell the segment touches.
  for (int guard = 0; guard < 3 * (n_.sum() + 3); ++guard) {
    if (blocked_[index(c)]) return false;
    if (c == end) return true;
    const int dim =
        t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    if (t_max[dim] > 1.0) return true;
    c[dim] += step[dim];
    if (c[dim] < w0_[dim] || c[dim] >= w0_[dim] + wn_[dim]) return false;  // the grid's edge
    t_max[dim] += t_delta[dim];
  }
  return true;
}

}  // namespace dwa3d::internal
