// Percent-decoding and image path resolution (see include/animopt/gltf/files.h).
#include "animopt/gltf/files.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace animopt::gltf {

PercentDecoded percentDecode(const std::string& uri, MalformedEscape malformed) {
  PercentDecoded out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] != '%') {
      out.text += uri[i];
      continue;
    }
    if (i + 2 >= uri.size() || !std::isxdigit(uint8_t(uri[i + 1])) || !std::isxdigit(uint8_t(uri[i + 2]))) {
      if (out.ok()) out.bad_escape_at = i;
      if (malformed == MalformedEscape::kRefuse) return out;
      out.text += uri[i];
      continue;
    }
    out.text += char(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
    i += 2;
  }
  return out;
}

ImagePath resolveImagePath(const std::string& base_dir, const std::string& uri) {
  namespace fs = std::filesystem;
  ImagePath out;
  if (uri.rfind("data:", 0) == 0) {
    out.location = ImageLocation::kDataUri;
    return out;
  }
  if (uri.find("://") != std::string::npos) {
    out.location = ImageLocation::kRemote;
    return out;
  }
  out.name = percentDecode(uri, MalformedEscape::kKeep).text;
  const fs::path relative(out.name);
  if (out.name.empty() || relative.is_absolute() ||
      std::any_of(relative.begin(), relative.end(), [](const fs::path& part) { return part == ".."; })) {
    out.location = ImageLocation::kOutside;
    return out;
  }
  std::error_code error;
  const fs::path in_dir = fs::weakly_canonical(base_dir.empty() ? fs::path(".") : fs::path(base_dir), error);
  const fs::path source = fs::weakly_canonical(in_dir / relative, error);
  if (error || !fs::is_regular_file(source, error)) {
    out.location = ImageLocation::kNotFound;
    return out;
  }
  const std::string source_text = source.string(), base_text = in_dir.string() + "/";
  if (source_text.compare(0, base_text.size(), base_text) != 0) {
    out.location = ImageLocation::kOutside;  // a link out of the folder
    return out;
  }
  out.location = ImageLocation::kInside;
  out.path = source_text;
  return out;
}

}  // namespace animopt::gltf
