// Sine, cosine and arctangent on the ranges the rotation code needs, to within a few
// units in the last place of double (tests: FastMath.*), several times quicker than
// libm's general versions: slerp's angles lie in [0, pi / 2] and its arctangents take
// two non-negative arguments, so neither needs libm's range reduction.
#pragma once

namespace animopt {
namespace detail {

// sin(x) and cos(x) for x in [0, pi / 2]. Above pi / 4 they are the cosine and sine
// of pi / 2 - x; on [0, pi / 4] the Taylor series to x^15 (sine) and x^16 (cosine)
// leave a remainder below 5e-17.
inline void sinCosQuarterTurn(double x, double* out_sin, double* out_cos) {
  constexpr double kHalfPi = 1.57079632679489661923;
  constexpr double kQuarterPi = 0.78539816339744830962;
  const bool upper = x > kQuarterPi;
  const double y = upper ? kHalfPi - x : x;
  const double z = y * y;
  // 1 / (2k+1)! and 1 / (2k)!, k = 1..8.
  const double s = y + y * z * (-1.0 / 6 + z * (1.0 / 120 + z * (-1.0 / 5040 + z * (1.0 / 362880 + z * (-1.0 / 39916800 +
                   z * (1.0 / 6227020800.0 + z * (-1.0 / 1307674368000.0)))))));
  const double c = 1.0 + z * (-0.5 + z * (1.0 / 24 + z * (-1.0 / 720 + z * (1.0 / 40320 + z * (-1.0 / 3628800 +
                   z * (1.0 / 479001600.0 + z * (-1.0 / 87178291200.0 + z * (1.0 / 20922789888000.0))))))));
  *out_sin = upper ? c : s;
  *out_cos = upper ? s : c;
}

// Cephes' rational approximation of atan on [0, 0.66]: atan(x) = x + x z P(z) / Q(z),
// z = x^2.
inline void cephesAtanParts(double z, double* p, double* q) {
  *p = (((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z - 7.500855792314704667340e1) * z -
        1.228866684490136173410e2) * z - 6.485021904942025371773e1;
  *q = ((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z + 4.328810604912902668951e2) * z +
        4.853903996359136964868e2) * z + 1.945506571482613964425e2;
}

// atan(x) for x in [0, 1] (Cephes' atan: a rational approximation on [0, 0.66], and
// pi / 4 + atan((x - 1) / (x + 1)) above).
inline double atanUnit(double x) {
  constexpr double kQuarterPi = 0.78539816339744830962;
  constexpr double kMoreBits = 6.123233995736765886130e-17;  // pi / 4 - kQuarterPi, doubled
  double base = 0.0, extra = 0.0;
  if (x > 0.66) {
    base = kQuarterPi;
    extra = 0.5 * kMoreBits;
    x = (x - 1.0) / (x + 1.0);
  }
  const double z = x * x;
  double p = 0, q = 1;
  cephesAtanParts(z, &p, &q);
  return base + (x + x * (z * p / q) + extra);
}

// atan(t) / t for z = t^2 in [0, 0.66^2] (Cephes' form: 1 + z P(z) / Q(z)), as the
// numerator and denominator of that quotient, so that a caller dividing by something
// else too divides once.
inline void atanOverXParts(double z, double* numerator, double* denominator) {
  double p = 0, q = 1;
  cephesAtanParts(z, &p, &q);
  *numerator = q + z * p;
  *denominator = q;
}

// atan2(y, x) for y >= 0, x >= 0 (not both 0: then 0), in [0, pi / 2].
inline double atan2NonNegative(double y, double x) {
  constexpr double kHalfPi = 1.57079632679489661923;
  constexpr double kMoreBits = 6.123233995736765886130e-17;  // pi / 2 - kHalfPi
  if (!(y > 0.0)) return 0.0;
  if (y <= x) return atanUnit(y / x);
  return (kHalfPi - atanUnit(x / y)) + kMoreBits;
}

}  // namespace detail
}  // namespace animopt
