#include "dwa3d/sim/run/loop.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>

namespace dwa3d::sim::run {
namespace {

int StepsPer(double period_s, double timestep_s, const char* field) {
  const double n = period_s / timestep_s;
  const long r = std::lround(n);
  if (!(r >= 1 && std::abs(n - static_cast<double>(r)) < 1e-6)) {
    throw std::invalid_argument(std::string("SimulationConfig.") + field +
                                ": must be a whole number of physics steps");
  }
  return static_cast<int>(r);
}

}  // namespace

SensorSchedule::SensorSchedule(double navigator_period_s, double lidar_period_s, double timestep_s)
    : physics_per_nav(StepsPer(navigator_period_s, timestep_s, "navigator_period_s")),
      physics_per_lidar(StepsPer(lidar_period_s, timestep_s, "lidar.rate_hz")) {}

LidarFeed::LidarFeed(std::vector<sensors::LidarFrozen> frozen) : frozen_(std::move(frozen)) {}

bool LidarFeed::NeedsScan(double t_s) const { return !sensors::ActiveAt(frozen_, t_s) || !held_; }

std::optional<PointCloud> LidarFeed::Deliver(const sensors::LidarFrame* frame, double t_s) {
  const sensors::LidarFrozen* frozen = sensors::ActiveAt(frozen_, t_s);
  if (!frame && !(frozen && held_)) return std::nullopt;
  PointCloud cloud;
  if (frame) {
    cloud.X_WS = frame->X_WS;
    cloud.stamp_s = frame->stamp_s;
    cloud.points_S.reserve(frame->points.size());
    for (const auto& p : frame->points) cloud.points_S.push_back(p.p_S);
    if (!frozen_.empty()) held_ = cloud;
  } else {  // fault: the last frame again
    cloud = *held_;
    if (frozen->restamp) cloud.stamp_s = t_s;
  }
  return cloud;
}

Eigen::Isometry3d PoseEstimate::Correct(const Eigen::Isometry3d& X_WS) const {
  // Two products, not one with C_W: the runs' poses are bit for bit those of this order.
  Eigen::Isometry3d X = X_WS;
  if (drift) X = C_drift_W * X;
  if (fault_W) X = *fault_W * X;
  return X;
}

Estimator::Estimator(const sensors::LocalizationConfig& localization,
                     const Eigen::Vector3d& rangefinder_direction_R,
                     std::vector<sensors::PoseFault> faults, std::uint64_t seed,
                     std::vector<sensors::OdometryZDrift> z_drift)
    : rangefinder_direction_R_(rangefinder_direction_R),
      faults_(std::move(faults)),
      z_drift_(std::move(z_drift)) {
  if (localization.mode != sensors::LocalizationMode::kDrift) return;
  odometry_.emplace(localization, seed);
  if (localization.height_fusion) {
    HeightFusionParams fusion;
    fusion.odometry_weight = localization.fusion_weight;
    height_fusion_.emplace(fusion);
  }
}

PoseEstimate Estimator::Estimate(double t_s, const Eigen::Isometry3d& X_WB,
                                 std::optional<double> range_m, const Eigen::Isometry3d* X_WR,
                                 bool navigating) {
  PoseEstimate e;
  e.X_WB = X_WB;
  if (drifts()) {
    if (odometry_) {
      odometry_->AdvanceTo(t_s);
      e.X_WB = odometry_->Estimate(X_WB);
    }
    // Only when there is one: without, the estimate stays bit for bit the odometry's.
    if (!z_drift_.empty()) e.X_WB.translation().z() += sensors::OdometryZDriftAt(z_drift_, t_s);
    if (height_fusion_) {
      std::optional<double> height_m;
      if (range_m && X_WR) {
        height_m =
            BodyHeightAboveFloor(*range_m, rangefinder_direction_R_, *X_WR, X_WB.translation());
      }
      e.X_WB.translation().z() = height_fusion_->Update(e.X_WB.translation().z(), height_m);
    }
    e.drift = true;
    e.C_drift_W = e.X_WB * X_WB.inverse();
    e.C_W = e.C_drift_W;
  }
  const sensors::PoseFault* fault = navigating ? sensors::ActiveAt(faults_, t_s) : nullptr;
  if (fault) {
    Eigen::Isometry3d F = Eigen::Isometry3d::Identity();
    if (fault->nan) {
      F.matrix().setConstant(std::numeric_limits<double>::quiet_NaN());
    } else {
      F.translation() = fault->offset_W;
    }
    e.X_WB = F * e.X_WB;
    e.C_W = F * e.C_W;
    e.fault_W = F;
  }
  return e;
}

double BodyHeightAboveFloor(double range_m, const Eigen::Vector3d& direction_R,
                            const Eigen::Isometry3d& X_WR, const Eigen::Vector3d& p_WB) {
  const Eigen::Vector3d d_W = X_WR.linear() * direction_R;
  return -range_m * d_W.z() + (p_WB.z() - X_WR.translation().z());
}

std::optional<double> RangeFeed::Deliver(std::optional<double> measured_m, double t_s) {
  if (sensors::ActiveAt(stuck_, t_s) && last_) return *last_;  // fault: the last reading again
  last_ = measured_m;
  return measured_m;
}

CommandLink::CommandLink(std::vector<sensors::PlannerOverrun> overruns, int physics_per_nav)
    : overruns_(std::move(overruns)), physics_per_nav_(physics_per_nav) {}

void CommandLink::DeliverDue(long step) {
  if (late_pending_ && step >= late_step_) {
    flown_ = late_;
    late_pending_ = false;
  }
}

void CommandLink::Send(const Twist& command, double t_s, long step) {
  if (const sensors::PlannerOverrun* o = sensors::ActiveAt(overruns_, t_s)) {
    late_ = command;  // fault: the command arrives late_cycles periods late
    late_pending_ = true;
    late_step_ = step + static_cast<long>(o->late_cycles) * physics_per_nav_;
    busy_until_step_ = late_step_;
  } else {
    flown_ = command;
  }
}

MoverStage::MoverStage(const std::vector<SimulationConfig::MovingBody>& movers) {
  for (const auto& mb : movers) {
    movers_.emplace_back(mb.script);
    records_.push_back({mb.body, -1.0, false, mb.script.waypoints_W.front(),
                        std::numeric_limits<double>::infinity()});
  }
  positions_W_.resize(movers_.size());
}

const std::vector<Eigen::Vector3d>& MoverStage::Advance(double t_s,
                                                        const Eigen::Vector3d& drone_p_W,
                                                        double drone_speed_xy_mps,
                                                        const Eigen::Vector3d& goal_W) {
  for (std::size_t k = 0; k < movers_.size(); ++k) {
    const Eigen::Vector3d& p = movers_[k].Advance(t_s, drone_p_W, drone_speed_xy_mps, goal_W);
    positions_W_[k] = p;
    RunResult::MoverRecord& rec = records_[k];
    rec.start_t_s = movers_[k].started() ? movers_[k].start_time_s() : -1.0;
    rec.stopped = movers_[k].stopped();
    rec.final_W = p;
    rec.min_distance_xy_m = std::min(rec.min_distance_xy_m, (p - drone_p_W).head<2>().norm());
  }
  return positions_W_;
}

bool DroneTouches(const mjData& data, const std::vector<char>& is_drone_geom) {
  bool touching = false;
  for (int i = 0; i < data.ncon; ++i) {
    const mjContact& con = data.contact[i];
    const bool a = is_drone_geom[static_cast<std::size_t>(con.geom1)] != 0;
    const bool b = is_drone_geom[static_cast<std::size_t>(con.geom2)] != 0;
    touching = touching || (a != b && con.dist < 0);
  }
  return touching;
}

PhysicsStage::PhysicsStage(vehicle::VehicleSim* vehicle, const ClearanceProbe& probe,
                           double tolerance_m, double range_m, std::vector<char> is_drone_geom)
    : vehicle_(vehicle),
      monitor_(probe, tolerance_m),
      range_m_(range_m),
      is_drone_geom_(std::move(is_drone_geom)),
      skip_collisions_above_m_(vehicle->max_geom_margin_m() + kCollisionSkipMargin_m),
      last_clearance_m_(-std::numeric_limits<double>::infinity()) {}

bool PhysicsStage::Step(const Twist& command) {
  vehicle_->SetCollisionDetection(!(last_clearance_m_ > skip_collisions_above_m_));
  return vehicle_->Step({command.vx_mps, command.vz_mps, command.wz_radps});
}

PhysicsStage::Contact PhysicsStage::Measure() {
  // Clearance every step (exact or its bound); a collision is MuJoCo's own contact between the
  // drone and anything.
  const mjData& d = vehicle_->data();
  Contact c;
  c.clearance_m = monitor_.Sample(d, range_m_);
  last_clearance_m_ = c.clearance_m;
  c.touching = DroneTouches(d, is_drone_geom_);
  return c;
}

RunMetrics::RunMetrics(RunResult* result, double clearance_range_m,
                       const Eigen::Vector3d& start_p_W)
    : r_(result),
      range_m_(clearance_range_m),
      cycle_clearance_m_(clearance_range_m),
      last_p_W_(start_p_W) {
  r_->min_clearance_m = clearance_range_m;
  r_->time_below_clearance_s.assign(std::size(kClearanceThresholds_m), 0.0);
}

void RunMetrics::OnCycle(const vehicle::RigidBodyState& x, bool navigating) {
  if (navigating) {
    const double speed = std::hypot(x.v_W.x(), x.v_W.y());
    speed_sum_ += speed;
    ++speed_samples_;
    r_->max_speed_xy_mps = std::max(r_->max_speed_xy_mps, speed);
    r_->path_length_m += (x.p_W - last_p_W_).norm();
  }
  last_p_W_ = x.p_W;
}

void RunMetrics::OnOutput(const NavigatorOutput& out, const std::vector<Eigen::Vector3d>& path_W,
                          double t_s) {
  r_->emergency_brakes += out.state == NavigatorState::kEmergencyBrake ? 1 : 0;
  r_->replans += out.replanned ? 1 : 0;
  if (out.replanned && !path_W.empty() &&
      (r_->paths.empty() || r_->paths.back().waypoints_W != path_W)) {
    r_->paths.push_back({t_s, path_W, out.plan_iterations, out.plan_ended_by});
  }
}

void RunMetrics::OnStep(double clearance_m, double timestep_s) {
  cycle_clearance_m_ = std::min(cycle_clearance_m_, clearance_m);
  r_->min_clearance_m = std::min(r_->min_clearance_m, clearance_m);
  for (std::size_t k = 0; k < r_->time_below_clearance_s.size(); ++k) {
    if (clearance_m < kClearanceThresholds_m[k]) r_->time_below_clearance_s[k] += timestep_s;
  }
}

double RunMetrics::TakeCycleClearance() {
  const double c = cycle_clearance_m_;
  cycle_clearance_m_ = range_m_;
  return c;
}

void RunMetrics::Finish() {
  r_->mean_speed_xy_mps = speed_samples_ > 0 ? speed_sum_ / speed_samples_ : 0.0;
}

bool ProgressWatch::OnGoalIndex(std::size_t goal_index) {
  if (goal_index == goal_index_) return false;
  goal_index_ = goal_index;
  best_distance_m_ = std::numeric_limits<double>::infinity();
  return true;
}

bool ProgressWatch::Stuck(double t_s, double distance_m) {
  if (distance_m < best_distance_m_ - 0.1) {
    best_distance_m_ = distance_m;
    best_t_s_ = t_s;
    return false;
  }
  return t_s - best_t_s_ > stuck_after_s_;
}

void EventTracker::OnFrame(const sensors::LidarFrame& frame) {
  for (std::size_t i = 0; i < frame.points.size() && !obstacle_seen_; ++i) {
    const int g = frame.points[i].geom_id;
    obstacle_seen_ = g >= 0 && is_obstacle_geom_[static_cast<std::size_t>(g)];
    if (obstacle_seen_) pending_ |= kEventFirstObstacle;
  }
}

void EventTracker::OnOutput(const NavigatorOutput& out, bool new_goal, std::size_t goals) {
  if (!started_) pending_ |= kEventStart;
  started_ = true;
  const bool brake = out.state == NavigatorState::kEmergencyBrake;
  if (brake && !braking_) pending_ |= kEventEmergencyBrake;
  braking_ = brake;
  if (new_goal && out.goal_index < goals) pending_ |= kEventGoalReached;
}

unsigned EventTracker::Take() {
  const unsigned e = pending_;
  pending_ = 0;
  return e;
}

}  // namespace dwa3d::sim::run
