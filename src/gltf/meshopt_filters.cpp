// The planner's view of EXT_meshopt_compression (see animopt/gltf/meshopt_filters.h).
#include "animopt/gltf/meshopt_filters.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <cstring>
#include <mutex>
#include <vector>

namespace animopt::gltf {

namespace {

// The extension specifies vertex codec version 0: set once, before any encoding.
void useVersionZero() {
  static std::once_flag once;
  std::call_once(once, [] { meshopt_encodeVertexVersion(0); });
}

}  // namespace

void quaternionFilter(const float* quaternions, size_t count, int bits, int16_t* encoded, float* decoded) {
  if (count == 0) return;
  bits = std::clamp(bits, kQuaternionFilterMinBits, kQuaternionFilterMaxBits);
  std::vector<int16_t> words(count * 4);
  meshopt_encodeFilterQuat(words.data(), count, 8, bits, quaternions);
  if (encoded) std::memcpy(encoded, words.data(), words.size() * sizeof(int16_t));
  if (!decoded) return;
  meshopt_decodeFilterQuat(words.data(), count, 8);
  for (size_t i = 0; i < words.size(); ++i) decoded[i] = std::max(float(words[i]) / 32767.0f, -1.0f);
}

void exponentialFilter(const float* values, size_t count, size_t dimension, int bits, uint32_t* encoded,
                       float* decoded) {
  if (count == 0 || dimension == 0) return;
  bits = std::clamp(bits, kExponentialFilterMinBits, kExponentialFilterMaxBits);
  std::vector<uint32_t> words(count * dimension);
  meshopt_encodeFilterExp(words.data(), count, dimension * 4, bits, values);
  if (encoded) std::memcpy(encoded, words.data(), words.size() * sizeof(uint32_t));
  if (!decoded) return;
  meshopt_decodeFilterExp(words.data(), count, dimension * 4);
  std::memcpy(decoded, words.data(), words.size() * sizeof(float));
}

size_t encodedAttributeBytes(const void* data, size_t count, size_t size) {
  useVersionZero();
  std::vector<unsigned char> out(meshopt_encodeVertexBufferBound(count, size));
  return meshopt_encodeVertexBuffer(out.data(), out.size(), data, count, size);
}

size_t attributeStreamOverhead(size_t size) { return 1 + std::max<size_t>(size, 32); }

}  // namespace animopt::gltf
