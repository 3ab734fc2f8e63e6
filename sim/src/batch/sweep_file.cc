// Sweep files (yaml-cpp, with line marks).

#include "dwa3d/sim/batch/sweep_file.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>

#include "../one_line.h"
#include "../yaml_cpp.h"
#include "dwa3d/sim/input_file.h"

namespace dwa3d::sim::batch {
namespace {

namespace fs = std::filesystem;

// Limits (docs/hardening.md, "Limits"): a sweep is expanded and validated whole before it runs.
constexpr std::size_t kMaxRuns = 10000;       // scenarios x grid points x seeds
constexpr std::size_t kMaxValueNodes = 1000;  // YAML nodes of one value (a list, a map)

struct Context {
  std::string source;
  fs::path base_dir;
};

int LineOf(const YAML::Node& n) { return n.Mark().is_null() ? 1 : n.Mark().line + 1; }

[[noreturn]] void Fail(const Context& ctx, int line, const std::string& key,
                       const std::string& reason) {
  throw SweepError(OneLine(ctx.source + ":" + std::to_string(line) + ": " + key + ": " + reason));
}

// The entries of a mapping, in file order, rejecting non-scalar and duplicate keys.
std::vector<std::pair<YAML::Node, YAML::Node>> Entries(const Context& ctx, const YAML::Node& map,
                                                       const std::string& path) {
  if (!map.IsMap()) Fail(ctx, LineOf(map), path.empty() ? "(document)" : path, "must be a mapping");
  std::vector<std::pair<YAML::Node, YAML::Node>> out;
  std::set<std::string> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar()) Fail(ctx, LineOf(it->first), path, "keys must be scalars");
    if (!seen.insert(it->first.Scalar()).second) {
      Fail(ctx, LineOf(it->first), JoinKey(path, it->first.Scalar()), "duplicate key");
    }
    out.emplace_back(it->first, it->second);
  }
  return out;
}

std::string Scalar(const Context& ctx, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) Fail(ctx, LineOf(n), key, "expected a scalar");
  // Names and paths reach results.csv, JSON and the scenarios' own checks (one_line.h).
  if (!ValidUtf8(n.Scalar())) Fail(ctx, LineOf(n), key, "must be valid UTF-8");
  return n.Scalar();
}

std::uint64_t ToUint64(const Context& ctx, const YAML::Node& n, const std::string& key) {
  const std::string s = Scalar(ctx, n, key);
  std::uint64_t v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    Fail(ctx, LineOf(n), key, "expected a non-negative integer, got '" + s + "'");
  }
  return v;
}

// --set's value text: scalars as written, lists and maps in flow style.
std::string ValueText(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

SweepValue Value(const Context& ctx, const YAML::Node& n, const std::string& key) {
  if (!n.IsDefined() || n.IsNull()) Fail(ctx, LineOf(n), key, "a value is required");
  std::size_t budget = kMaxValueNodes;
  if (!WithinNodes(n, &budget)) {
    Fail(ctx, LineOf(n), key,
         "too large a value (more than " + std::to_string(kMaxValueNodes) + " YAML nodes)");
  }
  return {ValueText(n), LineOf(n)};
}

// key.path as --set takes it: dot-separated, no empty part, no '=' and no spaces.
void CheckKeyPath(const Context& ctx, const YAML::Node& k, const std::string& where) {
  const std::string& s = k.Scalar();
  bool ok = !s.empty() && s.front() != '.' && s.back() != '.' &&
            s.find("..") == std::string::npos && s.find_first_of("= \t") == std::string::npos;
  if (!ok) Fail(ctx, LineOf(k), where, "'" + s + "' is not a key.path");
}

SweepFile ParseDocument(const YAML::Node& doc, const Context& ctx) {
  SweepFile sw;
  bool have_name = false, have_scenarios = false;
  std::set<std::string> keys_used;  // across `set:` and every axis
  auto claim = [&](const YAML::Node& k, const std::string& where) {
    CheckKeyPath(ctx, k, where);
    if (k.Scalar() == "seed") Fail(ctx, LineOf(k), where, "runs take their seeds from seeds:");
    if (!keys_used.insert(k.Scalar()).second) {
      Fail(ctx, LineOf(k), where, "'" + k.Scalar() + "' is set twice in this sweep");
    }
  };
  for (const auto& [k, v] : Entries(ctx, doc, "")) {
    const std::string key = k.Scalar();
    if (key == "name") {
      sw.name = Scalar(ctx, v, key);
      if (sw.name.empty() || sw.name.find_first_of("/ \t") != std::string::npos) {
        Fail(ctx, LineOf(v), key, "must be a non-empty word (no '/', no spaces)");
      }
      have_name = true;
    } else if (key == "description") {
      sw.description = Scalar(ctx, v, key);
    } else if (key == "scenarios") {
      if (!v.IsSequence() || v.size() == 0) {
        Fail(ctx, LineOf(v), key, "expected a non-empty list of scenario files");
      }
      std::set<std::string> seen;
      for (std::size_t i = 0; i < v.size(); ++i) {
        const std::string where = JoinKey(key, std::to_string(i));
        SweepScenario s{Scalar(ctx, v[i], where), {}, LineOf(v[i])};
        s.file = (ctx.base_dir / s.path).lexically_normal();
        std::error_code ec;
        if (!fs::is_regular_file(s.file, ec)) {
          Fail(ctx, s.line, where,
               s.path + ": no such file (relative to " + ctx.base_dir.string() + ")");
        }
        if (!seen.insert(s.file.string()).second) Fail(ctx, s.line, where, "listed twice");
        sw.scenarios.push_back(std::move(s));
      }
      have_scenarios = true;
    } else if (key == "set") {
      for (const auto& [sk, sv] : Entries(ctx, v, key)) {
        const std::string where = JoinKey(key, sk.Scalar());
        claim(sk, where);
        sw.fixed.emplace_back(sk.Scalar(), Value(ctx, sv, where));
      }
    } else if (key == "grid") {
      if (!v.IsSequence()) Fail(ctx, LineOf(v), key, "expected a list of axes");
      for (std::size_t a = 0; a < v.size(); ++a) {
        const std::string apath = JoinKey(key, std::to_string(a));
        SweepAxis axis;
        const auto entries = Entries(ctx, v[a], apath);
        if (entries.empty()) Fail(ctx, LineOf(v[a]), apath, "an axis needs a key");
        for (const auto& [ak, av] : entries) {
          const std::string where = JoinKey(apath, ak.Scalar());
          claim(ak, where);
          if (!av.IsSequence() || av.size() == 0) {
            Fail(ctx, LineOf(av), where, "expected a non-empty list of values");
          }
          if (av.size() > kMaxRuns) {
            Fail(ctx, LineOf(av), where,
                 std::to_string(av.size()) + " values, more than a sweep's " +
                     std::to_string(kMaxRuns) + " runs");
          }
          if (!axis.values.empty() && av.size() != axis.size()) {
            Fail(ctx, LineOf(av), where,
                 "zipped with " + axis.keys.front() + ": " + std::to_string(av.size()) +
                     " values, expected " + std::to_string(axis.size()));
          }
          std::vector<SweepValue> values;
          for (std::size_t i = 0; i < av.size(); ++i) {
            values.push_back(Value(ctx, av[i], JoinKey(where, std::to_string(i))));
          }
          axis.keys.push_back(ak.Scalar());
          axis.values.push_back(std::move(values));
        }
        sw.grid.push_back(std::move(axis));
      }
    } else if (key == "seeds") {
      sw.seeds.clear();
      if (v.IsSequence()) {
        if (v.size() == 0) Fail(ctx, LineOf(v), key, "expected at least one seed");
        if (v.size() > kMaxRuns) {
          Fail(ctx, LineOf(v), key,
               std::to_string(v.size()) + " seeds, more than a sweep's " +
                   std::to_string(kMaxRuns) + " runs");
        }
        std::set<std::uint64_t> seen;
        for (std::size_t i = 0; i < v.size(); ++i) {
          const std::string where = JoinKey(key, std::to_string(i));
          const std::uint64_t seed = ToUint64(ctx, v[i], where);
          if (!seen.insert(seed).second) Fail(ctx, LineOf(v[i]), where, "repeated seed");
          sw.seeds.push_back(seed);
        }
      } else if (v.IsMap()) {
        std::uint64_t first = 1, count = 0;
        bool have_count = false;
        for (const auto& [sk, sv] : Entries(ctx, v, key)) {
          const std::string where = JoinKey(key, sk.Scalar());
          if (sk.Scalar() == "first") {
            first = ToUint64(ctx, sv, where);
          } else if (sk.Scalar() == "count") {
            count = ToUint64(ctx, sv, where);
            if (count == 0 || count > kMaxRuns) {
              Fail(ctx, LineOf(sv), where,
                   "must be in [1, " + std::to_string(kMaxRuns) + "] (a sweep's runs)");
            }
            have_count = true;
          } else {
            Fail(ctx, LineOf(sk), where, "unknown key (expected first, count)");
          }
        }
        if (!have_count) Fail(ctx, LineOf(v), JoinKey(key, "count"), "required");
        if (first > std::numeric_limits<std::uint64_t>::max() - count) {
          Fail(ctx, LineOf(v), key, "seeds overflow");
        }
        for (std::uint64_t i = 0; i < count; ++i) sw.seeds.push_back(first + i);
      } else {
        Fail(ctx, LineOf(v), key, "expected a list of seeds or {first, count}");
      }
    } else if (key == "timeout_s") {
      const std::string s = Scalar(ctx, v, key);
      double t = 0;
      const auto r = std::from_chars(s.data(), s.data() + s.size(), t);
      if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(t) || t <= 0) {
        Fail(ctx, LineOf(v), key, "expected a positive number of seconds, got '" + s + "'");
      }
      sw.timeout_s = t;
    } else {
      Fail(ctx, LineOf(k), key,
           "unknown key (expected name, description, scenarios, set, grid, seeds, timeout_s)");
    }
  }
  if (!have_name) Fail(ctx, LineOf(doc), "name", "required");
  if (!have_scenarios) Fail(ctx, LineOf(doc), "scenarios", "required");
  // Every factor is at most kMaxRuns, so the running product cannot overflow.
  std::size_t runs = sw.scenarios.size() * sw.seeds.size();
  for (std::size_t a = 0; a < sw.grid.size() && runs <= kMaxRuns; ++a) runs *= sw.grid[a].size();
  if (runs > kMaxRuns) {
    Fail(ctx, LineOf(doc[sw.grid.empty() ? "seeds" : "grid"]), sw.grid.empty() ? "seeds" : "grid",
         "more than " + std::to_string(kMaxRuns) +
             " runs (scenarios x grid points x seeds); split the sweep");
  }
  return sw;
}

std::string ReadFile(const fs::path& file) {
  try {
    return ReadInputFile(file);
  } catch (const InputFileError& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
}

}  // namespace

SweepFile ParseSweepFile(const std::string& yaml_text, const std::string& source_name,
                         const fs::path& base_dir) {
  const Context ctx{source_name, base_dir};
  YAML::Node doc;
  try {
    doc = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    Fail(ctx, e.mark.is_null() ? 1 : e.mark.line + 1, "(yaml)", e.msg);
  }
  SweepFile sw = ParseDocument(doc, ctx);
  sw.file = source_name;
  sw.content_hash = ContentHash(yaml_text);
  return sw;
}

SweepFile LoadSweepFile(const fs::path& file) {
  std::string text;
  try {
    text = ReadFile(file);
  } catch (const std::runtime_error& e) {
    throw SweepError(file.string() +
                     ":1: (file): " + std::string(e.what()).substr(file.string().size() + 2));
  }
  return ParseSweepFile(text, file.string(), fs::absolute(file).parent_path());
}

std::string ContentHash(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string FileContentHash(const fs::path& file) { return ContentHash(ReadFile(file)); }

world::Scenario ApplySets(world::Scenario scenario, const std::vector<std::string>& sets) {
  world::ApplyOverrides(&scenario, sets);
  return scenario;
}

}  // namespace dwa3d::sim::batch
