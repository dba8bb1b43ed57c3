// The quick sine, cosine and arctangent of the rotation code against libm.
#include "core/fast_math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace animopt {
namespace {

TEST(FastMath, SinCosOnAQuarterTurnWithinAnUlpOfLibm) {
  constexpr double kHalfPi = 1.57079632679489661923;
  double worst_sin = 0, worst_cos = 0;
  for (int i = 0; i <= 1000000; ++i) {
    const double x = kHalfPi * double(i) / 1000000.0;
    double s = 0, c = 0;
    detail::sinCosQuarterTurn(x, &s, &c);
    worst_sin = std::max(worst_sin, std::fabs(s - std::sin(x)));
    worst_cos = std::max(worst_cos, std::fabs(c - std::cos(x)));
  }
  EXPECT_LE(worst_sin, 2.3e-16);
  EXPECT_LE(worst_cos, 2.3e-16);
  double s = 1, c = 0;
  detail::sinCosQuarterTurn(0.0, &s, &c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
}

TEST(FastMath, Atan2OfNonNegativeArgumentsWithinTwoUlpsOfLibm) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 0;
  for (int i = 0; i < 2000000; ++i) {
    double y = unit(random), x = unit(random);
    if (i % 4 == 1) y *= 1e-9;  // near 0
    if (i % 4 == 2) x *= 1e-9;  // near pi / 2
    const double expected = std::atan2(y, x);
    worst = std::max(worst, std::fabs(detail::atan2NonNegative(y, x) - expected) / expected);
  }
  EXPECT_LE(worst, 4.5e-16);
  EXPECT_EQ(detail::atan2NonNegative(0.0, 1.0), 0.0);
  EXPECT_EQ(detail::atan2NonNegative(0.0, 0.0), 0.0);
  EXPECT_NEAR(detail::atan2NonNegative(1.0, 0.0), 1.57079632679489661923, 1e-16);
  EXPECT_NEAR(detail::atan2NonNegative(1.0, 1.0), 0.78539816339744830962, 1e-16);
}

TEST(FastMath, AtanOverXWithinAFewUlps) {
  double worst = 0;
  for (int i = 0; i <= 1000000; ++i) {
    const double t = 0.66 * double(i) / 1000000.0;
    double numerator = 0, denominator = 1;
    detail::atanOverXParts(t * t, &numerator, &denominator);
    const double expected = t > 0 ? std::atan(t) / t : 1.0;
    worst = std::max(worst, std::fabs(numerator / denominator - expected) / expected);
  }
  EXPECT_LE(worst, 6.7e-16);
}

}  // namespace
}  // namespace animopt
