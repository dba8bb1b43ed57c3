// Curve: one animation sampler as plain data (key times plus values side by side).
//
// Units follow glTF: seconds, model units (meters), radians; rotations are unit
// quaternions stored x, y, z, w. This header knows nothing of the file format.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace animopt {

enum class Interpolation : uint8_t { kLinear, kStep, kCubicSpline };

// What the values are; decides how they are interpolated and how error is measured.
enum class Path : uint8_t {
  kTranslation,  // 3 floats; error: Euclidean distance, model units
  kRotation,     // 4 floats x,y,z,w; LINEAR is slerp; error: angle 2*acos(|dot|), radians
  kScale,        // 3 floats; error: largest component difference (a relative factor)
  kWeights,      // N floats (one per morph target); error: largest component difference
};

struct Curve {
  Path path = Path::kTranslation;
  Interpolation interpolation = Interpolation::kLinear;
  uint32_t dimension = 0;     // floats per value: 3, 4 or the morph-target count (>= 1)
  std::vector<float> times;   // seconds; finite, strictly increasing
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

const char* pathName(Path path);                    // "translation", "rotation", "scale", "weights"
const char* interpolationName(Interpolation interp);  // "LINEAR", "STEP", "CUBICSPLINE"

// The curve made of keys `kept` (ascending indices into `curve`) with `interpolation`.
// Values are copied bit-exact. From CUBICSPLINE to LINEAR/STEP only the key values are kept;
// from LINEAR/STEP to CUBICSPLINE the tangents are zero.
Curve selectKeys(const Curve& curve, const std::vector<uint32_t>& kept, Interpolation interpolation);

}  // namespace animopt
