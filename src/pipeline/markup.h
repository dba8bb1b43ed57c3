// Small text helpers of the SVG and HTML views (pipeline only).
#pragma once

#include <cstdio>
#include <string>

namespace animopt::detail {

// printf with up to four numbers, into a string (at most 255 characters).
inline std::string format(const char* fmt, double a = 0, double b = 0, double c = 0, double d = 0) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, fmt, a, b, c, d);
  return buffer;
}

// Text for XML/HTML content and attribute values.
inline std::string escapeMarkup(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

}  // namespace animopt::detail
