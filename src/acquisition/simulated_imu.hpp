#pragma once
// A simulated BMX055-class IMU on a forearm that follows a motion script, good enough to
// develop and test every later part against known ground truth. Deterministic for a seed.
// Pure: no bus, no clock; a source asks for sample k and publishes it at its time.
//
// What it models, in the order applied to the truth:
//  - kinematics: the sensor sits at lever_arm_b_m (in B) from the elbow, the centre of the
//    script's rotations, which may itself move (the script's elbow displacement: the hand's
//    translation). Its acceleration is a_N = a_elbow + α × r + ω × (ω × r) with r = q_NB r_B
//    (tangential and centripetal parts); lever_arm_b_m = 0 puts it at the rotation centre. Tremor
//    (optional) adds small angular and linear oscillations; its rotation turns the sensor in
//    place (its linear part is its own setting, the hand's). f_S = q_NS* ⊗ (a_N + (0, 0, g))
//    (eq. 3.1, +g up at rest).
//    The gyro of sample k reads the constant rate that turns q_NS(t_{k-1}) into q_NS(t_k), as a
//    sensor whose output filter averages over its period would; the exact integrator then
//    reproduces the true orientation. The instantaneous rate is in the ground truth.
//  - systematic errors (eq. 3.2-3.5): a_m = (T K)⁻¹ a0 + b, with b following a per-axis
//    polynomial in the temperature (§6.1.4, ref. [31]), driven by a temperature profile;
//  - random errors (noise_processes.hpp): white noise, bias instability, rate random walk;
//  - the ADC: quantisation to the LSB of the configured range and bits, saturation at the range;
//  - timing: jitter of the device timestamps (dropped samples are the source's business).

#include "simulation/forearm_motion.hpp"
#include "common/imu_sample.hpp"
#include "noise/noise_processes.hpp"
#include "calibration/sensor_error_model.hpp"

#include <array>
#include <cstdint>
#include <limits>
#include <string>

namespace forearm {

// ±full_scale over 2^bits counts.
struct SensorRange {
  double full_scale = 0.0;
  int bits = 16;
  double lsb() const { return 2.0 * full_scale / double(1 << bits); }
};

// Hand-held tremor: a few sinusoids in [f_min, f_max] Hz about random axes; peak amplitudes of
// the angular rate and of the linear acceleration.
struct TremorSettings {
  double rate_amplitude_rad_s = 0.0;
  double accel_amplitude_m_s2 = 0.0;
  double f_min_hz = 3.0, f_max_hz = 12.0;
  int components = 3;
};

// The chip temperature and what it does to the biases: b(T) = b + Σ_i c_i (T − T_ref)^i, i=1..3.
struct TemperatureSettings {
  enum class Profile {
    kConstant,
    // thesis Fig. 6.5: 20 → 50 → −20 → 20 °C at 1 °C/min, 1 h holds at 50 and −20, 3 cycles
    kChamber,
  };
  Profile profile = Profile::kConstant;
  double constant_c = 25.0;
  double reference_c = 25.0;
  double lag_s = 300.0;  // the chip follows the chamber with this first-order lag
  std::array<Vec3, 3> gyro_bias_poly{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};   // rad/s/K^i
  std::array<Vec3, 3> accel_bias_poly{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};  // m/s²/K^i
  double quantum_c = 0.0;  // resolution of the temperature reading (BMX055: 0.5 K)
};

// The chamber's set-point at time t (s) for Profile::kChamber.
double chamber_temperature_c(double t_s);

struct ImuErrorSettings {
  TriadErrorModel accel, gyro;  // bias here is the turn-on bias at T_ref
  std::array<NoiseSettings, 3> accel_noise{}, gyro_noise{};
  TemperatureSettings temperature;
};

struct SimulatedImuSettings {
  double rate_hz = 100.0;  // the thesis' rate
  double g = kStandardGravity;
  Quat q_sb = Quat::Identity();  // mounting: maps forearm frame B to sensor frame S
  // Where the sensor sits, from the elbow in B: on the forearm's long axis (x, the axis of
  // pronation/supination), 20–30 cm out on a real arm.
  Vec3 lever_arm_b_m = Vec3(0.25, 0.0, 0.0);
  uint64_t seed = 1;
  MotionScript motion;
  ImuErrorSettings errors;  // default: an ideal sensor
  bool quantize = false;
  bool saturate = false;
  SensorRange gyro_range{deg_to_rad(500.0), 16};
  SensorRange accel_range{4.0 * kStandardGravity, 12};
  TremorSettings tremor;
  double timestamp_jitter_us = 0.0;
};

// The sensor presets, with systematic parameters drawn from `seed`:
//  "ideal"  no errors;
//  "bmx055" datasheet noise (gyro 0.014 °/s/√Hz, accelerometer 150 µg/√Hz), misalignment
//           0.5–2°, scale 0.97–1.03, accelerometer bias ~0.03 g, gyro turn-on bias ~0.5 °/s,
//           a cubic bias–temperature characteristic, quantisation and saturation on;
//           (ranges ±2 g / 12 bit, ±500 °/s / 16 bit);
//  "thesis" as bmx055 but the noise the thesis identified (Tables 6.1, 6.3): ARW
//           0.005/0.007/0.0037 °/√s, gyro bias instability ~0.001 °/s, VRW 8.5e-5/1.3e-4/4.9e-4,
//           no quantisation of its own (the identified noise includes the real one's).
// Throws std::invalid_argument naming the accepted presets.
ImuErrorSettings imu_preset(const std::string& name, uint64_t seed);
// Sets errors, quantize and saturate for the preset.
void apply_imu_preset(SimulatedImuSettings& settings, const std::string& name);

// Ground truth of one sample, for IMU_TRUTH and tests.
struct ImuTruth {
  Quat q_ns = Quat::Identity();
  Quat q_sb = Quat::Identity();
  Vec3 omega_s_rad_s = Vec3::Zero();          // instantaneous, at the sample time
  Vec3 specific_force_s_m_s2 = Vec3::Zero();  // before any sensor error
  Vec3 gyro_bias_rad_s = Vec3::Zero();        // all slowly varying offsets in effect
  Vec3 accel_bias_m_s2 = Vec3::Zero();
  double temperature_c = std::numeric_limits<double>::quiet_NaN();
  bool gyro_saturated = false;
  bool accel_saturated = false;
};

class SimulatedImu {
 public:
  explicit SimulatedImu(SimulatedImuSettings settings);

  // Sample k at device time k / rate (the device clock starts at zero). Call with k = 0, 1, 2, …
  // in order: the noise and the temperature are sequential processes.
  ImuSample sample(int64_t k, ImuTruth* truth = nullptr);

  const SimulatedImuSettings& settings() const { return settings_; }
  int64_t device_time_us(int64_t k) const;

  // Appends a keyframe to the motion while it runs (a live motion, e.g. the simulated
  // participant's forearm): keyframes must come in time order and ahead of the samples read.
  void extend_motion(const MotionKeyframe& keyframe) {
    settings_.motion.keyframes.push_back(keyframe);
  }

 private:
  struct Pose {
    Quat q_nb;
    Vec3 accel_n;
  };
  Pose pose_at(double t_s) const;

  SimulatedImuSettings settings_;
  NoiseRng rng_;
  NoiseModel gyro_model_[3], accel_model_[3];
  NoiseState gyro_state_[3], accel_state_[3];
  struct TremorComponent {
    Vec3 axis;
    double omega, phase, angle_amplitude;
    Vec3 accel_direction;
    double accel_amplitude;
  };
  std::vector<TremorComponent> tremor_;
  double chip_temperature_c_;
  int64_t last_k_ = -1;
};

}  // namespace forearm
