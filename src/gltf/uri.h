// Relative URIs of glTF buffers and images (shared by the writer and the view page).
#pragma once

#include <cctype>
#include <cstdint>
#include <string>

namespace animopt::gltf {

// Percent-decoding of a URI reference ("a%20b.png" -> "a b.png"); malformed escapes
// are kept as they are.
inline std::string uriDecode(const std::string& uri) {
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(uint8_t(uri[i + 1])) && std::isxdigit(uint8_t(uri[i + 2]))) {
      out += char(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

}  // namespace animopt::gltf
