#pragma once
// Madgwick's gradient-descent orientation filter, IMU version (gyro + accelerometer; thesis §3.4,
// ref. [38], and the report ref. [34]). Per sample the gyro rate is integrated and the estimate
// is pulled, at a fixed angular rate β, down the normalised gradient of the vector-matching cost
// f(q) = q* ⊗ (0, e_z) ⊗ q − a/|a| (ref. [38] eq. 25-26 with the earth reference d = e_z, since
// the accelerometer reads +g up at rest):
//     q⁻ = q_{k-1} ⊗ exp(½ (0, ω_k) dt),   q_k = normalise( q⁻ − w · β · ∇f(q⁻)/|∇f(q⁻)| · dt ).
// The gradient is taken at the gyro prediction q⁻, at t_k like a_k (ref. [38] takes it at
// q_{k-1}, one sample old, which matters at fast rotations). The gyro part is the exact step (orientation_integration.hpp), so β = 0 or w = 0 reproduce
// integrate_exact; w is the adaptive accelerometer weight (accel_aiding.hpp, refs. [39], [40]).
// One parameter: β ≈ √(3/4)·ω̃ for a gyro error ω̃ (ref. [38] eq. 50); the filter has no bias
// state, so it cannot remove a gyro bias, only bound the tilt error it causes (about ω_b/β).
//
// Convention: q = q_NS, dq/dt = ½ q ⊗ (0, ω_S); sample k moves q_{k-1} to q_k with
// dt = t_k − t_{k-1} (orientation_integration.hpp).

#include "core/accel_aiding.hpp"
#include "core/quaternion.hpp"

namespace forearm {

struct MadgwickSettings {
  double beta = 0.033;  // rad/s; ref. [38] used 0.033 for the IMU case
  AccelWeightSettings accel;
};

struct MadgwickState {
  Quat q = Quat::Identity();
};

void madgwick_step(const MadgwickSettings& settings, MadgwickState& state, const Vec3& gyro_rad_s,
                   const Vec3& accel_m_s2, double dt);

}  // namespace forearm
