// Scenario: one closed-loop experiment (world, mission, planner, sensors, wind, localization,
// pass/fail criteria), read from a YAML file (scenarios/*.yaml) into validated plain structs.
//
// Frames: W (world, z up, the ground plane at z = 0 of the vehicle model). Units SI: metres,
// seconds, radians (keys carry the unit: *_m, *_s, *_rad, *_mps). The YAML keys are the field
// names below; the schema is in docs/scenarios.md ("Scenario files").
//
// Errors: every problem is a ScenarioError whose what() is exactly "file:line: key.path: reason"
// (line 1-based; "--set:1: ..." for ApplyOverride). Relative file paths (meshes, MJCF includes,
// Ouster metadata) resolve against the scenario file's folder and are stored absolute.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "dwa3d/navigator.h"
#include "dwa3d/param_info.h"
#include "dwa3d/sim/render/render_config.h"
#include "dwa3d/sim/run/criteria.h"
#include "dwa3d/sim/run/mover.h"
#include "dwa3d/sim/sensors/lidar.h"
#include "dwa3d/sim/sensors/odometry.h"
#include "dwa3d/sim/sensors/rangefinder.h"
#include "dwa3d/sim/vehicle/vehicle_sim.h"

namespace dwa3d::sim::world {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The limits of a scenario's places, angles and times (docs/hardening.md, "Limits").
inline constexpr double kMaxCoordinate_m = 1e4;    // any position, the arena's corners
inline constexpr double kMaxAngle_rad = 100.0;     // yaw angles (about 16 turns)
inline constexpr double kMaxTimeLimit_s = 3600.0;  // simulated time of one run

// The ParamInfo of a size, speed or scale that must be > 0.
inline ParamInfo Positive(const char* key, const char* unit, const char* doc) {
  return ParamInfo{key, unit, doc, 0.0, std::numeric_limits<double>::infinity(), true};
}

enum class ObstacleType { kBox, kCylinder, kSphere, kWall, kRing, kPipe, kSlope, kRoom, kMesh };
const char* ToString(ObstacleType t);
bool ParseObstacleType(const std::string& text, ObstacleType* out);

enum class DoorSide { kPlusX, kMinusX, kPlusY, kMinusY };
const char* ToString(DoorSide s);  // "+x", "-x", "+y", "-y"

// A static obstacle. Only the fields of its type are read and written (others are unknown keys).
struct Obstacle {
  std::string name;  // unique among obstacles and moving obstacles; the MJCF geom name (prefix)
  ObstacleType type = ObstacleType::kBox;
  // Centre of the shape, except wall and room: centre of their base (floor level).
  Eigen::Vector3d pos_W = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;  // about W's z (box, cylinder, wall, slope, room, mesh)
  // box: full extents (x, y, z) in the obstacle frame; slope: (length, width, thickness);
  // room: inner extents (x, y, z).
  Eigen::Vector3d size_m = Eigen::Vector3d::Ones();
  double radius_m = 0.5;        // cylinder, sphere, pipe; ring: centre of the tube's circle
  double height_m = 1.0;        // cylinder, wall
  double length_m = 1.5;        // wall: along its local x (yaw_rad turns it)
  double thickness_m = 0.3;     // wall; room: wall thickness
  double tube_radius_m = 0.05;  // ring
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitX();  // ring: normal of its plane (unit)
  int segments = 24;                                  // ring: capsules around the circle
  Eigen::Vector3d from_W = Eigen::Vector3d::Zero();   // pipe: axis end points
  Eigen::Vector3d to_W = Eigen::Vector3d::UnitX();
  double pitch_rad = 0.0;  // slope: rotation about its local y (positive: the +x end goes down)
  // room: a door in one wall, centred along it with `door_offset_m`, from the floor up.
  bool door = true;
  DoorSide door_side = DoorSide::kMinusX;
  double door_width_m = 1.0;
  double door_height_m = 2.0;
  double door_offset_m = 0.0;
  bool ceiling = true;                              // room
  std::filesystem::path file;                       // mesh (STL/OBJ/MSH), absolute after loading
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  // mesh

  // The fields of its type once (param_info.h): `world.obstacles[]`, `type` first. The reader
  // adds a non-empty name, to_W != from_W, radius_m > tube_radius_m, a non-zero axis_W, a door
  // that fits its wall and a mesh file MuJoCo can read.
  template <class Archive>
  void Serialize(Archive* a) {
    using T = ObstacleType;
    a->Visit(Required({"name", "", "unique among all obstacles; the MJCF geom name (prefix)"}),
             &name);
    a->Visit(Required({"type", "", "the shape; only its own keys below are read"}), &type);
    if (type == T::kPipe) {
      a->Visit(Required({"from_W", "m", "pipe: one end of its axis, in W", -kMaxCoordinate_m,
                         kMaxCoordinate_m}),
               &from_W);
      a->Visit(Required({"to_W", "m", "pipe: the other end", -kMaxCoordinate_m, kMaxCoordinate_m}),
               &to_W);
    } else {
      a->Visit(
          Required({"pos_W", "m", "the shape's centre in W (wall, room: the centre of its base)",
                    -kMaxCoordinate_m, kMaxCoordinate_m}),
          &pos_W);
    }
    if (type != T::kSphere && type != T::kRing && type != T::kPipe) {
      a->Visit(ParamInfo{"yaw_rad", "rad", "about W's z", -kMaxAngle_rad, kMaxAngle_rad}, &yaw_rad);
    }
    switch (type) {
      case T::kBox:
        a->Visit(Required(Positive("size_m", "m", "full extents x, y, z in its own frame")),
                 &size_m);
        break;
      case T::kCylinder:
        a->Visit(Required(Positive("radius_m", "m", "of its circle (its axis is W's z)")),
                 &radius_m);
        a->Visit(Required(Positive("height_m", "m", "centred on pos_W")), &height_m);
        break;
      case T::kSphere:
      case T::kPipe:
        a->Visit(Required(Positive("radius_m", "m", "of the sphere, or of the pipe's tube")),
                 &radius_m);
        break;
      case T::kWall:
        a->Visit(Required(Positive("length_m", "m", "along its local x (yaw_rad turns it)")),
                 &length_m);
        a->Visit(Required(Positive("thickness_m", "m", "along its local y")), &thickness_m);
        a->Visit(Required(Positive("height_m", "m", "from its base up")), &height_m);
        break;
      case T::kRing:
        a->Visit(Required(Positive("radius_m", "m", "the tube's centre circle")), &radius_m);
        a->Visit(Required(Positive("tube_radius_m", "m", "the tube")), &tube_radius_m);
        a->Visit(ParamInfo{"axis_W", "", "the normal of its plane, in W (any length)"}, &axis_W);
        a->Visit(ParamInfo{"segments", "", "capsules around the circle", 6, 360}, &segments);
        break;
      case T::kSlope:
        a->Visit(Required(Positive("size_m", "m", "length, width, thickness")), &size_m);
        a->Visit(Required({"pitch_rad", "rad", "about its local y (positive: the +x end goes down)",
                           -std::numbers::pi / 2, std::numbers::pi / 2, true, true}),
                 &pitch_rad);
        break;
      case T::kRoom:
        a->Visit(Required(Positive("size_m", "m", "inner extents x, y, z")), &size_m);
        a->Visit(Positive("thickness_m", "m", "its walls (and ceiling)"), &thickness_m);
        a->Visit(ParamInfo{"ceiling", "", "the room has a ceiling"}, &ceiling);
        a->Visit(ParamInfo{"door", "", "a door in one wall, from the floor up"}, &door);
        if (door) {
          a->Visit(ParamInfo{"door_side", "", "the wall the door is in"}, &door_side);
          a->Visit(Positive("door_width_m", "m", "centred at door_offset_m"), &door_width_m);
          a->Visit(Positive("door_height_m", "m", "at most the room's height"), &door_height_m);
          a->Visit(ParamInfo{"door_offset_m", "m", "from the wall's centre, along it",
                             -kMaxCoordinate_m, kMaxCoordinate_m},
                   &door_offset_m);
        }
        break;
      case T::kMesh:
        a->Visit(Required({"file", "", "an STL (binary), OBJ or MSH file"}), &file);
        a->Visit(Positive("scale", "", "per axis, of the file's coordinates"), &scale);
        break;
    }
  }
};

using MoverStart = run::MoverStart;  // "time", "drone_moves"
using MoverStop = run::MoverStop;    // "arrival", "blocking_path"

// A scripted moving obstacle: a MuJoCo mocap body named `name` that carries one geom of `shape`
// (box, cylinder or sphere); its motion is run/mover.h's script, whose fields are keys of the
// moving obstacle itself (waypoints_W, speed_mps, start, start_time_s, drone_moving_speed_mps,
// stop, blocking_distance_m).
struct MovingObstacle {
  std::string name;
  ObstacleType shape = ObstacleType::kCylinder;
  Eigen::Vector3d size_m = Eigen::Vector3d::Ones();  // box
  double radius_m = 0.25;                            // cylinder, sphere
  double height_m = 1.0;                             // cylinder
  run::MoverScript script;

  // Every field once (param_info.h), the script's beside the shape's: `world.moving_obstacles[]`,
  // `shape` first (another shape reads none of the shape's keys). The reader adds a non-empty
  // name and box, cylinder or sphere.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Required({"name", "", "unique among all obstacles; the MuJoCo mocap body"}), &name);
    a->Visit(Required({"shape", "", "box, cylinder or sphere"}), &shape);
    if (shape == ObstacleType::kBox) {
      a->Visit(Required(Positive("size_m", "m", "box: full extents")), &size_m);
    } else if (shape == ObstacleType::kCylinder || shape == ObstacleType::kSphere) {
      a->Visit(Required(Positive("radius_m", "m", "cylinder, sphere")), &radius_m);
    }
    if (shape == ObstacleType::kCylinder) {
      a->Visit(Required(Positive("height_m", "m", "cylinder")), &height_m);
    }
    a->Visit(Required({"waypoints_W", "m",
                       "at least 2, in W: the first is where it starts, then it moves from one "
                       "to the next",
                       -kMaxCoordinate_m, kMaxCoordinate_m}),
             &script.waypoints_W);
    a->Visit(Positive("speed_mps", "m/s", "along the waypoints"), &script.speed_mps);
    a->Visit(ParamInfo{"start", "",
                       "time: at start_time_s; drone_moves: start_time_s after the "
                       "drone first moves faster than drone_moving_speed_mps"},
             &script.start);
    a->Visit(ParamInfo{"start_time_s", "s", "simulated time (time) or delay (drone_moves)", 0.0,
                       kMaxTimeLimit_s},
             &script.start_time_s);
    a->Visit(Positive("drone_moving_speed_mps", "m/s", "drone_moves: the drone moves above this"),
             &script.drone_moving_speed_mps);
    a->Visit(ParamInfo{"stop", "",
                       "arrival: at the last waypoint; blocking_path: also once it is "
                       "within blocking_distance_m of the drone's path to its goal"},
             &script.stop);
    a->Visit(Positive("blocking_distance_m", "m", "blocking_path: how close counts as blocking"),
             &script.blocking_distance_m);
  }
};

enum class ArenaType { kNone, kBox, kTunnel };
const char* ToString(ArenaType t);  // "none", "box", "tunnel"

// The flight volume, also the global planner's bounds. box: four walls and a ceiling around it
// (the ground plane is the model's); tunnel: walls at y = min/max and a ceiling, open at x ends.
struct Arena {
  ArenaType type = ArenaType::kBox;
  Eigen::Vector3d min_W = Eigen::Vector3d(-3, -3, 0);
  Eigen::Vector3d max_W = Eigen::Vector3d(3, 3, 6);
  double wall_thickness_m = 0.1;
  bool ceiling = true;

  // Every field once (param_info.h): `world.arena`; the reader adds max_W > min_W and the
  // limits of the planners' grids.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(ParamInfo{"type", "",
                       "box: four walls and a ceiling; tunnel: walls at y = min/max and a "
                       "ceiling, open at the x ends; none: no shell"},
             &type);
    a->Visit(ParamInfo{"min_W", "m",
                       "the flight volume's lowest corner, in W (also the global "
                       "planner's bounds)",
                       -kMaxCoordinate_m, kMaxCoordinate_m},
             &min_W);
    a->Visit(ParamInfo{"max_W", "m", "the flight volume's highest corner, in W", -kMaxCoordinate_m,
                       kMaxCoordinate_m},
             &max_W);
    a->Visit(ParamInfo{"wall_thickness_m", "m", "the shell's walls", 0.0,
                       std::numeric_limits<double>::infinity(), true},
             &wall_thickness_m);
    a->Visit(ParamInfo{"ceiling", "", "the shell has a ceiling at max_W.z"}, &ceiling);
  }
};

// A camera placed in the world (an MJCF <camera>), for snapshots and `dwa3d-sim render`.
struct NamedCamera {
  std::string name;  // unique; not chase, top, side or forward
  Eigen::Vector3d pos_W = Eigen::Vector3d(0, -4, 3);
  Eigen::Vector3d lookat_W = Eigen::Vector3d(0, 0, 1);
  double fovy_deg = 60.0;

  // Every field once (param_info.h): `world.cameras[]`; the reader adds a new name and
  // lookat_W != pos_W.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Required({"name", "", "unique; not chase, top, side, forward or fpv (built in)"}),
             &name);
    a->Visit(Required({"pos_W", "m", "where it stands, in W", -kMaxCoordinate_m, kMaxCoordinate_m}),
             &pos_W);
    a->Visit(Required({"lookat_W", "m", "the point it looks at, in W", -kMaxCoordinate_m,
                       kMaxCoordinate_m}),
             &lookat_W);
    a->Visit(ParamInfo{"fovy_deg", "deg", "the vertical field of view", 0.0, 180.0, true, true},
             &fovy_deg);
  }
};

struct World {
  Arena arena;
  std::vector<Obstacle> obstacles;
  std::vector<MovingObstacle> moving_obstacles;
  std::filesystem::path mjcf_include;  // optional extra MJCF (absolute after loading; empty: none)
  std::vector<NamedCamera> cameras;
};

struct StartPose {
  Eigen::Vector3d pos_W = Eigen::Vector3d(0, 0, 1);  // body origin
  double yaw_rad = 0.0;
  double ground_z_m = 0.0;  // floor under the start

  // Every field once (param_info.h): `start`; the reader adds inside the arena and above the
  // ground.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(ParamInfo{"pos_W", "m", "the body origin at take-off, in W", -kMaxCoordinate_m,
                       kMaxCoordinate_m},
             &pos_W);
    a->Visit(ParamInfo{"yaw_rad", "rad", "the heading at take-off", -kMaxAngle_rad, kMaxAngle_rad},
             &yaw_rad);
    a->Visit(ParamInfo{"ground_z_m", "m", "the floor under the start (below pos_W)",
                       -kMaxCoordinate_m, kMaxCoordinate_m},
             &ground_z_m);
  }
};

// The vehicle's options a scenario sets (section `vehicle:`; the model is models/).
struct VehicleOptions {
  double controller_rate_hz = 250.0;  // the flight controller's rate

  // Every field once (param_info.h): `vehicle`; the reader adds a whole number of physics steps
  // per controller period.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(ParamInfo{"controller_rate_hz", "Hz",
                       "the flight controller's rate (physics: 1 kHz; a whole number of steps "
                       "per period)",
                       0.0, 1000.0, true},
             &controller_rate_hz);
  }
};

enum class DwaPreset { kLateral, kVertical };  // "lateral", "vertical" (Dwa3dParams presets)

// NavigatorParams with the preset it started from. global.bounds_W is the arena's box and
// global.seed the scenario seed (low 32 bits); neither is a key.
struct PlannerConfig {
  DwaPreset preset = DwaPreset::kLateral;
  // `dwa.as_published`: DWA-3D as printed, applied after the `dwa:` and `planner:` keys, so it
  // holds over them: Dwa3dParams::SetAsPublished(), and navigator.goal_horizon and
  // navigator.clear_own_volume_occupied false.
  bool as_published = false;
  // navigator.dwa: the preset, then the `dwa:` overrides. The global search ends after an
  // iteration budget (reproducible in any process and under any load); the wall-clock limit is
  // only a safety net far above it, so that only simulated quantities decide a run.
  NavigatorParams navigator = [] {
    NavigatorParams n;
    n.global.max_iterations = 3000;
    n.global.time_limit_s = 30.0;
    return n;
  }();
};

struct SensorConfig {
  sensors::Os0Config lidar;
  std::filesystem::path beam_metadata;  // Ouster metadata JSON (absolute; empty: uniform beams)
  // models/hexarotor_f550.xml's `rangefinder` site has its z axis pointing down: the ray is +z.
  sensors::RangefinderConfig rangefinder = [] {
    sensors::RangefinderConfig r;
    r.direction_R = Eigen::Vector3d::UnitZ();
    return r;
  }();
};

// The localization section is the run module's config (sensors/odometry.h), parsed here.
using LocalizationMode = sensors::LocalizationMode;
using LocalizationConfig = sensors::LocalizationConfig;

using AvoidanceSide = run::Avoidance;  // "none", "over", "under", "beside", "through"

// The way the drone must pass a named static obstacle, judged from the true trajectory
// (run::ObservedAvoidance).
struct ExpectedAvoidance {
  std::string obstacle;                         // a static obstacle's name
  AvoidanceSide side = AvoidanceSide::kBeside;  // over, under, beside or through (not none)

  // Every field once (param_info.h): `criteria.avoidance[]`; the reader adds a static obstacle's
  // name and a side other than none.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Required({"obstacle", "", "a static obstacle's name"}), &obstacle);
    a->Visit(Required({"side", "", "the way the true trajectory passes it (not none)"}), &side);
  }
};

struct Criteria {
  // The outcome the run must end with: success, or a failure the scenario reproduces on purpose
  // (stuck: a blocked door). The goal radius and the time limit apply to a success only.
  run::Outcome outcome = run::Outcome::kSuccess;
  double goal_radius_m = 0.3;  // final goal reached within this distance
  bool no_collision = true;
  double min_clearance_m = 0.0;  // true clearance must stay >= this
  double time_limit_s = 120.0;   // the last goal by then (simulated); default: the run's
  std::vector<ExpectedAvoidance> avoidance;  // key `avoidance: [{obstacle: wall, side: over}]`

  // The scalar fields once (param_info.h): `criteria`; the reader adds the avoidance list.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(ParamInfo{"outcome", "",
                       "the outcome the run must end with (not success: a failure reproduced "
                       "on purpose)"},
             &outcome);
    a->Visit(ParamInfo{"goal_radius_m", "m", "the last goal counts as reached within this", 0.0,
                       kInf, true},
             &goal_radius_m);
    a->Visit(ParamInfo{"no_collision", "", "a contact with an obstacle fails the run"},
             &no_collision);
    a->Visit(ParamInfo{"min_clearance_m", "m", "the true clearance must stay at least this", 0.0},
             &min_clearance_m);
    a->Visit(ParamInfo{"time_limit_s", "s",
                       "the last goal by then, in simulated time (default: the run's time_limit_s)",
                       0.0, kMaxTimeLimit_s, true},
             &time_limit_s);
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
};

struct Scenario {
  std::string name;  // required
  std::string description;
  std::uint64_t seed = 1;
  double time_limit_s = 120.0;   // the run stops (timeout) at this simulated time
  double initial_hover_s = 1.0;  // hover scan before the mission starts
  double stuck_after_s = 30.0;   // stuck: no 0.1 m progress to the current goal for this long
  // The clearance monitor's tolerance (run::SimulationConfig::clearance_tolerance_m); 0: exact
  // at every physics step.
  double clearance_tolerance_m = 0.005;
  std::filesystem::path source_file;  // the file it was read from (not a key)
  World world;
  StartPose start;
  std::vector<Eigen::Vector3d> goals_W;  // required: `mission.goal_W` or `mission.goals_W`
  PlannerConfig planner;
  SensorConfig sensors;
  VehicleOptions vehicle;
  vehicle::WindConfig wind;
  LocalizationConfig localization;
  sensors::LoopFaults faults;  // section `faults:` (the LiDAR's own: sensors.lidar.faults)
  Criteria criteria;
  render::SnapshotConfig snapshots;  // section `snapshots:`
  render::VideoConfig video;         // section `video:`

  // The run's own numbers once (param_info.h), at the top level of the file; name, description
  // and seed, and each section, are read beside them.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(ParamInfo{"time_limit_s", "s", "the run stops (timeout) at this simulated time", 0.0,
                       kMaxTimeLimit_s, true},
             &time_limit_s);
    a->Visit(ParamInfo{"initial_hover_s", "s", "hover and scan before the mission starts", 0.0,
                       kMaxTimeLimit_s},
             &initial_hover_s);
    a->Visit(ParamInfo{"stuck_after_s", "s",
                       "stuck: no 0.1 m of progress to the current goal for this long", 0.0,
                       kMaxTimeLimit_s, true},
             &stuck_after_s);
    a->Visit(
        ParamInfo{"clearance_tolerance_m", "m",
                  "the clearance monitor's tolerance (0: exact at every physics step)", 0.0, 0.05},
        &clearance_tolerance_m);
  }
};

// Reads and validates a scenario file. Throws ScenarioError.
Scenario LoadScenario(const std::filesystem::path& yaml_file);

// The 1-based line of `key_path` (dot-separated keys and list indices, e.g.
// "world.obstacles.2.file") in a scenario file: of its deepest part present; 1 when the file
// cannot be read. For messages about a scenario found wrong after loading.
int KeyLine(const std::filesystem::path& yaml_file, const std::string& key_path);
// The same from text; `source_name` stands for the file in messages and relative paths resolve
// against `base_dir`.
Scenario ParseScenario(const std::string& yaml_text, const std::string& source_name,
                       const std::filesystem::path& base_dir);

// The scenario with every default filled in; ParseScenario of it gives an equal Scenario.
std::string EffectiveScenarioYaml(const Scenario& scenario);

// Equal when their effective YAML is equal (doubles are written with 17 digits).
bool operator==(const Scenario& a, const Scenario& b);

// "key.path=value" (e.g. "dwa.k_z=0.8", "world.obstacles.wall.pos_W=[0, 0.5, 0]": a list element
// by index or by name). The value is YAML. "dwa.preset=..." resets every DWA-3D value to that
// preset; "mission.goal_W=..." replaces the goal list. The result is validated as a whole file
// would be; on error *scenario is unchanged and ScenarioError reads "--set:1: key.path: reason".
void ApplyOverride(Scenario* scenario, const std::string& key_eq_value);
// Several overrides, applied in order to one document and validated once as a whole, so coupled
// keys (dwa.k_psi with dwa.k_z) can change together. Errors as ApplyOverride's.
void ApplyOverrides(Scenario* scenario, const std::vector<std::string>& key_eq_values);

}  // namespace dwa3d::sim::world

namespace dwa3d {
template <>
struct EnumValues<sim::world::ArenaType> {
  static constexpr sim::world::ArenaType kAll[] = {
      sim::world::ArenaType::kNone, sim::world::ArenaType::kBox, sim::world::ArenaType::kTunnel};
};
template <>
struct EnumValues<sim::world::ObstacleType> {
  using T = sim::world::ObstacleType;
  static constexpr T kAll[] = {T::kBox,  T::kCylinder, T::kSphere, T::kWall, T::kRing,
                               T::kPipe, T::kSlope,    T::kRoom,   T::kMesh};
};
template <>
struct EnumValues<sim::run::MoverStart> {
  static constexpr sim::run::MoverStart kAll[] = {sim::run::MoverStart::kAtTime,
                                                  sim::run::MoverStart::kWhenDroneMoves};
};
template <>
struct EnumValues<sim::run::MoverStop> {
  static constexpr sim::run::MoverStop kAll[] = {sim::run::MoverStop::kOnArrival,
                                                 sim::run::MoverStop::kWhenBlockingPath};
};
template <>
struct EnumValues<sim::run::Avoidance> {
  using T = sim::run::Avoidance;
  static constexpr T kAll[] = {T::kNone, T::kOver, T::kUnder, T::kBeside, T::kThrough};
};
template <>
struct EnumValues<sim::run::Outcome> {  // as an expected outcome: every one but error
  using T = sim::run::Outcome;
  static constexpr T kAll[] = {T::kSuccess, T::kCollision, T::kTimeout, T::kStuck, T::kDiverged};
};
template <>
struct EnumValues<sim::world::DoorSide> {
  using T = sim::world::DoorSide;
  static constexpr T kAll[] = {T::kPlusX, T::kMinusX, T::kPlusY, T::kMinusY};
};
}  // namespace dwa3d
