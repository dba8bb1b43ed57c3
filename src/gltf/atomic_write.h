// Writing files whole or not at all: each to a temporary file beside its target,
// then renamed over it (see saveFile and writeFileAtomically). Private to src/gltf.
#pragma once

#include <string>
#include <vector>

#include "animopt/status.h"

namespace animopt::gltf {

// A written temporary file beside its target, renamed over it at commit.
struct Staged {
  std::string temp, target;
  int slot = -1;  // its slot for removeTemporaryFiles(), -1 none
};

// Writes bytes to a new temporary file beside path ("<path>.animopt-XXXXXX", mode
// 0644) and appends it to *staged. kOutputFailure naming path where it cannot be
// created or written (the temporary file is then in *staged: discard it).
Status stage(const std::string& path, const std::vector<uint8_t>& bytes, std::vector<Staged>* staged);

// Renames every staged file over its target in order, with SIGINT, SIGTERM, SIGHUP
// and SIGQUIT held back meanwhile; on a failed rename the rest are removed
// (kOutputFailure naming the target). *staged is empty afterwards.
Status commit(std::vector<Staged>* staged);

// Removes every staged temporary file; *staged is empty afterwards.
void discard(std::vector<Staged>* staged);

}  // namespace animopt::gltf
