// The sweep's lines (planner/src/beam_cast.h: LinesLeaveCylinder, two lines at a time, and
// ForEachSweepLine) against the scalar code they replaced, kept here as the reference: on random
// chords, bodies and spacings, the same lines in the same order, every origin bit for bit.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "beam_cast.h"

namespace dwa3d {
namespace {

// The reference: LineLeavesCylinder as it was, one line at a time.
bool RefLineLeavesCylinder(const Eigen::Vector3d& q, const Eigen::Vector3d& d, double R, double hh,
                           double* t_out) {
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

struct Line {
  Eigen::Vector3d origin, dir;
  double length;
};

// The reference: SweepChord's lattice as it was, every line it casts, in order.
std::vector<Line> RefLines(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double yaw_rad,
                           const Dwa3dParams& p) {
  std::vector<Line> lines;
  const Eigen::Vector3d delta = b_W - a_W;
  const double length = delta.norm();
  if (!(length > 0.0)) return lines;
  const Eigen::Vector3d d = delta / length;
  Eigen::Vector3d u(-d.y(), d.x(), 0.0);
  if (u.norm() < 1e-9) u = Eigen::Vector3d(-std::sin(yaw_rad), std::cos(yaw_rad), 0.0);
  u.normalize();
  const Eigen::Vector3d w = d.cross(u).normalized();
  const double R = p.r_drone_m;
  const double hh = 0.5 * p.h_drone_m;
  const double half_w = hh * std::sqrt(std::max(0.0, 1.0 - d.z() * d.z())) + R * std::abs(d.z());
  const int n_u = static_cast<int>(std::ceil(2.0 * R / p.swept_spacing_m)) + 1;
  const int n_w = static_cast<int>(std::ceil(2.0 * half_w / p.swept_spacing_m)) + 1;
  for (int i = 0; i < n_u; ++i) {
    const double x = -R + 2.0 * R * i / (n_u - 1);
    for (int j = 0; j < n_w; ++j) {
      const double y = n_w > 1 ? -half_w + 2.0 * half_w * j / (n_w - 1) : 0.0;
      const Eigen::Vector3d q = x * u + y * w;
      double t_out = 0.0;
      if (!RefLineLeavesCylinder(q, d, R, hh, &t_out)) continue;
      lines.push_back({a_W + q + t_out * d, d, length});
    }
  }
  return lines;
}

bool SameBits(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0;
}

TEST(SweepLines, TwoLinesAtATimeAsTheScalarTestBitForBit) {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int inside = 0, outside = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    Eigen::Vector3d d(u(rng), u(rng), u(rng));
    switch (trial % 5) {
      case 0:
        d.z() = 0.0;  // horizontal: the z test alone
        break;
      case 1:
        d.x() = d.y() = 0.0;  // vertical: A = 0
        break;
      case 2:
        d.z() = 1e-13 * u(rng);  // below the tolerance
        break;
      default:
        break;
    }
    if (d.norm() < 1e-3) continue;
    d.normalize();
    const double R = 0.05 + std::abs(u(rng));
    const double hh = 0.02 + 0.5 * std::abs(u(rng));
    // Points inside, on and outside the silhouette's edge.
    const double scale = trial % 3 == 0 ? 1.0 : 2.0;
    const internal::Lanes2 qx = {scale * R * u(rng), trial % 7 == 0 ? R : scale * R * u(rng)};
    const internal::Lanes2 qy = {scale * R * u(rng), scale * R * u(rng)};
    const internal::Lanes2 qz = {scale * hh * u(rng), trial % 11 == 0 ? hh : scale * hh * u(rng)};
    internal::Lanes2 t_out;
    const unsigned got = internal::LinesLeaveCylinder(qx, qy, qz, d, R, hh, &t_out);
    for (int k = 0; k < 2; ++k) {
      double t_ref = 0.0;
      const bool want = RefLineLeavesCylinder({qx[k], qy[k], qz[k]}, d, R, hh, &t_ref);
      ASSERT_EQ((got >> k) & 1u, want ? 1u : 0u) << "trial " << trial << " lane " << k;
      if (want) {
        const double t = t_out[k];
        ASSERT_EQ(std::memcmp(&t, &t_ref, sizeof t), 0) << "trial " << trial << " lane " << k;
      }
      (want ? inside : outside) += 1;
    }
  }
  EXPECT_GT(inside, 5000);
  EXPECT_GT(outside, 5000);
}

TEST(SweepLines, EveryChordsLinesAsTheScalarLatticeBitForBit) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::size_t lines = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    Dwa3dParams p;
    p.r_drone_m = 0.1 + 0.6 * std::abs(u(rng));
    p.h_drone_m = 0.05 + 0.6 * std::abs(u(rng));
    p.swept_spacing_m = trial % 4 == 0 ? 0.1 : 0.03 + 0.3 * std::abs(u(rng));
    const Eigen::Vector3d a(10 * u(rng), 10 * u(rng), 3 * u(rng));
    Eigen::Vector3d step(u(rng), u(rng), u(rng));
    switch (trial % 4) {
      case 0:
        step.z() = 0.0;  // a level chord
        break;
      case 1:
        step.x() = step.y() = 0.0;  // a climb: u from the yaw
        break;
      case 2:
        step.z() *= 1e-14;
        break;
      default:
        break;
    }
    const Eigen::Vector3d b = a + (trial % 50 == 0 ? Eigen::Vector3d::Zero() : step);
    const double yaw = 3.2 * u(rng);
    const std::vector<Line> want = RefLines(a, b, yaw, p);
    std::vector<Line> got;
    internal::ForEachSweepLine(a, b, yaw, p,
                               [&](const Eigen::Vector3d& o, const Eigen::Vector3d& d, double len) {
                                 got.push_back({o, d, len});
                                 return true;
                               });
    ASSERT_EQ(got.size(), want.size()) << "trial " << trial;
    for (std::size_t k = 0; k < got.size(); ++k) {
      ASSERT_TRUE(SameBits(got[k].origin, want[k].origin)) << "trial " << trial << " line " << k;
      ASSERT_TRUE(SameBits(got[k].dir, want[k].dir)) << "trial " << trial << " line " << k;
      ASSERT_EQ(got[k].length, want[k].length);
    }
    lines += got.size();
    // A stop on the k-th line: the calls up to it, and false.
    if (!want.empty()) {
      const std::size_t stop = static_cast<std::size_t>(rng() % want.size());
      std::size_t calls = 0;
      const bool clear = internal::ForEachSweepLine(
          a, b, yaw, p,
          [&](const Eigen::Vector3d&, const Eigen::Vector3d&, double) { return calls++ != stop; });
      EXPECT_FALSE(clear);
      EXPECT_EQ(calls, stop + 1);
    }
  }
  EXPECT_GT(lines, 100000u);
}

}  // namespace
}  // namespace dwa3d
