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
  struct Max {
    const char* name;
    double value, max;
    const char* unit;
  };
  const Max maxima[] = {
      {"control_period_s", p.control_period_s, 10.0, "s"},
      {"prediction_dt_s", p.prediction_dt_s, 100.0, "s"},
      {"window_horizon_s", p.window_horizon_s, 100.0, "s"},
      {"r_search_m", p.r_search_m, 100.0, "m"},
      {"r_drone_m", p.r_drone_m, 10.0, "m"},
      {"h_drone_m", p.h_drone_m, 10.0, "m"},
      {"swept_spacing_m", p.swept_spacing_m, 10.0, "m"},
      {"v_max_x", p.v_max_x, 100.0, "m/s"},
      {"v_max_z", p.v_max_z, 100.0, "m/s"},
      {"w_max_z", p.w_max_z, 100.0, "rad/s"},
      {"a_max_x", p.a_max_x, 1000.0, "m/s^2"},
      {"a_max_z", p.a_max_z, 1000.0, "m/s^2"},
      {"w_acc_max_z", p.w_acc_max_z, 1000.0, "rad/s^2"},
  };
  bool ok = true;
  for (const Max& m : maxima) {
    if (m.value > m.max) {
      err(m.name, "must be at most " + Num(m.max) + " " + m.unit + " (a planner limit), got " +
                      Num(m.value));
      ok = false;
    }
  }
  if (!ok) return;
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
      {"v_step_x", std::min(2.0 * p.a_max_x * h, p.v_max_x), p.v_step_x, p.v_max_x},
      {"v_step_z", std::min(2.0 * p.a_max_z * h, 2.0 * p.v_max_z), p.v_step_z, p.v_max_z},
      {"w_step_z", std::min(2.0 * p.w_acc_max_z * h, 2.0 * p.w_max_z), p.w_step_z, p.w_max_z},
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
  auto err = [&r](const std::string& field, const std::string& reason) {
    r.errors.push_back(field + ": " + reason);
  };
  struct Field {
    const char* name;
    double value;
  };
  const Field all[] = {
      {"alpha", p.alpha},
      {"beta", p.beta},
      {"gamma", p.gamma},
      {"k_psi", p.k_psi},
      {"k_z", p.k_z},
      {"control_period_s", p.control_period_s},
      {"prediction_dt_s", p.prediction_dt_s},
      {"window_horizon_s", p.window_horizon_s},
      {"r_search_m", p.r_search_m},
      {"lambda_psi", p.lambda_psi},
      {"lambda_theta", p.lambda_theta},
      {"psi_max_beam_rad", p.psi_max_beam_rad},
      {"theta_max_beam_rad", p.theta_max_beam_rad},
      {"delta_psi_rad", p.delta_psi_rad},
      {"delta_theta_rad", p.delta_theta_rad},
      {"v_step_x", p.v_step_x},
      {"v_step_z", p.v_step_z},
      {"w_step_z", p.w_step_z},
      {"v_max_x", p.v_max_x},
      {"v_max_z", p.v_max_z},
      {"w_max_z", p.w_max_z},
      {"a_max_x", p.a_max_x},
      {"a_max_z", p.a_max_z},
      {"w_acc_max_z", p.w_acc_max_z},
      {"r_drone_m", p.r_drone_m},
      {"h_drone_m", p.h_drone_m},
      {"swept_spacing_m", p.swept_spacing_m},
  };
  bool finite = true;
  for (const Field& f : all) {
    if (!std::isfinite(f.value)) {
      err(f.name, "must be a finite number");
      finite = false;
    }
  }
  if (!finite) return r;

  auto in01 = [&err](const char* name, double v) {
    if (v < 0.0 || v > 1.0) err(name, "must be in [0, 1], got " + Num(v));
  };
  auto positive = [&err](const char* name, double v) {
    if (!(v > 0.0)) err(name, "must be > 0, got " + Num(v));
  };
  in01("alpha", p.alpha);
  in01("beta", p.beta);
  in01("gamma", p.gamma);
  in01("k_psi", p.k_psi);
  in01("k_z", p.k_z);
  in01("lambda_psi", p.lambda_psi);
  in01("lambda_theta", p.lambda_theta);
  if (std::abs(p.alpha + p.beta + p.gamma - 1.0) > 1e-6) {
    err("alpha+beta+gamma", "must sum to 1, got " + Num(p.alpha + p.beta + p.gamma));
  }
  if (std::abs(p.k_psi + p.k_z - 1.0) > 1e-6) {
    err("k_psi+k_z", "must sum to 1, got " + Num(p.k_psi + p.k_z));
  }
  positive("control_period_s", p.control_period_s);
  positive("window_horizon_s", p.window_horizon_s);
  if (!(p.prediction_dt_s > p.control_period_s)) {
    err("prediction_dt_s",
        "must be > control_period_s (the Table's range), got " + Num(p.prediction_dt_s));
  }
  positive("r_drone_m", p.r_drone_m);
  positive("h_drone_m", p.h_drone_m);
  positive("swept_spacing_m", p.swept_spacing_m);
  if (!(p.r_search_m > p.r_drone_m)) {
    err("r_search_m", "must be > r_drone_m, got " + Num(p.r_search_m));
  }
  const double pi = std::numbers::pi;
  for (const auto& [name, v] : {std::pair{"psi_max_beam_rad", p.psi_max_beam_rad},
                                std::pair{"theta_max_beam_rad", p.theta_max_beam_rad}}) {
    if (v < 0.0 || v > pi + 1e-12) err(name, "must be in [0, pi], got " + Num(v));
  }
  positive("delta_psi_rad", p.delta_psi_rad);
  positive("delta_theta_rad", p.delta_theta_rad);
  positive("v_step_x", p.v_step_x);
  positive("v_step_z", p.v_step_z);
  positive("w_step_z", p.w_step_z);
  positive("v_max_x", p.v_max_x);
  positive("v_max_z", p.v_max_z);
  positive("w_max_z", p.w_max_z);
  positive("a_max_x", p.a_max_x);
  positive("a_max_z", p.a_max_z);
  positive("w_acc_max_z", p.w_acc_max_z);
  if (p.cast_backend != CastBackend::kDense && p.cast_backend != CastBackend::kOctomap) {
    err("cast_backend", "must be dense or octomap");
  }
  if (!r.ok()) return r;
  CheckSizeLimits(p, err);
  if (!r.ok()) return r;

  auto warn = [&r](bool holds, const std::string& inequality, const std::string& values) {
    if (!holds)
      r.warnings.push_back("Appendix A/Table: " + inequality + " does not hold (" + values + ")");
  };
  warn(p.beta > p.alpha, "beta > alpha", Num(p.beta) + " <= " + Num(p.alpha));
  const double rhs = p.alpha * p.w_max_z * p.prediction_dt_s / pi;
  warn(p.beta * p.lambda_psi > rhs, "beta*lambda_psi > alpha*w_max_z*prediction_dt/pi",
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
