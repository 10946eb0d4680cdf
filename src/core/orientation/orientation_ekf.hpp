#pragma once
// A multiplicative (error-state) extended Kalman filter for q_NS with a gyro-bias state, IMU
// version (thesis §3.4: the EKF of ref. [33] takes the angular rate as the input and the
// accelerometer as the measurement, with the bias in the state vector, where its observability
// is shown; the adaptive measurement noise of refs. [39], [40]).
//
// State: the nominal q̂ and b̂, and the covariance P of the 6-vector error x = (δθ, δb) with
// q = q̂ ⊗ exp(½ (0, δθ)) (the error in S, on the right like the body rate) and b = b̂ + δb.
// Per sample k (ω_k the rate, a_k the specific force, dt = t_k − t_{k-1}):
//   propagate  q̂ ← q̂ ⊗ exp(½ (0, ω_k − b̂) dt)   (integrate_exact)
//              δθ' = A δθ − dt δb − n_g,  δb' = δb + n_b,  A = exp(−[ω̂]× dt)
//              P ← F P Fᵀ + Q,  Q = diag(N_g² dt I, K_b² dt I)   (written out by blocks)
//   update     z = a_k, h = g v̂ with v̂ = q̂* ⊗ (0, e_z) ⊗ q̂ (up in S), H = [g [v̂]×, 0]
//              (from v = v̂ + v̂ × δθ), R = (N_a²/dt + σ_lin²) I / w², w the adaptive weight:
//              w = 0 skips the update (the reading is not a vertical reference).
//   inject     q̂ ← q̂ ⊗ exp(½ (0, δθ)), b̂ ← b̂ + δb; the reset Jacobian (I − ½[δθ]×) is
//              taken as I, its effect being second order in the small corrections.
// Heading: a gravity reference leaves the heading unobservable, and the start heading is a free
// choice anyway (§5.3.2). Its variance is therefore started small and held at heading_sigma_rad
// (a pseudo-measurement with zero innovation along the up axis, applied when it grows beyond):
// an EKF that lets it grow to radians takes spurious heading information from the accelerometer
// through the tiny coupling its linearisation leaves (a known inconsistency of EKF attitude
// estimators), which turned the relative heading by degrees at rest.
// Rests: the accelerometer update runs only where the motion gate (accel_aiding.hpp) sees a rest,
// and there each rate reading within zero_rate_sigma of its noise from b̂ is also a measurement of
// the bias (z = ω_k, H = [0, I], R = N_g²/dt: the zero-rate update), which pools every rest in the
// covariance; the test keeps the first, slow samples of a turn out.
// ekf_bias_measurement adds a direct measurement of the bias (a still interval's mean rate, from
// gyro_bias_estimator.hpp): H = [0, I], the zero-rate update of pedestrian navigation.
//
// Convention: q = q_NS, dq/dt = ½ q ⊗ (0, ω_S); sample k moves q_{k-1} to q_k
// (orientation_integration.hpp).

#include "orientation/accel_aiding.hpp"
#include "common/quaternion.hpp"

#include <Eigen/Core>

namespace forearm {

using Mat6 = Eigen::Matrix<double, 6, 6>;

struct EkfSettings {
  double gyro_noise_density = deg_to_rad(0.014);  // N_g, rad/√s (ARW; BMX055 datasheet)
  double bias_random_walk = deg_to_rad(2e-4);     // K_b, rad/s/√s: how fast the bias may wander
  double accel_noise_density = 150e-6 * kStandardGravity;  // N_a, m/s²/√Hz (VRW)
  // σ_lin, m/s²: the linear acceleration the gates miss, and what sets the EKF's tilt time
  // constant once P has settled (≈ σ_lin/(g N_g) √dt: about a minute for the BMX055): slow enough
  // that a 5-s window does not see the corrections (mahony.hpp, "Small errors").
  double linear_accel_sigma = 1.0;
  double initial_attitude_sigma_rad = 1.0;     // roll and pitch
  double heading_sigma_rad = deg_to_rad(0.1);  // see "Heading" above
  double initial_bias_sigma_rad_s = deg_to_rad(1.0);
  double zero_rate_sigma = 3.0;  // see "Rests" above; 0 turns the zero-rate update off
  AccelWeightSettings accel;
};

struct EkfState {
  Quat q = Quat::Identity();
  Vec3 bias_rad_s = Vec3::Zero();
  Mat6 P = Mat6::Zero();  // set by ekf_reset
  MotionGateState gate;   // accel_aiding.hpp
};

// Sets q, b̂ = 0 and the initial covariance of the settings.
void ekf_reset(const EkfSettings& settings, EkfState& state, const Quat& q = Quat::Identity());

// hold: the sample is known to be still (orientation_estimator.hpp, hold at rest): the attitude
// and its uncertainty do not move with the rate, which still serves the motion gate and the
// zero-rate update of the bias.
void ekf_step(const EkfSettings& settings, EkfState& state, const Vec3& gyro_rad_s,
              const Vec3& accel_m_s2, double dt, bool hold = false);

// A measurement of the bias itself: mean rate of a still interval and the variance of that mean
// per axis.
void ekf_bias_measurement(EkfState& state, const Vec3& mean_rate_rad_s, const Vec3& variance);

}  // namespace forearm
