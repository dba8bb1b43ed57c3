// EXT_meshopt_compression encoding, the writer's side (src/gltf/meshopt_encode.cpp;
// the decoder is gltf/meshopt.h). Private to src/gltf.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "animopt/gltf/gltf_io.h"
#include "animopt/status.h"
#include "gltf/document_impl.h"

namespace animopt::gltf {

// The extension's modes (README "JSON schema updates").
enum class MeshoptMode : uint8_t { kAttributes, kTriangles, kIndices };
const char* meshoptModeName(MeshoptMode mode);
const char* meshoptFilterName(MeshoptFilter filter);

// The codec streams of `count` elements of `stride` bytes at `data` (ATTRIBUTES:
// stride a multiple of 4, at most 256; TRIANGLES: count a multiple of 3, stride 2
// or 4; INDICES: stride 2 or 4). Each is decoded again and compared with `data`: an
// encoding that does not give back the same bytes (or that the encoder refuses) is
// returned empty, so a caller keeps the view plain. Deterministic.
std::vector<uint8_t> encodeMeshoptStream(const uint8_t* data, size_t count, size_t stride, MeshoptMode mode);

// A filtered output accessor: `codec` the filter's output (what the vertex codec
// encodes), `decoded` what a decoder's filter gives back from it (what the
// accessor reads: SHORT for kQuaternion, FLOAT for kExponential), both
// value_count / components elements of byteStride() bytes.
struct FilteredBytes {
  std::vector<uint8_t> codec;
  std::vector<uint8_t> decoded;
};
FilteredBytes filterMeshopt(const float* values, size_t value_count, uint32_t components, MeshoptFilter filter,
                            int bits);
// The byteStride of one element with `filter` (kQuaternion 8, kExponential
// 4 * components).
uint32_t filteredStride(MeshoptFilter filter, uint32_t components);

// The ATTRIBUTES byteStride the writer uses for elements of `element_bytes`: itself
// where a multiple of 4 (at most 256), else lcm(element_bytes, 4) where that divides
// `length` and is at most 256, else 4 where 4 divides `length`; 0: no valid stride.
uint32_t attributeStride(uint64_t element_bytes, uint64_t length);

// The save's compress step, after patchJson (root holds the output's bufferViews,
// all in buffer 0 = `bin`). Every view worth it (its stream plus the JSON it adds
// smaller than its bytes) is re-encoded: mode from its use (indices only:
// TRIANGLES or INDICES; else ATTRIBUTES), filter from `view_filters` (per output
// view: a filtered view's codec bytes, else empty), its data moved to the fallback
// buffer (index 1, no uri) and its stream to *out_bin. Images, Draco streams and
// views that no stride fits stay plain. extensionsUsed and extensionsRequired get
// the name. Returns the fallback buffer's byteLength (0: nothing compressed, root and
// bin untouched, *out_bin empty). *out_split: the views by kind.
struct FilteredView {
  MeshoptFilter filter = MeshoptFilter::kNone;
  uint32_t stride = 0;
  std::vector<uint8_t> codec;  // the filter's output for the whole view
};
uint64_t compressViews(Json& root, const std::vector<uint8_t>& bin, const std::vector<FilteredView>& view_filters,
                       std::vector<uint8_t>* out_bin, CompressedSplit* out_split);

// The split of a document's views (see CompressedSplit), with encoded_bytes per
// view (0: stored plain, its byteLength counts).
CompressedSplit compressedSplitOf(const Json& root, const std::vector<uint64_t>& encoded_bytes);

}  // namespace animopt::gltf
