// Test helper: builds small glTF documents in memory (nlohmann::ordered_json plus
// one binary buffer) so that a test can break exactly one field, then load or save
// them through the public API. Also file and byte helpers shared by the gltf tests.
#pragma once

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "animopt/gltf/gltf_io.h"
#include "gltf/accessor.h"
#include "gltf/document_impl.h"
#include "gltf/json_util.h"

namespace animopt::gltf::testing {

using OJson = nlohmann::ordered_json;

constexpr int kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123, kUnsignedInt = 5125,
              kFloat = 5126;

inline std::string base64(const std::vector<uint8_t>& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t b0 = bytes[i], b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0, b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0;
    const uint32_t triple = (b0 << 16) | (b1 << 8) | b2;
    out += kAlphabet[(triple >> 18) & 63];
    out += kAlphabet[(triple >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(triple >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[triple & 63] : '=';
  }
  return out;
}

inline void put32(std::vector<uint8_t>* out, uint32_t v) {
  const uint8_t* b = reinterpret_cast<const uint8_t*>(&v);
  out->insert(out->end(), b, b + 4);
}

inline uint32_t get32(const std::vector<uint8_t>& bytes, size_t at) {
  uint32_t v;
  std::memcpy(&v, bytes.data() + at, 4);
  return v;
}

inline void set32(std::vector<uint8_t>* bytes, size_t at, uint32_t v) { std::memcpy(bytes->data() + at, &v, 4); }

// A GLB container: 12-byte header, JSON chunk (space-padded), BIN chunk (zero-padded,
// omitted when bin is empty). `pad = false` writes the chunks unpadded.
inline std::vector<uint8_t> glbContainer(const std::string& json_text, const std::vector<uint8_t>& bin,
                                         bool pad = true) {
  std::string text = json_text;
  if (pad)
    while (text.size() % 4) text += ' ';
  std::vector<uint8_t> chunk = bin;
  if (pad)
    while (chunk.size() % 4) chunk.push_back(0);
  std::vector<uint8_t> out;
  put32(&out, 0x46546C67);
  put32(&out, 2);
  put32(&out, uint32_t(12 + 8 + text.size() + (chunk.empty() ? 0 : 8 + chunk.size())));
  put32(&out, uint32_t(text.size()));
  put32(&out, 0x4E4F534A);
  out.insert(out.end(), text.begin(), text.end());
  if (!chunk.empty()) {
    put32(&out, uint32_t(chunk.size()));
    put32(&out, 0x004E4942);
    out.insert(out.end(), chunk.begin(), chunk.end());
  }
  return out;
}

template <class T>
std::vector<uint8_t> toBytes(const std::vector<T>& values) {
  std::vector<uint8_t> bytes(values.size() * sizeof(T));
  if (!bytes.empty()) std::memcpy(bytes.data(), values.data(), bytes.size());
  return bytes;
}

// A glTF document under construction: `json` without "buffers" plus the bytes of
// its one buffer. Every add* call returns the new element's index.
struct GltfBuilder {
  OJson json;
  std::vector<uint8_t> bin;

  GltfBuilder() { json["asset"] = {{"version", "2.0"}, {"generator", "animopt tests"}}; }

  int push(const char* key, OJson value) {
    OJson& array = json[key];
    if (!array.is_array()) array = OJson::array();
    array.push_back(std::move(value));
    return int(array.size() - 1);
  }

  // Appends bytes at a multiple of 4 and returns a bufferView over them.
  int addView(const std::vector<uint8_t>& bytes, int byte_stride = 0) {
    while (bin.size() % 4) bin.push_back(0);
    OJson view = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes.size()}};
    if (byte_stride) view["byteStride"] = byte_stride;
    bin.insert(bin.end(), bytes.begin(), bytes.end());
    return push("bufferViews", std::move(view));
  }

  int addAccessor(int view, int component_type, const char* type, uint64_t count, bool normalized = false) {
    OJson accessor = OJson::object();
    if (view >= 0) accessor["bufferView"] = view;
    accessor["componentType"] = component_type;
    if (normalized) accessor["normalized"] = true;
    accessor["count"] = count;
    accessor["type"] = type;
    return push("accessors", std::move(accessor));
  }

  // Float data in its own bufferView; SCALAR accessors (times) get min/max.
  int addFloats(const std::vector<float>& values, const char* type) {
    const uint32_t components = componentCount(type);
    const int accessor = addAccessor(addView(toBytes(values)), kFloat, type, values.size() / components);
    if (components == 1 && !values.empty()) {
      json["accessors"][size_t(accessor)]["min"] = {values.front()};
      json["accessors"][size_t(accessor)]["max"] = {values.back()};
    }
    return accessor;
  }

  // Normalized integer data (int8_t, uint8_t, int16_t or uint16_t) in its own bufferView.
  template <class T>
  int addNormalized(const std::vector<T>& values, int component_type, const char* type) {
    return addAccessor(addView(toBytes(values)), component_type, type, values.size() / componentCount(type), true);
  }

  // `joint_count` identity MAT4 inverse bind matrices.
  int addInverseBindMatrices(int joint_count) {
    std::vector<float> matrices;
    for (int j = 0; j < joint_count; ++j)
      for (int i = 0; i < 16; ++i) matrices.push_back(i % 5 == 0 ? 1.0f : 0.0f);
    return addFloats(matrices, "MAT4");
  }

  int addNode(OJson node) { return push("nodes", std::move(node)); }

  int addSampler(int input, int output, const char* interpolation = nullptr, int animation = 0) {
    OJson sampler = {{"input", input}, {"output", output}};
    if (interpolation) sampler["interpolation"] = interpolation;
    return pushAnimation(animation, "samplers", std::move(sampler));
  }

  int addChannel(int sampler, int node, const char* path, int animation = 0) {
    return pushAnimation(animation, "channels", OJson{{"sampler", sampler}, {"target", {{"node", node}, {"path", path}}}});
  }

  int pushAnimation(int animation, const char* key, OJson value) {
    OJson& animations = json["animations"];
    if (!animations.is_array()) animations = OJson::array();
    while (animations.size() <= size_t(animation)) animations.push_back({{"channels", OJson::array()}, {"samplers", OJson::array()}});
    OJson& array = animations[size_t(animation)][key];
    array.push_back(std::move(value));
    return int(array.size() - 1);
  }

  OJson& accessor(int i) { return json["accessors"][size_t(i)]; }
  OJson& view(int i) { return json["bufferViews"][size_t(i)]; }
  OJson& node(int i) { return json["nodes"][size_t(i)]; }
  OJson& sampler(int s, int animation = 0) { return json["animations"][size_t(animation)]["samplers"][size_t(s)]; }
  OJson& channel(int c, int animation = 0) { return json["animations"][size_t(animation)]["channels"][size_t(c)]; }

  // Overwrites the bytes of one element of a float accessor (tightly packed view).
  void setFloat(int accessor_index, size_t component, float value) {
    const OJson& a = accessor(accessor_index);
    const OJson& v = view(a["bufferView"].get<int>());
    const size_t at = v.value("byteOffset", size_t(0)) + a.value("byteOffset", size_t(0)) + component * 4;
    std::memcpy(bin.data() + at, &value, 4);
  }

  // The document as .gltf text with the buffer as a base64 data URI.
  std::string gltfText() const {
    OJson root = json;
    if (!bin.empty())
      root["buffers"] = OJson::array(
          {{{"uri", "data:application/octet-stream;base64," + base64(bin)}, {"byteLength", bin.size()}}});
    return root.dump();
  }
  std::vector<uint8_t> gltf() const {
    const std::string text = gltfText();
    return std::vector<uint8_t>(text.begin(), text.end());
  }
  // The document as .glb with the buffer in the BIN chunk.
  std::vector<uint8_t> glb() const {
    OJson root = json;
    if (!bin.empty()) root["buffers"] = OJson::array({{{"byteLength", bin.size()}}});
    return glbContainer(root.dump(), bin);
  }
};

// The standard animated document the tests break one field of.
//   node 0 "root" -> children 1 "arm" (rest translation 1,0,0) and 2 "face" (mesh 0, 2 morph targets)
//   accessor i lives in bufferView i:
//     0 mesh POSITION (3 VEC3), 1 times {0, 0.5, 1, 1.5, 2}, 2 translation (5 VEC3),
//     3 rotation (5 VEC4), 4 weights (5 keys x 2 targets)
//   animation 0 (unnamed): sampler 0: 1 -> 2, sampler 1: 1 -> 3, sampler 2: 1 -> 4 (all LINEAR)
//     channel 0: sampler 0 -> node 1 translation, 1: sampler 1 -> node 1 rotation, 2: sampler 2 -> node 2 weights
// translation x over time:
//   4 |              *
//   2 |     *    *
//   0 |  *             (t = 0, 0.5, 1, 1.5, 2 -> x = 0, 2, 2, 3, 4)
inline GltfBuilder basicDocument() {
  GltfBuilder b;
  const int positions = b.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
  b.accessor(positions)["min"] = {0, 0, 0};
  b.accessor(positions)["max"] = {1, 1, 0};
  b.push("meshes", {{"name", "face"},
                    {"primitives", {{{"attributes", {{"POSITION", positions}}},
                                     {"targets", {{{"POSITION", positions}}, {{"POSITION", positions}}}}}}},
                    {"weights", {0, 0}}});
  b.addNode({{"name", "root"}, {"children", {1, 2}}});
  b.addNode({{"name", "arm"}, {"translation", {1, 0, 0}}});
  b.addNode({{"name", "face"}, {"mesh", 0}});
  const int times = b.addFloats({0, 0.5f, 1, 1.5f, 2}, "SCALAR");
  const int translation = b.addFloats({0, 0, 0, 2, 0, 0, 2, 1, 0, 3, 1, 0, 4, 0, 0}, "VEC3");
  const float h = 0.70710678f;
  const int rotation = b.addFloats({0, 0, 0, 1, 0, 0, h, h, 0, 0, 1, 0, 0, 0, h, -h, 0, 0, 0, -1}, "VEC4");
  const int weights = b.addFloats({0, 1, 0.5f, 0.5f, 1, 0, 0.25f, 0.75f, 0, 0}, "SCALAR");
  b.addSampler(times, translation);
  b.addSampler(times, rotation);
  b.addSampler(times, weights);
  b.addChannel(0, 1, "translation");
  b.addChannel(1, 1, "rotation");
  b.addChannel(2, 2, "weights");
  return b;
}

inline Result<Document> loadBytes(const std::vector<uint8_t>& bytes, const std::string& base_dir = "",
                                  const std::string& name = "test.gltf", const LoadOptions& options = {}) {
  return loadMemory(bytes.data(), bytes.size(), base_dir, name, options);
}
inline Result<Document> loadGltf(const GltfBuilder& b, const LoadOptions& options = {}) {
  return loadBytes(b.gltf(), "", "test.gltf", options);
}
inline Result<Document> loadGlb(const GltfBuilder& b, const LoadOptions& options = {}) {
  return loadBytes(b.glb(), "", "test.glb", options);
}

// Asserts a failed load with this code and a message containing `where` (and `what`).
#define EXPECT_LOAD_ERROR(result, expected_code, where)                                                         \
  do {                                                                                                 \
    const auto& animopt_result_ = (result);                                                            \
    ASSERT_FALSE(animopt_result_.ok()) << "loaded, expected: " << (where);                             \
    EXPECT_EQ(animopt_result_.status().code(), (expected_code)) << animopt_result_.status().message();          \
    EXPECT_NE(animopt_result_.status().message().find(where), std::string::npos)                       \
        << "message: " << animopt_result_.status().message() << "\nexpected to contain: " << (where);  \
  } while (0)

#define ASSERT_LOADS(result)                                                                  \
  do {                                                                                        \
    const auto& animopt_result_ = (result);                                                   \
    ASSERT_TRUE(animopt_result_.ok()) << animopt_result_.status().message();                  \
  } while (0)

// A fresh, empty folder under the temp dir, removed (with its files) at destruction.
class TempDir {
 public:
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string pattern = std::string(base && *base ? base : "/tmp") + "/animopt-gltf-test-XXXXXX";
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    if (mkdtemp(name.data())) path_ = name.data();
  }
  ~TempDir() {
    if (!path_.empty()) std::system(("rm -rf '" + path_ + "'").c_str());
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

inline void writeFile(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

inline std::vector<uint8_t> readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

inline bool fileExists(const std::string& path) {
  struct stat info;
  return stat(path.c_str(), &info) == 0;
}

inline std::set<std::string> listDir(const std::string& dir) {
  std::set<std::string> names;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d))
      if (std::strcmp(e->d_name, ".") && std::strcmp(e->d_name, "..")) names.insert(e->d_name);
    closedir(d);
  }
  return names;
}

// Tests of known, reported bugs skip unless ANIMOPT_RUN_KNOWN_BUGS=1 (to check a fix).
inline bool runKnownBugs() {
  const char* value = std::getenv("ANIMOPT_RUN_KNOWN_BUGS");
  return value && *value && std::string(value) != "0";
}

inline std::string sharedDataDir() { return ANIMOPT_SHARED_DATA_DIR; }

// The .glb and .gltf files of the shared data folder; empty when it is absent.
inline std::vector<std::string> sharedModels() {
  std::vector<std::string> files;
  for (const std::string& name : listDir(sharedDataDir())) {
    const auto dot = name.find_last_of('.');
    const std::string ext = dot == std::string::npos ? "" : name.substr(dot);
    if (ext == ".glb" || ext == ".gltf") files.push_back(name);
  }
  return files;
}

inline Result<Document> loadShared(const std::string& name) { return loadFile(sharedDataDir() + "/" + name); }

#define SKIP_WITHOUT_SHARED_DATA()                                                        \
  do {                                                                                    \
    if (::animopt::gltf::testing::sharedModels().empty())                                 \
      GTEST_SKIP() << "no shared data in " << ::animopt::gltf::testing::sharedDataDir(); \
  } while (0)

// The bytes of bufferView v of a loaded document.
inline std::vector<uint8_t> viewBytes(const Document& doc, size_t v) {
  const Document::Impl& impl = doc.impl();
  const Json& view = impl.json["bufferViews"][v];
  const size_t offset = view.value("byteOffset", size_t(0)), length = view.value("byteLength", size_t(0));
  const std::vector<uint8_t> buffer = bufferBytes(impl, view.value("buffer", size_t(0)));
  return std::vector<uint8_t>(buffer.begin() + ptrdiff_t(offset), buffer.begin() + ptrdiff_t(offset + length));
}

// The bytes accessor a reads (tightly packed views only; the tests' documents are).
inline std::vector<uint8_t> accessorBytes(const Document& doc, size_t a) {
  const Json& accessor = doc.impl().json["accessors"][a];
  const std::vector<uint8_t> view = viewBytes(doc, accessor["bufferView"].get<size_t>());
  const size_t offset = accessor.value("byteOffset", size_t(0));
  const size_t length = accessor["count"].get<size_t>() * accessorElementBytes(accessor);
  return std::vector<uint8_t>(view.begin() + ptrdiff_t(offset), view.begin() + ptrdiff_t(offset + length));
}

inline bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

}  // namespace animopt::gltf::testing
