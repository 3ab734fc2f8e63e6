#include "dwa3d/local/terms.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "beam_cast.h"

namespace dwa3d {

double WrapAngle(double a) {
  if (!std::isfinite(a)) return a;
  return std::remainder(a, 2.0 * std::numbers::pi);  // in [-pi, pi]
}

Pose PredictPose(const Pose& x, const Twist& v, double dt_s) {
  Pose out;
  out.yaw_rad = x.yaw_rad + v.wz_radps * dt_s;
  out.p_W.x() = x.p_W.x() + v.vx_mps * dt_s * std::cos(out.yaw_rad);
  out.p_W.y() = x.p_W.y() + v.vx_mps * dt_s * std::sin(out.yaw_rad);
  out.p_W.z() = x.p_W.z() + v.vz_mps * dt_s;
  return out;
}

std::vector<double> GridValues(double lo, double hi, double step_size) {
  constexpr double kTol = 1e-9;
  std::vector<double> out;
  if (!(step_size > 0.0) || !(lo <= hi + kTol)) return out;
  const long k_lo = static_cast<long>(std::ceil((lo - kTol) / step_size));
  const long k_hi = static_cast<long>(std::floor((hi + kTol) / step_size));
  for (long k = k_lo; k <= k_hi; ++k) out.push_back(static_cast<double>(k) * step_size);
  return out;
}

std::vector<Twist> CandidateVelocities(const Twist& c, const Dwa3dParams& p) {
  const double h = p.window_horizon_s;
  // V_d's bounds clamped into V_s: a vehicle pushed past V_s (a gust, an overshoot) gets V_s's
  // nearest edge (vs_nearest_edge), not an empty window and an emergency brake.
  const bool edge = p.vs_nearest_edge;
  const auto window = [h, edge](double current, double acc, double lo, double hi, double step) {
    const double a = current - acc * h, b = current + acc * h;
    if (!edge && (a > hi || b < lo)) return std::vector<double>{};
    return GridValues(std::clamp(a, lo, hi), std::clamp(b, lo, hi), step);
  };
  const auto vx = window(c.vx_mps, p.a_max_x_mps2, 0.0, p.v_max_x_mps, p.v_step_x_mps);
  const auto vz = window(c.vz_mps, p.a_max_z_mps2, -p.v_max_z_mps, p.v_max_z_mps, p.v_step_z_mps);
  const auto wz =
      window(c.wz_radps, p.w_acc_max_z_radps2, -p.w_max_z_radps, p.w_max_z_radps, p.w_step_z_radps);
  std::vector<Twist> out;
  out.reserve(vx.size() * vz.size() * wz.size());
  for (double x : vx)
    for (double z : vz)
      for (double w : wz) out.push_back({x, z, w});
  return out;
}

double HeadingYaw(const Pose& predicted, const Eigen::Vector3d& goal_W) {
  const double rel = std::atan2(goal_W.y() - predicted.p_W.y(), goal_W.x() - predicted.p_W.x());
  return 1.0 - std::abs(WrapAngle(rel - predicted.yaw_rad)) / std::numbers::pi;
}

double HeadingZ(double dz, double max_dz) { return max_dz > 0.0 ? 1.0 - dz / max_dz : 1.0; }

double BeamElevation(const Twist& v) {
  if (v.vx_mps == 0.0 && v.vz_mps == 0.0) return 0.0;
  return std::atan2(v.vz_mps, v.vx_mps);
}

double BeamRayLength(double psi_i, double theta_j, const Dwa3dParams& p) {
  const double rho_psi =
      p.psi_max_beam_rad > 0.0 ? 1.0 - p.lambda_psi * std::abs(psi_i) / p.psi_max_beam_rad : 1.0;
  const double rho_theta = p.theta_max_beam_rad > 0.0
                               ? 1.0 - p.lambda_theta * std::abs(theta_j) / p.theta_max_beam_rad
                               : 1.0;
  return p.r_search_m * rho_psi * rho_theta;
}

std::vector<double> BeamAngles(double max_rad, double step_rad) {
  // Symmetric about 0 and both ends included even when max is not a multiple of the step.
  std::vector<double> out = GridValues(-max_rad, max_rad, step_rad);
  if (out.empty() || out.front() > -max_rad + 1e-9) out.insert(out.begin(), -max_rad);
  if (out.back() < max_rad - 1e-9) out.push_back(max_rad);
  return out;
}

BeamResult CastBeam(const Pose& predicted, const Twist& v, const Dwa3dParams& p,
                    const RayCastFn& cast) {
  BeamResult r;
  r.dist_min_m = p.r_search_m;
  internal::ForEachBeamRay(predicted, v, internal::MakeBeamLayout(p),
                           [&](std::size_t, const Eigen::Vector3d& dir, double length) {
                             const double d = cast(predicted.p_W, dir, length);
                             ++r.rays_cast;
                             if (d >= 0.0) {
                               ++r.rays_hit;
                               r.dist_min_m = std::min(r.dist_min_m, d);
                             }
                           });
  return r;
}

std::vector<BeamRay> BeamRays(const Pose& predicted, const Twist& v, const Dwa3dParams& p,
                              const RayCastFn& cast) {
  std::vector<BeamRay> rays;
  CastBeam(predicted, v, p, [&](const Eigen::Vector3d& o, const Eigen::Vector3d& d, double len) {
    const double hit = cast(o, d, len);
    rays.push_back({o, d, len, hit});
    return hit;
  });
  return rays;
}

SweepResult CastSweep(const Pose& from, const Twist& v, const Dwa3dParams& p,
                      const RayCastFn& cast) {
  return internal::Sweep(from, v, p,
                         [&cast](const Eigen::Vector3d& o, const Eigen::Vector3d& d, double len) {
                           return cast(o, d, len) >= 0.0;
                         });
}

double DistanceTerm(double dist_min_m, const Dwa3dParams& p) {
  return std::max(0.0, (dist_min_m - p.r_drone_m) / (p.r_search_m - p.r_drone_m));
}

bool Admissible(const Twist& v, double dist_min_m, const Dwa3dParams& p) {
  const double d_col = p.d_col_from_body ? std::max(0.0, dist_min_m - p.r_drone_m) : dist_min_m;
  const double a_max = std::min(p.a_max_x_mps2, p.a_max_z_mps2);
  return std::hypot(v.vx_mps, v.vz_mps) <= std::sqrt(2.0 * d_col * a_max);
}

double DColReach(const Twist& v, const Dwa3dParams& p) {
  const double a_max = std::min(p.a_max_x_mps2, p.a_max_z_mps2);
  const double speed2 = v.vx_mps * v.vx_mps + v.vz_mps * v.vz_mps;
  return (p.d_col_from_body ? p.r_drone_m : 0.0) + speed2 / (2.0 * a_max) + 0.01;
}

double MotionHorizon(const Dwa3dParams& p) {
  return p.prediction_dt_s + p.r_search_m / p.v_max_x_mps;
}

namespace {

// The least horizontal clearance between the body at q(s) and the moving obstacles at s, over
// the steps s = T, 2T, ... up to MotionHorizon(p).
template <class Position>
double LeastClearance(const std::vector<MovingObstacle>& movers, const Dwa3dParams& p,
                      Position&& q_at) {
  double least = std::numeric_limits<double>::infinity();
  if (movers.empty()) return least;
  const auto steps = static_cast<int>(std::floor(MotionHorizon(p) / p.control_period_s + 1e-9));
  for (int k = 1; k <= steps; ++k) {
    const double s = k * p.control_period_s;
    const Eigen::Vector3d q = q_at(s);
    for (const MovingObstacle& o : movers) {
      const Eigen::Vector3d c = o.p_W + s * o.v_W;
      const double dz = s * o.v_W.z();
      if (q.z() + 0.5 * p.h_drone_m < o.z_min_m + dz ||
          q.z() - 0.5 * p.h_drone_m > o.z_max_m + dz) {
        continue;
      }
      least = std::min(least, (q - c).head<2>().norm() - o.radius_m - p.r_drone_m);
    }
  }
  return least;
}

}  // namespace

double MovingClearance(const Pose& pose, const Twist& v, const std::vector<MovingObstacle>& movers,
                       const Dwa3dParams& p) {
  const Pose predicted = PredictPose(pose, v, p.prediction_dt_s);
  const Eigen::Vector3d on(v.vx_mps * std::cos(predicted.yaw_rad),
                           v.vx_mps * std::sin(predicted.yaw_rad), v.vz_mps);
  return LeastClearance(movers, p, [&](double s) {
    return s <= p.prediction_dt_s ? PredictPose(pose, v, s).p_W
                                  : Eigen::Vector3d(predicted.p_W + (s - p.prediction_dt_s) * on);
  });
}

double StoppingClearance(const Pose& pose, const Twist& v,
                         const std::vector<MovingObstacle>& movers, const Dwa3dParams& p) {
  const double T = p.control_period_s;
  const Pose after = PredictPose(pose, v, T);
  const Eigen::Vector3d u(v.vx_mps * std::cos(after.yaw_rad), v.vx_mps * std::sin(after.yaw_rad),
                          v.vz_mps);
  const double speed = u.norm();
  const double a = std::min(p.a_max_x_mps2, p.a_max_z_mps2);
  const double t_stop = speed / a;
  return LeastClearance(movers, p, [&](double s) {
    if (s <= T) return PredictPose(pose, v, s).p_W;
    const double b = std::min(s - T, t_stop);  // braking at a along u, then at rest
    return Eigen::Vector3d(after.p_W + (speed > 0.0 ? (b - 0.5 * a * b * b / speed) : 0.0) * u);
  });
}

double VelocityTerm(const Twist& v, double head_psi, const Dwa3dParams& p) {
  const bool reward = p.k_z > p.k_psi || (p.k_psi > p.k_z && head_psi > 0.5);
  return reward ? v.vx_mps / p.v_max_x_mps : 0.0;
}

double Objective(double head_psi, double head_z, double dist, double vel, const Dwa3dParams& p) {
  return p.alpha * (p.k_psi * head_psi + p.k_z * head_z) + p.beta * dist + p.gamma * vel;
}

}  // namespace dwa3d
