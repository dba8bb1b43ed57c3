// Lowe's recursive split (Ramer-Douglas-Peucker) in priority order: the one split
// engine of the library. SplitQueue holds the segments waiting to split, largest
// deviation first; both splits run on it:
//   - simplifyCurve (animopt/simplify.h, src/core/simplify.cpp): one curve, deviation
//     in its candidate space, segments accepted where their chord holds the tolerance,
//     deep segments split within their middle (O(n log n));
//   - recursiveSplit (below): n samples with any deviation measure, the whole order
//     of splits and what each prefix leaves: the form key-posture extraction needs
//     (Lim & Thalmann, EMBS 2001: the whole pose as one curve; src/pipeline/keyposes.cpp,
//     whose deviation is the world error of the rebuilt pose, which no one curve has).
// Why two segment rules on one queue: key poses measure a deviation simplifyCurve
// cannot (the pose of every joint, by forward kinematics, or a multi-channel
// axis-angle distance) and rank each segment's M largest candidates (minimax), and
// their orders must stay as they are: simplifyCurve's middle rule for deep segments
// would change the order of any pose curve whose split tree is deeper than
// 2 log2(n) + 8. Measured (issue 21) on the samples, every shared file, the fuzz
// findings and two generated long takes: no key-pose tree got that deep (the
// deepest: 29 levels at 1,201 frames, bound 30; 29 at 2,401, bound 32), so the rule
// would change none of them today, but it would change a clip that peels off one
// frame at a time, which keyposes still splits in O(n^2).
#pragma once

#include <cstddef>
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

namespace animopt {

// The segments waiting to split, in split order: the largest deviation first, ties
// the segment starting earlier (segments waiting at once never share a first sample,
// so the order is total for deviations that are numbers). Segment: any struct with
// `double deviation` and `uint32_t first`. A binary heap: O(log n) a push or pop.
template <class Segment>
class SplitQueue {
 public:
  void clear() { heap_.clear(); }
  void reserve(size_t count) { heap_.reserve(count); }
  bool empty() const { return heap_.empty(); }
  const Segment& top() const { return heap_.front(); }
  void push(const Segment& segment) {
    heap_.push_back(segment);
    std::push_heap(heap_.begin(), heap_.end(), splitsLater);
  }
  Segment pop() {
    std::pop_heap(heap_.begin(), heap_.end(), splitsLater);
    const Segment segment = heap_.back();
    heap_.pop_back();
    return segment;
  }

 private:
  // The heap's order: true when a splits after b.
  static bool splitsLater(const Segment& a, const Segment& b) {
    if (a.deviation != b.deviation) return a.deviation < b.deviation;
    return a.first > b.first;
  }
  std::vector<Segment> heap_;
};

struct SplitOrder {
  // Sample indices in the order the split adds them: first, last, then each split
  // sample, largest deviation first. A prefix of length m is the m most significant.
  std::vector<uint32_t> order;
  // remaining[m] (m >= 2): the largest deviation left when the first m samples of
  // `order` are kept (0 once every sample is kept).
  std::vector<double> remaining;
};

// deviation(a, b, k): how far sample k (a < k < b) is from the segment between
// samples a and b; >= 0. Segments are split in SplitQueue's order, without recursion.
// Each segment splits at its sample of largest deviation (the first of equals), or,
// with minimax_candidates = M > 0, at whichever of its M samples of largest deviation
// leaves the smaller worst deviation in the two halves (a better summary for a given
// count; M extra passes over the segment, so only on segments of at most 4096
// samples). O(n log n) deviation calls (times M + 1) for balanced splits, O(n^2) at
// worst (a split that peels one sample at a time; no middle rule, see the top).
template <class Deviation>
SplitOrder recursiveSplit(size_t n, Deviation&& deviation, size_t minimax_candidates = 0) {
  SplitOrder result;
  if (n == 0) return result;
  result.order.push_back(0);
  if (n == 1) {
    result.remaining = {0.0, 0.0};
    return result;
  }
  result.order.push_back(uint32_t(n - 1));
  struct Segment {
    double deviation;
    uint32_t first, last, split;
  };
  SplitQueue<Segment> queue;
  std::vector<std::pair<double, uint32_t>> ranked;  // scratch, reused
  auto worstIn = [&](uint32_t a, uint32_t b) {
    double worst = 0;
    for (uint32_t k = a + 1; k < b; ++k) worst = std::max(worst, double(deviation(size_t(a), size_t(b), size_t(k))));
    return worst;
  };
  auto push = [&](uint32_t a, uint32_t b) {
    if (b <= a + 1) return;
    Segment s{-1.0, a, b, a + 1};
    ranked.clear();
    for (uint32_t k = a + 1; k < b; ++k) {
      const double d = deviation(size_t(a), size_t(b), size_t(k));
      if (d > s.deviation) {
        s.deviation = d;
        s.split = k;
      }
      if (minimax_candidates) ranked.emplace_back(-d, k);
    }
    if (minimax_candidates > 1 && ranked.size() > 1 && b - a <= 4096) {
      const size_t m = std::min(minimax_candidates, ranked.size());
      std::partial_sort(ranked.begin(), ranked.begin() + ptrdiff_t(m), ranked.end());
      double best = std::max(worstIn(a, s.split), worstIn(s.split, b));
      for (size_t i = 0; i < m; ++i) {
        const uint32_t k = ranked[i].second;
        if (k == s.split) continue;
        const double after = std::max(worstIn(a, k), worstIn(k, b));
        if (after < best) {
          best = after;
          s.split = k;
        }
      }
    }
    queue.push(s);
  };
  push(0, uint32_t(n - 1));
  result.remaining.assign(3, 0.0);
  result.remaining[2] = queue.empty() ? 0.0 : queue.top().deviation;
  while (!queue.empty()) {
    const Segment s = queue.pop();
    result.order.push_back(s.split);
    push(s.first, s.split);
    push(s.split, s.last);
    result.remaining.push_back(queue.empty() ? 0.0 : queue.top().deviation);
  }
  return result;
}

}  // namespace animopt
