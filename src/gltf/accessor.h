// Bounds-checked accessor reading (glTF 2.0 section 3.6): our own checks, not tinygltf's.
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "animopt/status.h"
#include "gltf/document_impl.h"

namespace animopt::gltf {

// What an animation accessor may be.
enum class AccessorRule : uint8_t {
  kTimes,        // SCALAR FLOAT
  kVec3Float,    // VEC3 FLOAT (translation, scale)
  kRotation,     // VEC4 FLOAT or normalized BYTE/UNSIGNED_BYTE/SHORT/UNSIGNED_SHORT
  kWeights,      // SCALAR, same component types as kRotation
};

struct AccessorData {
  uint64_t count = 0;            // elements
  uint32_t components = 0;       // per element
  ComponentType component = ComponentType::kFloat;
  std::vector<float> values;     // count * components, dequantized per the spec
};

// One component as a float: normalized integers dequantized per the glTF spec.
float decodeComponent(const uint8_t* p, int component_type);

// Reads accessor `index` of doc under `rule`: checks the index, type, component
// type, normalized flag, bufferView and byte ranges, stride, alignment, sparse
// storage, finiteness of every value, and the decoded size against max_bytes.
// `place` prefixes messages ("animation 0 'Walk', sampler 3 output").
Status readAccessor(const Document::Impl& doc, int index, AccessorRule rule, uint64_t max_bytes,
                    const std::string& place, AccessorData* out);

// Bytes of one element of an accessor of this JSON description (no stride padding).
uint64_t accessorElementBytes(const Json& accessor);

// Bytes of the accessors that animation samplers reference (count x element size),
// each accessor counted once: per animation, and over the document in *out_total.
std::vector<uint64_t> animationAccessorBytes(const Json& root, uint64_t* out_total);

// The size split of a document's JSON (see SizeSplit), for a file of file_bytes
// whose JSON text is json_bytes long.
SizeSplit sizeSplitOf(const Json& root, uint64_t json_bytes, uint64_t file_bytes);

// The JSON text the animations take (docs/bytes.md, "Measures"): the byte length of each
// object below written compactly (Json::dump() without indentation), plus 1 byte each for
// the comma that separates it from the next: every object of "animations" in full, the
// accessors only animation samplers use (none of forEachMeshAccessorRef's, nor a number in
// *unknown_numbers when that is not null), and the bufferViews whose every accessor (sparse
// parts included) is such an accessor and that nothing else names (images, Draco, an
// unknown number). Never fails: malformed entries count as written.
uint64_t animationJsonBytes(const Json& root, const std::set<uint64_t>* unknown_numbers);

}  // namespace animopt::gltf
