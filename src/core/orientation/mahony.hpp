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
// One form of the step, the equations above as written: a step costs some tens of nanoseconds
// against the tracker's 1-ms period at 1 kHz, so nothing is gained by scheduling it by hand.

#include "common/quaternion.hpp"
#include "orientation/accel_aiding.hpp"
#include "orientation/orientation_integration.hpp"

#include <algorithm>
#include <cmath>

namespace forearm {

struct MahonySettings {
  double kp = 0.5;   // rad/s per unit of e (the sine of the tilt error)
  double ki = 0.02;  // rad/s² per unit of e
  // Small errors are corrected slowly: a correction moves the estimate by the error it had
  // accumulated before, and a 5-s window of the relative orientation sees whatever part of that
  // falls inside it. The gains fade from kp, ki at |e| ≥ small_error down to kp_small, ki_small at
  // e = 0, with (|e|/small_error)²: a wrong start or a break still converges at the full gains, the
  // noise-sized errors of normal use (≈ 0.1°) see time constants of minutes.
  double kp_small = 0.03, ki_small = 2e-4;  // ζ ≈ 1
  double small_error = std::sin(deg_to_rad(2.0));
  double max_bias_rad_s = deg_to_rad(5.0);  // the integral is clamped here (anti-windup)
  // The integral acts only while |e| (the sine of the tilt error) is below this: a large error is
  // a wrong start or a disturbance, whose integral would wind up into a false bias (after a 45°
  // start, degrees per second that then take minutes to decay), while a real bias b leaves only
  // |e| ≈ b/k_P (0.6° for 5 °/s).
  double integral_error_limit = std::sin(deg_to_rad(5.0));
  AccelWeightSettings accel;
};

struct MahonyState {
  Quat q = Quat::Identity();
  Vec3 bias_rad_s = Vec3::Zero();  // b̂: subtracted from the rate the filter is given
  MotionGateState gate;            // accel_aiding.hpp
};

// The equations above, line by line.
inline void mahony_step(const MahonySettings& s, MahonyState& st, const Vec3& gyro,
                        const Vec3& accel, double dt) {
  const Quat predicted = st.q * rotation_step(gyro - st.bias_rad_s, dt);  // q⁻
  const double a_norm = accel.norm();
  const double gate = motion_gate(s.accel, st.gate, gyro, accel, dt);
  const double w = gate > 0.0 && a_norm > 0.0 ? accel_weight(s.accel, a_norm) : 0.0;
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

}  // namespace forearm
