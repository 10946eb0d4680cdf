#pragma once
// Synthetic IMU records with ground truth for the orientation filters' tests and the drift
// benchmark (bench/bench_drift.cpp includes this too): the simulator (acquisition/simulated_imu)
// with a preset's random errors and gyro turn-on bias but otherwise calibrated (no scale,
// misalignment, accelerometer bias or temperature effects), and forearm-like motion whose truncated
// submovements are removed. The body: the sensor at a lever arm from the elbow and the elbow's
// translation are the simulator's defaults (0.25 m, 2 cm); Body names the three cases the drift
// figures are given for.

#include "acquisition/simulated_imu.hpp"
#include "orientation/accel_aiding.hpp"
#include "orientation/orientation_integration.hpp"

#include <algorithm>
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
      kf.elbow_n_m = m.keyframes[k - 1].elbow_n_m;
    } else if (kf.t_s - m.keyframes[k - 1].t_s < min_s - 1e-9 && a != prev) {
      dropped = a;
      a = prev;
      kf.elbow_n_m = m.keyframes[k - 1].elbow_n_m;  // the hand holds still too
    }
    kf.yaw_rad = a.x();
    kf.pitch_rad = a.y();
    kf.roll_rad = a.z();
    prev = a;
  }
  return m;
}

// translation_m < 0: ForearmLikeSettings' default.
inline MotionScript human_forearm_motion(double duration_s, uint64_t seed,
                                         double translation_m = -1.0) {
  ForearmLikeSettings f;
  f.duration_s = duration_s;
  f.seed = seed;
  if (translation_m >= 0.0) f.translation_range_m = translation_m;
  return without_truncated_submovements(forearm_like_motion(f), f.submovement_min_s);
}

// Where the sensor sits and whether the hand translates: the rows of bench_drift.
enum class Body { kRotationCentre, kLeverArm, kLeverArmTranslation };

inline const char* body_name(Body b) {
  switch (b) {
    case Body::kRotationCentre:
      return "rotation centre";
    case Body::kLeverArm:
      return "lever arm 0.25 m";
    case Body::kLeverArmTranslation:
      return "lever arm 0.25 m + translation 2 cm";
  }
  return "";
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
  // Fast forearm-like submovements would clip at ±500 °/s: the BMX055 at its ±2000 °/s range.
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

// calibrated_sim on the human forearm motion with the body `b`.
inline SimulatedImuSettings forearm_sim(const std::string& preset, uint64_t seed, double duration_s,
                                        Body b, double rate_hz = 100.0) {
  SimulatedImuSettings sim = calibrated_sim(
      preset, seed,
      human_forearm_motion(duration_s, seed, b == Body::kLeverArmTranslation ? 0.02 : 0.0), true,
      rate_hz);
  sim.lever_arm_b_m = b == Body::kRotationCentre ? Vec3::Zero() : Vec3(0.25, 0.0, 0.0);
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

// The error of the relative orientation the control sees: windows of window_s starting every
// every_s from start_s, the angle between q(t_a)⁻¹ q(t_a + window) estimated and true.
struct WindowStats {
  double rms_deg = 0, max_deg = 0;
  int windows = 0;
};

// The windows over the truth q_true: rel(a, w) is the estimated rotation from sample a to a + w.
template <typename Relative>
WindowStats window_errors(const std::vector<Quat>& q_true, double rate_hz, double start_s,
                          double window_s, double every_s, Relative rel) {
  const int64_t w = std::llround(window_s * rate_hz), step = std::llround(every_s * rate_hz);
  WindowStats s;
  double sum2 = 0;
  for (int64_t a = std::llround(start_s * rate_hz); a + w < int64_t(q_true.size()); a += step) {
    const Quat rel_true = q_true[size_t(a)].conjugate() * q_true[size_t(a + w)];
    const double e = rad_to_deg(angle_between(rel(a, w), rel_true));
    sum2 += e * e;
    s.max_deg = std::max(s.max_deg, e);
    ++s.windows;
  }
  s.rms_deg = std::sqrt(sum2 / std::max(1, s.windows));
  return s;
}

inline WindowStats relative_windows(const std::vector<Quat>& q, const std::vector<Quat>& q_true,
                                    double rate_hz, double start_s = 2.0, double window_s = 5.0,
                                    double every_s = 1.0) {
  return window_errors(q_true, rate_hz, start_s, window_s, every_s, [&](int64_t a, int64_t w) {
    return Quat(q[size_t(a)].conjugate() * q[size_t(a + w)]);
  });
}

inline std::vector<Quat> true_orientations(const SimRecord& r) {
  std::vector<Quat> q;
  q.reserve(r.truth.size());
  for (const ImuTruth& t : r.truth) q.push_back(t.q_ns);
  return q;
}

// The causal floor: every window integrated exactly from its start with the true bias
// at that start held over it, as an estimate made before the window could at best know it. What
// the bias does within the window stays in: the simulated flicker terms with correlation times of
// 0.1-3 s, the bias instability the thesis identified (ADEV about 0.001 deg/s at 5 s against an
// ARW part of 0.002: a larger part of the floor on that preset than on the BMX055's). The strict
// floor (true bias removed at every sample) removes that too, which no real-time estimate can.
inline WindowStats causal_floor_windows(const SimRecord& r, double start_s = 2.0,
                                        double window_s = 5.0, double every_s = 1.0) {
  return window_errors(
      true_orientations(r), r.rate_hz, start_s, window_s, every_s, [&](int64_t a, int64_t w) {
        const Vec3 b = r.truth[size_t(a)].gyro_bias_rad_s;
        Quat rel = Quat::Identity();
        for (size_t k = size_t(a) + 1; k <= size_t(a + w); ++k) {
          const double dt =
              double(r.samples[k].device_time_us - r.samples[k - 1].device_time_us) * 1e-6;
          rel = integrate_exact(rel, r.samples[k].gyro_rad_s - b, dt);
        }
        return rel;
      });
}

// The strict floor: the same data integrated exactly with the true bias removed at every sample.
inline WindowStats strict_floor_windows(const SimRecord& r, double start_s = 2.0,
                                        double window_s = 5.0, double every_s = 1.0) {
  std::vector<Quat> q(r.samples.size());
  q[0] = Quat::Identity();
  for (size_t k = 1; k < r.samples.size(); ++k) {
    const double dt = double(r.samples[k].device_time_us - r.samples[k - 1].device_time_us) * 1e-6;
    q[k] = integrate_exact(q[k - 1], r.samples[k].gyro_rad_s - r.truth[k].gyro_bias_rad_s, dt);
  }
  return relative_windows(q, true_orientations(r), r.rate_hz, start_s, window_s, every_s);
}

// RMS of the angle between the estimated and the true up direction in S (the tilt error, blind
// to heading), from start_s on.
inline double tilt_rms_deg(const std::vector<Quat>& q, const std::vector<Quat>& q_true,
                           double rate_hz, double start_s) {
  double sum2 = 0;
  int n = 0;
  for (size_t k = size_t(std::llround(start_s * rate_hz)); k < q.size(); ++k, ++n) {
    const double c = std::clamp(up_in_sensor(q[k]).dot(up_in_sensor(q_true[k])), -1.0, 1.0);
    sum2 += std::pow(rad_to_deg(std::acos(c)), 2);
  }
  return std::sqrt(sum2 / std::max(1, n));
}

}  // namespace forearm::test
