// The parts of one closed-loop run, in the order of its data flow (Simulation::Run composes
// them): the sensor schedule, the LiDAR feed with its faults, the pose estimator with drift,
// height fusion and pose faults, the command link with planner overruns, the movers, physics
// with clearance and contacts, and the metrics, progress and events that watch each cycle.
// Each part owns its state and is tested alone (tests/sim/run/test_loop.cc). Not thread-safe.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dwa3d/localization/height_fusion.h"
#include "dwa3d/navigator.h"
#include "dwa3d/sim/run/clearance.h"
#include "dwa3d/sim/run/mover.h"
#include "dwa3d/sim/run/simulation.h"
#include "dwa3d/sim/sensors/faults.h"
#include "dwa3d/sim/sensors/lidar.h"
#include "dwa3d/sim/sensors/odometry.h"
#include "dwa3d/sim/vehicle/vehicle_sim.h"

namespace dwa3d::sim::run {

// Which physics steps carry a LiDAR frame and a navigator cycle (the loop is lockstep on the
// physics clock, so each period is a whole number of steps).
struct SensorSchedule {
  // Throws std::invalid_argument naming `field` when a period is not a whole number of steps.
  SensorSchedule(double navigator_period_s, double lidar_period_s, double timestep_s);
  bool LidarAt(long step) const { return step % physics_per_lidar == 0; }
  bool NavigatorAt(long step) const { return step % physics_per_nav == 0; }
  int physics_per_nav = 1;
  int physics_per_lidar = 1;
};

// The LiDAR frames as the navigator gets them: each fresh frame's points in S, or while a
// frozen-LiDAR fault holds, the last frame before it again (restamped when the fault says so).
class LidarFeed {
 public:
  explicit LidarFeed(std::vector<sensors::LidarFrozen> frozen);
  // Whether the frame at t_s must be scanned: not while a fault repeats a held frame.
  bool NeedsScan(double t_s) const;
  // The cloud of the frame at t_s from `frame` (null: not scanned, or an outage); nullopt when
  // there is none.
  std::optional<PointCloud> Deliver(const sensors::LidarFrame* frame, double t_s);

 private:
  std::vector<sensors::LidarFrozen> frozen_;
  std::optional<PointCloud> held_;
};

// The pose the navigator gets at one cycle, and how the sensor poses it sees are corrected to
// agree with it.
struct PoseEstimate {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  bool drift = false;  // C_drift_W applies (odometry drift)
  Eigen::Isometry3d C_drift_W = Eigen::Isometry3d::Identity();
  std::optional<Eigen::Isometry3d> fault_W;               // a pose fault applied after the drift
  Eigen::Isometry3d C_W = Eigen::Isometry3d::Identity();  // fault_W * C_drift_W
  // Whether sensor poses need correcting (drift or a fault); else they are the true ones.
  bool corrects() const { return drift || fault_W.has_value(); }
  // A sensor pose in the estimate's W: the drift correction, then the fault.
  Eigen::Isometry3d Correct(const Eigen::Isometry3d& X_WS) const;
};

// The estimator: ground truth, or the odometry emulator's drift with the paper's height fusion
// from the downward rangefinder, and the faults of the scenario: the odometry's z drift (added
// before the fusion), then the pose faults.
class Estimator {
 public:
  Estimator(const sensors::LocalizationConfig& localization,
            const Eigen::Vector3d& rangefinder_direction_R, std::vector<sensors::PoseFault> faults,
            std::uint64_t seed, std::vector<sensors::OdometryZDrift> z_drift = {});
  // The estimate may differ from the truth before navigating: odometry drift or a z drift fault.
  bool drifts() const { return odometry_.has_value() || !z_drift_.empty(); }
  // The estimate at t_s (non-decreasing) for the true body pose X_WB. `range_m` is the
  // rangefinder's reading and X_WR its true pose (both unset before navigating); pose faults
  // apply only while navigating.
  PoseEstimate Estimate(double t_s, const Eigen::Isometry3d& X_WB, std::optional<double> range_m,
                        const Eigen::Isometry3d* X_WR, bool navigating);

 private:
  Eigen::Vector3d rangefinder_direction_R_;
  std::vector<sensors::PoseFault> faults_;
  std::vector<sensors::OdometryZDrift> z_drift_;
  std::optional<sensors::OdometryEmulator> odometry_;
  std::optional<HeightFusion> height_fusion_;
};

// Height of the body origin above the floor point hit by the rangefinder ray (m), from the range
// and the rangefinder pose X_WR; roll and pitch are the IMU's, i.e. true.
double BodyHeightAboveFloor(double range_m, const Eigen::Vector3d& direction_R,
                            const Eigen::Isometry3d& X_WR, const Eigen::Vector3d& p_WB);

// The rangefinder's readings as the navigator gets them: a stuck fault repeats the last reading
// before it.
class RangeFeed {
 public:
  explicit RangeFeed(std::vector<sensors::TimeInterval> stuck) : stuck_(std::move(stuck)) {}
  std::optional<double> Deliver(std::optional<double> measured_m, double t_s);

 private:
  std::vector<sensors::TimeInterval> stuck_;
  std::optional<std::optional<double>> last_;
};

// The link from the navigator to the flight controller: the command flown, and the planner
// overruns that make a command arrive late_cycles periods late with the cycles between skipped.
class CommandLink {
 public:
  CommandLink(std::vector<sensors::PlannerOverrun> overruns, int physics_per_nav);
  // At a navigator cycle: a late command due by `step` becomes the one flown.
  void DeliverDue(long step);
  // Whether an overrunning cycle still runs at `step` (this cycle is skipped).
  bool PlannerBusy(long step) const { return step < busy_until_step_; }
  // The navigator's command of the cycle at t_s, `step`.
  void Send(const Twist& command, double t_s, long step);
  const Twist& flown() const { return flown_; }

 private:
  std::vector<sensors::PlannerOverrun> overruns_;
  int physics_per_nav_;
  Twist flown_;
  // A command on its way (late_pending_), not an optional: GCC 12 takes an engaged optional's
  // copy for a read of uninitialized memory once the loop is inlined around it.
  bool late_pending_ = false;
  Twist late_;
  long late_step_ = 0, busy_until_step_ = 0;
};

// The scripted obstacles, moved each physics step, with their records for the result.
class MoverStage {
 public:
  explicit MoverStage(const std::vector<SimulationConfig::MovingBody>& movers);
  bool empty() const { return movers_.empty(); }
  // Advances every mover to t_s given the drone's true position and horizontal speed and the
  // current goal; returns the movers' positions (W), in order.
  const std::vector<Eigen::Vector3d>& Advance(double t_s, const Eigen::Vector3d& drone_p_W,
                                              double drone_speed_xy_mps,
                                              const Eigen::Vector3d& goal_W);
  const std::vector<RunResult::MoverRecord>& records() const { return records_; }

 private:
  std::vector<Mover> movers_;
  std::vector<RunResult::MoverRecord> records_;
  std::vector<Eigen::Vector3d> positions_W_;
};

// Whether any contact in `data` is between a drone geom and another with penetration.
bool DroneTouches(const mjData& data, const std::vector<char>& is_drone_geom);

// Physics: the flight controller and MuJoCo, with collision detection skipped while the last
// clearance is far above the geoms' margins; then the true clearance and the drone's contacts.
class PhysicsStage {
 public:
  struct Contact {
    double clearance_m = 0.0;
    bool touching = false;  // the drone touches an obstacle
  };
  // `vehicle` and `probe` are not owned and must outlive the stage.
  PhysicsStage(vehicle::VehicleSim* vehicle, const ClearanceProbe& probe, double tolerance_m,
               double range_m, std::vector<char> is_drone_geom);
  // One physics step; false: the vehicle diverged (its divergence_reason says why).
  bool Step(const Twist& command);
  // The clearance and contacts after the step (call once after each Step).
  Contact Measure();

 private:
  // Collision detection finds nothing while the drone is clear of everything: skipped where the
  // clearance (a lower bound, within the probe's 2 cm) exceeds the geoms' margin by this much.
  // Movers move at most ~1 mm per step: far inside it.
  static constexpr double kCollisionSkipMargin_m = 0.05;
  vehicle::VehicleSim* vehicle_;
  ClearanceMonitor monitor_;
  double range_m_;
  std::vector<char> is_drone_geom_;
  double skip_collisions_above_m_;
  double last_clearance_m_;
};

// The run's metrics from each cycle and each physics step (they change nothing in the run).
class RunMetrics {
 public:
  RunMetrics(RunResult* result, double clearance_range_m, const Eigen::Vector3d& start_p_W);
  // At each navigator cycle: the true state, and whether the navigator flies yet.
  void OnCycle(const vehicle::RigidBodyState& x, bool navigating);
  void OnOutput(const NavigatorOutput& out, const std::vector<Eigen::Vector3d>& path_W, double t_s);
  // At each physics step of `timestep_s`: the true clearance.
  void OnStep(double clearance_m, double timestep_s);
  // The lowest clearance since the last call (the cycle's), then reset.
  double TakeCycleClearance();
  void Finish();

 private:
  RunResult* r_;
  double range_m_;
  double cycle_clearance_m_;
  Eigen::Vector3d last_p_W_;
  double speed_sum_ = 0.0;
  int speed_samples_ = 0;
};

// Progress toward the current goal; stuck when none for stuck_after_s.
class ProgressWatch {
 public:
  explicit ProgressWatch(double stuck_after_s) : stuck_after_s_(stuck_after_s) {}
  // The navigator's goal index at a cycle; true when it changed (progress is measured afresh).
  bool OnGoalIndex(std::size_t goal_index);
  std::size_t goal_index() const { return goal_index_; }
  // The current goal's index into `goals` (the last one once all are reached).
  std::size_t CurrentGoal(std::size_t goals) const { return std::min(goals - 1, goal_index_); }
  // At a navigating cycle, the drone's distance to the current goal; true: stuck.
  bool Stuck(double t_s, double distance_m);

 private:
  double stuck_after_s_;
  std::size_t goal_index_ = 0;
  double best_distance_m_ = std::numeric_limits<double>::infinity();
  double best_t_s_ = 0.0;
};

// The RunEvent bits still to report to an observer.
class EventTracker {
 public:
  // `is_obstacle_geom`: which geoms count for kEventFirstObstacle.
  explicit EventTracker(std::vector<char> is_obstacle_geom)
      : is_obstacle_geom_(std::move(is_obstacle_geom)) {}
  void OnFrame(const sensors::LidarFrame& frame);
  // A navigator output; `new_goal` when its goal index changed to `goal_index` of `goals`.
  void OnOutput(const NavigatorOutput& out, bool new_goal, std::size_t goals);
  void Add(unsigned events) { pending_ |= events; }
  unsigned pending() const { return pending_; }
  unsigned Take();

 private:
  std::vector<char> is_obstacle_geom_;
  unsigned pending_ = 0;
  bool started_ = false, obstacle_seen_ = false, braking_ = false;
};

}  // namespace dwa3d::sim::run
