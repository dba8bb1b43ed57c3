// What the CLI tells build systems: depfiles (optimize --depfile).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "animopt/status.h"

namespace animopt::cli {

// A path as Make and Ninja read it in a depfile: ' ' -> "\ ", '#' -> "\#", '$' ->
// "$$", and the backslashes before a space or '#' doubled (GCC's -MD rules).
std::string depfileEscape(const std::string& path);

// One rule per (output, input) pair, "OUTPUT: INPUT FILES...", the files being
// `input` and gltf::referencedFiles(input), one a line with "\" continuations.
// kInvalidInput when an input cannot be read; kUsage for a path with a newline
// (which no depfile can hold).
Result<std::string> depfileText(const std::vector<std::pair<std::string, std::string>>& outputs_and_inputs);

// depfileText written to `path` atomically (a temporary file renamed over it).
Status writeDepfile(const std::string& path, const std::vector<std::pair<std::string, std::string>>& outputs_and_inputs);

}  // namespace animopt::cli
