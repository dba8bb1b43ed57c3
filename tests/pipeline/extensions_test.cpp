// Unknown extensions (issue 20, part 2): one whose JSON holds no number (assimp's
// FB_ngon_encoding, an empty object) can name no accessor or bufferView, so the file
// is reduced exactly as without it; one that holds numbers keeps every accessor and
// bufferView index, the animation is reduced all the same, and every index such an
// extension might hold still points at the same bytes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "../gltf/gltf_builder.h"
#include "animopt/optimize.h"
#include "validator.h"

namespace animopt::gltf::testing {
namespace {

// node 0 "body" (mesh 0) -> child 1 "arm"; accessor i in bufferView i:
//   0 mesh POSITION (3 VEC3), 1 times (31 keys, 0..1 s), 2 arm translation,
//   3 arm rotation; animation 0 "move": sampler 0: 1 -> 2, sampler 1: 1 -> 3.
// translation x (a straight line: 2 keys suffice)   rotation about Z (a sine: more)
//   1 |          *                                   10 deg |   *  *
//   0 | *                                             0     | *       *   ...
GltfBuilder movingArm() {
  GltfBuilder b;
  const int positions = b.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
  b.accessor(positions)["min"] = {0, 0, 0};
  b.accessor(positions)["max"] = {1, 1, 0};
  b.push("meshes", {{"name", "body"}, {"primitives", {{{"attributes", {{"POSITION", positions}}}}}}});
  b.addNode({{"name", "body"}, {"mesh", 0}, {"children", {1}}});
  b.addNode({{"name", "arm"}, {"translation", {1, 0, 0}}});
  constexpr int kKeys = 31;
  std::vector<float> times, translation, rotation;
  for (int k = 0; k < kKeys; ++k) {
    const float t = float(k) / float(kKeys - 1);
    times.push_back(t);
    translation.insert(translation.end(), {1.0f + t, 0.0f, 0.0f});
    const double angle = 10.0 * std::sin(2.0 * M_PI * t) * M_PI / 180.0;
    rotation.insert(rotation.end(), {0.0f, 0.0f, float(std::sin(angle / 2)), float(std::cos(angle / 2))});
  }
  const int input = b.addFloats(times, "SCALAR");
  b.push("animations", {{"name", "move"}, {"channels", OJson::array()}, {"samplers", OJson::array()}});
  b.addChannel(b.addSampler(input, b.addFloats(translation, "VEC3")), 1, "translation");
  b.addChannel(b.addSampler(input, b.addFloats(rotation, "VEC4")), 1, "rotation");
  return b;
}

// assimp's marker: an empty FB_ngon_encoding on each primitive, listed as used.
void addNgonEncoding(OJson* root) {
  if (root->contains("meshes"))
    for (OJson& mesh : (*root)["meshes"])
      for (OJson& primitive : mesh["primitives"]) primitive["extensions"]["FB_ngon_encoding"] = OJson::object();
  (*root)["extensionsUsed"].push_back("FB_ngon_encoding");
}

struct Optimized {
  Result<Document> in = Status();
  OptimizeResult result;
  SaveStats stats;
  std::vector<uint8_t> bytes;  // the output GLB
  Result<Document> out = Status();
};

// Optimizes GLB bytes at the defaults and writes the result as saveFile does for the
// CLI (never larger): the output's bytes and the document loaded from them.
Optimized optimizeGlb(const std::vector<uint8_t>& glb, const TempDir& dir, const std::string& name) {
  Optimized run;
  writeFile(dir.file(name + ".glb"), glb);
  run.in = loadFile(dir.file(name + ".glb"));
  if (!run.in.ok()) return run;
  run.result = optimizeDocument(run.in.value(), {});
  const std::string path = dir.file(name + ".out.glb");
  const Status status = saveFile(run.in.value(), run.result.edits, path, {run.result.generator, true}, &run.stats);
  if (!status.ok()) {
    run.out = status;
    return run;
  }
  if (run.stats.kept_input) reportKeptInput(&run.result.report);
  applySaveStats(run.stats, path, &run.result.report);
  run.bytes = readFile(path);
  run.out = loadBytes(run.bytes, "", "out.glb");
  return run;
}

size_t keyCount(const Document& doc) {
  size_t keys = 0;
  for (const Animation& animation : doc.animations())
    for (const Channel& channel : animation.channels) keys += animation.samplers[channel.sampler].curve.keyCount();
  return keys;
}

// The output has no validator error that the input has not, and no animation error.
void expectNoNewValidatorErrors(const std::string& input, const std::string& output) {
  if (!::animopt::testing::validatorAvailable()) return;  // not installed (scripts/setup installs it with npm)
  const nlohmann::json before = ::animopt::testing::validate(input), after = ::animopt::testing::validate(output);
  ASSERT_TRUE(before.is_object());
  ASSERT_TRUE(after.is_object());
  EXPECT_EQ(after["animationErrors"].get<int>(), 0);
  for (auto& [code, count] : after["errorCodes"].items())
    EXPECT_LE(count.get<int>(), before["errorCodes"].value(code, 0)) << "new validator error " << code;
}

bool anyWarningHas(const OptimizeReport& report, const std::string& text) {
  for (const std::string& warning : report.warnings)
    if (warning.find(text) != std::string::npos) return true;
  return false;
}

// The JSON of `root` without FB_ngon_encoding (objects left empty go too) and with
// the buffers' byteLength cleared: what the file without the extension holds.
OJson withoutNgonEncoding(OJson root) {
  if (auto used = root.find("extensionsUsed"); used != root.end()) {
    OJson kept = OJson::array();
    for (const OJson& name : *used)
      if (name != "FB_ngon_encoding") kept.push_back(name);
    if (kept.empty()) root.erase("extensionsUsed");
    else *used = kept;
  }
  std::function<void(OJson&)> strip = [&](OJson& value) {
    if (value.is_object()) {
      if (auto ext = value.find("extensions"); ext != value.end() && ext->is_object()) {
        ext->erase("FB_ngon_encoding");
        if (ext->empty()) value.erase("extensions");
      }
      for (auto& [key, child] : value.items()) strip(child);
    } else if (value.is_array()) {
      for (OJson& child : value) strip(child);
    }
  };
  strip(root);
  for (OJson& buffer : root["buffers"]) buffer.erase("byteLength");
  return root;
}

// The file with the FB_ngon_encoding markers is reduced exactly like the one
// without: the same keys, the same JSON but for the markers, the same binary data.
void expectReducedLikeWithout(const std::vector<uint8_t>& plain_glb, const std::vector<uint8_t>& ngon_glb) {
  TempDir dir;
  Optimized plain = optimizeGlb(plain_glb, dir, "plain");
  Optimized ngon = optimizeGlb(ngon_glb, dir, "ngon");
  ASSERT_LOADS(plain.in);
  ASSERT_LOADS(ngon.in);
  ASSERT_LOADS(plain.out);
  ASSERT_LOADS(ngon.out);
  ASSERT_FALSE(plain.stats.kept_input);
  EXPECT_FALSE(ngon.stats.kept_input);
  EXPECT_LT(keyCount(plain.out.value()), keyCount(plain.in.value()));
  EXPECT_EQ(keyCount(ngon.out.value()), keyCount(plain.out.value()));
  EXPECT_EQ(ngon.result.report.keys_after, plain.result.report.keys_after);
  EXPECT_EQ(ngon.stats.animation_bytes, plain.stats.animation_bytes);
  const Json& in_json = ngon.in->impl().json;
  const Json& out_json = ngon.out->impl().json;
  EXPECT_TRUE(withoutNgonEncoding(out_json) == withoutNgonEncoding(plain.out->impl().json));  // (too long to print)
  // The markers, byte for byte, where they were.
  EXPECT_EQ(out_json["extensionsUsed"].dump(), in_json["extensionsUsed"].dump());
  for (const char* array : {"meshes", "nodes"})
    EXPECT_EQ(rootArray(out_json, array).dump(), rootArray(in_json, array).dump()) << array;
  // The binary data is the same as without the markers.
  const size_t views = rootArray(out_json, "bufferViews").size();
  ASSERT_EQ(views, rootArray(plain.out->impl().json, "bufferViews").size());
  for (size_t v = 0; v < views; ++v)
    EXPECT_EQ(viewBytes(ngon.out.value(), v), viewBytes(plain.out.value(), v)) << "bufferView " << v;
  EXPECT_TRUE(anyWarningHas(ngon.result.report, "extension FB_ngon_encoding is unknown and holds no number"));
  EXPECT_TRUE(anyWarningHas(ngon.result.report, "treated as a known one"));
  EXPECT_NE(reportJson(ngon.result.report).find("FB_ngon_encoding is unknown and holds no number"), std::string::npos);
  EXPECT_FALSE(anyWarningHas(ngon.result.report, "nothing made the file smaller"));
  expectNoNewValidatorErrors(dir.file("ngon.glb"), dir.file("ngon.out.glb"));
}

TEST(UnknownExtensions, EmptyMarkerIsReducedLikeTheFileWithoutIt) {
  const GltfBuilder plain = movingArm();
  GltfBuilder ngon = plain;
  addNgonEncoding(&ngon.json);
  expectReducedLikeWithout(plain.glb(), ngon.glb());
}

// ../shared/data/pab_walk.glb (no mesh: the markers go on its nodes and the root,
// as on any place an extension may be) and pab_walk_skinned.glb (on its primitives).
TEST(UnknownExtensions, SharedWalksWithTheMarkerAreReducedLikeWithout) {
  SKIP_WITHOUT_SHARED_DATA();
  for (const char* name : {"pab_walk.glb", "pab_walk_skinned.glb"}) {
    SCOPED_TRACE(name);
    const std::vector<uint8_t> plain = readFile(sharedDataDir() + "/" + name);
    if (plain.empty()) GTEST_SKIP() << name << " is absent";
    const uint32_t json_length = get32(plain, 12);
    OJson root = OJson::parse(plain.begin() + 20, plain.begin() + 20 + json_length);
    const std::vector<uint8_t> bin(plain.begin() + 20 + json_length + 8, plain.end());
    addNgonEncoding(&root);
    for (size_t n = 0; n < 3 && n < root["nodes"].size(); ++n) root["nodes"][n]["extensions"]["FB_ngon_encoding"] = OJson::object();
    root["extensions"]["FB_ngon_encoding"] = OJson::object();
    expectReducedLikeWithout(plain, glbContainer(root.dump(), bin));
  }
}

// An unknown extension holding numbers, on the primitive (accessor 0 and bufferView
// 0, the mesh's: they stay) and on a node (1: the animation's times, which the
// reduction no longer reads; 2.5 and -1 are no index). Accessors and bufferViews 2
// and 3 come after the last one that stays and no number names them: they go. The
// old times (accessor 1, bufferView 1) stay in place as dead bytes.
TEST(UnknownExtensions, NumbersKeepEveryIndexTheyNameAndTheAnimationIsReduced) {
  const GltfBuilder plain = movingArm();
  GltfBuilder numbers = plain;
  numbers.json["meshes"][0]["primitives"][0]["extensions"]["EXT_animopt_numbers"] = {{"accessor", 0}, {"view", 0}};
  numbers.node(0)["extensions"]["EXT_animopt_numbers"] = {{"lookup", {1}}, {"scale", 2.5}, {"offset", -1}};
  numbers.json["extensionsUsed"] = {"EXT_animopt_numbers"};
  TempDir dir;
  Optimized without = optimizeGlb(plain.glb(), dir, "plain");
  Optimized run = optimizeGlb(numbers.glb(), dir, "numbers");
  ASSERT_LOADS(without.out);
  ASSERT_LOADS(run.in);
  ASSERT_LOADS(run.out);
  EXPECT_FALSE(run.stats.kept_input);
  const size_t keys_in = keyCount(run.in.value());
  EXPECT_EQ(keys_in, 62u);
  EXPECT_LT(keyCount(run.out.value()), keys_in);
  EXPECT_EQ(keyCount(run.out.value()), keyCount(without.out.value()));
  EXPECT_EQ(run.stats.animation_bytes, without.stats.animation_bytes);
  EXPECT_LT(run.bytes.size(), numbers.glb().size());

  const Json& in_json = run.in->impl().json;
  const Json& out_json = run.out->impl().json;
  // Every index the extension holds still points at the same bytes.
  for (size_t index : {0, 1}) {
    SCOPED_TRACE(index);
    EXPECT_EQ(out_json["accessors"][index], in_json["accessors"][index]);
    EXPECT_EQ(accessorBytes(run.out.value(), index), accessorBytes(run.in.value(), index));
    OJson view_out = out_json["bufferViews"][index], view_in = in_json["bufferViews"][index];
    view_out.erase("byteOffset"), view_in.erase("byteOffset");
    EXPECT_EQ(view_out, view_in);
    EXPECT_EQ(viewBytes(run.out.value(), index), viewBytes(run.in.value(), index));
  }
  // The two old animation outputs went; the new data comes after what stays.
  for (const Animation& animation : run.out->animations())
    for (const Sampler& sampler : animation.samplers) {
      EXPECT_GE(sampler.input_accessor, 2u);
      EXPECT_GE(sampler.output_accessor, 2u);
    }
  EXPECT_EQ(out_json["bufferViews"].size(), 3u);
  // The extensions, byte for byte.
  EXPECT_EQ(out_json["meshes"].dump(), in_json["meshes"].dump());
  EXPECT_EQ(out_json["nodes"].dump(), in_json["nodes"].dump());
  EXPECT_EQ(out_json["extensionsUsed"].dump(), in_json["extensionsUsed"].dump());
  // The old times (31 floats) are left in place, and the report says so.
  EXPECT_EQ(run.stats.dead_animation_bytes, 31u * 4);
  EXPECT_TRUE(anyWarningHas(run.result.report, "extension EXT_animopt_numbers is unknown and holds numbers"));
  EXPECT_TRUE(anyWarningHas(run.result.report, "124 bytes of old animation data left in place"));
  EXPECT_NE(reportJson(run.result.report).find("124 bytes of old animation data left in place"), std::string::npos);
  expectNoNewValidatorErrors(dir.file("numbers.glb"), dir.file("numbers.out.glb"));
}

// Where the old animation data sits before data that stays, nothing of it can go
// without a renumbering: indices and bytes stay, and the output, larger than the
// input, is not written (never larger); the report says why.
TEST(UnknownExtensions, NumbersBeforeDataThatStaysLeaveTheInputAsItWas) {
  GltfBuilder b = movingArm();
  const int extra = b.addFloats({0, 0, 0, 2, 2, 2}, "VEC3");  // after the animation's, and named
  b.json["meshes"][0]["primitives"][0]["extensions"]["EXT_animopt_numbers"] = {{"accessor", extra}};
  b.json["extensionsUsed"] = {"EXT_animopt_numbers"};
  TempDir dir;
  Optimized run = optimizeGlb(b.glb(), dir, "numbers");
  ASSERT_LOADS(run.in);
  ASSERT_LOADS(run.out);
  EXPECT_TRUE(run.stats.kept_input);
  EXPECT_EQ(run.bytes, b.glb());
  // Views 1, 2 and 3: 31 times, 31 translations, 31 rotations.
  EXPECT_EQ(run.stats.dead_animation_bytes, 31u * (4 + 12 + 16));
  EXPECT_TRUE(anyWarningHas(run.result.report, "the reduced animation would leave 992 bytes of old animation data in place"));
  EXPECT_TRUE(anyWarningHas(run.result.report, "nothing made the file smaller"));
}

}  // namespace
}  // namespace animopt::gltf::testing
