// yaml-cpp for the simulator's file parsers (world/scenario_yaml.cc, batch/sweep.cc), and the
// key-path joining both use in their messages.
#pragma once

// GCC 12 reports a false -Wdangling-pointer inside yaml-cpp 0.7's inlined node code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdangling-pointer"
#include <yaml-cpp/yaml.h>
#pragma GCC diagnostic pop

#include <string>

namespace dwa3d::sim {

// "path.key" ("key" at the top level).
inline std::string JoinKey(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

}  // namespace dwa3d::sim
