#pragma once
// A simulated IMU strapped to a forearm that follows a motion script: exact kinematics plus
// optional white noise. Deterministic for a given seed. Pure: no bus, no clock; the acquire node
// asks for sample k and publishes it at its time.
//
// The sensor sits at the forearm's rotation centre, so it reads gravity only (no lever-arm
// acceleration): f_S = q_NS* ⊗ (0, 0, g) (eq. 3.1, +g up at rest).
//
// The gyro of sample k reads the constant rate that turns q_NS(t_{k-1}) into q_NS(t_k) over the
// sample period, as a sensor whose output filter averages over its output period would; the
// instantaneous rate q_SB ω_B(t_k) is in the ground truth. With that reading the exact
// integrator reproduces the true orientation, so what a test sees is the integrator's own error
// (or the noise), not an artefact of sampling a fast motion.

#include "core/forearm_motion.hpp"
#include "core/imu_sample.hpp"

#include <cstdint>
#include <random>

namespace forearm {

struct SimulatedImuSettings {
  double rate_hz = 100.0;                 // the thesis' rate; 100 to 1000 Hz accepted
  double gyro_noise_density = 0.0;        // rad/s/√Hz (ARW); 0 = noiseless
  double accel_noise_density = 0.0;       // m/s²/√Hz (VRW)
  double g = kStandardGravity;
  Quat q_sb = Quat::Identity();           // mounting: maps forearm frame B to sensor frame S
  uint64_t seed = 1;
  MotionScript motion;
};

// Ground truth of one sample, for IMU_TRUTH and tests.
struct ImuTruth {
  Quat q_ns = Quat::Identity();
  Quat q_sb = Quat::Identity();
  Vec3 omega_s_rad_s = Vec3::Zero();  // instantaneous, at the sample time
  Vec3 specific_force_s_m_s2 = Vec3::Zero();
  Vec3 gyro_bias_rad_s = Vec3::Zero();
  Vec3 accel_bias_m_s2 = Vec3::Zero();
  double temperature_c = std::numeric_limits<double>::quiet_NaN();
};

class SimulatedImu {
 public:
  explicit SimulatedImu(SimulatedImuSettings settings);

  // Sample k at device time k / rate (the device clock starts at zero). Call with k = 0, 1, 2, …
  // in order: the noise stream is drawn sequentially.
  ImuSample sample(int64_t k, ImuTruth* truth = nullptr);

  const SimulatedImuSettings& settings() const { return settings_; }
  int64_t device_time_us(int64_t k) const;

 private:
  SimulatedImuSettings settings_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace forearm
