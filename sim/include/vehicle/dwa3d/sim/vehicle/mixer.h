// Control allocation for the hexarotor: wrench (collective thrust, roll, pitch, yaw torques) to
// six rotor thrusts.
//
// The effectiveness matrix is a pure function of the rotor geometry (PX4 control allocation
// style); allocation uses its pseudo-inverse, and on saturation keeps roll/pitch first, then
// collective thrust, then yaw, as PX4's sequential desaturation does. Every returned thrust is
// within [thrust_min_N, thrust_max_N]. Mixer is immutable after construction: thread-safe.
#pragma once

#include <Eigen/Core>

#include "dwa3d/sim/vehicle/hexarotor.h"

namespace dwa3d::sim::vehicle {

// Rows: collective thrust along +z_B (N), torques about x_B, y_B, z_B at the centre of mass (N m).
using Wrench = Eigen::Vector4d;
using EffectivenessMatrix = Eigen::Matrix<double, 4, kNumRotors>;

// Column i = wrench of 1 N on rotor i: [1, y_i, -x_i, -spin_i * torque_per_thrust_m].
EffectivenessMatrix ComputeEffectiveness(const RotorGeometry& rotors, double torque_per_thrust_m);

struct Allocation {
  RotorVector thrusts_N = RotorVector::Zero();
  Wrench achieved = Wrench::Zero();  // effectiveness * thrusts_N
  double roll_pitch_scale = 1.0;     // 1 = roll/pitch torques delivered in full
  double yaw_scale = 1.0;            // 1 = yaw torque delivered in full
  bool thrust_limited = false;       // collective moved to fit roll/pitch within the limits
  bool Saturated() const { return roll_pitch_scale < 1.0 || yaw_scale < 1.0 || thrust_limited; }
};

class Mixer {
 public:
  // Throws std::invalid_argument if the geometry cannot produce all four wrench axes or if some
  // rotor does not contribute to collective thrust through the pseudo-inverse.
  Mixer(const RotorGeometry& rotors, const MotorParams& motor);

  // `wrench` must be finite (std::invalid_argument otherwise).
  Allocation Allocate(const Wrench& wrench) const;

  const EffectivenessMatrix& effectiveness() const { return effectiveness_; }
  const Eigen::Matrix<double, kNumRotors, 4>& pseudo_inverse() const { return pinv_; }

 private:
  EffectivenessMatrix effectiveness_;
  Eigen::Matrix<double, kNumRotors, 4> pinv_;
  double thrust_min_N_;
  double thrust_max_N_;
};

}  // namespace dwa3d::sim::vehicle
