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

#include "core/accel_aiding.hpp"
#include "core/quaternion.hpp"

#include <cmath>

namespace forearm {

struct MahonySettings {
  double kp = 0.5;                          // rad/s per unit of e (the sine of the tilt error)
  double ki = 0.02;                         // rad/s² per unit of e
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
};

void mahony_step(const MahonySettings& settings, MahonyState& state, const Vec3& gyro_rad_s,
                 const Vec3& accel_m_s2, double dt);

}  // namespace forearm
