// The whole offline calibration (calibrate_imu) on its hard cases, against the simulator's truth:
// held-out MAE ≤ 1e-4 g on 50 poses, only 10 poses, no initial rest longer than a pose, 1.5-s
// poses, tremor (±1.7 °/s, ±0.05 m/s², 3–12 Hz) all through and hand-held after a rest on the table
// (up to ±2 °/s, ±0.1 m/s²) with ≥ 90 % of the poses found and held-out MAE ≤ 2e-4 g; clear errors
// for records without rests or with too few poses; the bias-temperature model from a chamber sweep;
// the calibration applied per sample.

#include "calibration/calibrate_imu.hpp"
#include "support/calibration_data.hpp"

#include <gtest/gtest.h>

using namespace forearm;
using forearm::test::CalibrationRecordSettings;
using forearm::test::simulate_calibration;

namespace {

double scale_error(const CalibrationResult& r, const forearm::test::CalibrationRecord& rec) {
  return (r.accel.model.scale.cwiseQuotient(rec.truth.accel.scale) - Vec3::Ones())
      .cwiseAbs()
      .maxCoeff();
}

}  // namespace

// The solve time is bench_calibration's to measure (a timed test fails on a loaded machine).
TEST(CalibrationPipeline, FiftyPosesHeldOutMae) {
  CalibrationRecordSettings s;
  s.seed = 11;
  const auto rec = simulate_calibration(s);
  std::vector<std::string> lines;
  CalibrationSettings cs;
  cs.progress = [&](const std::string& l) { lines.push_back(l); };
  const CalibrationResult r = calibrate_imu(rec.samples, cs);
  EXPECT_EQ(r.detection.intervals.size(), 50u);
  EXPECT_EQ(r.held_out.folds, 5);
  EXPECT_EQ(r.held_out.test_poses, 50);
  EXPECT_GT(r.held_out.accel_mae_before_m_s2 / kStandardGravity, 0.01);
  EXPECT_LT(r.held_out.accel_mae_after_m_s2 / kStandardGravity, 1.0e-4);
  EXPECT_LT(r.held_out.gyro_rms_after_rad, 0.2 * r.held_out.gyro_rms_bias_only_rad);
  EXPECT_LT(r.held_out.gyro_rms_bias_only_rad, r.held_out.gyro_rms_raw_rad);
  EXPECT_GT(r.solve_time_s, 0.0);  // it was measured
  EXPECT_LT(scale_error(r, rec), 120e-6);
  EXPECT_GE(lines.size(), 4u);
}

TEST(CalibrationPipeline, OnlyTenPoses) {
  CalibrationRecordSettings s;
  s.poses = 10;
  s.seed = 4;
  const auto rec = simulate_calibration(s);
  const CalibrationResult r = calibrate_imu(rec.samples, {});
  EXPECT_EQ(r.accel.poses, 10);
  EXPECT_EQ(r.held_out.folds, 10);  // leave-one-out: 9 poses per fit
  EXPECT_LT(r.held_out.accel_mae_after_m_s2 / kStandardGravity, 1e-3);
  EXPECT_LT(r.held_out.accel_mae_after_m_s2, 0.1 * r.held_out.accel_mae_before_m_s2);
  EXPECT_LT(scale_error(r, rec), 500e-6);
}

TEST(CalibrationPipeline, ShortPosesAndNoInitialRest) {
  CalibrationRecordSettings s;
  s.hold_s = 1.5;
  s.seed = 5;
  const auto rec = simulate_calibration(s);
  ASSERT_EQ(static_intervals(rec.motion).front().first, 0.0);
  const CalibrationResult r = calibrate_imu(rec.samples, {});
  EXPECT_EQ(r.accel.poses, 50);
  EXPECT_LT(r.held_out.accel_mae_after_m_s2 / kStandardGravity, 1.5e-4);
  EXPECT_LT(scale_error(r, rec), 150e-6);
}

TEST(CalibrationPipeline, HandHeldTremor) {
  CalibrationRecordSettings s;
  s.tremor_rate_rad_s = deg_to_rad(1.7);
  s.tremor_accel_m_s2 = 0.05;
  s.seed = 6;
  const auto rec = simulate_calibration(s);
  const CalibrationResult r = calibrate_imu(rec.samples, {});
  EXPECT_EQ(r.accel.poses, 50);
  EXPECT_LT(r.held_out.accel_mae_after_m_s2 / kStandardGravity, 2e-4);
  EXPECT_LT(scale_error(r, rec), 150e-6);
}

TEST(CalibrationPipeline, HandHeldTremorAfterARestOnTheTable) {
  // With the thesis' noise the tremor is many times the table's gyro variance, so a threshold at
  // a multiple of the quietest windows' variance would find few of these 50 poses.
  for (const char* preset : {"bmx055", "thesis"}) {
    SCOPED_TRACE(preset);
    CalibrationRecordSettings s;
    s.preset = preset;
    s.lead_in_s = 20.0;
    s.hand_tremor_rate_rad_s = deg_to_rad(2.0);
    s.hand_tremor_accel_m_s2 = 0.1;
    s.seed = 7;
    const auto rec = simulate_calibration(s);
    const CalibrationResult r = calibrate_imu(rec.samples, {});
    EXPECT_GE(r.accel.poses, 45);
    EXPECT_LE(r.accel.poses, 50);
    EXPECT_LT(r.held_out.accel_mae_after_m_s2 / kStandardGravity, 2e-4);
    EXPECT_LT(scale_error(r, rec), 150e-6);
    EXPECT_LT((r.gyro.model.bias - rec.mean_gyro_bias_rad_s).cwiseAbs().maxCoeff(),
              deg_to_rad(0.01));
  }
}

TEST(CalibrationPipeline, ClearErrors) {
  // Continuous motion: no rests at all.
  CalibrationRecordSettings moving;
  ForearmLikeSettings f;
  f.duration_s = 20;
  f.initial_rest_s = 0;
  f.rest_min_s = f.rest_max_s = 0;
  f.submovement_min_s = 0.3;
  f.submovement_max_s = 0.6;
  moving.motion = forearm_like_motion(f);
  try {
    calibrate_imu(simulate_calibration(moving).samples, {});
    FAIL();
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find("no static intervals found"), std::string::npos)
        << e.what();
  }
  // Five poses.
  CalibrationRecordSettings few;
  few.poses = 5;
  try {
    calibrate_imu(simulate_calibration(few).samples, {});
    FAIL();
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find("too few poses: 5"), std::string::npos) << e.what();
  }
  // A NaN sample.
  auto rec = simulate_calibration(few);
  rec.samples[100].gyro_rad_s.y() = NAN;
  EXPECT_THROW(calibrate_imu(rec.samples, {}), CalibrationError);
}

TEST(CalibrationPipeline, TemperatureModelFromAChamberSweep) {
  // One chamber cycle (thesis Fig. 6.5: 20 → 50 → −20 → 20 °C), static, at 10 Hz to keep it quick.
  SimulatedImuSettings s;
  s.rate_hz = 10;
  s.seed = 2;
  s.motion = static_motion(Quat::Identity(), 260 * 60);
  apply_imu_preset(s, "bmx055");
  s.errors.temperature.profile = TemperatureSettings::Profile::kChamber;
  s.errors.temperature.lag_s = 60;
  SimulatedImu imu(s);
  std::vector<ImuSample> sweep;
  for (int64_t k = 0; k < 260 * 60 * 10; ++k) sweep.push_back(imu.sample(k));
  const double ref = 25.0;  // the simulator's reference temperature: offsets are zero there
  const TemperatureBiasModel m = temperature_model_from_sweep(sweep, ref);
  EXPECT_EQ(m.order, 3);
  EXPECT_GT(m.span_c, 60);
  const auto& t = s.errors.temperature;
  for (double temp : {-15.0, 0.0, 20.0, 45.0}) {
    const double dT = temp - ref;
    const Vec3 g_true = temperature_offset(t.gyro_bias_poly, dT);
    const Vec3 g_fit = temperature_offset(m.gyro_rad_s, dT);
    // The gyro offset through T_g K_g ≈ I (±3 %) and the bias instability on top.
    EXPECT_LT((g_fit - g_true).cwiseAbs().maxCoeff(),
              0.05 * g_true.cwiseAbs().maxCoeff() + deg_to_rad(0.003))
        << temp;
    const Vec3 a_true = temperature_offset(t.accel_bias_poly, dT);
    const Vec3 a_fit = temperature_offset(m.accel_m_s2, dT);
    EXPECT_LT((a_fit - a_true).cwiseAbs().maxCoeff(), 0.05 * a_true.cwiseAbs().maxCoeff() + 1e-3)
        << temp;
  }
  // Applied per sample: the offset follows the sample's temperature.
  ImuCalibration cal;
  cal.temperature = m;
  ImuSample x;
  x.gyro_rad_s = temperature_offset(m.gyro_rad_s, 20.0);
  x.temperature_c = ref + 20.0;
  EXPECT_LT(apply_calibration(cal, x).gyro_rad_s.norm(), 1e-15);
  x.temperature_c = NAN;  // no temperature: the plain bias
  EXPECT_NEAR((apply_calibration(cal, x).gyro_rad_s - x.gyro_rad_s).norm(), 0.0, 1e-15);
  // A record without a sweep is refused.
  EXPECT_THROW(
      temperature_model_from_sweep(std::vector<ImuSample>(sweep.begin(), sweep.begin() + 10), ref),
      CalibrationError);
}

TEST(CalibrationPipeline, AppliedCalibrationRestoresTheTruth) {
  CalibrationRecordSettings s;
  s.seed = 8;
  const auto rec = simulate_calibration(s);
  const ImuCalibration cal = calibrate_imu(rec.samples, {}).calibration();
  ImuSample raw;
  const Vec3 f_true(3.0, -4.0, 8.1), w_true(0.5, -1.0, 2.0);
  raw.accel_m_s2 = distort(rec.truth.accel, f_true);
  TriadErrorModel gyro = rec.truth.gyro;
  gyro.bias = rec.mean_gyro_bias_rad_s;
  raw.gyro_rad_s = distort(gyro, w_true);
  const ImuSample c = apply_calibration(cal, raw);
  EXPECT_LT((c.accel_m_s2 - f_true).norm(), 2e-3);        // ~0.2 mg
  EXPECT_LT((c.gyro_rad_s - w_true).norm(), 2.5 * 3e-4);  // ~100 ppm of 2.3 rad/s
}
