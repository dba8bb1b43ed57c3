// Curve evaluation as a glTF viewer plays it: glTF 2.0 specification, section 3.11
// (Animations) and Appendix C (Interpolation).
#include "animopt/sample.h"

#include <algorithm>
#include <cmath>

#include "animopt/rotation.h"
#include "core/curve_math.h"

namespace animopt {
namespace {

void copyKey(const Curve& curve, size_t k, double* out) {
  const float* v = curve.keyValue(k);
  for (uint32_t i = 0; i < curve.dimension; ++i) out[i] = v[i];
}

// Appendix C: p(s) = h00 v_k + h10 d b_k + h01 v_k+1 + h11 d a_k+1, with d the key
// interval, b_k the out-tangent of key k and a_k+1 the in-tangent of key k+1.
// Written as v_k + h01 (v_k+1 - v_k) + ... (h00 = 1 - h01) so that a flat span with
// zero tangents gives its value exactly.
void evaluateHermite(const Curve& curve, size_t k, double u, double* out) {
  const uint32_t dim = curve.dimension;
  const double d = double(curve.times[k + 1]) - double(curve.times[k]);
  const double u2 = u * u;
  const double u3 = u2 * u;
  const double h01 = -2.0 * u3 + 3.0 * u2;
  const double h10 = (u3 - 2.0 * u2 + u) * d;
  const double h11 = (u3 - u2) * d;
  const float* v0 = curve.keyValue(k);
  const float* v1 = curve.keyValue(k + 1);
  const float* out_tangent0 = v0 + dim;
  const float* in_tangent1 = v1 - dim;
  for (uint32_t i = 0; i < dim; ++i) {
    out[i] = double(v0[i]) + h01 * (double(v1[i]) - double(v0[i])) + h10 * double(out_tangent0[i]) +
             h11 * double(in_tangent1[i]);
  }
  if (curve.path == Path::kRotation) {
    const double length = std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3]);
    if (length > 0.0) {
      for (int i = 0; i < 4; ++i) out[i] /= length;
    }
  }
}

}  // namespace

namespace detail {

void interpolateLinear(Path path, uint32_t dimension, const float* a, const float* b, double u, double* out) {
  if (path == Path::kRotation) {
    const double da[4] = {a[0], a[1], a[2], a[3]};
    const double db[4] = {b[0], b[1], b[2], b[3]};
    slerp(da, db, u, out);
    return;
  }
  for (uint32_t i = 0; i < dimension; ++i) out[i] = double(a[i]) + u * (double(b[i]) - double(a[i]));
}

}  // namespace detail

void evaluateCurveInInterval(const Curve& curve, size_t k, double t, double* out) {
  const size_t key_count = curve.keyCount();
  if (k + 1 >= key_count) {
    copyKey(curve, key_count - 1, out);
    return;
  }
  const double t0 = curve.times[k];
  const double t1 = curve.times[k + 1];
  if (t <= t0 || curve.interpolation == Interpolation::kStep) {
    copyKey(curve, t >= t1 ? k + 1 : k, out);
    return;
  }
  if (t >= t1) {
    copyKey(curve, k + 1, out);
    return;
  }
  const double u = detail::intervalFraction(t0, t1, t);
  if (curve.interpolation == Interpolation::kCubicSpline) {
    evaluateHermite(curve, k, u, out);
  } else {
    detail::interpolateLinear(curve.path, curve.dimension, curve.keyValue(k), curve.keyValue(k + 1), u, out);
  }
}

void evaluateCurve(const Curve& curve, double t, double* out) {
  const size_t key_count = curve.keyCount();
  if (key_count == 1 || t <= curve.times.front()) {
    copyKey(curve, 0, out);
    return;
  }
  if (t >= curve.times.back()) {
    copyKey(curve, key_count - 1, out);
    return;
  }
  // First key strictly after t; t is inside, so it is neither the first nor past the end.
  const auto next = std::upper_bound(curve.times.begin(), curve.times.end(), t,
                                     [](double value, float time) { return value < double(time); });
  evaluateCurveInInterval(curve, size_t(next - curve.times.begin()) - 1, t, out);
}

double valueError(Path path, uint32_t dimension, const double* a, const double* b) {
  double error = 0.0;
  switch (path) {
    case Path::kRotation:
      error = rotationAngle(a, b);
      break;
    case Path::kTranslation: {
      double sum = 0.0;
      for (uint32_t i = 0; i < dimension; ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
      error = std::sqrt(sum);
      break;
    }
    case Path::kScale:
    case Path::kWeights:
      for (uint32_t i = 0; i < dimension; ++i) {
        const double d = std::abs(a[i] - b[i]);
        if (std::isnan(d)) return HUGE_VAL;  // (std::max would pass over it)
        error = std::max(error, d);
      }
      break;
  }
  return detail::notNan(error);
}

}  // namespace animopt
