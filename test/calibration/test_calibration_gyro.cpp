// Gyro calibration (Tedaldi et al.): bias from all static intervals; T_g and K_g from the rotations
// between poses. Checked against the simulator's truth: exact recovery without noise (the simulated
// gyro reads the mean rate over each period, which the exact update integrates without error), the
// bmx055 preset within the calibration targets (bench_calibration's), the integration window found
// in the rates against the script's true rotation times, a rotation with a timestamp gap skipped,
// rotations about one axis only refused.

#include "calibration/accel_calibration.hpp"
#include "calibration/gyro_calibration.hpp"
#include "calibration/static_detector.hpp"
#include "support/calibration_data.hpp"

#include <gtest/gtest.h>

using namespace forearm;
using forearm::test::CalibrationRecordSettings;
using forearm::test::simulate_calibration;

namespace {

double max_offdiag_error_deg(const Mat3& a, const Mat3& b) {
  double e = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j) e = std::max(e, std::fabs(a(i, j) - b(i, j)));
  return rad_to_deg(e);
}

struct Fitted {
  GyroCalibration gyro;
  std::vector<GyroTransition> transitions;
  int skipped = 0;
};

Fitted fit(const forearm::test::CalibrationRecord& rec, const TriadErrorModel& accel) {
  const StaticDetection d = detect_static_intervals(rec.samples, {}, 100.0);
  Fitted f;
  f.transitions = gyro_transitions(rec.samples, d.intervals, accel, {}, &f.skipped);
  f.gyro = calibrate_gyro(f.transitions, gyro_bias_from_static(d.intervals), {});
  return f;
}

}  // namespace

TEST(GyroCalibration, RecoversScaleAndMisalignmentExactlyWithoutNoise) {
  CalibrationRecordSettings s;
  s.poses = 15;
  s.noise_free = true;
  const auto rec = simulate_calibration(s);
  const Fitted f = fit(rec, rec.truth.accel);
  EXPECT_EQ(f.skipped, 0);
  EXPECT_EQ(f.gyro.transitions, 14);
  EXPECT_LT(max_offdiag_error_deg(f.gyro.model.misalignment, rec.truth.gyro.misalignment), 1e-6);
  EXPECT_LT((f.gyro.model.scale - rec.truth.gyro.scale).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((f.gyro.model.bias - rec.truth.gyro.bias).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(rad_to_deg(f.gyro.residual_rms_rad), 1e-5);
  EXPECT_TRUE(f.gyro.converged);
  // An analytic Jacobian that were wrong would need many more iterations than this.
  EXPECT_LT(f.gyro.iterations, 15);
  // The uncorrected rates miss by degrees: the fit did something.
  TriadErrorModel bias_only;
  bias_only.bias = f.gyro.model.bias;
  double worst = 0;
  for (double e : gyro_angle_errors(f.transitions, bias_only))
    worst = std::max(worst, rad_to_deg(e));
  EXPECT_GT(worst, 1.0);
}

TEST(GyroCalibration, SimulatedBmx055WithinTargets) {
  CalibrationRecordSettings s;
  s.poses = 50;
  s.seed = 3;
  const auto rec = simulate_calibration(s);
  const StaticDetection d = detect_static_intervals(rec.samples, {}, 100.0);
  std::vector<Vec3> means;
  for (const auto& iv : d.intervals) means.push_back(iv.mean_accel_m_s2);
  const AccelCalibration a = calibrate_accel(means, {});
  const Fitted f = fit(rec, a.model);
  // Targets are RMS over seeds: 0.006°, 80 ppm, 0.003 °/s; a single seed gets room.
  EXPECT_LT(max_offdiag_error_deg(f.gyro.model.misalignment, rec.truth.gyro.misalignment), 0.015);
  EXPECT_LT(
      (f.gyro.model.scale.cwiseQuotient(rec.truth.gyro.scale) - Vec3::Ones()).cwiseAbs().maxCoeff(),
      200e-6);
  EXPECT_LT(rad_to_deg((f.gyro.model.bias - rec.mean_gyro_bias_rad_s).cwiseAbs().maxCoeff()),
            0.005);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(f.gyro.scale_sigma[i], 5e-6);
    EXPECT_LT(f.gyro.scale_sigma[i], 300e-6);
  }
}

TEST(GyroCalibration, IntegrationWindowIsTheRotation) {
  // Against the script's rest times: the window found in the rates leaves out almost nothing of
  // the rotation and carries little rest; the fixed window (detected intervals ± 0.1 s) carries
  // several times more rest, i.e. angle random walk.
  CalibrationRecordSettings s;
  s.poses = 30;
  s.seed = 7;
  const auto rec = simulate_calibration(s);
  const auto truth = static_intervals(rec.motion);
  const StaticDetection d = detect_static_intervals(rec.samples, {}, 100.0);
  ASSERT_EQ(d.intervals.size(), truth.size());
  GyroCalibrationSettings fixed;
  fixed.trim_to_motion = false;
  const auto found = gyro_transitions(rec.samples, d.intervals, rec.truth.accel);
  const auto margin = gyro_transitions(rec.samples, d.intervals, rec.truth.accel, fixed);
  ASSERT_EQ(found.size(), truth.size() - 1);
  ASSERT_EQ(margin.size(), found.size());
  auto attitude = [&](int64_t k) {
    return forearm_motion_at(rec.motion, rec.samples[k].device_time_us * 1e-6).q_nb;
  };
  double worst_missed = 0, missed_sum = 0, rest_found = 0, rest_fixed = 0;
  for (size_t i = 0; i < found.size(); ++i) {
    const GyroTransition& t = found[i];
    EXPECT_TRUE(t.motion_found) << i;
    EXPECT_FALSE(margin[i].motion_found) << i;
    // Rotation the window leaves out: between the true rest attitude and the window's ends.
    const Quat rest_a = attitude(static_cast<int64_t>(std::floor(truth[i].second * 100.0)));
    const Quat rest_b = attitude(static_cast<int64_t>(std::ceil(truth[i + 1].first * 100.0)));
    for (const double missed : {rest_a.angularDistance(attitude(t.first_sample)),
                                rest_b.angularDistance(attitude(t.last_sample))}) {
      worst_missed = std::max(worst_missed, missed);
      missed_sum += missed;
    }
    const double motion_s = truth[i + 1].first - truth[i].second;
    rest_found += (t.last_sample - t.first_sample) * 0.01 - motion_s;
    rest_fixed += (margin[i].last_sample - margin[i].first_sample) * 0.01 - motion_s;
  }
  const double m = static_cast<double>(found.size());
  // One rotation's angle random walk is ~4e-4 rad (0.014 °/s/√Hz over ~3 s).
  EXPECT_LT(worst_missed, 1e-4);
  EXPECT_LT(missed_sum / (2 * m), 2e-5);
  EXPECT_GT(rest_found / m, -0.02);
  EXPECT_LT(rest_found / m, 0.1);
  EXPECT_GT(rest_fixed / m, 0.3);
}

TEST(GyroCalibration, ARotationWithAGapIsSkipped) {
  CalibrationRecordSettings s;
  s.poses = 12;
  s.noise_free = true;
  auto rec = simulate_calibration(s);
  const auto truth = static_intervals(rec.motion);
  // Drop 10 samples from the middle of the third rotation.
  const double t_mid = 0.5 * (truth[2].second + truth[3].first);
  const auto at = std::find_if(rec.samples.begin(), rec.samples.end(), [&](const ImuSample& x) {
    return x.device_time_us * 1e-6 >= t_mid;
  });
  rec.samples.erase(at, at + 10);
  const Fitted f = fit(rec, rec.truth.accel);
  EXPECT_EQ(f.skipped, 1);
  EXPECT_EQ(f.gyro.transitions, 10);
  // Not to 1e-7 as without the gap: the intervals end at a rate threshold (static_detector.hpp),
  // not at the first change of a noise-free reading.
  EXPECT_LT((f.gyro.model.scale - rec.truth.gyro.scale).cwiseAbs().maxCoeff(), 5e-6);
}

TEST(GyroCalibration, RotationsAboutOneAxisOnlyAreRefused) {
  // Poses that differ only by roll about the forearm (= sensor) x axis.
  CalibrationRecordSettings s;
  s.noise_free = true;
  MotionScript m;
  double t = 0;
  for (int i = 0; i < 10; ++i) {
    const double roll = deg_to_rad(-150.0 + 33.0 * i);
    m.keyframes.push_back({t, 0.0, 0.0, roll});
    t += 2.0;
    m.keyframes.push_back({t, 0.0, 0.0, roll});
    t += 1.5;
  }
  s.motion = m;
  const auto rec = simulate_calibration(s);
  const StaticDetection d = detect_static_intervals(rec.samples, {}, 100.0);
  ASSERT_EQ(d.intervals.size(), 10u);
  const auto trs = gyro_transitions(rec.samples, d.intervals, rec.truth.accel);
  try {
    calibrate_gyro(trs, gyro_bias_from_static(d.intervals), {});
    FAIL() << "one-axis rotations accepted";
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find("all three of its axes"), std::string::npos) << e.what();
  }
}

TEST(GyroCalibration, BiasIsTheMeanOverAllIntervals) {
  std::vector<StaticInterval> ivs(3);
  ivs[0].samples = 100;
  ivs[0].mean_gyro_rad_s = Vec3(1, 0, 0);
  ivs[1].samples = 300;
  ivs[1].mean_gyro_rad_s = Vec3(2, 0, 0);
  ivs[2].samples = 100;
  ivs[2].mean_gyro_rad_s = Vec3(3, 0, 0);
  Vec3 se;
  EXPECT_NEAR(gyro_bias_from_static(ivs, &se).x(), 2.0, 1e-12);
  EXPECT_GT(se.x(), 0.0);
  EXPECT_THROW(gyro_bias_from_static({}), CalibrationError);
}
