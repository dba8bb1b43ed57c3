// tinygltf's implementation, compiled once with -fvisibility=hidden (see CMakeLists.txt).
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include <sys/stat.h>

#include <climits>
#include <cstdlib>
#include <memory>

#include "gltf/open_file.h"
#include "gltf/tinygltf_bridge.h"

namespace animopt::gltf {
namespace {

struct FsContext {
  std::string base_dir;  // canonical, without trailing slash; empty: no file access
  uint64_t max_file_bytes = 0;
  const std::vector<std::pair<std::string, uint64_t>>* expected_sizes = nullptr;
  std::vector<std::pair<std::string, std::shared_ptr<const OpenFile>>> opened;
};

// The canonical path of `path` when it names a regular file inside the base folder.
bool confinedPath(const std::string& path, const FsContext& context, std::string* out) {
  if (context.base_dir.empty()) return false;
  char resolved[PATH_MAX];
  if (!realpath(path.c_str(), resolved)) return false;
  std::string canonical(resolved);
  const std::string& base = context.base_dir;
  const bool inside = canonical.size() > base.size() && canonical.compare(0, base.size(), base) == 0 &&
                      (base == "/" || canonical[base.size()] == '/');
  if (!inside) return false;
  struct stat info;
  if (stat(canonical.c_str(), &info) != 0 || !S_ISREG(info.st_mode)) return false;
  *out = canonical;
  return true;
}

bool fileExists(const std::string& path, void* user) {
  std::string canonical;
  return confinedPath(path, *static_cast<FsContext*>(user), &canonical);
}

std::string expandFilePath(const std::string& path, void*) { return path; }

bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  FsContext& context = *static_cast<FsContext*>(user);
  std::string canonical;
  if (!confinedPath(path, context, &canonical)) {
    if (err) *err = "not a file inside the input's folder";
    return false;
  }
  auto file = std::make_shared<OpenFile>();
  if (!file->open(canonical)) return false;
  if (file->size > context.max_file_bytes) {
    if (err) *err = "file larger than the limit";
    return false;
  }
  uint64_t bytes = file->size;
  if (context.expected_sizes)
    for (const auto& [path_of, expected] : *context.expected_sizes)
      if (path_of == canonical && expected < bytes) bytes = expected;
  out->resize(size_t(bytes));
  if (!file->read(0, bytes, out->data())) return false;
  context.opened.emplace_back(canonical, std::move(file));
  return true;
}

bool writeWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err = "writing is disabled";
  return false;
}

// Images are passed through as bytes; never decoded.
bool skipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

bool refuseImageWrite(const std::string*, const std::string*, const tinygltf::Image*, bool, std::string*, void*) {
  return false;
}

}  // namespace

TinyLoadResult tinyLoad(const uint8_t* data, size_t size, bool is_glb, const std::string& base_dir,
                        uint64_t max_file_bytes, const std::vector<std::pair<std::string, uint64_t>>& expected_sizes) {
  TinyLoadResult result;
  if (size > UINT_MAX) {
    result.error = "file larger than 4 GiB";
    return result;
  }
  FsContext context;
  context.max_file_bytes = max_file_bytes;
  context.expected_sizes = &expected_sizes;
  if (!base_dir.empty()) {
    char resolved[PATH_MAX];
    if (realpath(base_dir.c_str(), resolved)) context.base_dir = resolved;
  }
  try {
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(&skipImage, nullptr);
    loader.SetImageWriter(&refuseImageWrite, nullptr);
    tinygltf::FsCallbacks callbacks{&fileExists, &expandFilePath, &readWholeFile, &writeWholeFile, &context};
    loader.SetFsCallbacks(callbacks);
    tinygltf::Model model;
    const std::string dir = context.base_dir.empty() ? std::string("/nonexistent-animopt-dir") : context.base_dir;
    const bool ok = is_glb ? loader.LoadBinaryFromMemory(&model, &result.error, &result.warning, data,
                                                   static_cast<unsigned int>(size), dir)
                     : loader.LoadASCIIFromString(&model, &result.error, &result.warning,
                                                  reinterpret_cast<const char*>(data),
                                                  static_cast<unsigned int>(size), dir);
    // tinygltf 2.7.0 writes errors for some valid files and loads on: a channel
    // without target.node (KHR_animation_pointer) and a skin without
    // inverseBindMatrices (optional in glTF 2.0, section 5.28). animopt reads those
    // itself from the JSON, so these lines are not failures; any other text is.
    static const char* const kBenign[] = {"'node' property is missing.", "`node` field is missing in animation.channels.target",
                                          "'inverseBindMatrices' property is missing in Skin."};
    std::string remaining;
    size_t start = 0;
    while (start < result.error.size()) {
      size_t end = result.error.find('\n', start);
      if (end == std::string::npos) end = result.error.size();
      const std::string line = result.error.substr(start, end - start);
      bool benign = line.empty();
      for (const char* text : kBenign) benign = benign || line == text;
      if (!benign) remaining += line + "\n";
      start = end + 1;
    }
    result.error = remaining;
    result.ok = ok && result.error.empty();
    if (result.ok) {
      result.buffers.reserve(model.buffers.size());
      for (tinygltf::Buffer& buffer : model.buffers) result.buffers.push_back(std::move(buffer.data));
      result.opened = std::move(context.opened);
    }
  } catch (const std::exception& e) {
    result.ok = false;
    result.error = std::string("tinygltf failed: ") + e.what();
  } catch (...) {
    result.ok = false;
    result.error = "tinygltf failed with an unknown exception";
  }
  return result;
}

}  // namespace animopt::gltf
