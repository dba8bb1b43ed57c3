// The GLB container (glTF 2.0 section 4: header, JSON chunk, BIN chunk) as the
// loader reads it and rebuilds it for tinygltf (see load_steps.h).
#include <algorithm>
#include <cstring>

#include "gltf/load_steps.h"

namespace animopt::gltf {
namespace {

constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A;
constexpr uint32_t kChunkBin = 0x004E4942;

uint32_t readU32(const uint8_t* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

}  // namespace

// The deepest nesting of arrays and objects, stopping at limit + 1 (nlohmann and
// tinygltf parse recursively: a 1,000,000-deep file would overflow the stack).
size_t jsonDepth(const uint8_t* text, size_t size, size_t limit) {
  size_t depth = 0, deepest = 0;
  bool in_string = false;
  for (size_t i = 0; i < size; ++i) {
    const uint8_t c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
      if (deepest > limit) return deepest;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

Status parseContainer(const uint8_t* data, size_t size, Document::Impl& doc, const uint8_t** json_text,
                      size_t* json_size, size_t* bin_size, size_t* bin_offset) {
  *bin_size = SIZE_MAX;  // no BIN chunk
  const bool is_glb = size >= 4 && readU32(data) == kGlbMagic;
  doc.format = is_glb ? FileFormat::kGlb : FileFormat::kGltf;
  if (!is_glb) {
    *json_text = data;
    *json_size = size;
    return Status();
  }
  if (size < 20) return invalidInput("GLB: truncated header (" + std::to_string(size) + " bytes)");
  const uint32_t version = readU32(data + 4), length = readU32(data + 8);
  if (version != 2) return invalidInput("GLB: version " + std::to_string(version) + " is not 2");
  if (length != size)
    return invalidInput("GLB: header length " + std::to_string(length) + " differs from the file size " +
                        std::to_string(size));
  size_t at = 12;
  bool has_bin = false;
  for (int chunk = 0; at < size; ++chunk) {
    if (size - at < 8) return invalidInput("GLB: truncated chunk header at byte " + std::to_string(at));
    const uint32_t chunk_length = readU32(data + at), chunk_type = readU32(data + at + 4);
    if (chunk_length > size - at - 8)
      return invalidInput("GLB: chunk " + std::to_string(chunk) + " of " + std::to_string(chunk_length) +
                          " bytes at byte " + std::to_string(at) + " runs past the end of the file");
    if (chunk_length % 4 != 0)
      return invalidInput("GLB: chunk " + std::to_string(chunk) + " length " + std::to_string(chunk_length) +
                          " is not a multiple of 4");
    if (chunk == 0) {
      if (chunk_type != kChunkJson) return invalidInput("GLB: the first chunk is not JSON");
      *json_text = data + at + 8;
      *json_size = chunk_length;
    } else if (chunk == 1 && chunk_type == kChunkBin) {
      has_bin = true;
      *bin_size = chunk_length;
      *bin_offset = at + 8;
    } else if (chunk_type == kChunkJson || chunk_type == kChunkBin) {
      return invalidInput("GLB: unexpected chunk " + std::to_string(chunk));
    }
    at += 8 + size_t(chunk_length);
  }
  if (!*json_text) return invalidInput("GLB: no JSON chunk");
  (void)has_bin;
  return Status();
}

// A GLB's header and JSON chunk (padded with spaces) for `json`, followed by `tail`
// bytes of zeros for the caller's chunks: out.data() + *tail_at.
static std::vector<uint8_t> glbHead(const std::string& json, size_t tail, size_t* tail_at) {
  const size_t padded = (json.size() + 3) & ~size_t(3);
  std::vector<uint8_t> out(20 + padded + tail, 0);
  std::memcpy(out.data() + 20, json.data(), json.size());
  std::memset(out.data() + 20 + json.size(), ' ', padded - json.size());
  const uint32_t header[5] = {kGlbMagic, 2, uint32_t(out.size()), uint32_t(padded), kChunkJson};
  std::memcpy(out.data(), header, sizeof header);
  *tail_at = 20 + padded;
  return out;
}

// The same container (.gltf text, or GLB with the original BIN chunk) around new JSON text.
std::vector<uint8_t> rebuildContainer(const std::string& json, const uint8_t* data, size_t size, FileFormat format) {
  if (format == FileFormat::kGltf) return std::vector<uint8_t>(json.begin(), json.end());
  // Chunks after the JSON chunk, as they are (parseContainer checked their lengths).
  const size_t rest = 12 + 8 + size_t(readU32(data + 12));
  size_t at = 0;
  std::vector<uint8_t> out = glbHead(json, size - rest, &at);
  if (size > rest) std::memcpy(out.data() + at, data + rest, size - rest);
  return out;
}

// A GLB of the JSON text and `length` bytes of a BIN chunk (padded with zeros).
std::vector<uint8_t> glbWithBin(const std::string& json, const uint8_t* bin, size_t length) {
  const size_t bin_padded = (length + 3) & ~size_t(3);
  size_t at = 0;
  std::vector<uint8_t> out = glbHead(json, 8 + bin_padded, &at);
  const uint32_t bin_header[2] = {uint32_t(bin_padded), kChunkBin};
  std::memcpy(out.data() + at, bin_header, sizeof bin_header);
  std::memcpy(out.data() + at + 8, bin, length);
  return out;
}

}  // namespace animopt::gltf
