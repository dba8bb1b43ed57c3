// JSON checks the loader makes before tinygltf sees the document (which reports
// these without naming the place, or not at all), and after the buffers are read
// (see load_steps.h).
#include <sys/stat.h>

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>

#include "animopt/gltf/files.h"
#include "gltf/json_util.h"
#include "gltf/load_steps.h"
#include "gltf/references.h"

namespace animopt::gltf {

// What tinygltf would refuse with a message naming no place: checked first.
Status checkBufferViewsJson(const Json& root) {
  const Json& views = rootArray(root, "bufferViews");
  const size_t buffers = rootArray(root, "buffers").size();
  for (size_t v = 0; v < views.size(); ++v) {
    const std::string place = "bufferView " + std::to_string(v);
    if (!views[v].is_object()) return invalidInput(place + ": not an object");
    int buffer = -1;
    uint64_t stride = 0, value = 0;
    ANIMOPT_RETURN_IF_ERROR(readIndex(views[v], "buffer", true, buffers, &buffer, place, "buffer"));
    ANIMOPT_RETURN_IF_ERROR(readUnsigned(views[v], "byteOffset", false, &value, place));
    ANIMOPT_RETURN_IF_ERROR(readUnsigned(views[v], "byteLength", true, &value, place));
    ANIMOPT_RETURN_IF_ERROR(readUnsigned(views[v], "byteStride", false, &stride, place));
    if (views[v].contains("byteStride") && (stride < 4 || stride > 252 || stride % 4 != 0))
      return invalidInput(place + ": byteStride " + std::to_string(stride) + " is not a multiple of 4 in 4..252");
  }
  return Status();
}

static std::string shortUri(const std::string& uri) { return uri.size() > 240 ? uri.substr(0, 237) + "..." : uri; }

// A NUL byte in a buffer's or an image's URI names no file, and where the name is
// used it cuts it short (so that "a.bin%00b" would read a.bin).
Status checkUrisJson(const Json& root) {
  for (const auto& [kind, key] : {std::pair<const char*, const char*>{"buffer", "buffers"}, {"image", "images"}}) {
    const Json& list = rootArray(root, key);
    for (size_t i = 0; i < list.size(); ++i) {
      auto uri = list[i].find("uri");
      if (uri == list[i].end() || !uri->is_string()) continue;
      if (const size_t at = nulByteAt(uri->get<std::string>()); at != std::string::npos)
        return invalidInput(std::string(kind) + " " + std::to_string(i) + ": URI holds a NUL byte at character " +
                            std::to_string(at));
    }
  }
  return Status();
}

// Buffers checked before tinygltf, which reports these without naming the buffer
// (or with the whole data URI in the message). Fills the expected size of every
// external file: a longer file is valid, and only byteLength bytes of it are read.
Status checkBuffersJson(const Json& root, FileFormat format, size_t bin_size, const std::string& base_dir,
                        uint64_t max_file_bytes, std::vector<std::pair<std::string, uint64_t>>* external,
                        std::vector<size_t>* external_buffers) {
  const Json& buffers = rootArray(root, "buffers");
  for (size_t b = 0; b < buffers.size(); ++b) {
    const Json& buffer = buffers[b];
    const std::string place = "buffer " + std::to_string(b);
    if (!buffer.is_object()) return invalidInput(place + ": not an object");
    uint64_t length = 0;
    ANIMOPT_RETURN_IF_ERROR(readUnsigned(buffer, "byteLength", true, &length, place));
    if (length == 0) return invalidInput(place + ": byteLength is 0");
    auto uri_it = buffer.find("uri");
    if (uri_it == buffer.end()) {
      // An EXT_meshopt_compression fallback buffer ("fallback": true) has no data.
      const Json* meshopt = buffer.contains("extensions") && buffer["extensions"].is_object() &&
                                    buffer["extensions"].contains("EXT_meshopt_compression")
                                ? &buffer["extensions"]["EXT_meshopt_compression"]
                                : nullptr;
      if (meshopt && meshopt->is_object() && meshopt->contains("fallback") && (*meshopt)["fallback"] == true) continue;
      if (format != FileFormat::kGlb || b != 0) return invalidInput(place + ": 'uri' is missing");
      if (bin_size == SIZE_MAX) return invalidInput(place + ": the GLB has no BIN chunk");
      if (length > bin_size)
        return invalidInput(place + ": byteLength " + std::to_string(length) + " exceeds the GLB BIN chunk (" +
                            std::to_string(bin_size) + " bytes)");
      continue;
    }
    if (!uri_it->is_string()) return invalidInput(place + ": 'uri' is not a string");
    const std::string uri = uri_it->get<std::string>();
    if (uri.rfind("data:", 0) == 0) {
      const size_t comma = uri.find(',');
      if (comma == std::string::npos) return invalidInput(place + ": data URI has no ',' before its data");
      const std::string header = uri.substr(5, comma - 5);
      const std::string base64 = ";base64";
      if (header.size() < base64.size() || header.compare(header.size() - base64.size(), base64.size(), base64) != 0)
        return invalidInput(place + ": data URI is not base64");
      const std::string mime = header.substr(0, header.size() - base64.size());
      if (mime != "application/octet-stream" && mime != "application/gltf-buffer")
        return invalidInput(place + ": data URI media type '" + mime +
                            "' is not application/octet-stream or application/gltf-buffer");
      size_t payload = 0, padding = 0;
      for (size_t i = comma + 1; i < uri.size(); ++i) {
        const char c = uri[i];
        if (c == '=') { ++padding; continue; }
        if (padding || !(std::isalnum(uint8_t(c)) || c == '+' || c == '/'))
          return invalidInput(place + ": data URI is not valid base64 (character " + std::to_string(i - comma - 1) + ")");
        ++payload;
      }
      const uint64_t decoded = uint64_t(payload) * 3 / 4;
      if (decoded < length)
        return invalidInput(place + ": data URI holds " + std::to_string(decoded) + " bytes where byteLength is " +
                            std::to_string(length));
      continue;
    }
    const PercentDecoded decoded = percentDecode(uri, MalformedEscape::kRefuse);
    if (!decoded.ok())
      return invalidInput(place + ": URI '" + shortUri(uri) + "' has a bad percent escape at character " +
                          std::to_string(decoded.bad_escape_at));
    const std::string& name = decoded.text;
    if (name.empty()) return invalidInput(place + ": 'uri' is empty");
    if (name[0] == '/' || uri.find("://") != std::string::npos || (name.size() > 1 && name[1] == ':'))
      return invalidInput(place + ": URI '" + shortUri(uri) + "' is absolute: only files beside the input are read");
    for (size_t start = 0; start <= name.size();) {
      size_t end = name.find('/', start);
      if (end == std::string::npos) end = name.size();
      if (name.compare(start, end - start, "..") == 0 && end - start == 2)
        return invalidInput(place + ": URI '" + shortUri(uri) + "' leaves the input's folder");
      start = end + 1;
    }
    if (base_dir.empty()) return invalidInput(place + ": external file '" + shortUri(name) + "' with no folder to read it from");
    const std::string path = base_dir + "/" + name;
    struct stat info;
    if (stat(path.c_str(), &info) != 0) return invalidInput(place + ": '" + shortUri(name) + "' not found beside the input");
    if (S_ISDIR(info.st_mode)) return invalidInput(place + ": '" + shortUri(name) + "' is a directory");
    if (!S_ISREG(info.st_mode)) return invalidInput(place + ": '" + shortUri(name) + "' is not a regular file");
    if (uint64_t(info.st_size) < length)
      return invalidInput(place + ": '" + shortUri(name) + "' has " + std::to_string(info.st_size) +
                          " bytes where byteLength is " + std::to_string(length));
    if (length > max_file_bytes)
      return invalidInput(place + ": byteLength " + std::to_string(length) + " exceeds the file limit (--max-memory / 3)");
    char resolved[PATH_MAX], base[PATH_MAX];
    if (!realpath(path.c_str(), resolved) || !realpath(base_dir.c_str(), base))
      return invalidInput(place + ": '" + shortUri(name) + "' cannot be resolved");
    const std::string canonical(resolved), folder(base);
    if (canonical.compare(0, folder.size() + 1, folder + "/") != 0)
      return invalidInput(place + ": '" + shortUri(name) + "' leaves the input's folder (through a link)");
    external->emplace_back(canonical, length);
    external_buffers->push_back(b);
  }
  return Status();
}

// Accessor fields tinygltf reports without naming the accessor.
Status checkAccessorsJson(const Json& root) {
  const Json& accessors = rootArray(root, "accessors");
  for (size_t a = 0; a < accessors.size(); ++a) {
    const std::string place = "accessor " + std::to_string(a);
    if (!accessors[a].is_object()) return invalidInput(place + ": not an object");
    auto sparse = accessors[a].find("sparse");
    if (sparse == accessors[a].end()) continue;
    if (!sparse->is_object()) return invalidInput(place + " sparse: not an object");
    uint64_t count = 0;
    ANIMOPT_RETURN_IF_ERROR(readUnsigned(*sparse, "count", true, &count, place + " sparse"));
    for (const char* part : {"indices", "values"}) {
      auto it = sparse->find(part);
      if (it == sparse->end() || !it->is_object()) return invalidInput(place + " sparse: '" + part + "' is missing");
    }
  }
  return Status();
}

// Every bufferView inside the bytes its buffer really has (the writer copies them all).
Status checkViewRanges(const Document::Impl& doc) {
  const Json& views = rootArray(doc.json, "bufferViews");
  for (size_t v = 0; v < views.size(); ++v) {
    uint64_t offset = 0, length = 0, buffer = 0;
    (void)readUnsigned(views[v], "byteOffset", false, &offset, "");
    (void)readUnsigned(views[v], "byteLength", false, &length, "");
    (void)readUnsigned(views[v], "buffer", false, &buffer, "");
    if (buffer >= doc.buffers.size()) continue;
    const uint64_t size = bufferSize(doc, size_t(buffer));
    const bool meshopt_fallback = size <= 1 && !views[v].contains("extensions") &&
                                  rootArray(doc.json, "buffers")[size_t(buffer)].contains("extensions");
    if (meshopt_fallback) continue;
    if (offset > size || length > size - offset)
      return invalidInput("bufferView " + std::to_string(v) + ": bytes " + std::to_string(offset) + ".." +
                          std::to_string(offset + length) + " exceed buffer " + std::to_string(buffer) + " (" +
                          std::to_string(size) + " bytes)");
  }
  return Status();
}

// tinygltf 2.7.0 refuses integers written with an exponent or a fraction part of
// zero (1e9, 3.0), which JSON and the glTF validator accept: it gets them as
// integers. True when anything was changed.
bool integralNumbers(Json& value) {
  bool changed = false;
  if (value.is_object() || value.is_array()) {
    for (Json& child : value) changed = integralNumbers(child) || changed;
  } else if (value.is_number_float()) {
    const double x = value.get<double>();
    if (std::isfinite(x) && std::floor(x) == x && std::fabs(x) < 9.0e15) {
      if (x >= 0) value = uint64_t(x);
      else value = int64_t(x);
      changed = true;
    }
  }
  return changed;
}

}  // namespace animopt::gltf
