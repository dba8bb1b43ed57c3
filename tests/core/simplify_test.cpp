// simplifyCurve: exact key counts on small hand-made curves, and on 1,000 random
// curves per interpolation mode the properties the header promises, checked against
// an independent re-measurement and a brute-force optimum.
#include "animopt/simplify.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <utility>
#include <vector>

#include "animopt/error.h"
#include "animopt/rotation.h"
#include "animopt/sample.h"
#include "test_curves.h"

namespace animopt {
namespace {

using testing_curves::makeCurve;
using testing_curves::quatAxisAngle;

constexpr double kPi = 3.14159265358979323846;
constexpr int kCubicSubsamples = 3;
// A bit-constant rotation rebuilt by slerp differs from its key by double roundoff
// (renormalization); nothing else may exceed the tolerance at all.
constexpr double kRoundoff = 1e-12;

SimplifyResult simplify(const Curve& curve, double tolerance, Criterion criterion = Criterion::kAbsolute,
                        double lowe_threshold = 0.005) {
  SimplifyOptions options;
  options.tolerance = tolerance;
  options.criterion = criterion;
  options.lowe_threshold = lowe_threshold;
  return simplifyCurve(curve, options);
}

using Keys = std::vector<uint32_t>;

TEST(SimplifyCurve, StraightLineKeepsTwo) {
  // 100 keys on x = 2t - 1, y = 0.5, z = -t: one straight line in time.
  std::vector<float> times;
  std::vector<float> values;
  for (int k = 0; k < 100; ++k) {
    const double t = 0.04 * k;
    times.push_back(float(t));
    values.insert(values.end(), {float(2 * t - 1), 0.5f, float(-t)});
  }
  const SimplifyResult result = simplify(makeCurve(Path::kTranslation, Interpolation::kLinear, 3, times, values), 1e-6);
  EXPECT_EQ(result.kept, (Keys{0, 99}));
  EXPECT_EQ(result.split_order, (Keys{0, 99}));
  EXPECT_LE(result.max_error, 1e-6);
  EXPECT_EQ(result.interpolation, Interpolation::kLinear);
}

TEST(SimplifyCurve, VShapeKeepsThree) {
  // y = |k - 4| at t = k, k = 0..8:
  //  4 |.       .
  //    |  .   .
  //  0 |    .
  std::vector<float> times;
  std::vector<float> values;
  for (int k = 0; k <= 8; ++k) {
    times.push_back(float(k));
    values.push_back(float(std::abs(k - 4)));
  }
  const Curve curve = makeCurve(Path::kWeights, Interpolation::kLinear, 1, times, values);
  for (const Criterion criterion : {Criterion::kAbsolute, Criterion::kLowe}) {
    const SimplifyResult result = simplify(curve, 1e-6, criterion);
    EXPECT_EQ(result.kept, (Keys{0, 4, 8}));
    EXPECT_EQ(result.split_order, (Keys{0, 8, 4}));
    EXPECT_EQ(result.max_error, 0.0);
  }
  // At tolerance 4 the flat line 4..4 is close enough everywhere (the valley is 4 off).
  EXPECT_EQ(simplify(curve, 4.0).kept, (Keys{0, 8}));
  const SimplifyResult loose = simplify(curve, 3.999);
  EXPECT_EQ(loose.kept, (Keys{0, 4, 8}));
}

TEST(SimplifyCurve, ReportsWorstErrorAndTime) {
  // y = 0, 1, 0.2, 0, 0 at t = 0..4: at tolerance 1 keys 0 and 4 are kept, and the
  // worst error is at t = 1.
  const Curve curve = makeCurve(Path::kWeights, Interpolation::kLinear, 1, {0, 1, 2, 3, 4}, {0, 1, 0.2f, 0, 0});
  const SimplifyResult result = simplify(curve, 1.0);
  EXPECT_EQ(result.kept, (Keys{0, 4}));
  EXPECT_DOUBLE_EQ(result.max_error, 1.0);
  EXPECT_DOUBLE_EQ(result.max_error_time, 1.0);
  // At 0.5 the split at the peak is enough: from key 1 the line 1..0 misses key 2 by
  // 0.4667 and key 3 by 0.3333.
  const SimplifyResult tight = simplify(curve, 0.5);
  EXPECT_EQ(tight.kept, (Keys{0, 1, 4}));
  EXPECT_NEAR(tight.max_error, 1.0 / 1.5 - 0.2, 1e-6);
  EXPECT_DOUBLE_EQ(tight.max_error_time, 2.0);
}

TEST(SimplifyCurve, SmallAndConstantCurves) {
  const Curve one = makeCurve(Path::kScale, Interpolation::kLinear, 3, {0.5f}, {1, 1, 1});
  EXPECT_EQ(simplify(one, 0.0).kept, (Keys{0}));
  const Curve two = makeCurve(Path::kScale, Interpolation::kLinear, 3, {0, 1}, {1, 1, 1, 2, 2, 2});
  EXPECT_EQ(simplify(two, 10.0).kept, (Keys{0, 1}));
  // Ten keys of one rotation, at tolerance 0.
  std::vector<float> times;
  std::vector<float> values;
  for (int k = 0; k < 10; ++k) {
    times.push_back(0.1f * k);
    for (float c : quatAxisAngle(1, 2, 3, 0.7)) values.push_back(c);
  }
  const SimplifyResult rotation = simplify(makeCurve(Path::kRotation, Interpolation::kLinear, 4, times, values), 0.0);
  EXPECT_EQ(rotation.kept, (Keys{0, 9}));
  EXPECT_LT(rotation.max_error, kRoundoff);
  // A flat cubic (zero tangents) becomes a 2-key LINEAR curve.
  const Curve flat_cubic = makeCurve(Path::kWeights, Interpolation::kCubicSpline, 1, {0, 1, 2},
                                     {0, 3, 0, 0, 3, 0, 0, 3, 0});
  const SimplifyResult cubic = simplify(flat_cubic, 0.0);
  EXPECT_EQ(cubic.kept, (Keys{0, 2}));
  EXPECT_EQ(cubic.interpolation, Interpolation::kLinear);
  EXPECT_EQ(cubic.max_error, 0.0);
}

TEST(SimplifyCurve, StepRemovesOnlyExactRepeats) {
  // STEP values 0 0 1 1 1.0000001 1.0000001 0 0: repeats go, the near-repeat stays,
  // and the last key stays although it repeats.
  const Curve curve = makeCurve(Path::kWeights, Interpolation::kStep, 1, {0, 1, 2, 3, 4, 5, 6, 7},
                                {0, 0, 1, 1, 1.0000001f, 1.0000001f, 0, 0});
  const SimplifyResult result = simplify(curve, 100.0);
  EXPECT_EQ(result.kept, (Keys{0, 2, 4, 6, 7}));
  EXPECT_EQ(result.interpolation, Interpolation::kStep);
  EXPECT_TRUE(result.split_order.empty());
  EXPECT_EQ(result.max_error, 0.0);
}

TEST(SimplifyCurve, SpinSplitsBelowHalfTurn) {
  // 270 degrees about z at a steady 10 degrees a key (28 keys). Slerp rebuilds any
  // part exactly, but no kept segment may span 180 degrees: the spin splits once at
  // its path's middle, 135 degrees, between keys 13 and 14 (float rounding decides).
  std::vector<float> times;
  std::vector<float> values;
  for (int k = 0; k < 28; ++k) {
    times.push_back(float(k) / 27.0f);
    for (float c : quatAxisAngle(0, 0, 1, k * 10.0 * kPi / 180.0)) values.push_back(c);
  }
  const Curve curve = makeCurve(Path::kRotation, Interpolation::kLinear, 4, times, values);
  const SimplifyResult result = simplify(curve, 1e-4);
  ASSERT_EQ(result.kept.size(), 3u);
  EXPECT_TRUE(result.kept[1] == 13 || result.kept[1] == 14) << result.kept[1];
  EXPECT_LE(result.max_error, 1e-4);
  // 170 degrees (first 18 keys) fit in one segment.
  const Curve short_spin = makeCurve(Path::kRotation, Interpolation::kLinear, 4,
                                     std::vector<float>(times.begin(), times.begin() + 18),
                                     std::vector<float>(values.begin(), values.begin() + 72));
  EXPECT_EQ(simplify(short_spin, 1e-4).kept, (Keys{0, 17}));
}

TEST(CurveSimplifier, SpinsWithPausesSplitAtTheirPathMiddles) {
  // Five turns about a wandering axis with pauses (keys that repeat, so the path
  // stalls: the nearest key to a middle is then the first of a pause) and a little noise: the split tree finds each half-turn segment's path
  // middle (a binary search over the path) where simplifyCurve's split does.
  std::mt19937 rng(21);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<float> times, values;
  double angle = 0.0;
  for (int k = 0; k < 900; ++k) {
    times.push_back(float(k) / 30.0f);
    const bool pause = (k / 40) % 3 == 1 || k % 4 != 0;  // long pauses, and steps
    if (!pause) angle += 2.0 * kPi * 5.0 / 150.0 + 0.002 * noise(rng);
    for (float c : quatAxisAngle(std::sin(0.2 * angle), std::cos(0.3 * angle), 0.5, angle)) values.push_back(c);
  }
  const Curve curve = makeCurve(Path::kRotation, Interpolation::kLinear, 4, times, values);
  const CurveSimplifier simplifier(curve);
  size_t kept_total = 0;
  for (double tolerance : {1e-4, 1e-3, 1e-2, 0.1, 1.0}) {
    const SimplifyResult direct = simplify(curve, tolerance);
    EXPECT_EQ(simplifier.simplify(tolerance).kept, direct.kept) << tolerance;
    kept_total += direct.kept.size();
  }
  EXPECT_GT(kept_total, 50u);
  // At 3 radians every segment shorter than a half turn of path holds (a path of
  // length L < pi strays at most L / 2 from its chord), so the keys kept are the path
  // middles alone: at each step the key whose path length is nearest the middle of
  // its segment's (the lower on a tie), found here by a plain scan.
  std::vector<double> path(curve.keyCount(), 0.0);
  for (size_t k = 1; k < curve.keyCount(); ++k) {
    const float* a = curve.keyValue(k - 1);
    const float* b = curve.keyValue(k);
    const double da[4] = {a[0], a[1], a[2], a[3]}, db[4] = {b[0], b[1], b[2], b[3]};
    path[k] = path[k - 1] + rotationAngle(da, db);
  }
  Keys expected = {0, uint32_t(curve.keyCount() - 1)};
  std::vector<std::pair<uint32_t, uint32_t>> pending = {{0, uint32_t(curve.keyCount() - 1)}};
  while (!pending.empty()) {
    const auto [first, last] = pending.back();
    pending.pop_back();
    if (path[last] - path[first] < kPi) continue;
    const double middle = 0.5 * (path[first] + path[last]);
    uint32_t split = first + 1;
    for (uint32_t k = first + 1; k < last; ++k)
      if (std::abs(path[k] - middle) < std::abs(path[split] - middle)) split = k;
    expected.push_back(split);
    pending.push_back({first, split});
    pending.push_back({split, last});
  }
  std::sort(expected.begin(), expected.end());
  EXPECT_GE(expected.size(), 11u);  // 5 turns: 10 half turns at least
  EXPECT_EQ(simplify(curve, 3.0).kept, expected);
  EXPECT_EQ(simplifier.simplify(3.0).kept, expected);
}

TEST(SimplifyCurve, CubicBecomesLinearOnlyWithinTolerance) {
  // Ease in/out steps (zero tangents) along the ramp 0, 1, 2, 3 at t = 0..3. Between
  // keys the cubic is off the line by h01(u) - u: 0.09375 at u = 0.25 and 0.75.
  const Curve curve = makeCurve(Path::kWeights, Interpolation::kCubicSpline, 1, {0, 1, 2, 3},
                                {0, 0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0});
  const SimplifyResult tight = simplify(curve, 0.09);
  EXPECT_EQ(tight.interpolation, Interpolation::kCubicSpline);
  EXPECT_EQ(tight.kept, (Keys{0, 1, 2, 3}));
  EXPECT_EQ(tight.max_error, 0.0);
  EXPECT_TRUE(tight.split_order.empty());
  const SimplifyResult loose = simplify(curve, 0.094);
  EXPECT_EQ(loose.interpolation, Interpolation::kLinear);
  EXPECT_EQ(loose.kept, (Keys{0, 3}));
  EXPECT_NEAR(loose.max_error, 0.09375, 1e-9);
  // Tangents that match the slope make the cubic a straight line: 2 LINEAR keys.
  const Curve straight = makeCurve(Path::kWeights, Interpolation::kCubicSpline, 1, {0, 1, 2, 3},
                                   {1, 0, 1, 1, 1, 1, 1, 2, 1, 1, 3, 1});
  const SimplifyResult line = simplify(straight, 1e-6);
  EXPECT_EQ(line.interpolation, Interpolation::kLinear);
  EXPECT_EQ(line.kept, (Keys{0, 3}));
}

TEST(SimplifyCurve, LoweThresholdAndToleranceBothHold) {
  // A ramp 0, 0.25, 0.505, 0.75, 1 at t = 0..4: a bump of 0.005 at key 2.
  // Normalized, key 2 lies 0.0025 * sqrt(2) off the chord of length sqrt(2):
  // significance 0.0025.
  const Curve curve = makeCurve(Path::kWeights, Interpolation::kLinear, 1, {0, 1, 2, 3, 4},
                                {0, 0.25f, 0.505f, 0.75f, 1});
  EXPECT_EQ(simplify(curve, 1.0, Criterion::kLowe, 0.01).kept, (Keys{0, 4}));
  EXPECT_EQ(simplify(curve, 1.0, Criterion::kLowe, 0.001).kept, (Keys{0, 1, 2, 3, 4}));
  // The tolerance (0.003 < 0.005 at key 2) still forces the split the ratio allows.
  EXPECT_EQ(simplify(curve, 0.003, Criterion::kLowe, 0.01).kept, (Keys{0, 2, 4}));
  EXPECT_EQ(simplify(curve, 0.003, Criterion::kAbsolute).kept, (Keys{0, 2, 4}));
  EXPECT_EQ(simplify(curve, 0.006, Criterion::kAbsolute).kept, (Keys{0, 4}));
}

// Random curves: smooth motion plus noise plus steps, seeded.

std::vector<float> randomTimes(std::mt19937& rng, size_t count) {
  std::uniform_real_distribution<double> start(0.0, 0.5);
  std::uniform_real_distribution<double> step(0.005, 0.1);
  std::vector<float> times;
  double t = start(rng);
  for (size_t k = 0; k < count; ++k) {
    float time = float(t);
    if (!times.empty() && time <= times.back()) time = std::nextafter(times.back(), 1e9f);
    times.push_back(time);
    t += step(rng);
  }
  return times;
}

struct Shape {
  double noise = 0.0;       // amplitude of per-key noise
  double step_chance = 0.0; // chance of a jump at a key
  double quantum = 0.0;     // > 0: values rounded to this, so that holds repeat exactly
};

Shape randomShape(std::mt19937& rng) {
  std::uniform_int_distribution<int> kind(0, 3);
  Shape shape;
  switch (kind(rng)) {
    case 0: break;  // smooth
    case 1: shape.noise = 0.01; break;
    case 2: shape.step_chance = 0.05; shape.noise = 0.001; break;
    default: shape.quantum = 0.25; shape.step_chance = 0.02; break;
  }
  return shape;
}

// `dimension` components, each a sum of two sines over the clip plus noise and jumps.
std::vector<float> randomVectorValues(std::mt19937& rng, size_t count, uint32_t dimension, const Shape& shape) {
  std::uniform_real_distribution<double> amplitude(0.0, 2.0);
  std::uniform_real_distribution<double> cycles(0.1, 3.0);
  std::uniform_real_distribution<double> phase(0.0, 2 * kPi);
  std::uniform_real_distribution<double> jump(-1.0, 1.0);
  std::uniform_real_distribution<double> chance(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<float> values(count * dimension);
  for (uint32_t i = 0; i < dimension; ++i) {
    const double a0 = amplitude(rng), f0 = cycles(rng), p0 = phase(rng);
    const double a1 = 0.3 * amplitude(rng), f1 = 3 * cycles(rng), p1 = phase(rng);
    double offset = 0.0;
    for (size_t k = 0; k < count; ++k) {
      const double x = count > 1 ? double(k) / double(count - 1) : 0.0;
      if (chance(rng) < shape.step_chance) offset += jump(rng);
      double v = a0 * std::sin(2 * kPi * f0 * x + p0) + a1 * std::sin(2 * kPi * f1 * x + p1) + offset +
                 shape.noise * normal(rng);
      if (shape.quantum > 0) v = shape.quantum * std::round(v / shape.quantum);
      values[k * dimension + i] = float(v);
    }
  }
  return values;
}

// A turn about a slowly swinging axis, up to 4 turns over the clip, with noise,
// jumps and (when `flip_signs`) a third of the keys stored as -q.
std::vector<float> randomRotationValues(std::mt19937& rng, size_t count, const Shape& shape, bool flip_signs) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> total(0.0, 25.0);
  std::uniform_real_distribution<double> chance(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double axis0[3] = {unit(rng), unit(rng), unit(rng) + 0.1};
  const double axis1[3] = {unit(rng), unit(rng), unit(rng)};
  const double turn = total(rng) * (chance(rng) < 0.3 ? 0.05 : 1.0);
  const double wobble = 0.5 * chance(rng);
  std::vector<float> values;
  double offset = 0.0;
  for (size_t k = 0; k < count; ++k) {
    const double x = count > 1 ? double(k) / double(count - 1) : 0.0;
    if (chance(rng) < shape.step_chance) offset += 1.2 * unit(rng);
    double angle = turn * x + wobble * std::sin(5 * x) + offset + 0.3 * shape.noise * normal(rng);
    if (shape.quantum > 0) angle = shape.quantum * std::round(angle / shape.quantum);
    std::vector<float> q = quatAxisAngle(axis0[0] + axis1[0] * x, axis0[1] + axis1[1] * x, axis0[2] + axis1[2] * x, angle);
    if (flip_signs && chance(rng) < 0.33) {
      for (float& c : q) c = -c;
    }
    values.insert(values.end(), q.begin(), q.end());
  }
  return values;
}

// CUBICSPLINE from key values: finite-difference tangents, scaled and perturbed at random.
std::vector<float> withTangents(std::mt19937& rng, const std::vector<float>& times, const std::vector<float>& values,
                                uint32_t dimension) {
  std::uniform_real_distribution<double> factor(0.0, 1.5);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double scale = factor(rng);
  const double jitter = factor(rng) < 0.5 ? 0.0 : 0.3;
  const size_t count = times.size();
  std::vector<float> out(count * 3 * dimension);
  for (size_t k = 0; k < count; ++k) {
    const size_t lo = k > 0 ? k - 1 : k;
    const size_t hi = k + 1 < count ? k + 1 : k;
    for (uint32_t i = 0; i < dimension; ++i) {
      double slope = 0.0;
      if (hi > lo) slope = (double(values[hi * dimension + i]) - values[lo * dimension + i]) / (double(times[hi]) - times[lo]);
      float* key = &out[k * 3 * dimension];
      key[i] = float(scale * slope + jitter * normal(rng));
      key[dimension + i] = values[k * dimension + i];
      key[2 * dimension + i] = float(scale * slope + jitter * normal(rng));
    }
  }
  return out;
}

// The original rotation path from key a to key b, measured here independently:
// angles between consecutive samples (key times, plus subsamples for cubic).
double pathAngle(const Curve& curve, uint32_t a, uint32_t b) {
  const int subsamples = curve.interpolation == Interpolation::kCubicSpline ? kCubicSubsamples : 0;
  double previous[4];
  double current[4];
  evaluateCurve(curve, curve.times[a], previous);
  double sum = 0.0;
  for (uint32_t k = a; k < b; ++k) {
    for (int j = 1; j <= subsamples + 1; ++j) {
      const double t = double(curve.times[k]) + (double(curve.times[k + 1]) - curve.times[k]) * j / (subsamples + 1);
      evaluateCurve(curve, j == subsamples + 1 ? double(curve.times[k + 1]) : t, current);
      sum += rotationAngle(previous, current);
      std::memcpy(previous, current, sizeof(current));
    }
  }
  return sum;
}

// Whether keys a..b alone, rebuilt as LINEAR, hold the tolerance at every sample
// between them (and, for rotations, span less than pi): brute force, via evaluateCurve.
bool shortcutHolds(const Curve& curve, uint32_t a, uint32_t b, double tolerance) {
  if (curve.path == Path::kRotation && b > a + 1 && pathAngle(curve, a, b) >= kPi) return false;
  const Curve chord = selectKeys(curve, {a, b}, Interpolation::kLinear);
  const int subsamples = curve.interpolation == Interpolation::kCubicSpline ? kCubicSubsamples : 0;
  double expected[8];
  double actual[8];
  for (uint32_t k = a; k < b; ++k) {
    for (int j = 0; j <= subsamples; ++j) {
      if (k == a && j == 0) continue;
      const double t = double(curve.times[k]) + (double(curve.times[k + 1]) - curve.times[k]) * j / (subsamples + 1);
      evaluateCurve(curve, t, expected);
      evaluateCurve(chord, t, actual);
      if (valueError(curve.path, curve.dimension, expected, actual) > tolerance) return false;
    }
  }
  return true;
}

// The fewest LINEAR keys (first and last kept) that hold the tolerance: a shortest
// path over all feasible shortcuts, O(n^3). 0 when no LINEAR curve on these keys does.
size_t optimalKeyCount(const Curve& curve, double tolerance) {
  const size_t n = curve.keyCount();
  std::vector<size_t> best(n, 0);
  best[0] = 1;
  for (uint32_t b = 1; b < n; ++b) {
    for (uint32_t a = 0; a < b; ++a) {
      if (best[a] == 0 || (best[b] != 0 && best[a] + 1 >= best[b])) continue;
      if (shortcutHolds(curve, a, b, tolerance)) best[b] = best[a] + 1;
    }
  }
  return best[n - 1];
}

struct Totals {
  size_t curves = 0;
  size_t keys_in = 0;
  std::vector<size_t> kept_per_level;  // keys kept over all curves, per tolerance
  size_t optimal_checked = 0;
  size_t kept_in_checked = 0;  // keys kept where the optimum was computed
  size_t optimal_keys = 0;
  std::vector<size_t> optimal_method_keys_per_level;  // Method::kOptimal, kAbsolute runs
};

// Runs the tolerance ladder on one curve and checks every promise of simplify.h.
void checkLadder(const Curve& curve, const std::vector<double>& ladder, Criterion criterion, size_t brute_force_index,
                 Totals& totals) {
  const size_t n = curve.keyCount();
  const bool cubic = curve.interpolation == Interpolation::kCubicSpline;
  const bool step = curve.interpolation == Interpolation::kStep;
  std::vector<uint32_t> previous;
  // The split tree built once answers every tolerance as simplifyCurve does.
  const CurveSimplifier simplifier(curve, criterion, SimplifyOptions().lowe_threshold);
  for (size_t level = 0; level < ladder.size(); ++level) {
    const double tolerance = ladder[level];
    SCOPED_TRACE(testing::Message() << "tolerance " << tolerance << ", " << n << " keys");
    const SimplifyResult result = simplify(curve, tolerance, criterion);
    SimplifyResult optimal_direct;
    if (!step && criterion == Criterion::kAbsolute) {
      SimplifyOptions options;
      options.tolerance = tolerance;
      options.method = Method::kOptimal;
      optimal_direct = simplifyCurve(curve, options);
    }
    for (const Method method : {Method::kRecursiveSplit, Method::kOptimal}) {
      if (method == Method::kOptimal && (step || criterion != Criterion::kAbsolute)) continue;
      const SimplifyResult& direct = method == Method::kRecursiveSplit ? result : optimal_direct;
      const SimplifyResult tree = simplifier.simplify(tolerance, method);
      ASSERT_EQ(tree.kept, direct.kept) << "method " << int(method);
      ASSERT_EQ(tree.interpolation, direct.interpolation);
      ASSERT_EQ(tree.max_error, direct.max_error);
      ASSERT_EQ(tree.split_keys, direct.split_keys);
      const SimplifyResult unmeasured = simplifier.simplify(tolerance, method, /*measure=*/false);
      ASSERT_EQ(unmeasured.kept, direct.kept);
    }
    const std::vector<uint32_t>& kept = result.kept;
    ASSERT_FALSE(kept.empty());
    ASSERT_EQ(kept.front(), 0u);
    ASSERT_EQ(kept.back(), n - 1);
    for (size_t i = 1; i < kept.size(); ++i) ASSERT_LT(kept[i - 1], kept[i]);

    if (step) {
      ASSERT_EQ(result.interpolation, Interpolation::kStep);
      ASSERT_TRUE(result.split_order.empty());
      size_t next = 0;
      for (uint32_t k = 0; k < n; ++k) {
        const bool is_kept = next < kept.size() && kept[next] == k;
        if (is_kept) ++next;
        const bool repeat = k > 0 && k + 1 < n &&
                            std::memcmp(curve.keyValue(k), curve.keyValue(k - 1), curve.dimension * sizeof(float)) == 0;
        ASSERT_EQ(is_kept, !repeat) << "key " << k;
      }
    } else if (result.interpolation == Interpolation::kCubicSpline) {
      ASSERT_TRUE(cubic);
      ASSERT_EQ(kept.size(), n);
      ASSERT_EQ(result.max_error, 0.0);
      ASSERT_TRUE(result.split_order.empty());
    } else {
      ASSERT_EQ(result.interpolation, Interpolation::kLinear);
      std::vector<uint32_t> order = result.split_order;
      ASSERT_EQ(order.front(), 0u);
      ASSERT_EQ(order[std::min<size_t>(1, order.size() - 1)], n - 1);
      std::sort(order.begin(), order.end());
      ASSERT_EQ(order, kept);
      if (curve.path == Path::kRotation) {
        for (size_t i = 1; i < kept.size(); ++i) {
          if (kept[i] > kept[i - 1] + 1 || cubic) {
            ASSERT_LT(pathAngle(curve, kept[i - 1], kept[i]), kPi);
          }
        }
      }
    }

    // The bound, re-measured independently of the simplifier's own bookkeeping.
    const CurveError error =
        measureCurveError(curve, selectKeys(curve, kept, result.interpolation), cubic ? kCubicSubsamples : 0);
    ASSERT_LE(error.max_error, tolerance + kRoundoff);
    ASSERT_DOUBLE_EQ(error.max_error, result.max_error);

    // The optimal method: never more keys, the same bound, and (below) the brute-force minimum.
    SimplifyResult optimal_result;
    if (!step && criterion == Criterion::kAbsolute) {
      optimal_result = optimal_direct;
      const std::vector<uint32_t>& best = optimal_result.kept;
      ASSERT_EQ(optimal_result.interpolation, result.interpolation);
      ASSERT_LE(best.size(), kept.size());
      ASSERT_EQ(optimal_result.split_keys, kept.size());
      ASSERT_EQ(best.front(), 0u);
      ASSERT_EQ(best.back(), n - 1);
      for (size_t i = 1; i < best.size(); ++i) ASSERT_LT(best[i - 1], best[i]);
      const CurveError optimal_error =
          measureCurveError(curve, selectKeys(curve, best, optimal_result.interpolation), cubic ? kCubicSubsamples : 0);
      ASSERT_LE(optimal_error.max_error, tolerance + kRoundoff);
      ASSERT_DOUBLE_EQ(optimal_error.max_error, optimal_result.max_error);
      if (curve.path == Path::kRotation && optimal_result.interpolation == Interpolation::kLinear) {
        for (size_t i = 1; i < best.size(); ++i) {
          if (best[i] > best[i - 1] + 1 || cubic) {
            ASSERT_LT(pathAngle(curve, best[i - 1], best[i]), kPi);
          }
        }
      }
      totals.optimal_method_keys_per_level.resize(ladder.size());
      totals.optimal_method_keys_per_level[level] += best.size();
    }

    // A larger tolerance keeps a subset of the keys (the split tree is fixed).
    if (level > 0) {
      ASSERT_LE(kept.size(), previous.size());
      ASSERT_TRUE(std::includes(previous.begin(), previous.end(), kept.begin(), kept.end()));
    }
    previous = kept;

    if (level == brute_force_index && !step && n <= 40) {
      const size_t optimal = optimalKeyCount(curve, tolerance);
      if (result.interpolation == Interpolation::kLinear) {
        ASSERT_GE(kept.size(), optimal);
        ASSERT_GT(optimal, 0u);
        if (criterion == Criterion::kAbsolute) {
          ASSERT_EQ(optimal_result.kept.size(), optimal);  // n <= 40: exact
        }
        ++totals.optimal_checked;
        totals.kept_in_checked += kept.size();
        totals.optimal_keys += optimal;
      }
    }
    totals.kept_per_level.resize(ladder.size());
    totals.kept_per_level[level] += kept.size();
  }
  ++totals.curves;
  totals.keys_in += n;
}

enum class Mode { kLinearVector, kLinearRotation, kStep, kCubicVector, kCubicRotation };

Curve randomCurve(std::mt19937& rng, Mode mode) {
  std::uniform_int_distribution<size_t> length(1, 200);
  std::uniform_int_distribution<int> which(0, 2);
  std::uniform_int_distribution<uint32_t> morphs(1, 5);
  const size_t n = length(rng);
  const Shape shape = randomShape(rng);
  Curve curve;
  curve.times = randomTimes(rng, n);
  bool rotation = mode == Mode::kLinearRotation || mode == Mode::kCubicRotation;
  if (mode == Mode::kStep) rotation = which(rng) == 0;
  if (rotation) {
    curve.path = Path::kRotation;
    curve.dimension = 4;
    curve.values = randomRotationValues(rng, n, shape, mode != Mode::kCubicRotation);
  } else {
    const int kind = which(rng);
    curve.path = kind == 0 ? Path::kTranslation : kind == 1 ? Path::kScale : Path::kWeights;
    curve.dimension = curve.path == Path::kWeights ? morphs(rng) : 3;
    curve.values = randomVectorValues(rng, n, curve.dimension, shape);
  }
  curve.interpolation = mode == Mode::kStep ? Interpolation::kStep : Interpolation::kLinear;
  if (mode == Mode::kCubicVector || mode == Mode::kCubicRotation) {
    curve.interpolation = Interpolation::kCubicSpline;
    curve.values = withTangents(rng, curve.times, curve.values, curve.dimension);
  }
  return curve;
}

// Brute force runs at ladder[brute_force_index] on curves of at most 40 keys.
Totals runRandom(Mode mode, uint32_t seed, Criterion criterion, int curve_count, size_t brute_force_index) {
  std::mt19937 rng(seed);
  const std::vector<double> ladder = {0.0, 1e-4, 1e-3, 1e-2, 0.05, 0.2, 1.0};
  Totals totals;
  for (int i = 0; i < curve_count; ++i) {
    const Curve curve = randomCurve(rng, mode);
    SCOPED_TRACE(testing::Message() << "curve " << i);
    checkLadder(curve, ladder, criterion, brute_force_index, totals);
    if (testing::Test::HasFatalFailure()) break;
  }
  std::printf("  %zu curves, %zu keys; kept per tolerance:", totals.curves, totals.keys_in);
  for (size_t level = 0; level < ladder.size(); ++level) {
    std::printf(" %g:%zu", ladder[level], totals.kept_per_level.empty() ? 0 : totals.kept_per_level[level]);
  }
  std::printf("\n  brute force at %g on %zu curves: %zu kept, %zu optimal\n", ladder[brute_force_index],
              totals.optimal_checked, totals.kept_in_checked, totals.optimal_keys);
  if (!totals.optimal_method_keys_per_level.empty()) {
    std::printf("  optimal method, kept per tolerance:");
    for (size_t level = 0; level < ladder.size(); ++level)
      std::printf(" %g:%zu", ladder[level], totals.optimal_method_keys_per_level[level]);
    std::printf("\n");
  }
  return totals;
}

// Tolerances at a key's reach and one step either side: where the tree's floats
// cannot decide, it computes the exact reaches again, and still answers as
// simplifyCurve does.
TEST(CurveSimplifierReach, TolerancesAtTheReachesAnswerAsSimplifyCurve) {
  std::mt19937 rng(11);
  size_t checked = 0, at_reach_kept = 0, at_reach_dropped = 0;
  for (Mode mode : {Mode::kLinearVector, Mode::kLinearRotation, Mode::kCubicVector, Mode::kCubicRotation}) {
    for (int i = 0; i < 60; ++i) {
      const Curve curve = randomCurve(rng, mode);
      const CurveSimplifier simplifier(curve);
      const std::vector<double> reach = simplifier.reaches();
      if (reach.empty()) continue;
      ASSERT_EQ(reach.size(), curve.keyCount());
      EXPECT_EQ(reach.front(), HUGE_VAL);
      EXPECT_EQ(reach.back(), HUGE_VAL);
      for (size_t k = 1; k + 1 < reach.size() && k < 12; ++k) {
        const double r = reach[k];
        if (!std::isfinite(r)) continue;
        for (double t : {r, std::nextafter(r, -HUGE_VAL), std::nextafter(r, HUGE_VAL), double(float(r))}) {
          SCOPED_TRACE(testing::Message() << "mode " << int(mode) << ", curve " << i << ", key " << k << ", t " << t);
          const SimplifyResult direct = simplify(curve, t);
          const SimplifyResult tree = simplifier.simplify(t);
          ASSERT_EQ(tree.kept, direct.kept);
          ASSERT_EQ(tree.interpolation, direct.interpolation);
          const bool kept = std::binary_search(tree.kept.begin(), tree.kept.end(), uint32_t(k));
          if (t == r && direct.interpolation == Interpolation::kLinear) (kept ? at_reach_kept : at_reach_dropped)++;
          ++checked;
        }
      }
    }
  }
  std::printf("  %zu tolerances at or next to a reach; at the reach itself: %zu keys kept, %zu dropped\n", checked,
              at_reach_kept, at_reach_dropped);
  EXPECT_GT(checked, 1000u);
  EXPECT_GT(at_reach_dropped, 100u);  // a reach equal to the tolerance is within it
}

TEST(SimplifyRandom, LinearVector) {
  const Totals totals = runRandom(Mode::kLinearVector, 1, Criterion::kAbsolute, 1000, 3);
  EXPECT_LT(totals.kept_per_level[3], totals.keys_in);  // something is removed
  EXPECT_GT(totals.optimal_checked, 50u);
}

TEST(SimplifyRandom, LinearRotation) {
  const Totals totals = runRandom(Mode::kLinearRotation, 2, Criterion::kAbsolute, 1000, 3);
  EXPECT_LT(totals.kept_per_level[3], totals.keys_in);
  EXPECT_GT(totals.optimal_checked, 50u);
}

TEST(SimplifyRandom, Step) {
  const Totals totals = runRandom(Mode::kStep, 3, Criterion::kAbsolute, 1000, 3);
  EXPECT_LT(totals.kept_per_level[3], totals.keys_in);
}

TEST(SimplifyRandom, CubicVector) {
  const Totals totals = runRandom(Mode::kCubicVector, 4, Criterion::kAbsolute, 1000, 5);
  EXPECT_GT(totals.optimal_checked, 20u);
}

TEST(SimplifyRandom, CubicRotation) {
  const Totals totals = runRandom(Mode::kCubicRotation, 5, Criterion::kAbsolute, 1000, 5);
  EXPECT_GT(totals.optimal_checked, 20u);
}

TEST(SimplifyRandom, LoweCriterion) {
  runRandom(Mode::kLinearVector, 6, Criterion::kLowe, 300, 3);
  runRandom(Mode::kLinearRotation, 7, Criterion::kLowe, 300, 3);
  runRandom(Mode::kCubicVector, 8, Criterion::kLowe, 300, 5);
}

TEST(SimplifyCurve, HundredThousandKeysWithoutRecursion) {
  // Long noisy curves: the split runs on an explicit heap, not the call stack.
  std::mt19937 rng(7);
  const size_t n = 100000;
  Shape noisy;
  noisy.noise = 0.01;
  Curve translation;
  translation.path = Path::kTranslation;
  translation.dimension = 3;
  translation.times = randomTimes(rng, n);
  translation.values = randomVectorValues(rng, n, 3, noisy);
  for (const double tolerance : {0.0, 0.05}) {
    const SimplifyResult result = simplify(translation, tolerance);
    EXPECT_EQ(result.kept.front(), 0u);
    EXPECT_EQ(result.kept.back(), n - 1);
    EXPECT_LE(result.max_error, tolerance);
    if (tolerance > 0) {
      EXPECT_LT(result.kept.size(), n / 2);
    }
  }
  Curve rotation = translation;
  rotation.path = Path::kRotation;
  rotation.dimension = 4;
  rotation.values = randomRotationValues(rng, n, noisy, true);
  const SimplifyResult result = simplify(rotation, 0.01);
  EXPECT_EQ(result.kept.back(), n - 1);
  EXPECT_LE(result.max_error, 0.01);
}


TEST(SimplifyCurve, PeelingCurveIsNotQuadratic) {
  // A zigzag of growing amplitude, (-1)^k k, on 100,000 keys: every chord's largest
  // deviation sits next to its end, so a plain recursive split peels one key at a
  // time: a split tree n deep and about n^2 / 2 = 5e9 key visits. Past the balanced
  // depth (2 log2 n + 8 = 42), long segments split among their middle three quarters:
  // the tree stays about 42 + log(n) / log(8 / 7) deep, O(n log n) work. Counted in
  // depth, not time.
  const size_t n = 100000;
  std::vector<float> times(n), values(3 * n, 0.0f);
  for (size_t k = 0; k < n; ++k) {
    times[k] = float(k) / 120.0f;
    values[3 * k] = float(k % 2 ? -double(k) : double(k));
  }
  const Curve curve = testing_curves::makeCurve(Path::kTranslation, Interpolation::kLinear, 3, times, values);
  const double tolerance = 0.5;
  const SimplifyResult result = simplify(curve, tolerance);
  EXPECT_EQ(result.kept.size(), n);  // every key departs from its neighbours' chord
  EXPECT_LE(result.max_error, tolerance);
  const CurveSimplifier simplifier(curve);
  EXPECT_EQ(simplifier.simplify(tolerance).kept, result.kept);
  EXPECT_GT(simplifier.depth(), 42u);   // it does peel, down to the balanced depth
  EXPECT_LE(simplifier.depth(), 142u);  // then no longer
  std::printf("  zigzag on %zu keys: split tree %u deep\n", n, simplifier.depth());
}

// ---- fitCubicSpline ---------------------------------------------------------------


// Every original key time and 3 points between each two: within tolerance, as
// measureCurveError (the arithmetic of every later check) sees it.
void checkCubicFit(const Curve& curve, double tolerance, double quantum, double limit, size_t* over) {
  const CubicFit fit = fitCubicSpline(curve, tolerance, quantum, limit);
  ASSERT_TRUE(fit.ok);
  ASSERT_GE(fit.kept.size(), 2u);
  ASSERT_EQ(fit.kept.front(), 0u);
  ASSERT_EQ(fit.kept.back(), curve.keyCount() - 1);
  ASSERT_TRUE(std::is_sorted(fit.kept.begin(), fit.kept.end(), [](uint32_t a, uint32_t b) { return a <= b; }));
  ASSERT_EQ(fit.curve.interpolation, Interpolation::kCubicSpline);
  ASSERT_EQ(fit.curve.keyCount(), fit.kept.size());
  ASSERT_EQ(fit.curve.values.size(), fit.kept.size() * 3 * curve.dimension);
  for (size_t i = 0; i < fit.kept.size(); ++i) {
    ASSERT_EQ(fit.curve.times[i], curve.times[fit.kept[i]]);
    // Key values are the original's (rotations possibly negated: the same rotation).
    const float* a = fit.curve.keyValue(i);
    const float* b = curve.keyValue(fit.kept[i]);
    const float sign = curve.path == Path::kRotation && a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] < 0 ? -1.f : 1.f;
    for (uint32_t x = 0; x < curve.dimension; ++x) ASSERT_EQ(a[x], sign * b[x]);
  }
  if (quantum > 0) {
    for (size_t i = 0; i < fit.kept.size(); ++i)
      for (uint32_t x = 0; x < curve.dimension; ++x)
        for (const float t : {fit.curve.values[i * 3 * curve.dimension + x],
                              fit.curve.values[i * 3 * curve.dimension + 2 * curve.dimension + x]}) {
          ASSERT_LE(std::abs(t), limit);
          ASSERT_NEAR(t / quantum, std::round(t / quantum), 1e-3);
        }
  }
  // The reported error is the measured one; above the tolerance only where two
  // neighbouring keys cannot hold it (then the caller keeps the linear result).
  const CurveError error = measureCurveError(curve, fit.curve, 3);
  ASSERT_EQ(fit.max_error, error.max_error) << "at t=" << error.time;
  if (fit.max_error > tolerance) {
    ++*over;
    for (size_t i = 1; i < fit.kept.size(); ++i) {
      if (fit.kept[i] - fit.kept[i - 1] > 1) {
        Curve span = selectKeys(curve, {fit.kept[i - 1], fit.kept[i]}, Interpolation::kLinear);
        span.interpolation = Interpolation::kCubicSpline;
        span.values.assign(fit.curve.values.begin() + ptrdiff_t((i - 1) * 3 * curve.dimension),
                           fit.curve.values.begin() + ptrdiff_t((i + 1) * 3 * curve.dimension));
        Curve part = curve;
        part.times.assign(curve.times.begin() + fit.kept[i - 1], curve.times.begin() + fit.kept[i] + 1);
        part.values.assign(curve.values.begin() + ptrdiff_t(fit.kept[i - 1] * curve.dimension),
                           curve.values.begin() + ptrdiff_t((fit.kept[i] + 1) * curve.dimension));
        ASSERT_LE(measureCurveError(part, span, 3).max_error, tolerance) << "a longer span that does not hold";
      }
    }
  }
}

TEST(CubicFit, RandomCurvesHoldTheToleranceAtKeysAndBetween) {
  std::mt19937 rng(11);
  size_t keys_in = 0, cubic_keys = 0, linear_keys = 0, fits = 0;
  size_t over[5] = {};
  for (int i = 0; i < 600; ++i) {
    const Mode mode = i % 2 ? Mode::kLinearRotation : Mode::kLinearVector;
    const Curve curve = randomCurve(rng, mode);
    if (curve.keyCount() < 2) continue;
    SCOPED_TRACE(testing::Message() << "curve " << i << ", " << curve.keyCount() << " keys");
    const double ladder[5] = {0.0, 1e-4, 1e-3, 1e-2, 0.05};
    for (int level = 0; level < 5; ++level) {
      const double tolerance = ladder[level];
      checkCubicFit(curve, tolerance, 0.0, HUGE_VAL, &over[level]);
      ++fits;
      if (curve.path == Path::kRotation) checkCubicFit(curve, tolerance, 1.0 / 32767, 1.0, &over[level]), ++fits;
      if (testing::Test::HasFatalFailure()) return;
    }
    SimplifyOptions options;
    options.tolerance = 1e-3;
    keys_in += curve.keyCount();
    linear_keys += simplifyCurve(curve, options).kept.size();
    cubic_keys += fitCubicSpline(curve, 1e-3).kept.size();
  }
  std::printf("  1e-3: %zu keys in, linear %zu, cubic %zu; fits above tolerance per level: %zu %zu %zu %zu %zu of %zu\n",
              keys_in, linear_keys, cubic_keys, over[0], over[1], over[2], over[3], over[4], fits / 5);
  EXPECT_LT(cubic_keys, linear_keys);
  EXPECT_LT(over[3], fits / 5 / 3);  // at 1e-2, most fits hold
}

// Curves much longer than the fit's ring of points (512 keys' worth): the points of
// far keys are made as the fit moves on, and every span still holds as measured.
TEST(CubicFit, LongCurvesHoldTheToleranceAtKeysAndBetween) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<float> times, rotations, vectors;
  for (int k = 0; k < 6000; ++k) {
    const double t = k / 120.0;
    times.push_back(float(t));
    const double angle = 0.8 * std::sin(0.7 * t) + 0.3 * std::sin(2.3 * t) + 2e-4 * noise(rng);
    const double ax = std::sin(0.1 * t), ay = std::cos(0.13 * t), az = 0.5;
    const double length = std::sqrt(ax * ax + ay * ay + az * az);
    for (double c : {ax, ay, az}) rotations.push_back(float(c / length * std::sin(angle / 2)));
    rotations.push_back(float(std::cos(angle / 2)));
    for (double c : {std::sin(t), std::cos(1.7 * t), 0.1 * t}) vectors.push_back(float(c + 1e-4 * noise(rng)));
  }
  const Curve rotation = testing_curves::makeCurve(Path::kRotation, Interpolation::kLinear, 4, times, rotations);
  const Curve vector = testing_curves::makeCurve(Path::kTranslation, Interpolation::kLinear, 3, times, vectors);
  size_t over = 0;
  for (const double tolerance : {1e-3, 1e-2}) {
    checkCubicFit(vector, tolerance, 0.0, HUGE_VAL, &over);
    checkCubicFit(rotation, tolerance, 0.0, HUGE_VAL, &over);
    checkCubicFit(rotation, tolerance, 1.0 / 32767, 1.0, &over);
    if (testing::Test::HasFatalFailure()) return;
    EXPECT_LT(fitCubicSpline(rotation, tolerance).kept.size(), rotation.keyCount() / 8) << tolerance;
  }
  EXPECT_EQ(over, 0u);
}

TEST(CubicFit, SmoothCurveNeedsFarFewerKeys) {
  // One second of a sine at 120 keys a second: the split keeps dozens of keys at
  // 1e-3, the cubic a handful.
  std::vector<float> times, values;
  for (int k = 0; k <= 120; ++k) {
    times.push_back(float(k) / 120.0f);
    const double x = double(k) / 120.0;
    values.insert(values.end(), {float(std::sin(2 * kPi * x)), float(0.5 * std::cos(2 * kPi * x)), 0.0f});
  }
  const Curve curve = testing_curves::makeCurve(Path::kTranslation, Interpolation::kLinear, 3, times, values);
  SimplifyOptions options;
  options.tolerance = 1e-3;
  const size_t linear = simplifyCurve(curve, options).kept.size();
  const CubicFit fit = fitCubicSpline(curve, 1e-3);
  size_t over = 0;
  checkCubicFit(curve, 1e-3, 0.0, HUGE_VAL, &over);
  EXPECT_EQ(over, 0u);
  EXPECT_LE(fit.max_error, 1e-3);
  std::printf("  sine at 1e-3: linear %zu keys, cubic %zu\n", linear, fit.kept.size());
  EXPECT_GT(linear, 40u);
  EXPECT_LE(fit.kept.size(), 12u);
  // A straight line is two keys.
  std::vector<float> line;
  for (int k = 0; k <= 120; ++k) line.insert(line.end(), {float(k) * 0.01f, 1.0f, -float(k) * 0.02f});
  EXPECT_EQ(fitCubicSpline(testing_curves::makeCurve(Path::kTranslation, Interpolation::kLinear, 3, times, line), 1e-5)
                .kept.size(),
            2u);
}

// A key near the float range's end (fuzz/findings/fuzz_pipeline/cubic-tangent-overflow.glb:
// x = -1.69e38 at one key of 61, 1/30 s apart): the chord's slope, -5e39 a second,
// is no float. No fit through it may be taken, and none may hold such a tangent.
TEST(CubicFit, TangentsBeyondTheFloatRangeAreNoFit) {
  std::vector<float> times, values;
  for (int k = 0; k <= 60; ++k) {
    times.push_back(float(k) / 30.0f);
    values.insert(values.end(), {k == 26 ? -1.6947657e38f : 0.0f, float(0.5 + 0.1 * std::sin(kPi * k / 30.0)), 0.0f});
  }
  const Curve curve = testing_curves::makeCurve(Path::kTranslation, Interpolation::kLinear, 3, times, values);
  for (const double tolerance : {6.24e-5, 1e-3, 1.0}) {
    SCOPED_TRACE(tolerance);
    const CubicFit fit = fitCubicSpline(curve, tolerance);
    EXPECT_FALSE(fit.ok && fit.max_error <= tolerance) << "a fit of " << fit.kept.size() << " keys taken";
    for (float v : fit.curve.values) EXPECT_TRUE(std::isfinite(v));
  }
  // The linear reduction keeps the spike and its neighbours, whose values it plays exactly.
  SimplifyOptions options;
  options.tolerance = 1e-3;
  const SimplifyResult linear = simplifyCurve(curve, options);
  EXPECT_TRUE(std::binary_search(linear.kept.begin(), linear.kept.end(), 25u));
  EXPECT_TRUE(std::binary_search(linear.kept.begin(), linear.kept.end(), 26u));
  EXPECT_TRUE(std::binary_search(linear.kept.begin(), linear.kept.end(), 27u));
}

// The pace: a fit far behind the reduction it has to beat stops early; one that
// keeps up is the fit without a pace, key for key.
TEST(CubicFit, StopsWhereItFallsBehindThePace) {
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<float> times, values;
  for (int k = 0; k < 4000; ++k) {
    const double t = k / 120.0;
    times.push_back(float(t));
    for (double c : {std::sin(t), std::cos(1.7 * t), 0.1 * t}) values.push_back(float(c + 2e-4 * noise(rng)));
  }
  const Curve curve = testing_curves::makeCurve(Path::kTranslation, Interpolation::kLinear, 3, times, values);
  const CubicFit free = fitCubicSpline(curve, 1e-3);
  ASSERT_TRUE(free.ok);
  const size_t keys = free.kept.size();
  ASSERT_GT(keys, kCubicPaceKeys + 10);  // more than the allowance at the start
  // A pace spread evenly over the curve, with room for the fit's own keys: the same fit.
  std::vector<uint32_t> even;
  for (uint32_t k = 0; k < 4000; k += 7) even.push_back(k);
  even.push_back(3999);
  const CubicFit paced = fitCubicSpline(curve, 1e-3, 0.0, HUGE_VAL, keys, &even);
  ASSERT_TRUE(paced.ok);
  EXPECT_EQ(paced.kept, free.kept);
  // Room for the same keys overall, but a pace that keeps nearly all of them at the
  // end: the fit is far behind it on the way and stops.
  std::vector<uint32_t> late = {0};
  for (uint32_t k = 3600; k < 4000; ++k) late.push_back(k);
  const CubicFit behind = fitCubicSpline(curve, 1e-3, 0.0, HUGE_VAL, keys, &late);
  EXPECT_FALSE(behind.ok);
  EXPECT_TRUE(behind.exceeded);
  EXPECT_TRUE(behind.kept.empty());
  // Without the pace that room is enough.
  EXPECT_TRUE(fitCubicSpline(curve, 1e-3, 0.0, HUGE_VAL, keys).ok);
}

TEST(CubicFit, OnlyLinearCurvesOfTwoKeysOrMore) {
  const Curve step = testing_curves::makeCurve(Path::kTranslation, Interpolation::kStep, 3, {0, 1, 2},
                                               {0, 0, 0, 1, 1, 1, 2, 2, 2});
  EXPECT_FALSE(fitCubicSpline(step, 0.1).ok);
  const Curve one = testing_curves::makeCurve(Path::kTranslation, Interpolation::kLinear, 3, {0}, {1, 2, 3});
  EXPECT_FALSE(fitCubicSpline(one, 0.1).ok);
  const Curve two = testing_curves::makeCurve(Path::kTranslation, Interpolation::kLinear, 3, {0, 1}, {0, 0, 0, 1, 2, 3});
  const CubicFit fit = fitCubicSpline(two, 0.0);
  ASSERT_TRUE(fit.ok);
  EXPECT_EQ(fit.kept, (std::vector<uint32_t>{0, 1}));
}

}  // namespace
}  // namespace animopt
