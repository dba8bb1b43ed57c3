// Evaluating a curve at a time, exactly as a glTF viewer plays it (glTF 2.0, 3.11 and Appendix C).
#pragma once

#include "animopt/curve.h"
#include "animopt/export.h"

namespace animopt {

// Writes curve.dimension values at time t into out (double precision).
// Before the first key / after the last: the end values. STEP holds a key's value
// until the next key; LINEAR lerps (slerp for rotations); CUBICSPLINE is the Hermite
// spline with tangents scaled by the key interval (rotations normalized).
// Requires curve.keyCount() >= 1.
ANIMOPT_API void evaluateCurve(const Curve& curve, double t, double* out);

// Same, with the key interval k (t_k <= t <= t_{k+1}) already known: no search.
// A t outside the interval gives the nearer end key's value; k >= keyCount() - 1 the last key's.
ANIMOPT_API void evaluateCurveInInterval(const Curve& curve, size_t k, double t, double* out);

// The error between two values of a path, in the path's error units (see Path). A
// value that is not a number is infinitely far (HUGE_VAL): no bound passes it.
ANIMOPT_API double valueError(Path path, uint32_t dimension, const double* a, const double* b);

}  // namespace animopt
