// --effort fast (OptimizeOptions::effort, issue 24): the guided search of long takes
// for every animation. On samples/walker.glb: a few verifications an animation instead
// of dozens, more bytes than the full search but fewer than the input's, the bound
// held as the independent viewer of tests/independent plays both files (it shares no
// code with animopt's loader or forward kinematics), the same bytes on 1 and 2
// threads, the effort named in asset.generator, and an output of either effort left as
// it is when optimized again at the same bound.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "../independent/gltf_fk.h"
#include "animopt/gltf/gltf_io.h"
#include "animopt/options.h"
#include "animopt/run.h"
#include "animopt/version.h"
#include "optimized_glb.h"

namespace animopt {
namespace {

const std::string kWalker = std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb";

using test_glb::Optimized;

Optimized optimizeBytes(const std::vector<uint8_t>& glb, Effort effort, int threads) {
  RunOptions options;
  options.optimize.effort = effort;
  options.optimize.threads = threads;
  return test_glb::optimizeGlb(glb.data(), glb.size(), "walker.glb", options);
}

std::string generatorOf(const std::vector<uint8_t>& glb) {
  auto doc = gltf::loadMemory(glb.data(), glb.size(), "", "out.glb");
  EXPECT_TRUE(doc.ok());
  return doc.ok() ? doc.value().generator() : "";
}

TEST(Effort, FastVerifiesFewTimesAndHoldsTheBound) {
  const std::vector<uint8_t> input = independent::readBytes(kWalker);
  ASSERT_FALSE(input.empty());
  const Optimized full = optimizeBytes(input, Effort::kFull, 0);
  const Optimized fast = optimizeBytes(input, Effort::kFast, 1);
  const Optimized fast_two = optimizeBytes(input, Effort::kFast, 2);
  EXPECT_TRUE(fast.bytes == fast_two.bytes) << "-j 1 and -j 2 differ";

  // Verifications per animation (Walk, Wave): the full search's dozens, the fast one's few.
  const OptimizeReport& f = fast.report;
  ASSERT_EQ(f.animations.size(), 2u);
  ASSERT_EQ(full.report.animations.size(), 2u);
  EXPECT_EQ(f.animations[0].verify_passes, 6);
  EXPECT_EQ(f.animations[1].verify_passes, 4);
  EXPECT_GE(full.report.animations[0].verify_passes, 40);
  EXPECT_GE(full.report.animations[1].verify_passes, 20);

  // Bytes: the input's 159,864 animation bytes; the full search 12,178; fast 19,408.
  EXPECT_EQ(f.animation_bytes_before, 159864u);
  EXPECT_EQ(full.report.animation_bytes_after, 12178u);
  EXPECT_EQ(f.animation_bytes_after, 19408u);
  EXPECT_EQ(f.keys_after, 1312u);

  // The bound, as the independent viewer plays both files at every key time and 3
  // points between (rotations normalized and as stored); within 1e-6 of it (animopt
  // slerps the normalized side with its own arithmetic).
  const double bound = 0.001 * f.reference_size, shell = 0.01 * f.reference_size;
  const std::vector<double> errors =
      independent::animationErrors(independent::parse(input), independent::parse(fast.bytes), shell, 3);
  ASSERT_EQ(errors.size(), 2u);
  for (size_t a = 0; a < errors.size(); ++a) {
    EXPECT_LE(errors[a], bound * (1 + 1e-6)) << "animation " << a;
    EXPECT_GT(errors[a], 0.5 * bound) << "animation " << a;  // the budget is used
    EXPECT_LE(f.animations[a].world.max_error, bound * (1 + 1e-12)) << "animation " << a;
  }

  EXPECT_EQ(generatorOf(fast.bytes), "animopt " + std::string(kVersion) + " (max-error 0.1%, effort fast)");
  EXPECT_EQ(generatorOf(full.bytes), "animopt " + std::string(kVersion) + " (max-error 0.1%)");
}

// The effort decides how hard the search is, not the bound: an output of either is
// spent at that bound for both.
TEST(Effort, EitherOutputIsLeftAsItIsAtTheSameBound) {
  const std::vector<uint8_t> input = independent::readBytes(kWalker);
  ASSERT_FALSE(input.empty());
  const Optimized fast = optimizeBytes(input, Effort::kFast, 0);
  const Optimized full = optimizeBytes(input, Effort::kFull, 0);
  for (const Optimized* first : {&fast, &full})
    for (Effort again : {Effort::kFull, Effort::kFast}) {
      const Optimized second = optimizeBytes(first->bytes, again, 0);
      EXPECT_TRUE(second.report.already_optimized);
      EXPECT_EQ(second.report.keys_after, first->report.keys_after);
      EXPECT_EQ(second.report.animation_bytes_after, first->report.animation_bytes_after);
    }
}

TEST(Effort, ArgumentsNameIt) {
  OptimizeArguments arguments;
  auto defaults = resolveOptions(arguments);
  ASSERT_TRUE(defaults.ok());
  EXPECT_EQ(defaults.value().effort, Effort::kFull);
  arguments.effort = "fast";
  auto fast = resolveOptions(arguments);
  ASSERT_TRUE(fast.ok());
  EXPECT_EQ(fast.value().effort, Effort::kFast);
  EXPECT_EQ(boundSpec(fast.value()), "max-error 0.1%, effort fast");
  arguments.effort = "slow";
  auto bad = resolveOptions(arguments);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message(), "--effort: 'slow' is not fast or full");
}

}  // namespace
}  // namespace animopt
