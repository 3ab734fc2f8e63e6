#include "yaml_archive.h"

#include <sstream>
#include <stdexcept>

namespace dwa3d::sim::archive {

std::string FormatDouble(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  std::string s(buf, r.ptr);
  // Keep it a float for readers that type scalars (1 -> 1.0).
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

[[noreturn]] void Throw(const Context& ctx, const YAML::Mark& mark, const std::string& key,
                        const std::string& reason) {
  const int line = ctx.override_mode || mark.is_null() ? 1 : mark.line + 1;
  const std::string where = ctx.override_mode ? std::string("--set") : ctx.source;
  const std::string message =
      OneLine(where + ":" + std::to_string(line) + ": " + key + ": " + reason);
  if (ctx.raise) ctx.raise(message);
  throw std::runtime_error(message);  // raise throws the reader's own type; this only without one
}

YAML::Mark MarkAt(const YAML::Node& node, const std::string& dotted) {
  YAML::Node cur = node;
  YAML::Mark mark = node.Mark();
  std::stringstream ss(dotted);
  std::string part;
  while (std::getline(ss, part, '.')) {
    if (cur.IsMap()) {
      bool found = false;
      for (auto it = cur.begin(); it != cur.end(); ++it) {
        if (it->first.IsScalar() && it->first.Scalar() == part) {
          mark = it->first.Mark();
          const YAML::Node next = it->second;
          cur.reset(next);
          found = true;
          break;
        }
      }
      if (!found) break;
    } else if (cur.IsSequence()) {
      std::size_t i = 0;
      const auto r = std::from_chars(part.data(), part.data() + part.size(), i);
      if (r.ec != std::errc() || i >= cur.size()) break;
      const YAML::Node next = cur[i];
      cur.reset(next);
      mark = cur.Mark();
    } else {
      break;
    }
  }
  return mark;
}

YAML::Node LoadYaml(const std::string& text, const Context& ctx) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    Throw(ctx, e.mark, "(yaml)", e.msg);
  }
}

}  // namespace dwa3d::sim::archive
