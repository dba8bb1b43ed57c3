// The world bound sees a node's own scale: its shell points are virtual vertices of
// its local space, so they move with its scale as its mesh does. Every bound here is
// checked again by tests/independent/gltf_fk.h, which rebuilds the motion from the
// written file's bytes with no code of animopt's loader, curves or world measure.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "../gltf/gltf_builder.h"
#include "../independent/gltf_fk.h"
#include "animopt/compare.h"
#include "animopt/optimize.h"
#include "animopt/world.h"

namespace animopt {
namespace {

using gltf::testing::GltfBuilder;

struct Written {
  OptimizeReport report;
  std::vector<uint8_t> bytes;  // the output .glb
  gltf::Document output;
};

Written optimizeToGlb(const gltf::Document& input, const OptimizeOptions& options) {
  Written w;
  OptimizeResult result = optimizeDocument(input, options);
  gltf::SaveOptions save;
  save.compress = options.compress;  // EXT_meshopt_compression: tests/independent decodes it
  auto files = gltf::saveMemory(input, result.edits, gltf::FileFormat::kGlb, "out.glb", save);
  EXPECT_TRUE(files.ok());
  w.bytes = files.value()[0].bytes;
  auto reloaded = gltf::loadMemory(w.bytes.data(), w.bytes.size(), "", "out.glb");
  EXPECT_TRUE(reloaded.ok()) << reloaded.status().message();
  w.report = result.report;
  w.output = std::move(reloaded.value());
  return w;
}

// root -> leaf at (1, 0, 0) whose scale follows `scales` (uniform), one key every
// 1/30 s, LINEAR; the leaf's rest scale is `rest`.
GltfBuilder scaledLeaf(const std::vector<float>& scales, float rest = 1.0f) {
  GltfBuilder b;
  b.addNode({{"name", "root"}, {"children", {1}}});
  b.addNode({{"name", "leaf"}, {"translation", {1, 0, 0}}, {"scale", {rest, rest, rest}}});
  std::vector<float> times, values;
  for (size_t k = 0; k < scales.size(); ++k) {
    times.push_back(float(double(k) / 30.0));
    for (int i = 0; i < 3; ++i) values.push_back(scales[k]);
  }
  b.addSampler(b.addFloats(times, "SCALAR"), b.addFloats(values, "VEC3"));
  b.addChannel(0, 1, "scale");
  return b;
}

size_t keysOfChannel(const gltf::Document& doc, size_t animation, size_t channel) {
  const gltf::Animation& a = doc.animations()[animation];
  return a.samplers[a.channels[channel].sampler].curve.keyCount();
}

double shellOf(const gltf::Document& doc) { return 0.01 * doc.referenceSize(); }  // the default 1%

// 1 -> 0.5 -> 1 over 30 keys: the middle key is a corner no bound of 0.1% may cut.
TEST(ScaleBound, ALeafThatScalesKeepsItsMiddleKey) {
  std::vector<float> scales;
  for (int k = 0; k <= 30; ++k) scales.push_back(float(1.0 - 0.5 * (1.0 - std::fabs(k - 15) / 15.0)));
  const GltfBuilder b = scaledLeaf(scales);
  auto doc = gltf::loadMemory(b.glb().data(), b.glb().size(), "", "leaf.glb");
  ASSERT_TRUE(doc.ok()) << doc.status().message();
  const Written w = optimizeToGlb(doc.value(), OptimizeOptions());
  EXPECT_EQ(keysOfChannel(w.output, 0, 0), 3u);  // the ends and the middle (the motion is two lines)
  const independent::File in = independent::parse(b.glb()), out = independent::parse(w.bytes);
  const double bound = 0.001 * doc->referenceSize();
  EXPECT_LE(independent::animationErrors(in, out, shellOf(doc.value()), 3)[0], bound * (1 + 1e-6));
  // Thinned to its ends, the scale is off by half at the middle: the shell points by
  // half the shell distance (what compare and the independent measure both report).
  GltfBuilder ends = scaledLeaf({1.0f, 1.0f});
  ends.setFloat(0, 1, 1.0f);  // times 0 and 1 s
  ends.accessor(0)["max"] = {1.0f};
  auto thinned = gltf::loadMemory(ends.glb().data(), ends.glb().size(), "", "ends.glb");
  ASSERT_TRUE(thinned.ok()) << thinned.status().message();
  CompareOptions compare;
  const CompareReport report = compareDocuments(doc.value(), thinned.value(), compare);
  EXPECT_FALSE(report.within);
  EXPECT_NEAR(report.animations[0].world.max_error, 0.5 * shellOf(doc.value()), 1e-9);
  EXPECT_NEAR(independent::animationErrors(in, independent::parse(ends.glb()), shellOf(doc.value()), 3)[0],
              0.5 * shellOf(doc.value()), 1e-9);
}

// A prop that pops in: held at scale 0, then grows to 1 with an ease-out; its rest
// scale is 0 (as exporters write a hidden prop) or 1.
TEST(ScaleBound, APopInKeepsItsShape) {
  std::vector<float> scales;
  for (int k = 0; k <= 45; ++k) {
    const double u = std::max(0.0, (k - 15) / 30.0);
    scales.push_back(float(1.0 - (1.0 - u) * (1.0 - u) * (1.0 - u)));
  }
  for (float rest : {0.0f, 1.0f}) {
    const GltfBuilder b = scaledLeaf(scales, rest);
    auto doc = gltf::loadMemory(b.glb().data(), b.glb().size(), "", "pop.glb");
    ASSERT_TRUE(doc.ok()) << doc.status().message();
    const Written w = optimizeToGlb(doc.value(), OptimizeOptions());
    const size_t kept = keysOfChannel(w.output, 0, 0);
    EXPECT_GE(kept, 3u) << rest;  // the hold, its end and the curve
    EXPECT_LT(kept, 46u) << rest;
    const independent::File in = independent::parse(b.glb()), out = independent::parse(w.bytes);
    const double error = independent::animationErrors(in, out, shellOf(doc.value()), 3)[0];
    EXPECT_LE(error, 0.001 * doc->referenceSize() * (1 + 1e-6)) << rest;
    EXPECT_GT(error, 0.0) << rest;
    // Denser than the promise (15 points between keys): the shape holds there too.
    EXPECT_LE(independent::animationErrors(in, out, shellOf(doc.value()), 15)[0], 0.0011 * doc->referenceSize()) << rest;
  }
}

// The Khronos interpolation test: 'Linear Scale' and 'CubicSpline Scale' went from
// 5 keys to 2 with a world error reported as 0.
TEST(ScaleBound, InterpolationTestHoldsWhenRebuiltIndependently) {
  const std::string file = std::string(ANIMOPT_SHARED_DATA_DIR) + "/interpolation_test.glb";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no ../shared/data";
  auto doc = gltf::loadFile(file);
  ASSERT_TRUE(doc.ok());
  const independent::File in = independent::parseFile(file);
  for (double percent : {0.1, 0.01}) {
    OptimizeOptions options;
    options.max_error = {percent, true};
    const Written w = optimizeToGlb(doc.value(), options);
    const independent::File out = independent::parse(w.bytes);
    const std::vector<double> errors = independent::animationErrors(in, out, shellOf(doc.value()), 3);
    const double bound = percent / 100 * doc->referenceSize();
    for (size_t a = 0; a < errors.size(); ++a) {
      const std::string name = doc->animations()[a].name;
      EXPECT_LE(errors[a], bound * (1 + 1e-6)) << name << " at " << percent << "%";
      if (name == "Linear Scale" || name == "CubicSpline Scale") {
        EXPECT_EQ(keysOfChannel(w.output, a, 0), 5u) << name << " at " << percent << "%";
      }
    }
  }
}

// Every shared file and sample at 0.1%, 0.01% and 0.005% (about gltfpack's own error
// on the pab files, where step 5c stores every rotation as SHORT with its rounding
// taking the whole tolerance), rebuilt independently; the defaults and, at 0.005%,
// --drop-rest-channels too; at 0.1% and 0.01% the plan for compression too (its
// rotations and translations through the meshopt filters, the values written those a
// decoder yields).
TEST(ScaleBound, SharedFilesHoldWhenRebuiltIndependently) {
  std::vector<std::string> files = {std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb"};
  const std::string dir = ANIMOPT_SHARED_DATA_DIR;
  if (std::filesystem::is_directory(dir))
    for (const auto& entry : std::filesystem::directory_iterator(dir))
      if (entry.path().extension() == ".glb") files.push_back(entry.path().string());
  for (const std::string& file : files) {
    auto doc = gltf::loadFile(file);
    ASSERT_TRUE(doc.ok()) << file;
    const independent::File in = independent::parseFile(file);
    for (double percent : {0.1, 0.01, 0.005}) {
      for (int variant = 0; variant < 3; ++variant) {
        const bool drop = variant == 1, compress = variant == 2;
        if (drop && percent != 0.005) continue;
        if (compress && percent == 0.005) continue;
        OptimizeOptions options;
        options.max_error = {percent, true};
        options.drop_rest_channels = drop;
        options.compress = compress;
        const Written w = optimizeToGlb(doc.value(), options);
        if (compress) {
          const independent::File written = independent::parse(w.bytes);
          EXPECT_TRUE(written.json.contains("extensionsRequired")) << file << " at " << percent << "% compress";
        }
        const std::vector<double> errors =
            independent::animationErrors(in, independent::parse(w.bytes), shellOf(doc.value()), 3);
        for (size_t a = 0; a < errors.size(); ++a)
          EXPECT_LE(errors[a], percent / 100 * doc->referenceSize() * (1 + 1e-6))
              << file << " animation " << a << " at " << percent << "%" << (drop ? " --drop-rest-channels" : "")
              << (compress ? " compress" : "");
      }
    }
  }
}

}  // namespace
}  // namespace animopt
