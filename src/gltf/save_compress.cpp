// Step 4b of saveMemory (see save_steps.h and gltf/meshopt_views.h): the output's
// bufferViews re-encoded with EXT_meshopt_compression (extension README, "Specifying
// compressed views" and "Fallback buffers"; gltfpack's writer is the model). Each
// view is one stream of its own: ATTRIBUTES for everything but indices, with the
// view's byteStride, or its accessors' element size, or 4 (the codec works on bytes:
// any stride gives back the same bytes, the element's compresses best); TRIANGLES
// or INDICES for views only primitives' indices read. Lossless except the filters
// the edits asked for (their decoded values are what the accessors read). The data
// goes to buffer 1, the fallback buffer (no uri), the streams to buffer 0.
#include <algorithm>
#include <map>
#include <set>

#include "gltf/json_refs.h"
#include "gltf/json_util.h"
#include "gltf/meshopt_views.h"
#include "gltf/save_steps.h"

namespace animopt::gltf {
namespace {

constexpr const char* kName = "EXT_meshopt_compression";

// What reads one bufferView, as far as the codec cares.
struct ViewUse {
  bool plain = false;           // images, Draco streams: stay as they are
  bool any_accessor = false;
  bool indices_only = true;     // every accessor reading it is a primitive's indices
  bool triangles = true;        // ... of TRIANGLES primitives, each count a multiple of 3
  bool mixed = false;           // accessors of different element sizes, or sparse parts
  uint64_t element_bytes = 0;   // of its accessors when not mixed
};

std::vector<ViewUse> viewUses(const Json& root) {
  const Json& views = rootArray(root, "bufferViews");
  const Json& accessors = rootArray(root, "accessors");
  std::vector<ViewUse> uses(views.size());
  forEachOtherBufferViewRef(root, [&](const Json& v) {
    const int bv = asIndex(v);
    if (bv >= 0 && size_t(bv) < uses.size()) uses[size_t(bv)].plain = true;
  });
  // Per accessor: 1 read as indices of TRIANGLES only, 2 as other indices too.
  std::map<int, int> index_use;
  forEachPrimitive(root, [&](const Json& primitive) {
    if (!primitive.is_object() || !primitive.contains("indices")) return;
    const int a = asIndex(primitive["indices"]);
    const bool triangles = !primitive.contains("mode") || primitive["mode"] == 4;
    index_use[a] = std::max(index_use[a], triangles ? 1 : 2);
  });
  std::set<int> other_use;  // accessors read otherwise too
  forEachMeshAccessorRef(root, [&](const Json& v) { other_use.insert(asIndex(v)); });
  for (const auto& [a, use] : index_use) other_use.erase(a);
  forEachSamplerAccessorRef(root, [&](const Json& v) { other_use.insert(asIndex(v)); });
  for (size_t a = 0; a < accessors.size(); ++a) {
    const Json& accessor = accessors[a];
    if (!accessor.is_object()) continue;
    if (accessor.contains("sparse"))
      forEachAccessorBufferViewRef(accessor, [&](const Json& v) {
        const int bv = asIndex(v);
        if (bv >= 0 && size_t(bv) < uses.size()) uses[size_t(bv)].mixed = true, uses[size_t(bv)].indices_only = false;
      });
    if (!accessor.contains("bufferView")) continue;
    const int bv = asIndex(accessor["bufferView"]);
    if (bv < 0 || size_t(bv) >= uses.size()) continue;
    ViewUse& use = uses[size_t(bv)];
    const uint64_t element = uint64_t(componentSize(int(unsignedField(accessor, "componentType")))) *
                             componentCount(accessor.value("type", std::string()));
    if (use.any_accessor && use.element_bytes != element) use.mixed = true;
    use.any_accessor = true;
    use.element_bytes = element;
    auto index = index_use.find(int(a));
    if (index == index_use.end() || other_use.count(int(a))) {
      use.indices_only = false;
    } else if (index->second != 1 || unsignedField(accessor, "count") % 3 != 0) {
      use.triangles = false;
    }
  }
  return uses;
}

// A view's stream, decided before anything is moved.
struct Encoded {
  bool compressed = false;
  std::vector<uint8_t> stream;
  uint32_t stride = 0;
  uint64_t count = 0;
  MeshoptMode mode = MeshoptMode::kAttributes;
  MeshoptFilter filter = MeshoptFilter::kNone;
};

Encoded encodeView(const Json& view, const ViewUse& use, const uint8_t* data, uint64_t length,
                   const FilteredView* filtered) {
  Encoded out;
  if (use.plain || length == 0) return out;
  const uint64_t declared = unsignedField(view, "byteStride");
  if (filtered && filtered->filter != MeshoptFilter::kNone) {
    std::vector<uint8_t> codec = filtered->codec;
    codec.resize(size_t(length), 0);
    out.stride = filtered->stride;
    out.filter = filtered->filter;
    if (out.stride == 0 || length % out.stride != 0) return out;
    out.count = length / out.stride;
    out.stream = encodeMeshoptStream(codec.data(), size_t(out.count), out.stride, MeshoptMode::kAttributes);
  } else if (use.any_accessor && use.indices_only && !use.mixed && declared == 0 &&
             (use.element_bytes == 2 || use.element_bytes == 4) && length % use.element_bytes == 0) {
    out.stride = uint32_t(use.element_bytes);
    out.count = length / out.stride;
    out.mode = use.triangles && out.count % 3 == 0 ? MeshoptMode::kTriangles : MeshoptMode::kIndices;
    out.stream = encodeMeshoptStream(data, size_t(out.count), out.stride, out.mode);
    if (out.stream.empty() && out.mode == MeshoptMode::kTriangles) {  // a rotated triangle: as a sequence
      out.mode = MeshoptMode::kIndices;
      out.stream = encodeMeshoptStream(data, size_t(out.count), out.stride, out.mode);
    }
  } else {
    // A declared byteStride must be the extension's; else the accessors' element.
    out.stride = declared != 0 ? (declared % 4 == 0 && declared <= 256 ? uint32_t(declared) : 0)
                               : attributeStride(use.mixed || !use.any_accessor ? 0 : use.element_bytes, length);
    if (out.stride == 0 || length % out.stride != 0) return out;
    out.count = length / out.stride;
    out.stream = encodeMeshoptStream(data, size_t(out.count), out.stride, MeshoptMode::kAttributes);
  }
  return out;
}

Json extensionJson(const Encoded& encoded, uint64_t offset) {
  Json ext = Json::object();
  ext["buffer"] = 0;
  ext["byteOffset"] = offset;
  ext["byteLength"] = encoded.stream.size();
  ext["byteStride"] = encoded.stride;
  ext["mode"] = meshoptModeName(encoded.mode);
  ext["count"] = encoded.count;
  if (encoded.filter != MeshoptFilter::kNone) ext["filter"] = meshoptFilterName(encoded.filter);
  return ext;
}

void addName(Json& root, const char* key) {
  Json& names = root[key];
  if (!names.is_array()) names = Json::array();
  for (const Json& name : names)
    if (name.is_string() && name.get<std::string>() == kName) return;
  names.push_back(kName);
}

}  // namespace

uint64_t compressViews(Json& root, const std::vector<uint8_t>& bin, const std::vector<FilteredView>& view_filters,
                       std::vector<uint8_t>* out_bin, CompressedSplit* out_split) {
  out_bin->clear();
  *out_split = CompressedSplit();
  if (!root.contains("bufferViews") || !root["bufferViews"].is_array()) return 0;
  Json& views = root["bufferViews"];
  const std::vector<ViewUse> uses = viewUses(root);
  std::vector<Encoded> encoded(views.size());
  bool any = false;
  for (size_t v = 0; v < views.size(); ++v) {
    const uint64_t offset = unsignedField(views[v], "byteOffset"), length = unsignedField(views[v], "byteLength");
    if (unsignedField(views[v], "buffer") != 0 || offset > bin.size() || length > bin.size() - offset) continue;
    encoded[v] = encodeView(views[v], uses[v], bin.data() + offset, length,
                            v < view_filters.size() ? &view_filters[v] : nullptr);
    // Worth it where the stream and the JSON it adds (the extension object, its key,
    // the offset's digits) take fewer bytes than the view.
    const uint64_t json_added = extensionJson(encoded[v], bin.size()).dump().size() + 40;
    encoded[v].compressed = !encoded[v].stream.empty() && encoded[v].stream.size() + json_added < length;
    any = any || encoded[v].compressed;
  }
  if (!any) return 0;
  std::vector<uint8_t>& out = *out_bin;
  out.reserve(bin.size());
  uint64_t fallback = 0;
  std::vector<uint64_t> encoded_bytes(views.size(), 0);
  for (size_t v = 0; v < views.size(); ++v) {
    Json& view = views[v];
    const uint64_t offset = unsignedField(view, "byteOffset"), length = unsignedField(view, "byteLength");
    out.resize((out.size() + 3) & ~size_t(3), 0);
    if (!encoded[v].compressed) {  // copied, at its old offset modulo 4 (every alignment survives)
      out.resize(out.size() + offset % 4, 0);
      if (out.size() != 0 || view.contains("byteOffset")) view["byteOffset"] = out.size();
      if (unsignedField(view, "buffer") == 0 && offset <= bin.size() && length <= bin.size() - offset)
        out.insert(out.end(), bin.begin() + ptrdiff_t(offset), bin.begin() + ptrdiff_t(offset + length));
      continue;
    }
    fallback = ((fallback + 3) & ~uint64_t(3)) + offset % 4;
    view["buffer"] = 1;
    if (fallback != 0 || view.contains("byteOffset")) view["byteOffset"] = fallback;
    fallback += length;
    if (!view.contains("extensions") || !view["extensions"].is_object()) view["extensions"] = Json::object();
    view["extensions"][kName] = extensionJson(encoded[v], out.size());
    out.insert(out.end(), encoded[v].stream.begin(), encoded[v].stream.end());
    encoded_bytes[v] = encoded[v].stream.size();
  }
  addName(root, "extensionsUsed");
  addName(root, "extensionsRequired");
  *out_split = compressedSplitOf(root, encoded_bytes);
  return std::max<uint64_t>((fallback + 3) & ~uint64_t(3), 4);
}

CompressedSplit compressedSplitOf(const Json& root, const std::vector<uint64_t>& encoded_bytes) {
  const Json& views = rootArray(root, "bufferViews");
  const Json& accessors = rootArray(root, "accessors");
  constexpr uint8_t kAnimation = 1, kMesh = 2, kImage = 4, kOther = 8;
  std::vector<uint8_t> accessor_use(accessors.size(), 0), view_use(views.size(), 0);
  auto mark = [](std::vector<uint8_t>& use, int index, uint8_t who) {
    if (index >= 0 && size_t(index) < use.size()) use[size_t(index)] |= who;
  };
  forEachSamplerAccessorRef(root, [&](const Json& v) { mark(accessor_use, asIndex(v), kAnimation); });
  forEachMeshAccessorRef(root, [&](const Json& v) { mark(accessor_use, asIndex(v), kOther); });
  forEachPrimitive(root, [&](const Json& primitive) {
    forEachPrimitiveAccessorRef(primitive, [&](const Json& v) { mark(accessor_use, asIndex(v), kMesh); });
    if (const Json* draco = dracoExtensionOf(primitive); draco && draco->contains("bufferView"))
      mark(view_use, asIndex((*draco)["bufferView"]), kMesh);
  });
  for (const Json& image : rootArray(root, "images"))
    if (image.is_object() && image.contains("bufferView")) mark(view_use, asIndex(image["bufferView"]), kImage);
  for (size_t a = 0; a < accessors.size(); ++a) {
    // Primitives' accessors are mesh; other readers (skins, instancing) or none: other.
    uint8_t who = accessor_use[a] & kMesh ? kMesh : accessor_use[a] == kAnimation ? kAnimation : kOther;
    forEachAccessorBufferViewRef(accessors[a], [&](const Json& v) { mark(view_use, asIndex(v), who); });
  }
  CompressedSplit split;
  for (size_t v = 0; v < views.size(); ++v) {
    const uint64_t decoded = unsignedField(views[v], "byteLength");
    const uint64_t stored = v < encoded_bytes.size() && encoded_bytes[v] ? encoded_bytes[v] : decoded;
    if (v < encoded_bytes.size() && encoded_bytes[v]) ++split.views_compressed;
    const uint8_t use = view_use[v];
    auto add = [&](uint64_t& encoded, uint64_t& decoded_sum) { encoded += stored, decoded_sum += decoded; };
    if (use & kMesh) add(split.mesh_encoded, split.mesh_decoded);
    else if (use & kImage) add(split.images_encoded, split.images_decoded);
    else if (use == kAnimation) add(split.animation_encoded, split.animation_decoded);
    else add(split.other_encoded, split.other_decoded);
  }
  return split;
}

}  // namespace animopt::gltf
