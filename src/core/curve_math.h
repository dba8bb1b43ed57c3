// Internal helpers shared by sampling, error measurement and simplification, so that
// the simplifier rebuilds a segment with the very arithmetic a reduced curve is later
// evaluated and measured with (bit-identical errors).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "animopt/curve.h"
#include "animopt/rotation.h"

namespace animopt {
namespace detail {

// pi, as the core's sources have always named it (the definition: animopt/rotation.h).
using animopt::kPi;

// An error as the largest-error searches compare it: NaN (a value that is not a
// number, which every comparison would pass over) counts as infinitely far.
inline double notNan(double error) { return std::isnan(error) ? HUGE_VAL : error; }

// Where t lies in [t0, t1] as a fraction; t1 > t0.
inline double intervalFraction(double t0, double t1, double t) { return (t - t0) / (t1 - t0); }

// The j-th (1-based) of `count` evenly spaced times strictly between t0 and t1.
inline double subsampleTime(double t0, double t1, int j, int count) {
  return t0 + (t1 - t0) * double(j) / double(count + 1);
}

// For unit 4-vectors a and b (rotations): 1 when the angle between the rotations, as
// valueError computes it (4 atan2(|a - b|, |a + b|), with b or -b, whichever is
// nearer), is clearly within the tolerance whose tan^2(tolerance / 4) is given
// (tolerance < pi), 0 when clearly beyond it, -1 when rounding could decide it (then
// valueError must). |a - b|^2 <= tan^2(tolerance / 4) |a + b|^2, without atan2.
inline int rotationWithinQuick(const double* a, const double* b, double tan2_quarter_tolerance) {
  double d = 0.0, m = 0.0;
  for (int i = 0; i < 4; ++i) {
    d += (a[i] - b[i]) * (a[i] - b[i]);
    m += (a[i] + b[i]) * (a[i] + b[i]);
  }
  if (m < d) {  // the other hemisphere
    const double swap = d;
    d = m;
    m = swap;
  }
  const double bound = tan2_quarter_tolerance * m;
  if (d < bound * (1.0 - 1e-9)) return 1;
  if (d > bound * (1.0 + 1e-9) + 1e-300) return 0;
  return -1;
}

// For unit 4-vectors a and b: |a - b|^2 / |a + b|^2 with b or -b, whichever is
// nearer; the rotation angle between them is 4 atan(sqrt of it), so it orders
// rotation errors without atan2.
inline double halfAngleRatio(const double* a, const double* b) {
  double d = 0.0, m = 0.0;
  for (int i = 0; i < 4; ++i) {
    d += (a[i] - b[i]) * (a[i] - b[i]);
    m += (a[i] + b[i]) * (a[i] + b[i]);
  }
  return std::min(d, m) / std::max(std::max(d, m), 1e-300);
}

// glTF LINEAR between two key values at fraction u: lerp, slerp for rotations.
void interpolateLinear(Path path, uint32_t dimension, const float* a, const float* b, double u, double* out);

}  // namespace detail
}  // namespace animopt
