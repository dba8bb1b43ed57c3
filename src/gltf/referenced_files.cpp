// The files a .gltf or .glb names (see include/animopt/gltf/files.h): what a build
// system's depfile lists beside the input.
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "animopt/gltf/files.h"
#include "gltf/json_util.h"

namespace animopt::gltf {
namespace {

constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"

uint32_t readU32(const char* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

// The JSON text of a .gltf, or of a GLB's first chunk (glTF 2.0 section 4.4).
Result<std::string> jsonText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return invalidInput(path + ": cannot open: " + std::strerror(errno));
  char header[20] = {};
  in.read(header, sizeof(header));
  if (in.gcount() >= 4 && readU32(header) == kGlbMagic) {
    if (in.gcount() < 20) return invalidInput(path + ": GLB: truncated header");
    const uint32_t length = readU32(header + 12);
    std::error_code error;
    const uintmax_t size = std::filesystem::file_size(path, error);
    if (error || length > size - 20) return invalidInput(path + ": GLB: truncated JSON chunk");
    std::string text(length, '\0');
    if (!in.read(&text[0], length)) return invalidInput(path + ": GLB: truncated JSON chunk");
    return text;
  }
  std::string text(header, size_t(in.gcount()));
  text.append(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (in.bad()) return invalidInput(path + ": cannot read");
  return text;
}

}  // namespace

Result<std::vector<std::string>> referencedFiles(const std::string& path) {
  Result<std::string> text = jsonText(path);
  if (!text.ok()) return text.status();
  const Json root = Json::parse(text.value(), nullptr, false);
  if (!root.is_object()) return invalidInput(path + ": not a glTF JSON object");
  const size_t slash = path.find_last_of('/');
  const std::string folder = slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
  std::vector<std::string> files;
  auto add = [&](const std::string& name) {
    const std::string file = folder + name;
    if (std::find(files.begin(), files.end(), file) == files.end()) files.push_back(file);
  };
  for (const Json& buffer : rootArray(root, "buffers")) {
    if (!buffer.is_object() || !buffer.contains("uri") || !buffer["uri"].is_string()) continue;
    const std::string uri = buffer["uri"].get<std::string>();
    if (uri.rfind("data:", 0) == 0 || uri.find("://") != std::string::npos) continue;
    const PercentDecoded name = percentDecode(uri);
    if (name.ok() && !name.text.empty()) add(name.text);
  }
  for (const Json& image : rootArray(root, "images")) {
    if (!image.is_object() || !image.contains("uri") || !image["uri"].is_string()) continue;
    const ImagePath image_path = resolveImagePath(folder, image["uri"].get<std::string>());
    if (image_path.location == ImageLocation::kInside) add(image_path.name);
  }
  return files;
}

}  // namespace animopt::gltf
