// One rule for "the curve a SamplerEdit plays": gltf::editedCurve. The optimizer makes
// the edits (kept keys, replacement curves, stored component types), the writer
// writes them, and the report page draws them with editedCurve. Here the optimizer's
// edits on real files are written, read back, and every sampler the output plays is
// compared bit for bit with editedCurve of its edit (or with the input's curve where
// the sampler had none): the page shows what a viewer plays.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "animopt/optimize.h"

namespace animopt {
namespace {

bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

// Optimizes `path` with `options`, writes it as GLB and checks every sampler; returns
// the number of samplers an edit changed (so that a test can require some).
size_t checkEditsPlayAsEditedCurve(const std::string& path, const OptimizeOptions& options) {
  Result<gltf::Document> in = gltf::loadFile(path);
  EXPECT_TRUE(in.ok()) << path << ": " << in.status().message();
  if (!in.ok()) return 0;
  const OptimizeResult result = optimizeDocument(in.value(), options);
  Result<std::vector<gltf::OutputFile>> files = gltf::saveMemory(in.value(), result.edits, gltf::FileFormat::kGlb,
                                                                 "out.glb", gltf::SaveOptions{result.generator});
  EXPECT_TRUE(files.ok()) << files.status().message();
  if (!files.ok()) return 0;
  const std::vector<uint8_t>& bytes = files.value()[0].bytes;
  Result<gltf::Document> out = gltf::loadMemory(bytes.data(), bytes.size(), "", "out.glb");
  EXPECT_TRUE(out.ok()) << out.status().message();
  if (!out.ok()) return 0;
  const auto& before = in->animations();
  const auto& after = out->animations();
  EXPECT_EQ(before.size(), after.size());
  size_t edited = 0;
  for (uint32_t a = 0; a < before.size() && a < after.size(); ++a) {
    // Without drop_rest_channels no sampler is removed: output sampler s is input sampler s.
    EXPECT_EQ(before[a].samplers.size(), after[a].samplers.size()) << path << " animation " << a;
    for (uint32_t s = 0; s < before[a].samplers.size() && s < after[a].samplers.size(); ++s) {
      const gltf::SamplerEdit* edit = nullptr;
      for (const gltf::SamplerEdit& e : result.edits)
        if (e.animation == a && e.sampler == s) edit = &e;
      const Curve expected = edit ? gltf::editedCurve(before[a].samplers[s], *edit) : before[a].samplers[s].curve;
      const Curve& played = after[a].samplers[s].curve;
      SCOPED_TRACE(path + " animation " + std::to_string(a) + " sampler " + std::to_string(s));
      EXPECT_EQ(expected.interpolation, played.interpolation);
      EXPECT_EQ(expected.dimension, played.dimension);
      EXPECT_EQ(expected.times, played.times);
      EXPECT_TRUE(sameBits(expected.values, played.values));
      if (edit && played.keyCount() < before[a].samplers[s].curve.keyCount()) ++edited;
    }
  }
  return edited;
}

TEST(EditsPlay, AsEditedCurveOnTheWalker) {
  const std::string walker = std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb";
  OptimizeOptions options;
  EXPECT_GT(checkEditsPlayAsEditedCurve(walker, options), 10u);  // quantized, cubic, shared times
  options.quantize = false;
  options.cubic = false;
  options.share_key_times = false;
  EXPECT_GT(checkEditsPlayAsEditedCurve(walker, options), 10u);  // float LINEAR subsets
}

TEST(EditsPlay, AsEditedCurveOnTheSharedFiles) {
  const std::string dir = ANIMOPT_SHARED_DATA_DIR;
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << dir << " is absent";
  size_t edited = 0;
  for (const char* name : {"pab_walk.glb", "cesium_man.glb", "interpolation_test.glb", "rigged_simple.glb"}) {
    const std::string path = dir + "/" + name;
    if (!std::filesystem::exists(path)) continue;
    OptimizeOptions options;
    options.max_error = Tolerance{0.01, true};
    edited += checkEditsPlayAsEditedCurve(path, options);
  }
  EXPECT_GT(edited, 50u);
}

}  // namespace
}  // namespace animopt
