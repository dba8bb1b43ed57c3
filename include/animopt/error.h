// Measuring how far a reduced curve is from the original: the judge of every method.
#pragma once

#include "animopt/curve.h"
#include "animopt/export.h"

namespace animopt {

struct CurveError {
  double max_error = 0.0;   // path's error units (see Path)
  double time = 0.0;        // seconds, where max_error occurs
  size_t sample_count = 0;  // number of times compared
};

// Evaluates both curves with their own interpolation at every key time of
// `original` and, when subsamples_between_keys > 0, at that many evenly spaced points
// strictly between consecutive original keys. Both need the same path, dimension and >= 1 key.
ANIMOPT_API CurveError measureCurveError(const Curve& original, const Curve& reduced, int subsamples_between_keys = 0);

}  // namespace animopt
