// The gyro-only path's bias estimation against its floor (issue 16 item 3): the 10-minute
// forearm-like motion of bench_drift (the same records: test/support/orientation_sim_data.hpp,
// unknown turn-on bias, bias instability, both noise presets), measured as bench_drift measures
// (5-s windows every 1 s from t = 2 s, RMS angle of q(ta)⁻¹ q(ta + 5 s) against the truth; the
// floor integrates exactly with the true bias removed). Printed per preset and seed: the ratio to
// the floor of exact and Euler integration with the stillness bias estimator, Euler with the true
// bias (what first-order integration alone costs, not a matter of bias), and |b̂ − b| at fixed
// times with the still time the estimator used by then, and what pooling rests gives at best (the
// running mean over every truly still sample, the truth telling which).
//
// The wrong start-up case: the same record, but during the initial 2-s rest the arm turns slowly
// about the vertical (--startup-turn, added to the rate along gravity in the sensor frame). That
// changes neither the rate variance nor gravity in the sensor frame, so the estimator takes the
// turn for bias; the later rests must undo it. The windows start after the turn, and a turn about
// the vertical before them changes none of their true relative orientations (it only turns the
// whole trajectory about the vertical), so the floor is the same.

#include "orientation/orientation_estimator.hpp"
#include "support/orientation_sim_data.hpp"
#include "support/startup_turn.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace forearm;

namespace {

const double kReportTimes[] = {10.0, 30.0, 60.0, 300.0, 600.0};

struct Tracked {
  std::vector<Quat> q;
  std::vector<double> bias_err_deg_s;  // |b̂ − b| at kReportTimes (NaN past the end)
  std::vector<double> still_used_s;
  double recovered_s = NAN;  // when the estimator first replaced its estimate
};

Tracked track(const test::SimRecord& r, Integrator kind, const OrientationEstimatorSettings& s,
              bool true_bias) {
  OrientationEstimatorSettings settings = s;
  settings.bias.enabled = !true_bias;
  OrientationEstimatorState st;
  Tracked out;
  out.q.resize(r.samples.size());
  out.q[0] = orientation_restart(kind, settings, st, r.samples[0]);
  size_t next = 0;
  for (size_t k = 1; k < r.samples.size(); ++k) {
    const double dt = double(r.samples[k].device_time_us - r.samples[k - 1].device_time_us) * 1e-6;
    if (true_bias) {
      out.q[k] =
          integrate(kind, out.q[k - 1], r.samples[k].gyro_rad_s - r.truth[k].gyro_bias_rad_s, dt);
      continue;
    }
    out.q[k] = orientation_step(kind, settings, st, r.samples[k], dt);
    const double t = double(k) / r.rate_hz;
    if (st.bias.recoveries > 0 && std::isnan(out.recovered_s)) out.recovered_s = t;
    while (next < std::size(kReportTimes) && t >= kReportTimes[next] - 1e-9) {
      out.bias_err_deg_s.push_back(rad_to_deg((st.bias_rad_s - r.truth[k].gyro_bias_rad_s).norm()));
      out.still_used_s.push_back(st.bias.still_time_used_s);
      ++next;
    }
  }
  return out;
}

// What pooling rests can give at best: the running mean of the rate over every sample that is
// truly still so far (the truth says which), integrated exactly.
std::vector<Quat> track_rest_oracle(const test::SimRecord& r) {
  std::vector<Quat> q(r.samples.size());
  q[0] = Quat::Identity();
  Vec3 sum = Vec3::Zero(), mean = Vec3::Zero();
  int64_t n = 0;
  for (size_t k = 1; k < r.samples.size(); ++k) {
    if (r.truth[k].omega_s_rad_s.norm() < 1e-12) {
      sum += r.samples[k].gyro_rad_s;
      mean = sum / double(++n);
    }
    const double dt = double(r.samples[k].device_time_us - r.samples[k - 1].device_time_us) * 1e-6;
    q[k] = integrate_exact(q[k - 1], r.samples[k].gyro_rad_s - mean, dt);
  }
  return q;
}

double window_rms_deg(const test::SimRecord& r, const std::vector<Quat>& q, double from_s = 2.0) {
  const int64_t w = std::llround(5.0 * r.rate_hz), step = std::llround(1.0 * r.rate_hz);
  double sum2 = 0;
  int n = 0;
  for (int64_t a = std::llround(from_s * r.rate_hz); a + w < int64_t(q.size()); a += step, ++n) {
    const Quat rel_est = q[a].conjugate() * q[a + w];
    const Quat rel_true = r.truth[a].q_ns.conjugate() * r.truth[a + w].q_ns;
    const double e = rad_to_deg(angle_between(rel_est, rel_true));
    sum2 += e * e;
  }
  return std::sqrt(sum2 / std::max(1, n));
}

void print_bias_errors(const char* label, const Tracked& t) {
  std::printf("    %-26s", label);
  for (size_t i = 0; i < t.bias_err_deg_s.size(); ++i) {
    std::printf("  %3.0fs %.4f (%4.0fs)", kReportTimes[i], t.bias_err_deg_s[i], t.still_used_s[i]);
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "bench_bias: the gyro-only path's 5-s drift against the exact-integration floor and the "
      "bias error over time (issue 16)\n  example: bench_bias --seeds 3 --startup-turn 0.5"};
  double duration_s = 600.0, rate_hz = 100.0, target = 1.05, turn_deg_s = 0.5;
  int seeds = 3;
  app.add_option("--duration", duration_s, "seconds of motion")->capture_default_str();
  app.add_option("--rate", rate_hz, "sample rate, Hz")->capture_default_str();
  app.add_option("--seeds", seeds, "independent runs per preset")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  app.add_option("--target", target, "RMS / floor target of exact with the bias estimator")
      ->capture_default_str();
  app.add_option("--startup-turn", turn_deg_s,
                 "deg/s about the vertical during the initial rest of the wrong start-up case")
      ->capture_default_str();
  OrientationEstimatorSettings defaults;
  bool no_tilt = false;
  app.add_flag("--no-rest-tilt", no_tilt,
               "rests only: no gravity-from-rest-to-rest measurement of the bias");
  app.add_option("--tilt-sigma", defaults.bias.tilt_sigma_rad,
                 "calibration residual between two rests' gravity directions, rad")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  defaults.bias.rest_to_rest_tilt = !no_tilt;
  if (!(duration_s > 10.0) || !(rate_hz > 0.0)) {
    std::fprintf(stderr, "bench_bias: --duration must be > 10 s and --rate > 0\n");
    return 2;
  }
  bool pass = true;
  std::printf(
      "5-s windows every 1 s from t = 2 s; ratio = RMS / floor (exact, true bias removed)\n"
      "bias error |b_est - b| deg/s at t (still time used by then)\n");
  for (const std::string preset : {"bmx055", "thesis"}) {
    double worst = 0.0;
    for (int seed = 1; seed <= seeds; ++seed) {
      const test::SimRecord r =
          test::record(test::calibrated_sim(preset, uint64_t(seed),
                                            test::human_forearm_motion(duration_s, uint64_t(seed)),
                                            true, rate_hz),
                       duration_s);
      const double floor = window_rms_deg(r, track(r, Integrator::kExact, defaults, true).q);
      const Tracked exact = track(r, Integrator::kExact, defaults, false);
      const Tracked euler = track(r, Integrator::kEuler, defaults, false);
      const double euler_floor = window_rms_deg(r, track(r, Integrator::kEuler, defaults, true).q);
      // The wrong start-up: a slow turn about the vertical during the initial rest.
      test::SimRecord turned = r;
      test::add_vertical_turn(turned, deg_to_rad(turn_deg_s), 0.0, 2.0);
      const Tracked wrong = track(turned, Integrator::kExact, defaults, false);
      const double after60 =
          window_rms_deg(turned, wrong.q, 60.0) /
          window_rms_deg(r, track(r, Integrator::kExact, defaults, true).q, 60.0);
      const double oracle = window_rms_deg(r, track_rest_oracle(r)) / floor;
      const double rx = window_rms_deg(r, exact.q) / floor, re = window_rms_deg(r, euler.q) / floor,
                   rw = window_rms_deg(turned, wrong.q) / floor;
      worst = std::max(worst, rx);
      std::printf(
          "\n%s seed %d: floor %.4f deg; exact+estimator %.3f, euler+estimator %.3f (euler with "
          "true bias %.3f); all true rests pooled (oracle) %.3f\n  start-up turn %.2f deg/s: "
          "exact+estimator %.3f (windows from 60 s: "
          "%.3f), "
          "estimate replaced at %.1f s\n",
          preset.c_str(), seed, floor, rx, re, euler_floor / floor, oracle, turn_deg_s, rw, after60,
          wrong.recovered_s);
      print_bias_errors("estimator", exact);
      print_bias_errors("after a start-up turn", wrong);
    }
    const bool ok = worst <= target;
    pass = pass && ok;
    std::printf("%s: worst exact+estimator ratio %.3f (target %.2f)%s\n", preset.c_str(), worst,
                target, ok ? "" : "  TARGET MISSED");
  }
  std::printf("\n%s\n", pass ? "PASS" : "FAIL");
  return pass ? 0 : 1;
}
