// MotionTracker: obstacles that move, seen where the LiDAR returns from space the map held empty.
//
// A return from a voxel the map held free with full confidence (at the lower clamp) is where
// something has moved in: a static surface seen for the first time was unknown, not free
// (OccupancyMap::InsertScan's hit_in_free). The tracker keeps such a voxel once the map reads it
// occupied (a return that does not make it so within three scans was noise), while it stays
// occupied, for at most memory_s. A voxel beside a static surface (a face neighbour occupied and
// not moved into) is that surface's flicker and is left out. The rest are grouped into clusters
// (voxels within kLinkVoxels of each other on every axis), each cluster's centroid is followed
// from update to update, and a cluster is reported as a moving obstacle once its centroid has
// moved along a line (a least-squares fit over the last window_s) at min_speed_mps or more, for
// kMinMovingFor_s without a break, leaving free space behind it (kMaxStaticBehind). Motion is
// horizontal only: a drifting height estimate shifts floors and ceilings up and down. A cluster
// is reported at its speed once it has moved for about memory_s + window_s (before that the
// voxels moved into span only part of its body, and its centroid moves slower).
//
// Frames: W (z up). Units: metres, seconds. Deterministic: the same updates give the same
// obstacles. Not thread-safe. docs/decisions.md, "Moving obstacles", has the measurements.
#pragma once

#include <octomap/octomap_types.h>  // OcTreeKey.h is not self-contained
// clang-format off
#include <octomap/OcTreeKey.h>
// clang-format on

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <limits>
#include <vector>

#include "dwa3d/map/occupancy_map.h"
#include "dwa3d/types.h"

namespace dwa3d {

class MotionTracker {
 public:
  static constexpr int kLinkVoxels = 3;  // voxels this close (each axis) share a cluster
  static constexpr int kMinVoxels = 3;   // smaller clusters are noise
  // Thinner clusters are a floor's or a ceiling's flicker (seen at grazing angles, they flicker
  // in patches one voxel thick); an object this low is below the drone's flight.
  static constexpr int kMinHeightVoxels = 3;
  static constexpr double kGate_m = 0.5;          // a cluster continues a track predicted this near
  static constexpr double kMaxRadius_m = 1.0;     // wider clusters are not one obstacle
  static constexpr double kMaxResidual_m = 0.08;  // RMS off the fitted line
  static constexpr double kMaxSpeed_mps = 5.0;
  // An object that moves leaves free space behind it; a surface's flicker that seems to move
  // slides along the surface.
  static constexpr double kMaxStaticBehind = 0.5;
  // Reported once seen moving that long without a break: a flicker's seeming motion is brief.
  static constexpr double kMinMovingFor_s = 1.0;

  // memory_s: how long a moved-in voxel counts; window_s: the fit's window; min_speed_mps: the
  // slowest motion reported. Throws std::invalid_argument unless all are finite and positive.
  MotionTracker(double memory_s, double window_s, double min_speed_mps);

  // One update at t_s (non-decreasing), after the map took the scan whose hit_in_free
  // voxels are given. Non-finite t_s changes nothing.
  void Update(double t_s, const std::vector<octomap::OcTreeKey>& hit_in_free,
              const OccupancyMap& map);
  // The moving obstacles at the last update's time.
  const std::vector<MovingObstacle>& obstacles() const { return obstacles_; }

 private:
  struct Live {
    octomap::OcTreeKey key;
    double t_s;              // of the return from free space
    bool confirmed = false;  // the map has read it occupied since
    bool checked = false;    // against_static decided (when first confirmed)
    bool against_static = false;
  };
  struct Sample {
    double t_s;
    Eigen::Vector3d p_W;
  };
  struct Track {
    std::deque<Sample> history;
    double last_t_s = 0.0;
    Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
    double moving_since_s = std::numeric_limits<double>::quiet_NaN();  // NaN: not moving
  };
  struct Cluster {
    Eigen::Vector3d centroid_W;
    double radius_m, z_min_m, z_max_m;
    std::vector<octomap::OcTreeKey> keys;
  };
  // Whether the space a cluster's voxels held a window ago, at velocity v_W, is static: occupied
  // and not moved into (a flicker that slides along a surface), for more than kMaxStaticBehind.
  bool SlidesAlongStatic(const Cluster& c, const Eigen::Vector3d& v_W,
                         const OccupancyMap& map) const;

  std::vector<Cluster> Clusters(const OccupancyMap& map) const;
  bool MovedInto(const octomap::OcTreeKey& key) const;  // in live_ (sorted)

  double memory_s_, window_s_, min_speed_mps_;
  std::vector<Live> live_;
  std::vector<Track> tracks_;
  std::vector<MovingObstacle> obstacles_;
};

}  // namespace dwa3d
