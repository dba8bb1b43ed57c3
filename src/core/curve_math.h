// Internal helpers shared by sampling, error measurement and simplification, so that
// the simplifier rebuilds a segment with the very arithmetic a reduced curve is later
// evaluated and measured with (bit-identical errors).
#pragma once

#include <cstdint>

#include "animopt/curve.h"

namespace animopt {
namespace detail {

// Where t lies in [t0, t1] as a fraction; t1 > t0.
inline double intervalFraction(double t0, double t1, double t) { return (t - t0) / (t1 - t0); }

// The j-th (1-based) of `count` evenly spaced times strictly between t0 and t1.
inline double subsampleTime(double t0, double t1, int j, int count) {
  return t0 + (t1 - t0) * double(j) / double(count + 1);
}

// glTF LINEAR between two key values at fraction u: lerp, slerp for rotations.
void interpolateLinear(Path path, uint32_t dimension, const float* a, const float* b, double u, double* out);

}  // namespace detail
}  // namespace animopt
