// Curve evaluation as glTF plays it (glTF 2.0 section 3.11, Appendix C).
#include "animopt/sample.h"

#include <gtest/gtest.h>

#include <cmath>

#include "animopt/rotation.h"
#include "test_curves.h"

namespace animopt {
namespace {

using testing_curves::makeCurve;

constexpr double kPi = 3.14159265358979323846;

double at(const Curve& curve, double t, int component = 0) {
  double out[4] = {};
  evaluateCurve(curve, t, out);
  return out[component];
}

// Translation x:  0 at t=1, 2 at t=2, 2 at t=3, -1 at t=5
//   2 |   /----.
//   0 |--/       `.
//  -1 |            `--
Curve zigzag(Interpolation interpolation) {
  return makeCurve(Path::kTranslation, interpolation, 3, {1, 2, 3, 5},
                   {0, 10, 0, 2, 10, 0, 2, 10, 0, -1, 10, 0});
}

TEST(EvaluateCurve, LinearInsideAtKeysAndClamped) {
  const Curve curve = zigzag(Interpolation::kLinear);
  EXPECT_DOUBLE_EQ(at(curve, 1.5), 1.0);
  EXPECT_DOUBLE_EQ(at(curve, 2.5), 2.0);
  EXPECT_DOUBLE_EQ(at(curve, 4.0), 0.5);
  EXPECT_DOUBLE_EQ(at(curve, 4.0, 1), 10.0);
  EXPECT_DOUBLE_EQ(at(curve, 2.0), 2.0);
  EXPECT_DOUBLE_EQ(at(curve, 5.0), -1.0);
  EXPECT_DOUBLE_EQ(at(curve, 0.0), 0.0);   // before the first key
  EXPECT_DOUBLE_EQ(at(curve, 99.0), -1.0); // after the last key
}

TEST(EvaluateCurve, StepHoldsUntilNextKey) {
  const Curve curve = zigzag(Interpolation::kStep);
  EXPECT_DOUBLE_EQ(at(curve, 1.999), 0.0);
  EXPECT_DOUBLE_EQ(at(curve, 2.0), 2.0);  // exactly at a key: that key
  EXPECT_DOUBLE_EQ(at(curve, 4.9), 2.0);
  EXPECT_DOUBLE_EQ(at(curve, 5.0), -1.0);
  EXPECT_DOUBLE_EQ(at(curve, -3.0), 0.0);
  EXPECT_DOUBLE_EQ(at(curve, 7.0), -1.0);
}

TEST(EvaluateCurve, InIntervalMatchesSearch) {
  const Curve curve = zigzag(Interpolation::kLinear);
  for (double t = 1.0; t <= 5.0; t += 0.25) {
    const size_t k = t < 2 ? 0 : t < 3 ? 1 : t < 5 ? 2 : 3;
    double searched[3];
    double known[3];
    evaluateCurve(curve, t, searched);
    evaluateCurveInInterval(curve, k, t, known);
    EXPECT_DOUBLE_EQ(searched[0], known[0]) << t;
  }
}

TEST(EvaluateCurve, SingleKeyIsConstant) {
  const Curve curve = makeCurve(Path::kWeights, Interpolation::kLinear, 2, {0.5f}, {0.25f, -3.0f});
  EXPECT_DOUBLE_EQ(at(curve, 0.0, 1), -3.0);
  EXPECT_DOUBLE_EQ(at(curve, 9.0, 0), 0.25);
}

TEST(EvaluateCurve, CubicSplineHandComputed) {
  // One weight, keys at t=0 (value 0, out-tangent 1) and t=2 (value 1, in-tangent 0):
  // an ease-out that overshoots a little past the straight line.
  //   p(s) = h00*0 + h10*2*1 + h01*1 + h11*2*0, s = t/2
  const Curve curve = makeCurve(Path::kWeights, Interpolation::kCubicSpline, 1, {0, 2},
                                {/*in*/ 5, /*value*/ 0, /*out*/ 1, /*in*/ 0, /*value*/ 1, /*out*/ 7});
  // s = 0.5: h10 = 0.125, h01 = 0.5 -> 0.25 + 0.5
  EXPECT_NEAR(at(curve, 1.0), 0.75, 1e-12);
  // s = 0.25: h10 = 0.140625, h01 = 0.15625 -> 0.28125 + 0.15625
  EXPECT_NEAR(at(curve, 0.5), 0.4375, 1e-12);
  EXPECT_DOUBLE_EQ(at(curve, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(at(curve, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(at(curve, 3.0), 1.0);  // tangents play no part outside the range
}

TEST(EvaluateCurve, CubicSplineRotationIsNormalized) {
  // Identity to 90 degrees about z with zero tangents: the raw Hermite midpoint has
  // length < 1; the result is normalized and halfway by symmetry.
  const float s = float(std::sin(kPi / 4));
  const float c = float(std::cos(kPi / 4));
  const Curve curve = makeCurve(Path::kRotation, Interpolation::kCubicSpline, 4, {0, 1},
                                {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, s, c, 0, 0, 0, 0});
  double q[4];
  evaluateCurve(curve, 0.5, q);
  EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-12);
  const double identity[4] = {0, 0, 0, 1};
  EXPECT_NEAR(rotationAngle(identity, q), kPi / 4, 1e-6);
}

TEST(EvaluateCurve, LinearRotationIsSlerp) {
  // Keys: identity at t=0, 90 degrees about z at t=1, stored as -q (short path still).
  const float s = float(std::sin(kPi / 4));
  const float c = float(std::cos(kPi / 4));
  const Curve curve = makeCurve(Path::kRotation, Interpolation::kLinear, 4, {0, 1}, {0, 0, 0, 1, 0, 0, -s, -c});
  const double identity[4] = {0, 0, 0, 1};
  double q[4];
  evaluateCurve(curve, 0.5, q);
  EXPECT_NEAR(rotationAngle(identity, q), kPi / 4, 1e-6);
  EXPECT_NEAR(std::abs(q[2]), std::sin(kPi / 8), 1e-6);
  evaluateCurve(curve, 0.25, q);  // slerp: constant angular speed
  EXPECT_NEAR(rotationAngle(identity, q), kPi / 8, 1e-6);
}

TEST(ValueError, PerPath) {
  const double a[3] = {1, 2, 3};
  const double b[3] = {4, 6, 3};
  EXPECT_DOUBLE_EQ(valueError(Path::kTranslation, 3, a, b), 5.0);
  EXPECT_DOUBLE_EQ(valueError(Path::kScale, 3, a, b), 4.0);
  EXPECT_DOUBLE_EQ(valueError(Path::kWeights, 2, a, b), 4.0);
  const double qa[4] = {0, 0, 0, 1};
  const double qb[4] = {0, std::sin(0.1), 0, -std::cos(0.1)};  // 0.2 rad, stored negated
  EXPECT_NEAR(valueError(Path::kRotation, 4, qa, qb), 0.2, 1e-12);
}

}  // namespace
}  // namespace animopt
