// Internal: the beam's and the sweep's ray generation as templates over the cast, shared by
// CastBeam / CastSweep (std::function casts) and the dense backend (inlined casts), so both
// generate the same rays with the same arithmetic.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

// cos and sin of offsets[i] + angle for every i, for one angle.
struct TrigTable {
  double angle = 0.0;
  std::vector<double> c, s;
};
// The table for `angle` in `cache`, made on its first use. Looked up by the angle's bits (0.0 and
// -0.0 compare equal but can give sums of different signs), so a table holds exactly the values
// computed afresh.
inline const TrigTable& TrigOf(std::vector<TrigTable>* cache, const std::vector<double>& offsets,
                               double angle) {
  for (const TrigTable& t : *cache) {
    if (std::bit_cast<std::uint64_t>(t.angle) == std::bit_cast<std::uint64_t>(angle)) return t;
  }
  TrigTable& t = cache->emplace_back();
  t.angle = angle;
  t.c.resize(offsets.size());
  t.s.resize(offsets.size());
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    const double a = offsets[i] + angle;
    t.c[i] = std::cos(a);
    t.s[i] = std::sin(a);
  }
  return t;
}
// ForEachBeamRay's sines and cosines across the beams of one cycle, for one BeamLayout: the
// candidates share their elevations (theta_beam depends on v_x and v_z only) and their headings
// (the predicted yaw on w_z only), so each distinct one's are computed once.
struct BeamTrig {
  std::vector<TrigTable> elevations, azimuths;
};

// Calls fn(k, dir_W, length_m) for ray k of the beam of `v` from `predicted`, in CastBeam's order.
// `trig`, when given, keeps the sines and cosines for the next beams of the same layout.
template <class Fn>
inline void ForEachBeamRay(const Pose& predicted, const Twist& v, const BeamLayout& b, Fn&& fn,
                           BeamTrig* trig = nullptr) {
  BeamTrig local;
  BeamTrig& t = trig ? *trig : local;
  const TrigTable& el = TrigOf(&t.elevations, b.thetas, BeamElevation(v));
  const TrigTable& az = TrigOf(&t.azimuths, b.psis, predicted.yaw_rad);
  std::size_t k = 0;
  for (std::size_t i = 0; i < b.psis.size(); ++i) {
    const double c_az = az.c[i];
    const double s_az = az.s[i];
    for (std::size_t j = 0; j < b.thetas.size(); ++j) {
      const Eigen::Vector3d dir(c_az * el.c[j], s_az * el.c[j], el.s[j]);
      fn(k, dir, b.lengths[k]);
      ++k;
    }
  }
}

// Two lanes of doubles (GCC vector extensions: SSE2 on x86-64, NEON on ARM), and the mask type of
// their comparisons.
typedef double Lanes2 __attribute__((vector_size(16)));
typedef std::int64_t Mask2 __attribute__((vector_size(16)));

// For the two lines (qx, qy, qz)[k] + t d, k = 0, 1: where each leaves the upright cylinder
// (radius R, half-height hh) centred at the origin, in t_out[k], and bit k of the result set
// where line k meets it. Per lane the same IEEE operations, in the same order, as the scalar
// test it replaced (kept in tests/planner/test_sweep_lines.cc): two lines for the price of one in
// its divisions and square root.
inline unsigned LinesLeaveCylinder(const Lanes2& qx, const Lanes2& qy, const Lanes2& qz,
                                   const Eigen::Vector3d& d, double R, double hh, Lanes2* t_out) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Lanes2 zero{};
  Lanes2 lo = zero - kInf, hi = zero + kInf;
  Mask2 out{};  // lanes that miss
  const double A = d.x() * d.x() + d.y() * d.y();
  const Lanes2 B = qx * d.x() + qy * d.y();
  const Lanes2 C = qx * qx + qy * qy - R * R;
  if (A < 1e-12) {
    out |= C > 1e-12;
  } else {
    const Lanes2 disc = B * B - A * C;
    out |= disc < -1e-12;
    const Lanes2 pos = 0.0 < disc ? disc : zero;  // std::max(0.0, disc)
#if defined(__SSE2__)
    const Lanes2 r = _mm_sqrt_pd(pos);  // correctly rounded, as std::sqrt: no errno branch
#else
    const Lanes2 r = {std::sqrt(pos[0]), std::sqrt(pos[1])};
#endif
    lo = (-B - r) / A;
    hi = (-B + r) / A;
  }
  if (std::abs(d.z()) < 1e-12) {
    const Lanes2 abs_qz = qz < 0.0 ? -qz : qz;
    out |= abs_qz > hh + 1e-12;
  } else {
    const Lanes2 a = (-hh - qz) / d.z(), b = (hh - qz) / d.z();
    const Lanes2 mn = b < a ? b : a, mx = a < b ? b : a;  // std::min, std::max
    lo = lo < mn ? mn : lo;
    hi = mx < hi ? mx : hi;
  }
  out |= lo > hi + 1e-12;
  *t_out = hi;
  return (out[0] == 0 ? 1u : 0u) | (out[1] == 0 ? 2u : 0u);
}

// One chord of the sweep, the body translated from a_W to b_W. The swept volume is the union of
// the body's lines parallel to the motion: each line, from where it leaves the body at a_W, is
// cast for the chord's length. The lines come from a lattice over the body's silhouette, taken
// two at a time along w. line(origin_W, dir_W, length_m) -> bool is called for each line in order
// (u outer, w inner); false stops the chord. Returns false where a call did.
template <class Line>
inline bool ForEachSweepLine(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double yaw_rad,
                             const Dwa3dParams& p, Line&& line) {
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
    const Eigen::Vector3d xu = x * u;
    for (int j = 0; j < n_w; j += 2) {
      const Lanes2 jj = {static_cast<double>(j), static_cast<double>(j + 1)};
      const Lanes2 y = n_w > 1 ? -half_w + 2.0 * half_w * jj / (n_w - 1) : Lanes2{};
      const Lanes2 qx = xu.x() + y * w.x(), qy = xu.y() + y * w.y(), qz = xu.z() + y * w.z();
      Lanes2 t_out;
      unsigned inside = LinesLeaveCylinder(qx, qy, qz, d, R, hh, &t_out);
      if (j + 1 == n_w) inside &= 1u;  // an odd count: the second lane is past the lattice
      for (int k = 0; k < 2; ++k) {
        if (!(inside & (1u << k))) continue;  // outside the silhouette
        const Eigen::Vector3d q(qx[k], qy[k], qz[k]);
        if (!line(a_W + q + t_out[k] * d, d, length)) return false;
      }
    }
  }
  return true;
}

// The chord's lines cast: hits(origin, dir, length) -> bool, whether the ray meets anything.
template <class Hits>
inline bool SweepChord(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double yaw_rad,
                       const Dwa3dParams& p, Hits& hits, std::size_t* rays_cast) {
  return ForEachSweepLine(a_W, b_W, yaw_rad, p,
                          [&](const Eigen::Vector3d& o, const Eigen::Vector3d& d, double len) {
                            ++*rays_cast;
                            return !hits(o, d, len);
                          });
}

// CastSweep over any chord query (see CastSweep in terms.h). `chord_clear(a_W, b_W, yaw_rad,
// &rays_cast)`: SweepChord's answer for that chord, rays_cast moved on as SweepChord moves it.
// `maybe_blocked(lo_W, hi_W)`: false only when nothing in that world box can block a ray; then
// the chord's rays are counted, not cast (each would meet nothing). The box holds every ray of the
// chord, each extended by a voxel (`margin_m`) past its end, as the walk looks.
template <class ChordClear, class MaybeBlocked>
inline SweepResult SweepChords(const Pose& from, const Twist& v, const Dwa3dParams& p,
                               ChordClear&& chord_clear, MaybeBlocked&& maybe_blocked,
                               double margin_m) {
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
    if (!chord_clear(a, b, 0.5 * (yaw0 + yaw1), &r.rays_cast)) {
      r.clear = false;
      return r;
    }
    a = b;
  }
  return r;
}

// SweepChords with every chord's lines cast one by one: hits(origin, dir, length) -> bool,
// whether the line meets anything.
template <class Hits>
inline SweepResult Sweep(const Pose& from, const Twist& v, const Dwa3dParams& p, Hits&& hits) {
  return SweepChords(
      from, v, p,
      [&](const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double yaw_rad,
          std::size_t* rays_cast) { return SweepChord(a_W, b_W, yaw_rad, p, hits, rays_cast); },
      [](const Eigen::Vector3d&, const Eigen::Vector3d&) { return true; }, 0.0);
}

}  // namespace dwa3d::internal
