// ValidationReport: what every parameter struct's Validate() returns. Each error carries the key
// path of its field below the validated struct ("v_max_x_mps", "map.resolution_m"), so a reader
// of files can point at the line of that key without parsing the message back. Plain values; not
// synchronised.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace dwa3d {

struct Problem {
  std::string key;  // dotted path below the validated struct; "a+b" for a rule over two fields
  std::string reason;
  std::string ToString() const { return key + ": " + reason; }
};

// [[nodiscard]]: a Validate() whose report is dropped checks nothing.
struct [[nodiscard]] ValidationReport {
  std::vector<Problem> errors;        // the struct cannot be used
  std::vector<std::string> warnings;  // usable, but a rule of the paper does not hold (named)

  bool ok() const { return errors.empty(); }
  void Error(std::string key, std::string reason) {
    errors.push_back({std::move(key), std::move(reason)});
  }
  // Adds the problems of a member struct, their keys below `prefix` ("": as they are).
  void Merge(const std::string& prefix, const ValidationReport& member) {
    for (const Problem& p : member.errors)
      Error(prefix.empty() ? p.key : prefix + "." + p.key, p.reason);
    warnings.insert(warnings.end(), member.warnings.begin(), member.warnings.end());
  }
  // "<what>: key: reason; key: reason;" (the message of a constructor's std::invalid_argument).
  std::string Summary(const std::string& what) const {
    std::string s = what + ":";
    for (const Problem& p : errors) s.append(" ").append(p.ToString()).append(";");
    return s;
  }
};

}  // namespace dwa3d
