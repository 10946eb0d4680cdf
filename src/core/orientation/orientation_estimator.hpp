#pragma once
// The one selection point of the orientation estimate: the tracker names an Filter ("euler",
// "exact", "madgwick", "mahony", "ekf") and steps this per sample; the offline replay, the tests
// and the drift benchmark step the same code.
//
// Per sample, in this order:
//  1. the stillness-based gyro bias estimator (gyro_bias_estimator.hpp) sees the raw sample;
//  2. the rate with the estimated bias removed drives the chosen integrator or filter:
//     euler / exact: gyro only (orientation_integration.hpp, eq. 5.13-5.14 and 3.9-3.12);
//     madgwick: gradient descent with the accelerometer (madgwick.hpp, ref. [38]);
//     mahony: complementary filter whose integral term learns what bias is left (mahony.hpp, [41]);
//     ekf: gets the rate without the estimator's bias; its own bias state learns the bias from the
//          accelerometer and from zero-rate updates in the rests (orientation_ekf.hpp, ref. [33]);
//          with those off, every still block the estimator uses is a direct measurement of it.
// The bias reported is the total that was removed: the estimator's plus the filter's own.
//
// Start and breaks: orientation_restart is called for a sample that is not integrated (the first
// one, or after a gap the tracker will not bridge); the aided filters then take roll and pitch
// from the accelerometer (init_tilt_from_accel: on the first sample absolutely, after a gap by
// re-levelling the estimate, its heading kept), the gyro-only ones keep q(t0) = identity (thesis
// §5.3.2: the start orientation is irrelevant for relative control) and bridge nothing.
//
// Convention: q = q_NS, dq/dt = ½ q ⊗ (0, ω_S); sample k moves q_{k-1} to q_k with
// dt = t_k − t_{k-1} (orientation_integration.hpp).

#include "orientation/gyro_bias_estimator.hpp"
#include "common/imu_sample.hpp"
#include "orientation/madgwick.hpp"
#include "orientation/mahony.hpp"
#include "orientation/orientation_ekf.hpp"
#include "orientation/orientation_integration.hpp"

namespace forearm {

// Hold at rest: while the bias estimator's last block was still (and agreed with its estimate)
// and this sample's rate, with the bias removed, is within hold_sigma of the per-sample noise
// floor (Σ ω_i²/σ_i² ≤ hold_sigma², a false alarm on 0.1 % of still samples at 4), the sample
// moves nothing: the filters step with the estimator's bias as the whole rate (the aided ones
// still correct from the accelerometer, the EKF's bias still takes the reading, Mahony's own bias
// term still turns it). The truth of a rest is that nothing turns, and integrating its noise is
// what a 5-s window would see; no estimate of the bias alone reaches the strict floor, since the
// flicker bias moves within seconds (bench_bias prints both). A movement is lost only while its
// rate is below the test (its first tens of ms; 0.6 °/s with the BMX055's noise: well under
// 0.01°).
struct OrientationEstimatorSettings {
  GyroBiasSettings bias;
  MadgwickSettings madgwick;
  MahonySettings mahony;
  EkfSettings ekf;
  bool init_tilt_from_accel = true;  // aided filters only
  bool hold_at_rest = true;
  double hold_sigma = 4.0;
};

struct OrientationEstimatorState {
  Quat q = Quat::Identity();  // the estimate after the last sample
  GyroBiasState bias;
  MadgwickState madgwick;
  MahonyState mahony;
  EkfState ekf;
  bool started = false;
  bool still = false;              // the bias estimator's last decision
  bool held = false;               // the last sample was held (hold at rest)
  Vec3 bias_rad_s = Vec3::Zero();  // total bias removed from the last sample
};

inline bool is_aided(Filter kind) {
  return kind == Filter::kMadgwick || kind == Filter::kMahony || kind == Filter::kEkf;
}

// Sample k with dt = t_k − t_{k-1} > 0; returns q_k.
const Quat& orientation_step(Filter kind, const OrientationEstimatorSettings& settings,
                             OrientationEstimatorState& state, const ImuSample& sample, double dt);

// A sample that is not integrated: the first, or the first after a break.
const Quat& orientation_restart(Filter kind, const OrientationEstimatorSettings& settings,
                                OrientationEstimatorState& state, const ImuSample& sample);

// Sets the orientation of every filter (tests: a deliberately wrong start); the EKF's attitude
// covariance returns to its initial value.
void set_orientation(const OrientationEstimatorSettings& settings, OrientationEstimatorState& state,
                     const Quat& q);

}  // namespace forearm
