// HeightFusion: the paper's height estimate from LiDAR odometry and a downward 1D LiDAR (section
// "Localization"). It fuses increments, not absolute values, so the odometry's accumulated z
// drift is replaced by the rangefinder's (drift-free) height changes:
//   z_k = z_{k-1} + w (z_odo_k - z_odo_{k-1}) + (1 - w) (h_k - h_{k-1})
// z_odo: the odometry's z of the body in W (m); h: the rangefinder's height of the body above the
// floor point below it (m; any constant offset cancels). w = 1: odometry only; w = 0: rangefinder
// increments only. The first update initialises z to z_odo.
//
// Missing reading (no return, dropout, out of range): that step uses the odometry increment alone
// (as w = 1) and the rangefinder chain is broken: the next reading only re-anchors h_{k-1}, so
// its increment is never taken across the gap (the floor may have changed meanwhile).
//
// Floor changes: the formula assumes a flat floor. A floor that rises by d under the drone (a
// step, an obstacle passing below, a slope flown over) reads as the drone sinking by d, and z
// takes -(1 - w) d of it as a lasting error; a slope rising s per metre of flight adds -(1 - w) s
// per metre. A step shows as a disagreement between the two increments within one update:
// when |(h_k - h_{k-1}) - (z_odo_k - z_odo_{k-1})| > max_step_m the step uses the odometry
// increment alone and h re-anchors on the new floor (set max_step_m to +inf for the plain
// formula). Slopes and steps below max_step_m per update still bias z as above.
//
// Not thread-safe; one instance per vehicle. Units: metres.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dwa3d/validation.h"

namespace dwa3d {

struct HeightFusionParams {
  double odometry_weight = 0.3;  // w in [0, 1]
  // Per-update disagreement of the two increments taken as a floor step (m); > 0, may be +inf.
  double max_step_m = 0.1;

  // Empty when valid; otherwise one message per bad field, naming it.
  ValidationReport Validate() const;
};

// How the last Update combined its inputs.
enum class HeightFusionStep {
  kNone,         // no update yet
  kInitialised,  // first update: z = z_odo
  kFused,        // the formula
  kNoReading,    // odometry increment only: no rangefinder reading
  kReanchored,   // odometry increment only: first reading after a gap (or the start)
  kFloorStep,    // odometry increment only: the increments disagreed by > max_step_m
};

class HeightFusion {
 public:
  // Throws std::invalid_argument when params.Validate() fails.
  explicit HeightFusion(const HeightFusionParams& params = {});

  // One iteration k: the odometry's z (m, finite) and the rangefinder height (m), or nullopt when
  // there is no reading. A non-finite height counts as no reading. Returns the fused z (m).
  double Update(double z_odo_m, std::optional<double> height_1d_m);

  double z_m() const { return z_m_; }  // 0 before the first update
  HeightFusionStep last_step() const { return last_step_; }
  const HeightFusionParams& params() const { return params_; }
  void Reset();

 private:
  HeightFusionParams params_;
  double z_m_ = 0.0;
  std::optional<double> z_odo_prev_m_;
  std::optional<double> height_prev_m_;
  HeightFusionStep last_step_ = HeightFusionStep::kNone;
};

}  // namespace dwa3d
