// A refusal is one line (README), but keys and yaml-cpp's messages may hold the input's own
// control characters (a quoted key "a\nb", "unknown escape character: <newline>"): the file
// parsers (scenario, sweep, LiDAR configuration) pass their messages through OneLine.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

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

// True when `text` is well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, nothing past
// U+10FFFF). Names and paths reach summary.json and MJCF, which hold UTF-8 only, and yaml-cpp
// reads a stray byte back as U+FFFD: the effective scenario would not read back the same.
inline bool ValidUtf8(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto b0 = static_cast<unsigned char>(text[i]);
    int n = 0;                      // continuation bytes
    unsigned lo = 0x80, hi = 0xbf;  // the range of the first continuation byte
    if (b0 < 0x80) {
      ++i;
      continue;
    } else if (b0 >= 0xc2 && b0 <= 0xdf) {
      n = 1;
    } else if (b0 >= 0xe0 && b0 <= 0xef) {
      n = 2;
      if (b0 == 0xe0) lo = 0xa0;  // overlong
      if (b0 == 0xed) hi = 0x9f;  // surrogates
    } else if (b0 >= 0xf0 && b0 <= 0xf4) {
      n = 3;
      if (b0 == 0xf0) lo = 0x90;  // overlong
      if (b0 == 0xf4) hi = 0x8f;  // past U+10FFFF
    } else {
      return false;
    }
    if (text.size() - i <= static_cast<std::size_t>(n)) return false;
    for (int k = 1; k <= n; ++k) {
      const auto b = static_cast<unsigned char>(text[i + k]);
      if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xbf)) return false;
    }
    i += n + 1;
  }
  return true;
}

}  // namespace dwa3d::sim
