// yaml-cpp for the simulator's file parsers (world/yaml_archive.h and its users), and the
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

// Whether `n` has at most `budget` nodes (counting every visit: aliases repeat their target, so
// an alias bomb, a few lines that expand exponentially, is caught before anything expands it).
inline bool WithinNodes(const YAML::Node& n, std::size_t* budget, int depth = 0) {
  if (*budget == 0 || depth > 64) return false;
  --*budget;
  if (n.IsSequence() || n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (n.IsSequence() ? !WithinNodes(*it, budget, depth + 1)
                         : !WithinNodes(it->first, budget, depth + 1) ||
                               !WithinNodes(it->second, budget, depth + 1)) {
        return false;
      }
    }
  }
  return true;
}

// "path.key" ("key" at the top level).
inline std::string JoinKey(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

}  // namespace dwa3d::sim
