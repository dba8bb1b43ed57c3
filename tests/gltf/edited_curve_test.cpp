// editedCurve (gltf_io.h): the curve a SamplerEdit makes is the one saveMemory
// writes, as read back (kept keys, interpolation, replacement, stored component,
// repaired rotations as floats).
#include <gtest/gtest.h>

#include <cmath>

#include "gltf_builder.h"

namespace animopt::gltf::testing {
namespace {

// Saves doc with `edits` as GLB, loads it back and returns its sampler s of animation 0.
Sampler savedSampler(const Document& doc, const std::vector<SamplerEdit>& edits, uint32_t s) {
  Result<std::vector<OutputFile>> files = saveMemory(doc, edits, FileFormat::kGlb, "out.glb");
  EXPECT_TRUE(files.ok()) << files.status().message();
  if (!files.ok()) return Sampler();
  const std::vector<uint8_t>& bytes = files.value()[0].bytes;
  Result<Document> out = loadMemory(bytes.data(), bytes.size(), "", "out.glb");
  EXPECT_TRUE(out.ok()) << out.status().message();
  return out.ok() ? out->animations()[0].samplers[s] : Sampler();
}

void expectSameCurve(const Curve& a, const Curve& b) {
  EXPECT_EQ(a.interpolation, b.interpolation);
  EXPECT_EQ(a.dimension, b.dimension);
  ASSERT_EQ(a.keyCount(), b.keyCount());
  for (size_t k = 0; k < a.keyCount(); ++k) EXPECT_EQ(a.times[k], b.times[k]) << "key " << k;
  EXPECT_TRUE(sameBits(a.values, b.values));
}

// basicDocument's translation x: 0, 2, 2, 3, 4 at t = 0 .. 2; keys 0, 2, 4 kept,
// played as STEP.
TEST(EditedCurve, KeptKeysAreTheSavedOnes) {
  Result<Document> in = loadGlb(basicDocument());
  ASSERT_LOADS(in);
  const SamplerEdit edit{0, 0, {0, 2, 4}, Interpolation::kStep};
  const Curve curve = editedCurve(in->animations()[0].samplers[0], edit);
  ASSERT_EQ(curve.keyCount(), 3u);
  EXPECT_EQ(curve.times[1], 1.0f);
  EXPECT_EQ(curve.keyValue(2)[0], 4.0f);
  EXPECT_EQ(curve.interpolation, Interpolation::kStep);
  expectSameCurve(curve, savedSampler(in.value(), {edit}, 0).curve);
}

// A float rotation stored as normalized SHORT: each value as it reads back.
TEST(EditedCurve, OutputComponentRoundsAsStored) {
  Result<Document> in = loadGlb(basicDocument());
  ASSERT_LOADS(in);
  SamplerEdit edit{0, 1, {0, 1, 2, 3, 4}, Interpolation::kLinear};
  edit.set_output_component = true;
  edit.output_component = ComponentType::kShort;
  const Sampler& sampler = in->animations()[0].samplers[1];
  const Curve curve = editedCurve(sampler, edit);
  EXPECT_NE(curve.values[6], sampler.curve.values[6]);  // 0.70710678 is not a SHORT step
  EXPECT_EQ(curve.values[6], storedValue(sampler.curve.values[6], ComponentType::kShort));
  const Sampler saved = savedSampler(in.value(), {edit}, 1);
  EXPECT_EQ(saved.output_component, ComponentType::kShort);
  expectSameCurve(curve, saved.curve);
}

// A replacement for a sampler stored as normalized SHORT (no output component set):
// written in the input's type, so its values round to SHORT steps.
TEST(EditedCurve, AReplacementTakesTheInputsComponent) {
  GltfBuilder b = basicDocument();
  b.sampler(1)["output"] = b.addNormalized(
      std::vector<int16_t>{0, 0, 0, 32767, 0, 0, 23170, 23170, 0, 0, 32767, 0, 0, 0, 23170, -23170, 0, 0, 0, -32767},
      kShort, "VEC4");
  Result<Document> in = loadGlb(b);
  ASSERT_LOADS(in);
  const Sampler& sampler = in->animations()[0].samplers[1];
  ASSERT_EQ(sampler.output_component, ComponentType::kShort);
  SamplerEdit edit{0, 1, {}, Interpolation::kLinear};
  edit.replace = true;
  edit.replacement = selectKeys(sampler.curve, {0, 4}, Interpolation::kLinear);
  edit.replacement.values[0] = 0.001f;  // between SHORT steps (32.767 of them), still unit length within 1e-6
  const Curve curve = editedCurve(sampler, edit);
  ASSERT_EQ(curve.keyCount(), 2u);
  EXPECT_NE(curve.values[0], 0.001f);
  EXPECT_EQ(curve.values[0], 33.0f / 32767.0f);
  expectSameCurve(curve, savedSampler(in.value(), {edit}, 1).curve);
}

// A BYTE rotation with a key that is not unit length is normalized on load; its
// kept keys are written (and read back) as floats, not rounded to BYTE again.
TEST(EditedCurve, RepairedRotationsStayFloats) {
  GltfBuilder b = basicDocument();
  b.sampler(1)["output"] = b.addNormalized(
      std::vector<int8_t>{0, 0, 0, 127, 0, 0, 90, 90, 0, 0, 127, 60, 0, 0, 0, 127, 0, 0, 0, 127}, kByte, "VEC4");
  Result<Document> in = loadGlb(b);
  ASSERT_LOADS(in);
  const Sampler& sampler = in->animations()[0].samplers[1];
  ASSERT_TRUE(sampler.repaired);
  const SamplerEdit edit{0, 1, {0, 2, 4}, Interpolation::kLinear};
  const Curve curve = editedCurve(sampler, edit);
  // Key 2, (0, 0, 1, 0.47) normalized: z = 127 / sqrt(127^2 + 60^2).
  EXPECT_NEAR(curve.keyValue(1)[2], 127.0 / std::sqrt(127.0 * 127 + 60.0 * 60), 1e-6);
  EXPECT_EQ(curve.keyValue(1)[2], sampler.curve.keyValue(2)[2]);  // not rounded to a BYTE step
  const Sampler saved = savedSampler(in.value(), {edit}, 1);
  EXPECT_EQ(saved.output_component, ComponentType::kFloat);
  expectSameCurve(curve, saved.curve);
}

TEST(EditedCurve, ADropHasNoKeys) {
  Result<Document> in = loadGlb(basicDocument());
  ASSERT_LOADS(in);
  SamplerEdit edit{0, 2, {}, Interpolation::kLinear};
  edit.drop = true;
  const Curve curve = editedCurve(in->animations()[0].samplers[2], edit);
  EXPECT_EQ(curve.keyCount(), 0u);
  EXPECT_EQ(curve.path, Path::kWeights);
  EXPECT_EQ(curve.dimension, 2u);
}

}  // namespace
}  // namespace animopt::gltf::testing
