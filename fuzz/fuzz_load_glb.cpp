// fuzz_load_glb: the input becomes a .glb, in one of four ways chosen by its first byte
// (low 2 bits), so that the fuzzer reaches the BIN chunk and the accessor decoding and
// not only the container checks:
//   0  the remaining bytes are the whole file, as they are;
//   1  u16 L, then L bytes of JSON, the rest is the BIN chunk; header and chunk
//      lengths are made consistent (flags may break padding or drop the BIN chunk);
//   2  a template document (one animation, one sampler; path, interpolation, output
//      component type, count, stride, sparse from the next bytes) whose BIN chunk is the
//      remaining bytes (optionally with key times made increasing);
//   3  the same with the output bufferView compressed by EXT_meshopt_compression
//      (filter NONE, QUATERNION or EXPONENTIAL); the rest is the compressed stream.
// Loading must never crash, hang or leak. Each input is also written to a file and
// loaded with loadFile (the path that leaves large buffers in their files), which
// must agree with loadMemory: see checkFileLoad.
#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "animopt/gltf/gltf_io.h"
#include "fuzz_common.h"
#include "glb_builder.h"

namespace {

using Json = nlohmann::json;
using animopt::fuzz::Bytes;

constexpr int kComponent[5] = {5126, 5120, 5121, 5122, 5123};  // float, byte, ubyte, short, ushort
constexpr int kComponentSize[5] = {4, 1, 1, 2, 2};
const char* const kPath[4] = {"translation", "rotation", "scale", "weights"};
const char* const kInterp[3] = {"LINEAR", "STEP", "CUBICSPLINE"};

size_t align4(size_t n) { return (n + 3) & ~size_t(3); }

void putFloat(std::vector<uint8_t>* bin, size_t at, float f) {
  if (bin->size() < at + 4) bin->resize(at + 4, 0);
  std::memcpy(bin->data() + at, &f, 4);
}

// The common skeleton of a template document: scene, one node (with a morphed mesh for
// weights), one animation with sampler 0 on input accessor 0 and output accessor 1.
Json skeletonJson(int path, uint32_t morph_targets, int position_accessor) {
  Json doc = {{"asset", {{"version", "2.0"}}}, {"scene", 0}, {"scenes", Json::array({{{"nodes", {0}}}})}};
  Json node = {{"name", "n0"}};
  if (path == 3) {
    node["mesh"] = 0;
    Json targets = Json::array();
    for (uint32_t t = 0; t < morph_targets; ++t) targets.push_back({{"POSITION", position_accessor}});
    Json primitive = Json::object();
    primitive["attributes"] = {{"POSITION", position_accessor}};
    primitive["targets"] = targets;
    Json mesh = Json::object();
    mesh["primitives"] = Json::array({primitive});
    doc["meshes"] = Json::array({mesh});
  }
  doc["nodes"] = Json::array({node});
  return doc;
}

// A template document: its JSON (buffer 0 without a uri, the BIN) and BIN bytes.
struct Template {
  Json doc;
  std::vector<uint8_t> bin;
};

Template templateDocument(Bytes& in, bool meshopt) {
  const uint8_t shape = in.u8(), flags = in.u8(), sizes = in.u8();
  const uint32_t count = 1 + in.u8() % 40;
  int path = shape % 4;
  const int interp = (shape >> 2) % 3;
  int comp = (shape >> 4) % 5;
  const uint32_t morph_targets = 1 + (sizes & 3);
  const bool fix_times = !(flags & 1), use_stride = flags & 2, sparse = flags & 4, pad_bin = !(flags & 8),
             minmax = flags & 16;

  int filter = 0;  // meshopt: 0 NONE, 1 QUATERNION, 2 EXPONENTIAL
  if (meshopt) {
    filter = (flags >> 5) % 3;
    if (filter == 1) {
      path = 1;
      comp = 3;  // normalized short, stride 8
    } else if (filter == 2) {
      comp = 0;
      if (path == 1) path = 0;
    }
  }
  const uint32_t dim = path == 1 ? 4 : path == 3 ? morph_targets : 3;
  const size_t elements = size_t(count) * (interp == 2 ? 3 : 1);  // keys (x3 with tangents)
  const size_t comps_per_element = path == 3 ? 1 : dim;  // weights: SCALAR, count * targets
  const size_t output_count = path == 3 ? elements * dim : elements;
  const size_t element_size = comps_per_element * size_t(kComponentSize[comp]);
  size_t stride = use_stride ? align4(element_size) + 4 * (1 + (sizes >> 2) % 3) : 0;
  if (meshopt) stride = filter == 1 ? 8 : align4(element_size);
  const char* type = path == 3 ? "SCALAR" : dim == 4 ? "VEC4" : "VEC3";

  std::vector<uint8_t> bin;
  const size_t times_bytes = size_t(count) * 4;
  Json views = Json::array(), accessors = Json::array();
  // 0: times.
  views.push_back({{"buffer", 0}, {"byteOffset", 0}, {"byteLength", times_bytes}});
  Json input = {{"bufferView", 0}, {"componentType", 5126}, {"count", count}, {"type", "SCALAR"}};
  if (minmax) {
    input["min"] = {0.0};
    input["max"] = {double(count - 1) / 30.0};
  }
  accessors.push_back(input);

  const size_t out_offset = align4(times_bytes);
  const size_t out_bytes = stride ? stride * (output_count - 1) + element_size : output_count * element_size;
  std::vector<uint8_t> rest(in.rest(), in.rest() + in.remaining());
  Json output = {{"componentType", kComponent[comp]}, {"count", output_count}, {"type", type}};
  if (comp != 0) output["normalized"] = true;
  Json buffers = Json::array();
  if (!meshopt) {
    bin = rest;
    if (pad_bin && bin.size() < out_offset + out_bytes) bin.resize(out_offset + out_bytes, 0);
    Json view = {{"buffer", 0}, {"byteOffset", out_offset}, {"byteLength", out_bytes}};
    if (stride) view["byteStride"] = stride;
    views.push_back(view);
    output["bufferView"] = 1;
  } else {
    // Times stay plain in BIN, then the compressed stream; the decoded view is in a
    // fallback buffer 1 (no data in the file).
    bin.resize(out_offset, 0);
    bin.insert(bin.end(), rest.begin(), rest.end());
    const size_t decoded = stride * output_count;
    Json extension = {{"buffer", 0},         {"byteOffset", out_offset}, {"byteLength", rest.size()},
                      {"byteStride", stride}, {"count", output_count},   {"mode", "ATTRIBUTES"}};
    if (filter == 1) extension["filter"] = "QUATERNION";
    if (filter == 2) extension["filter"] = "EXPONENTIAL";
    views.push_back({{"buffer", 1},
                     {"byteLength", decoded},
                     {"byteStride", stride},
                     {"extensions", {{"EXT_meshopt_compression", extension}}}});
    output["bufferView"] = 1;
    buffers.push_back({{"byteLength", 0}});  // fixed below
    buffers.push_back({{"byteLength", decoded}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}});
  }
  if (sparse) {
    const uint32_t sparse_count = 1 + uint32_t(sizes >> 4) % uint32_t(output_count);
    const int index_comp = (sizes >> 6) % 3;  // ubyte, ushort, uint
    const size_t index_size = index_comp == 0 ? 1 : index_comp == 1 ? 2 : 4;
    const size_t at = align4(bin.size());
    bin.resize(at, 0);
    for (uint32_t i = 0; i < sparse_count; ++i) {
      const uint32_t index = i * uint32_t(output_count) / sparse_count;
      for (size_t b = 0; b < index_size; ++b) bin.push_back(uint8_t(index >> (8 * b)));
    }
    const size_t values_at = align4(bin.size());
    bin.resize(values_at, 0);
    for (size_t i = 0; i < sparse_count * element_size; ++i) bin.push_back(uint8_t(rest.empty() ? i : rest[i % rest.size()]));
    views.push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", sparse_count * index_size}});
    views.push_back({{"buffer", 0}, {"byteOffset", values_at}, {"byteLength", sparse_count * element_size}});
    output["sparse"] = {{"count", sparse_count},
                        {"indices", {{"bufferView", views.size() - 2}, {"componentType", index_comp == 0 ? 5121 : index_comp == 1 ? 5123 : 5125}}},
                        {"values", {{"bufferView", views.size() - 1}}}};
  }
  accessors.push_back(output);
  int position_accessor = -1;
  if (path == 3) {
    const size_t at = align4(bin.size());
    bin.resize(at, 0);
    for (int v = 0; v < 3; ++v)
      for (int c = 0; c < 3; ++c) putFloat(&bin, bin.size(), v == c ? 1.0f : 0.0f);
    views.push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", 36}});
    position_accessor = int(accessors.size());
    accessors.push_back({{"bufferView", views.size() - 1},
                         {"componentType", 5126},
                         {"count", 3},
                         {"type", "VEC3"},
                         {"min", {0, 0, 0}},
                         {"max", {1, 1, 1}}});
  }
  if (fix_times)
    for (uint32_t k = 0; k < count; ++k) putFloat(&bin, size_t(k) * 4, float(k) / 30.0f);
  if (bin.size() < times_bytes) bin.resize(times_bytes, 0);

  Json doc = skeletonJson(path, morph_targets, position_accessor);
  doc["animations"] = Json::array(
      {{{"channels", Json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", kPath[path]}}}}})},
        {"samplers", Json::array({{{"input", 0}, {"output", 1}, {"interpolation", kInterp[interp]}}})}}});
  doc["accessors"] = accessors;
  doc["bufferViews"] = views;
  if (meshopt) {
    buffers[0]["byteLength"] = bin.size();
    doc["extensionsUsed"] = {"EXT_meshopt_compression"};
    doc["extensionsRequired"] = {"EXT_meshopt_compression"};
  } else {
    buffers.push_back({{"byteLength", bin.size()}});
  }
  doc["buffers"] = buffers;
  return Template{std::move(doc), std::move(bin)};
}

// A private folder for the files that loadFile reads (made once a process, removed
// at exit; nothing else in it, so that no uri resolves to a file the input did not
// bring).
const std::string& scratchDir() {
  static const std::string dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/animopt-fuzz-XXXXXX";
    if (!mkdtemp(pattern.data())) animopt::fuzz::finding("mkdtemp failed");
    // (The exit handler runs after this string is destroyed: it reads its own copy.)
    static char made[4096];
    std::snprintf(made, sizeof(made), "%s", pattern.c_str());
    std::atexit([] {
      char path[4200];
      for (const char* name : {"in.glb", "in.gltf", "in.bin"}) {
        std::snprintf(path, sizeof(path), "%s/%s", made, name);
        std::remove(path);
      }
      std::remove(made);
    });
    return pattern;
  }();
  return dir;
}

void writeBytes(const std::string& path, const uint8_t* data, size_t size) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || (size > 0 && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0)
    animopt::fuzz::finding("cannot write the scratch file");
}

// The curves of two loads of one document hold the same keys, bit for bit.
bool sameCurves(const animopt::gltf::Document& a, const animopt::gltf::Document& b) {
  if (a.animations().size() != b.animations().size()) return false;
  for (size_t i = 0; i < a.animations().size(); ++i) {
    const auto& x = a.animations()[i].samplers;
    const auto& y = b.animations()[i].samplers;
    if (x.size() != y.size()) return false;
    for (size_t s = 0; s < x.size(); ++s) {
      const animopt::Curve& c = x[s].curve;
      const animopt::Curve& d = y[s].curve;
      if (c.dimension != d.dimension || c.interpolation != d.interpolation || c.times.size() != d.times.size() ||
          c.values.size() != d.values.size())
        return false;
      if (!c.times.empty() && std::memcmp(&c.times[0], &d.times[0], c.times.size() * sizeof(float)) != 0) return false;
      if (!c.values.empty() && std::memcmp(c.values.data(), d.values.data(), c.values.size() * sizeof(float)) != 0)
        return false;
    }
  }
  return true;
}

// loadFile, which leaves large buffers in their files and decodes the curves from
// there, against loadMemory of the same bytes: both load or both refuse, the same
// curves, and the same copy (saveMemory with no edits reads those buffers again).
// `external`: the same document as .gltf + .bin (template documents only).
void checkFileLoad(const std::vector<uint8_t>& file, const animopt::Result<animopt::gltf::Document>& memory,
                   const Template* external) {
  using namespace animopt;
  const std::string glb = scratchDir() + "/in.glb";
  writeBytes(glb, file.data(), file.size());
  {
    Result<gltf::Document> loaded = gltf::loadFile(glb, fuzz::fuzzLoadOptions());
    if (loaded.ok() != memory.ok()) fuzz::finding("loadFile and loadMemory disagree on a .glb");
    if (loaded.ok()) {
      if (!sameCurves(memory.value(), loaded.value())) fuzz::finding("loadFile decoded other curves than loadMemory");
      auto a = gltf::saveMemory(memory.value(), {}, gltf::FileFormat::kGlb, "out.glb");
      auto b = gltf::saveMemory(loaded.value(), {}, gltf::FileFormat::kGlb, "out.glb");
      if (a.ok() != b.ok()) fuzz::finding("the copy of a loadFile document and of a loadMemory one disagree");
      if (a.ok() && (a->size() != b->size() || a.value()[0].bytes != b.value()[0].bytes))
        fuzz::finding("the copy of a loadFile document differs from that of loadMemory");
    }
  }
  if (external == nullptr) return;
  Json doc = external->doc;
  if (!doc["buffers"].is_array() || doc["buffers"].empty()) return;
  doc["buffers"][0]["uri"] = "in.bin";
  writeBytes(scratchDir() + "/in.bin", external->bin.data(), external->bin.size());
  const std::string json = doc.dump();
  const std::string gltf_path = scratchDir() + "/in.gltf";
  writeBytes(gltf_path, reinterpret_cast<const uint8_t*>(json.data()), json.size());
  Result<gltf::Document> loaded = gltf::loadFile(gltf_path, fuzz::fuzzLoadOptions());
  if (loaded.ok() != memory.ok()) fuzz::finding("loadFile of .gltf + .bin and loadMemory of the .glb disagree");
  if (loaded.ok() && !sameCurves(memory.value(), loaded.value()))
    fuzz::finding("loadFile of .gltf + .bin decoded other curves than the .glb");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace animopt;
  if (size == 0) return 0;
  Bytes in(data, size);
  const uint8_t mode = in.u8();
  std::vector<uint8_t> file;
  Template made;
  bool templated = false;
  switch (mode & 3) {
    case 0:
      file.assign(in.rest(), in.rest() + in.remaining());
      break;
    case 1: {
      size_t length = in.u16();
      if (length > in.remaining()) length = in.remaining();
      const std::string json(reinterpret_cast<const char*>(in.rest()), length);
      in.skip(length);
      const std::vector<uint8_t> bin(in.rest(), in.rest() + in.remaining());
      file = fuzz::makeGlb(json, bin, !(mode & 4), mode & 8);
      if ((mode & 16) && file.size() >= 12) file[8] ^= uint8_t(mode >> 5);  // total length slightly off
      break;
    }
    case 2:
    case 3:
      made = templateDocument(in, (mode & 3) == 3);
      file = fuzz::makeGlb(made.doc.dump(), made.bin);
      templated = true;
      break;
  }
  if (file.empty()) return 0;
  Result<gltf::Document> doc = gltf::loadMemory(file.data(), file.size(), "", "fuzz.glb", fuzz::fuzzLoadOptions());
  fuzz::verbose(doc);
  // (meshopt templates keep their decoded buffer in memory either way: not the
  // .gltf + .bin comparison, whose second buffer has no uri.)
  checkFileLoad(file, doc, templated && (mode & 3) == 2 ? &made : nullptr);
  if (doc.ok()) {
    size_t keys = 0;
    for (const gltf::Animation& a : doc->animations())
      for (const gltf::Sampler& s : a.samplers) keys += s.curve.keyCount() + s.curve.values.size();
    (void)doc->referenceSize();
    (void)keys;
  }
  return 0;
}
