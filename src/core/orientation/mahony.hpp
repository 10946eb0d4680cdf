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
// the gyro step's series is evaluated with a short chain and overlapped with the product
// (rotate_by_step_estrin, orientation_integration.hpp), the gains' fade costs the chains nothing
// at full gain and one product below small_error, and the renormalisation knows the corrected
// quaternion's norm from its factors'. Equal to mahony_step_textbook up to rounding.
inline void mahony_step(const MahonySettings& s, MahonyState& st, const Vec3& gyro,
                        const Vec3& accel, double dt) {
  // --- From the sample alone: u = (2w/|a|) a, so that e = u × v̂/2. A weight of zero (also for
  // |a| = 0 or a non-finite a) gives u = 0 and e = 0: no correction and nothing integrated. ---
  const double a2 = accel.squaredNorm();
  const double a_norm = std::sqrt(a2), inv_a = a_norm * (1.0 / a2);  // the √ and ÷ side by side
  const double w = aiding_weight(s.accel, st.gate, gyro, accel, a_norm, dt);
  const bool use = w > 0.0;
  const double wa = 2.0 * w * inv_a;
  const double ux = use ? wa * accel.x() : 0.0, uy = use ? wa * accel.y() : 0.0,
               uz = use ? wa * accel.z() : 0.0;
  const double kid_small = s.ki_small * dt;

  // --- The chains: predict with the gyro, compare a_k with the prediction at t_k, correct. ---
  // The bias as three numbers, not a copied Vec3 (which the compiler moves through the stack,
  // a store and a load on the chain).
  const double bx = st.bias_rad_s.x(), by = st.bias_rad_s.y(), bz = st.bias_rad_s.z();
  const Quat pq = rotate_by_step_estrin(st.q, gyro.x() - bx, gyro.y() - by, gyro.z() - bz, dt);
  const double pw = pq.w(), px = pq.x(), py = pq.y(), pz = pq.z();
  // v̂/2 = up_in_sensor(q⁻)/2 (accel_aiding.hpp; halving is exact and saves a product on the
  // chains), e = u × v̂/2.
  const double vx = px * pz - pw * py, vy = py * pz + pw * px, vz = 0.5 - (px * px + py * py);
  const double ex = uy * vz - uz * vy, ey = uz * vx - ux * vz, ez = ux * vy - uy * vx;
  const double e2 = (ex * ex + ey * ey) + ez * ez;
  // Below small_error the gains fade (k_small + (k − k_small) · |e|²/small_error², the
  // textbook's fade with its factors taken together); at and above it they are the full k_I, k_P.
  // A branch, not a minimum: the error stays on one side for many samples (small at rest, large
  // after a start or a break), and the full-gain side then needs no product after |e|².
  const bool fading = e2 < s.small_error * s.small_error;
  if (e2 <= s.integral_error_limit * s.integral_error_limit) {
    Vec3 nb;
    if (fading) {
      const double kid_slope = (s.ki - s.ki_small) * dt / (s.small_error * s.small_error);
      nb = Vec3((bx - kid_small * ex) - (kid_slope * ex) * e2,
                (by - kid_small * ey) - (kid_slope * ey) * e2,
                (bz - kid_small * ez) - (kid_slope * ez) * e2);
    } else {
      const double kid = s.ki * dt;
      nb = Vec3(bx - kid * ex, by - kid * ey, bz - kid * ez);
    }
    // The clamp (anti-windup) rarely acts: testing first keeps it off the chain. (With e = 0 the
    // bias is unchanged, as it stays inside the clamp once there.)
    if (nb.cwiseAbs().maxCoeff() > s.max_bias_rad_s)
      nb = nb.cwiseMax(-s.max_bias_rad_s).cwiseMin(s.max_bias_rad_s);
    st.bias_rad_s = nb;
  }
  // The correction turns q by k_P·|e|·dt (≤ 0.005 rad at 100 Hz): the first-order step
  // q⁻ ⊗ (1, h), h = ½ k_P e dt, is exact to its square, far below the noise it corrects, and
  // needs no series. Written as q⁻ + k_h (q⁻ ⊗ (0, e)), the product waits for e only, not for
  // the gain; and |q⁻ ⊗ (1, h)|² = |q⁻|² (1 + k_h² |e|²), so the Newton factor of
  // renormalize_near_unit is known without waiting for the product.
  const double kh_small = 0.5 * s.kp_small * dt, kh_full = 0.5 * s.kp * dt;
  const double kh_slope = 0.5 * (s.kp - s.kp_small) * dt / (s.small_error * s.small_error);
  const double kh = fading ? kh_small + kh_slope * e2 : kh_full;
  const double x = fading ? kh * (kh * e2) : (kh_full * kh_full) * e2;  // k_h² |e|²
  const double mw = -((px * ex + py * ey) + pz * ez), mx = pw * ex + (py * ez - pz * ey),
               my = pw * ey + (pz * ex - px * ez), mz = pw * ez + (px * ey - py * ex);
  const double np = (pw * pw + px * px) + (py * py + pz * pz);
  const double n = np + np * x;
  const double f =
      std::fabs(n - 1.0) < 1e-3 ? (1.5 - 0.5 * np) - (0.5 * np) * x : 1.0 / std::sqrt(n);
  st.q = Quat(f * (pw + kh * mw), f * (px + kh * mx), f * (py + kh * my), f * (pz + kh * mz));
}

}  // namespace forearm
