#pragma once
// Synthetic calibration recordings with known ground truth, for the calibration tests: the
// simulator's calibration-sequence motion (static poses joined by minimum-jerk rotations) seen
// by a sensor with a preset's errors. Tremor either as the simulator makes it (the same all
// through) or hand-held: none while the sensor lies on the table (the lead-in), then a different
// strength in each pose, as a hand holding the sensor has.

#include "acquisition/simulated_imu.hpp"
#include "calibration/sensor_error_model.hpp"
#include "simulation/forearm_motion.hpp"
#include "common/imu_sample.hpp"

#include <array>
#include <cmath>
#include <random>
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
  // Hand-held tremor, added to the readings through the sensor's own errors: none during the
  // lead-in (on the table), from the first pose on a peak of hand_tremor_* × a factor drawn per
  // pose in [hand_tremor_min_share, 1], three sines of 3–12 Hz per pose.
  double hand_tremor_rate_rad_s = 0.0;
  double hand_tremor_accel_m_s2 = 0.0;
  double hand_tremor_min_share = 0.3;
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

// Adds hand-held tremor (see CalibrationRecordSettings) to a simulated record. The tremor is in
// S: its rotation is a few hundredths of a degree, too small to move gravity in the readings.
inline void add_hand_tremor(const CalibrationRecordSettings& c, CalibrationRecord& r) {
  struct Sine {
    Vec3 axis, direction;
    double omega, phase;
  };
  std::mt19937_64 rng(c.seed + 202);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  // Pose i's tremor runs from the start of its hold to the start of the next one.
  std::vector<double> starts;
  for (const auto& iv : static_intervals(r.motion)) {
    if (iv.first >= c.lead_in_s) starts.push_back(iv.first);
  }
  std::vector<double> share;
  std::vector<std::array<Sine, 3>> sines;
  for (size_t i = 0; i < starts.size(); ++i) {
    share.push_back(c.hand_tremor_min_share + (1.0 - c.hand_tremor_min_share) * u(rng));
    std::array<Sine, 3> p;
    for (Sine& x : p) {
      x.axis = Vec3(n(rng), n(rng), n(rng)).normalized();
      x.direction = Vec3(n(rng), n(rng), n(rng)).normalized();
      x.omega = 2 * kPi * (3.0 + 9.0 * u(rng));
      x.phase = 2 * kPi * u(rng);
    }
    sines.push_back(p);
  }
  const TriadErrorModel ga = [&] {
    TriadErrorModel m = r.truth.gyro;
    m.bias = Vec3::Zero();
    return m;
  }();
  const TriadErrorModel aa = [&] {
    TriadErrorModel m = r.truth.accel;
    m.bias = Vec3::Zero();
    return m;
  }();
  size_t pose = 0;
  for (ImuSample& x : r.samples) {
    const double t = x.device_time_us * 1e-6;
    if (starts.empty() || t < starts.front()) continue;
    while (pose + 1 < starts.size() && t >= starts[pose + 1]) ++pose;
    Vec3 rate = Vec3::Zero(), accel = Vec3::Zero();
    for (const Sine& s : sines[pose]) {
      const double v = std::sin(s.omega * t + s.phase) * share[pose] / 3.0;
      rate += v * c.hand_tremor_rate_rad_s * s.axis;
      accel += v * c.hand_tremor_accel_m_s2 * s.direction;
    }
    x.gyro_rad_s += distort(ga, rate);
    x.accel_m_s2 += distort(aa, accel);
  }
}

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
  if (c.hand_tremor_rate_rad_s > 0 || c.hand_tremor_accel_m_s2 > 0) add_hand_tremor(c, r);
  return r;
}

}  // namespace forearm::test
