#pragma once
// Synthetic IMU records with ground truth for the orientation filters' tests and the drift
// benchmark (bench/bench_drift.cpp includes this too): the simulator (acquisition/simulated_imu)
// with a preset's random errors and gyro turn-on bias but otherwise calibrated (no scale,
// misalignment, accelerometer bias or temperature effects), and forearm-like motion whose
// truncated submovements are removed.

#include "acquisition/simulated_imu.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace forearm::test {

// forearm_like_motion ends each movement with whatever time is left, which can be a few ms for a
// full-range submovement (thousands of °/s). Such a truncated submovement is made a hold, so every
// movement is a human one (submovements ≥ min_s).
inline MotionScript without_truncated_submovements(MotionScript m, double min_s) {
  auto angles = [](const MotionKeyframe& k) { return Vec3(k.yaw_rad, k.pitch_rad, k.roll_rad); };
  Vec3 prev = angles(m.keyframes.front()), dropped = Vec3::Constant(NAN);
  for (size_t k = 1; k < m.keyframes.size(); ++k) {
    MotionKeyframe& kf = m.keyframes[k];
    Vec3 a = angles(kf);
    if (a == dropped) {
      a = prev;
    } else if (kf.t_s - m.keyframes[k - 1].t_s < min_s - 1e-9 && a != prev) {
      dropped = a;
      a = prev;
    }
    kf.yaw_rad = a.x();
    kf.pitch_rad = a.y();
    kf.roll_rad = a.z();
    prev = a;
  }
  return m;
}

inline MotionScript human_forearm_motion(double duration_s, uint64_t seed) {
  ForearmLikeSettings f;
  f.duration_s = duration_s;
  f.seed = seed;
  return without_truncated_submovements(forearm_like_motion(f), f.submovement_min_s);
}

struct SimRecord {
  std::vector<ImuSample> samples;
  std::vector<ImuTruth> truth;
  double rate_hz = 100.0;
};

// preset "bmx055" / "thesis" / "ideal"; keep_bias_instability false leaves white noise only.
inline SimulatedImuSettings calibrated_sim(const std::string& preset, uint64_t seed,
                                           MotionScript motion, bool keep_bias_instability = true,
                                           double rate_hz = 100.0) {
  SimulatedImuSettings sim;
  sim.rate_hz = rate_hz;
  sim.seed = seed;
  sim.q_sb = axis_angle(Vec3(0.3, -1.0, 0.5), 0.7 + 0.1 * double(seed));
  sim.motion = std::move(motion);
  apply_imu_preset(sim, preset);
  // Fast forearm-like submovements reach some 700 °/s: the BMX055 at its ±2000 °/s range.
  sim.gyro_range = {deg_to_rad(2000.0), 16};
  const ImuErrorSettings full = sim.errors;
  sim.errors = ImuErrorSettings{};
  sim.errors.gyro_noise = full.gyro_noise;
  sim.errors.accel_noise = full.accel_noise;
  sim.errors.gyro.bias = full.gyro.bias;
  if (!keep_bias_instability) {
    for (auto* n : {&sim.errors.gyro_noise, &sim.errors.accel_noise}) {
      for (NoiseSettings& a : *n) a.bias_instability = 0.0;
    }
  }
  return sim;
}

inline SimRecord record(const SimulatedImuSettings& sim, double duration_s) {
  SimulatedImu imu(sim);
  SimRecord r;
  r.rate_hz = sim.rate_hz;
  const int64_t n = int64_t(std::llround(duration_s * sim.rate_hz));
  r.samples.reserve(n + 1);
  r.truth.reserve(n + 1);
  for (int64_t k = 0; k <= n; ++k) {
    ImuTruth t;
    r.samples.push_back(imu.sample(k, &t));
    r.truth.push_back(t);
  }
  return r;
}

}  // namespace forearm::test
