// Error of a reduced curve against its original, sampled at the original's key times
// (and between them on request), each curve played with its own interpolation.
#include "animopt/error.h"

#include <vector>

#include "animopt/sample.h"
#include "core/curve_math.h"

namespace animopt {

CurveError measureCurveError(const Curve& original, const Curve& reduced, int subsamples_between_keys) {
  CurveError result;
  const uint32_t dim = original.dimension;
  const size_t key_count = original.keyCount();
  const size_t reduced_count = reduced.keyCount();
  const int subsamples = subsamples_between_keys > 0 ? subsamples_between_keys : 0;
  std::vector<double> scratch(2 * size_t(dim));
  double* expected = scratch.data();
  double* actual = scratch.data() + dim;
  // Sample times only increase, so the reduced curve's interval is found by walking
  // forward: linear time overall instead of a search per sample.
  size_t reduced_index = 0;
  auto compare = [&](size_t original_index, double t) {
    while (reduced_index + 1 < reduced_count && double(reduced.times[reduced_index + 1]) <= t) ++reduced_index;
    evaluateCurveInInterval(original, original_index, t, expected);
    evaluateCurveInInterval(reduced, reduced_index, t, actual);
    const double error = valueError(original.path, dim, expected, actual);
    if (error > result.max_error || result.sample_count == 0) {
      result.max_error = error;
      result.time = t;
    }
    ++result.sample_count;
  };
  for (size_t k = 0; k < key_count; ++k) {
    const double t0 = original.times[k];
    compare(k, t0);
    if (k + 1 == key_count) break;
    const double t1 = original.times[k + 1];
    for (int j = 1; j <= subsamples; ++j) compare(k, detail::subsampleTime(t0, t1, j, subsamples));
  }
  return result;
}

}  // namespace animopt
