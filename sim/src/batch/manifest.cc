// A sweep file's expansion into its manifest, the manifest's JSON, shards.

#include "dwa3d/sim/batch/manifest.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "../one_line.h"
#include "dwa3d/sim/input_file.h"

namespace dwa3d::sim::batch {
namespace {

namespace fs = std::filesystem;

constexpr const char* kManifestFormat = "dwa3d-sweep-manifest/1";

struct ManifestSource {
  std::string source;
};

[[noreturn]] void Fail(const ManifestSource& ctx, int line, const std::string& key,
                       const std::string& reason) {
  throw SweepError(OneLine(ctx.source + ":" + std::to_string(line) + ": " + key + ": " + reason));
}

// The sweep file's line and key path for a scenario error that names `error_key`.
struct Located {
  int line;
  std::string key;
};

}  // namespace

Manifest BuildManifest(const SweepFile& sweep, const std::string& program_version) {
  const ManifestSource ctx{sweep.file.string()};
  Manifest m;
  m.sweep_name = sweep.name;
  m.sweep_file = sweep.file.string();
  m.sweep_hash = sweep.content_hash;
  m.program_version = program_version;
  m.timeout_s = sweep.timeout_s;
  std::size_t steps = 1;
  for (const SweepAxis& axis : sweep.grid) {
    for (const std::string& k : axis.keys) m.param_keys.push_back(k);
    steps *= axis.size();
  }
  std::vector<std::string> fixed_sets;
  for (const auto& [k, v] : sweep.fixed) fixed_sets.push_back(k + "=" + v.text);

  for (std::size_t si = 0; si < sweep.scenarios.size(); ++si) {
    const SweepScenario& sc = sweep.scenarios[si];
    const std::string where = "scenarios." + std::to_string(si);
    world::Scenario base;
    std::string hash;
    try {
      base = world::LoadScenario(sc.file);
      hash = FileContentHash(sc.file);
    } catch (const world::ScenarioError& e) {
      throw SweepError(std::string(e.what()) + " (scenario " + where + " of " + ctx.source + ":" +
                       std::to_string(sc.line) + ")");
    } catch (const std::runtime_error& e) {
      Fail(ctx, sc.line, where, e.what());
    }
    for (std::size_t step = 0; step < steps; ++step) {
      // Cartesian: the last axis fastest.
      std::vector<std::pair<std::string, std::string>> params;
      std::vector<Located> located;
      std::vector<std::string> sets = fixed_sets;
      for (const auto& [k, v] : sweep.fixed) located.push_back({v.line, "set." + k});
      std::size_t rest = step;
      std::vector<std::size_t> at(sweep.grid.size());
      for (std::size_t a = sweep.grid.size(); a-- > 0;) {
        at[a] = rest % sweep.grid[a].size();
        rest /= sweep.grid[a].size();
      }
      for (std::size_t a = 0; a < sweep.grid.size(); ++a) {
        const SweepAxis& axis = sweep.grid[a];
        for (std::size_t k = 0; k < axis.keys.size(); ++k) {
          const SweepValue& v = axis.values[k][at[a]];
          params.emplace_back(axis.keys[k], v.text);
          sets.push_back(axis.keys[k] + "=" + v.text);
          located.push_back({v.line, "grid." + std::to_string(a) + "." + axis.keys[k] + "." +
                                         std::to_string(at[a])});
        }
      }
      try {
        ApplySets(base, sets);
      } catch (const world::ScenarioError& e) {
        // "--set:1: key.path: reason": point at the sweep value whose key it names.
        std::string msg = e.what();
        const std::string prefix = "--set:1: ";
        if (msg.rfind(prefix, 0) == 0) msg = msg.substr(prefix.size());
        const std::string error_key = msg.substr(0, msg.find(':'));
        Located at_line{sc.line, where};
        bool found = false;
        for (int pass = 0; pass < 2 && !found; ++pass) {
          for (std::size_t i = 0; i < sets.size() && !found; ++i) {
            const std::string set_key = sets[i].substr(0, sets[i].find('='));
            const std::string section = set_key.substr(0, set_key.find('.'));
            found = pass == 0 ? error_key == set_key || error_key.rfind(set_key + ".", 0) == 0 ||
                                    set_key.rfind(error_key + ".", 0) == 0
                              : error_key.rfind(section + ".", 0) == 0;
            if (found) at_line = located[i];
          }
        }
        Fail(ctx, at_line.line, at_line.key, sc.path + " does not accept it: " + msg);
      }
      for (const std::uint64_t seed : sweep.seeds) {
        PlannedRun r;
        r.index = m.runs.size();
        char id[32];
        std::snprintf(id, sizeof id, "%04zu", r.index);
        r.id = std::string(id) + "-" + sc.file.stem().string() + "-s" + std::to_string(seed);
        r.scenario = sc.path;
        r.scenario_hash = hash;
        r.point = si * steps + step;
        r.params = params;
        r.seed = seed;
        r.sets = sets;
        m.runs.push_back(std::move(r));
      }
    }
  }
  return m;
}

world::Scenario ResolveScenario(const SweepFile& sweep, const PlannedRun& run) {
  for (const SweepScenario& sc : sweep.scenarios) {
    if (sc.path != run.scenario) continue;
    std::vector<std::string> sets = run.sets;
    sets.push_back("seed=" + std::to_string(run.seed));
    world::Scenario s = world::LoadScenario(sc.file);
    std::string hash;
    try {
      hash = FileContentHash(sc.file);
    } catch (const std::runtime_error&) {
      throw world::ScenarioError(sc.file.string() + ":1: (file): cannot open");
    }
    if (hash != run.scenario_hash) {
      throw world::ScenarioError(sc.file.string() +
                                 ":1: (file): changed since the manifest was written");
    }
    return ApplySets(std::move(s), sets);
  }
  throw world::ScenarioError(sweep.file.string() + ":1: scenarios: " + run.scenario +
                             ": not in this sweep");
}

nlohmann::json ToJson(const Manifest& m, const Shard& shard) {
  nlohmann::json runs = nlohmann::json::array();
  for (const PlannedRun& r : m.runs) {
    runs.push_back({{"index", r.index},
                    {"id", r.id},
                    {"scenario", r.scenario},
                    {"scenario_hash", r.scenario_hash},
                    {"point", r.point},
                    {"params", r.params},
                    {"seed", r.seed},
                    {"sets", r.sets}});
  }
  return {{"format", kManifestFormat},
          {"sweep", {{"name", m.sweep_name}, {"file", m.sweep_file}, {"hash", m.sweep_hash}}},
          {"program_version", m.program_version},
          {"shard", std::to_string(shard.index) + "/" + std::to_string(shard.count)},
          {"timeout_s", m.timeout_s},
          {"param_keys", m.param_keys},
          {"runs", runs}};
}

Manifest ManifestFromJson(const nlohmann::json& j, const std::string& source, Shard* shard) {
  try {
    if (!j.is_object() || j.value("format", "") != kManifestFormat) {
      throw SweepError(source + ": not a sweep manifest (" + kManifestFormat + ")");
    }
    Manifest m;
    m.sweep_name = j.at("sweep").at("name").get<std::string>();
    m.sweep_file = j.at("sweep").at("file").get<std::string>();
    m.sweep_hash = j.at("sweep").at("hash").get<std::string>();
    m.program_version = j.at("program_version").get<std::string>();
    m.timeout_s = j.at("timeout_s").get<double>();
    try {
      const Shard sh = ParseShard(j.at("shard").get<std::string>());
      if (shard) *shard = sh;
    } catch (const std::invalid_argument& e) {
      throw SweepError(source + ": not a sweep manifest: shard: " + e.what());
    }
    m.param_keys = j.at("param_keys").get<std::vector<std::string>>();
    for (const auto& jr : j.at("runs")) {
      PlannedRun r;
      r.index = jr.at("index").get<std::size_t>();
      r.id = jr.at("id").get<std::string>();
      r.scenario = jr.at("scenario").get<std::string>();
      r.scenario_hash = jr.at("scenario_hash").get<std::string>();
      r.point = jr.at("point").get<std::size_t>();
      r.params = jr.at("params").get<std::vector<std::pair<std::string, std::string>>>();
      r.seed = jr.at("seed").get<std::uint64_t>();
      r.sets = jr.at("sets").get<std::vector<std::string>>();
      if (r.index != m.runs.size()) throw SweepError(source + ": runs out of order at " + r.id);
      m.runs.push_back(std::move(r));
    }
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw SweepError(source + ": not a sweep manifest: " + e.what());
  }
}

Manifest LoadManifest(const fs::path& file, Shard* shard) {
  std::ifstream in(file);
  if (!in) throw SweepError(file.string() + ": cannot open");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw SweepError(file.string() + ": not JSON");
  return ManifestFromJson(j, file.string(), shard);
}

bool SamePlan(const Manifest& a, const Manifest& b, std::string* why) {
  auto differ = [why](const std::string& what) {
    if (why) *why = what;
    return false;
  };
  if (a.sweep_name != b.sweep_name)
    return differ("sweep name " + a.sweep_name + " vs " + b.sweep_name);
  if (a.sweep_hash != b.sweep_hash) return differ("the sweep file's contents differ");
  if (a.program_version != b.program_version) {
    return differ("program version " + a.program_version + " vs " + b.program_version);
  }
  if (a.timeout_s != b.timeout_s) return differ("timeout_s differs");
  if (a.param_keys != b.param_keys) return differ("the swept keys differ");
  if (a.runs.size() != b.runs.size()) {
    return differ(std::to_string(a.runs.size()) + " runs vs " + std::to_string(b.runs.size()));
  }
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    if (a.runs[i] == b.runs[i]) continue;
    if (a.runs[i].id == b.runs[i].id && a.runs[i].scenario_hash != b.runs[i].scenario_hash) {
      return differ("run " + a.runs[i].id + ": scenario " + a.runs[i].scenario +
                    " changed since the manifest was written");
    }
    return differ("run " + a.runs[i].id + " differs");
  }
  return true;
}

Shard ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  Shard s;
  auto parse = [](const std::string& p, std::size_t* v) {
    const auto r = std::from_chars(p.data(), p.data() + p.size(), *v);
    return !p.empty() && r.ec == std::errc() && r.ptr == p.data() + p.size();
  };
  if (slash == std::string::npos || !parse(text.substr(0, slash), &s.index) ||
      !parse(text.substr(slash + 1), &s.count) || s.count == 0 || s.index == 0 ||
      s.index > s.count) {
    throw std::invalid_argument("--shard " + text + ": expected K/N with 1 <= K <= N");
  }
  return s;
}

}  // namespace dwa3d::sim::batch
