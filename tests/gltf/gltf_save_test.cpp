// Saving (gltf_io.h): faithful copies without edits, sampler edits, and saveFile's
// refusal to overwrite the input and its atomic writes.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include "gltf_builder.h"

namespace animopt::gltf::testing {
namespace {

const char* formatName(FileFormat format) { return format == FileFormat::kGlb ? "glb" : "gltf"; }

// Writes every output file into dir and loads the main one from there.
Result<Document> writeAndLoad(const std::vector<OutputFile>& files, const TempDir& dir) {
  for (const OutputFile& file : files) writeFile(dir.file(file.name), file.bytes);
  return loadFile(dir.file(files[0].name));
}

// saveMemory + writeAndLoad; fails the test when either fails.
Result<Document> saveAndReload(const Document& doc, const std::vector<SamplerEdit>& edits, FileFormat format,
                               const TempDir& dir, std::vector<OutputFile>* out_files = nullptr) {
  Result<std::vector<OutputFile>> files = saveMemory(doc, edits, format, std::string("out.") + formatName(format));
  EXPECT_TRUE(files.ok()) << files.status().message();
  if (!files.ok()) return files.status();
  if (out_files) *out_files = files.value();
  return writeAndLoad(files.value(), dir);
}

// The JSON a faithful copy must keep: all but buffers[].uri/byteLength, and, when
// the input had several buffers (merged into one), the bufferViews' buffer/byteOffset.
OJson comparableJson(const Json& json, bool several_buffers) {
  OJson out = json;
  if (several_buffers) {
    out.erase("buffers");
    if (out.contains("bufferViews"))
      for (OJson& view : out["bufferViews"]) {
        view.erase("buffer");
        view.erase("byteOffset");
      }
  } else if (out.contains("buffers")) {
    for (OJson& buffer : out["buffers"]) {
      buffer.erase("uri");
      buffer.erase("byteLength");
    }
  }
  return out;
}

void expectSameCurves(const Document& a, const Document& b) {
  ASSERT_EQ(a.animations().size(), b.animations().size());
  for (size_t i = 0; i < a.animations().size(); ++i) {
    ASSERT_EQ(a.animations()[i].samplers.size(), b.animations()[i].samplers.size());
    for (size_t s = 0; s < a.animations()[i].samplers.size(); ++s) {
      const Curve& x = a.animations()[i].samplers[s].curve;
      const Curve& y = b.animations()[i].samplers[s].curve;
      EXPECT_TRUE(sameBits(x.times, y.times)) << "animation " << i << " sampler " << s;
      EXPECT_TRUE(sameBits(x.values, y.values)) << "animation " << i << " sampler " << s;
      EXPECT_EQ(x.interpolation, y.interpolation);
    }
  }
}

// A copy without edits: loads, same JSON (but the buffers), same curves bit for
// bit, same bytes in every bufferView.
void expectFaithfulCopy(const Document& in, FileFormat format) {
  SCOPED_TRACE(std::string("to .") + formatName(format));
  TempDir dir;
  Result<Document> out = saveAndReload(in, {}, format, dir);
  ASSERT_LOADS(out);
  EXPECT_EQ(out->format(), format);
  const bool several = rootArray(in.impl().json, "buffers").size() > 1;
  EXPECT_EQ(comparableJson(out->impl().json, several), comparableJson(in.impl().json, several));
  expectSameCurves(in, out.value());
  const size_t views = rootArray(in.impl().json, "bufferViews").size();
  ASSERT_EQ(rootArray(out->impl().json, "bufferViews").size(), views);
  for (size_t v = 0; v < views; ++v) EXPECT_EQ(viewBytes(out.value(), v), viewBytes(in, v)) << "bufferView " << v;
}

// basicDocument plus what a save must not disturb:
//   accessor 5 / view 5: sampler 0's own times {0, 0.25, 0.5, 1, 2} (only it uses them)
//   accessor 6 / view 6: the skin's inverse bind matrices; view 7: an embedded image
//   names, extras and an undeclared extension object on several levels
GltfBuilder richDocument() {
  GltfBuilder b = basicDocument();
  b.sampler(0)["input"] = b.addFloats({0, 0.25f, 0.5f, 1, 2}, "SCALAR");
  b.push("skins", {{"name", "Armature"}, {"inverseBindMatrices", b.addInverseBindMatrices(2)}, {"joints", {1, 2}}});
  b.node(2)["skin"] = 0;
  b.push("images", {{"name", "tex"}, {"bufferView", b.addView({0x89, 'P', 'N', 'G', 13, 10, 26, 10})},
                    {"mimeType", "image/png"}});
  b.json["extras"] = {{"note", "keep me"}};
  b.json["animations"][0]["name"] = "Wave";
  b.json["animations"][0]["extras"] = {{"take", 3}};
  b.node(1)["extras"] = {{"tag", 1}};
  b.node(1)["extensions"] = {{"EXT_animopt_private", {{"x", 1}}}};
  b.channel(0)["extras"] = {{"channel", "t"}};
  b.channel(0)["target"]["extras"] = {{"target", "t"}};
  b.sampler(0)["extras"] = {{"sampler", 0}};
  b.sampler(1)["extensions"] = {{"EXT_animopt_private", {{"y", 2}}}};
  return b;
}

// ---- Copies without edits ------------------------------------------------------

TEST(GltfSaveCopy, GeneratedFiles) {
  const GltfBuilder b = richDocument();
  Result<Document> gltf = loadGltf(b), glb = loadGlb(b);
  ASSERT_LOADS(gltf);
  ASSERT_LOADS(glb);
  expectFaithfulCopy(glb.value(), FileFormat::kGlb);
  expectFaithfulCopy(glb.value(), FileFormat::kGltf);
  expectFaithfulCopy(gltf.value(), FileFormat::kGlb);
  expectFaithfulCopy(gltf.value(), FileFormat::kGltf);
}

TEST(GltfSaveCopy, SeveralBuffersBecomeOne) {
  // Buffer 1 holds the rotations (bufferView 3); buffer 0 all the rest.
  GltfBuilder b = basicDocument();
  const std::vector<uint8_t> rotations(b.bin.begin() + 116, b.bin.begin() + 196);
  OJson root = b.json;
  root["bufferViews"][3]["buffer"] = 1;
  root["bufferViews"][3]["byteOffset"] = 4;
  std::vector<uint8_t> second = {9, 9, 9, 9};
  second.insert(second.end(), rotations.begin(), rotations.end());
  root["buffers"] = OJson::array(
      {{{"uri", "data:application/octet-stream;base64," + base64(b.bin)}, {"byteLength", b.bin.size()}},
       {{"uri", "data:application/octet-stream;base64," + base64(second)}, {"byteLength", second.size()}}});
  const std::string text = root.dump();
  Result<Document> in = loadBytes(std::vector<uint8_t>(text.begin(), text.end()));
  ASSERT_LOADS(in);
  expectFaithfulCopy(in.value(), FileFormat::kGlb);
  expectFaithfulCopy(in.value(), FileFormat::kGltf);
}

TEST(GltfSaveCopy, SharedDataFiles) {
  SKIP_WITHOUT_SHARED_DATA();
  for (const std::string& name : sharedModels()) {
    SCOPED_TRACE(name);
    Result<Document> in = loadShared(name);
    ASSERT_LOADS(in);
    expectFaithfulCopy(in.value(), FileFormat::kGlb);
    expectFaithfulCopy(in.value(), FileFormat::kGltf);
  }
}

TEST(GltfSaveCopy, GlbLayout) {
  Result<Document> in = loadGlb(basicDocument());
  ASSERT_LOADS(in);
  SaveStats stats;
  Result<std::vector<OutputFile>> files = saveMemory(in.value(), {}, FileFormat::kGlb, "x.glb", {}, &stats);
  ASSERT_TRUE(files.ok()) << files.status().message();
  ASSERT_EQ(files->size(), 1u);
  const std::vector<uint8_t>& glb = files.value()[0].bytes;
  EXPECT_EQ(files.value()[0].name, "x.glb");
  EXPECT_EQ(get32(glb, 0), 0x46546C67u);
  EXPECT_EQ(get32(glb, 4), 2u);
  EXPECT_EQ(get32(glb, 8), glb.size());
  EXPECT_EQ(get32(glb, 12) % 4, 0u);
  EXPECT_EQ(glb.size() % 4, 0u);
  EXPECT_EQ(stats.file_bytes, glb.size());
  EXPECT_EQ(stats.animation_bytes, in->animationBytes());
  const uint64_t json_padded = (stats.json_bytes + 3) & ~uint64_t(3);
  EXPECT_EQ(get32(glb, 12), json_padded);
  EXPECT_EQ(glb.size(), 12 + 8 + json_padded + 8 + 236);  // the 236-byte buffer copied whole
}

// The writer builds a GLB in the BIN's own memory, with a reserve for the head in
// front of it (the input's JSON plus some). An output JSON far longer than the
// input's (numbers written 1e9 come back as 1000000000.0) does not fit that reserve:
// the head and the BIN are then put together in a new buffer, the same layout.
TEST(GltfSaveCopy, HeadBeyondTheReserveIsPutTogetherAnew) {
  GltfBuilder b = basicDocument();
  b.node(0)["extras"] = {{"big", "NUMBERS"}};
  std::string numbers = "[";
  for (int i = 0; i < 12000; ++i) numbers += i ? ",1e9" : "1e9";
  numbers += "]";
  OJson root = b.json;
  if (!b.bin.empty()) root["buffers"] = OJson::array({{{"byteLength", b.bin.size()}}});
  std::string text = root.dump();
  text.replace(text.find("\"NUMBERS\""), 9, numbers);
  const std::vector<uint8_t> input = glbContainer(text, b.bin);
  Result<Document> in = loadMemory(input.data(), input.size(), "", "in.glb");
  ASSERT_LOADS(in);
  SaveStats stats;
  Result<std::vector<OutputFile>> files = saveMemory(in.value(), {}, FileFormat::kGlb, "x.glb", {}, &stats);
  ASSERT_TRUE(files.ok()) << files.status().message();
  const std::vector<uint8_t>& glb = files.value()[0].bytes;
  // Beyond the reserve: the input's JSON and 64 KiB more.
  ASSERT_GT(stats.json_bytes, text.size() + 65536 + 28);
  EXPECT_EQ(get32(glb, 8), glb.size());
  const uint64_t json_padded = (stats.json_bytes + 3) & ~uint64_t(3);
  EXPECT_EQ(get32(glb, 12), json_padded);
  ASSERT_EQ(glb.size(), 12 + 8 + json_padded + 8 + 236);
  EXPECT_EQ(get32(glb, 20 + json_padded), 236u);
  EXPECT_TRUE(std::equal(b.bin.begin(), b.bin.end(), glb.begin() + 28 + json_padded));
  Result<Document> again = loadMemory(glb.data(), glb.size(), "", "x.glb");
  ASSERT_LOADS(again);
  EXPECT_EQ(again->impl().json["nodes"][0]["extras"]["big"].size(), 12000u);
  for (size_t s = 0; s < 3; ++s)
    EXPECT_EQ(again->animations()[0].samplers[s].curve.values, in->animations()[0].samplers[s].curve.values) << s;
}

TEST(GltfSaveCopy, RepairedRotationsAreRewrittenNormalized) {
  GltfBuilder b = basicDocument();
  b.setFloat(3, 3, 2.0f);  // key 0 = (0, 0, 0, 2)
  Result<Document> in = loadGltf(b);
  ASSERT_LOADS(in);
  ASSERT_TRUE(in->animations()[0].samplers[1].repaired);
  TempDir dir;
  Result<Document> out = saveAndReload(in.value(), {}, FileFormat::kGlb, dir);
  ASSERT_LOADS(out);
  EXPECT_FALSE(out->animations()[0].samplers[1].repaired);
  EXPECT_TRUE(out->warnings().empty());
  expectSameCurves(in.value(), out.value());
}

// LoadOptions::keep_curves false (what `copy` loads with): the curves are checked
// and let go, and the copy is the same bytes as one from a document that holds them,
// as .glb and as .gltf + .bin. Where the load repaired a sampler, its rewrite needs
// the curves: they are all held.
void expectSameCopyWithoutCurves(const std::function<Result<Document>(const LoadOptions&)>& load) {
  LoadOptions without;
  without.keep_curves = false;
  Result<Document> held = load(LoadOptions()), light = load(without);
  ASSERT_LOADS(held);
  ASSERT_LOADS(light);
  bool repaired = false;
  for (const Animation& animation : held->animations())
    for (const Sampler& sampler : animation.samplers) repaired = repaired || sampler.repaired;
  ASSERT_EQ(light->animations().size(), held->animations().size());
  size_t keys = 0;
  for (size_t a = 0; a < held->animations().size(); ++a)
    for (size_t s = 0; s < held->animations()[a].samplers.size(); ++s) {
      const Curve& x = held->animations()[a].samplers[s].curve;
      const Curve& y = light->animations()[a].samplers[s].curve;
      EXPECT_EQ(y.dimension, x.dimension);
      EXPECT_EQ(y.interpolation, x.interpolation);
      EXPECT_EQ(y.keyCount(), repaired ? x.keyCount() : 0u) << "animation " << a << " sampler " << s;
      EXPECT_EQ(y.values.size(), repaired ? x.values.size() : 0u);
      keys += x.keyCount();
    }
  EXPECT_GT(keys, 0u);
  EXPECT_EQ(light->referenceSize(), held->referenceSize());
  for (const FileFormat format : {FileFormat::kGlb, FileFormat::kGltf}) {
    SCOPED_TRACE(formatName(format));
    Result<std::vector<OutputFile>> a = saveMemory(held.value(), {}, format, "copy." + std::string(formatName(format)));
    Result<std::vector<OutputFile>> b = saveMemory(light.value(), {}, format, "copy." + std::string(formatName(format)));
    ASSERT_TRUE(a.ok()) << a.status().message();
    ASSERT_TRUE(b.ok()) << b.status().message();
    ASSERT_EQ(a->size(), b->size());
    for (size_t f = 0; f < a->size(); ++f) {
      EXPECT_EQ(a.value()[f].name, b.value()[f].name);
      EXPECT_TRUE(a.value()[f].bytes == b.value()[f].bytes) << a.value()[f].name;
    }
  }
}

TEST(GltfSaveCopy, WithoutCurvesTheSameBytes) {
  const GltfBuilder rich = richDocument();
  expectSameCopyWithoutCurves([&](const LoadOptions& o) { return loadGltf(rich, o); });
  expectSameCopyWithoutCurves([&](const LoadOptions& o) { return loadGlb(rich, o); });
  GltfBuilder repaired = basicDocument();
  repaired.setFloat(3, 3, 2.0f);  // key 0 = (0, 0, 0, 2): renormalized on load
  expectSameCopyWithoutCurves([&](const LoadOptions& o) { return loadGltf(repaired, o); });
  for (const char* sample : {"walker.glb", "rigid.gltf"})
    expectSameCopyWithoutCurves(
        [&](const LoadOptions& o) { return loadFile(std::string(ANIMOPT_SAMPLES_DIR) + "/" + sample, o); });
  for (const std::string& name : sharedModels()) {
    SCOPED_TRACE(name);
    expectSameCopyWithoutCurves([&](const LoadOptions& o) { return loadFile(sharedDataDir() + "/" + name, o); });
  }
}

// ---- Edits ---------------------------------------------------------------------

// Keys {0, 2, 4} of sampler 0 (translation, its own times accessor 5).
//   x  4 |              *            4 |              *
//      2 |     *    *          ->    2 |          *
//      0 |  *                        0 |  *
TEST(GltfSaveEdit, KeepFirstMiddleLast) {
  for (const FileFormat format : {FileFormat::kGlb, FileFormat::kGltf}) {
    SCOPED_TRACE(formatName(format));
    Result<Document> in = loadGlb(richDocument());
    ASSERT_LOADS(in);
    TempDir dir;
    Result<Document> out = saveAndReload(in.value(), {{0, 0, {0, 2, 4}, Interpolation::kLinear}}, format, dir);
    ASSERT_LOADS(out);

    const Curve& before = in->animations()[0].samplers[0].curve;
    const Curve& after = out->animations()[0].samplers[0].curve;
    ASSERT_EQ(after.keyCount(), 3u);
    const std::vector<float> times = {before.times[0], before.times[2], before.times[4]};
    std::vector<float> values;
    for (size_t k : {0, 2, 4}) values.insert(values.end(), before.keyValue(k), before.keyValue(k) + 3);
    EXPECT_TRUE(sameBits(after.times, times));
    EXPECT_TRUE(sameBits(after.values, values));
    EXPECT_EQ(after.interpolation, Interpolation::kLinear);
    // The other samplers are untouched.
    for (size_t s = 1; s < 3; ++s) {
      EXPECT_TRUE(sameBits(out->animations()[0].samplers[s].curve.values, in->animations()[0].samplers[s].curve.values));
      EXPECT_TRUE(sameBits(out->animations()[0].samplers[s].curve.times, in->animations()[0].samplers[s].curve.times));
    }

    const Json& json = out->impl().json;
    const Json& input = json["accessors"][out->animations()[0].samplers[0].input_accessor];
    EXPECT_EQ(input["min"], OJson::array({0.0}));
    EXPECT_EQ(input["max"], OJson::array({2.0}));
    EXPECT_EQ(input["count"], 3);

    // Accessors 2 and 5 only sampler 0 used: gone (7 - 2 old + 2 new); their views
    // too, and the new accessors share one view (8 - 2 + 1).
    EXPECT_EQ(json["accessors"].size(), 7u);
    EXPECT_EQ(json["bufferViews"].size(), 7u);
    for (const Json& accessor : json["accessors"]) EXPECT_NE(accessor["count"], 15) << "translation output left behind";

    // Meshes, skins and images still point at the same bytes.
    const Json& in_json = in->impl().json;
    auto position = [](const Json& j) { return j["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<size_t>(); };
    EXPECT_EQ(accessorBytes(out.value(), position(json)), accessorBytes(in.value(), position(in_json)));
    EXPECT_EQ(json["meshes"][0]["primitives"][0]["targets"][1]["POSITION"].get<size_t>(), position(json));
    EXPECT_EQ(accessorBytes(out.value(), json["skins"][0]["inverseBindMatrices"].get<size_t>()),
              accessorBytes(in.value(), in_json["skins"][0]["inverseBindMatrices"].get<size_t>()));
    EXPECT_EQ(viewBytes(out.value(), json["images"][0]["bufferView"].get<size_t>()),
              viewBytes(in.value(), in_json["images"][0]["bufferView"].get<size_t>()));

    // Names, extras and unknown extension objects survive; only indices are renumbered.
    for (const char* key : {"extras", "meshes", "nodes", "asset"}) EXPECT_EQ(json[key], in_json[key]) << key;
    auto withoutIndex = [](OJson object, const char* key) {
      object.erase(key);
      return object;
    };
    EXPECT_EQ(withoutIndex(json["skins"][0], "inverseBindMatrices"), withoutIndex(in_json["skins"][0], "inverseBindMatrices"));
    EXPECT_EQ(withoutIndex(json["images"][0], "bufferView"), withoutIndex(in_json["images"][0], "bufferView"));
    const Json& animation = json["animations"][0];
    EXPECT_EQ(animation["name"], "Wave");
    EXPECT_EQ(animation["extras"], in_json["animations"][0]["extras"]);
    EXPECT_EQ(animation["channels"], in_json["animations"][0]["channels"]);
    EXPECT_EQ(animation["samplers"][0]["extras"], in_json["animations"][0]["samplers"][0]["extras"]);
    EXPECT_EQ(animation["samplers"][1]["extensions"], in_json["animations"][0]["samplers"][1]["extensions"]);
  }
}

TEST(GltfSaveEdit, DeclaredUnknownExtensionKeepsEveryAccessor) {
  GltfBuilder b = richDocument();
  b.json["extensionsUsed"] = {"EXT_animopt_private"};
  Result<Document> in = loadGlb(b);
  ASSERT_LOADS(in);
  TempDir dir;
  Result<Document> out = saveAndReload(in.value(), {{0, 0, {0, 4}, Interpolation::kLinear}}, FileFormat::kGlb, dir);
  ASSERT_LOADS(out);
  const Json& json = out->impl().json;
  const Json& in_json = in->impl().json;
  EXPECT_EQ(json["accessors"].size(), in_json["accessors"].size() + 2);
  for (size_t a = 0; a < in_json["accessors"].size(); ++a) {
    EXPECT_EQ(json["accessors"][a], in_json["accessors"][a]) << "accessor " << a;
    EXPECT_EQ(accessorBytes(out.value(), a), accessorBytes(in.value(), a)) << "accessor " << a;
  }
  EXPECT_EQ(json["extensionsUsed"], in_json["extensionsUsed"]);
  EXPECT_EQ(json["nodes"][1]["extensions"], in_json["nodes"][1]["extensions"]);
  EXPECT_EQ(out->animations()[0].samplers[0].curve.keyCount(), 2u);
}

TEST(GltfSaveEdit, SharedInputAccessorSurvives) {
  // Sampler 1 (rotation) shares times accessor 1 with sampler 2: editing it keeps accessor 1.
  Result<Document> in = loadGlb(basicDocument());
  ASSERT_LOADS(in);
  TempDir dir;
  Result<Document> out = saveAndReload(in.value(), {{0, 1, {0, 1, 4}, Interpolation::kLinear}}, FileFormat::kGlb, dir);
  ASSERT_LOADS(out);
  EXPECT_EQ(out->animations()[0].samplers[1].curve.keyCount(), 3u);
  EXPECT_TRUE(sameBits(out->animations()[0].samplers[2].curve.times, in->animations()[0].samplers[2].curve.times));
  EXPECT_EQ(out->impl().json["accessors"].size(), 5u - 1 + 2);  // the rotation output went, times stayed
}

TEST(GltfSaveEdit, CubicSplineToLinear) {
  // 3 keys, translation x: values 0, 1, 0 with in/out tangents 10+k / 20+k
  GltfBuilder b = basicDocument();
  const int times = b.addFloats({0, 1, 2}, "SCALAR");
  std::vector<float> data;
  for (int k = 0; k < 3; ++k)
    data.insert(data.end(), {10.0f + k, 0, 0, k == 1 ? 1.0f : 0.0f, float(k), 0, 20.0f + k, 0, 0});
  b.sampler(0) = {{"input", times}, {"output", b.addFloats(data, "VEC3")}, {"interpolation", "CUBICSPLINE"}};
  Result<Document> in = loadGltf(b);
  ASSERT_LOADS(in);
  for (const std::vector<uint32_t>& kept : {std::vector<uint32_t>{0, 1, 2}, std::vector<uint32_t>{0, 2}}) {
    SCOPED_TRACE(kept.size());
    TempDir dir;
    Result<Document> out = saveAndReload(in.value(), {{0, 0, kept, Interpolation::kLinear}}, FileFormat::kGlb, dir);
    ASSERT_LOADS(out);
    const Curve& curve = out->animations()[0].samplers[0].curve;
    EXPECT_EQ(curve.interpolation, Interpolation::kLinear);
    EXPECT_EQ(out->impl().json["animations"][0]["samplers"][0]["interpolation"], "LINEAR");
    std::vector<float> values, times;
    for (uint32_t k : kept) {
      values.insert(values.end(), in->animations()[0].samplers[0].curve.keyValue(k),
                    in->animations()[0].samplers[0].curve.keyValue(k) + 3);
      times.push_back(float(k));
    }
    EXPECT_TRUE(sameBits(curve.values, values));
    EXPECT_TRUE(sameBits(curve.times, times));
  }
}

TEST(GltfSaveEdit, CubicSplineKeptWhole) {
  GltfBuilder b = basicDocument();
  const int times = b.addFloats({0, 1}, "SCALAR");
  b.sampler(0) = {{"input", times},
                  {"output", b.addFloats({1, 0, 0, 0, 0, 0, 2, 0, 0, 3, 0, 0, 1, 0, 0, 4, 0, 0}, "VEC3")},
                  {"interpolation", "CUBICSPLINE"}};
  Result<Document> in = loadGltf(b);
  ASSERT_LOADS(in);
  TempDir dir;
  Result<Document> out =
      saveAndReload(in.value(), {{0, 0, {0, 1}, Interpolation::kCubicSpline}}, FileFormat::kGlb, dir);
  ASSERT_LOADS(out);
  expectSameCurves(in.value(), out.value());
  EXPECT_EQ(out->animations()[0].samplers[0].curve.interpolation, Interpolation::kCubicSpline);
}

TEST(GltfSaveEdit, LinearToStep) {
  Result<Document> in = loadGltf(basicDocument());
  ASSERT_LOADS(in);
  TempDir dir;
  Result<Document> out = saveAndReload(in.value(), {{0, 2, {0, 1, 2, 3, 4}, Interpolation::kStep}}, FileFormat::kGltf, dir);
  ASSERT_LOADS(out);
  EXPECT_EQ(out->animations()[0].samplers[2].curve.interpolation, Interpolation::kStep);
  EXPECT_TRUE(sameBits(out->animations()[0].samplers[2].curve.values, in->animations()[0].samplers[2].curve.values));
}

void expectNormalizedShort(const Document& doc, const Sampler& sampler) {
  EXPECT_EQ(sampler.output_component, ComponentType::kShort);
  const Json& accessor = doc.impl().json["accessors"][sampler.output_accessor];
  EXPECT_EQ(accessor["componentType"], kShort);
  EXPECT_EQ(accessor["normalized"], true);
}

TEST(GltfSaveEdit, NormalizedShortRotationStaysShortAndBitExact) {
  GltfBuilder b = basicDocument();
  const std::vector<int16_t> raw = {0,     0, 0, 32767, 0, 0, 23170, 23170, 0, 0, 32767, 0, 0,
                                    0,     -23170, 23170, 0, 0, 0, -32767};
  b.sampler(1)["output"] = b.addNormalized(raw, kShort, "VEC4");
  Result<Document> in = loadGlb(b);
  ASSERT_LOADS(in);
  TempDir dir;
  Result<Document> out = saveAndReload(in.value(), {{0, 1, {0, 2, 4}, Interpolation::kLinear}}, FileFormat::kGlb, dir);
  ASSERT_LOADS(out);
  const Sampler& sampler = out->animations()[0].samplers[1];
  expectNormalizedShort(out.value(), sampler);
  std::vector<int16_t> expected;
  for (size_t k : {0, 2, 4}) expected.insert(expected.end(), raw.begin() + ptrdiff_t(4 * k), raw.begin() + ptrdiff_t(4 * k + 4));
  EXPECT_EQ(accessorBytes(out.value(), sampler.output_accessor), toBytes(expected));
}

// A float rotation written as normalized SHORT: each value reads back as
// storedValue(value, kShort), which is the nearest code (|error| <= 0.5/32767).
TEST(GltfSaveEdit, FloatRotationWrittenAsShort) {
  Result<Document> in = loadGlb(basicDocument());
  ASSERT_LOADS(in);
  const Curve& before = in->animations()[0].samplers[1].curve;
  ASSERT_EQ(in->animations()[0].samplers[1].output_component, ComponentType::kFloat);
  SamplerEdit edit{0, 1, {0, 2, 4}, Interpolation::kLinear};
  edit.set_output_component = true;
  edit.output_component = ComponentType::kShort;
  TempDir dir;
  Result<Document> out = saveAndReload(in.value(), {edit}, FileFormat::kGlb, dir);
  ASSERT_LOADS(out);
  const Sampler& sampler = out->animations()[0].samplers[1];
  expectNormalizedShort(out.value(), sampler);
  ASSERT_EQ(sampler.curve.keyCount(), 3u);
  size_t row = 0;
  for (size_t k : {0, 2, 4}) {
    for (int i = 0; i < 4; ++i) {
      const float original = before.keyValue(k)[i], stored = sampler.curve.keyValue(row)[i];
      EXPECT_EQ(stored, storedValue(original, ComponentType::kShort));
      EXPECT_LE(std::fabs(double(stored) - double(original)), 0.5 / 32767 + 1e-7);
    }
    ++row;
  }
  EXPECT_EQ(storedValue(1.0f, ComponentType::kShort), 1.0f);
  EXPECT_EQ(storedValue(-2.0f, ComponentType::kByte), -1.0f);  // clamped
  EXPECT_EQ(storedValue(0.5f, ComponentType::kUnsignedByte), 128.0f / 255.0f);
  EXPECT_EQ(componentBytes(ComponentType::kShort), 2u);
}

// Every code of every normalized type reads back as a value that stores as the
// same code: so a value and its stored value are written alike.
TEST(GltfSaveEdit, StoredCodesReadBackAsThemselves) {
  struct Range {
    ComponentType type;
    int lo, hi;
  };
  for (const Range& r : {Range{ComponentType::kByte, -127, 127}, Range{ComponentType::kUnsignedByte, 0, 255},
                         Range{ComponentType::kShort, -32767, 32767},
                         Range{ComponentType::kUnsignedShort, 0, 65535}}) {
    const double scale = r.type == ComponentType::kByte ? 127.0
                         : r.type == ComponentType::kUnsignedByte ? 255.0
                         : r.type == ComponentType::kShort ? 32767.0
                                                           : 65535.0;
    size_t differ = 0;
    for (int code = r.lo; code <= r.hi; ++code) {
      const float value = storedValue(float(double(code) / scale), r.type);
      differ += storedValue(value, r.type) != value || std::lround(double(value) * scale) != code;
    }
    EXPECT_EQ(differ, 0u) << int(r.type);
  }
}

// storedValues gives storedValue's bits: at every code's midpoints (the rounding's
// ties) and one float either side, out of range, tiny values, and random values.
TEST(GltfSaveEdit, StoredValuesMatchStoredValue) {
  std::vector<float> values = {0.0f, -0.0f, 1.0f, -1.0f, 2.0f, -2.0f, 1e-30f, -1e-30f, 1e-10f, -1e-10f,
                               std::numeric_limits<float>::denorm_min(), 0.5f / 32767.0f, -0.5f / 32767.0f};
  for (int code = -32768; code <= 32767; code += 7) {
    const float tie = float((double(code) + 0.5) / 32767.0);
    for (float v : {tie, std::nextafter(tie, -2.0f), std::nextafter(tie, 2.0f)}) values.push_back(v);
  }
  std::mt19937 random(7);
  std::uniform_real_distribution<float> uniform(-1.1f, 1.1f);
  for (int i = 0; i < 100000; ++i) values.push_back(uniform(random));
  for (ComponentType type : {ComponentType::kShort, ComponentType::kByte, ComponentType::kUnsignedShort,
                             ComponentType::kFloat}) {
    std::vector<float> out(values.size());
    storedValues(values.data(), values.size(), type, out.data());
    size_t differ = 0;
    for (size_t i = 0; i < values.size(); ++i) {
      const float expected = storedValue(values[i], type);
      differ += std::memcmp(&expected, &out[i], sizeof(float)) != 0;
    }
    EXPECT_EQ(differ, 0u) << int(type);
  }
}

// Every code of each normalized type through load -> edit -> save -> load, as a
// weights track of 2 targets: decoded values stay bit-identical; stored codes too,
// except the signed minimum (-128, -32768), which decodes to -1 like its neighbour.
template <class T>
void checkEveryCode(int component_type) {
  std::vector<T> codes;
  for (int64_t c = std::numeric_limits<T>::min(); c <= std::numeric_limits<T>::max(); ++c) codes.push_back(T(c));
  const size_t keys = codes.size() / 2;
  std::vector<float> times(keys);
  for (size_t k = 0; k < keys; ++k) times[k] = float(k);
  GltfBuilder b = basicDocument();
  b.sampler(2) = {{"input", b.addFloats(times, "SCALAR")}, {"output", b.addNormalized(codes, component_type, "SCALAR")}};
  Result<Document> in = loadGlb(b);
  ASSERT_LOADS(in);
  std::vector<uint32_t> kept;
  for (uint32_t k = 0; k < keys; ++k)
    if (k != 1) kept.push_back(k);  // drop one key so that the sampler is rewritten
  TempDir dir;
  Result<Document> out = saveAndReload(in.value(), {{0, 2, kept, Interpolation::kLinear}}, FileFormat::kGlb, dir);
  ASSERT_LOADS(out);
  const Sampler& sampler = out->animations()[0].samplers[2];
  EXPECT_EQ(out->impl().json["accessors"][sampler.output_accessor]["componentType"], component_type);
  std::vector<float> expected;
  std::vector<T> expected_codes;
  const Curve& before = in->animations()[0].samplers[2].curve;
  for (uint32_t k : kept)
    for (size_t i = 0; i < 2; ++i) {
      expected.push_back(before.keyValue(k)[i]);
      const T code = codes[2 * k + i];
      expected_codes.push_back(code == std::numeric_limits<T>::min() && code < 0 ? T(code + 1) : code);
    }
  EXPECT_TRUE(sameBits(sampler.curve.values, expected));
  EXPECT_EQ(accessorBytes(out.value(), sampler.output_accessor), toBytes(expected_codes));
}

TEST(GltfSaveEdit, EveryNormalizedCodeRoundTrips) {
  checkEveryCode<int8_t>(kByte);
  checkEveryCode<uint8_t>(kUnsignedByte);
  checkEveryCode<int16_t>(kShort);
  checkEveryCode<uint16_t>(kUnsignedShort);
}

TEST(GltfSaveEdit, BadEditsAreRefused) {
  GltfBuilder b = basicDocument();
  b.addSampler(1, 2);  // sampler 3: used by no channel, not simplifiable
  Result<Document> in = loadGlb(b);
  ASSERT_LOADS(in);
  const std::vector<SamplerEdit> bad[] = {
      {{1, 0, {0, 4}, Interpolation::kLinear}},                // no animation 1
      {{0, 9, {0, 4}, Interpolation::kLinear}},                // no sampler 9
      {{0, 3, {0, 4}, Interpolation::kLinear}},                // not simplifiable
      {{0, 0, {}, Interpolation::kLinear}},                    // no key
      {{0, 0, {0, 5}, Interpolation::kLinear}},                // key 5 of 5
      {{0, 0, {2, 1}, Interpolation::kLinear}},                // descending
      {{0, 0, {0, 0, 4}, Interpolation::kLinear}},             // repeated
      {{0, 0, {0, 1, 2, 3, 4}, Interpolation::kCubicSpline}},  // CUBICSPLINE from LINEAR
  };
  for (const std::vector<SamplerEdit>& edits : bad) {
    const Result<std::vector<OutputFile>> files = saveMemory(in.value(), edits, FileFormat::kGlb, "x.glb");
    ASSERT_FALSE(files.ok()) << "sampler " << edits[0].sampler << ", " << edits[0].kept.size() << " keys";
    EXPECT_EQ(files.status().code(), StatusCode::kOutputFailure);
  }
  // A replacement with a value or time that is not finite: no glTF accessor holds one
  // (the loader would refuse the output). A finite one of the same shape is written.
  const Curve& own = in->animations()[0].samplers[0].curve;
  for (const float bad_value : {HUGE_VALF, -HUGE_VALF, std::numeric_limits<float>::quiet_NaN(), 0.0f}) {
    for (const bool in_times : {false, true}) {
      SamplerEdit edit{0, 0, {}, Interpolation::kLinear};
      edit.replace = true;
      edit.replacement = own;
      if (in_times) edit.replacement.times.data()[own.keyCount() - 1] = bad_value == 0.0f ? 9.0f : bad_value;
      else edit.replacement.values[4] = bad_value;
      const Result<std::vector<OutputFile>> files = saveMemory(in.value(), {edit}, FileFormat::kGlb, "x.glb");
      SCOPED_TRACE(std::to_string(bad_value) + (in_times ? " as the last time" : " as a value"));
      if (bad_value == 0.0f) {
        EXPECT_TRUE(files.ok()) << files.status().message();
      } else {
        ASSERT_FALSE(files.ok());
        EXPECT_EQ(files.status().code(), StatusCode::kOutputFailure);
        EXPECT_NE(files.status().message().find("not finite"), std::string::npos) << files.status().message();
      }
    }
  }
}

// ---- saveFile ------------------------------------------------------------------

class SaveFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(dir_.path().empty());
    input_ = dir_.file("in.glb");
    writeFile(input_, basicDocument().glb());
    Result<Document> doc = loadFile(input_);
    ASSERT_LOADS(doc);
    doc_ = std::move(doc.value());
  }

  TempDir dir_;
  std::string input_;
  Document doc_;
  const std::vector<SamplerEdit> edits_ = {{0, 0, {0, 4}, Interpolation::kLinear}};
};

TEST_F(SaveFileTest, RefusesToWriteOverTheInput) {
  const std::vector<uint8_t> before = readFile(input_);
  const Status status = saveFile(doc_, edits_, input_);
  EXPECT_EQ(status.code(), StatusCode::kOutputFailure);
  EXPECT_NE(status.message().find("is an input file"), std::string::npos) << status.message();
  EXPECT_EQ(readFile(input_), before);
  EXPECT_EQ(listDir(dir_.path()), (std::set<std::string>{"in.glb"}));
}

TEST_F(SaveFileTest, RefusesToWriteOverTheInputThroughALink) {
  ASSERT_EQ(symlink(input_.c_str(), dir_.file("link.glb").c_str()), 0);
  ASSERT_EQ(link(input_.c_str(), dir_.file("hard.glb").c_str()), 0);
  const std::vector<uint8_t> before = readFile(input_);
  for (const char* name : {"link.glb", "hard.glb"}) {
    const Status status = saveFile(doc_, edits_, dir_.file(name));
    EXPECT_EQ(status.code(), StatusCode::kOutputFailure) << name;
    EXPECT_EQ(readFile(input_), before) << name;
  }
  EXPECT_EQ(saveFile(doc_, edits_, dir_.path() + "/./in.glb").code(), StatusCode::kOutputFailure);
}

TEST_F(SaveFileTest, OverwritesTheInputWhenAllowed) {
  SaveOptions overwrite;
  overwrite.allow_overwrite_input = true;
  ASSERT_TRUE(saveFile(doc_, edits_, input_, overwrite).ok());
  Result<Document> again = loadFile(input_);
  ASSERT_LOADS(again);
  EXPECT_EQ(again->animations()[0].samplers[0].curve.keyCount(), 2u);
  EXPECT_EQ(listDir(dir_.path()), (std::set<std::string>{"in.glb"}));
}

TEST_F(SaveFileTest, WritesAtomicallyWithoutLeftovers) {
  SaveStats stats;
  ASSERT_TRUE(saveFile(doc_, edits_, dir_.file("out.glb"), {}, &stats).ok());
  EXPECT_EQ(listDir(dir_.path()), (std::set<std::string>{"in.glb", "out.glb"}));
  EXPECT_EQ(stats.file_bytes, readFile(dir_.file("out.glb")).size());
  struct stat info;
  ASSERT_EQ(stat(dir_.file("out.glb").c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0644u);
  // Writing over an earlier output replaces it whole.
  ASSERT_TRUE(saveFile(doc_, {}, dir_.file("out.glb")).ok());
  EXPECT_EQ(listDir(dir_.path()), (std::set<std::string>{"in.glb", "out.glb"}));
  Result<Document> out = loadFile(dir_.file("out.glb"));
  ASSERT_LOADS(out);
  EXPECT_EQ(out->animations()[0].samplers[0].curve.keyCount(), 5u);
}

// The BIN chunk is not held after loading: it is read again from the file, which
// stays open, when written; the same bytes as from a document loaded from memory.
TEST_F(SaveFileTest, BinChunkIsReadAgainFromTheOpenFile) {
  const Document::Impl& impl = doc_.impl();
  ASSERT_EQ(impl.buffers.size(), 1u);
  EXPECT_TRUE(impl.buffers[0].empty());
  ASSERT_EQ(impl.sources.size(), 1u);
  ASSERT_TRUE(impl.sources[0].file);
  EXPECT_EQ(bufferSize(impl, 0), 236u);
  const std::vector<uint8_t> glb = basicDocument().glb();
  Result<Document> from_memory = loadMemory(glb.data(), glb.size(), dir_.path(), "in.glb");
  ASSERT_LOADS(from_memory);
  EXPECT_EQ(from_memory->impl().buffers[0].size(), 236u);
  EXPECT_EQ(bufferBytes(impl, 0), from_memory->impl().buffers[0]);
  for (const auto& edits : {std::vector<SamplerEdit>{}, edits_}) {
    Result<std::vector<OutputFile>> a = saveMemory(doc_, edits, FileFormat::kGlb, "out.glb");
    Result<std::vector<OutputFile>> b = saveMemory(from_memory.value(), edits, FileFormat::kGlb, "out.glb");
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(a.value()[0].bytes, b.value()[0].bytes);
  }
  // Renamed over (as an atomic writer does): the open file is still the one loaded.
  std::vector<uint8_t> other = glb;
  other[other.size() - 1] ^= 0xFF;
  writeFile(dir_.file("other.glb"), other);
  ASSERT_EQ(std::rename(dir_.file("other.glb").c_str(), input_.c_str()), 0);
  ASSERT_TRUE(saveFile(doc_, {}, dir_.file("out.glb")).ok());
  EXPECT_EQ(readFile(dir_.file("out.glb")), glb);
}

// The curves of a GLB loaded from its file are decoded from the file (tinygltf gets
// the head and the BIN up to the images it reads, and no copy of the rest): a strided
// view, a sparse accessor and an image in a bufferView after the animation data read
// as from memory, the image's bytes are written as they are, and a file cut short
// after loading fails the write with a clear error instead of reading garbage.
TEST_F(SaveFileTest, CurvesAreDecodedFromTheFile) {
  GltfBuilder b = basicDocument();
  // Sampler 0's output: interleaved with padding (stride 16), with a sparse key 3.
  const std::vector<float> padded = {0, 0, 0, 9, 2, 0, 0, 9, 2, 1, 0, 9, 3, 1, 0, 9, 4, 0, 0, 9};
  const int strided = b.addAccessor(b.addView(toBytes(padded), 16), kFloat, "VEC3", 5);
  const int indices = b.addView(toBytes(std::vector<uint8_t>{3, 0, 0, 0}));
  const int values = b.addView(toBytes(std::vector<float>{7, 8, 9}));
  b.accessor(strided)["sparse"] = {{"count", 1},
                                   {"indices", {{"bufferView", indices}, {"componentType", kUnsignedByte}}},
                                   {"values", {{"bufferView", values}}}};
  b.sampler(0)["output"] = strided;
  std::vector<uint8_t> png(100);
  for (size_t i = 0; i < png.size(); ++i) png[i] = uint8_t(i * 7 + 1);
  const int image_view = b.addView(png);
  b.push("images", {{"bufferView", image_view}, {"mimeType", "image/png"}});
  const std::vector<uint8_t> glb = b.glb();
  writeFile(dir_.file("views.glb"), glb);
  Result<Document> from_file = loadFile(dir_.file("views.glb"));
  ASSERT_LOADS(from_file);
  Result<Document> from_memory = loadMemory(glb.data(), glb.size(), dir_.path(), "views.glb");
  ASSERT_LOADS(from_memory);
  const Document::Impl& impl = from_file->impl();
  ASSERT_EQ(impl.sources.size(), 1u);
  ASSERT_TRUE(impl.sources[0].file);
  EXPECT_TRUE(impl.buffers[0].empty());
  EXPECT_EQ(bufferBytes(impl, 0), from_memory->impl().buffers[0]);
  ASSERT_EQ(from_file->animations()[0].samplers.size(), 3u);
  for (size_t s = 0; s < 3; ++s) {
    const Curve& a = from_file->animations()[0].samplers[s].curve;
    const Curve& m = from_memory->animations()[0].samplers[s].curve;
    EXPECT_EQ(a.values, m.values) << s;
    EXPECT_EQ(std::vector<float>(a.times), std::vector<float>(m.times)) << s;
  }
  EXPECT_EQ(from_file->animations()[0].samplers[0].curve.values,
            (std::vector<float>{0, 0, 0, 2, 0, 0, 2, 1, 0, 7, 8, 9, 4, 0, 0}));
  Result<std::vector<OutputFile>> a = saveMemory(from_file.value(), edits_, FileFormat::kGlb, "out.glb");
  Result<std::vector<OutputFile>> m = saveMemory(from_memory.value(), edits_, FileFormat::kGlb, "out.glb");
  ASSERT_TRUE(a.ok() && m.ok());
  EXPECT_EQ(a.value()[0].bytes, m.value()[0].bytes);
  const std::vector<uint8_t>& out = a.value()[0].bytes;
  EXPECT_NE(std::search(out.begin(), out.end(), png.begin(), png.end()), out.end());
  // The same as .gltf with an external .bin: decoded from that file too.
  ASSERT_TRUE(saveFile(from_memory.value(), {}, dir_.file("views.gltf")).ok());
  Result<Document> external = loadFile(dir_.file("views.gltf"));
  ASSERT_LOADS(external);
  ASSERT_EQ(external->impl().sources.size(), 1u);
  EXPECT_TRUE(external->impl().sources[0].file);
  EXPECT_TRUE(external->impl().buffers[0].empty());
  for (size_t s = 0; s < 3; ++s)
    EXPECT_EQ(external->animations()[0].samplers[s].curve.values, from_memory->animations()[0].samplers[s].curve.values)
        << s;
  Result<std::vector<OutputFile>> e = saveMemory(external.value(), edits_, FileFormat::kGlb, "out.glb");
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(e.value()[0].bytes, m.value()[0].bytes);
  // Cut short after loading: the write fails and says why.
  writeFile(dir_.file("views.glb"), std::vector<uint8_t>(glb.begin(), glb.begin() + 64));
  Result<std::vector<OutputFile>> cut = saveMemory(from_file.value(), edits_, FileFormat::kGlb, "out.glb");
  ASSERT_FALSE(cut.ok());
  EXPECT_EQ(cut.status().code(), StatusCode::kOutputFailure);
}

// A GLB that writes integers as floats ("count": 5.0): tinygltf is given plain
// integers (with the head of the file; the BIN chunk stays in the file). The
// document reads as the one with integers, the BIN chunk is still read again from
// the file, and the output keeps the input's JSON (the floats too).
TEST_F(SaveFileTest, IntegralFloatsArePatchedInPlace) {
  GltfBuilder floats = basicDocument();
  for (int a = 0; a < 4; ++a) floats.accessor(a)["count"] = floats.accessor(a)["count"].get<double>();
  floats.accessor(0)["byteOffset"] = 0.0;
  writeFile(dir_.file("floats.glb"), floats.glb());
  Result<Document> patched = loadFile(dir_.file("floats.glb"));
  ASSERT_LOADS(patched);
  ASSERT_EQ(patched->animations().size(), doc_.animations().size());
  const Curve& a = patched->animations()[0].samplers[0].curve;
  const Curve& b = doc_.animations()[0].samplers[0].curve;
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(std::vector<float>(a.times), std::vector<float>(b.times));
  const Document::Impl& impl = patched->impl();
  ASSERT_EQ(impl.sources.size(), 1u);
  EXPECT_TRUE(impl.sources[0].file);
  EXPECT_EQ(bufferBytes(impl, 0), bufferBytes(doc_.impl(), 0));
  EXPECT_TRUE(impl.json["accessors"][0]["count"].is_number_float());
  ASSERT_TRUE(saveFile(patched.value(), {}, dir_.file("out.glb")).ok());
  Result<Document> again = loadFile(dir_.file("out.glb"));
  ASSERT_LOADS(again);
  EXPECT_EQ(again->animations()[0].samplers[0].curve.values, b.values);
  EXPECT_TRUE(again->impl().json["accessors"][0]["count"].is_number_float());
}

// An external .bin is let go after loading too, and read again from its open file.
TEST_F(SaveFileTest, ExternalBinIsReadAgainFromTheOpenFile) {
  ASSERT_TRUE(saveFile(doc_, {}, dir_.file("out.gltf")).ok());
  Result<Document> gltf = loadFile(dir_.file("out.gltf"));
  ASSERT_LOADS(gltf);
  const Document::Impl& impl = gltf->impl();
  ASSERT_EQ(impl.buffers.size(), 1u);
  EXPECT_TRUE(impl.buffers[0].empty());
  ASSERT_EQ(impl.sources.size(), 1u);
  ASSERT_TRUE(impl.sources[0].file);
  EXPECT_EQ(bufferBytes(impl, 0), readFile(dir_.file("out.bin")));
  ASSERT_TRUE(saveFile(doc_, {}, dir_.file("a.glb")).ok());
  ASSERT_TRUE(saveFile(gltf.value(), {}, dir_.file("b.glb")).ok());
  EXPECT_EQ(readFile(dir_.file("a.glb")), readFile(dir_.file("b.glb")));
  std::vector<uint8_t> bin = readFile(dir_.file("out.bin"));
  bin[0] ^= 0xFF;
  {
    std::ofstream out(dir_.file("out.bin"), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bin.data()), std::streamsize(bin.size()));
  }
  struct timespec times[2] = {{0, UTIME_OMIT}, {12345, 678}};
  ASSERT_EQ(utimensat(AT_FDCWD, dir_.file("out.bin").c_str(), times, 0), 0);
  const Status status = saveFile(gltf.value(), {}, dir_.file("c.glb"));
  EXPECT_EQ(status.code(), StatusCode::kOutputFailure);
  EXPECT_NE(status.message().find("input file changed"), std::string::npos) << status.message();
  EXPECT_FALSE(fileExists(dir_.file("c.glb")));
}

// Changed in place after loading: a clear error when writing, nothing written, no crash.
TEST_F(SaveFileTest, InputChangedInPlaceIsAnError) {
  const std::vector<uint8_t> glb = basicDocument().glb();
  for (size_t keep : {glb.size() / 2, glb.size()}) {
    std::vector<uint8_t> changed(glb.begin(), glb.begin() + ptrdiff_t(keep));
    if (keep == glb.size()) changed.back() ^= 0xFF;
    {
      std::ofstream out(input_, std::ios::binary | std::ios::trunc);  // the same inode
      out.write(reinterpret_cast<const char*>(changed.data()), std::streamsize(changed.size()));
    }
    struct timespec times[2] = {{0, UTIME_OMIT}, {12345, 678}};  // a new mtime, even within a clock tick
    ASSERT_EQ(utimensat(AT_FDCWD, input_.c_str(), times, 0), 0);
    const Status status = saveFile(doc_, edits_, dir_.file("out.glb"));
    EXPECT_EQ(status.code(), StatusCode::kOutputFailure) << keep;
    EXPECT_NE(status.message().find("input file changed"), std::string::npos) << status.message();
    EXPECT_EQ(listDir(dir_.path()), (std::set<std::string>{"in.glb"}));
  }
}

// never_larger: an output that would not be smaller than the input is the input,
// byte for byte; one that is smaller is written.
TEST_F(SaveFileTest, NeverLargerWritesTheInputWhenNothingIsSmaller) {
  const std::vector<uint8_t> before = readFile(input_);
  // Every key kept and a long generator: larger than the input.
  const std::vector<SamplerEdit> same = {{0, 0, {0, 1, 2, 3, 4}, Interpolation::kLinear}};
  SaveStats stats;
  ASSERT_TRUE(saveFile(doc_, same, dir_.file("same.glb"), {std::string(200, 'g'), true}, &stats).ok());
  EXPECT_TRUE(stats.kept_input);
  EXPECT_EQ(readFile(dir_.file("same.glb")), before);
  EXPECT_EQ(stats.file_bytes, before.size());
  // Without never_larger, the same edit is written and is larger.
  ASSERT_TRUE(saveFile(doc_, same, dir_.file("larger.glb"), {std::string(200, 'g'), false}, &stats).ok());
  EXPECT_FALSE(stats.kept_input);
  EXPECT_GT(readFile(dir_.file("larger.glb")).size(), before.size());
  // Three keys fewer in every sampler: smaller, written.
  const std::vector<SamplerEdit> fewer = {{0, 0, {0, 4}, Interpolation::kLinear},
                                          {0, 1, {0, 4}, Interpolation::kLinear},
                                          {0, 2, {0, 4}, Interpolation::kLinear}};
  ASSERT_TRUE(saveFile(doc_, fewer, dir_.file("smaller.glb"), {"", true}, &stats).ok());
  EXPECT_FALSE(stats.kept_input);
  EXPECT_LT(readFile(dir_.file("smaller.glb")).size(), before.size());
}

TEST_F(SaveFileTest, FailureLeavesNothingBehind) {
  const Status status = saveFile(doc_, edits_, dir_.file("missing/out.glb"));
  EXPECT_EQ(status.code(), StatusCode::kOutputFailure);
  EXPECT_EQ(listDir(dir_.path()), (std::set<std::string>{"in.glb"}));
  EXPECT_EQ(saveFile(doc_, edits_, dir_.file("out.obj")).code(), StatusCode::kOutputFailure);
  EXPECT_EQ(listDir(dir_.path()), (std::set<std::string>{"in.glb"}));
}

TEST_F(SaveFileTest, GltfOutputWritesTheBinBesideIt) {
  ASSERT_TRUE(saveFile(doc_, edits_, dir_.file("out.gltf")).ok());
  EXPECT_EQ(listDir(dir_.path()), (std::set<std::string>{"in.glb", "out.gltf", "out.bin"}));
  const std::vector<uint8_t> text = readFile(dir_.file("out.gltf"));
  const OJson json = OJson::parse(text.begin(), text.end());
  ASSERT_EQ(json["buffers"].size(), 1u);
  EXPECT_EQ(json["buffers"][0]["uri"], "out.bin");
  EXPECT_EQ(json["buffers"][0]["byteLength"], readFile(dir_.file("out.bin")).size());
  Result<Document> out = loadFile(dir_.file("out.gltf"));
  ASSERT_LOADS(out);
  EXPECT_EQ(out->animations()[0].samplers[0].curve.keyCount(), 2u);
}

TEST_F(SaveFileTest, GltfOutputNameWithASpace) {
  ASSERT_TRUE(saveFile(doc_, edits_, dir_.file("my model.gltf")).ok());
  EXPECT_EQ(listDir(dir_.path()), (std::set<std::string>{"in.glb", "my model.gltf", "my model.bin"}));
  const std::vector<uint8_t> text = readFile(dir_.file("my model.gltf"));
  EXPECT_EQ(OJson::parse(text.begin(), text.end())["buffers"][0]["uri"], "my%20model.bin");
  ASSERT_LOADS(loadFile(dir_.file("my model.gltf")));
}

// a.gltf reads its buffer from `uri`; saving b.gltf would write b.bin / "b c.bin".
void expectBinOfInputProtected(const std::string& uri, const std::string& bin_name, const std::string& output) {
  TempDir dir;
  const GltfBuilder b = basicDocument();
  OJson root = b.json;
  root["buffers"] = OJson::array({{{"uri", uri}, {"byteLength", b.bin.size()}}});
  const std::string text = root.dump();
  writeFile(dir.file("a.gltf"), std::vector<uint8_t>(text.begin(), text.end()));
  writeFile(dir.file(bin_name), b.bin);
  Result<Document> doc = loadFile(dir.file("a.gltf"));
  ASSERT_LOADS(doc);
  const Status status = saveFile(doc.value(), {{0, 0, {0, 4}, Interpolation::kLinear}}, dir.file(output));
  EXPECT_EQ(status.code(), StatusCode::kOutputFailure) << "wrote over the input's buffer " << bin_name;
  EXPECT_EQ(readFile(dir.file(bin_name)), b.bin);
  EXPECT_EQ(listDir(dir.path()), (std::set<std::string>{"a.gltf", bin_name}));
}

TEST(GltfSaveFile, RefusesToWriteOverTheInputsBuffer) { expectBinOfInputProtected("b.bin", "b.bin", "b.gltf"); }

TEST(GltfSaveFile, RefusesToWriteOverTheInputsPercentEncodedBuffer) {
  // Regression: the URI as written ("b%20c.bin") names the file "b c.bin".
  expectBinOfInputProtected("b%20c.bin", "b c.bin", "b c.gltf");
}

}  // namespace
}  // namespace animopt::gltf::testing

namespace animopt::gltf::testing {
namespace {

// KHR_draco_mesh_compression: never decoded; its bufferView's bytes and the
// extension object come out unchanged, renumbered only.
TEST(GltfSaveEdit, DracoPrimitivePassesThroughUntouched) {
  GltfBuilder b = basicDocument();
  const std::vector<uint8_t> draco = {'D', 'R', 'A', 'C', 'O', 2, 2, 1, 1, 0, 0, 0, 9, 8, 7};
  const int view = b.addView(draco);
  OJson& primitive = b.json["meshes"][0]["primitives"][0];
  primitive["extensions"] = {{"KHR_draco_mesh_compression", {{"bufferView", view}, {"attributes", {{"POSITION", 0}}}}}};
  b.json["extensionsUsed"] = {"KHR_draco_mesh_compression"};
  b.json["extensionsRequired"] = {"KHR_draco_mesh_compression"};
  Result<Document> in = loadGlb(b);
  ASSERT_LOADS(in);
  EXPECT_TRUE(in->warnings().empty());
  for (const FileFormat format : {FileFormat::kGlb, FileFormat::kGltf}) {
    TempDir dir;
    // Drop the middle keys of the translation sampler: its old accessors go, indices move.
    Result<Document> out = saveAndReload(in.value(), {{0, 0, {0, 4}, Interpolation::kLinear}}, format, dir);
    ASSERT_LOADS(out);
    const Json& json = out->impl().json;
    const Json& extension = json["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"];
    EXPECT_EQ(extension["attributes"], OJson({{"POSITION", 0}}));
    EXPECT_EQ(viewBytes(out.value(), extension["bufferView"].get<size_t>()), draco);
    EXPECT_EQ(json["extensionsRequired"], OJson::array({"KHR_draco_mesh_compression"}));
    EXPECT_EQ(out->animations()[0].samplers[0].curve.keyCount(), 2u);
  }
}

}  // namespace
}  // namespace animopt::gltf::testing

namespace animopt::gltf::testing {
namespace {

TEST(GltfSaveEdit, DroppedSamplerTakesItsChannelAndData) {
  Result<Document> in = loadGlb(basicDocument());
  ASSERT_LOADS(in);
  SamplerEdit drop;
  drop.animation = 0;
  drop.sampler = 0;  // translation of node 1
  drop.drop = true;
  TempDir dir;
  Result<Document> out = saveAndReload(in.value(), {drop}, FileFormat::kGlb, dir);
  ASSERT_LOADS(out);
  const Animation& animation = out->animations()[0];
  ASSERT_EQ(animation.channels.size(), 2u);
  ASSERT_EQ(animation.samplers.size(), 2u);
  EXPECT_EQ(animation.channels[0].path, Path::kRotation);
  EXPECT_EQ(animation.channels[0].sampler, 0u);
  EXPECT_EQ(animation.channels[1].path, Path::kWeights);
  EXPECT_EQ(animation.channels[1].sampler, 1u);
  EXPECT_TRUE(sameBits(animation.samplers[0].curve.values, in->animations()[0].samplers[1].curve.values));
  // The translation output (5 VEC3, only that sampler used it) is gone; the shared times stay.
  EXPECT_EQ(out->impl().json["accessors"].size(), in->impl().json["accessors"].size() - 1);
  for (const Json& accessor : out->impl().json["accessors"])
    EXPECT_FALSE(accessor["type"] == "VEC3" && accessor["count"] == 5) << accessor.dump();
  // Every channel dropped: refused, an animation keeps at least one channel.
  std::vector<SamplerEdit> all(3, drop);
  for (uint32_t s = 0; s < 3; ++s) all[s].sampler = s;
  auto files = saveMemory(in.value(), all, FileFormat::kGlb, "x.glb");
  ASSERT_FALSE(files.ok());
  EXPECT_NE(files.status().message().find("every channel"), std::string::npos);
}

}  // namespace
}  // namespace animopt::gltf::testing

namespace animopt::gltf::testing {
namespace {

// Found by fuzz_pipeline: a normalized BYTE rotation with a key that is not unit
// length is normalized on load; writing it back as BYTE would round it by up to half
// a step (about 0.3 degrees), outside the verified bound. It is written as FLOAT.
TEST(GltfSaveCopy, RepairedQuantizedRotationsAreWrittenAsFloat) {
  GltfBuilder b = basicDocument();
  const int bytes = b.addNormalized(std::vector<int8_t>{0, 0, 0, 127, 0, 0, 90, 90, 0, 0, 127, 60, 0, 0, 0, 127, 0, 0, 0, 127},
                                    kByte, "VEC4");
  b.sampler(1)["output"] = bytes;  // key 2 = (0, 0, 1, 0.47): not unit length
  Result<Document> in = loadGltf(b);
  ASSERT_LOADS(in);
  ASSERT_TRUE(in->animations()[0].samplers[1].repaired);
  TempDir dir;
  Result<Document> out = saveAndReload(in.value(), {}, FileFormat::kGlb, dir);
  ASSERT_LOADS(out);
  EXPECT_EQ(out->animations()[0].samplers[1].output_component, ComponentType::kFloat);
  EXPECT_TRUE(sameBits(out->animations()[0].samplers[1].curve.values, in->animations()[0].samplers[1].curve.values));
}

}  // namespace
}  // namespace animopt::gltf::testing

namespace animopt::gltf::testing {
namespace {

// richDocument as GLB: times 2 accessors x 5 floats (20 + 20), values 15 + 20 + 10
// floats (180), positions 36 bytes, an 8-byte image, the JSON; other: the GLB
// headers (12 + 8 + 8), the JSON chunk's padding and the skin's two matrices (128).
TEST(SizeSplit, CountsEachPartOnceInAndOut) {
  Result<Document> in = loadGlb(richDocument());
  ASSERT_LOADS(in);
  const SizeSplit split = in->sizeSplit();
  EXPECT_EQ(split.animation_times, 40u);
  EXPECT_EQ(split.animation_values, 180u);
  EXPECT_EQ(split.mesh, 36u);
  EXPECT_EQ(split.images, 8u);
  EXPECT_EQ(split.json, in->jsonBytes());
  const uint64_t padding = ((in->jsonBytes() + 3) & ~uint64_t(3)) - in->jsonBytes();
  EXPECT_EQ(split.other, 28 + padding + 128);
  EXPECT_EQ(split.animation_times + split.animation_values + split.mesh + split.images + split.json + split.other,
            in->fileBytes());
  // Keys 0, 2, 4 of sampler 0: 3 times and 3 translations instead of 5 of each.
  SaveStats stats;
  Result<std::vector<OutputFile>> files =
      saveMemory(in.value(), {{0, 0, {0, 2, 4}, Interpolation::kLinear}}, FileFormat::kGlb, "x.glb", {}, &stats);
  ASSERT_TRUE(files.ok());
  EXPECT_EQ(stats.split.animation_times, 20u + 12u);
  EXPECT_EQ(stats.split.animation_values, 180u - 24u);
  EXPECT_EQ(stats.split.mesh, 36u);
  EXPECT_EQ(stats.split.images, 8u);
  EXPECT_EQ(stats.split.json, stats.json_bytes);
  // A .gltf with embedded buffers: the data URI is not JSON, its base64 overhead is other.
  Result<Document> embedded = loadGltf(richDocument());
  ASSERT_LOADS(embedded);
  const SizeSplit e = embedded->sizeSplit();
  EXPECT_EQ(e.animation_times, 40u);
  EXPECT_EQ(e.animation_values, 180u);
  EXPECT_LT(e.json, embedded->jsonBytes());
  EXPECT_EQ(e.animation_times + e.animation_values + e.mesh + e.images + e.json + e.other, embedded->fileBytes());
}

}  // namespace
}  // namespace animopt::gltf::testing
