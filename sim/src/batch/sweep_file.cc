// Sweep files, read with the scenario files' YAML archive (world/yaml_archive.h): line marks,
// unknown and duplicate keys, UTF-8 text.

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

#include "../world/yaml_archive.h"
#include "dwa3d/sim/input_file.h"

namespace dwa3d::sim::batch {
namespace {

namespace fs = std::filesystem;

// Limits (docs/hardening.md, "Limits"): a sweep is expanded and validated whole before it runs.
constexpr std::size_t kMaxRuns = 10000;       // scenarios x grid points x seeds
constexpr std::size_t kMaxValueNodes = 1000;  // YAML nodes of one value (a list, a map)

using archive::Context;
using archive::Reader;
using archive::Throw;

[[noreturn]] void RaiseSweepError(const std::string& message) { throw SweepError(message); }

int LineOf(const YAML::Node& n) { return n.Mark().is_null() ? 1 : n.Mark().line + 1; }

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
  if (!n.IsDefined() || n.IsNull()) Throw(ctx, n.Mark(), key, "a value is required");
  std::size_t budget = kMaxValueNodes;
  if (!WithinNodes(n, &budget)) {
    Throw(ctx, n.Mark(), key,
          "too large a value (more than " + std::to_string(kMaxValueNodes) + " YAML nodes)");
  }
  return {ValueText(n), LineOf(n)};
}

// The key paths of `set:` and the grid axes: each a key.path as --set takes it (dot-separated,
// no empty part, no '=' and no spaces), not the seed, and set once across the sweep.
class KeyPaths {
 public:
  explicit KeyPaths(const Context& ctx) : ctx_(ctx) {}
  void Claim(const std::string& s, const YAML::Mark& mark, const std::string& where) {
    const bool ok = !s.empty() && s.front() != '.' && s.back() != '.' &&
                    s.find("..") == std::string::npos &&
                    s.find_first_of("= \t") == std::string::npos;
    if (!ok) Throw(ctx_, mark, where, "'" + s + "' is not a key.path");
    if (s == "seed") Throw(ctx_, mark, where, "runs take their seeds from seeds:");
    if (!used_.insert(s).second) Throw(ctx_, mark, where, "'" + s + "' is set twice in this sweep");
  }

 private:
  const Context& ctx_;
  std::set<std::string> used_;
};

void ReadScenarios(Reader& r, const Context& ctx, SweepFile* sw) {
  const YAML::Node v = r.Node("scenarios");
  if (!v) r.Fail("scenarios", "required");
  if (!v.IsSequence() || v.size() == 0) {
    Throw(ctx, v.Mark(), "scenarios", "expected a non-empty list of scenario files");
  }
  std::set<std::string> seen;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string where = JoinKey("scenarios", std::to_string(i));
    SweepScenario s{r.Text(v[i], where), {}, LineOf(v[i])};
    s.file = (ctx.base_dir / s.path).lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(s.file, ec)) {
      Throw(ctx, v[i].Mark(), where,
            s.path + ": no such file (relative to " + ctx.base_dir.string() + ")");
    }
    if (!seen.insert(s.file.string()).second) Throw(ctx, v[i].Mark(), where, "listed twice");
    sw->scenarios.push_back(std::move(s));
  }
}

void ReadGrid(Reader& r, const Context& ctx, KeyPaths* keys, SweepFile* sw) {
  const YAML::Node v = r.Node("grid");
  if (!v) return;
  if (!v.IsSequence()) Throw(ctx, v.Mark(), "grid", "expected a list of axes");
  for (std::size_t a = 0; a < v.size(); ++a) {
    Reader axis_reader(v[a], JoinKey("grid", std::to_string(a)), &ctx);
    if (axis_reader.Keys().empty()) axis_reader.Fail("", "an axis needs a key");
    SweepAxis axis;
    for (const auto& [key, mark] : axis_reader.Keys()) {
      const std::string where = axis_reader.Key(key);
      keys->Claim(key, mark, where);
      const YAML::Node av = axis_reader.Node(key);
      if (!av.IsSequence() || av.size() == 0) {
        Throw(ctx, av.Mark(), where, "expected a non-empty list of values");
      }
      if (av.size() > kMaxRuns) {
        Throw(ctx, av.Mark(), where,
              std::to_string(av.size()) + " values, more than a sweep's " +
                  std::to_string(kMaxRuns) + " runs");
      }
      if (!axis.values.empty() && av.size() != axis.size()) {
        Throw(ctx, av.Mark(), where,
              "zipped with " + axis.keys.front() + ": " + std::to_string(av.size()) +
                  " values, expected " + std::to_string(axis.size()));
      }
      std::vector<SweepValue> values;
      for (std::size_t i = 0; i < av.size(); ++i) {
        values.push_back(Value(ctx, av[i], JoinKey(where, std::to_string(i))));
      }
      axis.keys.push_back(key);
      axis.values.push_back(std::move(values));
    }
    axis_reader.Finish();
    sw->grid.push_back(std::move(axis));
  }
}

void ReadSeeds(Reader& r, const Context& ctx, SweepFile* sw) {
  const YAML::Node v = r.Node("seeds");
  if (!v) return;
  sw->seeds.clear();
  if (v.IsSequence()) {
    if (v.size() == 0) Throw(ctx, v.Mark(), "seeds", "expected at least one seed");
    if (v.size() > kMaxRuns) {
      Throw(ctx, v.Mark(), "seeds",
            std::to_string(v.size()) + " seeds, more than a sweep's " + std::to_string(kMaxRuns) +
                " runs");
    }
    std::set<std::uint64_t> seen;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string where = JoinKey("seeds", std::to_string(i));
      const std::uint64_t seed = r.Uint64(v[i], where);
      if (!seen.insert(seed).second) Throw(ctx, v[i].Mark(), where, "repeated seed");
      sw->seeds.push_back(seed);
    }
  } else if (v.IsMap()) {
    std::uint64_t first = 1, count = 0;
    r.Section("seeds", [&](Reader& s) {
      s.Field("first", &first);
      s.Check(s.Has("count"), "count", "required");
      s.Field("count", &count);
      s.Check(count >= 1 && count <= kMaxRuns, "count",
              "must be in [1, " + std::to_string(kMaxRuns) + "] (a sweep's runs)");
    });
    if (first > std::numeric_limits<std::uint64_t>::max() - count) {
      Throw(ctx, v.Mark(), "seeds", "seeds overflow");
    }
    for (std::uint64_t i = 0; i < count; ++i) sw->seeds.push_back(first + i);
  } else {
    Throw(ctx, v.Mark(), "seeds", "expected a list of seeds or {first, count}");
  }
}

SweepFile ParseDocument(const YAML::Node& doc, const Context& ctx) {
  SweepFile sw;
  Reader r(doc, "", &ctx);
  r.Check(r.Has("name"), "name", "required");
  r.Field("name", &sw.name);
  r.Check(!sw.name.empty() && sw.name.find_first_of("/ \t") == std::string::npos, "name",
          "must be a non-empty word (no '/', no spaces)");
  r.Field("description", &sw.description);
  ReadScenarios(r, ctx, &sw);
  KeyPaths keys(ctx);
  if (r.Has("set")) {
    r.Section("set", [&](Reader& s) {
      for (const auto& [key, mark] : s.Keys()) {
        const std::string where = s.Key(key);
        keys.Claim(key, mark, where);
        sw.fixed.emplace_back(key, Value(ctx, s.Node(key), where));
      }
    });
  }
  ReadGrid(r, ctx, &keys, &sw);
  ReadSeeds(r, ctx, &sw);
  if (const YAML::Node v = r.Node("timeout_s")) {
    const std::string s = r.Text(v, "timeout_s");
    double t = 0;
    const auto res = std::from_chars(s.data(), s.data() + s.size(), t);
    if (res.ec != std::errc() || res.ptr != s.data() + s.size() || !std::isfinite(t) || t <= 0) {
      Throw(ctx, v.Mark(), "timeout_s", "expected a positive number of seconds, got '" + s + "'");
    }
    sw.timeout_s = t;
  }
  r.Finish();
  // Every factor is at most kMaxRuns, so the running product cannot overflow.
  std::size_t runs = sw.scenarios.size() * sw.seeds.size();
  for (std::size_t a = 0; a < sw.grid.size() && runs <= kMaxRuns; ++a) runs *= sw.grid[a].size();
  if (runs > kMaxRuns) {
    const char* key = sw.grid.empty() ? "seeds" : "grid";
    Throw(ctx, doc[key].Mark(), key,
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
  const Context ctx{source_name, base_dir, false, &RaiseSweepError};
  const YAML::Node doc = archive::LoadYaml(yaml_text, ctx);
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
