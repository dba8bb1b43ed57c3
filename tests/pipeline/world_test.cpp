// The world-space bound: derivation, verification by forward kinematics, compare.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "../gltf/gltf_builder.h"
#include "animopt/compare.h"
#include "animopt/optimize.h"
#include "animopt/world.h"

namespace animopt {
namespace {

using gltf::testing::GltfBuilder;
using gltf::testing::OJson;

constexpr double kPi = 3.14159265358979323846;

struct Outcome {
  OptimizeReport report;
  CompareReport compare;
  gltf::Document output;
};

Result<gltf::Document> loadGlbBytes(const std::vector<uint8_t>& bytes, const std::string& name) {
  return gltf::loadMemory(bytes.data(), bytes.size(), "", name);
}

// optimize -> save to memory -> load -> compare with the input at the same bound.
Outcome optimizeAndCompare(const gltf::Document& input, const OptimizeOptions& options) {
  Outcome out;
  OptimizeResult result = optimizeDocument(input, options);
  auto files = gltf::saveMemory(input, result.edits, gltf::FileFormat::kGlb, "out.glb");
  EXPECT_TRUE(files.ok());
  auto reloaded = loadGlbBytes(files.value()[0].bytes, "out.glb");
  EXPECT_TRUE(reloaded.ok()) << reloaded.status().message();
  CompareOptions compare;
  compare.max_error = options.max_error;
  compare.shell_distance = options.shell_distance;
  out.compare = compareDocuments(input, reloaded.value(), compare);
  out.report = result.report;
  out.output = std::move(reloaded.value());
  return out;
}

std::vector<float> axisAngleQuat(double ax, double ay, double az, double angle) {
  const double n = std::sqrt(ax * ax + ay * ay + az * az);
  const double s = std::sin(angle / 2) / n;
  return {float(ax * s), float(ay * s), float(az * s), float(std::cos(angle / 2))};
}

// root (rotates a little, noisily) -> bone at distance `length` -> tip at `length` more.
//   root *------------------ bone *------------------ tip *
GltfBuilder chain(double length, double root_scale = 1.0) {
  GltfBuilder b;
  b.addNode({{"name", "root"}, {"children", {1}}, {"scale", {root_scale, root_scale, root_scale}}});
  b.addNode({{"name", "bone"}, {"translation", {length, 0, 0}}, {"children", {2}}});
  b.addNode({{"name", "tip"}, {"translation", {length, 0, 0}}});
  std::vector<float> times, rotations, bends;
  std::mt19937 random(3);
  std::normal_distribution<double> noise(0.0, 2e-5);
  for (int k = 0; k <= 240; ++k) {
    const double t = k / 120.0;
    times.push_back(float(t));
    for (float v : axisAngleQuat(0, 0, 1, 0.2 * std::sin(2 * kPi * t) + noise(random))) rotations.push_back(v);
    for (float v : axisAngleQuat(0, 0, 1, 0.5 * std::sin(4 * kPi * t))) bends.push_back(v);
  }
  const int input = b.addFloats(times, "SCALAR");
  b.addSampler(input, b.addFloats(rotations, "VEC4"));
  b.addSampler(input, b.addFloats(bends, "VEC4"));
  b.addChannel(0, 0, "rotation");
  b.addChannel(1, 1, "rotation");
  return b;
}

TEST(WorldBound, ParentRotationAmplifiedByALongChildStillHolds) {
  auto doc = loadGlbBytes(chain(10.0).glb(), "chain.glb");
  ASSERT_TRUE(doc.ok()) << doc.status().message();
  OptimizeOptions options;  // world bound 0.1%
  Outcome o = optimizeAndCompare(doc.value(), options);
  // Reference: joints root (0,0,0), bone (10,0,0), tip (20,0,0): 20 units; bound 0.02.
  EXPECT_NEAR(o.report.reference_size, 20.0, 1e-6);
  EXPECT_NEAR(o.report.max_error, 0.02, 1e-9);
  EXPECT_TRUE(o.compare.within);
  EXPECT_LE(o.compare.animations[0].world.max_error, 0.02);
  EXPECT_GT(o.compare.animations[0].world.max_error, 0.0);
  // The root's tolerance sees the 20-unit lever (plus the shell): below 0.02 / 20 rad.
  EXPECT_LT(o.report.channels[0].tolerance, 0.02 / 20.0);
  EXPECT_LT(o.report.keys_after, o.report.keys_before);
  // The same angle tolerance without the lever (a per-channel 0.1 degree) breaks it.
  OptimizeOptions naive;
  naive.world_bound = false;
  naive.rotation_tolerance_deg = 0.1;
  Outcome n = optimizeAndCompare(doc.value(), naive);
  EXPECT_FALSE(n.compare.within) << n.compare.animations[0].world.max_error;
}

TEST(WorldBound, ScaleInvariant) {
  std::vector<Outcome> outcomes;
  for (double scale : {1.0, 200.0, 1.0 / 200.0}) {
    auto doc = loadGlbBytes(chain(10.0, scale).glb(), "chain.glb");
    ASSERT_TRUE(doc.ok());
    outcomes.push_back(optimizeAndCompare(doc.value(), OptimizeOptions()));
    EXPECT_TRUE(outcomes.back().compare.within) << scale;
  }
  for (size_t i = 1; i < outcomes.size(); ++i) {
    EXPECT_NEAR(outcomes[i].report.reference_size / outcomes[0].report.reference_size, i == 1 ? 200.0 : 1.0 / 200.0, 1e-6);
    EXPECT_EQ(outcomes[i].report.keys_after, outcomes[0].report.keys_after);
    const double relative0 = outcomes[0].compare.animations[0].world.max_error / outcomes[0].report.reference_size;
    const double relative = outcomes[i].compare.animations[0].world.max_error / outcomes[i].report.reference_size;
    EXPECT_NEAR(relative, relative0, 1e-3 * relative0);
  }
}

// Only the leaf turns about its own bone axis: no joint moves, only the shell points.
TEST(WorldBound, LeafRotationIsCaughtByTheShell) {
  GltfBuilder b;
  b.addNode({{"name", "root"}, {"children", {1}}});
  b.addNode({{"name", "hand"}, {"translation", {1, 0, 0}}});
  std::vector<float> times, rotations;
  for (int k = 0; k <= 60; ++k) {
    times.push_back(float(k / 30.0));
    for (float v : axisAngleQuat(1, 0, 0, 0.3 * std::sin(kPi * k / 30.0))) rotations.push_back(v);
  }
  b.addSampler(b.addFloats(times, "SCALAR"), b.addFloats(rotations, "VEC4"));
  b.addChannel(0, 1, "rotation");
  auto doc = loadGlbBytes(b.glb(), "leaf.glb");
  ASSERT_TRUE(doc.ok());
  // A copy without the hand's motion (the rest pose: identity) is far off at the shell.
  GltfBuilder still = b;
  still.json["animations"][0]["samplers"][0]["output"] = still.addFloats(std::vector<float>(61 * 4, 0.0f), "VEC4");
  for (int k = 0; k <= 60; ++k) still.setFloat(still.json["animations"][0]["samplers"][0]["output"].get<int>(), size_t(k * 4 + 3), 1.0f);
  auto flat = loadGlbBytes(still.glb(), "still.glb");
  ASSERT_TRUE(flat.ok()) << flat.status().message();
  CompareOptions options;
  options.max_error = {0.1, true};
  options.shell_distance = {10.0, true};  // 0.1 units at a 1-unit reference
  const CompareReport report = compareDocuments(doc.value(), flat.value(), options);
  EXPECT_FALSE(report.within);
  // Shell point on local Y or Z swings by 2 * 0.1 * sin(0.3 / 2).
  EXPECT_NEAR(report.animations[0].world.max_error, 2 * 0.1 * std::sin(0.15), 1e-4);
  EXPECT_GE(report.animations[0].world.axis, 1);
  // Joint positions alone see nothing.
  options.shell_distance = {0.0, false};
  EXPECT_NEAR(compareDocuments(doc.value(), flat.value(), options).animations[0].world.max_error, 0.0, 1e-9);
  // And optimize keeps the motion at a bound tighter than the swing.
  OptimizeOptions optimize;
  optimize.shell_distance = {10.0, true};
  Outcome o = optimizeAndCompare(doc.value(), optimize);
  EXPECT_TRUE(o.compare.within);
  EXPECT_GT(o.report.keys_after, 2u);
}

TEST(WorldBound, WeightsCountAsVertexDisplacement) {
  GltfBuilder b;
  // A mesh with 2 targets that move vertices by up to 2 and 0.5 units.
  const int positions = b.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
  b.accessor(positions)["min"] = {0, 0, 0};
  b.accessor(positions)["max"] = {1, 1, 0};
  const int t0 = b.addFloats({0, 0, 0, 2, 0, 0, 0, 0, 0}, "VEC3");
  b.accessor(t0)["min"] = {0, 0, 0};
  b.accessor(t0)["max"] = {2, 0, 0};
  const int t1 = b.addFloats({0, 0, 0, 0, 0.5f, 0, 0, 0, 0}, "VEC3");
  b.accessor(t1)["min"] = {0, 0, 0};
  b.accessor(t1)["max"] = {0, 0.5f, 0};
  b.push("meshes", {{"primitives", {{{"attributes", {{"POSITION", positions}}},
                                     {"targets", {{{"POSITION", t0}}, {{"POSITION", t1}}}}}}}});
  b.addNode({{"name", "face"}, {"mesh", 0}});
  std::vector<float> times, weights;
  for (int k = 0; k <= 120; ++k) {
    times.push_back(float(k / 60.0));
    weights.push_back(float(0.5 + 0.5 * std::sin(kPi * k / 60.0)));
    weights.push_back(float(0.5 + 0.5 * std::cos(3 * kPi * k / 60.0)));
  }
  b.addSampler(b.addFloats(times, "SCALAR"), b.addFloats(weights, "SCALAR"));
  b.addChannel(0, 0, "weights");
  auto doc = loadGlbBytes(b.glb(), "face.glb");
  ASSERT_TRUE(doc.ok()) << doc.status().message();
  OptimizeOptions options;
  options.max_error = {0.01, false};
  Outcome o = optimizeAndCompare(doc.value(), options);
  EXPECT_TRUE(o.compare.within);
  EXPECT_LE(o.compare.animations[0].world.max_error, 0.01);
  EXPECT_EQ(o.compare.animations[0].world.axis, 3);
  EXPECT_LT(o.report.keys_after, 121u);
  // The channel's tolerance starts at the bound over the summed target displacements
  // (0.01 / 2.5) and is loosened only while the verified bound holds.
  EXPECT_GE(o.report.channels[0].tolerance, 0.01 / 2.5 - 1e-12);
  // A known error: target 0's weight off by 0.01 everywhere -> 0.02 units.
  GltfBuilder off = b;
  const int out = off.json["animations"][0]["samplers"][0]["output"].get<int>();
  for (int k = 0; k <= 120; ++k) off.setFloat(out, size_t(k * 2), weights[size_t(k * 2)] + 0.01f);
  auto shifted = loadGlbBytes(off.glb(), "off.glb");
  ASSERT_TRUE(shifted.ok());
  CompareOptions compare;
  compare.max_error = {0.01, false};
  EXPECT_NEAR(compareDocuments(doc.value(), shifted.value(), compare).animations[0].world.max_error, 0.02, 1e-5);
}

TEST(WorldBound, PerJointOverrides) {
  const std::string file = std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb";
  auto doc = gltf::loadFile(file);
  ASSERT_TRUE(doc.ok());
  OptimizeOptions plain;
  OptimizeOptions tight = plain;
  tight.joint_bounds.push_back({"Right*", {0.01, true}});
  const Outcome a = optimizeAndCompare(doc.value(), plain);
  const Outcome b = optimizeAndCompare(doc.value(), tight);
  EXPECT_TRUE(a.compare.within);
  EXPECT_TRUE(b.compare.within);
  EXPECT_GT(b.report.keys_after, a.report.keys_after);
  // Every Right* node within 0.01% of the reference, measured independently.
  const Skeleton skeleton = gltf::skeletonOf(doc.value());
  std::vector<int> identity(doc->nodes().size());
  for (size_t n = 0; n < identity.size(); ++n) identity[n] = int(n);
  WorldErrorOptions world;
  world.shell_distance = 0.01 * doc->referenceSize();
  for (size_t anim = 0; anim < doc->animations().size(); ++anim) {
    const WorldError error = measureWorldError(skeleton, gltf::channelsOf(doc.value(), anim), gltf::skeletonOf(b.output),
                                               gltf::channelsOf(b.output, anim), identity, world);
    for (size_t n = 0; n < doc->nodes().size(); ++n) {
      const bool right = doc->nodes()[n].name.rfind("Right", 0) == 0;
      EXPECT_LE(error.node_max_error[n], (right ? 0.0001 : 0.001) * doc->referenceSize() * (1 + 1e-9))
          << doc->nodes()[n].name;
    }
  }
}

// Looser presets write fewer animation bytes (not always fewer keys: step 5c may
// keep every key of a channel on shared times, in fewer bytes than a sparse set).
TEST(WorldBound, PresetsOrderTheAnimationBytes) {
  auto doc = gltf::loadFile(std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb");
  ASSERT_TRUE(doc.ok());
  uint64_t previous = UINT64_MAX;
  for (double percent : {0.01, 0.1, 0.5}) {
    OptimizeOptions options;
    options.max_error = {percent, true};
    const Outcome o = optimizeAndCompare(doc.value(), options);
    EXPECT_TRUE(o.compare.within) << percent;
    EXPECT_LT(o.output.animationBytes(), previous) << percent;
    previous = o.output.animationBytes();
    EXPECT_LE(o.report.world.max_error, o.report.max_error);
    EXPECT_GT(o.report.world.max_error, 0.3 * o.report.max_error) << "the budget is used";
  }
}

TEST(WorldBound, SharedDataConfirmedByCompare) {
  const std::string dir = ANIMOPT_SHARED_DATA_DIR;
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << "no ../shared/data";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".glb" && ext != ".gltf") continue;
    auto doc = gltf::loadFile(entry.path().string());
    ASSERT_TRUE(doc.ok()) << entry.path();
    for (double percent : {0.1, 0.01}) {
      OptimizeOptions options;
      options.max_error = {percent, true};
      const Outcome o = optimizeAndCompare(doc.value(), options);
      EXPECT_TRUE(o.compare.within) << entry.path() << " at " << percent << "%";
      for (const CompareAnimation& a : o.compare.animations) {
        EXPECT_LE(a.world.max_error, o.compare.max_error) << entry.path();
        EXPECT_TRUE(a.missing_channels.empty()) << entry.path();
      }
      EXPECT_LE(o.report.keys_after, o.report.keys_before);
    }
    ++files;
  }
  EXPECT_GE(files, 10);
}

}  // namespace
}  // namespace animopt

namespace animopt {
namespace {

TEST(DropRestChannels, RemovedOnlyWhenVerifiedAndListed) {
  const std::string dir = ANIMOPT_SHARED_DATA_DIR;
  std::vector<std::string> files = {std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb"};
  if (std::filesystem::is_directory(dir)) files.push_back(dir + "/pab_walk.glb");
  for (const std::string& file : files) {
    auto doc = gltf::loadFile(file);
    ASSERT_TRUE(doc.ok());
    OptimizeOptions options;
    options.drop_rest_channels = true;
    const Outcome o = optimizeAndCompare(doc.value(), options);
    EXPECT_TRUE(o.compare.within) << file;
    EXPECT_GT(o.report.channels_dropped, 0u) << file;
    uint64_t dropped = 0;
    for (const ChannelReport& c : o.report.channels) {
      if (!c.dropped) continue;
      ++dropped;
      EXPECT_EQ(c.keys_after, 0u);
      EXPECT_NE(c.path, Path::kWeights);
      EXPECT_LE(c.max_error, c.tolerance);
    }
    EXPECT_EQ(dropped, o.report.channels_dropped);
    size_t before = 0, after = 0;
    for (const auto& a : doc->animations()) before += a.channels.size();
    for (const auto& a : o.output.animations()) after += a.channels.size();
    EXPECT_EQ(after, before - dropped) << file;
    // Without the option nothing is dropped, and more keys stay.
    const Outcome plain = optimizeAndCompare(doc.value(), OptimizeOptions());
    EXPECT_EQ(plain.report.channels_dropped, 0u);
    EXPECT_LT(o.report.keys_after, plain.report.keys_after);
  }
}

// Every channel at rest: the animation still keeps one (an animation is never dropped).
TEST(DropRestChannels, AnAnimationKeepsOneChannel) {
  GltfBuilder b;
  b.addNode({{"name", "a"}, {"translation", {1, 2, 3}}});
  b.addNode({{"name", "b"}});
  const int times = b.addFloats({0, 1, 2}, "SCALAR");
  b.addSampler(times, b.addFloats({1, 2, 3, 1, 2, 3, 1, 2, 3}, "VEC3"));
  b.addSampler(times, b.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}, "VEC4"));
  b.addChannel(0, 0, "translation");
  b.addChannel(1, 1, "rotation");
  auto doc = loadGlbBytes(b.glb(), "rest.glb");
  ASSERT_TRUE(doc.ok()) << doc.status().message();
  for (bool world : {true, false}) {
    OptimizeOptions options;
    options.world_bound = world;
    options.drop_rest_channels = true;
    const Outcome o = optimizeAndCompare(doc.value(), options);
    EXPECT_EQ(o.report.channels_dropped, 1u);
    ASSERT_EQ(o.output.animations().size(), 1u);
    EXPECT_EQ(o.output.animations()[0].channels.size(), 1u);
    EXPECT_EQ(o.compare.animations[0].world.max_error, 0.0);
    // asset.generator names the option where it removed something.
    EXPECT_EQ(optimizeDocument(doc.value(), options).generator, optimizeGenerator(options));
  }
  // Nothing at rest: the output is the one without the option, and so is its name.
  GltfBuilder moving;
  moving.addNode({{"name", "a"}});
  const int t = moving.addFloats({0, 1, 2}, "SCALAR");
  moving.addSampler(t, moving.addFloats({1, 2, 3, 2, 2, 3, 4, 2, 3}, "VEC3"));
  moving.addChannel(0, 0, "translation");
  auto moved = loadGlbBytes(moving.glb(), "moving.glb");
  ASSERT_TRUE(moved.ok()) << moved.status().message();
  OptimizeOptions dropping;
  dropping.drop_rest_channels = true;
  const OptimizeResult r = optimizeDocument(moved.value(), dropping);
  EXPECT_EQ(r.report.channels_dropped, 0u);
  EXPECT_EQ(r.generator, optimizeGenerator(OptimizeOptions()));
  EXPECT_EQ(r.generator.find("drop-rest"), std::string::npos);
}

}  // namespace
}  // namespace animopt
