// The recursive split's shared state (internal to src/core): the segment, the
// workspace one call fills, and the segment rules that simplify.cpp (the split and
// its tree), simplify_split.cpp (the rules) and simplify_optimal.cpp (the min-# keys)
// share. See simplify.cpp for the algorithm.
#pragma once

#include <cstdint>
#include <vector>

#include "animopt/curve.h"
#include "animopt/simplify.h"
#include "animopt/split.h"

namespace animopt {
namespace simplify_detail {

struct Segment {
  uint32_t first = 0;
  uint32_t last = 0;
  uint32_t depth = 0;        // in the split tree (the root: 0)
  uint32_t split = 0;        // interior key of largest deviation
  double deviation = 0.0;    // at `split`: vertical (kAbsolute) or perpendicular (kLowe)
  double significance = 0.0;  // kLowe: largest perpendicular distance / chord length
};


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
  SplitQueue<Segment> heap;         // the segments waiting to split (simplifyCurve)
  std::vector<uint32_t> best, previous, split_next;  // optimalKeys
  std::vector<double> tangents, limits;              // optimalKeys, rotations
  uint32_t balanced_depth = 0;
  std::vector<double> ratios;         // scratch of maxDeviation
};

// One workspace a thread, reused by every call on it: its buffers keep their
// capacity, so the per-key loops of later calls allocate nothing. prepare() resets
// what a call reads. (No call nests another on the same thread.)
Workspace& threadWorkspace();

// The reference, candidates (where the split runs here) and scratch of one curve
// (keyCount() >= 2, not constant).
void prepare(Workspace& ws, const Curve& curve, const SimplifyOptions& options, bool candidates = true);

// Fills split, deviation and significance of a segment with interior keys. Deeper
// than balancedDepth (2 log2(n) + 8), a segment of 16 keys or more splits at its
// largest deviation among its middle three quarters of keys: a curve that would peel
// one key at a time (O(n^2)) then halves its segments at least by 7/8 per level,
// O(n log n) in all.
void findSplit(Workspace& ws, Segment& segment);

// A rotation segment whose original path spans pi or more (see simplify.cpp).
bool spansHalfTurn(const Workspace& ws, const Segment& segment);

// The interior key whose path length from the start is nearest the middle of the
// segment's path (ties: the lower index).
uint32_t pathMiddle(const Workspace& ws, const Segment& segment);

// findSplit, but rotation segments spanning pi or more of path split at their path's
// middle (see simplify.cpp).
void findSplitOrPathMiddle(Workspace& ws, Segment& segment);

// Whether the segment rebuilt from its end keys with the output interpolation holds
// the tolerance at every reference sample strictly inside it (and is not one that no
// tolerance accepts).
bool accept(Workspace& ws, const Segment& segment);

// The largest error of a segment rebuilt from its end keys, over the reference
// samples strictly inside it (accept holds exactly when this is within the
// tolerance); infinity where no tolerance is accepted.
double maxDeviation(Workspace& ws, const Segment& segment);

// The min-# key set under accept's test, never more keys than the recursive split's
// `split_kept` (flags); false when no path exists (simplify_optimal.cpp).
bool optimalKeys(Workspace& ws, const std::vector<uint8_t>& split_kept, std::vector<uint32_t>* out);

}  // namespace simplify_detail
}  // namespace animopt
