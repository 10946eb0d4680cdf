// The live calibration capture (calibration_capture.hpp) and the tracker around it, on the
// simulator's calibration sequence with known errors: poses are taken as they end, a repeated
// direction is rejected, guidance points at a new direction, the solve recovers the simulator's
// parameters (also hand-held, with tremor, after a rest on the table), and the tracker puts the
// result in effect for every later sample. Also the split correction that hands the gyro's
// temperature model to the bias estimator.

#include "calibration/calibration_capture.hpp"
#include "calibration/calibration_file.hpp"
#include "support/calibration_data.hpp"
#include "tracker/tracker.hpp"

#include <gtest/gtest.h>

using namespace forearm;
using forearm::test::CalibrationRecordSettings;
using forearm::test::simulate_calibration;

namespace {

double max_rel_error(const Vec3& fit, const Vec3& truth) {
  return (fit.cwiseQuotient(truth) - Vec3::Ones()).cwiseAbs().maxCoeff();
}
double max_abs_error(const Mat3& fit, const Mat3& truth) {
  return (fit - truth).cwiseAbs().maxCoeff();
}

struct CaptureRun {
  CalibrationCaptureState state;
  int accepted = 0, rejected = 0;
  int64_t solved_at = -1;
  CaptureEvent last = CaptureEvent::kNone;
};

CaptureRun capture(const std::vector<ImuSample>& samples, const CalibrationCaptureSettings& s) {
  CaptureRun r;
  calibration_capture_start(s, r.state);
  for (size_t k = 0; k < samples.size() && r.solved_at < 0; ++k) {
    const CaptureEvent e = calibration_capture_step(s, r.state, samples[k]);
    r.accepted += e == CaptureEvent::kPoseAccepted;
    r.rejected += e == CaptureEvent::kPoseRejected;
    if (e == CaptureEvent::kSolved) r.solved_at = int64_t(k);
    if (e != CaptureEvent::kNone) r.last = e;
  }
  return r;
}

TEST(CalibrationCapture, SolvesFromPosesAsTheyEndAndRecoversTheSimulatorsErrors) {
  CalibrationRecordSettings rs;
  rs.poses = 20;
  rs.hold_s = 2.5;
  rs.seed = 5;
  const auto rec = simulate_calibration(rs);
  CalibrationCaptureSettings s;
  s.target_poses = 14;
  const CaptureRun r = capture(rec.samples, s);
  ASSERT_EQ(r.last, CaptureEvent::kSolved) << r.state.note;
  // Solved when the 14th distinct pose ended, well before the recording did; the first pose,
  // held while the detector's reference was being learnt, counts.
  EXPECT_EQ(r.accepted, 13);
  EXPECT_EQ(r.rejected, 0);
  EXPECT_EQ(int(r.state.poses.size()), 14);
  EXPECT_LT(r.solved_at, int64_t(rec.samples.size()) * 15 / 20);
  EXPECT_GT(r.state.check.coverage, 0.3);

  const CalibrationResult& res = r.state.result;
  EXPECT_GE(res.accel.poses, 14);
  // Uncalibrated: scale 0.97-1.03, misalignment 0.5-2 deg, accel bias ~0.3 m/s², gyro bias ~0.5
  // deg/s.
  EXPECT_LT(max_rel_error(res.accel.model.scale, rec.truth.accel.scale), 300e-6);
  EXPECT_LT(max_abs_error(res.accel.model.misalignment, rec.truth.accel.misalignment),
            deg_to_rad(0.02));
  EXPECT_LT((res.accel.model.bias - rec.mean_accel_bias_m_s2).cwiseAbs().maxCoeff(), 3e-3);
  EXPECT_LT(max_rel_error(res.gyro.model.scale, rec.truth.gyro.scale), 3e-3);
  EXPECT_LT(max_abs_error(res.gyro.model.misalignment, rec.truth.gyro.misalignment),
            deg_to_rad(0.2));
  EXPECT_LT((res.gyro.model.bias - rec.mean_gyro_bias_rad_s).cwiseAbs().maxCoeff(),
            deg_to_rad(0.01));
  EXPECT_LT(res.held_out.accel_mae_after_m_s2 / kStandardGravity, 3e-4);
  EXPECT_NE(calibration_capture_guidance(s, r.state).find("calibration done"), std::string::npos);
}

// Hold A, B, A again, C: the return to A does not count; guidance asks for a direction that is
// not one of those held.
TEST(CalibrationCapture, HandHeldTremorAfterARestOnTheTable) {
  CalibrationRecordSettings rs;
  rs.poses = 20;
  rs.hold_s = 2.5;
  rs.seed = 5;
  rs.lead_in_s = 20.0;
  rs.hand_tremor_rate_rad_s = deg_to_rad(2.0);
  rs.hand_tremor_accel_m_s2 = 0.1;
  const auto rec = simulate_calibration(rs);
  CalibrationCaptureSettings s;
  s.target_poses = 14;
  const CaptureRun r = capture(rec.samples, s);
  ASSERT_EQ(r.last, CaptureEvent::kSolved) << r.state.note;
  EXPECT_EQ(int(r.state.poses.size()), 14);
  EXPECT_EQ(r.rejected, 0);
  const CalibrationResult& res = r.state.result;
  EXPECT_GE(res.accel.poses, 14);
  EXPECT_LT(max_rel_error(res.accel.model.scale, rec.truth.accel.scale), 300e-6);
  EXPECT_LT((res.gyro.model.bias - rec.mean_gyro_bias_rad_s).cwiseAbs().maxCoeff(),
            deg_to_rad(0.01));
  EXPECT_LT(res.held_out.accel_mae_after_m_s2 / kStandardGravity, 2e-4);
}

TEST(CalibrationCapture, RejectsAPoseTooCloseToOneItHasAndSuggestsANewDirection) {
  CalibrationRecordSettings rs;
  rs.seed = 9;
  const double q = deg_to_rad(90.0);
  rs.motion.keyframes = {{0.0, 0, 0, 0},  {3.0, 0, 0, 0},  {4.5, 0, q, 0},  {7.5, 0, q, 0},
                         {9.0, 0, 0, 0},  {12.0, 0, 0, 0}, {13.5, 0, 0, q}, {16.5, 0, 0, q},
                         {17.5, 0, 0, q}, {18.5, q, 0, q}};  // a turn about the vertical ends C
  const auto rec = simulate_calibration(rs);
  CalibrationCaptureSettings s;
  const CaptureRun r = capture(rec.samples, s);
  EXPECT_EQ(r.accepted, 3);
  EXPECT_EQ(r.rejected, 1);
  EXPECT_EQ(r.state.rejected, 1);
  EXPECT_FALSE(r.state.finished);
  const Vec3 next = calibration_capture_next_up(r.state);
  ASSERT_NEAR(next.norm(), 1.0, 1e-9);
  for (const auto& p : r.state.poses) EXPECT_LT(next.dot(p.up_s), std::cos(deg_to_rad(30.0)));
  const std::string g = calibration_capture_guidance(s, r.state);
  EXPECT_NE(g.find("points up"), std::string::npos) << g;
  EXPECT_NE(g.find("% of directions covered"), std::string::npos) << g;
}

TEST(CalibrationCapture, SplitCorrectionEqualsTheFullOneWithTheTemperatureModel) {
  ImuCalibration c;
  c.gyro.misalignment = gyro_misalignment({0.01, -0.02, 0.015, 0.005, -0.01, 0.02});
  c.gyro.scale = Vec3(1.02, 0.98, 1.01);
  c.gyro.bias = Vec3(0.01, -0.02, 0.005);
  c.accel.bias = Vec3(0.2, -0.1, 0.3);
  c.temperature.present = true;
  c.temperature.reference_c = 25.0;
  c.temperature.gyro_rad_s = {Vec3(1e-4, -2e-4, 3e-4), Vec3(1e-6, 2e-6, -1e-6),
                              Vec3(1e-8, 0, -1e-8)};
  c.temperature.accel_m_s2 = {Vec3(1e-3, 0, -1e-3), Vec3::Zero(), Vec3::Zero()};
  ImuSample raw;
  raw.gyro_rad_s = Vec3(0.3, -1.2, 0.7);
  raw.accel_m_s2 = Vec3(1.0, 2.0, 9.0);
  raw.temperature_c = 41.0;
  const ImuSample full = apply_calibration(c, raw),
                  split = apply_calibration_except_gyro_temperature(c, raw);
  EXPECT_LT(
      (split.gyro_rad_s - gyro_temperature_bias(c, raw.temperature_c) - full.gyro_rad_s).norm(),
      1e-15);
  EXPECT_GT(gyro_temperature_bias(c, raw.temperature_c).norm(), 1e-3);  // the model matters here
  EXPECT_EQ(split.accel_m_s2, full.accel_m_s2);
  raw.temperature_c = NAN;  // no temperature: the bias at the reference temperature only
  EXPECT_EQ(gyro_temperature_bias(c, raw.temperature_c), Vec3::Zero());
  EXPECT_LT((apply_calibration_except_gyro_temperature(c, raw).gyro_rad_s -
             apply_calibration(c, raw).gyro_rad_s)
                .norm(),
            1e-15);
}

ImuSample at(const ImuSample& s, int64_t k) {
  ImuSample x = s;
  x.device_time_us = k * 10000;
  return x;
}

TEST(CalibrationCapture, TheTrackerSolvesAppliesAndReportsTheCalibration) {
  CalibrationRecordSettings rs;
  rs.poses = 16;
  rs.hold_s = 2.5;
  rs.seed = 21;
  const auto rec = simulate_calibration(rs);
  TrackerSettings ts;
  ts.calibration_capture.target_poses = 12;
  Tracker tracker(ts);
  tracker.on_imu(rec.samples[0], 0, 0.0);
  tracker.activate("test");
  ASSERT_TRUE(tracker.control_active());
  tracker.start(Tracker::Procedure::kCalibration);
  EXPECT_FALSE(tracker.control_active());
  EXPECT_EQ(tracker.state(), TrackerState::kCalibrating);
  tracker.activate("test");
  EXPECT_FALSE(tracker.control_active());  // not while calibrating
  EXPECT_EQ(tracker.reason_code(), TrackerReason::kActivationRefusedProcedure);
  int64_t k = 1;
  for (; k < int64_t(rec.samples.size()) &&
         tracker.take_finished() != Tracker::Procedure::kCalibration;
       ++k) {
    tracker.on_imu(rec.samples[k], k, k * 0.01);
  }
  ASSERT_TRUE(tracker.calibration().has_value()) << tracker.reason();
  EXPECT_EQ(tracker.state(), TrackerState::kTracking);
  EXPECT_EQ(tracker.calibration_id(), forearm::calibration_id(*tracker.calibration()));
  EXPECT_EQ(tracker.reason_code(), TrackerReason::kCalibrationSolved) << tracker.reason();

  // From now on every sample is corrected before the filter: a still sensor's raw reading,
  // distorted by the truth, integrates to (almost) no rotation once the bias is out; uncorrected
  // it would turn by ~0.5 deg/s.
  const Quat q0 = tracker.orientation();
  ImuSample still;
  TriadErrorModel gyro = rec.truth.gyro;
  gyro.bias = rec.mean_gyro_bias_rad_s;
  still.gyro_rad_s = distort(gyro, Vec3::Zero());
  still.accel_m_s2 = distort(rec.truth.accel, Vec3(0, 0, kStandardGravity));
  for (int i = 0; i < 100; ++i, ++k) tracker.on_imu(at(still, k), k, k * 0.01);
  EXPECT_LT(rad_to_deg(angle_between(q0, tracker.orientation())), 0.01);
}

TEST(CalibrationCapture, CancelKeepsTheCalibrationInEffect) {
  ImuCalibration c;
  c.device_serial = "X";
  c.gyro.bias = Vec3(0.01, 0, 0);
  TrackerSettings ts;
  ts.calibration = c;
  ts.calibration_id = "X-1";
  ts.estimation.bias.enabled = false;
  ts.filter = Filter::kExact;
  Tracker tracker(ts);
  ImuSample s;
  s.gyro_rad_s = Vec3(0.01, 0, 0);  // exactly the bias: no rotation once corrected
  s.accel_m_s2 = Vec3(0, 0, kStandardGravity);
  tracker.on_imu(at(s, 0), 0, 0.0);
  tracker.start(Tracker::Procedure::kCalibration);
  for (int64_t k = 1; k < 100; ++k) tracker.on_imu(at(s, k), k, k * 0.01);
  tracker.cancel(Tracker::Procedure::kCalibration, "test");
  EXPECT_EQ(tracker.state(), TrackerState::kTracking);
  EXPECT_EQ(tracker.reason_code(), TrackerReason::kCalibrationCancelled);
  EXPECT_EQ(tracker.calibration_id(), "X-1");
  EXPECT_TRUE(tracker.calibration_progress().samples.empty());
  EXPECT_LT(angle_between(tracker.orientation(), Quat::Identity()), 1e-12);
}

// A loaded calibration acts before the filter: the tracker on raw samples follows the same
// orientation as one without a calibration fed apply_calibration()'s samples.
TEST(CalibrationCapture, ALoadedCalibrationCorrectsEverySampleBeforeTheFilter) {
  CalibrationRecordSettings rs;
  rs.poses = 12;
  rs.seed = 4;
  const auto rec = simulate_calibration(rs);
  const ImuCalibration c = calibrate_imu(rec.samples, {}).calibration();
  TrackerSettings plain;
  plain.filter = Filter::kExact;
  plain.estimation.bias.enabled = false;
  TrackerSettings with = plain;
  with.calibration = c;
  with.calibration_id = "c";
  Tracker a(with), b(plain), raw(plain);
  for (size_t k = 0; k < rec.samples.size(); ++k) {
    a.on_imu(rec.samples[k], int64_t(k), k * 0.01);
    b.on_imu(apply_calibration(c, rec.samples[k]), int64_t(k), k * 0.01);
    raw.on_imu(rec.samples[k], int64_t(k), k * 0.01);
  }
  EXPECT_LT(angle_between(a.orientation(), b.orientation()), 1e-9);
  EXPECT_GT(rad_to_deg(angle_between(a.orientation(), raw.orientation())),
            1.0);  // the correction matters
}

}  // namespace
