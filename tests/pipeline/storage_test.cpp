// Storage choices of one sampler (pipeline/storage.h) on hand-made curves: which
// normalized types storageOf offers, the rounding error each adds, and which one
// SamplerStorage::pick takes at a tolerance (a type where its error is at most its
// share of the tolerance: 0.1 for BYTE LINEAR rotations, 0.25 otherwise).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <vector>

#include "animopt/gltf/meshopt_encode.h"
#include "animopt/rotation.h"
#include "pipeline/storage.h"

namespace animopt::pipeline {
namespace {

using gltf::ComponentType;

// A LINEAR sampler of `path` with keys at 0, 0.5, 1, ... seconds.
gltf::Sampler samplerOf(Path path, uint32_t dimension, std::vector<float> values) {
  gltf::Sampler sampler;
  sampler.used = true;
  sampler.simplifiable = true;
  sampler.curve.path = path;
  sampler.curve.dimension = dimension;
  sampler.curve.interpolation = Interpolation::kLinear;
  std::vector<float> times;
  for (size_t k = 0; k < values.size() / dimension; ++k) times.push_back(0.5f * float(k));
  sampler.curve.times = times;
  sampler.curve.values = std::move(values);
  return sampler;
}

// Rotations about Z by 0, 30, 60, 90 and 120 degrees (a turn of 2 rad, far more than
// ten times a BYTE rounding).
//   angle |            *
//         |        *
//         |    *
//         |*
gltf::Sampler turningRotation() {
  std::vector<float> q;
  for (int k = 0; k < 5; ++k) {
    const double half = 30.0 * k * M_PI / 360.0;
    q.insert(q.end(), {0.0f, 0.0f, float(std::sin(half)), float(std::cos(half))});
  }
  return samplerOf(Path::kRotation, 4, q);
}

// The largest rotationAngle between the input's keys and a choice's stored keys.
double largestAngle(const gltf::Sampler& sampler, const StorageChoice& choice) {
  std::vector<float> stored(sampler.curve.values.size());
  storedKeys(sampler.curve, choice, 0, sampler.curve.keyCount(), stored.data());
  double worst = 0;
  for (size_t k = 0; k < sampler.curve.keyCount(); ++k)
    worst = std::max(worst, rotationAngle(sampler.curve.keyValue(k), &stored[k * 4]));
  return worst;
}

TEST(Storage, ARotationOffersByteShortAndItsOwnFloat) {
  const gltf::Sampler sampler = turningRotation();
  const SamplerStorage storage = storageOf(sampler, /*quantize=*/true);
  ASSERT_EQ(storage.choices.size(), 3u);
  EXPECT_EQ(storage.choices[0].type, ComponentType::kByte);
  EXPECT_EQ(storage.choices[1].type, ComponentType::kShort);
  EXPECT_EQ(storage.choices[2].type, ComponentType::kFloat);
  EXPECT_TRUE(storage.choices[2].original);
  EXPECT_EQ(storage.choices[2].error, 0.0);
  EXPECT_FALSE(storage.cubic);
  // The rounding errors, radians (BYTE: the angle plus the length term 2 |1 - |q|^2|).
  EXPECT_NEAR(storage.choices[0].error, 0.014388389172252825, 1e-12);
  EXPECT_NEAR(storage.choices[1].error, 2.8097754494144528e-05, 1e-15);
  // SHORT: the largest angle between input and stored keys, and far below BYTE's.
  EXPECT_DOUBLE_EQ(storage.choices[1].error, largestAngle(sampler, storage.choices[1]));
  EXPECT_GE(storage.choices[0].error, largestAngle(sampler, storage.choices[0]));
  EXPECT_LT(storage.choices[1].error * 100, storage.choices[0].error);
}

TEST(Storage, PickTakesByteWhenLooseShortWhenTightFloatBelowAQuarter) {
  const SamplerStorage storage = storageOf(turningRotation(), true);
  const double byte_error = storage.choices[0].error, short_error = storage.choices[1].error;
  // BYTE LINEAR rotations: their error at most 0.1 of the tolerance.
  EXPECT_EQ(storage.pick(0.2), 0u);
  EXPECT_EQ(storage.pick(1e-2), 1u);
  EXPECT_EQ(storage.pick(byte_error / kByteStorageShare), 0u);
  EXPECT_EQ(storage.pick(byte_error / kByteStorageShare * 0.999), 1u);
  // SHORT: at most a quarter of it.
  EXPECT_EQ(storage.pick(1e-3), 1u);
  EXPECT_EQ(storage.pick(1e-4), 2u);
  EXPECT_EQ(storage.pick(short_error / kStorageShare), 1u);
  // Where even SHORT's rounding would take more than a quarter: the input's floats.
  EXPECT_EQ(storage.pick(short_error / kStorageShare * 0.999), 2u);
  EXPECT_EQ(storage.pick(0.0), 2u);
}

// --compress (filters on): a LINEAR rotation also offers the QUATERNION filter at each
// bit count of kQuaternionFilterBits, stored as SHORT, between the types and its own
// FLOAT; each choice's curve is what meshopt's decoder yields (gltf::meshoptFilterValues) and
// its error the largest angle to the input. pick never takes one (only the planner's
// storage step does).
TEST(Storage, CompressedRotationsOfferTheQuaternionFilterThatPickNeverTakes) {
  const gltf::Sampler sampler = turningRotation();
  const SamplerStorage storage = storageOf(sampler, true, /*filters=*/true);
  const size_t filters = std::size(kQuaternionFilterBits);
  ASSERT_EQ(storage.choices.size(), 3u + filters);
  EXPECT_EQ(storage.choices[0].type, ComponentType::kByte);
  EXPECT_EQ(storage.choices[1].type, ComponentType::kShort);
  EXPECT_TRUE(storage.choices.back().original);
  std::vector<double> errors;
  for (size_t i = 0; i < filters; ++i) {
    const StorageChoice& c = storage.choices[2 + i];
    EXPECT_EQ(c.type, ComponentType::kShort);
    EXPECT_EQ(c.filter, gltf::MeshoptFilter::kQuaternion);
    EXPECT_EQ(c.filter_bits, kQuaternionFilterBits[i]);
    EXPECT_FALSE(c.compact);
    std::vector<float> decoded(sampler.curve.values.size());
    gltf::meshoptFilterValues(sampler.curve.values.data(), decoded.size(), 4, gltf::MeshoptFilter::kQuaternion,
                              c.filter_bits, decoded.data());
    EXPECT_EQ(c.curve.values, decoded);
    EXPECT_DOUBLE_EQ(c.error, largestAngle(sampler, c));
    errors.push_back(c.error);
  }
  // Radians: 16 bits give SHORT's rounding here (the decoded int16 rounds again),
  // 12 bits 14 times it, 6 bits about BYTE's, 4 bits (the fewest) 5.3 degrees; fewer
  // bits never less error.
  EXPECT_DOUBLE_EQ(errors.front(), storage.choices[1].error);
  auto at = [&](int bits) {
    return size_t(std::find(std::begin(kQuaternionFilterBits), std::end(kQuaternionFilterBits), bits) -
                  std::begin(kQuaternionFilterBits));
  };
  ASSERT_LT(at(12), filters);
  ASSERT_LT(at(6), filters);
  EXPECT_NEAR(errors[at(12)], 3.8060509657575093e-4, 1e-15);
  EXPECT_NEAR(errors[at(6)], 1.6335937839704533e-2, 1e-15);
  EXPECT_EQ(kQuaternionFilterBits[filters - 1], 4);
  EXPECT_NEAR(errors.back(), 9.2184215445296092e-2, 1e-15);
  for (size_t i = 1; i < errors.size(); ++i) EXPECT_GE(errors[i], errors[i - 1]) << kQuaternionFilterBits[i];
  for (double t : {0.0, 1e-5, 1e-4, 1e-3, 1e-2, 0.1, 1.0}) {
    const size_t picked = storage.pick(t);
    EXPECT_EQ(storage.choices[picked].filter, gltf::MeshoptFilter::kNone) << t;
    EXPECT_EQ(picked, t >= 0.2 ? 0u : (t >= 1e-3 ? 1u : storage.choices.size() - 1)) << t;
  }
  // Without filters, the same choices as before.
  EXPECT_EQ(storageOf(sampler, true).choices.size(), 3u);
  EXPECT_EQ(storageOf(sampler, false, true).choices.size(), 1u);
}

// A FLOAT translation offers the EXPONENTIAL filter at each mantissa width of
// kExponentialFilterBits (one exponent a vector), stored as FLOAT: the error of k bits
// is at most the vector's largest component over 2^(k-1).
TEST(Storage, CompressedTranslationsOfferTheExponentialFilter) {
  std::vector<float> v;
  for (int k = 0; k < 9; ++k) v.insert(v.end(), {0.25f * float(k), 1.5f - 0.1f * float(k), 3.0f});
  const gltf::Sampler sampler = samplerOf(Path::kTranslation, 3, v);
  const SamplerStorage storage = storageOf(sampler, true, true);
  const size_t filters = std::size(kExponentialFilterBits);
  ASSERT_EQ(storage.choices.size(), 1u + filters);
  for (size_t i = 0; i < filters; ++i) {
    const StorageChoice& c = storage.choices[i];
    EXPECT_EQ(c.type, ComponentType::kFloat);
    EXPECT_EQ(c.filter, gltf::MeshoptFilter::kExponential);
    EXPECT_FALSE(c.original);
    EXPECT_GT(c.error, 0.0);
    EXPECT_LE(c.error, 3.0 * std::sqrt(3.0) / std::ldexp(1.0, kExponentialFilterBits[i] - 1)) << c.filter_bits;
  }
  // Model units: 20 bits 3.1e-6, 12 bits 7.8e-4 (a step of 4 / 2^12 at 3).
  EXPECT_NEAR(storage.choices[0].error, 3.0994415283203125e-06, 1e-18);
  EXPECT_NEAR(storage.choices[3].error, 7.8129768371582031e-4, 1e-16);
  EXPECT_EQ(storage.pick(1.0), filters);  // the input's own FLOAT
  // A rotation's or translation's CUBICSPLINE input has no filter choices.
  gltf::Sampler cubic = sampler;
  cubic.curve.interpolation = Interpolation::kCubicSpline;
  cubic.curve.values.resize(cubic.curve.values.size() * 3, 0.0f);
  EXPECT_EQ(storageOf(cubic, true, true).choices.size(), 1u);
}

TEST(Storage, NoQuantizeKeepsTheInputsTypeOnly) {
  const SamplerStorage storage = storageOf(turningRotation(), /*quantize=*/false);
  ASSERT_EQ(storage.choices.size(), 1u);
  EXPECT_TRUE(storage.choices[0].original);
  EXPECT_EQ(storage.choices[0].type, ComponentType::kFloat);
  EXPECT_EQ(storage.pick(1.0), 0u);
}

TEST(Storage, AHardlyTurningRotationIsNotOfferedAsByte) {
  // Turns by 0.01 degrees: less than ten times a BYTE rounding (about 0.5 degrees).
  std::vector<float> q;
  for (int k = 0; k < 4; ++k) {
    const double half = 0.01 * k * M_PI / 360.0;
    q.insert(q.end(), {0.0f, 0.0f, float(std::sin(half)), float(std::cos(half))});
  }
  const SamplerStorage storage = storageOf(samplerOf(Path::kRotation, 4, q), true);
  ASSERT_EQ(storage.choices.size(), 2u);
  EXPECT_EQ(storage.choices[0].type, ComponentType::kShort);
  EXPECT_EQ(storage.choices[1].type, ComponentType::kFloat);
}

TEST(Storage, WeightsInZeroOneOfferUnsignedTypesTranslationsStayFloat) {
  // Two morph targets, three keys: 0 .. 1.
  const gltf::Sampler weights = samplerOf(Path::kWeights, 2, {0.0f, 1.0f, 0.3f, 0.7f, 1.0f, 0.0f});
  const SamplerStorage w = storageOf(weights, true);
  ASSERT_EQ(w.choices.size(), 3u);
  EXPECT_EQ(w.choices[0].type, ComponentType::kUnsignedByte);
  EXPECT_EQ(w.choices[1].type, ComponentType::kUnsignedShort);
  EXPECT_EQ(w.choices[2].type, ComponentType::kFloat);
  // 0.3 and 0.7 to steps of 1/255 and 1/65535: the largest rounding of a weight.
  EXPECT_NEAR(w.choices[0].error, std::abs(std::round(0.3 * 255) / 255 - 0.3), 1e-7);
  EXPECT_NEAR(w.choices[1].error, std::abs(std::round(0.7 * 65535) / 65535 - 0.7), 1e-7);

  // Weights within [-1, 1]: SHORT only.
  const SamplerStorage signed_weights = storageOf(samplerOf(Path::kWeights, 1, {-0.5f, 0.25f, 1.0f}), true);
  ASSERT_EQ(signed_weights.choices.size(), 2u);
  EXPECT_EQ(signed_weights.choices[0].type, ComponentType::kShort);

  const SamplerStorage translation = storageOf(samplerOf(Path::kTranslation, 3, {0, 0, 0, 1, 2, 3}), true);
  ASSERT_EQ(translation.choices.size(), 1u);
  EXPECT_EQ(translation.choices[0].type, ComponentType::kFloat);
}

TEST(Storage, CompactChoicesReadBackAsTheirStoredCurve) {
  const gltf::Sampler sampler = turningRotation();
  const SamplerStorage storage = storageOf(sampler, true);
  const StorageChoice& choice = storage.choices[1];  // SHORT
  // Five keys: fewer than 16 keys cannot hold an exception compactly (n / 16 == 0),
  // so the choice is compact only where every key is the plain rounding.
  Curve scratch;
  const Curve& stored = storedCurveInto(sampler, choice, &scratch);
  ASSERT_EQ(stored.values.size(), sampler.curve.values.size());
  for (size_t i = 0; i < stored.values.size(); ++i)
    EXPECT_EQ(stored.values[i], gltf::storedValue(sampler.curve.values[i], ComponentType::kShort)) << i;
  EXPECT_TRUE(choice.compact);
  EXPECT_TRUE(choice.exception_keys.empty());
}

TEST(Storage, NearestRoundingOfAnExactQuaternionIsItself) {
  const float q[4] = {0.0f, 0.0f, 0.0f, 1.0f};
  float out[4];
  double error = -1;
  ASSERT_TRUE(nearestRounding(q, 127.0, nullptr, false, 2.0, kByteUnitSlack, out, &error));
  EXPECT_EQ(error, 0.0);
  EXPECT_EQ(out[3], 1.0f);
  EXPECT_EQ(out[0], 0.0f);
}

}  // namespace
}  // namespace animopt::pipeline
