// The scenario schema's entry points for the overrides (scenario_overrides.cc); the public API is
// scenario.h.
#pragma once

#include "dwa3d/sim/world/scenario.h"
#include "yaml_archive.h"

namespace dwa3d::sim::world::detail {

// Throws ScenarioError(message) (archive::Context::raise of scenario files).
[[noreturn]] void RaiseScenarioError(const std::string& message);

// The scenario of a parsed document: every key read, limits and cross-checks applied.
Scenario ParseDocument(const YAML::Node& doc, const archive::Context& ctx);

}  // namespace dwa3d::sim::world::detail
