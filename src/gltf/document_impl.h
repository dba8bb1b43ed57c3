// Document::Impl: the parts of a loaded file that only src/gltf sees.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "animopt/gltf/gltf_io.h"

namespace animopt::gltf {

using Json = nlohmann::ordered_json;

struct Document::Impl {
  std::string path;
  std::string base_dir;  // folder of the input: external resources are resolved there
  FileFormat format = FileFormat::kGltf;
  uint64_t file_bytes = 0;
  uint64_t json_bytes = 0;
  uint64_t animation_bytes = 0;
  std::vector<uint64_t> animation_bytes_per;  // per animation

  Json json;                                 // the input's document, key order kept
  std::vector<std::vector<uint8_t>> buffers; // resolved bytes of each buffer

  std::vector<Node> nodes;
  std::vector<Skin> skins;
  std::vector<Animation> animations;
  std::vector<double> world_matrices;        // 16 per node
  double reference_size = 1.0;
  std::string reference_basis;
  std::vector<std::string> warnings;
  // Some extension in use may reference accessors or bufferViews in ways we do not
  // know: the writer then renumbers nothing and removes nothing.
  bool unknown_references = false;
  // Buffers hold bytes no bufferView needs (decoded EXT_meshopt_compression): the
  // writer copies bufferViews, never whole buffers.
  bool compact_buffers = false;
  // bufferViews no longer needed (their data went into a Draco stream): dropped on save.
  std::vector<uint8_t> released_views;
};

// Size in bytes of one component of a glTF componentType code; 0 when unknown.
uint32_t componentSize(int component_type);
// Number of components of a glTF accessor type ("SCALAR" -> 1, "VEC4" -> 4); 0 when unknown.
uint32_t componentCount(const std::string& type);

}  // namespace animopt::gltf
