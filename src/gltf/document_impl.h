// Document::Impl: the parts of a loaded file that only src/gltf sees.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "animopt/gltf/gltf_io.h"
#include "gltf/open_file.h"

namespace animopt::gltf {

using Json = nlohmann::ordered_json;

// A buffer whose bytes were let go after loading: they are a range of a file.
struct BufferSource {
  std::shared_ptr<const OpenFile> file;  // null: the bytes are in Document::Impl::buffers
  uint64_t offset = 0;
  uint64_t size = 0;
};

struct Document::Impl {
  std::string path;
  std::string base_dir;  // folder of the input: external resources are resolved there
  FileFormat format = FileFormat::kGltf;
  uint64_t file_bytes = 0;
  uint64_t json_bytes = 0;
  uint64_t animation_bytes = 0;
  std::vector<uint64_t> animation_bytes_per;  // per animation
  double curve_seconds = 0.0;                 // of the load: decoding the animation curves

  Json json;                                 // the input's document, key order kept
  // Resolved bytes of each buffer. A buffer that is a range of an input file (a
  // GLB's BIN chunk or an external .bin, loaded by loadFile) is not held: the
  // curves are decoded from the file, and the rest is read again from it when the
  // document is written (sources). The curves are the working copy of the
  // animation data. Read buffers through bufferSize / copyBufferBytes /
  // makeBuffersResident.
  std::vector<std::vector<uint8_t>> buffers;
  std::vector<BufferSource> sources;         // per buffer, or empty: every buffer in memory

  std::vector<Node> nodes;
  std::vector<Skin> skins;
  std::vector<Animation> animations;
  std::vector<double> world_matrices;        // 16 per node
  double reference_size = 1.0;
  std::string reference_basis;
  std::vector<std::string> warnings;
  // An unknown extension in use holds numbers, so it may name accessors or
  // bufferViews by index: the writer then renumbers none of them, and removes only
  // those that no number names, after the last one that stays.
  bool unknown_references = false;
  // The non-negative integers such extensions hold (the indices they might name).
  std::set<uint64_t> unknown_numbers;
  // Buffers hold bytes no bufferView needs (decoded EXT_meshopt_compression): the
  // writer copies bufferViews, never whole buffers.
  bool compact_buffers = false;
  // Per bufferView of the input: its EXT_meshopt_compression stream's bytes (0: not
  // compressed); empty for an input without the extension.
  std::vector<uint64_t> meshopt_encoded;
  // bufferViews no longer needed (their data went into a Draco stream): dropped on save.
  std::vector<uint8_t> released_views;
};

// Buffer b's bytes where it is in memory; null where it is read from its file.
const uint8_t* residentBytes(const Document::Impl& doc, size_t b);
// Size of buffer b, in memory or not.
uint64_t bufferSize(const Document::Impl& doc, size_t b);
// Copies bytes [offset, offset + length) of buffer b (within its size) to `out`;
// fails where an evicted buffer's file changed since it was loaded.
Status copyBufferBytes(const Document::Impl& doc, size_t b, uint64_t offset, uint64_t length, uint8_t* out);
// A copy of the whole of buffer b (empty where it cannot be read).
std::vector<uint8_t> bufferBytes(const Document::Impl& doc, size_t b);
// Reads every evicted buffer back into memory.
Status makeBuffersResident(Document::Impl& doc);
// Size in bytes of one component of a glTF componentType code; 0 when unknown.
uint32_t componentSize(int component_type);
// Number of components of a glTF accessor type ("SCALAR" -> 1, "VEC4" -> 4); 0 when unknown.
uint32_t componentCount(const std::string& type);

}  // namespace animopt::gltf
