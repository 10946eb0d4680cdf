#pragma once
// Synthetic calibration recordings with known ground truth, for the calibration tests: the
// simulator's calibration-sequence motion (static poses joined by minimum-jerk rotations) seen
// by a sensor with a preset's errors.

#include "acquisition/simulated_imu.hpp"
#include "orientation/forearm_motion.hpp"
#include "common/imu_sample.hpp"

#include <string>
#include <vector>

namespace forearm::test {

struct CalibrationRecordSettings {
  int poses = 50;
  double hold_s = 3.5;
  double rotation_rate_deg_s = 90.0;
  uint64_t seed = 1;
  std::string preset = "bmx055";
  double tremor_rate_rad_s = 0.0;  // peak, e.g. deg_to_rad(1.7)
  double tremor_accel_m_s2 = 0.0;  // peak, e.g. 0.05
  double lead_in_s = 0.0;          // extra rest before the first pose (0: none)
  double rate_hz = 100.0;
  double g = kStandardGravity;
  bool noise_free = false;  // systematic errors only: no noise, no quantisation
  MotionScript motion;      // used instead of the calibration sequence when it has keyframes
};

struct CalibrationRecord {
  std::vector<ImuSample> samples;
  ImuErrorSettings truth;
  MotionScript motion;
  // The biases in effect averaged over the record: the turn-on bias plus the bias-instability
  // process' mean, which no calibration can tell apart from it.
  Vec3 mean_accel_bias_m_s2 = Vec3::Zero(), mean_gyro_bias_rad_s = Vec3::Zero();
};

inline CalibrationRecord simulate_calibration(const CalibrationRecordSettings& c) {
  SimulatedImuSettings s;
  s.rate_hz = c.rate_hz;
  s.g = c.g;
  s.seed = c.seed;
  CalibrationSequenceSettings cs;
  cs.poses = c.poses;
  cs.hold_s = c.hold_s;
  cs.rotation_rate_rad_s = deg_to_rad(c.rotation_rate_deg_s);
  cs.seed = c.seed + 1000;
  s.motion = c.motion.keyframes.empty() ? calibration_sequence(cs) : c.motion;
  if (c.lead_in_s > 0) {
    for (auto& k : s.motion.keyframes) k.t_s += c.lead_in_s;
    s.motion.keyframes.insert(s.motion.keyframes.begin(), s.motion.keyframes.front());
    s.motion.keyframes.front().t_s = 0.0;
  }
  apply_imu_preset(s, c.preset);
  if (c.noise_free) {
    s.errors.accel_noise = {};
    s.errors.gyro_noise = {};
    s.quantize = false;
  }
  s.tremor.rate_amplitude_rad_s = c.tremor_rate_rad_s;
  s.tremor.accel_amplitude_m_s2 = c.tremor_accel_m_s2;
  CalibrationRecord r;
  r.truth = s.errors;
  r.motion = s.motion;
  SimulatedImu imu(s);
  // Half a second after the last pose so that it ends like a real recording.
  const int64_t n = static_cast<int64_t>((s.motion.duration_s() + 0.5) * c.rate_hz);
  r.samples.reserve(n);
  ImuTruth truth;
  for (int64_t k = 0; k < n; ++k) {
    r.samples.push_back(imu.sample(k, &truth));
    r.mean_accel_bias_m_s2 += truth.accel_bias_m_s2 / double(n);
    r.mean_gyro_bias_rad_s += truth.gyro_bias_rad_s / double(n);
  }
  return r;
}

}  // namespace forearm::test
