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
//
// |a| alone does not see most of a forearm's linear acceleration: a part a_⊥ across gravity
// changes |a| only by a_⊥²/(2g) (1 m/s² across: 0.5 % of g, inside the full-weight band) but
// tilts the measured up by a_⊥/g (5.8°). With the sensor 25 cm from the elbow, tangential and
// centripetal acceleration reach m/s² in every fast movement, and a filter that follows them
// turns the relative orientation by tenths of a degree within seconds, many times the gyro's
// own 5-s drift (the exact-integration floor; test_aided_drift.cpp runs the ungated filters
// against it). Hence the motion gate: the accelerometer counts only once the rate has stayed
// below still_rate_rad_s for still_hold_s.
// A person's point-to-point movements pass through zero rate only for an instant between
// submovements (where the angular acceleration, and with it the tangential part, is largest),
// while rests last a second or more: the hold separates the two, and in a rest the specific force
// is gravity (with tremor: plus its own small part). Movements are then integrated by the gyro
// alone, at the floor, and the tilt they leave is corrected in the next rest.

#include "common/quaternion.hpp"

#include <cmath>

namespace forearm {

struct AccelWeightSettings {
  double g = kStandardGravity;
  double full_within =
      0.03;  // | |a| − g | ≤ full_within·g: full weight (1.5 mg noise is far inside)
  double zero_beyond = 0.10;  // | |a| − g | ≥ zero_beyond·g: the reading is ignored
  // The motion gate (above); still_hold_s = 0 with infinite still_rate_rad_s and
  // still_accel_m_s2 turns it off. 0.1 rad/s (5.7 °/s) is far above a turn-on bias (≤ 0.5 °/s)
  // and tremor (≤ 2 °/s); 0.1 m/s² is 7 σ of the BMX055's 100-Hz noise per axis and twice the
  // hand tremor's linear acceleration.
  double still_rate_rad_s = 0.1;
  double still_accel_m_s2 = 0.1;
  double accel_mean_s = 0.1;
  double still_hold_s = 0.2;
};

// Weight in [0, 1] of a reading of magnitude a_norm, as defined above: 1 within full_within·g
// of g, 0 from zero_beyond·g on, linear in between. A NaN reading gives 0.
inline double accel_weight(const AccelWeightSettings& s, double a_norm) {
  const double e = std::fabs(a_norm - s.g);
  const double lo = s.full_within * s.g, hi = s.zero_beyond * s.g;
  if (e <= lo) return 1.0;
  if (!(e < hi) || !(hi > lo)) return 0.0;
  return (hi - e) / (hi - lo);
}

// The motion gate's state (one per filter; zero at the start).
struct MotionGateState {
  double quiet_s = 0.0;            // how long the sensor has been still
  Vec3 accel_mean = Vec3::Zero();  // the specific force's mean in this rest
};

// The motion gate: still means the rate at or below still_rate_rad_s and the reading within
// still_accel_m_s2 of the rest's running mean (time constant accel_mean_s; the first still
// sample starts it). The rate grows only with the square of the time from a movement's start
// while the angular (and the tangential) acceleration grows with the time itself, so the rate
// alone would let the first samples of each movement through; the reading's step from the rest's
// mean sees them at once. Returns 1 once still for still_hold_s, else 0.
inline double motion_gate(const AccelWeightSettings& s, MotionGateState& g, const Vec3& rate_rad_s,
                          const Vec3& accel, double dt) {
  const bool quiet = rate_rad_s.squaredNorm() <= s.still_rate_rad_s * s.still_rate_rad_s;
  if (!quiet) {
    g.quiet_s = 0.0;
    return 0.0;
  }
  if (g.quiet_s <= 0.0) {
    g.accel_mean = accel;
  } else if (!((accel - g.accel_mean).squaredNorm() <= s.still_accel_m_s2 * s.still_accel_m_s2)) {
    // A step: the sensor accelerates; a rest starts afresh from this reading. A non-finite
    // reading is a step too, so that it never becomes the rest's mean (which would then pass
    // every later reading as still).
    g.quiet_s = 0.0;
    g.accel_mean = accel;
    return 0.0;
  } else {
    g.accel_mean += (dt / (s.accel_mean_s + dt)) * (accel - g.accel_mean);
  }
  g.quiet_s += dt;
  return g.quiet_s >= s.still_hold_s ? 1.0 : 0.0;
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
