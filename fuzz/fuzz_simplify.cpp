// fuzz_simplify: bytes -> one valid Curve -> simplifyCurve -> checked by measureCurveError.
//
// Layout: byte 0 path (2 bits), interpolation (2 bits), value mode (2 bits), criterion
// (1 bit), method (1 bit: optimal); byte 1 morph-target count (weights: 1..8); byte 2 tolerance exponent and
// byte 3 its mantissa; byte 4 Lowe threshold; then per key a u16 time delta (> 0) and the
// values (i16 / 1024, or raw float bits with non-finite and huge values replaced). Times
// strictly increase; rotations are normalized (a zero quaternion becomes the identity).
// Checks (abort() on violation): kept is non-empty, strictly ascending, in range, starts
// at key 0 and ends at the last key; interpolation is STEP or CUBICSPLINE only when the
// input had it (CUBICSPLINE -> LINEAR allowed); the curve rebuilt from the kept keys with
// the output interpolation is within the tolerance (+1e-9) at every original key time
// (and 3 points between keys for CUBICSPLINE originals); split_order holds each kept key
// once when it is not empty (the split: and every kept key); optimal keeps no more keys
// than the recursive split of the same curve.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "animopt/curve.h"
#include "animopt/error.h"
#include "animopt/simplify.h"
#include "fuzz_common.h"

namespace {
constexpr size_t kMaxKeys = 2048;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace animopt;
  if (size < 5) return 0;
  fuzz::Bytes in(data, size);
  const uint8_t b0 = in.u8(), b1 = in.u8(), b2 = in.u8(), b3 = in.u8(), b4 = in.u8();
  Curve curve;
  curve.path = Path(b0 & 3);
  const uint8_t interp = (b0 >> 2) & 3;
  curve.interpolation = interp == 1 ? Interpolation::kStep : interp == 2 ? Interpolation::kCubicSpline
                                                                        : Interpolation::kLinear;
  const int value_mode = (b0 >> 4) & 3;  // 0,1: i16 / 1024; 2: i16 of 16 levels (repeats); 3: raw float bits
  curve.dimension = curve.path == Path::kRotation ? 4 : curve.path == Path::kWeights ? 1 + b1 % 8 : 3;

  SimplifyOptions options;
  options.criterion = (b0 & 64) ? Criterion::kLowe : Criterion::kAbsolute;
  // 0 for exponent byte 0; else mantissa in [1, 2) times 10^-(0..9).
  options.tolerance = b2 == 0 ? 0.0 : (1.0 + b3 / 256.0) * std::pow(10.0, -double(b2 % 10));
  options.lowe_threshold = (1 + b4) / 1024.0;
  options.method = (b0 & 128) ? Method::kOptimal : Method::kRecursiveSplit;

  const size_t stride = curve.stride();
  const size_t key_bytes = 2 + stride * (value_mode == 3 ? 4 : 2);
  size_t n = in.remaining() / key_bytes;
  if (n == 0) return 0;
  if (n > kMaxKeys) n = kMaxKeys;
  curve.times.reserve(n);
  curve.values.reserve(n * stride);
  double t = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const uint16_t delta = in.u16();
    float time = float(t);
    if (k > 0) {
      t += (1.0 + delta) / 4096.0;
      time = float(t);
      if (!(time > curve.times.back())) time = std::nextafter(curve.times.back(), 1e30f);
      t = time;
    }
    curve.times.push_back(time);
    for (size_t i = 0; i < stride; ++i) {
      float v;
      if (value_mode == 3) {
        v = in.f32();
        if (!std::isfinite(v) || std::fabs(v) > 1e6f) v = 0.0f;
      } else if (value_mode == 2) {
        v = float(int16_t(in.u16()) >> 12) / 4.0f;
      } else {
        v = float(int16_t(in.u16())) / 1024.0f;
      }
      curve.values.push_back(v);
    }
    if (curve.path == Path::kRotation) {
      // Normalize the key value (tangents of a CUBICSPLINE rotation stay as they are).
      float* q = curve.values.data() + k * stride + (curve.interpolation == Interpolation::kCubicSpline ? 4 : 0);
      const double len = std::sqrt(double(q[0]) * q[0] + double(q[1]) * q[1] + double(q[2]) * q[2] + double(q[3]) * q[3]);
      if (!(len > 1e-6) || !std::isfinite(len)) {
        q[0] = q[1] = q[2] = 0.0f;
        q[3] = 1.0f;
      } else {
        for (int c = 0; c < 4; ++c) q[c] = float(q[c] / len);
      }
    }
  }

  const SimplifyResult result = simplifyCurve(curve, options);

  const std::vector<uint32_t>& kept = result.kept;
  if (kept.empty()) fuzz::finding("simplifyCurve kept no key");
  if (kept.front() != 0) fuzz::finding("simplifyCurve dropped the first key");
  if (kept.back() != n - 1) fuzz::finding("simplifyCurve dropped the last key");
  for (size_t i = 1; i < kept.size(); ++i)
    if (!(kept[i - 1] < kept[i])) fuzz::finding("simplifyCurve kept indices are not strictly ascending");
  if (kept.back() >= n) fuzz::finding("simplifyCurve kept index out of range");
  if (result.interpolation == Interpolation::kStep && curve.interpolation != Interpolation::kStep)
    fuzz::finding("simplifyCurve turned a non-STEP curve into STEP");
  if (result.interpolation == Interpolation::kCubicSpline && curve.interpolation != Interpolation::kCubicSpline)
    fuzz::finding("simplifyCurve turned a non-CUBICSPLINE curve into CUBICSPLINE");
  if (curve.interpolation == Interpolation::kStep && result.interpolation != Interpolation::kStep)
    fuzz::finding("simplifyCurve changed the interpolation of a STEP curve");
  if (!result.split_order.empty()) {
    std::vector<uint8_t> seen(n, 0);
    for (uint32_t k : result.split_order) {
      if (k >= n || seen[k]) fuzz::finding("split_order has an index out of range or twice");
      seen[k] = 1;
    }
    if (options.method == Method::kRecursiveSplit)
      for (uint32_t k : kept)
        if (!seen[k]) fuzz::finding("a kept key is missing from split_order");
  }
  if (options.method == Method::kOptimal) {
    SimplifyOptions split = options;
    split.method = Method::kRecursiveSplit;
    const SimplifyResult by_split = simplifyCurve(curve, split);
    if (kept.size() > by_split.kept.size()) fuzz::finding("optimal kept more keys than the recursive split");
    if (result.interpolation == by_split.interpolation && result.split_keys != by_split.kept.size())
      fuzz::finding("split_keys differs from the recursive split's count");
  }

  const Curve reduced = selectKeys(curve, kept, result.interpolation);
  const int subsamples = curve.interpolation == Interpolation::kCubicSpline ? 3 : 0;
  const CurveError error = measureCurveError(curve, reduced, subsamples);
  if (!(error.max_error <= options.tolerance + 1e-9)) {
    std::fprintf(stderr,
                 "path %s %s -> %s, dim %u, %zu keys -> %zu, tolerance %.17g, criterion %s: measured %.17g at t=%.9g "
                 "(simplifyCurve reported %.17g at t=%.9g)\n",
                 pathName(curve.path), interpolationName(curve.interpolation), interpolationName(result.interpolation),
                 curve.dimension, n, kept.size(), options.tolerance,
                 options.criterion == Criterion::kLowe ? "lowe" : "absolute", error.max_error, error.time,
                 result.max_error, result.max_error_time);
    fuzz::finding("simplifyCurve result exceeds its tolerance");
  }
  return 0;
}
