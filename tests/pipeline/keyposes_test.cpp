// Key postures: the whole pose as one curve (Lim & Thalmann 2001, section III).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "../gltf/gltf_builder.h"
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

// The motion-capture files of ../shared/data, loaded, with their paths.
std::vector<std::pair<std::string, gltf::Document>> loadMotionCapture() {
  std::vector<std::pair<std::string, gltf::Document>> docs;
  for (const std::string& file : motionCapture()) {
    auto doc = gltf::loadFile(file);
    EXPECT_TRUE(doc.ok()) << file;
    if (doc.ok()) docs.emplace_back(file, std::move(doc.value()));
  }
  return docs;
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

TEST(Keyposes, LevelsNestAndCountsAreExact) {
  std::vector<std::string> files = motionCapture();
  files.push_back(std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb");
  for (const std::string& file : files) {
    auto doc = gltf::loadFile(file);
    ASSERT_TRUE(doc.ok());
    const KeyposeResult r = keyposes(doc.value(), 16, 4);
    ASSERT_EQ(r.levels.size(), 4u);
    EXPECT_EQ(r.selection, KeyposeSelection::kSplit);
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
  const auto docs = loadMotionCapture();
  if (docs.empty()) GTEST_SKIP() << "no ../shared/data";
  for (const auto& [file, doc] : docs) {
    double world = 0, axis_angle = 0;
    for (uint32_t n = 8; n <= 24; n += 4) {
      world += keyposes(doc, n).levels[0].error;
      const KeyposeResult paper = keyposes(doc, n, 1, PoseDistance::kAxisAngle);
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

namespace animopt {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Generated motion capture: hips (root motion: 1.3 m/s forward, a bob) > spine > chest
// > head, and two legs of thigh > shin > foot; every joint but the feet rotates about
// its own axis by two harmonics of a 1 s gait cycle (random amplitudes up to 0.5 rad
// and phases) plus noise of up to 0.005 rad, keyed at `frames` times 1/30 s apart
// (with `jitter`, each moved by up to a third of a frame, as in FBX curves).
Result<gltf::Document> generatedMocap(uint32_t frames, uint32_t seed, bool jitter) {
  std::mt19937 rng(seed);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * (double(rng()) / 4294967296.0); };
  gltf::testing::GltfBuilder b;
  const std::vector<std::pair<std::vector<double>, std::vector<int>>> nodes = {
      {{0, 1, 0}, {1, 4, 7}},  {{0, 0.1, 0}, {2}},      {{0, 0.25, 0}, {3}},      {{0, 0.25, 0}, {}},
      {{0.1, -0.05, 0}, {5}},  {{0, -0.45, 0}, {6}},    {{0, -0.45, 0}, {}},      {{-0.1, -0.05, 0}, {8}},
      {{0, -0.45, 0}, {9}},    {{0, -0.45, 0}, {}}};
  for (const auto& [translation, children] : nodes) {
    gltf::testing::OJson node = {{"translation", translation}};
    if (!children.empty()) node["children"] = children;
    b.addNode(node);
  }
  std::vector<float> times;
  for (uint32_t f = 0; f < frames; ++f)
    times.push_back(float((f + (jitter && f > 0 && f + 1 < frames ? uniform(-0.33, 0.33) : 0.0)) / 30.0));
  const int input = b.addFloats(times, "SCALAR");
  std::vector<float> hips;
  for (float t : times)
    for (double v : {0.0, 1.0 + 0.03 * std::sin(4 * kPi * t), 1.3 * t}) hips.push_back(float(v));
  b.addSampler(input, b.addFloats(hips, "VEC3"));
  b.addChannel(0, 0, "translation");
  for (int joint = 0; joint < 9; ++joint) {
    if (joint == 6) continue;  // the left foot holds still
    double axis[3] = {uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)};
    const double length = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    const double a1 = uniform(0.05, 0.5), a2 = uniform(0, 0.2), p1 = uniform(0, 2 * kPi), p2 = uniform(0, 2 * kPi);
    std::vector<float> rotation;
    for (float t : times) {
      const double angle = a1 * std::sin(2 * kPi * t + p1) + a2 * std::sin(4 * kPi * t + p2) + uniform(-0.005, 0.005);
      const double s = std::sin(angle / 2) / length;
      for (double v : {axis[0] * s, axis[1] * s, axis[2] * s, std::cos(angle / 2)}) rotation.push_back(float(v));
    }
    b.addChannel(b.addSampler(input, b.addFloats(rotation, "VEC4")), joint, "rotation");
  }
  return gltf::testing::loadGlb(b);
}

std::vector<gltf::Document> generatedClips(const std::vector<uint32_t>& frames) {
  std::vector<gltf::Document> docs;
  for (size_t i = 0; i < frames.size(); ++i) {
    auto doc = generatedMocap(frames[i], uint32_t(11 + i), i % 2 == 1);
    EXPECT_TRUE(doc.ok()) << doc.status().message();
    if (doc.ok()) docs.push_back(std::move(doc.value()));
  }
  return docs;
}

// --count N alone: the N postures of least error, first and last included, reported
// with the error the tool measures (rebuildError), never above the uniform samples of
// the same count nor the split's.
void expectNeverWorseThanUniform(const gltf::Document& doc, const std::string& name, uint32_t from, uint32_t to) {
  const size_t n = animationFrames(doc, 0).size();
  for (uint32_t count = from; count <= to; ++count) {
    const KeyposeResult r = keyposes(doc, count);
    ASSERT_EQ(r.selection, KeyposeSelection::kMinError);
    ASSERT_EQ(r.levels.size(), 1u);
    const KeyposeLevel& level = r.levels[0];
    ASSERT_EQ(level.frames.size(), count) << name;
    EXPECT_EQ(level.frames.front(), 0u);
    EXPECT_EQ(level.frames.back(), n - 1);
    EXPECT_TRUE(std::is_sorted(level.frames.begin(), level.frames.end()));
    EXPECT_EQ(std::adjacent_find(level.frames.begin(), level.frames.end()), level.frames.end());
    EXPECT_EQ(level.uniform_frames.size(), count) << name << " N=" << count;
    EXPECT_LE(level.error, level.uniform_error) << name << " N=" << count;
    EXPECT_LE(level.error, level.split_error) << name << " N=" << count;
    EXPECT_EQ(level.error, rebuildError(doc, 0, level.frames, r.shell_distance)) << name << " N=" << count;
    EXPECT_EQ(level.uniform_error, rebuildError(doc, 0, level.uniform_frames, r.shell_distance));
    // Short clips finish the search: the error is the least, and said to be.
    if (n <= 400) {
      EXPECT_TRUE(level.exact) << name << " N=" << count;
      EXPECT_EQ(level.least_error_bound, level.error) << name << " N=" << count;
    }
  }
}

// A long take (1,800 frames: 60 s at 30 Hz) reaches the search's budget: the tool
// stays quick and says so, and the postures are still no worse than the uniform ones
// or the split's.
TEST(KeyPoseSelection, ALongTakeStopsAtTheBudgetAndSaysSo) {
  auto doc = generatedMocap(1800, 5, false);
  ASSERT_TRUE(doc.ok()) << doc.status().message();
  const KeyposeResult r = keyposes(doc.value(), 12);
  ASSERT_EQ(r.levels.size(), 1u);
  const KeyposeLevel& level = r.levels[0];
  ASSERT_EQ(level.frames.size(), 12u);
  EXPECT_FALSE(level.exact);
  EXPECT_LE(level.least_error_bound, level.error);
  EXPECT_LE(level.error, level.uniform_error);
  EXPECT_LE(level.error, level.split_error);
  EXPECT_EQ(level.error, rebuildError(doc.value(), 0, level.frames, r.shell_distance));
  EXPECT_NE(keyposesText(r).find("search stopped at its budget"), std::string::npos);
  EXPECT_NE(keyposesJson(r).find("\"exact\": false"), std::string::npos);
}

TEST(KeyPoseSelection, NeverWorseThanUniformOnSharedMotionCapture) {
  const auto docs = loadMotionCapture();
  if (docs.empty()) GTEST_SKIP() << "no ../shared/data";
  for (const auto& [file, doc] : docs) expectNeverWorseThanUniform(doc, file, 4, 24);
}

TEST(KeyPoseSelection, NeverWorseThanUniformOnGeneratedMotionCapture) {
  const std::vector<gltf::Document> clips = generatedClips({90, 75, 120});
  for (size_t c = 0; c < clips.size(); ++c) expectNeverWorseThanUniform(clips[c], "clip " + std::to_string(c), 4, 24);
  // The bundled walk (361 frames at 120 Hz), where 12 postures of the split rebuild
  // it worse (26.8% of the model size) than 12 uniform ones (19.0%).
  auto walker = gltf::loadFile(std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb");
  ASSERT_TRUE(walker.ok());
  expectNeverWorseThanUniform(walker.value(), "walker", 12, 12);
  const KeyposeLevel level = keyposes(walker.value(), 12).levels[0];
  EXPECT_NEAR(100 * level.error / walker->referenceSize(), 15.55, 0.01);
  EXPECT_NEAR(100 * level.uniform_error / walker->referenceSize(), 18.97, 0.01);
  EXPECT_NEAR(100 * level.split_error / walker->referenceSize(), 26.83, 0.01);
}

// Every set of `count` frames with the first and last: the least rebuilt error, from a
// table of segment errors (the error of a set is the largest of its segments').
double bruteForceLeastError(const gltf::Document& doc, uint32_t count, double shell) {
  const uint32_t n = uint32_t(animationFrames(doc, 0).size());
  std::vector<double> segment(size_t(n) * n, 0.0);
  for (uint32_t i = 0; i < n; ++i)
    for (uint32_t j = i + 1; j < n; ++j) segment[size_t(i) * n + j] = rebuildError(doc, 0, {i, j}, shell);
  double least = HUGE_VAL;
  std::vector<uint32_t> inner(count - 2);
  // Interior frames in increasing order, as an odometer.
  for (uint32_t k = 0; k < count - 2; ++k) inner[k] = k + 1;
  for (;;) {
    double worst = 0.0;
    uint32_t previous = 0;
    for (uint32_t f : inner) {
      worst = std::max(worst, segment[size_t(previous) * n + f]);
      previous = f;
    }
    least = std::min(least, std::max(worst, segment[size_t(previous) * n + n - 1]));
    int k = int(count) - 3;
    while (k >= 0 && inner[size_t(k)] == n - 1 - (count - 2 - uint32_t(k))) --k;
    if (k < 0) break;
    ++inner[size_t(k)];
    for (size_t m = size_t(k) + 1; m < inner.size(); ++m) inner[m] = inner[m - 1] + 1;
  }
  return least;
}

TEST(KeyPoseSelection, EqualsTheBruteForceMinimumOnShortClips) {
  std::vector<gltf::Document> clips = generatedClips({12, 25, 33, 40});
  for (const char* name : {"pab_walk.glb", "cesium_man.glb"}) {
    // 41 and 49 frames: short enough too.
    auto doc = gltf::loadFile(std::string(ANIMOPT_SHARED_DATA_DIR) + "/" + name);
    if (doc.ok()) clips.push_back(std::move(doc.value()));
  }
  for (size_t c = 0; c < clips.size(); ++c)
    for (uint32_t count = 2; count <= 5; ++count) {
      const KeyposeResult r = keyposes(clips[c], count);
      ASSERT_EQ(r.levels[0].frames.size(), count);
      EXPECT_EQ(r.levels[0].error, bruteForceLeastError(clips[c], count, r.shell_distance))
          << "clip " << c << " N=" << count;
    }
}

// The JSON, the SVG and the HTML say which selection made the postures.
TEST(KeyPoseSelection, OutputsNameTheSelection) {
  auto doc = gltf::loadFile(std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb");
  ASSERT_TRUE(doc.ok());
  const KeyposeResult least = keyposes(doc.value(), 8);
  const KeyposeResult split = keyposes(doc.value(), 8, 3);
  EXPECT_EQ(split.selection, KeyposeSelection::kSplit);
  EXPECT_NE(keyposesJson(least).find("\"selection\": \"min-error\""), std::string::npos);
  EXPECT_NE(keyposesJson(split).find("\"selection\": \"split\""), std::string::npos);
  EXPECT_NE(keyposesSvg(doc.value(), least).find("selection: min-error"), std::string::npos);
  EXPECT_NE(keyposesSvg(doc.value(), split).find("selection: split"), std::string::npos);
  EXPECT_NE(keyposesHtml(doc.value(), least).find("Selection: <b>min-error</b>"), std::string::npos);
  EXPECT_NE(keyposesHtml(doc.value(), split).find("Selection: <b>split</b>"), std::string::npos);
  EXPECT_NE(keyposesText(least).find("min-error selection"), std::string::npos);
  // The paper's pose distance keeps the split.
  EXPECT_EQ(keyposes(doc.value(), 8, 1, PoseDistance::kAxisAngle).selection, KeyposeSelection::kSplit);
}

}  // namespace
}  // namespace animopt
