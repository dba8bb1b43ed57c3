// The files a glTF names by URI (glTF 2.0 section 3.2, RFC 3986): percent-decoding
// of URI references, and which image file a relative URI may be read from. Shared by
// the loader (buffers), the writer (images copied beside the output) and the view
// page (images embedded). No tinygltf or JSON type appears here.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "animopt/export.h"
#include "animopt/status.h"

namespace animopt::gltf {

// What a malformed escape ('%' not followed by two hex digits) does.
enum class MalformedEscape : uint8_t {
  kRefuse,  // decoding stops there: PercentDecoded::ok() is false
  kKeep,    // the '%' and what follows are kept as they are
};

struct PercentDecoded {
  std::string text;  // the decoded bytes (with kRefuse and a bad escape: those before it)
  // Character index of the first malformed escape in the URI, npos where none.
  size_t bad_escape_at = std::string::npos;
  bool ok() const { return bad_escape_at == std::string::npos; }
};

// Percent-decoding of a URI reference: "a%20b.png" -> "a b.png", "%2F" -> "/"
// (hex digits of either case). Any other byte passes as it is. Never fails: a
// malformed escape is refused or kept per `malformed` and reported in
// bad_escape_at either way.
ANIMOPT_API PercentDecoded percentDecode(const std::string& uri, MalformedEscape malformed = MalformedEscape::kRefuse);

// Where an image URI points, seen from the folder of the file that names it.
enum class ImageLocation : uint8_t {
  kInside,    // a regular file inside the folder (also after following links): path is set
  kDataUri,   // "data:...": embedded, no file
  kRemote,    // holds "://": not a local file
  kOutside,   // empty, absolute, with a ".." part, or a link out of the folder
  kNotFound,  // inside the folder by name, but no regular file is there
};

struct ImagePath {
  ImageLocation location = ImageLocation::kNotFound;
  std::string name;  // the percent-decoded (lenient) relative name, for kOutside, kNotFound and kInside
  std::string path;  // kInside: the canonical path of the file
};

// Resolves image URI `uri` against folder `base_dir` ("" means the current folder):
// only a relative name without ".." parts that stays inside the canonical folder
// (links followed) is kInside. Reads nothing; never throws.
ANIMOPT_API ImagePath resolveImagePath(const std::string& base_dir, const std::string& uri);

// The files besides `path` itself that loading it reads or that its output carries
// along: every buffer whose URI is a relative file name (percent-decoded) and every
// image whose URI resolveImagePath finds kInside, each once, buffers first, in file
// order. Each is named as `path`'s folder (as written in `path`, "" for none) joined
// with the decoded name, so a relative `path` gives relative names (for the
// depfiles of build systems). Only the GLB header and JSON chunk, or the .gltf text,
// are read. Failures: kInvalidInput (unreadable, not a GLB or JSON object).
ANIMOPT_API Result<std::vector<std::string>> referencedFiles(const std::string& path);

}  // namespace animopt::gltf
