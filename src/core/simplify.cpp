// Keyframe reduction by Lowe's recursive split (Ramer-Douglas-Peucker), run with an
// explicit priority queue instead of recursion.
//
// Lim & Thalmann, "Key-posture extraction out of human motion data by curve
// simplification", EMBS 2001; Lowe, "Three-dimensional object recognition from single
// two-dimensional images", AI 31 (1987). glTF 2.0 Appendix C for the interpolations.
//
// A segment [a, b] of kept keys is accepted when the channel rebuilt from keys a and b
// with the output interpolation is within tolerance at every reference sample strictly
// inside it, its original rotation path is shorter than pi, and (kLowe) its
// significance is at most lowe_threshold. Otherwise it splits at the interior key of
// largest deviation in candidate space. Split keys depend only on the candidates, never
// on the tolerance, so the split tree is fixed and a larger tolerance accepts segments
// higher in it: the kept set can only shrink as the tolerance grows.
//
// A rotation segment whose original path spans pi or more is never accepted at any
// tolerance; it splits at the key nearest the middle of its path instead (ties: the
// lower index), so a steady spin is not peeled one key at a time. This rule, too, is
// independent of the tolerance.
//
// split_order: segments wait in a max-heap keyed by their split deviation (ties: the
// segment starting earlier), so keys are added in decreasing deviation of the segment
// they split, "most significant first".
#include "animopt/simplify.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "animopt/error.h"
#include "animopt/rotation.h"
#include "animopt/sample.h"
#include "core/curve_math.h"
#include "core/fast_math.h"

namespace animopt {
namespace {

using detail::kPi;

struct Segment {
  uint32_t first = 0;
  uint32_t last = 0;
  uint32_t depth = 0;        // in the split tree (the root: 0)
  uint32_t split = 0;        // interior key of largest deviation
  double deviation = 0.0;    // at `split`: vertical (kAbsolute) or perpendicular (kLowe)
  double significance = 0.0;  // kLowe: largest perpendicular distance / chord length
};

// Heap order: larger deviation first, then the earlier segment.
bool lowerPriority(const Segment& a, const Segment& b) {
  if (a.deviation != b.deviation) return a.deviation < b.deviation;
  return a.first > b.first;
}

// Everything one call needs, allocated once.
struct Workspace {
  const Curve* curve = nullptr;
  SimplifyOptions options;
  size_t key_count = 0;
  uint32_t dimension = 0;
  uint32_t samples_per_key = 1;       // reference samples from one key to the next
  std::vector<double> key_times;
  std::vector<double> sample_times;   // reference: key times, plus subsamples for cubic
  std::vector<double> sample_values;  // reference values, dimension each
  std::vector<double> path_prefix;    // rotation: original path angle up to each sample
  std::vector<double> sample_units;   // rotation: the reference values normalized
  double tan2_quarter_tolerance = 0.0;  // rotation: tan^2(tolerance / 4)
  uint32_t candidate_dimension = 0;
  std::vector<float> candidates;      // raw values or continuous axis-angle (floats: what they are made as)
  std::vector<double> normalized;     // kLowe: (time, candidates) scaled, 1 + candidate_dimension each
  std::vector<double> rebuilt;        // dimension
  std::vector<double> direction;      // kLowe chord, 1 + candidate_dimension
  std::vector<Segment> heap;
  std::vector<uint32_t> best, previous, split_next;  // optimalKeys
  std::vector<double> tangents, limits;              // optimalKeys, rotations
  uint32_t balanced_depth = 0;
  std::vector<double> ratios;         // scratch of maxDeviation
};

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

// True when every key holds the first key's value bit-exactly (cubic: with zero tangents).
bool isConstant(const Curve& curve) {
  const size_t bytes = curve.dimension * sizeof(float);
  for (size_t k = 1; k < curve.keyCount(); ++k) {
    if (std::memcmp(curve.keyValue(k), curve.keyValue(0), bytes) != 0) return false;
  }
  if (curve.interpolation != Interpolation::kCubicSpline) return true;
  for (size_t k = 0; k < curve.keyCount(); ++k) {
    const float* key = curve.values.data() + k * curve.stride();
    for (uint32_t i = 0; i < curve.dimension; ++i) {
      if (key[i] != 0.0f || key[2 * curve.dimension + i] != 0.0f) return false;
    }
  }
  return true;
}

void measureInto(const Curve& curve, SimplifyResult& result) {
  const int subsamples = curve.interpolation == Interpolation::kCubicSpline ? kCubicSubsamples : 0;
  const CurveError error = measureCurveError(curve, selectKeys(curve, result.kept, result.interpolation), subsamples);
  result.max_error = error.max_error;
  result.max_error_time = error.time;
}

SimplifyResult simplifyStep(const Curve& curve) {
  SimplifyResult result;
  result.interpolation = Interpolation::kStep;
  const size_t n = curve.keyCount();
  result.kept.reserve(n);
  const size_t bytes = curve.dimension * sizeof(float);
  for (size_t k = 0; k < n; ++k) {
    if (k == 0 || k + 1 == n || std::memcmp(curve.keyValue(k), curve.keyValue(k - 1), bytes) != 0) {
      result.kept.push_back(uint32_t(k));
    }
  }
  result.split_keys = uint32_t(result.kept.size());
  measureInto(curve, result);
  return result;
}

SimplifyResult keepCubic(const Curve& curve) {
  SimplifyResult result;
  result.interpolation = Interpolation::kCubicSpline;
  result.kept.resize(curve.keyCount());
  for (size_t k = 0; k < curve.keyCount(); ++k) result.kept[k] = uint32_t(k);
  result.max_error = 0.0;
  result.max_error_time = curve.times.front();
  result.split_keys = uint32_t(result.kept.size());
  return result;
}

// log(conj(a) * b) for unit quaternions (x, y, z, w), in the hemisphere w >= 0: the
// half-angle rotation vector taking a to b; returns its length, the half angle.
double relativeLog(const double* a, const double* b, double* out) {
  const double ax = -a[0], ay = -a[1], az = -a[2], aw = a[3];
  const double bx = b[0], by = b[1], bz = b[2], bw = b[3];
  double w = aw * bw - (ax * bx + ay * by + az * bz);
  double x = aw * bx + bw * ax + (ay * bz - az * by);
  double y = aw * by + bw * ay + (az * bx - ax * bz);
  double z = aw * bz + bw * az + (ax * by - ay * bx);
  if (w < 0) w = -w, x = -x, y = -y, z = -z;
  const double v2 = x * x + y * y + z * z;
  double scale = 1.0, half = 0.0;
  if (w > 0 && v2 <= 0.4356 * w * w) {
    // Half angles up to atan(0.66), most of them: scale = atan(v / w) / v from
    // atan(t) / t in t^2 = v^2 / w^2, two divisions and no root on the way.
    double numerator = 0, denominator = 1;
    detail::atanOverXParts(v2 / (w * w), &numerator, &denominator);
    scale = numerator / (denominator * w);
    half = scale * std::sqrt(v2);
  } else if (v2 > 0) {
    const double v = std::sqrt(v2);
    half = detail::atan2NonNegative(v, w);
    scale = half / v;
  }
  out[0] = x * scale;
  out[1] = y * scale;
  out[2] = z * scale;
  return half;
}

// The min-# key set under the same acceptance test as the recursive split: a
// shortest path from key 0 to key n-1 over the spans [i, j] that `accept` takes,
// plus the recursive split's spans (accepted by construction), so it never keeps
// more keys. Spans starting at i are tried in increasing j up to kOptimalSpan keys:
//   - a span that cannot improve the path to j is not tested;
//   - rotations: once the original path from i spans pi, no longer span can hold;
//   - other paths: the velocity of span [i, j] must lie, for every interior sample
//     s, in the box around (y_s - v_i) / (t_s - t_i) of half-width tolerance /
//     (t_s - t_i) (exact for scale and weights, which use the largest component;
//     it contains the ball of translations); when those boxes stop intersecting, no
//     longer span can hold. A velocity inside them all is then checked exactly.
//   - rotations likewise, in the tangent space at key i: slerp from q_i is the
//     straight line u * w_j there (w = log(conj(q_i) q), half-angle vectors), and on
//     the unit sphere of quaternions, for points within R < pi/4 of q_i, distances
//     shrink at most by sin(R) / R (Rauch), so an error of at most tolerance needs
//     |u w_j - w_s| <= (tolerance / 2) R / sin(R), R = |w_s| + tolerance / 2. Samples
//     farther than 0.7 rad (half angle) from q_i add no box (still sound).
//     And the exponential map of the unit sphere shortens distances (its differential
//     scales by 1 and sin(r) / r <= 1), so |u w_j - w_s| <= tolerance / 2 at every
//     interior sample means the span holds: then no slerp is needed (accept is run
//     only where a sample misses this, and decides).
// Returns false when no path exists (a cubic original that LINEAR cannot follow).
bool optimalKeys(Workspace& ws, const std::vector<uint8_t>& split_kept, std::vector<uint32_t>* out) {
  const Curve& curve = *ws.curve;
  const uint32_t n = uint32_t(ws.key_count);
  const uint32_t dim = ws.dimension;
  const uint32_t spk = ws.samples_per_key;
  const bool rotation = curve.path == Path::kRotation;
  const double tolerance = ws.options.tolerance;
  constexpr uint32_t kUnreached = UINT32_MAX;
  std::vector<uint32_t>& best = ws.best;
  std::vector<uint32_t>& previous = ws.previous;
  best.assign(n, kUnreached);
  previous.assign(n, 0);
  // The recursive split's spans: from each kept key to the next.
  std::vector<uint32_t>& split_next = ws.split_next;
  split_next.assign(n, 0);
  for (uint32_t k = 0, last = 0; k < n; ++k)
    if (split_kept[k]) {
      if (k > 0) split_next[last] = k;
      last = k;
    }
  // Rotations are pruned in the tangent space at q_i (3 components), the others in
  // their own values.
  constexpr double kTangentReach = 0.7;  // half-angle radians; + tolerance / 2 < pi / 4
  const bool rotation_boxes = rotation && kTangentReach + tolerance / 2 < kPi / 4;
  const uint32_t box_dim = rotation ? 3 : dim;
  std::vector<double> lo(box_dim), hi(box_dim), origin(dim);
  // Rotations: the tangent of each sample from key i on, 3 each.
  std::vector<double>& tangents = ws.tangents;
  // And the tangent-space distance no span that holds exceeds at each sample: the
  // box's half-width before dividing by dt, as a radius (HUGE_VAL: no box).
  std::vector<double>& limits = ws.limits;
  // The sufficient test's bound, with a margin far above rounding.
  const bool quick_holds = rotation_boxes && tolerance > 1e-5;
  const double holds2 = (0.5 * tolerance * (1.0 - 1e-7)) * (0.5 * tolerance * (1.0 - 1e-7));
  best[0] = 1;
  for (uint32_t i = 0; i + 1 < n; ++i) {
    if (best[i] == kUnreached) continue;
    const float* vi = curve.keyValue(i);
    for (uint32_t d = 0; d < dim; ++d) origin[d] = vi[d];
    const double ti = ws.key_times[i];
    std::fill(lo.begin(), lo.end(), -HUGE_VAL);
    std::fill(hi.begin(), hi.end(), HUGE_VAL);
    bool boxes_meet = true;
    // Rotations: the end's tangent (and its half angle), made for span [i, j - 1],
    // is that of an interior sample of [i, j].
    size_t end_sample = SIZE_MAX;
    double end_reach = 0.0;
    const uint32_t last = std::min<uint64_t>(n - 1, uint64_t(i) + kOptimalSpan);
    for (uint32_t j = i + 1; j <= last && boxes_meet; ++j) {
      if (rotation && ws.path_prefix[size_t(j) * spk] - ws.path_prefix[size_t(i) * spk] >= kPi) break;
      if (!rotation || rotation_boxes) {
        // The samples that became interior: from the previous end up to this one (and,
        // for rotations, the tangent of the end itself).
        const size_t s_end = size_t(j) * spk + (rotation ? 1 : 0);
        if (rotation && tangents.size() < 3 * (s_end - size_t(i) * spk)) {
          tangents.resize(6 * (s_end - size_t(i) * spk));
          limits.resize(2 * (s_end - size_t(i) * spk));
        }
        for (size_t s = size_t(j - 1) * spk + (j - 1 == i ? 1 : 0); s < s_end; ++s) {
          const double dt = ws.sample_times[s] - ti, inv_dt = 1.0 / dt;
          const double* c = &ws.sample_values[s * dim];
          double r = tolerance * inv_dt;
          if (rotation) {
            double* tangent = &tangents[3 * (s - size_t(i) * spk)];
            const double reach = s == end_sample ? end_reach
                                                 : relativeLog(&ws.sample_units[size_t(i) * spk * 4], &ws.sample_units[s * 4], tangent);
            if (s == size_t(j) * spk) {  // the end: no box
              end_sample = s;
              end_reach = reach;
              break;
            }
            double& limit = limits[s - size_t(i) * spk];
            limit = HUGE_VAL;
            if (reach > kTangentReach) continue;
            // R / sin(R) <= 1 + R^2 / 6 + 7 R^4 / 360 + R^6 / 400 for R <= pi / 4 (the
            // series' next terms add less than the last one's slack): a box no smaller.
            const double R = reach + tolerance / 2, R2 = R * R;
            const double reach_bound = (tolerance / 2) * (1.0 + R2 * (1.0 / 6 + R2 * (7.0 / 360 + R2 * (1.0 / 400))));
            limit = reach_bound * (1.0 + 2e-9) + 1e-15;
            r = reach_bound * inv_dt;
            c = tangent;
          }
          // The slack: rounding of r and of the centres (products with 1 / dt).
          r = r * (1.0 + 1e-9) + 1e-300;
          for (uint32_t d = 0; d < box_dim; ++d) {
            const double centre = (c[d] - (rotation ? 0.0 : origin[d])) * inv_dt;
            const double half_width = r + 4e-16 * std::fabs(centre);
            lo[d] = std::max(lo[d], centre - half_width);
            hi[d] = std::min(hi[d], centre + half_width);
            if (lo[d] > hi[d]) boxes_meet = false;
          }
        }
        if (!boxes_meet) break;
      }
      if (best[i] + 1 >= best[j]) continue;  // cannot improve the path to j
      if (!rotation || rotation_boxes) {
        const float* vj = curve.keyValue(j);
        const double dt = ws.key_times[j] - ti;
        const double* target = rotation ? &tangents[3 * (size_t(j - i) * spk)] : nullptr;
        bool inside = true;
        for (uint32_t d = 0; d < box_dim && inside; ++d) {
          const double w = rotation ? target[d] / dt : (double(vj[d]) - origin[d]) / dt;
          inside = w >= lo[d] && w <= hi[d];
        }
        if (!inside) continue;
      }
      Segment segment;
      segment.first = i;
      segment.last = j;
      // Adjacent keys of a LINEAR or STEP original rebuild it exactly (nothing lies
      // between them); otherwise the sufficient test above (and its converse: a
      // sample farther from the chord than its box's radius fails the span), else
      // the recursive split's own test decides.
      bool holds = j == i + 1 && spk == 1, fails = false;
      if (!holds && quick_holds) {
        const double* wj = &tangents[3 * (size_t(j - i) * spk)];
        const double tj = ws.key_times[j];
        holds = true;
        // Each interior sample either holds, fails the span, or leaves it to accept;
        // the middle first, where a span that fails mostly does (the answer is the
        // same in any order).
        auto check = [&](size_t s) {
          const double u = detail::intervalFraction(ti, tj, ws.sample_times[s]);
          const double* w = &tangents[3 * (s - size_t(i) * spk)];
          const double dx = u * wj[0] - w[0], dy = u * wj[1] - w[1], dz = u * wj[2] - w[2];
          const double distance2 = dx * dx + dy * dy + dz * dz;
          if (distance2 <= holds2) return;
          holds = false;
          const double limit = limits[s - size_t(i) * spk];
          fails = distance2 > limit * limit;
        };
        const size_t first = size_t(i) * spk + 1, end = size_t(j) * spk, middle = (first + end) / 2;
        if (middle < end) check(middle);
        for (size_t s = first; s < end && !fails; ++s)
          if (s != middle) check(s);
      }
      if (fails || (!holds && !accept(ws, segment))) continue;
      best[j] = best[i] + 1;
      previous[j] = i;
    }
    // The recursive split's span from i, however long.
    const uint32_t j = split_next[i];
    if (split_kept[i] && j > last && best[i] + 1 < best[j]) {
      best[j] = best[i] + 1;
      previous[j] = i;
    }
  }
  if (best[n - 1] == kUnreached) return false;
  out->assign(best[n - 1], 0);
  for (uint32_t k = n - 1, slot = best[n - 1]; slot > 0; k = previous[k]) {
    (*out)[--slot] = k;
    if (k == 0) break;
  }
  return true;
}

// One workspace a thread, reused by every call on it: its buffers keep their
// capacity, so the per-key loops of later calls allocate nothing. prepare() resets
// what a call reads. (No call nests another on the same thread.)
Workspace& threadWorkspace() {
  thread_local Workspace ws;
  return ws;
}

// The reference, candidates (where the split runs here) and scratch of one curve
// (keyCount() >= 2, not constant).
void prepare(Workspace& ws, const Curve& curve, const SimplifyOptions& options, bool candidates = true) {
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

// The indices of the keys flagged in `kept`, ascending, without spare capacity
// (results are held long).
std::vector<uint32_t> keptIndices(const std::vector<uint8_t>& kept) {
  std::vector<uint32_t> indices;
  indices.reserve(kept.size() - size_t(std::count(kept.begin(), kept.end(), uint8_t(0))));
  for (size_t k = 0; k < kept.size(); ++k)
    if (kept[k]) indices.push_back(uint32_t(k));
  return indices;
}

// Where the recursive split kept `kept` (flags): the result, with kOptimal's keys
// where asked, CUBICSPLINE originals kept whole where that is not larger, measured
// where asked.
SimplifyResult finishKept(Workspace& ws, const std::vector<uint8_t>& kept, Method method, bool measure) {
  const Curve& curve = *ws.curve;
  const size_t n = ws.key_count;
  SimplifyResult result;
  result.interpolation = Interpolation::kLinear;
  result.kept = keptIndices(kept);
  result.split_keys = uint32_t(result.kept.size());
  if (method == Method::kOptimal && ws.options.criterion == Criterion::kAbsolute && result.kept.size() > 2) {
    std::vector<uint32_t> optimal;
    if (optimalKeys(ws, kept, &optimal) && optimal.size() <= result.kept.size()) result.kept = std::move(optimal);
  }
  if (curve.interpolation == Interpolation::kCubicSpline) {
    const size_t linear_bytes = result.kept.size() * (4 + 4 * size_t(curve.dimension));
    const size_t cubic_bytes = n * (4 + 12 * size_t(curve.dimension));
    if (linear_bytes >= cubic_bytes) return keepCubic(curve);
  }
  if (measure) measureInto(curve, result);
  return result;
}

// One key, or every key the same: the first and last keys.
SimplifyResult trivialResult(const Curve& curve) {
  SimplifyResult result;
  result.interpolation = Interpolation::kLinear;
  result.kept.push_back(0);
  if (curve.keyCount() > 1) result.kept.push_back(uint32_t(curve.keyCount() - 1));
  result.split_order = result.kept;
  result.split_keys = uint32_t(result.kept.size());
  measureInto(curve, result);
  return result;
}

// The largest float not above x (x itself where it is one; NaN stays NaN).
float floatBelow(double x) {
  float f = float(x);
  if (double(f) > x) f = std::nextafter(f, -HUGE_VALF);
  return f;
}

}  // namespace

SimplifyResult simplifyCurve(const Curve& curve, const SimplifyOptions& options) {
  const size_t n = curve.keyCount();
  if (n == 0) return SimplifyResult();
  if (curve.interpolation == Interpolation::kStep) return simplifyStep(curve);
  if (n == 1 || isConstant(curve)) return trivialResult(curve);
  const bool cubic = curve.interpolation == Interpolation::kCubicSpline;

  Workspace& ws = threadWorkspace();
  prepare(ws, curve, options);
  ws.heap.clear();
  ws.heap.reserve(n);
  std::vector<uint8_t> kept(n, 0);
  kept[0] = kept[n - 1] = 1;
  std::vector<uint32_t> split_order;
  split_order.reserve(n);
  split_order.push_back(0);
  split_order.push_back(uint32_t(n - 1));

  // A segment without interior keys cannot split: it is checked at once, and failing
  // (only cubic originals have samples inside it) means LINEAR cannot hold the bound.
  bool holds = true;
  auto enqueue = [&](uint32_t first, uint32_t last, uint32_t depth) {
    Segment segment;
    segment.first = first;
    segment.last = last;
    segment.depth = depth;
    if (last - first < 2) {
      if (cubic && !accept(ws, segment)) holds = false;
      return;
    }
    findSplitOrPathMiddle(ws, segment);
    ws.heap.push_back(segment);
    std::push_heap(ws.heap.begin(), ws.heap.end(), lowerPriority);
  };
  enqueue(0, uint32_t(n - 1), 0);
  while (holds && !ws.heap.empty()) {
    std::pop_heap(ws.heap.begin(), ws.heap.end(), lowerPriority);
    const Segment segment = ws.heap.back();
    ws.heap.pop_back();
    if (accept(ws, segment)) continue;
    kept[segment.split] = 1;
    split_order.push_back(segment.split);
    enqueue(segment.first, segment.split, segment.depth + 1);
    enqueue(segment.split, segment.last, segment.depth + 1);
  }
  if (!holds) return keepCubic(curve);
  SimplifyResult result = finishKept(ws, kept, options.method, true);
  if (result.interpolation == Interpolation::kLinear) result.split_order = std::move(split_order);
  return result;
}

CurveSimplifier::CurveSimplifier(const Curve& curve, Criterion criterion, double lowe_threshold)
    : curve_(&curve), criterion_(criterion), lowe_threshold_(lowe_threshold) {
  const size_t n = curve.keyCount();
  if (n == 0 || curve.interpolation == Interpolation::kStep || n == 1 || isConstant(curve)) {
    trivial_ = true;
    return;
  }
  const std::vector<double> exact = exactReach(curve, &depth_);
  // Rounded down: a tolerance decides alone but within the float's last step (see simplify).
  reach_.resize(n);
  for (size_t k = 0; k < n; ++k) reach_[k] = floatBelow(exact[k]);
  if (curve.interpolation == Interpolation::kCubicSpline) {
    Workspace& ws = threadWorkspace();  // prepared for this curve by exactReach
    pair_error_.resize(n - 1);
    for (uint32_t k = 0; k + 1 < n; ++k) {
      Segment pair;
      pair.first = k;
      pair.last = k + 1;
      pair_error_[k] = maxDeviation(ws, pair);
    }
  }
}

std::vector<double> CurveSimplifier::exactReach(const Curve& curve, uint32_t* depth) const {
  const size_t n = curve.keyCount();
  SimplifyOptions options;
  options.criterion = criterion_;
  options.lowe_threshold = lowe_threshold_;
  Workspace& ws = threadWorkspace();
  prepare(ws, curve, options);
  std::vector<double> reach(n, HUGE_VAL);  // the end keys: always kept
  // Every segment of two keys or more apart, parents first (an explicit stack: no
  // recursion depth limit), with the least error on the way from the whole curve.
  struct Pending {
    Segment segment;
    double reach;
  };
  std::vector<Pending> stack;
  auto push = [&](uint32_t first, uint32_t last, uint32_t level, double above) {
    if (last - first < 2) return;
    Pending p;
    p.segment.first = first;
    p.segment.last = last;
    p.segment.depth = level;
    p.reach = above;
    stack.push_back(p);
  };
  push(0, uint32_t(n - 1), 0, HUGE_VAL);
  uint32_t deepest = 0;
  while (!stack.empty()) {
    Pending p = stack.back();
    stack.pop_back();
    // A half turn of path: it splits at its path's middle, and no tolerance accepts
    // it (maxDeviation: infinity), so findSplit's deviation is of no use here.
    if (spansHalfTurn(ws, p.segment)) p.segment.split = pathMiddle(ws, p.segment);
    else findSplit(ws, p.segment);
    const uint32_t k = p.segment.split;
    deepest = std::max(deepest, p.segment.depth + 1);
    const double r = std::min(p.reach, maxDeviation(ws, p.segment));
    reach[k] = r;
    push(p.segment.first, k, p.segment.depth + 1, r);
    push(k, p.segment.last, p.segment.depth + 1, r);
  }
  if (depth) *depth = deepest;
  return reach;
}

SimplifyResult CurveSimplifier::simplify(const Curve& curve, double tolerance, Method method, bool measure) const {
  SimplifyOptions options;
  options.tolerance = tolerance;
  options.criterion = criterion_;
  options.lowe_threshold = lowe_threshold_;
  options.method = method;
  if (trivial_) {
    SimplifyResult result = simplifyCurve(curve, options);
    result.split_order.clear();
    return result;
  }
  const size_t n = curve.keyCount();
  const bool cubic = curve.interpolation == Interpolation::kCubicSpline;
  // The cut: a segment within tolerance keeps no interior key, else its split key,
  // and its two halves are looked at in turn; so a key is kept where every segment
  // on its way from the whole curve, its own included, exceeds the tolerance: where
  // its reach does. A key's float is its reach rounded down: above the tolerance,
  // the key stays; below the tolerance's own float rounded down, it goes. Equal to
  // that, the float cannot tell (the tolerance lies within its last step): then the
  // exact reaches are computed again, the tree's build over (rare enough to cost
  // nothing). Neighbouring keys both kept (CUBICSPLINE originals only) are checked
  // on their own.
  std::vector<uint8_t> kept(n);
  const float below = floatBelow(tolerance);
  bool exact_needed = false;
  for (size_t k = 1; k + 1 < n; ++k) {
    kept[k] = double(reach_[k]) > tolerance;
    exact_needed = exact_needed || (!kept[k] && reach_[k] == below);
  }
  if (exact_needed) {
    const std::vector<double> reach = exactReach(curve, nullptr);
    for (size_t k = 1; k + 1 < n; ++k) kept[k] = reach[k] > tolerance;
  }
  kept[0] = kept[n - 1] = 1;
  if (method == Method::kRecursiveSplit && !cubic) {
    // No workspace needed: finishKept's optimal and cubic parts do not apply.
    SimplifyResult result;
    result.interpolation = Interpolation::kLinear;
    result.kept = keptIndices(kept);
    result.split_keys = uint32_t(result.kept.size());
    if (measure) measureInto(curve, result);
    return result;
  }
  if (cubic) {
    for (size_t k = 0; k + 1 < n; ++k)
      if (kept[k] && kept[k + 1] && pair_error_[k] > tolerance) return keepCubic(curve);
  }
  Workspace& ws = threadWorkspace();
  prepare(ws, curve, options, /*candidates=*/false);  // the split is done: the tree holds it
  return finishKept(ws, kept, method, measure);
}

}  // namespace animopt
