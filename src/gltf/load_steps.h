// The steps of loading (src/gltf/load.cpp drives them): bytes -> our GLB checks and
// JSON depth check (load_container.cpp) -> our JSON checks (load_checks.cpp) ->
// tinygltf (syntax, buffers) -> nlohmann ordered_json, the document we patch ->
// the typed, validated view (load_view.cpp). Private to src/gltf. Every failure is
// kInvalidInput (kUnsupported for a required extension) with a message naming the place.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "animopt/gltf/gltf_io.h"
#include "gltf/document_impl.h"

namespace animopt::gltf {

// The deepest nesting of arrays and objects in JSON text, stopping at limit + 1
// (nlohmann and tinygltf parse recursively: a 1,000,000-deep file would overflow
// the stack).
size_t jsonDepth(const uint8_t* text, size_t size, size_t limit);

// Finds the JSON text of a .gltf (all of data) or a .glb (its JSON chunk) and sets
// doc.format. *bin_size is SIZE_MAX without a BIN chunk, else its length, at byte
// *bin_offset of data. Checks the GLB header, chunk lengths (within the file,
// multiples of 4) and order.
Status parseContainer(const uint8_t* data, size_t size, Document::Impl& doc, const uint8_t** json_text,
                      size_t* json_size, size_t* bin_size, size_t* bin_offset);
// The same container (.gltf text, or GLB with the original chunks after the JSON
// chunk, which parseContainer checked) around new JSON text.
std::vector<uint8_t> rebuildContainer(const std::string& json, const uint8_t* data, size_t size, FileFormat format);
// A GLB of the JSON text and `length` bytes of a BIN chunk (padded with zeros).
std::vector<uint8_t> glbWithBin(const std::string& json, const uint8_t* bin, size_t length);

// bufferViews: objects with a buffer index in range, byteLength, and a byteStride
// that is a multiple of 4 in 4..252.
Status checkBufferViewsJson(const Json& root);
// No buffer or image URI holds a NUL byte.
Status checkUrisJson(const Json& root);
// Buffers: byteLength > 0; a GLB's buffer 0 within its BIN chunk; data URIs base64
// of a buffer media type holding byteLength bytes; other URIs strictly
// percent-decoded, relative, without "..", regular files inside base_dir (links
// followed) of at least byteLength bytes and at most max_file_bytes. Fills the
// canonical path and byteLength of every external file and the buffer of each.
Status checkBuffersJson(const Json& root, FileFormat format, size_t bin_size, const std::string& base_dir,
                        uint64_t max_file_bytes, std::vector<std::pair<std::string, uint64_t>>* external,
                        std::vector<size_t>* external_buffers);
// Accessors: objects; a sparse one has count, indices and values.
Status checkAccessorsJson(const Json& root);
// Every bufferView inside the bytes its buffer really has (the writer copies them all).
Status checkViewRanges(const Document::Impl& doc);
// Rewrites numbers with a fraction part of zero or an exponent (3.0, 1e9) as
// integers, as tinygltf 2.7.0 needs them; true when anything was changed.
bool integralNumbers(Json& value);

// Builds doc's typed view from doc.json and its buffers (nodes, skins, animations,
// rest pose and reference size), within options' memory limits; releases the
// curves unless options.keep_curves (see LoadOptions).
Status readDocumentView(Document::Impl& doc, const LoadOptions& options);

}  // namespace animopt::gltf
