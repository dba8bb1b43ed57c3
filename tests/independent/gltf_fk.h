// An independent check of the world-space bound: what a viewer shows of a glTF file,
// rebuilt from the file's bytes by code that shares nothing with animopt's loader,
// curves or forward kinematics (src/gltf, src/core). Only nlohmann-json, GLM and, for
// EXT_meshopt_compression, meshoptimizer's own decoders.
//
// It reads a .glb or a .gltf with external buffers, evaluates every animation
// channel as the glTF 2.0 specification plays it: STEP, LINEAR (slerp on the short
// path for rotations), CUBICSPLINE (Hermite, tangents times the key interval,
// rotations normalized), clamped outside the key range, normalized integer outputs
// decoded; then world matrices (parent * T * R * S, or the node's matrix). Rotations
// two ways, as two kinds of player show them: normalized (keys normalized, slerp,
// result normalized), and as stored, which is what three.js r147 does: keys as they
// are, Quaternion.slerpFlat between LINEAR keys (the angle from the raw dot product,
// no normalization unless it lerps, the keys at alpha 0 and 1 returned as they are),
// CUBICSPLINE normalized from the first key to before the last, and the matrix of the
// quaternion as it is (Matrix4.compose, glm::mat4_cast: no normalization). A
// normalized SHORT key is |q|^2 - 1 ~ 3e-5 off unit length, which a player of the
// second kind shows as a small scale of the node around its rotation axis.
//
// The points a viewer sees, per node, in model units:
//  - its origin;
//  - its virtual vertices: the local points at the shell distance S along its local X,
//    Y and Z axes in the rest pose (S / |rest world axis|; where that length is 0, the
//    length with the node's own scale 1; where that is 0 too, S itself);
//  - morph weights: sum over targets of |weight difference| * the target's largest
//    POSITION displacement.
// errorBetween() returns the largest distance between the two files' points at the
// given sample times, over both ways of playing rotations (each file played the same
// way in a comparison).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace independent {

using Json = nlohmann::json;

struct File {
  Json json;
  std::vector<std::vector<uint8_t>> buffers;
};

inline std::vector<uint8_t> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// EXT_meshopt_compression: each compressed bufferView decoded (meshoptimizer's
// decoders and filters, as the extension specifies) into a buffer of its own, and
// the view pointed at it.
inline void decodeMeshopt(File* file) {
  if (!file->json.contains("bufferViews")) return;
  for (Json& view : file->json["bufferViews"]) {
    if (!view.contains("extensions") || !view["extensions"].contains("EXT_meshopt_compression")) continue;
    const Json ext = view["extensions"]["EXT_meshopt_compression"];
    const std::vector<uint8_t>& source = file->buffers.at(size_t(ext["buffer"].get<int>()));
    const size_t offset = ext.value("byteOffset", size_t(0)), length = ext["byteLength"];
    const size_t count = ext["count"], stride = ext["byteStride"];
    if (offset + length > source.size()) throw std::runtime_error("meshopt stream out of its buffer");
    std::vector<uint8_t> out(count * stride);
    const unsigned char* in = source.data() + offset;
    const std::string mode = ext["mode"], filter = ext.value("filter", std::string("NONE"));
    int rc = -1;
    if (mode == "ATTRIBUTES") rc = meshopt_decodeVertexBuffer(out.data(), count, stride, in, length);
    else if (mode == "TRIANGLES") rc = meshopt_decodeIndexBuffer(out.data(), count, stride, in, length);
    else if (mode == "INDICES") rc = meshopt_decodeIndexSequence(out.data(), count, stride, in, length);
    if (rc != 0) throw std::runtime_error("meshopt stream does not decode");
    if (filter == "OCTAHEDRAL") meshopt_decodeFilterOct(out.data(), count, stride);
    else if (filter == "QUATERNION") meshopt_decodeFilterQuat(out.data(), count, stride);
    else if (filter == "EXPONENTIAL") meshopt_decodeFilterExp(out.data(), count, stride);
    out.resize(std::min(out.size(), size_t(view["byteLength"])));
    view["buffer"] = file->buffers.size();
    view["byteOffset"] = 0;
    file->buffers.push_back(std::move(out));
  }
}

// A .glb's bytes, or a .gltf's text with its buffers' files under base_dir (no data: URIs).
inline File parse(const std::vector<uint8_t>& bytes, const std::string& base_dir = ".") {
  File file;
  std::vector<uint8_t> bin;
  if (bytes.size() >= 12 && std::memcmp(bytes.data(), "glTF", 4) == 0) {
    size_t at = 12;
    while (at + 8 <= bytes.size()) {
      uint32_t length, type;
      std::memcpy(&length, &bytes[at], 4);
      std::memcpy(&type, &bytes[at + 4], 4);
      const uint8_t* chunk = &bytes[at + 8];
      if (type == 0x4E4F534A) file.json = Json::parse(chunk, chunk + length);
      else if (type == 0x004E4942) bin.assign(chunk, chunk + length);
      at += 8 + length;
    }
  } else {
    file.json = Json::parse(bytes.begin(), bytes.end());
  }
  for (const Json& buffer : file.json.value("buffers", Json::array())) {
    if (!buffer.contains("uri")) {
      file.buffers.push_back(bin);
      continue;
    }
    const std::string uri = buffer["uri"];
    if (uri.rfind("data:", 0) == 0) throw std::runtime_error("data: URIs are not read here");
    file.buffers.push_back(readBytes(base_dir + "/" + uri));
  }
  decodeMeshopt(&file);
  return file;
}

inline File parseFile(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return parse(readBytes(path), slash == std::string::npos ? "." : path.substr(0, slash));
}

inline int componentCount(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4") return 4;
  if (type == "MAT4") return 16;
  throw std::runtime_error("accessor type " + type);
}

// An accessor's values as floats (normalized integers decoded as the spec says).
inline std::vector<float> floats(const File& file, int index) {
  const Json& accessor = file.json["accessors"][size_t(index)];
  const int components = componentCount(accessor["type"]);
  const size_t count = accessor["count"];
  const int type = accessor["componentType"];
  const bool normalized = accessor.value("normalized", false);
  const size_t size = type == 5126 || type == 5125 ? 4 : type == 5122 || type == 5123 ? 2 : 1;
  std::vector<float> out(count * size_t(components), 0.0f);
  if (!accessor.contains("bufferView")) return out;
  const Json& view = file.json["bufferViews"][size_t(accessor["bufferView"].get<int>())];
  const std::vector<uint8_t>& buffer = file.buffers[size_t(view["buffer"].get<int>())];
  const size_t stride = view.value("byteStride", size_t(components) * size);
  const size_t start = view.value("byteOffset", size_t(0)) + accessor.value("byteOffset", size_t(0));
  for (size_t e = 0; e < count; ++e)
    for (int c = 0; c < components; ++c) {
      const uint8_t* p = &buffer.at(start + e * stride + size_t(c) * size + size - 1) - (size - 1);
      float v = 0;
      switch (type) {
        case 5126: std::memcpy(&v, p, 4); break;
        case 5120: { int8_t x; std::memcpy(&x, p, 1); v = normalized ? std::max(x / 127.0f, -1.0f) : x; break; }
        case 5121: { uint8_t x = *p; v = normalized ? x / 255.0f : x; break; }
        case 5122: { int16_t x; std::memcpy(&x, p, 2); v = normalized ? std::max(x / 32767.0f, -1.0f) : x; break; }
        case 5123: { uint16_t x; std::memcpy(&x, p, 2); v = normalized ? x / 65535.0f : x; break; }
        case 5125: { uint32_t x; std::memcpy(&x, p, 4); v = float(x); break; }
        default: throw std::runtime_error("component type");
      }
      out[e * size_t(components) + size_t(c)] = v;
    }
  return out;
}

struct Channel {
  int node = -1;
  std::string path;
  std::string interpolation;
  std::vector<float> times, values;
  size_t width = 0;  // values a key (weights: the target count)
};

inline std::vector<Channel> channels(const File& file, size_t animation) {
  std::vector<Channel> out;
  const Json& a = file.json["animations"][animation];
  for (const Json& c : a["channels"]) {
    if (!c["target"].contains("node")) continue;
    Channel channel;
    const Json& sampler = a["samplers"][size_t(c["sampler"].get<int>())];
    channel.node = c["target"]["node"];
    channel.path = c["target"]["path"];
    channel.interpolation = sampler.value("interpolation", std::string("LINEAR"));
    channel.times = floats(file, sampler["input"]);
    channel.values = floats(file, sampler["output"]);
    const size_t per_key = channel.interpolation == "CUBICSPLINE" ? 3 : 1;
    channel.width = channel.values.size() / (channel.times.size() * per_key);
    out.push_back(std::move(channel));
  }
  return out;
}

// The channel's value at t, as a player computes it (rotations: see the top).
inline std::vector<double> evaluate(const Channel& c, double t, bool as_stored = false) {
  const size_t n = c.times.size(), w = c.width;
  const bool cubic = c.interpolation == "CUBICSPLINE";
  auto value = [&](size_t k, size_t part) {  // part: 0 in-tangent, 1 value, 2 out-tangent
    std::vector<double> v(w);
    const size_t base = cubic ? (k * 3 + part) * w : k * w;
    for (size_t i = 0; i < w; ++i) v[i] = c.values[base + i];
    return v;
  };
  std::vector<double> out;
  bool normalize = false;  // a rotation value to normalize at the end
  const bool rotation = c.path == "rotation";
  if (t <= c.times[0]) {
    out = value(0, 1);
    // three.js interpolates from the first key on (alpha 0 there): cubic values normalized
    normalize = rotation && (!as_stored || (cubic && t == double(c.times[0]) && n > 1));
  } else if (t >= c.times[n - 1]) {
    out = value(n - 1, 1);
    normalize = rotation && !as_stored;
  } else {
    size_t k = size_t(std::upper_bound(c.times.begin(), c.times.end(), float(t)) - c.times.begin()) - 1;
    while (k + 1 < n && double(c.times[k + 1]) <= t) ++k;
    while (k > 0 && double(c.times[k]) > t) --k;
    const double t0 = c.times[k], t1 = c.times[k + 1], dt = t1 - t0, u = (t - t0) / dt;
    if (c.interpolation == "STEP") {
      out = value(k, 1);
      normalize = rotation && !as_stored;
    } else if (cubic) {
      const std::vector<double> p0 = value(k, 1), m0 = value(k, 2), p1 = value(k + 1, 1), m1 = value(k + 1, 0);
      const double u2 = u * u, u3 = u2 * u;
      out.resize(w);
      for (size_t i = 0; i < w; ++i)
        out[i] = (2 * u3 - 3 * u2 + 1) * p0[i] + (u3 - 2 * u2 + u) * dt * m0[i] + (-2 * u3 + 3 * u2) * p1[i] +
                 (u3 - u2) * dt * m1[i];
      normalize = rotation;
    } else if (rotation && as_stored) {
      // three.js r147 Quaternion.slerpFlat, step by step.
      const std::vector<double> a = value(k, 1), b = value(k + 1, 1);
      out = a;
      if (u == 1) {
        out = b;
      } else if (u != 0 && a != b) {
        double s = 1 - u, v = u;
        const double cos = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
        const double dir = cos >= 0 ? 1 : -1, sqr_sin = 1 - cos * cos;
        if (sqr_sin > 2.220446049250313e-16) {  // Number.EPSILON
          const double sin = std::sqrt(sqr_sin), len = std::atan2(sin, cos * dir);
          s = std::sin(s * len) / sin;
          v = std::sin(v * len) / sin;
        }
        for (size_t i = 0; i < 4; ++i) out[i] = a[i] * s + b[i] * v * dir;
        normalize = s == 1 - v;  // "in case we just did a lerp"
      }
    } else if (rotation) {
      // Normalized keys, slerp on the short path, normalized.
      std::vector<double> a = value(k, 1), b = value(k + 1, 1);
      const double la = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + a[3] * a[3]);
      const double lb = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3]);
      for (size_t i = 0; i < 4; ++i) a[i] /= la, b[i] /= lb;
      double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
      if (dot < 0) {
        for (double& x : b) x = -x;
        dot = -dot;
      }
      double wa = 1 - u, wb = u;
      if (dot < 0.9999999) {
        const double angle = std::acos(std::min(1.0, dot));
        wa = std::sin((1 - u) * angle) / std::sin(angle);
        wb = std::sin(u * angle) / std::sin(angle);
      }
      out.resize(4);
      for (size_t i = 0; i < 4; ++i) out[i] = wa * a[i] + wb * b[i];
      normalize = true;
    } else {
      const std::vector<double> a = value(k, 1), b = value(k + 1, 1);
      out.resize(w);
      for (size_t i = 0; i < w; ++i) out[i] = a[i] + (b[i] - a[i]) * u;
    }
  }
  if (normalize) {
    const double len = std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3]);
    if (len > 0)
      for (double& x : out) x /= len;
  }
  return out;
}

struct NodeState {
  glm::dvec3 t{0.0}, s{1.0};
  glm::dquat r{1, 0, 0, 0};  // w, x, y, z
  glm::dmat4 matrix{1.0};
  bool has_matrix = false;
  std::vector<double> weights;
};

class Viewer {
 public:
  Viewer(const File& file, double shell) : file_(file) {
    const Json& nodes = file.json.value("nodes", Json::array());
    rest_.resize(nodes.size());
    parent_.assign(nodes.size(), -1);
    for (size_t n = 0; n < nodes.size(); ++n) {
      const Json& node = nodes[n];
      NodeState& s = rest_[n];
      if (node.contains("matrix")) {
        s.has_matrix = true;
        for (int i = 0; i < 16; ++i) s.matrix[i / 4][i % 4] = node["matrix"][size_t(i)].get<double>();
      }
      if (node.contains("translation")) s.t = {node["translation"][0], node["translation"][1], node["translation"][2]};
      if (node.contains("scale")) s.s = {node["scale"][0], node["scale"][1], node["scale"][2]};
      if (node.contains("rotation"))
        s.r = glm::dquat(node["rotation"][3].get<double>(), node["rotation"][0].get<double>(),
                         node["rotation"][1].get<double>(), node["rotation"][2].get<double>());
      for (const Json& child : node.value("children", Json::array())) parent_[size_t(child.get<int>())] = int(n);
    }
    // Parents first.
    for (size_t n = 0; n < nodes.size(); ++n)
      if (parent_[n] < 0) order_.push_back(n);
    for (size_t i = 0; i < order_.size(); ++i)
      for (const Json& child : nodes[order_[i]].value("children", Json::array())) order_.push_back(size_t(child.get<int>()));
    // Morph targets' reach.
    target_reach_.resize(nodes.size());
    for (size_t n = 0; n < nodes.size(); ++n) {
      if (!nodes[n].contains("mesh")) continue;
      const Json& mesh = file.json["meshes"][size_t(nodes[n]["mesh"].get<int>())];
      // Weights where no channel sets them: the node's, else the mesh's, else 0.
      for (const Json& w : nodes[n].value("weights", mesh.value("weights", Json::array()))) rest_[n].weights.push_back(w);
      for (const Json& primitive : mesh["primitives"]) {
        const Json& targets = primitive.value("targets", Json::array());
        target_reach_[n].resize(std::max(target_reach_[n].size(), targets.size()), 0.0);
        for (size_t k = 0; k < targets.size(); ++k) {
          if (!targets[k].contains("POSITION")) continue;
          const Json& a = file.json["accessors"][size_t(targets[k]["POSITION"].get<int>())];
          double sum = 0;
          for (size_t i = 0; i < 3; ++i) {
            const double m = std::max(std::fabs(a["min"][i].get<double>()), std::fabs(a["max"][i].get<double>()));
            sum += m * m;
          }
          target_reach_[n][k] = std::max(target_reach_[n][k], std::sqrt(sum));
        }
      }
    }
    // Virtual vertices from the rest pose.
    const std::vector<glm::dmat4> world = worldOf(rest_);
    offsets_.resize(nodes.size());
    for (size_t n = 0; n < nodes.size(); ++n)
      for (int axis = 0; axis < 3; ++axis) {
        double length = glm::length(glm::dvec3(world[n][axis]));
        if (!(length > 0)) {
          NodeState unit = rest_[n];
          unit.s = glm::dvec3(1.0);
          const glm::dmat4 parent = parent_[n] < 0 ? glm::dmat4(1.0) : world[size_t(parent_[n])];
          length = glm::length(glm::dvec3((parent * local(unit, false))[axis]));
          if (!(length > 0)) length = 1;
        }
        offsets_[n][axis] = shell / length;
      }
  }

  size_t nodeCount() const { return rest_.size(); }

  // Every point of every node at time t of animation `animation` (a node's points in
  // a fixed order, so two files with the same nodes compare point by point), its
  // rotations played normalized or as stored.
  void pose(const std::vector<Channel>& animation, double t, std::vector<glm::dvec3>* points,
            std::vector<std::vector<double>>* weights, bool as_stored = false) const {
    std::vector<NodeState> state = rest_;
    for (const Channel& c : animation) {
      const std::vector<double> v = evaluate(c, t, as_stored);
      NodeState& s = state[size_t(c.node)];
      if (c.path == "translation") s.t = {v[0], v[1], v[2]}, s.has_matrix = false;
      else if (c.path == "scale") s.s = {v[0], v[1], v[2]}, s.has_matrix = false;
      else if (c.path == "rotation") s.r = glm::dquat(v[3], v[0], v[1], v[2]), s.has_matrix = false;
      else if (c.path == "weights") s.weights = v;
    }
    const std::vector<glm::dmat4> world = worldOf(state, as_stored);
    points->clear();
    weights->assign(rest_.size(), {});
    for (size_t n = 0; n < rest_.size(); ++n) {
      const glm::dmat4& m = world[n];
      points->push_back(glm::dvec3(m[3]));
      for (int axis = 0; axis < 3; ++axis) {
        glm::dvec4 local(0, 0, 0, 1);
        local[axis] = offsets_[n][axis];
        points->push_back(glm::dvec3(m * local));
      }
      (*weights)[n] = state[n].weights;
    }
  }

  // Largest distance between this file's points and `other`'s (the same nodes and
  // morph targets) at `times`, animation `a` of this file against animation `b` of other.
  double errorBetween(const Viewer& other, size_t a, size_t b, const std::vector<double>& times) const {
    const std::vector<Channel> ca = channels(file_, a), cb = channels(other.file_, b);
    std::vector<glm::dvec3> pa, pb;
    std::vector<std::vector<double>> wa, wb;
    double worst = 0;
    for (double t : times) {
      for (const bool as_stored : {false, true}) {
        pose(ca, t, &pa, &wa, as_stored);
        other.pose(cb, t, &pb, &wb, as_stored);
        for (size_t i = 0; i < pa.size() && i < pb.size(); ++i) worst = std::max(worst, glm::length(pa[i] - pb[i]));
      }
      for (size_t n = 0; n < wa.size() && n < wb.size(); ++n) {
        const std::vector<double>& x = wa[n];
        const std::vector<double>& y = wb[n];
        double e = 0;
        for (size_t k = 0; k < target_reach_[n].size(); ++k)
          e += std::fabs((k < x.size() ? x[k] : 0.0) - (k < y.size() ? y[k] : 0.0)) * target_reach_[n][k];
        worst = std::max(worst, e);
      }
    }
    return worst;
  }

  // The sample times of the promise: every key time of both animations and `between`
  // evenly spaced times between consecutive ones.
  static std::vector<double> sampleTimes(const File& x, size_t a, const File& y, size_t b, int between) {
    std::vector<double> keys;
    for (const Channel& c : channels(x, a)) keys.insert(keys.end(), c.times.begin(), c.times.end());
    for (const Channel& c : channels(y, b)) keys.insert(keys.end(), c.times.begin(), c.times.end());
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    std::vector<double> times;
    for (size_t k = 0; k < keys.size(); ++k) {
      times.push_back(keys[k]);
      for (int s = 1; k + 1 < keys.size() && s <= between; ++s)
        times.push_back(keys[k] + (keys[k + 1] - keys[k]) * s / (between + 1));
    }
    return times;
  }

 private:
  static glm::dmat4 local(const NodeState& s, bool as_stored) {
    if (s.has_matrix) return s.matrix;
    const glm::dmat4 t = glm::translate(glm::dmat4(1.0), s.t);
    const glm::dmat4 r = glm::mat4_cast(as_stored ? s.r : glm::normalize(s.r));
    return t * r * glm::scale(glm::dmat4(1.0), s.s);
  }

  std::vector<glm::dmat4> worldOf(const std::vector<NodeState>& state, bool as_stored = false) const {
    std::vector<glm::dmat4> world(state.size(), glm::dmat4(1.0));
    for (size_t n : order_)
      world[n] = (parent_[n] < 0 ? glm::dmat4(1.0) : world[size_t(parent_[n])]) * local(state[n], as_stored);
    return world;
  }

  const File& file_;
  std::vector<NodeState> rest_;
  std::vector<int> parent_;
  std::vector<size_t> order_;
  std::vector<glm::dvec3> offsets_;
  std::vector<std::vector<double>> target_reach_;
};

// The largest error of every animation of `output` against `input` (same index), at
// the promise's sample times (`between` points between keys).
inline std::vector<double> animationErrors(const File& input, const File& output, double shell, int between) {
  const Viewer a(input, shell), b(output, shell);
  std::vector<double> errors;
  const size_t count = input.json.value("animations", Json::array()).size();
  for (size_t i = 0; i < count; ++i)
    errors.push_back(a.errorBetween(b, i, i, Viewer::sampleTimes(input, i, output, i, between)));
  return errors;
}

}  // namespace independent
