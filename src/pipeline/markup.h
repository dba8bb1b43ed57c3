// Small text helpers of the SVG and HTML views (pipeline only).
#pragma once

#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <string>

#include "animopt/curve.h"
#include "animopt/gltf/gltf_io.h"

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

// "512 B", "1.5 KiB", "2.25 MiB".
inline std::string bytesText(uint64_t bytes) {
  char buffer[64];
  if (bytes < 1024) std::snprintf(buffer, sizeof buffer, "%" PRIu64 " B", bytes);
  else if (bytes < 1024 * 1024) std::snprintf(buffer, sizeof buffer, "%.1f KiB", double(bytes) / 1024.0);
  else std::snprintf(buffer, sizeof buffer, "%.2f MiB", double(bytes) / (1024.0 * 1024.0));
  return buffer;
}

// The glTF name of an output component type: "FLOAT", "SHORT", ...
inline const char* componentName(gltf::ComponentType type) {
  switch (type) {
    case gltf::ComponentType::kFloat: return "FLOAT";
    case gltf::ComponentType::kByte: return "BYTE";
    case gltf::ComponentType::kUnsignedByte: return "UNSIGNED_BYTE";
    case gltf::ComponentType::kShort: return "SHORT";
    case gltf::ComponentType::kUnsignedShort: return "UNSIGNED_SHORT";
  }
  return "?";
}

constexpr double kDegreesPerRadian = 57.29577951308232;

// An error in the path's display units: degrees for rotation, else as stored.
inline double displayError(Path path, double value) { return path == Path::kRotation ? value * kDegreesPerRadian : value; }
inline const char* displayUnit(Path path) {
  switch (path) {
    case Path::kRotation: return "deg";
    case Path::kTranslation: return "units";
    case Path::kScale: return "factor";
    case Path::kWeights: return "weight";
  }
  return "";
}

}  // namespace animopt::detail
