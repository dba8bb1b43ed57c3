// measureCurveError: the judge of every reduction.
#include "animopt/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "animopt/curve.h"
#include "test_curves.h"

namespace animopt {
namespace {

Curve weights(Interpolation interpolation, std::vector<float> times, std::vector<float> values) {
  return testing_curves::makeCurve(Path::kWeights, interpolation, 1, std::move(times), std::move(values));
}

TEST(MeasureCurveError, IdenticalCurvesHaveNoError) {
  const Curve curve = weights(Interpolation::kLinear, {0, 1, 2, 4}, {0, 1, -1, 3});
  const CurveError error = measureCurveError(curve, curve);
  EXPECT_EQ(error.max_error, 0.0);
  EXPECT_EQ(error.sample_count, 4u);
  EXPECT_EQ(measureCurveError(curve, curve, 3).sample_count, 4u + 3u * 3u);
}

TEST(MeasureCurveError, DroppedPeakOfAV) {
  //  2 |    /\         original: 0, 2, 0 at t = 0, 1, 2 then 0 at t = 3
  //  0 |---/  \----    reduced: keys 0 and 3, flat 0
  const Curve original = weights(Interpolation::kLinear, {0, 1, 2, 3}, {0, 2, 0, 0});
  const Curve reduced = selectKeys(original, {0, 3}, Interpolation::kLinear);
  const CurveError error = measureCurveError(original, reduced);
  EXPECT_DOUBLE_EQ(error.max_error, 2.0);
  EXPECT_DOUBLE_EQ(error.time, 1.0);
  // Reduced to keys 0 and 1: the ramp 0..2, then 2 held where the original is back at 0.
  const CurveError error2 = measureCurveError(original, selectKeys(original, {0, 1}, Interpolation::kLinear));
  EXPECT_DOUBLE_EQ(error2.max_error, 2.0);  // at t = 2 and 3 the reduced holds 2
  EXPECT_DOUBLE_EQ(error2.time, 2.0);       // the first time the largest error occurs
}

TEST(MeasureCurveError, SubsamplesSeeCubicBulge) {
  // Cubic with value 0 at both keys but tangent 1 out of key 0: a bump between keys.
  // Keys alone see no error against the flat line; 3 subsamples see the bump at
  // t = 0.25 (p = h10 * 1 = 0.140625) as the largest of t = 0.25, 0.5, 0.75.
  const Curve original = weights(Interpolation::kCubicSpline, {0, 1}, {0, 0, 1, 0, 0, 0});
  const Curve reduced = selectKeys(original, {0, 1}, Interpolation::kLinear);
  EXPECT_EQ(measureCurveError(original, reduced).max_error, 0.0);
  const CurveError error = measureCurveError(original, reduced, 3);
  EXPECT_NEAR(error.max_error, 0.140625, 1e-12);
  EXPECT_DOUBLE_EQ(error.time, 0.25);
  EXPECT_EQ(error.sample_count, 5u);
}

TEST(MeasureCurveError, StepReducedAgainstLinear) {
  // The same keys played as STEP differ from LINEAR halfway: 0.5 at t = 0.5 with 1 subsample.
  const Curve linear = weights(Interpolation::kLinear, {0, 1}, {0, 1});
  const Curve step = selectKeys(linear, {0, 1}, Interpolation::kStep);
  const CurveError error = measureCurveError(linear, step, 1);
  EXPECT_DOUBLE_EQ(error.max_error, 0.5);
  EXPECT_DOUBLE_EQ(error.time, 0.5);
}

// A reduced value that is not a number is infinitely far: no bound passes it (every
// comparison with NaN is false, so a plain largest-error search would pass over it).
TEST(MeasureCurveError, NanIsInfinitelyFar) {
  const Curve original = weights(Interpolation::kLinear, {0, 1, 2, 3}, {0, 1, 2, 3});
  Curve reduced = original;
  reduced.values[2] = std::numeric_limits<float>::quiet_NaN();
  const CurveError error = measureCurveError(original, reduced, 3);
  EXPECT_EQ(error.max_error, HUGE_VAL);
  EXPECT_DOUBLE_EQ(error.time, 1.25);  // the first time touched by the NaN key (between keys 1 and 2)
}

TEST(SelectKeys, CopiesKeysAndDropsTangents) {
  const Curve cubic = weights(Interpolation::kCubicSpline, {0, 1, 2}, {1, 2, 3, 4, 5, 6, 7, 8, 9});
  const Curve linear = selectKeys(cubic, {0, 2}, Interpolation::kLinear);
  EXPECT_EQ(linear.times, (std::vector<float>{0, 2}));
  EXPECT_EQ(linear.values, (std::vector<float>{2, 8}));
  const Curve kept = selectKeys(cubic, {1}, Interpolation::kCubicSpline);
  EXPECT_EQ(kept.values, (std::vector<float>{4, 5, 6}));
  EXPECT_STREQ(pathName(Path::kRotation), "rotation");
  EXPECT_STREQ(interpolationName(Interpolation::kCubicSpline), "CUBICSPLINE");
}

}  // namespace
}  // namespace animopt
