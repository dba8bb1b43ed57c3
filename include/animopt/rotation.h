// Quaternions and continuous axis-angle curves.
//
// Quaternions are x, y, z, w (glTF order). Axis-angle points are 4 floats:
// axis x, y, z (unit length) and angle (radians, signed, may leave [0, pi]).
#pragma once

#include <cstddef>

#include "animopt/export.h"

namespace animopt {

// pi, the one definition for the library and its callers (degrees = radians * 180 / kPi).
constexpr double kPi = 3.14159265358979323846;

// Negates q[k] where dot(q[k], q[k-1]) < 0 so that neighbours lie on the same
// hemisphere (the double cover q ~ -q). In place; count quaternions of 4 floats.
ANIMOPT_API void alignQuaternionSigns(float* quaternions, size_t count);

// Converts count quaternions (4 floats each, any length > 0; normalized here) into a
// continuous axis-angle curve (4 floats each) in out_axis_angle. Signs are aligned
// first (as alignQuaternionSigns, without changing the input); where the angle is
// near 0 the axis of the nearest non-degenerate neighbour is carried over; the
// axis keeps its direction from key to key (axis and angle negated together), so
// there is no jump near 0 or 180 degrees. A curve that never leaves the identity
// gets the axis (1, 0, 0).
ANIMOPT_API void quaternionsToAxisAngle(const float* quaternions, size_t count, float* out_axis_angle);

// axis-angle (4 floats) to a unit quaternion (4 floats x, y, z, w).
ANIMOPT_API void axisAngleToQuaternion(const float* axis_angle, float* out_quaternion);

// The rotation angle between two quaternions, 2*acos(|dot|) after normalizing
// both, in radians in [0, pi]. Computed in double precision.
ANIMOPT_API double rotationAngle(const float* a, const float* b);
ANIMOPT_API double rotationAngle(const double* a, const double* b);

// glTF LINEAR rotation: slerp along the short path from a to b at u in [0, 1];
// out is normalized. Inputs need not be unit length.
ANIMOPT_API void slerp(const double* a, const double* b, double u, double* out);

// slerp(a, b, u) at many u: the part that depends on a and b alone (normalizing,
// the angle, 1 / sin) done once. slerp() is this, so both give the same bits.
class ANIMOPT_API Slerp {
 public:
  Slerp() = default;  // the identity at every u
  Slerp(const double* a, const double* b);
  void at(double u, double* out) const;

 private:
  double a_[4] = {0, 0, 0, 1}, b_[4] = {0, 0, 0, 1};
  double theta_ = 0.0, inv_sin_ = 0.0, cot_ = 0.0;
  bool nlerp_ = true;
};

}  // namespace animopt
