// The generator behind make_mocap and the benchmarks' inputs: a long, dense
// motion-capture-like GLB (see mocap.h for what it holds).

#include "mocap.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

namespace {


using Json = nlohmann::ordered_json;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Uniform in [lo, hi] from raw mt19937 output.
double uniform(std::mt19937& rng, double lo, double hi) {
  return lo + (hi - lo) * (double(rng()) / 4294967295.0);
}

// Standard normal (Box-Muller on raw output).
double normal(std::mt19937& rng) {
  const double u1 = (double(rng()) + 1.0) / 4294967297.0, u2 = double(rng()) / 4294967295.0;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * kPi * u2);
}

struct Joint {
  std::string name;
  int parent = -1;
  double offset[3] = {0, 0, 0};  // rest translation, meters
};

// A humanoid of `count` joints (at least 1).
std::vector<Joint> humanoid(int count) {
  std::vector<Joint> joints;
  auto add = [&](const std::string& name, int parent, double x, double y, double z) {
    if (int(joints.size()) >= count) return -1;
    Joint j;
    j.name = name;
    j.parent = parent;
    j.offset[0] = x, j.offset[1] = y, j.offset[2] = z;
    joints.push_back(j);
    return int(joints.size()) - 1;
  };
  const int root = add("Hips", -1, 0, 1.0, 0);
  int spine = root;
  const char* spine_names[] = {"Spine", "Spine1", "Spine2", "Spine3", "Neck", "Head"};
  int chest = root, head = root;
  for (int i = 0; i < 6; ++i) {
    const int j = add(spine_names[i], spine, 0, i == 5 ? 0.1 : 0.12, 0);
    if (j < 0) break;
    spine = j;
    if (i == 3) chest = j;
    if (i == 5) head = j;
  }
  for (int side = 0; side < 2; ++side) {
    const double s = side == 0 ? 1.0 : -1.0;
    const std::string p = side == 0 ? "Left" : "Right";
    int j = add(p + "UpLeg", root, 0.1 * s, -0.05, 0);
    j = j < 0 ? j : add(p + "Leg", j, 0, -0.45, 0);
    j = j < 0 ? j : add(p + "Foot", j, 0, -0.42, 0);
    if (j >= 0) add(p + "ToeBase", j, 0, -0.05, 0.14);
  }
  for (int side = 0; side < 2; ++side) {
    const double s = side == 0 ? 1.0 : -1.0;
    const std::string p = side == 0 ? "Left" : "Right";
    int j = add(p + "Shoulder", chest, 0.05 * s, 0.1, 0);
    j = j < 0 ? j : add(p + "Arm", j, 0.12 * s, 0, 0);
    j = j < 0 ? j : add(p + "ForeArm", j, 0.28 * s, 0, 0);
    const int hand = j < 0 ? j : add(p + "Hand", j, 0.26 * s, 0, 0);
    const char* fingers[] = {"Thumb", "Index", "Middle", "Ring", "Pinky"};
    for (int f = 0; f < 5 && hand >= 0; ++f) {
      int k = hand;
      for (int phalanx = 1; phalanx <= 3 && k >= 0; ++phalanx)
        k = add(p + "Hand" + fingers[f] + std::to_string(phalanx), k, phalanx == 1 ? 0.08 * s : 0.03 * s, 0,
                0.02 * (f - 2));
    }
  }
  for (int extra = 0; int(joints.size()) < count; ++extra)
    add("Face" + std::to_string(extra + 1), head, 0.02 * ((extra % 5) - 2), 0.05 + 0.01 * (extra / 5), 0.08);
  return joints;
}

struct Wave {
  double amplitude, frequency, phase;
  double axis[3];
};

void normalize3(double* v) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  for (int i = 0; i < 3; ++i) v[i] /= n;
}

// q = a * b (x, y, z, w).
void multiply(const double* a, const double* b, double* q) {
  q[0] = a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1];
  q[1] = a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0];
  q[2] = a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3];
  q[3] = a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2];
}

void axisAngle(const double* axis, double angle, double* q) {
  const double s = std::sin(0.5 * angle);
  q[0] = axis[0] * s, q[1] = axis[1] * s, q[2] = axis[2] * s, q[3] = std::cos(0.5 * angle);
}

void put32(std::string* out, uint32_t v) { out->append(reinterpret_cast<const char*>(&v), 4); }

// The GLB of `doc` with `bin` (padded here) as its BIN chunk.
std::string glbOf(const Json& doc, std::string* bin) {
  std::string json = doc.dump();
  while (json.size() % 4) json += ' ';
  while (bin->size() % 4) *bin += '\0';
  std::string glb;
  glb.reserve(12 + 8 + json.size() + 8 + bin->size());
  put32(&glb, 0x46546C67);
  put32(&glb, 2);
  put32(&glb, uint32_t(12 + 8 + json.size() + 8 + bin->size()));
  put32(&glb, uint32_t(json.size()));
  put32(&glb, 0x4E4F534A);
  glb += json;
  put32(&glb, uint32_t(bin->size()));
  put32(&glb, 0x004E4942);
  glb += *bin;
  return glb;
}

// The document's asset, scene, nodes (the joints), buffer and one bufferView of
// bin_bytes, in this order; the caller adds accessors and animations.
Json documentOf(const std::vector<Joint>& joints, const char* generator, size_t bin_bytes) {
  Json doc = Json::object();
  doc["asset"] = {{"version", "2.0"}, {"generator", generator}};
  doc["scene"] = 0;
  doc["scenes"] = Json::array({Json{{"nodes", Json::array({0})}}});
  Json nodes = Json::array();
  for (const Joint& joint : joints)
    nodes.push_back(Json{{"name", joint.name}, {"translation", {joint.offset[0], joint.offset[1], joint.offset[2]}}});
  for (size_t j = 1; j < joints.size(); ++j) nodes[size_t(joints[j].parent)]["children"].push_back(j);
  doc["nodes"] = nodes;
  doc["buffers"] = Json::array({Json{{"byteLength", bin_bytes}}});
  doc["bufferViews"] = Json::array({Json{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", bin_bytes}}});
  return doc;
}

void appendFloats(std::string* bin, const float* values, size_t count) {
  bin->append(reinterpret_cast<const char*>(values), count * sizeof(float));
}

}  // namespace

size_t mocapFrames(double rate, double seconds) { return size_t(std::llround(seconds * rate)) + 1; }

std::string makeMocapGlb(int joint_count, double rate, double seconds, uint32_t seed, size_t* keys) {
  const size_t frames = mocapFrames(rate, seconds);
  const std::vector<Joint> joints = humanoid(joint_count);
  const size_t n = joints.size();
  std::mt19937 rng(seed);

  // Per joint: three waves and a base pose; events: (frame, joint, axis, angle).
  std::vector<std::vector<Wave>> waves(n);
  for (size_t j = 0; j < n; ++j) {
    const double scale = j == 0 ? 0.5 : (joints[j].name.find("Hand") != std::string::npos ? 0.6 : 1.0);
    for (int w = 0; w < 3; ++w) {
      Wave wave;
      wave.amplitude = scale * uniform(rng, 3.0, w == 0 ? 40.0 : 12.0) * kDeg;
      wave.frequency = uniform(rng, 0.05, w == 0 ? 1.2 : 2.0);
      wave.phase = uniform(rng, 0, 2 * kPi);
      for (double& a : wave.axis) a = uniform(rng, -1, 1);
      normalize3(wave.axis);
      waves[j].push_back(wave);
    }
  }
  struct Event {
    size_t frame;
    size_t joint;
    double axis[3];
    double angle;
  };
  std::vector<Event> events;
  const size_t event_count = size_t(std::max(1.0, seconds / 30.0));
  for (size_t e = 0; e < event_count; ++e) {
    Event event;
    event.frame = size_t(uniform(rng, 0, double(frames - 1)));
    event.joint = size_t(uniform(rng, 0, double(n) - 1e-9));
    for (double& a : event.axis) a = uniform(rng, -1, 1);
    normalize3(event.axis);
    event.angle = uniform(rng, 20, 60) * kDeg * (rng() & 1 ? 1 : -1);
    events.push_back(event);
  }

  // BIN: times, then the root's translations, then each joint's rotations.
  std::string bin;
  bin.reserve(frames * 4 * (1 + 3 + 4 * n));
  for (size_t f = 0; f < frames; ++f) {
    const float t = float(double(f) / rate);
    bin.append(reinterpret_cast<const char*>(&t), 4);
  }
  const size_t translation_offset = bin.size();
  for (size_t f = 0; f < frames; ++f) {
    const double t = double(f) / rate;
    const float p[3] = {float(0.8 * t * 0.1 + 0.3 * std::sin(0.07 * t)),
                        float(1.0 + 0.03 * std::sin(2 * kPi * 1.8 * t) + 0.001 * normal(rng)),
                        float(0.5 * std::sin(0.05 * t) + 0.001 * normal(rng))};
    bin.append(reinterpret_cast<const char*>(p), 12);
  }
  std::vector<size_t> rotation_offset(n);
  for (size_t j = 0; j < n; ++j) {
    rotation_offset[j] = bin.size();
    double event_rotation[4] = {0, 0, 0, 1};
    for (size_t f = 0; f < frames; ++f) {
      const double t = double(f) / rate;
      double q[4] = {0, 0, 0, 1};
      for (const Wave& w : waves[j]) {
        double r[4], out[4];
        axisAngle(w.axis, w.amplitude * std::sin(2 * kPi * w.frequency * t + w.phase), r);
        multiply(q, r, out);
        std::memcpy(q, out, sizeof(q));
      }
      // Sharp events: a turn within 3 frames that stays.
      for (const Event& e : events) {
        if (e.joint != j || f < e.frame || f > e.frame + 2) continue;
        double r[4], out[4];
        axisAngle(e.axis, e.angle / 3.0, r);
        multiply(event_rotation, r, out);
        std::memcpy(event_rotation, out, sizeof(event_rotation));
      }
      double with_event[4], noisy[4], noise_axis[3] = {normal(rng), normal(rng), normal(rng)};
      multiply(event_rotation, q, with_event);
      normalize3(noise_axis);
      double r[4];
      axisAngle(noise_axis, 0.2 * kDeg * normal(rng), r);
      multiply(with_event, r, noisy);
      const double length = std::sqrt(noisy[0] * noisy[0] + noisy[1] * noisy[1] + noisy[2] * noisy[2] + noisy[3] * noisy[3]);
      const float stored[4] = {float(noisy[0] / length), float(noisy[1] / length), float(noisy[2] / length),
                               float(noisy[3] / length)};
      bin.append(reinterpret_cast<const char*>(stored), 16);
    }
  }

  Json doc = documentOf(joints, "animopt make_mocap", bin.size());
  const double duration = double(frames - 1) / rate;
  Json accessors = Json::array();
  accessors.push_back(Json{{"bufferView", 0}, {"componentType", 5126}, {"count", frames}, {"type", "SCALAR"},
                           {"min", {0.0}}, {"max", {double(float(duration))}}});
  accessors.push_back(Json{{"bufferView", 0}, {"byteOffset", translation_offset}, {"componentType", 5126},
                           {"count", frames}, {"type", "VEC3"}});
  for (size_t j = 0; j < n; ++j)
    accessors.push_back(Json{{"bufferView", 0}, {"byteOffset", rotation_offset[j]}, {"componentType", 5126},
                             {"count", frames}, {"type", "VEC4"}});
  doc["accessors"] = accessors;
  Json channels = Json::array(), samplers = Json::array();
  samplers.push_back(Json{{"input", 0}, {"output", 1}});
  channels.push_back(Json{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}});
  for (size_t j = 0; j < n; ++j) {
    samplers.push_back(Json{{"input", 0}, {"output", 2 + j}});
    channels.push_back(Json{{"sampler", 1 + j}, {"target", {{"node", j}, {"path", "rotation"}}}});
  }
  doc["animations"] = Json::array({Json{{"name", "take"}, {"channels", channels}, {"samplers", samplers}}});

  const std::string glb = glbOf(doc, &bin);
  if (keys != nullptr) *keys = frames * (n + 1);
  return glb;
}

std::string makeClipsGlb(int clips, int keys, int joint_count, int moved, int variants, uint32_t seed,
                         size_t* keys_out) {
  constexpr double kRate = 30.0;
  const std::vector<Joint> joints = humanoid(joint_count);
  const size_t n = joints.size();
  std::mt19937 rng(seed);
  std::string bin;
  Json accessors = Json::array();
  // The one times accessor of every sampler.
  for (int k = 0; k < keys; ++k) {
    const float t = float(double(k) / kRate);
    appendFloats(&bin, &t, 1);
  }
  accessors.push_back(Json{{"bufferView", 0}, {"componentType", 5126}, {"count", keys}, {"type", "SCALAR"},
                           {"min", {0.0}}, {"max", {double(float(double(keys - 1) / kRate))}}});
  // Pool accessor of (joint, variant), made on first use (joint 0: a root path).
  std::vector<int> pool(n * size_t(variants), -1);
  auto poolAccessor = [&](size_t joint, size_t variant) {
    int& index = pool[joint * size_t(variants) + variant];
    if (index >= 0) return index;
    const size_t offset = bin.size();
    const double phase = uniform(rng, 0, 2 * kPi), frequency = uniform(rng, 0.3, 1.5);
    if (joint == 0) {
      const double speed = uniform(rng, 0.5, 2.0), bob = uniform(rng, 0.01, 0.05);
      for (int k = 0; k < keys; ++k) {
        const double t = double(k) / kRate;
        const float p[3] = {float(speed * t), float(1.0 + bob * std::sin(2 * kPi * frequency * t + phase)),
                            float(0.0005 * normal(rng))};
        appendFloats(&bin, p, 3);
      }
    } else {
      Wave waves[2];
      for (Wave& w : waves) {
        w.amplitude = uniform(rng, 5.0, 30.0) * kDeg;
        w.frequency = frequency * uniform(rng, 0.8, 1.25);
        w.phase = phase + uniform(rng, -1, 1);
        for (double& x : w.axis) x = uniform(rng, -1, 1);
        normalize3(w.axis);
      }
      for (int k = 0; k < keys; ++k) {
        const double t = double(k) / kRate;
        double q[4] = {0, 0, 0, 1};
        for (const Wave& w : waves) {
          double r[4], out[4];
          axisAngle(w.axis, w.amplitude * std::sin(2 * kPi * w.frequency * t + w.phase), r);
          multiply(q, r, out);
          std::memcpy(q, out, sizeof(q));
        }
        double noise_axis[3] = {normal(rng), normal(rng), normal(rng)}, r[4], noisy[4];
        normalize3(noise_axis);
        axisAngle(noise_axis, 0.05 * kDeg * normal(rng), r);
        multiply(q, r, noisy);
        const double length = std::sqrt(noisy[0] * noisy[0] + noisy[1] * noisy[1] + noisy[2] * noisy[2] + noisy[3] * noisy[3]);
        const float stored[4] = {float(noisy[0] / length), float(noisy[1] / length), float(noisy[2] / length),
                                 float(noisy[3] / length)};
        appendFloats(&bin, stored, 4);
      }
    }
    index = int(accessors.size());
    accessors.push_back(Json{{"bufferView", 0}, {"byteOffset", offset}, {"componentType", 5126}, {"count", keys},
                             {"type", joint == 0 ? "VEC3" : "VEC4"}});
    return index;
  };
  Json animations = Json::array();
  const size_t moved_count = std::min(size_t(moved), n - 1);
  std::vector<size_t> order(n - 1);
  for (int c = 0; c < clips; ++c) {
    // `moved` distinct joints other than the root (a partial Fisher-Yates shuffle), in index order.
    for (size_t j = 0; j + 1 < n; ++j) order[j] = j + 1;
    for (size_t j = 0; j < moved_count; ++j) std::swap(order[j], order[j + size_t(uniform(rng, 0, double(n - 1 - j) - 1e-9))]);
    std::sort(order.begin(), order.begin() + ptrdiff_t(moved_count));
    Json channels = Json::array(), samplers = Json::array();
    samplers.push_back(Json{{"input", 0}, {"output", poolAccessor(0, size_t(rng() % uint32_t(variants)))}});
    channels.push_back(Json{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}});
    for (size_t j = 0; j < moved_count; ++j) {
      samplers.push_back(Json{{"input", 0}, {"output", poolAccessor(order[j], size_t(rng() % uint32_t(variants)))}});
      channels.push_back(Json{{"sampler", 1 + j}, {"target", {{"node", order[j]}, {"path", "rotation"}}}});
    }
    animations.push_back(Json{{"name", "clip" + std::to_string(c + 1)}, {"channels", channels}, {"samplers", samplers}});
  }

  Json doc = documentOf(joints, "animopt make_mocap --clips", bin.size());
  doc["accessors"] = accessors;
  doc["animations"] = animations;
  if (keys_out != nullptr) *keys_out = size_t(clips) * size_t(keys) * (moved_count + 1);
  return glbOf(doc, &bin);
}
