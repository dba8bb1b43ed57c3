// Where a file's bytes go: animation times and values, meshes, images, JSON, other.
#include <set>

#include "gltf/accessor.h"
#include "gltf/document_impl.h"
#include "gltf/json_util.h"

namespace animopt::gltf {
namespace {

int indexOf(const Json& value) {
  if (value.is_number_unsigned()) return int(std::min<uint64_t>(value.get<uint64_t>(), INT32_MAX));
  if (value.is_number_integer() && value.get<int64_t>() >= 0) return int(std::min<int64_t>(value.get<int64_t>(), INT32_MAX));
  return -1;
}

uint64_t unsignedField(const Json& object, const char* key) {
  auto it = object.is_object() ? object.find(key) : object.end();
  return it != object.end() && it->is_number_unsigned() ? it->get<uint64_t>() : 0;
}

// Decoded size of a base64 data URI's payload.
uint64_t dataUriBytes(const std::string& uri) {
  const size_t comma = uri.find(',');
  if (uri.rfind("data:", 0) != 0 || comma == std::string::npos) return 0;
  uint64_t payload = uri.size() - comma - 1;
  size_t padding = 0;
  for (size_t i = uri.size(); i > comma + 1 && uri[i - 1] == '='; --i) ++padding;
  return payload / 4 * 3 - std::min<uint64_t>(padding, payload / 4 * 3);
}

}  // namespace

SizeSplit sizeSplitOf(const Json& root, uint64_t json_bytes, uint64_t file_bytes) {
  SizeSplit split;
  // Data URIs are data, not JSON: their decoded bytes count where they belong, the
  // base64 overhead as other.
  uint64_t uri_text = 0;
  for (const char* key : {"buffers", "images"})
    for (const Json& object : rootArray(root, key))
      if (object.is_object() && object.contains("uri") && object["uri"].is_string()) {
        const std::string& uri = object["uri"].get_ref<const std::string&>();
        if (uri.rfind("data:", 0) == 0) uri_text += uri.size();
      }
  split.json = json_bytes > uri_text ? json_bytes - uri_text : 0;
  const Json& accessors = rootArray(root, "accessors");
  const Json& views = rootArray(root, "bufferViews");
  auto accessorBytes = [&](int a) {
    if (a < 0 || size_t(a) >= accessors.size()) return uint64_t(0);
    return unsignedField(accessors[size_t(a)], "count") * accessorElementBytes(accessors[size_t(a)]);
  };
  std::set<int> inputs, outputs;
  for (const Json& animation : rootArray(root, "animations"))
    for (const Json& sampler : rootArray(animation, "samplers")) {
      if (!sampler.is_object()) continue;
      if (sampler.contains("input")) inputs.insert(indexOf(sampler["input"]));
      if (sampler.contains("output")) outputs.insert(indexOf(sampler["output"]));
    }
  for (int a : inputs) split.animation_times += accessorBytes(a);
  for (int a : outputs)
    if (!inputs.count(a)) split.animation_values += accessorBytes(a);

  std::set<int> mesh_views, image_views;
  auto addAccessorViews = [&](const Json& index) {
    const int a = indexOf(index);
    if (a < 0 || size_t(a) >= accessors.size() || !accessors[size_t(a)].is_object()) return;
    const Json& accessor = accessors[size_t(a)];
    if (accessor.contains("bufferView")) mesh_views.insert(indexOf(accessor["bufferView"]));
    if (accessor.contains("sparse") && accessor["sparse"].is_object())
      for (const char* part : {"indices", "values"})
        if (accessor["sparse"].contains(part) && accessor["sparse"][part].is_object() &&
            accessor["sparse"][part].contains("bufferView"))
          mesh_views.insert(indexOf(accessor["sparse"][part]["bufferView"]));
  };
  for (const Json& mesh : rootArray(root, "meshes"))
    for (const Json& primitive : rootArray(mesh, "primitives")) {
      if (!primitive.is_object()) continue;
      if (primitive.contains("attributes") && primitive["attributes"].is_object())
        for (const auto& [name, index] : primitive["attributes"].items()) addAccessorViews(index);
      if (primitive.contains("indices")) addAccessorViews(primitive["indices"]);
      for (const Json& target : rootArray(primitive, "targets"))
        if (target.is_object())
          for (const auto& [name, index] : target.items()) addAccessorViews(index);
      if (primitive.contains("extensions") && primitive["extensions"].is_object() &&
          primitive["extensions"].contains("KHR_draco_mesh_compression")) {
        const Json& draco = primitive["extensions"]["KHR_draco_mesh_compression"];
        if (draco.is_object() && draco.contains("bufferView")) mesh_views.insert(indexOf(draco["bufferView"]));
      }
    }
  for (const Json& image : rootArray(root, "images")) {
    if (!image.is_object()) continue;
    if (image.contains("bufferView")) image_views.insert(indexOf(image["bufferView"]));
    else if (image.contains("uri") && image["uri"].is_string())
      split.images += dataUriBytes(image["uri"].get_ref<const std::string&>());
  }
  for (int v : mesh_views)
    if (v >= 0 && size_t(v) < views.size()) split.mesh += unsignedField(views[size_t(v)], "byteLength");
  for (int v : image_views)
    if (v >= 0 && size_t(v) < views.size() && !mesh_views.count(v)) split.images += unsignedField(views[size_t(v)], "byteLength");
  const uint64_t known = split.animation_times + split.animation_values + split.mesh + split.images + split.json;
  split.other = file_bytes > known ? file_bytes - known : 0;
  return split;
}

SizeSplit Document::sizeSplit() const { return sizeSplitOf(impl_->json, impl_->json_bytes, impl_->file_bytes); }

}  // namespace animopt::gltf
