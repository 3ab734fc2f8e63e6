// A refusal is one line (README), but keys and yaml-cpp's messages may hold the input's own
// control characters (a quoted key "a\nb", "unknown escape character: <newline>"): the file
// parsers (scenario, sweep, LiDAR configuration) pass their messages through OneLine.
#pragma once

#include <cstdio>
#include <string>

namespace dwa3d::sim {

// `text` with control characters written as escapes (\n, \r, \t, \xNN).
inline std::string OneLine(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", u);
      out += hex;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace dwa3d::sim
