// EXT_meshopt_compression (KHR extension registry, EXT_meshopt_compression/README.md).
#include "gltf/meshopt.h"

#include <meshoptimizer.h>

#include <algorithm>

#include "gltf/json_util.h"

namespace animopt::gltf {
namespace {

constexpr const char* kName = "EXT_meshopt_compression";

const Json* extensionOf(const Json& object) {
  if (!object.is_object()) return nullptr;
  auto extensions = object.find("extensions");
  if (extensions == object.end() || !extensions->is_object()) return nullptr;
  auto it = extensions->find(kName);
  return it == extensions->end() ? nullptr : &*it;
}

bool isFallback(const Json& buffer) {
  const Json* extension = extensionOf(buffer);
  if (!extension || !extension->is_object()) return false;
  auto fallback = extension->find("fallback");  // any type: only true counts
  return fallback != extension->end() && fallback->is_boolean() && fallback->get<bool>();
}

void eraseExtension(Json& object) {
  if (!object.is_object() || !object.contains("extensions") || !object["extensions"].is_object()) return;
  object["extensions"].erase(kName);
  if (object["extensions"].empty()) object.erase("extensions");
}

void eraseName(Json& root, const char* key) {
  auto it = root.find(key);
  if (it == root.end() || !it->is_array()) return;
  Json kept = Json::array();
  for (const Json& name : *it)
    if (!(name.is_string() && name.get<std::string>() == kName)) kept.push_back(name);
  if (kept.empty()) root.erase(key);
  else *it = std::move(kept);
}

}  // namespace

bool usesMeshopt(const Json& root) {
  for (const char* key : {"extensionsUsed", "extensionsRequired"})
    for (const Json& name : rootArray(root, key))
      if (name.is_string() && name.get<std::string>() == kName) return true;
  return false;
}

Json withLoadableFallbacks(const Json& root) {
  Json copy = root;
  if (!copy.contains("buffers") || !copy["buffers"].is_array()) return copy;
  for (Json& buffer : copy["buffers"])
    if (isFallback(buffer) && !buffer.contains("uri"))
      buffer = Json{{"byteLength", 1}, {"uri", "data:application/octet-stream;base64,AA=="}};
  return copy;
}

Status decodeMeshopt(Document::Impl& doc, uint64_t max_decoded_bytes) {
  Json& root = doc.json;
  std::vector<uint8_t> decoded;
  const size_t new_buffer = doc.buffers.size();
  if (root.contains("bufferViews") && root["bufferViews"].is_array()) {
    Json& views = root["bufferViews"];
    doc.meshopt_encoded.assign(views.size(), 0);
    for (size_t v = 0; v < views.size(); ++v) {
      const Json* extension = extensionOf(views[v]);
      if (!extension) continue;
      const std::string place = "bufferView " + std::to_string(v) + " " + kName;
      if (!extension->is_object()) return invalidInput(place + ": not an object");
      int buffer = -1;
      uint64_t offset = 0, length = 0, stride = 0, count = 0, view_length = 0;
      ANIMOPT_RETURN_IF_ERROR(readIndex(*extension, "buffer", true, doc.buffers.size(), &buffer, place, "buffer"));
      ANIMOPT_RETURN_IF_ERROR(readUnsigned(*extension, "byteOffset", false, &offset, place));
      ANIMOPT_RETURN_IF_ERROR(readUnsigned(*extension, "byteLength", true, &length, place));
      ANIMOPT_RETURN_IF_ERROR(readUnsigned(*extension, "byteStride", true, &stride, place));
      ANIMOPT_RETURN_IF_ERROR(readUnsigned(*extension, "count", true, &count, place));
      ANIMOPT_RETURN_IF_ERROR(readUnsigned(views[v], "byteLength", true, &view_length, "bufferView " + std::to_string(v)));
      const std::string mode = extension->value("mode", std::string());
      const std::string filter = extension->value("filter", std::string("NONE"));
      const std::vector<uint8_t>& source = doc.buffers[size_t(buffer)];
      if (offset > source.size() || length > source.size() - offset)
        return invalidInput(place + ": bytes " + std::to_string(offset) + ".." + std::to_string(offset + length) +
                            " exceed buffer " + std::to_string(buffer) + " (" + std::to_string(source.size()) + " bytes)");
      const bool attributes = mode == "ATTRIBUTES";
      if (!attributes && mode != "TRIANGLES" && mode != "INDICES")
        return invalidInput(place + ": unknown mode '" + mode + "'");
      if (attributes ? (stride == 0 || stride % 4 != 0 || stride > 256) : (stride != 2 && stride != 4))
        return invalidInput(place + ": byteStride " + std::to_string(stride) + " is not valid for " + mode);
      if (mode == "TRIANGLES" && count % 3 != 0)
        return invalidInput(place + ": TRIANGLES count " + std::to_string(count) + " is not a multiple of 3");
      if (count > max_decoded_bytes / stride || count * stride > view_length)
        return invalidInput(place + ": " + std::to_string(count) + " elements of " + std::to_string(stride) +
                            " bytes exceed the bufferView (" + std::to_string(view_length) + " bytes) or the limit");
      if (filter != "NONE" && !(attributes && ((filter == "OCTAHEDRAL" && (stride == 4 || stride == 8)) ||
                                               (filter == "QUATERNION" && stride == 8) ||
                                               (filter == "EXPONENTIAL" && stride % 4 == 0))))
        return invalidInput(place + ": filter '" + filter + "' is not valid with mode " + mode + " and byteStride " +
                            std::to_string(stride));
      decoded.resize((decoded.size() + 15) & ~size_t(15), 0);
      const size_t at = decoded.size();
      decoded.resize(at + size_t(view_length), 0);
      uint8_t* target = decoded.data() + at;
      const uint8_t* data = source.data() + offset;
      int rc = 0;
      if (attributes) rc = meshopt_decodeVertexBuffer(target, size_t(count), size_t(stride), data, size_t(length));
      else if (mode == "TRIANGLES") rc = meshopt_decodeIndexBuffer(target, size_t(count), size_t(stride), data, size_t(length));
      else rc = meshopt_decodeIndexSequence(target, size_t(count), size_t(stride), data, size_t(length));
      if (rc != 0) return invalidInput(place + ": compressed data cannot be decoded (meshoptimizer error " + std::to_string(rc) + ")");
      if (filter == "OCTAHEDRAL") meshopt_decodeFilterOct(target, size_t(count), size_t(stride));
      else if (filter == "QUATERNION") meshopt_decodeFilterQuat(target, size_t(count), size_t(stride));
      else if (filter == "EXPONENTIAL") meshopt_decodeFilterExp(target, size_t(count), size_t(stride));
      doc.meshopt_encoded[v] = std::max<uint64_t>(length, 1);
      views[v]["buffer"] = new_buffer;
      views[v]["byteOffset"] = at;
      eraseExtension(views[v]);
    }
  }
  if (!decoded.empty()) {
    root["buffers"].push_back(Json{{"byteLength", decoded.size()}});
    doc.buffers.push_back(std::move(decoded));
  }
  if (root.contains("buffers") && root["buffers"].is_array())
    for (Json& buffer : root["buffers"]) eraseExtension(buffer);
  eraseName(root, "extensionsUsed");
  eraseName(root, "extensionsRequired");
  doc.compact_buffers = true;
  doc.warnings.push_back(std::string(kName) + " data was decoded; the output is written uncompressed");
  return Status();
}

}  // namespace animopt::gltf
