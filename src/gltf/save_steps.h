// The steps of saveMemory (src/gltf/save.cpp drives them in this order), each a
// function of what the ones before it decided. Private to src/gltf.
//
//  1. planSamplers (save_plan.cpp): what each sampler becomes: unchanged, dropped,
//     or rewritten as new accessors (edits, repaired rotations, and unchanged
//     samplers rewritten bit for bit so that shared bufferViews are freed whole).
//  2. keptElements (save_buffers.cpp): which old accessors and bufferViews survive.
//  3. buildBuffer (save_buffers.cpp): the one output buffer: old views verbatim,
//     then the new times and values.
//  4. patchJson (save_json.cpp): the JSON with indices renumbered and the samplers
//     pointing at their new accessors.
//  4b. SaveOptions::compress only: compressViews (save_compress.cpp, see
//     gltf/meshopt_views.h): the views re-encoded with EXT_meshopt_compression.
//  5. container (save_json.cpp): the .gltf (+ .bin) or .glb files.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "animopt/gltf/gltf_io.h"
#include "gltf/document_impl.h"

namespace animopt::gltf {

constexpr int kFloatCode = 5126;
constexpr int kDropped = -2;  // a sampler removed with its channels

// The glTF componentType code of `type` (5120..5123, 5126).
int componentCode(ComponentType type);
// Appends componentBytes(type) bytes: value stored as `type` (the inverse of the
// spec's dequantization, clamped; exact for values that came from the same type).
void encodeComponent(float value, ComponentType type, std::vector<uint8_t>* out);

// What an edit (or a rewrite without one) writes for a sampler: keys `kept` of
// `source`, played with `interpolation`, each value stored as `stored`. The one rule
// behind both the writer and editedCurve.
struct EditedKeys {
  const Curve* source = nullptr;  // the sampler's curve or the edit's replacement (not owned)
  std::vector<uint32_t> kept;     // ascending key indices into *source
  Interpolation interpolation = Interpolation::kLinear;
  ComponentType stored = ComponentType::kFloat;
  MeshoptFilter filter = MeshoptFilter::kNone;  // on the output values (SamplerEdit::filter)
  int filter_bits = 0;
};
// For `edit` (not a drop), or with edit null every key of the sampler as it is.
EditedKeys editedKeys(const Sampler& sampler, const SamplerEdit* edit);

// An accessor the save adds: its bytes until buildBuffer moves them into the buffer.
struct NewAccessor {
  std::vector<uint8_t> bytes;
  int component_code = kFloatCode;
  bool normalized = false;
  std::string type;
  uint64_t count = 0;
  bool is_input = false;
  float min = 0, max = 0;
  // With a filter: `bytes` are the values a decoder yields, `codec` the filter's
  // output (what the vertex codec encodes), elements of filteredStride bytes.
  MeshoptFilter filter = MeshoptFilter::kNone;
  std::vector<uint8_t> codec;
  uint64_t byte_offset = 0;  // inside its bufferView (set by buildBuffer)
  int view = -1;             // index into OutputBuffer::new_views (set by buildBuffer)
};

// Step 1's result.
struct SamplerPlan {
  std::vector<NewAccessor> new_accessors;  // identical ones written once
  // Per (animation, sampler): indices into new_accessors of its (input, output),
  // {-1, -1} where it stays as it is, {kDropped, kDropped} where it goes.
  std::vector<std::vector<std::pair<int, int>>> rewritten;
  std::vector<std::vector<Interpolation>> new_interpolation;  // per (animation, sampler)
};
// Checks every edit against its sampler (kOutputFailure naming the rule broken) and
// plans every sampler.
Status planSamplers(const Document::Impl& doc, const std::vector<SamplerEdit>& edits, SamplerPlan* out);

// Step 2's result: the old accessors and bufferViews that survive.
struct KeptElements {
  std::vector<uint8_t> old_only;     // per accessor: data only the old samplers read
  std::vector<int> accessor_map;     // per old accessor: its new index, -1 dropped
  int next_accessor = 0;             // the number of old accessors kept
  std::vector<uint8_t> view_kept;    // per old bufferView
  bool any_view_dropped = false;
  uint64_t dead_bytes = 0;           // SaveStats::dead_animation_bytes
};
// From `root` (the output's JSON, still with the input's accessors and bufferViews;
// "accessors" becomes an array when it was absent or not one) and the plan.
KeptElements keptElements(const Document::Impl& doc, const SamplerPlan& plan, Json& root);

// A bufferView of new accessors.
struct NewView {
  int index = -1;  // in the output
  uint64_t offset = 0, length = 0;
  MeshoptFilter filter = MeshoptFilter::kNone;
  uint32_t filter_stride = 0;  // with a filter: its byteStride
  std::vector<uint8_t> codec;  // with a filter: the filter's output for the whole view
};

// Step 3's result: the one buffer and where each bufferView went.
struct OutputBuffer {
  std::vector<uint8_t> bin;           // with room reserved for a GLB's head (see buildBuffer)
  std::vector<int> view_map;          // per old bufferView: its new index, -1 dropped
  std::vector<uint64_t> view_offset;  // per old bufferView kept: its byteOffset in bin
  std::vector<NewView> new_views;     // after the old ones
};
// Copies the kept views (whole buffers back to back where none is dropped) and the
// new accessors' bytes (moved out of plan->new_accessors; byte_offset and view set).
// Without `compress` every new accessor goes in one view (times, then values); with
// it, one view per kind of element (times; then values by element size and filter,
// in the order they first come), each a multiple of 4 bytes long, so that each has
// one byteStride for the codec. kOutputFailure where a view exceeds its buffer or a
// file changed since loading.
Status buildBuffer(const Document::Impl& doc, const KeptElements& kept, FileFormat format, bool compress,
                   SamplerPlan* plan, OutputBuffer* out);

// Step 4: accessors, bufferViews and animations of `root` for the new layout.
// kOutputFailure where an edit would remove every channel of an animation.
Status patchJson(const Document::Impl& doc, const SamplerPlan& plan, const KeptElements& kept,
                 const OutputBuffer& buffer, Json& root);

// Step 5: the files (files[0] named `name`; a .gltf's bin as <stem>.bin) with
// *out_json_bytes the JSON text's length; bin is consumed. kOutputFailure where a
// GLB would exceed 4 GiB.
// fallback_bytes > 0: buffer 1 is the EXT_meshopt_compression fallback buffer of
// that byteLength (no uri).
Result<std::vector<OutputFile>> container(const Document::Impl& doc, Json& root, std::vector<uint8_t> bin,
                                          FileFormat format, const std::string& name, uint64_t fallback_bytes,
                                          uint64_t* out_json_bytes);

// The file name of a path ("a/b.glb" -> "b.glb").
std::string baseName(const std::string& path);

}  // namespace animopt::gltf
