// Checks of the parts of a document that animopt passes through without reading
// them: the asset's version, every index of the core schema (and of the extensions
// animopt knows that hold indices), and the rules on scenes and skins that need the
// node hierarchy. The Khronos glTF-Validator is the reference: each check refuses
// only what it reports as an error.
#pragma once

#include <vector>

#include "animopt/status.h"
#include "gltf/document_impl.h"

namespace animopt::gltf {

// glTF 2.0 section 3.2 (asset): 'asset' and 'asset.version' are required, versions
// are "<major>.<minor>". A major version other than 2, or a minVersion above 2.0
// (this loader implements 2.0), is unsupported; any other fault is invalid input.
Status checkAsset(const Json& root);

// Every known index property holds a non-negative integer below the size of the
// array it points into.
Status checkReferences(const Json& root);

// With the hierarchy known (nodes[].parent, skins' joints checked): a scene lists
// each node once, and only root nodes; a skin lists each joint once, its skeleton
// is an ancestor (or itself) of every joint, and without one the joints share a
// root; inverseBindMatrices is a MAT4 FLOAT accessor with at least one element a
// joint.
Status checkScenesAndSkins(const Json& root, const std::vector<Node>& nodes);

// The character position of a NUL byte in a URI, raw or as %00; npos when none.
size_t nulByteAt(const std::string& uri);

}  // namespace animopt::gltf
