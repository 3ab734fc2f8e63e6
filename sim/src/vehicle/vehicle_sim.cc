#include "dwa3d/sim/vehicle/vehicle_sim.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

namespace dwa3d::sim::vehicle {
namespace {

const mjModel& Require(const ModelPtr& model) {
  if (!model) throw std::invalid_argument("VehicleSim: null model");
  return *model;
}

int FindFreeBody(const mjModel& m, const std::string& name) {
  const int id = mj_name2id(&m, mjOBJ_BODY, name.c_str());
  if (id < 0) throw std::invalid_argument("model has no body named '" + name + "'");
  if (m.body_jntnum[id] != 1 || m.jnt_type[m.body_jntadr[id]] != mjJNT_FREE) {
    throw std::invalid_argument("body '" + name + "' must have exactly one free joint");
  }
  return id;
}

Eigen::Vector3d Vec(const mjtNum* v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

Eigen::Matrix3d Mat(const mjtNum* m) {  // MuJoCo stores 3x3 matrices row-major
  Eigen::Matrix3d r;
  r << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
  return r;
}

}  // namespace

void VehicleSimConfig::Validate() const {
  for (int s : rotor_spin) {
    if (s != 1 && s != -1) throw std::invalid_argument("rotor_spin entries must be +1 or -1");
  }
  motor.Validate();
  drag.Validate();
  controller.Validate();
  const ValidationReport w = wind.Validate();
  if (!w.ok()) throw std::invalid_argument("wind." + w.errors.front().ToString());
}

RotorGeometry RotorGeometryFromModel(const mjModel& m, int body_id,
                                     const std::array<int, kNumRotors>& spin) {
  RotorGeometry rotors;
  const Eigen::Vector3d com_B = Vec(m.body_ipos + 3 * body_id);
  for (int i = 0; i < kNumRotors; ++i) {
    const std::string name = "rotor_" + std::to_string(i + 1);
    const int site = mj_name2id(&m, mjOBJ_SITE, name.c_str());
    if (site < 0 || m.site_bodyid[site] != body_id) {
      throw std::invalid_argument("model needs site '" + name + "' directly on the vehicle body");
    }
    rotors[static_cast<size_t>(i)].p_B = Vec(m.site_pos + 3 * site) - com_B;
    rotors[static_cast<size_t>(i)].spin = spin[static_cast<size_t>(i)];
  }
  return rotors;
}

AirframeInfo AirframeFromModel(const mjModel& m, int body_id) {
  AirframeInfo a;
  a.mass_kg = m.body_subtreemass[body_id];
  const mjtNum* q = m.body_iquat + 4 * body_id;
  const Eigen::Matrix3d r = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  const Eigen::Matrix3d inertia_B =
      r * Vec(m.body_inertia + 3 * body_id).asDiagonal() * r.transpose();
  a.inertia_B_kgm2 = inertia_B.diagonal();
  a.gravity_mps2 = -m.opt.gravity[2];
  a.Validate();
  return a;
}

VehicleSim::VehicleSim(ModelPtr model, const VehicleSimConfig& config)
    : config_((config.Validate(), config)),
      model_(std::move(model)),
      data_(MakeData(Require(model_))),
      body_id_(FindFreeBody(*model_, config_.body_name)),
      qpos_adr_(model_->jnt_qposadr[model_->body_jntadr[body_id_]]),
      qvel_adr_(model_->jnt_dofadr[model_->body_jntadr[body_id_]]),
      rotors_(RotorGeometryFromModel(*model_, body_id_, config_.rotor_spin)),
      airframe_(AirframeFromModel(*model_, body_id_)),
      mixer_(rotors_, config_.motor),
      motors_(config_.motor),
      controller_(config_.controller, airframe_),
      wind_(config_.wind) {
  for (int i = 0; i < kNumRotors; ++i) {
    const std::string name = "rotor_" + std::to_string(i + 1);
    site_ids_[static_cast<size_t>(i)] = mj_name2id(model_.get(), mjOBJ_SITE, name.c_str());
  }
  const double steps = 1.0 / (config_.controller.rate_hz * model_->opt.timestep);
  control_decimation_ = static_cast<int>(std::lround(steps));
  if (control_decimation_ < 1 || std::abs(steps - control_decimation_) > 1e-6) {
    throw std::invalid_argument("controller period must be a whole number of physics steps");
  }
  ResetToHover(Eigen::Vector3d(0.0, 0.0, 1.0), 0.0);
}

void VehicleSim::ResetToHover(const Eigen::Vector3d& p_W, double yaw_rad) {
  if (!p_W.allFinite() || !std::isfinite(yaw_rad)) {
    throw std::invalid_argument("ResetToHover: non-finite pose");
  }
  mj_resetData(model_.get(), data_.get());
  mjtNum* qpos = data_->qpos + qpos_adr_;
  qpos[0] = p_W.x();
  qpos[1] = p_W.y();
  qpos[2] = p_W.z();
  qpos[3] = std::cos(0.5 * yaw_rad);
  qpos[4] = 0.0;
  qpos[5] = 0.0;
  qpos[6] = std::sin(0.5 * yaw_rad);
  mj_forward(model_.get(), data_.get());
  TakeMujocoWarnings();  // earlier runs' messages are not this run's
  motors_.SetSteadyThrust(airframe_.mass_kg * airframe_.gravity_mps2 / kNumRotors);
  controller_.Reset(State());
  control_ = ControlOutput{};
  allocation_ = Allocation{};
  allocation_.thrusts_N = motors_.Thrusts_N();
  step_count_ = 0;
  wind_ = WindModel(config_.wind);
  wind_W_ = wind_.Velocity_W(0.0);
  divergence_reason_.clear();
}

RigidBodyState VehicleSim::State() const {
  const mjtNum* qpos = data_->qpos + qpos_adr_;
  const mjtNum* qvel = data_->qvel + qvel_adr_;
  RigidBodyState s;
  s.p_W = Vec(qpos);
  s.q_WB = Eigen::Quaterniond(qpos[3], qpos[4], qpos[5], qpos[6]).normalized();
  s.v_W = Vec(qvel);      // free joint: linear velocity of the body origin, world frame
  s.w_B = Vec(qvel + 3);  // free joint: angular velocity, body frame
  return s;
}

void VehicleSim::Diverge(const std::string& reason) {
  // The time before the failing step: MuJoCo may already have reset data_->time to 0.
  char when[64];
  std::snprintf(when, sizeof(when), "diverged at t=%.3f s: ", step_count_ * model_->opt.timestep);
  divergence_reason_ = when + reason;
}

void VehicleSim::SetMocapPosition(int mocap_id, const Eigen::Vector3d& p_W) {
  if (mocap_id < 0 || mocap_id >= model_->nmocap) {
    throw std::out_of_range("VehicleSim::SetMocapPosition: no mocap body " +
                            std::to_string(mocap_id));
  }
  for (int k = 0; k < 3; ++k) data_->mocap_pos[3 * mocap_id + k] = p_W[k];
}

void VehicleSim::SetCollisionDetection(bool enabled) {
  if (model_->nv != 6) enabled = true;
  if (enabled) {
    model_->opt.disableflags &= ~mjDSBL_CONTACT;
  } else {
    model_->opt.disableflags |= mjDSBL_CONTACT;
  }
}

double VehicleSim::max_geom_margin_m() const {
  double m = 0.0;
  for (int g = 0; g < model_->ngeom; ++g) m = std::max(m, model_->geom_margin[g]);
  return m;
}

bool VehicleSim::Step(const VelocityCommand& command) {
  if (diverged()) return false;
  if (!command.AllFinite()) {
    Diverge("non-finite command (vx=" + std::to_string(command.vx_mps) + ", vz=" +
            std::to_string(command.vz_mps) + ", wz=" + std::to_string(command.wz_radps) + ")");
    return false;
  }
  try {
    mj_step1(model_.get(), data_.get());
    if (step_count_ % control_decimation_ == 0) {
      control_ = controller_.Update(State(), command);
      allocation_ = mixer_.Allocate(control_.wrench);
    }
    motors_.Step(allocation_.thrusts_N, model_->opt.timestep);
    wind_W_ = wind_.Velocity_W(data_->time);  // queried every step: the gust train is in time
    if (!config_.wind.region.Contains(State().p_W)) wind_W_.setZero();
    ApplyForces();
    mj_step2(model_.get(), data_.get());
  } catch (const MujocoError& e) {
    Diverge(e.what());
    return false;
  } catch (const std::invalid_argument& e) {  // non-finite state reaching controller or mixer
    Diverge(e.what());
    return false;
  }
  ++step_count_;
  return CheckStep();
}

void VehicleSim::ApplyForces() {
  const Eigen::Matrix3d r_WB = Mat(data_->xmat + 9 * body_id_);
  const Eigen::Vector3d com_W = Vec(data_->xipos + 3 * body_id_);
  const RotorVector thrust_N = motors_.Thrusts_N();
  const RotorVector drag_Nm = motors_.DragTorques_Nm();
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_W = Eigen::Vector3d::Zero();
  for (int i = 0; i < kNumRotors; ++i) {
    const Eigen::Vector3d f_W = thrust_N[i] * r_WB.col(2);
    const Eigen::Vector3d p_W = Vec(data_->site_xpos + 3 * site_ids_[static_cast<size_t>(i)]);
    force_W += f_W;
    // Rotor drag torque opposes the spin: yaw comes from here, not from a body torque.
    torque_W +=
        (p_W - com_W).cross(f_W) - rotors_[static_cast<size_t>(i)].spin * drag_Nm[i] * r_WB.col(2);
  }
  // Linear body drag on the velocity relative to the air (Appendix A's K_ft terms).
  const Eigen::Vector3d v_air_B = r_WB.transpose() * (State().v_W - wind_W_);
  force_W += r_WB * (-config_.drag.k_ft_B_N_per_mps.cwiseProduct(v_air_B));

  mjtNum* xfrc = data_->xfrc_applied + 6 * body_id_;  // force, then torque, at the COM
  for (int k = 0; k < 3; ++k) {
    xfrc[k] = force_W[k];
    xfrc[3 + k] = torque_W[k];
  }
}

bool VehicleSim::CheckStep() {
  const std::vector<std::string> active = ActiveWarnings(*data_);
  const std::vector<std::string> messages = TakeMujocoWarnings();
  if (!active.empty() || !messages.empty()) {
    std::string reason = "MuJoCo warning";
    for (const std::string& w : active) reason += " " + w;
    for (const std::string& w : messages) reason += " '" + w + "'";
    reason += " (MuJoCo resets the state on these: the run cannot go on)";
    Diverge(reason);
    return false;
  }
  for (int i = 0; i < model_->nq; ++i) {
    if (!std::isfinite(data_->qpos[i])) {
      Diverge("non-finite position state");
      return false;
    }
  }
  for (int i = 0; i < model_->nv; ++i) {
    if (!std::isfinite(data_->qvel[i])) {
      Diverge("non-finite velocity state");
      return false;
    }
  }
  return true;
}

}  // namespace dwa3d::sim::vehicle
