// The world planner's steps (pipeline/world_planner.h) on a three-node chain:
// the first uniform split of the bound (base tolerances), the search, and the
// refinement, each verified against the bound.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <vector>

#include "../gltf/gltf_builder.h"
#include "animopt/world.h"
#include "pipeline/encoded_bytes.h"
#include "pipeline/layout_bytes.h"
#include "pipeline/sampler_reduce.h"
#include "pipeline/storage.h"
#include "pipeline/world_planner.h"

namespace animopt::pipeline {
namespace {

using gltf::testing::GltfBuilder;
using gltf::testing::OJson;

// Rotations about Z by amplitude * sin(pi t) at 17 keys over 2 seconds.
std::vector<float> swing(double amplitude) {
  std::vector<float> q;
  for (int k = 0; k < 17; ++k) {
    const double half = 0.5 * amplitude * std::sin(M_PI * 0.125 * k);
    q.insert(q.end(), {0.0f, 0.0f, float(std::sin(half)), float(std::cos(half))});
  }
  return q;
}

// root (0) -> upper (1, 1 m along X) -> lower (2, 1 m along X); each turns about Z
// (0.5, 0.8 and 1.0 rad amplitude), and lower also has a translation channel that
// stays at its rest value (a static channel): `lower_rest`, by default (1, 0, 0).
//   root ---1 m--- upper ---1 m--- lower
Result<gltf::Document> chain(std::array<float, 3> lower_rest = {1.0f, 0.0f, 0.0f}) {
  GltfBuilder b;
  b.addNode({{"name", "root"}, {"children", {1}}});
  b.addNode({{"name", "upper"}, {"translation", {1, 0, 0}}, {"children", {2}}});
  b.addNode({{"name", "lower"}, {"translation", {lower_rest[0], lower_rest[1], lower_rest[2]}}});
  b.push("scenes", {{"nodes", {0}}});
  std::vector<float> times;
  for (int k = 0; k < 17; ++k) times.push_back(0.125f * float(k));
  const int input = b.addFloats(times, "SCALAR");
  const double amplitude[3] = {0.5, 0.8, 1.0};
  for (int n = 0; n < 3; ++n) b.addChannel(b.addSampler(input, b.addFloats(swing(amplitude[n]), "VEC4")), n, "rotation");
  std::vector<float> rest;
  for (int k = 0; k < 17; ++k) rest.insert(rest.end(), lower_rest.begin(), lower_rest.end());
  b.addChannel(b.addSampler(input, b.addFloats(rest, "VEC3")), 2, "translation");
  return gltf::testing::loadGlb(b);
}

// The bounds as optimizeDocument derives them: 1 cm everywhere, shell points at 10 cm.
WorldBounds boundsOf(const gltf::Document& doc, double max_error, double shell) {
  WorldBounds bounds;
  bounds.skeleton = gltf::skeletonOf(doc);
  bounds.shell = shell;
  bounds.node_bound.assign(doc.nodes().size(), max_error);
  bounds.levers = restLeverArms(bounds.skeleton, shell);
  bounds.parent_scales = parentWorldScales(bounds.skeleton);
  return bounds;
}

OptimizeOptions worldOptions() {
  OptimizeOptions options;
  options.max_error = {0.01, false};
  options.shell_distance = {0.1, false};
  options.threads = 1;
  return options;
}

struct WorldPlannerChain : ::testing::Test {
  void SetUp() override {
    Result<gltf::Document> loaded = chain();
    ASSERT_TRUE(loaded.ok()) << loaded.status().message();
    doc = std::move(loaded.value());
    bounds = boundsOf(doc, 0.01, 0.1);
    for (const gltf::Sampler& sampler : doc.animations()[0].samplers) storage.push_back(storageOf(sampler, true));
  }
  gltf::Document doc;
  OptimizeOptions options = worldOptions();
  WorldBounds bounds;
  std::vector<SamplerStorage> storage;
};

TEST_F(WorldPlannerChain, TheFirstSplitGivesEachMovingChannelItsShareOfTheChain) {
  // Lever arms: from each joint to the farthest point it moves (the chain's end plus
  // the shell distance).
  ASSERT_EQ(bounds.levers.size(), 3u);
  EXPECT_DOUBLE_EQ(bounds.levers[0], 2.1);
  EXPECT_DOUBLE_EQ(bounds.levers[1], 1.1);
  EXPECT_DOUBLE_EQ(bounds.levers[2], 0.1);
  SimplifyCache cache;
  WorldPlanner planner(doc, 0, options, storage, bounds, &cache);
  // Three rotations move the chain's end: each takes a third of the 1 cm bound,
  // as an angle at its lever arm (radians).
  for (size_t n = 0; n < 3; ++n) {
    EXPECT_TRUE(planner.isLive(n)) << n;
    EXPECT_DOUBLE_EQ(planner.baseTolerance(n), 0.01 / 3 / bounds.levers[n]) << n;
  }
  // The translation that stays at its rest value is static: it takes none of the
  // chain's count, and keeps its own share (1 cm over the four channels above the
  // end, as a distance in the parent's units).
  EXPECT_FALSE(planner.isLive(3));
  EXPECT_DOUBLE_EQ(planner.baseTolerance(3), 0.01 / 4);
  // Nothing was verified or reduced to make them.
  EXPECT_EQ(cache.verified_work, 0.0);
}

TEST_F(WorldPlannerChain, TheSearchHoldsTheBound) {
  SimplifyCache cache;
  WorldPlan plan = WorldPlanner(doc, 0, options, storage, bounds, &cache).searchSplit();
  ASSERT_TRUE(plan.found);
  EXPECT_FALSE(plan.heavy);
  EXPECT_LE(plan.error.max_error, 0.01);
  EXPECT_GT(plan.error.max_error, 0.0);
  for (double e : plan.error.node_max_error) EXPECT_LE(e, 0.01);
  ASSERT_EQ(plan.simplified.size(), 4u);
  std::vector<size_t> keys;
  for (const SimplifyResult& r : plan.simplified) keys.push_back(r.kept.size());
  // Both upper rotations keep 16 of 17 keys, the lower one 6, the static translation 1.
  EXPECT_EQ(keys, (std::vector<size_t>{16, 16, 6, 1}));
  // 22 verifications asked for by the steps; 15 of them measure a plan measured
  // before (the memo's: the same curves, the same error), 3 of the others the
  // nodes below the samplers that differ from a plan measured before only; then the
  // plan found once whole (its last measure was partial).
  EXPECT_EQ(plan.passes, 8);
  EXPECT_EQ(cache.verified_hits, 15);
  EXPECT_EQ(cache.partial_passes, 3);
  EXPECT_NEAR(plan.error.max_error, 0.0091476559513398795, 1e-12);  // as stored (SHORT keys off unit length)
  EXPECT_NEAR(plan.tolerance[0], 0.0070498575040681653, 1e-15);
  EXPECT_NEAR(plan.tolerance[1], 0.013458818871402862, 1e-15);
  EXPECT_NEAR(plan.tolerance[2], 0.14804700758543146, 1e-14);
  // The tolerances found are a common factor (at least 1) on the base ones.
  WorldPlanner fresh(doc, 0, options, storage, bounds, &cache);
  for (size_t s = 0; s < 3; ++s) EXPECT_GE(plan.tolerance[s], fresh.baseTolerance(s)) << s;
}

TEST_F(WorldPlannerChain, RefiningTheSearchedPlanHoldsTheBound) {
  SimplifyCache cache;
  WorldPlan searched = WorldPlanner(doc, 0, options, storage, bounds, &cache).searchSplit();
  ASSERT_TRUE(searched.found);
  const gltf::Animation& animation = doc.animations()[0];
  const uint64_t searched_bytes =
      estimatedAnimationBytes(animation, storage, searched.tolerance, searched.simplified);
  const WorldPlan before = searched;  // refine moves the results from its start
  const int searched_hits = cache.verified_hits;
  WorldPlan refined = WorldPlanner(doc, 0, options, storage, bounds, &cache).refine(&searched);
  ASSERT_TRUE(refined.found);
  EXPECT_LE(refined.error.max_error, 0.01);
  for (double e : refined.error.node_max_error) EXPECT_LE(e, 0.01);
  const uint64_t refined_bytes =
      estimatedAnimationBytes(animation, storage, refined.tolerance, refined.simplified, &refined.choice);
  // Step 5c stores the two upper rotations as SHORT with every key on the input's
  // shared times, the rounding taking the whole of their tolerance (the fixed rule
  // of the steps before, a quarter of it, keeps FLOAT there: pick); the lower one
  // stays BYTE at 6 keys, the translation one key. 408 bytes -> 404: 17 x 4 shared
  // times + 2 x 17 x 8, 6 x (4 + 4), 4 + 12.
  EXPECT_EQ(searched_bytes, 408u);
  EXPECT_EQ(refined_bytes, 404u);
  auto typeOf = [&](size_t s) { return storage[s].choices[storage[s].index(refined.tolerance[s], refined.choice[s])].type; };
  std::vector<size_t> keys;
  for (const SimplifyResult& r : refined.simplified) keys.push_back(r.kept.size());
  EXPECT_EQ(keys, (std::vector<size_t>{17, 17, 6, 1}));
  ASSERT_EQ(refined.choice.size(), 4u);
  EXPECT_EQ(typeOf(0), gltf::ComponentType::kShort);
  EXPECT_EQ(storage[0].choices[storage[0].pick(refined.tolerance[0])].type, gltf::ComponentType::kFloat);
  EXPECT_DOUBLE_EQ(refined.tolerance[0], storage[0].choices[refined.choice[0]].error);
  EXPECT_EQ(typeOf(1), gltf::ComponentType::kShort);
  EXPECT_EQ(storage[1].choices[storage[1].pick(refined.tolerance[1])].type, gltf::ComponentType::kFloat);
  EXPECT_EQ(typeOf(2), gltf::ComponentType::kByte);
  EXPECT_EQ(refined.choice[3], -1);
  // 27 asked for, 16 of them known; and the plan once whole.
  EXPECT_EQ(refined.passes, 12);
  EXPECT_EQ(cache.verified_hits - searched_hits, 16);
}

// --compress: step 5c prices candidates by their encoded bytes and may filter. The
// steps before never take a filter (pick), so the searched plan is the uncompressed
// one; the refined plan verifies with fewer encoded bytes, its rotations through the
// QUATERNION filter.
TEST_F(WorldPlannerChain, CompressedPlansAreChosenByTheirEncodedBytes) {
  options.compress = true;
  std::vector<SamplerStorage> filtered;
  for (const gltf::Sampler& sampler : doc.animations()[0].samplers) filtered.push_back(storageOf(sampler, true, true));
  SimplifyCache cache;
  WorldPlan searched = WorldPlanner(doc, 0, options, filtered, bounds, &cache).searchSplit();
  ASSERT_TRUE(searched.found);
  const gltf::Animation& animation = doc.animations()[0];
  const uint64_t searched_bytes = encodedAnimationBytes(animation, filtered, searched.tolerance, searched.simplified);
  const int searched_hits = cache.verified_hits;
  WorldPlan refined = WorldPlanner(doc, 0, options, filtered, bounds, &cache).refine(&searched);
  ASSERT_TRUE(refined.found);
  EXPECT_LE(refined.error.max_error, 0.01);
  for (double e : refined.error.node_max_error) EXPECT_LE(e, 0.01);
  const uint64_t refined_bytes =
      encodedAnimationBytes(animation, filtered, refined.tolerance, refined.simplified, &refined.choice);
  std::vector<size_t> keys;
  std::vector<int> bits;
  for (size_t s = 0; s < refined.simplified.size(); ++s) {
    keys.push_back(refined.simplified[s].kept.size());
    const StorageChoice& c = filtered[s].choices[filtered[s].index(refined.tolerance[s], refined.choice[s])];
    bits.push_back(c.filter == gltf::MeshoptFilter::kNone ? 0 : c.filter_bits);
  }
  // 319 encoded bytes -> 260: every key of the three rotations through 10, 11 and 10
  // bits on the input's shared times, the translation one key (unfiltered: a one-key
  // channel is not in play). (With 16 to 6 bits offered: 268, the lower rotation at 9
  // keys and 7 bits.)
  EXPECT_EQ(searched_bytes, 319u);
  EXPECT_EQ(refined_bytes, 260u);
  EXPECT_EQ(keys, (std::vector<size_t>{17, 17, 17, 1}));
  EXPECT_EQ(bits, (std::vector<int>{10, 11, 10, 0}));
  // 28 asked for, 13 of them known; and the plan once whole.
  EXPECT_EQ(refined.passes, 16);
  EXPECT_EQ(cache.verified_hits - searched_hits, 13);
  EXPECT_LT(refined_bytes, searched_bytes);
}

// --compress, step 7: a static translation's one value (the node's rest, 1.0123457 m
// along X and a few micrometres off the axis) is rounded to a power-of-two step
// within a quarter of the room its subtree has left, so that its floats' low bytes
// are zero (the codec stores them in no bits); the plan verifies with it, once more.
TEST(WorldPlannerCompressed, OneKeyValuesAreRoundedWithinTheRoomLeft) {
  Result<gltf::Document> loaded = chain({1.0123457f, 3e-6f, -2e-6f});
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  const gltf::Document& doc = loaded.value();
  const WorldBounds bounds = boundsOf(doc, 0.01, 0.1);
  OptimizeOptions options = worldOptions();
  std::vector<SamplerStorage> filtered;
  for (const gltf::Sampler& sampler : doc.animations()[0].samplers) filtered.push_back(storageOf(sampler, true, true));
  int hits[2] = {0, 0};  // refine's verifications of plans measured before
  auto plan = [&](bool compress) {
    options.compress = compress;
    SimplifyCache cache;
    WorldPlan searched = WorldPlanner(doc, 0, options, filtered, bounds, &cache).searchSplit();
    const int searched_hits = cache.verified_hits;
    WorldPlan refined = WorldPlanner(doc, 0, options, filtered, bounds, &cache).refine(&searched);
    hits[compress] = cache.verified_hits - searched_hits;
    return refined;
  };
  const WorldPlan plain = plan(false), compressed = plan(true);
  ASSERT_TRUE(plain.found && compressed.found);
  const Curve& exact = plain.simplified[3].curve;
  const Curve& rounded = compressed.simplified[3].curve;
  ASSERT_EQ(exact.keyCount(), 1u);
  ASSERT_EQ(rounded.keyCount(), 1u);
  EXPECT_EQ(exact.values, (std::vector<float>{1.0123457f, 3e-6f, -2e-6f}));
  EXPECT_EQ(rounded.values, (std::vector<float>{259.0f / 256.0f, 0.0f, 0.0f}));  // 2^-8 steps
  uint32_t x;
  std::memcpy(&x, &rounded.values[0], 4);
  EXPECT_EQ(x & 0x7fffu, 0u);  // 8 significand bits
  for (double e : compressed.error.node_max_error) EXPECT_LE(e, 0.01);
  // Asked for: 27 and 29 (5c priced by encoded bytes: one more; step 7's: one);
  // and each plan once whole at the end.
  EXPECT_EQ(plain.passes + hits[0], 27 + 1);
  EXPECT_EQ(compressed.passes + hits[1], 29 + 1);
  EXPECT_EQ(plain.passes, 13);
  EXPECT_EQ(compressed.passes, 17);
}

TEST_F(WorldPlannerChain, ATightBoundKeepsMoreKeysThanALooseOne) {
  SimplifyCache loose_cache, tight_cache;
  const WorldBounds tight = boundsOf(doc, 0.0005, 0.1);
  WorldPlan loose_plan = WorldPlanner(doc, 0, options, storage, bounds, &loose_cache).searchSplit();
  WorldPlan tight_plan = WorldPlanner(doc, 0, options, storage, tight, &tight_cache).searchSplit();
  ASSERT_TRUE(tight_plan.found);
  EXPECT_LE(tight_plan.error.max_error, 0.0005);
  size_t loose_keys = 0, tight_keys = 0;
  for (const SimplifyResult& r : loose_plan.simplified) loose_keys += r.kept.size();
  for (const SimplifyResult& r : tight_plan.simplified) tight_keys += r.kept.size();
  EXPECT_EQ(loose_keys, 39u);
  EXPECT_EQ(tight_keys, 49u);
  EXPECT_LT(loose_keys, tight_keys);
}

}  // namespace
}  // namespace animopt::pipeline
