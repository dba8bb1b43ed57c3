#include "gltf/scene.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "gltf/json_util.h"

namespace animopt::gltf {
namespace {

// Column-major 4x4 from TRS (glTF 2.0 section 3.5.3: T * R * S).
void composeMatrix(const Node& node, double* m) {
  if (node.has_matrix) {
    for (int i = 0; i < 16; ++i) m[i] = node.matrix[i];
    return;
  }
  double x = node.rotation[0], y = node.rotation[1], z = node.rotation[2], w = node.rotation[3];
  const double n = std::sqrt(x * x + y * y + z * z + w * w);
  if (n > 0) { x /= n; y /= n; z /= n; w /= n; } else { w = 1; }
  const double r[9] = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),
                       2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
                       2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y)};
  for (int c = 0; c < 3; ++c) {
    for (int row = 0; row < 3; ++row) m[c * 4 + row] = r[c * 3 + row] * node.scale[c];
    m[c * 4 + 3] = 0;
  }
  m[12] = node.translation[0];
  m[13] = node.translation[1];
  m[14] = node.translation[2];
  m[15] = 1;
}

void multiply(const double* a, const double* b, double* out) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) {
      double sum = 0;
      for (int k = 0; k < 4; ++k) sum += a[k * 4 + r] * b[c * 4 + k];
      out[c * 4 + r] = sum;
    }
}

struct Box {
  double lo[3] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                  std::numeric_limits<double>::max()};
  double hi[3] = {-std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
                  -std::numeric_limits<double>::max()};
  bool empty = true;
  void add(const double* p) {
    for (int i = 0; i < 3; ++i) { lo[i] = std::min(lo[i], p[i]); hi[i] = std::max(hi[i], p[i]); }
    empty = false;
  }
  double diagonal() const {
    if (empty) return 0;
    double sum = 0;
    for (int i = 0; i < 3; ++i) sum += (hi[i] - lo[i]) * (hi[i] - lo[i]);
    return std::sqrt(sum);
  }
};

}  // namespace

void decomposeMatrix(Node& node) {
  const float* m = node.matrix;
  node.translation[0] = m[12];
  node.translation[1] = m[13];
  node.translation[2] = m[14];
  double cols[3][3];
  double s[3];
  for (int c = 0; c < 3; ++c) {
    s[c] = std::sqrt(double(m[c * 4]) * m[c * 4] + double(m[c * 4 + 1]) * m[c * 4 + 1] + double(m[c * 4 + 2]) * m[c * 4 + 2]);
    for (int r = 0; r < 3; ++r) cols[c][r] = s[c] > 0 ? m[c * 4 + r] / s[c] : (r == c ? 1 : 0);
  }
  const double det = cols[0][0] * (cols[1][1] * cols[2][2] - cols[2][1] * cols[1][2]) -
                     cols[1][0] * (cols[0][1] * cols[2][2] - cols[2][1] * cols[0][2]) +
                     cols[2][0] * (cols[0][1] * cols[1][2] - cols[1][1] * cols[0][2]);
  if (det < 0) {
    s[0] = -s[0];
    for (int r = 0; r < 3; ++r) cols[0][r] = -cols[0][r];
  }
  for (int c = 0; c < 3; ++c) node.scale[c] = float(s[c]);
  // Rotation matrix (column c, row r = cols[c][r]) to quaternion (Shepperd).
  const double m00 = cols[0][0], m11 = cols[1][1], m22 = cols[2][2];
  const double trace = m00 + m11 + m22;
  double x, y, z, w;
  if (trace > 0) {
    const double k = 0.5 / std::sqrt(trace + 1.0);
    w = 0.25 / k; x = (cols[1][2] - cols[2][1]) * k; y = (cols[2][0] - cols[0][2]) * k; z = (cols[0][1] - cols[1][0]) * k;
  } else if (m00 > m11 && m00 > m22) {
    const double k = 2.0 * std::sqrt(1.0 + m00 - m11 - m22);
    w = (cols[1][2] - cols[2][1]) / k; x = 0.25 * k; y = (cols[1][0] + cols[0][1]) / k; z = (cols[2][0] + cols[0][2]) / k;
  } else if (m11 > m22) {
    const double k = 2.0 * std::sqrt(1.0 + m11 - m00 - m22);
    w = (cols[2][0] - cols[0][2]) / k; x = (cols[1][0] + cols[0][1]) / k; y = 0.25 * k; z = (cols[2][1] + cols[1][2]) / k;
  } else {
    const double k = 2.0 * std::sqrt(1.0 + m22 - m00 - m11);
    w = (cols[0][1] - cols[1][0]) / k; x = (cols[2][0] + cols[0][2]) / k; y = (cols[2][1] + cols[1][2]) / k; z = 0.25 * k;
  }
  const double n = std::sqrt(x * x + y * y + z * z + w * w);
  node.rotation[0] = float(x / n);
  node.rotation[1] = float(y / n);
  node.rotation[2] = float(z / n);
  node.rotation[3] = float(w / n);
}

void computeWorldAndReference(Document::Impl& doc) {
  const size_t count = doc.nodes.size();
  doc.world_matrices.assign(count * 16, 0.0);
  // Breadth-first from the roots: parents are done before their children, no recursion.
  std::vector<size_t> order;
  order.reserve(count);
  for (size_t n = 0; n < count; ++n)
    if (doc.nodes[n].parent < 0) order.push_back(n);
  for (size_t i = 0; i < order.size(); ++i)
    for (int child : doc.nodes[order[i]].children) order.push_back(size_t(child));
  double local[16];
  for (size_t n : order) {
    composeMatrix(doc.nodes[n], local);
    double* world = &doc.world_matrices[n * 16];
    const int parent = doc.nodes[n].parent;
    if (parent < 0) std::copy(local, local + 16, world);
    else multiply(&doc.world_matrices[size_t(parent) * 16], local, world);
  }

  auto position = [&](size_t n) { return &doc.world_matrices[n * 16 + 12]; };
  constexpr double kTiny = 1e-12;
  Box joints;
  for (const Skin& skin : doc.skins)
    for (int j : skin.joints) joints.add(position(size_t(j)));
  if (joints.diagonal() > kTiny) {
    doc.reference_size = joints.diagonal();
    doc.reference_basis = "skin joints";
    return;
  }
  std::vector<uint8_t> animated(count, 0);
  // A node counts as animated when one of its channels really moves it: constant
  // channels on helper nodes (cameras, lights far away) must not set the scale.
  for (const Animation& animation : doc.animations)
    for (const Channel& channel : animation.channels) {
      if (channel.node < 0) continue;
      const Curve& curve = animation.samplers[channel.sampler].curve;
      bool moves = !channel.core_path;
      for (size_t k = 1; k < curve.keyCount() && !moves; ++k)
        moves = std::memcmp(curve.keyValue(k), curve.keyValue(0), curve.dimension * sizeof(float)) != 0;
      if (moves) animated[size_t(channel.node)] = 1;
    }
  for (size_t n : order)  // parents first: marks propagate to all descendants
    if (doc.nodes[n].parent >= 0 && animated[size_t(doc.nodes[n].parent)]) animated[n] = 1;
  Box moving, all;
  for (size_t n = 0; n < count; ++n) {
    all.add(position(n));
    if (animated[n]) moving.add(position(n));
  }
  if (moving.diagonal() > kTiny) {
    doc.reference_size = moving.diagonal();
    doc.reference_basis = "animated nodes + descendants";
    return;
  }
  if (all.diagonal() > kTiny) {
    doc.reference_size = all.diagonal();
    doc.reference_basis = "all nodes";
    return;
  }
  Box meshes;
  const Json& accessors = rootArray(doc.json, "accessors");
  const Json& mesh_array = rootArray(doc.json, "meshes");
  for (size_t n = 0; n < count; ++n) {
    const int mesh = doc.nodes[n].mesh;
    if (mesh < 0) continue;
    const Json& primitives = rootArray(mesh_array[size_t(mesh)], "primitives");
    for (const Json& primitive : primitives) {
      if (!primitive.is_object() || !primitive.contains("attributes") || !primitive["attributes"].is_object()) continue;
      const Json& attributes = primitive["attributes"];
      auto it = attributes.find("POSITION");
      if (it == attributes.end() || !it->is_number_unsigned() || it->get<uint64_t>() >= accessors.size()) continue;
      const Json& accessor = accessors[size_t(it->get<uint64_t>())];
      if (!accessor.is_object()) continue;
      auto lo = accessor.find("min"), hi = accessor.find("max");
      if (lo == accessor.end() || hi == accessor.end() || !lo->is_array() || !hi->is_array() || lo->size() != 3 ||
          hi->size() != 3)
        continue;
      bool numbers = true;
      for (int i = 0; i < 3; ++i) numbers = numbers && (*lo)[size_t(i)].is_number() && (*hi)[size_t(i)].is_number();
      if (!numbers) continue;
      const double* m = &doc.world_matrices[n * 16];
      for (int corner = 0; corner < 8; ++corner) {
        double p[3], out[3];
        for (int i = 0; i < 3; ++i) p[i] = ((corner >> i) & 1) ? (*hi)[size_t(i)].get<double>() : (*lo)[size_t(i)].get<double>();
        for (int r = 0; r < 3; ++r) out[r] = m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r];
        meshes.add(out);
      }
    }
  }
  if (meshes.diagonal() > kTiny) {
    doc.reference_size = meshes.diagonal();
    doc.reference_basis = "mesh bounds";
    return;
  }
  doc.reference_size = 1.0;
  doc.reference_basis = "unit (no extent)";
}

Skeleton skeletonOf(const Document& document) {
  const Document::Impl& doc = document.impl();
  Skeleton skeleton;
  const size_t count = doc.nodes.size();
  skeleton.parent.resize(count);
  skeleton.has_matrix.resize(count);
  skeleton.morph_displacement.resize(count);
  for (size_t n = 0; n < count; ++n) {
    const Node& node = doc.nodes[n];
    skeleton.parent[n] = node.parent;
    skeleton.rest_translation.insert(skeleton.rest_translation.end(), node.translation, node.translation + 3);
    skeleton.rest_rotation.insert(skeleton.rest_rotation.end(), node.rotation, node.rotation + 4);
    skeleton.rest_scale.insert(skeleton.rest_scale.end(), node.scale, node.scale + 3);
    skeleton.rest_matrix.insert(skeleton.rest_matrix.end(), node.matrix, node.matrix + 16);
    skeleton.has_matrix[n] = node.has_matrix;
  }
  for (size_t n = 0; n < count; ++n)
    if (doc.nodes[n].parent < 0) skeleton.order.push_back(int(n));
  for (size_t i = 0; i < skeleton.order.size(); ++i)
    for (int child : doc.nodes[size_t(skeleton.order[i])].children) skeleton.order.push_back(child);

  // Morph targets: the largest displacement of each target over all primitives.
  const Json& accessors = rootArray(doc.json, "accessors");
  const Json& meshes = rootArray(doc.json, "meshes");
  for (size_t n = 0; n < count; ++n) {
    const int mesh = doc.nodes[n].mesh;
    if (mesh < 0 || doc.nodes[n].morph_target_count == 0) continue;
    std::vector<double>& displacement = skeleton.morph_displacement[n];
    displacement.assign(doc.nodes[n].morph_target_count, 0.0);
    const Json& primitives = rootArray(meshes[size_t(mesh)], "primitives");
    for (const Json& primitive : primitives) {
      if (!primitive.is_object() || !primitive.contains("targets") || !primitive["targets"].is_array()) continue;
      const Json& targets = primitive["targets"];
      for (size_t t = 0; t < targets.size() && t < displacement.size(); ++t) {
        if (!targets[t].is_object()) continue;
        auto it = targets[t].find("POSITION");
        if (it == targets[t].end() || !it->is_number_unsigned() || it->get<uint64_t>() >= accessors.size()) continue;
        const Json& accessor = accessors[size_t(it->get<uint64_t>())];
        auto lo = accessor.find("min"), hi = accessor.find("max");
        if (lo == accessor.end() || hi == accessor.end() || !lo->is_array() || !hi->is_array()) continue;
        double sum = 0;
        for (size_t k = 0; k < 3 && k < lo->size() && k < hi->size(); ++k) {
          if (!(*lo)[k].is_number() || !(*hi)[k].is_number()) continue;
          const double m = std::max(std::fabs((*lo)[k].get<double>()), std::fabs((*hi)[k].get<double>()));
          sum += m * m;
        }
        displacement[t] = std::max(displacement[t], std::sqrt(sum));
      }
    }
  }
  return skeleton;
}

std::vector<ChannelRef> channelsOf(const Document& doc, size_t animation) {
  std::vector<ChannelRef> channels;
  const Animation& a = doc.animations()[animation];
  for (const Channel& channel : a.channels)
    if (channel.core_path) channels.push_back(ChannelRef{channel.node, channel.path, &a.samplers[channel.sampler].curve});
  return channels;
}

}  // namespace animopt::gltf
