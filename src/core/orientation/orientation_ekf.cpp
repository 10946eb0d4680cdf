#include "orientation/orientation_ekf.hpp"

#include "orientation/orientation_integration.hpp"

namespace forearm {

namespace {

Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

// The error-state injection shared by both updates.
void inject(EkfState& st, const Eigen::Matrix<double, 6, 1>& dx) {
  st.q = (st.q * rotation_step(dx.head<3>(), 1.0)).normalized();  // exp(½ (0, δθ))
  st.bias_rad_s += dx.tail<3>();
}

}  // namespace

// Caps the attitude variance along the up axis u (unit, in S) at sigma², conditioning P on a
// zero-innovation measurement of that component: the state does not move.
void cap_heading_variance(Mat6& P, const Vec3& u, double sigma) {
  Eigen::Matrix<double, 6, 1> h = Eigen::Matrix<double, 6, 1>::Zero();
  h.head<3>() = u;
  const Eigen::Matrix<double, 6, 1> Ph = P * h;
  const double p = h.dot(Ph), cap = sigma * sigma;
  if (!(p > cap)) return;
  const double r = p * cap / (p - cap);  // 1/p' = 1/p + 1/r  gives p' = cap
  P -= (Ph * Ph.transpose()) / (p + r);
}

namespace {

// The propagation by one sample's rate. The step rotation is computed once: it moves the nominal
// state and, transposed, the attitude error (A = exp(−[ω̂]× dt) = R(step)ᵀ).
void ekf_propagate(const EkfSettings& s, EkfState& st, const Vec3& gyro, double dt) {
  const Quat step = rotation_step(gyro - st.bias_rad_s, dt);
  st.q = (st.q * step).normalized();
  const Mat3 A = step.toRotationMatrix().transpose();
  const Mat3 Ptt = st.P.topLeftCorner<3, 3>(), Ptb = st.P.topRightCorner<3, 3>(),
             Pbb = st.P.bottomRightCorner<3, 3>();
  const Mat3 APtb = A * Ptb;
  Mat3 Ptt_new = A * Ptt * A.transpose() - dt * (APtb + APtb.transpose()) + (dt * dt) * Pbb;
  Ptt_new.diagonal().array() += s.gyro_noise_density * s.gyro_noise_density * dt;
  const Mat3 Ptb_new = APtb - dt * Pbb;
  st.P.topLeftCorner<3, 3>() = Ptt_new;
  st.P.topRightCorner<3, 3>() = Ptb_new;
  st.P.bottomLeftCorner<3, 3>() = Ptb_new.transpose();
  st.P.bottomRightCorner<3, 3>().diagonal().array() += s.bias_random_walk * s.bias_random_walk * dt;
}

// A bias measurement that leaves the attitude where it is (a Schmidt update with the attitude a
// consider state): held at rest the attitude must not move, while the correlation the filter
// knows would carry the bias innovation into it, an absolute correction that a 5-s window sees.
void ekf_bias_only_measurement(EkfState& st, const Vec3& mean_rate, const Vec3& variance) {
  Mat3 S = st.P.bottomRightCorner<3, 3>();
  S.diagonal() += variance;
  const Mat3 K = st.P.bottomRightCorner<3, 3>() * S.inverse();
  st.bias_rad_s += K * (mean_rate - st.bias_rad_s);
  const Mat3 keep = Mat3::Identity() - K;
  const Mat3 Ptb = st.P.topRightCorner<3, 3>() * keep.transpose();
  const Mat3 Pbb = keep * st.P.bottomRightCorner<3, 3>();
  st.P.topRightCorner<3, 3>() = Ptb;
  st.P.bottomLeftCorner<3, 3>() = Ptb.transpose();
  st.P.bottomRightCorner<3, 3>() = 0.5 * (Pbb + Pbb.transpose());
}

}  // namespace

void ekf_reset(const EkfSettings& s, EkfState& st, const Quat& q) {
  st.q = q.normalized();
  st.bias_rad_s.setZero();
  st.P.setZero();
  const Vec3 u = up_in_sensor(st.q);
  const double tilt2 = s.initial_attitude_sigma_rad * s.initial_attitude_sigma_rad;
  const double heading2 = s.heading_sigma_rad * s.heading_sigma_rad;
  st.P.topLeftCorner<3, 3>() =
      tilt2 * (Mat3::Identity() - u * u.transpose()) + heading2 * (u * u.transpose());
  st.P.bottomRightCorner<3, 3>().diagonal().setConstant(s.initial_bias_sigma_rad_s *
                                                        s.initial_bias_sigma_rad_s);
}

void ekf_step(const EkfSettings& s, EkfState& st, const Vec3& gyro, const Vec3& accel, double dt,
              bool hold) {
  // Propagation; held, only the bias may wander.
  if (hold) {
    st.P.bottomRightCorner<3, 3>().diagonal().array() +=
        s.bias_random_walk * s.bias_random_walk * dt;
  } else {
    ekf_propagate(s, st, gyro, dt);
  }
  cap_heading_variance(st.P, up_in_sensor(st.q), s.heading_sigma_rad);

  // Accelerometer update with the adaptive weight.
  const double a_norm = accel.norm();
  const double gate = motion_gate(s.accel, st.gate, gyro - st.bias_rad_s, accel, dt);
  const double w = a_norm > 0.0 ? gate * accel_weight(s.accel, a_norm) : 0.0;
  // Still: the rate reading is a measurement of the bias (zero-rate update), noise N_g²/dt, if
  // it is within zero_rate_sigma of its noise from the estimate (not the start of a turn).
  const double v = s.gyro_noise_density * s.gyro_noise_density / dt;
  if (gate > 0.0 && s.zero_rate_sigma > 0.0 &&
      (gyro - st.bias_rad_s).squaredNorm() <= 3.0 * s.zero_rate_sigma * s.zero_rate_sigma * v) {
    if (hold) {
      ekf_bias_only_measurement(st, gyro, Vec3::Constant(v));
    } else {
      ekf_bias_measurement(st, gyro, Vec3::Constant(v));
    }
  }
  if (w <= 0.0) return;
  const Vec3 up = up_in_sensor(st.q);
  const Mat3 H = s.accel.g * skew(up);
  const double r_var = (s.accel_noise_density * s.accel_noise_density / dt +
                        s.linear_accel_sigma * s.linear_accel_sigma) /
                       (w * w);
  const Eigen::Matrix<double, 6, 3> PHt = st.P.leftCols<3>() * H.transpose();
  Mat3 S = H * PHt.topRows<3>();
  S.diagonal().array() += r_var;
  const Eigen::Matrix<double, 6, 3> K = PHt * S.inverse();
  const Vec3 y = accel - s.accel.g * up;
  inject(st, K * y);
  st.P -= K * PHt.transpose();
  st.P = 0.5 * (st.P + st.P.transpose()).eval();
}

void ekf_bias_measurement(EkfState& st, const Vec3& mean_rate, const Vec3& variance) {
  const Eigen::Matrix<double, 6, 3> PHt = st.P.rightCols<3>();
  Mat3 S = st.P.bottomRightCorner<3, 3>();
  S.diagonal() += variance;
  const Eigen::Matrix<double, 6, 3> K = PHt * S.inverse();
  inject(st, K * (mean_rate - st.bias_rad_s));
  st.P -= K * PHt.transpose();
  st.P = 0.5 * (st.P + st.P.transpose()).eval();
}

}  // namespace forearm
