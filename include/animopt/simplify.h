// Keyframe reduction of one curve by Lowe's recursive split (Ramer-Douglas-Peucker).
//
// Lim & Thalmann, "Key-posture extraction out of human motion data by curve
// simplification", EMBS 2001; Lowe, "Three-dimensional object recognition from
// single two-dimensional images", AI 31 (1987).
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "animopt/curve.h"
#include "animopt/export.h"

namespace animopt {

enum class Criterion : uint8_t {
  // Split at the key of largest deviation at its own time (vertical distance) in
  // the candidate space; stop when the rebuilt channel is within tolerance.
  kAbsolute,
  // The paper's: perpendicular deviation divided by the segment's length, in a space
  // where time is divided by the clip length and each value component by its range
  // over the clip (a component of range 0 is left unscaled). A segment stops
  // splitting when that ratio is <= lowe_threshold AND the rebuilt channel is within
  // tolerance, so the tolerance still holds.
  kLowe,
};

enum class Method : uint8_t {
  // Lowe's recursive split (Ramer-Douglas-Peucker), the paper's method.
  kRecursiveSplit,
  // The fewest keys that hold the same acceptance test (the min-# problem; Imai and
  // Iri 1986): a shortest path over the feasible spans, with the recursive split's
  // spans among them, so never more keys than kRecursiveSplit. Spans are tested up to
  // kOptimalSpan keys long (longer ones only where the recursive split took them):
  // exact for curves of up to kOptimalSpan + 1 keys. kAbsolute criterion only.
  kOptimal,
};

// Longest span (in keys) kOptimal tests besides the recursive split's own spans.
constexpr uint32_t kOptimalSpan = 256;

// CUBICSPLINE originals are checked at this many evenly spaced points strictly between
// each two consecutive keys, besides the keys themselves (a cubic can leave its chord
// between keys where a LINEAR original cannot): simplifyCurve's acceptance test and
// its max_error (measureCurveError's subsamples_between_keys). Whoever measures a
// reduced CUBICSPLINE original as simplifyCurve bounds it passes this count.
constexpr int kCubicSubsamples = 3;

struct SimplifyOptions {
  // Largest error allowed at every original key time, in the path's error units:
  // radians (rotation), model units (translation), factor (scale), weight (weights).
  // >= 0. Defaults to 0: only keys that are exactly redundant go.
  double tolerance = 0.0;
  Criterion criterion = Criterion::kAbsolute;
  double lowe_threshold = 0.005;  // kLowe only; dimensionless ratio, > 0
  Method method = Method::kRecursiveSplit;
};

struct SimplifyResult {
  std::vector<uint32_t> kept;       // ascending indices of kept keys; first and last always
  Interpolation interpolation = Interpolation::kLinear;  // of the output (CUBICSPLINE may become LINEAR)
  double max_error = 0.0;           // largest error measured, path's error units
  double max_error_time = 0.0;      // seconds, where max_error was measured
  // The order in which the recursive split added keys: first, last, then each split
  // key; a prefix of length m is the m most significant keys. Segments are split in
  // decreasing order of their largest candidate deviation (ties: the earlier segment).
  // Empty for STEP and for CUBICSPLINE kept as it is. kOptimal: still the recursive
  // split's order (its prefixes are not the optimal sets).
  std::vector<uint32_t> split_order;
  uint32_t split_keys = 0;  // keys the recursive split kept (== kept.size() for it)
  // Where the result is not a subset of the original keys (a fitted CUBICSPLINE, a
  // constant written as one value): the reduced curve itself. Empty otherwise.
  Curve curve;
};

// Reduces `curve` (keyCount() >= 1, valid as Curve documents) under `options`.
// Kept keys are original keys. Candidates for splitting come from the axis-angle
// curve for rotations and from the values otherwise; acceptance rebuilds the channel
// with the output interpolation (slerp for rotations) and checks every original key
// time (CUBICSPLINE originals: also 3 points between consecutive keys). A kept rotation
// segment never spans 180 degrees or more of the original path.
// LINEAR: recursive split. STEP: only exact repeats go. CUBICSPLINE: becomes LINEAR
// when that holds the tolerance with fewer bytes, else is kept whole.
// Never recursive (no stack depth limit). Segments deeper in the split tree than
// 2 log2(n) + 8 (balanced trees never are) split at their largest deviation among
// their middle three quarters of keys, so a curve that would peel one key at a time
// still takes O(n log n) time; O(n) extra memory. Lossy within tolerance.
ANIMOPT_API SimplifyResult simplifyCurve(const Curve& curve, const SimplifyOptions& options);

// simplifyCurve for one curve at many tolerances. The key that splits a segment does
// not depend on the tolerance, only whether the segment is accepted; so the whole
// split tree is built once, each segment with its largest error (it is accepted
// exactly where that is within the tolerance), and then cut at any tolerance in one
// pass over the keys: a key stays where every segment above it exceeds the
// tolerance (kOptimal and CUBICSPLINE originals: plus their own work).
// simplify(t, m) returns what simplifyCurve returns for tolerance t, method m and
// this criterion, but for split_order (empty) and, with measure false, max_error and
// max_error_time (0). Building: O(n log n) time; it holds 4 bytes a key and refers
// to `curve`, which must outlive it. simplify() may run on several threads at once.
class ANIMOPT_API CurveSimplifier {
 public:
  // The tree of `curve`. The calls without a curve read it again: it must outlive
  // them. The calls with one take a curve equal to it, value for value (a caller
  // that does not hold the curve between calls makes it again for each).
  explicit CurveSimplifier(const Curve& curve, Criterion criterion = Criterion::kAbsolute,
                           double lowe_threshold = 0.005);
  SimplifyResult simplify(double tolerance, Method method = Method::kRecursiveSplit, bool measure = true) const {
    return simplify(*curve_, tolerance, method, measure);
  }
  SimplifyResult simplify(const Curve& curve, double tolerance, Method method = Method::kRecursiveSplit,
                          bool measure = true) const;
  // Levels of the split tree (the whole curve: 1; none: 0).
  uint32_t depth() const { return depth_; }
  // Every key's reach, exact (computed again: O(n log n)): the least of the largest
  // errors of the segments above the key, its own included; HUGE_VAL for the end
  // keys; empty where the curve is trivial (STEP, one key, constant). A tolerance
  // keeps the keys whose reach exceeds it.
  std::vector<double> reaches() const { return trivial_ ? std::vector<double>() : exactReach(*curve_, nullptr); }

 private:
  const Curve* curve_;
  Criterion criterion_;
  double lowe_threshold_;
  bool trivial_ = false;              // STEP, one key or constant: simplifyCurve's answer
  // Per key, its reach: the least of the largest errors of the segments on its way
  // from the whole curve, its own included (the key splits that segment; end keys:
  // HUGE_VAL). Tolerance t keeps exactly the keys whose reach exceeds t. Held as
  // floats rounded down; exactReach gives the doubles where a float cannot decide.
  std::vector<float> reach_;
  std::vector<double> exactReach(const Curve& curve, uint32_t* depth) const;
  std::vector<double> pair_error_;    // CUBICSPLINE originals: each two neighbouring keys'
  uint32_t depth_ = 0;
};

// Longest span (in keys) fitCubicSpline tests.
constexpr uint32_t kCubicSpan = 256;

struct CubicFit {
  bool ok = false;             // false: not a LINEAR curve of >= 2 keys, exceeded, or a tangent
                               // beyond the float range (nothing else is set)
  bool exceeded = false;       // stopped: more than max_keys keys
  std::vector<uint32_t> kept;  // ascending indices of the keys kept; first and last always
  Curve curve;                 // CUBICSPLINE, one key per kept key, tangents as stored
  double max_error = 0.0;      // largest error at the original keys, path's error units
  double max_error_time = 0.0;
};

// A CUBICSPLINE curve through some of the keys of a LINEAR `curve` (keyCount() >= 2,
// dimension <= 64) within `tolerance` of it at every original key time and at 3
// points between each two (where the original is a straight line or slerp, the cubic
// is not), evaluated as glTF plays it (Appendix C; rotations normalized). Where even
// two neighbouring keys cannot hold it (rounding; a rotation's nlerp against slerp),
// max_error exceeds tolerance and the caller keeps the linear reduction. Key values are the
// original values (rotations negated where needed to keep neighbours on one
// hemisphere: the same rotations); each span's out- and in-tangent are fitted by least
// squares to the original keys inside it, then clamped to +-tangent_limit and rounded
// to multiples of tangent_quantum (0: floats), as they will be stored, before the span
// is checked. Spans are greedy, the longest that holds from each kept key (at most
// kCubicSpan keys; found by doubling, then bisection): O(n log kCubicSpan) span fits
// of O(kCubicSpan) each. Fewer keys than the linear reduction where the curve is
// smooth, but each key stores three values. Stops (exceeded) as soon as it would keep
// more than max_keys keys: a caller that only wants a fit below some size is spared
// the rest. pace (optional, ascending key indices, first and last included): the
// reduction max_keys stands for; the fit then also stops once it falls so far behind
// that reduction's pace that winning is not to be expected: more than
// kCubicPaceSlack * max_keys * (pace's keys up to the fit's last kept key) / pace.size()
// + kCubicPaceKeys keys so far.
constexpr double kCubicPaceSlack = 1.25;
constexpr size_t kCubicPaceKeys = 32;
ANIMOPT_API CubicFit fitCubicSpline(const Curve& curve, double tolerance, double tangent_quantum = 0.0,
                                    double tangent_limit = HUGE_VAL, size_t max_keys = SIZE_MAX,
                                    const std::vector<uint32_t>* pace = nullptr);

}  // namespace animopt
