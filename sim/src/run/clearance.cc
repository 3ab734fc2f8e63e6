#include "dwa3d/sim/run/clearance.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace dwa3d::sim::run {
namespace {

constexpr double kSpacing = 0.01;  // probe spacing on the drone's surfaces (m)

constexpr double kInfinity = std::numeric_limits<double>::infinity();

Eigen::Vector3d V(const mjtNum* p) { return {p[0], p[1], p[2]}; }
Eigen::Matrix3d M(const mjtNum* m) {
  Eigen::Matrix3d r;
  r << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
  return r;
}

int Steps(double length) { return std::max(1, static_cast<int>(std::ceil(length / kSpacing))); }

double BoxDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& half) {
  const Eigen::Vector3d q = p.cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

double SegmentDistance(const Eigen::Vector3d& p, double half_length) {
  const double z = std::clamp(p.z(), -half_length, half_length);
  return (p - Eigen::Vector3d(0, 0, z)).norm();
}

double TriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  // Ericson, Real-Time Collision Detection, 5.1.5: closest point on a triangle.
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  }
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

}  // namespace

ClearanceProbe::ClearanceProbe(const mjModel& model, int drone_body)
    : model_(model), drone_body_(drone_body) {
  for (int g = 0; g < model.ngeom; ++g) {
    const int b = model.geom_bodyid[g];
    if (model.body_rootid[b] != drone_body) {
      if (model.geom_contype[g] != 0 || model.geom_conaffinity[g] != 0) obstacles_.push_back(g);
      continue;
    }
    // Geom pose in the drone body frame (the drone is one rigid body tree; all fixed to it here).
    Eigen::Isometry3d X_BG = Eigen::Isometry3d::Identity();
    X_BG.translation() = V(model.geom_pos + 3 * g);
    const mjtNum* q = model.geom_quat + 4 * g;
    X_BG.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
    for (int bb = b; bb != drone_body; bb = model.body_parentid[bb]) {
      Eigen::Isometry3d X_PB = Eigen::Isometry3d::Identity();
      X_PB.translation() = V(model.body_pos + 3 * bb);
      const mjtNum* qb = model.body_quat + 4 * bb;
      X_PB.linear() = Eigen::Quaterniond(qb[0], qb[1], qb[2], qb[3]).toRotationMatrix();
      X_BG = X_PB * X_BG;
    }
    const mjtNum* s = model.geom_size + 3 * g;
    const std::size_t first = probes_B_.size();
    auto add = [&](const Eigen::Vector3d& p_G, double r) { probes_B_.push_back({X_BG * p_G, r}); };
    switch (model.geom_type[g]) {
      case mjGEOM_SPHERE:
        add(Eigen::Vector3d::Zero(), s[0]);
        break;
      case mjGEOM_CAPSULE:
        for (int i = 0, n = Steps(2 * s[1]); i <= n; ++i)
          add({0, 0, -s[1] + 2 * s[1] * i / n}, s[0]);
        break;
      case mjGEOM_CYLINDER: {
        // Spheres of radius rho = min(r, hh) filling the core cylinder (r - rho, hh - rho): their
        // union is the cylinder with its rims rounded by rho (a thin prop disc: rho = 4 mm).
        const double rho = std::min(s[0], s[1]);
        const double core_r = s[0] - rho, core_h = s[1] - rho;
        for (int k = 0, nk = Steps(2 * core_h); k <= nk; ++k) {
          const double z = core_h > 0 ? -core_h + 2 * core_h * k / nk : 0.0;
          for (int ir = 0, nr = Steps(core_r); ir <= nr; ++ir) {
            const double rr = core_r * ir / nr;
            const int na = std::max(1, Steps(2 * std::numbers::pi * rr));
            for (int ia = 0; ia < na; ++ia) {
              const double a = 2 * std::numbers::pi * ia / na;
              add({rr * std::cos(a), rr * std::sin(a), z}, rho);
            }
          }
          if (core_h <= 0) break;
        }
        break;
      }
      default: {  // box, ellipsoid, mesh: surface points of the bounding box
        const Eigen::Vector3d h(s[0], s[1], s[2]);
        for (int axis = 0; axis < 3; ++axis) {
          const int u = (axis + 1) % 3, v = (axis + 2) % 3;
          for (int iu = 0, nu = Steps(2 * h[u]); iu <= nu; ++iu) {
            for (int iv = 0, nv = Steps(2 * h[v]); iv <= nv; ++iv) {
              for (double side : {-1.0, 1.0}) {
                Eigen::Vector3d p;
                p[axis] = side * h[axis];
                p[u] = -h[u] + 2 * h[u] * iu / nu;
                p[v] = -h[v] + 2 * h[v] * iv / nv;
                add(p, 0.0);
              }
            }
          }
        }
      }
    }
    if (probes_B_.size() > first) {
      Cluster c{first, probes_B_.size()};
      for (std::size_t i = first; i < c.end; ++i) c.centre_B += probes_B_[i].p_B;
      c.centre_B /= static_cast<double>(c.end - first);
      for (std::size_t i = first; i < c.end; ++i) {
        c.radius_m =
            std::max(c.radius_m, (probes_B_[i].p_B - c.centre_B).norm() + probes_B_[i].radius_m);
      }
      clusters_.push_back(c);
    }
  }
  for (const Probe& p : probes_B_)
    bound_radius_m_ = std::max(bound_radius_m_, p.p_B.norm() + p.radius_m);
}

double ClearanceProbe::Distance(int g, const Eigen::Vector3d& c, const Eigen::Matrix3d& R,
                                const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d p = R.transpose() * (p_W - c);  // in the geom's frame
  const mjtNum* s = model_.geom_size + 3 * g;
  switch (model_.geom_type[g]) {
    case mjGEOM_PLANE: {
      // One-sided (as MuJoCo collides with it): the solid is everything below the plane's
      // rectangle (a zero size is infinite), and this is its signed distance, 1-Lipschitz as
      // Clearance's culls need.
      const double ex = s[0] > 0 ? std::abs(p.x()) - s[0] : -kInfinity;
      const double ey = s[1] > 0 ? std::abs(p.y()) - s[1] : -kInfinity;
      if (p.z() < 0 && ex <= 0 && ey <= 0) return std::max({p.z(), ex, ey});
      const double dx = std::max(0.0, ex), dy = std::max(0.0, ey), dz = std::max(0.0, p.z());
      return std::sqrt(dx * dx + dy * dy + dz * dz);
    }
    case mjGEOM_SPHERE:
      return p.norm() - s[0];
    case mjGEOM_CAPSULE:
      return SegmentDistance(p, s[1]) - s[0];
    case mjGEOM_BOX:
      return BoxDistance(p, {s[0], s[1], s[2]});
    case mjGEOM_CYLINDER: {
      const double dr = std::hypot(p.x(), p.y()) - s[0], dz = std::abs(p.z()) - s[1];
      return std::min(std::max(dr, dz), 0.0) + std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
    }
    case mjGEOM_ELLIPSOID: {
      const Eigen::Vector3d sz(s[0], s[1], s[2]);
      return (p.cwiseQuotient(sz).norm() - 1.0) * sz.minCoeff();
    }
    case mjGEOM_MESH: {
      const int mesh = model_.geom_dataid[g];
      const float* vert = model_.mesh_vert + 3 * model_.mesh_vertadr[mesh];
      const int* face = model_.mesh_face + 3 * model_.mesh_faceadr[mesh];
      auto vertex = [vert](int i) {
        return Eigen::Vector3d(vert[3 * i], vert[3 * i + 1], vert[3 * i + 2]);
      };
      double best = 1e9;
      for (int f = 0; f < model_.mesh_facenum[mesh]; ++f) {
        best = std::min(best, TriangleDistance(p, vertex(face[3 * f]), vertex(face[3 * f + 1]),
                                               vertex(face[3 * f + 2])));
      }
      return best;
    }
    default:  // height fields: the bounding box (a lower bound)
      return BoxDistance(p, {s[0], s[1], s[2]});
  }
}

double ClearanceProbe::Clearance(const mjData& d, double range_m) const {
  const Eigen::Vector3d o = V(d.xpos + 3 * drone_body_);
  const Eigen::Matrix3d R = M(d.xmat + 9 * drone_body_);
  // The minimum over every probe and obstacle, with culls that only skip values that cannot be
  // below it (distances are 1-Lipschitz; kCullSlack_m covers rounding), so any order gives the
  // same minimum: the obstacles nearest the body origin first, where the minimum falls fastest.
  order_.clear();
  for (int g : obstacles_) {
    const Eigen::Vector3d c_W = V(d.geom_xpos + 3 * g);
    const Eigen::Matrix3d R_W = M(d.geom_xmat + 9 * g);
    const double lower = Distance(g, c_W, R_W, o) - bound_radius_m_ - kCullSlack_m;
    if (lower < range_m) order_.push_back({lower, g});
  }
  std::sort(order_.begin(), order_.end());
  // The probes in W, each found once and shared by the obstacles: a cluster's when an obstacle
  // first needs it.
  probes_W_.resize(probes_B_.size());
  cluster_W_.assign(clusters_.size(), false);
  double best = range_m;
  for (const auto& [lower, g] : order_) {
    if (lower >= best) break;  // and every later one
    const Eigen::Vector3d c_W = V(d.geom_xpos + 3 * g);
    const Eigen::Matrix3d R_W = M(d.geom_xmat + 9 * g);
    for (std::size_t k = 0; k < clusters_.size(); ++k) {
      const Cluster& c = clusters_[k];
      if (Distance(g, c_W, R_W, o + R * c.centre_B) - c.radius_m - kCullSlack_m >= best) continue;
      if (!cluster_W_[k]) {
        for (std::size_t i = c.begin; i < c.end; ++i) probes_W_[i] = o + R * probes_B_[i].p_B;
        cluster_W_[k] = true;
      }
      for (std::size_t i = c.begin; i < c.end; ++i) {
        best = std::min(best, Distance(g, c_W, R_W, probes_W_[i]) - probes_B_[i].radius_m);
      }
    }
  }
  return best;
}

double ClearanceProbe::ClearanceByEveryProbe(const mjData& d, double range_m) const {
  const Eigen::Vector3d o = V(d.xpos + 3 * drone_body_);
  const Eigen::Matrix3d R = M(d.xmat + 9 * drone_body_);
  double best = range_m;
  for (int g : obstacles_) {
    const Eigen::Vector3d c_W = V(d.geom_xpos + 3 * g);
    const Eigen::Matrix3d R_W = M(d.geom_xmat + 9 * g);
    for (const Probe& probe : probes_B_) {
      best = std::min(best, Distance(g, c_W, R_W, o + R * probe.p_B) - probe.radius_m);
    }
  }
  return best;
}

ClearanceMonitor::ClearanceMonitor(const ClearanceProbe& probe, double tolerance_m)
    : probe_(probe), tolerance_m_(tolerance_m) {
  const mjModel& m = probe.model();
  for (int g : probe.obstacles()) {
    bool moves = false;
    for (int b = m.geom_bodyid[g]; b > 0 && !moves; b = m.body_parentid[b]) {
      moves = m.body_jntnum[b] > 0 || m.body_mocapid[b] >= 0;
    }
    if (moves) moving_.push_back(g);
  }
  moving_p0_W_.resize(moving_.size());
  moving_R0_.resize(moving_.size());
}

double ClearanceMonitor::MotionBound(const mjData& d) const {
  const int b = probe_.drone_body();
  double delta = (V(d.xpos + 3 * b) - o0_W_).norm() +
                 probe_.bound_radius_m() * (M(d.xmat + 9 * b) - R0_).norm();
  double obstacle = 0.0;
  for (std::size_t k = 0; k < moving_.size(); ++k) {
    const int g = moving_[k];
    obstacle = std::max(obstacle, (V(d.geom_xpos + 3 * g) - moving_p0_W_[k]).norm() +
                                      probe_.model().geom_rbound[g] *
                                          (M(d.geom_xmat + 9 * g) - moving_R0_[k]).norm());
  }
  return delta + obstacle;
}

void ClearanceMonitor::Evaluate(const mjData& d, double range_m) {
  const int b = probe_.drone_body();
  range0_m_ = range_m;
  c0_m_ = probe_.Clearance(d, range_m + kFarMargin_m);
  o0_W_ = V(d.xpos + 3 * b);
  R0_ = M(d.xmat + 9 * b);
  for (std::size_t k = 0; k < moving_.size(); ++k) {
    moving_p0_W_[k] = V(d.geom_xpos + 3 * moving_[k]);
    moving_R0_[k] = M(d.geom_xmat + 9 * moving_[k]);
  }
  have_ = true;
  ++exact_;
}

double ClearanceMonitor::Sample(const mjData& d, double range_m) {
  ++samples_;
  if (!(tolerance_m_ > 0.0)) {
    ++exact_;
    return probe_.Clearance(d, range_m);
  }
  if (have_ && range_m == range0_m_) {
    const double delta = MotionBound(d);
    if (c0_m_ - delta >= range_m) return range_m;  // nothing can have come into range
    if (delta <= tolerance_m_) return std::min(range_m, c0_m_ - delta);
  }
  Evaluate(d, range_m);
  return std::min(range_m, c0_m_);
}

}  // namespace dwa3d::sim::run
