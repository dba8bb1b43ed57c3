// World-space error by forward kinematics (glTF 2.0 section 3.5: T * R * S local
// transforms, world = parent world * local).
#include "animopt/world.h"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <optional>

#include "animopt/parallel.h"
#include "animopt/rotation.h"
#include "animopt/sample.h"
#include "core/curve_math.h"

namespace animopt {
namespace {

// out = a * b for affine column-major matrices (last row 0 0 0 1).
void multiplyAffine(const double* a, const double* b, double* out) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 3; ++r)
      out[c * 4 + r] = a[r] * b[c * 4] + a[4 + r] * b[c * 4 + 1] + a[8 + r] * b[c * 4 + 2] + (c == 3 ? a[12 + r] : 0.0);
  out[3] = out[7] = out[11] = 0;
  out[15] = 1;
}

// parent * TRS into out (parent null: the TRS matrix itself), column-major, in double
// precision (the rotation normalized: products of two components divided by |q|^2
// once, no square root), with multiplyAffine's products and sums but without the
// local matrix in between. as_stored: q as it is, not normalized (what three.js and
// glm::mat4_cast build: for |q|^2 = l2 the rotation part is I + l2 (R - I), R the
// normalized q's matrix). localMatrix makes the local part (12 doubles: columns 0-2,
// rotation times scale, then the translation), applyLocal the product.
inline void localMatrix(const double* t, const double* q, const double* s, double* local, bool as_stored) {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  const double n2 = x * x + y * y + z * z + w * w;
  double r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  if (std::isnan(n2)) std::fill(r, r + 9, n2);  // not a rotation: measured as infinitely far, not as none
  if (n2 > 0) {
    const double k = as_stored ? 2.0 : 2.0 / n2;
    r[0] = 1 - k * (y * y + z * z), r[1] = k * (x * y + z * w), r[2] = k * (x * z - y * w);
    r[3] = k * (x * y - z * w), r[4] = 1 - k * (x * x + z * z), r[5] = k * (y * z + x * w);
    r[6] = k * (x * z + y * w), r[7] = k * (y * z - x * w), r[8] = 1 - k * (x * x + y * y);
  }
  for (int c = 0; c < 3; ++c)
    for (int row = 0; row < 3; ++row) local[c * 3 + row] = r[c * 3 + row] * s[c];
  local[9] = t[0], local[10] = t[1], local[11] = t[2];
}

// parent * local (12 doubles: columns 0-2, then the translation) into out.
inline void applyLocal(const double* parent, const double* local, double* out) {
  if (parent == nullptr) {
    for (int c = 0; c < 4; ++c) {
      for (int row = 0; row < 3; ++row) out[c * 4 + row] = local[c * 3 + row];
      out[c * 4 + 3] = c == 3 ? 1 : 0;
    }
    return;
  }
  for (int c = 0; c < 4; ++c) {
    const double* b = &local[c * 3];
    for (int row = 0; row < 3; ++row)
      out[c * 4 + row] = parent[row] * b[0] + parent[4 + row] * b[1] + parent[8 + row] * b[2] + (c == 3 ? parent[12 + row] : 0.0);
    out[c * 4 + 3] = c == 3 ? 1 : 0;
  }
}

inline void composeWorld(const double* parent, const double* t, const double* q, const double* s, double* out,
                         bool as_stored = false) {
  double local[12];  // columns 0-2 (rotation times scale), then the translation
  localMatrix(t, q, s, local, as_stored);
  applyLocal(parent, local, out);
}

// World matrix of node i (its parent's made already): its rest matrix where it has
// one and is not animated (animated null: none is), else its TRS in `pose`; with
// stored (4 a node), that rotation as it is instead (composeWorld's as_stored).
inline void nodeWorld(const Skeleton& skeleton, size_t i, const double* pose, const uint8_t* animated, double* world,
                      const double* stored = nullptr) {
  const int parent = skeleton.parent[i];
  const double* parent_world = parent < 0 ? nullptr : world + size_t(parent) * 16;
  if (skeleton.has_matrix[i] && !(animated && animated[i])) {
    const double* local = &skeleton.rest_matrix[i * 16];
    if (parent_world) multiplyAffine(parent_world, local, world + i * 16);
    else std::copy(local, local + 16, world + i * 16);
    return;
  }
  const double* p = pose + i * 10;
  if (stored) composeWorld(parent_world, p, stored + i * 4, p + 7, world + i * 16, true);
  else composeWorld(parent_world, p, p + 3, p + 7, world + i * 16);
}

inline double squaredLength4(const double* q) { return q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]; }

std::vector<double> restWorld(const Skeleton& skeleton) {
  std::vector<double> world(skeleton.nodeCount() * 16, 0.0);
  const std::vector<double> rest = restPose(skeleton);
  poseToWorld(skeleton, rest.data(), nullptr, world.data());
  return world;
}

// The calling thread's processor time, seconds.
double threadCpuSeconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return double(now.tv_sec) + 1e-9 * double(now.tv_nsec);
}

double distance3(const double* a, const double* b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// One version of an animation on its skeleton, posed at increasing times, in two
// world matrices a node: as a player that normalizes rotations shows it (world_),
// and as one that uses each quaternion as it is (world_stored_: three.js, or
// glm::mat4_cast without normalize). Normalized integer rotations (SHORT, BYTE) are
// not of unit length; such a player then scales the node's rotation part by about
// |q|^2 - 1 around its axis. The rotation it uses (stored_q_): at a key, and outside
// the keys, the key as it is; between two LINEAR keys three.js's slerp of the keys
// as they are (Quaternion.slerpFlat: the angle from their dot product, the result
// not normalized unless the keys are so close that it lerps); from the first
// CUBICSPLINE key to before the last the normalized value (the spec, and three.js,
// normalize there).
class Poser {
 public:
  // needed (optional, per node, closed under parents): only these nodes are posed, and
  // only the channels on them read; the others' world matrices stay at rest.
  Poser(const Skeleton& skeleton, const std::vector<ChannelRef>& channels, const uint8_t* needed = nullptr)
      : skeleton_(skeleton), channels_(channels), cursor_(channels.size(), 0), slerp_(channels.size()),
        slerp_key_(channels.size(), SIZE_MAX), flat_(channels.size()), trs_(restPose(skeleton)),
        world_(skeleton.nodeCount() * 16), world_stored_(skeleton.nodeCount() * 16),
        stored_q_(skeleton.nodeCount() * 4), weights_(skeleton.nodeCount()) {
    const size_t n = skeleton.nodeCount();
    for (size_t i = 0; i < n; ++i) std::copy_n(&trs_[i * 10 + 3], 4, &stored_q_[i * 4]);
    animated_.assign(n, 0);
    for (const ChannelRef& c : channels)
      if (animated(c)) animated_[size_t(c.node)] = 1;
    read_.resize(channels.size());
    for (size_t c = 0; c < channels.size(); ++c)
      read_[c] = animated(channels[c]) && (needed == nullptr || needed[size_t(channels[c].node)]);
    size_t widest = 4;
    for (const ChannelRef& c : channels)
      if (c.curve) widest = std::max<size_t>(widest, c.curve->dimension);
    value_.resize(widest);
    widest_ = widest;
    pair_key_.assign(channels.size(), SIZE_MAX);
    bool any_view = false;
    for (const ChannelRef& c : channels) any_view = any_view || c.view.kept != nullptr;
    if (any_view) pair_.assign(channels.size() * 2 * widest, 0.0f);
    // Nodes neither animated nor below an animated one keep their rest world matrix:
    // computed once; each pose recomputes the others only (parents first).
    poseToWorld(skeleton_, trs_.data(), animated_.data(), world_.data());
    for (int node : skeleton_.order)
      nodeWorld(skeleton_, size_t(node), trs_.data(), animated_.data(), world_stored_.data(), stored_q_.data());
    std::vector<uint8_t> moving(n, 0);
    for (int node : skeleton.order) {
      const size_t i = size_t(node);
      const int parent = skeleton.parent[i];
      moving[i] = animated_[i] || (parent >= 0 && moving[size_t(parent)]);
      if (moving[i] && (needed == nullptr || needed[i])) moving_order_.push_back(i);
    }
    // A moving node that is not animated and has no rest matrix: its local part, both
    // ways, made once (composeWorld's, from its rest values).
    rest_local_.assign(n * 24, 0.0);
    fixed_local_.assign(n, 0);
    for (size_t i : moving_order_) {
      if (animated_[i] || skeleton.has_matrix[i]) continue;
      const double* p = &trs_[i * 10];
      localMatrix(p, p + 3, p + 7, &rest_local_[i * 24], false);
      localMatrix(p, &stored_q_[i * 4], p + 7, &rest_local_[i * 24 + 12], true);
      fixed_local_[i] = 1;
    }
  }

  // Cursors at the key interval holding t; pose() then walks forward from there.
  void seek(double t) {
    for (size_t c = 0; c < channels_.size(); ++c) {
      const ChannelRef& channel = channels_[c];
      if (!read_[c]) continue;
      const size_t n = keyCount(channel);
      size_t after = 0;  // the first key after t (upper bound)
      if (channel.view.kept == nullptr) {
        const std::vector<float>& times = channel.curve->times;
        after = size_t(std::upper_bound(times.begin(), times.end(), t,
                                        [](double value, float time) { return value < double(time); }) -
                       times.begin());
      } else {
        const std::vector<uint32_t>& kept = *channel.view.kept;
        const std::vector<float>& times = channel.curve->times;
        after = size_t(std::upper_bound(kept.begin(), kept.end(), t,
                                        [&](double value, uint32_t key) { return value < double(times[key]); }) -
                       kept.begin());
      }
      cursor_[c] = after > 0 ? std::min(after - 1, n >= 2 ? n - 2 : 0) : 0;
      slerp_key_[c] = SIZE_MAX;
      pair_key_[c] = SIZE_MAX;
    }
  }

  // Poses at time t (t never decreases between calls, nor is before a seek's).
  // Channels write their own parts of the pose; the other parts stay at rest.
  void pose(double t) {
    for (auto& w : weights_) w.clear();
    for (size_t c = 0; c < channels_.size(); ++c) {
      const ChannelRef& channel = channels_[c];
      if (!read_[c]) continue;
      const Curve& curve = *channel.curve;
      if (channel.view.kept != nullptr) poseView(c, t);
      else poseCurve(c, t);
      double* p = &trs_[size_t(channel.node) * 10];
      switch (channel.path) {
        // (Element by element: a few doubles, not worth a memmove call.)
        case Path::kTranslation: for (int i = 0; i < 3; ++i) p[i] = value_[size_t(i)]; break;
        case Path::kRotation:
          for (int i = 0; i < 4; ++i) p[3 + i] = value_[size_t(i)];
          std::copy_n(stored_value_, 4, &stored_q_[size_t(channel.node) * 4]);
          break;
        case Path::kScale: for (int i = 0; i < 3; ++i) p[7 + i] = value_[size_t(i)]; break;
        case Path::kWeights:
          weights_[size_t(channel.node)].assign(value_.begin(), value_.begin() + curve.dimension);
          break;
      }
    }
    // poseToWorld's arithmetic, on the moving nodes only; then as stored.
    for (size_t i : moving_order_) {
      if (fixed_local_[i]) {
        const int parent = skeleton_.parent[i];
        applyLocal(parent < 0 ? nullptr : &world_[size_t(parent) * 16], &rest_local_[i * 24], &world_[i * 16]);
        applyLocal(parent < 0 ? nullptr : &world_stored_[size_t(parent) * 16], &rest_local_[i * 24 + 12],
                   &world_stored_[i * 16]);
        continue;
      }
      nodeWorld(skeleton_, i, trs_.data(), animated_.data(), world_.data());
      nodeWorld(skeleton_, i, trs_.data(), animated_.data(), world_stored_.data(), stored_q_.data());
    }
  }

  // Point `axis` (-1 origin, 0..2 shell point along local X/Y/Z at local `offset`,
  // from shellOffsets) of node i, world space: rotations normalized, and as stored.
  void point(size_t i, int axis, double offset, double* out) const { worldPoint(&world_[i * 16], axis, offset, out); }
  void storedPoint(size_t i, int axis, double offset, double* out) const {
    worldPoint(&world_stored_[i * 16], axis, offset, out);
  }

  const std::vector<double>& weights(size_t i) const { return weights_[i]; }

 private:
  static size_t keyCount(const ChannelRef& c) { return c.view.kept ? c.view.kept->size() : c.curve->keyCount(); }
  // Time of key j (of the view, where there is one).
  static float keyTime(const ChannelRef& c, size_t j) { return c.curve->times[c.view.kept ? (*c.view.kept)[j] : j]; }
  bool animated(const ChannelRef& c) const {
    return c.node >= 0 && size_t(c.node) < skeleton_.nodeCount() && c.curve && keyCount(c) > 0;
  }

  // three.js's Quaternion.slerpFlat of two keys as they are, the pair's part made once.
  struct FlatSlerp {
    double a[4], b[4];  // b on a's side (dir applied)
    bool same = false, lerp = false;
    double angle = 0, inv_sin = 0;
    void set(const float* qa, const float* qb) {
      same = qa[0] == qb[0] && qa[1] == qb[1] && qa[2] == qb[2] && qa[3] == qb[3];
      double cos = 0;
      for (int i = 0; i < 4; ++i) a[i] = qa[i], b[i] = qb[i], cos += a[i] * b[i];
      const double dir = cos >= 0 ? 1.0 : -1.0;
      for (double& x : b) x *= dir;
      const double sqr_sin = 1 - cos * cos;
      lerp = !(sqr_sin > std::numeric_limits<double>::epsilon());
      if (!lerp) {
        const double sin = std::sqrt(sqr_sin);
        angle = std::atan2(sin, cos * dir);
        inv_sin = 1.0 / sin;
      }
    }
    void at(double u, double* out) const {
      if (same) {
        std::copy_n(a, 4, out);
        return;
      }
      const double s = lerp ? 1 - u : std::sin((1 - u) * angle) * inv_sin;
      const double t = lerp ? u : std::sin(u * angle) * inv_sin;
      for (int i = 0; i < 4; ++i) out[i] = a[i] * s + b[i] * t;
      if (lerp) {
        const double f = 1 / std::sqrt(squaredLength4(out));
        for (int i = 0; i < 4; ++i) out[i] *= f;
      }
    }
  };

  // Slerp from a to b (channel c's keys k and k + 1) at u, normalized (out) and as a
  // player that does not normalize computes it (stored_value_); the pair's parts are
  // made once while k stays.
  void slerpPair(size_t c, size_t k, const float* a, const float* b, double u, double* out) {
    if (slerp_key_[c] != k) {
      const double da[4] = {a[0], a[1], a[2], a[3]}, db[4] = {b[0], b[1], b[2], b[3]};
      slerp_[c] = Slerp(da, db);
      flat_[c].set(a, b);
      slerp_key_[c] = k;
    }
    slerp_[c].at(u, out);
    flat_[c].at(u, stored_value_);
  }

  // The value of channel c's curve at t (into value_).
  void poseCurve(size_t c, double t) {
    const Curve& curve = *channels_[c].curve;
    const Path path = channels_[c].path;
    size_t& k = cursor_[c];
    while (k + 2 < curve.keyCount() && curve.times[k + 1] <= t) ++k;
    if (path == Path::kRotation && curve.interpolation == Interpolation::kLinear && k + 1 < curve.keyCount() &&
        t > double(curve.times[k]) && t < double(curve.times[k + 1])) {
      // What evaluateCurveInInterval computes (slerp), with the key pair's part once.
      slerpPair(c, k, curve.keyValue(k), curve.keyValue(k + 1),
                detail::intervalFraction(curve.times[k], curve.times[k + 1], t), value_.data());
    } else {
      evaluateCurveInInterval(curve, k, t, value_.data());
      if (path == Path::kRotation) {
        std::copy_n(value_.data(), 4, stored_value_);  // a key as it is
        // CUBICSPLINE from the first key to before the last: normalized, keys too (three.js
        // interpolates there, at alpha 0 on a key, and normalizes); before and from the
        // last key on, the key as it is.
        if (curve.interpolation == Interpolation::kCubicSpline && t >= double(curve.times.front()) &&
            t < double(curve.times.back())) {
          const double length = std::sqrt(squaredLength4(stored_value_));
          if (length > 0)
            for (double& x : stored_value_) x /= length;
        }
      }
    }
  }

  // Channel c's view keys k and k + 1 (where there is one) into pair_ (kept for the
  // next poses while k stays).
  void loadPair(size_t c, size_t k) {
    if (pair_key_[c] == k) return;
    const ChannelRef& channel = channels_[c];
    const uint32_t dim = channel.curve->dimension;
    float* pair = &pair_[c * 2 * widest_];
    auto load = [&](size_t j, float* out) {
      const size_t key = (*channel.view.kept)[j];
      if (channel.view.values) channel.view.values(channel.view.context, key, out);
      else std::copy_n(channel.curve->keyValue(key), dim, out);
    };
    if (pair_key_[c] != SIZE_MAX && pair_key_[c] + 1 == k) std::copy_n(pair + widest_, dim, pair);
    else load(k, pair);
    if (k + 1 < keyCount(channel)) load(k + 1, pair + widest_);
    pair_key_[c] = k;
  }

  // What pose() does for a curve, for a view: evaluateCurveInInterval's cases on the
  // view's keys k and k + 1 (LINEAR or STEP), and slerp between rotation keys.
  void poseView(size_t c, double t) {
    const ChannelRef& channel = channels_[c];
    const size_t n = keyCount(channel);
    const uint32_t dim = channel.curve->dimension;
    size_t& k = cursor_[c];
    while (k + 2 < n && double(keyTime(channel, k + 1)) <= t) ++k;
    loadPair(c, k);
    const float* a = &pair_[c * 2 * widest_];
    const float* b = a + widest_;
    double* out = value_.data();
    auto copyKey = [&](const float* v) {
      for (uint32_t i = 0; i < dim; ++i) out[i] = v[i];
      if (channel.path == Path::kRotation) std::copy_n(out, 4, stored_value_);
    };
    if (k + 1 >= n) {
      copyKey(a);  // one key
      return;
    }
    const double t0 = keyTime(channel, k), t1 = keyTime(channel, k + 1);
    if (t <= t0 || channel.view.interpolation == Interpolation::kStep) {
      copyKey(t >= t1 ? b : a);
      return;
    }
    if (t >= t1) {
      copyKey(b);
      return;
    }
    if (channel.path == Path::kRotation) {
      slerpPair(c, k, a, b, detail::intervalFraction(t0, t1, t), out);
      return;
    }
    detail::interpolateLinear(channel.path, dim, a, b, detail::intervalFraction(t0, t1, t), out);
  }

  const Skeleton& skeleton_;
  const std::vector<ChannelRef>& channels_;
  std::vector<size_t> cursor_;
  std::vector<Slerp> slerp_;       // per channel, of the key pair slerp_key_ (rotations)
  std::vector<size_t> slerp_key_;
  std::vector<FlatSlerp> flat_;    // per channel, the same pair as three.js slerps it
  std::vector<double> trs_;    // 10 per node: t, q, s (at rest where no channel writes)
  std::vector<double> world_;  // 16 per node
  std::vector<double> world_stored_;  // 16 per node: rotations as stored (see the class)
  std::vector<double> stored_q_;      // 4 per node: the rotation as a player that does not normalize uses it
  double stored_value_[4] = {0, 0, 0, 1};  // that of the rotation value just made (value_)
  std::vector<size_t> moving_order_;  // animated nodes and their descendants, parents first
  std::vector<uint8_t> fixed_local_;  // per node: moving, its local part fixed (rest_local_)
  std::vector<uint8_t> read_;         // per channel: animated and on a needed node (posed)
  std::vector<double> rest_local_;    // 24 per node: that local part normalized, then as stored
  std::vector<std::vector<double>> weights_;
  std::vector<uint8_t> animated_;
  std::vector<double> value_;
  size_t widest_ = 4;
  std::vector<float> pair_;        // views: per channel, keys pair_key_ and pair_key_ + 1, widest_ floats each
  std::vector<size_t> pair_key_;
};

}  // namespace

std::vector<double> restPose(const Skeleton& skeleton) {
  const size_t n = skeleton.nodeCount();
  std::vector<double> pose(n * 10);
  for (size_t i = 0; i < n; ++i) {
    double* p = &pose[i * 10];
    for (int k = 0; k < 3; ++k) p[k] = skeleton.rest_translation[i * 3 + k];
    for (int k = 0; k < 4; ++k) p[3 + k] = skeleton.rest_rotation[i * 4 + k];
    for (int k = 0; k < 3; ++k) p[7 + k] = skeleton.rest_scale[i * 3 + k];
  }
  return pose;
}

void poseToWorld(const Skeleton& skeleton, const double* pose, const uint8_t* animated, double* world) {
  for (int node : skeleton.order) nodeWorld(skeleton, size_t(node), pose, animated, world);
}

void worldPoint(const double* m, int axis, double offset, double* out) {
  if (axis < 0) {
    for (int k = 0; k < 3; ++k) out[k] = m[12 + k];
    return;
  }
  for (int k = 0; k < 3; ++k) out[k] = m[12 + k] + offset * m[axis * 4 + k];
}

std::vector<double> shellOffsets(const Skeleton& skeleton, double shell_distance) {
  const size_t n = skeleton.nodeCount();
  std::vector<double> offsets(n * 3, shell_distance);
  const std::vector<double> world = restWorld(skeleton);
  const std::vector<double> rest = restPose(skeleton);
  std::vector<uint8_t> unit(n, 0);  // no scale and no matrix on the node or above it
  for (int node : skeleton.order) {
    const size_t i = size_t(node);
    const int parent = skeleton.parent[i];
    const float* s = &skeleton.rest_scale[i * 3];
    unit[i] = !skeleton.has_matrix[i] && s[0] == 1.0f && s[1] == 1.0f && s[2] == 1.0f && (parent < 0 || unit[size_t(parent)]);
    // Unit axes are products of rotations: length 1 (to rounding), the offset is the distance.
    if (unit[i]) continue;
    auto length = [](const double* column) {
      return std::sqrt(column[0] * column[0] + column[1] * column[1] + column[2] * column[2]);
    };
    double unscaled[16];  // the node's rest world matrix with its own scale 1
    bool have_unscaled = false;
    for (int axis = 0; axis < 3; ++axis) {
      double rest_length = length(&world[i * 16 + size_t(axis) * 4]);
      if (!(rest_length > 0) || !std::isfinite(rest_length)) {
        if (!have_unscaled) {
          const double one[3] = {1, 1, 1};
          const double* p = &rest[i * 10];
          composeWorld(parent < 0 ? nullptr : &world[size_t(parent) * 16], p, p + 3, one, unscaled);
          have_unscaled = true;
        }
        rest_length = length(&unscaled[axis * 4]);
        if (!(rest_length > 0) || !std::isfinite(rest_length)) rest_length = 1.0;
      }
      offsets[i * 3 + size_t(axis)] = shell_distance / rest_length;
    }
  }
  return offsets;
}

std::vector<double> restLeverArms(const Skeleton& skeleton, double shell_distance) {
  const size_t n = skeleton.nodeCount();
  const std::vector<double> world = restWorld(skeleton);
  // reach[i]: an upper bound of the distance from node i to any descendant
  // (triangle inequality through each child), in O(n) even for deep chains.
  std::vector<double> reach(n, 0.0);
  for (auto it = skeleton.order.rbegin(); it != skeleton.order.rend(); ++it) {
    const size_t i = size_t(*it);
    const int parent = skeleton.parent[i];
    if (parent < 0) continue;
    const size_t p = size_t(parent);
    reach[p] = std::max(reach[p], distance3(&world[p * 16 + 12], &world[i * 16 + 12]) + reach[i]);
  }
  for (double& r : reach) r += shell_distance;
  return reach;
}

std::vector<double> parentWorldScales(const Skeleton& skeleton) {
  const size_t n = skeleton.nodeCount();
  const std::vector<double> world = restWorld(skeleton);
  std::vector<double> scales(n, 1.0);
  for (size_t i = 0; i < n; ++i) {
    const int parent = skeleton.parent[i];
    if (parent < 0) continue;
    const double* m = &world[size_t(parent) * 16];
    double largest = 0;
    for (int c = 0; c < 3; ++c)
      largest = std::max(largest, std::sqrt(m[c * 4] * m[c * 4] + m[c * 4 + 1] * m[c * 4 + 1] + m[c * 4 + 2] * m[c * 4 + 2]));
    scales[i] = largest;
  }
  return scales;
}

namespace {

// The nodes `a` moves, and their descendants (parents come first in `order`), that
// node_map maps into the second version.
std::vector<size_t> measuredNodes(const Skeleton& sa, const std::vector<ChannelRef>& a, const std::vector<int>& node_map) {
  const size_t n = sa.nodeCount();
  std::vector<uint8_t> moved(n, 0);
  for (const ChannelRef& c : a)
    if (c.node >= 0 && size_t(c.node) < n && c.path != Path::kWeights) moved[size_t(c.node)] = 1;
  for (int node : sa.order)
    if (sa.parent[size_t(node)] >= 0 && moved[size_t(sa.parent[size_t(node)])]) moved[size_t(node)] = 1;
  std::vector<size_t> measured;
  for (size_t i = 0; i < n; ++i)
    if (moved[i] && i < node_map.size() && node_map[i] >= 0) measured.push_back(i);
  return measured;
}

// The nodes with a weights channel in `a` that node_map maps.
std::vector<size_t> weightedNodes(size_t n, const std::vector<ChannelRef>& a, const std::vector<int>& node_map) {
  std::vector<size_t> weighted;
  for (const ChannelRef& c : a)
    if (c.node >= 0 && size_t(c.node) < n && c.path == Path::kWeights && size_t(c.node) < node_map.size() &&
        node_map[size_t(c.node)] >= 0)
      weighted.push_back(size_t(c.node));
  return weighted;
}

// The key times of `channels` merged into `keys` (sorted; may hold repeats), with
// scratch vectors. A reduction's times are among the original's, so most arrays
// are already in it (std::includes, linear) and the rest merge in; no sort of every
// time of every channel. `added`: the distinct time arrays seen (channels often
// share one).
struct KeyMerge {
  std::vector<double> keys, incoming, merged;
  std::vector<const std::vector<float>*> added;

  // The key times of channel c as doubles, ascending, into `incoming`; false where
  // its time array was merged before.
  bool read(const ChannelRef& c) {
    const std::vector<float>& times = c.curve->times;
    if (c.view.kept != nullptr) {
      incoming.resize(c.view.kept->size());
      for (size_t j = 0; j < incoming.size(); ++j) incoming[j] = times[(*c.view.kept)[j]];
    } else {
      if (std::any_of(added.begin(), added.end(), [&](const std::vector<float>* other) { return *other == times; }))
        return false;
      added.push_back(&times);
      incoming.assign(times.begin(), times.end());
    }
    if (!std::is_sorted(incoming.begin(), incoming.end())) std::sort(incoming.begin(), incoming.end());
    return true;
  }

  void add(const std::vector<ChannelRef>& channels) {
    for (const ChannelRef& c : channels) {
      if (!c.curve || !read(c)) continue;
      if (std::includes(keys.begin(), keys.end(), incoming.begin(), incoming.end())) continue;
      merged.clear();
      std::set_union(keys.begin(), keys.end(), incoming.begin(), incoming.end(), std::back_inserter(merged));
      keys.swap(merged);
    }
  }

  // Whether every key time of `channels` is in the sorted `among`.
  bool within(const std::vector<ChannelRef>& channels, const std::vector<double>& among) {
    for (const ChannelRef& c : channels)
      if (c.curve && read(c) && !std::includes(among.begin(), among.end(), incoming.begin(), incoming.end())) return false;
    return true;
  }
};

// Merged keys made unique (0 where there are none).
std::vector<double> uniqueKeys(std::vector<double> keys) {
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  if (keys.empty()) keys.push_back(0.0);
  return keys;
}

// The sample times: the keys, and `subsamples` evenly spaced times between each two.
std::vector<double> spreadTimes(const std::vector<double>& keys, int subsamples) {
  std::vector<double> times;
  times.reserve(keys.size() * size_t(1 + std::max(0, subsamples)));
  for (size_t k = 0; k < keys.size(); ++k) {
    times.push_back(keys[k]);
    if (k + 1 == keys.size()) break;
    for (int s = 1; s <= subsamples; ++s)
      times.push_back(keys[k] + (keys[k + 1] - keys[k]) * double(s) / double(subsamples + 1));
  }
  return times;
}

// The sample times: the union of the key times of both versions, spread.
std::vector<double> sampleTimes(const std::vector<ChannelRef>& a, const std::vector<ChannelRef>& b, int subsamples) {
  KeyMerge merge;
  merge.add(a);
  merge.add(b);
  return spreadTimes(uniqueKeys(std::move(merge.keys)), subsamples);
}

// Whether `reference` stands for the first version under these options and b.
bool referenceApplies(const WorldReference* reference, const std::vector<ChannelRef>& b,
                      const WorldErrorOptions& options) {
  if (reference == nullptr || !reference->usable || reference->subsamples != options.subsamples ||
      reference->shell_distance != options.shell_distance)
    return false;
  KeyMerge merge;
  return merge.within(b, reference->keys);
}

// What one chunk of sample times measured (squared errors).
struct WorldPart {
  std::vector<double> node_max;
  ErrorSite worst;
  double sum_squares = 0;
  size_t count = 0;
  double cpu_seconds = 0;
};

// measureWorldError's measurement: fixed chunks of sample times, each posed from
// scratch into its own part (the parts are summed in chunk order afterwards, so the
// result does not depend on the thread count).
class WorldMeasure {
 public:
  static constexpr size_t kChunk = 512;
  // The percentile from every value, or from every stride-th (by time, then point)
  // where there are more than kPercentileValues: bounded memory (1 MB; a verification
  // of a 10-minute take measures some 4e8 values, and the planner runs several) and a
  // cheap nth_element; 262,144 evenly spread values place the 99th percentile within
  // a fraction of a percent of its rank.
  static constexpr size_t kPercentileValues = size_t(1) << 18;

  // reference: the first version's side, or null (see referenceApplies).
  WorldMeasure(const Skeleton& sa, const std::vector<ChannelRef>& a, const Skeleton& sb,
               const std::vector<ChannelRef>& b, const std::vector<int>& node_map, const WorldErrorOptions& options,
               WorldError& result, const WorldReference* reference = nullptr)
      : sa_(sa), a_(a), sb_(sb), b_(b), node_map_(node_map), options_(options), result_(result),
        n_(sa.nodeCount()), reference_(reference),
        measured_(reference ? reference->measured : measuredNodes(sa, a, node_map)),
        // Shell points are points of each node's local space (virtual vertices), the
        // same in both versions: at the shell distance along each axis in `sa`'s rest pose.
        offsets_(reference ? reference->offsets : shellOffsets(sa, options.shell_distance)),
        weighted_(weightedNodes(n_, a, node_map)),
        times_(reference ? reference->times : sampleTimes(a, b, options.subsamples)) {
    if (options.only_nodes) {
      // The measured nodes asked for and their ancestors, in each skeleton.
      const std::vector<uint8_t>& only = *options.only_nodes;
      needed_a_.assign(n_, 0);
      needed_b_.assign(sb.nodeCount(), 0);
      auto mark = [](const Skeleton& sk, std::vector<uint8_t>& needed, int node) {
        for (int i = node; i >= 0 && size_t(i) < sk.nodeCount() && !needed[size_t(i)]; i = sk.parent[size_t(i)])
          needed[size_t(i)] = 1;
      };
      for (size_t i = 0; i < n_ && i < only.size(); ++i) {
        if (!only[i]) continue;
        mark(sa, needed_a_, int(i));
        if (i < node_map.size()) mark(sb, needed_b_, node_map[i]);
      }
    }
    chunks_ = (times_.size() + kChunk - 1) / kChunk;
    per_time_ = measured_.size() * (options_.shell_distance > 0 ? 4 : 1) + weighted_.size();
    const size_t total = times_.size() * per_time_;
    stride_ = std::max<size_t>(1, (total + kPercentileValues - 1) / kPercentileValues);
    // Value `index` (time index * per_time + point) goes to all[index / stride] when
    // stride divides it: each slot written once, by whichever chunk holds it.
    all_.resize((total + stride_ - 1) / stride_);
    parts_.resize(chunks_);
  }

  void run() {
    if (options_.by_time) {
      result_.times = times_;
      result_.time_max_error.assign(times_.size(), 0.0f);
      result_.time_worst_node.assign(times_.size(), -1);
    }
    detail::parallelFor(chunks_, options_.threads, [&](size_t c) { measureChunk(c); });
    combine();
  }

  // The first version's points at every sample time, into reference->points (per
  // time, per measured node, per point: 3 doubles normalized, 3 as stored), posed as
  // measureChunk poses them.
  void poseReference(WorldReference* reference) const {
    const size_t per_node = options_.shell_distance > 0 ? 4 : 1;
    reference->points.resize(times_.size() * measured_.size() * per_node * 6);
    detail::parallelFor(chunks_, options_.threads, [&](size_t c) {
      Poser pa(sa_, a_);
      pa.seek(times_[c * kChunk]);
      const size_t end = std::min(times_.size(), (c + 1) * kChunk);
      for (size_t ti = c * kChunk; ti < end; ++ti) {
        pa.pose(times_[ti]);
        double* out = &reference->points[ti * measured_.size() * per_node * 6];
        for (size_t i : measured_)
          for (int axis = -1; axis + 1 < int(per_node); ++axis, out += 6) {
            const double offset = axis < 0 ? 0.0 : offsets_[i * 3 + size_t(axis)];
            pa.point(i, axis, offset, out);
            pa.storedPoint(i, axis, offset, out + 3);
          }
      }
    });
  }

 private:
  void measureChunk(size_t c) {
    const double cpu_start = threadCpuSeconds();
    WorldPart& part = parts_[c];
    part.node_max.assign(n_, 0.0);
    // With a reference, the first version is read from it and not posed.
    std::optional<Poser> pa;
    const uint8_t* only = options_.only_nodes ? options_.only_nodes->data() : nullptr;
    const size_t only_size = options_.only_nodes ? options_.only_nodes->size() : 0;
    Poser pb(sb_, b_, only ? needed_b_.data() : nullptr);
    if (!reference_) pa.emplace(sa_, a_, only ? needed_a_.data() : nullptr), pa->seek(times_[c * kChunk]);
    pb.seek(times_[c * kChunk]);
    const size_t per_node = options_.shell_distance > 0 ? 4 : 1;
    size_t index = 0;         // of the value: time index * per_time + point
    size_t next_sampled = 0;  // the next index that stride divides (no division per value)
    size_t slot = 0;          // next_sampled / stride
    size_t current = 0;       // the time index being measured
    // The part's sum and count, held here (in registers) and stored at the end: the
    // same additions in the same order.
    double sum_squares = part.sum_squares;
    size_t count = part.count;
    // Errors are kept squared (max, percentile and the mean square do not need the
    // root; it is taken once at the end).
    auto record = [&](size_t node, int axis, double t, double squared) {
      squared = detail::notNan(squared);  // a NaN pose fails every bound
      sum_squares += squared;
      ++count;
      if (index == next_sampled) {
        all_[slot++] = float(squared);
        next_sampled += stride_;
      }
      ++index;
      part.node_max[node] = std::max(part.node_max[node], squared);
      if (options_.by_time && (result_.time_worst_node[current] < 0 || squared > double(result_.time_max_error[current]))) {
        result_.time_max_error[current] = float(squared);
        result_.time_worst_node[current] = int(node);
      }
      if (squared > part.worst.error || part.worst.node < 0) part.worst = ErrorSite{int(node), axis, t, squared};
    };
    const size_t end = std::min(times_.size(), (c + 1) * kChunk);
    for (size_t ti = c * kChunk; ti < end; ++ti) {
      const double t = times_[ti];
      current = ti;
      index = ti * per_time_;
      slot = (index + stride_ - 1) / stride_;
      next_sampled = slot * stride_;
      if (pa) pa->pose(t);
      pb.pose(t);
      const double* known = reference_ ? &reference_->points[ti * measured_.size() * per_node * 6] : nullptr;
      for (size_t i : measured_) {
        if (only && (i >= only_size || !only[i])) {
          if (known) known += per_node * 6;
          continue;
        }
        const size_t j = size_t(node_map_[i]);
        for (int axis = -1; axis < 3; ++axis) {
          if (axis >= 0 && options_.shell_distance <= 0) break;
          // The point as both kinds of player show both versions: the larger distance.
          double computed[6], q[6];
          const double offset = axis < 0 ? 0.0 : offsets_[i * 3 + size_t(axis)];
          const double* p = computed;
          if (known) {
            p = known, known += 6;
          } else {
            pa->point(i, axis, offset, computed);
            pa->storedPoint(i, axis, offset, computed + 3);
          }
          pb.point(j, axis, offset, q);
          pb.storedPoint(j, axis, offset, q + 3);
          const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
          const double sx = p[3] - q[3], sy = p[4] - q[4], sz = p[5] - q[5];
          record(i, axis, t, std::max(dx * dx + dy * dy + dz * dz, sx * sx + sy * sy + sz * sz));
        }
      }
      for (size_t i : weighted_) {
        if (only && (i >= only_size || !only[i])) continue;
        const std::vector<double>& wa = pa->weights(i);
        const std::vector<double>& wb = pb.weights(size_t(node_map_[i]));
        const std::vector<double>& d = sa_.morph_displacement.size() > i ? sa_.morph_displacement[i] : std::vector<double>();
        double error = 0;
        for (size_t k = 0; k < wa.size(); ++k)
          error += std::fabs(wa[k] - (k < wb.size() ? wb[k] : 0.0)) * (k < d.size() ? d[k] : 0.0);
        record(i, 3, t, error * error);
      }
    }
    part.sum_squares = sum_squares;
    part.count = count;
    part.cpu_seconds = threadCpuSeconds() - cpu_start;
  }

  // The value all_ would hold at `rank` sorted ascending (std::nth_element's), for
  // a rank near the top: the values at or above a threshold taken from every 16th
  // value (a rank a little lower among those) hold the all_.size() - rank largest
  // where they are at least that many, and the value is selected among them (a few
  // percent of the values); else among all.
  float valueAtRank(size_t rank) {
    const size_t top = all_.size() - rank;
    constexpr size_t kStep = 16;
    if (all_.size() >= 64 * kStep) {
      std::vector<float> sample;
      sample.reserve(all_.size() / kStep + 1);
      for (size_t i = 0; i < all_.size(); i += kStep) sample.push_back(all_[i]);
      // Three times as many values above the threshold as needed, on the sample's count.
      const size_t above = std::min(sample.size() - 1, 3 * (top / kStep + 1));
      const size_t at = sample.size() - 1 - above;
      std::nth_element(sample.begin(), sample.begin() + ptrdiff_t(at), sample.end());
      const float threshold = sample[at];
      std::vector<float> high;
      for (float v : all_)
        if (v >= threshold) high.push_back(v);
      if (high.size() >= top) {
        const size_t index = high.size() - top;
        std::nth_element(high.begin(), high.begin() + ptrdiff_t(index), high.end());
        return high[index];
      }
    }
    std::nth_element(all_.begin(), all_.begin() + ptrdiff_t(rank), all_.end());
    return all_[rank];
  }

  // The parts summed in chunk order, the roots taken, the 99th percentile.
  void combine() {
    WorldError& result = result_;
    double sum_squares = 0;
    size_t count = 0;
    for (WorldPart& part : parts_) {
      sum_squares += part.sum_squares;
      count += part.count;
      result.cpu_seconds += part.cpu_seconds;
      for (size_t node = 0; node < n_; ++node) result.node_max_error[node] = std::max(result.node_max_error[node], part.node_max[node]);
      if (part.worst.node >= 0 && (part.worst.error > result.worst.error || result.worst.node < 0)) result.worst = part.worst;
    }
    for (double& e : result.node_max_error) e = std::sqrt(e);
    for (float& e : result.time_max_error) e = std::sqrt(e);
    result.worst.error = std::sqrt(result.worst.error);
    result.sample_count = times_.size();
    result.point_count = measured_.size() * (options_.shell_distance > 0 ? 4 : 1) + weighted_.size();
    result.max_error = result.worst.node >= 0 ? result.worst.error : 0.0;
    result.rms_error = count ? std::sqrt(sum_squares / double(count)) : 0.0;
    if (!all_.empty()) {
      const size_t rank = std::min(all_.size() - 1, size_t(std::ceil(0.99 * double(all_.size()))) - 1);
      result.p99_error = std::min(std::sqrt(double(valueAtRank(rank))), result.max_error);  // stored as float
    }
  }

  const Skeleton& sa_;
  const std::vector<ChannelRef>& a_;
  const Skeleton& sb_;
  const std::vector<ChannelRef>& b_;
  const std::vector<int>& node_map_;
  const WorldErrorOptions& options_;
  WorldError& result_;
  const size_t n_;
  const WorldReference* const reference_;
  const std::vector<size_t> measured_;
  const std::vector<double> offsets_;  // shellOffsets, 3 a node
  const std::vector<size_t> weighted_;
  const std::vector<double> times_;
  std::vector<uint8_t> needed_a_, needed_b_;  // with options.only_nodes: the nodes posed
  size_t chunks_ = 0, per_time_ = 0, stride_ = 1;
  std::vector<float> all_;  // the squared errors the percentile is taken from
  std::vector<WorldPart> parts_;
};

}  // namespace

WorldReference makeWorldReference(const Skeleton& sa, const std::vector<ChannelRef>& a, const std::vector<int>& node_map,
                                  const WorldErrorOptions& options, size_t max_bytes) {
  WorldReference reference;
  reference.subsamples = options.subsamples;
  reference.shell_distance = options.shell_distance;
  if (!weightedNodes(sa.nodeCount(), a, node_map).empty()) return reference;
  KeyMerge merge;
  merge.add(a);
  reference.keys = uniqueKeys(std::move(merge.keys));
  reference.times = spreadTimes(reference.keys, options.subsamples);
  reference.measured = measuredNodes(sa, a, node_map);
  const size_t per_node = options.shell_distance > 0 ? 4 : 1;
  if (double(reference.times.size()) * double(reference.measured.size() * per_node * 6 * sizeof(double)) >
      double(max_bytes))
    return reference;
  reference.offsets = shellOffsets(sa, options.shell_distance);
  WorldError unused;
  WorldMeasure(sa, a, sa, a, node_map, options, unused, &reference).poseReference(&reference);
  reference.usable = true;
  return reference;
}

WorldError measureWorldError(const Skeleton& sa, const std::vector<ChannelRef>& a, const Skeleton& sb,
                             const std::vector<ChannelRef>& b, const std::vector<int>& node_map,
                             const WorldErrorOptions& options, const WorldReference* reference) {
  if (!referenceApplies(reference, b, options)) return measureWorldError(sa, a, sb, b, node_map, options);
  WorldError result;
  result.node_max_error.assign(sa.nodeCount(), 0.0);
  result.partial = options.only_nodes != nullptr;
  WorldMeasure(sa, a, sb, b, node_map, options, result, reference).run();
  return result;
}

WorldError measureWorldError(const Skeleton& sa, const std::vector<ChannelRef>& a, const Skeleton& sb,
                             const std::vector<ChannelRef>& b, const std::vector<int>& node_map,
                             const WorldErrorOptions& options) {
  WorldError result;
  result.node_max_error.assign(sa.nodeCount(), 0.0);
  result.partial = options.only_nodes != nullptr;
  WorldMeasure(sa, a, sb, b, node_map, options, result).run();
  return result;
}

}  // namespace animopt
