// Depfiles (see depfile.h).
#include "depfile.h"

#include "animopt/gltf/files.h"
#include "animopt/gltf/gltf_io.h"

namespace animopt::cli {

std::string depfileEscape(const std::string& path) {
  std::string out;
  for (size_t i = 0; i < path.size(); ++i) {
    const char c = path[i];
    if (c == ' ' || c == '#') {
      // Backslashes right before it are doubled, then the character is escaped.
      for (size_t j = i; j > 0 && path[j - 1] == '\\'; --j) out += '\\';
      out += '\\';
    }
    if (c == '$') out += '$';
    out += c;
  }
  return out;
}

Result<std::string> depfileText(const std::vector<std::pair<std::string, std::string>>& outputs_and_inputs) {
  std::string text;
  for (const auto& [output, input] : outputs_and_inputs) {
    Result<std::vector<std::string>> referenced = gltf::referencedFiles(input);
    if (!referenced.ok()) return referenced.status();
    std::vector<std::string> files = {input};
    files.insert(files.end(), referenced->begin(), referenced->end());
    for (const std::string& path : files)
      if (path.find_first_of("\n\r") != std::string::npos || output.find_first_of("\n\r") != std::string::npos)
        return usageError("--depfile: a path with a line break cannot be written in a depfile");
    text += depfileEscape(output) + ":";
    for (const std::string& path : files) text += " \\\n  " + depfileEscape(path);
    text += "\n";
  }
  return text;
}

Status writeDepfile(const std::string& path, const std::vector<std::pair<std::string, std::string>>& outputs_and_inputs) {
  Result<std::string> text = depfileText(outputs_and_inputs);
  if (!text.ok()) return text.status();
  return gltf::writeFileAtomically(path, std::vector<uint8_t>(text->begin(), text->end()));
}

}  // namespace animopt::cli
