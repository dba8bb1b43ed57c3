// Quaternion helpers and the continuous axis-angle curve used as the simplifier's
// candidate space for rotations (see FIELD-NOTES, "Quaternion double cover" and
// "Axis-angle singularities").
#include "animopt/rotation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/curve_math.h"
#include "core/fast_math.h"

namespace animopt {
namespace {

using detail::kPi;
constexpr double kFourPi = 4.0 * kPi;
// |vector part| of a unit quaternion below which its axis is treated as undefined:
// rotation angles under 2e-7 rad. Carrying a neighbour's axis there loses at most
// that much rotation, well under float resolution of the stored angle.
constexpr double kDegenerateSinHalf = 1e-7;
// Below this angle (radians, between the 4-vectors) slerp falls back to nlerp;
// the difference is of order angle^3, far below double noise here.
constexpr double kSlerpNlerpAngle = 1e-6;

double dot4(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]; }

// Normalizes in place; returns false (and leaves identity) for a zero vector, and
// false with every component NaN for one that is not a number (measured as
// infinitely far, not as the identity).
bool normalize4(double* q) {
  const double length = std::sqrt(dot4(q, q));
  if (std::isnan(length)) {
    q[0] = q[1] = q[2] = q[3] = length;
    return false;
  }
  if (!(length > 0.0)) {
    q[0] = q[1] = q[2] = 0.0;
    q[3] = 1.0;
    return false;
  }
  const double inv = 1.0 / length;
  for (int i = 0; i < 4; ++i) q[i] *= inv;
  return true;
}

// Angle between two unit 4-vectors in [0, pi]: the accurate form of acos(dot),
// 2*atan2(|a-b|, |a+b|), which keeps its precision near 0 and pi.
double vectorAngle(const double* a, const double* b) {
  double diff2 = 0.0;
  double sum2 = 0.0;
  for (int i = 0; i < 4; ++i) {
    diff2 += (a[i] - b[i]) * (a[i] - b[i]);
    sum2 += (a[i] + b[i]) * (a[i] + b[i]);
  }
  return 2.0 * detail::atan2NonNegative(std::sqrt(diff2), std::sqrt(sum2));
}

// Unit copies of a and b, b negated if needed so that both lie on one hemisphere.
void normalizeOnOneHemisphere(const double* a, const double* b, double* out_a, double* out_b) {
  for (int i = 0; i < 4; ++i) {
    out_a[i] = a[i];
    out_b[i] = b[i];
  }
  normalize4(out_a);
  normalize4(out_b);
  if (dot4(out_a, out_b) < 0.0) {
    for (int i = 0; i < 4; ++i) out_b[i] = -out_b[i];
  }
}

}  // namespace

void alignQuaternionSigns(float* quaternions, size_t count) {
  for (size_t k = 1; k < count; ++k) {
    const float* prev = quaternions + 4 * (k - 1);
    float* q = quaternions + 4 * k;
    const double d = double(prev[0]) * q[0] + double(prev[1]) * q[1] + double(prev[2]) * q[2] + double(prev[3]) * q[3];
    if (d < 0.0) {
      for (int i = 0; i < 4; ++i) q[i] = -q[i];
    }
  }
}

void quaternionsToAxisAngle(const float* quaternions, size_t count, float* out_axis_angle) {
  if (count == 0) return;
  // Normalized, sign-aligned copies in double; scratch allocated once per call.
  std::vector<double> q(4 * count);
  std::vector<uint8_t> degenerate(count);
  for (size_t k = 0; k < count; ++k) {
    double* qk = q.data() + 4 * k;
    for (int i = 0; i < 4; ++i) qk[i] = quaternions[4 * k + i];
    normalize4(qk);
    if (k > 0 && dot4(qk - 4, qk) < 0.0) {
      for (int i = 0; i < 4; ++i) qk[i] = -qk[i];
    }
    degenerate[k] = std::sqrt(qk[0] * qk[0] + qk[1] * qk[1] + qk[2] * qk[2]) < kDegenerateSinHalf;
  }

  // Axes of the well-defined keys, each flipped to agree with the previous one.
  bool have_axis = false;
  double prev_axis[3] = {1.0, 0.0, 0.0};
  for (size_t k = 0; k < count; ++k) {
    if (degenerate[k]) continue;
    const double* qk = q.data() + 4 * k;
    const double inv = 1.0 / std::sqrt(qk[0] * qk[0] + qk[1] * qk[1] + qk[2] * qk[2]);
    double axis[3] = {qk[0] * inv, qk[1] * inv, qk[2] * inv};
    if (have_axis && axis[0] * prev_axis[0] + axis[1] * prev_axis[1] + axis[2] * prev_axis[2] < 0.0) {
      for (double& c : axis) c = -c;
    }
    for (int i = 0; i < 3; ++i) {
      out_axis_angle[4 * k + i] = float(axis[i]);
      prev_axis[i] = axis[i];
    }
    have_axis = true;
  }

  // Degenerate keys take the axis of the nearest well-defined key (the earlier one on
  // a tie): forward pass with the previous one, backward pass replaces it when closer.
  constexpr size_t kNone = SIZE_MAX;
  size_t source = kNone;
  std::vector<size_t> nearest(count, kNone);
  for (size_t k = 0; k < count; ++k) {
    if (!degenerate[k]) source = k;
    else nearest[k] = source;
  }
  source = kNone;
  for (size_t k = count; k-- > 0;) {
    if (!degenerate[k]) {
      source = k;
      continue;
    }
    if (source != kNone && (nearest[k] == kNone || source - k < k - nearest[k])) nearest[k] = source;
    for (int i = 0; i < 3; ++i) {
      out_axis_angle[4 * k + i] = nearest[k] == kNone ? (i == 0 ? 1.0f : 0.0f) : out_axis_angle[4 * nearest[k] + i];
    }
  }

  // Signed angle about the chosen axis; then the 4*pi period (which leaves the
  // quaternion itself unchanged) is picked closest to the previous key's angle, so a
  // spin through the aligned -identity does not jump.
  double prev_angle = 0.0;
  for (size_t k = 0; k < count; ++k) {
    const double* qk = q.data() + 4 * k;
    const float* axis = out_axis_angle + 4 * k;
    const double along = qk[0] * axis[0] + qk[1] * axis[1] + qk[2] * axis[2];
    double angle = 2.0 * std::atan2(along, qk[3]);
    if (k > 0) angle += kFourPi * std::round((prev_angle - angle) / kFourPi);
    out_axis_angle[4 * k + 3] = float(angle);
    prev_angle = angle;
  }
}

void axisAngleToQuaternion(const float* axis_angle, float* out_quaternion) {
  const double x = axis_angle[0];
  const double y = axis_angle[1];
  const double z = axis_angle[2];
  const double length = std::sqrt(x * x + y * y + z * z);
  if (!(length > 0.0)) {
    out_quaternion[0] = out_quaternion[1] = out_quaternion[2] = 0.0f;
    out_quaternion[3] = 1.0f;
    return;
  }
  const double half = 0.5 * double(axis_angle[3]);
  const double s = std::sin(half) / length;
  out_quaternion[0] = float(x * s);
  out_quaternion[1] = float(y * s);
  out_quaternion[2] = float(z * s);
  out_quaternion[3] = float(std::cos(half));
}

double rotationAngle(const double* a, const double* b) {
  double na[4];
  double nb[4];
  normalizeOnOneHemisphere(a, b, na, nb);
  // Equals 2*acos(|dot|), clamped to [0, pi], without acos's precision loss near 0.
  return std::min(2.0 * vectorAngle(na, nb), kPi);
}

double rotationAngle(const float* a, const float* b) {
  const double da[4] = {a[0], a[1], a[2], a[3]};
  const double db[4] = {b[0], b[1], b[2], b[3]};
  return rotationAngle(da, db);
}

Slerp::Slerp(const double* a, const double* b) {
  normalizeOnOneHemisphere(a, b, a_, b_);
  theta_ = vectorAngle(a_, b_);
  nlerp_ = theta_ < kSlerpNlerpAngle;
  if (!nlerp_) {
    double s = 0, c = 0;
    detail::sinCosQuarterTurn(theta_, &s, &c);
    inv_sin_ = 1.0 / s;
    cot_ = c * inv_sin_;
  }
}

void Slerp::at(double u, double* out) const {
  if (nlerp_) {
    for (int i = 0; i < 4; ++i) out[i] = a_[i] + u * (b_[i] - a_[i]);
  } else {
    // sin((1 - u) theta) / sin(theta) = cos(u theta) - cot(theta) sin(u theta): one
    // sine and cosine of the same angle (theta <= pi / 2: the keys share a hemisphere).
    double s = 0, c = 0;
    detail::sinCosQuarterTurn(u * theta_, &s, &c);
    const double wa = c - cot_ * s;
    const double wb = s * inv_sin_;
    for (int i = 0; i < 4; ++i) out[i] = wa * a_[i] + wb * b_[i];
  }
  normalize4(out);
}

void slerp(const double* a, const double* b, double u, double* out) { Slerp(a, b).at(u, out); }

}  // namespace animopt
