// Many small animations in one file (issue 24): the generated clips of
// bench/mocap.h (makeClipsGlb: 200 clips of 30 keys on a 24-joint humanoid, the root
// and 6 joints moved by each, one times accessor, values from a pool of accessors the
// clips share), optimized at the default bound. Small animations plan side by side,
// a thread each (optimize.cpp): the output must not depend on the thread count, and
// every animation must be within its bound as a viewer plays it (tests/independent,
// which shares no code with animopt's loader or forward kinematics). 200 clips, not
// the benchmark's 2,000, so that the suite stays quick under ASan.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "../independent/gltf_fk.h"
#include "mocap.h"
#include "optimized_glb.h"

namespace animopt {
namespace {

constexpr int kClips = 200;

using test_glb::Optimized;

Optimized optimizeClips(const std::string& glb, int threads) {
  RunOptions options;
  options.optimize.world_bound = true;
  options.optimize.max_error = Tolerance{0.1, true};  // --max-error 0.1% (the default)
  options.optimize.threads = threads;
  return test_glb::optimizeGlb(reinterpret_cast<const uint8_t*>(glb.data()), glb.size(), "clips.glb", options);
}

TEST(ManyAnimations, EveryClipWithinItsBoundAndTheSameBytesOnAnyThreadCount) {
  size_t keys = 0;
  const std::string glb = makeClipsGlb(kClips, 30, 24, 6, 40, 1, &keys);
  ASSERT_EQ(keys, size_t(kClips) * 30 * 7);
  const Optimized one = optimizeClips(glb, 1);
  const Optimized two = optimizeClips(glb, 2);
  const Optimized three = optimizeClips(glb, 3);
  EXPECT_TRUE(one.bytes == two.bytes) << "-j 1 and -j 2 differ";
  EXPECT_TRUE(one.bytes == three.bytes) << "-j 1 and -j 3 differ";

  const OptimizeReport& r = one.report;
  ASSERT_EQ(r.animations.size(), size_t(kClips));
  EXPECT_EQ(r.keys_before, keys);
  EXPECT_EQ(r.keys_after, 14858u);
  EXPECT_EQ(r.animation_bytes_before, 336600u);
  EXPECT_EQ(r.animation_bytes_after, 134540u);
  EXPECT_EQ(one.bytes.size(), 429492u);

  // Every clip within the bound at its key times and 3 points between, as the
  // independent viewer plays both files (rotations normalized, and as stored, the way
  // three.js does: the SHORT keys are not of unit length); and above half of it (keys
  // were dropped). Within 1e-6 of the bound: animopt's verification slerps the
  // normalized side with its own arithmetic.
  const double bound = 0.001 * r.reference_size, shell = 0.01 * r.reference_size;
  const independent::File in = independent::parse(std::vector<uint8_t>(glb.begin(), glb.end()));
  const independent::File out = independent::parse(one.bytes);
  const std::vector<double> errors = independent::animationErrors(in, out, shell, 3);
  ASSERT_EQ(errors.size(), size_t(kClips));
  double largest = 0;
  for (size_t a = 0; a < errors.size(); ++a) {
    EXPECT_LE(errors[a], bound * (1 + 1e-6)) << "animation " << a;
    EXPECT_LE(r.animations[a].world.max_error, r.max_error * (1 + 1e-12)) << "animation " << a;
    largest = std::max(largest, errors[a]);
  }
  EXPECT_GT(largest, 0.5 * bound);
}

}  // namespace
}  // namespace animopt
