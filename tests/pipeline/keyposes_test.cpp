// Key postures: the whole pose as one curve (Lim & Thalmann 2001, section III).
#include <gtest/gtest.h>

#include <filesystem>

#include "animopt/keyposes.h"
#include "animopt/sample.h"
#include "text_count.h"

namespace animopt {
namespace {

std::vector<std::string> motionCapture() {
  std::vector<std::string> files;
  const std::string dir = ANIMOPT_SHARED_DATA_DIR;
  for (const char* name : {"pab_walk.glb", "pab_run.glb", "pab_jog.glb", "pab_walk_skinned.glb"})
    if (std::filesystem::exists(dir + "/" + name)) files.push_back(dir + "/" + name);
  return files;
}

KeyposeResult keyposes(const gltf::Document& doc, uint32_t count, int levels = 1,
                       PoseDistance distance = PoseDistance::kWorld) {
  KeyposeOptions options;
  options.by_count = true;
  options.count = count;
  options.levels = levels;
  options.distance = distance;
  auto result = extractKeyposes(doc, options);
  EXPECT_TRUE(result.ok()) << result.status().message();
  return result.ok() ? result.value() : KeyposeResult();
}

// The paper's claim, on every motion-capture file: adaptive key postures rebuild the
// motion better than the same number of uniform samples. Where the adaptive choice
// is the uniform grid itself (15 Hz keys of a clip), the two are equal.
TEST(Keyposes, AdaptiveBeatsUniformOnMotionCapture) {
  const std::vector<std::string> files = motionCapture();
  if (files.empty()) GTEST_SKIP() << "no ../shared/data";
  for (const std::string& file : files) {
    auto doc = gltf::loadFile(file);
    ASSERT_TRUE(doc.ok());
    int strictly_better = 0;
    for (uint32_t n = 8; n <= 24; ++n) {
      const KeyposeResult r = keyposes(doc.value(), n);
      ASSERT_EQ(r.levels.size(), 1u);
      const KeyposeLevel& level = r.levels[0];
      ASSERT_EQ(level.frames.size(), n) << file;
      EXPECT_LE(level.error, level.uniform_error) << file << " N=" << n;
      if (level.frames != level.uniform_frames) {
        EXPECT_LT(level.error, level.uniform_error) << file << " N=" << n;
        ++strictly_better;
      }
      // The reported error is the rebuild error measured independently.
      EXPECT_DOUBLE_EQ(level.error, rebuildError(doc.value(), 0, level.frames, r.shell_distance));
    }
    EXPECT_GE(strictly_better, 14) << file;
  }
}

TEST(Keyposes, LevelsNestAndCountsAreExact) {
  std::vector<std::string> files = motionCapture();
  files.push_back(std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb");
  for (const std::string& file : files) {
    auto doc = gltf::loadFile(file);
    ASSERT_TRUE(doc.ok());
    const KeyposeResult r = keyposes(doc.value(), 16, 4);
    ASSERT_EQ(r.levels.size(), 4u);
    const std::vector<size_t> counts = {2, 4, 8, 16};
    for (size_t l = 0; l < 4; ++l) {
      const std::vector<uint32_t>& frames = r.levels[l].frames;
      EXPECT_EQ(frames.size(), counts[l]) << file;
      EXPECT_EQ(frames.front(), 0u);
      EXPECT_EQ(frames.back(), r.frame_times.size() - 1);
      EXPECT_TRUE(std::is_sorted(frames.begin(), frames.end()));
      if (l > 0) {
        for (uint32_t f : r.levels[l - 1].frames)
          EXPECT_TRUE(std::binary_search(frames.begin(), frames.end(), f)) << file << " level " << l;
      }
    }
    // The prefix of the split order is the level.
    std::vector<uint32_t> prefix(r.split_order.begin(), r.split_order.begin() + 16);
    std::sort(prefix.begin(), prefix.end());
    EXPECT_EQ(prefix, r.levels[3].frames);
  }
}

TEST(Keyposes, MaxErrorLevelsHoldTheirBounds) {
  auto doc = gltf::loadFile(std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb");
  ASSERT_TRUE(doc.ok());
  KeyposeOptions options;
  options.max_error = {1.0, true};
  options.levels = 3;
  auto r = extractKeyposes(doc.value(), options);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->levels.size(), 3u);
  const double bound = 0.01 * doc->referenceSize();
  EXPECT_NEAR(r->levels[2].tolerance, bound, 1e-12);
  EXPECT_NEAR(r->levels[1].tolerance, 2 * bound, 1e-12);
  EXPECT_NEAR(r->levels[0].tolerance, 4 * bound, 1e-12);
  for (const KeyposeLevel& level : r->levels) {
    EXPECT_LE(level.error, level.tolerance);
    EXPECT_GE(level.frames.size(), 2u);
  }
  EXPECT_LT(r->levels[0].frames.size(), r->levels[2].frames.size());
  EXPECT_LT(r->levels[2].frames.size(), r->frame_times.size());
}

// The default pose distance is the one measured to rebuild better: world space.
TEST(Keyposes, WorldDistanceRebuildsBetterThanAxisAngle) {
  const std::vector<std::string> files = motionCapture();
  if (files.empty()) GTEST_SKIP() << "no ../shared/data";
  for (const std::string& file : files) {
    auto doc = gltf::loadFile(file);
    ASSERT_TRUE(doc.ok());
    double world = 0, axis_angle = 0;
    for (uint32_t n = 8; n <= 24; n += 4) {
      world += keyposes(doc.value(), n).levels[0].error;
      const KeyposeResult paper = keyposes(doc.value(), n, 1, PoseDistance::kAxisAngle);
      EXPECT_EQ(paper.levels[0].frames.size(), n);
      axis_angle += paper.levels[0].error;
    }
    EXPECT_LT(world, axis_angle) << file;
  }
}

TEST(Keyposes, GltfHoldsOnlyThePostures) {
  auto doc = gltf::loadFile(std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb");
  ASSERT_TRUE(doc.ok());
  std::vector<std::vector<uint32_t>> frames;
  for (uint32_t a = 0; a < doc->animations().size(); ++a) {
    KeyposeOptions options;
    options.animation = a;
    options.by_count = true;
    options.count = 10;
    auto r = extractKeyposes(doc.value(), options);
    ASSERT_TRUE(r.ok());
    frames.push_back(r->levels.back().frames);
  }
  auto files = gltf::saveMemory(doc.value(), keyposeEdits(doc.value(), frames), gltf::FileFormat::kGlb, "k.glb");
  ASSERT_TRUE(files.ok()) << files.status().message();
  auto out = gltf::loadMemory(files.value()[0].bytes.data(), files.value()[0].bytes.size(), "", "k.glb");
  ASSERT_TRUE(out.ok()) << out.status().message();
  for (uint32_t a = 0; a < doc->animations().size(); ++a) {
    const std::vector<double> times = animationFrames(doc.value(), a);
    const auto& before = doc->animations()[a];
    const auto& after = out->animations()[a];
    ASSERT_EQ(before.channels.size(), after.channels.size());
    for (size_t c = 0; c < after.channels.size(); ++c) {
      const Curve& curve = after.samplers[after.channels[c].sampler].curve;
      ASSERT_EQ(curve.keyCount(), 10u);
      EXPECT_EQ(curve.interpolation, Interpolation::kLinear);
      for (size_t k = 0; k < 10; ++k) {
        EXPECT_FLOAT_EQ(curve.times[k], float(times[frames[a][k]]));
        std::vector<double> expected(curve.dimension);
        evaluateCurve(before.samplers[before.channels[c].sampler].curve, curve.times[k], expected.data());
        for (uint32_t i = 0; i < curve.dimension; ++i) EXPECT_NEAR(curve.keyValue(k)[i], expected[i], 1e-6);
      }
    }
  }
}

TEST(Keyposes, BadOptions) {
  auto doc = gltf::loadFile(std::string(ANIMOPT_SAMPLES_DIR) + "/rigid.gltf");
  ASSERT_TRUE(doc.ok());
  KeyposeOptions options;
  options.animation = 5;
  auto r = extractKeyposes(doc.value(), options);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kUsage);
  EXPECT_NE(r.status().message().find("--animation: index 5 out of range (1 animations)"), std::string::npos);
  options.animation = 0;
  options.by_count = true;
  options.count = 1;
  EXPECT_EQ(extractKeyposes(doc.value(), options).status().code(), StatusCode::kUsage);
  options.count = 4;
  options.levels = 0;
  EXPECT_EQ(extractKeyposes(doc.value(), options).status().code(), StatusCode::kUsage);
}

}  // namespace
}  // namespace animopt

namespace animopt {
namespace {

using test_text::occurrences;

// One stick figure (a group of bone lines) and one bar per posture, per row; the
// uniform row last; no external reference.
TEST(Keyposes, SvgSummaryHasAFigureAndABarPerPosture) {
  auto doc = gltf::loadFile(std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb");
  ASSERT_TRUE(doc.ok());
  const KeyposeResult r = keyposes(doc.value(), 12, 3);
  const std::string svg = keyposesSvg(doc.value(), r);
  size_t postures = 0;
  for (const KeyposeLevel& level : r.levels) postures += level.frames.size();
  postures += r.levels.back().uniform_frames.size();
  EXPECT_EQ(occurrences(svg, "<g stroke="), postures);
  EXPECT_EQ(occurrences(svg, "<rect x="), postures);
  // 24 skin joints: 23 bones a figure.
  EXPECT_GE(occurrences(svg, "<line x1="), postures * 23);
  EXPECT_NE(svg.find("level 2"), std::string::npos);
  EXPECT_NE(svg.find("uniform"), std::string::npos);
  EXPECT_EQ(svg.find("http://www.w3.org/2000/svg"), svg.rfind("http"));  // only the namespace
  EXPECT_EQ(svg.find("<script"), std::string::npos);
  const std::string html = keyposesHtml(doc.value(), r);
  EXPECT_NE(html.find(svg), std::string::npos);
  EXPECT_EQ(occurrences(html, "<tr>"), r.levels.size() + 1);
}

}  // namespace
}  // namespace animopt
