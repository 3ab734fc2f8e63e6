// Simulation: the closed loop. The simulated hexarotor and OS0-32 feed the real planner library
// (dwa3d::Navigator) in lockstep, in simulated time only:
//   physics 1 kHz (the model's timestep) -> flight controller 250 Hz (vehicle::VehicleSim)
//   OS0-32 frames at the lidar rate (10 Hz)  -> delivered to the navigator at its next cycle
//   navigator every navigator_period_s (T = 0.1 s) -> velocity command held until the next cycle
// The navigator sees only what a real drone has: the pose estimate, (v_x, v_z, w_z), and point
// clouds in the sensor frame with the sensor pose.
//
// Unobserved space: the OS0-32's +-45 deg field of view never sees the cones above and below the
// drone. The run starts with an initial hover (initial_hover_s) so the first scans are in the map
// before the drone moves, marks the takeoff column below the start free (the drone came up
// through it), the navigator marks the drone's own body volume free every cycle, and the
// downward rangefinder (read every navigator cycle) clears the footprint column below.
//
// Localization (config.localization): ground_truth gives the navigator the true pose. drift gives
// it the LiDAR odometry emulator's pose (sensors/odometry.h), its z replaced, with height_fusion,
// by the paper's fusion (dwa3d/localization/height_fusion.h) of the odometry's z with the
// rangefinder height read every navigator cycle (none during the initial hover: odometry only).
// Every navigator cycle the estimate's correction C_W = X_WB_estimate * X_WB^-1 (X_WB true) is
// applied to the sensor poses given to the navigator (the cloud's X_WS, the rangefinder origin),
// so the map is built from the estimated pose and drift corrupts it as in the paper's
// blocked-door figure. In drift mode the hover scans too wait for the next navigator cycle
// (one frame per cycle, as while navigating). Velocities, clearance, metrics and stuck detection
// stay true.
//
// Faults (config.faults, sensors/faults.h; docs/hardening.md "Faults") corrupt what the
// navigator is given (frames, pose, rangefinder) or delay its commands, in simulated time.
//
// Clearance is the distance from the drone's collision geoms to every other geom, every physics
// step (run/clearance.h); a collision is a MuJoCo contact between the drone and another geom.
//
// Not thread-safe; one Simulation per run. Non-copyable.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "dwa3d/navigator.h"
#include "dwa3d/sim/run/mover.h"
#include "dwa3d/sim/sensors/lidar.h"
#include "dwa3d/sim/sensors/odometry.h"
#include "dwa3d/sim/sensors/rangefinder.h"
#include "dwa3d/sim/vehicle/vehicle_sim.h"

namespace dwa3d::sim::run {

struct SimulationConfig {
  std::filesystem::path world_mjcf;  // world + the vehicle model (e.g. through <include>)
  std::string vehicle_body = "hexarotor";
  std::string lidar_site = "lidar_os0";
  Eigen::Vector3d start_p_W = Eigen::Vector3d(0, 0, 1);
  double start_yaw_rad = 0.0;
  double ground_z_m = 0.0;  // floor under the start: the takeoff column reaches down to it
  std::vector<Eigen::Vector3d> goals_W;
  NavigatorParams navigator;
  vehicle::VehicleSimConfig vehicle;
  sensors::Os0Config lidar;
  // models/hexarotor_f550.xml's rangefinder site has its z axis pointing down: the ray is +z.
  sensors::RangefinderConfig rangefinder = [] {
    sensors::RangefinderConfig r;
    r.direction_R = Eigen::Vector3d::UnitZ();
    return r;
  }();
  std::string rangefinder_site = "rangefinder";
  sensors::LocalizationConfig localization;  // ground truth by default
  sensors::LoopFaults faults;                // none by default (sensors/faults.h)
  // Scripted obstacles: each moves the mocap body of that name (run/mover.h) every physics step,
  // seen by the LiDAR and the clearance probe where it is.
  struct MovingBody {
    std::string body;
    MoverScript script;
  };
  std::vector<MovingBody> movers;
  std::uint64_t seed = 1;
  // The navigator keeps each cycle's DWA-3D evaluation record (Navigator::LastEvaluation) for
  // observers such as the replay recorder; off: it costs nothing and changes no decision.
  bool record_evaluations = false;

  double navigator_period_s = 0.1;
  double initial_hover_s = 1.0;
  double time_limit_s = 120.0;
  double clearance_range_m = 2.0;
  // The clearance monitor's tolerance (run/clearance.h ClearanceMonitor): exact evaluations only
  // once the relative motion since the last one could have changed the clearance by this much;
  // in between a lower bound within twice this of the exact value. 0: exact every step.
  double clearance_tolerance_m = 0.005;
  // Stuck: the distance to the current goal has not improved by 0.1 m within this long.
  double stuck_after_s = 30.0;

  void Validate() const;  // throws std::invalid_argument naming the field
};

enum class Outcome { kSuccess, kCollision, kTimeout, kStuck, kDiverged, kError };
const char* ToString(Outcome o);

// Wall-clock seconds the simulator spent on each of its stages (for reporting only: nothing in a
// run depends on them).
struct LoopTimes {
  double lidar_s = 0.0;      // Embree scene update and the OS0-32 frame
  double physics_s = 0.0;    // flight controller, mixer and MuJoCo steps
  double clearance_s = 0.0;  // clearance monitor and contacts
  double movers_s = 0.0;     // scripted obstacles
  double record_s = 0.0;     // trajectory rows, metrics, stuck detection, observers
};

// One row per navigator cycle.
struct TrajectorySample {
  double t_s = 0.0;
  vehicle::RigidBodyState truth;
  Eigen::Isometry3d X_WB_estimate = Eigen::Isometry3d::Identity();
  Twist command;
  Twist executed;       // measured v_x, v_z, w_z
  double vy_mps = 0.0;  // executed lateral velocity in the heading frame
  Eigen::Vector3d subgoal_W = Eigen::Vector3d::Zero();
  double clearance_m = 0.0;  // min over the cycle's physics steps
  NavigatorState state = NavigatorState::kWaitingForMap;
  StageTimes times;  // the navigator's stages at this cycle
  LoopTimes loop;    // the simulator's stages over the physics steps before this cycle
};

struct PlannedPath {
  double t_s = 0.0;
  std::vector<Eigen::Vector3d> waypoints_W;
  unsigned iterations = 0;                    // the global search's
  Termination ended_by = Termination::kNone;  // kTimeLimit: decided by the wall clock
};

inline constexpr double kClearanceThresholds_m[] = {0.1, 0.2, 0.3, 0.5};

struct RunResult {
  Outcome outcome = Outcome::kError;
  std::string reason;
  double sim_time_s = 0.0;
  double time_to_goal_s = -1.0;  // of the last goal; -1 when not reached
  double path_length_m = 0.0;
  double mean_speed_xy_mps = 0.0;
  double max_speed_xy_mps = 0.0;
  double min_clearance_m = 0.0;
  int contacts = 0;  // 1 if the drone touched an obstacle: the run ends at the first contact
  int emergency_brakes = 0;  // navigator cycles in emergency brake
  int replans = 0;
  // Simulated seconds with the true clearance below each threshold (kClearanceThresholds_m).
  std::vector<double> time_below_clearance_s;
  struct MoverRecord {
    std::string body;
    double start_t_s = -1.0;  // when it started moving; -1: never
    bool stopped = false;     // arrived, or stopped on the drone's path
    Eigen::Vector3d final_W = Eigen::Vector3d::Zero();
    double min_distance_xy_m = 0.0;  // closest horizontal approach of the drone's centre
  };
  std::vector<MoverRecord> movers;
  double wall_time_s = 0.0;  // for the real-time factor only
  std::vector<TrajectorySample> trajectory;
  std::vector<PlannedPath> paths;
  double real_time_factor() const { return wall_time_s > 0 ? sim_time_s / wall_time_s : 0.0; }
};

// What happened in a run, for observers (bit flags).
enum RunEvent : unsigned {
  kEventStart = 1u << 0,  // the first navigator cycle after the initial hover
  // The first LiDAR frame with a return from an obstacle: any geom but the drone's, the ground
  // plane and the arena shell (body "arena").
  kEventFirstObstacle = 1u << 1,
  kEventEmergencyBrake = 1u << 2,  // a cycle entering an emergency brake
  kEventCollision = 1u << 3,
  kEventGoalReached = 1u << 4,  // each mission goal, the last one included
  kEventEnd = 1u << 5,          // the run is over (whatever its outcome)
};
// Names of the events in `events` ("start", "first_obstacle", "emergency_brake", "collision",
// "goal_reached", "end"), in that order.
std::vector<std::string> EventNames(unsigned events);
// The bit of one name above; 0 for an unknown name.
unsigned EventFromName(const std::string& name);

// A read-only view of the run at one physics step, for observers (e.g. the snapshot renderer).
struct RunView {
  double t_s = 0.0;
  const mjModel* model = nullptr;
  const mjData* data = nullptr;  // the true state
  const Navigator* navigator = nullptr;
  const std::vector<TrajectorySample>* trajectory = nullptr;  // so far
  const PointCloud* last_cloud = nullptr;  // the latest LiDAR frame, true X_WS; null before one
  unsigned events = 0;                     // RunEvent bits
};

// Watches a run without changing it: it must not throw (an exception ends the run as an error).
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  // The simulated time of the next look it wants: the loop calls Observe at the first physics
  // step at or after it, at every event, and once at the end (kEventEnd).
  virtual double NextTime_s() const = 0;
  virtual void Observe(const RunView& view) = 0;
};

class Simulation {
 public:
  // Loads the world, finds the vehicle and the lidar site, builds the Embree scene. Throws
  // std::invalid_argument / MujocoError / SensorConfigError / SceneError with a clear message.
  explicit Simulation(const SimulationConfig& config);
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;
  ~Simulation();

  // Flies the run. `observer` (optional, not owned) sees it as it goes.
  RunResult Run(RunObserver* observer = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dwa3d::sim::run
