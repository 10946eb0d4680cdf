#include "orientation/orientation_estimator.hpp"

namespace forearm {

void set_orientation(const OrientationEstimatorSettings& s, OrientationEstimatorState& st,
                     const Quat& q) {
  st.q = q.normalized();
  st.madgwick.q = st.q;
  st.mahony.q = st.q;
  // Only the attitude is new: what the EKF knows of the bias stays.
  const Vec3 bias = st.ekf.bias_rad_s;
  const Mat3 Pbb = st.ekf.P.bottomRightCorner<3, 3>();
  ekf_reset(s.ekf, st.ekf, st.q);
  if (st.started) {
    st.ekf.bias_rad_s = bias;
    st.ekf.P.bottomRightCorner<3, 3>() = Pbb;
  }
}

const Quat& orientation_restart(Filter kind, const OrientationEstimatorSettings& s,
                                OrientationEstimatorState& st, const ImuSample& sample) {
  const bool from_accel =
      is_aided(kind) && s.init_tilt_from_accel && sample.accel_m_s2.norm() > 0.0;
  if (!st.started) {
    set_orientation(s, st, from_accel ? tilt_from_accel(sample.accel_m_s2) : st.q);
    st.started = true;
  } else if (from_accel) {
    // After a break the attitude moved unseen: re-level by the smallest rotation that brings the
    // predicted up onto the measured one (the heading stays), with the EKF's tilt uncertainty
    // back at its start value, rather than let the filters pull the tilt over slowly while the
    // relative orientation the control sees turns with it.
    set_orientation(s, st, st.q * Quat::FromTwoVectors(sample.accel_m_s2, up_in_sensor(st.q)));
  }
  gyro_bias_break(st.bias);
  st.still = false;
  st.bias_rad_s = gyro_bias(s.bias, st.bias, sample.temperature_c);
  return st.q;
}

const Quat& orientation_step(Filter kind, const OrientationEstimatorSettings& s,
                             OrientationEstimatorState& st, const ImuSample& sample, double dt) {
  if (!st.started) orientation_restart(kind, s, st, sample);
  const GyroBiasUpdate u = gyro_bias_step(s.bias, st.bias, sample.gyro_rad_s, sample.accel_m_s2,
                                          sample.temperature_c, dt);
  st.still = st.bias.stillness.still;
  const Vec3 b = gyro_bias(s.bias, st.bias, sample.temperature_c);
  Vec3 gyro = sample.gyro_rad_s - b;
  st.held = false;
  if (s.hold_at_rest && s.bias.enabled && st.bias.stillness.still) {
    const Vec3& floor = gyro_noise_floor(st.bias);
    st.held = floor.minCoeff() > 0.0 &&
              gyro.cwiseAbs2().cwiseQuotient(floor).sum() <= s.hold_sigma * s.hold_sigma;
  }
  if (st.held) gyro.setZero();
  switch (kind) {
    case Filter::kEuler:
      st.q = integrate_euler(st.q, gyro, dt);
      st.bias_rad_s = b;
      break;
    case Filter::kExact:
      st.q = integrate_exact(st.q, gyro, dt);
      st.bias_rad_s = b;
      break;
    case Filter::kMadgwick:
      madgwick_step(s.madgwick, st.madgwick, gyro, sample.accel_m_s2, dt);
      st.q = st.madgwick.q;
      st.bias_rad_s = b;
      break;
    case Filter::kMahony:
      // Held, its own bias b̂ still turns it (ω − b̂ = −b̂): that is how its integral, which the
      // accelerometer error drives, learns b̂ back after a wrong start (held without it, its
      // tilt after a 45° start took longer to settle: test_orientation_filters).
      mahony_step(s.mahony, st.mahony, gyro, sample.accel_m_s2, dt);
      st.q = st.mahony.q;
      st.bias_rad_s = b + st.mahony.bias_rad_s;
      break;
    case Filter::kEkf: {
      // The EKF's bias state is the whole offset from the temperature model: it gets the rate
      // without the estimator's part, and each still block the estimator uses as a direct
      // measurement of that state, so both sources of bias information meet in one covariance.
      const Vec3 model = gyro_bias_model(s.bias, sample.temperature_c);
      // With its own zero-rate updates (orientation_ekf.hpp) the estimator's blocks would count
      // the same rest twice and make the bias state overconfident.
      if (u.used && !(s.ekf.zero_rate_sigma > 0.0))
        ekf_bias_measurement(st.ekf, u.mean_rad_s, u.variance);
      ekf_step(s.ekf, st.ekf, sample.gyro_rad_s - model, sample.accel_m_s2, dt, st.held);
      st.q = st.ekf.q;
      st.bias_rad_s = model + st.ekf.bias_rad_s;
      break;
    }
  }
  return st.q;
}

}  // namespace forearm
