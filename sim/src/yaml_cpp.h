// yaml-cpp for the simulator's file parsers (world/scenario_yaml.cc, batch/sweep.cc), and the
// key-path joining both use in their messages.
#pragma once

// GCC 12 reports a false -Wdangling-pointer inside yaml-cpp 0.7's inlined node code (clang has
// no such warning, and warns about the unknown name).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdangling-pointer"
#endif
#include <yaml-cpp/yaml.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include <string>

namespace dwa3d::sim {

// "path.key" ("key" at the top level).
inline std::string JoinKey(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

}  // namespace dwa3d::sim
