#pragma once
// Mahony's explicit complementary filter on SO(3) with integral bias feedback, IMU version
// (thesis §3.4, ref. [41] eq. 32 / "explicit complementary filter with bias correction"):
//     q⁻  = q_{k-1} ⊗ exp(½ (0, ω_k − b̂_{k-1}) dt)   (gyro prediction at t_k, exact step)
//     e   = w · (v × v̂),   v = a_k/|a_k| measured up, v̂ = q⁻* ⊗ (0, e_z) ⊗ q⁻ predicted up (in S)
//     b̂_k = b̂_{k-1} − k_I · e · dt                  (integral feedback: the bias estimate)
//     q_k = q⁻ ⊗ (1, ½ k_P e dt), renormalised (first order in the small correction)
// Ref. [41] integrates ω − b̂ + k_P e in one step with e from q_{k-1}; comparing a_k with the
// prediction at its own time t_k instead matters at fast rotations (7° per sample at 700 °/s).
// The correction k_P e turns the estimate so that v̂ moves towards v (d v̂/dt = −δω × v̂), and
// the integral of the error converges to the gyro bias; with a gravity reference only, the bias
// about the current up axis is not observable while the sensor keeps its attitude (ref. [33]),
// so it is learnt only as the orientation changes. w is the adaptive accelerometer weight
// (accel_aiding.hpp): a reading far from g neither corrects the attitude nor the bias.
// Loop: ω_n = √k_I, ζ = k_P / (2√k_I); the defaults give a tilt time constant of 1/k_P = 2 s and
// a bias time constant of about k_P/k_I = 25 s.
//
// Convention: q = q_NS, dq/dt = ½ q ⊗ (0, ω_S); sample k moves q_{k-1} to q_k with
// dt = t_k − t_{k-1} (orientation_integration.hpp).
//
// The step in two forms: mahony_step_textbook, the equations above as written (read this one
// first), and mahony_step, the fast form the tracker runs, equal to it up to rounding
// (test_filter_equivalence.cpp; bench_filters times both).

#include "common/quaternion.hpp"
#include "orientation/accel_aiding.hpp"
#include "orientation/orientation_integration.hpp"

#include <algorithm>
#include <cmath>

namespace forearm {

struct MahonySettings {
  double kp = 0.5;   // rad/s per unit of e (the sine of the tilt error)
  double ki = 0.02;  // rad/s² per unit of e
  // Small errors are corrected slowly (issue 16): a correction moves the estimate by the error
  // it had accumulated before, and a 5-s window of the relative orientation sees whatever part
  // of that falls inside it. The gains fade from kp, ki at |e| ≥ small_error down to kp_small,
  // ki_small at e = 0, with (|e|/small_error)²: a wrong start or a break still converges at the
  // full gains, the noise-sized errors of normal use (≈ 0.1°) see time constants of minutes.
  double kp_small = 0.03, ki_small = 2e-4;  // ζ ≈ 1
  double small_error = std::sin(deg_to_rad(2.0));
  double max_bias_rad_s = deg_to_rad(5.0);  // the integral is clamped here (anti-windup)
  // The integral acts only while |e| (the sine of the tilt error) is below this: a large error is
  // a wrong start or a disturbance, whose integral would wind up into a false bias (a 45° start
  // would leave some 2 °/s that then takes minutes to decay), while a real bias b leaves only
  // |e| ≈ b/k_P (0.6° for 5 °/s).
  double integral_error_limit = std::sin(deg_to_rad(5.0));
  AccelWeightSettings accel;
};

struct MahonyState {
  Quat q = Quat::Identity();
  Vec3 bias_rad_s = Vec3::Zero();  // b̂: subtracted from the rate the filter is given
  MotionGateState gate;            // accel_aiding.hpp
};

// The equations above, line by line with Eigen expressions.
inline void mahony_step_textbook(const MahonySettings& s, MahonyState& st, const Vec3& gyro,
                                 const Vec3& accel, double dt) {
  const Quat predicted = st.q * rotation_step(gyro - st.bias_rad_s, dt);  // q⁻
  const double a_norm = accel.norm();
  const double gate = motion_gate(s.accel, st.gate, gyro, accel, dt);
  const double w = a_norm > 0.0 ? gate * accel_weight_textbook(s.accel, a_norm) : 0.0;
  if (w <= 0.0) {
    st.q = renormalize_near_unit(predicted);
    return;
  }
  const Vec3 e = (w / a_norm) * accel.cross(up_in_sensor(predicted));  // w · (v × v̂)
  const double fade = std::min(1.0, e.squaredNorm() / (s.small_error * s.small_error));
  const double kp = s.kp_small + (s.kp - s.kp_small) * fade;
  const double ki = s.ki_small + (s.ki - s.ki_small) * fade;
  if (e.squaredNorm() <= s.integral_error_limit * s.integral_error_limit) {
    st.bias_rad_s =
        (st.bias_rad_s - ki * dt * e).cwiseMax(-s.max_bias_rad_s).cwiseMin(s.max_bias_rad_s);
  }
  const Vec3 h = (0.5 * kp * dt) * e;
  st.q = renormalize_near_unit(predicted * Quat(1.0, h.x(), h.y(), h.z()));
}

// The fast form: inline, and written for its two dependency chains from one sample to the next
// (q, and b̂ through the gyro step), not for the operation count: what depends only on the sample
// (|a|, the weighted measured up) runs ahead, the weight acts by selection rather than by a branch,
// the gyro step's series is evaluated with a short chain (rotation_step_estrin,
// orientation_integration.hpp), and the renormalisation knows the corrected quaternion's norm from
// its factors'. Equal to mahony_step_textbook up to rounding.
inline void mahony_step(const MahonySettings& s, MahonyState& st, const Vec3& gyro,
                        const Vec3& accel, double dt) {
  // --- From the sample alone: u = (w/|a|) a, so that e = u × v̂. A weight of zero (also for
  // |a| = 0 or a non-finite a) gives u = 0 and e = 0: no correction and nothing integrated. ---
  const double a_norm = accel.norm();
  const double w = motion_gate(s.accel, st.gate, gyro, accel, dt) * accel_weight(s.accel, a_norm);
  const bool use = w > 0.0;
  const double wa = w / a_norm;
  const double ux = use ? wa * accel.x() : 0.0, uy = use ? wa * accel.y() : 0.0,
               uz = use ? wa * accel.z() : 0.0;

  // --- The chains: predict with the gyro, compare a_k with the prediction at t_k, correct. ---
  const Vec3 b = st.bias_rad_s;
  const Quat d = rotation_step_estrin(gyro.x() - b.x(), gyro.y() - b.y(), gyro.z() - b.z(), dt);
  const double q0 = st.q.w(), q1 = st.q.x(), q2 = st.q.y(), q3 = st.q.z();
  const double pw = (q0 * d.w() - q1 * d.x()) - (q2 * d.y() + q3 * d.z());
  const double px = (q0 * d.x() + q1 * d.w()) + (q2 * d.z() - q3 * d.y());
  const double py = (q0 * d.y() + q2 * d.w()) + (q3 * d.x() - q1 * d.z());
  const double pz = (q0 * d.z() + q3 * d.w()) + (q1 * d.y() - q2 * d.x());
  // v̂ = up_in_sensor(q⁻) (accel_aiding.hpp), e = u × v̂.
  const double vx = 2.0 * (px * pz - pw * py), vy = 2.0 * (py * pz + pw * px),
               vz = 1.0 - 2.0 * (px * px + py * py);
  const double ex = uy * vz - uz * vy, ey = uz * vx - ux * vz, ez = ux * vy - uy * vx;
  const double e2 = (ex * ex + ey * ey) + ez * ez;
  const double ratio = e2 * (1.0 / (s.small_error * s.small_error));
  const double fade = ratio < 1.0 ? ratio : 1.0;
  if (e2 <= s.integral_error_limit * s.integral_error_limit) {
    const double kid = (s.ki_small + (s.ki - s.ki_small) * fade) * dt;
    Vec3 nb(b.x() - kid * ex, b.y() - kid * ey, b.z() - kid * ez);
    // The clamp (anti-windup) rarely acts: testing first keeps it off the chain. (With e = 0 the
    // bias is unchanged, as it stays inside the clamp once there.)
    if (nb.cwiseAbs().maxCoeff() > s.max_bias_rad_s)
      nb = nb.cwiseMax(-s.max_bias_rad_s).cwiseMin(s.max_bias_rad_s);
    st.bias_rad_s = nb;
  }
  // The correction turns q by k_P·|e|·dt (≤ 0.005 rad at 100 Hz): the first-order step
  // q⁻ ⊗ (1, ½ k_P e dt) is exact to its square, far below the noise it corrects, and needs no
  // series. |q⁻ ⊗ (1, h)|² = |q⁻|² (1 + |h|²), so the Newton factor of renormalize_near_unit is
  // known without waiting for the product.
  const double kh = 0.5 * (s.kp_small + (s.kp - s.kp_small) * fade) * dt;
  const double hx = kh * ex, hy = kh * ey, hz = kh * ez;
  const double n =
      ((pw * pw + px * px) + (py * py + pz * pz)) * (1.0 + ((hx * hx + hy * hy) + hz * hz));
  const double f = std::fabs(n - 1.0) < 1e-3 ? 0.5 * (3.0 - n) : 1.0 / std::sqrt(n);
  st.q =
      Quat(f * ((pw - px * hx) - (py * hy + pz * hz)), f * ((px + pw * hx) + (py * hz - pz * hy)),
           f * ((py + pw * hy) + (pz * hx - px * hz)), f * ((pz + pw * hz) + (px * hy - py * hx)));
}

}  // namespace forearm
