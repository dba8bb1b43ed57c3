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
// they split, "most significant first". The heap is SplitQueue (animopt/split.h), the
// queue recursiveSplit (key poses) runs on too.
//
// The files: simplify.cpp (this: the split in priority order, the split tree of
// CurveSimplifier, the results), simplify_split.cpp (the segment rules: reference
// samples, candidates, where a segment splits, acceptance), simplify_optimal.cpp
// (Method::kOptimal's min-# keys) and simplify_workspace.h (what they share).
#include "animopt/simplify.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "animopt/error.h"
#include "animopt/sample.h"
#include "core/simplify_workspace.h"

namespace animopt {
namespace {

using simplify_detail::accept;
using simplify_detail::findSplit;
using simplify_detail::findSplitOrPathMiddle;
using simplify_detail::maxDeviation;
using simplify_detail::optimalKeys;
using simplify_detail::pathMiddle;
using simplify_detail::prepare;
using simplify_detail::Segment;
using simplify_detail::spansHalfTurn;
using simplify_detail::threadWorkspace;
using simplify_detail::Workspace;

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
    ws.heap.push(segment);
  };
  enqueue(0, uint32_t(n - 1), 0);
  while (holds && !ws.heap.empty()) {
    const Segment segment = ws.heap.pop();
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
