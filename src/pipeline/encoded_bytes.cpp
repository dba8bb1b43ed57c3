// Encoded bytes of a plan under EXT_meshopt_compression (see pipeline/encoded_bytes.h).
#include "pipeline/encoded_bytes.h"

#include "animopt/gltf/meshopt_filters.h"
#include "pipeline/layout_bytes.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>

namespace animopt::pipeline {

namespace {

// A normalized integer as the writer stores value v (round to nearest, clamped).
template <typename T>
T normalized(float v, float scale, float lo) {
  return T(std::lround(std::clamp(v, lo, 1.0f) * scale));
}

}  // namespace

uint64_t encodedValueBytes(const gltf::Sampler& sampler, const StorageChoice& choice, const SimplifyResult& r,
                           uint32_t* element_size) {
  const Curve& input = sampler.curve;
  const uint32_t d = input.dimension;
  const uint32_t component = gltf::componentBytes(choice.type);
  const uint32_t size = d * component;
  if (element_size) *element_size = 0;
  // The floats as stored, element by element (three a key for CUBICSPLINE).
  std::vector<float> values;
  if (r.curve.keyCount() > 0) {
    values = r.curve.values;
  } else {
    Curve scratch;
    const Curve& stored = storedCurveInto(sampler, choice, &scratch);
    const size_t stride = stored.stride();
    values.reserve(r.kept.size() * stride);
    for (uint32_t k : r.kept)
      values.insert(values.end(), stored.values.begin() + ptrdiff_t(size_t(k) * stride),
                    stored.values.begin() + ptrdiff_t(size_t(k + 1) * stride));
  }
  const size_t count = d > 0 ? values.size() / d : 0;
  if (size == 0 || size % 4 != 0 || size > 256 || count == 0) return uint64_t(count) * size;
  std::vector<uint8_t> words(count * size);
  if (choice.filter != gltf::MeshoptFilter::kNone && r.curve.keyCount() == 0) {
    // The filter's words from the input's values (as the writer encodes them).
    std::vector<float> original;
    original.reserve(r.kept.size() * d);
    for (uint32_t k : r.kept) original.insert(original.end(), input.keyValue(k), input.keyValue(k) + d);
    if (choice.filter == gltf::MeshoptFilter::kQuaternion)
      gltf::quaternionFilter(original.data(), r.kept.size(), choice.filter_bits,
                             reinterpret_cast<int16_t*>(words.data()), nullptr);
    else
      gltf::exponentialFilter(original.data(), r.kept.size(), d, choice.filter_bits,
                              reinterpret_cast<uint32_t*>(words.data()), nullptr);
  } else {
    for (size_t i = 0; i < values.size(); ++i) {
      uint8_t* at = words.data() + i * component;
      switch (choice.type) {
        case gltf::ComponentType::kFloat: std::memcpy(at, &values[i], 4); break;
        case gltf::ComponentType::kShort: {
          const int16_t c = normalized<int16_t>(values[i], 32767.0f, -1.0f);
          std::memcpy(at, &c, 2);
          break;
        }
        case gltf::ComponentType::kUnsignedShort: {
          const uint16_t c = normalized<uint16_t>(values[i], 65535.0f, 0.0f);
          std::memcpy(at, &c, 2);
          break;
        }
        case gltf::ComponentType::kByte: *at = uint8_t(normalized<int8_t>(values[i], 127.0f, -1.0f)); break;
        case gltf::ComponentType::kUnsignedByte: *at = normalized<uint8_t>(values[i], 255.0f, 0.0f); break;
      }
    }
  }
  if (element_size) *element_size = size;
  const size_t encoded = gltf::encodedAttributeBytes(words.data(), count, size);
  const size_t fixed = gltf::attributeStreamOverhead(size);
  return encoded > fixed ? encoded - fixed : 0;
}

uint64_t encodedTimeBytes(const std::vector<float>& times) {
  if (times.empty()) return 0;
  const size_t encoded = gltf::encodedAttributeBytes(times.data(), times.size(), 4);
  const size_t fixed = gltf::attributeStreamOverhead(4);
  return encoded > fixed ? encoded - fixed : 0;
}

uint64_t encodedAnimationBytes(const gltf::Animation& animation, const std::vector<SamplerStorage>& storage,
                               const std::vector<double>& tolerance, const std::vector<SimplifyResult>& results,
                               const std::vector<int>* choice) {
  uint64_t bytes = 0;
  std::set<std::vector<float>> time_sets;
  std::set<uint32_t> streams;
  for (uint32_t s = 0; s < animation.samplers.size(); ++s) {
    const gltf::Sampler& sampler = animation.samplers[s];
    if (!sampler.simplifiable) {
      bytes += gltf::storedKeyBytes(sampler, sampler.curve.keyCount(), sampler.curve.interpolation);
      continue;
    }
    const SimplifyResult& r = results[s];
    if (r.kept.empty()) continue;
    std::vector<float> times = keptTimes(sampler, r);
    if (time_sets.count(times) == 0) {
      bytes += encodedTimeBytes(times);
      streams.insert(0);
      time_sets.insert(std::move(times));
    }
    uint32_t size = 0;
    bytes += encodedValueBytes(sampler, storage[s].choices[storage[s].index(tolerance[s], choice ? (*choice)[s] : -1)],
                               r, &size);
    if (size > 0) streams.insert(size);
  }
  for (uint32_t size : streams) bytes += gltf::attributeStreamOverhead(size == 0 ? 4 : size);
  return bytes;
}

}  // namespace animopt::pipeline
