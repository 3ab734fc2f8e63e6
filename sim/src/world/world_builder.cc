#include "dwa3d/sim/world/world_builder.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>

#include "dwa3d/sim/input_file.h"
#include "dwa3d/sim/sensors/faults.h"

namespace dwa3d::sim::world {
namespace {

namespace fs = std::filesystem;

constexpr int kLargeWorldGeoms = 1000;
constexpr int kMaxWorldGeoms = 20000;  // MuJoCo's stack (below): 0.7 GB reserved at the limit
constexpr int kStackPerGeom = 2000;    // mjtNum per world geom
constexpr int kVehicleBodies = 32;     // bodies of the vehicle model and the world, generously

// mjData's stack (mjtNum) for a large world. MuJoCo 2.2's collision driver takes one slot per
// body pair for its broadphase (every obstacle is a body), so the stack grows with the bodies
// squared: 10^4 boxes overflow any stack linear in the geoms (docs/hardening.md, "Limits").
long StackSize(const Scenario& scenario, int world_geoms) {
  const long bodies =
      static_cast<long>(scenario.world.obstacles.size() + scenario.world.moving_obstacles.size()) +
      kVehicleBodies;
  return static_cast<long>(kStackPerGeom) * world_geoms + bodies * bodies / 2;
}

std::string Num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

std::string Vec(const Eigen::Vector3d& v) {
  return Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z());
}

std::string Quat(const Eigen::Quaterniond& q) {
  return Num(q.w()) + " " + Num(q.x()) + " " + Num(q.y()) + " " + Num(q.z());
}

Eigen::Quaterniond Yaw(double yaw_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
}

constexpr const char* kObstacleRgba = "0.75 0.25 0.2 1";
constexpr const char* kMoverRgba = "0.9 0.6 0.1 1";
constexpr const char* kShellRgba = "0.6 0.6 0.65 0.25";

class Doc {
 public:
  // A box geom with centre c and half extents h in the current body frame.
  void Box(const std::string& name, const Eigen::Vector3d& c, const Eigen::Vector3d& h,
           const char* rgba) {
    ++geoms_;
    s_ << "      <geom name=\"" << XmlEscape(name) << "\" type=\"box\" pos=\"" << Vec(c)
       << "\" size=\"" << Vec(h) << "\" rgba=\"" << rgba << "\"/>\n";
  }
  void Geom(const std::string& attrs) {
    ++geoms_;
    s_ << "      <geom " << attrs << "/>\n";
  }
  void BeginBody(const std::string& name, const Eigen::Vector3d& p, const Eigen::Quaterniond& q,
                 bool mocap = false) {
    s_ << "    <body name=\"" << XmlEscape(name) << "\" pos=\"" << Vec(p) << "\" quat=\"" << Quat(q)
       << "\"" << (mocap ? " mocap=\"true\"" : "") << ">\n";
  }
  void EndBody() { s_ << "    </body>\n"; }
  std::ostringstream& out() { return s_; }
  int geoms() const { return geoms_; }

 private:
  std::ostringstream s_;
  int geoms_ = 0;
};

std::string NameAttr(const std::string& name) { return "name=\"" + XmlEscape(name) + "\" "; }

// Room walls with an optional door (split into two jambs and a lintel), in the room's frame:
// origin at the floor centre, inner extents size, walls of thickness t outside them.
void AddRoom(Doc* d, const Obstacle& o) {
  const Eigen::Vector3d in = o.size_m;
  const double t = o.thickness_m;
  const double hz = in.z() / 2;
  int k = 0;
  auto next = [&]() { return o.name + "_" + std::to_string(k++); };
  struct Side {
    DoorSide side;
    Eigen::Vector3d centre;  // wall centre
    bool along_y;            // the wall runs along y
    double length;           // outer length along the wall
  };
  const Side sides[] = {
      {DoorSide::kPlusX, {in.x() / 2 + t / 2, 0, hz}, true, in.y() + 2 * t},
      {DoorSide::kMinusX, {-in.x() / 2 - t / 2, 0, hz}, true, in.y() + 2 * t},
      {DoorSide::kPlusY, {0, in.y() / 2 + t / 2, hz}, false, in.x()},
      {DoorSide::kMinusY, {0, -in.y() / 2 - t / 2, hz}, false, in.x()},
  };
  for (const Side& s : sides) {
    auto half = [&](double along, double z_half) {
      return s.along_y ? Eigen::Vector3d(t / 2, along, z_half)
                       : Eigen::Vector3d(along, t / 2, z_half);
    };
    auto at = [&](double along, double z) {
      Eigen::Vector3d c = s.centre;
      (s.along_y ? c.y() : c.x()) += along;
      c.z() = z;
      return c;
    };
    if (!o.door || o.door_side != s.side) {
      d->Box(next(), s.centre, half(s.length / 2, hz), kObstacleRgba);
      continue;
    }
    const double lo = -s.length / 2, hi = s.length / 2;
    const double d0 = o.door_offset_m - o.door_width_m / 2,
                 d1 = o.door_offset_m + o.door_width_m / 2;
    if (d0 - lo > 1e-9)
      d->Box(next(), at((lo + d0) / 2, hz), half((d0 - lo) / 2, hz), kObstacleRgba);
    if (hi - d1 > 1e-9)
      d->Box(next(), at((d1 + hi) / 2, hz), half((hi - d1) / 2, hz), kObstacleRgba);
    const double lintel = in.z() - o.door_height_m;
    if (lintel > 1e-9) {
      d->Box(next(), at(o.door_offset_m, o.door_height_m + lintel / 2),
             half(o.door_width_m / 2, lintel / 2), kObstacleRgba);
    }
  }
  if (o.ceiling) {
    d->Box(next(), {0, 0, in.z() + t / 2}, {in.x() / 2 + t, in.y() / 2 + t, t / 2}, kObstacleRgba);
  }
}

void AddRing(Doc* d, const Obstacle& o) {
  const Eigen::Vector3d n = o.axis_W.normalized();
  const Eigen::Vector3d u = n.unitOrthogonal();
  const Eigen::Vector3d v = n.cross(u);
  for (int k = 0; k < o.segments; ++k) {
    const double a0 = 2 * M_PI * k / o.segments, a1 = 2 * M_PI * (k + 1) / o.segments;
    const Eigen::Vector3d p0 = o.radius_m * (std::cos(a0) * u + std::sin(a0) * v);
    const Eigen::Vector3d p1 = o.radius_m * (std::cos(a1) * u + std::sin(a1) * v);
    d->Geom(NameAttr(o.name + "_" + std::to_string(k)) + "type=\"capsule\" fromto=\"" + Vec(p0) +
            " " + Vec(p1) + "\" size=\"" + Num(o.tube_radius_m) + "\" rgba=\"" + kObstacleRgba +
            "\"");
  }
}

void AddObstacle(Doc* d, std::ostringstream* assets, const Obstacle& o) {
  using T = ObstacleType;
  const std::string rgba = std::string(" rgba=\"") + kObstacleRgba + "\"";
  switch (o.type) {
    case T::kBox:
      d->BeginBody(o.name, o.pos_W, Yaw(o.yaw_rad));
      d->Box(o.name, Eigen::Vector3d::Zero(), o.size_m / 2, kObstacleRgba);
      break;
    case T::kCylinder:
      d->BeginBody(o.name, o.pos_W, Yaw(o.yaw_rad));
      d->Geom(NameAttr(o.name) + "type=\"cylinder\" size=\"" + Num(o.radius_m) + " " +
              Num(o.height_m / 2) + "\"" + rgba);
      break;
    case T::kSphere:
      d->BeginBody(o.name, o.pos_W, Eigen::Quaterniond::Identity());
      d->Geom(NameAttr(o.name) + "type=\"sphere\" size=\"" + Num(o.radius_m) + "\"" + rgba);
      break;
    case T::kWall:
      d->BeginBody(o.name, o.pos_W, Yaw(o.yaw_rad));
      d->Box(o.name, Eigen::Vector3d(0, 0, o.height_m / 2),
             Eigen::Vector3d(o.length_m / 2, o.thickness_m / 2, o.height_m / 2), kObstacleRgba);
      break;
    case T::kRing:
      d->BeginBody(o.name, o.pos_W, Eigen::Quaterniond::Identity());
      AddRing(d, o);
      break;
    case T::kPipe:
      d->BeginBody(o.name, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
      d->Geom(NameAttr(o.name) + "type=\"cylinder\" fromto=\"" + Vec(o.from_W) + " " + Vec(o.to_W) +
              "\" size=\"" + Num(o.radius_m) + "\"" + rgba);
      break;
    case T::kSlope: {
      const Eigen::Quaterniond q = Yaw(o.yaw_rad) * Eigen::Quaterniond(Eigen::AngleAxisd(
                                                        o.pitch_rad, Eigen::Vector3d::UnitY()));
      d->BeginBody(o.name, o.pos_W, q);
      d->Box(o.name, Eigen::Vector3d::Zero(), o.size_m / 2, kObstacleRgba);
      break;
    }
    case T::kRoom:
      d->BeginBody(o.name, o.pos_W, Yaw(o.yaw_rad));
      AddRoom(d, o);
      break;
    case T::kMesh:
      *assets << "    <mesh name=\"" << XmlEscape(o.name) << "_mesh\" file=\""
              << XmlEscape(fs::absolute(o.file).string()) << "\" scale=\"" << Vec(o.scale)
              << "\"/>\n";
      d->BeginBody(o.name, o.pos_W, Yaw(o.yaw_rad));
      d->Geom(NameAttr(o.name) + "type=\"mesh\" mesh=\"" + XmlEscape(o.name) + "_mesh\"" + rgba);
      break;
  }
  d->EndBody();
}

void AddMover(Doc* d, const MovingObstacle& m) {
  d->BeginBody(m.name, m.script.waypoints_W.front(), Eigen::Quaterniond::Identity(), true);
  const std::string rgba = std::string(" rgba=\"") + kMoverRgba + "\"";
  switch (m.shape) {
    case ObstacleType::kBox:
      d->Box(m.name, Eigen::Vector3d::Zero(), m.size_m / 2, kMoverRgba);
      break;
    case ObstacleType::kSphere:
      d->Geom(NameAttr(m.name) + "type=\"sphere\" size=\"" + Num(m.radius_m) + "\"" + rgba);
      break;
    default:
      d->Geom(NameAttr(m.name) + "type=\"cylinder\" size=\"" + Num(m.radius_m) + " " +
              Num(m.height_m / 2) + "\"" + rgba);
  }
  d->EndBody();
}

void AddArena(Doc* d, const Arena& a) {
  if (a.type == ArenaType::kNone) return;
  const Eigen::Vector3d c = (a.min_W + a.max_W) / 2, h = (a.max_W - a.min_W) / 2;
  const double t = a.wall_thickness_m;
  d->BeginBody("arena", Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  if (a.type == ArenaType::kBox) {
    d->Box("arena_+x", {a.max_W.x() + t / 2, c.y(), c.z()}, {t / 2, h.y() + t, h.z()}, kShellRgba);
    d->Box("arena_-x", {a.min_W.x() - t / 2, c.y(), c.z()}, {t / 2, h.y() + t, h.z()}, kShellRgba);
  }
  d->Box("arena_+y", {c.x(), a.max_W.y() + t / 2, c.z()}, {h.x(), t / 2, h.z()}, kShellRgba);
  d->Box("arena_-y", {c.x(), a.min_W.y() - t / 2, c.z()}, {h.x(), t / 2, h.z()}, kShellRgba);
  if (a.ceiling) {
    const double hx = a.type == ArenaType::kBox ? h.x() + t : h.x();
    d->Box("arena_ceiling", {c.x(), c.y(), a.max_W.z() + t / 2}, {hx, h.y() + t, t / 2},
           kShellRgba);
  }
  d->EndBody();
}

// MuJoCo 2.2 prepends the including model's folder to every <include file>, even an absolute
// one. Climbing to the root first ("../" beyond "/" stays at "/") makes an absolute path work
// from any folder up to kMaxDepth deep, for files and for LoadModelString alike.
constexpr int kMaxDepth = 48;
std::string IncludePath(const fs::path& file) {
  std::string up;
  for (int i = 0; i < kMaxDepth; ++i) up += "../";
  return up + fs::absolute(file).lexically_normal().relative_path().string();
}

}  // namespace

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string MjcfFileProblem(const fs::path& mjcf_file) {
  std::string text;
  try {
    text = ReadInputFile(mjcf_file, kMaxModelFileBytes);
  } catch (const InputFileError&) {
    return "";  // the callers' own checks (and MuJoCo) say what is wrong with the file
  }
  // Attributes named file (the name starts after whitespace): file = "X" or 'X'.
  for (std::size_t at = text.find("file"); at != std::string::npos;
       at = text.find("file", at + 4)) {
    if (at == 0 || !std::isspace(static_cast<unsigned char>(text[at - 1]))) continue;
    std::size_t i = at + 4;
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (i >= text.size() || text[i] != '=') continue;
    ++i;
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (i >= text.size() || (text[i] != '"' && text[i] != '\'')) continue;
    const std::size_t end = text.find(text[i], i + 1);
    if (end == std::string::npos) continue;
    if (end - i - 1 < 3) {
      const long line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
      return "line " + std::to_string(line) + ": file=\"" + text.substr(i + 1, end - i - 1) +
             "\": MuJoCo 2.2 cannot read a file name shorter than 3 characters (name it with "
             "its extension)";
    }
  }
  return "";
}

std::string BuildWorldMjcf(const Scenario& scenario, const fs::path& vehicle_model_file) {
  std::error_code ec;
  if (!fs::is_regular_file(vehicle_model_file, ec)) {
    throw ScenarioError(scenario.source_file.string() +
                        ":1: vehicle_model: file not found: " + vehicle_model_file.string());
  }
  if (fs::file_size(vehicle_model_file, ec) > kMaxModelFileBytes) {
    throw ScenarioError(scenario.source_file.string() + ":1: vehicle_model: " +
                        vehicle_model_file.string() + ": larger than 16 MiB (the input limit)");
  }
  if (const std::string problem = MjcfFileProblem(vehicle_model_file); !problem.empty()) {
    throw ScenarioError(scenario.source_file.string() +
                        ":1: vehicle_model: " + vehicle_model_file.string() + ": " + problem);
  }
  Doc body;
  std::ostringstream assets;
  AddArena(&body, scenario.world.arena);
  for (const Obstacle& o : scenario.world.obstacles) AddObstacle(&body, &assets, o);
  for (const MovingObstacle& m : scenario.world.moving_obstacles) AddMover(&body, m);
  if (body.geoms() > kMaxWorldGeoms) {
    throw ScenarioError(scenario.source_file.string() + ":" +
                        std::to_string(KeyLine(scenario.source_file, "world.obstacles")) +
                        ": world.obstacles: the world has " + std::to_string(body.geoms()) +
                        " geoms, more than the limit of " + std::to_string(kMaxWorldGeoms) +
                        " (MuJoCo's collision stack)");
  }

  const int world_geoms = body.geoms() + 1 + (scenario.world.mjcf_include.empty() ? 0 : 64);
  // Contacts and constraint rows come only from touching geoms (no geom has a margin; the
  // clearance is ClearanceProbe's, not MuJoCo's), 4 rows each (condim 3, pyramidal) and at least
  // one, and a run ends at its first touch: 400 of each hold even the drone sunk 5 cm into the
  // floor (WorldBuilder.ConstraintRowsHoldTheDroneSunkIntoTheFloor). MuJoCo 2.2 allocates and
  // clears them in every mjData, a run makes five, and its stack grows with njmax^2: at 1000 rows
  // and 512 contacts a world geom (the rings: 40 000) an mjData cost 30 ms and more. A step that
  // needs more ends the run on MuJoCo's warning, never silently.
  const int njmax = 400;
  const int nconmax = njmax;

  std::ostringstream s;
  s << "<!-- Generated by dwa3d::sim::world::BuildWorldMjcf from scenario \""
    << XmlEscape(scenario.name) << "\". -->\n";
  s << "<mujoco model=\"" << XmlEscape(scenario.name) << "\">\n";
  s << "  <include file=\"" << XmlEscape(IncludePath(vehicle_model_file)) << "\"/>\n";
  if (!scenario.world.mjcf_include.empty()) {
    s << "  <include file=\"" << XmlEscape(IncludePath(scenario.world.mjcf_include)) << "\"/>\n";
  }
  s << "  <size nconmax=\"" << nconmax << "\" njmax=\"" << njmax << "\"";
  // MuJoCo's default stack overflows with thousands of geoms: one that grows with them, for large
  // worlds only (smaller ones keep MuJoCo's default).
  if (world_geoms > kLargeWorldGeoms) s << " nstack=\"" << StackSize(scenario, world_geoms) << "\"";
  s << "/>\n";
  // The offscreen buffer holds the largest frame the scenario asks for (at least 1280 x 720).
  const int offwidth = std::max({1280, scenario.snapshots.width, scenario.video.width});
  const int offheight = std::max({720, scenario.snapshots.height, scenario.video.height});
  s << "  <visual>\n    <global offwidth=\"" << offwidth << "\" offheight=\"" << offheight
    << "\"/>\n  </visual>\n";
  if (!assets.str().empty()) s << "  <asset>\n" << assets.str() << "  </asset>\n";
  s << "  <worldbody>\n" << body.out().str();
  for (const NamedCamera& c : scenario.world.cameras) {
    // MuJoCo cameras look along their -z with y up: x = forward x up_W, y = x x forward.
    const Eigen::Vector3d f = (c.lookat_W - c.pos_W).normalized();
    Eigen::Vector3d x = f.cross(Eigen::Vector3d::UnitZ());
    if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX();  // looking straight up or down
    x.normalize();
    const Eigen::Vector3d y = x.cross(f);
    s << "    <camera name=\"" << XmlEscape(c.name) << "\" pos=\"" << Vec(c.pos_W) << "\" xyaxes=\""
      << Vec(x) << " " << Vec(y) << "\" fovy=\"" << Num(c.fovy_deg) << "\"/>\n";
  }
  s << "  </worldbody>\n";
  s << "</mujoco>\n";
  return s.str();
}

run::SimulationConfig ToSimulationConfig(const Scenario& scenario,
                                         const fs::path& world_mjcf_file) {
  run::SimulationConfig c;
  c.world_mjcf = world_mjcf_file;
  c.start_p_W = scenario.start.pos_W;
  c.start_yaw_rad = scenario.start.yaw_rad;
  c.ground_z_m = scenario.start.ground_z_m;
  c.goals_W = scenario.goals_W;
  c.navigator = scenario.planner.navigator;
  c.navigator.global.bounds_W =
      Eigen::AlignedBox3d(scenario.world.arena.min_W, scenario.world.arena.max_W);
  c.navigator.global.seed = static_cast<std::uint32_t>(scenario.seed & 0xffffffffu);
  c.vehicle.controller.rate_hz = scenario.vehicle.controller_rate_hz;
  c.vehicle.wind = scenario.wind;
  // The random gust train is one more stream of the scenario seed.
  c.vehicle.wind.random.seed = sensors::StreamSeed(scenario.seed, "wind", 0.0);
  c.lidar = scenario.sensors.lidar;
  c.rangefinder = scenario.sensors.rangefinder;
  c.localization = scenario.localization;
  c.faults = scenario.faults;
  c.initial_hover_s = scenario.initial_hover_s;
  c.stuck_after_s = scenario.stuck_after_s;
  c.clearance_tolerance_m = scenario.clearance_tolerance_m;
  c.seed = scenario.seed;
  c.navigator_period_s = scenario.planner.navigator.dwa.control_period_s;
  c.time_limit_s = scenario.time_limit_s;
  for (const MovingObstacle& m : scenario.world.moving_obstacles) {
    c.movers.push_back({m.name, m.script});
  }
  return c;
}

run::PassCriteria ToPassCriteria(const Scenario& scenario) {
  run::PassCriteria p;
  p.outcome = scenario.criteria.outcome;
  p.goal_radius_m = scenario.criteria.goal_radius_m;
  if (!scenario.goals_W.empty()) p.last_goal_W = scenario.goals_W.back();
  p.no_collision = scenario.criteria.no_collision;
  p.min_clearance_m = scenario.criteria.min_clearance_m;
  p.time_limit_s = scenario.criteria.time_limit_s;
  for (const ExpectedAvoidance& a : scenario.criteria.avoidance) {
    p.avoidance.push_back({a.obstacle, a.side, std::nullopt});
  }
  p.drone_half_height_m = scenario.planner.navigator.dwa.h_drone_m / 2;
  return p;
}

}  // namespace dwa3d::sim::world
