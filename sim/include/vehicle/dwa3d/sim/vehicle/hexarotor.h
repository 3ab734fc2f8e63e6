// Hexarotor description: rotor geometry, motor model and body drag of the paper's DJI F550
// hexarotor (3.65 kg, 0.8 m, models/hexarotor_f550.xml).
//
// Frames: body B has x forward, y left, z up; origin at the centre of mass for RotorGeometry.
// Units SI. Plain values; MotorBank is a small state machine owned by one thread.
#pragma once

#include <Eigen/Core>
#include <array>

namespace dwa3d::sim::vehicle {

inline constexpr int kNumRotors = 6;
using RotorVector = Eigen::Matrix<double, kNumRotors, 1>;  // one value per rotor, rotor_1 first

struct Rotor {
  Eigen::Vector3d p_B = Eigen::Vector3d::Zero();  // hub position relative to the centre of mass, m
  // +1: counter-clockwise seen from above (angular velocity +z_B), so its drag torque on the body
  // is -z_B; -1: clockwise, drag torque +z_B.
  int spin = 1;
};
using RotorGeometry = std::array<Rotor, kNumRotors>;

// Nominal F550 layout (hub at origin): arm 0.275 m (half the 0.550 m motor-to-motor diagonal),
// azimuth 30 + 60 i deg from body x, hubs at z = 0.05 m, spins + - + - + -.
RotorGeometry F550Geometry();

// Motor + propeller: T = k_f w^2, drag torque Q = k_m w^2, first-order lag on w.
// Sources:
//  * Thrust limits: Appendix A puts 6.57 N per rotor (hover at 25 deg tilt) at ~50 % throttle;
//    with PX4's default linear thrust curve (THR_MDL_FAC = 0) that is half of the maximum, so
//    T_max = 2 x 6.57 = 13.14 N (thrust/weight 2.2; level hover 5.97 N = 45 %).
//  * w_max = 1000 rad/s (~9500 rpm, typical for 10" props on ~400 KV motors on 6S), so
//    k_f = T_max / w_max^2 = 1.314e-5 N s^2.
//  * k_m / k_f = 0.016 m: a 10x4.5 prop has C_T ~ 0.11, C_P ~ 0.045 (UIUC propeller data),
//    Q/T = C_P D / (2 pi C_T) = 0.016 m at D = 0.254 m.
//  * Lag 30 ms: mid-range of 20-50 ms measured for this motor class (PX4 SITL uses 12.5 ms up /
//    25 ms down for the Typhoon H480).
//  * T_min = 0: the mixer may stop a motor (no idle thrust).
struct MotorParams {
  double k_f_N_s2 = 13.14 / (1000.0 * 1000.0);
  double k_m_Nm_s2 = 0.016 * 13.14 / (1000.0 * 1000.0);
  double time_constant_s = 0.030;
  double thrust_min_N = 0.0;
  double thrust_max_N = 13.14;

  double TorquePerThrust_m() const { return k_m_Nm_s2 / k_f_N_s2; }
  // Throws std::invalid_argument naming the field and the reason.
  void Validate() const;
};

// Linear air drag on the body, the K_ft terms of Appendix A: F_B = -K_ft (.) v_air_B, where
// v_air_B is the velocity relative to the air (so wind enters here). Mass-normalised 0.4 1/s
// horizontally and 0.2 1/s vertically (rotor drag of multirotors is ~0.3-0.5 1/s, Faessler et
// al., RA-L 2018), times 3.65 kg.
struct DragParams {
  Eigen::Vector3d k_ft_B_N_per_mps{1.46, 1.46, 0.73};
  void Validate() const;
};

// The six motors' speeds. Thrust commands are clamped to the limits, converted to a speed
// command, and the speed follows with the first-order lag (exact discretisation).
class MotorBank {
 public:
  explicit MotorBank(const MotorParams& params);
  // All motors at the speed giving `thrust_N` each (e.g. hover).
  void SetSteadyThrust(double thrust_N);
  // Advances by dt_s towards `thrust_cmd_N` (each clamped to [thrust_min_N, thrust_max_N]).
  void Step(const RotorVector& thrust_cmd_N, double dt_s);
  RotorVector Thrusts_N() const;       // k_f w^2, always within the limits
  RotorVector DragTorques_Nm() const;  // k_m w^2 (magnitude; the sign comes from the spin)
  const RotorVector& Speeds_radps() const { return omega_radps_; }
  const MotorParams& params() const { return params_; }

 private:
  MotorParams params_;
  RotorVector omega_radps_ = RotorVector::Zero();
};

}  // namespace dwa3d::sim::vehicle
