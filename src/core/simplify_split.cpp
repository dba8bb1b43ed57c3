// The recursive split's segment rules (see simplify.cpp for the algorithm): the
// reference samples and split candidates of one curve, where a segment splits, and
// whether the chord of a segment holds the tolerance.
#include "core/simplify_workspace.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "animopt/error.h"
#include "animopt/rotation.h"
#include "animopt/sample.h"
#include "core/curve_math.h"

namespace animopt {
namespace simplify_detail {
namespace {

using detail::kPi;

void buildReference(Workspace& ws) {
  const Curve& curve = *ws.curve;
  const size_t n = ws.key_count;
  const uint32_t dim = ws.dimension;
  const size_t sample_count = (n - 1) * ws.samples_per_key + 1;
  const int subsamples = int(ws.samples_per_key) - 1;
  ws.key_times.resize(n);
  ws.sample_times.resize(sample_count);
  ws.sample_values.resize(sample_count * dim);
  for (size_t k = 0; k < n; ++k) {
    ws.key_times[k] = curve.times[k];
    const size_t s = k * ws.samples_per_key;
    ws.sample_times[s] = ws.key_times[k];
    evaluateCurveInInterval(curve, k, ws.key_times[k], &ws.sample_values[s * dim]);
    if (k + 1 == n) break;
    const double t1 = curve.times[k + 1];
    for (int j = 1; j <= subsamples; ++j) {
      const double t = detail::subsampleTime(ws.key_times[k], t1, j, subsamples);
      ws.sample_times[s + j] = t;
      evaluateCurveInInterval(curve, k, t, &ws.sample_values[(s + j) * dim]);
    }
  }
  if (curve.path == Path::kRotation) {
    ws.sample_units.resize(sample_count * 4);
    for (size_t s = 0; s < sample_count; ++s) {
      const double* v = &ws.sample_values[s * 4];
      const double length = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
      for (int i = 0; i < 4; ++i) ws.sample_units[s * 4 + i] = length > 0 ? v[i] / length : (i == 3 ? 1.0 : 0.0);
    }
    const double quarter = 0.25 * std::min(ws.options.tolerance, kPi);
    ws.tan2_quarter_tolerance = std::tan(quarter) * std::tan(quarter);
    ws.path_prefix.assign(sample_count, 0.0);
    for (size_t s = 1; s < sample_count; ++s) {
      ws.path_prefix[s] = ws.path_prefix[s - 1] + rotationAngle(&ws.sample_values[(s - 1) * 4], &ws.sample_values[s * 4]);
    }
  }
}

void buildCandidates(Workspace& ws) {
  const Curve& curve = *ws.curve;
  const size_t n = ws.key_count;
  ws.candidate_dimension = curve.path == Path::kRotation ? 4 : ws.dimension;
  const uint32_t cdim = ws.candidate_dimension;
  ws.candidates.resize(n * cdim);
  if (curve.path == Path::kRotation) {
    // The key values in place where they lie 4 floats apart (LINEAR, STEP).
    std::vector<float> quaternions;
    if (curve.stride() != 4) {
      quaternions.resize(4 * n);
      for (size_t k = 0; k < n; ++k) std::memcpy(&quaternions[4 * k], curve.keyValue(k), 4 * sizeof(float));
    }
    quaternionsToAxisAngle(curve.stride() == 4 ? curve.values.data() : quaternions.data(), n, ws.candidates.data());
  } else {
    for (size_t k = 0; k < n; ++k) {
      const float* v = curve.keyValue(k);
      for (uint32_t i = 0; i < cdim; ++i) ws.candidates[k * cdim + i] = v[i];
    }
  }
  if (ws.options.criterion != Criterion::kLowe) return;
  // Lowe's space: time over the clip length, each component over its range (a
  // component of range 0 is left unscaled).
  const uint32_t ndim = cdim + 1;
  ws.normalized.resize(n * ndim);
  ws.direction.resize(ndim);
  const double inv_duration = 1.0 / (ws.key_times[n - 1] - ws.key_times[0]);
  for (size_t k = 0; k < n; ++k) ws.normalized[k * ndim] = (ws.key_times[k] - ws.key_times[0]) * inv_duration;
  for (uint32_t i = 0; i < cdim; ++i) {
    double lo = ws.candidates[i];
    double hi = lo;
    for (size_t k = 1; k < n; ++k) {
      lo = std::min(lo, double(ws.candidates[k * cdim + i]));
      hi = std::max(hi, double(ws.candidates[k * cdim + i]));
    }
    const double scale = hi > lo ? 1.0 / (hi - lo) : 1.0;
    for (size_t k = 0; k < n; ++k) ws.normalized[k * ndim + 1 + i] = double(ws.candidates[k * cdim + i]) * scale;
  }
}

// Split-tree depth past which long segments split within their middle (see
// findSplit): 2 log2(n) + 8. Balanced trees never get there.
uint32_t balancedDepth(size_t n) {
  uint32_t log2 = 0;
  while ((size_t(1) << log2) < n) ++log2;
  return 2 * log2 + 8;
}

}  // namespace

// Fills split, deviation and significance of a segment with interior keys. Deeper
// than balancedDepth, a segment of 16 keys or more splits at its largest deviation
// among its middle three quarters of keys: a curve that would peel one key at a time
// (O(n^2)) then halves its segments at least by 7/8 per level, O(n log n) in all.
void findSplit(Workspace& ws, Segment& segment) {
  const uint32_t a = segment.first;
  const uint32_t b = segment.last;
  const uint32_t margin = segment.depth > ws.balanced_depth && b - a >= 16 ? (b - a) / 8 : 0;
  const uint32_t from = a + 1 + margin, to = b - margin;  // interior keys [from, to)
  segment.split = from;
  segment.deviation = -1.0;
  segment.significance = 0.0;
  if (ws.options.criterion == Criterion::kAbsolute) {
    const uint32_t cdim = ws.candidate_dimension;
    const float* ca = &ws.candidates[size_t(a) * cdim];
    const float* cb = &ws.candidates[size_t(b) * cdim];
    // The first key of largest sqrt(sum): the root only where the sum grows past the
    // largest so far (below it the root cannot be larger either).
    double largest_sum = -1.0;
    for (uint32_t k = from; k < to; ++k) {
      const double u = detail::intervalFraction(ws.key_times[a], ws.key_times[b], ws.key_times[k]);
      const float* ck = &ws.candidates[size_t(k) * cdim];
      double sum = 0.0;
      for (uint32_t i = 0; i < cdim; ++i) {
        const double d = double(ck[i]) - (double(ca[i]) + u * (double(cb[i]) - double(ca[i])));
        sum += d * d;
      }
      if (!(sum > largest_sum)) continue;
      const double deviation = std::sqrt(sum);
      if (deviation > segment.deviation) {
        segment.deviation = deviation;
        segment.split = k;
        largest_sum = sum;
      }
    }
    return;
  }
  const uint32_t ndim = ws.candidate_dimension + 1;
  const double* pa = &ws.normalized[size_t(a) * ndim];
  const double* pb = &ws.normalized[size_t(b) * ndim];
  double* e = ws.direction.data();
  double chord2 = 0.0;
  for (uint32_t i = 0; i < ndim; ++i) {
    e[i] = pb[i] - pa[i];
    chord2 += e[i] * e[i];
  }
  const double chord = std::sqrt(chord2);  // > 0: times strictly increase
  for (uint32_t i = 0; i < ndim; ++i) e[i] /= chord;
  for (uint32_t k = from; k < to; ++k) {
    const double* pk = &ws.normalized[size_t(k) * ndim];
    double along = 0.0;
    for (uint32_t i = 0; i < ndim; ++i) along += (pk[i] - pa[i]) * e[i];
    double sum = 0.0;
    for (uint32_t i = 0; i < ndim; ++i) {
      const double d = pk[i] - pa[i] - along * e[i];
      sum += d * d;
    }
    const double deviation = std::sqrt(sum);
    if (deviation > segment.deviation) {
      segment.deviation = deviation;
      segment.split = k;
    }
  }
  segment.significance = segment.deviation / chord;
}

// A rotation segment whose original path spans pi or more (see top).
bool spansHalfTurn(const Workspace& ws, const Segment& segment) {
  if (ws.path_prefix.empty()) return false;
  const double start = ws.path_prefix[size_t(segment.first) * ws.samples_per_key];
  const double end = ws.path_prefix[size_t(segment.last) * ws.samples_per_key];
  return end - start >= kPi;
}

// The interior key whose path length from the start is nearest the middle of the
// segment's path (ties: the lower index). The path is non-decreasing along the keys,
// so its distance to the middle falls, then rises: a binary search finds the first key
// at or past the middle, and the key before it, or the first of the keys that share
// its path length, may be nearer.
uint32_t pathMiddle(const Workspace& ws, const Segment& segment) {
  const size_t spk = ws.samples_per_key;
  auto path = [&](uint32_t k) { return ws.path_prefix[size_t(k) * spk]; };
  const double middle = 0.5 * (path(segment.first) + path(segment.last));
  uint32_t lo = segment.first + 1, hi = segment.last;  // the first key in [lo, hi) at or past the middle
  while (lo < hi) {
    const uint32_t mid = lo + (hi - lo) / 2;
    if (path(mid) < middle) lo = mid + 1;
    else hi = mid;
  }
  const uint32_t after = lo;  // segment.last where every interior key is before the middle
  if (after == segment.first + 1) return after;
  // The key before: the first of those with its path length.
  const double before_path = path(after - 1);
  uint32_t first_equal = segment.first + 1, upper = after - 1;
  while (first_equal < upper) {
    const uint32_t mid = first_equal + (upper - first_equal) / 2;
    if (path(mid) < before_path) first_equal = mid + 1;
    else upper = mid;
  }
  if (after == segment.last) return first_equal;
  return std::abs(before_path - middle) <= std::abs(path(after) - middle) ? first_equal : after;
}

// Rotation segments spanning pi or more of path split at their path's middle (see top).
void findSplitOrPathMiddle(Workspace& ws, Segment& segment) {
  findSplit(ws, segment);
  if (spansHalfTurn(ws, segment)) segment.split = pathMiddle(ws, segment);
}

namespace {

// valueError(rotation, sample s, rebuilt) <= tolerance for a unit `rebuilt`: the
// rotation angle is 4 atan2(|a - b|, |a + b|) for unit a, b on one hemisphere (twice
// the angle between the 4-vectors), so it is within tolerance exactly when
// |a - b|^2 <= tan^2(tolerance / 4) |a + b|^2. Decided so
// where the two sides differ by more than rounding can; the exact angle otherwise,
// so that the answer is always valueError's.
bool rotationWithin(const Workspace& ws, size_t s, const double* rebuilt) {
  if (ws.options.tolerance < kPi) {
    const int quick = detail::rotationWithinQuick(&ws.sample_units[s * 4], rebuilt, ws.tan2_quarter_tolerance);
    if (quick >= 0) return quick == 1;
  }
  return valueError(Path::kRotation, 4, &ws.sample_values[s * 4], rebuilt) <= ws.options.tolerance;
}

// A segment no tolerance accepts: its original rotation path spans pi or more, or
// (kLowe) its significance is above the threshold.
bool neverAccepted(const Workspace& ws, const Segment& segment) {
  if (spansHalfTurn(ws, segment)) return true;
  return ws.options.criterion == Criterion::kLowe && segment.significance > ws.options.lowe_threshold;
}

// A segment's end keys: their reference samples, values and times.
struct SegmentEnds {
  SegmentEnds(const Workspace& ws, const Segment& segment)
      : s0(size_t(segment.first) * ws.samples_per_key), s1(size_t(segment.last) * ws.samples_per_key),
        va(ws.curve->keyValue(segment.first)), vb(ws.curve->keyValue(segment.last)),
        ta(ws.key_times[segment.first]), tb(ws.key_times[segment.last]) {}
  size_t s0, s1;
  const float* va;
  const float* vb;
  double ta, tb;
};

}  // namespace

bool accept(Workspace& ws, const Segment& segment) {
  if (neverAccepted(ws, segment)) return false;
  const SegmentEnds e(ws, segment);
  const Curve& curve = *ws.curve;
  const uint32_t dim = ws.dimension;
  if (curve.path == Path::kRotation) {
    // slerp's per-pair part once (the same bits as detail::interpolateLinear), and
    // the angle test without atan2 where it is clear (exact: see rotationWithin).
    const double da[4] = {e.va[0], e.va[1], e.va[2], e.va[3]}, db[4] = {e.vb[0], e.vb[1], e.vb[2], e.vb[3]};
    const Slerp slerp(da, db);
    auto within = [&](size_t s) {
      slerp.at(detail::intervalFraction(e.ta, e.tb, ws.sample_times[s]), ws.rebuilt.data());
      return rotationWithin(ws, s, ws.rebuilt.data());
    };
    // The middle first: where a smooth curve departs most from the chord, so a
    // span that fails mostly fails at once (the answer is the same in any order).
    const size_t middle = (e.s0 + e.s1) / 2;
    if (middle > e.s0 && !within(middle)) return false;
    for (size_t s = e.s0 + 1; s < e.s1; ++s)
      if (s != middle && !within(s)) return false;
    return true;
  }
  for (size_t s = e.s0 + 1; s < e.s1; ++s) {
    const double u = detail::intervalFraction(e.ta, e.tb, ws.sample_times[s]);
    detail::interpolateLinear(curve.path, dim, e.va, e.vb, u, ws.rebuilt.data());
    if (valueError(curve.path, dim, &ws.sample_values[s * dim], ws.rebuilt.data()) > ws.options.tolerance) return false;
  }
  return true;
}

// The largest error of a segment rebuilt from its end keys, over the reference
// samples strictly inside it (what accept compares with the tolerance, sample by
// sample: accept holds exactly when this is within it); infinity where no tolerance
// is accepted (a path of pi or more, kLowe's significance). Rotations: the angle
// itself (atan2) only at the samples whose |a - b|^2 / |a + b|^2 comes within
// rounding of the largest.
double maxDeviation(Workspace& ws, const Segment& segment) {
  if (neverAccepted(ws, segment)) return HUGE_VAL;
  const SegmentEnds e(ws, segment);
  const Curve& curve = *ws.curve;
  const uint32_t dim = ws.dimension;
  double largest = 0.0;
  if (curve.path == Path::kRotation) {
    const double da[4] = {e.va[0], e.va[1], e.va[2], e.va[3]}, db[4] = {e.vb[0], e.vb[1], e.vb[2], e.vb[3]};
    const Slerp slerp(da, db);
    ws.ratios.resize(std::max<size_t>(ws.ratios.size(), 5 * (e.s1 - e.s0)));
    double* rebuilt = ws.ratios.data();  // 4 a sample, then each sample's ratio
    double* ratio = rebuilt + 4 * (e.s1 - e.s0);
    double top = 0.0;
    for (size_t s = e.s0 + 1; s < e.s1; ++s) {
      double* r = rebuilt + 4 * (s - e.s0 - 1);
      slerp.at(detail::intervalFraction(e.ta, e.tb, ws.sample_times[s]), r);
      ratio[s - e.s0 - 1] = detail::halfAngleRatio(&ws.sample_units[s * 4], r);
      top = std::max(top, ratio[s - e.s0 - 1]);
    }
    const double near_top = top * (1.0 - 1e-6);
    for (size_t s = e.s0 + 1; s < e.s1; ++s) {
      if (ratio[s - e.s0 - 1] >= near_top)
        largest = std::max(largest, valueError(Path::kRotation, 4, &ws.sample_values[s * 4], rebuilt + 4 * (s - e.s0 - 1)));
    }
    return largest;
  }
  for (size_t s = e.s0 + 1; s < e.s1; ++s) {
    const double u = detail::intervalFraction(e.ta, e.tb, ws.sample_times[s]);
    detail::interpolateLinear(curve.path, dim, e.va, e.vb, u, ws.rebuilt.data());
    largest = std::max(largest, valueError(curve.path, dim, &ws.sample_values[s * dim], ws.rebuilt.data()));
  }
  return largest;
}


Workspace& threadWorkspace() {
  thread_local Workspace ws;
  return ws;
}

// The reference, candidates (where the split runs here) and scratch of one curve
// (keyCount() >= 2, not constant).
void prepare(Workspace& ws, const Curve& curve, const SimplifyOptions& options, bool candidates) {
  const size_t n = curve.keyCount();
  // What only some curves fill (an empty path_prefix means "not a rotation").
  ws.path_prefix.clear();
  ws.sample_units.clear();
  ws.normalized.clear();
  ws.direction.clear();
  ws.heap.clear();
  ws.tan2_quarter_tolerance = 0.0;
  ws.curve = &curve;
  ws.options = options;
  ws.key_count = n;
  ws.dimension = curve.dimension;
  ws.samples_per_key = curve.interpolation == Interpolation::kCubicSpline ? kCubicSubsamples + 1 : 1;
  ws.balanced_depth = balancedDepth(n);
  buildReference(ws);
  if (candidates) buildCandidates(ws);
  ws.rebuilt.resize(curve.dimension);
}

}  // namespace simplify_detail
}  // namespace animopt
