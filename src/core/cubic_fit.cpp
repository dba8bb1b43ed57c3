// CUBICSPLINE fitting of a LINEAR curve: fewer keys where the motion is smooth.
//
// glTF 2.0 Appendix C: between keys k and k+1 (interval d, u in [0, 1]),
// p(u) = h00 v_k + h10 d b_k + h01 v_k+1 + h11 d a_k+1, normalized for rotations; b_k
// (out-tangent of k) and a_k+1 (in-tangent of k+1) belong to that interval alone. So
// each span's two tangents can be chosen on their own: least squares against the
// original keys inside the span, with the key values fixed. Spans are taken greedily,
// the longest that holds the tolerance from each kept key (doubling, then bisection),
// and every check evaluates the span exactly as the written curve will be evaluated
// (sample.h on float values, tangents as stored).
#include "animopt/simplify.h"

#include <algorithm>
#include <cmath>

#include "animopt/rotation.h"
#include "animopt/sample.h"
#include "core/curve_math.h"

namespace animopt {
namespace {

constexpr int kSubsamples = 3;

struct Fitter {
  const Curve* curve = nullptr;
  double tolerance = 0.0;
  double quantum = 0.0;  // tangent storage step (0: float)
  double limit = HUGE_VAL;  // largest tangent component storable
  uint32_t dim = 0;
  std::vector<float> values;  // key values, rotations sign-aligned
  // The original at every point a span checks: point 4k + q is key k's interval at
  // q / 4 of the way (q = 0: key k itself). Evaluated once, with the arithmetic of
  // every later check; rotations also as unit 4-vectors, for the quick test (where
  // `units`). Held for the keys a span from the current key can reach only: point p
  // in slot p % kRing (spans are at most kCubicSpan keys, 4 kCubicSpan points), so
  // a long take costs no more scratch than a short one.
  static constexpr size_t kRing = 4 * 512;
  static_assert(kRing >= 4 * (kCubicSpan + 1) + 4, "a span's points fit in the ring");
  std::vector<double> point_times, point_values, point_units;
  bool units = false;
  size_t filled = 0;  // keys whose points are made
  double pointTime(size_t p) const { return point_times[p % kRing]; }
  const double* pointValue(size_t p) const { return &point_values[(p % kRing) * dim]; }
  const double* pointUnit(size_t p) const { return &point_units[(p % kRing) * 4]; }

  // Points of key k (and of its interval to k + 1).
  void fillKey(size_t k) {
    const Curve& c = *curve;
    const size_t n = c.keyCount();
    constexpr size_t kPoints = kSubsamples + 1;
    const double a = c.times[k];
    // Rotations: slerp's per-pair part once for the key's points (Slerp::at gives
    // evaluateCurveInInterval's bits).
    Slerp slerp;
    if (c.path == Path::kRotation && k + 1 < n) {
      const float* va = c.keyValue(k);
      const float* vb = c.keyValue(k + 1);
      const double da[4] = {va[0], va[1], va[2], va[3]}, db[4] = {vb[0], vb[1], vb[2], vb[3]};
      slerp = Slerp(da, db);
    }
    for (size_t q = 0; q < kPoints && (q == 0 || k + 1 < n); ++q) {
      const size_t p = (k * kPoints + q) % kRing;
      const double t = q == 0 ? a : a + (double(c.times[k + 1]) - a) * double(q) / double(kSubsamples + 1);
      point_times[p] = t;
      double* v = &point_values[p * dim];
      const double b = q == 0 ? a : double(c.times[k + 1]);
      if (c.path == Path::kRotation && q > 0 && t > a && t < b) slerp.at(detail::intervalFraction(a, b, t), v);
      else evaluateCurveInInterval(c, k, t, v);
      if (units) {
        const double length = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
        for (int x = 0; x < 4; ++x) point_units[p * 4 + x] = length > 0 ? v[x] / length : (x == 3 ? 1.0 : 0.0);
      }
    }
  }
  // Makes the points of every key up to `last`.
  void fillTo(size_t last) {
    while (filled <= last) fillKey(filled++);
  }
  double tan2_quarter = 0.0;  // rotations: tan^2(tolerance / 4); 0: no quick test
  Curve span;                 // two-key CUBICSPLINE scratch
  // The span as evaluateHermite reads it, in doubles: v0, v1 - v0, d b_0, d a_1 per
  // component (evalSpan: the same arithmetic, the same bits).
  double span_t0 = 0, span_t1 = 0, span_d = 0;
  double span_v0[64] = {}, span_dv[64] = {}, span_out[64] = {}, span_in[64] = {};
  std::vector<double> r;      // error ratios of a measured span, scratch
  double out[4 * 64] = {};

  float stored(double tangent) const {
    double t = std::max(-limit, std::min(limit, tangent));
    if (quantum > 0) t = std::round(t / quantum) * quantum;
    return float(t);
  }

  // evaluateCurveInInterval(span, 0, t, out), without its copies and branches.
  void evalSpan(double t, double* result) const {
    if (!(t > span_t0 && t < span_t1)) {
      evaluateCurveInInterval(span, 0, t, result);
      return;
    }
    const double u = detail::intervalFraction(span_t0, span_t1, t);
    const double u2 = u * u;
    const double u3 = u2 * u;
    const double h01 = -2.0 * u3 + 3.0 * u2;
    const double h10 = (u3 - 2.0 * u2 + u) * span_d;
    const double h11 = (u3 - u2) * span_d;
    for (uint32_t x = 0; x < dim; ++x)
      result[x] = span_v0[x] + h01 * span_dv[x] + h10 * span_out[x] + h11 * span_in[x];
    if (curve->path == Path::kRotation) {
      const double length =
          std::sqrt(result[0] * result[0] + result[1] * result[1] + result[2] * result[2] + result[3] * result[3]);
      if (length > 0.0)
        for (int x = 0; x < 4; ++x) result[x] /= length;
    }
  }

  // Fits span [i, j] into `span` (tangents stored); true when every point checked is
  // within tolerance. `measure`: every point is checked and the largest error goes to
  // *error (else the check stops at the first point outside).
  bool fit(size_t i, size_t j, double* error, double* error_time, bool measure = false) {
    const Curve& c = *curve;
    const double t0 = c.times[i], d = double(c.times[j]) - t0;
    const float* vi = &values[i * dim];
    const float* vj = &values[j * dim];
    double s11 = 0, s12 = 0, s22 = 0;
    double rhs1[64] = {}, rhs2[64] = {};
    for (size_t k = i + 1; k < j; ++k) {
      const double u = (double(c.times[k]) - t0) / d;
      const double u2 = u * u, u3 = u2 * u;
      const double h01 = -2.0 * u3 + 3.0 * u2, h10 = u3 - 2.0 * u2 + u, h11 = u3 - u2;
      s11 += h10 * h10, s12 += h10 * h11, s22 += h11 * h11;
      for (uint32_t x = 0; x < dim; ++x) {
        const double res = double(values[k * dim + x]) - vi[x] - h01 * (double(vj[x]) - vi[x]);
        rhs1[x] += h10 * res, rhs2[x] += h11 * res;
      }
    }
    // A small pull towards the chord keeps the tangents tame where few keys decide them.
    const double ridge = 1e-6 * (s11 + s22) + 1e-12;
    const double m11 = s11 + ridge, m22 = s22 + ridge, det = m11 * m22 - s12 * s12;
    float* key0 = span.values.data();
    float* key1 = span.values.data() + 3 * dim;
    for (uint32_t x = 0; x < dim; ++x) {
      const double chord = double(vj[x]) - vi[x];
      const double b1 = rhs1[x] + ridge * chord, b2 = rhs2[x] + ridge * chord;
      const double out_scaled = (m22 * b1 - s12 * b2) / det, in_scaled = (m11 * b2 - s12 * b1) / det;
      key0[x] = 0.0f;
      key0[dim + x] = vi[x];
      key0[2 * dim + x] = stored(out_scaled / d);
      key1[x] = stored(in_scaled / d);
      key1[dim + x] = vj[x];
      key1[2 * dim + x] = 0.0f;
    }
    span.times[0] = c.times[i];
    span.times[1] = c.times[j];
    span_t0 = double(span.times[0]);
    span_t1 = double(span.times[1]);
    span_d = span_t1 - span_t0;
    for (uint32_t x = 0; x < dim; ++x) {
      span_v0[x] = double(key0[dim + x]);
      span_dv[x] = double(key1[dim + x]) - double(key0[dim + x]);
      span_out[x] = double(key0[2 * dim + x]);
      span_in[x] = double(key1[x]);
    }
    // Checked at every original key inside and at kSubsamples points between each two
    // (the original is LINEAR there; a cubic is not), where a verification looks.
    double worst = 0, worst_time = c.times[i];
    const bool quick = tan2_quarter > 0 && !measure;
    if (measure && units) {
      // Rotations: halfAngleRatio orders the errors; the angle itself only where it
      // comes within rounding of the largest, with the same first-largest rule as below.
      r.resize(4 * (j - i));
      double top = 0;
      for (size_t k = i, slot = 0; k < j; ++k)
        for (int q = k == i ? 1 : 0; q <= kSubsamples; ++q, ++slot) {
          const size_t p = k * (kSubsamples + 1) + size_t(q);
          evalSpan(pointTime(p), out);
          r[slot] = detail::halfAngleRatio(pointUnit(p), out);
          top = std::max(top, r[slot]);
        }
      const double near_top = top * (1.0 - 1e-6);
      for (size_t k = i, slot = 0; k < j; ++k)
        for (int q = k == i ? 1 : 0; q <= kSubsamples; ++q, ++slot) {
          if (r[slot] < near_top) continue;
          const size_t p = k * (kSubsamples + 1) + size_t(q);
          evalSpan(pointTime(p), out);
          const double e = valueError(c.path, dim, out, pointValue(p));
          if (!(e <= worst)) worst = e, worst_time = pointTime(p);
        }
      *error = worst;
      *error_time = worst_time;
      return worst <= tolerance;
    }
    // Points 4i + 1 to 4j - 1: key i's own point is exact, and so is key j's.
    const size_t first = i * (kSubsamples + 1) + 1, end = j * (kSubsamples + 1);
    if (!measure) {
      // Only whether every point holds: every kStride-th point first, where a span
      // that fails mostly fails at once (the answer is the same in any order).
      constexpr size_t kStride = 8;
      auto holds = [&](size_t p) {
        evalSpan(pointTime(p), out);
        if (quick && out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3] > 0.25) {
          // evaluateCurveInInterval normalized `out` (a rotation, not of length 0); the
          // quick test's margin is far above that rounding, and where it cannot tell,
          // the angle does.
          const int within = detail::rotationWithinQuick(pointUnit(p), out, tan2_quarter);
          if (within >= 0) return within == 1;
        }
        return valueError(c.path, dim, out, pointValue(p)) <= tolerance;
      };
      for (size_t p = first + kStride / 2; p < end; p += kStride)
        if (!holds(p)) return false;
      for (size_t p = first; p < end; ++p)
        if ((p - first) % kStride != kStride / 2 && !holds(p)) return false;
      return true;
    }
    for (size_t p = first; p < end; ++p) {
      const double t = pointTime(p);
      evalSpan(t, out);
      const double e = valueError(c.path, dim, out, pointValue(p));
      if (!(e <= worst)) worst = e, worst_time = t;
    }
    *error = worst;
    *error_time = worst_time;
    return worst <= tolerance;
  }
};

}  // namespace

CubicFit fitCubicSpline(const Curve& curve, double tolerance, double tangent_quantum, double tangent_limit,
                        size_t max_keys, const std::vector<uint32_t>* pace) {
  CubicFit result;
  const size_t n = curve.keyCount();
  const uint32_t dim = curve.dimension;
  if (n < 2 || dim == 0 || dim > 64 || curve.interpolation != Interpolation::kLinear) return result;
  Fitter f;
  f.curve = &curve;
  f.tolerance = tolerance;
  f.quantum = tangent_quantum;
  f.limit = tangent_limit;
  f.dim = dim;
  f.values.assign(curve.values.begin(), curve.values.end());
  if (curve.path == Path::kRotation) {
    // Component-wise Hermite needs neighbours on one hemisphere (q and -q are one
    // rotation; a value negated reads back the same).
    for (size_t k = 1; k < n; ++k) {
      float* q = &f.values[k * 4];
      const float* p = &f.values[(k - 1) * 4];
      if (double(p[0]) * q[0] + double(p[1]) * q[1] + double(p[2]) * q[2] + double(p[3]) * q[3] < 0)
        for (int x = 0; x < 4; ++x) q[x] = -q[x];
    }
  }
  // The points spans are checked at (see Fitter::point_times), made as the fit moves on.
  f.point_times.resize(Fitter::kRing);
  f.point_values.resize(Fitter::kRing * dim);
  if (curve.path == Path::kRotation && tolerance < 3.14159265358979323846) {
    const double quarter_tan = std::tan(0.25 * tolerance);
    f.tan2_quarter = quarter_tan * quarter_tan;
    f.units = true;
    f.point_units.resize(Fitter::kRing * 4);
    if (!(f.tan2_quarter > 0)) f.tan2_quarter = 0.0;
  }
  f.span.path = curve.path;
  f.span.interpolation = Interpolation::kCubicSpline;
  f.span.dimension = dim;
  f.span.times.assign(2, 0.0f);
  f.span.values.assign(6 * size_t(dim), 0.0f);

  result.curve.path = curve.path;
  result.curve.interpolation = Interpolation::kCubicSpline;
  result.curve.dimension = dim;
  std::vector<float> out_tangent, in_tangent;  // per kept span
  result.kept.push_back(0);
  const size_t pace_keys = pace != nullptr && max_keys != SIZE_MAX ? pace->size() : 0;
  size_t paced = 0;  // pace's keys up to the last kept one
  size_t i = 0;
  while (i + 1 < n) {
    // The longest feasible span from i: doubling, then bisection. A span of two
    // neighbouring keys is taken even where it does not hold (its chord tangents are
    // the straight line, exact but for rounding; for rotations nlerp, not slerp): the
    // result's max_error says so.
    const size_t last = std::min(n - 1, i + size_t(kCubicSpan));
    f.fillTo(last);
    size_t good = i + 1, bad = last + 1;
    double error = 0, error_time = 0, e = 0, et = 0;
    for (size_t step = 2;; step *= 2) {
      const size_t j = std::min(last, i + step);
      if (j <= good) break;
      if (f.fit(i, j, &e, &et)) {
        good = j;
        if (j == last) break;
      } else {
        bad = j;
        break;
      }
    }
    while (bad - good > 1) {
      const size_t mid = good + (bad - good) / 2;
      if (f.fit(i, mid, &e, &et)) good = mid;
      else bad = mid;
    }
    f.fit(i, good, &error, &error_time, /*measure=*/true);
    const float* key0 = f.span.values.data();
    const float* key1 = f.span.values.data() + 3 * dim;
    out_tangent.insert(out_tangent.end(), key0 + 2 * dim, key0 + 3 * dim);
    in_tangent.insert(in_tangent.end(), key1, key1 + dim);
    if (!(error <= result.max_error)) result.max_error = error, result.max_error_time = error_time;
    result.kept.push_back(uint32_t(good));
    // The pace's keys up to this one, and the fit's allowance there.
    while (paced < pace_keys && (*pace)[paced] <= good) ++paced;
    const double allowance =
        pace_keys > 0 ? kCubicPaceSlack * double(max_keys) * double(paced) / double(pace_keys) + double(kCubicPaceKeys)
                      : HUGE_VAL;
    if (result.kept.size() > max_keys || double(result.kept.size()) > allowance) {
      result.kept.clear();
      result.exceeded = true;
      return result;
    }
    i = good;
  }
  const size_t m = result.kept.size();
  result.curve.times.resize(m);
  result.curve.values.assign(m * 3 * dim, 0.0f);
  for (size_t s = 0; s < m; ++s) {
    float* key = result.curve.values.data() + s * 3 * dim;
    result.curve.times[s] = curve.times[result.kept[s]];
    std::copy_n(&f.values[size_t(result.kept[s]) * dim], dim, key + dim);
    if (s > 0) std::copy_n(&in_tangent[(s - 1) * dim], dim, key);
    if (s + 1 < m) std::copy_n(&out_tangent[s * dim], dim, key + 2 * dim);
  }
  // A tangent beyond the float range (values near its end, keys close in time) fails
  // every span it is in (its points are infinitely far: valueError), but a two-key
  // span is taken even so: no such curve can be stored.
  if (!std::all_of(result.curve.values.begin(), result.curve.values.end(), [](float v) { return std::isfinite(v); }))
    return CubicFit();
  result.kept.shrink_to_fit();  // held long: no slack
  result.ok = true;
  return result;
}

}  // namespace animopt
