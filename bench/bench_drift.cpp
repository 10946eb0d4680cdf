// Drift of the relative orientation the control sees (issue 6 target): windows of 5 s starting
// every second, the error of q(t_a)⁻¹ q(t_a + 5 s) against the truth, over a 10-minute
// forearm-like motion (2 s still at the start, rests of 1-3 s between movements of 5-15 s) with
// an unknown turn-on gyro bias of 0.1-0.5 °/s per axis and bias instability, for the bmx055
// (datasheet) and thesis noise presets. The sensor is otherwise calibrated (scale, misalignment,
// accelerometer bias removed, constant temperature): the target is about drift, not calibration.
//
// The floor is the same data integrated exactly with the true (time-varying) bias removed;
// target: RMS ≤ 1.15 × floor, checked for the EKF with the bias estimator (the tracker's choice
// for this target); the others are printed for comparison. "first 2 s" takes the bias as the mean
// of the first 2 s only (the scale: about 1.3× with datasheet noise, about 2× with the
// thesis' noise). Windows start after the initial 2 s, when control could first be activated. The
// simulated sensor sits at the forearm's rotation centre, so its accelerometer sees no linear
// acceleration: the aided filters' figures are the best case of accelerometer aiding, the gyro-only
// ones are not. The gyro range is ±2000 °/s (the forearm-like submovements reach some 700 °/s).

#include "orientation/orientation_estimator.hpp"
#include "support/orientation_sim_data.hpp"  // test/support: the same synthetic data as the tests

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace forearm;

namespace {

struct Run {
  std::vector<ImuSample> samples;
  std::vector<Quat> q_true;
  std::vector<Vec3> bias_true;
  double rate_hz = 100.0;
};

Run simulate(const std::string& preset, uint64_t seed, double duration_s, double rate_hz) {
  const SimulatedImuSettings sim = test::calibrated_sim(
      preset, seed, test::human_forearm_motion(duration_s, seed), true, rate_hz);
  const test::SimRecord rec = test::record(sim, duration_s);
  Run r;
  r.rate_hz = rate_hz;
  r.samples = rec.samples;
  for (const ImuTruth& t : rec.truth) {
    r.q_true.push_back(t.q_ns);
    r.bias_true.push_back(t.gyro_bias_rad_s);
  }
  return r;
}

// q_k for every sample by `step(k, q, dt)`.
template <typename Step>
std::vector<Quat> track(const Run& r, Step step) {
  std::vector<Quat> q(r.samples.size());
  q[0] = Quat::Identity();
  for (size_t k = 1; k < r.samples.size(); ++k) {
    const double dt = double(r.samples[k].device_time_us - r.samples[k - 1].device_time_us) * 1e-6;
    q[k] = step(k, q[k - 1], dt);
  }
  return q;
}

std::vector<Quat> track_estimator(const Run& r, Integrator kind,
                                  const OrientationEstimatorSettings& s) {
  OrientationEstimatorState st;
  std::vector<Quat> q(r.samples.size());
  q[0] = orientation_restart(kind, s, st, r.samples[0]);
  for (size_t k = 1; k < r.samples.size(); ++k) {
    const double dt = double(r.samples[k].device_time_us - r.samples[k - 1].device_time_us) * 1e-6;
    q[k] = orientation_step(kind, s, st, r.samples[k], dt);
  }
  return q;
}

struct WindowStats {
  double rms_deg = 0, max_deg = 0;
  int windows = 0;
};

WindowStats windows(const Run& r, const std::vector<Quat>& q, double start_s, double window_s,
                    double every_s) {
  const int64_t w = std::llround(window_s * r.rate_hz), step = std::llround(every_s * r.rate_hz);
  WindowStats s;
  double sum2 = 0;
  for (int64_t a = std::llround(start_s * r.rate_hz); a + w < int64_t(q.size()); a += step) {
    const Quat rel_est = q[a].conjugate() * q[a + w];
    const Quat rel_true = r.q_true[a].conjugate() * r.q_true[a + w];
    const double e = rad_to_deg(angle_between(rel_est, rel_true));
    sum2 += e * e;
    s.max_deg = std::max(s.max_deg, e);
    ++s.windows;
  }
  s.rms_deg = std::sqrt(sum2 / std::max(1, s.windows));
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "bench_drift: 5-s relative-orientation drift on a 10-min forearm-like motion (issue 6)"};
  double duration_s = 600.0, rate_hz = 100.0, target = 1.15;
  int seeds = 3;
  app.add_option("--duration", duration_s, "seconds of motion")->capture_default_str();
  app.add_option("--rate", rate_hz, "sample rate, Hz")->capture_default_str();
  app.add_option("--seeds", seeds, "independent runs per preset")->capture_default_str();
  app.add_option("--target", target, "RMS / floor target of the selected methods")
      ->capture_default_str();
  OrientationEstimatorSettings defaults;
  double bias_rw_deg = rad_to_deg(defaults.bias.bias_random_walk);
  app.add_option("--bias-random-walk", bias_rw_deg,
                 "K of the bias estimator and the EKF, deg/s/sqrt(s)")
      ->capture_default_str();
  app.add_option("--madgwick-beta", defaults.madgwick.beta, "Madgwick's beta, rad/s")
      ->capture_default_str();
  app.add_option("--mahony-kp", defaults.mahony.kp, "Mahony's k_P")->capture_default_str();
  app.add_option("--mahony-ki", defaults.mahony.ki, "Mahony's k_I")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  defaults.bias.bias_random_walk = deg_to_rad(bias_rw_deg);
  defaults.ekf.bias_random_walk = deg_to_rad(bias_rw_deg);
  struct Method {
    const char* name;
    Integrator kind;
    bool bias_estimator;
    bool checked;  // held to the target
  };
  const Method methods[] = {
      {"exact, bias estimator", Integrator::kExact, true, false},
      {"euler, bias estimator", Integrator::kEuler, true, false},
      {"madgwick, bias estimator", Integrator::kMadgwick, true, false},
      {"mahony, bias estimator", Integrator::kMahony, true, false},
      {"ekf, bias estimator", Integrator::kEkf, true, true},
      {"ekf alone", Integrator::kEkf, false, false},
  };
  bool pass = true;
  std::printf(
      "5-s windows every 1 s from t = 2 s; error = angle of q_est(ta)^-1 q_est(ta+5) vs truth\n");
  for (const std::string preset : {"bmx055", "thesis"}) {
    for (int seed = 1; seed <= seeds; ++seed) {
      const Run r = simulate(preset, uint64_t(seed), duration_s, rate_hz);
      const Vec3 b0 = r.bias_true[0];
      std::printf("\n%s seed %d: turn-on bias (%.3f, %.3f, %.3f) deg/s\n", preset.c_str(), seed,
                  rad_to_deg(b0.x()), rad_to_deg(b0.y()), rad_to_deg(b0.z()));
      const WindowStats floor =
          windows(r,
                  track(r,
                        [&](size_t k, const Quat& q, double dt) {
                          return integrate_exact(q, r.samples[k].gyro_rad_s - r.bias_true[k], dt);
                        }),
                  2.0, 5.0, 1.0);
      std::printf("  %-28s RMS %.4f deg  max %.4f deg  (%d windows)\n", "floor (true bias removed)",
                  floor.rms_deg, floor.max_deg, floor.windows);
      Vec3 first2 = Vec3::Zero();
      const int64_t n2 = std::llround(2.0 * r.rate_hz);
      for (int64_t k = 1; k <= n2; ++k) first2 += r.samples[k].gyro_rad_s;
      first2 /= double(n2);
      const WindowStats fs =
          windows(r,
                  track(r,
                        [&](size_t k, const Quat& q, double dt) {
                          return integrate_exact(q, r.samples[k].gyro_rad_s - first2, dt);
                        }),
                  2.0, 5.0, 1.0);
      std::printf("  %-28s RMS %.4f deg  max %.4f deg  ratio %.3f\n", "exact, bias of first 2 s",
                  fs.rms_deg, fs.max_deg, fs.rms_deg / floor.rms_deg);
      for (const Method& m : methods) {
        OrientationEstimatorSettings s = defaults;
        s.bias.enabled = m.bias_estimator;
        const WindowStats w = windows(r, track_estimator(r, m.kind, s), 2.0, 5.0, 1.0);
        const double ratio = w.rms_deg / floor.rms_deg;
        const bool ok = !m.checked || ratio <= target;
        pass = pass && ok;
        std::printf("  %-28s RMS %.4f deg  max %.4f deg  ratio %.3f%s\n", m.name, w.rms_deg,
                    w.max_deg, ratio,
                    m.checked ? (ok ? "  (target met)" : "  (TARGET MISSED)") : "");
      }
    }
  }
  std::printf("\n%s: RMS <= %.2f x floor for the checked methods\n", pass ? "PASS" : "FAIL",
              target);
  return pass ? 0 : 1;
}
