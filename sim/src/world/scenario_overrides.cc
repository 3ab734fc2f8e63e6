// `--set key.path=value` overrides: each edits the effective scenario document, which the schema
// then reads again whole (so an override is checked exactly as the same key in a file).

#include <charconv>
#include <sstream>

#include "dwa3d/sim/world/scenario.h"
#include "scenario_schema.h"

namespace dwa3d::sim::world {

namespace fs = std::filesystem;
using archive::Context;
using archive::Throw;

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
  const Context ctx{"--set",
                    scenario->source_file.empty()
                        ? fs::current_path()
                        : fs::absolute(scenario->source_file).parent_path(),
                    true, &detail::RaiseScenarioError};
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
  Scenario s = detail::ParseDocument(reparsed, ctx);
  s.source_file = scenario->source_file;
  *scenario = std::move(s);
}

void ApplyOverride(Scenario* scenario, const std::string& key_eq_value) {
  ApplyOverrides(scenario, {key_eq_value});
}

}  // namespace dwa3d::sim::world
