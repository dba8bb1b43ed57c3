#include "pipeline/one_key_rounding.h"

#include "animopt/sample.h"

#include <algorithm>
#include <cmath>

namespace animopt::pipeline {

namespace {
// The steps tried: 2^e for e from the value's own magnitude down to this far below.
constexpr int kSteps = 48;
}  // namespace

float roundToPowerOfTwo(float x, int exponent) {
  if (!std::isfinite(x)) return x;
  const float r = float(std::ldexp(std::round(std::ldexp(double(x), -exponent)), exponent));
  return r == 0.0f ? 0.0f : r;  // no -0: one zero for the codec and for sharing
}

bool roundOneKeyValue(const Curve& input, const float* value, double limit, double max_move, float* out) {
  const uint32_t d = input.dimension;
  std::copy(value, value + d, out);
  if (d == 0 || d > 4 || !(limit > 0) || !(max_move > 0)) return false;
  double v[4] = {0, 0, 0, 0}, k[4] = {0, 0, 0, 0}, r[4] = {0, 0, 0, 0};
  double largest = 0;
  for (uint32_t i = 0; i < d; ++i) {
    if (!std::isfinite(value[i])) return false;
    v[i] = value[i];
    largest = std::max(largest, std::abs(v[i]));
  }
  double farthest = 0;  // the value's own error
  for (size_t key = 0; key < input.keyCount(); ++key) {
    const float* p = input.keyValue(key);
    for (uint32_t i = 0; i < d; ++i) k[i] = p[i];
    farthest = std::max(farthest, valueError(input.path, d, k, v));
  }
  if (!(farthest < limit)) return false;
  int top = 0;
  std::frexp(std::max(largest, std::min(max_move, limit)), &top);  // 2^top > both
  for (int e = top; e > top - kSteps; --e) {
    float rounded[4];
    for (uint32_t i = 0; i < d; ++i) r[i] = rounded[i] = roundToPowerOfTwo(value[i], e);
    const double move = valueError(input.path, d, v, r);
    if (move <= max_move && farthest + move <= limit) {
      if (!std::equal(rounded, rounded + d, value)) {
        std::copy(rounded, rounded + d, out);
        return true;
      }
      return false;
    }
  }
  return false;
}

}  // namespace animopt::pipeline
