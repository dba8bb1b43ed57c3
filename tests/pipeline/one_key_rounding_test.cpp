// One-key values rounded for the meshopt codec (pipeline/one_key_rounding.h): the
// largest power-of-two step within both limits, the move measured in the path's units.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "pipeline/one_key_rounding.h"

namespace animopt::pipeline {
namespace {

// A translation held at `value` for 5 keys, the middle one `offset` further along X.
Curve held(const float* value, float offset) {
  Curve c;
  c.path = Path::kTranslation;
  c.dimension = 3;
  c.interpolation = Interpolation::kLinear;
  for (int k = 0; k < 5; ++k) {
    c.times.push_back(float(k));
    c.values.insert(c.values.end(), {value[0] + (k == 2 ? offset : 0.0f), value[1], value[2]});
  }
  return c;
}

uint32_t bitsOf(float x) {
  uint32_t u;
  std::memcpy(&u, &x, 4);
  return u;
}

TEST(OneKeyRounding, RoundsToMultiplesOfAPowerOfTwo) {
  EXPECT_EQ(roundToPowerOfTwo(2.44365f, -7), 2.4453125f);  // 313 / 128
  EXPECT_EQ(roundToPowerOfTwo(2.44365f, 0), 2.0f);
  EXPECT_EQ(bitsOf(roundToPowerOfTwo(-3.8e-6f, -7)), 0u);  // +0
  EXPECT_EQ(roundToPowerOfTwo(0.75f, -1), 1.0f);  // ties away from zero
  EXPECT_TRUE(std::isinf(roundToPowerOfTwo(std::numeric_limits<float>::infinity(), -3)));
}

TEST(OneKeyRounding, TheLargestStepWithinBothLimits) {
  const float value[3] = {2.44365f, -3.8147e-6f, 3.8147e-6f};
  const Curve curve = held(value, 0.001f);  // the value's own error: 0.001
  float out[3];
  // A move of at most 0.006: steps of 2^-4 to 2^-6 round X to 2.4375 (a move of
  // 0.00615), 2^-7 to 313 / 128 (0.00166), and the two tiny components become 0: 8
  // significand bits, the float's low 15 zero.
  ASSERT_TRUE(roundOneKeyValue(curve, value, 0.05, 0.006, out));
  EXPECT_EQ(out[0], 2.4453125f);
  EXPECT_EQ(out[1], 0.0f);
  EXPECT_EQ(out[2], 0.0f);
  EXPECT_EQ(bitsOf(out[0]) & 0x7fffu, 0u);
  EXPECT_EQ(bitsOf(out[2]), 0u);  // +0
  // Keys within 0.002: the own error 0.001 leaves a move of 0.001, which 2^-9 takes
  // (1251 / 512, 0.00029): 10 significand bits.
  ASSERT_TRUE(roundOneKeyValue(curve, value, 0.002, 0.006, out));
  EXPECT_EQ(out[0], 1251.0f / 512.0f);
  EXPECT_EQ(bitsOf(out[0]) & 0x1fffu, 0u);
}

TEST(OneKeyRounding, NoRoomNoChange) {
  const float value[3] = {2.44365f, -3.8147e-6f, 3.8147e-6f};
  const Curve curve = held(value, 0.001f);
  float out[3] = {0, 0, 0};
  // The keys are already 0.001 away: a limit of 0.0009 leaves no room.
  EXPECT_FALSE(roundOneKeyValue(curve, value, 0.0009, 0.006, out));
  EXPECT_EQ(out[0], value[0]);
  EXPECT_EQ(out[1], value[1]);
  EXPECT_FALSE(roundOneKeyValue(curve, value, 0.05, 0.0, out));
  // A value already on the step stays, and says so.
  const float round[3] = {1.0f, 0.0f, 0.5f};
  EXPECT_FALSE(roundOneKeyValue(held(round, 0.0f), round, 0.05, 0.006, out));
  EXPECT_EQ(out[2], 0.5f);
  const float nan[3] = {std::nanf(""), 0.0f, 0.0f};
  EXPECT_FALSE(roundOneKeyValue(held(value, 0.0f), nan, 0.05, 0.006, out));
}

}  // namespace
}  // namespace animopt::pipeline
