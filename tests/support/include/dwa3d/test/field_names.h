// FieldNames: the archive (dwa3d/param_info.h) that records what a struct's Serialize visits, for
// the tests that each field is visited once under a name that carries its unit. Header-only; the
// includer links the planner (param_info.h).
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "dwa3d/param_info.h"

namespace dwa3d::test {

struct FieldNames {
  std::vector<std::string> names;
  std::set<const void*> fields;
  std::vector<std::string> wrong_units;  // "name [unit]" for each name without its unit's suffix

  template <class T>
  void Visit(const ParamInfo& info, T* v) {
    names.push_back(info.name);
    fields.insert(v);
    const std::string name = info.name, unit = info.unit;
    if (unit.empty()) return;
    static const std::map<std::string, std::vector<std::string>> kSuffixes = {
        {"m", {"_m", "_W", "_R"}},  // a point or vector in a frame is in metres (p_W)
        {"s", {"_s"}},
        {"rad", {"_rad"}},
        {"deg", {"_deg"}},
        {"fps", {"fps"}},  // frames per second: the name is the unit
        {"m/s", {"_mps"}},
        {"rad/s", {"_radps"}},
        {"m/s^2", {"_mps2"}},
        {"rad/s^2", {"_radps2"}},
        {"Hz", {"_hz"}},
        {"1/m", {"_per_m"}},
        {"m/sqrt(s)", {"_m_per_sqrt_s"}},
        {"rad/sqrt(s)", {"_rad_per_sqrt_s"}}};
    bool carries = false;
    if (const auto it = kSuffixes.find(unit); it != kSuffixes.end()) {
      for (const std::string& s : it->second) carries = carries || name.ends_with(s);
    }
    if (!carries) wrong_units.push_back(name + " [" + unit + "]");
  }
};

}  // namespace dwa3d::test
