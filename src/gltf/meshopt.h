// EXT_meshopt_compression: decoded on load, so the rest of animopt sees a plain file.
#pragma once

#include <cstdint>

#include "animopt/status.h"
#include "gltf/document_impl.h"

namespace animopt::gltf {

// True when the document's extensionsUsed names EXT_meshopt_compression.
bool usesMeshopt(const Json& root);

// A copy of root for tinygltf, whose 2.7.0 cannot load fallback buffers (no uri, no
// data): each becomes a 1-byte data URI. The bufferViews that point into them are
// never read by tinygltf.
Json withLoadableFallbacks(const Json& root);

// Decodes every bufferView carrying EXT_meshopt_compression (meshoptimizer's
// decoders, then its OCTAHEDRAL / QUATERNION / EXPONENTIAL filters) into one new
// buffer, points the views at it and drops the extension from the document (the
// output is written uncompressed). Checks every range first; kInvalidInput names
// the bufferView on failure.
Status decodeMeshopt(Document::Impl& doc, uint64_t max_decoded_bytes);

}  // namespace animopt::gltf
