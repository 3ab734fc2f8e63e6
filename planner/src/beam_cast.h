// Internal: the beam's and the sweep's ray generation as templates over the cast, shared by
// CastBeam / CastSweep (std::function casts) and the dense backend (inlined casts), so both
// generate the same rays with the same arithmetic.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "dwa3d/local/terms.h"

namespace dwa3d::internal {

// What of the beam does not depend on the candidate: its angles and ray lengths L_ij.
struct BeamLayout {
  std::vector<double> psis;     // psi_i, outer loop
  std::vector<double> thetas;   // theta_j, inner loop
  std::vector<double> lengths;  // L_ij at i * thetas.size() + j
  std::size_t rays() const { return lengths.size(); }
};

inline BeamLayout MakeBeamLayout(const Dwa3dParams& p) {
  BeamLayout b;
  b.psis = BeamAngles(p.psi_max_beam_rad, p.delta_psi_rad);
  b.thetas = BeamAngles(p.theta_max_beam_rad, p.delta_theta_rad);
  b.lengths.reserve(b.psis.size() * b.thetas.size());
  for (double psi_i : b.psis)
    for (double theta_j : b.thetas) b.lengths.push_back(BeamRayLength(psi_i, theta_j, p));
  return b;
}

// Calls fn(k, dir_W, length_m) for ray k of the beam of `v` from `predicted`, in CastBeam's order.
template <class Fn>
inline void ForEachBeamRay(const Pose& predicted, const Twist& v, const BeamLayout& b, Fn&& fn) {
  const double theta_beam = BeamElevation(v);
  // cos and sin of each elevation once per beam, not once per ray (the same values).
  std::vector<double> c_el(b.thetas.size()), s_el(b.thetas.size());
  for (std::size_t j = 0; j < b.thetas.size(); ++j) {
    const double el = b.thetas[j] + theta_beam;
    c_el[j] = std::cos(el);
    s_el[j] = std::sin(el);
  }
  std::size_t k = 0;
  for (double psi_i : b.psis) {
    const double az = psi_i + predicted.yaw_rad;
    const double c_az = std::cos(az);
    const double s_az = std::sin(az);
    for (std::size_t j = 0; j < b.thetas.size(); ++j) {
      const Eigen::Vector3d dir(c_az * c_el[j], s_az * c_el[j], s_el[j]);
      fn(k, dir, b.lengths[k]);
      ++k;
    }
  }
}

// Where the line q + t d leaves the upright cylinder (radius R, half-height hh) centred at the
// origin; false when the line misses it.
inline bool LineLeavesCylinder(const Eigen::Vector3d& q, const Eigen::Vector3d& d, double R,
                               double hh, double* t_out) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double lo = -kInf, hi = kInf;
  const double A = d.x() * d.x() + d.y() * d.y();
  const double B = q.x() * d.x() + q.y() * d.y();
  const double C = q.x() * q.x() + q.y() * q.y() - R * R;
  if (A < 1e-12) {
    if (C > 1e-12) return false;
  } else {
    const double disc = B * B - A * C;
    if (disc < -1e-12) return false;
    const double r = std::sqrt(std::max(0.0, disc));
    lo = (-B - r) / A;
    hi = (-B + r) / A;
  }
  if (std::abs(d.z()) < 1e-12) {
    if (std::abs(q.z()) > hh + 1e-12) return false;
  } else {
    const double a = (-hh - q.z()) / d.z(), b = (hh - q.z()) / d.z();
    lo = std::max(lo, std::min(a, b));
    hi = std::min(hi, std::max(a, b));
  }
  if (lo > hi + 1e-12) return false;
  *t_out = hi;
  return true;
}

// One chord of the sweep, the body translated from a_W to b_W. The swept volume is the union of
// the body's lines parallel to the motion: each line, from where it leaves the body at a_W, is
// cast for the chord's length. The lines come from a lattice over the body's silhouette.
// hits(origin, dir, length) -> bool: whether the ray meets anything.
template <class Hits>
inline bool SweepChord(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double yaw_rad,
                       const Dwa3dParams& p, Hits& hits, std::size_t* rays_cast) {
  const Eigen::Vector3d delta = b_W - a_W;
  const double length = delta.norm();
  if (!(length > 0.0)) return true;
  const Eigen::Vector3d d = delta / length;
  // u: horizontal, across the motion (across the yaw for a vertical motion); w: across both.
  Eigen::Vector3d u(-d.y(), d.x(), 0.0);
  if (u.norm() < 1e-9) u = Eigen::Vector3d(-std::sin(yaw_rad), std::cos(yaw_rad), 0.0);
  u.normalize();
  const Eigen::Vector3d w = d.cross(u).normalized();
  const double R = p.r_drone_m;
  const double hh = 0.5 * p.h_drone_m;
  // The silhouette's extent: R along u; along w, H/2 |cos(el)| + R |sin(el)|.
  const double half_w = hh * std::sqrt(std::max(0.0, 1.0 - d.z() * d.z())) + R * std::abs(d.z());
  const int n_u = static_cast<int>(std::ceil(2.0 * R / p.swept_spacing_m)) + 1;
  const int n_w = static_cast<int>(std::ceil(2.0 * half_w / p.swept_spacing_m)) + 1;
  for (int i = 0; i < n_u; ++i) {
    const double x = -R + 2.0 * R * i / (n_u - 1);
    for (int j = 0; j < n_w; ++j) {
      const double y = n_w > 1 ? -half_w + 2.0 * half_w * j / (n_w - 1) : 0.0;
      const Eigen::Vector3d q = x * u + y * w;
      double t_out = 0.0;
      if (!LineLeavesCylinder(q, d, R, hh, &t_out)) continue;  // outside the silhouette
      ++*rays_cast;
      const Eigen::Vector3d origin = a_W + q + t_out * d;
      if (hits(origin, d, length)) return false;
    }
  }
  return true;
}

// CastSweep over any hit query (see CastSweep in terms.h). `maybe_blocked(lo_W, hi_W)`: false
// only when nothing in that world box can block a ray; then the chord's rays are counted, not
// cast (each would meet nothing). The box holds every ray of the chord, each extended by a voxel
// (`margin_m`) past its end, as the walk looks.
template <class Hits, class MaybeBlocked>
inline SweepResult Sweep(const Pose& from, const Twist& v, const Dwa3dParams& p, Hits&& hits,
                         MaybeBlocked&& maybe_blocked, double margin_m) {
  SweepResult r;
  const int chords = std::max(1, static_cast<int>(std::ceil(p.prediction_dt_s / kSweepChord_s)));
  const double dt = p.prediction_dt_s / chords;
  Eigen::Vector3d a = from.p_W;
  for (int k = 0; k < chords; ++k) {
    // Exact unicycle arc over [k dt, (k + 1) dt].
    const double yaw0 = from.yaw_rad + v.wz_radps * dt * k;
    const double yaw1 = yaw0 + v.wz_radps * dt;
    Eigen::Vector3d b = a;
    if (std::abs(v.wz_radps) > 1e-9) {
      b.x() += v.vx_mps / v.wz_radps * (std::sin(yaw1) - std::sin(yaw0));
      b.y() -= v.vx_mps / v.wz_radps * (std::cos(yaw1) - std::cos(yaw0));
    } else {
      b.x() += v.vx_mps * dt * std::cos(yaw0);
      b.y() += v.vx_mps * dt * std::sin(yaw0);
    }
    b.z() += v.vz_mps * dt;
    // Rays start on the body at a and run the chord's length along it: they stay in the body's
    // box swept from a to b.
    const Eigen::Vector3d extent(p.r_drone_m + margin_m, p.r_drone_m + margin_m,
                                 0.5 * p.h_drone_m + margin_m);
    if (!maybe_blocked(a.cwiseMin(b) - extent, a.cwiseMax(b) + extent)) {
      auto none = [](const Eigen::Vector3d&, const Eigen::Vector3d&, double) { return false; };
      SweepChord(a, b, 0.5 * (yaw0 + yaw1), p, none, &r.rays_cast);
      a = b;
      continue;
    }
    if (!SweepChord(a, b, 0.5 * (yaw0 + yaw1), p, hits, &r.rays_cast)) {
      r.clear = false;
      return r;
    }
    a = b;
  }
  return r;
}

template <class Hits>
inline SweepResult Sweep(const Pose& from, const Twist& v, const Dwa3dParams& p, Hits&& hits) {
  return Sweep(
      from, v, p, hits, [](const Eigen::Vector3d&, const Eigen::Vector3d&) { return true; }, 0.0);
}

}  // namespace dwa3d::internal
