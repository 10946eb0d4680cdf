#include "core/mahony.hpp"

#include "core/orientation_integration.hpp"

namespace forearm {

void mahony_step(const MahonySettings& s, MahonyState& st, const Vec3& gyro, const Vec3& accel, double dt) {
  // Predict with the gyro, then compare a_k with the prediction at t_k (not with q_{k-1}, which
  // at a fast rotation is a sample old), then correct.
  const Quat predicted = st.q * rotation_step(gyro - st.bias_rad_s, dt);
  const double a_norm = accel.norm();
  const double w = a_norm > 0.0 ? accel_weight(s.accel, a_norm) : 0.0;
  if (w <= 0.0) {
    st.q = renormalize_near_unit(predicted);
    return;
  }
  const Vec3 e = (w / a_norm) * accel.cross(up_in_sensor(predicted));
  if (e.squaredNorm() <= s.integral_error_limit * s.integral_error_limit) {
    st.bias_rad_s = (st.bias_rad_s - s.ki * dt * e).cwiseMax(-s.max_bias_rad_s).cwiseMin(s.max_bias_rad_s);
  }
  // The correction turns q by k_P·|e|·dt (≤ 0.005 rad at 100 Hz): the first-order step
  // q⁻ ⊗ (1, ½ k_P e dt) is exact to its square, far below the noise it corrects, and needs no
  // trigonometric series; then a Newton renormalisation.
  const Vec3 h = (0.5 * s.kp * dt) * e;
  st.q = renormalize_near_unit(predicted * Quat(1.0, h.x(), h.y(), h.z()));
}

}  // namespace forearm
