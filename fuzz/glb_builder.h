// Builds GLB containers and small animation documents from fuzz bytes (shared by
// fuzz_load_glb and the seed-corpus generator).
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace animopt::fuzz {

inline void put32(std::vector<uint8_t>* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(uint8_t(v >> (8 * i)));
}

// A GLB: 12-byte header, JSON chunk (space-padded), BIN chunk (zero-padded; omitted
// when bin is empty and !force_bin). pad = false writes the chunks unpadded (invalid).
inline std::vector<uint8_t> makeGlb(const std::string& json, const std::vector<uint8_t>& bin, bool pad = true,
                                    bool force_bin = false) {
  std::string j = json;
  std::vector<uint8_t> b = bin;
  if (pad) {
    while (j.size() % 4) j.push_back(' ');
    while (b.size() % 4) b.push_back(0);
  }
  const bool with_bin = !b.empty() || force_bin;
  std::vector<uint8_t> out;
  put32(&out, 0x46546C67);  // "glTF"
  put32(&out, 2);
  put32(&out, uint32_t(12 + 8 + j.size() + (with_bin ? 8 + b.size() : 0)));
  put32(&out, uint32_t(j.size()));
  put32(&out, 0x4E4F534A);  // "JSON"
  out.insert(out.end(), j.begin(), j.end());
  if (with_bin) {
    put32(&out, uint32_t(b.size()));
    put32(&out, 0x004E4942);  // "BIN\0"
    out.insert(out.end(), b.begin(), b.end());
  }
  return out;
}

}  // namespace animopt::fuzz
