// Strict reading of glTF JSON fields: every failure names the place.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

#include "animopt/status.h"
#include "gltf/document_impl.h"

namespace animopt::gltf {

// "animation 2 'Walk'" style names for messages.
inline std::string namedPlace(const char* kind, size_t index, const Json& object) {
  std::string place = std::string(kind) + " " + std::to_string(index);
  if (object.is_object()) {
    auto it = object.find("name");
    if (it != object.end() && it->is_string()) place += " '" + it->get<std::string>() + "'";
  }
  return place;
}

// The array `key` of the document root, or an empty array when absent.
inline const Json& rootArray(const Json& root, const char* key) {
  static const Json kEmpty = Json::array();
  auto it = root.find(key);
  return (it != root.end() && it->is_array()) ? *it : kEmpty;
}

// A non-negative integer, also when written with a fraction part of zero (3.0, 1e9).
inline bool asUnsigned(const Json& value, uint64_t* out) {
  if (value.is_number_unsigned()) {
    *out = value.get<uint64_t>();
    return true;
  }
  if (!value.is_number_float()) return false;
  const double x = value.get<double>();
  if (!(std::isfinite(x) && x >= 0 && x < 9.0e15 && std::floor(x) == x)) return false;
  *out = uint64_t(x);
  return true;
}

// Reads an unsigned integer field. Absent: *out unchanged and ok (unless required).
inline Status readUnsigned(const Json& object, const char* key, bool required, uint64_t* out,
                           const std::string& place) {
  auto it = object.find(key);
  if (it == object.end()) {
    if (required) return invalidInput(place + ": '" + key + "' is missing");
    return Status();
  }
  if (asUnsigned(*it, out)) return Status();
  if (it->is_number_integer()) return invalidInput(place + ": '" + key + "' is negative");
  return invalidInput(place + ": '" + key + "' is not a non-negative integer");
}

// Reads an index field that must be < limit.
inline Status readIndex(const Json& object, const char* key, bool required, size_t limit, int* out,
                        const std::string& place, const char* what) {
  uint64_t value = 0;
  auto it = object.find(key);
  if (it == object.end()) {
    if (required) return invalidInput(place + ": '" + key + "' is missing");
    return Status();
  }
  if (it->is_number_integer() && !it->is_number_unsigned() && it->get<int64_t>() < 0)
    return invalidInput(place + ": " + what + " index " + std::to_string(it->get<int64_t>()) + " is negative");
  ANIMOPT_RETURN_IF_ERROR(readUnsigned(object, key, required, &value, place));
  if (value >= limit)
    return invalidInput(place + ": " + what + " index " + std::to_string(value) + " out of range (" +
                        std::to_string(limit) + " " + what + "s)");
  *out = int(value);
  return Status();
}

}  // namespace animopt::gltf
