// The YAML archive of the simulator's files. One visitor per struct lists its keys once; the
// Reader (from a YAML::Node, with line marks and unknown-key, duplicate-key, type and limit
// checks) and the Writer (the effective file) both walk it, so reading, writing and the round
// trip cannot drift apart. ParamArchive runs a planner struct's Serialize (param_info.h) through
// either. Used by the scenario schema (scenario_schema.cc) and the sweep file (batch). Errors:
// "file:line: key.path: reason", thrown through Context::raise. Not thread-safe per instance.
#pragma once

#include <Eigen/Core>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "../one_line.h"
#include "../yaml_cpp.h"
#include "dwa3d/param_info.h"

namespace dwa3d::sim::archive {

namespace fs = std::filesystem;

// Limits of any file the archive reads (docs/hardening.md, "Limits").
constexpr std::size_t kMaxListLength = 10000;  // any list: obstacles, waypoints, gusts, times...
constexpr double kMaxMagnitude = 1e6;          // any number
constexpr std::size_t kMaxNameBytes = 256;

// ---- enums -------------------------------------------------------------------------------------

template <class E>
struct EnumName {
  const char* name;
  E value;
};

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

// A double as the Writer writes it: shortest round trip, always with a '.' or exponent.
std::string FormatDouble(double v);

// ---- errors ------------------------------------------------------------------------------------

struct Context {
  std::string source;          // file name in messages
  fs::path base_dir;           // relative paths in the file are relative to it
  bool override_mode = false;  // every message located at "--set:1"
  // Throws the reader's error type (ScenarioError, SweepError) with the message.
  void (*raise)(const std::string& message) = nullptr;
};

// Throws "source:line: key: reason" (one line) through ctx.raise.
[[noreturn]] void Throw(const Context& ctx, const YAML::Mark& mark, const std::string& key,
                        const std::string& reason);

// The mark of `dotted` (keys and list indices) below `node`: a map entry's key, a list element,
// or the deepest part that exists.
YAML::Mark MarkAt(const YAML::Node& node, const std::string& dotted);

// The document of `text`; a YAML syntax error is thrown at its line, key "(yaml)".
YAML::Node LoadYaml(const std::string& text, const Context& ctx);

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
  void FieldInf(const std::string& key, double* v, bool required = false) {
    if (auto n = Get(key, required)) *v = ToDouble(n, key, true);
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
    if (auto n = Get(key, required)) *v = Uint64(n, key);
  }
  void Field(const std::string& key, std::string* v, bool required = false) {
    if (auto n = Get(key, required)) {
      *v = Text(n, key);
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
  // For files whose keys are data (a sweep's key paths): this mapping's keys in file order with
  // their marks, and the value of one (marked as read; undefined when absent).
  const std::vector<std::pair<std::string, YAML::Mark>>& Keys() const { return keys_; }
  YAML::Node Node(const std::string& key) { return Get(key, false); }
  // A scalar `n` (at `key` below this mapping) as text: no control characters but in a
  // description's tabs and newlines (names become MJCF names and file names, and a NUL ends a C
  // string), valid UTF-8 (it reaches JSON).
  std::string Text(const YAML::Node& n, const std::string& key) const {
    const std::string s = Scalar(n, key);
    for (const char c : s) {
      const bool text = key == "description" && (c == '\t' || c == '\n');
      if (static_cast<unsigned char>(c) < 0x20 && !text) {
        Throw(*ctx_, n.Mark(), Key(key), "must not contain control characters");
      }
    }
    if (!ValidUtf8(s)) Throw(*ctx_, n.Mark(), Key(key), "must be valid UTF-8");
    return s;
  }
  std::uint64_t Uint64(const YAML::Node& n, const std::string& key) const {
    const std::string s = Scalar(n, key);
    std::uint64_t out = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size()) {
      Throw(*ctx_, n.Mark(), Key(key), "expected a non-negative integer, got '" + s + "'");
    }
    return out;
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
  void FieldInf(const std::string& key, const double* v, bool = false) { Field(key, v); }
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
      v_.Enum(info.name, value, PlannerEnumTable<T>(), info.required);
    } else if constexpr (std::is_same_v<T, double>) {
      if (info.infinity_ok) {
        v_.FieldInf(info.name, value, info.required);
      } else {
        v_.Field(info.name, value, info.required);
      }
    } else if constexpr (std::is_same_v<T, fs::path>) {
      v_.Path(info.name, value, info.required);
    } else {
      v_.Field(info.name, value, info.required);
    }
  }

 private:
  V& v_;
};

}  // namespace dwa3d::sim::archive
