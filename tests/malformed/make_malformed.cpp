// make_malformed OUT_DIR: writes the hand-made malformed and unusual glTF files of
// the malformed-input suite into OUT_DIR/cases/, plus OUT_DIR/cases.tsv, one line a
// case (tab-separated):
//
//   name  file  exit  regex|ok  warning  checks
//
// - file: relative to OUT_DIR.
// - exit: the exit code `animopt optimize` must return.
// - regex|ok: for a failure, an extended regex the single stderr line must match
//   (the line also starts with "error: FILE: ", checked by run_malformed.sh); for a
//   success, `ok`.
// - warning: success only: an extended regex some stderr line must match, or `-`.
// - checks: success only: comma-separated extra checks of the output, or `-`:
//   `compare` (animopt compare IN OUT exits 0), `maker` (make_malformed --check NAME OUT).
//
// make_malformed --check NAME OUT.glb: the output checks of case NAME (exit 0 when
// they hold, 1 with a one-line reason otherwise).
//
// Every file is built here from nlohmann::ordered_json and byte vectors: a base
// document with one animation, then exactly one thing broken (or made unusual).
#include <nlohmann/json.hpp>
#include <sys/stat.h>

#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

namespace {

using J = nlohmann::ordered_json;
using Bytes = std::vector<uint8_t>;

constexpr int kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123, kFloat = 5126;
constexpr uint32_t kMagic = 0x46546C67, kJson = 0x4E4F534A, kBin = 0x004E4942;
const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

std::string g_out;  // OUT_DIR

// ---------------------------------------------------------------- bytes and files

void put32(Bytes* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(uint8_t(v >> (8 * i)));
}
void set32(Bytes* bytes, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) (*bytes)[at + size_t(i)] = uint8_t(v >> (8 * i));
}
uint32_t get32(const Bytes& bytes, size_t at) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= uint32_t(bytes[at + size_t(i)]) << (8 * i);
  return v;
}

template <typename T>
Bytes bytesOf(const std::vector<T>& values) {
  Bytes out(values.size() * sizeof(T));
  if (!out.empty()) std::memcpy(out.data(), values.data(), out.size());
  return out;
}

std::string base64(const Bytes& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t b0 = bytes[i], b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0,
                   b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0;
    const uint32_t triple = (b0 << 16) | (b1 << 8) | b2;
    out += kAlphabet[(triple >> 18) & 63];
    out += kAlphabet[(triple >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(triple >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[triple & 63] : '=';
  }
  return out;
}

std::string dataUri(const Bytes& bytes) { return "data:application/octet-stream;base64," + base64(bytes); }

void writeBytes(const std::string& rel, const Bytes& bytes) {
  const std::string path = g_out + "/" + rel;
  std::ofstream file(path, std::ios::binary);
  if (!file || !file.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()))) {
    std::fprintf(stderr, "make_malformed: cannot write %s\n", path.c_str());
    std::exit(1);
  }
}
void writeText(const std::string& rel, const std::string& text) { writeBytes(rel, Bytes(text.begin(), text.end())); }

// A GLB: header, JSON chunk (space-padded), BIN chunk (zero-padded; omitted when
// empty and not forced). pad = false leaves the chunk lengths as they are.
Bytes glb(const std::string& json_text, const Bytes& bin, bool pad = true, bool bin_chunk = true) {
  std::string text = json_text;
  Bytes chunk = bin;
  if (pad) {
    while (text.size() % 4) text += ' ';
    while (chunk.size() % 4) chunk.push_back(0);
  }
  const bool with_bin = bin_chunk && !chunk.empty();
  Bytes out;
  put32(&out, kMagic);
  put32(&out, 2);
  put32(&out, uint32_t(12 + 8 + text.size() + (with_bin ? 8 + chunk.size() : 0)));
  put32(&out, uint32_t(text.size()));
  put32(&out, kJson);
  out.insert(out.end(), text.begin(), text.end());
  if (with_bin) {
    put32(&out, uint32_t(chunk.size()));
    put32(&out, kBin);
    out.insert(out.end(), chunk.begin(), chunk.end());
  }
  return out;
}

// ---------------------------------------------------------------- documents

struct Doc {
  J j;
  Bytes bin;

  // A new bufferView over `bytes` (4-aligned in the buffer); its index.
  int view(const Bytes& bytes, int stride = 0) {
    while (bin.size() % 4) bin.push_back(0);
    J v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes.size()}};
    if (stride) v["byteStride"] = stride;
    bin.insert(bin.end(), bytes.begin(), bytes.end());
    j["bufferViews"].push_back(v);
    return int(j["bufferViews"].size()) - 1;
  }
  // A new float accessor (own bufferView) of `type`; SCALAR gets min/max of the finite values.
  int floats(const std::vector<float>& values, const char* type) {
    const size_t components = std::string(type) == "SCALAR" ? 1 : std::string(type) == "VEC3" ? 3 : 4;
    J a = {{"bufferView", view(bytesOf(values))}, {"componentType", kFloat}, {"count", values.size() / components},
           {"type", type}};
    if (components == 1) {
      float lo = INFINITY, hi = -INFINITY;
      for (float v : values)
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
      if (lo <= hi) a["min"] = {lo}, a["max"] = {hi};
    }
    j["accessors"].push_back(a);
    return int(j["accessors"].size()) - 1;
  }
  // Points accessor `a` at new data in a new bufferView (count updated).
  void replace(int a, const std::vector<float>& values) {
    J& acc = j["accessors"][size_t(a)];
    const std::string type = acc["type"];
    const size_t components = type == "SCALAR" ? 1 : type == "VEC3" ? 3 : 4;
    acc["bufferView"] = view(bytesOf(values));
    acc["count"] = values.size() / components;
    if (components == 1) {
      acc.erase("min");
      acc.erase("max");
      float lo = INFINITY, hi = -INFINITY;
      for (float v : values)
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
      if (lo <= hi) acc["min"] = {lo}, acc["max"] = {hi};
    }
  }
  J& accessor(int a) { return j["accessors"][size_t(a)]; }
  J& bufferView(int v) { return j["bufferViews"][size_t(v)]; }
  J& sampler(int s) { return j["animations"][0]["samplers"][size_t(s)]; }
  J& channel(int c) { return j["animations"][0]["channels"][size_t(c)]; }
  J& node(int n) { return j["nodes"][size_t(n)]; }
};

std::vector<float> zRotations(const std::vector<double>& degrees) {
  std::vector<float> q;
  for (double d : degrees) {
    const double half = d * M_PI / 360.0;
    q.insert(q.end(), {0.0f, 0.0f, float(std::sin(half)), float(std::cos(half))});
  }
  return q;
}

// Two nodes (root 'root', its child 'child'); animation 0 (no name): channel 0
// rotates node 1 with sampler 0 (input accessor 0: 4 times, output accessor 1: 4
// rotations), channel 1 moves node 0 with sampler 1 (input accessor 0, output
// accessor 2: 4 translations). bufferViews 0, 1, 2 hold accessors 0, 1, 2.
Doc base() {
  Doc d;
  d.j["asset"] = {{"version", "2.0"}, {"generator", "animopt make_malformed"}};
  d.j["scene"] = 0;
  d.j["scenes"] = J::array({{{"nodes", {0}}}});
  d.j["nodes"] = J::array({{{"name", "root"}, {"children", {1}}}, {{"name", "child"}, {"translation", {0, 1, 0}}}});
  d.j["bufferViews"] = J::array();
  d.j["accessors"] = J::array();
  d.floats({0.0f, 0.5f, 1.0f, 1.5f}, "SCALAR");
  d.floats(zRotations({0, 30, 60, 90}), "VEC4");
  d.floats({0, 0, 0, 1, 0, 0, 2, 1, 0, 3, 0, 0}, "VEC3");
  d.j["animations"] = J::array({{{"channels", J::array({{{"sampler", 0}, {"target", {{"node", 1}, {"path", "rotation"}}}},
                                                        {{"sampler", 1}, {"target", {{"node", 0}, {"path", "translation"}}}}})},
                                 {"samplers", J::array({{{"input", 0}, {"output", 1}, {"interpolation", "LINEAR"}},
                                                        {{"input", 0}, {"output", 2}}})}}});
  return d;
}

// A mesh with 2 morph targets on node 1 (accessors 3..5, no bufferViews: zeros),
// and a weights channel (channel 2, sampler 2, output accessor 6) with `count` values.
void addMorph(Doc& d, const std::vector<float>& weights) {
  auto zeros = [&](bool bounds) {
    J a = {{"componentType", kFloat}, {"count", 3}, {"type", "VEC3"}};
    if (bounds) a["min"] = {-1, -1, -1}, a["max"] = {1, 1, 1};
    d.j["accessors"].push_back(a);
    return int(d.j["accessors"].size()) - 1;
  };
  const int position = zeros(true), t0 = zeros(true), t1 = zeros(true);
  d.j["meshes"] = J::array({{{"primitives", J::array({{{"attributes", {{"POSITION", position}}},
                                                         {"targets", J::array({{{"POSITION", t0}}, {{"POSITION", t1}}})}}})},
                              {"weights", {0, 0}}}});
  d.node(1)["mesh"] = 0;
  const int out = d.floats(weights, "SCALAR");
  d.accessor(out).erase("min");
  d.accessor(out).erase("max");
  d.j["animations"][0]["samplers"].push_back({{"input", 0}, {"output", out}});
  d.j["animations"][0]["channels"].push_back({{"sampler", 2}, {"target", {{"node", 1}, {"path", "weights"}}}});
}

// Buffer 0 as a data URI (unless the case set "buffers" itself); the .gltf text.
std::string gltfText(Doc& d) {
  if (!d.j.contains("buffers")) d.j["buffers"] = J::array({{{"byteLength", d.bin.size()}, {"uri", dataUri(d.bin)}}});
  return d.j.dump();
}
// Buffer 0 as the BIN chunk (unless the case set "buffers"); the JSON text.
std::string glbText(Doc& d) {
  if (!d.j.contains("buffers")) d.j["buffers"] = J::array({{{"byteLength", d.bin.size()}}});
  return d.j.dump();
}

std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// ---------------------------------------------------------------- the manifest

struct Case {
  std::string name, file;
  int code;
  std::string regex, warning, checks;
};
std::vector<Case> g_cases;

// An extended regex matching `text` literally.
std::string literal(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (std::strchr(".[]{}()\\*+?^$|", c)) out += '\\';
    out += c;
  }
  return out;
}

std::string gltfFile(const std::string& name, Doc d) {
  const std::string rel = "cases/" + name + ".gltf";
  writeText(rel, gltfText(d));
  return rel;
}
std::string glbFile(const std::string& name, Doc d) {
  const std::string rel = "cases/" + name + ".glb";
  const std::string text = glbText(d);
  writeBytes(rel, glb(text, d.bin));
  return rel;
}

// A failure whose message (after "error: FILE: ") is exactly `message`.
void fails(const std::string& name, const std::string& file, int code, const std::string& message) {
  g_cases.push_back({name, file, code, ": " + literal(message) + "$", "-", "-"});
}
// A failure whose message matches the extended regex `regex` (after "error: FILE: ").
void failsLike(const std::string& name, const std::string& file, int code, const std::string& regex) {
  g_cases.push_back({name, file, code, ": " + regex, "-", "-"});
}
void succeeds(const std::string& name, const std::string& file, const std::string& warning = "-",
              const std::string& checks = "-") {
  g_cases.push_back({name, file, 0, "ok", warning, checks});
}

// A count far beyond the bytes that exist: the message names the accessor and the count.
// (The full place, or at least "accessor N".)
std::string tooMany(const std::string& place, const std::string& count) {
  const std::string accessor = place.substr(place.rfind('(') + 1, place.size() - place.rfind('(') - 2);
  return "(" + literal(place) + "|" + literal(accessor) + "[):]).*[^0-9]" + count + "([^0-9]|$)";
}

// The usual places.
const std::string kS0 = "animation 0, sampler 0";
const std::string kS1 = "animation 0, sampler 1";
const std::string kC0 = "animation 0, channel 0";
const std::string kOut1 = kS0 + " output (accessor 1)";
const std::string kOut2 = kS1 + " output (accessor 2)";
const std::string kIn0 = kS0 + " input (accessor 0)";

// ---------------------------------------------------------------- the cases

// One broken field: `change` applied to a start document, written as .gltf; the
// message (after "error: FILE: ") is exactly `message`, or matches it as a regex.
struct Break {
  const char* name;
  std::function<void(Doc&)> change;
  std::string message;
  bool regex = false;
};
void failEach(const std::function<Doc()>& start, const std::vector<Break>& breaks) {
  for (const Break& b : breaks) {
    Doc d = start();
    b.change(d);
    if (b.regex) failsLike(b.name, gltfFile(b.name, d), 2, b.message);
    else fails(b.name, gltfFile(b.name, d), 2, b.message);
  }
}

void indexCases() {
  failEach(base, {
      {"channel_sampler_out_of_range", [](Doc& d) { d.channel(0)["sampler"] = 9; },
       kC0 + ": sampler index 9 out of range (2 samplers)"},
      {"channel_sampler_negative", [](Doc& d) { d.channel(0)["sampler"] = -1; }, kC0 + ": sampler index -1 is negative"},
      {"target_node_out_of_range", [](Doc& d) { d.channel(0)["target"]["node"] = 7; },
       kC0 + ": node index 7 out of range (2 nodes)"},
      {"target_node_negative", [](Doc& d) { d.channel(0)["target"]["node"] = -3; }, kC0 + ": node index -3 is negative"},
      {"sampler_input_out_of_range", [](Doc& d) { d.sampler(0)["input"] = 50; },
       kS0 + ": accessor index 50 out of range (3 accessors)"},
      {"sampler_input_negative", [](Doc& d) { d.sampler(0)["input"] = -1; }, kS0 + ": accessor index -1 is negative"},
      {"sampler_output_out_of_range", [](Doc& d) { d.sampler(1)["output"] = 3; },
       kS1 + ": accessor index 3 out of range (3 accessors)"},
      {"sampler_output_negative", [](Doc& d) { d.sampler(1)["output"] = -2; }, kS1 + ": accessor index -2 is negative"},
      {"accessor_bufferview_out_of_range", [](Doc& d) { d.accessor(1)["bufferView"] = 3; },
       kOut1 + ": bufferView index 3 out of range (3 bufferViews)"},
      {"accessor_bufferview_negative", [](Doc& d) { d.accessor(1)["bufferView"] = -1; },
       kOut1 + ": bufferView index -1 is negative"},
      {"bufferview_buffer_out_of_range", [](Doc& d) { d.bufferView(1)["buffer"] = 1; },
       "bufferView 1: buffer index 1 out of range (1 buffers)"},
      {"bufferview_buffer_negative", [](Doc& d) { d.bufferView(1)["buffer"] = -1; },
       "bufferView 1: buffer index -1 is negative"},
  });
}

// The mesh primitive that addMorph made.
J& primitive(Doc& d) { return d.j["meshes"][0]["primitives"][0]; }

// Indices that animopt passes through without reading them: each must point into
// its array (the glTF-Validator's UNRESOLVED_REFERENCE), and scene roots are
// listed once.
void referenceCases() {
  failEach(base, {
      {"scene_out_of_range", [](Doc& d) { d.j["scene"] = 3; }, "scene: scene index 3 out of range (1 scenes)"},
      {"scene_negative", [](Doc& d) { d.j["scene"] = -1; }, "scene: scene index -1 is negative"},
      {"scene_nodes_out_of_range", [](Doc& d) { d.j["scenes"][0]["nodes"] = {0, 5}; },
       "scene 0, nodes[1]: node index 5 out of range (2 nodes)"},
      {"scene_node_twice", [](Doc& d) { d.j["scenes"][0]["nodes"] = {0, 0}; }, "scene 0, nodes[1]: node 0 is listed twice"},
      {"node_camera_out_of_range", [](Doc& d) { d.node(0)["camera"] = 0; },
       "node 0 'root', camera: camera index 0 out of range (0 cameras)"},
      {"node_camera_not_integer", [](Doc& d) { d.node(0)["camera"] = "0"; },
       "node 0 'root', camera: not a camera index (a non-negative integer)"},
      {"texture_source_out_of_range", [](Doc& d) { d.j["textures"] = J::array({{{"source", 0}}}); },
       "texture 0, source: image index 0 out of range (0 images)"},
      {"texture_sampler_out_of_range",
       [](Doc& d) { d.j["samplers"] = J::array({J::object()}); d.j["textures"] = J::array({{{"sampler", 1}}}); },
       "texture 0, sampler: sampler index 1 out of range (1 samplers)"},
      {"material_texture_out_of_range", [](Doc& d) { d.j["materials"] = J::array({{{"normalTexture", {{"index", 0}}}}}); },
       "material 0, normalTexture.index: texture index 0 out of range (0 textures)"},
      {"material_base_color_texture_out_of_range",
       [](Doc& d) { d.j["materials"] = J::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 2}}}}}}}); },
       "material 0, pbrMetallicRoughness.baseColorTexture.index: texture index 2 out of range (0 textures)"},
      {"material_extension_texture_out_of_range",
       [](Doc& d) {
         d.j["extensionsUsed"] = {"KHR_materials_clearcoat"};
         d.j["materials"] =
             J::array({{{"extensions", {{"KHR_materials_clearcoat", {{"clearcoatTexture", {{"index", 1}}}}}}}}});
       },
       "material 0, extensions.KHR_materials_clearcoat.clearcoatTexture.index: texture index 1 out of range (0 textures)"},
      {"image_bufferview_out_of_range",
       [](Doc& d) { d.j["images"] = J::array({{{"bufferView", 7}, {"mimeType", "image/png"}}}); },
       "image 0, bufferView: bufferView index 7 out of range (3 bufferViews)"},
      {"scene_nodes_not_array", [](Doc& d) { d.j["scenes"][0]["nodes"] = "0"; }, "scene 0, nodes: not an array"},
      {"material_texture_not_object", [](Doc& d) { d.j["materials"] = J::array({{{"normalTexture", 0}}}); },
       "material 0, normalTexture: not an object"},
      {"light_out_of_range",
       [](Doc& d) {
         d.j["extensionsUsed"] = {"KHR_lights_punctual"};
         d.j["extensions"] = {{"KHR_lights_punctual", {{"lights", J::array({{{"type", "point"}}})}}}};
         d.node(0)["extensions"] = {{"KHR_lights_punctual", {{"light", 1}}}};
       },
       "node 0 'root', extensions.KHR_lights_punctual.light: light index 1 out of range (1 lights)"},
  });
  {
    Doc d = base();
    d.j["scenes"] = J::array({{{"nodes", {0}}}, {{"name", "again"}, {"nodes", {0}}}});
    d.j["extensionsUsed"] = {"KHR_lights_punctual"};
    d.j["extensions"] = {{"KHR_lights_punctual", {{"lights", J::array({{{"type", "point"}}})}}}};
    d.node(0)["extensions"] = {{"KHR_lights_punctual", {{"light", 0}}}};
    succeeds("two_scenes_one_root", gltfFile("two_scenes_one_root", d), "-", "compare");
  }
  {
    // Properties the schema does not know (the glTF-Validator: a warning) are not
    // texture references, whatever their names.
    Doc d = base();
    d.j["materials"] = J::array({{{"myTexture", 5}, {"otherTexture", {{"index", 9}}}}});
    succeeds("material_unknown_texture_properties", gltfFile("material_unknown_texture_properties", d), "-", "compare");
  }
  failEach(base, {{"scene_node_not_root", [](Doc& d) { d.j["scenes"][0]["nodes"] = {0, 1}; },
                   "scene 0, nodes[1]: node 1 'child' is not a root node (its parent is node 0)"}});
  // Mesh 0 (addMorph): accessors 3 (POSITION), 4 and 5 (targets); 7 accessors.
  auto morph = [] {
    Doc d = base();
    addMorph(d, {0, 1, 0.5f, 0.5f, 1, 0, 0, 1});
    return d;
  };
  failEach(morph, {
      {"primitive_material_out_of_range", [](Doc& d) { primitive(d)["material"] = 0; },
       "mesh 0, primitives[0].material: material index 0 out of range (0 materials)"},
      {"primitive_indices_out_of_range", [](Doc& d) { primitive(d)["indices"] = 9; },
       "mesh 0, primitives[0].indices: accessor index 9 out of range (7 accessors)"},
      {"primitive_attribute_out_of_range", [](Doc& d) { primitive(d)["attributes"]["NORMAL"] = 7; },
       "mesh 0, primitives[0].attributes.NORMAL: accessor index 7 out of range (7 accessors)"},
      {"primitive_target_out_of_range", [](Doc& d) { primitive(d)["targets"][1]["POSITION"] = 8; },
       "mesh 0, primitives[0].targets[1].POSITION: accessor index 8 out of range (7 accessors)"},
      {"primitive_target_not_object", [](Doc& d) { primitive(d)["targets"][1] = 4; },
       "mesh 0, primitives[0].targets[1]: not an object"},
      {"mesh_accessor_bufferview_out_of_range", [](Doc& d) { d.accessor(3)["bufferView"] = 9; },
       "accessor 3, bufferView: bufferView index 9 out of range (4 bufferViews)"},
      {"variant_out_of_range",
       [](Doc& d) {
         d.j["extensionsUsed"] = {"KHR_materials_variants"};
         d.j["extensions"] = {{"KHR_materials_variants", {{"variants", J::array({{{"name", "red"}}})}}}};
         d.j["materials"] = J::array({J::object()});
         primitive(d)["extensions"] = {
             {"KHR_materials_variants", {{"mappings", J::array({{{"material", 0}, {"variants", {1}}}})}}}};
       },
       "mesh 0, primitives[0].extensions.KHR_materials_variants.mappings[0].variants[0]: variant index 1 out of "
       "range (1 variants)"},
  });
}

// Skin 0 of nodes `joints` (skeleton `skeleton` unless -1), with accessor 3 of
// `count` identity matrices (`type`) as its inverseBindMatrices.
void addSkin(Doc& d, std::vector<int> joints, int count, int skeleton = -1, const char* type = "MAT4") {
  std::vector<float> matrices;
  for (int m = 0; m < count; ++m)
    for (int i = 0; i < 16; ++i) matrices.push_back(i % 5 == 0 ? 1.0f : 0.0f);
  d.j["accessors"].push_back(
      {{"bufferView", d.view(bytesOf(matrices))}, {"componentType", kFloat}, {"count", count}, {"type", type}});
  d.j["skins"] = J::array({{{"inverseBindMatrices", 3}, {"joints", joints}}});
  if (skeleton >= 0) d.j["skins"][0]["skeleton"] = skeleton;
}

// glTF 2.0 section 3.7: the inverse bind matrices (MAT4 FLOAT, one a joint at
// least), the joints (distinct, with a common root) and the skeleton (that root).
void skinCases() {
  {
    Doc d = base();
    addSkin(d, {0, 1}, 2, 0);
    succeeds("skin_valid", gltfFile("skin_valid", d), "-", "compare");
  }
  auto skin = [](std::vector<int> joints, int count, int skeleton = -1, const char* type = "MAT4") {
    return [=] {
      Doc d = base();
      addSkin(d, joints, count, skeleton, type);
      return d;
    };
  };
  failEach(skin({0, 1}, 1), {{"skin_ibm_too_few", [](Doc&) {},
                              "skin 0, inverseBindMatrices: accessor 3 has 1 elements, fewer than the skin's 2 joints"}});
  failEach(skin({0, 1}, 2, -1, "MAT3"),
           {{"skin_ibm_not_mat4", [](Doc&) {},
             "skin 0, inverseBindMatrices: accessor 3 is MAT3 of componentType 5126, not MAT4 of FLOAT (5126)"}});
  failEach(skin({0, 1}, 2), {
      {"skin_ibm_out_of_range", [](Doc& d) { d.j["skins"][0]["inverseBindMatrices"] = 9; },
       "skin 0, inverseBindMatrices: accessor index 9 out of range (4 accessors)"},
      {"skin_skeleton_out_of_range", [](Doc& d) { d.j["skins"][0]["skeleton"] = 5; },
       "skin 0, skeleton: node index 5 out of range (2 nodes)"},
      {"skin_joint_twice", [](Doc& d) { d.j["skins"][0]["joints"] = {1, 1}; }, "skin 0, joints[1]: node 1 is listed twice"},
      {"skin_skeleton_not_common_root", [](Doc& d) { d.j["skins"][0]["skeleton"] = 1; },
       "skin 0: skeleton node 1 is not a common root of the joints (joint 0, node 0, is not below it)"},
      {"skin_joints_without_common_root",
       [](Doc& d) {
         d.j["nodes"].push_back({{"name", "other"}});
         d.j["scenes"][0]["nodes"] = {0, 2};
         d.j["skins"][0]["joints"] = {1, 2};
       },
       "skin 0: joints 0 and 1 (nodes 1 and 2) have no common root"},
  });
}

// glTF 2.0 section 3.2: asset.version "<major>.<minor>" is required; a major other
// than 2 or a minVersion above 2.0 is a glTF that animopt does not read (exit 3).
void assetCases() {
  auto asset = [](const std::string& name, const std::function<void(J&)>& change, int code,
                  const std::string& message) {
    Doc d = base();
    change(d.j);
    const std::string file = gltfFile(name, d);
    if (code == 0) succeeds(name, file, "-", "compare");
    else fails(name, file, code, message);
  };
  asset("asset_missing", [](J& j) { j.erase("asset"); }, 2, "'asset' is missing");
  asset("asset_not_object", [](J& j) { j["asset"] = "2.0"; }, 2, "'asset' is not an object");
  asset("asset_version_missing", [](J& j) { j["asset"].erase("version"); }, 2, "asset: 'version' is missing");
  asset("asset_version_number", [](J& j) { j["asset"]["version"] = 2.0; }, 2, "asset: 'version' is not a string");
  asset("asset_version_no_minor", [](J& j) { j["asset"]["version"] = "2"; }, 2,
        "asset: version '2' is not of the form <major>.<minor>");
  asset("asset_version_1_0", [](J& j) { j["asset"]["version"] = "1.0"; }, 3,
        "asset: glTF version 1.0 is not supported (2.x only)");
  asset("asset_version_3_0", [](J& j) { j["asset"]["version"] = "3.0"; }, 3,
        "asset: glTF version 3.0 is not supported (2.x only)");
  // A later minor version is meant to load (the glTF-Validator: a warning).
  asset("asset_version_2_1", [](J& j) { j["asset"]["version"] = "2.1"; }, 0, "");
  asset("asset_min_version_2_0", [](J& j) { j["asset"]["minVersion"] = "2.0"; }, 0, "");
  asset("asset_min_version_2_1", [](J& j) { j["asset"]["minVersion"] = "2.1"; }, 3,
        "asset: minVersion 2.1 is above 2.0, the version animopt reads");
  asset("asset_min_version_2_1_of_2_1", [](J& j) { j["asset"]["version"] = "2.1"; j["asset"]["minVersion"] = "2.1"; },
        3, "asset: minVersion 2.1 is above 2.0, the version animopt reads");
  asset("asset_min_version_bad", [](J& j) { j["asset"]["minVersion"] = "2.0.1"; }, 2,
        "asset: minVersion '2.0.1' is not of the form <major>.<minor>");
}

// Accessor 2 (translations) with a sparse part: `count` replacements, indices
// (UNSIGNED_BYTE) in bufferView 3, values in bufferView 4.
Doc sparseBase(const std::vector<uint8_t>& indices = {2}, const std::vector<float>& values = {5, 5, 5}) {
  Doc d = base();
  const int iv = d.view(Bytes(indices.begin(), indices.end()));
  const int vv = d.view(bytesOf(values));
  d.accessor(2)["sparse"] = {{"count", indices.size()},
                             {"indices", {{"bufferView", iv}, {"componentType", kUnsignedByte}}},
                             {"values", {{"bufferView", vv}}}};
  return d;
}

void sparseCases() {
  const std::string sp = kOut2 + " sparse";
  succeeds("sparse_valid", gltfFile("sparse_valid", sparseBase()), "-", "compare");
  {
    // No bufferView: zeros, then keys 1..3 from the sparse part.
    Doc d = sparseBase({1, 2, 3}, {1, 0, 0, 2, 1, 0, 3, 0, 0});
    d.accessor(2).erase("bufferView");
    succeeds("sparse_valid_without_bufferview", gltfFile("sparse_valid_without_bufferview", d), "-", "compare");
  }
  auto sparse = [](Doc& d) -> J& { return d.accessor(2)["sparse"]; };
  failEach([] { return sparseBase(); }, {
      {"sparse_indices_bufferview_out_of_range", [&](Doc& d) { sparse(d)["indices"]["bufferView"] = 9; },
       sp + " indices: bufferView index 9 out of range (5 bufferViews)"},
      {"sparse_indices_bufferview_negative", [&](Doc& d) { sparse(d)["indices"]["bufferView"] = -1; },
       sp + " indices: bufferView index -1 is negative"},
      {"sparse_values_bufferview_out_of_range", [&](Doc& d) { sparse(d)["values"]["bufferView"] = 5; },
       sp + " values: bufferView index 5 out of range (5 bufferViews)"},
      {"sparse_values_bufferview_negative", [&](Doc& d) { sparse(d)["values"]["bufferView"] = -7; },
       sp + " values: bufferView index -7 is negative"},
      {"sparse_count_zero", [&](Doc& d) { sparse(d)["count"] = 0; }, sp + ": count 0 not in 1..4"},
      {"sparse_count_above_count", [&](Doc& d) { sparse(d)["count"] = 5; }, sp + ": count 5 not in 1..4"},
      // Checked with the JSON, before any sampler is read: the place is the accessor.
      {"sparse_count_missing", [&](Doc& d) { sparse(d).erase("count"); }, "accessor 2 sparse: 'count' is missing"},
      {"sparse_indices_missing", [&](Doc& d) { sparse(d).erase("indices"); }, "accessor 2 sparse: 'indices' is missing"},
      {"sparse_values_missing", [&](Doc& d) { sparse(d).erase("values"); }, "accessor 2 sparse: 'values' is missing"},
      {"sparse_indices_component_float", [&](Doc& d) { sparse(d)["indices"]["componentType"] = kFloat; },
       sp + " indices: componentType 5126 is not UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT"},
      // The indices view holds 1 byte, the values view 12.
      {"sparse_indices_past_view", [&](Doc& d) { sparse(d)["indices"]["byteOffset"] = 1; },
       sp + " indices: 1 indices exceed their bufferView"},
      {"sparse_values_past_view", [&](Doc& d) { sparse(d)["values"]["byteOffset"] = 4; },
       sp + " values: 1 values exceed their bufferView"},
  });
  failEach([] { return sparseBase({4}); },
           {{"sparse_index_out_of_range", [](Doc&) {}, sp + ": index 4 at 0 out of range (count 4)"}});
  failEach([] { return sparseBase({2, 1}, {5, 5, 5, 6, 6, 6}); },
           {{"sparse_indices_not_increasing", [](Doc&) {}, sp + ": indices not strictly increasing at 1"}});
}

void rangeCases() {
  {
    Doc d = base();
    d.bufferView(1)["byteLength"] = 63;  // 4 rotations need 64
    fails("accessor_one_byte_past_view", gltfFile("accessor_one_byte_past_view", d), 2,
          kOut1 + ": 4 elements of 16 bytes at offset 0 exceed its bufferView (63 bytes)");
  }
  {
    Doc d = base();
    Bytes bytes(4, 0);
    Bytes q = bytesOf(zRotations({0, 30, 60, 90}));
    bytes.insert(bytes.end(), q.begin(), q.end());
    d.accessor(1)["bufferView"] = d.view(bytes);  // 68 bytes: the accessor at offset 4 ends exactly at the end
    d.accessor(1)["byteOffset"] = 4;
    succeeds("accessor_exactly_at_view_end", gltfFile("accessor_exactly_at_view_end", d), "-", "compare");
  }
  {
    Doc d = base();
    d.accessor(1)["byteOffset"] = 4;  // 4..68 in a 64-byte view
    fails("accessor_offset_past_view", gltfFile("accessor_offset_past_view", d), 2,
          kOut1 + ": 4 elements of 16 bytes at offset 4 exceed its bufferView (64 bytes)");
  }
  {
    Doc d = base();
    const int v = d.view(bytesOf(zRotations({0, 30, 60, 90})));  // the last view, ending at the buffer's end
    d.accessor(1)["bufferView"] = v;
    const uint64_t offset = d.bufferView(v)["byteOffset"];
    d.bufferView(v)["byteLength"] = 65;
    fails("bufferview_one_byte_past_buffer", gltfFile("bufferview_one_byte_past_buffer", d), 2,
          "bufferView 3: bytes " + std::to_string(offset) + ".." + std::to_string(offset + 65) + " exceed buffer 0 (" +
              std::to_string(d.bin.size()) + " bytes)");
  }
  {
    Doc d = base();
    d.accessor(1)["bufferView"] = d.view(bytesOf(zRotations({0, 30, 60, 90})));
    succeeds("bufferview_exactly_at_buffer_end", gltfFile("bufferview_exactly_at_buffer_end", d), "-", "compare");
  }
  {
    // GLB: buffer 0 is 61 bytes; the BIN chunk has 64 (padding). A view reaching into
    // the padding is past the buffer.
    Doc d = base();
    d.bin.resize(d.bin.size() + 1, 0);  // the views end 4-aligned; one spare byte
    const uint64_t length = d.bin.size();
    d.j["buffers"] = J::array({{{"byteLength", length}}});
    const uint64_t offset = d.bufferView(2)["byteOffset"];
    d.bufferView(2)["byteLength"] = length - offset + 1;  // one byte into the padding
    const uint64_t view_length = d.bufferView(2)["byteLength"];
    writeBytes("cases/glb_view_into_bin_padding.glb", glb(d.j.dump(), d.bin));
    fails("glb_view_into_bin_padding", "cases/glb_view_into_bin_padding.glb", 2,
          "bufferView 2: bytes " + std::to_string(offset) + ".." + std::to_string(offset + view_length) +
              " exceed buffer 0 (" + std::to_string(length) + " bytes)");
  }
  failEach(base, {
      {"accessor_offset_misaligned", [](Doc& d) { d.accessor(1)["byteOffset"] = 2; },
       kOut1 + ": byteOffset 2 is not a multiple of 4"},
  });
  {
    Doc d = base();
    d.accessor(1)["count"] = 1000000000;
    failsLike("count_1e9", gltfFile("count_1e9", d), 2, tooMany(kOut1, "1000000000"));
  }
  {
    Doc d = base();
    d.accessor(1)["count"] = 0.0;  // placeholder: written as the literal 1e9
    std::string text = gltfText(d);
    text = replaceAll(text, "\"count\":0.0", "\"count\":1e9");
    writeText("cases/count_1e9_literal.gltf", text);
    failsLike("count_1e9_literal", "cases/count_1e9_literal.gltf", 2, tooMany(kOut1, "1000000000"));
  }
  {
    Doc d = base();
    d.accessor(0)["count"] = 4294967295u;
    failsLike("count_2pow32_minus_1", gltfFile("count_2pow32_minus_1", d), 2, tooMany(kIn0, "4294967295"));
  }
  {
    Doc d = base();
    d.accessor(2)["count"] = uint64_t(1) << 53;
    failsLike("count_2pow53", gltfFile("count_2pow53", d), 2, tooMany(kOut2, "9007199254740992"));
  }
  {
    Doc d = base();
    d.accessor(2)["count"] = std::numeric_limits<uint64_t>::max();
    failsLike("count_2pow64_minus_1", gltfFile("count_2pow64_minus_1", d), 2, tooMany(kOut2, "18446744073709551615"));
  }
  {
    // Under the memory limit: the range check refuses it before any allocation.
    Doc d = base();
    d.accessor(2)["count"] = 1000000;
    fails("count_1e6_tiny_view", gltfFile("count_1e6_tiny_view", d), 2,
          kOut2 + ": 1000000 elements of 12 bytes at offset 0 exceed its bufferView (48 bytes)");
  }
  failEach(base, {
      {"count_zero", [](Doc& d) { d.accessor(2)["count"] = 0; },
       kOut2 + ": count is 0"},
      {"stride_smaller_than_element", [](Doc& d) { d.bufferView(1)["byteStride"] = 8; },
       kOut1 + ": byteStride 8 is smaller than the element (16 bytes)"},
      {"stride_not_multiple_of_4", [](Doc& d) { d.bufferView(1)["byteStride"] = 6; },
       "bufferView 1: byteStride 6 is not a multiple of 4 in 4..252"},
  });
  {
    // Interleaved-looking: 20-byte stride, 4 spare bytes after each rotation. The
    // glTF-Validator refuses byteStride on animation accessors
    // (ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE), but the data is unambiguous and the
    // output is written tightly packed: accepting it is the chosen outcome.
    Doc d = base();
    std::vector<float> q = zRotations({0, 30, 60, 90}), padded;
    for (size_t k = 0; k < 4; ++k) {
      padded.insert(padded.end(), q.begin() + long(k * 4), q.begin() + long(k * 4 + 4));
      padded.push_back(-123.0f);
    }
    d.accessor(1)["bufferView"] = d.view(bytesOf(padded), 20);
    succeeds("stride_larger_than_element", gltfFile("stride_larger_than_element", d), "-", "compare");
  }
}

void timeAndValueCases() {
  auto times = [](const std::string& name, std::vector<float> t, const std::string& message, bool regex = false) {
    Doc d = base();
    d.replace(0, t);
    if (regex) failsLike(name, gltfFile(name, d), 2, message);
    else fails(name, gltfFile(name, d), 2, message);
  };
  times("times_equal", {0.0f, 0.5f, 0.5f, 1.5f}, kS0 + ": input times not increasing at key 2");
  times("times_decreasing", {0.0f, 1.0f, 0.5f, 1.5f}, kS0 + ": input times not increasing at key 2");
  times("times_negative", {-1.0f, 0.5f, 1.0f, 1.5f}, kS0 + ": input time -1.000000 at key 0 is negative");
  times("times_nan", {0.0f, kNaN, 1.0f, 1.5f}, literal(kIn0 + ": value ") + "-?nan" + literal(" at element 1 is not finite") + "$", true);
  times("times_infinite", {0.0f, 0.5f, 1.0f, kInf}, kIn0 + ": value inf at element 3 is not finite");
  {
    Doc d = base();
    std::vector<float> q = zRotations({0, 30, 60, 90});
    q[9] = kNaN;
    d.replace(1, q);
    failsLike("values_nan", gltfFile("values_nan", d), 2,
              literal(kOut1 + ": value ") + "-?nan" + literal(" at element 2 is not finite") + "$");
  }
  {
    Doc d = base();
    d.replace(2, {0, 0, 0, 1, 0, 0, 2, -kInf, 0, 3, 0, 0});
    fails("values_infinite", gltfFile("values_infinite", d), 2, kOut2 + ": value -inf at element 2 is not finite");
  }
  failEach(base, {
      {"linear_count_mismatch", [](Doc& d) { d.accessor(2)["count"] = 3; },
       kS1 + ": output has 3 elements where 4 keys need 4"},
      {"cubicspline_count_not_x3", [](Doc& d) { d.sampler(1)["interpolation"] = "CUBICSPLINE"; },
       kS1 + ": output has 4 elements where 4 keys need 12 (3 per key for CUBICSPLINE)"},
  });
  {
    Doc d = base();
    d.sampler(1)["interpolation"] = "CUBICSPLINE";
    std::vector<float> v;
    for (int k = 0; k < 4; ++k) v.insert(v.end(), {0, 0, 0, float(k), float(k % 2), 0, 1, 0, 0});
    d.replace(2, v);
    succeeds("cubicspline_valid", gltfFile("cubicspline_valid", d), "-", "compare");
  }
  {
    // One key, 3 output elements: the glTF-Validator's rule is at least 2 keys for
    // CUBICSPLINE (ANIMATION_SAMPLER_INPUT_ACCESSOR_TOO_FEW_ELEMENTS).
    Doc d = base();
    d.sampler(1)["input"] = d.floats({0.0f}, "SCALAR");
    d.sampler(1)["interpolation"] = "CUBICSPLINE";
    d.replace(2, {0, 0, 0, 1, 2, 3, 0, 0, 0});
    failsLike("cubicspline_one_key", gltfFile("cubicspline_one_key", d), 2,
              literal(kS1) + ": .*CUBICSPLINE.*(at least (2|two)|1 key)");
  }
  {
    Doc d = base();
    d.sampler(1)["input"] = d.floats({0.25f}, "SCALAR");
    d.replace(2, {1, 2, 3});
    succeeds("linear_one_key", gltfFile("linear_one_key", d));
  }
  {
    Doc d = base();
    addMorph(d, {0, 1, 0.5f, 0.5f});  // 4 values, 4 keys x 2 targets need 8
    fails("weights_count_mismatch", gltfFile("weights_count_mismatch", d), 2,
          "animation 0, sampler 2: output has 4 elements where 4 keys need 8 (x2 morph targets)");
  }
  {
    Doc d = base();
    addMorph(d, {0, 1, 0.5f, 0.5f, 1, 0, -0.5f, 1.5f});  // negative and above 1: allowed
    succeeds("weights_valid", gltfFile("weights_valid", d), "-", "compare");
  }
  failEach(base, {
      {"weights_without_morph_targets", [](Doc& d) { d.channel(0)["target"]["path"] = "weights"; },
       kC0 + ": weights of node 1, which has no morph targets"},
      {"unknown_interpolation", [](Doc& d) { d.sampler(0)["interpolation"] = "BEZIER"; },
       kS0 + ": unknown interpolation 'BEZIER'"},
      {"interpolation_lowercase", [](Doc& d) { d.sampler(0)["interpolation"] = "linear"; },
       kS0 + ": unknown interpolation 'linear'"},
      {"unknown_path", [](Doc& d) { d.channel(0)["target"]["path"] = "color"; },
       kC0 + ": unknown target path 'color'"},
  });
  {
    Doc d = base();
    d.channel(1)["target"] = {{"node", 1}, {"path", "rotation"}};
    d.channel(1)["sampler"] = 0;
    fails("same_target_twice", gltfFile("same_target_twice", d), 2,
          "animation 0, channel 1: node 1 rotation is animated twice in this animation");
  }
  {
    Doc d = base();
    d.sampler(1)["output"] = 1;  // VEC4 for a translation
    fails("translation_output_vec4", gltfFile("translation_output_vec4", d), 2,
          kS1 + " output (accessor 1): type VEC4 where VEC3 is required");
  }
  failEach(base, {
      {"times_unsigned_short", [](Doc& d) { d.accessor(0)["componentType"] = kUnsignedShort; d.accessor(0)["normalized"] = true; },
       kIn0 + ": componentType 5123 is not allowed here (FLOAT required)"},
  });
}

// The base document with accessor 1 (rotations) as integers: v * scale, rounded.
template <typename T>
Doc intRotations(int component_type, float scale, bool normalized = true) {
  Doc d = base();
  std::vector<T> q;
  for (float v : zRotations({0, 30, 60, 90})) q.push_back(T(std::lround(v * scale)));
  d.accessor(1)["bufferView"] = d.view(bytesOf(q));
  d.accessor(1)["componentType"] = component_type;
  if (normalized) d.accessor(1)["normalized"] = true;
  return d;
}

void rotationCases() {
  {
    Doc d = base();
    std::vector<float> q = zRotations({0, 30, 60, 90});
    for (int c = 4; c < 8; ++c) q[size_t(c)] = 0.0f;
    d.replace(1, q);
    fails("rotation_length_zero", gltfFile("rotation_length_zero", d), 2, kS0 + ": rotation of length 0 at key 1");
  }
  {
    Doc d = base();
    std::vector<float> q = zRotations({0, 30, 60, 90});
    for (float& v : q) v *= 2.0f;
    d.replace(1, q);
    succeeds("rotation_length_two", gltfFile("rotation_length_two", d),
             "^warning: .*: " + literal(kS0 + ": rotations that are not unit length were normalized") + "$", "maker");
  }
  {
    // q and -q alternating: the same rotations, opposite signs.
    Doc d = base();
    std::vector<double> deg;
    std::vector<float> t;
    for (int k = 0; k < 8; ++k) deg.push_back(10.0 * k), t.push_back(0.25f * float(k));
    std::vector<float> q = zRotations(deg);
    for (size_t k = 1; k < 8; k += 2)
      for (size_t c = 0; c < 4; ++c) q[k * 4 + c] = -q[k * 4 + c];
    d.replace(0, t);
    d.replace(1, q);
    d.replace(2, std::vector<float>(24, 0.0f));
    succeeds("rotation_sign_alternating", gltfFile("rotation_sign_alternating", d), "-", "compare");
  }
  {
    // Neighbours 180 degrees apart (dot 0): slerp has one way round; kept as they are.
    Doc d = base();
    d.replace(1, {0, 0, 0, 1, 1, 0, 0, 0, 0, 0, 0, 1, 0, 1, 0, 0});
    succeeds("rotation_180_neighbours", gltfFile("rotation_180_neighbours", d), "-", "compare");
  }
  succeeds("rotation_short_normalized", gltfFile("rotation_short_normalized", intRotations<int16_t>(kShort, 32767)),
           "-", "compare");
  succeeds("rotation_byte_normalized", glbFile("rotation_byte_normalized", intRotations<int8_t>(kByte, 127)), "-",
           "compare");
  succeeds("rotation_unsigned_short_normalized",
           gltfFile("rotation_unsigned_short_normalized", intRotations<uint16_t>(kUnsignedShort, 65535)), "-", "compare");
  fails("rotation_short_not_normalized",
        gltfFile("rotation_short_not_normalized", intRotations<int16_t>(kShort, 32767, false)), 2,
        kOut1 + ": integer componentType 5122 must be normalized");
  failEach(base, {
      {"rotation_float_marked_normalized", [](Doc& d) { d.accessor(1)["normalized"] = true; },
       kOut1 + ": FLOAT accessor marked normalized"},
  });
}

void nodeCases() {
  {
    Doc d = base();
    d.node(1)["children"] = {0};
    fails("node_cycle", gltfFile("node_cycle", d), 2, "node 0 'root': is part of a cycle in the node hierarchy");
  }
  {
    Doc d = base();
    d.j["nodes"].push_back({{"name", "a"}, {"children", {3}}});
    d.j["nodes"].push_back({{"name", "b"}, {"children", {4}}});
    d.j["nodes"].push_back({{"name", "c"}, {"children", {2}}});
    fails("node_cycle_of_three", gltfFile("node_cycle_of_three", d), 2,
          "node 2 'a': is part of a cycle in the node hierarchy");
  }
  {
    Doc d = base();
    d.node(1)["children"] = {1};
    fails("node_own_child", gltfFile("node_own_child", d), 2, "node 1 'child': is its own child");
  }
  {
    Doc d = base();
    d.j["nodes"].push_back({{"name", "leaf"}});
    d.node(0)["children"] = {1, 2};
    d.node(1)["children"] = {2};
    fails("node_two_parents", gltfFile("node_two_parents", d), 2, "node 2 'leaf': has two parents (nodes 0 and 1)");
  }
  {
    Doc d = base();
    d.node(0)["children"] = {1, 2};
    fails("node_child_out_of_range", gltfFile("node_child_out_of_range", d), 2,
          "node 0 'root': child 1 is not a node index in 0..1");
  }
  {
    // A 100,000-deep chain; the root is animated, so every node moves.
    Doc d = base();
    J nodes = J::array();
    const int depth = 100000;
    for (int n = 0; n < depth; ++n) {
      J node = {{"translation", {0, 0.001, 0}}};
      if (n + 1 < depth) node["children"] = {n + 1};
      nodes.push_back(node);
    }
    d.j["nodes"] = nodes;
    succeeds("node_chain_100000", gltfFile("node_chain_100000", d));
  }
}

// The base document as GLB pieces: JSON text (padded) and BIN (padded).
struct GlbParts {
  Bytes file;
  size_t json_length, bin_length;
};
GlbParts baseGlb() {
  Doc d = base();
  const std::string text = glbText(d);
  GlbParts parts;
  parts.file = glb(text, d.bin);
  parts.json_length = get32(parts.file, 12);
  parts.bin_length = get32(parts.file, 20 + parts.json_length);
  return parts;
}

void glbCases() {
  succeeds("glb_valid", glbFile("glb_valid", base()), "-", "compare");
  {
    Doc d = base();
    d.j["buffers"] = J::array({{{"byteLength", 0}}});
    fails("glb_buffer_bytelength_zero", glbFile("glb_buffer_bytelength_zero", d), 2, "buffer 0: byteLength is 0");
  }
  {
    // buffers[0].byteLength is 16 bytes more than the BIN chunk holds.
    Doc d = base();
    d.j["buffers"] = J::array({{{"byteLength", d.bin.size() + 16}}});
    failsLike("glb_short_bin", glbFile("glb_short_bin", d), 2, "buffer 0: .*" + std::to_string(d.bin.size()) + ".*");
  }
  {
    Doc d = base();
    std::string text = glbText(d);
    while (text.size() % 4 != 1) text += ' ';
    writeBytes("cases/glb_json_chunk_misaligned.glb", glb(text, d.bin, false));
    fails("glb_json_chunk_misaligned", "cases/glb_json_chunk_misaligned.glb", 2,
          "GLB: chunk 0 length " + std::to_string(text.size()) + " is not a multiple of 4");
  }
  {
    Doc d = base();
    d.bin.resize(d.bin.size() + 2, 0);
    d.j["buffers"] = J::array({{{"byteLength", d.bin.size()}}});
    std::string text = d.j.dump();
    while (text.size() % 4) text += ' ';
    writeBytes("cases/glb_bin_chunk_misaligned.glb", glb(text, d.bin, false));
    fails("glb_bin_chunk_misaligned", "cases/glb_bin_chunk_misaligned.glb", 2,
          "GLB: chunk 1 length " + std::to_string(d.bin.size()) + " is not a multiple of 4");
  }
  const GlbParts parts = baseGlb();
  const size_t size = parts.file.size();
  {
    Bytes f = parts.file;
    set32(&f, 8, uint32_t(size + 4));
    writeBytes("cases/glb_header_length_too_large.glb", f);
    fails("glb_header_length_too_large", "cases/glb_header_length_too_large.glb", 2,
          "GLB: header length " + std::to_string(size + 4) + " differs from the file size " + std::to_string(size));
  }
  {
    Bytes f = parts.file;
    set32(&f, 8, uint32_t(size - 4));
    writeBytes("cases/glb_header_length_too_small.glb", f);
    fails("glb_header_length_too_small", "cases/glb_header_length_too_small.glb", 2,
          "GLB: header length " + std::to_string(size - 4) + " differs from the file size " + std::to_string(size));
  }
  {
    Bytes f = parts.file;
    set32(&f, 12, 0xFFFFFFF0u);
    writeBytes("cases/glb_json_chunk_length_huge.glb", f);
    fails("glb_json_chunk_length_huge", "cases/glb_json_chunk_length_huge.glb", 2,
          "GLB: chunk 0 of 4294967280 bytes at byte 12 runs past the end of the file");
  }
  {
    Bytes f = parts.file;
    set32(&f, 20 + parts.json_length, uint32_t(parts.bin_length + 4));
    writeBytes("cases/glb_bin_chunk_length_past_end.glb", f);
    fails("glb_bin_chunk_length_past_end", "cases/glb_bin_chunk_length_past_end.glb", 2,
          "GLB: chunk 1 of " + std::to_string(parts.bin_length + 4) + " bytes at byte " +
              std::to_string(20 + parts.json_length) + " runs past the end of the file");
  }
  // Truncation at every chunk boundary: the header's length as it was (differs from
  // the size), and patched to the truncated size (the chunks are then checked).
  const size_t cuts[] = {12, 20, 20 + parts.json_length, 28 + parts.json_length};
  const char* cut_names[] = {"after_header", "after_json_chunk_header", "after_json_chunk", "after_bin_chunk_header"};
  for (int i = 0; i < 4; ++i) {
    Bytes f(parts.file.begin(), parts.file.begin() + long(cuts[i]));
    const std::string name = std::string("glb_truncated_") + cut_names[i];
    writeBytes("cases/" + name + ".glb", f);
    fails(name, "cases/" + name + ".glb", 2,
          i == 0 ? "GLB: truncated header (12 bytes)"
                 : "GLB: header length " + std::to_string(size) + " differs from the file size " + std::to_string(cuts[i]));
    set32(&f, 8, uint32_t(cuts[i]));
    const std::string fixed = name + "_length_fixed";
    writeBytes("cases/" + fixed + ".glb", f);
    const std::string chunk1 = "GLB: chunk 1 of " + std::to_string(parts.bin_length) + " bytes at byte " +
                               std::to_string(20 + parts.json_length) + " runs past the end of the file";
    const std::string expected[] = {"GLB: truncated header (12 bytes)",
                                    "GLB: chunk 0 of " + std::to_string(parts.json_length) +
                                        " bytes at byte 12 runs past the end of the file",
                                    "buffer 0: the GLB has no BIN chunk", chunk1};
    if (i == 2) failsLike(fixed, "cases/" + fixed + ".glb", 2, "buffer 0: .*BIN.*");
    else fails(fixed, "cases/" + fixed + ".glb", 2, expected[i]);
  }
  {
    Bytes f(parts.file.begin(), parts.file.begin() + 11);
    writeBytes("cases/glb_truncated_inside_header.glb", f);
    fails("glb_truncated_inside_header", "cases/glb_truncated_inside_header.glb", 2, "GLB: truncated header (11 bytes)");
  }
  {
    Bytes f = parts.file;
    f[3] = 'X';  // "glTX"
    writeBytes("cases/glb_wrong_magic.glb", f);
    fails("glb_wrong_magic", "cases/glb_wrong_magic.glb", 2,
          "invalid JSON: parse error at line 1, column 1: syntax error while parsing value - invalid literal; last read: 'g'");
  }
  {
    Bytes f = parts.file;
    set32(&f, 4, 1);
    writeBytes("cases/glb_version_1.glb", f);
    fails("glb_version_1", "cases/glb_version_1.glb", 2, "GLB: version 1 is not 2");
  }
  {
    Bytes f = parts.file;
    set32(&f, 16, kBin);
    writeBytes("cases/glb_first_chunk_bin.glb", f);
    fails("glb_first_chunk_bin", "cases/glb_first_chunk_bin.glb", 2, "GLB: the first chunk is not JSON");
  }
  {
    Bytes f = parts.file;
    set32(&f, 24 + parts.json_length, kJson);
    writeBytes("cases/glb_second_json_chunk.glb", f);
    fails("glb_second_json_chunk", "cases/glb_second_json_chunk.glb", 2, "GLB: unexpected chunk 1");
  }
  {
    // An unknown chunk type after BIN: to be ignored (glTF 2.0, GLB chunks).
    Bytes f = parts.file;
    put32(&f, 8);
    put32(&f, 0x54584554);  // "TEXT"
    for (char c : std::string("animopt!")) f.push_back(uint8_t(c));
    set32(&f, 8, uint32_t(f.size()));
    writeBytes("cases/glb_unknown_chunk.glb", f);
    succeeds("glb_unknown_chunk", "cases/glb_unknown_chunk.glb", "-", "compare");
  }
}

void uriCases() {
  const Doc good = base();
  auto external = [&](const std::string& name, const std::string& uri, uint64_t byte_length) {
    Doc d = good;
    d.j["buffers"] = J::array({{{"byteLength", byte_length}, {"uri", uri}}});
    return gltfFile(name, d);
  };
  const uint64_t n = good.bin.size();
  writeBytes("cases/ext_ok.bin", good.bin);
  succeeds("external_buffer", external("external_buffer", "ext_ok.bin", n), "-", "compare");
  failsLike("external_buffer_missing", external("external_buffer_missing", "ext_missing.bin", n), 2,
            "buffer 0: .*ext_missing\\.bin");
  Bytes short_bin(good.bin.begin(), good.bin.end() - 8);
  writeBytes("cases/ext_short.bin", short_bin);
  failsLike("external_buffer_short", external("external_buffer_short", "ext_short.bin", n), 2,
            "buffer 0: .*ext_short\\.bin.*" + std::to_string(n - 8) + ".*");
  Bytes long_bin = good.bin;
  long_bin.resize(long_bin.size() + 100, 0xEE);
  writeBytes("cases/ext_long.bin", long_bin);
  // A file longer than byteLength: the glTF-Validator accepts it (the buffer is
  // its first byteLength bytes); so does this suite.
  succeeds("external_buffer_long", external("external_buffer_long", "ext_long.bin", n), "-", "compare");
  mkdir((g_out + "/cases/adir").c_str(), 0755);
  failsLike("uri_directory", external("uri_directory", "adir", n), 2, "buffer 0: .*adir");
  writeBytes("outside.bin", good.bin);  // exists, but outside the input's folder
  failsLike("uri_escapes_folder", external("uri_escapes_folder", "../outside.bin", n), 2,
            "buffer 0: .*" + literal("../outside.bin"));
  char resolved[PATH_MAX];
  const std::string absolute = realpath(g_out.c_str(), resolved) ? std::string(resolved) + "/outside.bin" : "/outside.bin";
  failsLike("uri_absolute", external("uri_absolute", absolute, n), 2, "buffer 0: .*" + literal(absolute));
  writeBytes("cases/ext space.bin", good.bin);
  succeeds("uri_percent_escape", external("uri_percent_escape", "ext%20space.bin", n), "-", "compare");
  writeBytes("cases/ext%zz.bin", good.bin);  // the undecoded name exists: must not be used
  failsLike("uri_bad_percent_escape", external("uri_bad_percent_escape", "ext%zz.bin", n), 2,
            "buffer 0: .*ext%zz\\.bin.*");
  writeBytes("cases/ext%2.bin", good.bin);
  failsLike("uri_truncated_percent_escape", external("uri_truncated_percent_escape", "ext%2.bin", n), 2,
            "buffer 0: .*ext%2\\.bin.*");
  // A NUL byte, escaped in the JSON or as %00: stat() and open() would read ext_ok.bin.
  fails("buffer_uri_nul", external("buffer_uri_nul", std::string("ext_ok.bin\0.txt", 15), n), 2,
        "buffer 0: URI holds a NUL byte at character 10");
  fails("buffer_uri_percent_nul", external("buffer_uri_percent_nul", "ext_ok.bin%00.txt", n), 2,
        "buffer 0: URI holds a NUL byte at character 10");
  for (const std::string& uri : {std::string("tex.png\0.jpg", 12), std::string("tex.png%00.jpg")}) {
    Doc d = good;
    d.j["images"] = J::array({{{"uri", uri}}});
    const std::string name = uri.find('%') == std::string::npos ? "image_uri_nul" : "image_uri_percent_nul";
    fails(name, gltfFile(name, d), 2, "image 0: URI holds a NUL byte at character 7");
  }
  failsLike("data_uri_bad_base64",
            external("data_uri_bad_base64", "data:application/octet-stream;base64,!!!!" + base64(good.bin).substr(4), n),
            2, "buffer 0: .*base64");
  failsLike("data_uri_wrong_mime", external("data_uri_wrong_mime", "data:text/plain;base64," + base64(good.bin), n), 2,
            "buffer 0: .*(text/plain|MIME|mime)");
  failsLike("data_uri_short", external("data_uri_short", dataUri(short_bin), n), 2,
            "buffer 0: .*" + std::to_string(n - 8) + ".*");
  failsLike("data_uri_no_comma", external("data_uri_no_comma", "data:application/octet-stream;base64", n), 2,
            "buffer 0: .*");
}

void extensionCases() {
  {
    Doc d = base();
    d.j["extensionsUsed"] = {"EXT_frobnicate"};
    d.j["extensionsRequired"] = {"EXT_frobnicate"};
    fails("required_extension_unknown", gltfFile("required_extension_unknown", d), 3,
          "required extension EXT_frobnicate is not supported");
  }
  {
    Doc d = base();
    d.j["extensionsUsed"] = {"EXT_animopt_test"};
    d.node(0)["extensions"] = {{"EXT_animopt_test", {{"value", 42}}}};
    succeeds("used_extension_unknown", gltfFile("used_extension_unknown", d),
             "^warning: .*: extension EXT_animopt_test is unknown", "maker,compare");
  }
  {
    // assimp's marker: an empty object holds no index, so it blocks nothing.
    Doc d = base();
    d.j["extensionsUsed"] = {"FB_ngon_encoding"};
    d.node(0)["extensions"] = {{"FB_ngon_encoding", J::object()}};
    succeeds("used_extension_without_numbers", gltfFile("used_extension_without_numbers", d),
             "^warning: .*: extension FB_ngon_encoding is unknown and holds no number", "maker,compare");
  }
  {
    // A Draco primitive whose compressed bytes are garbage: passed through, never decoded.
    Doc d = base();
    Bytes garbage(64);
    for (size_t i = 0; i < garbage.size(); ++i) garbage[i] = uint8_t(i * 37 + 11);
    const int view = d.view(garbage);
    d.j["accessors"].push_back({{"componentType", kFloat}, {"count", 3}, {"type", "VEC3"},
                                {"min", {-1, -1, -1}}, {"max", {1, 1, 1}}});
    d.j["meshes"] = J::array({{{"primitives",
                               J::array({{{"attributes", {{"POSITION", 3}}},
                                          {"extensions", {{"KHR_draco_mesh_compression",
                                                           {{"bufferView", view}, {"attributes", {{"POSITION", 0}}}}}}}}})}}});
    d.node(0)["mesh"] = 0;
    d.j["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    d.j["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    succeeds("draco_garbage", glbFile("draco_garbage", d), "-", "maker,compare");
  }
  {
    // An image in a bufferView that runs past its buffer: images are never decoded,
    // but the bufferView itself is out of range: invalid input.
    Doc d = base();
    d.j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", d.bin.size() - 8}, {"byteLength", 4096}});
    d.j["images"] = J::array({{{"bufferView", 3}, {"mimeType", "image/png"}}});
    d.j["textures"] = J::array({{{"source", 0}}});
    fails("image_bufferview_past_buffer", glbFile("image_bufferview_past_buffer", d), 2,
          "bufferView 3: bytes " + std::to_string(d.bin.size() - 8) + ".." + std::to_string(d.bin.size() - 8 + 4096) +
              " exceed buffer 0 (" + std::to_string(d.bin.size()) + " bytes)");
  }
  {
    // An image URI naming a directory (tinygltf would allocate 2^63 bytes): never read.
    Doc d = base();
    d.j["images"] = J::array({{{"uri", "adir"}}});
    d.j["textures"] = J::array({{{"source", 0}}});
    succeeds("image_uri_directory", gltfFile("image_uri_directory", d), "-", "compare");
  }
}

void jsonCases() {
  auto nested = [](size_t extra_depth) {
    Doc d = base();
    d.j["extras"] = "@@NEST@@";
    std::string text = gltfText(d);
    std::string nest(extra_depth, '[');
    nest += std::string(extra_depth, ']');
    return replaceAll(text, "\"@@NEST@@\"", nest);
  };
  writeText("cases/json_nesting_1000000.gltf", nested(1000000 - 1));
  fails("json_nesting_1000000", "cases/json_nesting_1000000.gltf", 2, "JSON nested deeper than 512 levels");
  writeText("cases/json_nesting_512.gltf", nested(511));  // the root object is level 1
  succeeds("json_nesting_512", "cases/json_nesting_512.gltf");
  writeText("cases/json_nesting_513.gltf", nested(512));
  fails("json_nesting_513", "cases/json_nesting_513.gltf", 2, "JSON nested deeper than 512 levels");
  {
    const size_t mb50 = size_t(50) << 20;
    writeText("cases/whitespace_50mb.gltf", std::string(mb50, ' '));
    fails("whitespace_50mb", "cases/whitespace_50mb.gltf", 2,
          "invalid JSON: parse error at line 1, column " + std::to_string(mb50 + 1) +
              ": syntax error while parsing value - unexpected end of input; expected '[', '{', or a literal");
    Doc d = base();
    std::string text = gltfText(d);
    std::string padded = std::string(mb50 / 2, ' ') + text.substr(0, 1) + std::string(mb50 / 4, '\n') + text.substr(1) +
                         std::string(mb50 / 4, '\t');
    writeText("cases/whitespace_50mb_around_json.gltf", padded);
    succeeds("whitespace_50mb_around_json", "cases/whitespace_50mb_around_json.gltf", "-", "compare");
  }
  {
    Doc d = base();
    // glTF 2.0 says "UTF-8 without BOM" (the glTF-Validator: INVALID_JSON); the BOM is
    // unambiguous and the output has none, so accepting it is the chosen outcome.
    writeText("cases/utf8_bom.gltf", "\xEF\xBB\xBF" + gltfText(d));
    succeeds("utf8_bom", "cases/utf8_bom.gltf", "-", "compare");
  }
  {
    Doc d = base();
    d.node(0)["name"] = "@@NAME@@";
    std::string text = replaceAll(gltfText(d), "@@NAME@@", "ro\xC3\x28t");  // C3 28: a broken 2-byte sequence
    writeText("cases/invalid_utf8_name.gltf", text);
    const size_t column = text.find("ro\xC3") + 4;
    fails("invalid_utf8_name", "cases/invalid_utf8_name.gltf", 2,
          "invalid JSON: parse error at line 1, column " + std::to_string(column) +
              ": syntax error while parsing value - invalid string: ill-formed UTF-8 byte; last read: '\"ro\xC3\x28'");
  }
  {
    // Fuzz finding (fuzz_load_json, 2026-12-14): an EXT_meshopt_compression buffer
    // whose "fallback" is a string, not a boolean, threw a JSON type error out of
    // loadMemory. It is not a fallback: a buffer without a uri in a .gltf.
    Doc d = base();
    d.j["extensionsUsed"] = {"EXT_meshopt_compression"};
    d.j["extensionsRequired"] = {"EXT_meshopt_compression"};
    d.j["buffers"] = J::array({{{"byteLength", d.bin.size()}, {"uri", dataUri(d.bin)}},
                               {{"byteLength", 16}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", "skin"}}}}}}});
    fails("meshopt_fallback_not_boolean", gltfFile("meshopt_fallback_not_boolean", d), 2, "buffer 1: 'uri' is missing");
  }
  {
    Doc d = base();
    d.node(0)["name"] = std::string("a\0b", 3);  // written as \u0000
    succeeds("nul_escaped_in_name", gltfFile("nul_escaped_in_name", d), "-", "maker");
  }
  {
    Doc d = base();
    d.node(0)["name"] = "@@NAME@@";
    std::string text = replaceAll(gltfText(d), "@@NAME@@", std::string("a\0b", 3));
    writeText("cases/nul_raw_in_name.gltf", text);
    const size_t column = text.find(std::string("a\0b", 3)) + 2;
    fails("nul_raw_in_name", "cases/nul_raw_in_name.gltf", 2,
          "invalid JSON: parse error at line 1, column " + std::to_string(column) +
              ": syntax error while parsing value - invalid string: control character U+0000 (NUL) must be escaped to "
              "\\u0000; last read: '\"a<U+0000>'");
  }
}

// ---------------------------------------------------------------- output checks

bool readGlb(const std::string& path, J* json, Bytes* bin, std::string* why) {
  std::ifstream file(path, std::ios::binary);
  Bytes bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (bytes.size() < 20 || get32(bytes, 0) != kMagic) return *why = "not a GLB", false;
  const size_t json_length = get32(bytes, 12);
  if (20 + json_length > bytes.size()) return *why = "bad JSON chunk", false;
  try {
    *json = J::parse(bytes.begin() + 20, bytes.begin() + long(20 + json_length));
  } catch (const std::exception& e) {
    return *why = e.what(), false;
  }
  const size_t at = 20 + json_length;
  if (at + 8 <= bytes.size()) {
    const size_t bin_length = get32(bytes, at);
    if (at + 8 + bin_length > bytes.size()) return *why = "bad BIN chunk", false;
    bin->assign(bytes.begin() + long(at + 8), bytes.begin() + long(at + 8 + bin_length));
  }
  return true;
}

// Float, normalized SHORT or normalized BYTE accessor values, as read (tight or
// strided; no sparse); *size_out: bytes a component.
bool floatValues(const J& root, const Bytes& bin, size_t a, std::vector<float>* out, std::string* why,
                 size_t* size_out = nullptr) {
  constexpr int kShortCode = 5122, kByteCode = 5120;
  const J& acc = root["accessors"][a];
  const int code = acc.value("componentType", 0);
  const bool is_short = code == kShortCode && acc.value("normalized", false);
  const bool is_byte = code == kByteCode && acc.value("normalized", false);
  if ((code != kFloat && !is_short && !is_byte) || !acc.contains("bufferView"))
    return *why = "not a float, normalized short or normalized byte accessor", false;
  const size_t size = is_byte ? 1 : is_short ? 2 : 4;
  if (size_out != nullptr) *size_out = size;
  const std::string type = acc["type"];
  const size_t components = type == "SCALAR" ? 1 : type == "VEC3" ? 3 : 4;
  const J& view = root["bufferViews"][size_t(acc["bufferView"])];
  const size_t stride = view.value("byteStride", components * size);
  const size_t start = view.value("byteOffset", size_t(0)) + acc.value("byteOffset", size_t(0));
  const size_t count = acc["count"];
  for (size_t i = 0; i < count; ++i)
    for (size_t c = 0; c < components; ++c) {
      const size_t at = start + i * stride + c * size;
      if (at + size > bin.size()) return *why = "accessor past the BIN chunk", false;
      if (is_byte) {
        int8_t v;
        std::memcpy(&v, bin.data() + at, 1);
        out->push_back(std::max(float(v) / 127.0f, -1.0f));
      } else if (is_short) {
        int16_t v;
        std::memcpy(&v, bin.data() + at, 2);
        out->push_back(std::max(float(v) / 32767.0f, -1.0f));
      } else {
        float v;
        std::memcpy(&v, bin.data() + at, 4);
        out->push_back(v);
      }
    }
  return true;
}

int check(const std::string& name, const std::string& path) {
  J root;
  Bytes bin;
  std::string why;
  auto failWith = [&](const std::string& reason) {
    std::printf("check %s: %s\n", name.c_str(), reason.c_str());
    return 1;
  };
  if (!readGlb(path, &root, &bin, &why)) return failWith(why);
  if (name == "rotation_length_two") {
    for (const J& channel : root["animations"][0]["channels"]) {
      if (channel["target"]["path"] != "rotation") continue;
      const size_t output = root["animations"][0]["samplers"][size_t(channel["sampler"])]["output"];
      std::vector<float> q;
      size_t size = 4;
      if (!floatValues(root, bin, output, &q, &why, &size)) return failWith(why);
      // BYTE keys are the nearest roundings counting the length: within a step.
      const double slack = size == 1 ? 1.0 / 127 : 1e-4;
      for (size_t k = 0; k + 3 < q.size(); k += 4) {
        const double length = std::sqrt(double(q[k]) * q[k] + double(q[k + 1]) * q[k + 1] + double(q[k + 2]) * q[k + 2] +
                                         double(q[k + 3]) * q[k + 3]);
        if (std::fabs(length - 1.0) > slack) return failWith("rotation key " + std::to_string(k / 4) + " has length " +
                                                             std::to_string(length));
      }
      return 0;
    }
    return failWith("no rotation channel in the output");
  }
  if (name == "used_extension_unknown") {
    const J used = root.value("extensionsUsed", J::array());
    if (std::find(used.begin(), used.end(), J("EXT_animopt_test")) == used.end())
      return failWith("extensionsUsed lost EXT_animopt_test");
    if (root["nodes"][0].value("extensions", J::object()).value("EXT_animopt_test", J::object()).value("value", 0) != 42)
      return failWith("nodes[0].extensions.EXT_animopt_test lost");
    return 0;
  }
  if (name == "used_extension_without_numbers") {
    if (root.value("extensionsUsed", J::array()) != J::array({"FB_ngon_encoding"}))
      return failWith("extensionsUsed lost FB_ngon_encoding");
    if (root["nodes"][0].value("extensions", J::object()).value("FB_ngon_encoding", J()) != J::object())
      return failWith("nodes[0].extensions.FB_ngon_encoding changed");
    return 0;
  }
  if (name == "draco_garbage") {
    const J& ext = root["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"];
    const J& view = root["bufferViews"][size_t(ext["bufferView"])];
    const size_t offset = view.value("byteOffset", size_t(0)), length = view["byteLength"];
    if (length != 64 || offset + length > bin.size()) return failWith("the Draco bufferView changed size");
    for (size_t i = 0; i < 64; ++i)
      if (bin[offset + i] != uint8_t(i * 37 + 11)) return failWith("the Draco bytes changed at byte " + std::to_string(i));
    return 0;
  }
  if (name == "nul_escaped_in_name") {
    if (root["nodes"][0].value("name", std::string()) != std::string("a\0b", 3)) return failWith("the name changed");
    return 0;
  }
  return failWith("no check for this case");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--check") return check(argv[2], argv[3]);
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_malformed OUT_DIR | make_malformed --check NAME OUTPUT.glb\n");
    return 1;
  }
  g_out = argv[1];
  mkdir(g_out.c_str(), 0755);
  mkdir((g_out + "/cases").c_str(), 0755);
  indexCases();
  referenceCases();
  skinCases();
  assetCases();
  sparseCases();
  rangeCases();
  timeAndValueCases();
  rotationCases();
  nodeCases();
  glbCases();
  uriCases();
  extensionCases();
  jsonCases();
  std::ofstream manifest(g_out + "/cases.tsv");
  for (const Case& c : g_cases)
    manifest << c.name << '\t' << c.file << '\t' << c.code << '\t' << c.regex << '\t' << c.warning << '\t' << c.checks
             << '\n';
  std::printf("%zu cases in %s\n", g_cases.size(), (g_out + "/cases.tsv").c_str());
  return manifest ? 0 : 1;
}
