// KHR_draco_mesh_compression on save: triangle primitives re-encoded with Draco.
//
// A primitive qualifies when it is triangles (mode 4 or absent), has no morph
// targets (the extension does not compress them, and Draco reorders vertices), no
// extension of its own, and every attribute and its indices are plain accessors
// (bufferView, no sparse) used by nothing else. Its accessors keep their type,
// count, min and max but lose bufferView and byteOffset; the Draco bytes go into a
// new bufferView of a new buffer; bufferViews that only those accessors used are
// released (the writer drops them).
#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include <cstring>
#include <map>
#include <set>

#include "gltf/accessor.h"
#include "gltf/document_impl.h"
#include "gltf/json_refs.h"
#include "gltf/json_util.h"

namespace animopt::gltf {
namespace {

constexpr const char* kExtension = "KHR_draco_mesh_compression";

struct Raw {
  uint32_t count = 0;
  uint32_t components = 0;
  int component_type = 0;
  bool normalized = false;
  std::vector<uint8_t> bytes;  // tightly packed, count * components * size
};

// A plain accessor's elements, tightly packed; false when it is not plain.
bool readRaw(const Document::Impl& doc, int a, Raw* out) {
  const Json& accessors = rootArray(doc.json, "accessors");
  const Json& views = rootArray(doc.json, "bufferViews");
  if (a < 0 || size_t(a) >= accessors.size()) return false;
  const Json& accessor = accessors[size_t(a)];
  if (!accessor.is_object() || accessor.contains("sparse") || !accessor.contains("bufferView")) return false;
  const int v = asIndex(accessor["bufferView"]);
  if (v < 0 || size_t(v) >= views.size()) return false;
  const Json& view = views[size_t(v)];
  const uint64_t buffer = unsignedField(view, "buffer");
  if (buffer >= doc.buffers.size()) return false;
  out->component_type = int(unsignedField(accessor, "componentType"));
  out->components = accessor.contains("type") && accessor["type"].is_string()
                        ? componentCount(accessor["type"].get<std::string>()) : 0;
  out->normalized = accessor.value("normalized", false) == true;
  const uint32_t size = componentSize(out->component_type);
  const uint64_t count = unsignedField(accessor, "count");
  if (out->components == 0 || size == 0 || count == 0 || count > UINT32_MAX) return false;
  out->count = uint32_t(count);
  const uint64_t element = uint64_t(out->components) * size;
  const uint64_t stride = unsignedField(view, "byteStride") ? unsignedField(view, "byteStride") : element;
  const uint64_t start = unsignedField(view, "byteOffset") + unsignedField(accessor, "byteOffset");
  const std::vector<uint8_t>& bytes = doc.buffers[buffer];
  const uint64_t end = start + (count - 1) * stride + element;
  if (stride < element || end > bytes.size() || end > unsignedField(view, "byteOffset") + unsignedField(view, "byteLength")) return false;
  out->bytes.resize(size_t(count * element));
  for (uint64_t i = 0; i < count; ++i)
    std::memcpy(out->bytes.data() + i * element, bytes.data() + start + i * stride, size_t(element));
  return true;
}

draco::DataType dracoType(int component_type) {
  switch (component_type) {
    case 5120: return draco::DT_INT8;
    case 5121: return draco::DT_UINT8;
    case 5122: return draco::DT_INT16;
    case 5123: return draco::DT_UINT16;
    case 5125: return draco::DT_UINT32;
    case 5126: return draco::DT_FLOAT32;
  }
  return draco::DT_INVALID;
}

draco::GeometryAttribute::Type semanticOf(const std::string& name) {
  if (name == "POSITION") return draco::GeometryAttribute::POSITION;
  if (name == "NORMAL") return draco::GeometryAttribute::NORMAL;
  if (name.rfind("TEXCOORD_", 0) == 0) return draco::GeometryAttribute::TEX_COORD;
  if (name.rfind("COLOR_", 0) == 0) return draco::GeometryAttribute::COLOR;
  return draco::GeometryAttribute::GENERIC;  // JOINTS_n, WEIGHTS_n, TANGENT, custom
}

}  // namespace

Status applyDraco(Document& document, const DracoOptions& options, DracoStats* stats) {
  Document::Impl& doc = document.impl();
  if (doc.unknown_references) return Status();  // an unknown extension might read these views
  ANIMOPT_RETURN_IF_ERROR(makeBuffersResident(doc));
  Json& root = doc.json;
  if (!root.contains("meshes") || !root["meshes"].is_array()) return Status();
  const size_t accessor_count = rootArray(root, "accessors").size();
  // How many references each accessor has, anywhere: only ones used once (by the
  // primitive being compressed) can lose their data.
  std::vector<int> uses(accessor_count, 0);
  auto count = [&](const Json& v) {
    const int a = asIndex(v);
    if (a >= 0 && size_t(a) < accessor_count) ++uses[size_t(a)];
  };
  forEachMeshAccessorRef(static_cast<const Json&>(root), count);
  for (const Json& animation : rootArray(root, "animations"))
    for (const Json& sampler : rootArray(animation, "samplers"))
      if (sampler.is_object()) {
        if (sampler.contains("input")) count(sampler["input"]);
        if (sampler.contains("output")) count(sampler["output"]);
      }

  std::vector<uint8_t> blob;  // the new buffer: every Draco stream, 4-byte aligned
  std::vector<int> detached;  // accessors that lost their data
  bool any = false;
  Json& views = root["bufferViews"];
  if (!views.is_array()) views = Json::array();
  const size_t new_buffer = doc.buffers.size();
  for (Json& mesh : root["meshes"]) {
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
    for (Json& primitive : mesh["primitives"]) {
      if (!primitive.is_object() || primitive.contains("targets") || primitive.contains("extensions")) continue;
      if (primitive.contains("mode") && primitive["mode"] != 4) continue;
      if (!primitive.contains("attributes") || !primitive["attributes"].is_object()) continue;
      // Read everything first; skip the primitive on anything unusual.
      std::vector<std::pair<std::string, Raw>> attributes;
      bool plain = true;
      uint32_t vertices = 0;
      for (const auto& [name, v] : primitive["attributes"].items()) {
        const int a = asIndex(v);
        Raw raw;
        if (a < 0 || size_t(a) >= accessor_count || uses[size_t(a)] != 1 || !readRaw(doc, a, &raw) ||
            dracoType(raw.component_type) == draco::DT_INVALID) {
          plain = false;
          break;
        }
        if (vertices == 0) vertices = raw.count;
        if (raw.count != vertices) plain = false;
        attributes.emplace_back(name, std::move(raw));
      }
      if (!plain || vertices == 0) continue;
      std::vector<uint32_t> indices;
      if (primitive.contains("indices")) {
        const int a = asIndex(primitive["indices"]);
        Raw raw;
        if (a < 0 || size_t(a) >= accessor_count || uses[size_t(a)] != 1 || !readRaw(doc, a, &raw) || raw.components != 1)
          continue;
        const uint32_t size = componentSize(raw.component_type);
        indices.resize(raw.count);
        for (uint32_t i = 0; i < raw.count; ++i) {
          uint32_t value = 0;
          std::memcpy(&value, raw.bytes.data() + size_t(i) * size, size);  // little-endian
          indices[i] = value;
        }
      } else {
        indices.resize(vertices);
        for (uint32_t i = 0; i < vertices; ++i) indices[i] = i;
      }
      if (indices.empty() || indices.size() % 3 != 0) continue;
      bool in_range = true;
      for (uint32_t i : indices) in_range = in_range && i < vertices;
      if (!in_range) continue;

      draco::Mesh dmesh;
      dmesh.set_num_points(vertices);
      dmesh.SetNumFaces(indices.size() / 3);
      for (size_t f = 0; f < indices.size() / 3; ++f) {
        draco::Mesh::Face face;
        for (int c = 0; c < 3; ++c) face[c] = draco::PointIndex(indices[3 * f + size_t(c)]);
        dmesh.SetFace(draco::FaceIndex(uint32_t(f)), face);
      }
      Json ids = Json::object();
      for (auto& [name, raw] : attributes) {
        draco::GeometryAttribute attribute;
        const uint32_t size = componentSize(raw.component_type);
        attribute.Init(semanticOf(name), nullptr, uint8_t(raw.components), dracoType(raw.component_type),
                       raw.normalized, int64_t(raw.components) * size, 0);
        const int id = dmesh.AddAttribute(attribute, true, vertices);
        draco::PointAttribute* point_attribute = dmesh.attribute(id);
        for (uint32_t i = 0; i < vertices; ++i)
          point_attribute->SetAttributeValue(draco::AttributeValueIndex(i),
                                             raw.bytes.data() + size_t(i) * raw.components * size);
        ids[name] = point_attribute->unique_id();
      }
      draco::Encoder encoder;
      encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, options.position_bits);
      encoder.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, options.normal_bits);
      encoder.SetAttributeQuantization(draco::GeometryAttribute::TEX_COORD, options.texcoord_bits);
      encoder.SetAttributeQuantization(draco::GeometryAttribute::COLOR, options.color_bits);
      encoder.SetAttributeQuantization(draco::GeometryAttribute::GENERIC, options.generic_bits);
      encoder.SetSpeedOptions(options.speed, options.speed);
      draco::EncoderBuffer encoded;
      const draco::Status status = encoder.EncodeMeshToBuffer(dmesh, &encoded);
      if (!status.ok()) continue;
      // The primitive reads its data from the Draco stream now.
      blob.resize((blob.size() + 3) & ~size_t(3), 0);
      const size_t offset = blob.size();
      blob.insert(blob.end(), encoded.data(), encoded.data() + encoded.size());
      views.push_back(Json{{"buffer", new_buffer}, {"byteOffset", offset}, {"byteLength", encoded.size()}});
      primitive["extensions"] = Json{{kExtension, Json{{"bufferView", views.size() - 1}, {"attributes", ids}}}};
      for (const auto& [name, v] : primitive["attributes"].items()) detached.push_back(asIndex(v));
      if (primitive.contains("indices")) detached.push_back(asIndex(primitive["indices"]));
      if (stats) {
        ++stats->primitives;
        stats->draco_bytes += encoded.size();
      }
      any = true;
    }
  }
  if (!any) return Status();
  // Views only the detached accessors used are released.
  Json& accessors = root["accessors"];
  std::set<int> candidate_views;
  for (int a : detached) {
    Json& accessor = accessors[size_t(a)];
    candidate_views.insert(asIndex(accessor["bufferView"]));
    accessor.erase("bufferView");
    accessor.erase("byteOffset");
  }
  std::set<int> still_used;
  auto use = [&](const Json& v) { still_used.insert(asIndex(v)); };
  for (const Json& accessor : accessors) forEachAccessorBufferViewRef(accessor, use);
  forEachOtherBufferViewRef(static_cast<const Json&>(root), use);
  doc.released_views.resize(views.size(), 0);
  for (int v : candidate_views)
    if (v >= 0 && !still_used.count(v)) {
      doc.released_views[size_t(v)] = 1;
      if (stats) stats->mesh_bytes_before += unsignedField(views[size_t(v)], "byteLength");
    }
  doc.buffers.push_back(std::move(blob));
  root["buffers"].push_back(Json{{"byteLength", doc.buffers.back().size()}});
  for (const char* key : {"extensionsUsed", "extensionsRequired"}) {
    if (!root.contains(key) || !root[key].is_array()) root[key] = Json::array();
    bool present = false;
    for (const Json& name : root[key]) present = present || name == kExtension;
    if (!present) root[key].push_back(kExtension);
  }
  return Status();
}

Result<std::vector<float>> decodeDracoPositions(const uint8_t* data, size_t size, int position_id) {
  try {
    draco::DecoderBuffer buffer;
    buffer.Init(reinterpret_cast<const char*>(data), size);
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    if (!decoded.ok()) return invalidInput("Draco: " + decoded.status().error_msg_string());
    const std::unique_ptr<draco::Mesh>& mesh = decoded.value();
    const draco::PointAttribute* attribute = mesh->GetAttributeByUniqueId(uint32_t(position_id));
    if (!attribute || attribute->num_components() != 3) return invalidInput("Draco: no 3-component position attribute");
    std::vector<float> out(size_t(mesh->num_points()) * 3);
    for (draco::PointIndex p(0); p < mesh->num_points(); ++p)
      attribute->ConvertValue<float, 3>(attribute->mapped_index(p), out.data() + size_t(p.value()) * 3);
    return out;
  } catch (const std::exception& e) {
    return invalidInput(std::string("Draco: ") + e.what());
  }
}

}  // namespace animopt::gltf
