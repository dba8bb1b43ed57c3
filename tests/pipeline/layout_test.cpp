// Storage layout: channels whose kept keys are most of their shared key times keep
// every key and read one shared times accessor, where that costs fewer bytes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <set>

#include "../gltf/gltf_builder.h"
#include "animopt/error.h"
#include "animopt/optimize.h"
#include "animopt/sample.h"

namespace animopt::gltf::testing {
namespace {

// Rotations about Z with noise of 0.04 degrees (sigma) at every key: at 0.05 degrees
// most keys are needed, not all.
std::vector<float> noisyRotations(std::mt19937* rng, size_t keys) {
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<float> q;
  for (size_t k = 0; k < keys; ++k) {
    const double angle = (10.0 * std::sin(0.3 * double(k)) + 0.04 * noise(*rng)) * M_PI / 180.0;
    q.insert(q.end(), {0.0f, 0.0f, float(std::sin(angle / 2)), float(std::cos(angle / 2))});
  }
  return q;
}

// Per-channel bounds only (no world bound): rotations within `degrees`.
OptimizeOptions rotationsWithin(double degrees) {
  OptimizeOptions options;
  options.world_bound = false;
  options.rotation_tolerance_deg = degrees;
  return options;
}

// `edits` of `in` written as GLB and loaded again (*bytes: the file, where asked).
Result<Document> savedGlb(const Document& in, const std::vector<SamplerEdit>& edits,
                          std::vector<uint8_t>* bytes = nullptr) {
  Result<std::vector<OutputFile>> files = saveMemory(in, edits, FileFormat::kGlb, "out.glb");
  if (!files.ok()) return files.status();
  if (bytes != nullptr) *bytes = files.value()[0].bytes;
  return loadBytes(files.value()[0].bytes);
}

TEST(Layout, MostlyKeptChannelsShareOneTimesAccessor) {
  constexpr size_t kKeys = 30, kChannels = 4;
  std::mt19937 rng(7);
  GltfBuilder b;
  std::vector<float> times(kKeys);
  for (size_t k = 0; k < kKeys; ++k) times[k] = float(k) / 30.0f;
  b.push("animations", {{"name", "noisy"}, {"channels", OJson::array()}, {"samplers", OJson::array()}});
  for (size_t c = 0; c < kChannels; ++c) {
    const int node = b.addNode({{"name", "n" + std::to_string(c)}});
    const int input = b.addFloats(times, "SCALAR");  // each sampler its own copy of the times
    const int sampler = b.addSampler(input, b.addFloats(noisyRotations(&rng, kKeys), "VEC4"));
    b.addChannel(sampler, node, "rotation");
  }
  Result<Document> in = loadGlb(b);
  ASSERT_LOADS(in);

  const OptimizeResult result = optimizeDocument(in.value(), rotationsWithin(0.05));
  TempDir dir;
  Result<Document> out = savedGlb(in.value(), result.edits);
  ASSERT_LOADS(out);

  // Every channel keeps all 30 keys, quantized, reading one times accessor:
  // 30 x 4 bytes of times once, 30 x 8 bytes of SHORT rotations per channel.
  std::set<uint32_t> inputs;
  for (const Sampler& sampler : out->animations()[0].samplers) {
    EXPECT_EQ(sampler.curve.keyCount(), kKeys);
    EXPECT_EQ(sampler.output_component, ComponentType::kShort);
    inputs.insert(sampler.input_accessor);
  }
  EXPECT_EQ(inputs.size(), 1u);
  EXPECT_EQ(out->animationBytes(), kKeys * 4 + kChannels * kKeys * 8);
  // Each channel alone would keep fewer keys; the shared layout is smaller than
  // their own times (4 + 8 bytes a key) would be.
  uint64_t own_keys = 0;
  SimplifyOptions simplify;
  simplify.tolerance = 0.05 * M_PI / 180.0 * 0.75;  // what the rounding leaves, at most
  for (const Sampler& sampler : in->animations()[0].samplers) {
    const uint64_t k = simplifyCurve(sampler.curve, simplify).kept.size();
    EXPECT_LT(k, kKeys);
    EXPECT_GT(3 * k, 2 * kKeys);  // more than 2/3: sharing every key is cheaper
    own_keys += k;
  }
  EXPECT_LT(out->animationBytes(), own_keys * 12);
  // --keep-layout: each channel keeps its own, fewer keys (and its own times).
  OptimizeOptions own = rotationsWithin(0.05);
  own.share_key_times = false;
  const OptimizeResult kept_layout = optimizeDocument(in.value(), own);
  Result<Document> own_out = savedGlb(in.value(), kept_layout.edits);
  ASSERT_LOADS(own_out);
  for (const Sampler& sampler : own_out->animations()[0].samplers) EXPECT_LT(sampler.curve.keyCount(), kKeys);
  EXPECT_GT(own_out->animationBytes(), out->animationBytes());
  // The tolerance still holds at every key: only the rounding is left.
  for (size_t s = 0; s < kChannels; ++s) {
    const Curve& a = in->animations()[0].samplers[s].curve;
    const Curve& o = out->animations()[0].samplers[s].curve;
    for (size_t k = 0; k < kKeys; ++k) {
      double x[4], y[4];
      for (int i = 0; i < 4; ++i) x[i] = a.keyValue(k)[i], y[i] = o.keyValue(k)[i];
      EXPECT_LE(valueError(Path::kRotation, 4, x, y), 0.25 * 0.05 * M_PI / 180.0);
    }
  }
}

// When few keys are kept, each channel keeps its own times.
TEST(Layout, SparseChannelsKeepTheirOwnTimes) {
  constexpr size_t kKeys = 60;
  GltfBuilder b;
  std::vector<float> times(kKeys);
  for (size_t k = 0; k < kKeys; ++k) times[k] = float(k) / 30.0f;
  b.push("animations", {{"name", "smooth"}, {"channels", OJson::array()}, {"samplers", OJson::array()}});
  const int input = b.addFloats(times, "SCALAR");
  for (int c = 0; c < 2; ++c) {
    std::vector<float> q;
    for (size_t k = 0; k < kKeys; ++k) {
      const double angle = (k < 30 ? double(k) : 60.0 - double(k)) * (c + 1) * M_PI / 180.0;  // a tent
      q.insert(q.end(), {float(std::sin(angle / 2)), 0.0f, 0.0f, float(std::cos(angle / 2))});
    }
    b.addChannel(b.addSampler(input, b.addFloats(q, "VEC4")), b.addNode({{"name", "j" + std::to_string(c)}}), "rotation");
  }
  Result<Document> in = loadGlb(b);
  ASSERT_LOADS(in);
  OptimizeOptions options;
  options.world_bound = false;
  const OptimizeResult result = optimizeDocument(in.value(), options);
  Result<Document> out = savedGlb(in.value(), result.edits);
  ASSERT_LOADS(out);
  for (const Sampler& sampler : out->animations()[0].samplers) EXPECT_EQ(sampler.curve.keyCount(), 3u);
  // Both keep keys {0, 30, 59}: the same times, written once.
  EXPECT_EQ(out->animations()[0].samplers[0].input_accessor, out->animations()[0].samplers[1].input_accessor);
  EXPECT_EQ(out->animationBytes(), 3 * 4 + 2 * 3 * 8);
}


}  // namespace
}  // namespace animopt::gltf::testing

namespace animopt::gltf::testing {
namespace {

// STEP rotations, already BYTE (the smallest type), sharing one times accessor, each
// with two exact repeats at its own place: simplified, each would need its own 28
// times (28 x 8 bytes) where the input pays 30 x 4 and the times once; the animation
// keeps the input's layout, byte for byte.
TEST(Layout, NeverLargerThanTheInput) {
  constexpr size_t kKeys = 30, kChannels = 10;
  GltfBuilder b;
  std::vector<float> times(kKeys);
  for (size_t k = 0; k < kKeys; ++k) times[k] = float(k) / 30.0f;
  b.push("animations", {{"name", "steps"}, {"channels", OJson::array()}, {"samplers", OJson::array()}});
  const int input = b.addFloats(times, "SCALAR");
  for (size_t c = 0; c < kChannels; ++c) {
    std::vector<int8_t> q;
    for (size_t k = 0; k < kKeys; ++k) {
      const size_t step = (k == 3 * c + 1 || k == 3 * c + 2) ? 3 * c : k;  // keys 3c+1, 3c+2 repeat key 3c
      const double angle = double(step) * 6.0 * M_PI / 180.0;
      q.insert(q.end(), {0, 0, int8_t(std::lround(std::sin(angle / 2) * 127)), int8_t(std::lround(std::cos(angle / 2) * 127))});
    }
    b.addChannel(b.addSampler(input, b.addNormalized(q, kByte, "VEC4"), "STEP"), b.addNode({{"name", "s" + std::to_string(c)}}),
                 "rotation");
  }
  Result<Document> in = loadGlb(b);
  ASSERT_LOADS(in);
  ASSERT_EQ(in->animationBytes(), kKeys * 4 + kChannels * kKeys * 4);
  for (const bool world : {false, true}) {
    SCOPED_TRACE(world ? "world bound" : "per channel");
    OptimizeOptions options;
    options.world_bound = world;
    const OptimizeResult result = optimizeDocument(in.value(), options);
    EXPECT_TRUE(result.edits.empty());
    ASSERT_EQ(result.report.animations.size(), 1u);
    EXPECT_TRUE(result.report.animations[0].kept_layout);
    EXPECT_EQ(result.report.keys_after, result.report.keys_before);
    Result<Document> out = savedGlb(in.value(), result.edits);
    ASSERT_LOADS(out);
    EXPECT_EQ(out->animationBytes(), in->animationBytes());
  }
  // Simplified on their own they do lose the repeats (so the test means something).
  SimplifyOptions exact;
  EXPECT_EQ(simplifyCurve(in->animations()[0].samplers[0].curve, exact).kept.size(), kKeys - 2);
}

}  // namespace
}  // namespace animopt::gltf::testing

namespace animopt::gltf::testing {
namespace {

// Scale channels constant at 1 within float rounding, each node's rest scale a
// different rounding of 1 (as exporters write them): every channel becomes one key
// of the unit scale, and the unit scale is written once (12 bytes), not once per
// node's rest value.
TEST(Layout, NearUnitConstantsShareTheUnitValue) {
  constexpr size_t kKeys = 20, kChannels = 6;
  GltfBuilder b;
  std::vector<float> times(kKeys);
  for (size_t k = 0; k < kKeys; ++k) times[k] = float(k) / 30.0f;
  b.push("animations", {{"name", "scales"}, {"channels", OJson::array()}, {"samplers", OJson::array()}});
  const int input = b.addFloats(times, "SCALAR");
  for (size_t c = 0; c < kChannels; ++c) {
    const float rest = std::nextafter(1.0f, c % 2 ? 2.0f : 0.0f) + (c % 2 ? 1.0f : -1.0f) * 1e-7f * float(c);
    std::vector<float> s;
    for (size_t k = 0; k < kKeys; ++k) {
      const float v = 1.0f + 2e-7f * float(int((k + c) % 5) - 2);
      s.insert(s.end(), {v, v, v});
    }
    b.addChannel(b.addSampler(input, b.addFloats(s, "VEC3")),
                 b.addNode({{"name", "s" + std::to_string(c)}, {"scale", {rest, rest, rest}}}), "scale");
  }
  // A line over the whole time, so that the animation keeps its duration (two keys).
  std::vector<float> line;
  for (size_t k = 0; k < kKeys; ++k) line.insert(line.end(), {float(k) * 0.01f, 0.0f, 0.0f});
  b.addChannel(b.addSampler(input, b.addFloats(line, "VEC3")), b.addNode({{"name", "mover"}}), "translation");
  Result<Document> in = loadGlb(b);
  ASSERT_LOADS(in);
  for (const bool world : {false, true}) {
    SCOPED_TRACE(world ? "world bound" : "per channel");
    OptimizeOptions options;
    options.world_bound = world;
    const OptimizeResult result = optimizeDocument(in.value(), options);
    Result<Document> out = savedGlb(in.value(), result.edits);
    ASSERT_LOADS(out);
    std::set<uint32_t> outputs;
    ASSERT_EQ(out->animations()[0].samplers.size(), kChannels + 1);
    EXPECT_EQ(out->animations()[0].samplers[kChannels].curve.keyCount(), 2u);
    for (size_t c = 0; c < kChannels; ++c) {
      const Sampler& sampler = out->animations()[0].samplers[c];
      ASSERT_EQ(sampler.curve.keyCount(), 1u);
      for (int i = 0; i < 3; ++i) EXPECT_EQ(sampler.curve.keyValue(0)[i], 1.0f);
      outputs.insert(sampler.output_accessor);
    }
    EXPECT_EQ(outputs.size(), 1u);
    EXPECT_EQ(out->animationBytes(), 4u + 12u + 2 * 16u);  // one time, one unit scale; the line
  }
}

// Two animations that keep their samplers as they are, with the same key times in
// accessors of their own, next to one that changes: the writer stores those times
// once (and a copy still writes every byte as it was).
TEST(Layout, UnchangedSamplersWithEqualTimesShareOneAccessor) {
  constexpr size_t kKeys = 5;
  GltfBuilder b;
  const std::vector<float> times = {0.0f, 0.4f, 0.9f, 1.3f, 1.7f};
  // STEP translations with no key to spare: nothing to simplify.
  for (int a = 0; a < 2; ++a) {
    b.push("animations", {{"name", "kept" + std::to_string(a)}, {"channels", OJson::array()}, {"samplers", OJson::array()}});
    std::vector<float> t;
    for (size_t k = 0; k < kKeys; ++k) t.insert(t.end(), {float(k % 2) * (a + 1.0f), float(k) * 0.5f, 0.0f});
    b.addChannel(b.addSampler(b.addFloats(times, "SCALAR"), b.addFloats(t, "VEC3"), "STEP", a),
                 b.addNode({{"name", "k" + std::to_string(a)}}), "translation", a);
  }
  // A line of 30 keys: simplified to its two end keys.
  b.push("animations", {{"name", "line"}, {"channels", OJson::array()}, {"samplers", OJson::array()}});
  std::vector<float> line_times, line;
  for (size_t k = 0; k < 30; ++k) {
    line_times.push_back(float(k) / 30.0f);
    line.insert(line.end(), {float(k) * 0.01f, 0.0f, 0.0f});
  }
  b.addChannel(b.addSampler(b.addFloats(line_times, "SCALAR"), b.addFloats(line, "VEC3"), nullptr, 2),
               b.addNode({{"name", "mover"}}), "translation", 2);
  Result<Document> in = loadGlb(b);
  ASSERT_LOADS(in);
  ASSERT_EQ(in->animationBytes(), 2 * (kKeys * 4 + kKeys * 12) + 30 * 16);

  OptimizeOptions options;
  options.world_bound = false;
  const OptimizeResult result = optimizeDocument(in.value(), options);
  ASSERT_FALSE(result.edits.empty());
  Result<Document> out = savedGlb(in.value(), result.edits);
  ASSERT_LOADS(out);
  const Sampler& k0 = out->animations()[0].samplers[0];
  const Sampler& k1 = out->animations()[1].samplers[0];
  EXPECT_EQ(k0.input_accessor, k1.input_accessor);
  for (int a = 0; a < 2; ++a) {
    const Curve& before = in->animations()[size_t(a)].samplers[0].curve;
    const Curve& after = out->animations()[size_t(a)].samplers[0].curve;
    EXPECT_EQ(after.times, before.times);
    EXPECT_EQ(after.values, before.values);
    EXPECT_EQ(after.interpolation, Interpolation::kStep);
  }
  EXPECT_EQ(out->animations()[2].samplers[0].curve.keyCount(), 2u);
  EXPECT_EQ(out->animationBytes(), kKeys * 4 + 2 * kKeys * 12 + 2 * 16);
  // A copy keeps both accessors.
  Result<Document> copied = savedGlb(in.value(), {});
  ASSERT_LOADS(copied);
  EXPECT_NE(copied->animations()[0].samplers[0].input_accessor, copied->animations()[1].samplers[0].input_accessor);
  EXPECT_EQ(copied->animationBytes(), in->animationBytes());
}

}  // namespace
}  // namespace animopt::gltf::testing

namespace animopt::gltf::testing {
namespace {

// The matrix a player builds from a quaternion as it is, without normalizing it
// (three.js at LINEAR keys): (1 - |q|^2) I + |q|^2 R(q / |q|). Returns the largest
// displacement of a unit vector against the rotation `reference` (unit).
double unnormalizedMatrixError(const float* q, const float* reference) {
  auto matrix = [](const double* v, double* m) {
    const double x = v[0], y = v[1], z = v[2], w = v[3];
    const double m9[9] = {1 - 2 * (y * y + z * z), 2 * (x * y + w * z),     2 * (x * z - w * y),
                          2 * (x * y - w * z),     1 - 2 * (x * x + z * z), 2 * (y * z + w * x),
                          2 * (x * z + w * y),     2 * (y * z - w * x),     1 - 2 * (x * x + y * y)};
    std::copy(m9, m9 + 9, m);
  };
  const double a[4] = {q[0], q[1], q[2], q[3]}, b[4] = {reference[0], reference[1], reference[2], reference[3]};
  double ma[9], mb[9];
  matrix(a, ma);  // the compose formula on q as stored
  matrix(b, mb);
  double worst = 0;
  for (int c = 0; c < 3; ++c) {
    double d = 0;
    for (int r = 0; r < 3; ++r) d += (ma[c * 3 + r] - mb[c * 3 + r]) * (ma[c * 3 + r] - mb[c * 3 + r]);
    worst = std::max(worst, std::sqrt(d));
  }
  return worst;
}

struct ByteRun {
  ComponentType type = ComponentType::kFloat;
  size_t keys = 0;
  double worst_matrix_error = 0;  // over the input's keys, the output as a player reads it
};

// One LINEAR rotation channel of `keys` keys (a swing of `amplitude` radians about a
// tilted axis), optimized per channel at `degrees`.
ByteRun byteRun(size_t keys, double degrees, double amplitude = 1.2) {
  GltfBuilder b;
  std::vector<float> times(keys), q;
  for (size_t k = 0; k < keys; ++k) {
    times[k] = float(k) / 30.0f;
    const double angle = amplitude * std::sin(double(k) * 0.05);
    const double axis[3] = {0.36, 0.48, 0.8};
    q.insert(q.end(), {float(axis[0] * std::sin(angle / 2)), float(axis[1] * std::sin(angle / 2)),
                       float(axis[2] * std::sin(angle / 2)), float(std::cos(angle / 2))});
  }
  b.push("animations", {{"name", "swing"}, {"channels", OJson::array()}, {"samplers", OJson::array()}});
  b.addChannel(b.addSampler(b.addFloats(times, "SCALAR"), b.addFloats(q, "VEC4")), b.addNode({{"name", "arm"}}), "rotation");
  Result<Document> in = loadGlb(b);
  EXPECT_TRUE(in.ok());
  ByteRun run;
  if (!in.ok()) return run;
  OptimizeOptions options;
  options.world_bound = false;
  options.rotation_tolerance_deg = degrees;
  const OptimizeResult result = optimizeDocument(in.value(), options);
  std::vector<uint8_t> glb;
  Result<Document> out = savedGlb(in.value(), result.edits, &glb);
  EXPECT_TRUE(out.ok());
  if (!out.ok()) return run;
  EXPECT_TRUE(out->warnings().empty()) << out->warnings()[0];  // no key renormalized on load
  const Sampler& sampler = out->animations()[0].samplers[0];
  run.type = sampler.output_component;
  run.keys = sampler.curve.keyCount();
  const Curve& original = in->animations()[0].samplers[0].curve;
  const Curve& stored = sampler.curve;
  // At the kept keys (every other original key is a slerp between them, whose length
  // lies between theirs): the stored key as a player reads it, raw from the GLB (the
  // loader would renormalize).
  const size_t json_length = get32(glb, 12);
  const OJson root = OJson::parse(glb.begin() + 20, glb.begin() + 20 + ptrdiff_t(json_length));
  const size_t accessor = root["animations"][0]["samplers"][0]["output"];
  const OJson& acc = root["accessors"][accessor];
  const OJson& view = root["bufferViews"][size_t(acc["bufferView"])];
  const uint8_t* bin = glb.data() + 20 + json_length + 8;
  const size_t start = size_t(view.value("byteOffset", 0)) + size_t(acc.value("byteOffset", 0));
  const bool cubic = stored.interpolation == Interpolation::kCubicSpline;  // tangent, value, tangent
  for (size_t k = 0; k < stored.keyCount(); ++k) {
    float raw[4];
    for (int i = 0; i < 4; ++i) {
      const size_t element = cubic ? k * 12 + 4 + size_t(i) : k * 4 + size_t(i);
      if (run.type == ComponentType::kByte) raw[i] = std::max(float(int8_t(bin[start + element])) / 127.0f, -1.0f);
      else if (run.type == ComponentType::kShort) {
        int16_t v;
        std::memcpy(&v, bin + start + element * 2, 2);
        raw[i] = std::max(float(v) / 32767.0f, -1.0f);
      } else std::memcpy(&raw[i], bin + start + element * 4, 4);
    }
    // The input key at the same time.
    size_t j = 0;
    while (j + 1 < original.keyCount() && original.times[j] < stored.times[k]) ++j;
    run.worst_matrix_error = std::max(run.worst_matrix_error, unnormalizedMatrixError(raw, original.keyValue(j)));
  }
  return run;
}

// Loose tolerances store LINEAR rotations as normalized BYTE (4 bytes a key), each
// key the nearest rounding counting its length, so that a player that does not
// normalize (three.js) stays within the tolerance; tight ones, long channels and
// channels that hardly turn stay SHORT.
TEST(Quantization, ByteRotationsWhereTheToleranceAllows) {
  const ByteRun loose = byteRun(200, 20.0);
  EXPECT_EQ(loose.type, ComponentType::kByte);
  EXPECT_GT(loose.keys, 2u);
  EXPECT_LE(loose.worst_matrix_error, 20.0 * M_PI / 180.0);
  // Rounding alone, by the share BYTE may take: 0.1 of the tolerance at most.
  EXPECT_LE(loose.worst_matrix_error, 0.1 * 20.0 * M_PI / 180.0 + 1e-6);
  const ByteRun tight = byteRun(200, 0.5);
  EXPECT_EQ(tight.type, ComponentType::kShort);
  EXPECT_LE(tight.worst_matrix_error, 0.5 * M_PI / 180.0);
  const ByteRun long_channel = byteRun(5000, 20.0);
  EXPECT_EQ(long_channel.type, ComponentType::kShort);
  // A channel that hardly turns becomes a constant: BYTE would only spend the budget.
  const ByteRun still = byteRun(200, 20.0, 0.02);
  EXPECT_LE(still.keys, 2u);  // the first and last (the animation keeps its duration)
  EXPECT_EQ(still.type, ComponentType::kShort);
}

// Slerp takes the short way, so two keys half a turn apart turn one way or the other
// by the sign of their dot product, which rounding may flip. A rotation about Z held
// at 0 degrees, then 180.0005 degrees on (dot -4.4e-6: the input turns back by
// 179.9995 degrees): rounded to SHORT the second key's w (-4.4e-6) would be 0 and the
// pair would turn the other way. It is stored one step below instead (the rounding
// kept as an exception of the compact stored curve), and the output turns as the
// input does between the keys too.
TEST(Quantization, RoundingKeepsEachSlerpDirection) {
  GltfBuilder b;
  constexpr size_t kKeys = 40;
  std::vector<float> times(kKeys), q;
  for (size_t k = 0; k < kKeys; ++k) {
    times[k] = float(k) / 30.0f;
    const double degrees = k < 10 ? 0.0 : 180.0005 + 20.0 * std::sin(0.2 * double(k - 10));
    const double half = degrees * M_PI / 360.0;
    q.insert(q.end(), {0.0f, 0.0f, float(std::sin(half)), float(std::cos(half))});
  }
  ASSERT_LT(q[4 * 10 + 3], 0.0f);
  ASSERT_GT(q[4 * 10 + 3], -0.5f / 32767);  // plain rounding would make it 0
  b.push("animations", {{"name", "turn"}, {"channels", OJson::array()}, {"samplers", OJson::array()}});
  const int node = b.addNode({{"name", "spinner"}});
  b.addChannel(b.addSampler(b.addFloats(times, "SCALAR"), b.addFloats(q, "VEC4")), node, "rotation");
  Result<Document> in = loadGlb(b);
  ASSERT_LOADS(in);
  const OptimizeResult result = optimizeDocument(in.value(), rotationsWithin(0.05));
  Result<Document> out = savedGlb(in.value(), result.edits);
  ASSERT_LOADS(out);
  const Sampler& sampler = out->animations()[0].samplers[0];
  EXPECT_EQ(sampler.output_component, ComponentType::kShort);
  const Curve& reduced = sampler.curve;
  const auto at = std::find(reduced.times.begin(), reduced.times.end(), times[10]);
  ASSERT_NE(at, reduced.times.end());
  const size_t key = size_t(at - reduced.times.begin());
  ASSERT_GT(key, 0u);
  EXPECT_EQ(reduced.times[key - 1], times[9]);
  EXPECT_FLOAT_EQ(reduced.keyValue(key)[3], -1.0f / 32767);
  // Between the keys too (3 points each): within the tolerance, not half a turn off.
  const CurveError error = measureCurveError(in->animations()[0].samplers[0].curve, reduced, 3);
  EXPECT_LE(error.max_error, 0.05 * M_PI / 180.0) << "at t=" << error.time;
}

}  // namespace
}  // namespace animopt::gltf::testing
