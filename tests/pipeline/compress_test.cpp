// EXT_meshopt_compression output (SaveOptions::compress, `--compress`): lossless round
// trips on walker and the shared files, never larger, the extension's JSON, the
// QUATERNION and EXPONENTIAL filters (editedCurve is what the loader decodes, to the
// bit), the planner's prices, and a corrupt stream refused.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "../gltf/gltf_builder.h"
#include "animopt/gltf/gltf_io.h"
#include "animopt/gltf/meshopt_encode.h"
#include "animopt/optimize.h"
#include "animopt/run.h"
#include "gltf/accessor.h"
#include "gltf/document_impl.h"
#include "validator.h"

namespace animopt::gltf::testing {
namespace {

const std::string kWalker = std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb";

uint64_t bytesOf(const std::vector<OutputFile>& files) {
  uint64_t total = 0;
  for (const OutputFile& file : files) total += file.bytes.size();
  return total;
}

// The GLB's JSON chunk.
nlohmann::json glbJson(const std::vector<uint8_t>& glb) {
  const uint32_t length = get32(glb, 12);
  return nlohmann::json::parse(glb.begin() + 20, glb.begin() + 20 + length);
}

Document loadOutput(const std::vector<OutputFile>& files) {
  Result<Document> doc = loadMemory(files[0].bytes.data(), files[0].bytes.size(), "", files[0].name);
  EXPECT_TRUE(doc.ok()) << doc.status().message();
  return doc.ok() ? std::move(doc.value()) : Document();
}

// The bytes accessor a reads, through its view's byteStride where it has one.
std::vector<uint8_t> accessorData(const Document& doc, size_t a) {
  const Json& accessor = doc.impl().json["accessors"][a];
  if (!accessor.contains("bufferView")) return {};
  const Json& view = doc.impl().json["bufferViews"][accessor["bufferView"].get<size_t>()];
  const std::vector<uint8_t> bytes = viewBytes(doc, accessor["bufferView"].get<size_t>());
  const size_t element = accessorElementBytes(accessor), stride = view.value("byteStride", element);
  const size_t offset = accessor.value("byteOffset", size_t(0)), count = accessor["count"].get<size_t>();
  std::vector<uint8_t> out;
  for (size_t i = 0; i < count; ++i)
    out.insert(out.end(), bytes.begin() + ptrdiff_t(offset + i * stride), bytes.begin() + ptrdiff_t(offset + i * stride + element));
  return out;
}

// What every compressed output must show: the names, the fallback buffer without
// uri, each compressed view pointing at it with its stream in buffer 0.
void expectExtensionJson(const nlohmann::json& j) {
  auto has = [&](const char* key) {
    if (!j.contains(key)) return false;
    for (const auto& name : j[key])
      if (name == "EXT_meshopt_compression") return true;
    return false;
  };
  EXPECT_TRUE(has("extensionsUsed"));
  EXPECT_TRUE(has("extensionsRequired"));
  ASSERT_EQ(j["buffers"].size(), 2u);
  EXPECT_FALSE(j["buffers"][0].contains("uri"));  // the GLB's BIN chunk
  EXPECT_FALSE(j["buffers"][1].contains("uri"));
  EXPECT_EQ(j["buffers"][1]["extensions"]["EXT_meshopt_compression"]["fallback"], true);
  uint64_t compressed = 0;
  for (const auto& view : j["bufferViews"]) {
    if (!view.contains("extensions")) {
      EXPECT_EQ(view["buffer"], 0);
      continue;
    }
    const auto& e = view["extensions"]["EXT_meshopt_compression"];
    ++compressed;
    EXPECT_EQ(view["buffer"], 1);
    EXPECT_EQ(e["buffer"], 0);
    EXPECT_EQ(e["byteOffset"].get<uint64_t>() % 4, 0u);
    EXPECT_EQ(e["byteStride"].get<uint64_t>() * e["count"].get<uint64_t>(), view["byteLength"].get<uint64_t>());
    EXPECT_LT(e["byteLength"].get<uint64_t>(), view["byteLength"].get<uint64_t>());
    if (view.contains("byteStride")) {
      EXPECT_EQ(view["byteStride"], e["byteStride"]);
    }
    EXPECT_LE(view.value("byteOffset", uint64_t(0)) + view["byteLength"].get<uint64_t>(),
              j["buffers"][1]["byteLength"].get<uint64_t>());
  }
  EXPECT_GT(compressed, 0u);
}

struct Pair {
  std::vector<OutputFile> plain, compressed;
  SaveStats plain_stats, compressed_stats;
};

// doc saved with `edits` as GLB, without and with compress.
Pair saveBoth(const Document& doc, const std::vector<SamplerEdit>& edits) {
  Pair pair;
  SaveOptions options;
  Result<std::vector<OutputFile>> plain = saveMemory(doc, edits, FileFormat::kGlb, "out.glb", options, &pair.plain_stats);
  options.compress = true;
  Result<std::vector<OutputFile>> compressed =
      saveMemory(doc, edits, FileFormat::kGlb, "out.glb", options, &pair.compressed_stats);
  EXPECT_TRUE(plain.ok() && compressed.ok());
  if (plain.ok()) pair.plain = std::move(plain.value());
  if (compressed.ok()) pair.compressed = std::move(compressed.value());
  return pair;
}

// Lossless: the compressed output, loaded (decoded), reads for every accessor the
// bytes the plain output has, and every view before the new animation views is the
// plain output's, byte for byte; never larger.
void expectLossless(const Pair& pair, bool whole_views) {
  ASSERT_FALSE(pair.plain.empty());
  ASSERT_FALSE(pair.compressed.empty());
  EXPECT_LE(bytesOf(pair.compressed), bytesOf(pair.plain));
  EXPECT_EQ(pair.compressed_stats.file_bytes, bytesOf(pair.compressed));
  const Document plain = loadOutput(pair.plain), compressed = loadOutput(pair.compressed);
  const Json& pj = plain.impl().json;
  const Json& cj = compressed.impl().json;
  ASSERT_EQ(pj["accessors"].size(), cj["accessors"].size());
  for (size_t a = 0; a < pj["accessors"].size(); ++a) EXPECT_EQ(accessorData(plain, a), accessorData(compressed, a)) << "accessor " << a;
  size_t old_views = pj.contains("bufferViews") ? pj["bufferViews"].size() : 0;
  if (!whole_views && old_views > 0) --old_views;  // the plain output's one view of new accessors
  for (size_t v = 0; v < old_views; ++v) EXPECT_EQ(viewBytes(plain, v), viewBytes(compressed, v)) << "view " << v;
  EXPECT_EQ(plain.animations().size(), compressed.animations().size());
}

std::vector<std::string> roundTripFiles() {
  std::vector<std::string> files = {kWalker};
  for (const std::string& name : sharedModels())
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".glb") == 0) files.push_back(sharedDataDir() + "/" + name);
  return files;
}

// copy --compress: every decoded view is the copy's, byte for byte. optimize
// --compress: every accessor reads what the uncompressed output's does.
TEST(Compress, LosslessOnWalkerAndSharedFiles) {
  const std::vector<std::string> files = roundTripFiles();
  if (files.size() == 1) std::printf("note: no shared data in %s: walker only\n", sharedDataDir().c_str());
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    Result<Document> doc = loadFile(file);
    ASSERT_TRUE(doc.ok()) << doc.status().message();
    const Pair copied = saveBoth(doc.value(), {});
    expectLossless(copied, /*whole_views=*/true);
    EXPECT_GT(copied.compressed_stats.compressed.views_compressed, 0u);
    expectExtensionJson(glbJson(copied.compressed[0].bytes));
    const OptimizeResult optimized = optimizeDocument(doc.value(), {});
    const Pair pair = saveBoth(doc.value(), optimized.edits);
    expectLossless(pair, /*whole_views=*/false);
    if (pair.compressed_stats.compressed.views_compressed > 0) expectExtensionJson(glbJson(pair.compressed[0].bytes));
  }
}

// The numbers on walker. copy: pinned (the input's layout, no planner involved);
// optimize: the shares.
TEST(Compress, WalkerBytes) {
  Result<Document> doc = loadFile(kWalker);
  ASSERT_TRUE(doc.ok());
  const Pair copied = saveBoth(doc.value(), {});
  const CompressedSplit& c = copied.compressed_stats.compressed;
  EXPECT_EQ(bytesOf(copied.plain), 257888u);
  EXPECT_EQ(bytesOf(copied.compressed), 140560u);
  EXPECT_EQ(c.animation_decoded, 159864u);
  EXPECT_EQ(c.animation_encoded, 86704u);
  EXPECT_EQ(c.mesh_decoded, 84912u);
  EXPECT_EQ(c.mesh_encoded, 36172u);
  EXPECT_EQ(c.other_decoded, 1536u);
  EXPECT_EQ(c.other_encoded, 461u);
  // Modes: the index view as INDICES (the triangle codec would rotate some of its
  // triangles' vertices), every other one ATTRIBUTES at its element's stride.
  std::map<std::pair<std::string, uint64_t>, int> modes;
  const nlohmann::json copied_json = glbJson(copied.compressed[0].bytes);
  for (const auto& view : copied_json["bufferViews"])
    if (view.contains("extensions")) {
      const auto& e = view["extensions"]["EXT_meshopt_compression"];
      ++modes[{e["mode"].get<std::string>(), e["byteStride"].get<uint64_t>()}];
    }
  const std::map<std::pair<std::string, uint64_t>, int> expected = {
      {{"ATTRIBUTES", 4}, 2}, {{"ATTRIBUTES", 12}, 7}, {{"ATTRIBUTES", 16}, 28}, {{"ATTRIBUTES", 64}, 1}, {{"INDICES", 2}, 1}};
  EXPECT_EQ(modes, expected);
  const OptimizeResult optimized = optimizeDocument(doc.value(), {});
  const Pair pair = saveBoth(doc.value(), optimized.edits);
  const CompressedSplit& o = pair.compressed_stats.compressed;
  // The output's data as decoded is the plain output's.
  EXPECT_EQ(o.animation_decoded + o.mesh_decoded + o.other_decoded, 84912u + 1536u + o.animation_decoded);
  EXPECT_EQ(o.mesh_encoded, 36172u);
  EXPECT_LT(o.animation_encoded, o.animation_decoded);
  EXPECT_LT(bytesOf(pair.compressed) * 10, bytesOf(pair.plain) * 6);  // 63,840 of 112,332 when written
  // The decoded split of the loader is the writer's.
  const Document loaded = loadOutput(pair.compressed);
  const CompressedSplit l = loaded.compressedSplit();
  EXPECT_EQ(l.views_compressed, o.views_compressed);
  EXPECT_EQ(l.animation_encoded, o.animation_encoded);
  EXPECT_EQ(l.animation_decoded, o.animation_decoded);
  EXPECT_EQ(l.mesh_encoded, o.mesh_encoded);
}

// A .gltf: the streams in its .bin (buffer 0), the fallback buffer without uri; loads
// from disk with every curve as the GLB's.
TEST(Compress, GltfWithBin) {
  Result<Document> doc = loadFile(kWalker);
  ASSERT_TRUE(doc.ok());
  const std::vector<SamplerEdit> edits = optimizeDocument(doc.value(), {}).edits;
  SaveOptions options;
  options.compress = true;
  Result<std::vector<OutputFile>> files = saveMemory(doc.value(), edits, FileFormat::kGltf, "out.gltf", options);
  ASSERT_TRUE(files.ok());
  const std::vector<OutputFile>& out = files.value();
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].name, "out.bin");
  const nlohmann::json j = nlohmann::json::parse(out[0].bytes.begin(), out[0].bytes.end());
  EXPECT_EQ(j["buffers"][0]["uri"], "out.bin");
  EXPECT_EQ(j["buffers"][0]["byteLength"].get<uint64_t>(), out[1].bytes.size());
  EXPECT_FALSE(j["buffers"][1].contains("uri"));
  TempDir dir;
  for (const OutputFile& file : files.value()) writeFile(dir.file(file.name), file.bytes);
  Result<Document> loaded = loadFile(dir.file("out.gltf"));
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  const Pair pair = saveBoth(doc.value(), edits);
  const Document glb = loadOutput(pair.compressed);
  for (size_t a = 0; a < glb.animations().size(); ++a)
    for (size_t s = 0; s < glb.animations()[a].samplers.size(); ++s) {
      EXPECT_TRUE(sameBits(glb.animations()[a].samplers[s].curve.values, loaded->animations()[a].samplers[s].curve.values));
      EXPECT_TRUE(sameBits(glb.animations()[a].samplers[s].curve.times, loaded->animations()[a].samplers[s].curve.times));
    }
}

// Nothing worth compressing (a few bytes): the same bytes as without compress.
TEST(Compress, NeverLargerWhereNothingShrinks) {
  GltfBuilder b = basicDocument();
  Result<Document> doc = loadGlb(b);
  ASSERT_LOADS(doc);
  const Pair pair = saveBoth(doc.value(), {});
  ASSERT_FALSE(pair.compressed.empty());
  EXPECT_EQ(pair.compressed[0].bytes, pair.plain[0].bytes);
  EXPECT_EQ(pair.compressed_stats.compressed.views_compressed, 0u);
}

// Edits that keep every key of every LINEAR rotation with the QUATERNION filter at
// `bits` (the optimizer's edits otherwise), and EXPONENTIAL on translations at
// `exp_bits` (0: none).
std::vector<SamplerEdit> filteredEdits(const Document& doc, int bits, int exp_bits) {
  OptimizeOptions options;
  options.cubic = false;
  std::vector<SamplerEdit> edits = optimizeDocument(doc, options).edits;
  for (SamplerEdit& edit : edits) {
    const Sampler& sampler = doc.animations()[edit.animation].samplers[edit.sampler];
    if (edit.drop || edit.replace) continue;
    if (sampler.curve.path == Path::kRotation && edit.interpolation != Interpolation::kCubicSpline)
      edit.filter = MeshoptFilter::kQuaternion, edit.filter_bits = bits;
    if (sampler.curve.path == Path::kTranslation && exp_bits > 0)
      edit.filter = MeshoptFilter::kExponential, edit.filter_bits = exp_bits;
  }
  return edits;
}

// editedCurve is what a decoder yields: every filtered sampler's curve loaded from
// the written file equals it to the bit, compressed or not (a filtered view not worth
// its stream is written as its decoded values).
TEST(Compress, FilteredCurvesAreWhatTheLoaderDecodes) {
  Result<Document> doc = loadFile(kWalker);
  ASSERT_TRUE(doc.ok());
  for (int bits : {4, 8, 12, 16}) {
    SCOPED_TRACE("bits " + std::to_string(bits));
    const std::vector<SamplerEdit> edits = filteredEdits(doc.value(), bits, bits + 4);
    const Pair pair = saveBoth(doc.value(), edits);
    size_t filtered = 0, lossy = 0;
    for (const auto* files : {&pair.plain, &pair.compressed}) {
      const Document loaded = loadOutput(*files);
      for (const SamplerEdit& edit : edits) {
        if (edit.filter == MeshoptFilter::kNone) continue;
        const Sampler& sampler = doc->animations()[edit.animation].samplers[edit.sampler];
        const Curve expected = editedCurve(sampler, edit);
        const Curve& got = loaded.animations()[edit.animation].samplers[edit.sampler].curve;
        EXPECT_TRUE(sameBits(expected.values, got.values)) << edit.animation << "/" << edit.sampler;
        EXPECT_TRUE(sameBits(expected.times, got.times));
        SamplerEdit unfiltered = edit;
        unfiltered.filter = MeshoptFilter::kNone;
        lossy += !sameBits(editedCurve(sampler, unfiltered).values, expected.values);
        ++filtered;
      }
    }
    EXPECT_GT(filtered, 10u);
    if (bits < 16) {
      EXPECT_GT(lossy, 0u);
    }
    // The compressed file writes the QUATERNION and EXPONENTIAL views.
    const nlohmann::json j = glbJson(pair.compressed[0].bytes);
    std::set<std::string> filters;
    for (const auto& view : j["bufferViews"])
      if (view.contains("extensions")) filters.insert(view["extensions"]["EXT_meshopt_compression"].value("filter", "NONE"));
    EXPECT_TRUE(filters.count("QUATERNION"));
    EXPECT_TRUE(filters.count("EXPONENTIAL"));
  }
}

// The bad filters an edit can ask for are refused before anything is written.
TEST(Compress, FilterRules) {
  EXPECT_TRUE(checkMeshoptFilter(MeshoptFilter::kQuaternion, 12, Path::kRotation, Interpolation::kLinear).ok());
  EXPECT_EQ(checkMeshoptFilter(MeshoptFilter::kQuaternion, 3, Path::kRotation, Interpolation::kLinear).code(), StatusCode::kUsage);
  EXPECT_EQ(checkMeshoptFilter(MeshoptFilter::kQuaternion, 17, Path::kRotation, Interpolation::kLinear).code(), StatusCode::kUsage);
  EXPECT_EQ(checkMeshoptFilter(MeshoptFilter::kQuaternion, 12, Path::kTranslation, Interpolation::kLinear).code(), StatusCode::kUsage);
  EXPECT_NE(checkMeshoptFilter(MeshoptFilter::kQuaternion, 12, Path::kRotation, Interpolation::kCubicSpline).message().find("CUBICSPLINE"),
            std::string::npos);
  EXPECT_TRUE(checkMeshoptFilter(MeshoptFilter::kExponential, 24, Path::kScale, Interpolation::kCubicSpline).ok());
  EXPECT_EQ(checkMeshoptFilter(MeshoptFilter::kExponential, 0, Path::kScale, Interpolation::kLinear).code(), StatusCode::kUsage);
  Result<Document> doc = loadFile(kWalker);
  ASSERT_TRUE(doc.ok());
  std::vector<SamplerEdit> edits = filteredEdits(doc.value(), 12, 0);
  edits[0].filter = MeshoptFilter::kQuaternion;
  edits[0].filter_bits = 2;
  Result<std::vector<OutputFile>> files = saveMemory(doc.value(), edits, FileFormat::kGlb, "out.glb");
  ASSERT_FALSE(files.ok());
  EXPECT_EQ(files.status().code(), StatusCode::kOutputFailure);
  EXPECT_NE(files.status().message().find("not in 4..16"), std::string::npos) << files.status().message();
}

// The filter's values: unit quaternions within the filter's step, SHORT values.
TEST(Compress, QuaternionFilterValues) {
  // Two rotations: identity and 90 degrees about Z.
  const float q[8] = {0, 0, 0, 1, 0, 0, 0.70710678f, 0.70710678f};
  float out[8];
  meshoptFilterValues(q, 8, 4, MeshoptFilter::kQuaternion, 12, out);
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR(out[i], q[i], 1.0 / 2048) << i;
    EXPECT_EQ(out[i], storedValue(out[i], ComponentType::kShort)) << i;  // a SHORT value
  }
  meshoptFilterValues(q, 8, 4, MeshoptFilter::kQuaternion, 4, out);
  EXPECT_NEAR(out[6], q[6], 0.1);
  // EXPONENTIAL: one exponent an element (that of its largest component), so with 24
  // mantissa bits each component is within 2^-22 of its element's largest.
  const float t[6] = {0.5f, -3.25f, 1e-3f, 100.3f, 0.0f, -0.125f};
  float e[6];
  meshoptFilterValues(t, 6, 3, MeshoptFilter::kExponential, 24, e);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(e[i], t[i], (i < 3 ? 3.25 : 100.0) * std::ldexp(1.0, -22)) << i;
  EXPECT_EQ(e[1], t[1]);  // the largest of its element, exactly
  EXPECT_NE(e[2], t[2]);  // 1e-3 next to 3.25: rounded
  meshoptFilterValues(t, 6, 3, MeshoptFilter::kExponential, 8, e);
  EXPECT_NEAR(e[3], t[3], 100.0 / 128);
  EXPECT_NE(e[3], t[3]);
}

// The planner's prices: uniform times cost a few bytes a key, and a filtered view of
// one accessor is written in exactly the bytes meshoptValuesBytes gives.
TEST(Compress, PricesAreTheWrittenStreams) {
  std::vector<float> uniform(300), binary(300), jittered(300);
  for (size_t i = 0; i < uniform.size(); ++i) uniform[i] = float(i) / 30.0f;
  for (size_t i = 0; i < binary.size(); ++i) binary[i] = float(i) / 32.0f;
  for (size_t i = 0; i < jittered.size(); ++i) jittered[i] = float(i) / 30.0f + float((i * 7919) % 13) * 1e-4f;
  // The codec stores byte deltas: steps of 1/30 s (no short binary fraction) leave
  // the low mantissa bytes irregular, steps of 1/32 s do not.
  EXPECT_EQ(meshoptTimesBytes(uniform.data(), uniform.size()), 806u);
  EXPECT_EQ(meshoptTimesBytes(binary.data(), binary.size()), 244u);
  EXPECT_EQ(meshoptTimesBytes(jittered.data(), jittered.size()), 806u);  // no worse than 1/30 s steps already are
  EXPECT_LE(meshoptTimesBytes(jittered.data(), 3), 12u);  // never above the plain bytes
  Result<Document> doc = loadFile(kWalker);
  ASSERT_TRUE(doc.ok());
  std::vector<SamplerEdit> edits = filteredEdits(doc.value(), 12, 0);
  size_t chosen = edits.size();
  for (size_t e = 0; e < edits.size(); ++e) {
    if (edits[e].filter == MeshoptFilter::kQuaternion && chosen == edits.size()) chosen = e;
    else if (edits[e].filter == MeshoptFilter::kQuaternion) edits[e].filter = MeshoptFilter::kNone;
  }
  ASSERT_LT(chosen, edits.size());
  const SamplerEdit& edit = edits[chosen];
  const Sampler& sampler = doc->animations()[edit.animation].samplers[edit.sampler];
  const Curve kept = selectKeys(sampler.curve, edit.kept, edit.interpolation);
  const uint64_t price =
      meshoptValuesBytes(kept.values.data(), kept.values.size(), 4, ComponentType::kShort, MeshoptFilter::kQuaternion, 12);
  SaveOptions options;
  options.compress = true;
  Result<std::vector<OutputFile>> files = saveMemory(doc.value(), edits, FileFormat::kGlb, "out.glb", options);
  ASSERT_TRUE(files.ok());
  const nlohmann::json j = glbJson(files.value()[0].bytes);
  uint64_t written = 0;
  for (const auto& view : j["bufferViews"])
    if (view.contains("extensions") && view["extensions"]["EXT_meshopt_compression"].value("filter", "") == "QUATERNION")
      written = view["extensions"]["EXT_meshopt_compression"]["byteLength"].get<uint64_t>();
  if (written == 0) written = kept.keyCount() * 8;  // written plain: the price is the plain bytes
  EXPECT_EQ(price, written);
  EXPECT_LT(price, kept.keyCount() * 8);
}

// The Khronos glTF-Validator: no error in a compressed output that the input does not
// have, on walker and the shared files (copy --compress and optimize --compress).
TEST(Compress, ValidatorFindsNoNewError) {
  if (!animopt::testing::validatorAvailable()) GTEST_SKIP() << "glTF-Validator not installed (scripts/setup)";
  TempDir dir;
  for (const std::string& file : roundTripFiles()) {
    SCOPED_TRACE(file);
    Result<Document> doc = loadFile(file);
    ASSERT_TRUE(doc.ok());
    const nlohmann::json before = animopt::testing::validate(file);
    ASSERT_TRUE(before.is_object());
    const OptimizeResult optimized = optimizeDocument(doc.value(), {});
    for (const auto* edits : {&optimized.edits, static_cast<const std::vector<SamplerEdit>*>(nullptr)}) {
      const Pair pair = saveBoth(doc.value(), edits ? *edits : std::vector<SamplerEdit>());
      writeFile(dir.file("out.glb"), pair.compressed[0].bytes);
      const nlohmann::json after = animopt::testing::validate(dir.file("out.glb"));
      ASSERT_TRUE(after.is_object());
      ANIMOPT_EXPECT_NO_NEW_VALIDATOR_ERRORS(before, after);
    }
  }
}

// A corrupt stream in a compressed output is refused on load, naming the view.
TEST(Compress, CorruptStreamIsRefused) {
  Result<Document> doc = loadFile(kWalker);
  ASSERT_TRUE(doc.ok());
  const Pair pair = saveBoth(doc.value(), optimizeDocument(doc.value(), {}).edits);
  std::vector<uint8_t> bytes = pair.compressed[0].bytes;
  const nlohmann::json j = glbJson(bytes);
  const size_t bin = 20 + get32(bytes, 12) + 8;
  size_t corrupted = 0;
  for (size_t v = 0; v < j["bufferViews"].size(); ++v) {
    const auto& view = j["bufferViews"][v];
    if (!view.contains("extensions")) continue;
    const auto& e = view["extensions"]["EXT_meshopt_compression"];
    std::vector<uint8_t> broken = bytes;
    broken[bin + e["byteOffset"].get<size_t>()] ^= 0xff;  // the stream's header byte
    Result<Document> loaded = loadBytes(broken, "", "broken.glb");
    ASSERT_FALSE(loaded.ok()) << "view " << v;
    EXPECT_EQ(loaded.status().code(), StatusCode::kInvalidInput);
    EXPECT_NE(loaded.status().message().find("bufferView " + std::to_string(v) + " EXT_meshopt_compression"),
              std::string::npos)
        << loaded.status().message();
    ++corrupted;
  }
  EXPECT_GT(corrupted, 3u);
}

}  // namespace
}  // namespace animopt::gltf::testing
