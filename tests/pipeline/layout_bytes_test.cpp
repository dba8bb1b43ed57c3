// Byte estimates of a reduced animation (pipeline/layout_bytes.h) against what
// saveMemory writes for the same edits, on a five-key document; and the shared key
// times pass.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../gltf/gltf_builder.h"
#include "pipeline/layout_bytes.h"
#include "pipeline/storage.h"

namespace animopt::pipeline {
namespace {

using gltf::testing::GltfBuilder;

// Two nodes, five keys at 0, 0.5 .. 2 s in one times accessor: sampler 0 moves
// node 0 along x (0, 2, 2, 3, 4), sampler 1 node 1 along y (the same, or along x
// where `same_values`), sampler 2 turns node 1 about Z by 0, 20, 40, 60, 80 degrees.
Result<gltf::Document> fiveKeys(bool same_values = false) {
  GltfBuilder b;
  b.addNode({{"name", "a"}});
  b.addNode({{"name", "b"}});
  b.push("scenes", {{"nodes", {0, 1}}});
  const int times = b.addFloats({0, 0.5f, 1, 1.5f, 2}, "SCALAR");
  const std::vector<float> x = {0, 0, 0, 2, 0, 0, 2, 0, 0, 3, 0, 0, 4, 0, 0};
  b.addChannel(b.addSampler(times, b.addFloats(x, "VEC3")), 0, "translation");
  const std::vector<float> y = {0, 0, 0, 0, 2, 0, 0, 2, 0, 0, 3, 0, 0, 4, 0};
  b.addChannel(b.addSampler(times, b.addFloats(same_values ? x : y, "VEC3")), 1, "translation");
  std::vector<float> q;
  for (int k = 0; k < 5; ++k) {
    const double half = 20.0 * k * M_PI / 360.0;
    q.insert(q.end(), {0.0f, 0.0f, float(std::sin(half)), float(std::cos(half))});
  }
  b.addChannel(b.addSampler(times, b.addFloats(q, "VEC4")), 1, "rotation");
  return gltf::testing::loadGlb(b);
}

SimplifyResult keys(std::vector<uint32_t> kept) {
  SimplifyResult r;
  r.kept = std::move(kept);
  return r;
}

// The animation bytes saveMemory writes for `results` (each sampler's kept keys,
// stored as storage picks at `tolerance`).
uint64_t writtenBytes(const gltf::Document& doc, const std::vector<SamplerStorage>& storage,
                      const std::vector<double>& tolerance, const std::vector<SimplifyResult>& results) {
  std::vector<gltf::SamplerEdit> edits;
  for (uint32_t s = 0; s < results.size(); ++s) {
    gltf::SamplerEdit edit;
    edit.sampler = s;
    edit.kept = results[s].kept;
    edit.interpolation = results[s].interpolation;
    const StorageChoice& choice = storage[s].choices[storage[s].pick(tolerance[s])];
    if (!choice.original) {
      edit.set_output_component = true;
      edit.output_component = choice.type;
    }
    edits.push_back(std::move(edit));
  }
  gltf::SaveStats stats;
  Result<std::vector<gltf::OutputFile>> files =
      gltf::saveMemory(doc, edits, gltf::FileFormat::kGlb, "out.glb", {}, &stats);
  EXPECT_TRUE(files.ok()) << files.status().message();
  return stats.animation_bytes;
}

struct LayoutBytesFiveKeys : ::testing::Test {
  void SetUp() override {
    Result<gltf::Document> loaded = fiveKeys();
    ASSERT_TRUE(loaded.ok()) << loaded.status().message();
    doc = std::move(loaded.value());
    for (const gltf::Sampler& sampler : doc.animations()[0].samplers) storage.push_back(storageOf(sampler, true));
  }
  gltf::Document doc;
  std::vector<SamplerStorage> storage;
};

TEST_F(LayoutBytesFiveKeys, TheInputsOwnBytes) {
  // One times accessor (5 x 4), two VEC3 (5 x 12 each) and one VEC4 (5 x 16) of floats.
  EXPECT_EQ(doc.animationBytes(), 20u + 60 + 60 + 80);
}

TEST_F(LayoutBytesFiveKeys, EqualKeySetsCountTheirTimesOnce) {
  const gltf::Animation& animation = doc.animations()[0];
  // Translations keep keys 0, 2, 4 (both); the rotation all five, as floats (a
  // tolerance of 0: no rounding fits).
  const std::vector<double> tolerance = {0.1, 0.1, 0.0};
  const std::vector<SimplifyResult> results = {keys({0, 2, 4}), keys({0, 2, 4}), keys({0, 1, 2, 3, 4})};
  EXPECT_EQ(valueBytesPerKey(animation.samplers[0], storage[0], 0.1, results[0]), 12u);
  EXPECT_EQ(ownKeyBytes(animation.samplers[0], storage[0], 0.1, results[0]), 3u * (4 + 12));
  EXPECT_EQ(ownKeyBytes(animation.samplers[2], storage[2], 0.0, results[2]), 5u * (4 + 16));
  // Times: {0, 1, 2} once (12) and all five (20); values 36 + 36 + 80.
  const uint64_t estimate = estimatedAnimationBytes(animation, storage, tolerance, results);
  EXPECT_EQ(estimate, 12u + 20 + 36 + 36 + 80);
  EXPECT_EQ(writtenBytes(doc, storage, tolerance, results), estimate);
}

TEST_F(LayoutBytesFiveKeys, ShortRotationsTakeEightBytesAKey) {
  const gltf::Animation& animation = doc.animations()[0];
  // At 0.01 rad the rotation's SHORT rounding fits its quarter; BYTE's (about 0.01
  // rad) does not fit a tenth.
  const std::vector<double> tolerance = {0.1, 0.1, 0.01};
  const StorageChoice& choice = storage[2].choices[storage[2].pick(0.01)];
  ASSERT_EQ(choice.type, gltf::ComponentType::kShort);
  const std::vector<SimplifyResult> results = {keys({0, 4}), keys({0, 1, 4}), keys({0, 1, 2, 3, 4})};
  EXPECT_EQ(valueBytesPerKey(animation.samplers[2], storage[2], 0.01, results[2]), 8u);
  // Times {0, 2}, {0, 0.5, 2}, all five: 8 + 12 + 20; values 24 + 36 + 40.
  const uint64_t estimate = estimatedAnimationBytes(animation, storage, tolerance, results);
  EXPECT_EQ(estimate, 8u + 12 + 20 + 24 + 36 + 40);
  EXPECT_EQ(writtenBytes(doc, storage, tolerance, results), estimate);
}

TEST_F(LayoutBytesFiveKeys, CubicKeysCountThreeValues) {
  const gltf::Animation& animation = doc.animations()[0];
  SimplifyResult cubic = keys({0, 4});
  cubic.interpolation = Interpolation::kCubicSpline;
  EXPECT_EQ(valueBytesPerKey(animation.samplers[0], storage[0], 0.1, cubic), 36u);
  EXPECT_EQ(ownKeyBytes(animation.samplers[0], storage[0], 0.1, cubic), 2u * (4 + 36));
}

TEST_F(LayoutBytesFiveKeys, SharedKeyTimesWhereTheyCostLess) {
  const gltf::Animation& animation = doc.animations()[0];
  const std::vector<double> tolerance = {0.1, 0.1, 0.0};
  // The rotation keeps every key (its times are needed anyway); translation 0 keeps
  // four of five: 4 x (4 + 12) = 64 bytes with its own times, 5 x 12 = 60 reading the
  // rotation's. Translation 1 keeps two: 32 bytes, less than 60 (left as it is).
  std::vector<SimplifyResult> results = {keys({0, 1, 3, 4}), keys({0, 4}), keys({0, 1, 2, 3, 4})};
  const uint64_t before = estimatedAnimationBytes(animation, storage, tolerance, results);
  EXPECT_EQ(before, (16u + 48) + (8 + 24) + (20 + 80));
  std::vector<std::pair<uint32_t, std::vector<uint32_t>>> replaced;
  ASSERT_TRUE(shareFullKeySets(animation, storage, tolerance, &results, &replaced));
  ASSERT_EQ(replaced.size(), 1u);
  EXPECT_EQ(replaced[0].first, 0u);
  EXPECT_EQ(replaced[0].second, (std::vector<uint32_t>{0, 1, 3, 4}));
  EXPECT_EQ(results[0].kept.size(), 5u);
  EXPECT_EQ(results[1].kept.size(), 2u);
  const uint64_t after = estimatedAnimationBytes(animation, storage, tolerance, results);
  EXPECT_EQ(after, before - 4);
  EXPECT_EQ(writtenBytes(doc, storage, tolerance, results), after);
}

TEST(LayoutBytes, IdenticalValuesAreWrittenOnceButEstimatedTwice) {
  // Both translations move along x with the same keys kept: the writer stores the
  // two identical value accessors once (36 bytes less); the estimate counts each.
  Result<gltf::Document> loaded = fiveKeys(/*same_values=*/true);
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  const gltf::Document& doc = loaded.value();
  std::vector<SamplerStorage> storage;
  for (const gltf::Sampler& sampler : doc.animations()[0].samplers) storage.push_back(storageOf(sampler, true));
  const std::vector<double> tolerance = {0.1, 0.1, 0.0};
  const std::vector<SimplifyResult> results = {keys({0, 2, 4}), keys({0, 2, 4}), keys({0, 1, 2, 3, 4})};
  EXPECT_EQ(estimatedAnimationBytes(doc.animations()[0], storage, tolerance, results), 184u);
  EXPECT_EQ(writtenBytes(doc, storage, tolerance, results), 148u);
}

TEST_F(LayoutBytesFiveKeys, KeptTimesOfOneKeyAreTheFirstTime) {
  const gltf::Sampler& sampler = doc.animations()[0].samplers[0];
  EXPECT_EQ(keptTimes(sampler, keys({3})), (std::vector<float>{0.0f}));
  EXPECT_EQ(keptTimes(sampler, keys({1, 3})), (std::vector<float>{0.5f, 1.5f}));
}

}  // namespace
}  // namespace animopt::pipeline
