#include "core/madgwick.hpp"

#include "core/orientation_integration.hpp"

#include <cmath>

namespace forearm {

void madgwick_step(const MadgwickSettings& s, MadgwickState& st, const Vec3& gyro, const Vec3& accel, double dt) {
  // The gyro prediction of q at t_k: the gradient is taken there, where a_k was measured. (Ref.
  // [38] takes both terms at q_{k-1}, which at a fast rotation compares the accelerometer with
  // an attitude one sample old: 7° at 700 °/s and 100 Hz.)
  Quat r = st.q * rotation_step(gyro, dt);
  const double a_norm = accel.norm();
  const double w = a_norm > 0.0 ? accel_weight(s.accel, a_norm) : 0.0;
  if (w > 0.0 && s.beta > 0.0) {
    // Gradient J^T f of ref. [38] eq. 25-26 (d = e_z), written out: f is the predicted up
    // direction in S minus the measured one, J its Jacobian with respect to (w, x, y, z).
    const Quat q = r;
    const Vec3 v = accel / a_norm;
    const Vec3 f = up_in_sensor(q) - v;
    const double q0 = q.w(), q1 = q.x(), q2 = q.y(), q3 = q.z();
    const double g0 = -2.0 * q2 * f.x() + 2.0 * q1 * f.y();
    const double g1 = 2.0 * q3 * f.x() + 2.0 * q0 * f.y() - 4.0 * q1 * f.z();
    const double g2 = -2.0 * q0 * f.x() + 2.0 * q3 * f.y() - 4.0 * q2 * f.z();
    const double g3 = 2.0 * q1 * f.x() + 2.0 * q2 * f.y();
    const double n2 = g0 * g0 + g1 * g1 + g2 * g2 + g3 * g3;
    // At the minimum the gradient vanishes and its direction is noise: no correction then.
    if (n2 > 1e-30) {
      const double k = w * s.beta * dt / std::sqrt(n2);
      r = Quat(r.w() - k * g0, r.x() - k * g1, r.y() - k * g2, r.z() - k * g3);
    }
  }
  // The correction moves q by β·dt ≈ 3e-4 in R⁴: a Newton step renormalises (no sqrt, no division).
  st.q = renormalize_near_unit(r);
}

}  // namespace forearm
