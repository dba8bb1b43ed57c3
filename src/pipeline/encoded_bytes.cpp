// Encoded bytes of a plan under EXT_meshopt_compression (see pipeline/encoded_bytes.h).
#include "pipeline/encoded_bytes.h"

#include "animopt/gltf/meshopt_encode.h"
#include "pipeline/layout_bytes.h"

#include <set>
#include <utility>

namespace animopt::pipeline {

uint64_t encodedValueBytes(const gltf::Sampler& sampler, const StorageChoice& choice, const SimplifyResult& r,
                           uint32_t* element_size) {
  const Curve& input = sampler.curve;
  const uint32_t components = gltf::meshoptComponents(input.path);
  const bool filtered = choice.filter != gltf::MeshoptFilter::kNone && r.curve.keyCount() == 0;
  const gltf::MeshoptFilter filter = filtered ? choice.filter : gltf::MeshoptFilter::kNone;
  // The floats the writer encodes, element by element (three a key for CUBICSPLINE):
  // a filter's input (the input's values), else the values as stored.
  std::vector<float> values;
  if (r.curve.keyCount() > 0) {
    values = r.curve.values;
  } else {
    Curve scratch;
    const Curve& from = filtered ? input : storedCurveInto(sampler, choice, &scratch);
    const size_t stride = from.stride();
    values.reserve(r.kept.size() * stride);
    for (uint32_t k : r.kept)
      values.insert(values.end(), from.values.begin() + ptrdiff_t(size_t(k) * stride),
                    from.values.begin() + ptrdiff_t(size_t(k + 1) * stride));
  }
  if (element_size) *element_size = gltf::meshoptValuesStride(components, choice.type, filter);
  return gltf::meshoptValuesBytes(values.data(), values.size(), components, choice.type, filter, choice.filter_bits,
                                  /*share=*/true);
}

uint64_t encodedTimeBytes(const std::vector<float>& times) {
  return gltf::meshoptTimesBytes(times.data(), times.size(), /*share=*/true);
}

uint64_t encodedAnimationBytes(const gltf::Animation& animation, const std::vector<SamplerStorage>& storage,
                               const std::vector<double>& tolerance, const std::vector<SimplifyResult>& results,
                               const std::vector<int>* choice) {
  uint64_t bytes = 0;
  std::set<std::vector<float>> time_sets;
  std::set<std::pair<uint32_t, int>> streams;  // (stride, filter); stride 0: the times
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
      streams.insert({0, 0});
      time_sets.insert(std::move(times));
    }
    const StorageChoice& c = storage[s].choices[storage[s].index(tolerance[s], choice ? (*choice)[s] : -1)];
    uint32_t stride = 0;
    bytes += encodedValueBytes(sampler, c, r, &stride);
    streams.insert({stride, r.curve.keyCount() > 0 ? 0 : int(c.filter)});
  }
  for (const auto& stream : streams) bytes += gltf::meshoptStreamFixedBytes(stream.first == 0 ? 4 : stream.first);
  return bytes;
}

}  // namespace animopt::pipeline
