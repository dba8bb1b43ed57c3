// The one door to tinygltf: compiled in tinygltf_impl.cpp with hidden visibility.
// Only standard types cross it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace animopt::gltf {

struct OpenFile;

struct TinyLoadResult {
  bool ok = false;
  std::string error;    // tinygltf's error text, or the exception it threw
  std::string warning;
  std::vector<std::vector<uint8_t>> buffers;  // resolved bytes of buffers[i]
  // The external files read, by canonical path, still open; what was read of each
  // is its first bytes.
  std::vector<std::pair<std::string, std::shared_ptr<const OpenFile>>> opened;
};

// Parses `data` (a .gltf's JSON text, or a whole .glb) with tinygltf, read-only:
// images are never decoded, external files are read only from inside base_dir
// (canonical paths; nothing when base_dir is empty), up to max_file_bytes each.
// Never throws.
// expected_sizes: canonical paths of external buffers and their byteLength; a file
// longer than that is read up to byteLength (tinygltf 2.7.0 refuses longer files,
// which glTF allows).
TinyLoadResult tinyLoad(const uint8_t* data, size_t size, bool is_glb, const std::string& base_dir,
                        uint64_t max_file_bytes,
                        const std::vector<std::pair<std::string, uint64_t>>& expected_sizes = {});

}  // namespace animopt::gltf
