// Quaternion helpers and the continuous axis-angle curve.
#include "animopt/rotation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>
#include "test_curves.h"

namespace animopt {
namespace {

using testing_curves::quatAxisAngle;

constexpr double kPi = 3.14159265358979323846;

std::vector<float> randomQuaternion(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  double q[4];
  double length2 = 0.0;
  do {
    length2 = 0.0;
    for (double& c : q) {
      c = normal(rng);
      length2 += c * c;
    }
  } while (length2 < 1e-6);
  const double inv = 1.0 / std::sqrt(length2);
  return {float(q[0] * inv), float(q[1] * inv), float(q[2] * inv), float(q[3] * inv)};
}

double roundTripError(const float* q) {
  float axis_angle[4];
  float back[4];
  quaternionsToAxisAngle(q, 1, axis_angle);
  axisAngleToQuaternion(axis_angle, back);
  return rotationAngle(q, back);
}

double distance4(const float* a, const float* b) {
  double sum = 0.0;
  for (int i = 0; i < 4; ++i) sum += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
  return std::sqrt(sum);
}

// Largest round-trip error over a whole curve converted at once.
double curveRoundTripError(const std::vector<float>& quaternions, std::vector<float>& axis_angle) {
  const size_t count = quaternions.size() / 4;
  axis_angle.resize(quaternions.size());
  quaternionsToAxisAngle(quaternions.data(), count, axis_angle.data());
  double worst = 0.0;
  for (size_t k = 0; k < count; ++k) {
    float back[4];
    axisAngleToQuaternion(&axis_angle[4 * k], back);
    worst = std::max(worst, rotationAngle(&quaternions[4 * k], back));
  }
  return worst;
}

TEST(RotationAngle, KnownAngles) {
  const float identity[4] = {0, 0, 0, 1};
  const std::vector<float> quarter = quatAxisAngle(1, 0, 0, kPi / 2);
  EXPECT_NEAR(rotationAngle(identity, quarter.data()), kPi / 2, 1e-7);
  // q and -q are one rotation.
  const float negated[4] = {-quarter[0], -quarter[1], -quarter[2], -quarter[3]};
  EXPECT_NEAR(rotationAngle(quarter.data(), negated), 0.0, 1e-12);
  // Inputs need not be unit length.
  const float scaled[4] = {0, 0, 0, 3};
  EXPECT_NEAR(rotationAngle(scaled, quarter.data()), kPi / 2, 1e-7);
  // Half a turn is the largest angle.
  const std::vector<float> half = quatAxisAngle(0, 1, 0, kPi);
  EXPECT_NEAR(rotationAngle(identity, half.data()), kPi, 1e-7);
}

TEST(RotationAngle, PreciseNearZero) {
  // acos(|dot|) would return 0 or ~3e-8 here; the result must be the angle itself.
  const double a[4] = {0, 0, 0, 1};
  const double b[4] = {std::sin(0.5e-9), 0, 0, std::cos(0.5e-9)};
  EXPECT_NEAR(rotationAngle(a, b), 1e-9, 1e-15);
}

TEST(AlignQuaternionSigns, NeighboursOnOneHemisphere) {
  // Three keys near identity, the middle one stored as -q.
  std::vector<float> q = {0.1f, 0, 0, 0.995f, -0.2f, 0, 0, -0.98f, 0.3f, 0, 0, 0.954f};
  alignQuaternionSigns(q.data(), 3);
  EXPECT_FLOAT_EQ(q[4], 0.2f);
  EXPECT_FLOAT_EQ(q[7], 0.98f);
  EXPECT_FLOAT_EQ(q[8], 0.3f);  // agreed with the flipped neighbour already
  EXPECT_FLOAT_EQ(q[11], 0.954f);
}

TEST(QuaternionsToAxisAngle, RoundTripRandomQuaternions) {
  std::mt19937 rng(1234);
  double worst = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const std::vector<float> q = randomQuaternion(rng);
    worst = std::max(worst, roundTripError(q.data()));
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(QuaternionsToAxisAngle, RoundTripNearZeroAndHalfTurn) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (const double angle : {1e-8, 1e-4, kPi - 1e-6, kPi, -1e-4, 2 * kPi - 1e-4}) {
    for (int i = 0; i < 200; ++i) {
      const std::vector<float> q = quatAxisAngle(unit(rng), unit(rng), unit(rng) + 2.0, angle);
      EXPECT_LT(roundTripError(q.data()), 1e-6) << "angle " << angle;
    }
  }
  // The angle itself survives at 1e-4 rad about z.
  const std::vector<float> small = quatAxisAngle(0, 0, 1, 1e-4);
  float axis_angle[4];
  quaternionsToAxisAngle(small.data(), 1, axis_angle);
  EXPECT_NEAR(axis_angle[2], 1.0, 1e-6);
  EXPECT_NEAR(axis_angle[3], 1e-4, 1e-10);
}

TEST(QuaternionsToAxisAngle, AlternatingSignsGiveContinuousCurve) {
  // A slow turn about a tilted axis, 0.02 rad a key, every other key stored as -q.
  std::vector<float> quaternions;
  for (int k = 0; k < 200; ++k) {
    std::vector<float> q = quatAxisAngle(0.3, -0.5, 0.8, 0.02 * k - 1.5);
    const float sign = k % 2 ? -1.0f : 1.0f;
    for (float c : q) quaternions.push_back(sign * c);
  }
  std::vector<float> axis_angle;
  EXPECT_LT(curveRoundTripError(quaternions, axis_angle), 1e-6);
  double largest_step = 0.0;
  for (int k = 1; k < 200; ++k) largest_step = std::max(largest_step, distance4(&axis_angle[4 * k - 4], &axis_angle[4 * k]));
  EXPECT_LT(largest_step, 0.021);  // only the angle moves, 0.02 a key
  EXPECT_GT(largest_step, 0.019);
}

TEST(QuaternionsToAxisAngle, ThroughIdentityGivesSignedAngle) {
  // Angle -0.5 .. 0.5 rad about +z in 0.1 steps; key 5 is exactly the identity.
  //   angle  -0.5 -0.4 ... 0 ... 0.4 0.5
  std::vector<float> quaternions;
  for (int k = 0; k <= 10; ++k) {
    for (float c : quatAxisAngle(0, 0, 1, 0.1 * (k - 5))) quaternions.push_back(c);
  }
  std::vector<float> axis_angle;
  EXPECT_LT(curveRoundTripError(quaternions, axis_angle), 1e-6);
  // One axis throughout (the first key's axis is -z, angle 0.5), signed angle linear.
  const float axis_sign = axis_angle[2];
  EXPECT_NEAR(std::abs(axis_sign), 1.0, 1e-6);
  for (int k = 0; k <= 10; ++k) {
    EXPECT_NEAR(axis_angle[4 * k + 0], 0.0, 1e-6) << k;
    EXPECT_NEAR(axis_angle[4 * k + 2], axis_sign, 1e-6) << k;
    EXPECT_NEAR(axis_angle[4 * k + 3] * axis_sign, 0.1 * (k - 5), 1e-6) << k;
  }
}

TEST(QuaternionsToAxisAngle, DegenerateKeysTakeNearestAxis) {
  // Keys: 0.3 rad about y, identity, identity, identity, 0.3 rad about x.
  // Keys 1 takes y (nearest), key 3 takes x, key 2 ties and takes the earlier (y).
  std::vector<float> quaternions = quatAxisAngle(0, 1, 0, 0.3);
  for (int k = 0; k < 3; ++k) quaternions.insert(quaternions.end(), {0, 0, 0, 1});
  for (float c : quatAxisAngle(1, 0, 0, 0.3)) quaternions.push_back(c);
  std::vector<float> axis_angle;
  EXPECT_LT(curveRoundTripError(quaternions, axis_angle), 1e-6);
  EXPECT_FLOAT_EQ(axis_angle[4 * 1 + 1], 1.0f);
  EXPECT_FLOAT_EQ(axis_angle[4 * 2 + 1], 1.0f);
  EXPECT_FLOAT_EQ(axis_angle[4 * 3 + 0], 1.0f);
  EXPECT_FLOAT_EQ(axis_angle[4 * 2 + 3], 0.0f);
}

TEST(QuaternionsToAxisAngle, IdentityCurveGetsXAxis) {
  const std::vector<float> quaternions = {0, 0, 0, 1, 0, 0, 0, -1, 0, 0, 0, 2};
  float axis_angle[12];
  quaternionsToAxisAngle(quaternions.data(), 3, axis_angle);
  for (int k = 0; k < 3; ++k) {
    EXPECT_FLOAT_EQ(axis_angle[4 * k + 0], 1.0f);
    EXPECT_FLOAT_EQ(axis_angle[4 * k + 1], 0.0f);
    EXPECT_FLOAT_EQ(axis_angle[4 * k + 2], 0.0f);
    EXPECT_NEAR(axis_angle[4 * k + 3], 0.0, 1e-12);
  }
}

TEST(QuaternionsToAxisAngle, NoJumpThroughHalfTurnOrFullTurn) {
  // Two full turns about z, 0.05 rad a key: passes 180, 360 (aligned quaternion -1)
  // and 540 degrees.
  std::vector<float> quaternions;
  for (int k = 0; k <= 252; ++k) {
    for (float c : quatAxisAngle(0, 0, 1, 0.05 * k)) quaternions.push_back(c);
  }
  std::vector<float> axis_angle;
  EXPECT_LT(curveRoundTripError(quaternions, axis_angle), 2e-6);
  for (int k = 1; k <= 252; ++k) {
    ASSERT_LT(distance4(&axis_angle[4 * k - 4], &axis_angle[4 * k]), 0.0501) << "key " << k;
  }
  EXPECT_NEAR(std::abs(axis_angle[4 * 252 + 3]), 0.05 * 252, 1e-5);
}

TEST(AxisAngleToQuaternion, KnownValues) {
  const float half_turn_z[4] = {0, 0, 2, float(kPi)};  // axis need not be unit
  float q[4];
  axisAngleToQuaternion(half_turn_z, q);
  EXPECT_NEAR(q[0], 0.0, 1e-7);
  EXPECT_NEAR(q[2], 1.0, 1e-7);
  EXPECT_NEAR(q[3], 0.0, 1e-7);
  const float zero_axis[4] = {0, 0, 0, 1.0f};
  axisAngleToQuaternion(zero_axis, q);
  EXPECT_EQ(q[3], 1.0f);
}

TEST(Slerp, MidpointAndShortPath) {
  // Identity to 90 degrees about z: the midpoint is 45 degrees about z.
  const double a[4] = {0, 0, 0, 1};
  const double b[4] = {0, 0, std::sin(kPi / 4), std::cos(kPi / 4)};
  double mid[4];
  slerp(a, b, 0.5, mid);
  EXPECT_NEAR(mid[2], std::sin(kPi / 8), 1e-12);
  EXPECT_NEAR(mid[3], std::cos(kPi / 8), 1e-12);
  // b stored as -b: same short path, so the same rotation.
  const double nb[4] = {-b[0], -b[1], -b[2], -b[3]};
  double mid_negated[4];
  slerp(a, nb, 0.5, mid_negated);
  EXPECT_NEAR(rotationAngle(mid, mid_negated), 0.0, 1e-12);
  // Constant angular speed: a quarter of the way is 22.5 degrees.
  double quarter[4];
  slerp(a, b, 0.25, quarter);
  EXPECT_NEAR(rotationAngle(a, quarter), kPi / 8, 1e-12);
}

TEST(Slerp, NearlyParallelAndUnnormalized) {
  const double a[4] = {0, 0, 0, 2};  // length 2
  const double b[4] = {std::sin(1e-9), 0, 0, std::cos(1e-9)};
  double out[4];
  slerp(a, b, 0.5, out);
  EXPECT_NEAR(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3], 1.0, 1e-15);
  EXPECT_NEAR(rotationAngle(a, out), 1e-9, 1e-15);
}

TEST(Slerp, MatchesTheClosedFormAtEveryAngle) {
  // Small angles take the series for sine, cosine and atan: the same rotation as the
  // closed form sin((1-u) theta) a + sin(u theta) b over sin(theta) to 1e-14, at
  // angles from 1e-5 to 3 rad between the 4-vectors (both sides of the series' limit).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), u01(0.0, 1.0);
  for (double theta : {1e-5, 1e-3, 0.01, 0.1, 0.2, 0.2499, 0.2501, 0.25, 0.26, 0.5, 1.0, 1.5}) {
    for (int trial = 0; trial < 50; ++trial) {
      double a[4], v[4];
      for (int i = 0; i < 4; ++i) a[i] = unit(rng), v[i] = unit(rng);
      double la = 0, dot = 0;
      for (int i = 0; i < 4; ++i) la += a[i] * a[i];
      for (int i = 0; i < 4; ++i) a[i] /= std::sqrt(la);
      for (int i = 0; i < 4; ++i) dot += v[i] * a[i];
      double lv = 0;
      for (int i = 0; i < 4; ++i) v[i] -= dot * a[i], lv += v[i] * v[i];
      for (int i = 0; i < 4; ++i) v[i] /= std::sqrt(lv);
      double b[4];  // at theta from a (theta < pi/2: one hemisphere)
      for (int i = 0; i < 4; ++i) b[i] = std::cos(theta) * a[i] + std::sin(theta) * v[i];
      const double u = u01(rng);
      double expected[4], got[4];
      for (int i = 0; i < 4; ++i)
        expected[i] = (std::sin((1 - u) * theta) * a[i] + std::sin(u * theta) * b[i]) / std::sin(theta);
      Slerp(a, b).at(u, got);
      for (int i = 0; i < 4; ++i) EXPECT_NEAR(got[i], expected[i], 1e-14) << theta << " " << u;
      EXPECT_NEAR(rotationAngle(a, got), 2 * u * theta, 1e-12) << theta;
    }
  }
}

}  // namespace
}  // namespace animopt
