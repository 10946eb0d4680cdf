#pragma once
// The Madgwick and Mahony steps as first written (commit 09119d7), straight from their equations
// with Eigen expressions: the reference the optimised steps of src/core must match to rounding
// (test/orientation/test_filter_equivalence.cpp), and the "before" of the throughput benchmark
// (bench/bench_filters.cpp). Not used by the product.

#include "orientation/madgwick.hpp"
#include "orientation/mahony.hpp"
#include "orientation/orientation_integration.hpp"

#include <cmath>

namespace forearm::test {

// accel_weight with its original branches.
inline double textbook_accel_weight(const AccelWeightSettings& s, double a_norm) {
  const double e = std::fabs(a_norm - s.g);
  const double lo = s.full_within * s.g, hi = s.zero_beyond * s.g;
  if (e <= lo) return 1.0;
  if (e >= hi || !(hi > lo)) return 0.0;
  return (hi - e) / (hi - lo);
}

// Madgwick (ref. [38] eq. 25-26, gradient at the gyro prediction), madgwick.hpp.
inline void textbook_madgwick_step(const MadgwickSettings& s, MadgwickState& st, const Vec3& gyro,
                                   const Vec3& accel, double dt) {
  Quat r = st.q * rotation_step(gyro, dt);
  const double a_norm = accel.norm();
  const double w = a_norm > 0.0 ? textbook_accel_weight(s.accel, a_norm) : 0.0;
  if (w > 0.0 && s.beta > 0.0) {
    const Quat q = r;
    const Vec3 v = accel / a_norm;
    const Vec3 f = up_in_sensor(q) - v;
    const double q0 = q.w(), q1 = q.x(), q2 = q.y(), q3 = q.z();
    const double g0 = -2.0 * q2 * f.x() + 2.0 * q1 * f.y();
    const double g1 = 2.0 * q3 * f.x() + 2.0 * q0 * f.y() - 4.0 * q1 * f.z();
    const double g2 = -2.0 * q0 * f.x() + 2.0 * q3 * f.y() - 4.0 * q2 * f.z();
    const double g3 = 2.0 * q1 * f.x() + 2.0 * q2 * f.y();
    const double n2 = g0 * g0 + g1 * g1 + g2 * g2 + g3 * g3;
    if (n2 > 1e-30) {
      const double k = w * s.beta * dt / std::sqrt(n2);
      r = Quat(r.w() - k * g0, r.x() - k * g1, r.y() - k * g2, r.z() - k * g3);
    }
  }
  st.q = renormalize_near_unit(r);
}

// Mahony (ref. [41] eq. 32, error at the gyro prediction), mahony.hpp.
inline void textbook_mahony_step(const MahonySettings& s, MahonyState& st, const Vec3& gyro,
                                 const Vec3& accel, double dt) {
  const Quat predicted = st.q * rotation_step(gyro - st.bias_rad_s, dt);
  const double a_norm = accel.norm();
  const double w = a_norm > 0.0 ? textbook_accel_weight(s.accel, a_norm) : 0.0;
  if (w <= 0.0) {
    st.q = renormalize_near_unit(predicted);
    return;
  }
  const Vec3 e = (w / a_norm) * accel.cross(up_in_sensor(predicted));
  if (e.squaredNorm() <= s.integral_error_limit * s.integral_error_limit) {
    st.bias_rad_s =
        (st.bias_rad_s - s.ki * dt * e).cwiseMax(-s.max_bias_rad_s).cwiseMin(s.max_bias_rad_s);
  }
  const Vec3 h = (0.5 * s.kp * dt) * e;
  st.q = renormalize_near_unit(predicted * Quat(1.0, h.x(), h.y(), h.z()));
}

}  // namespace forearm::test
