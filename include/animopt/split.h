// Lowe's recursive split (Ramer-Douglas-Peucker) over n samples with any deviation
// measure, as an order of splits: the form that key-posture extraction needs
// (Lim & Thalmann, EMBS 2001: the whole pose as one curve).
#pragma once

#include <cstddef>
#include <algorithm>
#include <cstdint>
#include <queue>
#include <utility>
#include <vector>

namespace animopt {

struct SplitOrder {
  // Sample indices in the order the split adds them: first, last, then each split
  // sample, largest deviation first. A prefix of length m is the m most significant.
  std::vector<uint32_t> order;
  // remaining[m] (m >= 2): the largest deviation left when the first m samples of
  // `order` are kept (0 once every sample is kept).
  std::vector<double> remaining;
};

// deviation(a, b, k): how far sample k (a < k < b) is from the segment between
// samples a and b; >= 0. Segments are split largest deviation first (ties: the
// earlier segment), without recursion. Each segment splits at its sample of largest
// deviation, or, with minimax_candidates = M > 0, at whichever of its M samples of
// largest deviation leaves the smaller worst deviation in the two halves (a better
// summary for a given count; M extra passes over the segment, so only on segments of
// at most 4096 samples). O(n log n)
// deviation calls (times M + 1) for balanced splits, O(n^2) at worst.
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
    uint32_t a, b, k;
    bool operator<(const Segment& other) const {
      if (deviation != other.deviation) return deviation < other.deviation;
      return a > other.a;  // ties: the earlier segment first
    }
  };
  std::priority_queue<Segment> heap;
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
        s.k = k;
      }
      if (minimax_candidates) ranked.emplace_back(-d, k);
    }
    if (minimax_candidates > 1 && ranked.size() > 1 && b - a <= 4096) {
      const size_t m = std::min(minimax_candidates, ranked.size());
      std::partial_sort(ranked.begin(), ranked.begin() + ptrdiff_t(m), ranked.end());
      double best = std::max(worstIn(a, s.k), worstIn(s.k, b));
      for (size_t i = 0; i < m; ++i) {
        const uint32_t k = ranked[i].second;
        if (k == s.k) continue;
        const double after = std::max(worstIn(a, k), worstIn(k, b));
        if (after < best) {
          best = after;
          s.k = k;
        }
      }
    }
    heap.push(s);
  };
  push(0, uint32_t(n - 1));
  result.remaining.assign(3, 0.0);
  result.remaining[2] = heap.empty() ? 0.0 : heap.top().deviation;
  while (!heap.empty()) {
    const Segment s = heap.top();
    heap.pop();
    result.order.push_back(s.k);
    push(s.a, s.k);
    push(s.k, s.b);
    result.remaining.push_back(heap.empty() ? 0.0 : heap.top().deviation);
  }
  return result;
}

}  // namespace animopt
