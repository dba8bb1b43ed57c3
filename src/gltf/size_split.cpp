// Where a file's bytes go: animation times and values, meshes, images, JSON, other.
#include <set>

#include "gltf/accessor.h"
#include "gltf/document_impl.h"
#include "gltf/json_refs.h"
#include "gltf/json_util.h"

namespace animopt::gltf {
namespace {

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
      if (sampler.contains("input")) inputs.insert(asIndex(sampler["input"]));
      if (sampler.contains("output")) outputs.insert(asIndex(sampler["output"]));
    }
  for (int a : inputs) split.animation_times += accessorBytes(a);
  for (int a : outputs)
    if (!inputs.count(a)) split.animation_values += accessorBytes(a);

  std::set<int> mesh_views, image_views;
  forEachPrimitive(root, [&](const Json& primitive) {
    forEachPrimitiveAccessorRef(primitive, [&](const Json& index) {
      const int a = asIndex(index);
      if (a >= 0 && size_t(a) < accessors.size())
        forEachAccessorBufferViewRef(accessors[size_t(a)], [&](const Json& v) { mesh_views.insert(asIndex(v)); });
    });
    if (const Json* draco = dracoExtensionOf(primitive); draco && draco->contains("bufferView"))
      mesh_views.insert(asIndex((*draco)["bufferView"]));
  });
  for (const Json& image : rootArray(root, "images")) {
    if (!image.is_object()) continue;
    if (image.contains("bufferView")) image_views.insert(asIndex(image["bufferView"]));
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
