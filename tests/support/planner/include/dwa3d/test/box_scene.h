// An analytic scene of axis-aligned boxes inside a room, with an OS0-like scanner, for planner
// tests and benchmarks that need point clouds without the simulator.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "dwa3d/types.h"

namespace dwa3d::testing {

struct Box {
  Eigen::Vector3d lo, hi;
};

struct BoxScene {
  Box room{{-3, -3, 0}, {3, 3, 3}};  // walls, floor and ceiling
  std::vector<Box> obstacles;

  // Distance along the unit ray to the first surface, +inf if none.
  double ray(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
    double best = std::numeric_limits<double>::infinity();
    auto slab = [&](const Box& b, bool inside) {
      double t0 = -std::numeric_limits<double>::infinity();
      double t1 = std::numeric_limits<double>::infinity();
      for (int i = 0; i < 3; ++i) {
        if (std::abs(d[i]) < 1e-12) {
          if (o[i] < b.lo[i] || o[i] > b.hi[i]) return;
          continue;
        }
        double a = (b.lo[i] - o[i]) / d[i], c = (b.hi[i] - o[i]) / d[i];
        if (a > c) std::swap(a, c);
        t0 = std::max(t0, a);
        t1 = std::min(t1, c);
      }
      if (inside) {
        if (t1 > 0) best = std::min(best, t1);
      } else if (t0 <= t1 && t0 > 0) {
        best = std::min(best, t0);
      }
    };
    slab(room, true);
    for (const Box& b : obstacles) slab(b, false);
    return best;
  }

  // One scan: `rings` beams over +-45 deg, `columns` azimuths, points in the sensor frame S.
  PointCloud scan(const Eigen::Isometry3d& X_WS, int rings = 32, int columns = 1024,
                  double max_range_m = 50.0) const {
    PointCloud cloud;
    cloud.X_WS = X_WS;
    const Eigen::Vector3d o = X_WS.translation();
    for (int r = 0; r < rings; ++r) {
      const double el = (45.0 - 90.0 * r / (rings - 1)) * std::numbers::pi / 180.0;
      for (int c = 0; c < columns; ++c) {
        const double az = 2 * std::numbers::pi * c / columns;
        const Eigen::Vector3d d_S(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                  std::sin(el));
        const double t = ray(o, X_WS.linear() * d_S);
        if (t <= max_range_m) cloud.points_S.push_back((d_S * t).cast<float>());
      }
    }
    return cloud;
  }
};

inline Eigen::Isometry3d PoseXYZYaw(const Eigen::Vector3d& p_W, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = p_W;
  return X;
}

}  // namespace dwa3d::testing
