// Navigator: the one entry point a drone (or the simulator) calls every control period T.
//
// It inserts LiDAR clouds into the occupancy map, plans and replans the global path, tracks the
// current waypoint, calls DWA-3D with it as the subgoal and returns the velocity command. A
// mission is a list of goals flown in order; at the last one it commands hover.
//
// Frames: W (world, z up), B (body: x forward, z up). Units: metres, seconds, radians.
// Decisions depend only on the times passed in (simulated or real), never on the wall clock;
// the wall clock only measures the stage times reported. Not thread-safe; non-copyable.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dwa3d/global/global_planner.h"
#include "dwa3d/local/dwa3d.h"
#include "dwa3d/map/motion_tracker.h"
#include "dwa3d/map/occupancy_map.h"
#include "dwa3d/types.h"
#include "dwa3d/validation.h"

namespace dwa3d {

enum class ReplanPolicy {
  kNever,        // plan once per goal (the paper's arena experiments)
  kPeriodic,     // every replan_period_s
  kWhenInvalid,  // when the path ahead is no longer valid in the updated map (field tests)
};
const char* ToString(ReplanPolicy p);
bool ParseReplanPolicy(const std::string& text,
                       ReplanPolicy* out);  // "never", "periodic", "when_invalid"

struct NavigatorParams {
  Dwa3dParams dwa;
  OccupancyMapParams map;
  GlobalPlannerParams global;
  ReplanPolicy replan = ReplanPolicy::kNever;
  double replan_period_s = 5.0;          // kPeriodic; also the retry period after "no path"
  double validity_check_period_s = 1.0;  // kWhenInvalid: how often the path ahead is checked
  double acceptance_radius_m = 0.3;      // a waypoint counts as reached within this distance
  double goal_tolerance_m = 0.2;         // a mission goal counts as reached within this distance
  // The OS0-32's +-45 deg field of view never sees the cones right above and below the drone.
  // The space the drone's body occupies (cylinder R_drone x H_drone) is free by definition: each
  // update marks its unknown voxels free, so the volume flown through accumulates as free.
  bool clear_own_volume = true;
  // With clear_own_volume, its occupied voxels too (a footprint clearing). DWA-3D measures
  // obstacles at voxel centres; a centre inside the body, with no contact, is a stray return or
  // a surface up to half a voxel diagonal beyond it. Left occupied, it put d_col at 0 for every
  // moving command, and DWA-3D could only hover (docs/decisions.md, "The body's volume").
  bool clear_own_volume_occupied = true;
  // The downward rangefinder sees straight down, inside the cone the OS0-32 never sees: a reading
  // r marks the unknown voxels of the drone's footprint column (radius R_drone) free down to
  // r - rangefinder_margin_m below the sensor. Observed voxels keep their state.
  double rangefinder_margin_m = 0.15;
  // Final approach: while the tracked waypoint is the mission goal itself, DWA-3D's beam rays
  // end at |goal - ray origin| + R_drone. Obstacles beyond that cannot lie between the drone and
  // the goal where it will stop, yet the paper's Dist term would reward turning the beam away
  // from them: with the vertical preset, a climb in place (theta_beam = 90 deg, an empty beam)
  // outscored hovering in front of an arena wall 1.2 m beyond the goal, and the drone hovered
  // above the goal instead of reaching it. Off: the paper's beam everywhere.
  bool goal_horizon = true;
  // Stale sensors (docs/hardening.md "Faults"). The navigator never flies on data it cannot
  // trust: with no fresh LiDAR frame for more than scan_timeout_s (by the t_s of Update()), or
  // a pose estimate, velocity or t_s that is not finite, Update() commands hover (zero
  // velocities: the flight controller brakes to a stop) and reports kSensorStale; it resumes,
  // keeping its path, on the first cycle whose inputs are fresh again. A frame is not fresh
  // when it is refused: a non-finite stamp or sensor pose, or a repeat of the last frame
  // accepted (a stamp not newer than its stamp, or the very same sensor pose and point count,
  // as a frozen driver republishes its last buffer). 0.5 s: five frames missed at 10 Hz, about
  // 0.5 m flown blind at the presets' 1 m/s.
  double scan_timeout_s = 0.5;
  // Not in the paper: the MotionTracker behind dwa.predict_motion (map/motion_tracker.h): how
  // long a voxel something moved into counts, the window its clusters' motion is fitted over,
  // and the slowest motion reported.
  double motion_memory_s = 2.0;
  double motion_window_s = 1.0;
  double motion_min_speed_mps = 0.1;

  ValidationReport Validate() const;  // its members too, keys below "dwa.", "map.", "global."

  // Its own fields once (param_info.h); dwa, map and global have their own.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit({.name = "replan", .unit = "", .doc = "when the global path is planned again"},
             &replan);
    a->Visit({.name = "replan_period_s",
              .unit = "s",
              .doc = "periodic: the period; also the "
                     "retry period after no path",
              .min = 0,
              .min_exclusive = true},
             &replan_period_s);
    a->Visit({.name = "validity_check_period_s",
              .unit = "s",
              .doc = "when_invalid: how often "
                     "the path ahead is checked",
              .min = 0,
              .min_exclusive = true},
             &validity_check_period_s);
    a->Visit({.name = "acceptance_radius_m",
              .unit = "m",
              .doc = "a waypoint counts as reached "
                     "within this distance",
              .min = 0,
              .min_exclusive = true},
             &acceptance_radius_m);
    a->Visit({.name = "goal_tolerance_m",
              .unit = "m",
              .doc = "a mission goal counts as reached "
                     "within this distance",
              .min = 0,
              .min_exclusive = true},
             &goal_tolerance_m);
    a->Visit({.name = "clear_own_volume",
              .unit = "",
              .doc = "not in the paper: the drone's own "
                     "volume is marked free where unknown"},
             &clear_own_volume);
    a->Visit({.name = "clear_own_volume_occupied",
              .unit = "",
              .doc = "not in the paper: with "
                     "clear_own_volume, its occupied voxels are marked free too"},
             &clear_own_volume_occupied);
    a->Visit({.name = "rangefinder_margin_m",
              .unit = "m",
              .doc = "not in the paper: the "
                     "rangefinder clears the footprint column down to its reading minus this",
              .min = 0},
             &rangefinder_margin_m);
    a->Visit({.name = "goal_horizon",
              .unit = "",
              .doc = "not in the paper: beam rays end just "
                     "past the goal on the final approach"},
             &goal_horizon);
    a->Visit({.name = "scan_timeout_s",
              .unit = "s",
              .doc = "hover when no fresh LiDAR frame "
                     "came for this long",
              .min = 0,
              .min_exclusive = true},
             &scan_timeout_s);
    a->Visit({.name = "motion_memory_s",
              .unit = "s",
              .doc = "not in the paper (dwa.predict_motion): how long a voxel something moved "
                     "into counts as moving",
              .min = 0,
              .min_exclusive = true},
             &motion_memory_s);
    a->Visit({.name = "motion_window_s",
              .unit = "s",
              .doc = "not in the paper (dwa.predict_motion): the window a moving cluster's "
                     "velocity is fitted over",
              .min = 0,
              .min_exclusive = true},
             &motion_window_s);
    a->Visit({.name = "motion_min_speed_mps",
              .unit = "m/s",
              .doc = "not in the paper (dwa.predict_motion): the slowest motion tracked",
              .min = 0,
              .min_exclusive = true},
             &motion_min_speed_mps);
  }
};

template <>
struct EnumValues<ReplanPolicy> {
  static constexpr ReplanPolicy kAll[] = {ReplanPolicy::kNever, ReplanPolicy::kPeriodic,
                                          ReplanPolicy::kWhenInvalid};
};

enum class NavigatorState {
  kWaitingForMap,   // no cloud yet: hover
  kPlanning,        // the global planner ran this cycle (and DWA-3D flew the new path)
  kTracking,        // following the path with DWA-3D
  kGoalReached,     // a goal was reached this cycle, or the mission is complete: hover
  kNoPath,          // the global planner found no path: hover, retry after replan_period_s
  kEmergencyBrake,  // DWA-3D found no admissible command
  kSensorStale,     // no fresh scan for scan_timeout_s, or a non-finite pose: hover
  kEvading,         // no command can stop clear of a moving obstacle: the farthest from it
};
const char* ToString(NavigatorState s);

// Wall-clock seconds spent in each stage during one update (for reporting only).
struct StageTimes {
  double map_insert_s = 0.0;
  double global_plan_s = 0.0;
  double dwa_s = 0.0;
};

struct NavigatorOutput {
  Twist command;  // always finite
  NavigatorState state = NavigatorState::kWaitingForMap;
  std::size_t goal_index = 0;      // mission goal being flown to (== goals when complete)
  std::size_t waypoint_index = 0;  // index into path() of the tracked waypoint
  Eigen::Vector3d subgoal_W = Eigen::Vector3d::Zero();
  bool replanned = false;
  // When replanned: the global search's iterations and which condition ended it.
  unsigned plan_iterations = 0;
  Termination plan_ended_by = Termination::kNone;
  Decision dwa;                 // the DWA-3D decision (when it ran)
  InsertStats insert;           // of the cloud inserted this cycle, if any
  bool cloud_rejected = false;  // a cloud was given and refused (non-finite or a repeat)
  bool pose_rejected = false;   // the pose, velocity or t_s given was not finite: not used
  StageTimes times;
};

class Navigator {
 public:
  // Throws std::invalid_argument for invalid params or an empty / non-finite mission.
  Navigator(const NavigatorParams& params, std::vector<Eigen::Vector3d> goals_W);
  Navigator(const Navigator&) = delete;
  Navigator& operator=(const Navigator&) = delete;
  ~Navigator();

  // One control cycle at time t_s. X_WB: the pose estimate; velocity: measured (v_x along the
  // heading, v_z up, w_z); cloud: a new LiDAR frame (points in S with X_WS), or null; range: a
  // new downward rangefinder reading, or null. Never throws on bad inputs and always returns a
  // finite command: non-finite inputs are refused at this boundary (nothing of them reaches the
  // map or the planners) and stale ones make it hover (NavigatorParams::scan_timeout_s).
  NavigatorOutput Update(double t_s, const Eigen::Isometry3d& X_WB, const Twist& velocity,
                         const PointCloud* cloud, const RangeReading* range = nullptr);

  // Before the mission flies (on the ground, taking off, hovering at the start) the drone maps
  // without planning: inserts a LiDAR frame (points in S with X_WS) into the map. No freshness
  // bookkeeping (that starts with Update()); non-finite points or a non-finite X_WS insert
  // nothing of them (OccupancyMap::InsertScan).
  InsertStats Observe(const PointCloud& cloud);
  // The takeoff area, free by definition: marks free the unknown voxels whose centres lie in the
  // vertical cylinder of radius_m around axis_W between z_min_m and z_max_m (e.g. the column the
  // drone came up through). Observed voxels keep their state; non-finite input marks nothing.
  // Returns the count.
  std::size_t MarkTakeoffArea(const Eigen::Vector3d& axis_W, double radius_m, double z_min_m,
                              double z_max_m);

  const OccupancyMap& map() const { return map_; }
  const std::vector<Eigen::Vector3d>& path() const { return path_.waypoints_W; }
  const std::vector<Eigen::Vector3d>& goals() const { return goals_; }
  bool MissionComplete() const { return goal_index_ >= goals_.size(); }
  const NavigatorParams& params() const { return params_; }
  // The moving obstacles as of the last Update() (empty unless dwa.predict_motion).
  const std::vector<MovingObstacle>& moving_obstacles() const { return motion_.obstacles(); }

  // The beam of the command chosen by the last Update(), cast again on the map as it is now
  // (rays that met something have hit_m >= 0); empty when that update chose no command (no
  // map, no path, an emergency brake). For display: it costs one beam, only when asked.
  std::vector<BeamRay> ChosenBeam() const;

  // Off by default. When on, each Update() keeps DWA-3D's evaluation record (every candidate,
  // dwa3d.h's Evaluation) of that cycle, for replays; when off it costs nothing.
  void SetKeepEvaluation(bool on) { keep_evaluation_ = on; }
  // The last Update()'s record; null when off or when that update ran no DWA-3D cycle.
  const Evaluation* LastEvaluation() const {
    return last_evaluation_ ? &*last_evaluation_ : nullptr;
  }

 private:
  bool PlanTo(double t_s, const Eigen::Vector3d& p_W, NavigatorOutput* out);
  void AdvanceWaypoint(const Eigen::Vector3d& p_W);

  NavigatorParams params_;
  std::vector<Eigen::Vector3d> goals_;
  OccupancyMap map_;
  MotionTracker motion_;
  std::vector<octomap::OcTreeKey> hit_in_free_;  // of the last scan (scratch)
  Dwa3dPlanner dwa_;
  std::unique_ptr<GlobalPlanner> global_;
  GlobalPath path_;
  bool have_path_ = false;
  bool map_ready_ = false;
  bool no_path_ = false;
  std::size_t goal_index_ = 0;
  std::size_t waypoint_index_ = 0;
  double last_plan_t_s_ = 0.0;
  double last_check_t_s_ = 0.0;
  bool map_changed_ = false;
  // The last LiDAR frame accepted: when it arrived (Update()'s t_s), its stamp, pose and size.
  bool have_scan_ = false;
  double last_scan_t_s_ = 0.0;
  double last_scan_stamp_s_ = 0.0;
  Eigen::Isometry3d last_scan_X_WS_ = Eigen::Isometry3d::Identity();
  std::size_t last_scan_points_ = 0;
  bool AcceptCloud(double t_s, const PointCloud& cloud);
  // The ray limit of the final approach (applied while final_approach_), with the cast backend
  // of params().dwa for Update() and ChosenBeam() alike.
  RayHorizon ApproachHorizon() const;
  bool final_approach_ = false;
  Eigen::Vector3d approach_goal_W_ = Eigen::Vector3d::Zero();
  std::optional<Decision> last_decision_;
  bool keep_evaluation_ = false;
  std::optional<Evaluation> last_evaluation_;
};

// Yaw of a pose about W's z axis.
double YawOf(const Eigen::Isometry3d& X_WB);

}  // namespace dwa3d
