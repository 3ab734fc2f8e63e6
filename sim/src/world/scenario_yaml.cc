// YAML <-> Scenario. One visitor per struct (Visit* below) lists every key once; the Reader (from
// a YAML::Node, with line marks, unknown-key and type checks) and the Writer (the effective
// scenario) both walk it, so parsing, writing and the round trip cannot drift apart.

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

#include "../one_line.h"
#include "../yaml_cpp.h"
#include "dwa3d/sim/input_file.h"
#include "dwa3d/sim/world/scenario.h"
#include "dwa3d/sim/world/world_builder.h"

namespace dwa3d::sim::world {
namespace {

namespace fs = std::filesystem;

// ---- limits (docs/hardening.md, "Limits") -------------------------------------------------------

constexpr std::size_t kMaxListLength = 10000;  // any list: obstacles, waypoints, gusts, times...
constexpr double kMaxMagnitude = 1e6;          // any number
constexpr double kMaxCoordinate_m = 1e4;       // any position, the arena's corners (10 km)
constexpr double kMaxArenaVoxels = 2.5e7;      // arena volume / resolution^3 (clearance grid)
constexpr double kMaxTimeLimit_s = 3600.0;     // simulated time of one run
constexpr double kMaxAngle_rad = 100.0;        // yaw angles (about 16 turns)
constexpr double kMaxWind_mps = 50.0;          // constant wind, gusts, random gusts (each)
constexpr double kMaxDrift = 1.0;              // odometry drift, per sqrt(s)
constexpr std::size_t kMaxNameBytes = 256;

// ---- enums -------------------------------------------------------------------------------------

template <class E>
struct EnumName {
  const char* name;
  E value;
};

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
constexpr EnumName<MoverStart> kMoverStarts[] = {{"time", MoverStart::kAtTime},
                                                 {"drone_moves", MoverStart::kWhenDroneMoves}};
constexpr EnumName<MoverStop> kMoverStops[] = {{"arrival", MoverStop::kOnArrival},
                                               {"blocking_path", MoverStop::kWhenBlockingPath}};
constexpr EnumName<ArenaType> kArenaTypes[] = {
    {"none", ArenaType::kNone}, {"box", ArenaType::kBox}, {"tunnel", ArenaType::kTunnel}};
constexpr EnumName<DwaPreset> kPresets[] = {{"lateral", DwaPreset::kLateral},
                                            {"vertical", DwaPreset::kVertical}};
constexpr EnumName<LocalizationMode> kLocModes[] = {
    {"ground_truth", LocalizationMode::kGroundTruth}, {"drift", LocalizationMode::kDrift}};
constexpr EnumName<AvoidanceSide> kSides[] = {{"none", AvoidanceSide::kNone},
                                              {"over", AvoidanceSide::kOver},
                                              {"under", AvoidanceSide::kUnder},
                                              {"beside", AvoidanceSide::kBeside},
                                              {"through", AvoidanceSide::kThrough}};

// The table of an enum that a planner struct serializes (EnumValues and ToString, param_info.h).
template <class E>
const auto& PlannerEnumTable() {
  static const auto table = [] {
    constexpr auto& all = EnumValues<E>::kAll;
    std::array<EnumName<E>, std::size(all)> t{};
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = {ToString(all[i]), all[i]};
    return t;
  }();
  return table;
}

template <class Table>
std::string EnumChoices(const Table& table) {
  std::string s;
  for (const auto& e : table) s += (s.empty() ? "" : ", ") + std::string(e.name);
  return s;
}

std::string FormatDouble(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  std::string s(buf, r.ptr);
  // Keep it a float for readers that type scalars (1 -> 1.0).
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

// ---- errors ------------------------------------------------------------------------------------

struct Context {
  std::string source;  // file name in messages
  fs::path base_dir;
  bool override_mode = false;  // every message located at "--set:1"
};

[[noreturn]] void Throw(const Context& ctx, const YAML::Mark& mark, const std::string& key,
                        const std::string& reason) {
  const int line = ctx.override_mode || mark.is_null() ? 1 : mark.line + 1;
  const std::string where = ctx.override_mode ? std::string("--set") : ctx.source;
  throw ScenarioError(OneLine(where + ":" + std::to_string(line) + ": " + key + ": " + reason));
}

// The mark of `dotted` (keys and list indices) below `node`: a map entry's key, a list element,
// or the deepest part that exists.
YAML::Mark MarkAt(const YAML::Node& node, const std::string& dotted) {
  YAML::Node cur = node;
  YAML::Mark mark = node.Mark();
  std::stringstream ss(dotted);
  std::string part;
  while (std::getline(ss, part, '.')) {
    if (cur.IsMap()) {
      bool found = false;
      for (auto it = cur.begin(); it != cur.end(); ++it) {
        if (it->first.IsScalar() && it->first.Scalar() == part) {
          mark = it->first.Mark();
          const YAML::Node next = it->second;
          cur.reset(next);
          found = true;
          break;
        }
      }
      if (!found) break;
    } else if (cur.IsSequence()) {
      std::size_t i = 0;
      const auto r = std::from_chars(part.data(), part.data() + part.size(), i);
      if (r.ec != std::errc() || i >= cur.size()) break;
      const YAML::Node next = cur[i];
      cur.reset(next);
      mark = cur.Mark();
    } else {
      break;
    }
  }
  return mark;
}

// ---- Reader ------------------------------------------------------------------------------------

class Reader {
 public:
  static constexpr bool kReading = true;

  Reader(const YAML::Node& node, std::string path, const Context* ctx)
      : node_(node), path_(std::move(path)), ctx_(ctx) {
    if (!node_.IsMap()) Throw(*ctx_, node_.Mark(), PathOr("(document)"), "must be a mapping");
    std::set<std::string> seen;
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const YAML::Node k = it->first;  // a copy: it-> is a temporary proxy
      if (!k.IsScalar()) Throw(*ctx_, k.Mark(), PathOr("(document)"), "keys must be scalars");
      if (!seen.insert(k.Scalar()).second) {
        Throw(*ctx_, k.Mark(), JoinKey(path_, k.Scalar()), "duplicate key");
      }
      keys_.push_back({k.Scalar(), k.Mark()});
    }
  }

  // Reports the first key that no visitor asked for.
  void Finish() const {
    for (const auto& [key, mark] : keys_) {
      if (!used_.count(key)) Throw(*ctx_, mark, JoinKey(path_, key), "unknown key");
    }
  }

  bool Has(const std::string& key) const { return static_cast<bool>(node_[key]); }
  std::string Key(const std::string& key) const { return JoinKey(path_, key); }
  YAML::Mark MarkOf(const std::string& key) const { return MarkAt(node_, key); }
  [[noreturn]] void Fail(const std::string& key, const std::string& reason) const {
    Throw(*ctx_, MarkOf(key), key.empty() ? path_ : JoinKey(path_, key), reason);
  }
  void Check(bool ok, const std::string& key, const std::string& reason) const {
    if (!ok) Fail(key, reason);
  }
  const Context& ctx() const { return *ctx_; }

  void Field(const std::string& key, double* v, bool required = false) {
    if (auto n = Get(key, required)) *v = ToDouble(n, key, false);
  }
  // A double that may be +-inf (never NaN).
  void FieldInf(const std::string& key, double* v) {
    if (auto n = Get(key, false)) *v = ToDouble(n, key, true);
  }
  void Field(const std::string& key, bool* v, bool required = false) {
    if (auto n = Get(key, required)) {
      const std::string s = Scalar(n, key);
      if (s == "true") {
        *v = true;
      } else if (s == "false") {
        *v = false;
      } else {
        Throw(*ctx_, n.Mark(), Key(key), "expected true or false, got '" + s + "'");
      }
    }
  }
  void Field(const std::string& key, int* v, bool required = false) {
    if (auto n = Get(key, required)) {
      *v = static_cast<int>(
          ToInteger(n, key, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
    }
  }
  void Field(const std::string& key, std::uint32_t* v, bool required = false) {
    if (auto n = Get(key, required)) {
      *v = static_cast<std::uint32_t>(
          ToInteger(n, key, 0, std::numeric_limits<std::uint32_t>::max()));
    }
  }
  void Field(const std::string& key, std::uint64_t* v, bool required = false) {
    if (auto n = Get(key, required)) {
      const std::string s = Scalar(n, key);
      std::uint64_t out = 0;
      const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
      if (r.ec != std::errc() || r.ptr != s.data() + s.size()) {
        Throw(*ctx_, n.Mark(), Key(key), "expected a non-negative integer, got '" + s + "'");
      }
      *v = out;
    }
  }
  void Field(const std::string& key, std::string* v, bool required = false) {
    if (auto n = Get(key, required)) {
      *v = Scalar(n, key);
      // Names become MJCF names and file names: no control characters (a NUL ends a C string).
      for (const char c : *v) {
        const bool text = key == "description" && (c == '\t' || c == '\n');
        if (static_cast<unsigned char>(c) < 0x20 && !text) {
          Throw(*ctx_, n.Mark(), Key(key), "must not contain control characters");
        }
      }
      if (!ValidUtf8(*v)) Throw(*ctx_, n.Mark(), Key(key), "must be valid UTF-8");
      if (v->size() > kMaxNameBytes && key != "description") {
        Throw(*ctx_, n.Mark(), Key(key), "longer than 256 bytes");
      }
    }
  }
  void Field(const std::string& key, Eigen::Vector3d* v, bool required = false) {
    if (auto n = Get(key, required)) *v = ToVector(n, key);
  }
  void Field(const std::string& key, std::vector<Eigen::Vector3d>* v, bool required = false) {
    if (auto n = Get(key, required)) {
      if (!n.IsSequence()) Throw(*ctx_, n.Mark(), Key(key), "expected a list of [x, y, z]");
      CheckLength(n, key);
      v->clear();
      for (std::size_t i = 0; i < n.size(); ++i) {
        v->push_back(ToVector(n[i], key + "." + std::to_string(i)));
      }
    }
  }
  void Field(const std::string& key, std::vector<double>* v, bool required = false) {
    if (auto n = Get(key, required)) {
      if (!n.IsSequence()) Throw(*ctx_, n.Mark(), Key(key), "expected a list of numbers");
      CheckLength(n, key);
      v->clear();
      for (std::size_t i = 0; i < n.size(); ++i) {
        v->push_back(ToDouble(n[i], key + "." + std::to_string(i), false));
      }
    }
  }
  void Field(const std::string& key, std::vector<std::string>* v, bool required = false) {
    if (auto n = Get(key, required)) {
      if (!n.IsSequence()) Throw(*ctx_, n.Mark(), Key(key), "expected a list of names");
      CheckLength(n, key);
      v->clear();
      for (std::size_t i = 0; i < n.size(); ++i) {
        v->push_back(Scalar(n[i], key + "." + std::to_string(i)));
      }
    }
  }
  // A file path, resolved against the scenario's folder; must exist. "" means none.
  void Path(const std::string& key, fs::path* v, bool required = false) {
    if (auto n = Get(key, required)) {
      const std::string s = Scalar(n, key);
      if (s.empty()) {
        if (required) Throw(*ctx_, n.Mark(), Key(key), "must not be empty");
        *v = fs::path();
        return;
      }
      fs::path p(s);
      if (p.is_relative()) p = ctx_->base_dir / p;
      p = p.lexically_normal();
      std::error_code ec;
      if (!fs::is_regular_file(p, ec)) {
        Throw(*ctx_, n.Mark(), Key(key), "file not found: " + p.string());
      }
      *v = p;
    }
  }
  template <class E, class Table>
  void Enum(const std::string& key, E* v, const Table& table, bool required = false) {
    if (auto n = Get(key, required)) {
      const std::string s = Scalar(n, key);
      for (const auto& e : table) {
        if (s == e.name) {
          *v = e.value;
          return;
        }
      }
      Throw(*ctx_, n.Mark(), Key(key),
            "unknown value '" + s + "' (expected " + EnumChoices(table) + ")");
    }
  }
  template <class F>
  void Section(const std::string& key, F&& fn, bool required = false) {
    if (auto n = Get(key, required)) {
      Reader child(n, Key(key), ctx_);
      fn(child);
      child.Finish();
    }
  }
  template <class T, class F>
  void List(const std::string& key, std::vector<T>* v, F&& fn) {
    if (auto n = Get(key, false)) {
      if (!n.IsSequence()) Throw(*ctx_, n.Mark(), Key(key), "expected a list");
      CheckLength(n, key);
      v->clear();
      for (std::size_t i = 0; i < n.size(); ++i) {
        Reader child(n[i], Key(key) + "." + std::to_string(i), ctx_);
        v->emplace_back();
        fn(child, v->back());
        child.Finish();
      }
    }
  }

 private:
  std::string PathOr(const std::string& fallback) const { return path_.empty() ? fallback : path_; }
  YAML::Node Get(const std::string& key, bool required) {
    used_.insert(key);
    YAML::Node n = node_[key];
    if (!n) {
      if (required) Throw(*ctx_, node_.Mark(), Key(key), "missing required key");
      return YAML::Node(YAML::NodeType::Undefined);
    }
    return n;
  }
  std::string Scalar(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) Throw(*ctx_, n.Mark(), Key(key), "expected a scalar");
    return n.Scalar();
  }
  // A list node of at most kMaxListLength elements.
  void CheckLength(const YAML::Node& n, const std::string& key) const {
    if (n.size() > kMaxListLength) {
      Throw(*ctx_, MarkOf(key), Key(key),
            std::to_string(n.size()) + " elements, more than the limit of " +
                std::to_string(kMaxListLength));
    }
  }
  double ToDouble(const YAML::Node& n, const std::string& key, bool allow_inf) const {
    const std::string s = Scalar(n, key);
    double out = 0.0;
    if (s == ".inf" || s == "+.inf" || s == ".Inf") {
      out = std::numeric_limits<double>::infinity();
    } else if (s == "-.inf" || s == "-.Inf") {
      out = -std::numeric_limits<double>::infinity();
    } else if (s == ".nan" || s == ".NaN") {
      out = std::numeric_limits<double>::quiet_NaN();
    } else {
      const char* b = s.data();
      if (!s.empty() && s[0] == '+') ++b;
      const auto r = std::from_chars(b, s.data() + s.size(), out);
      if (s.empty() || r.ec == std::errc::invalid_argument || r.ptr != s.data() + s.size()) {
        Throw(*ctx_, n.Mark(), Key(key), "expected a number, got '" + s + "'");
      }
      if (r.ec == std::errc::result_out_of_range) {
        Throw(*ctx_, n.Mark(), Key(key), "out of range: " + s);
      }
    }
    if (std::isnan(out) || (!allow_inf && !std::isfinite(out))) {
      Throw(*ctx_, n.Mark(), Key(key), allow_inf ? "must not be NaN" : "must be finite");
    }
    if (std::isfinite(out) && std::abs(out) > kMaxMagnitude) {
      Throw(*ctx_, n.Mark(), Key(key), "out of range: " + s + " (numbers are at most 1e6)");
    }
    return out;
  }
  long long ToInteger(const YAML::Node& n, const std::string& key, long long lo,
                      long long hi) const {
    const std::string s = Scalar(n, key);
    long long out = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size()) {
      Throw(*ctx_, n.Mark(), Key(key), "expected an integer, got '" + s + "'");
    }
    if (out < lo || out > hi) Throw(*ctx_, n.Mark(), Key(key), "out of range: " + s);
    return out;
  }
  Eigen::Vector3d ToVector(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 3) {
      Throw(*ctx_, n.Mark(), Key(key), "expected [x, y, z]");
    }
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = ToDouble(n[i], key + "." + std::to_string(i), false);
    return v;
  }

  YAML::Node node_;
  std::string path_;
  const Context* ctx_;
  std::vector<std::pair<std::string, YAML::Mark>> keys_;
  std::set<std::string> used_;
};

// ---- Writer ------------------------------------------------------------------------------------

class Writer {
 public:
  static constexpr bool kReading = false;
  explicit Writer(YAML::Emitter* out) : out_(out) {}

  void Check(bool, const std::string&, const std::string&) const {}
  bool Has(const std::string&) const { return true; }

  void Field(const std::string& key, const double* v, bool = false) {
    *out_ << YAML::Key << key << YAML::Value << FormatDouble(*v);
  }
  void FieldInf(const std::string& key, const double* v) { Field(key, v); }
  void Field(const std::string& key, const bool* v, bool = false) {
    *out_ << YAML::Key << key << YAML::Value << (*v ? "true" : "false");
  }
  template <class I>
  requires std::is_integral_v<I>
  void Field(const std::string& key, const I* v, bool = false) {
    *out_ << YAML::Key << key << YAML::Value << std::to_string(*v);
  }
  void Field(const std::string& key, const std::string* v, bool = false) {
    *out_ << YAML::Key << key << YAML::Value << YAML::DoubleQuoted << *v;
  }
  void Field(const std::string& key, const Eigen::Vector3d* v, bool = false) {
    *out_ << YAML::Key << key << YAML::Value;
    Vector(*v);
  }
  void Field(const std::string& key, const std::vector<Eigen::Vector3d>* v, bool = false) {
    *out_ << YAML::Key << key << YAML::Value;
    if (v->empty()) *out_ << YAML::Flow;
    *out_ << YAML::BeginSeq;
    for (const auto& p : *v) Vector(p);
    *out_ << YAML::EndSeq;
  }
  void Field(const std::string& key, const std::vector<double>* v, bool = false) {
    *out_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (double x : *v) *out_ << FormatDouble(x);
    *out_ << YAML::EndSeq;
  }
  void Field(const std::string& key, const std::vector<std::string>* v, bool = false) {
    *out_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& x : *v) *out_ << YAML::DoubleQuoted << x;
    *out_ << YAML::EndSeq;
  }
  void Path(const std::string& key, const fs::path* v, bool = false) {
    *out_ << YAML::Key << key << YAML::Value << YAML::DoubleQuoted << v->string();
  }
  template <class E, class Table>
  void Enum(const std::string& key, const E* v, const Table& table, bool = false) {
    for (const auto& e : table) {
      if (e.value == *v) *out_ << YAML::Key << key << YAML::Value << e.name;
    }
  }
  template <class F>
  void Section(const std::string& key, F&& fn, bool = false) {
    *out_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    fn(*this);
    *out_ << YAML::EndMap;
  }
  template <class T, class F>
  void List(const std::string& key, std::vector<T>* v, F&& fn) {
    *out_ << YAML::Key << key << YAML::Value;
    if (v->empty()) *out_ << YAML::Flow;
    *out_ << YAML::BeginSeq;
    for (auto& e : *v) {
      *out_ << YAML::BeginMap;
      fn(*this, e);
      *out_ << YAML::EndMap;
    }
    *out_ << YAML::EndSeq;
  }

 private:
  void Vector(const Eigen::Vector3d& v) {
    *out_ << YAML::Flow << YAML::BeginSeq << FormatDouble(v.x()) << FormatDouble(v.y())
          << FormatDouble(v.z()) << YAML::EndSeq;
  }
  YAML::Emitter* out_;
};

// ---- visitors (one list of keys per struct) ----------------------------------------------------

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
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    const std::string where = name + ":" + std::to_string(line_number) + ": ";
    for (const char c : line) {
      if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\r') {
        return where + "a control character";
      }
    }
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
  in.clear();
  in.seekg(0);
  long so_far[3] = {0, 0, 0};  // a negative index counts back from the last one so far
  bool bare_vertex = false;    // a face vertex without a normal
  bool face = false;
  line_number = 0;
  const auto where = [&] { return name + ":" + std::to_string(line_number) + ": "; };
  for (std::string line; std::getline(in, line);) {
    ++line_number;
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
  if (total[0] > 0 && !face) return name + ": an OBJ file with vertices needs faces (f)";
  if (total[2] > 0 && bare_vertex) {
    return name +
           ": an OBJ file with normals (vn) needs one on every face vertex (v//vn or v/vt/vn)";
  }
  return "";
}

template <class V>
void CheckPositive(V& v, const std::string& key, double x) {
  v.Check(x > 0.0, key, "must be > 0");
}
template <class V>
void CheckPositive(V& v, const std::string& key, const Eigen::Vector3d& x) {
  v.Check((x.array() > 0.0).all(), key, "every component must be > 0");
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

template <class V>
void VisitObstacle(V& v, Obstacle& o) {
  v.Field("name", &o.name, true);
  v.Check(!o.name.empty(), "name", "must not be empty");
  v.Enum("type", &o.type, kObstacleTypes, true);
  using T = ObstacleType;
  if (o.type == T::kPipe) {
    v.Field("from_W", &o.from_W, true);
    v.Field("to_W", &o.to_W, true);
    v.Check((o.to_W - o.from_W).norm() > 1e-6, "to_W", "must differ from from_W");
  } else {
    v.Field("pos_W", &o.pos_W, true);
  }
  if (o.type != T::kSphere && o.type != T::kRing && o.type != T::kPipe) {
    v.Field("yaw_rad", &o.yaw_rad);
  }
  switch (o.type) {
    case T::kBox:
      v.Field("size_m", &o.size_m, true);
      CheckPositive(v, "size_m", o.size_m);
      break;
    case T::kCylinder:
      v.Field("radius_m", &o.radius_m, true);
      v.Field("height_m", &o.height_m, true);
      CheckPositive(v, "radius_m", o.radius_m);
      CheckPositive(v, "height_m", o.height_m);
      break;
    case T::kSphere:
      v.Field("radius_m", &o.radius_m, true);
      CheckPositive(v, "radius_m", o.radius_m);
      break;
    case T::kPipe:
      v.Field("radius_m", &o.radius_m, true);
      CheckPositive(v, "radius_m", o.radius_m);
      break;
    case T::kWall:
      v.Field("length_m", &o.length_m, true);
      v.Field("thickness_m", &o.thickness_m, true);
      v.Field("height_m", &o.height_m, true);
      CheckPositive(v, "length_m", o.length_m);
      CheckPositive(v, "thickness_m", o.thickness_m);
      CheckPositive(v, "height_m", o.height_m);
      break;
    case T::kRing:
      v.Field("radius_m", &o.radius_m, true);
      v.Field("tube_radius_m", &o.tube_radius_m, true);
      v.Field("axis_W", &o.axis_W);
      v.Field("segments", &o.segments);
      CheckPositive(v, "tube_radius_m", o.tube_radius_m);
      v.Check(o.radius_m > o.tube_radius_m, "radius_m", "must be > tube_radius_m");
      v.Check(o.axis_W.norm() > 1e-6, "axis_W", "must not be zero");
      v.Check(o.segments >= 6 && o.segments <= 360, "segments", "must be in [6, 360]");
      break;
    case T::kSlope:
      v.Field("size_m", &o.size_m, true);
      v.Field("pitch_rad", &o.pitch_rad, true);
      CheckPositive(v, "size_m", o.size_m);
      v.Check(std::abs(o.pitch_rad) < M_PI / 2, "pitch_rad", "must be in (-pi/2, pi/2)");
      break;
    case T::kRoom:
      v.Field("size_m", &o.size_m, true);
      v.Field("thickness_m", &o.thickness_m);
      v.Field("ceiling", &o.ceiling);
      v.Field("door", &o.door);
      CheckPositive(v, "size_m", o.size_m);
      CheckPositive(v, "thickness_m", o.thickness_m);
      if (o.door) {
        v.Enum("door_side", &o.door_side, kDoorSides);
        v.Field("door_width_m", &o.door_width_m);
        v.Field("door_height_m", &o.door_height_m);
        v.Field("door_offset_m", &o.door_offset_m);
        CheckPositive(v, "door_width_m", o.door_width_m);
        CheckPositive(v, "door_height_m", o.door_height_m);
        const bool along_y = o.door_side == DoorSide::kPlusX || o.door_side == DoorSide::kMinusX;
        const double wall_len = along_y ? o.size_m.y() : o.size_m.x();
        v.Check(std::abs(o.door_offset_m) + o.door_width_m / 2 <= wall_len / 2, "door_width_m",
                "the door does not fit in its wall");
        v.Check(o.door_height_m <= o.size_m.z(), "door_height_m", "must be <= the room height");
      }
      break;
    case T::kMesh:
      v.Path("file", &o.file, true);
      if constexpr (V::kReading) {
        const std::string problem = MeshProblem(o.file);
        v.Check(problem.empty(), "file", problem);
      }
      v.Field("scale", &o.scale);
      CheckPositive(v, "scale", o.scale);
      break;
  }
}

template <class V>
void VisitMover(V& v, MovingObstacle& m) {
  v.Field("name", &m.name, true);
  v.Check(!m.name.empty(), "name", "must not be empty");
  v.Enum("shape", &m.shape, kObstacleTypes, true);
  v.Check(m.shape == ObstacleType::kBox || m.shape == ObstacleType::kCylinder ||
              m.shape == ObstacleType::kSphere,
          "shape", "must be box, cylinder or sphere");
  if (m.shape == ObstacleType::kBox) {
    v.Field("size_m", &m.size_m, true);
    CheckPositive(v, "size_m", m.size_m);
  } else {
    v.Field("radius_m", &m.radius_m, true);
    CheckPositive(v, "radius_m", m.radius_m);
  }
  if (m.shape == ObstacleType::kCylinder) {
    v.Field("height_m", &m.height_m, true);
    CheckPositive(v, "height_m", m.height_m);
  }
  v.Field("waypoints_W", &m.script.waypoints_W, true);
  v.Check(m.script.waypoints_W.size() >= 2, "waypoints_W", "needs at least 2 waypoints");
  v.Field("speed_mps", &m.script.speed_mps);
  CheckPositive(v, "speed_mps", m.script.speed_mps);
  v.Enum("start", &m.script.start, kMoverStarts);
  v.Field("start_time_s", &m.script.start_time_s);
  v.Check(m.script.start_time_s >= 0.0, "start_time_s", "must be >= 0");
  v.Field("drone_moving_speed_mps", &m.script.drone_moving_speed_mps);
  CheckPositive(v, "drone_moving_speed_mps", m.script.drone_moving_speed_mps);
  v.Enum("stop", &m.script.stop, kMoverStops);
  v.Field("blocking_distance_m", &m.script.blocking_distance_m);
  CheckPositive(v, "blocking_distance_m", m.script.blocking_distance_m);
}

template <class V>
void VisitArena(V& v, Arena& a) {
  v.Enum("type", &a.type, kArenaTypes);
  v.Field("min_W", &a.min_W);
  v.Field("max_W", &a.max_W);
  v.Field("wall_thickness_m", &a.wall_thickness_m);
  v.Field("ceiling", &a.ceiling);
  v.Check((a.max_W.array() > a.min_W.array()).all(), "max_W", "must exceed min_W in x, y and z");
  CheckPositive(v, "wall_thickness_m", a.wall_thickness_m);
}

// A planner struct's Serialize (param_info.h) through a Reader or Writer: each ParamInfo's key,
// its enum names from EnumValues, and a key renamed for its unit refused with the new name.
template <class V>
class ParamArchive {
 public:
  explicit ParamArchive(V& v) : v_(v) {}
  template <class T>
  void Visit(const ParamInfo& info, T* value) {
    if constexpr (V::kReading) {
      if (info.old_name && v_.Has(info.old_name)) {
        v_.Fail(info.old_name, std::string("renamed to ") + info.name + " (names carry units)");
      }
    }
    if constexpr (std::is_enum_v<T>) {
      v_.Enum(info.name, value, PlannerEnumTable<T>());
    } else {
      v_.Field(info.name, value);
    }
  }

 private:
  V& v_;
};

template <class V>
void VisitDwa(V& v, Dwa3dParams& p) {
  ParamArchive<V> archive(v);
  p.Serialize(&archive);
}

template <class V>
void VisitPlanner(V& v, NavigatorParams& n) {
  v.Section("global", [&](V& g) {
    ParamArchive<V> global(g);
    n.global.Serialize(&global);
  });
  ParamArchive<V> own(v);
  n.Serialize(&own);
  v.Section("map", [&](V& m) {
    ParamArchive<V> map(m);
    n.map.Serialize(&map);
  });
}

template <class V>
void VisitLidar(V& v, SensorConfig& s) {
  sensors::Os0Config& c = s.lidar;
  v.Field("columns", &c.columns);
  v.Field("rate_hz", &c.rate_hz);
  v.Field("min_range_m", &c.min_range_m);
  v.Field("max_range_m", &c.max_range_m);
  v.Field("motion_distortion", &c.motion_distortion);
  v.Path("beam_metadata", &s.beam_metadata);
  v.Section("faults", [&](V& f) {
    sensors::LidarFaults& p = c.faults;
    f.Field("range_noise", &p.range_noise);
    f.Field("range_sigma_m", &p.range_sigma_m);
    f.Field("dropout_probability", &p.dropout_probability);
    f.Field("grazing_angle_rad", &p.grazing_angle_rad);
    f.Field("grazing_dropout_probability", &p.grazing_dropout_probability);
    f.List("dust", &p.dust, [](V& d, sensors::DustVolume& e) {
      d.Field("min_W", &e.min_W, true);
      d.Field("max_W", &e.max_W, true);
      d.Field("extinction_per_m", &e.extinction_per_m, true);
      d.Check((e.max_W.array() > e.min_W.array()).all(), "max_W", "must exceed min_W");
    });
    f.List("outages", &p.outages, [](V& d, sensors::TimeInterval& e) {
      d.Field("start_s", &e.start_s, true);
      d.Field("end_s", &e.end_s, true);
    });
    f.List("reduced_rates", &p.reduced_rates, [](V& d, sensors::ReducedRate& e) {
      d.Field("start_s", &e.start_s, true);
      d.Field("end_s", &e.end_s, true);
      d.Field("keep_every_n", &e.keep_every_n, true);
    });
  });
}

template <class V>
void VisitRangefinder(V& v, sensors::RangefinderConfig& r) {
  v.Field("min_range_m", &r.min_range_m);
  v.Field("max_range_m", &r.max_range_m);
  v.Field("direction_R", &r.direction_R);
  v.Field("range_noise", &r.range_noise);
  v.Field("range_sigma_m", &r.range_sigma_m);
  v.Field("dropout_probability", &r.dropout_probability);
}

template <class V>
void VisitWind(V& v, vehicle::WindConfig& w) {
  v.Field("constant_W_mps", &w.constant_W_mps);
  v.List("gusts", &w.gusts, [](V& g, vehicle::DiscreteGust& e) {
    g.Field("start_s", &e.start_s, true);
    g.Field("rise_s", &e.rise_s);
    g.FieldInf("hold_s", &e.hold_s);
    g.Field("amplitude_W_mps", &e.amplitude_W_mps, true);
    if constexpr (V::kReading) {
      try {
        e.Validate();
      } catch (const std::invalid_argument& ex) {
        g.Fail("", ex.what());
      }
    }
  });
  v.Section("random", [&](V& r) {
    vehicle::RandomGustConfig& p = w.random;
    r.Field("enabled", &p.enabled);
    r.Field("speed_min_mps", &p.speed_min_mps);
    r.Field("speed_max_mps", &p.speed_max_mps);
    r.Field("rise_min_s", &p.rise_min_s);
    r.Field("rise_max_s", &p.rise_max_s);
    r.Field("hold_min_s", &p.hold_min_s);
    r.Field("hold_max_s", &p.hold_max_s);
    r.Field("gap_mean_s", &p.gap_mean_s);
    if constexpr (V::kReading) {
      try {
        p.Validate();
      } catch (const std::invalid_argument& ex) {
        r.Fail("", ex.what());
      }
    }
  });
  v.Section("region", [&](V& r) {
    r.Field("enabled", &w.region.enabled);
    r.Field("min_W", &w.region.min_W);
    r.Field("max_W", &w.region.max_W);
    r.Check(!w.region.enabled || (w.region.min_W.array() < w.region.max_W.array()).all(), "max_W",
            "must be above min_W in every component");
  });
}

template <class V>
void VisitLocalization(V& v, LocalizationConfig& l) {
  v.Enum("mode", &l.mode, kLocModes);
  v.Field("drift_xy_m_per_sqrt_s", &l.drift_xy_m_per_sqrt_s);
  v.Field("drift_z_m_per_sqrt_s", &l.drift_z_m_per_sqrt_s);
  v.Field("drift_yaw_rad_per_sqrt_s", &l.drift_yaw_rad_per_sqrt_s);
  v.Field("height_fusion", &l.height_fusion);
  v.Field("fusion_weight", &l.fusion_weight);
  v.Check(l.drift_xy_m_per_sqrt_s >= 0.0, "drift_xy_m_per_sqrt_s", "must be >= 0");
  v.Check(l.drift_z_m_per_sqrt_s >= 0.0, "drift_z_m_per_sqrt_s", "must be >= 0");
  v.Check(l.drift_yaw_rad_per_sqrt_s >= 0.0, "drift_yaw_rad_per_sqrt_s", "must be >= 0");
  v.Check(l.fusion_weight >= 0.0 && l.fusion_weight <= 1.0, "fusion_weight", "must be in [0, 1]");
}

// The closed loop's faults (sensors::LoopFaults; the LiDAR's own are sensors.lidar.faults).
template <class V>
void VisitLoopFaults(V& v, sensors::LoopFaults& f) {
  v.List("lidar_frozen", &f.lidar_frozen, [](V& d, sensors::LidarFrozen& e) {
    d.Field("start_s", &e.start_s, true);
    d.Field("end_s", &e.end_s, true);
    d.Field("restamp", &e.restamp);
  });
  v.List("pose", &f.pose, [](V& d, sensors::PoseFault& e) {
    d.Field("start_s", &e.start_s, true);
    d.Field("end_s", &e.end_s, true);
    d.Field("nan", &e.nan);
    d.Field("offset_W", &e.offset_W);
  });
  v.List("rangefinder_stuck", &f.rangefinder_stuck, [](V& d, sensors::TimeInterval& e) {
    d.Field("start_s", &e.start_s, true);
    d.Field("end_s", &e.end_s, true);
  });
  v.List("planner_overruns", &f.planner_overruns, [](V& d, sensors::PlannerOverrun& e) {
    d.Field("start_s", &e.start_s, true);
    d.Field("end_s", &e.end_s, true);
    d.Field("late_cycles", &e.late_cycles);
  });
}

template <class V>
void VisitCriteria(V& v, Criteria& c) {
  v.Field("goal_radius_m", &c.goal_radius_m);
  v.Field("no_collision", &c.no_collision);
  v.Field("min_clearance_m", &c.min_clearance_m);
  v.Field("time_limit_s", &c.time_limit_s);
  v.List("avoidance", &c.avoidance, [](V& a, ExpectedAvoidance& e) {
    a.Field("obstacle", &e.obstacle, true);
    a.Enum("side", &e.side, kSides, true);
    a.Check(e.side != AvoidanceSide::kNone, "side", "must be over, under, beside or through");
  });
  CheckPositive(v, "goal_radius_m", c.goal_radius_m);
  v.Check(c.min_clearance_m >= 0.0, "min_clearance_m", "must be >= 0");
  CheckPositive(v, "time_limit_s", c.time_limit_s);
}

template <class V>
void VisitOverlays(V& v, render::OverlayToggles& o) {
  v.Field("trajectory", &o.trajectory);
  v.Field("global_path", &o.global_path);
  v.Field("subgoal", &o.subgoal);
  v.Field("goals", &o.goals);
  v.Field("voxels", &o.voxels);
  v.Field("lidar", &o.lidar);
  v.Field("beam", &o.beam);
}

template <class V>
void CheckImageSize(V& v, int width, int height, bool even) {
  v.Check(width >= 16 && width <= 8192, "width", "must be in [16, 8192] pixels");
  v.Check(height >= 16 && height <= 8192, "height", "must be in [16, 8192] pixels");
  v.Check(!even || width % 2 == 0, "width", "must be even (H.264, 4:2:0)");
  v.Check(!even || height % 2 == 0, "height", "must be even (H.264, 4:2:0)");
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
  v.Field("enabled", &c.enabled);
  v.Field("cameras", &c.cameras);
  v.Field("times_s", &c.times_s);
  v.Field("every_s", &c.every_s);
  v.Field("events", &c.events);
  v.Field("width", &c.width);
  v.Field("height", &c.height);
  v.Field("max_images", &c.max_images);
  v.Field("contact_sheet_columns", &c.contact_sheet_columns);
  v.Field("contact_sheet_thumb_width", &c.contact_sheet_thumb_width);
  v.Section("overlays", [&](V& o) { VisitOverlays(o, c.overlays); });
  v.Check(!c.cameras.empty(), "cameras", "needs at least one camera");
  for (std::size_t i = 0; i < c.cameras.size(); ++i) {
    CheckCamera(v, "cameras." + std::to_string(i), c.cameras[i], world);
  }
  for (std::size_t i = 0; i < c.times_s.size(); ++i) {
    v.Check(c.times_s[i] >= 0.0, "times_s." + std::to_string(i), "must be >= 0");
  }
  v.Check(c.every_s >= 0.0, "every_s", "must be >= 0 (0: never)");
  for (std::size_t i = 0; i < c.events.size(); ++i) {
    v.Check(run::EventFromName(c.events[i]) != 0, "events." + std::to_string(i),
            "unknown event '" + c.events[i] +
                "' (expected start, first_obstacle, emergency_brake, collision, goal_reached or "
                "end)");
  }
  CheckImageSize(v, c.width, c.height, false);
  v.Check(c.max_images >= 1, "max_images", "must be >= 1");
  v.Check(c.contact_sheet_columns >= 1, "contact_sheet_columns", "must be >= 1");
  v.Check(c.contact_sheet_thumb_width >= 16 && c.contact_sheet_thumb_width <= 4096,
          "contact_sheet_thumb_width", "must be in [16, 4096] pixels");
}

template <class V>
void VisitVideo(V& v, render::VideoConfig& c, const World& world) {
  v.Field("enabled", &c.enabled);
  v.Field("camera", &c.camera);
  v.Field("fps", &c.fps);
  v.Field("width", &c.width);
  v.Field("height", &c.height);
  v.Section("overlays", [&](V& o) { VisitOverlays(o, c.overlays); });
  CheckCamera(v, "camera", c.camera, world);
  v.Check(c.fps > 0.0 && c.fps <= 240.0, "fps", "must be in (0, 240]");
  CheckImageSize(v, c.width, c.height, true);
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
  v.Field("time_limit_s", &s.time_limit_s);
  CheckPositive(v, "time_limit_s", s.time_limit_s);
  v.Field("initial_hover_s", &s.initial_hover_s);
  v.Check(s.initial_hover_s >= 0.0, "initial_hover_s", "must be >= 0");
  v.Field("stuck_after_s", &s.stuck_after_s);
  CheckPositive(v, "stuck_after_s", s.stuck_after_s);
  v.Field("clearance_tolerance_m", &s.clearance_tolerance_m);
  v.Check(s.clearance_tolerance_m >= 0.0 && s.clearance_tolerance_m <= 0.05,
          "clearance_tolerance_m", "must be in [0, 0.05] m");

  v.Section("world", [&](V& w) {
    w.Section("arena", [&](V& a) { VisitArena(a, s.world.arena); });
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
      c.Field("name", &e.name, true);
      c.Field("pos_W", &e.pos_W, true);
      c.Field("lookat_W", &e.lookat_W, true);
      c.Field("fovy_deg", &e.fovy_deg);
      c.Check(!e.name.empty() && !render::IsBuiltInCamera(e.name) && e.name != "fpv", "name",
              "must be a new name (chase, top, side, forward and fpv are taken)");
      c.Check((e.lookat_W - e.pos_W).norm() > 1e-6, "lookat_W", "must differ from pos_W");
      c.Check(e.fovy_deg > 0.0 && e.fovy_deg < 180.0, "fovy_deg", "must be in (0, 180)");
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
    st.Field("pos_W", &s.start.pos_W);
    st.Field("yaw_rad", &s.start.yaw_rad);
    st.Field("ground_z_m", &s.start.ground_z_m);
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
    if constexpr (V::kReading) {
      // The preset first, then the listed overrides.
      if (d.Has("preset") || before != s.planner.preset) {
        nav.dwa = s.planner.preset == DwaPreset::kVertical ? Dwa3dParams::Vertical()
                                                           : Dwa3dParams::Lateral();
      }
    }
    VisitDwa(d, nav.dwa);
  });

  v.Section("sensors", [&](V& se) {
    se.Section("lidar", [&](V& l) { VisitLidar(l, s.sensors); });
    se.Section("rangefinder", [&](V& r) { VisitRangefinder(r, s.sensors.rangefinder); });
  });
  v.Section("vehicle", [&](V& ve) { ve.Field("controller_rate_hz", &s.controller_rate_hz); });
  v.Section("wind", [&](V& w) { VisitWind(w, s.wind); });
  v.Section("localization", [&](V& l) { VisitLocalization(l, s.localization); });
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

// Fails at the line of the deepest key of `dotted` that the document has (the existing
// validators' messages name fields, not lines).
class RootReader {
 public:
  RootReader(const YAML::Node& doc, const Context* ctx) : doc_(doc), ctx_(ctx) {}
  [[noreturn]] void Fail(const std::string& dotted, const std::string& reason) const {
    Throw(*ctx_, MarkAt(doc_, dotted), dotted, reason);
  }

 private:
  YAML::Node doc_;
  const Context* ctx_;
};

// ---- limits and cross-checks on the parsed scenario ---------------------------------------------

std::string Dotted(const std::string& a, std::size_t i, const std::string& b) {
  return a + "." + std::to_string(i) + "." + b;
}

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
void CheckPlace(const R& at, const std::string& key, const Eigen::Vector3d& p) {
  if ((p.array().abs() > kMaxCoordinate_m).any()) {
    at.Fail(key, "must lie within +-10000 m of the origin (the coordinate limit)");
  }
}

template <class R>
void CheckLimits(const Scenario& s, const R& at) {
  if (s.time_limit_s > kMaxTimeLimit_s) {
    at.Fail("time_limit_s", "must be at most 3600 s of simulated time (one run's limit)");
  }
  if (s.criteria.time_limit_s > kMaxTimeLimit_s) {
    at.Fail("criteria.time_limit_s", "must be at most 3600 s");
  }
  const Arena& a = s.world.arena;
  CheckPlace(at, "world.arena.min_W", a.min_W);
  CheckPlace(at, "world.arena.max_W", a.max_W);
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
  if (std::abs(s.start.yaw_rad) > kMaxAngle_rad) at.Fail("start.yaw_rad", "must be in [-100, 100]");
  for (std::size_t i = 0; i < s.world.obstacles.size(); ++i) {
    const Obstacle& o = s.world.obstacles[i];
    const std::string key = "world.obstacles." + std::to_string(i);
    if (o.type == ObstacleType::kPipe) {
      CheckPlace(at, key + ".from_W", o.from_W);
      CheckPlace(at, key + ".to_W", o.to_W);
    } else {
      CheckPlace(at, key + ".pos_W", o.pos_W);
    }
    if (std::abs(o.yaw_rad) > kMaxAngle_rad) at.Fail(key + ".yaw_rad", "must be in [-100, 100]");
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
  for (std::size_t i = 0; i < s.world.moving_obstacles.size(); ++i) {
    const auto& w = s.world.moving_obstacles[i].script.waypoints_W;
    for (std::size_t k = 0; k < w.size(); ++k) {
      CheckPlace(at, Dotted("world.moving_obstacles", i, "waypoints_W." + std::to_string(k)), w[k]);
    }
  }
  for (std::size_t i = 0; i < s.world.cameras.size(); ++i) {
    CheckPlace(at, Dotted("world.cameras", i, "pos_W"), s.world.cameras[i].pos_W);
    CheckPlace(at, Dotted("world.cameras", i, "lookat_W"), s.world.cameras[i].lookat_W);
  }
  const vehicle::WindConfig& w = s.wind;
  if (w.constant_W_mps.norm() > kMaxWind_mps) {
    at.Fail("wind.constant_W_mps", "must be at most 50 m/s (the wind limit)");
  }
  for (std::size_t i = 0; i < w.gusts.size(); ++i) {
    if (w.gusts[i].amplitude_W_mps.norm() > kMaxWind_mps) {
      at.Fail(Dotted("wind.gusts", i, "amplitude_W_mps"), "must be at most 50 m/s");
    }
  }
  if (w.random.enabled && w.random.speed_max_mps > kMaxWind_mps) {
    at.Fail("wind.random.speed_max_mps", "must be at most 50 m/s");
  }
  const LocalizationConfig& l = s.localization;
  for (const auto& [key, v] : {std::pair{"drift_xy_m_per_sqrt_s", l.drift_xy_m_per_sqrt_s},
                               std::pair{"drift_z_m_per_sqrt_s", l.drift_z_m_per_sqrt_s},
                               std::pair{"drift_yaw_rad_per_sqrt_s", l.drift_yaw_rad_per_sqrt_s}}) {
    if (v > kMaxDrift) at.Fail(std::string("localization.") + key, "must be at most 1 per sqrt(s)");
  }
}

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
  for (const std::string& e : nav.Validate()) {
    const auto colon = e.find(": ");
    const std::string field = colon == std::string::npos ? std::string() : e.substr(0, colon);
    const std::string reason = colon == std::string::npos ? e : e.substr(colon + 2);
    std::string key;
    if (field.rfind("dwa.", 0) == 0) {
      key = field;
    } else if (!field.empty()) {
      key = "planner." + field;
    } else {
      key = "planner";
    }
    located.Fail(key, reason);
  }
  if (!s.sensors.beam_metadata.empty()) {
    try {
      s.sensors.lidar.beams = sensors::LoadOusterBeamIntrinsics(s.sensors.beam_metadata);
    } catch (const sensors::SensorConfigError& e) {
      located.Fail("sensors.lidar.beam_metadata", e.what());
    }
  }
  try {
    s.sensors.lidar.Validate();
  } catch (const sensors::SensorConfigError& e) {
    located.Fail("sensors.lidar", e.what());
  }
  try {
    s.sensors.rangefinder.Validate();
  } catch (const sensors::SensorConfigError& e) {
    located.Fail("sensors.rangefinder", e.what());
  }
  try {
    s.localization.Validate();  // the run module's own check (e.g. infinite intensities)
  } catch (const sensors::SensorConfigError& e) {
    located.Fail("localization", e.what());
  }
  try {
    s.faults.Validate();
  } catch (const sensors::SensorConfigError& e) {
    located.Fail("faults", e.what());
  }
  vehicle::VehicleSimConfig vc;
  vc.controller.rate_hz = s.controller_rate_hz;
  vc.wind = s.wind;
  try {
    vc.controller.Validate();
  } catch (const std::invalid_argument& e) {
    located.Fail("vehicle.controller_rate_hz", e.what());
  }
  try {
    vc.Validate();
  } catch (const std::invalid_argument& e) {
    located.Fail("wind", e.what());
  }
  return s;
}

YAML::Node LoadYaml(const std::string& text, const Context& ctx) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    Throw(ctx, e.mark, "(yaml)", e.msg);
  }
}

}  // namespace

const char* ToString(ObstacleType t) {
  for (const auto& e : kObstacleTypes) {
    if (e.value == t) return e.name;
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
  Context ctx{source_name, base_dir, false};
  const YAML::Node doc = LoadYaml(yaml_text, ctx);
  Scenario s = ParseDocument(doc, ctx);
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

namespace {

// Applies one "key.path=value" to the effective scenario document `doc` (the walk and the two
// whole-section rules of ApplyOverride).
void EditDocument(YAML::Node& doc, const Context& ctx, const std::string& key_eq_value) {
  const auto eq = key_eq_value.find('=');
  if (eq == std::string::npos || eq == 0) {
    Throw(ctx, YAML::Mark::null_mark(), key_eq_value, "expected key.path=value");
  }
  const std::string key = key_eq_value.substr(0, eq);
  const std::string value = key_eq_value.substr(eq + 1);
  // The edited document is written out and read back: text it cannot carry is refused here (a
  // NUL would end the written document early; found by fuzz_scenario_yaml).
  for (const std::string* text : {&key, &value}) {
    if (!ValidUtf8(*text) || text->find('\0') != std::string::npos) {
      Throw(ctx, YAML::Mark::null_mark(), key, "must be UTF-8 text without NUL bytes");
    }
  }
  YAML::Node value_node;
  try {
    value_node = YAML::Load(value);
  } catch (const YAML::ParserException& e) {
    Throw(ctx, e.mark, key, "bad value: " + e.msg);
  }
  std::size_t budget = 10000;  // an alias bomb would expand when the document is written
  if (!WithinNodes(value_node, &budget)) {
    Throw(ctx, YAML::Mark::null_mark(), key, "too large a value (more than 10000 YAML nodes)");
  }
  // Walk to the parent; sequence elements by index or by their `name`.
  std::vector<std::string> parts;
  {
    std::stringstream ss(key);
    std::string part;
    while (std::getline(ss, part, '.')) {
      if (part.empty()) Throw(ctx, YAML::Mark::null_mark(), key, "empty key component");
      parts.push_back(part);
    }
  }
  YAML::Node cur = doc;
  std::string walked;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    walked = JoinKey(walked, part);
    const bool last = i + 1 == parts.size();
    if (cur.IsSequence()) {
      std::size_t index = cur.size();
      const auto r = std::from_chars(part.data(), part.data() + part.size(), index);
      if (r.ec != std::errc() || r.ptr != part.data() + part.size()) {
        index = cur.size();
        for (std::size_t k = 0; k < cur.size(); ++k) {
          if (cur[k].IsMap() && cur[k]["name"] && cur[k]["name"].Scalar() == part) index = k;
        }
      }
      if (index >= cur.size()) Throw(ctx, YAML::Mark::null_mark(), walked, "no such element");
      if (last) {
        cur[index] = value_node;
      } else {
        YAML::Node next = cur[index];
        cur.reset(next);
      }
    } else if (cur.IsMap()) {
      if (last) {
        cur[part] = value_node;  // a new key is reported as unknown by the parser
      } else {
        if (!cur[part]) Throw(ctx, YAML::Mark::null_mark(), walked, "unknown key");
        YAML::Node next = cur[part];
        cur.reset(next);
      }
    } else {
      Throw(ctx, YAML::Mark::null_mark(), walked, "not a mapping or list");
    }
  }
  // A new preset replaces every DWA-3D value; a single goal replaces the list.
  if (key == "dwa.preset") {
    YAML::Node dwa(YAML::NodeType::Map);
    dwa["preset"] = value_node;
    doc["dwa"] = dwa;
  } else if (key == "mission.goal_W") {
    doc["mission"].remove("goals_W");
  }
}

}  // namespace

void ApplyOverrides(Scenario* scenario, const std::vector<std::string>& key_eq_values) {
  Context ctx{"--set",
              scenario->source_file.empty() ? fs::current_path()
                                            : fs::absolute(scenario->source_file).parent_path(),
              true};
  YAML::Node doc = YAML::Load(EffectiveScenarioYaml(*scenario));
  for (const std::string& kv : key_eq_values) EditDocument(doc, ctx, kv);
  YAML::Emitter out;
  out << doc;
  YAML::Node reparsed;
  try {
    reparsed = YAML::Load(std::string(out.c_str(), out.size()));
  } catch (const YAML::Exception& e) {
    Throw(ctx, YAML::Mark::null_mark(), "(document)",
          "the overrides give a document that YAML cannot read back: " + e.msg);
  }
  Scenario s = ParseDocument(reparsed, ctx);
  s.source_file = scenario->source_file;
  *scenario = std::move(s);
}

void ApplyOverride(Scenario* scenario, const std::string& key_eq_value) {
  ApplyOverrides(scenario, {key_eq_value});
}

}  // namespace dwa3d::sim::world
