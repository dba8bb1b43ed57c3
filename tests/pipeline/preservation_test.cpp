// What optimize and copy must not disturb, on every bundled sample and every file
// of ../shared/data (skipped when absent):
//   - copy: the same JSON (but the buffers' uri/byteLength) and every bufferView's bytes;
//   - optimize: every bufferView it does not own with the same bytes and alignment,
//     every accessor, mesh, skin, image, node, material, extension and extra the
//     same, every animation's names, extras, extensions and channel targets;
//   - determinism: the same input and options give the same bytes;
//   - idempotence: optimizing an output again at the same bound changes nothing.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "animopt/gltf/gltf_io.h"
#include "animopt/optimize.h"
#include "animopt/version.h"
#include "gltf/document_impl.h"

namespace fs = std::filesystem;
using animopt::OptimizeOptions;
using animopt::gltf::Document;
using animopt::gltf::FileFormat;
using animopt::gltf::Json;
using animopt::gltf::OutputFile;

namespace {

std::vector<std::string> testFiles() {
  std::vector<std::string> files;
  for (const std::string& dir : {std::string(ANIMOPT_SAMPLES_DIR), std::string(ANIMOPT_SHARED_DATA_DIR)}) {
    if (!fs::is_directory(dir)) continue;
    std::vector<std::string> here;
    for (const auto& entry : fs::directory_iterator(dir)) {
      const std::string ext = entry.path().extension().string();
      if (ext == ".glb" || ext == ".gltf") here.push_back(entry.path().string());
    }
    std::sort(here.begin(), here.end());
    files.insert(files.end(), here.begin(), here.end());
  }
  return files;
}

uint64_t fnv1a(const uint8_t* data, size_t size) {
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 1099511628211ull;
  return h;
}

const Json& arrayOf(const Json& root, const char* key) {
  static const Json empty = Json::array();
  auto it = root.find(key);
  return it != root.end() && it->is_array() ? *it : empty;
}

uint64_t field(const Json& object, const char* key) {
  auto it = object.find(key);
  return it != object.end() && it->is_number_unsigned() ? it->get<uint64_t>() : 0;
}

struct View {
  Json json;       // without buffer and byteOffset
  uint64_t hash = 0;
  uint64_t offset_mod4 = 0;
};

std::vector<View> views(const Document& doc) {
  std::vector<View> out;
  const Document::Impl& impl = doc.impl();
  for (const Json& view : arrayOf(impl.json, "bufferViews")) {
    View v;
    v.json = view;
    v.json.erase("buffer");
    v.json.erase("byteOffset");
    const std::vector<uint8_t> buffer = animopt::gltf::bufferBytes(impl, field(view, "buffer"));
    const uint64_t offset = field(view, "byteOffset"), length = field(view, "byteLength");
    EXPECT_LE(offset + length, buffer.size());
    if (offset + length <= buffer.size()) v.hash = fnv1a(buffer.data() + offset, length);
    v.offset_mod4 = offset % 4;
    out.push_back(std::move(v));
  }
  return out;
}

// A view as a comparable value: its JSON and its bytes' hash.
Json viewValue(const std::vector<View>& all, const Json& index) {
  if (!index.is_number_unsigned() || index.get<size_t>() >= all.size()) return Json("bad view index");
  const View& v = all[index.get<size_t>()];
  Json value = v.json;
  value["bytes"] = v.hash;
  return value;
}

// An accessor as a comparable value: its JSON with its bufferViews resolved.
Json accessorValue(const Json& root, const std::vector<View>& all, const Json& index) {
  const Json& accessors = arrayOf(root, "accessors");
  if (!index.is_number_unsigned() || index.get<size_t>() >= accessors.size()) return Json("bad accessor index");
  Json accessor = accessors[index.get<size_t>()];
  if (accessor.contains("bufferView")) accessor["bufferView"] = viewValue(all, accessor["bufferView"]);
  if (accessor.contains("sparse"))
    for (const char* part : {"indices", "values"})
      if (accessor["sparse"].contains(part) && accessor["sparse"][part].contains("bufferView"))
        accessor["sparse"][part]["bufferView"] = viewValue(all, accessor["sparse"][part]["bufferView"]);
  return accessor;
}

// The whole document but animations, buffers and asset.generator, with every
// accessor and bufferView reference replaced by what it points at: equal for two
// documents exactly when everything but the animations is the same.
Json resolvedWithoutAnimations(const Document& doc) {
  const Json& root = doc.impl().json;
  const std::vector<View> all = views(doc);
  Json out = root;
  for (const char* key : {"animations", "accessors", "bufferViews", "buffers"}) out.erase(key);
  if (out.contains("asset")) out["asset"].erase("generator");
  if (out.contains("meshes"))
    for (Json& mesh : out["meshes"])
      for (Json& primitive : mesh["primitives"]) {
        for (auto& [name, value] : primitive["attributes"].items()) value = accessorValue(root, all, value);
        if (primitive.contains("indices")) primitive["indices"] = accessorValue(root, all, primitive["indices"]);
        if (primitive.contains("targets"))
          for (Json& target : primitive["targets"])
            for (auto& [name, value] : target.items()) value = accessorValue(root, all, value);
        if (primitive.contains("extensions") && primitive["extensions"].contains("KHR_draco_mesh_compression")) {
          Json& draco = primitive["extensions"]["KHR_draco_mesh_compression"];
          draco["bufferView"] = viewValue(all, draco["bufferView"]);
        }
      }
  if (out.contains("skins"))
    for (Json& skin : out["skins"])
      if (skin.contains("inverseBindMatrices"))
        skin["inverseBindMatrices"] = accessorValue(root, all, skin["inverseBindMatrices"]);
  if (out.contains("images"))
    for (Json& image : out["images"])
      if (image.contains("bufferView")) image["bufferView"] = viewValue(all, image["bufferView"]);
  return out;
}

// An animation's JSON but its samplers' accessors and interpolation.
Json animationShape(const Json& animation) {
  Json out = animation;
  for (Json& sampler : out["samplers"]) {
    sampler.erase("input");
    sampler.erase("output");
    sampler.erase("interpolation");
  }
  return out;
}

// Accessors the simplifiable samplers use, and nothing else: what optimize owns.
std::vector<uint8_t> ownedAccessors(const Document& doc) {
  const Json& root = doc.impl().json;
  std::vector<uint8_t> owned(arrayOf(root, "accessors").size(), 0);
  for (const auto& animation : doc.animations())
    for (const auto& sampler : animation.samplers)
      if (sampler.simplifiable) owned[sampler.input_accessor] = owned[sampler.output_accessor] = 1;
  for (const auto& animation : doc.animations())
    for (const auto& sampler : animation.samplers)
      if (!sampler.simplifiable) owned[sampler.input_accessor] = owned[sampler.output_accessor] = 0;
  auto unown = [&](const Json& index) {
    if (index.is_number_unsigned() && index.get<size_t>() < owned.size()) owned[index.get<size_t>()] = 0;
  };
  for (const Json& mesh : arrayOf(root, "meshes"))
    for (const Json& primitive : arrayOf(mesh, "primitives")) {
      for (auto& [name, value] : primitive["attributes"].items()) unown(value);
      if (primitive.contains("indices")) unown(primitive["indices"]);
      for (const Json& target : arrayOf(primitive, "targets"))
        for (auto& [name, value] : target.items()) unown(value);
    }
  for (const Json& skin : arrayOf(root, "skins"))
    if (skin.contains("inverseBindMatrices")) unown(skin["inverseBindMatrices"]);
  return owned;
}

// Every bufferView that anything but the owned accessors references (or nothing
// references) must come out with the same JSON, bytes and offset modulo 4.
void expectUnownedViewsKept(const Document& in, const Document& out) {
  const Json& root = in.impl().json;
  const std::vector<uint8_t> owned = ownedAccessors(in);
  const std::vector<View> before = views(in), after = views(out);
  std::vector<int> owned_only(before.size(), -1);  // -1 unreferenced, 1 owned only, 0 needed elsewhere
  const Json& accessors = arrayOf(root, "accessors");
  for (size_t a = 0; a < accessors.size(); ++a) {
    std::vector<Json> refs;
    if (accessors[a].contains("bufferView")) refs.push_back(accessors[a]["bufferView"]);
    if (accessors[a].contains("sparse"))
      for (const char* part : {"indices", "values"}) refs.push_back(accessors[a]["sparse"][part]["bufferView"]);
    for (const Json& ref : refs) {
      const size_t v = ref.get<size_t>();
      owned_only[v] = (owned[a] && owned_only[v] != 0) ? 1 : 0;
    }
  }
  std::multimap<uint64_t, size_t> by_hash;
  for (size_t v = 0; v < after.size(); ++v) by_hash.emplace(after[v].hash, v);
  std::vector<uint8_t> taken(after.size(), 0);
  size_t checked = 0;
  for (size_t v = 0; v < before.size(); ++v) {
    if (owned_only[v] == 1) continue;
    ++checked;
    bool found = false;
    auto [first, last] = by_hash.equal_range(before[v].hash);
    for (auto it = first; it != last && !found; ++it) {
      const View& candidate = after[it->second];
      if (taken[it->second] || candidate.json != before[v].json || candidate.offset_mod4 != before[v].offset_mod4) continue;
      taken[it->second] = 1;
      found = true;
    }
    EXPECT_TRUE(found) << "bufferView " << v << " (" << before[v].json.dump() << ") lost or changed";
  }
  if (!arrayOf(root, "meshes").empty()) {
    EXPECT_GT(checked, 0u) << "nothing to check";
  }
}

void expectAnimationsShapeKept(const Document& in, const Document& out, bool dropped_allowed) {
  const Json& a = arrayOf(in.impl().json, "animations");
  const Json& b = arrayOf(out.impl().json, "animations");
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    if (!dropped_allowed) {
      EXPECT_EQ(animationShape(a[i]), animationShape(b[i])) << "animation " << i;
      continue;
    }
    // Dropped channels go with their samplers: what stays is unchanged but for indices.
    Json x = animationShape(a[i]), y = animationShape(b[i]);
    for (const char* key : {"channels", "samplers"}) {
      x.erase(key);
      y.erase(key);
    }
    EXPECT_EQ(x, y) << "animation " << i;
    for (const Json& channel : b[i]["channels"]) {
      const bool present = std::any_of(a[i]["channels"].begin(), a[i]["channels"].end(), [&](const Json& c) {
        Json p = c, q = channel;
        p.erase("sampler");
        q.erase("sampler");
        return p == q;
      });
      EXPECT_TRUE(present) << "animation " << i << ": channel " << channel.dump() << " is new";
    }
  }
}

animopt::Result<Document> reload(const std::vector<OutputFile>& files, const fs::path& dir) {
  fs::create_directories(dir);
  for (const OutputFile& file : files) {
    std::ofstream out(dir / file.name, std::ios::binary);
    out.write(reinterpret_cast<const char*>(file.bytes.data()), std::streamsize(file.bytes.size()));
  }
  return animopt::gltf::loadFile((dir / files[0].name).string());
}

class Preservation : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("animopt_preservation_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(Preservation, CopyKeepsTheJsonAndEveryByte) {
  const std::vector<std::string> files = testFiles();
  ASSERT_GE(files.size(), 2u);  // the samples at least
  int n = 0;
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    auto in = animopt::gltf::loadFile(path);
    ASSERT_TRUE(in.ok()) << in.status().message();
    for (const FileFormat format : {FileFormat::kGlb, FileFormat::kGltf}) {
      const std::string name = format == FileFormat::kGlb ? "copy.glb" : "copy.gltf";
      auto files_out = animopt::gltf::saveMemory(in.value(), {}, format, name);
      ASSERT_TRUE(files_out.ok()) << files_out.status().message();
      auto out = reload(files_out.value(), dir_ / std::to_string(n++));
      ASSERT_TRUE(out.ok()) << out.status().message();
      // The JSON: identical but for the buffers (one, in the new place).
      Json a = in->impl().json, b = out->impl().json;
      const bool several = arrayOf(a, "buffers").size() > 1;
      for (Json* j : {&a, &b}) {
        j->erase("buffers");
        if (several && j->contains("bufferViews"))
          for (Json& view : (*j)["bufferViews"]) {
            view.erase("buffer");
            view.erase("byteOffset");
          }
      }
      EXPECT_EQ(a, b);
      // Every buffer byte: a single buffer comes out whole, byte for byte.
      if (!several && !in->impl().buffers.empty() && !in->impl().compact_buffers) {
        ASSERT_EQ(out->impl().buffers.size(), 1u);
        EXPECT_TRUE(animopt::gltf::bufferBytes(out->impl(), 0) == animopt::gltf::bufferBytes(in->impl(), 0));
      }
      const std::vector<View> before = views(in.value()), after = views(out.value());
      ASSERT_EQ(before.size(), after.size());
      for (size_t v = 0; v < before.size(); ++v) {
        EXPECT_EQ(before[v].hash, after[v].hash) << "bufferView " << v;
        EXPECT_EQ(before[v].offset_mod4, after[v].offset_mod4) << "bufferView " << v;
      }
    }
  }
}

TEST_F(Preservation, OptimizeKeepsWhatItDoesNotOwn) {
  int n = 0;
  for (const std::string& path : testFiles()) {
    SCOPED_TRACE(path);
    auto in = animopt::gltf::loadFile(path);
    ASSERT_TRUE(in.ok()) << in.status().message();
    for (const bool drop : {false, true}) {
      SCOPED_TRACE(drop ? "--drop-rest-channels" : "defaults");
      OptimizeOptions options;
      options.drop_rest_channels = drop;
      const animopt::OptimizeResult result = animopt::optimizeDocument(in.value(), options);
      auto files_out = animopt::gltf::saveMemory(in.value(), result.edits, FileFormat::kGlb, "out.glb",
                                                 {animopt::optimizeGenerator(options)});
      ASSERT_TRUE(files_out.ok()) << files_out.status().message();
      auto out = reload(files_out.value(), dir_ / std::to_string(n++));
      ASSERT_TRUE(out.ok()) << out.status().message();
      EXPECT_EQ(resolvedWithoutAnimations(in.value()), resolvedWithoutAnimations(out.value()));
      expectUnownedViewsKept(in.value(), out.value());
      expectAnimationsShapeKept(in.value(), out.value(), drop);
      EXPECT_EQ(out->generator(), animopt::optimizeGenerator(options));
    }
  }
}

// Fresh runs give the same bytes, whatever the thread count (1, 2, 5, one per core).
TEST_F(Preservation, SameInputSameBytesForEveryThreadCount) {
  for (const std::string& path : testFiles()) {
    SCOPED_TRACE(path);
    auto in = animopt::gltf::loadFile(path);
    ASSERT_TRUE(in.ok()) << in.status().message();
    std::vector<uint8_t> first;
    std::string first_report;
    for (int threads : {1, 2, 5, 0}) {
      auto again = animopt::gltf::loadFile(path);  // a fresh load: nothing cached
      ASSERT_TRUE(again.ok());
      OptimizeOptions options;
      options.threads = threads;
      animopt::OptimizeResult result = animopt::optimizeDocument(again.value(), options);
      auto files_out = animopt::gltf::saveMemory(again.value(), result.edits, FileFormat::kGlb, "out.glb");
      ASSERT_TRUE(files_out.ok());
      // The report too, but for its clocks.
      result.report.seconds = result.report.simplify_seconds = result.report.verify_seconds =
          result.report.verify_cpu_seconds = 0;
      const std::string report = animopt::reportJson(result.report);
      if (threads == 1) {
        first = files_out.value()[0].bytes;
        first_report = report;
      } else {
        EXPECT_TRUE(first == files_out.value()[0].bytes) << "threads " << threads << ": the bytes differ";
        EXPECT_EQ(first_report, report) << "threads " << threads;
      }
    }
  }
}

// Optimizing an output again at the same bound: no edit, the same bytes; at another
// bound (or with reoptimize) it is simplified again against itself.
TEST_F(Preservation, OptimizingAnOutputAgainChangesNothing) {
  OptimizeOptions world;
  OptimizeOptions per_channel;
  per_channel.world_bound = false;
  per_channel.rotation_tolerance_deg = 0.1;
  OptimizeOptions dropping;
  dropping.drop_rest_channels = true;
  for (const std::string& path : testFiles()) {
    SCOPED_TRACE(path);
    auto in = animopt::gltf::loadFile(path);
    ASSERT_TRUE(in.ok()) << in.status().message();
    for (const OptimizeOptions* options : {&world, &per_channel, &dropping}) {
      const std::string generator = animopt::optimizeGenerator(*options);
      SCOPED_TRACE(generator);
      const animopt::OptimizeResult first = animopt::optimizeDocument(in.value(), *options);
      EXPECT_FALSE(first.report.already_optimized);
      // What the CLI writes: without drop-rest-channels where nothing was dropped.
      EXPECT_EQ(first.generator, first.report.channels_dropped > 0 || !options->drop_rest_channels
                                     ? generator
                                     : animopt::optimizeGenerator(world));
      auto once = animopt::gltf::saveMemory(in.value(), first.edits, FileFormat::kGlb, "out.glb", {first.generator});
      ASSERT_TRUE(once.ok());
      const std::vector<uint8_t>& bytes = once.value()[0].bytes;
      auto output = animopt::gltf::loadMemory(bytes.data(), bytes.size(), "", "out.glb");
      ASSERT_TRUE(output.ok()) << output.status().message();
      const animopt::OptimizeResult second = animopt::optimizeDocument(output.value(), *options);
      EXPECT_TRUE(second.report.already_optimized);
      EXPECT_TRUE(second.edits.empty());
      EXPECT_EQ(second.report.keys_after, second.report.keys_before);
      EXPECT_EQ(second.report.keys_before, first.report.keys_after);
      EXPECT_EQ(second.generator, first.generator);
      auto twice = animopt::gltf::saveMemory(output.value(), second.edits, FileFormat::kGlb, "out.glb", {second.generator});
      ASSERT_TRUE(twice.ok());
      EXPECT_TRUE(twice.value()[0].bytes == bytes) << "the second pass changed the file";

      // Forced, it is simplified again, against itself; never more keys.
      OptimizeOptions forced = *options;
      forced.reoptimize = true;
      const animopt::OptimizeResult third = animopt::optimizeDocument(output.value(), forced);
      EXPECT_FALSE(third.report.already_optimized);
      EXPECT_LE(third.report.keys_after, first.report.keys_after);
      // Another bound is another job.
      OptimizeOptions looser = *options;
      looser.max_error.value *= 2;
      looser.rotation_tolerance_deg *= 2;
      EXPECT_FALSE(animopt::optimizeDocument(output.value(), looser).report.already_optimized);
      // Dropping rest channels or not, the budget is spent.
      OptimizeOptions toggled = *options;
      toggled.drop_rest_channels = !toggled.drop_rest_channels;
      EXPECT_TRUE(animopt::optimizeDocument(output.value(), toggled).report.already_optimized);
    }
  }
}

TEST(Generator, NamesTheVersionAndTheBound) {
  OptimizeOptions options;
  EXPECT_EQ(animopt::optimizeGenerator(options), std::string("animopt ") + animopt::kVersion +
                                                     " (max-error 0.1%)");
  options.max_error = {0.002, false};
  options.joint_bounds.push_back({"Hand*", {0.05, true}});
  options.drop_rest_channels = true;
  EXPECT_EQ(animopt::boundSpec(options), "max-error 0.002, joint-error Hand*=0.05%, drop-rest-channels");
  options.shell_distance = {0.02, false};
  EXPECT_EQ(animopt::boundSpec(options),
            "max-error 0.002, shell-distance 0.02, joint-error Hand*=0.05%, drop-rest-channels");
  options.world_bound = false;
  EXPECT_EQ(animopt::boundSpec(options),
            "rotation 0.05deg, translation 0.01%, scale 0.01%, weights 0.001, drop-rest-channels");
}

TEST(Generator, VersionMatchesTheProject) {
  std::ifstream cmake(std::string(ANIMOPT_SOURCE_DIR) + "/CMakeLists.txt");
  std::string text((std::istreambuf_iterator<char>(cmake)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find(std::string("VERSION ") + animopt::kVersion + " LANGUAGES"), std::string::npos);
}

}  // namespace
