#include "dwa3d/local/dwa3d_params.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "dwa3d/local/terms.h"

namespace dwa3d {

const char* ToString(CastBackend b) {
  switch (b) {
    case CastBackend::kDense:
      return "dense";
    case CastBackend::kOctomap:
      return "octomap";
  }
  return "?";
}

bool ParseCastBackend(const std::string& text, CastBackend* out) {
  for (CastBackend b : {CastBackend::kDense, CastBackend::kOctomap}) {
    if (text == ToString(b)) {
      *out = b;
      return true;
    }
  }
  return false;
}

Dwa3dParams Dwa3dParams::Lateral() { return Dwa3dParams{}; }

Dwa3dParams Dwa3dParams::Vertical() {
  Dwa3dParams p;
  p.k_psi = 0.8;
  p.k_z = 0.2;
  return p;
}

void Dwa3dParams::SetAsPublished() {
  swept_check = false;
  vs_nearest_edge = false;
  brake_to_stop = false;
  d_col_from_body = false;
  predict_motion = false;
  window_horizon_s = prediction_dt_s;
}

namespace {

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Bounds on magnitudes and on the work of one plan (docs/hardening.md, "Limits"): absurd values
// would otherwise take minutes or gigabytes per plan, or overflow the planner's integer grids.
template <class Err>
void CheckSizeLimits(const Dwa3dParams& p, Err&& err) {
  // Beam rays (BeamAngles: 2 max/step + 1 values, plus both ends).
  const double n_psi = 2.0 * std::floor(p.psi_max_beam_rad / p.delta_psi_rad + 1e-9) + 3.0;
  const double n_theta = 2.0 * std::floor(p.theta_max_beam_rad / p.delta_theta_rad + 1e-9) + 3.0;
  const double beam = n_psi * n_theta;
  const char* finer_beam = n_psi >= n_theta ? "delta_psi_rad" : "delta_theta_rad";
  if (beam > 1e4) {
    err(finer_beam, "gives a beam of up to " + Num(beam) + " rays, more than the limit of 10000");
    return;
  }
  // Candidates of the dynamic window, over any current velocity (each axis: its window clamped
  // into V_s, on the step's grid).
  struct Axis {
    const char* step_name;
    double range, step, v_max;
  };
  const double h = p.window_horizon_s;
  const Axis axes[] = {
      {"v_step_x_mps", std::min(2.0 * p.a_max_x_mps2 * h, p.v_max_x_mps), p.v_step_x_mps,
       p.v_max_x_mps},
      {"v_step_z_mps", std::min(2.0 * p.a_max_z_mps2 * h, 2.0 * p.v_max_z_mps), p.v_step_z_mps,
       p.v_max_z_mps},
      {"w_step_z_radps", std::min(2.0 * p.w_acc_max_z_radps2 * h, 2.0 * p.w_max_z_radps),
       p.w_step_z_radps, p.w_max_z_radps},
  };
  double candidates = 1.0, most = 0.0;
  const char* finest = axes[0].step_name;
  for (const Axis& a : axes) {
    if (a.v_max / a.step > 1e6) {
      err(a.step_name, "must be at least 1e-6 of its maximum velocity (a planner limit)");
      return;
    }
    const double n = std::floor(a.range / a.step + 1e-9) + 2.0;
    candidates *= n;
    if (n > most) {
      most = n;
      finest = a.step_name;
    }
  }
  if (candidates > 1e4) {
    err(finest, "gives a dynamic window of up to " + Num(candidates) +
                    " candidates, more than the limit of 10000");
    return;
  }
  // Swept check: lattice points of one chord, chords per candidate.
  const double lattice =
      (std::ceil(2.0 * p.r_drone_m / p.swept_spacing_m) + 1.0) *
      (std::ceil(2.0 * std::max(0.5 * p.h_drone_m, p.r_drone_m) / p.swept_spacing_m) + 1.0);
  if (p.swept_check && lattice > 1e3) {
    err("swept_spacing_m",
        "gives " + Num(lattice) + " rays per swept chord, more than the limit of 1000");
    return;
  }
  const double chords = std::max(1.0, std::ceil(p.prediction_dt_s / kSweepChord_s));
  const double rays = candidates * (beam + (p.swept_check ? chords * lattice : 0.0));
  if (rays > 4e6) {
    err(beam >= chords * lattice ? finer_beam : finest,
        "gives up to " + Num(rays) + " rays per plan, more than the limit of 4e6");
  }
}

}  // namespace

ValidationReport Validate(const Dwa3dParams& p) {
  ValidationReport r;
  auto err = [&r](const std::string& field, const std::string& reason) { r.Error(field, reason); };
  // Each field's own range (Serialize), then what involves several fields.
  r.errors = RangeReport(p, /*limits=*/false).errors;
  if (!r.ok()) return r;
  if (std::abs(p.alpha + p.beta + p.gamma - 1.0) > 1e-6) {
    err("alpha+beta+gamma", "must sum to 1, got " + Num(p.alpha + p.beta + p.gamma));
  }
  if (std::abs(p.k_psi + p.k_z - 1.0) > 1e-6) {
    err("k_psi+k_z", "must sum to 1, got " + Num(p.k_psi + p.k_z));
  }
  if (!(p.prediction_dt_s > p.control_period_s)) {
    err("prediction_dt_s",
        "must be > control_period_s (the Table's range), got " + Num(p.prediction_dt_s));
  }
  if (!(p.r_search_m > p.r_drone_m)) {
    err("r_search_m", "must be > r_drone_m, got " + Num(p.r_search_m));
  }
  if (p.cast_backend != CastBackend::kDense && p.cast_backend != CastBackend::kOctomap) {
    err("cast_backend", "must be dense or octomap");
  }
  if (!r.ok()) return r;
  r.errors = RangeReport(p).errors;
  if (!r.ok()) return r;
  CheckSizeLimits(p, err);
  if (!r.ok()) return r;

  const double pi = std::numbers::pi;
  auto warn = [&r](bool holds, const std::string& inequality, const std::string& values) {
    if (!holds)
      r.warnings.push_back("Appendix A/Table: " + inequality + " does not hold (" + values + ")");
  };
  warn(p.beta > p.alpha, "beta > alpha", Num(p.beta) + " <= " + Num(p.alpha));
  const double rhs = p.alpha * p.w_max_z_radps * p.prediction_dt_s / pi;
  warn(p.beta * p.lambda_psi > rhs, "beta*lambda_psi > alpha*w_max_z_radps*prediction_dt/pi",
       Num(p.beta * p.lambda_psi) + " <= " + Num(rhs));
  warn(p.beta > p.gamma, "beta > gamma", Num(p.beta) + " <= " + Num(p.gamma));
  warn(p.alpha * std::max(p.k_z, p.k_psi) > p.gamma, "alpha*max(k_z, k_psi) > gamma",
       Num(p.alpha * std::max(p.k_z, p.k_psi)) + " <= " + Num(p.gamma));
  warn(p.r_search_m * (1.0 - p.lambda_psi) > p.r_drone_m, "r_search*(1 - lambda_psi) > r_drone",
       Num(p.r_search_m * (1.0 - p.lambda_psi)) + " <= " + Num(p.r_drone_m));
  warn(p.r_search_m * (1.0 - p.lambda_theta) > p.h_drone_m, "r_search*(1 - lambda_theta) > h_drone",
       Num(p.r_search_m * (1.0 - p.lambda_theta)) + " <= " + Num(p.h_drone_m));
  return r;
}

}  // namespace dwa3d
