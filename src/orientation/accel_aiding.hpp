#pragma once
// What the accelerometer-aided filters (madgwick.hpp, mahony.hpp, orientation_ekf.hpp) share:
// the gravity direction an orientation predicts in S, the tilt an accelerometer reading implies,
// and the adaptive weight of a reading.
//
// The accelerometer measures specific force, +g on the up axis at rest (eq. 3.1), so at rest
// a_S = g · q_NS* ⊗ (0, e_z) ⊗ q_NS. It is a vertical reference only while the sensor does not
// accelerate; the systematic error of that assumption (thesis §3.4, refs. [33], [35]) is what
// the adaptive weight limits: like the adaptive EKFs of refs. [39], [40], which inflate the
// measurement covariance when the measured field's magnitude differs from the expected one, a
// reading whose |a| is far from g is ignored (weight 0), one close to g is used fully (weight 1),
// with a linear fade in between so that the estimate does not jump.

#include "common/quaternion.hpp"

#include <cmath>

namespace forearm {

struct AccelWeightSettings {
  double g = kStandardGravity;
  double full_within =
      0.03;  // | |a| − g | ≤ full_within·g: full weight (1.5 mg noise is far inside)
  double zero_beyond = 0.10;  // | |a| − g | ≥ zero_beyond·g: the reading is ignored
};

// Weight in [0, 1] of a reading of magnitude a_norm, as defined above: 1 within full_within·g
// of g, 0 from zero_beyond·g on, linear in between. Read this one first; accel_weight below is
// its fast form, equal to it exactly (test_filter_equivalence.cpp), and the one the filters use.
inline double accel_weight_textbook(const AccelWeightSettings& s, double a_norm) {
  const double e = std::fabs(a_norm - s.g);
  const double lo = s.full_within * s.g, hi = s.zero_beyond * s.g;
  if (e <= lo) return 1.0;
  if (e >= hi || !(hi > lo)) return 0.0;
  return (hi - e) / (hi - lo);
}

// The same weight without a branch on the reading (during motion the weight changes sample by
// sample, and a branch on it would be mispredicted): the fade clamped to [0, 1] is exactly 1 for
// e ≤ lo and 0 for e ≥ hi. A NaN reading gives NaN, which the filters read as "no weight" (w > 0 is
// false).
inline double accel_weight(const AccelWeightSettings& s, double a_norm) {
  const double e = std::fabs(a_norm - s.g);
  const double lo = s.full_within * s.g, hi = s.zero_beyond * s.g;
  if (!(hi > lo)) return e <= lo ? 1.0 : 0.0;  // a step instead of a fade (settings only)
  const double fade = (hi - e) / (hi - lo);
  const double at_least_0 = fade < 0.0 ? 0.0 : fade;
  return at_least_0 > 1.0 ? 1.0 : at_least_0;
}

// Up (N z) seen in S: q_NS* e_z, the third row of the rotation matrix of q_NS.
inline Vec3 up_in_sensor(const Quat& q) {
  return Vec3(2.0 * (q.x() * q.z() - q.w() * q.y()), 2.0 * (q.y() * q.z() + q.w() * q.x()),
              1.0 - 2.0 * (q.x() * q.x() + q.y() * q.y()));
}

// The orientation with the accelerometer's up and heading zero in the sense of the smallest
// rotation: q_NS maps the measured up direction a/|a| onto N z.
inline Quat tilt_from_accel(const Vec3& accel) {
  return Quat::FromTwoVectors(accel, Vec3::UnitZ()).normalized();
}

}  // namespace forearm
