// The gyro-only path's bias estimation against its floor: the 10-minute
// forearm-like motion of bench_drift (the same records: test/support/orientation_sim_data.hpp,
// unknown turn-on bias, bias instability, both noise presets), measured as bench_drift measures
// (5-s windows every 1 s from t = 2 s, RMS angle of q(ta)⁻¹ q(ta + 5 s) against the truth; the
// floor integrates exactly with the true bias removed). Printed per preset and seed, as ratios to
// the floor, the decomposition of what the gyro-only path loses:
//  - Euler + true bias: what first-order integration alone costs, not a matter of bias (the
//    filters and "exact" use the exact step; the simulated gyro reads the mean rate over each
//    sample, so exact integration of the true rate reproduces the truth);
//  - oracle KF (true rests, true model): the reference of rest-based bias estimation, a Kalman
//    filter on the simulator's own bias model told which samples are truly still; "+ rest-to-rest
//    gravity" adds the accelerometer's gravity direction at those samples (what the estimator's
//    rest-to-rest tilt uses), and its own attitude, corrected at every rest, is printed too;
//  - oracle mean: the running mean over every truly still sample (pooling alone);
//  - exact / Euler + estimator: the stillness bias estimator with the hold at rest
//    (orientation_estimator.hpp), what the tracker runs; "not held" without the hold.
// Two floors (test/support/orientation_sim_data.hpp): the causal one, checked, integrates each
// window with the true bias at its start (what an estimate made before the window can at best
// know); the strict one removes the true bias at every sample, also the flicker terms with
// correlation times of 0.1-3 s that no measurement at a rest predicts for the movement after it,
// so even the oracle KF stays above it. Each row is printed as RMS / causal floor and RMS /
// strict floor. Neither floor is a bound on the orientation: both integrate the noise of the
// rests too, which an estimator that knows the arm is still need not ("held at the true rests":
// the oracle KF's bias with a perfect rest detector). The bias estimate itself is what "not held
// at rests" measures. Then |b̂ − b| at fixed times with the still time the estimator used by then.
// Checked, both presets, every seed: exact + estimator with and without the hold ≤ --target
// (1.05) × the causal floor.
//
// The wrong start-up case: the same record, but during the initial 2-s rest the arm turns slowly
// about the vertical (--startup-turn, added to the rate along gravity in the sensor frame). That
// changes neither the rate variance nor gravity in the sensor frame, so the estimator takes the
// turn for bias; the later rests must undo it. The windows start after the turn, and a turn about
// the vertical before them changes none of their true relative orientations (it only turns the
// whole trajectory about the vertical), so the floor is the same.

#include "orientation/accel_aiding.hpp"
#include "orientation/orientation_estimator.hpp"
#include "support/orientation_sim_data.hpp"
#include "support/startup_turn.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <utility>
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

Tracked track(const test::SimRecord& r, Filter kind, const OrientationEstimatorSettings& s,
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
    if (st.bias.recovery.recoveries > 0 && std::isnan(out.recovered_s)) out.recovered_s = t;
    while (next < std::size(kReportTimes) && t >= kReportTimes[next] - 1e-9) {
      out.bias_err_deg_s.push_back(rad_to_deg((st.bias_rad_s - r.truth[k].gyro_bias_rad_s).norm()));
      out.still_used_s.push_back(st.bias.estimate.still_time_used_s);
      ++next;
    }
  }
  return out;
}

// Sample k is truly still: the orientation did not change over it (the gyro reads the mean rate
// over the sample, so this, not the instantaneous rate, says whether it reads bias alone).
bool truly_still(const test::SimRecord& r, size_t k) {
  return k > 0 && angle_between(r.truth[k - 1].q_ns, r.truth[k].q_ns) < 1e-12;
}

// What pooling rests can give at best: the running mean of the rate over every sample that is
// truly still so far (the truth says which), integrated exactly.
std::vector<Quat> track_rest_oracle(const test::SimRecord& r) {
  std::vector<Quat> q(r.samples.size());
  q[0] = Quat::Identity();
  Vec3 sum = Vec3::Zero(), mean = Vec3::Zero();
  int64_t n = 0;
  for (size_t k = 1; k < r.samples.size(); ++k) {
    if (truly_still(r, k)) {
      sum += r.samples[k].gyro_rad_s;
      mean = sum / double(++n);
    }
    const double dt = double(r.samples[k].device_time_us - r.samples[k - 1].device_time_us) * 1e-6;
    q[k] = integrate_exact(q[k - 1], r.samples[k].gyro_rad_s - mean, dt);
  }
  return q;
}

// The bound of bias estimation from rests: a Kalman filter on the simulator's own bias model
// (per axis the turn-on bias as an unknown constant and each Gauss-Markov term of the flicker
// approximation with its correlation time and variance: noise_processes.hpp), told by the truth
// which samples are still, each of which measures the bias at the exact per-sample noise (white,
// and the ADC's LSB²/12 when it quantises). With `tilt`, an error-state filter also carries the
// attitude error (nav frame) and every still sample's specific force measures gravity's direction
// at the exact accelerometer noise: the rate integrated between two rests must carry one's
// gravity onto the other's, which is how the movements inform the bias (the estimator's
// rest-to-rest tilt). With Gaussian noise this is the best causal estimate of the bias from what
// the rests show (to the linearisation); the accelerometer's own bias instability (some 1e-5 rad
// of gravity direction) is left out. q_gyro integrates the gyro with the filter's bias alone, as
// the gyro-only path does (hold: not at all over a truly still sample, the estimator's hold at
// rest with a perfect detector); q_attitude is the filter's own attitude, corrected at every rest.
struct OracleKf {
  std::vector<Quat> q_gyro, q_attitude;
};

OracleKf oracle_kf(const test::SimRecord& r, const SimulatedImuSettings& sim,
                   double turn_on_sigma_rad_s, bool tilt, bool hold = false) {
  using VecX = Eigen::VectorXd;
  using MatX = Eigen::MatrixXd;
  // State: δθ (3, attitude error in N: q = Exp(δθ) q̂), then per axis [c, m_1..m_n].
  std::array<NoiseModel, 3> model;
  std::array<int, 3> first{};
  int n = 3;
  for (int i = 0; i < 3; ++i) {
    model[i] = make_noise_model(sim.errors.gyro_noise[i], sim.rate_hz);
    first[i] = n;
    n += 1 + model[i].markov_terms;
  }
  VecX x = VecX::Zero(n), phi = VecX::Ones(n), qn = VecX::Zero(n);
  MatX P = MatX::Zero(n, n), H = MatX::Zero(3, n);  // H: the bias of each axis from the state
  Vec3 r_gyro, r_accel;
  for (int i = 0; i < 3; ++i) {
    const NoiseModel& m = model[i];
    P(first[i], first[i]) = turn_on_sigma_rad_s * turn_on_sigma_rad_s;
    H.block(i, first[i], 1, 1 + m.markov_terms).setOnes();
    for (int j = 0; j < m.markov_terms; ++j) {
      const int s = first[i] + 1 + j;
      phi[s] = m.markov_phi[j];
      qn[s] = m.markov_drive[j] * m.markov_drive[j];
      P(s, s) = m.markov_sigma[j] * m.markov_sigma[j];
    }
    const double gl = sim.quantize ? sim.gyro_range.lsb() : 0.0;
    const double al = sim.quantize ? sim.accel_range.lsb() : 0.0;
    const NoiseModel am = make_noise_model(sim.errors.accel_noise[i], sim.rate_hz);
    r_gyro[i] = m.white_sigma * m.white_sigma + gl * gl / 12.0;
    r_accel[i] = am.white_sigma * am.white_sigma + al * al / 12.0;
  }
  const Vec3 g_n(0.0, 0.0, sim.g);
  Quat qa = tilt_from_accel(r.samples[0].accel_m_s2);
  P.topLeftCorner<3, 3>() = 1e-2 * Mat3::Identity();
  OracleKf out;
  out.q_gyro.assign(r.samples.size(), Quat::Identity());
  out.q_attitude.assign(r.samples.size(), qa);
  VecX e(n), ph(n);
  auto scalar_update = [&](const Eigen::RowVectorXd& h, double resid, double noise) {
    ph = P * h.transpose();
    const double s = h.dot(ph) + noise;
    e += ph * ((resid - h.dot(e)) / s);
    P -= ph * ph.transpose() / s;
  };
  for (size_t k = 1; k < r.samples.size(); ++k) {
    const double dt = double(r.samples[k].device_time_us - r.samples[k - 1].device_time_us) * 1e-6;
    // The bias of sample k from that of sample k − 1 (the simulator steps each term once per
    // sample), then the attitude error through the step: δθ ← δθ − R̂ dt (b − b̂ + noise).
    x = phi.cwiseProduct(x);
    P = phi.asDiagonal() * P * phi.asDiagonal();
    P.diagonal() += qn;
    const Mat3 R = qa.toRotationMatrix();
    MatX G = (R * dt) * H;
    G.leftCols<3>() = -Mat3::Identity();  // F = I − [0 | G] with G acting on the bias part
    const MatX GP = G * P;                // rows of (−δθ + G δx) covariance
    const Mat3 A = G * GP.transpose();
    P.topRows<3>() = -GP;
    P.leftCols<3>() = -GP.transpose();
    P.topLeftCorner<3, 3>() = A + R * r_gyro.asDiagonal() * R.transpose() * (dt * dt);
    const Vec3 b = H * x;
    qa = (qa * rotation_step(r.samples[k].gyro_rad_s - b, dt)).normalized();
    if (truly_still(r, k)) {
      e.setZero();
      for (int i = 0; i < 3; ++i) {
        scalar_update(H.row(i), r.samples[k].gyro_rad_s[i] - b[i], r_gyro[i]);
      }
      if (tilt) {
        const Vec3 f_pred = R.transpose() * g_n;
        Mat3 gx;
        gx << 0, -g_n.z(), g_n.y(), g_n.z(), 0, -g_n.x(), -g_n.y(), g_n.x(), 0;
        const Mat3 h_theta = R.transpose() * gx;
        for (int i = 0; i < 3; ++i) {
          Eigen::RowVectorXd h = Eigen::RowVectorXd::Zero(n);
          h.head<3>() = h_theta.row(i);
          scalar_update(h, r.samples[k].accel_m_s2[i] - f_pred[i], r_accel[i]);
        }
      }
      const Vec3 dth = e.head<3>();
      if (dth.norm() > 0) qa = (axis_angle(dth, dth.norm()) * qa).normalized();
      x.tail(n - 3) += e.tail(n - 3);
    }
    out.q_gyro[k] = hold && truly_still(r, k)
                        ? out.q_gyro[k - 1]
                        : integrate_exact(out.q_gyro[k - 1], r.samples[k].gyro_rad_s - H * x, dt);
    out.q_attitude[k] = qa;
  }
  return out;
}

double window_rms_deg(const test::SimRecord& r, const std::vector<Quat>& q, double from_s = 2.0) {
  return test::relative_windows(q, test::true_orientations(r), r.rate_hz, from_s).rms_deg;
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
      "bench_bias: the gyro-only path's 5-s drift against the exact-integration floors and the "
      "bias error over time\n  example: bench_bias --seeds 3 --startup-turn 0.5"};
  double duration_s = 600.0, rate_hz = 100.0, target = 1.05, turn_deg_s = 0.5;
  int seeds = 3;
  app.add_option("--duration", duration_s, "seconds of motion")->capture_default_str();
  app.add_option("--rate", rate_hz, "sample rate, Hz")->capture_default_str();
  app.add_option("--seeds", seeds, "independent runs per preset")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  app.add_option("--target", target, "RMS / causal floor target of exact with the bias estimator")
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
  double bias_rw_deg = rad_to_deg(defaults.bias.bias_random_walk);
  app.add_option("--bias-random-walk", bias_rw_deg, "K of the bias estimator, deg/s/sqrt(s)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  defaults.bias.rest_to_rest_tilt = !no_tilt;
  defaults.bias.bias_random_walk = deg_to_rad(bias_rw_deg);
  if (!(duration_s > 10.0) || !(rate_hz > 0.0)) {
    std::fprintf(stderr, "bench_bias: --duration must be > 10 s and --rate > 0\n");
    return 2;
  }
  bool pass = true;
  std::printf(
      "5-s windows every 1 s from t = 2 s; ratio = RMS / floor: causal (exact, the true bias at\n"
      "each window's start held over it) and strict (exact, the true bias removed at every "
      "sample)\n"
      "bias error |b_est - b| deg/s at t (still time used by then)\n");
  for (const std::string preset : {"bmx055", "thesis"}) {
    double worst = 0.0, worst_bound = 0.0;
    for (int seed = 1; seed <= seeds; ++seed) {
      const SimulatedImuSettings sim = test::calibrated_sim(
          preset, uint64_t(seed), test::human_forearm_motion(duration_s, uint64_t(seed)), true,
          rate_hz);
      const test::SimRecord r = test::record(sim, duration_s);
      const double strict = test::strict_floor_windows(r).rms_deg;
      const double floor = test::causal_floor_windows(r).rms_deg;
      const Tracked exact = track(r, Filter::kExact, defaults, false);
      const Tracked euler = track(r, Filter::kEuler, defaults, false);
      const double euler_floor = window_rms_deg(r, track(r, Filter::kEuler, defaults, true).q);
      // The wrong start-up: a slow turn about the vertical during the initial rest.
      test::SimRecord turned = r;
      test::add_vertical_turn(turned, deg_to_rad(turn_deg_s), 0.0, 2.0);
      const Tracked wrong = track(turned, Filter::kExact, defaults, false);
      const double after60 =
          window_rms_deg(turned, wrong.q, 60.0) / test::causal_floor_windows(r, 60.0).rms_deg;
      const double pooled = window_rms_deg(r, track_rest_oracle(r)) / floor;
      const double kf = window_rms_deg(r, oracle_kf(r, sim, deg_to_rad(0.5), false).q_gyro) / floor;
      const OracleKf kft = oracle_kf(r, sim, deg_to_rad(0.5), true);
      const double kf_tilt = window_rms_deg(r, kft.q_gyro) / floor;
      const double kf_att = window_rms_deg(r, kft.q_attitude) / floor;
      const double kf_held =
          window_rms_deg(r, oracle_kf(r, sim, deg_to_rad(0.5), true, true).q_gyro) / floor;
      OrientationEstimatorSettings no_hold = defaults;
      no_hold.hold_at_rest = false;
      const double rx_no_hold =
          window_rms_deg(r, track(r, Filter::kExact, no_hold, false).q) / floor;
      const double rx = window_rms_deg(r, exact.q) / floor, re = window_rms_deg(r, euler.q) / floor,
                   rw = window_rms_deg(turned, wrong.q) / floor;
      worst = std::max({worst, rx, rx_no_hold});
      worst_bound = std::max(worst_bound, kf_held);
      std::printf("\n%s seed %d: causal floor %.4f deg, strict floor %.4f deg\n", preset.c_str(),
                  seed, floor, strict);
      std::printf("    %-36s %6s %7s\n", "", "causal", "strict");
      const std::pair<const char*, double> rows[] = {
          {"exact + bias at each window's start", 1.0},
          {"exact + true bias (strict floor)", strict / floor},
          {"Euler + true bias", euler_floor / floor},
          {"oracle KF (true rests, true model)", kf},
          {"oracle KF + rest-to-rest gravity", kf_tilt},
          {"  its attitude, corrected at rests", kf_att},
          {"  held at the true rests", kf_held},
          {"oracle mean (true rests pooled)", pooled},
          {"exact + estimator, not held at rests", rx_no_hold},
          {"exact + estimator", rx},
          {"Euler + estimator", re},
      };
      for (const auto& [label, ratio] : rows)
        std::printf("    %-36s %6.3f %7.3f\n", label, ratio, ratio * floor / strict);
      std::printf(
          "  start-up turn %.2f deg/s: exact+estimator %.3f (windows from 60 s: %.3f), estimate "
          "replaced at %.1f s\n",
          turn_deg_s, rw, after60, wrong.recovered_s);
      print_bias_errors("estimator", exact);
      print_bias_errors("after a start-up turn", wrong);
    }
    const bool ok = worst <= target;
    pass = pass && ok;
    std::printf(
        "%s: worst exact+estimator ratio, held or not, %.3f of the causal floor (target %.2f)%s; "
        "worst oracle KF held at the true rests %.3f\n",
        preset.c_str(), worst, target, ok ? "" : "  TARGET MISSED", worst_bound);
  }
  std::printf("\n%s\n", pass ? "PASS" : "FAIL");
  return pass ? 0 : 1;
}
