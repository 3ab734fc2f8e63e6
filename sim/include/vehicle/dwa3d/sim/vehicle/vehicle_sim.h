// The simulated hexarotor: MuJoCo rigid body + motors + mixer + flight controller + wind, stepped
// at the model's timestep (1 kHz in models/hexarotor_f550.xml) as mj_step1 -> rotor, drag and
// wind forces into xfrc_applied -> mj_step2. The controller runs every
// round(1 / (rate_hz * timestep)) physics steps and its thrusts are held in between (zero-order
// hold, like a real ESC update).
//
// A run never resets silently: every step checks the command, MuJoCo's warning counters, the
// recorded mju_warning messages, mju_error (MujocoError) and the state for non-finite values;
// on any of them the vehicle is "diverged" and refuses to step further.
//
// Ownership: VehicleSim owns its mjModel and mjData; model()/data() are for read-only observers
// (sensors, loggers) between steps. Not thread-safe; not copyable.
#pragma once

#include <array>
#include <string>

#include "dwa3d/sim/mujoco_handle.h"
#include "dwa3d/sim/vehicle/disturbances.h"
#include "dwa3d/sim/vehicle/flight_controller.h"
#include "dwa3d/sim/vehicle/hexarotor.h"
#include "dwa3d/sim/vehicle/mixer.h"

namespace dwa3d::sim::vehicle {

struct VehicleSimConfig {
  std::string body_name = "hexarotor";  // freejoint body with sites rotor_1 .. rotor_6
  std::array<int, kNumRotors> rotor_spin{1, -1, 1, -1, 1, -1};  // see Rotor::spin
  MotorParams motor;
  DragParams drag;
  FlightControllerConfig controller;
  WindConfig wind;
  void Validate() const;  // throws std::invalid_argument naming the field
};

class VehicleSim {
 public:
  // Throws std::invalid_argument if the configuration is invalid or the model lacks the body,
  // its free joint or the rotor sites, or if the controller period is not a whole number of
  // physics steps.
  VehicleSim(ModelPtr model, const VehicleSimConfig& config);
  VehicleSim(const VehicleSim&) = delete;
  VehicleSim& operator=(const VehicleSim&) = delete;

  // Level at p_W (body origin) with the given yaw, at rest, motors spinning at hover thrust,
  // controller reset, time 0, not diverged.
  void ResetToHover(const Eigen::Vector3d& p_W, double yaw_rad);

  // One physics step under `command`. Returns false once the run has diverged.
  bool Step(const VelocityCommand& command);

  // Places a mocap body (a scripted obstacle) at p_W; the next Step() moves it there.
  // Throws std::out_of_range for an id outside [0, model.nmocap).
  void SetMocapPosition(int mocap_id, const Eigen::Vector3d& p_W);

  // MuJoCo makes a contact only where two geoms are nearer than their margin. A caller that knows
  // every geom is farther than that from the drone (run::ClearanceMonitor) may skip collision
  // detection for the next steps: they are then exactly the steps with it. Only the drone may be
  // a dynamic body (model.nv == 6): other free bodies need their contacts. On by default.
  void SetCollisionDetection(bool enabled);
  // The largest geom margin (m): collisions can only appear below it.
  double max_geom_margin_m() const;

  bool diverged() const { return !divergence_reason_.empty(); }
  // Why the run diverged, with the simulated time; empty while it has not.
  const std::string& divergence_reason() const { return divergence_reason_; }

  double time_s() const { return data_->time; }
  double timestep_s() const { return model_->opt.timestep; }
  RigidBodyState State() const;
  RotorVector Thrusts_N() const { return motors_.Thrusts_N(); }
  Eigen::Vector3d Wind_W() const { return wind_W_; }
  const ControlOutput& last_control() const { return control_; }
  const Allocation& last_allocation() const { return allocation_; }
  const Mixer& mixer() const { return mixer_; }
  const AirframeInfo& airframe() const { return airframe_; }
  const RotorGeometry& rotors() const { return rotors_; }
  const VehicleSimConfig& config() const { return config_; }
  const mjModel& model() const { return *model_; }
  const mjData& data() const { return *data_; }
  int body_id() const { return body_id_; }

 private:
  void ApplyForces();
  void Diverge(const std::string& reason);
  bool CheckStep();

  VehicleSimConfig config_;
  ModelPtr model_;
  DataPtr data_;
  int body_id_ = -1;
  int qpos_adr_ = -1;
  int qvel_adr_ = -1;
  std::array<int, kNumRotors> site_ids_{};
  RotorGeometry rotors_{};
  AirframeInfo airframe_;
  Mixer mixer_;
  MotorBank motors_;
  FlightController controller_;
  WindModel wind_;
  int control_decimation_ = 1;
  long step_count_ = 0;
  ControlOutput control_;
  Allocation allocation_;
  Eigen::Vector3d wind_W_ = Eigen::Vector3d::Zero();
  std::string divergence_reason_;
};

// Rotor hub positions relative to the body's centre of mass, from the model's rotor_1..6 sites.
// Throws std::invalid_argument if a site is missing or not on `body_id`.
RotorGeometry RotorGeometryFromModel(const mjModel& model, int body_id,
                                     const std::array<int, kNumRotors>& spin);

// Mass (subtree) and the diagonal of the inertia about the centre of mass in body axes.
AirframeInfo AirframeFromModel(const mjModel& model, int body_id);

}  // namespace dwa3d::sim::vehicle
