#include "dwa3d/sim/vehicle/mixer.h"

#include <Eigen/QR>
#include <algorithm>
#include <limits>
#include <stdexcept>

namespace dwa3d::sim::vehicle {

EffectivenessMatrix ComputeEffectiveness(const RotorGeometry& rotors, double torque_per_thrust_m) {
  EffectivenessMatrix b;
  for (int i = 0; i < kNumRotors; ++i) {
    const Rotor& r = rotors[static_cast<size_t>(i)];
    // Thrust T along +z_B at p_B: torque p_B x (0, 0, T) = (y T, -x T, 0); drag torque -spin c T.
    b.col(i) << 1.0, r.p_B.y(), -r.p_B.x(), -r.spin * torque_per_thrust_m;
  }
  return b;
}

Mixer::Mixer(const RotorGeometry& rotors, const MotorParams& motor)
    : effectiveness_(ComputeEffectiveness(rotors, motor.TorquePerThrust_m())),
      thrust_min_N_(motor.thrust_min_N),
      thrust_max_N_(motor.thrust_max_N) {
  motor.Validate();
  const Eigen::CompleteOrthogonalDecomposition<EffectivenessMatrix> cod(effectiveness_);
  if (cod.rank() < 4) {
    throw std::invalid_argument("rotor geometry cannot control thrust, roll, pitch and yaw");
  }
  pinv_ = cod.pseudoInverse();
  if ((pinv_.col(0).array() <= 0.0).any()) {
    throw std::invalid_argument("rotor geometry: every rotor must carry collective thrust");
  }
}

Allocation Mixer::Allocate(const Wrench& wrench) const {
  if (!wrench.allFinite()) throw std::invalid_argument("Mixer::Allocate: non-finite wrench");
  const RotorVector b = pinv_.col(0);  // thrusts per newton of collective
  const RotorVector a = pinv_.col(1) * wrench[1] + pinv_.col(2) * wrench[2];  // roll + pitch
  const RotorVector y = pinv_.col(3) * wrench[3];                             // yaw
  const double lo = thrust_min_N_;
  const double hi = thrust_max_N_;

  Allocation out;
  // 1. Roll/pitch: the largest scale k in [0, 1] for which some collective F fits every rotor:
  //    for all i, j: (lo - k a_i) / b_i <= (hi - k a_j) / b_j.
  double k = 1.0;
  for (int i = 0; i < kNumRotors; ++i) {
    for (int j = 0; j < kNumRotors; ++j) {
      const double coef = a[j] / b[j] - a[i] / b[i];
      const double rhs = hi / b[j] - lo / b[i];
      if (coef > 0.0) k = std::min(k, rhs / coef);
    }
  }
  k = std::max(k, 0.0);
  out.roll_pitch_scale = k;

  // 2. Collective: the commanded value, moved into the range that keeps roll/pitch feasible.
  double f_lo = -std::numeric_limits<double>::infinity();
  double f_hi = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kNumRotors; ++i) {
    f_lo = std::max(f_lo, (lo - k * a[i]) / b[i]);
    f_hi = std::min(f_hi, (hi - k * a[i]) / b[i]);
  }
  const double f = std::clamp(wrench[0], f_lo, std::max(f_lo, f_hi));
  out.thrust_limited = f != wrench[0];
  const RotorVector u0 = k * a + f * b;

  // 3. Yaw: the largest scale s in [0, 1] that keeps every rotor within the limits.
  double s = 1.0;
  for (int i = 0; i < kNumRotors; ++i) {
    if (y[i] > 0.0) s = std::min(s, (hi - u0[i]) / y[i]);
    if (y[i] < 0.0) s = std::min(s, (lo - u0[i]) / y[i]);
  }
  s = std::max(s, 0.0);
  out.yaw_scale = s;

  // The clamp only removes round-off at the limits.
  out.thrusts_N = (u0 + s * y).cwiseMax(lo).cwiseMin(hi);
  out.achieved = effectiveness_ * out.thrusts_N;
  return out;
}

}  // namespace dwa3d::sim::vehicle
