// EXT_meshopt_compression encoding (KHR extension registry,
// extensions/2.0/Vendor/EXT_meshopt_compression/README.md; gltfpack's writer is the
// model): the codec streams with meshoptimizer 0.18 (vertex codec version 0, index
// codec version 1, as the extension's bitstreams are), the QUATERNION and
// EXPONENTIAL filters, and the prices the planner asks for.
#include "animopt/gltf/meshopt_encode.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <cstring>
#include <mutex>
#include <numeric>

#include "gltf/accessor.h"
#include "gltf/meshopt_views.h"
#include "gltf/save_steps.h"

namespace animopt::gltf {
namespace {

// The versions are process-wide settings of meshoptimizer: set once, before any encode.
void setCodecVersions() {
  static std::once_flag once;
  std::call_once(once, [] {
    meshopt_encodeVertexVersion(0);
    meshopt_encodeIndexVersion(1);
  });
}

}  // namespace

const char* meshoptModeName(MeshoptMode mode) {
  switch (mode) {
    case MeshoptMode::kAttributes: return "ATTRIBUTES";
    case MeshoptMode::kTriangles: return "TRIANGLES";
    case MeshoptMode::kIndices: return "INDICES";
  }
  return "ATTRIBUTES";
}

const char* meshoptFilterName(MeshoptFilter filter) {
  switch (filter) {
    case MeshoptFilter::kNone: return "NONE";
    case MeshoptFilter::kQuaternion: return "QUATERNION";
    case MeshoptFilter::kExponential: return "EXPONENTIAL";
  }
  return "NONE";
}

std::vector<uint8_t> encodeMeshoptStream(const uint8_t* data, size_t count, size_t stride, MeshoptMode mode) {
  setCodecVersions();
  std::vector<uint8_t> stream, check(count * stride);
  if (count == 0) return stream;
  if (mode == MeshoptMode::kAttributes) {
    if (stride == 0 || stride % 4 != 0 || stride > 256) return stream;
    stream.resize(meshopt_encodeVertexBufferBound(count, stride));
    stream.resize(meshopt_encodeVertexBuffer(stream.data(), stream.size(), data, count, stride));
    if (stream.empty() || meshopt_decodeVertexBuffer(check.data(), count, stride, stream.data(), stream.size()) != 0)
      return {};
  } else {
    if ((stride != 2 && stride != 4) || (mode == MeshoptMode::kTriangles && count % 3 != 0)) return stream;
    std::vector<uint32_t> indices(count);
    uint32_t largest = 0;
    for (size_t i = 0; i < count; ++i) {
      if (stride == 2) {
        uint16_t v;
        std::memcpy(&v, data + 2 * i, 2);
        indices[i] = v;
      } else {
        std::memcpy(&indices[i], data + 4 * i, 4);
      }
      largest = std::max(largest, indices[i]);
    }
    const size_t vertices = size_t(largest) + 1;
    if (mode == MeshoptMode::kTriangles) {
      stream.resize(meshopt_encodeIndexBufferBound(count, vertices));
      stream.resize(meshopt_encodeIndexBuffer(stream.data(), stream.size(), indices.data(), count));
      if (stream.empty() || meshopt_decodeIndexBuffer(check.data(), count, stride, stream.data(), stream.size()) != 0)
        return {};
    } else {
      stream.resize(meshopt_encodeIndexSequenceBound(count, vertices));
      stream.resize(meshopt_encodeIndexSequence(stream.data(), stream.size(), indices.data(), count));
      if (stream.empty() || meshopt_decodeIndexSequence(check.data(), count, stride, stream.data(), stream.size()) != 0)
        return {};
    }
  }
  // The codecs are lossless, but the triangle codec may rotate a triangle's
  // vertices: only a stream that gives back these very bytes is used.
  if (std::memcmp(check.data(), data, count * stride) != 0) return {};
  return stream;
}

uint32_t filteredStride(MeshoptFilter filter, uint32_t components) {
  return filter == MeshoptFilter::kQuaternion ? 8 : 4 * components;
}

FilteredBytes filterMeshopt(const float* values, size_t value_count, uint32_t components, MeshoptFilter filter,
                            int bits) {
  FilteredBytes out;
  const size_t elements = components ? value_count / components : 0;
  const uint32_t stride = filteredStride(filter, components);
  out.codec.resize(elements * stride);
  if (elements == 0) return out;
  if (filter == MeshoptFilter::kQuaternion) {
    meshopt_encodeFilterQuat(out.codec.data(), elements, stride, bits, values);
    out.decoded = out.codec;
    meshopt_decodeFilterQuat(out.decoded.data(), elements, stride);
  } else if (filter == MeshoptFilter::kExponential) {
    meshopt_encodeFilterExp(out.codec.data(), elements, stride, bits, values);
    out.decoded = out.codec;
    meshopt_decodeFilterExp(out.decoded.data(), elements, stride);
  } else {
    std::memcpy(out.codec.data(), values, elements * stride);
    out.decoded = out.codec;
  }
  return out;
}

uint32_t attributeStride(uint64_t element_bytes, uint64_t length) {
  if (element_bytes == 0) return length % 4 == 0 ? 4 : 0;
  if (element_bytes % 4 == 0) return element_bytes <= 256 ? uint32_t(element_bytes) : 0;
  const uint64_t lcm = std::lcm(element_bytes, uint64_t(4));
  if (lcm <= 256 && length % lcm == 0) return uint32_t(lcm);
  return length % 4 == 0 ? 4 : 0;
}

uint32_t meshoptComponents(Path path) {
  return path == Path::kRotation ? 4 : path == Path::kWeights ? 1 : 3;
}

Status checkMeshoptFilter(MeshoptFilter filter, int bits, Path path, Interpolation interpolation) {
  switch (filter) {
    case MeshoptFilter::kNone: return Status();
    case MeshoptFilter::kQuaternion:
      if (path != Path::kRotation) return usageError("the QUATERNION filter is for rotations only");
      if (interpolation == Interpolation::kCubicSpline)
        return usageError("the QUATERNION filter cannot store CUBICSPLINE tangents");
      if (bits < 4 || bits > 16) return usageError("QUATERNION filter bits " + std::to_string(bits) + " not in 4..16");
      return Status();
    case MeshoptFilter::kExponential:
      if (bits < 1 || bits > 24) return usageError("EXPONENTIAL filter bits " + std::to_string(bits) + " not in 1..24");
      return Status();
  }
  return usageError("unknown filter");
}

void meshoptFilterValues(const float* values, size_t value_count, uint32_t components, MeshoptFilter filter,
                         int bits, float* out) {
  if (value_count == 0) return;
  if (filter == MeshoptFilter::kNone) {
    if (out != values) std::memmove(out, values, value_count * sizeof(float));
    return;
  }
  const FilteredBytes bytes = filterMeshopt(values, value_count, components, filter, bits);
  const size_t count = bytes.decoded.size() / (filter == MeshoptFilter::kQuaternion ? 2 : 4);
  for (size_t i = 0; i < count; ++i)
    out[i] = filter == MeshoptFilter::kQuaternion ? decodeComponent(bytes.decoded.data() + 2 * i, 5122)
                                                  : decodeComponent(bytes.decoded.data() + 4 * i, 5126);
}

namespace {

// The stream's size for `bytes` as a view of its own in ATTRIBUTES mode (share: less
// the stream's fixed bytes), or the plain bytes where that is not smaller.
uint64_t attributeBytes(std::vector<uint8_t> bytes, uint32_t element_bytes, bool share = false) {
  bytes.resize((bytes.size() + 3) & ~size_t(3), 0);
  const uint32_t stride = attributeStride(element_bytes, bytes.size());
  if (stride == 0) return bytes.size();
  const std::vector<uint8_t> stream =
      encodeMeshoptStream(bytes.data(), bytes.size() / stride, stride, MeshoptMode::kAttributes);
  if (stream.empty()) return bytes.size();
  const uint64_t fixed = share ? std::min<uint64_t>(stream.size(), meshoptStreamFixedBytes(stride)) : 0;
  return std::min<uint64_t>(stream.size() - fixed, bytes.size());
}

std::vector<uint8_t> storedBytes(const float* values, size_t value_count, ComponentType stored) {
  std::vector<uint8_t> bytes;
  bytes.reserve(value_count * componentBytes(stored));
  for (size_t i = 0; i < value_count; ++i) encodeComponent(values[i], stored, &bytes);
  return bytes;
}

}  // namespace

uint64_t meshoptStreamFixedBytes(uint64_t stride) { return 1 + std::max<uint64_t>(stride, 32); }

uint64_t meshoptTimesBytes(const float* times, size_t count, bool share) {
  if (count == 0) return 0;
  std::vector<uint8_t> bytes(count * 4);
  std::memcpy(bytes.data(), times, bytes.size());
  return attributeBytes(std::move(bytes), 4, share);
}

uint64_t meshoptValuesBytes(const float* values, size_t value_count, uint32_t components, ComponentType stored,
                            MeshoptFilter filter, int bits, bool share) {
  if (value_count == 0 || components == 0) return 0;
  if (filter != MeshoptFilter::kNone) {
    FilteredBytes filtered = filterMeshopt(values, value_count, components, filter, bits);
    return attributeBytes(std::move(filtered.codec), filteredStride(filter, components), share);
  }
  return attributeBytes(storedBytes(values, value_count, stored), components * componentBytes(stored), share);
}

uint32_t meshoptValuesStride(uint32_t components, ComponentType stored, MeshoptFilter filter) {
  if (filter != MeshoptFilter::kNone) return filteredStride(filter, components);
  const uint64_t element = uint64_t(components) * componentBytes(stored);
  return element % 4 == 0 && element <= 256 ? uint32_t(element) : 4;
}

}  // namespace animopt::gltf
