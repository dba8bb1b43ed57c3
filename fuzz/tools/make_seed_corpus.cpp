// Writes the committed seed corpora of the fuzz targets (fuzz/corpus/<target>/) from
// samples/rigid.gltf and small generated documents. Run by fuzz/make_corpus.sh:
//   make_seed_corpus <repo root> <corpus folder>
// Deterministic: the same files every time.
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../glb_builder.h"

namespace {

using Json = nlohmann::ordered_json;
using animopt::fuzz::makeGlb;

constexpr int kFloat = 5126, kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123,
              kUnsignedInt = 5125;

std::string base64(const std::vector<uint8_t>& bytes) {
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

std::vector<uint8_t> unbase64(const std::string& text) {
  std::vector<uint8_t> out;
  uint32_t acc = 0;
  int bits = 0;
  for (char c : text) {
    int v = -1;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+') v = 62;
    else if (c == '/') v = 63;
    else continue;
    acc = (acc << 6) | uint32_t(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(uint8_t(acc >> bits));
    }
  }
  return out;
}

// A document under construction: JSON plus one binary buffer (buffer 0).
struct Doc {
  Json json = {{"asset", {{"version", "2.0"}, {"generator", "animopt fuzz/tools/make_seed_corpus"}}}};
  std::vector<uint8_t> bin;

  size_t view(const void* data, size_t bytes, int stride = 0) {
    while (bin.size() % 4) bin.push_back(0);
    const size_t at = bin.size();
    const uint8_t* p = static_cast<const uint8_t*>(data);
    bin.insert(bin.end(), p, p + bytes);
    Json v = {{"buffer", 0}, {"byteOffset", at}, {"byteLength", bytes}};
    if (stride) v["byteStride"] = stride;
    json["bufferViews"].push_back(v);
    return json["bufferViews"].size() - 1;
  }
  size_t accessor(Json a) {
    json["accessors"].push_back(a);
    return json["accessors"].size() - 1;
  }
  size_t floats(const std::vector<float>& v, const char* type, bool minmax = false) {
    const size_t n = std::string(type) == "SCALAR" ? 1 : std::string(type) == "VEC3" ? 3 : 4;
    Json a = {{"bufferView", view(v.data(), v.size() * 4)}, {"componentType", kFloat}, {"count", v.size() / n},
              {"type", type}};
    if (minmax) {
      Json lo = Json::array(), hi = Json::array();
      for (size_t c = 0; c < n; ++c) {
        float mn = v[c], mx = v[c];
        for (size_t i = c; i < v.size(); i += n) mn = std::min(mn, v[i]), mx = std::max(mx, v[i]);
        lo.push_back(mn);
        hi.push_back(mx);
      }
      a["min"] = lo;
      a["max"] = hi;
    }
    return accessor(a);
  }
  void sampler(size_t anim, size_t input, size_t output, const char* interp, int node, const char* path) {
    Json& a = json["animations"][anim];
    a["samplers"].push_back({{"input", input}, {"output", output}, {"interpolation", interp}});
    a["channels"].push_back({{"sampler", a["samplers"].size() - 1}, {"target", {{"node", node}, {"path", path}}}});
  }
  std::string gltfText() const {
    Json j = json;
    j["buffers"] = Json::array({{{"byteLength", bin.size()},
                                 {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
    return j.dump(1);
  }
  std::vector<uint8_t> glb() const {
    Json j = json;
    j["buffers"] = Json::array({{{"byteLength", (bin.size() + 3) & ~size_t(3)}}});
    return makeGlb(j.dump(), bin);
  }
};

std::vector<float> times(int n, float dt = 1.0f / 30.0f) {
  std::vector<float> t;
  for (int i = 0; i < n; ++i) t.push_back(float(i) * dt);
  return t;
}

void quat(std::vector<float>* out, double angle, double ax, double ay, double az) {
  const double len = std::sqrt(ax * ax + ay * ay + az * az), s = std::sin(angle / 2) / len;
  out->insert(out->end(), {float(ax * s), float(ay * s), float(az * s), float(std::cos(angle / 2))});
}

Json chain(int nodes) {
  Json list = Json::array();
  for (int i = 0; i < nodes; ++i) {
    Json n = {{"name", "joint" + std::to_string(i)}};
    if (i + 1 < nodes) n["children"] = {i + 1};
    if (i > 0) n["translation"] = {0.0, 0.5, 0.0};
    list.push_back(n);
  }
  return list;
}

// LINEAR translation + rotation + STEP scale on a 3-joint chain, a second animation
// with CUBICSPLINE.
Doc basicDoc() {
  Doc d;
  d.json["scene"] = 0;
  d.json["scenes"] = Json::array({{{"nodes", {0}}}});
  d.json["nodes"] = chain(3);
  d.json["animations"] = Json::array({{{"name", "walk"}}, {{"name", "cubic"}}});
  const size_t t12 = d.floats(times(12), "SCALAR", true);
  std::vector<float> tr, rot, sc;
  for (int i = 0; i < 12; ++i) {
    tr.insert(tr.end(), {float(i) * 0.1f, float(std::sin(i * 0.3)), 0.0f});
    quat(&rot, 0.2 * i, 0, 0, 1);
  }
  for (int i = 0; i < 12; ++i) sc.insert(sc.end(), {1.0f + (i / 4) * 0.5f, 1.0f, 1.0f});
  d.sampler(0, t12, d.floats(tr, "VEC3"), "LINEAR", 0, "translation");
  d.sampler(0, t12, d.floats(rot, "VEC4"), "LINEAR", 1, "rotation");
  d.sampler(0, t12, d.floats(sc, "VEC3"), "STEP", 2, "scale");
  const size_t t6 = d.floats(times(6, 0.25f), "SCALAR", true);
  std::vector<float> crot, ctr;
  for (int i = 0; i < 6; ++i) {
    crot.insert(crot.end(), {0, 0, 0, 0});
    quat(&crot, 0.4 * i, 1, 0, 0);
    crot.insert(crot.end(), {0, 0, 0, 0});
    ctr.insert(ctr.end(), {0.1f, 0, 0, 0, float(i) * 0.2f, 0, 0.1f, 0, 0});
  }
  d.sampler(1, t6, d.floats(crot, "VEC4"), "CUBICSPLINE", 1, "rotation");
  d.sampler(1, t6, d.floats(ctr, "VEC3"), "CUBICSPLINE", 2, "translation");
  return d;
}

// Morph weights (2 targets) in floats and in normalized unsigned bytes.
Doc morphDoc() {
  Doc d;
  d.json["scene"] = 0;
  d.json["scenes"] = Json::array({{{"nodes", {0, 1}}}});
  const size_t pos = d.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", true);
  const size_t t0 = d.floats({0.1f, 0, 0, 0, 0.2f, 0, 0, 0, 0}, "VEC3", true);
  const size_t t1 = d.floats({0, 0, 0.3f, 0, 0, 0, 0, 0, 0.1f}, "VEC3", true);
  d.json["meshes"] = Json::array(
      {{{"primitives", Json::array({{{"attributes", {{"POSITION", pos}}},
                                     {"targets", Json::array({{{"POSITION", t0}}, {{"POSITION", t1}}})}}})},
        {"weights", {0.0, 0.0}}}});
  d.json["nodes"] = Json::array({{{"name", "face"}, {"mesh", 0}}, {{"name", "face2"}, {"mesh", 0}}});
  d.json["animations"] = Json::array({{{"name", "morph"}}});
  const size_t t = d.floats(times(10), "SCALAR", true);
  std::vector<float> w;
  std::vector<uint8_t> wq;
  for (int i = 0; i < 10; ++i) {
    w.insert(w.end(), {float(i) / 9.0f, float(i % 3) / 2.0f});
    wq.insert(wq.end(), {uint8_t(i * 25), uint8_t(255 - i * 25)});
  }
  d.sampler(0, t, d.floats(w, "SCALAR"), "LINEAR", 0, "weights");
  const size_t v = d.view(wq.data(), wq.size());
  d.sampler(0, t,
            d.accessor({{"bufferView", v}, {"componentType", kUnsignedByte}, {"normalized", true}, {"count", wq.size()},
                        {"type", "SCALAR"}}),
            "STEP", 1, "weights");
  return d;
}

// Quantized rotations (normalized short and byte), a node matrix, a skin.
Doc quantizedSkinDoc() {
  Doc d;
  d.json["scene"] = 0;
  d.json["scenes"] = Json::array({{{"nodes", {0}}}});
  Json nodes = chain(4);
  nodes[3].erase("translation");
  nodes[3]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0.5, 0, 1};
  nodes.push_back({{"name", "skinned"}, {"skin", 0}, {"mesh", 0}});
  d.json["nodes"] = nodes;
  d.json["scenes"][0]["nodes"] = {0, 4};
  const size_t pos = d.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", true);
  d.json["meshes"] = Json::array({{{"primitives", Json::array({{{"attributes", {{"POSITION", pos}}}}})}}});
  std::vector<float> ibm;
  for (int j = 0; j < 3; ++j) ibm.insert(ibm.end(), {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -0.5f * j, 0, 1});
  const size_t ibm_accessor = d.accessor({{"bufferView", d.view(ibm.data(), ibm.size() * 4)},
                                          {"componentType", kFloat},
                                          {"count", 3},
                                          {"type", "MAT4"}});
  d.json["skins"] = Json::array({{{"name", "rig"}, {"joints", {0, 1, 2}}, {"inverseBindMatrices", ibm_accessor}}});
  d.json["animations"] = Json::array({{{"name", "quantized"}}});
  const size_t t = d.floats(times(16), "SCALAR", true);
  std::vector<int16_t> qs;
  std::vector<int8_t> qb;
  for (int i = 0; i < 16; ++i) {
    std::vector<float> q;
    quat(&q, 0.1 * i, 0, 1, 0);
    for (float c : q) qs.push_back(int16_t(std::lround(c * 32767)));
    quat(&q, -0.15 * i, 1, 0, 0);
    for (int c = 4; c < 8; ++c) qb.push_back(int8_t(std::lround(q[c] * 127)));
  }
  d.sampler(0, t,
            d.accessor({{"bufferView", d.view(qs.data(), qs.size() * 2)}, {"componentType", kShort}, {"normalized", true},
                        {"count", 16}, {"type", "VEC4"}}),
            "LINEAR", 1, "rotation");
  d.sampler(0, t,
            d.accessor({{"bufferView", d.view(qb.data(), qb.size())}, {"componentType", kByte}, {"normalized", true},
                        {"count", 16}, {"type", "VEC4"}}),
            "LINEAR", 2, "rotation");
  return d;
}

// A sparse output accessor (on a bufferView and without), a strided bufferView, a
// sampler shared by two channels and a KHR_animation_pointer channel (passed through).
Doc sparseDoc() {
  Doc d;
  d.json["scene"] = 0;
  d.json["scenes"] = Json::array({{{"nodes", {0, 2}}}});
  d.json["nodes"] = chain(2);
  d.json["nodes"].push_back({{"name", "other"}});
  d.json["extensionsUsed"] = {"KHR_animation_pointer"};
  d.json["animations"] = Json::array({{{"name", "sparse"}}});
  const size_t t = d.floats(times(8), "SCALAR", true);
  std::vector<float> base(24, 0.0f);
  for (int i = 0; i < 8; ++i) base[3 * i] = float(i) * 0.05f;
  const std::vector<uint16_t> idx = {2, 5};
  const std::vector<float> vals = {0.5f, 0.5f, 0.0f, -0.25f, 0.1f, 0.0f};
  const size_t iv = d.view(idx.data(), 4), vv = d.view(vals.data(), vals.size() * 4);
  const size_t out = d.accessor({{"bufferView", d.view(base.data(), base.size() * 4)},
                                 {"componentType", kFloat},
                                 {"count", 8},
                                 {"type", "VEC3"},
                                 {"sparse", {{"count", 2},
                                             {"indices", {{"bufferView", iv}, {"componentType", kUnsignedShort}}},
                                             {"values", {{"bufferView", vv}}}}}});
  d.sampler(0, t, out, "LINEAR", 0, "translation");
  // The same sampler on a second node.
  d.json["animations"][0]["channels"].push_back({{"sampler", 0}, {"target", {{"node", 2}, {"path", "translation"}}}});
  // Sparse without bufferView: zeros plus two keys.
  const std::vector<uint32_t> idx2 = {1, 6};
  const std::vector<float> vals2 = {0.0f, 0.0f, 0.3f, 0.0f, 0.3f, 0.0f};
  const size_t out2 = d.accessor({{"componentType", kFloat},
                                  {"count", 8},
                                  {"type", "VEC3"},
                                  {"sparse", {{"count", 2},
                                              {"indices", {{"bufferView", d.view(idx2.data(), 8)}, {"componentType", kUnsignedInt}}},
                                              {"values", {{"bufferView", d.view(vals2.data(), 24)}}}}}});
  d.sampler(0, t, out2, "LINEAR", 1, "scale");
  // Strided rotations (stride 20).
  std::vector<float> strided;
  for (int i = 0; i < 8; ++i) {
    quat(&strided, 0.3 * i, 0, 0, 1);
    strided.push_back(-1.0f);
  }
  d.sampler(0, t,
            d.accessor({{"bufferView", d.view(strided.data(), strided.size() * 4, 20)}, {"componentType", kFloat},
                        {"count", 8}, {"type", "VEC4"}}),
            "LINEAR", 1, "rotation");
  // KHR_animation_pointer: no node.
  const std::vector<float> scalar = {0, 1, 0, 1, 0, 1, 0, 1};
  Json& a = d.json["animations"][0];
  a["samplers"].push_back({{"input", t}, {"output", d.floats(scalar, "SCALAR")}, {"interpolation", "LINEAR"}});
  a["channels"].push_back({{"sampler", a["samplers"].size() - 1},
                           {"target", {{"path", "pointer"},
                                       {"extensions", {{"KHR_animation_pointer", {{"pointer", "/materials/0/alphaCutoff"}}}}}}}});
  return d;
}

// EXT_meshopt_compression: translations compressed (filter NONE), rotations with the
// QUATERNION filter; buffer 1 is the fallback (no data).
Doc meshoptDoc() {
  Doc d;
  d.json["scene"] = 0;
  d.json["scenes"] = Json::array({{{"nodes", {0}}}});
  d.json["nodes"] = chain(2);
  d.json["extensionsUsed"] = {"EXT_meshopt_compression"};
  d.json["extensionsRequired"] = {"EXT_meshopt_compression"};
  d.json["animations"] = Json::array({{{"name", "meshopt"}}});
  const int n = 20;
  const size_t t = d.floats(times(n), "SCALAR", true);
  std::vector<float> tr, rot;
  for (int i = 0; i < n; ++i) {
    tr.insert(tr.end(), {float(std::cos(i * 0.2)), float(i) * 0.01f, 0.0f});
    quat(&rot, 0.05 * i * i, 0.2, 1, 0);
  }
  auto compressed = [&](const void* raw, size_t count, size_t stride, const char* filter) {
    std::vector<uint8_t> enc(meshopt_encodeVertexBufferBound(count, stride));
    enc.resize(meshopt_encodeVertexBuffer(enc.data(), enc.size(), raw, count, stride));
    while (d.bin.size() % 4) d.bin.push_back(0);
    const size_t at = d.bin.size();
    d.bin.insert(d.bin.end(), enc.begin(), enc.end());
    Json ext = {{"buffer", 0}, {"byteOffset", at}, {"byteLength", enc.size()}, {"byteStride", stride},
                {"count", count}, {"mode", "ATTRIBUTES"}};
    if (filter) ext["filter"] = filter;
    d.json["bufferViews"].push_back({{"buffer", 1},
                                     {"byteLength", count * stride},
                                     {"byteStride", stride},
                                     {"extensions", {{"EXT_meshopt_compression", ext}}}});
    return d.json["bufferViews"].size() - 1;
  };
  const size_t tv = compressed(tr.data(), n, 12, nullptr);
  d.sampler(0, t, d.accessor({{"bufferView", tv}, {"componentType", kFloat}, {"count", n}, {"type", "VEC3"}}), "LINEAR", 0,
            "translation");
  std::vector<int16_t> quat_encoded(size_t(n) * 4);
  meshopt_encodeFilterQuat(quat_encoded.data(), n, 8, 12, rot.data());
  const size_t rv = compressed(quat_encoded.data(), n, 8, "QUATERNION");
  d.sampler(0, t,
            d.accessor({{"bufferView", rv}, {"componentType", kShort}, {"normalized", true}, {"count", n}, {"type", "VEC4"}}),
            "LINEAR", 1, "rotation");
  return d;
}


std::string gltfWithFallback(const Doc& d) {
  Json j = d.json;
  j["buffers"] = Json::array({{{"byteLength", d.bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(d.bin)}},
                              {{"byteLength", 4096}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}}});
  return j.dump(1);
}
std::vector<uint8_t> glbWithFallback(const Doc& d) {
  Json j = d.json;
  j["buffers"] = Json::array({{{"byteLength", (d.bin.size() + 3) & ~size_t(3)}},
                              {{"byteLength", 4096}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}}});
  return makeGlb(j.dump(), d.bin);
}

bool write(const std::string& path, const void* data, size_t size) {
  std::ofstream out(path, std::ios::binary);
  out.write(static_cast<const char*>(data), std::streamsize(size));
  if (!out) std::fprintf(stderr, "cannot write %s\n", path.c_str());
  return bool(out);
}
bool write(const std::string& path, const std::string& s) { return write(path, s.data(), s.size()); }
bool write(const std::string& path, const std::vector<uint8_t>& v) { return write(path, v.data(), v.size()); }
std::vector<uint8_t> prefixed(std::vector<uint8_t> bytes, std::vector<uint8_t> prefix) {
  prefix.insert(prefix.end(), bytes.begin(), bytes.end());
  return prefix;
}

// A fuzz_simplify input: header bytes then keys (u16 delta + i16 values).
std::vector<uint8_t> simplifySeed(uint8_t b0, uint8_t b1, uint8_t b2, uint8_t b3, int keys, int stride, int variant) {
  std::vector<uint8_t> out = {b0, b1, b2, b3, 100};
  for (int k = 0; k < keys; ++k) {
    const uint16_t delta = uint16_t(variant == 1 ? (k * 977) % 4000 : 135);
    out.push_back(uint8_t(delta));
    out.push_back(uint8_t(delta >> 8));
    for (int i = 0; i < stride; ++i) {
      double v = std::sin(0.15 * k + i) * (variant == 2 ? 0.01 : 1.0) + (variant == 3 ? (k % 5 == 0) : 0);
      const int16_t q = int16_t(std::lround(v * 1024));
      out.push_back(uint8_t(q));
      out.push_back(uint8_t(uint16_t(q) >> 8));
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: make_seed_corpus <repo root> <corpus folder>\n");
    return 1;
  }
  const std::string root = argv[1], out = argv[2];
  bool ok = true;
  std::ifstream rigid_in(root + "/samples/rigid.gltf", std::ios::binary);
  std::stringstream rigid_text;
  rigid_text << rigid_in.rdbuf();
  const std::string rigid = rigid_text.str();
  if (rigid.empty()) {
    std::fprintf(stderr, "cannot read samples/rigid.gltf\n");
    return 1;
  }
  // rigid.gltf as a .glb: its data-URI buffer becomes the BIN chunk.
  Json rigid_json = Json::parse(rigid);
  const std::string uri = rigid_json["buffers"][0]["uri"].get<std::string>();
  const std::vector<uint8_t> rigid_bin = unbase64(uri.substr(uri.find(',') + 1));
  rigid_json["buffers"][0].erase("uri");
  rigid_json["buffers"][0]["byteLength"] = (rigid_bin.size() + 3) & ~size_t(3);
  const std::vector<uint8_t> rigid_glb = makeGlb(rigid_json.dump(), rigid_bin);

  const Doc docs[4] = {basicDoc(), morphDoc(), quantizedSkinDoc(), sparseDoc()};
  const char* names[4] = {"basic", "morph", "quantized_skin", "sparse"};
  const Doc meshopt = meshoptDoc();

  // fuzz_load_json and fuzz_pipeline: .gltf texts (the pipeline also gets the .glb).
  for (const char* target : {"fuzz_load_json", "fuzz_pipeline"}) {
    const std::string dir = out + "/" + target + "/";
    ok &= write(dir + "rigid.gltf", rigid);
    for (int i = 0; i < 4; ++i) ok &= write(dir + names[i] + ".gltf", docs[i].gltfText());
    ok &= write(dir + "meshopt.gltf", gltfWithFallback(meshopt));
  }
  ok &= write(out + "/fuzz_load_json/minimal.gltf", std::string("{\"asset\":{\"version\":\"2.0\"}}"));
  ok &= write(out + "/fuzz_pipeline/rigid.glb", rigid_glb);
  for (int i = 0; i < 4; ++i) ok &= write(out + "/fuzz_pipeline/" + names[i] + ".glb", docs[i].glb());
  ok &= write(out + "/fuzz_pipeline/meshopt.glb", glbWithFallback(meshopt));

  // fuzz_load_glb: mode 0 (a whole .glb), mode 1 (u16 JSON length, JSON, BIN) and
  // template modes 2 and 3 (parameter bytes, then BIN / compressed bytes).
  const std::string glb_dir = out + "/fuzz_load_glb/";
  ok &= write(glb_dir + "raw_rigid", prefixed(rigid_glb, {0}));
  for (int i = 0; i < 4; ++i) ok &= write(glb_dir + "raw_" + names[i], prefixed(docs[i].glb(), {0}));
  ok &= write(glb_dir + "raw_meshopt", prefixed(glbWithFallback(meshopt), {0}));
  for (int i = 0; i < 4; ++i) {
    Json j = docs[i].json;
    j["buffers"] = Json::array({{{"byteLength", (docs[i].bin.size() + 3) & ~size_t(3)}}});
    const std::string text = j.dump();
    std::vector<uint8_t> seed = {1, uint8_t(text.size()), uint8_t(text.size() >> 8)};
    seed.insert(seed.end(), text.begin(), text.end());
    seed.insert(seed.end(), docs[i].bin.begin(), docs[i].bin.end());
    while (seed.size() % 4 != 3) seed.push_back(0);
    ok &= write(glb_dir + "chunks_" + names[i], seed);
  }
  for (int shape : {0x00, 0x01, 0x02, 0x03, 0x05, 0x09, 0x11, 0x21, 0x31, 0x41, 0x13, 0x23}) {
    for (uint8_t flags : {0x00, 0x04, 0x12}) {
      std::vector<uint8_t> seed = {2, uint8_t(shape), flags, 0x31, 12};
      for (int i = 0; i < 480; ++i) seed.push_back(uint8_t((i * 37 + shape) ^ (i >> 3)));
      char name[64];
      std::snprintf(name, sizeof name, "template_%02x_%02x", shape, flags);
      ok &= write(glb_dir + name, seed);
    }
  }
  {
    // Template mode 3 with real compressed streams: filter NONE (translation floats),
    // QUATERNION and EXPONENTIAL.
    const int n = 12;
    std::vector<float> tr;
    for (int i = 0; i < n; ++i) tr.insert(tr.end(), {float(i) * 0.1f, 0.5f, float(std::sin(i))});
    std::vector<uint8_t> enc(meshopt_encodeVertexBufferBound(n, 12));
    enc.resize(meshopt_encodeVertexBuffer(enc.data(), enc.size(), tr.data(), n, 12));
    std::vector<uint8_t> seed = {3, 0x00, 0x00, 0x00, uint8_t(n - 1)};
    seed.insert(seed.end(), enc.begin(), enc.end());
    ok &= write(glb_dir + "meshopt_none", seed);
    seed[2] = 0x40;  // EXPONENTIAL
    ok &= write(glb_dir + "meshopt_exponential", seed);
    std::vector<float> rot;
    for (int i = 0; i < n; ++i) quat(&rot, 0.2 * i, 0, 1, 0);
    std::vector<int16_t> q(size_t(n) * 4);
    meshopt_encodeFilterQuat(q.data(), n, 8, 12, rot.data());
    std::vector<uint8_t> enc2(meshopt_encodeVertexBufferBound(n, 8));
    enc2.resize(meshopt_encodeVertexBuffer(enc2.data(), enc2.size(), q.data(), n, 8));
    std::vector<uint8_t> seed2 = {3, 0x01, 0x20, 0x00, uint8_t(n - 1)};
    seed2.insert(seed2.end(), enc2.begin(), enc2.end());
    ok &= write(glb_dir + "meshopt_quaternion", seed2);
  }

  // fuzz_simplify: every path x interpolation, a few value shapes and tolerances.
  const std::string simplify_dir = out + "/fuzz_simplify/";
  for (int path = 0; path < 4; ++path)
    for (int interp = 0; interp < 3; ++interp)
      for (int variant = 0; variant < 4; ++variant) {
        const int dim = path == 1 ? 4 : path == 3 ? 2 : 3;
        const int stride = interp == 2 ? 3 * dim : dim;
        const uint8_t b0 = uint8_t(path | (interp << 2) | ((variant == 3 ? 2 : 0) << 4) | (variant == 1 ? 64 : 0));
        const uint8_t tol_exp = uint8_t(variant == 0 ? 3 : variant == 1 ? 2 : variant == 2 ? 0 : 4);
        char name[64];
        std::snprintf(name, sizeof name, "p%d_i%d_v%d", path, interp, variant);
        ok &= write(simplify_dir + name, simplifySeed(b0, 1, tol_exp, 128, 24 + 8 * variant, stride, variant));
      }
  return ok ? 0 : 1;
}
