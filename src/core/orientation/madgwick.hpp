#pragma once
// Madgwick's gradient-descent orientation filter, IMU version (gyro + accelerometer; thesis §3.4,
// ref. [38], and the report ref. [34]). Per sample the gyro rate is integrated and the estimate
// is pulled, at a fixed angular rate β, down the normalised gradient of the vector-matching cost
// f(q) = q* ⊗ (0, e_z) ⊗ q − a/|a| (ref. [38] eq. 25-26 with the earth reference d = e_z, since
// the accelerometer reads +g up at rest):
//     q⁻ = q_{k-1} ⊗ exp(½ (0, ω_k) dt),   q_k = normalise( q⁻ − w · β · ∇f(q⁻)/|∇f(q⁻)| · dt ).
// The gradient is taken at the gyro prediction q⁻, at t_k like a_k (ref. [38] takes it at
// q_{k-1}, one sample old, which matters at fast rotations). The gyro part is the exact step
// (orientation_integration.hpp), so β = 0 or w = 0 reproduce integrate_exact; w is the adaptive
// accelerometer weight (accel_aiding.hpp, refs. [39], [40]).
// One parameter: β ≈ √(3/4)·ω̃ for a gyro error ω̃ (ref. [38] eq. 50); the filter has no bias
// state, so it cannot remove a gyro bias, only bound the tilt error it causes (about ω_b/β).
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

struct MadgwickSettings {
  double beta = 0.033;  // rad/s; ref. [38] used 0.033 for the IMU case
  // Small errors are corrected slowly (mahony.hpp, "Small errors"): below a gradient norm of
  // small_gradient (|∇f| ≈ 2 sin of the tilt error, so about 2°) the step shrinks with
  // (|∇f|/small_gradient)². Madgwick's fixed-length step would otherwise keep the estimate
  // jittering by β·dt per sample about the accelerometer's up, and correct in a second the error a
  // movement left: both show in 5-s windows of the relative orientation.
  double small_gradient = 2.0 * std::sin(deg_to_rad(2.0));
  AccelWeightSettings accel;
};

struct MadgwickState {
  Quat q = Quat::Identity();
  MotionGateState gate;  // accel_aiding.hpp
};

// The equations above, step by step: q⁻ from the gyro, the gradient ∇f = J^T f of ref. [38]
// eq. 25-26 at q⁻, a step of w·β·dt down its direction, renormalised.
inline void madgwick_step(const MadgwickSettings& s, MadgwickState& st, const Vec3& gyro,
                          const Vec3& accel, double dt) {
  Quat r = st.q * rotation_step(gyro, dt);  // q⁻ = q_{k-1} ⊗ exp(½ (0, ω_k) dt)
  const double a_norm = accel.norm();
  const double gate = motion_gate(s.accel, st.gate, gyro, accel, dt);
  const double w = gate > 0.0 && a_norm > 0.0 ? accel_weight(s.accel, a_norm) : 0.0;
  if (w > 0.0 && s.beta > 0.0) {
    const Vec3 v = accel / a_norm;
    const Vec3 f = up_in_sensor(r) - v;  // f(q⁻) = q⁻* ⊗ (0, e_z) ⊗ q⁻ − a/|a|
    const double q0 = r.w(), q1 = r.x(), q2 = r.y(), q3 = r.z();
    const double g0 = -2.0 * q2 * f.x() + 2.0 * q1 * f.y();  // ∇f = J^T f
    const double g1 = 2.0 * q3 * f.x() + 2.0 * q0 * f.y() - 4.0 * q1 * f.z();
    const double g2 = -2.0 * q0 * f.x() + 2.0 * q3 * f.y() - 4.0 * q2 * f.z();
    const double g3 = 2.0 * q1 * f.x() + 2.0 * q2 * f.y();
    const double n2 = g0 * g0 + g1 * g1 + g2 * g2 + g3 * g3;
    // At the minimum the gradient vanishes and its direction is noise: no correction then.
    if (n2 > 1e-30) {
      // Small gradients are followed slowly (see small_gradient): a step of w·β·dt·|∇f|/sg²
      // instead of w·β·dt below |∇f| = sg.
      const double norm = std::sqrt(n2), sg = s.small_gradient;
      const double k = w * s.beta * dt * std::min(1.0 / norm, norm / (sg * sg));
      r = Quat(q0 - k * g0, q1 - k * g1, q2 - k * g2, q3 - k * g3);
    }
  }
  st.q = renormalize_near_unit(r);
}

}  // namespace forearm
