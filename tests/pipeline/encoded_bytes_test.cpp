// Encoded bytes of a plan under --compress (pipeline/encoded_bytes.h) on hand-made
// samplers: what the planner prices candidates by. Each figure is meshoptimizer's
// vertex codec (gltf/meshopt_encode.h) on the data as the writer lays it out, the
// stream's fixed part counted once an animation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "animopt/gltf/meshopt_encode.h"
#include "pipeline/encoded_bytes.h"
#include "pipeline/storage.h"

namespace animopt::pipeline {
namespace {

// A LINEAR sampler of `keys` keys at 30 Hz turning about Z by 0.6 sin(2 pi t) rad
// (rotation), or moving along X by the same in model units (translation).
gltf::Sampler swinging(Path path, int keys) {
  gltf::Sampler sampler;
  sampler.used = sampler.simplifiable = true;
  sampler.curve.path = path;
  sampler.curve.dimension = path == Path::kRotation ? 4 : 3;
  sampler.curve.interpolation = Interpolation::kLinear;
  std::vector<float> times;
  for (int k = 0; k < keys; ++k) {
    const double t = k / 30.0, a = 0.6 * std::sin(2 * M_PI * t);
    times.push_back(float(t));
    if (path == Path::kRotation)
      sampler.curve.values.insert(sampler.curve.values.end(), {0.0f, 0.0f, float(std::sin(a / 2)), float(std::cos(a / 2))});
    else
      sampler.curve.values.insert(sampler.curve.values.end(), {float(a), 0.25f, -1.0f});
  }
  sampler.curve.times = times;
  return sampler;
}

SimplifyResult everyKey(const gltf::Sampler& sampler) {
  SimplifyResult r;
  for (uint32_t k = 0; k < sampler.curve.keyCount(); ++k) r.kept.push_back(k);
  return r;
}

// The index of the choice with this filter and bits (or the unfiltered `type`).
size_t choiceOf(const SamplerStorage& storage, gltf::MeshoptFilter filter, int bits,
                gltf::ComponentType type = gltf::ComponentType::kShort) {
  for (size_t i = 0; i < storage.choices.size(); ++i)
    if (storage.choices[i].filter == filter && (filter != gltf::MeshoptFilter::kNone || storage.choices[i].type == type) &&
        storage.choices[i].filter_bits == bits)
      return i;
  ADD_FAILURE() << "no such choice";
  return 0;
}

TEST(EncodedBytes, TimesAreTheCodecsBytesLessTheStreamsFixedPart) {
  const gltf::Sampler sampler = swinging(Path::kRotation, 41);
  const std::vector<float> times = sampler.curve.times.vector();
  EXPECT_EQ(gltf::meshoptStreamFixedBytes(4), 33u);
  EXPECT_EQ(gltf::meshoptStreamFixedBytes(12), 33u);
  EXPECT_EQ(gltf::meshoptStreamFixedBytes(64), 65u);
  // 41 float times at 30 Hz: 164 bytes as they are; their own stream, 172 bytes, is
  // not smaller (float times hardly compress: their low bytes change unevenly), so a
  // view of their own stays plain; their share of a times view is 172 - 33.
  EXPECT_EQ(gltf::meshoptTimesBytes(times.data(), times.size()), 164u);
  EXPECT_EQ(encodedTimeBytes(times), 139u);
  EXPECT_EQ(encodedTimeBytes({}), 0u);  // (no null pointer reaches a memcpy: UBSan)
  EXPECT_EQ(gltf::meshoptValuesBytes(nullptr, 0, 4, gltf::ComponentType::kShort, gltf::MeshoptFilter::kQuaternion, 12), 0u);
}

TEST(EncodedBytes, FewerQuaternionBitsEncodeSmaller) {
  const gltf::Sampler sampler = swinging(Path::kRotation, 41);
  const SamplerStorage storage = storageOf(sampler, true, true);
  const SimplifyResult all = everyKey(sampler);
  const uint64_t plain_short =
      encodedValueBytes(sampler, storage.choices[choiceOf(storage, gltf::MeshoptFilter::kNone, 0)], all);
  std::vector<uint64_t> filtered;
  for (int bits : {16, 12, 8}) {
    uint32_t size = 0;
    filtered.push_back(
        encodedValueBytes(sampler, storage.choices[choiceOf(storage, gltf::MeshoptFilter::kQuaternion, bits)], all, &size));
    EXPECT_EQ(size, 8u);
  }
  // 41 keys of 8 bytes (328 as they are): SHORT codes, then the filter's words.
  EXPECT_EQ(plain_short, 144u);
  EXPECT_EQ(filtered, (std::vector<uint64_t>{95, 64, 55}));
  // A share is the stream less its 33 fixed bytes; the filter's words are what the
  // codec encodes (not the decoded SHORT codes, which compress no better than SHORT).
  const std::vector<float>& q = sampler.curve.values;
  EXPECT_EQ(filtered[1] + 33, gltf::meshoptValuesBytes(q.data(), q.size(), 4, gltf::ComponentType::kShort,
                                                       gltf::MeshoptFilter::kQuaternion, 12));
  std::vector<float> decoded(q.size());
  gltf::meshoptFilterValues(q.data(), q.size(), 4, gltf::MeshoptFilter::kQuaternion, 12, decoded.data());
  EXPECT_GT(gltf::meshoptValuesBytes(decoded.data(), decoded.size(), 4, gltf::ComponentType::kShort,
                                     gltf::MeshoptFilter::kNone, 0, true),
            filtered[1]);
  // Every other key: fewer bytes than every key, more than half.
  SimplifyResult half;
  for (uint32_t k = 0; k < 41; k += 2) half.kept.push_back(k);
  const uint64_t half_bytes =
      encodedValueBytes(sampler, storage.choices[choiceOf(storage, gltf::MeshoptFilter::kQuaternion, 12)], half);
  EXPECT_LT(half_bytes, filtered[1]);
  EXPECT_GT(2 * half_bytes, filtered[1]);
}

TEST(EncodedBytes, TheAnimationPaysEachStreamsFixedPartOnce) {
  gltf::Animation animation;
  animation.samplers = {swinging(Path::kRotation, 41), swinging(Path::kRotation, 41), swinging(Path::kTranslation, 41)};
  std::vector<SamplerStorage> storage;
  for (const gltf::Sampler& s : animation.samplers) storage.push_back(storageOf(s, true, true));
  std::vector<SimplifyResult> results;
  for (const gltf::Sampler& s : animation.samplers) results.push_back(everyKey(s));
  const std::vector<double> tolerance(3, 1.0);
  const std::vector<int> choice = {int(choiceOf(storage[0], gltf::MeshoptFilter::kQuaternion, 12)),
                                   int(choiceOf(storage[1], gltf::MeshoptFilter::kQuaternion, 8)),
                                   int(choiceOf(storage[2], gltf::MeshoptFilter::kExponential, 12))};
  uint64_t sum = encodedTimeBytes(animation.samplers[0].curve.times.vector());  // one times set
  for (size_t s = 0; s < 3; ++s)
    sum += encodedValueBytes(animation.samplers[s], storage[s].choices[size_t(choice[s])], results[s]);
  // Streams: times (4-byte elements), rotations (8), translations (12): 33 bytes each.
  EXPECT_EQ(encodedAnimationBytes(animation, storage, tolerance, results, &choice), sum + 3 * 33);
  // Unfiltered (pick at tolerance 1: BYTE rotations, 4-byte elements, and FLOAT
  // translations) encodes larger here than the filtered plan.
  EXPECT_GT(encodedAnimationBytes(animation, storage, {1e-6, 1e-6, 1e-6}, results), sum + 3 * 33);
}

}  // namespace
}  // namespace animopt::pipeline
