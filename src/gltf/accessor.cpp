// Bounds-checked accessor reading. Every offset, length and count comes from the
// file, so each product and sum is checked against the bytes that really exist
// before any read (tinygltf 2.7.0 checks none of them).
#include "gltf/accessor.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "gltf/json_util.h"

namespace animopt::gltf {
namespace {

constexpr int kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123, kUnsignedInt = 5125,
              kFloat = 5126;

const char* ruleTypeName(AccessorRule rule) {
  switch (rule) {
    case AccessorRule::kTimes:
    case AccessorRule::kWeights: return "SCALAR";
    case AccessorRule::kVec3Float: return "VEC3";
    case AccessorRule::kRotation: return "VEC4";
  }
  return "";
}

}  // namespace

// Dequantization per glTF 2.0 section 3.11 (animation samplers, normalized outputs).
float decodeComponent(const uint8_t* p, int component_type) {
  switch (component_type) {
    case kFloat: { float v; std::memcpy(&v, p, 4); return v; }
    case kByte: { int8_t v; std::memcpy(&v, p, 1); return std::max(float(v) / 127.0f, -1.0f); }
    case kUnsignedByte: return float(*p) / 255.0f;
    case kShort: { int16_t v; std::memcpy(&v, p, 2); return std::max(float(v) / 32767.0f, -1.0f); }
    case kUnsignedShort: { uint16_t v; std::memcpy(&v, p, 2); return float(v) / 65535.0f; }
  }
  return 0.0f;
}

namespace {

ComponentType toComponentType(int component_type) {
  switch (component_type) {
    case kByte: return ComponentType::kByte;
    case kUnsignedByte: return ComponentType::kUnsignedByte;
    case kShort: return ComponentType::kShort;
    case kUnsignedShort: return ComponentType::kUnsignedShort;
    default: return ComponentType::kFloat;
  }
}

// A bufferView's bytes, in memory or (a buffer evicted to its file: see
// Document::Impl::buffers) read from the file a range at a time.
struct ViewRange {
  const Document::Impl* doc = nullptr;
  size_t buffer = 0;
  const uint8_t* resident = nullptr;  // the buffer's bytes, where it is in memory
  uint64_t offset = 0;  // in the buffer
  uint64_t length = 0;
  uint64_t stride = 0;  // 0: tightly packed
  std::vector<uint8_t> scratch;

  // Bytes [from, from + count) of the view (within its length) at *out, valid until
  // the next call.
  Status bytes(uint64_t from, uint64_t count, const uint8_t** out) {
    if (resident) {
      *out = resident + offset + from;
      return Status();
    }
    scratch.resize(size_t(count));
    ANIMOPT_RETURN_IF_ERROR(copyBufferBytes(*doc, buffer, offset + from, count, scratch.data()));
    *out = scratch.data();
    return Status();
  }
};

Status readBufferView(const Document::Impl& doc, const Json& object, const char* key, const std::string& place,
                      ViewRange* out) {
  const Json& views = rootArray(doc.json, "bufferViews");
  int view_index = -1;
  ANIMOPT_RETURN_IF_ERROR(readIndex(object, key, true, views.size(), &view_index, place, "bufferView"));
  const Json& view = views[size_t(view_index)];
  const std::string view_place = "bufferView " + std::to_string(view_index);
  if (!view.is_object()) return invalidInput(view_place + ": not an object");
  int buffer_index = -1;
  ANIMOPT_RETURN_IF_ERROR(readIndex(view, "buffer", true, doc.buffers.size(), &buffer_index, view_place, "buffer"));
  uint64_t offset = 0, length = 0, stride = 0;
  ANIMOPT_RETURN_IF_ERROR(readUnsigned(view, "byteOffset", false, &offset, view_place));
  ANIMOPT_RETURN_IF_ERROR(readUnsigned(view, "byteLength", true, &length, view_place));
  ANIMOPT_RETURN_IF_ERROR(readUnsigned(view, "byteStride", false, &stride, view_place));
  const uint64_t buffer_size = bufferSize(doc, size_t(buffer_index));
  if (length == 0) return invalidInput(view_place + ": byteLength is 0");
  if (offset > buffer_size || length > buffer_size - offset)
    return invalidInput(view_place + ": bytes " + std::to_string(offset) + ".." + std::to_string(offset + length) +
                        " exceed buffer " + std::to_string(buffer_index) + " (" + std::to_string(buffer_size) +
                        " bytes)");
  if (view.contains("byteStride") && (stride < 4 || stride > 252 || stride % 4 != 0))
    return invalidInput(view_place + ": byteStride " + std::to_string(stride) + " is not a multiple of 4 in 4..252");
  out->doc = &doc;
  out->buffer = size_t(buffer_index);
  out->resident = residentBytes(doc, size_t(buffer_index));
  out->offset = offset;
  out->length = length;
  out->stride = stride;
  return Status();
}

}  // namespace

uint32_t componentSize(int component_type) {
  switch (component_type) {
    case kByte:
    case kUnsignedByte: return 1;
    case kShort:
    case kUnsignedShort: return 2;
    case kUnsignedInt:
    case kFloat: return 4;
  }
  return 0;
}

uint32_t componentCount(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4" || type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return 0;
}

uint64_t accessorElementBytes(const Json& accessor) {
  auto type = accessor.find("type");
  auto component = accessor.find("componentType");
  if (type == accessor.end() || !type->is_string() || component == accessor.end() || !component->is_number_integer())
    return 0;
  return uint64_t(componentCount(type->get<std::string>())) * componentSize(component->get<int>());
}

std::vector<uint64_t> animationAccessorBytes(const Json& root, uint64_t* out_total) {
  const Json& accessors = rootArray(root, "accessors");
  const Json& animations = rootArray(root, "animations");
  std::vector<uint64_t> per_animation(animations.size(), 0);
  std::vector<uint8_t> counted(accessors.size(), 0);
  *out_total = 0;
  auto bytesOf = [&](size_t index) {
    const Json& accessor = accessors[index];
    auto count = accessor.is_object() ? accessor.find("count") : accessor.end();
    if (!accessor.is_object() || count == accessor.end() || !count->is_number_unsigned()) return uint64_t(0);
    return count->get<uint64_t>() * accessorElementBytes(accessor);
  };
  for (size_t a = 0; a < animations.size(); ++a) {
    auto samplers = animations[a].is_object() ? animations[a].find("samplers") : animations[a].end();
    if (!animations[a].is_object() || samplers == animations[a].end() || !samplers->is_array()) continue;
    std::vector<size_t> seen;
    for (const Json& sampler : *samplers) {
      if (!sampler.is_object()) continue;
      for (const char* key : {"input", "output"}) {
        auto it = sampler.find(key);
        if (it == sampler.end() || !it->is_number_integer() || it->get<int64_t>() < 0 ||
            uint64_t(it->get<int64_t>()) >= accessors.size())
          continue;
        const size_t index = size_t(it->get<int64_t>());
        if (std::find(seen.begin(), seen.end(), index) == seen.end()) {
          seen.push_back(index);
          per_animation[a] += bytesOf(index);
        }
        if (!counted[index]) {
          counted[index] = 1;
          *out_total += bytesOf(index);
        }
      }
    }
  }
  return per_animation;
}

namespace {

// The type and component type the accessor may have for this use (its type name and
// componentType code go to *out_type and *out_component_type).
Status checkComponents(const Json& accessor, AccessorRule rule, const std::string& where, std::string* out_type,
                       int* out_component_type) {
  auto type_it = accessor.find("type");
  if (type_it == accessor.end() || !type_it->is_string()) return invalidInput(where + ": 'type' is missing");
  const std::string type = type_it->get<std::string>();
  *out_type = type;
  if (type != ruleTypeName(rule))
    return invalidInput(where + ": type " + type + " where " + ruleTypeName(rule) + " is required");
  uint64_t component_code = 0;
  ANIMOPT_RETURN_IF_ERROR(readUnsigned(accessor, "componentType", true, &component_code, where));
  const int component_type = int(component_code);
  *out_component_type = component_type;
  bool normalized = false;
  if (auto it = accessor.find("normalized"); it != accessor.end()) {
    if (!it->is_boolean()) return invalidInput(where + ": 'normalized' is not a boolean");
    normalized = it->get<bool>();
  }
  const bool quantizable = rule == AccessorRule::kRotation || rule == AccessorRule::kWeights;
  const bool integer_ok = component_type == kByte || component_type == kUnsignedByte || component_type == kShort ||
                          component_type == kUnsignedShort;
  if (component_type == kFloat) {
    if (normalized) return invalidInput(where + ": FLOAT accessor marked normalized");
  } else if (!(quantizable && integer_ok)) {
    return invalidInput(where + ": componentType " + std::to_string(component_type) + " is not allowed here (" +
                        (quantizable ? "FLOAT or normalized BYTE, UNSIGNED_BYTE, SHORT, UNSIGNED_SHORT" : "FLOAT") +
                        " required)");
  } else if (!normalized) {
    return invalidInput(where + ": integer componentType " + std::to_string(component_type) +
                        " must be normalized");
  }
  return Status();
}

// The elements in a bufferView into out->values (sized count * components), after
// the stride and range checks.
Status readDense(ViewRange& view, uint64_t byte_offset, uint64_t count, uint32_t components, int component_type,
                 const std::string& where, AccessorData* out) {
  const uint32_t component_bytes = componentSize(component_type);
  const uint64_t element_bytes = uint64_t(components) * component_bytes;
  const uint64_t stride = view.stride ? view.stride : element_bytes;
  if (stride < element_bytes)
    return invalidInput(where + ": byteStride " + std::to_string(stride) + " is smaller than the element (" +
                        std::to_string(element_bytes) + " bytes)");
  // byte_offset + (count - 1) * stride + element_bytes <= view.length, without overflow.
  if (byte_offset > view.length || element_bytes > view.length - byte_offset ||
      count - 1 > (view.length - byte_offset - element_bytes) / stride)
    return invalidInput(where + ": " + std::to_string(count) + " elements of " + std::to_string(element_bytes) +
                        " bytes at offset " + std::to_string(byte_offset) + " exceed its bufferView (" +
                        std::to_string(view.length) + " bytes)");
  // In blocks of about 1 MB where the bytes are read from the file.
  float* dst = out->values.data();
  const uint64_t block = std::max<uint64_t>(1, (uint64_t(1) << 20) / stride);
  for (uint64_t first = 0; first < count; first += block) {
    const uint64_t n = std::min(block, count - first);
    const uint8_t* base = nullptr;
    ANIMOPT_RETURN_IF_ERROR(view.bytes(byte_offset + first * stride, (n - 1) * stride + element_bytes, &base));
    for (uint64_t i = 0; i < n; ++i) {
      const uint8_t* element = base + i * stride;
      for (uint32_t c = 0; c < components; ++c) *dst++ = decodeComponent(element + c * component_bytes, component_type);
    }
  }
  return Status();
}

// Sparse storage (glTF 2.0 section 3.6.2.3) over out->values: strictly increasing
// indices in range, both views' byte ranges checked first.
Status readSparse(const Document::Impl& doc, const Json& sparse, uint64_t count, uint32_t components,
                  int component_type, const std::string& where, AccessorData* out) {
  const uint32_t component_bytes = componentSize(component_type);
  const uint64_t element_bytes = uint64_t(components) * component_bytes;
  const std::string sparse_place = where + " sparse";
  if (!sparse.is_object()) return invalidInput(sparse_place + ": not an object");
  uint64_t sparse_count = 0;
  ANIMOPT_RETURN_IF_ERROR(readUnsigned(sparse, "count", true, &sparse_count, sparse_place));
  if (sparse_count == 0 || sparse_count > count)
    return invalidInput(sparse_place + ": count " + std::to_string(sparse_count) + " not in 1.." +
                        std::to_string(count));
  auto indices_it = sparse.find("indices");
  auto values_it = sparse.find("values");
  if (indices_it == sparse.end() || !indices_it->is_object())
    return invalidInput(sparse_place + ": 'indices' is missing");
  if (values_it == sparse.end() || !values_it->is_object())
    return invalidInput(sparse_place + ": 'values' is missing");
  uint64_t index_type = 0, index_offset = 0, value_offset = 0;
  ANIMOPT_RETURN_IF_ERROR(readUnsigned(*indices_it, "componentType", true, &index_type, sparse_place + " indices"));
  ANIMOPT_RETURN_IF_ERROR(readUnsigned(*indices_it, "byteOffset", false, &index_offset, sparse_place + " indices"));
  ANIMOPT_RETURN_IF_ERROR(readUnsigned(*values_it, "byteOffset", false, &value_offset, sparse_place + " values"));
  if (index_type != kUnsignedByte && index_type != kUnsignedShort && index_type != kUnsignedInt)
    return invalidInput(sparse_place + " indices: componentType " + std::to_string(index_type) +
                        " is not UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
  ViewRange index_view, value_view;
  ANIMOPT_RETURN_IF_ERROR(readBufferView(doc, *indices_it, "bufferView", sparse_place + " indices", &index_view));
  ANIMOPT_RETURN_IF_ERROR(readBufferView(doc, *values_it, "bufferView", sparse_place + " values", &value_view));
  const uint64_t index_bytes = componentSize(int(index_type));
  if (index_offset > index_view.length || sparse_count > (index_view.length - index_offset) / index_bytes)
    return invalidInput(sparse_place + " indices: " + std::to_string(sparse_count) + " indices exceed their bufferView");
  if (value_offset > value_view.length || sparse_count > (value_view.length - value_offset) / element_bytes)
    return invalidInput(sparse_place + " values: " + std::to_string(sparse_count) + " values exceed their bufferView");
  const uint8_t* index_data = nullptr;
  const uint8_t* value_data = nullptr;
  ANIMOPT_RETURN_IF_ERROR(index_view.bytes(index_offset, sparse_count * index_bytes, &index_data));
  ANIMOPT_RETURN_IF_ERROR(value_view.bytes(value_offset, sparse_count * element_bytes, &value_data));
  uint64_t previous = 0;
  for (uint64_t i = 0; i < sparse_count; ++i) {
    const uint8_t* p = index_data + i * index_bytes;
    uint64_t target = 0;
    if (index_bytes == 1) target = *p;
    else if (index_bytes == 2) { uint16_t v; std::memcpy(&v, p, 2); target = v; }
    else { uint32_t v; std::memcpy(&v, p, 4); target = v; }
    if (target >= count)
      return invalidInput(sparse_place + ": index " + std::to_string(target) + " at " + std::to_string(i) +
                          " out of range (count " + std::to_string(count) + ")");
    if (i > 0 && target <= previous)
      return invalidInput(sparse_place + ": indices not strictly increasing at " + std::to_string(i));
    previous = target;
    const uint8_t* element = value_data + i * element_bytes;
    for (uint32_t c = 0; c < components; ++c)
      out->values[size_t(target * components + c)] = decodeComponent(element + c * component_bytes, component_type);
  }
  return Status();
}

}  // namespace

Status readAccessor(const Document::Impl& doc, int index, AccessorRule rule, uint64_t max_bytes,
                    const std::string& place, AccessorData* out) {
  const Json& accessors = rootArray(doc.json, "accessors");
  const std::string where = place + " (accessor " + std::to_string(index) + ")";
  if (index < 0 || size_t(index) >= accessors.size())
    return invalidInput(place + ": accessor index " + std::to_string(index) + " out of range (" +
                        std::to_string(accessors.size()) + " accessors)");
  const Json& accessor = accessors[size_t(index)];
  if (!accessor.is_object()) return invalidInput(where + ": not an object");

  std::string type;
  int component_type = 0;
  ANIMOPT_RETURN_IF_ERROR(checkComponents(accessor, rule, where, &type, &component_type));

  const uint32_t components = componentCount(type);
  const uint32_t component_bytes = componentSize(component_type);
  const uint64_t element_bytes = uint64_t(components) * component_bytes;
  uint64_t count = 0, byte_offset = 0;
  ANIMOPT_RETURN_IF_ERROR(readUnsigned(accessor, "count", true, &count, where));
  ANIMOPT_RETURN_IF_ERROR(readUnsigned(accessor, "byteOffset", false, &byte_offset, where));
  if (count == 0) return invalidInput(where + ": count is 0");
  if (count > max_bytes / (uint64_t(components) * 4))
    return invalidInput(where + ": count " + std::to_string(count) + " needs more memory than the limit of " +
                        std::to_string(max_bytes) + " bytes");
  if (byte_offset % component_bytes != 0)
    return invalidInput(where + ": byteOffset " + std::to_string(byte_offset) + " is not a multiple of " +
                        std::to_string(component_bytes));

  out->count = count;
  out->components = components;
  out->component = toComponentType(component_type);
  ViewRange view;
  const bool has_view = accessor.contains("bufferView");
  if (has_view) ANIMOPT_RETURN_IF_ERROR(readBufferView(doc, accessor, "bufferView", where, &view));
  if (has_view) {
    // Ranges first: only then is the allocation bounded by bytes that exist.
    const uint64_t stride = view.stride ? view.stride : element_bytes;
    if (byte_offset > view.length || element_bytes > view.length - byte_offset ||
        count - 1 > (view.length - byte_offset - element_bytes) / std::max<uint64_t>(stride, 1))
      return invalidInput(where + ": " + std::to_string(count) + " elements of " + std::to_string(element_bytes) +
                          " bytes at offset " + std::to_string(byte_offset) + " exceed its bufferView (" +
                          std::to_string(view.length) + " bytes)");
  }
  try {
    out->values.assign(size_t(count * components), 0.0f);
  } catch (const std::bad_alloc&) {
    return invalidInput(where + ": count " + std::to_string(count) + " needs more memory than is available");
  }

  if (has_view) ANIMOPT_RETURN_IF_ERROR(readDense(view, byte_offset, count, components, component_type, where, out));
  if (auto sparse = accessor.find("sparse"); sparse != accessor.end())
    ANIMOPT_RETURN_IF_ERROR(readSparse(doc, *sparse, count, components, component_type, where, out));

  for (size_t i = 0; i < out->values.size(); ++i) {
    if (!std::isfinite(out->values[i]))
      return invalidInput(where + ": value " + std::to_string(out->values[i]) + " at element " +
                          std::to_string(i / components) + " is not finite");
  }
  return Status();
}

}  // namespace animopt::gltf
