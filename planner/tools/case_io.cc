#include "case_io.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "dwa3d/navigator.h"

namespace dwa3d::io {
namespace {

using nlohmann::json;

[[noreturn]] void Fail(const std::string& key, const std::string& reason) {
  throw CaseError(key + ": " + reason);
}

const json& Member(const json& obj, const std::string& path, const char* name) {
  auto it = obj.find(name);
  if (it == obj.end()) Fail(path + name, "missing");
  return *it;
}

void ExpectObject(const json& j, const std::string& key, const std::set<std::string>& allowed) {
  if (!j.is_object()) Fail(key, "must be an object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!allowed.count(it.key()))
      Fail(key.empty() ? it.key() : key + "." + it.key(), "unknown key");
  }
}

double Number(const json& j, const std::string& key) {
  if (!j.is_number()) Fail(key, "must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) Fail(key, "must be finite");
  return v;
}

Eigen::Vector3d Vec3(const json& j, const std::string& key) {
  if (!j.is_array() || j.size() != 3) Fail(key, "must be an array of 3 numbers");
  return {Number(j[0], key + "[0]"), Number(j[1], key + "[1]"), Number(j[2], key + "[2]")};
}

// A number within [-limit, limit]: magnitudes far beyond any flight are typos (limits are
// choices, docs/hardening.md "Planner tools").
double Bounded(const json& j, const std::string& key, double limit, const char* unit) {
  const double v = Number(j, key);
  if (std::abs(v) > limit) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "must be within +-%g %s", limit, unit);
    Fail(key, buf);
  }
  return v;
}

// A point the map can hold: OctoMap's 16-bit keys reach +-32768 voxels from the origin.
Eigen::Vector3d MapPoint(const json& j, const std::string& key, double resolution_m) {
  Eigen::Vector3d p = Vec3(j, key);
  const double reach = 32767.0 * resolution_m;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(p[i]) >= reach) {
      char buf[128];
      std::snprintf(buf, sizeof buf,
                    "must lie within +-%g m (the map's range at map.resolution %g m)", reach,
                    resolution_m);
      Fail(key + "[" + std::to_string(i) + "]", buf);
    }
  }
  return p;
}

// A struct's Serialize (param_info.h) reading a case's object at key path `at` ("params").
class JsonParams {
 public:
  JsonParams(const json& j, std::string at) : j_(j), at_(std::move(at)) {}
  void Visit(const ParamInfo& info, double* v) {
    if (const json* n = Find(info)) *v = Number(*n, Key(info.name));
  }
  void Visit(const ParamInfo& info, int* v) {
    if (const json* n = Find(info)) {
      const double d = Number(*n, Key(info.name));
      if (d != std::floor(d) || d < info.min || d > info.max) {
        Fail(Key(info.name), "must be a whole number in [" + ParamNumber(info.min) + ", " +
                                 ParamNumber(info.max) + "]");
      }
      *v = static_cast<int>(d);
    }
  }
  void Visit(const ParamInfo& info, bool* v) {
    if (const json* n = Find(info)) {
      if (!n->is_boolean()) Fail(Key(info.name), "must be true or false");
      *v = n->get<bool>();
    }
  }
  template <class E>
  void Visit(const ParamInfo& info, E* v) {
    const json* n = Find(info);
    if (!n) return;
    std::string choices;
    for (E e : EnumValues<E>::kAll) {
      if (n->is_string() && n->get<std::string>() == ToString(e)) {
        *v = e;
        return;
      }
      choices += (choices.empty() ? "\"" : " or \"") + std::string(ToString(e)) + "\"";
    }
    Fail(Key(info.name), "must be " + choices);
  }
  // Every key of the object that Serialize did not name, beside `also` (the caller's own).
  void Finish(const std::set<std::string>& also = {}) const {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      if (!known_.count(it.key()) && !also.count(it.key())) Fail(Key(it.key()), "unknown key");
    }
  }

 private:
  std::string Key(const std::string& name) const { return at_ + "." + name; }
  const json* Find(const ParamInfo& info) {
    known_.insert(info.name);
    if (info.old_name && j_.contains(info.old_name)) {
      Fail(Key(info.old_name), std::string("renamed to ") + info.name + " (names carry units)");
    }
    const auto it = j_.find(info.name);
    if (it == j_.end() && info.required) Fail(Key(info.name), "missing");
    return it == j_.end() ? nullptr : &*it;
  }
  const json& j_;
  std::string at_;
  std::set<std::string> known_;
};

Dwa3dParams ParseParams(const json& j) {
  if (!j.is_object()) Fail("params", "must be an object");
  Dwa3dParams p;
  JsonParams archive(j, "params");
  p.Serialize(&archive);
  archive.Finish();
  const ValidationReport report = Validate(p);
  if (!report.ok()) throw CaseError("params." + report.errors.front().ToString());
  return p;
}

// "line:col" (1-based) of a byte offset, as editors show it.
std::string LineCol(const std::string& text, std::size_t offset) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < std::min(offset, text.size()); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return std::to_string(line) + ":" + std::to_string(col);
}

CaseMap ParseMap(const json& map) {
  ExpectObject(map, "map", {"resolution", "occupied", "free_box"});
  CaseMap c;
  c.resolution_m = Number(Member(map, "map.", "resolution"), "map.resolution");
  if (c.resolution_m < 0.01 || c.resolution_m > 2.0)
    Fail("map.resolution", "must be in [0.01, 2] m");
  const json& occ = Member(map, "map.", "occupied");
  if (!occ.is_array()) Fail("map.occupied", "must be an array of [x, y, z] points");
  c.occupied_W.reserve(occ.size());
  for (std::size_t i = 0; i < occ.size(); ++i) {
    c.occupied_W.push_back(
        MapPoint(occ[i], "map.occupied[" + std::to_string(i) + "]", c.resolution_m));
  }
  if (auto it = map.find("free_box"); it != map.end()) {
    ExpectObject(*it, "map.free_box", {"min", "max"});
    const Eigen::Vector3d lo =
        MapPoint(Member(*it, "map.free_box.", "min"), "map.free_box.min", c.resolution_m);
    const Eigen::Vector3d hi =
        MapPoint(Member(*it, "map.free_box.", "max"), "map.free_box.max", c.resolution_m);
    if ((hi.array() < lo.array()).any()) Fail("map.free_box", "max must be >= min on every axis");
    const Eigen::Vector3d cells = (hi - lo) / c.resolution_m;
    if ((cells.array() + 1.0).prod() > kMaxFreeBoxVoxels) {
      Fail("map.free_box", "spans more than 2e7 voxels at this resolution");
    }
    c.free_box_W = Eigen::AlignedBox3d(lo, hi);
  }
  return c;
}

}  // namespace

PlanningCase ParseCase(const json& j) {
  ExpectObject(j, "", {"params", "state", "subgoal", "map"});
  PlanningCase c;
  if (auto it = j.find("params"); it != j.end()) c.params = ParseParams(*it);

  c.map = ParseMap(Member(j, "", "map"));  // first: its resolution bounds the points
  const json& state = Member(j, "", "state");
  ExpectObject(state, "state", {"position", "yaw", "velocity"});
  c.pose.p_W = MapPoint(Member(state, "state.", "position"), "state.position", c.map.resolution_m);
  c.pose.yaw_rad = Bounded(Member(state, "state.", "yaw"), "state.yaw", 1e3, "rad");
  const json& vel = Member(state, "state.", "velocity");
  ExpectObject(vel, "state.velocity", {"vx", "vz", "wz"});
  // As the params' own limits on v_max and w_max (dwa3d_params.cc).
  c.velocity.vx_mps =
      Bounded(Member(vel, "state.velocity.", "vx"), "state.velocity.vx", 100, "m/s");
  c.velocity.vz_mps =
      Bounded(Member(vel, "state.velocity.", "vz"), "state.velocity.vz", 100, "m/s");
  c.velocity.wz_radps =
      Bounded(Member(vel, "state.velocity.", "wz"), "state.velocity.wz", 100, "rad/s");

  c.subgoal_W = MapPoint(Member(j, "", "subgoal"), "subgoal", c.map.resolution_m);
  return c;
}

json LoadJson(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw CaseError(path.string() + ": cannot open the case file: it is a folder");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CaseError(path.string() + ": cannot open the case file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    // e.byte is 1-based.
    throw CaseError(path.string() + ":" + LineCol(text, e.byte > 0 ? e.byte - 1 : 0) +
                    ": malformed JSON");
  } catch (const json::out_of_range& e) {
    // nlohmann reports an overflowing literal ("1e999", i.e. infinity) with the token only:
    // find it to name the line and the key it belongs to.
    const std::string what = e.what();
    const auto q0 = what.find('\''), q1 = what.rfind('\'');
    const std::string token = q0 < q1 ? what.substr(q0 + 1, q1 - q0 - 1) : "";
    const std::size_t at = token.empty() ? std::string::npos : text.find(token);
    if (at == std::string::npos) throw CaseError(path.string() + ": number out of range");
    std::string key = "(value)";
    const std::size_t colon = text.rfind(':', at);
    if (colon != std::string::npos) {
      const std::size_t close = text.rfind('"', colon);
      const std::size_t open = close == std::string::npos ? close : text.rfind('"', close - 1);
      if (open != std::string::npos) key = text.substr(open + 1, close - open - 1);
    }
    throw CaseError(path.string() + ":" + LineCol(text, at) + ": " + key + ": " + token +
                    " is not a finite number");
  }
  return j;
}

GlobalCase ParseGlobalCase(const json& j) {
  ExpectObject(j, "", {"start", "goal", "planner", "map"});
  GlobalCase c;
  c.map = ParseMap(Member(j, "", "map"));  // first: its resolution bounds the points
  c.start_W = MapPoint(Member(j, "", "start"), "start", c.map.resolution_m);
  c.goal_W = MapPoint(Member(j, "", "goal"), "goal", c.map.resolution_m);
  const json& p = Member(j, "", "planner");
  if (!p.is_object()) Fail("planner", "must be an object");
  GlobalPlannerParams& g = c.planner;
  Member(p, "planner.", "variant");  // required in a case
  JsonParams archive(p, "planner");
  g.Serialize(&archive);
  archive.Finish({"seed", "bounds"});
  if (auto it = p.find("seed"); it != p.end()) {
    const double v = Number(*it, "planner.seed");
    if (v != std::floor(v) || v < 0 || v > 4294967295.0) {
      Fail("planner.seed", "must be a whole number in [0, 4294967295]");
    }
    g.seed = static_cast<std::uint32_t>(v);
  }
  if (g.max_iterations > 0 && !p.contains("time_limit_s")) g.time_limit_s = kSafetyNetTimeLimit_s;
  const json& bounds = Member(p, "planner.", "bounds");
  ExpectObject(bounds, "planner.bounds", {"min", "max"});
  g.bounds_W =
      Eigen::AlignedBox3d(Vec3(Member(bounds, "planner.bounds.", "min"), "planner.bounds.min"),
                          Vec3(Member(bounds, "planner.bounds.", "max"), "planner.bounds.max"));
  for (const ValidationReport& r : {g.Validate(), CheckGridSize(g, c.map.resolution_m)}) {
    if (!r.ok()) throw CaseError("planner." + r.errors.front().ToString());
  }
  for (const auto& [what, x] : {std::pair{"start", c.start_W}, std::pair{"goal", c.goal_W}}) {
    if (!g.bounds_W.contains(x)) Fail(what, "lies outside planner.bounds");
  }
  return c;
}

namespace {

// The line of the key path (e.g. "planner.bounds.min[0]") in the JSON text: each named key
// searched for after the one before it (an index stays at its array's key); 0 when not found.
std::size_t KeyLine(const std::string& text, const std::string& key_path) {
  std::size_t at = 0, found = std::string::npos;
  std::size_t i = 0;
  while (i < key_path.size()) {
    const std::size_t end = key_path.find_first_of(".[", i);
    const std::string name = key_path.substr(i, end == std::string::npos ? end : end - i);
    if (!name.empty()) {
      const std::size_t hit = text.find("\"" + name + "\"", at);
      if (hit == std::string::npos) break;
      found = at = hit;
    }
    if (end == std::string::npos) break;
    i = key_path[end] == '[' ? key_path.find(']', end) : end;
    if (i == std::string::npos) break;
    ++i;
  }
  if (found == std::string::npos) return 0;
  return 1 + static_cast<std::size_t>(
                 std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(found), '\n'));
}

// Parses a file with `parse`, prefixing its key errors with the file name and the key's line.
template <typename Case>
Case LoadWith(const std::filesystem::path& path, Case (*parse)(const json&)) {
  const json j = LoadJson(path);
  try {
    return parse(j);
  } catch (const CaseError& e) {
    const std::string what = e.what();
    const std::size_t colon = what.find(": ");
    std::string text;
    if (std::ifstream in{path, std::ios::binary}) {
      std::stringstream buffer;
      buffer << in.rdbuf();
      text = buffer.str();
    }
    const std::size_t line = colon == std::string::npos ? 0 : KeyLine(text, what.substr(0, colon));
    throw CaseError(path.string() + ":" + (line > 0 ? std::to_string(line) + ":" : "") + " " +
                    what);
  }
}

}  // namespace

PlanningCase LoadCase(const std::filesystem::path& path) { return LoadWith(path, &ParseCase); }

GlobalCase LoadGlobalCase(const std::filesystem::path& path) {
  return LoadWith(path, &ParseGlobalCase);
}

std::string ParameterReference() {
  auto table = [](const char* heading, auto params) {
    MarkdownRows rows;
    params.Serialize(&rows);
    return std::string("### ") + heading +
           "\n\n| key | unit | default | range | meaning |\n|---|---|---|---|---|\n" + rows.rows;
  };
  // Dwa3dParams: the lateral preset (the vertical one swaps k_psi and k_z).
  return table("`dwa` (scenario), `\"params\"` (dwa3d-plan case)", Dwa3dParams{}) + "\n" +
         table("`planner` (scenario)", NavigatorParams{}) + "\n" +
         table("`planner.map` (scenario)", OccupancyMapParams{}) + "\n" +
         table(
             "`planner.global` (scenario), `\"planner\"` (dwa3d-global case, with `seed` and "
             "`bounds`); the library's defaults (a scenario's: max_iterations 3000, "
             "time_limit_s 30)",
             GlobalPlannerParams{});
}

OccupancyMap BuildCaseMap(const CaseMap& c) {
  OccupancyMapParams mp;
  mp.resolution_m = c.resolution_m;
  OccupancyMap map(mp);
  if (c.free_box_W) {
    const Eigen::Vector3d lo = c.free_box_W->min(), hi = c.free_box_W->max();
    // Voxel centres inside the box: start from the centre of the voxel holding `lo`.
    octomap::OcTreeKey k0;
    if (!map.KeyOf(lo, &k0)) {  // ParseMap keeps the box in range
      throw std::invalid_argument("map.free_box: outside the map's key range");
    }
    const Eigen::Vector3d c0 = map.CenterOf(k0);
    const double r = c.resolution_m;
    for (double x = c0.x(); x <= hi.x() + 1e-9; x += r) {
      if (x < lo.x() - 1e-9) continue;
      for (double y = c0.y(); y <= hi.y() + 1e-9; y += r) {
        if (y < lo.y() - 1e-9) continue;
        for (double z = c0.z(); z <= hi.z() + 1e-9; z += r) {
          if (z < lo.z() - 1e-9) continue;
          map.SetFree({x, y, z});
        }
      }
    }
  }
  for (const Eigen::Vector3d& p : c.occupied_W) {
    if (!map.SetOccupied(p)) throw CaseError("map.occupied: point outside the map's key range");
  }
  return map;
}

nlohmann::json DecisionToJson(const Decision& d, const ValidationReport& report,
                              const Evaluation* evaluation) {
  json out;
  out["command"] = {{"vx", d.command.vx_mps}, {"vz", d.command.vz_mps}, {"wz", d.command.wz_radps}};
  out["emergency_brake"] = d.emergency_brake;
  out["score"] = d.score;
  out["terms"] = {{"head_psi", d.terms.head_psi},
                  {"head_z", d.terms.head_z},
                  {"dist", d.terms.dist},
                  {"vel", d.terms.vel}};
  out["dist_min"] = d.dist_min_m;
  out["candidates"] = d.candidates;
  out["admissible"] = d.admissible;
  out["rays_cast"] = d.rays_cast;
  out["warnings"] = report.warnings;
  if (evaluation) {
    json all = json::array();
    for (const CandidateEvaluation& c : evaluation->candidates) {
      all.push_back({{"vx", c.v.vx_mps},
                     {"vz", c.v.vz_mps},
                     {"wz", c.v.wz_radps},
                     {"admissible", c.admissible},
                     {"head_psi", c.terms.head_psi},
                     {"head_z", c.terms.head_z},
                     {"dist", c.terms.dist},
                     {"vel", c.terms.vel},
                     {"dist_min", c.dist_min_m},
                     {"g", c.g}});
    }
    out["evaluated"] = std::move(all);
  }
  return out;
}

json GlobalPathToJson(const GlobalPath& path, bool with_timing) {
  json out;
  out["status"] = path.ok() ? "ok" : "no_path";
  json pts = json::array();
  for (const Eigen::Vector3d& p : path.waypoints_W) pts.push_back({p.x(), p.y(), p.z()});
  out["path"] = std::move(pts);
  out["cost"] = path.cost;
  out["length_m"] = path.length_m;
  if (with_timing) out["planning_time_s"] = path.planning_time_s;
  out["iterations"] = path.iterations;
  out["ended_by"] = ToString(path.ended_by);
  if (!path.ok()) out["reason"] = path.reason;
  return out;
}

}  // namespace dwa3d::io
