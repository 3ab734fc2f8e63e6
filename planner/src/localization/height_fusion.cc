#include "dwa3d/localization/height_fusion.h"

#include <cmath>
#include <stdexcept>

namespace dwa3d {

ValidationReport HeightFusionParams::Validate() const {
  ValidationReport r;
  if (!(odometry_weight >= 0.0 && odometry_weight <= 1.0)) {
    r.Error("odometry_weight", "must be in [0, 1]");
  }
  if (!(max_step_m > 0.0)) r.Error("max_step_m", "must be > 0 (+inf disables)");
  return r;
}

HeightFusion::HeightFusion(const HeightFusionParams& params) : params_(params) {
  const ValidationReport report = params_.Validate();
  if (!report.ok()) {
    throw std::invalid_argument("HeightFusionParams." + report.errors.front().ToString());
  }
}

void HeightFusion::Reset() {
  z_m_ = 0.0;
  z_odo_prev_m_.reset();
  height_prev_m_.reset();
  last_step_ = HeightFusionStep::kNone;
}

double HeightFusion::Update(double z_odo_m, std::optional<double> height_1d_m) {
  if (!std::isfinite(z_odo_m)) throw std::invalid_argument("HeightFusion: z_odo_m must be finite");
  if (height_1d_m && !std::isfinite(*height_1d_m)) height_1d_m.reset();
  if (!z_odo_prev_m_) {
    z_m_ = z_odo_m;
    last_step_ = HeightFusionStep::kInitialised;
  } else {
    const double dz_odo = z_odo_m - *z_odo_prev_m_;
    if (!height_1d_m) {
      z_m_ += dz_odo;
      last_step_ = HeightFusionStep::kNoReading;
    } else if (!height_prev_m_) {
      z_m_ += dz_odo;
      last_step_ = HeightFusionStep::kReanchored;
    } else {
      const double dh = *height_1d_m - *height_prev_m_;
      if (std::abs(dh - dz_odo) > params_.max_step_m) {
        z_m_ += dz_odo;
        last_step_ = HeightFusionStep::kFloorStep;
      } else {
        const double w = params_.odometry_weight;
        z_m_ += w * dz_odo + (1.0 - w) * dh;
        last_step_ = HeightFusionStep::kFused;
      }
    }
  }
  z_odo_prev_m_ = z_odo_m;
  height_prev_m_ = height_1d_m;
  return z_m_;
}

}  // namespace dwa3d
