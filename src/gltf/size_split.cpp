// Where a file's bytes go: animation times and values, meshes, images, JSON, other; and the
// JSON text the animations take (their cost is that plus their accessors' bytes).
#include <set>
#include <vector>

#include "gltf/accessor.h"
#include "gltf/document_impl.h"
#include "gltf/json_refs.h"
#include "gltf/json_util.h"
#include "gltf/meshopt_views.h"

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

uint64_t animationJsonBytes(const Json& root, const std::set<uint64_t>* unknown_numbers) {
  const Json& accessors = rootArray(root, "accessors");
  const Json& views = rootArray(root, "bufferViews");
  constexpr uint8_t kAnimation = 1, kOther = 2;  // who uses an accessor or a bufferView
  std::vector<uint8_t> accessor_use(accessors.size(), 0), view_use(views.size(), 0);
  auto mark = [](std::vector<uint8_t>& use, int index, uint8_t who) {
    if (index >= 0 && size_t(index) < use.size()) use[size_t(index)] |= who;
  };
  forEachSamplerAccessorRef(root, [&](const Json& index) { mark(accessor_use, asIndex(index), kAnimation); });
  forEachMeshAccessorRef(root, [&](const Json& index) { mark(accessor_use, asIndex(index), kOther); });
  forEachOtherBufferViewRef(root, [&](const Json& index) { mark(view_use, asIndex(index), kOther); });
  if (unknown_numbers)
    for (uint64_t n : *unknown_numbers) {
      if (n < accessor_use.size()) accessor_use[size_t(n)] |= kOther;
      if (n < view_use.size()) view_use[size_t(n)] |= kOther;
    }
  // A bufferView read by an accessor that is not animation-only (or by none) is shared.
  for (size_t a = 0; a < accessors.size(); ++a) {
    const uint8_t who = accessor_use[a] == kAnimation ? kAnimation : kOther;
    forEachAccessorBufferViewRef(accessors[a], [&](const Json& index) { mark(view_use, asIndex(index), who); });
  }
  // Replacing invalid UTF-8 rather than throwing: the parser has already refused it.
  auto text = [](const Json& object) {
    return uint64_t(object.dump(-1, ' ', false, Json::error_handler_t::replace).size()) + 1;
  };
  uint64_t total = 0;
  for (const Json& animation : rootArray(root, "animations")) total += text(animation);
  for (size_t a = 0; a < accessors.size(); ++a)
    if (accessor_use[a] == kAnimation) total += text(accessors[a]);
  for (size_t v = 0; v < views.size(); ++v)
    if (view_use[v] == kAnimation) total += text(views[v]);
  return total;
}

CompressedSplit Document::compressedSplit() const {
  return impl_->meshopt_encoded.empty() ? CompressedSplit() : compressedSplitOf(impl_->json, impl_->meshopt_encoded);
}

SizeSplit Document::sizeSplit() const { return sizeSplitOf(impl_->json, impl_->json_bytes, impl_->file_bytes); }

uint64_t Document::animationJsonBytes() const {
  return gltf::animationJsonBytes(impl_->json, impl_->unknown_references ? &impl_->unknown_numbers : nullptr);
}

uint64_t Document::animationCost() const { return animationBytes() + animationJsonBytes(); }

}  // namespace animopt::gltf
