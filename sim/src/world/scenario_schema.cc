// The scenario schema: one visitor per struct lists its keys once (the archive's Reader and
// Writer walk them, yaml_archive.h), the limits and cross-checks of a parsed scenario, and the
// public entry points of scenario.h but the overrides (scenario_overrides.cc).

#include "scenario_schema.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <type_traits>

#include "dwa3d/sim/input_file.h"
#include "dwa3d/sim/world/scenario.h"
#include "dwa3d/sim/world/world_builder.h"

namespace dwa3d::sim::world {
namespace {

namespace fs = std::filesystem;
using archive::Context;
using archive::EnumName;
using archive::kMaxListLength;
using archive::MarkAt;
using archive::ParamArchive;
using archive::Reader;
using archive::RootReader;
using archive::Throw;
using archive::Writer;

// ---- limits (docs/hardening.md, "Limits") -------------------------------------------------------

// kMaxCoordinate_m, kMaxAngle_rad and kMaxTimeLimit_s: scenario.h.
constexpr double kMaxArenaVoxels = 2.5e7;  // arena volume / resolution^3 (clearance grid)
// ---- enums -------------------------------------------------------------------------------------

constexpr EnumName<ObstacleType> kObstacleTypes[] = {
    {"box", ObstacleType::kBox},       {"cylinder", ObstacleType::kCylinder},
    {"sphere", ObstacleType::kSphere}, {"wall", ObstacleType::kWall},
    {"ring", ObstacleType::kRing},     {"pipe", ObstacleType::kPipe},
    {"slope", ObstacleType::kSlope},   {"room", ObstacleType::kRoom},
    {"mesh", ObstacleType::kMesh}};
constexpr EnumName<DoorSide> kDoorSides[] = {{"+x", DoorSide::kPlusX},
                                             {"-x", DoorSide::kMinusX},
                                             {"+y", DoorSide::kPlusY},
                                             {"-y", DoorSide::kMinusY}};
constexpr EnumName<DwaPreset> kPresets[] = {{"lateral", DwaPreset::kLateral},
                                            {"vertical", DwaPreset::kVertical}};

// ---- visitors (one list of keys per struct) ----------------------------------------------------

// The lines of one "\n" line as tinyobjloader (MuJoCo's OBJ reader) splits them: a lone "\r"
// ends a line too, so "v\r 1 2 3" is a bare "v" and a line " 1 2 3", not a vertex (counting it
// let a face name a vertex MuJoCo does not have: a heap overflow in MuJoCo, found by
// fuzz_mesh_obj).
std::vector<std::string> ObjLines(const std::string& raw) {
  std::vector<std::string> lines;
  std::size_t begin = 0;
  for (std::size_t end; (end = raw.find('\r', begin)) != std::string::npos; begin = end + 1) {
    lines.push_back(raw.substr(begin, end - begin));
  }
  lines.push_back(raw.substr(begin));
  return lines;
}

// MuJoCo 2.2's OBJ reader reads outside its buffers for a face index past the file's vertices,
// texture coordinates or normals, and when a file has normals (`vn`) and a face vertex names
// none; it dereferences null for vertices without a face of 3 or more (found by fuzz_mesh_obj).
// Malformed `v`, `vt`, `vn` lines are refused too, so that the counts below are MuJoCo's.
// The reason such a file is refused, empty if none.
std::string ObjMeshProblem(const fs::path& file) {
  std::string ext = file.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".obj") return "";
  // Two passes, no copy: positive indices may name what comes later in the file.
  std::ifstream in(file, std::ios::binary);
  const std::string name = file.filename().string();
  long total[3] = {0, 0, 0};  // v, vt, vn
  std::size_t line_number = 0;
  for (std::string raw; std::getline(in, raw);) {
    ++line_number;
    const std::string where = name + ":" + std::to_string(line_number) + ": ";
    for (const char c : raw) {
      if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\r') {
        return where + "a control character";
      }
    }
    for (const std::string& line : ObjLines(raw)) {
      std::istringstream tokens(line);
      std::string tag, number;
      tokens >> tag;
      if (tag != "v" && tag != "vt" && tag != "vn") continue;
      // Numbers only (x y z [w | r g b], u [v [w]], x y z), so that the counts are MuJoCo's.
      int n = 0;
      for (double x = 0; tokens >> number; ++n) {
        const auto [at, ec] = std::from_chars(number.data(), number.data() + number.size(), x);
        if (ec != std::errc() || at != number.data() + number.size()) n = 99;
      }
      const int k = tag == "v" ? 0 : tag == "vt" ? 1 : 2;
      const int min_n[3] = {3, 1, 3}, max_n[3] = {7, 3, 3};
      if (n < min_n[k] || n > max_n[k]) return where + "a malformed '" + tag + "' line";
      ++total[k];
    }
  }
  in.clear();
  in.seekg(0);
  long so_far[3] = {0, 0, 0};  // a negative index counts back from the last one so far
  bool bare_vertex = false;    // a face vertex without a normal
  bool face = false;
  line_number = 0;
  const auto where = [&] { return name + ":" + std::to_string(line_number) + ": "; };
  for (std::string raw; std::getline(in, raw);) {
    ++line_number;
    for (const std::string& line : ObjLines(raw)) {
      std::istringstream tokens(line);
      std::string tag, vertex;
      tokens >> tag;
      if (tag == "v" || tag == "vt" || tag == "vn") ++so_far[tag == "v" ? 0 : tag == "vt" ? 1 : 2];
      if (tag != "f") continue;
      face = true;
      int corners = 0;
      while (tokens >> vertex) {
        ++corners;
        // "v", "v/vt", "v//vn", "v/vt/vn": the vertex index is required.
        std::size_t begin = 0;
        for (int k = 0; k < 3; ++k) {
          const std::size_t end = std::min(vertex.find('/', begin), vertex.size());
          const std::string part = vertex.substr(begin, end - begin);
          if (part.empty()) {
            bare_vertex |= k == 2;
          } else {
            long index = 0;
            const auto [at, ec] = std::from_chars(part.data(), part.data() + part.size(), index);
            const bool number = ec == std::errc() && at == part.data() + part.size();
            if (number && index < 0) index += so_far[k] + 1;
            if (!number || index < 1 || index > total[k]) {
              return where() + "face vertex '" + vertex +
                     "' names a vertex, texture coordinate or normal that the file does not have";
            }
          }
          if (part.empty() && k == 0) {
            return where() + "face vertex '" + vertex + "' has no vertex index";
          }
          if (end == vertex.size()) {
            bare_vertex |= k < 2;
            break;
          }
          begin = end + 1;
        }
      }
      if (corners < 3) return where() + "a face of fewer than 3 vertices";
    }
  }
  if (total[0] > 0 && !face) return name + ": an OBJ file with vertices needs faces (f)";
  if (total[2] > 0 && bare_vertex) {
    return name +
           ": an OBJ file with normals (vn) needs one on every face vertex (v//vn or v/vt/vn)";
  }
  return "";
}

// What is wrong with a mesh file, or "": the checks MuJoCo would otherwise fail on (as an
// internal-looking error), and the mesh limits (docs/hardening.md, "Limits").
constexpr std::uint32_t kMaxMeshTriangles = 200000;
std::string MeshProblem(const fs::path& file) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec) return "cannot read " + file.string();
  if (size > kMaxMeshFileBytes) return "larger than 64 MiB (the mesh limit)";
  std::string ext = file.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".stl") {
    std::ifstream in(file, std::ios::binary);
    char header[84] = {};
    if (size < 84 || !in.read(header, sizeof header)) {
      return "not a binary STL (shorter than its 84-byte header)";
    }
    std::uint32_t n = 0;
    std::memcpy(&n, header + 80, sizeof n);  // little endian, as x86 and arm64
    if (n == 0) return "an STL without triangles";
    if (84 + 50 * static_cast<std::uintmax_t>(n) != size) {
      return "not a binary STL: its header counts " + std::to_string(n) + " triangles (" +
             std::to_string(84 + 50 * static_cast<std::uintmax_t>(n)) + " bytes), the file has " +
             std::to_string(size) + " bytes (ASCII STL is not supported)";
    }
    if (n > kMaxMeshTriangles) return "more than 200000 triangles (the mesh limit)";
    return "";
  }
  if (ext == ".obj") {
    std::string text;
    try {
      text = ReadInputFile(file, kMaxMeshFileBytes);
    } catch (const InputFileError& e) {
      return e.what();
    }
    std::size_t vertices = 0, faces = 0;
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("v ", 0) == 0) ++vertices;
      if (line.rfind("f ", 0) == 0) ++faces;
    }
    if (vertices < 3 || faces == 0) return "an OBJ without faces (no 'v' and 'f' lines)";
    if (faces > kMaxMeshTriangles) return "more than 200000 faces (the mesh limit)";
    return ObjMeshProblem(file);
  }
  if (ext == ".msh") return "";
  return "must be an .stl, .obj or .msh file";
}

// A struct's Serialize (param_info.h) through a Reader or Writer.
template <class V, class T>
void Serialized(V& v, T* value) {
  ParamArchive<V> archive(v);
  value->Serialize(&archive);
}

// Reading: the first range error of `value`'s Serialize (param_info.h), at its key's line.
template <class V, class T>
void CheckSerialized(V& v, const T& value) {
  if constexpr (V::kReading) {
    const ValidationReport r = RangeReport(value);
    if (!r.ok()) v.Fail(r.errors.front().key, r.errors.front().reason);
  }
}

// Serialized, then (reading) CheckSerialized: a struct read with its ranges checked.
template <class V, class T>
void SerializedChecked(V& v, T* value) {
  Serialized(v, value);
  CheckSerialized(v, *value);
}

// A list whose elements are read and written by their Serialize.
template <class V, class T>
void SerializedList(V& v, const char* key, std::vector<T>* list) {
  v.List(key, list, [](V& e, T& element) { Serialized(e, &element); });
}

// A static obstacle: its Serialize, then what a range cannot say.
template <class V>
void VisitObstacle(V& v, Obstacle& o) {
  SerializedChecked(v, &o);
  v.Check(!o.name.empty(), "name", "must not be empty");
  using T = ObstacleType;
  if (o.type == T::kPipe) {
    v.Check((o.to_W - o.from_W).norm() > 1e-6, "to_W", "must differ from from_W");
  }
  if (o.type == T::kRing) {
    v.Check(o.radius_m > o.tube_radius_m, "radius_m", "must be > tube_radius_m");
    v.Check(o.axis_W.norm() > 1e-6, "axis_W", "must not be zero");
  }
  if (o.type == T::kRoom && o.door) {
    const bool along_y = o.door_side == DoorSide::kPlusX || o.door_side == DoorSide::kMinusX;
    const double wall_len = along_y ? o.size_m.y() : o.size_m.x();
    v.Check(std::abs(o.door_offset_m) + o.door_width_m / 2 <= wall_len / 2, "door_width_m",
            "the door does not fit in its wall");
    v.Check(o.door_height_m <= o.size_m.z(), "door_height_m", "must be <= the room height");
  }
  if constexpr (V::kReading) {
    if (o.type == T::kMesh) {
      const std::string problem = MeshProblem(o.file);
      v.Check(problem.empty(), "file", problem);
    }
  }
}

template <class V>
void VisitMover(V& v, MovingObstacle& m) {
  SerializedChecked(v, &m);
  v.Check(!m.name.empty(), "name", "must not be empty");
  v.Check(m.shape == ObstacleType::kBox || m.shape == ObstacleType::kCylinder ||
              m.shape == ObstacleType::kSphere,
          "shape", "must be box, cylinder or sphere");
  v.Check(m.script.waypoints_W.size() >= 2, "waypoints_W", "needs at least 2 waypoints");
}

template <class V>
void VisitPlanner(V& v, NavigatorParams& n) {
  v.Section("global", [&](V& g) { Serialized(g, &n.global); });
  Serialized(v, &n);
  v.Section("map", [&](V& m) { Serialized(m, &n.map); });
}

template <class V>
void VisitLidar(V& v, SensorConfig& s) {
  Serialized(v, &s.lidar);
  v.Path("beam_metadata", &s.beam_metadata);
  v.Section("faults", [&](V& f) {
    sensors::LidarFaults& p = s.lidar.faults;
    Serialized(f, &p);
    SerializedList(f, "dust", &p.dust);
    SerializedList(f, "outages", &p.outages);
    SerializedList(f, "reduced_rates", &p.reduced_rates);
  });
}

template <class V>
void VisitWind(V& v, vehicle::WindConfig& w) {
  Serialized(v, &w);
  SerializedList(v, "gusts", &w.gusts);
  v.Section("random", [&](V& r) { Serialized(r, &w.random); });
  v.Section("region", [&](V& r) { Serialized(r, &w.region); });
}

// The closed loop's faults (sensors::LoopFaults; the LiDAR's own are sensors.lidar.faults).
template <class V>
void VisitLoopFaults(V& v, sensors::LoopFaults& f) {
  SerializedList(v, "lidar_frozen", &f.lidar_frozen);
  SerializedList(v, "pose", &f.pose);
  SerializedList(v, "odometry_z_drift", &f.odometry_z_drift);
  SerializedList(v, "rangefinder_stuck", &f.rangefinder_stuck);
  SerializedList(v, "planner_overruns", &f.planner_overruns);
}

template <class V>
void VisitCriteria(V& v, Criteria& c) {
  SerializedChecked(v, &c);
  v.List("avoidance", &c.avoidance, [](V& a, ExpectedAvoidance& e) {
    Serialized(a, &e);
    a.Check(e.side != AvoidanceSide::kNone, "side", "must be over, under, beside or through");
  });
}

// H.264 with 4:2:0 chroma needs an even size.
template <class V>
void CheckEvenSize(V& v, int width, int height) {
  v.Check(width % 2 == 0, "width", "must be even (H.264, 4:2:0)");
  v.Check(height % 2 == 0, "height", "must be even (H.264, 4:2:0)");
}

// A camera name a frame can use: built in, or one of the world's (any name when an MJCF
// include may define it; the run checks the model before it starts).
template <class V>
void CheckCamera(V& v, const std::string& key, const std::string& name, const World& world) {
  bool known = render::IsBuiltInCamera(name) || !world.mjcf_include.empty();
  for (const NamedCamera& c : world.cameras) known = known || c.name == name;
  v.Check(known, key,
          "no camera named '" + name +
              "' (expected chase, top, side, forward or a world.cameras "
              "name)");
}

template <class V>
void VisitSnapshots(V& v, render::SnapshotConfig& c, const World& world) {
  Serialized(v, &c);
  v.Section("overlays", [&](V& o) { Serialized(o, &c.overlays); });
  CheckSerialized(v, c);
  v.Check(!c.cameras.empty(), "cameras", "needs at least one camera");
  for (std::size_t i = 0; i < c.cameras.size(); ++i) {
    CheckCamera(v, "cameras." + std::to_string(i), c.cameras[i], world);
  }
  for (std::size_t i = 0; i < c.events.size(); ++i) {
    v.Check(run::EventFromName(c.events[i]) != 0, "events." + std::to_string(i),
            "unknown event '" + c.events[i] +
                "' (expected start, first_obstacle, emergency_brake, collision, goal_reached or "
                "end)");
  }
}

template <class V>
void VisitVideo(V& v, render::VideoConfig& c, const World& world) {
  Serialized(v, &c);
  v.Section("overlays", [&](V& o) { Serialized(o, &c.overlays); });
  CheckSerialized(v, c);
  CheckCamera(v, "camera", c.camera, world);
  CheckEvenSize(v, c.width, c.height);
}

bool Inside(const Arena& a, const Eigen::Vector3d& p) {
  return (p.array() >= a.min_W.array()).all() && (p.array() <= a.max_W.array()).all();
}

template <class V>
void VisitScenario(V& v, Scenario& s) {
  v.Field("name", &s.name, true);
  v.Check(!s.name.empty(), "name", "must not be empty");
  v.Field("description", &s.description);
  v.Field("seed", &s.seed);
  SerializedChecked(v, &s);

  v.Section("world", [&](V& w) {
    w.Section("arena", [&](V& a) {
      SerializedChecked(a, &s.world.arena);
      a.Check((s.world.arena.max_W.array() > s.world.arena.min_W.array()).all(), "max_W",
              "must exceed min_W in x, y and z");
    });
    w.List("obstacles", &s.world.obstacles, [](V& o, Obstacle& e) { VisitObstacle(o, e); });
    w.List("moving_obstacles", &s.world.moving_obstacles,
           [](V& o, MovingObstacle& e) { VisitMover(o, e); });
    w.Path("mjcf_include", &s.world.mjcf_include);
    if constexpr (V::kReading) {
      std::error_code ec;
      w.Check(s.world.mjcf_include.empty() ||
                  fs::file_size(s.world.mjcf_include, ec) <= kMaxModelFileBytes,
              "mjcf_include", "larger than 16 MiB (the input limit)");
      if (!s.world.mjcf_include.empty()) {
        const std::string problem = MjcfFileProblem(s.world.mjcf_include);
        w.Check(problem.empty(), "mjcf_include", s.world.mjcf_include.string() + ": " + problem);
      }
    }
    w.List("cameras", &s.world.cameras, [](V& c, NamedCamera& e) {
      SerializedChecked(c, &e);
      c.Check(!e.name.empty() && !render::IsBuiltInCamera(e.name) && e.name != "fpv", "name",
              "must be a new name (chase, top, side, forward and fpv are taken)");
      c.Check((e.lookat_W - e.pos_W).norm() > 1e-6, "lookat_W", "must differ from pos_W");
    });
    if constexpr (V::kReading) {
      std::set<std::string> cameras;
      for (std::size_t i = 0; i < s.world.cameras.size(); ++i) {
        if (!cameras.insert(s.world.cameras[i].name).second) {
          w.Fail("cameras." + std::to_string(i) + ".name",
                 "duplicate camera name '" + s.world.cameras[i].name + "'");
        }
      }
      std::set<std::string> names;
      for (std::size_t i = 0; i < s.world.obstacles.size(); ++i) {
        if (!names.insert(s.world.obstacles[i].name).second) {
          w.Fail("obstacles." + std::to_string(i) + ".name",
                 "duplicate obstacle name '" + s.world.obstacles[i].name + "'");
        }
      }
      for (std::size_t i = 0; i < s.world.moving_obstacles.size(); ++i) {
        const std::string& name = s.world.moving_obstacles[i].name;
        if (!names.insert(name).second) {
          w.Fail("moving_obstacles." + std::to_string(i) + ".name",
                 "duplicate obstacle name '" + name + "'");
        }
      }
    }
  });

  v.Section("start", [&](V& st) {
    SerializedChecked(st, &s.start);
    st.Check(Inside(s.world.arena, s.start.pos_W), "pos_W", "outside the arena");
    st.Check(s.start.ground_z_m < s.start.pos_W.z(), "ground_z_m", "must be below pos_W");
  });

  v.Section(
      "mission",
      [&](V& m) {
        if constexpr (V::kReading) {
          m.Check(m.Has("goal_W") != m.Has("goals_W"), "goals_W",
                  "give exactly one of goal_W and goals_W");
          if (m.Has("goal_W")) {
            Eigen::Vector3d g;
            m.Field("goal_W", &g, true);
            s.goals_W = {g};
          } else {
            m.Field("goals_W", &s.goals_W, true);
          }
          const std::string key = m.Has("goal_W") ? "goal_W" : "goals_W";
          m.Check(!s.goals_W.empty(), key, "needs at least one goal");
          for (const auto& g : s.goals_W)
            m.Check(Inside(s.world.arena, g), key, "outside the arena");
        } else {
          m.Field("goals_W", &s.goals_W);
        }
      },
      true);

  NavigatorParams& nav = s.planner.navigator;
  v.Section("planner", [&](V& p) { VisitPlanner(p, nav); });
  v.Section("dwa", [&](V& d) {
    const DwaPreset before = s.planner.preset;
    d.Enum("preset", &s.planner.preset, kPresets);
    d.Field("as_published", &s.planner.as_published);
    if constexpr (V::kReading) {
      // The preset first, then the listed overrides.
      if (d.Has("preset") || before != s.planner.preset) {
        nav.dwa = s.planner.preset == DwaPreset::kVertical ? Dwa3dParams::Vertical()
                                                           : Dwa3dParams::Lateral();
      }
    }
    Serialized(d, &nav.dwa);
    if constexpr (V::kReading) {
      // Last, so that it holds whatever else is listed (and --set, which edits the effective
      // document, where every key is listed).
      if (s.planner.as_published) {
        nav.dwa.SetAsPublished();
        nav.goal_horizon = false;
        nav.clear_own_volume_occupied = false;
      }
    }
  });

  v.Section("sensors", [&](V& se) {
    se.Section("lidar", [&](V& l) { VisitLidar(l, s.sensors); });
    se.Section("rangefinder", [&](V& r) { Serialized(r, &s.sensors.rangefinder); });
  });
  v.Section("vehicle", [&](V& ve) { SerializedChecked(ve, &s.vehicle); });
  v.Section("wind", [&](V& w) { VisitWind(w, s.wind); });
  v.Section("localization", [&](V& l) { Serialized(l, &s.localization); });
  v.Section("faults", [&](V& f) { VisitLoopFaults(f, s.faults); });
  // The criteria's time limit defaults to the run's.
  if constexpr (V::kReading) s.criteria.time_limit_s = s.time_limit_s;
  v.Section("criteria", [&](V& c) {
    VisitCriteria(c, s.criteria);
    if constexpr (V::kReading) {
      for (std::size_t i = 0; i < s.criteria.avoidance.size(); ++i) {
        const std::string& name = s.criteria.avoidance[i].obstacle;
        bool found = false;
        for (const auto& o : s.world.obstacles) found |= o.name == name;
        c.Check(found, "avoidance." + std::to_string(i) + ".obstacle",
                "no static obstacle named '" + name + "'");
      }
    }
  });
  v.Section("snapshots", [&](V& sn) { VisitSnapshots(sn, s.snapshots, s.world); });
  v.Section("video", [&](V& vi) { VisitVideo(vi, s.video, s.world); });
}

// ---- limits and cross-checks on the parsed scenario ---------------------------------------------

// Whether p lies inside obstacle o (primitives; rooms and meshes are not checked).
bool InsideObstacle(const Obstacle& o, const Eigen::Vector3d& p) {
  using T = ObstacleType;
  const Eigen::Vector3d d = p - o.pos_W;
  const Eigen::Vector3d local = Eigen::AngleAxisd(-o.yaw_rad, Eigen::Vector3d::UnitZ()) * d;
  switch (o.type) {
    case T::kBox:
      return (local.array().abs() < (o.size_m / 2).array()).all();
    case T::kSlope: {
      const Eigen::Vector3d q = Eigen::AngleAxisd(-o.pitch_rad, Eigen::Vector3d::UnitY()) * local;
      return (q.array().abs() < (o.size_m / 2).array()).all();
    }
    case T::kWall:
      return std::abs(local.x()) < o.length_m / 2 && std::abs(local.y()) < o.thickness_m / 2 &&
             local.z() > 0.0 && local.z() < o.height_m;
    case T::kCylinder:
      return local.head<2>().norm() < o.radius_m && std::abs(local.z()) < o.height_m / 2;
    case T::kSphere:
      return d.norm() < o.radius_m;
    case T::kPipe: {
      const Eigen::Vector3d axis = o.to_W - o.from_W;
      const double t = (p - o.from_W).dot(axis) / axis.squaredNorm();
      return t > 0.0 && t < 1.0 && (o.from_W + t * axis - p).norm() < o.radius_m;
    }
    case T::kRing: {
      const Eigen::Vector3d n = o.axis_W.normalized();
      const Eigen::Vector3d in_plane = d - d.dot(n) * n;
      const double off = in_plane.norm() - o.radius_m;
      return std::hypot(off, d.dot(n)) < o.tube_radius_m;
    }
    case T::kRoom:
    case T::kMesh:
      return false;
  }
  return false;
}

template <class R>
void CheckLimits(const Scenario& s, const R& at) {
  const Arena& a = s.world.arena;
  const double res = s.planner.navigator.map.resolution_m;
  if (res > 0.0) {
    const Eigen::Vector3d cells = (a.max_W - a.min_W) / res;
    if (cells.x() * cells.y() * cells.z() > kMaxArenaVoxels) {
      at.Fail("world.arena.max_W",
              "the arena holds more than 2.5e7 voxels of planner.map.resolution_m (the limit of "
              "the planners' grids): make it smaller or the resolution coarser");
    }
    // OctoMap's 16-level keys reach +-2^15 voxels from the origin.
    const double reach = res * 32768.0 * 0.9;
    if ((a.min_W.array().abs() > reach).any() || (a.max_W.array().abs() > reach).any()) {
      at.Fail("world.arena.max_W", "lies beyond the map's reach of +-" +
                                       std::to_string(static_cast<int>(reach)) +
                                       " m at planner.map.resolution_m");
    }
  }
  for (std::size_t i = 0; i < s.world.obstacles.size(); ++i) {
    const Obstacle& o = s.world.obstacles[i];
    const std::string key = "world.obstacles." + std::to_string(i);
    if (InsideObstacle(o, s.start.pos_W)) {
      at.Fail("start.pos_W", "inside obstacle '" + o.name + "' (" + key + ")");
    }
    for (std::size_t g = 0; g < s.goals_W.size(); ++g) {
      if (InsideObstacle(o, s.goals_W[g])) {
        at.Fail(s.goals_W.size() == 1 ? "mission.goal_W" : "mission.goals_W." + std::to_string(g),
                "inside obstacle '" + o.name + "' (" + key + ")");
      }
    }
  }
}

}  // namespace

namespace detail {

void RaiseScenarioError(const std::string& message) { throw ScenarioError(message); }

Scenario ParseDocument(const YAML::Node& doc, const Context& ctx) {
  Scenario s;
  {
    Reader root(doc, "", &ctx);
    VisitScenario(root, s);
    root.Finish();
  }
  const RootReader located(doc, &ctx);
  CheckLimits(s, located);
  NavigatorParams& nav = s.planner.navigator;
  nav.global.bounds_W = Eigen::AlignedBox3d(s.world.arena.min_W, s.world.arena.max_W);
  nav.global.seed = static_cast<std::uint32_t>(s.seed & 0xffffffffu);
  // The report's keys are the navigator's: dwa.* is the file's own section, the rest planner.*.
  for (const Problem& p : nav.Validate().errors) {
    located.Fail(p.key.rfind("dwa.", 0) == 0 ? p.key : "planner." + p.key, p.reason);
  }
  if (!s.sensors.beam_metadata.empty()) {
    try {
      s.sensors.lidar.beams = sensors::LoadOusterBeamIntrinsics(s.sensors.beam_metadata);
    } catch (const sensors::SensorConfigError& e) {
      located.Fail("sensors.lidar.beam_metadata", e.what());
    }
  }
  // Each struct's report, at the line of the key it names (the first error: one per message).
  const auto fail_first = [&](const std::string& section, const ValidationReport& report) {
    if (!report.ok())
      located.Fail(section + "." + report.errors.front().key, report.errors.front().reason);
  };
  fail_first("sensors.lidar", s.sensors.lidar.Validate());
  fail_first("sensors.rangefinder", s.sensors.rangefinder.Validate());
  fail_first("localization", s.localization.Validate());
  fail_first("faults", s.faults.Validate());
  fail_first("wind", s.wind.Validate());
  vehicle::VehicleSimConfig vc;
  vc.controller.rate_hz = s.vehicle.controller_rate_hz;
  try {
    vc.controller.Validate();
  } catch (const std::invalid_argument& e) {
    located.Fail("vehicle.controller_rate_hz", e.what());
  }
  return s;
}

}  // namespace detail

const char* ToString(ArenaType t) {
  switch (t) {
    case ArenaType::kNone:
      return "none";
    case ArenaType::kBox:
      return "box";
    case ArenaType::kTunnel:
      return "tunnel";
  }
  return "?";
}

const char* ToString(ObstacleType t) {
  for (const auto& e : kObstacleTypes) {
    if (e.value == t) return e.name;
  }
  return "?";
}

const char* ToString(DoorSide s) {
  for (const auto& e : kDoorSides) {
    if (e.value == s) return e.name;
  }
  return "?";
}

bool ParseObstacleType(const std::string& text, ObstacleType* out) {
  for (const auto& e : kObstacleTypes) {
    if (text == e.name) {
      *out = e.value;
      return true;
    }
  }
  return false;
}

Scenario ParseScenario(const std::string& yaml_text, const std::string& source_name,
                       const std::filesystem::path& base_dir) {
  const Context ctx{source_name, base_dir, false, &detail::RaiseScenarioError};
  const YAML::Node doc = archive::LoadYaml(yaml_text, ctx);
  Scenario s = detail::ParseDocument(doc, ctx);
  s.source_file = source_name;
  return s;
}

Scenario LoadScenario(const std::filesystem::path& yaml_file) {
  std::string text;
  try {
    text = ReadInputFile(yaml_file);
  } catch (const InputFileError& e) {
    throw ScenarioError(yaml_file.string() + ":1: (file): " + e.what());
  }
  Scenario s = ParseScenario(text, yaml_file.string(), fs::absolute(yaml_file).parent_path());
  s.source_file = yaml_file;
  return s;
}

int KeyLine(const std::filesystem::path& yaml_file, const std::string& key_path) {
  try {
    const YAML::Mark m = MarkAt(YAML::Load(ReadInputFile(yaml_file)), key_path);
    return m.is_null() ? 1 : m.line + 1;
  } catch (const std::exception&) {
    return 1;
  }
}

std::string EffectiveScenarioYaml(const Scenario& scenario) {
  Scenario copy = scenario;
  YAML::Emitter out;
  out << YAML::BeginMap;
  Writer w(&out);
  VisitScenario(w, copy);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

bool operator==(const Scenario& a, const Scenario& b) {
  return EffectiveScenarioYaml(a) == EffectiveScenarioYaml(b);
}

}  // namespace dwa3d::sim::world
