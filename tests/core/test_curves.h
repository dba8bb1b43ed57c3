// Small builders shared by the core tests.
#pragma once

#include <cmath>
#include <utility>
#include <vector>

#include "animopt/curve.h"

namespace animopt {
namespace testing_curves {

inline Curve makeCurve(Path path, Interpolation interpolation, uint32_t dimension, std::vector<float> times,
                       std::vector<float> values) {
  Curve curve;
  curve.path = path;
  curve.interpolation = interpolation;
  curve.dimension = dimension;
  curve.times = std::move(times);
  curve.values = std::move(values);
  return curve;
}

// Unit quaternion (x, y, z, w) for `angle` radians about the axis (need not be unit).
inline std::vector<float> quatAxisAngle(double ax, double ay, double az, double angle) {
  const double length = std::sqrt(ax * ax + ay * ay + az * az);
  const double s = std::sin(0.5 * angle) / length;
  return {float(ax * s), float(ay * s), float(az * s), float(std::cos(0.5 * angle))};
}

}  // namespace testing_curves
}  // namespace animopt
