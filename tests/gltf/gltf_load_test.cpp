// Loading and validation (gltf_io.h): one bad-input test per rule, each breaking
// one field of basicDocument() (see gltf_builder.h), then the typed Document view.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <set>

#include "gltf_builder.h"

namespace animopt::gltf::testing {
namespace {

constexpr StatusCode kInvalid = StatusCode::kInvalidInput;
constexpr StatusCode kUnsupported = StatusCode::kUnsupported;
const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

TEST(GltfLoad, BasicDocumentLoadsAsGltfAndGlb) {
  const GltfBuilder b = basicDocument();
  for (const auto& result : {loadGltf(b), loadGlb(b)}) {
    ASSERT_LOADS(result);
    EXPECT_EQ(result->nodes().size(), 3u);
    ASSERT_EQ(result->animations().size(), 1u);
    EXPECT_EQ(result->animations()[0].samplers.size(), 3u);
    EXPECT_TRUE(result->warnings().empty());
    EXPECT_EQ(result->animationBytes(), 20u + 60u + 80u + 40u);
  }
  EXPECT_EQ(loadGltf(b)->format(), FileFormat::kGltf);
  EXPECT_EQ(loadGlb(b)->format(), FileFormat::kGlb);
  EXPECT_EQ(loadGltf(b)->jsonBytes(), b.gltfText().size());
}

// ---- Indices -------------------------------------------------------------------

TEST(GltfLoadIndices, ChannelSamplerOutOfRange) {
  GltfBuilder b = basicDocument();
  b.channel(1)["sampler"] = 3;
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "animation 0, channel 1: sampler index 3 out of range (3 samplers)");
}

TEST(GltfLoadIndices, ChannelSamplerNegative) {
  GltfBuilder b = basicDocument();
  b.channel(1)["sampler"] = -1;
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "animation 0, channel 1: sampler index -1 is negative");
}

TEST(GltfLoadIndices, TargetNodeOutOfRange) {
  GltfBuilder b = basicDocument();
  b.channel(0)["target"]["node"] = 3;
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "animation 0, channel 0: node index 3 out of range (3 nodes)");
}

TEST(GltfLoadIndices, TargetNodeNegative) {
  GltfBuilder b = basicDocument();
  b.channel(0)["target"]["node"] = -2;
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "animation 0, channel 0: node index -2 is negative");
}

TEST(GltfLoadIndices, UnknownPath) {
  GltfBuilder b = basicDocument();
  b.channel(1)["target"]["path"] = "color";
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "animation 0, channel 1: unknown target path 'color'");
}

TEST(GltfLoadIndices, UnknownInterpolation) {
  GltfBuilder b = basicDocument();
  b.sampler(1)["interpolation"] = "QUADRATIC";
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "animation 0, sampler 1: unknown interpolation 'QUADRATIC'");
}

TEST(GltfLoadIndices, SamplerInputAccessorOutOfRange) {
  GltfBuilder b = basicDocument();
  b.sampler(1)["input"] = 5;
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "animation 0, sampler 1: accessor index 5 out of range (5 accessors)");
}

TEST(GltfLoadIndices, SamplerOutputAccessorOutOfRange) {
  GltfBuilder b = basicDocument();
  b.sampler(1)["output"] = 99;
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "animation 0, sampler 1: accessor index 99 out of range");
}

TEST(GltfLoadIndices, SamplerOutputAccessorNegative) {
  GltfBuilder b = basicDocument();
  b.sampler(1)["output"] = -1;
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "animation 0, sampler 1: accessor index -1 is negative");
}

TEST(GltfLoadIndices, AccessorBufferViewOutOfRange) {
  GltfBuilder b = basicDocument();
  b.accessor(3)["bufferView"] = 5;
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "sampler 1 output (accessor 3): bufferView index 5 out of range (5 bufferViews)");
}

TEST(GltfLoadIndices, NamedAnimationIsNamedInMessages) {
  GltfBuilder b = basicDocument();
  b.json["animations"][0]["name"] = "Wave";
  b.channel(0)["sampler"] = 7;
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "animation 0 'Wave', channel 0: sampler index 7");
}

// ---- Byte ranges ---------------------------------------------------------------

TEST(GltfLoadRanges, BufferViewEndingExactlyAtBufferEndLoads) {
  GltfBuilder b = basicDocument();
  // bufferView 4 (weights) is the last one; it ends where the buffer ends.
  ASSERT_EQ(b.view(4)["byteOffset"].get<size_t>() + b.view(4)["byteLength"].get<size_t>(), b.bin.size());
  ASSERT_LOADS(loadGltf(b));
  ASSERT_LOADS(loadGlb(b));
}

TEST(GltfLoadRanges, BufferViewOneBytePastBufferEnd) {
  GltfBuilder b = basicDocument();
  b.view(4)["byteLength"] = b.view(4)["byteLength"].get<size_t>() + 1;
  const std::string expected = "bufferView 4: bytes 196..237 exceed buffer 0 (236 bytes)";
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, expected);
  EXPECT_LOAD_ERROR(loadGlb(b), kInvalid, expected);
}

TEST(GltfLoadRanges, BufferViewOffsetPastBufferEnd) {
  GltfBuilder b = basicDocument();
  b.view(4)["byteOffset"] = 1u << 31;
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "bufferView 4: bytes 2147483648..");
}

// bufferView 2 widened to start 12 bytes early, accessor 2 at byteOffset 12:
// the accessor ends exactly at the view's end.
GltfBuilder offsetTranslationAccessor(size_t view_length) {
  GltfBuilder b = basicDocument();
  b.view(2)["byteOffset"] = b.view(2)["byteOffset"].get<size_t>() - 12;
  b.view(2)["byteLength"] = view_length;
  b.accessor(2)["byteOffset"] = 12;
  return b;
}

TEST(GltfLoadRanges, AccessorExactlyFittingItsBufferViewLoads) {
  Result<Document> doc = loadGltf(offsetTranslationAccessor(12 + 60));
  ASSERT_LOADS(doc);
  const Curve& curve = doc->animations()[0].samplers[0].curve;
  EXPECT_EQ(curve.values, (std::vector<float>{0, 0, 0, 2, 0, 0, 2, 1, 0, 3, 1, 0, 4, 0, 0}));
}

TEST(GltfLoadRanges, AccessorOneBytePastItsBufferView) {
  EXPECT_LOAD_ERROR(loadGltf(offsetTranslationAccessor(12 + 59)), kInvalid,
                    "sampler 0 output (accessor 2): 5 elements of 12 bytes at offset 12 exceed its bufferView (71 bytes)");
}

TEST(GltfLoadRanges, AccessorOffsetNotAligned) {
  GltfBuilder b = offsetTranslationAccessor(12 + 60);
  b.accessor(2)["byteOffset"] = 2;
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "(accessor 2): byteOffset 2 is not a multiple of 4");
}

TEST(GltfLoadRanges, HugeCountsWithATinyBuffer) {
  for (const uint64_t count : {uint64_t(1000000000), uint64_t(0xFFFFFFFFu), uint64_t(1) << 53}) {
    SCOPED_TRACE(count);
    GltfBuilder b = basicDocument();
    b.accessor(2)["count"] = count;
    EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "sampler 0 output (accessor 2): count " + std::to_string(count));
    b = basicDocument();
    b.accessor(1)["count"] = count;
    EXPECT_LOAD_ERROR(loadGlb(b), kInvalid, "sampler 0 input (accessor 1): count " + std::to_string(count));
  }
}

// Regression: the range check used to come after allocating count * components floats.
TEST(GltfLoadRanges, HugeCountWithARaisedDecodeLimitIsRefusedWithoutThrowing) {
  GltfBuilder b = basicDocument();
  b.accessor(1)["count"] = uint64_t(1) << 53;
  LoadOptions options;
  options.max_decoded_bytes = ~uint64_t(0);
  try {
    EXPECT_LOAD_ERROR(loadGltf(b, options), kInvalid, "exceed its bufferView");
  } catch (const std::exception& e) {
    FAIL() << "loadMemory threw " << e.what();
  }
}

TEST(GltfLoadRanges, ZeroCount) {
  GltfBuilder b = basicDocument();
  b.accessor(2)["count"] = 0;
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "sampler 0 output (accessor 2): count is 0");
}

TEST(GltfLoadRanges, StrideSmallerThanTheElement) {
  GltfBuilder b = basicDocument();
  b.view(2)["byteStride"] = 8;  // VEC3 FLOAT is 12 bytes
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "(accessor 2): byteStride 8 is smaller than the element (12 bytes)");
}

TEST(GltfLoadRanges, StrideZero) {
  GltfBuilder b = basicDocument();
  b.view(2)["byteStride"] = 0;
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "bufferView 2: byteStride 0 is not a multiple of 4 in 4..252");
}

// Regression: tinygltf's own message for this named no bufferView (fixed in d634f91).
TEST(GltfLoadRanges, StrideNotAMultipleOf4) {
  GltfBuilder b = basicDocument();
  b.view(2)["byteStride"] = 14;
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "bufferView 2");
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "byteStride 14");
}

TEST(GltfLoadRanges, UnusedBufferViewWithABadBufferIndex) {
  GltfBuilder b = basicDocument();
  b.push("bufferViews", {{"buffer", 3}, {"byteLength", 4}});
  EXPECT_LOAD_ERROR(loadGlb(b), kInvalid, "bufferView 5: buffer index 3 out of range (1 buffers)");
}

TEST(GltfLoadRanges, StridedTranslationsAreRead) {
  // Translations interleaved with junk: stride 16, 12 bytes used of each.
  GltfBuilder b = basicDocument();
  std::vector<float> strided;
  for (int k = 0; k < 5; ++k) strided.insert(strided.end(), {float(k), float(2 * k), float(3 * k), 999.0f});
  const int view = b.addView(toBytes(strided), 16);
  b.accessor(2)["bufferView"] = view;
  Result<Document> doc = loadGltf(b);
  ASSERT_LOADS(doc);
  EXPECT_EQ(doc->animations()[0].samplers[0].curve.values,
            (std::vector<float>{0, 0, 0, 1, 2, 3, 2, 4, 6, 3, 6, 9, 4, 8, 12}));
}

// ---- Types per path ------------------------------------------------------------

TEST(GltfLoadTypes, Vec3Rotation) {
  GltfBuilder b = basicDocument();
  b.accessor(3)["type"] = "VEC3";
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "sampler 1 output (accessor 3): type VEC3 where VEC4 is required");
}

TEST(GltfLoadTypes, Vec4Translation) {
  GltfBuilder b = basicDocument();
  b.sampler(0)["output"] = 3;
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "sampler 0 output (accessor 3): type VEC4 where VEC3 is required");
}

TEST(GltfLoadTypes, UnsignedIntTimes) {
  GltfBuilder b = basicDocument();
  b.accessor(1)["componentType"] = kUnsignedInt;
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid,
                    "sampler 0 input (accessor 1): componentType 5125 is not allowed here (FLOAT required)");
}

TEST(GltfLoadTypes, NormalizedShortTranslation) {
  GltfBuilder b = basicDocument();
  b.sampler(0)["output"] = b.addNormalized<int16_t>(std::vector<int16_t>(15, 0), kShort, "VEC3");
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "sampler 0 output (accessor 5): componentType 5122 is not allowed here");
}

TEST(GltfLoadTypes, NonNormalizedShortRotation) {
  GltfBuilder b = basicDocument();
  b.sampler(1)["output"] = b.addNormalized<int16_t>(std::vector<int16_t>(20, 0), kShort, "VEC4");
  b.accessor(5).erase("normalized");
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "sampler 1 output (accessor 5): integer componentType 5122 must be normalized");
}

TEST(GltfLoadTypes, NormalizedFloat) {
  GltfBuilder b = basicDocument();
  b.accessor(3)["normalized"] = true;
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "sampler 1 output (accessor 3): FLOAT accessor marked normalized");
}

// ---- Times and values ----------------------------------------------------------

TEST(GltfLoadValues, EqualTimes) {
  GltfBuilder b = basicDocument();
  b.setFloat(1, 1, 0.0f);  // times 0, 0, 1, 1.5, 2
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "animation 0, sampler 0: input times not increasing at key 1");
}

TEST(GltfLoadValues, DecreasingTimes) {
  GltfBuilder b = basicDocument();
  b.setFloat(1, 2, 0.25f);  // times 0, 0.5, 0.25, 1.5, 2
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "animation 0, sampler 0: input times not increasing at key 2");
}

TEST(GltfLoadValues, NegativeTime) {
  GltfBuilder b = basicDocument();
  b.setFloat(1, 0, -1.0f);
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "animation 0, sampler 0: input time -1.000000 at key 0 is negative");
}

TEST(GltfLoadValues, NaNTime) {
  GltfBuilder b = basicDocument();
  b.setFloat(1, 1, kNaN);
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "sampler 0 input (accessor 1): value nan at element 1 is not finite");
}

TEST(GltfLoadValues, InfiniteTime) {
  GltfBuilder b = basicDocument();
  b.setFloat(1, 4, kInf);
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "sampler 0 input (accessor 1): value inf at element 4 is not finite");
}

TEST(GltfLoadValues, NaNOutput) {
  GltfBuilder b = basicDocument();
  b.setFloat(2, 4, kNaN);  // key 1, y
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "sampler 0 output (accessor 2): value nan at element 1 is not finite");
}

TEST(GltfLoadValues, CountMismatchLinear) {
  GltfBuilder b = basicDocument();
  b.accessor(2)["count"] = 4;
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "animation 0, sampler 0: output has 4 elements where 5 keys need 5");
}

TEST(GltfLoadValues, CountMismatchCubicSpline) {
  GltfBuilder b = basicDocument();
  b.sampler(0)["interpolation"] = "CUBICSPLINE";
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid,
                    "animation 0, sampler 0: output has 5 elements where 5 keys need 15 (3 per key for CUBICSPLINE");
}

TEST(GltfLoadValues, CountMismatchWeights) {
  GltfBuilder b = basicDocument();
  b.accessor(4)["count"] = 9;
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "animation 0, sampler 2: output has 9 elements where 5 keys need 10");
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "x2 morph targets");
}

TEST(GltfLoadValues, CountMismatchMessageIsWellFormed) {
  GltfBuilder b = basicDocument();
  b.accessor(2)["count"] = 4;
  Result<Document> doc = loadGltf(b);
  ASSERT_FALSE(doc.ok());
  EXPECT_EQ(doc.status().message().find("()"), std::string::npos) << doc.status().message();
  b = basicDocument();
  b.accessor(4)["count"] = 9;
  doc = loadGltf(b);
  ASSERT_FALSE(doc.ok());
  EXPECT_EQ(doc.status().message().find("(,"), std::string::npos) << doc.status().message();
}

TEST(GltfLoadValues, WeightsOnANodeWithoutMorphTargets) {
  GltfBuilder b = basicDocument();
  b.channel(2)["target"]["node"] = 1;
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "animation 0, channel 2: weights of node 1, which has no morph targets");
}

TEST(GltfLoadValues, SameNodeAndPathTwice) {
  GltfBuilder b = basicDocument();
  b.addChannel(0, 1, "translation");
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "animation 0, channel 3: node 1 translation is animated twice");
}

TEST(GltfLoadValues, SameNodeAndPathInTwoAnimationsLoads) {
  GltfBuilder b = basicDocument();
  b.addSampler(1, 2, nullptr, 1);
  b.addChannel(0, 1, "translation", 1);
  ASSERT_LOADS(loadGltf(b));
}

TEST(GltfLoadValues, RotationOfLengthZero) {
  GltfBuilder b = basicDocument();
  for (size_t c = 4; c < 8; ++c) b.setFloat(3, c, 0.0f);
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "animation 0, sampler 1: rotation of length 0 at key 1");
}

TEST(GltfLoadValues, RotationOfLengthTwoIsNormalized) {
  GltfBuilder b = basicDocument();
  b.setFloat(3, 3, 2.0f);  // key 0 = (0, 0, 0, 2)
  Result<Document> doc = loadGltf(b);
  ASSERT_LOADS(doc);
  const Animation& animation = doc->animations()[0];
  EXPECT_TRUE(animation.samplers[1].repaired);
  EXPECT_FALSE(animation.samplers[0].repaired);
  EXPECT_FALSE(animation.samplers[2].repaired);
  const Curve& curve = animation.samplers[1].curve;
  EXPECT_EQ(std::vector<float>(curve.values.begin(), curve.values.begin() + 4), (std::vector<float>{0, 0, 0, 1}));
  for (size_t k = 0; k < curve.keyCount(); ++k) {
    const float* q = curve.keyValue(k);
    EXPECT_NEAR(std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]), 1.0, 1e-6) << "key " << k;
  }
  ASSERT_EQ(doc->warnings().size(), 1u);
  EXPECT_NE(doc->warnings()[0].find("animation 0, sampler 1"), std::string::npos) << doc->warnings()[0];
}

// glTF 2.0 section 3.11: signed byte max(c / 127, -1), signed short max(c / 32767, -1).
TEST(GltfLoadValues, NormalizedByteRotationsAreDequantized) {
  GltfBuilder b = basicDocument();
  const std::vector<int8_t> raw = {0, 0, 0, 127, -128, 0, 0, 0, 0, 90, 0, 90, 0, 0, -127, 0, 0, 0, 0, 127};
  b.sampler(1)["output"] = b.addNormalized(raw, kByte, "VEC4");
  Result<Document> doc = loadGltf(b);
  ASSERT_LOADS(doc);
  const Sampler& sampler = doc->animations()[0].samplers[1];
  EXPECT_EQ(sampler.output_component, ComponentType::kByte);
  EXPECT_FALSE(sampler.repaired);
  std::vector<float> expected;
  for (int8_t c : raw) expected.push_back(std::max(float(c) / 127.0f, -1.0f));
  EXPECT_TRUE(sameBits(sampler.curve.values, expected));
  EXPECT_EQ(sampler.curve.values[4], -1.0f);  // -128
  EXPECT_EQ(sampler.curve.values[14], -1.0f);  // -127
}

TEST(GltfLoadValues, NormalizedShortRotationsAreDequantized) {
  GltfBuilder b = basicDocument();
  const std::vector<int16_t> raw = {0, 0, 0, 32767, -32768, 0, 0, 0, 0, 23170, 0, 23170, 0, 0, -32767, 0, 0, 0, 0, 32767};
  b.sampler(1)["output"] = b.addNormalized(raw, kShort, "VEC4");
  Result<Document> doc = loadGlb(b);
  ASSERT_LOADS(doc);
  const Sampler& sampler = doc->animations()[0].samplers[1];
  EXPECT_EQ(sampler.output_component, ComponentType::kShort);
  EXPECT_FALSE(sampler.repaired);
  std::vector<float> expected;
  for (int16_t c : raw) expected.push_back(std::max(float(c) / 32767.0f, -1.0f));
  EXPECT_TRUE(sameBits(sampler.curve.values, expected));
  EXPECT_EQ(sampler.curve.values[4], -1.0f);
}

TEST(GltfLoadValues, NormalizedUnsignedWeightsAreDequantized) {
  GltfBuilder b = basicDocument();
  const std::vector<uint8_t> bytes = {0, 255, 51, 204, 255, 0, 1, 254, 128, 127};
  b.sampler(2)["output"] = b.addNormalized(bytes, kUnsignedByte, "SCALAR");
  Result<Document> doc = loadGltf(b);
  ASSERT_LOADS(doc);
  std::vector<float> expected;
  for (uint8_t c : bytes) expected.push_back(float(c) / 255.0f);
  EXPECT_TRUE(sameBits(doc->animations()[0].samplers[2].curve.values, expected));

  b = basicDocument();
  const std::vector<uint16_t> shorts = {0, 65535, 13107, 52428, 65535, 0, 1, 65534, 32768, 32767};
  b.sampler(2)["output"] = b.addNormalized(shorts, kUnsignedShort, "SCALAR");
  doc = loadGltf(b);
  ASSERT_LOADS(doc);
  expected.clear();
  for (uint16_t c : shorts) expected.push_back(float(c) / 65535.0f);
  EXPECT_TRUE(sameBits(doc->animations()[0].samplers[2].curve.values, expected));
}

// ---- Sparse accessors ----------------------------------------------------------

// Accessor 2 (translation) with `indices` (UNSIGNED_BYTE unless told) replacing keys by `values`.
GltfBuilder sparseTranslation(const std::vector<uint8_t>& indices, const std::vector<float>& values,
                              uint64_t sparse_count, bool with_base_view = true) {
  GltfBuilder b = basicDocument();
  const int index_view = b.addView(indices);
  const int value_view = b.addView(toBytes(values));
  if (!with_base_view) b.accessor(2).erase("bufferView");
  b.accessor(2)["sparse"] = {{"count", sparse_count},
                             {"indices", {{"bufferView", index_view}, {"componentType", kUnsignedByte}}},
                             {"values", {{"bufferView", value_view}}}};
  return b;
}

TEST(GltfLoadSparse, ValidSparseReplacesKeys) {
  Result<Document> doc = loadGltf(sparseTranslation({1, 3}, {5, 6, 7, 8, 9, 10}, 2));
  ASSERT_LOADS(doc);
  EXPECT_EQ(doc->animations()[0].samplers[0].curve.values,
            (std::vector<float>{0, 0, 0, 5, 6, 7, 2, 1, 0, 8, 9, 10, 4, 0, 0}));
}

TEST(GltfLoadSparse, WithoutBufferViewStartsFromZeros) {
  Result<Document> doc = loadGltf(sparseTranslation({1}, {5, 6, 7}, 1, false));
  ASSERT_LOADS(doc);
  EXPECT_EQ(doc->animations()[0].samplers[0].curve.values,
            (std::vector<float>{0, 0, 0, 5, 6, 7, 0, 0, 0, 0, 0, 0, 0, 0, 0}));
}

TEST(GltfLoadSparse, IndexOutOfRange) {
  EXPECT_LOAD_ERROR(loadGltf(sparseTranslation({5}, {5, 6, 7}, 1)), kInvalid,
                    "(accessor 2) sparse: index 5 at 0 out of range (count 5)");
}

TEST(GltfLoadSparse, IndicesNotIncreasing) {
  EXPECT_LOAD_ERROR(loadGltf(sparseTranslation({2, 2}, {5, 6, 7, 8, 9, 10}, 2)), kInvalid,
                    "(accessor 2) sparse: indices not strictly increasing at 1");
  EXPECT_LOAD_ERROR(loadGltf(sparseTranslation({3, 1}, {5, 6, 7, 8, 9, 10}, 2)), kInvalid,
                    "(accessor 2) sparse: indices not strictly increasing at 1");
}

TEST(GltfLoadSparse, BadIndexComponentType) {
  GltfBuilder b = sparseTranslation({1, 0, 0, 0}, {5, 6, 7}, 1);
  b.accessor(2)["sparse"]["indices"]["componentType"] = kFloat;
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid,
                    "(accessor 2) sparse indices: componentType 5126 is not UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
}

TEST(GltfLoadSparse, UnsignedShortAndIntIndices) {
  for (const int type : {kUnsignedShort, kUnsignedInt}) {
    const std::vector<uint8_t> indices = type == kUnsignedShort ? std::vector<uint8_t>{4, 0}
                                                                : std::vector<uint8_t>{4, 0, 0, 0};
    GltfBuilder b = sparseTranslation(indices, {5, 6, 7}, 1);
    b.accessor(2)["sparse"]["indices"]["componentType"] = type;
    Result<Document> doc = loadGltf(b);
    ASSERT_LOADS(doc);
    const std::vector<float>& values = doc->animations()[0].samplers[0].curve.values;
    EXPECT_EQ(std::vector<float>(values.begin() + 12, values.end()), (std::vector<float>{5, 6, 7}));
  }
}

TEST(GltfLoadSparse, IndicesPastTheirBufferView) {
  EXPECT_LOAD_ERROR(loadGltf(sparseTranslation({1}, {5, 6, 7, 8, 9, 10}, 2)), kInvalid,
                    "(accessor 2) sparse indices: 2 indices exceed their bufferView");
}

TEST(GltfLoadSparse, ValuesPastTheirBufferView) {
  EXPECT_LOAD_ERROR(loadGltf(sparseTranslation({1, 2}, {5, 6, 7}, 2)), kInvalid,
                    "(accessor 2) sparse values: 2 values exceed their bufferView");
}

TEST(GltfLoadSparse, SparseValueNaN) {
  EXPECT_LOAD_ERROR(loadGltf(sparseTranslation({1}, {5, kNaN, 7}, 1)), kInvalid,
                    "(accessor 2): value nan at element 1 is not finite");
}

// ---- Node hierarchy ------------------------------------------------------------

TEST(GltfLoadNodes, Cycle) {
  GltfBuilder b = basicDocument();
  b.node(1)["children"] = {0};  // 0 -> 1 -> 0
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "is part of a cycle in the node hierarchy");
}

TEST(GltfLoadNodes, TwoParents) {
  GltfBuilder b = basicDocument();
  b.node(2)["children"] = {1};
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "node 1 'arm': has two parents (nodes 0 and 2)");
}

TEST(GltfLoadNodes, OwnChild) {
  GltfBuilder b = basicDocument();
  b.node(1)["children"] = {1};
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "node 1 'arm': is its own child");
}

TEST(GltfLoadNodes, ChildOutOfRange) {
  GltfBuilder b = basicDocument();
  b.node(1)["children"] = {3};
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "node 1 'arm': child 0 is not a node index in 0..2");
}

TEST(GltfLoadNodes, NodeMeshOutOfRange) {
  GltfBuilder b = basicDocument();
  b.node(2)["mesh"] = 1;
  const Result<Document> doc = loadGltf(b);
  ASSERT_FALSE(doc.ok());
  EXPECT_EQ(doc.status().code(), kInvalid);
}

TEST(GltfLoadNodes, HundredThousandDeepChainLoads) {
  constexpr size_t kDepth = 100000;
  OJson root = {{"asset", {{"version", "2.0"}}}, {"scene", 0}, {"scenes", {{{"nodes", {0}}}}}};
  OJson& nodes = root["nodes"] = OJson::array();
  for (size_t n = 0; n < kDepth; ++n) {
    OJson node = {{"translation", {0, 0, 0.001}}};
    if (n + 1 < kDepth) node["children"] = {n + 1};
    nodes.push_back(std::move(node));
  }
  const std::string text = root.dump();
  Result<Document> doc = loadBytes(std::vector<uint8_t>(text.begin(), text.end()));
  ASSERT_LOADS(doc);
  ASSERT_EQ(doc->nodes().size(), kDepth);
  EXPECT_EQ(doc->nodes().back().parent, int(kDepth - 2));
  EXPECT_NEAR(doc->restWorldMatrices()[(kDepth - 1) * 16 + 14], kDepth * double(0.001f), 1e-6);
  EXPECT_EQ(doc->referenceBasis(), "all nodes");
  EXPECT_NEAR(doc->referenceSize(), (kDepth - 1) * double(0.001f), 1e-6);
}

// ---- GLB container -------------------------------------------------------------

TEST(GltfLoadGlb, WrongMagicIsTreatedAsJson) {
  std::vector<uint8_t> glb = basicDocument().glb();
  glb[3] = 'X';
  EXPECT_LOAD_ERROR(loadBytes(glb, "", "test.glb"), kInvalid, "invalid JSON");
}

TEST(GltfLoadGlb, Version1) {
  std::vector<uint8_t> glb = basicDocument().glb();
  set32(&glb, 4, 1);
  EXPECT_LOAD_ERROR(loadBytes(glb), kInvalid, "GLB: version 1 is not 2");
}

TEST(GltfLoadGlb, HeaderLengthDiffersFromFileSize) {
  std::vector<uint8_t> glb = basicDocument().glb();
  const uint32_t size = uint32_t(glb.size());
  set32(&glb, 8, size + 4);
  EXPECT_LOAD_ERROR(loadBytes(glb), kInvalid,
                    "GLB: header length " + std::to_string(size + 4) + " differs from the file size " + std::to_string(size));
  glb.push_back(0);  // one byte more than the header says
  set32(&glb, 8, size);
  EXPECT_LOAD_ERROR(loadBytes(glb), kInvalid, "GLB: header length");
}

TEST(GltfLoadGlb, TruncatedHeader) {
  std::vector<uint8_t> glb = basicDocument().glb();
  glb.resize(16);
  EXPECT_LOAD_ERROR(loadBytes(glb), kInvalid, "GLB: truncated header (16 bytes)");
}

TEST(GltfLoadGlb, TruncatedChunk) {
  std::vector<uint8_t> glb = basicDocument().glb();
  glb.resize(glb.size() - 4);
  set32(&glb, 8, uint32_t(glb.size()));  // the header agrees; the BIN chunk runs past the end
  EXPECT_LOAD_ERROR(loadBytes(glb), kInvalid, "GLB: chunk 1 of 236 bytes");
  EXPECT_LOAD_ERROR(loadBytes(glb), kInvalid, "runs past the end of the file");
}

TEST(GltfLoadGlb, TruncatedChunkHeader) {
  std::vector<uint8_t> glb = basicDocument().glb();
  glb.insert(glb.end(), {0, 0, 0, 0});
  set32(&glb, 8, uint32_t(glb.size()));
  EXPECT_LOAD_ERROR(loadBytes(glb), kInvalid, "GLB: truncated chunk header at byte");
}

TEST(GltfLoadGlb, ChunkLengthNotAMultipleOf4) {
  std::string text = basicDocument().gltfText();
  while (text.size() % 4 != 1) text += ' ';
  const std::vector<uint8_t> glb = glbContainer(text, {}, false);
  EXPECT_LOAD_ERROR(loadBytes(glb), kInvalid,
                    "GLB: chunk 0 length " + std::to_string(text.size()) + " is not a multiple of 4");
}

TEST(GltfLoadGlb, FirstChunkNotJson) {
  std::vector<uint8_t> glb = basicDocument().glb();
  set32(&glb, 16, 0x004E4942);
  EXPECT_LOAD_ERROR(loadBytes(glb), kInvalid, "GLB: the first chunk is not JSON");
}

TEST(GltfLoadGlb, BufferByteLengthZeroDoesNotCrash) {
  const std::string text = R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":0}]})";
  EXPECT_LOAD_ERROR(loadBytes(glbContainer(text, {})), kInvalid, "buffer 0: byteLength is 0");
  EXPECT_LOAD_ERROR(loadBytes(glbContainer(text, {0, 0, 0, 0})), kInvalid, "buffer 0: byteLength is 0");
  // The same in a .gltf with an empty data URI: any result, but no crash.
  const std::string gltf =
      R"({"asset":{"version":"2.0"},"buffers":[{"uri":"data:application/octet-stream;base64,","byteLength":0}]})";
  (void)loadBytes(std::vector<uint8_t>(gltf.begin(), gltf.end()));
}

TEST(GltfLoadGlb, BinShorterThanTheBuffer) {
  GltfBuilder b = basicDocument();
  OJson root = b.json;
  root["buffers"] = OJson::array({{{"byteLength", b.bin.size() + 100}}});
  const Result<Document> doc = loadBytes(glbContainer(root.dump(), b.bin));
  ASSERT_FALSE(doc.ok());
  EXPECT_EQ(doc.status().code(), kInvalid) << doc.status().message();
}

TEST(GltfLoadGlb, GlbWithoutBinChunkButWithBufferFails) {
  GltfBuilder b = basicDocument();
  OJson root = b.json;
  root["buffers"] = OJson::array({{{"byteLength", b.bin.size()}}});
  const Result<Document> doc = loadBytes(glbContainer(root.dump(), {}));
  ASSERT_FALSE(doc.ok());
  EXPECT_EQ(doc.status().code(), kInvalid) << doc.status().message();
}

// ---- JSON ----------------------------------------------------------------------

TEST(GltfLoadJson, MillionDeepNestingFailsWithoutCrash) {
  const std::string text = "{\"a\":" + std::string(1000000, '[') + std::string(1000000, ']') + "}";
  const std::vector<uint8_t> bytes(text.begin(), text.end());
  EXPECT_LOAD_ERROR(loadBytes(bytes), kInvalid, "JSON nested deeper than 512 levels");
  std::string padded = text;
  while (padded.size() % 4) padded += ' ';
  EXPECT_LOAD_ERROR(loadBytes(glbContainer(padded, {})), kInvalid, "JSON nested deeper than 512 levels");
}

TEST(GltfLoadJson, BracketsInsideStringsDoNotCount) {
  GltfBuilder b = basicDocument();
  b.node(0)["name"] = std::string(2000, '[') + "\\\"" + std::string(2000, '{');
  Result<Document> doc = loadGltf(b);
  ASSERT_LOADS(doc);
  EXPECT_EQ(doc->nodes()[0].name.size(), 4002u);
}

TEST(GltfLoadJson, NotJson) {
  const std::string text = "this is not a glTF file";
  EXPECT_LOAD_ERROR(loadBytes(std::vector<uint8_t>(text.begin(), text.end())), kInvalid, "invalid JSON");
  EXPECT_LOAD_ERROR(loadBytes({}), kInvalid, "the file is empty");
  const std::string truncated = basicDocument().gltfText().substr(0, 100);
  EXPECT_LOAD_ERROR(loadBytes(std::vector<uint8_t>(truncated.begin(), truncated.end())), kInvalid, "invalid JSON");
}

TEST(GltfLoadJson, NotAnObject) {
  const std::string text = "[1, 2, 3]";
  EXPECT_LOAD_ERROR(loadBytes(std::vector<uint8_t>(text.begin(), text.end())), kInvalid,
                    "the JSON document is not an object");
}

// ---- Extensions ----------------------------------------------------------------

TEST(GltfLoadExtensions, UnknownRequiredExtension) {
  GltfBuilder b = basicDocument();
  b.json["extensionsUsed"] = {"EXT_animopt_unknown"};
  b.json["extensionsRequired"] = {"EXT_animopt_unknown"};
  EXPECT_LOAD_ERROR(loadGltf(b), kUnsupported, "required extension EXT_animopt_unknown is not supported");
}

TEST(GltfLoadExtensions, UnknownUsedExtensionLoadsWithAWarning) {
  GltfBuilder b = basicDocument();
  b.json["extensionsUsed"] = {"EXT_animopt_unknown"};
  Result<Document> doc = loadGltf(b);
  ASSERT_LOADS(doc);
  ASSERT_EQ(doc->warnings().size(), 1u);
  EXPECT_NE(doc->warnings()[0].find("EXT_animopt_unknown"), std::string::npos) << doc->warnings()[0];
}

// assimp's FB_ngon_encoding: an empty object on a primitive. Holding no number, an
// unknown extension can name no accessor or bufferView (strings, booleans and nulls
// name nothing): it is treated as a known one.
TEST(GltfLoadExtensions, UnknownExtensionWithoutNumbersIsTreatedAsKnown) {
  GltfBuilder b = basicDocument();
  b.json["extensionsUsed"] = {"FB_ngon_encoding", "EXT_animopt_words"};
  b.json["meshes"][0]["primitives"][0]["extensions"]["FB_ngon_encoding"] = OJson::object();
  b.node(1)["extensions"]["EXT_animopt_words"] = {{"a", {{"b", "12"}, {"c", {true, nullptr}}}}};
  // Numbers in extras are no extension's, even under a key named "extensions".
  b.node(2)["extras"] = {{"extensions", {{"EXT_animopt_words", {{"index", 3}}}}}};
  Result<Document> doc = loadGltf(b);
  ASSERT_LOADS(doc);
  EXPECT_FALSE(doc->impl().unknown_references);
  EXPECT_TRUE(doc->impl().unknown_numbers.empty());
  ASSERT_EQ(doc->warnings().size(), 2u);
  EXPECT_EQ(doc->warnings()[0], "extension FB_ngon_encoding is unknown and holds no number (it can name no accessor "
                                "or bufferView): kept as it is, and treated as a known one");
  EXPECT_NE(doc->warnings()[1].find("EXT_animopt_words is unknown and holds no number"), std::string::npos);
}

// Numbers are looked for in every extensions.<name> object, wherever it is (here a
// material's, the root's, and one inside a known extension's object); their
// non-negative integers are the indices the extension might hold.
TEST(GltfLoadExtensions, UnknownExtensionNumbersAreFoundAnywhere) {
  struct Case {
    const char* place;
    std::function<void(GltfBuilder&)> put;
    std::set<uint64_t> numbers;
  };
  const std::vector<Case> cases = {
      {"material", [](GltfBuilder& b) { b.push("materials", {{"extensions", {{"EXT_animopt_x", {{"texture", {{"index", 4}}}}}}}}); }, {4}},
      {"root", [](GltfBuilder& b) { b.json["extensions"]["EXT_animopt_x"] = {{"list", {0, 2.0, 2.5, -1}}}; }, {0, 2}},
      {"inside a known extension", [](GltfBuilder& b) {
         b.json["extensions"]["KHR_lights_punctual"] = {{"lights", {{{"type", "point"}}}}};
         b.node(0)["extensions"]["KHR_lights_punctual"] = {{"light", 0}, {"extensions", {{"EXT_animopt_x", {{"n", 7}}}}}};
         b.json["extensionsUsed"].push_back("KHR_lights_punctual");
       }, {7}},
      {"a float only", [](GltfBuilder& b) { b.node(1)["extensions"]["EXT_animopt_x"] = {{"weight", 0.5}}; }, {}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.place);
    GltfBuilder b = basicDocument();
    b.json["extensionsUsed"] = {"EXT_animopt_x"};
    c.put(b);
    Result<Document> doc = loadGltf(b);
    ASSERT_LOADS(doc);
    EXPECT_TRUE(doc->impl().unknown_references);
    EXPECT_EQ(doc->impl().unknown_numbers, c.numbers);
    ASSERT_EQ(doc->warnings().size(), 1u);
    EXPECT_EQ(doc->warnings()[0], "extension EXT_animopt_x is unknown and holds numbers (it might name accessors or "
                                  "bufferViews by index): kept as it is; every accessor and bufferView keeps its index");
  }
}

TEST(GltfLoadExtensions, KnownRequiredExtensionLoads) {
  GltfBuilder b = basicDocument();
  b.json["extensionsUsed"] = {"KHR_mesh_quantization"};
  b.json["extensionsRequired"] = {"KHR_mesh_quantization"};
  Result<Document> doc = loadGltf(b);
  ASSERT_LOADS(doc);
  EXPECT_TRUE(doc->warnings().empty());
}

// EXT_meshopt_compression is decoded on load (valid data: pipeline Meshopt test with
// gltfpack); every range and field of the extension is checked first.
TEST(GltfLoadExtensions, MeshoptCompressionFieldsAreChecked) {
  auto broken = [](const Json& extension) {
    GltfBuilder b = basicDocument();
    b.json["extensionsUsed"] = {"EXT_meshopt_compression"};
    b.view(2)["extensions"] = {{"EXT_meshopt_compression", extension}};
    return b;
  };
  const Json good = {{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 8}, {"byteStride", 4}, {"count", 2}, {"mode", "ATTRIBUTES"}};
  Json e = good;
  e["buffer"] = 7;
  EXPECT_LOAD_ERROR(loadGltf(broken(e)), kInvalid, "bufferView 2 EXT_meshopt_compression: buffer index 7 out of range");
  e = good;
  e["byteLength"] = 1u << 30;
  EXPECT_LOAD_ERROR(loadGlb(broken(e)), kInvalid, "bufferView 2 EXT_meshopt_compression: bytes 0..");
  e = good;
  e["mode"] = "SPIRAL";
  EXPECT_LOAD_ERROR(loadGltf(broken(e)), kInvalid, "unknown mode 'SPIRAL'");
  e = good;
  e["byteStride"] = 6;
  EXPECT_LOAD_ERROR(loadGltf(broken(e)), kInvalid, "byteStride 6 is not valid for ATTRIBUTES");
  e = good;
  e["count"] = 1000000;
  EXPECT_LOAD_ERROR(loadGltf(broken(e)), kInvalid, "exceed the bufferView");
  e = good;
  e["filter"] = "QUATERNION";
  EXPECT_LOAD_ERROR(loadGltf(broken(e)), kInvalid, "filter 'QUATERNION' is not valid");
  // Bytes that are not a meshopt stream: the decoder's error, no crash.
  EXPECT_LOAD_ERROR(loadGltf(broken(good)), kInvalid, "compressed data cannot be decoded");
  // Declared but unused: loads, and the warning says the output is uncompressed.
  GltfBuilder b = basicDocument();
  b.json["extensionsUsed"] = {"EXT_meshopt_compression"};
  b.json["extensionsRequired"] = {"EXT_meshopt_compression"};
  Result<Document> doc = loadGlb(b);
  ASSERT_LOADS(doc);
  ASSERT_EQ(doc->warnings().size(), 1u);
  EXPECT_NE(doc->warnings()[0].find("written uncompressed"), std::string::npos);
}

// A KHR_animation_pointer channel has no target.node: passed through, its sampler
// not simplifiable (gltf_io.h, Channel::node == -1).
TEST(GltfLoadExtensions, AnimationPointerChannelIsPassedThrough) {
  GltfBuilder b = basicDocument();
  b.json["extensionsUsed"] = {"KHR_animation_pointer"};
  const int sampler = b.addSampler(1, 2);
  b.pushAnimation(0, "channels",
                  {{"sampler", sampler},
                   {"target", {{"path", "pointer"},
                               {"extensions", {{"KHR_animation_pointer", {{"pointer", "/nodes/0/translation"}}}}}}}});
  Result<Document> doc = loadGltf(b);
  ASSERT_LOADS(doc);
  const Animation& animation = doc->animations()[0];
  ASSERT_EQ(animation.channels.size(), 4u);
  EXPECT_EQ(animation.channels[3].node, -1);
  EXPECT_FALSE(animation.channels[3].core_path);
  EXPECT_TRUE(animation.samplers[size_t(sampler)].used);
  EXPECT_FALSE(animation.samplers[size_t(sampler)].simplifiable);
  EXPECT_TRUE(animation.samplers[0].simplifiable);
}

// ---- External resources --------------------------------------------------------

// dir/sub/model.gltf whose buffer URI is `uri`; dir/x.bin, dir/sub/model.bin and
// /tmp-dir/abs.bin all hold the right bytes, so only refusing to read them fails.
class ExternalBufferTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(dir_.path().empty());
    ASSERT_EQ(mkdir(dir_.file("sub").c_str(), 0755), 0);
    writeFile(dir_.file("x.bin"), b_.bin);
    writeFile(dir_.file("sub/model.bin"), b_.bin);
    ASSERT_EQ(symlink(dir_.file("x.bin").c_str(), dir_.file("sub/link.bin").c_str()), 0);
  }

  Result<Document> loadWithUri(const std::string& uri) {
    OJson root = b_.json;
    root["buffers"] = OJson::array({{{"uri", uri}, {"byteLength", b_.bin.size()}}});
    const std::string text = root.dump();
    writeFile(dir_.file("sub/model.gltf"), std::vector<uint8_t>(text.begin(), text.end()));
    return loadFile(dir_.file("sub/model.gltf"));
  }

  TempDir dir_;
  GltfBuilder b_ = basicDocument();
};

TEST_F(ExternalBufferTest, BufferBesideTheFileLoads) {
  Result<Document> doc = loadWithUri("model.bin");
  ASSERT_LOADS(doc);
  EXPECT_EQ(doc->fileBytes(), readFile(dir_.file("sub/model.gltf")).size() + b_.bin.size());
  EXPECT_EQ(doc->path(), dir_.file("sub/model.gltf"));
}

TEST_F(ExternalBufferTest, RelativeUriEscapingTheFolderIsRefused) {
  const Result<Document> doc = loadWithUri("../x.bin");
  ASSERT_FALSE(doc.ok()) << "read a buffer outside the input's folder";
  EXPECT_EQ(doc.status().code(), kInvalid) << doc.status().message();
}

TEST_F(ExternalBufferTest, AbsoluteUriIsRefused) {
  Result<Document> doc = loadWithUri(dir_.file("x.bin"));
  ASSERT_FALSE(doc.ok()) << "read a buffer by absolute path";
  EXPECT_EQ(doc.status().code(), kInvalid) << doc.status().message();
  doc = loadWithUri("/etc/passwd");
  ASSERT_FALSE(doc.ok());
  EXPECT_EQ(doc.status().code(), kInvalid) << doc.status().message();
}

TEST_F(ExternalBufferTest, SymlinkLeavingTheFolderIsRefused) {
  const Result<Document> doc = loadWithUri("link.bin");
  ASSERT_FALSE(doc.ok()) << "followed a link out of the input's folder";
  EXPECT_EQ(doc.status().code(), kInvalid) << doc.status().message();
}

TEST_F(ExternalBufferTest, MissingBuffer) {
  const Result<Document> doc = loadWithUri("missing.bin");
  ASSERT_FALSE(doc.ok());
  EXPECT_EQ(doc.status().code(), kInvalid) << doc.status().message();
}

TEST_F(ExternalBufferTest, LoadMemoryWithoutBaseDirReadsNoFile) {
  OJson root = b_.json;
  root["buffers"] = OJson::array({{{"uri", "model.bin"}, {"byteLength", b_.bin.size()}}});
  const std::string text = root.dump();
  const Result<Document> doc = loadBytes(std::vector<uint8_t>(text.begin(), text.end()));
  ASSERT_FALSE(doc.ok());
  EXPECT_EQ(doc.status().code(), kInvalid);
  ASSERT_LOADS(loadBytes(std::vector<uint8_t>(text.begin(), text.end()), dir_.file("sub")));
}

TEST(GltfLoadExternal, BadDataUri) {
  for (const std::string& uri : {std::string("data:application/octet-stream;base64,@@@@!!!!"),
                                std::string("data:text/plain;base64,AAAA"), std::string("data:;base64")}) {
    SCOPED_TRACE(uri);
    GltfBuilder b = basicDocument();
    OJson root = b.json;
    root["buffers"] = OJson::array({{{"uri", uri}, {"byteLength", b.bin.size()}}});
    const std::string text = root.dump();
    const Result<Document> doc = loadBytes(std::vector<uint8_t>(text.begin(), text.end()));
    ASSERT_FALSE(doc.ok());
    EXPECT_EQ(doc.status().code(), kInvalid) << doc.status().message();
  }
}

TEST(GltfLoadExternal, ImagesAreNeverRead) {
  GltfBuilder b = basicDocument();
  b.push("images", {{"uri", "missing.png"}});
  b.push("images", {{"uri", "/"}});  // a directory: tinygltf would try to read it
  b.push("images", {{"bufferView", b.addView({1, 2, 3, 4})}, {"mimeType", "image/png"}});
  ASSERT_LOADS(loadGltf(b));
  ASSERT_LOADS(loadGlb(b));
}

// ---- The Document view ---------------------------------------------------------

TEST(GltfDocument, NodesParentsChildren) {
  Result<Document> doc = loadGltf(basicDocument());
  ASSERT_LOADS(doc);
  const std::vector<Node>& nodes = doc->nodes();
  ASSERT_EQ(nodes.size(), 3u);
  EXPECT_EQ(nodes[0].name, "root");
  EXPECT_EQ(nodes[1].name, "arm");
  EXPECT_EQ(nodes[2].name, "face");
  EXPECT_EQ(nodes[0].parent, -1);
  EXPECT_EQ(nodes[0].children, (std::vector<int>{1, 2}));
  EXPECT_EQ(nodes[1].parent, 0);
  EXPECT_EQ(nodes[2].parent, 0);
  EXPECT_EQ(nodes[2].mesh, 0);
  EXPECT_EQ(nodes[2].morph_target_count, 2u);
  EXPECT_EQ(nodes[1].mesh, -1);
  EXPECT_EQ(nodes[1].morph_target_count, 0u);
  EXPECT_EQ(nodes[1].translation[0], 1.0f);
  EXPECT_EQ(nodes[1].rotation[3], 1.0f);
  EXPECT_EQ(nodes[1].scale[2], 1.0f);
  EXPECT_FALSE(nodes[1].has_matrix);
}

TEST(GltfDocument, RestTrsAndWorldMatrices) {
  GltfBuilder b = basicDocument();
  const float s = 0.38268343f, c = 0.92387953f;  // 45 degrees about x
  b.node(0)["translation"] = {0, 0, 5};
  b.node(0)["scale"] = {2, 2, 2};
  b.node(1)["rotation"] = {s, 0, 0, c};
  Result<Document> doc = loadGltf(b);
  ASSERT_LOADS(doc);
  const Node& arm = doc->nodes()[1];
  EXPECT_EQ(arm.rotation[0], s);
  EXPECT_EQ(arm.rotation[3], c);
  const std::vector<double>& world = doc->restWorldMatrices();
  ASSERT_EQ(world.size(), 3u * 16);
  // arm world position = root T + root S * (1, 0, 0) = (2, 0, 5)
  EXPECT_NEAR(world[16 + 12], 2.0, 1e-9);
  EXPECT_NEAR(world[16 + 13], 0.0, 1e-9);
  EXPECT_NEAR(world[16 + 14], 5.0, 1e-9);
  // arm's local y axis turned 45 degrees towards z, then scaled by 2
  EXPECT_NEAR(world[16 + 5], 2.0 * (1 - 2 * double(s) * s), 1e-6);
  EXPECT_NEAR(world[16 + 6], 2.0 * (2 * double(s) * c), 1e-6);
}

TEST(GltfDocument, MatrixIsDecomposed) {
  GltfBuilder b = basicDocument();
  // T(1, 2, 3) * R(90 degrees about z) * S(2, 3, 4), column-major.
  b.node(1).erase("translation");
  b.node(1)["matrix"] = {0, 2, 0, 0, -3, 0, 0, 0, 0, 0, 4, 0, 1, 2, 3, 1};
  Result<Document> doc = loadGltf(b);
  ASSERT_LOADS(doc);
  const Node& node = doc->nodes()[1];
  EXPECT_TRUE(node.has_matrix);
  EXPECT_EQ(node.matrix[4], -3.0f);
  const float expected_t[3] = {1, 2, 3}, expected_r[4] = {0, 0, 0.70710678f, 0.70710678f}, expected_s[3] = {2, 3, 4};
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(node.translation[i], expected_t[i], 1e-6) << i;
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(node.rotation[i], expected_r[i], 1e-6) << i;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(node.scale[i], expected_s[i], 1e-6) << i;
  const double* world = &doc->restWorldMatrices()[16];
  for (int i = 0; i < 16; ++i) EXPECT_EQ(world[i], double(node.matrix[i])) << i;
}

TEST(GltfDocument, MirroringMatrixGetsANegativeScale) {
  GltfBuilder b = basicDocument();
  b.node(1)["matrix"] = {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  Result<Document> doc = loadGltf(b);
  ASSERT_LOADS(doc);
  const Node& node = doc->nodes()[1];
  EXPECT_FLOAT_EQ(node.scale[0], -1.0f);
  EXPECT_FLOAT_EQ(node.scale[1], 1.0f);
  EXPECT_FLOAT_EQ(std::fabs(node.rotation[3]), 1.0f);
}

TEST(GltfDocument, BadMatrix) {
  GltfBuilder b = basicDocument();
  b.node(1)["matrix"] = {1, 0, 0};
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "node 1 'arm': 'matrix' is not an array of 16 numbers");
}

TEST(GltfDocument, AnimationsCurves) {
  GltfBuilder b = basicDocument();
  b.json["animations"][0]["name"] = "Wave";
  b.sampler(2)["interpolation"] = "STEP";
  b.addSampler(1, 2);  // sampler 3: used by no channel
  Result<Document> doc = loadGltf(b);
  ASSERT_LOADS(doc);
  ASSERT_EQ(doc->animations().size(), 1u);
  const Animation& animation = doc->animations()[0];
  EXPECT_EQ(animation.name, "Wave");
  ASSERT_EQ(animation.channels.size(), 3u);
  ASSERT_EQ(animation.samplers.size(), 4u);
  EXPECT_EQ(animation.channels[1].sampler, 1u);
  EXPECT_EQ(animation.channels[1].node, 1);
  EXPECT_EQ(animation.channels[1].path, Path::kRotation);
  EXPECT_TRUE(animation.channels[1].core_path);
  EXPECT_EQ(animation.channels[2].path, Path::kWeights);

  const std::vector<float> times = {0, 0.5f, 1, 1.5f, 2};
  const Sampler& translation = animation.samplers[0];
  EXPECT_EQ(translation.input_accessor, 1u);
  EXPECT_EQ(translation.output_accessor, 2u);
  EXPECT_EQ(translation.curve.path, Path::kTranslation);
  EXPECT_EQ(translation.curve.interpolation, Interpolation::kLinear);
  EXPECT_EQ(translation.curve.dimension, 3u);
  EXPECT_EQ(translation.curve.times, times);
  EXPECT_EQ(translation.curve.values, (std::vector<float>{0, 0, 0, 2, 0, 0, 2, 1, 0, 3, 1, 0, 4, 0, 0}));
  EXPECT_TRUE(translation.used);
  EXPECT_TRUE(translation.simplifiable);

  const Sampler& rotation = animation.samplers[1];
  EXPECT_EQ(rotation.curve.dimension, 4u);
  EXPECT_EQ(rotation.curve.keyCount(), 5u);
  EXPECT_EQ(rotation.curve.values[19], -1.0f);

  const Sampler& weights = animation.samplers[2];
  EXPECT_EQ(weights.curve.path, Path::kWeights);
  EXPECT_EQ(weights.curve.interpolation, Interpolation::kStep);
  EXPECT_EQ(weights.curve.dimension, 2u);
  EXPECT_EQ(weights.curve.times, times);
  EXPECT_EQ(weights.curve.values, (std::vector<float>{0, 1, 0.5f, 0.5f, 1, 0, 0.25f, 0.75f, 0, 0}));

  EXPECT_FALSE(animation.samplers[3].used);
  EXPECT_FALSE(animation.samplers[3].simplifiable);
}

TEST(GltfDocument, CubicSplineCurve) {
  // 2 keys, translation x: value 0 -> 1, in-tangents 10 / 20, out-tangents 30 / 40
  GltfBuilder b = basicDocument();
  const int times = b.addFloats({0, 1}, "SCALAR");
  const int values = b.addFloats({10, 0, 0, 0, 0, 0, 30, 0, 0, 20, 0, 0, 1, 0, 0, 40, 0, 0}, "VEC3");
  b.sampler(0) = {{"input", times}, {"output", values}, {"interpolation", "CUBICSPLINE"}};
  Result<Document> doc = loadGltf(b);
  ASSERT_LOADS(doc);
  const Curve& curve = doc->animations()[0].samplers[0].curve;
  EXPECT_EQ(curve.interpolation, Interpolation::kCubicSpline);
  EXPECT_EQ(curve.keyCount(), 2u);
  EXPECT_EQ(curve.stride(), 9u);
  EXPECT_EQ(curve.keyValue(1)[0], 1.0f);
  EXPECT_EQ(curve.values[15], 40.0f);
}

TEST(GltfDocument, SharedSamplerAcrossTranslationAndScale) {
  GltfBuilder b = basicDocument();
  b.addChannel(0, 2, "scale");
  Result<Document> doc = loadGltf(b);
  ASSERT_LOADS(doc);
  EXPECT_TRUE(doc->animations()[0].samplers[0].simplifiable);
  // A rotation channel sharing a translation sampler is refused.
  b.addChannel(0, 2, "rotation");
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "channel 4: shares sampler 0 with a channel of another kind");
}

TEST(GltfDocument, SkinsAndSkinReferenceSize) {
  GltfBuilder b = basicDocument();
  b.node(2)["translation"] = {0, 3, 4};
  b.push("skins", {{"name", "Armature"}, {"inverseBindMatrices", b.addInverseBindMatrices(2)}, {"joints", {1, 2}}});
  b.node(2)["skin"] = 0;
  Result<Document> doc = loadGltf(b);
  ASSERT_LOADS(doc);
  ASSERT_EQ(doc->skins().size(), 1u);
  EXPECT_EQ(doc->skins()[0].name, "Armature");
  EXPECT_EQ(doc->skins()[0].joints, (std::vector<int>{1, 2}));
  EXPECT_EQ(doc->nodes()[2].skin, 0);
  // joints at (1, 0, 0) and (0, 3, 4)
  EXPECT_DOUBLE_EQ(doc->referenceSize(), std::sqrt(26.0));
  EXPECT_EQ(doc->referenceBasis(), "skin joints");
}

// glTF 2.0 section 5.28: skin.inverseBindMatrices is optional (identity matrices).
TEST(GltfDocument, SkinWithoutInverseBindMatricesLoads) {
  GltfBuilder b = basicDocument();
  b.push("skins", {{"joints", {1, 2}}});
  Result<Document> doc = loadGltf(b);
  ASSERT_LOADS(doc);
  EXPECT_EQ(doc->skins()[0].joints, (std::vector<int>{1, 2}));
}

TEST(GltfDocument, SkinJointOutOfRange) {
  GltfBuilder b = basicDocument();
  b.push("skins", {{"inverseBindMatrices", b.addInverseBindMatrices(2)}, {"joints", {1, 3}}});
  EXPECT_LOAD_ERROR(loadGltf(b), kInvalid, "skin 0: joint 1 is not a node index");
}

TEST(GltfDocument, RigidReferenceSize) {
  // Animated: node 1 (1, 0, 0) and node 2 (0, 3, 4) with its child node 3 (0, 3, 14);
  // node 0, the static root at the origin, does not count.
  GltfBuilder b = basicDocument();
  b.node(0)["translation"] = {-100, 0, 0};
  b.node(1)["translation"] = {101, 0, 0};
  b.node(2)["translation"] = {100, 3, 4};
  b.node(2)["children"] = {3};
  b.addNode({{"name", "eye"}, {"translation", {0, 0, 10}}});
  Result<Document> doc = loadGltf(b);
  ASSERT_LOADS(doc);
  EXPECT_EQ(doc->referenceBasis(), "animated nodes + descendants");
  EXPECT_DOUBLE_EQ(doc->referenceSize(), std::sqrt(1.0 + 9.0 + 196.0));
}

TEST(GltfDocument, MeshOnlyReferenceSize) {
  // One node, scaled by 2, with mesh 0: POSITION box (0,0,0)..(1,1,0) -> (0,0,0)..(2,2,0)
  GltfBuilder b = basicDocument();
  b.json.erase("animations");
  b.json["nodes"] = {{{"mesh", 0}, {"scale", {2, 2, 2}}}};
  Result<Document> doc = loadGltf(b);
  ASSERT_LOADS(doc);
  EXPECT_EQ(doc->referenceBasis(), "mesh bounds");
  EXPECT_DOUBLE_EQ(doc->referenceSize(), 2.0 * std::sqrt(2.0));
}

TEST(GltfDocument, AllNodesAndUnitReferenceSize) {
  GltfBuilder b;
  b.addNode({{"children", {1}}});
  b.addNode({{"translation", {3, 4, 0}}});
  Result<Document> doc = loadGltf(b);
  ASSERT_LOADS(doc);
  EXPECT_EQ(doc->referenceBasis(), "all nodes");
  EXPECT_DOUBLE_EQ(doc->referenceSize(), 5.0);

  GltfBuilder single;
  single.addNode(OJson::object());
  doc = loadGltf(single);
  ASSERT_LOADS(doc);
  EXPECT_EQ(doc->referenceBasis(), "unit (no extent)");
  EXPECT_EQ(doc->referenceSize(), 1.0);
}

TEST(GltfDocument, FormatFromPath) {
  EXPECT_EQ(formatFromPath("a/b.GLB").value(), FileFormat::kGlb);
  EXPECT_EQ(formatFromPath("x.gltf").value(), FileFormat::kGltf);
  EXPECT_FALSE(formatFromPath("x.obj").ok());
  EXPECT_FALSE(formatFromPath("gltf").ok());
}

TEST(GltfDocument, LoadFileErrors) {
  EXPECT_LOAD_ERROR(loadFile("/nonexistent/animopt/model.glb"), kInvalid, "cannot open");
  EXPECT_LOAD_ERROR(loadFile("/"), kInvalid, "is a directory");
  TempDir dir;
  writeFile(dir.file("big.glb"), basicDocument().glb());
  LoadOptions options;
  options.max_file_bytes = 100;
  EXPECT_LOAD_ERROR(loadFile(dir.file("big.glb"), options), kInvalid, "exceeds the limit of 100 bytes");
}

// ---- Animation cost (docs/bytes.md, "Measures") -------------------------------

// One node with a mesh, animated by a translation and a rotation of 2 keys each. The
// times (accessor 1) share bufferView 1 with the translations (accessor 2); the
// rotations (accessor 3) have bufferView 2 to themselves. With `times_in_mesh`, the
// mesh also reads the times as its attribute _TIME.
GltfBuilder costDocument(bool times_in_mesh) {
  GltfBuilder b;
  b.json = OJson::parse(std::string(R"({"asset":{"version":"2.0"},"nodes":[{"mesh":0}],)") +
                        R"("meshes":[{"primitives":[{"attributes":{"POSITION":0)" + (times_in_mesh ? R"(,"_TIME":1)" : "") +
                        R"(}}]}],"accessors":[)"
                        R"({"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"},)"
                        R"({"bufferView":1,"componentType":5126,"count":2,"type":"SCALAR"},)"
                        R"({"bufferView":1,"byteOffset":8,"componentType":5126,"count":2,"type":"VEC3"},)"
                        R"({"bufferView":2,"componentType":5126,"count":2,"type":"VEC4"}],)"
                        R"("bufferViews":[{"buffer":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":32},)"
                        R"({"buffer":0,"byteOffset":68,"byteLength":32}],)"
                        R"("animations":[{"name":"A","channels":[{"sampler":0,"target":{"node":0,"path":"translation"}},)"
                        R"({"sampler":1,"target":{"node":0,"path":"rotation"}}],)"
                        R"("samplers":[{"input":1,"output":2},{"input":1,"output":3}]}]})");
  const std::vector<float> floats = {0, 0, 0, 1, 0, 0, 0, 1, 0,  // positions
                                     0, 1,                       // times
                                     0, 0, 0, 1, 2, 3,           // translations
                                     0, 0, 0, 1, 0, 0, 0, 1};    // rotations
  b.bin = toBytes(floats);
  return b;
}

// Animation bytes: times 2 x 4 + translations 2 x 12 + rotations 2 x 16 = 64.
// JSON text, each object compact plus its comma:
//   the animation: {"name":"A",  12 + "channels":[  12 + channel 0 54 ({"sampler":0, 13
//     "target":{ 10 "node":0, 9 "path":"translation" 20 }} 2) + , 1 + channel 1 51
//     ("rotation" is 3 shorter) + ], 2 + "samplers":[ 12 + {"input":1,"output":2} 22 + , 1
//     + 22 + ]} 2 = 191, + 1 = 192;
//   accessor 2: {"bufferView":1, 16 "byteOffset":8, 15 "componentType":5126, 21 "count":2, 10
//     "type":"VEC3"} 14 = 76, + 1 = 77;  accessor 3: 16 + 21 + 10 + 14 = 61, + 1 = 62;
//   bufferView 2: {"buffer":0, 12 "byteOffset":68, 16 "byteLength":32} 16 = 44, + 1 = 45;
//   accessor 1 (16 + 21 + 10 + "type":"SCALAR"} 16 = 63, + 1 = 64) and bufferView 1 (44 + 1 =
//     45) count only when the mesh does not read the times.
// With the mesh reading them: 192 + 77 + 62 + 45 = 376 of JSON, cost 64 + 376 = 440. Without:
// 376 + 64 + 45 = 485, cost 549. Accessor 0 and bufferView 0 (the mesh's) never count.
TEST(AnimationCost, CountsTheJsonOfWhatOnlyTheAnimationsUse) {
  for (bool times_in_mesh : {true, false}) {
    Result<Document> doc = loadGlb(costDocument(times_in_mesh));
    ASSERT_LOADS(doc);
    EXPECT_EQ(doc->animationBytes(), 64u);
    EXPECT_EQ(doc->animationJsonBytes(), times_in_mesh ? 376u : 485u);
    EXPECT_EQ(doc->animationCost(), times_in_mesh ? 440u : 549u);
  }
}

// An image in bufferView 2 (with the rotations) keeps that bufferView out: 376 - 45 = 331.
TEST(AnimationCost, ABufferViewAnImageReadsIsNotTheAnimations) {
  GltfBuilder b = costDocument(true);
  b.json["images"] = OJson::array({{{"bufferView", 2}, {"mimeType", "image/png"}}});
  Result<Document> doc = loadGlb(b);
  ASSERT_LOADS(doc);
  EXPECT_EQ(doc->animationJsonBytes(), 331u);
}

// Pinned on the bundled walker: 26 channels, 26 samplers over 32 accessors in 32
// bufferViews, none of them read by the mesh or the skin (all 32 of each count). The
// JSON figure was checked once by an independent count (Python's json.dumps with
// separators (',', ':') over the GLB's JSON chunk): a regression check, not a target.
TEST(AnimationCost, Walker) {
  Result<Document> doc = loadFile(std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb");
  ASSERT_LOADS(doc);
  EXPECT_EQ(doc->animationBytes(), 159864u);
  EXPECT_EQ(doc->animationJsonBytes(), 6940u);
  EXPECT_EQ(doc->animationCost(), 166804u);
}

// ---- Shared data ---------------------------------------------------------------

TEST(GltfSharedData, EveryFileLoads) {
  SKIP_WITHOUT_SHARED_DATA();
  for (const std::string& name : sharedModels()) {
    SCOPED_TRACE(name);
    Result<Document> doc = loadShared(name);
    ASSERT_LOADS(doc);
    EXPECT_FALSE(doc->animations().empty());
    for (const Animation& animation : doc->animations())
      for (const Sampler& sampler : animation.samplers) {
        EXPECT_TRUE(sampler.simplifiable);
        EXPECT_GE(sampler.curve.keyCount(), 1u);
        EXPECT_EQ(sampler.curve.values.size(), sampler.curve.keyCount() * sampler.curve.stride());
      }
  }
}

TEST(GltfSharedData, ReferenceSizesMatchValidationJson) {
  SKIP_WITHOUT_SHARED_DATA();
  std::ifstream in(sharedDataDir() + "/validation.json");
  ASSERT_TRUE(in) << "no validation.json";
  const OJson summary = OJson::parse(in);
  size_t checked = 0;
  for (const OJson& entry : summary) {
    const std::string name = entry["file"].get<std::string>();
    SCOPED_TRACE(name);
    Result<Document> doc = loadShared(name);
    ASSERT_LOADS(doc);
    const double expected = entry["reference"]["diagonal"].get<double>();
    EXPECT_NEAR(doc->referenceSize(), expected, 1e-4 * expected);
    // "skin joints (rest pose)" -> "skin joints"
    const std::string basis = entry["reference"]["basis"].get<std::string>();
    EXPECT_EQ(basis.rfind(doc->referenceBasis(), 0), 0u) << basis << " vs " << doc->referenceBasis();
    ++checked;
  }
  EXPECT_EQ(checked, sharedModels().size());
}

}  // namespace
}  // namespace animopt::gltf::testing
