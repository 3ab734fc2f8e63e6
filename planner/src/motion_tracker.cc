#include "dwa3d/map/motion_tracker.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace dwa3d {
namespace {

constexpr double kTrackLost_s = 0.35;  // a track unseen for longer ends (three scans at 10 Hz)

bool KeyLess(const octomap::OcTreeKey& a, const octomap::OcTreeKey& b) {
  return std::tie(a[0], a[1], a[2]) < std::tie(b[0], b[1], b[2]);  // InsertScan's order
}

bool LiveLess(const auto& a, const auto& b) { return KeyLess(a.key, b.key); }

int Root(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    int& p = parent[static_cast<std::size_t>(i)];
    p = parent[static_cast<std::size_t>(p)];
    i = p;
  }
  return i;
}

}  // namespace

MotionTracker::MotionTracker(double memory_s, double window_s, double min_speed_mps)
    : memory_s_(memory_s), window_s_(window_s), min_speed_mps_(min_speed_mps) {
  for (double v : {memory_s, window_s, min_speed_mps}) {
    if (!std::isfinite(v) || !(v > 0.0)) {
      throw std::invalid_argument(
          "MotionTracker: memory_s, window_s and min_speed_mps must be > 0");
    }
  }
}

std::vector<MotionTracker::Cluster> MotionTracker::Clusters(const OccupancyMap& map) const {
  // live_ is sorted by x key: a sweep along x finds every pair within the link distance.
  std::vector<octomap::OcTreeKey> keys;
  for (const Live& l : live_) {
    if (l.confirmed && !l.against_static) keys.push_back(l.key);
  }
  const int n = static_cast<int>(keys.size());
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  for (int i = 0; i < n; ++i) {
    const octomap::OcTreeKey& a = keys[static_cast<std::size_t>(i)];
    for (int j = i + 1; j < n; ++j) {
      const octomap::OcTreeKey& b = keys[static_cast<std::size_t>(j)];
      if (b[0] - a[0] > kLinkVoxels) break;
      if (std::abs(b[1] - a[1]) <= kLinkVoxels && std::abs(b[2] - a[2]) <= kLinkVoxels) {
        const int ra = Root(parent, i), rb = Root(parent, j);
        if (ra != rb) parent[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
      }
    }
  }
  // Members of each cluster in order of their first voxel (deterministic).
  std::vector<std::vector<octomap::OcTreeKey>> members;
  std::vector<int> index(static_cast<std::size_t>(n), -1);
  for (int i = 0; i < n; ++i) {
    const int r = Root(parent, i);
    int& m = index[static_cast<std::size_t>(r)];
    if (m < 0) {
      m = static_cast<int>(members.size());
      members.emplace_back();
    }
    members[static_cast<std::size_t>(m)].push_back(keys[static_cast<std::size_t>(i)]);
  }
  const double res = map.resolution();
  std::vector<Cluster> out;
  for (const std::vector<octomap::OcTreeKey>& keys_c : members) {
    if (static_cast<int>(keys_c.size()) < kMinVoxels) continue;
    std::vector<Eigen::Vector3d> c;
    for (const octomap::OcTreeKey& k : keys_c) c.push_back(map.CenterOf(k));
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double z_lo = c.front().z(), z_hi = z_lo;
    for (const Eigen::Vector3d& p : c) {
      sum += p;
      z_lo = std::min(z_lo, p.z());
      z_hi = std::max(z_hi, p.z());
    }
    const Eigen::Vector3d centroid = sum / static_cast<double>(c.size());
    double r2 = 0.0;
    for (const Eigen::Vector3d& p : c) r2 = std::max(r2, (p - centroid).head<2>().squaredNorm());
    // A voxel's centre plus its half diagonal in the horizontal plane.
    const double radius = std::sqrt(r2) + 0.5 * std::sqrt(2.0) * res;
    if (radius > kMaxRadius_m || z_hi - z_lo < (kMinHeightVoxels - 1) * res - 1e-9) continue;
    out.push_back({centroid, radius, z_lo - 0.5 * res, z_hi + 0.5 * res, keys_c});
  }
  return out;
}

bool MotionTracker::MovedInto(const octomap::OcTreeKey& key) const {
  return std::binary_search(live_.begin(), live_.end(), Live{key, 0.0}, LiveLess<Live, Live>);
}

bool MotionTracker::SlidesAlongStatic(const Cluster& c, const Eigen::Vector3d& v_W,
                                      const OccupancyMap& map) const {
  const Eigen::Vector3d back = -window_s_ * v_W;
  int static_behind = 0;
  for (const octomap::OcTreeKey& k : c.keys) {
    octomap::OcTreeKey b;
    if (!map.KeyOf(map.CenterOf(k) + back, &b)) continue;
    if (!MovedInto(b) && map.OccupancyAt(b) == Occupancy::kOccupied) ++static_behind;
  }
  return static_behind > kMaxStaticBehind * static_cast<double>(c.keys.size());
}

void MotionTracker::Update(double t_s, const std::vector<octomap::OcTreeKey>& hit_in_free,
                           const OccupancyMap& map) {
  if (!std::isfinite(t_s)) return;
  // The voxels moved into: kept while young and occupied. A voxel at the lower clamp takes three
  // hits to read occupied: a return that does not make it so within kTrackLost_s was noise.
  std::erase_if(live_, [&](Live& l) {
    const bool occupied = map.OccupancyAt(l.key) == Occupancy::kOccupied;
    if (!l.confirmed) {
      l.confirmed = occupied;
      return !occupied && t_s - l.t_s > kTrackLost_s;
    }
    return t_s - l.t_s > memory_s_ || !occupied;
  });
  const std::size_t kept = live_.size();
  for (const octomap::OcTreeKey& k : hit_in_free) {
    const auto end = live_.begin() + static_cast<std::ptrdiff_t>(kept);
    const auto it = std::lower_bound(
        live_.begin(), end, k,
        [](const Live& l, const octomap::OcTreeKey& key) { return KeyLess(l.key, key); });
    if (it != end && it->key == k) {
      it->t_s = t_s;
    } else {
      live_.push_back({k, t_s, map.OccupancyAt(k) == Occupancy::kOccupied});
    }
  }
  // The new voxels come in key order (InsertScan's): one merge keeps live_ sorted.
  std::inplace_merge(live_.begin(), live_.begin() + static_cast<std::ptrdiff_t>(kept), live_.end(),
                     LiveLess<Live, Live>);
  // A surface's own flicker (range noise, a new view of it) lies against it: a face neighbour
  // occupied and not moved into. Decided once, when the voxel first reads occupied.
  for (Live& l : live_) {
    if (!l.confirmed || l.checked) continue;
    l.checked = true;
    constexpr int kD[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (const auto& d : kD) {
      octomap::OcTreeKey n = l.key;
      for (int i = 0; i < 3; ++i) n[i] = static_cast<octomap::key_type>(n[i] + d[i]);
      if (!MovedInto(n) && map.OccupancyAt(n) == Occupancy::kOccupied) {
        l.against_static = true;
        break;
      }
    }
  }
  const std::vector<Cluster> clusters = Clusters(map);

  // Each cluster continues the track predicted nearest it (within the gate), nearest pairs first.
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const Track& tr = tracks_[i];
    const Eigen::Vector3d predicted = tr.history.back().p_W + tr.v_W * (t_s - tr.last_t_s);
    for (std::size_t j = 0; j < clusters.size(); ++j) {
      const double d = (clusters[j].centroid_W - predicted).head<2>().norm();
      if (d <= kGate_m) pairs.emplace_back(d, i, j);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> track_of(clusters.size(), -1);
  std::vector<bool> track_taken(tracks_.size(), false);
  for (const auto& [d, i, j] : pairs) {
    if (track_taken[i] || track_of[j] >= 0) continue;
    track_taken[i] = true;
    track_of[j] = static_cast<int>(i);
  }
  for (std::size_t j = 0; j < clusters.size(); ++j) {
    if (track_of[j] < 0) {
      track_of[j] = static_cast<int>(tracks_.size());
      tracks_.emplace_back();
      track_taken.push_back(true);
    }
    Track& tr = tracks_[static_cast<std::size_t>(track_of[j])];
    tr.history.push_back({t_s, clusters[j].centroid_W});
    tr.last_t_s = t_s;
    while (tr.history.front().t_s < t_s - window_s_) tr.history.pop_front();
  }

  obstacles_.clear();
  std::vector<Track> alive;
  std::vector<int> new_index(tracks_.size(), -1);
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (t_s - tracks_[i].last_t_s > kTrackLost_s) continue;
    new_index[i] = static_cast<int>(alive.size());
    alive.push_back(std::move(tracks_[i]));
  }
  tracks_ = std::move(alive);

  for (std::size_t j = 0; j < clusters.size(); ++j) {
    Track& tr = tracks_[static_cast<std::size_t>(new_index[static_cast<std::size_t>(track_of[j])])];
    // The centroid's straight line over the window: least squares, horizontally.
    const std::size_t m = tr.history.size();
    if (m < 5 || tr.history.back().t_s - tr.history.front().t_s < 0.5 * window_s_) continue;
    double t_mean = 0.0;
    Eigen::Vector2d p_mean = Eigen::Vector2d::Zero();
    for (const Sample& s : tr.history) {
      t_mean += s.t_s;
      p_mean += s.p_W.head<2>();
    }
    t_mean /= static_cast<double>(m);
    p_mean /= static_cast<double>(m);
    double stt = 0.0;
    Eigen::Vector2d stp = Eigen::Vector2d::Zero();
    for (const Sample& s : tr.history) {
      stt += (s.t_s - t_mean) * (s.t_s - t_mean);
      stp += (s.t_s - t_mean) * (s.p_W.head<2>() - p_mean);
    }
    const Eigen::Vector2d v = stp / stt;
    double sq = 0.0;
    for (const Sample& s : tr.history) {
      sq += (s.p_W.head<2>() - (p_mean + v * (s.t_s - t_mean))).squaredNorm();
    }
    tr.v_W = Eigen::Vector3d(v.x(), v.y(), 0.0);
    const double speed = v.norm();
    const Cluster& c = clusters[j];
    if (std::sqrt(sq / static_cast<double>(m)) > kMaxResidual_m || speed < min_speed_mps_ ||
        speed > kMaxSpeed_mps || SlidesAlongStatic(c, tr.v_W, map)) {
      tr.moving_since_s = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    if (std::isnan(tr.moving_since_s)) tr.moving_since_s = t_s;
    if (t_s - tr.moving_since_s < kMinMovingFor_s - 1e-9) continue;
    MovingObstacle o;
    const Eigen::Vector2d fitted = p_mean + v * (t_s - t_mean);
    o.p_W = Eigen::Vector3d(fitted.x(), fitted.y(), c.centroid_W.z());
    o.v_W = tr.v_W;
    o.radius_m = c.radius_m + (c.centroid_W.head<2>() - fitted).norm();
    o.z_min_m = c.z_min_m;
    o.z_max_m = c.z_max_m;
    obstacles_.push_back(o);
  }
}

}  // namespace dwa3d
