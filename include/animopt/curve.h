// Curve: one animation sampler as plain data (key times plus values side by side).
//
// Units follow glTF: seconds, model units (meters), radians; rotations are unit
// quaternions stored x, y, z, w. This header knows nothing of the file format.
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <vector>

#include "animopt/export.h"

namespace animopt {

enum class Interpolation : uint8_t { kLinear, kStep, kCubicSpline };

// What the values are; decides how they are interpolated and how error is measured.
enum class Path : uint8_t {
  kTranslation,  // 3 floats; error: Euclidean distance, model units
  kRotation,     // 4 floats x,y,z,w; LINEAR is slerp; error: angle 2*acos(|dot|), radians
  kScale,        // 3 floats; error: largest component difference (a relative factor)
  kWeights,      // N floats (one per morph target); error: largest component difference
};

// Key times, shared by the curves that copy them (copy on write): channels keyed at
// the same frames, and the stored (rounded) copies of a curve, hold them once. Reads
// through a const object never copy; any write through a non-const one first makes
// the times its own. Like std::vector<float> otherwise, and readable as one.
class ANIMOPT_API KeyTimes {
 public:
  using value_type = float;
  using const_iterator = const float*;
  using iterator = float*;
  using size_type = size_t;

  KeyTimes() = default;
  KeyTimes(std::vector<float> times)  // NOLINT: implicit, as a vector's replacement
      : times_(times.empty() ? nullptr : std::make_shared<std::vector<float>>(std::move(times))) {}
  KeyTimes(std::initializer_list<float> times) : KeyTimes(std::vector<float>(times)) {}

  size_t size() const { return times_ ? times_->size() : 0; }
  bool empty() const { return size() == 0; }
  const float* data() const { return times_ ? times_->data() : nullptr; }
  const float* begin() const { return data(); }
  const float* end() const { return data() + size(); }
  const float& operator[](size_t k) const { return (*times_)[k]; }
  const float& front() const { return times_->front(); }
  const float& back() const { return times_->back(); }
  const std::vector<float>& vector() const { return times_ ? *times_ : emptyVector(); }
  operator const std::vector<float>&() const { return vector(); }  // NOLINT: implicit by design

  // Writes: the times become this curve's own first.
  float* data() { return own().data(); }
  float* begin() { return own().data(); }
  float* end() { return own().data() + size(); }
  float& operator[](size_t k) { return own()[k]; }
  void push_back(float t) { own().push_back(t); }
  void reserve(size_t n) { own().reserve(n); }
  void resize(size_t n, float t = 0.0f) { own().resize(n, t); }
  void assign(size_t n, float t) { own().assign(n, t); }
  template <class It>
  void assign(It first, It last) { own().assign(first, last); }
  void clear() { times_.reset(); }
  // True where both hold the same times without comparing them.
  bool sharedWith(const KeyTimes& other) const { return times_ && times_ == other.times_; }

  friend bool operator==(const KeyTimes& a, const KeyTimes& b) { return a.sharedWith(b) || a.vector() == b.vector(); }
  friend bool operator!=(const KeyTimes& a, const KeyTimes& b) { return !(a == b); }
  friend bool operator==(const KeyTimes& a, const std::vector<float>& b) { return a.vector() == b; }
  friend bool operator==(const std::vector<float>& a, const KeyTimes& b) { return a == b.vector(); }
  friend bool operator!=(const KeyTimes& a, const std::vector<float>& b) { return !(a == b); }
  friend bool operator!=(const std::vector<float>& a, const KeyTimes& b) { return !(a == b); }

 private:
  static const std::vector<float>& emptyVector();
  std::vector<float>& own();
  std::shared_ptr<std::vector<float>> times_;  // null: no keys
};

struct Curve {
  Path path = Path::kTranslation;
  Interpolation interpolation = Interpolation::kLinear;
  uint32_t dimension = 0;     // floats per value: 3, 4 or the morph-target count (>= 1)
  KeyTimes times;             // seconds; finite, strictly increasing
  // keyCount() * stride() floats. LINEAR/STEP: one value per key. CUBICSPLINE: per key
  // in-tangent, value, out-tangent (dimension floats each), as glTF stores them.
  std::vector<float> values;

  size_t keyCount() const { return times.size(); }
  size_t stride() const { return interpolation == Interpolation::kCubicSpline ? 3u * dimension : dimension; }
  // The value (not tangent) of key k: dimension floats.
  const float* keyValue(size_t k) const {
    return values.data() + k * stride() + (interpolation == Interpolation::kCubicSpline ? dimension : 0);
  }
};

ANIMOPT_API const char* pathName(Path path);                    // "translation", "rotation", "scale", "weights"
ANIMOPT_API const char* interpolationName(Interpolation interp);  // "LINEAR", "STEP", "CUBICSPLINE"

// The curve made of keys `kept` (ascending indices into `curve`) with `interpolation`.
// Values are copied bit-exact. From CUBICSPLINE to LINEAR/STEP only the key values are kept;
// from LINEAR/STEP to CUBICSPLINE the tangents are zero.
ANIMOPT_API Curve selectKeys(const Curve& curve, const std::vector<uint32_t>& kept, Interpolation interpolation);

}  // namespace animopt
