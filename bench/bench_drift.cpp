// Drift of the relative orientation the control sees, against the targets checked below: windows of
// 5 s starting every second, the error of q(t_a)⁻¹ q(t_a + 5 s) against the truth, over a 10-minute
// forearm-like motion (2 s still at the start, rests of 1-3 s between movements of 5-15 s) with an
// unknown turn-on gyro bias of 0.1-0.5 °/s per axis and bias instability, for the bmx055
// (datasheet) and thesis noise presets. The sensor is otherwise calibrated (scale, misalignment,
// accelerometer bias removed, constant temperature): the target is about drift, not calibration.
//
// Three bodies (test/support/orientation_sim_data.hpp, Body): the sensor at the rotation centre
// (the accelerometer sees gravity only: the best case of aiding, shown for reference), at a lever
// arm of 0.25 m from the elbow (tangential and centripetal acceleration, several m/s² in the fast
// submovements), and that with the hand translating by up to 2 cm per submovement.
//
// Two floors, both the same data integrated exactly (test/support/orientation_sim_data.hpp):
//  - causal (the one checked): each window with the true bias at its start held over it, the best
//    any estimate made before the window can know. What the bias does within 5 s stays in: the
//    bias instability (ADEV 0.001 °/s on the thesis preset, flicker terms with correlation times
//    from 0.1 s), a larger part of the floor on the thesis preset than on the BMX055.
//  - strict: the true bias removed at every sample, also its changes within the window, which no
//    real-time estimate can know (bench_bias prints how far above it even an oracle Kalman filter
//    stays that is told the true rests and the simulator's model and holds at those rests).
//    Printed as "strict" (strict floor / causal floor): a ratio to the strict floor is the printed
//    ratio divided by it.
// Every path holds the orientation over still samples (orientation_estimator.hpp, hold at rest),
// which brings it below both floors where the motion rests often: they integrate the rests'
// noise too.
//
// Checked on the two lever-arm bodies, every seed: 5-s RMS ≤ 1.10 × the causal floor for ekf
// and mahony, ≤ 1.15 × for madgwick, and their absolute tilt RMS (angle between the estimated and
// the true up, from t = 10 s) ≤ 0.5°. The gyro-only rows are printed for comparison (their target,
// ≤ 1.05 × the causal floor, is bench_bias's). "first2s" takes the bias as the mean of the first
// 2 s only. Windows start after the initial 2 s, when control could first be activated. The gyro
// range is ±2000 °/s, so that the fast forearm-like submovements never clip.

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
  double rate_hz = 100.0;
  test::WindowStats causal_floor, strict_floor;
};

Run simulate(const std::string& preset, uint64_t seed, double duration_s, double rate_hz,
             test::Body body) {
  const test::SimRecord rec =
      test::record(test::forearm_sim(preset, seed, duration_s, body, rate_hz), duration_s);
  Run r;
  r.rate_hz = rate_hz;
  r.samples = rec.samples;
  for (const ImuTruth& t : rec.truth) r.q_true.push_back(t.q_ns);
  r.causal_floor = test::causal_floor_windows(rec);
  r.strict_floor = test::strict_floor_windows(rec);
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

std::vector<Quat> track_estimator(const Run& r, Filter kind,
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

test::WindowStats windows(const Run& r, const std::vector<Quat>& q, double start_s, double window_s,
                          double every_s) {
  return test::relative_windows(q, r.q_true, r.rate_hz, start_s, window_s, every_s);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "bench_drift: 5-s relative-orientation drift on a 10-min forearm-like motion, sensor at the "
      "rotation centre, at a lever arm, and with hand translation\n"
      "example: bench_drift --seeds 1 --duration 120"};
  double duration_s = 600.0, rate_hz = 100.0, tilt_target_deg = 0.5;
  double ekf_target = 1.10, mahony_target = 1.10, madgwick_target = 1.15;
  int seeds = 3;
  app.add_option("--duration", duration_s, "seconds of motion")->capture_default_str();
  app.add_option("--rate", rate_hz, "sample rate, Hz")->capture_default_str();
  app.add_option("--seeds", seeds, "independent runs per preset")->capture_default_str();
  app.add_option("--ekf-target", ekf_target, "RMS / floor target of ekf")->capture_default_str();
  app.add_option("--mahony-target", mahony_target, "RMS / floor target of mahony")
      ->capture_default_str();
  app.add_option("--madgwick-target", madgwick_target, "RMS / floor target of madgwick")
      ->capture_default_str();
  app.add_option("--tilt-target", tilt_target_deg, "absolute tilt RMS target, deg")
      ->capture_default_str();
  OrientationEstimatorSettings defaults;
  double bias_rw_deg = rad_to_deg(defaults.bias.bias_random_walk);
  app.add_option("--bias-random-walk", bias_rw_deg,
                 "K of the bias estimator and the EKF, deg/s/sqrt(s)")
      ->capture_default_str();
  app.add_option("--madgwick-beta", defaults.madgwick.beta, "Madgwick's beta, rad/s")
      ->capture_default_str();
  app.add_option("--mahony-kp", defaults.mahony.kp, "Mahony's k_P")->capture_default_str();
  app.add_option("--ekf-linear-sigma", defaults.ekf.linear_accel_sigma,
                 "the EKF's linear-acceleration part of the measurement noise, m/s^2")
      ->capture_default_str();
  app.add_option("--mahony-ki", defaults.mahony.ki, "Mahony's k_I")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (!(duration_s > 20.0) || seeds < 1) {
    std::fprintf(stderr, "bench_drift: need --duration > 20 s and --seeds >= 1\n");
    return 2;
  }
  defaults.bias.bias_random_walk = deg_to_rad(bias_rw_deg);
  defaults.ekf.bias_random_walk = deg_to_rad(bias_rw_deg);
  struct Method {
    const char* name;
    Filter kind;
    bool bias_estimator;
    double target;  // RMS / floor, 0: printed only
  };
  const Method methods[] = {
      {"exact+est", Filter::kExact, true, 0.0},
      {"euler+est", Filter::kEuler, true, 0.0},
      {"madgwick", Filter::kMadgwick, true, madgwick_target},
      {"mahony", Filter::kMahony, true, mahony_target},
      {"ekf", Filter::kEkf, true, ekf_target},
      {"ekf alone", Filter::kEkf, false, 0.0},
  };
  bool pass = true;
  std::printf(
      "5-s windows every 1 s from t = 2 s; error = angle of q_est(ta)^-1 q_est(ta+5) vs truth;\n"
      "ratio = RMS / causal floor (exact, the true bias at each window's start); strict = strict\n"
      "floor (true bias removed at every sample) / causal floor; tilt = absolute tilt RMS from\n"
      "t = 10 s, deg\n");
  for (const test::Body body :
       {test::Body::kRotationCentre, test::Body::kLeverArm, test::Body::kLeverArmTranslation}) {
    const bool checked = body != test::Body::kRotationCentre;
    std::printf("\n== %s%s ==\n", test::body_name(body),
                checked ? "" : " (reference, not checked)");
    std::printf("%-7s %4s %9s %6s %7s", "preset", "seed", "floor deg", "strict", "first2s");
    for (const Method& m : methods) std::printf(" %10s", m.name);
    std::printf("   tilt: madgwick mahony ekf\n");
    for (const std::string preset : {"bmx055", "thesis"}) {
      for (int seed = 1; seed <= seeds; ++seed) {
        const Run r = simulate(preset, uint64_t(seed), duration_s, rate_hz, body);
        const test::WindowStats& floor = r.causal_floor;
        Vec3 first2 = Vec3::Zero();
        const int64_t n2 = std::llround(2.0 * r.rate_hz);
        for (int64_t k = 1; k <= n2; ++k) first2 += r.samples[k].gyro_rad_s;
        first2 /= double(n2);
        const test::WindowStats fs =
            windows(r,
                    track(r,
                          [&](size_t k, const Quat& q, double dt) {
                            return integrate_exact(q, r.samples[k].gyro_rad_s - first2, dt);
                          }),
                    2.0, 5.0, 1.0);
        std::printf("%-7s %4d %9.4f %6.3f %7.3f", preset.c_str(), seed, floor.rms_deg,
                    r.strict_floor.rms_deg / floor.rms_deg, fs.rms_deg / floor.rms_deg);
        std::string tilts, missed;
        for (const Method& m : methods) {
          OrientationEstimatorSettings s = defaults;
          s.bias.enabled = m.bias_estimator;
          const std::vector<Quat> q = track_estimator(r, m.kind, s);
          const double ratio = windows(r, q, 2.0, 5.0, 1.0).rms_deg / floor.rms_deg;
          const bool over = checked && m.target > 0.0 && ratio > m.target;
          std::printf(" %9.3f%s", ratio, over ? "!" : " ");
          if (over) missed += std::string(" ") + m.name + " ratio";
          if (m.target > 0.0) {
            const double tilt = test::tilt_rms_deg(q, r.q_true, r.rate_hz, 10.0);
            char buf[32];
            std::snprintf(buf, sizeof buf, " %.3f", tilt);
            tilts += buf;
            if (checked && tilt > tilt_target_deg) missed += std::string(" ") + m.name + " tilt";
          }
        }
        std::printf("  %s%s\n", tilts.c_str(),
                    missed.empty() ? "" : ("  MISSED:" + missed).c_str());
        pass = pass && missed.empty();
      }
    }
  }
  std::printf(
      "\n%s: on the lever-arm bodies RMS / causal floor <= %.2f (ekf), %.2f (mahony), %.2f "
      "(madgwick) "
      "and tilt RMS <= %.2f deg; '!' marks a miss\n",
      pass ? "PASS" : "FAIL", ekf_target, mahony_target, madgwick_target, tilt_target_deg);
  return pass ? 0 : 1;
}
