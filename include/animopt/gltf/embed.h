// A loaded document as one self-contained model for a web page (the view page,
// src/pipeline/view.cpp): the document as a GLB in base64 and the images it names by
// relative URI as data URIs, in one JSON object. No tinygltf or JSON type appears here.
#pragma once

#include <string>
#include <vector>

#include "animopt/export.h"
#include "animopt/gltf/gltf_io.h"
#include "animopt/status.h"

namespace animopt::gltf {

struct EmbeddedModel {
  // One JSON object, ASCII only (other characters as \u escapes, invalid UTF-8 as
  // U+FFFD), keys sorted: animation_bytes, file (the file name, no folder),
  // file_bytes, glb (base64), glb_bytes, images (URI -> data URI), label,
  // reference_size, warnings (this model's).
  std::string json;
  bool draco = false;                 // the GLB uses KHR_draco_mesh_compression
  std::vector<std::string> warnings;  // the same as in json
};

// doc written as one GLB in memory (saveMemory, no edits), and every image that GLB
// still names by a URI other than a data URI, read from the document's folder when
// resolveImagePath finds it inside; any other (remote, outside, missing, unreadable)
// becomes a 1x1 grey PNG with a warning "<label> <file>: image <i> '<uri>': <why>;
// shown grey". Deterministic (no folder appears). Failures: saveMemory's status, its
// message prefixed with the file name.
ANIMOPT_API Result<EmbeddedModel> embeddedModel(const Document& doc, const std::string& label);

// `text` as a JSON string literal, written as EmbeddedModel::json writes strings.
ANIMOPT_API std::string jsonString(const std::string& text);

}  // namespace animopt::gltf
