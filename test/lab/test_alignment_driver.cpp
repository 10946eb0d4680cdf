// The alignment block's driver (lab/alignment_driver.hpp): ALIGN_START only once the tracker
// tracks, a new attempt after a refusal or the attempt's timeout, three attempts at most; and
// the records of ALIGNMENT and CALIBRATION kept in the session folder and the manifest.
#include "lab/alignment_driver.hpp"

#include <gtest/gtest.h>

#include <string>

using namespace forearm;
using namespace forearm::lab;
using Result = AlignmentDriver::Step::Result;

namespace {

TEST(AlignmentDriver, WaitsForTrackingThenStartsTheFirstAttempt) {
  AlignmentDriver d(120.0);
  AlignmentDriver::Step s = d.step(0.0, false, 0, 0, "");
  EXPECT_FALSE(s.send_align_start);  // the tracker refuses to align before it tracks
  EXPECT_EQ(s.attempt, 0);
  EXPECT_EQ(s.result, Result::kNone);
  EXPECT_TRUE(s.ended.empty());
  s = d.step(0.5, true, 0, 0, "");
  EXPECT_TRUE(s.send_align_start);
  EXPECT_EQ(s.attempt, 1);
  // While the attempt runs: nothing to do, and no second ALIGN_START.
  s = d.step(60.0, true, 0, 0, "");
  EXPECT_FALSE(s.send_align_start);
  EXPECT_EQ(s.result, Result::kNone);
  EXPECT_EQ(s.attempt, 1);
}

TEST(AlignmentDriver, ARefusalAndATimeoutStartTheNextAttemptsThenAnAcceptanceEndsTheBlock) {
  AlignmentDriver d(120.0);
  d.step(0.0, true, 0, 0, "");  // attempt 1
  AlignmentDriver::Step s = d.step(10.0, true, 0, 1, "moved during the vertical pose");
  EXPECT_EQ(s.ended, "refused: moved during the vertical pose");
  EXPECT_EQ(s.ended_attempt, 1);
  EXPECT_TRUE(s.send_align_start);
  EXPECT_EQ(s.attempt, 2);
  // Attempt 2 started at 10 s: not timed out at 130 s, timed out just after.
  EXPECT_FALSE(d.step(130.0, true, 0, 1, "").send_align_start);
  s = d.step(130.1, true, 0, 1, "");
  EXPECT_EQ(s.ended, "not finished within 120 s");
  EXPECT_EQ(s.ended_attempt, 2);
  EXPECT_EQ(s.attempt, 3);
  EXPECT_TRUE(s.send_align_start);
  // An ALIGNMENT accepted after attempt 3 started.
  s = d.step(140.0, true, 1, 1, "");
  EXPECT_EQ(s.result, Result::kAccepted);
  EXPECT_EQ(s.outcome(), "accepted");
  EXPECT_FALSE(s.send_align_start);
}

TEST(AlignmentDriver, AnAcceptanceFromBeforeTheAttemptDoesNotCount) {
  AlignmentDriver d(120.0);
  d.step(0.0, true, 2, 0, "");  // two alignments accepted in earlier blocks
  EXPECT_EQ(d.step(1.0, true, 2, 0, "").result, Result::kNone);
  EXPECT_EQ(d.step(2.0, true, 3, 0, "").result, Result::kAccepted);
}

TEST(AlignmentDriver, ThreeFailedAttemptsEndTheBlockNotAccepted) {
  AlignmentDriver d(30.0);
  d.step(0.0, true, 0, 0, "");
  d.step(1.0, true, 0, 1, "a");
  d.step(2.0, true, 0, 2, "b");
  const AlignmentDriver::Step s = d.step(3.0, true, 0, 3, "axes 60 deg apart");
  EXPECT_EQ(s.result, Result::kNotAccepted);
  EXPECT_EQ(s.ended_attempt, AlignmentDriver::kAttempts);
  EXPECT_FALSE(s.send_align_start);
  EXPECT_EQ(s.outcome(), "not accepted (refused: axes 60 deg apart)");
  AlignmentDriver t(30.0);
  t.step(0.0, true, 0, 0, "");
  t.step(31.0, true, 0, 0, "");
  t.step(62.0, true, 0, 0, "");
  EXPECT_EQ(t.step(93.0, true, 0, 0, "").outcome(), "not accepted (not finished within 30 s)");
}

TEST(AlignmentDriver, AnAttemptEndedWhileTheTrackerDoesNotTrackWaits) {
  AlignmentDriver d(120.0);
  d.step(0.0, true, 0, 0, "");
  const AlignmentDriver::Step s = d.step(5.0, false, 0, 1, "lost tracking");
  EXPECT_EQ(s.ended, "refused: lost tracking");
  EXPECT_FALSE(s.send_align_start);
  EXPECT_EQ(s.result, Result::kNone);
  EXPECT_TRUE(d.step(6.0, true, 0, 1, "lost tracking").send_align_start);
}

TEST(SettledRecords, AlignmentJsonAndTheTrackersQsbText) {
  alignment_t m{};
  m.utime = 42;
  m.alignment_id = "a1";
  m.accepted = true;
  m.reason = "ok";
  const double q[4] = {0.5, -0.5, 0.5, 0.5};
  for (int i = 0; i < 4; ++i) m.q_sb[i] = q[i];
  m.axis_angle_deg = 89.5;
  m.stillness_vertical_rad_s = 0.01;
  m.stillness_horizontal_rad_s = 0.02;
  const nlohmann::json j = alignment_json(m);
  EXPECT_EQ(j["utime"], 42);
  EXPECT_EQ(j["alignment_id"], "a1");
  EXPECT_EQ(j["accepted"], 1);  // LCM's boolean is an int8_t, kept as the number it is
  EXPECT_EQ(j["q_sb_wxyz"], nlohmann::json({0.5, -0.5, 0.5, 0.5}));
  EXPECT_DOUBLE_EQ(j["axis_angle_deg"].get<double>(), 89.5);
  EXPECT_DOUBLE_EQ(j["stillness_horizontal_rad_s"].get<double>(), 0.02);
  EXPECT_EQ(q_sb_text(j), "0.500000000,-0.500000000,0.500000000,0.500000000");
}

TEST(SettledRecords, CalibrationJsonKeepsTheModelRowMajor) {
  calibration_t m{};
  m.device_id = "FA055-0001";
  m.calibration_id = "c9";
  m.file_path = "/cal/board.json";
  for (int i = 0; i < 9; ++i) {
    m.accel_misalignment[i] = i;
    m.gyro_misalignment[i] = 10 + i;
  }
  for (int i = 0; i < 3; ++i) {
    m.accel_scale[i] = 1 + 0.1 * i;
    m.accel_bias_m_s2[i] = -i;
    m.gyro_scale[i] = 2 + i;
    m.gyro_bias_rad_s[i] = 0.001 * i;
  }
  m.num_poses = 18;
  const nlohmann::json j = calibration_json(m);
  EXPECT_EQ(j["device_id"], "FA055-0001");
  EXPECT_EQ(j["accel"]["T"], nlohmann::json({0, 1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(j["gyro"]["T"][8], 18.0);
  EXPECT_EQ(j["accel"]["K"], nlohmann::json({1.0, 1.1, 1.2}));
  EXPECT_EQ(j["accel"]["b_m_s2"], nlohmann::json({0.0, -1.0, -2.0}));
  EXPECT_EQ(j["gyro"]["K"], nlohmann::json({2.0, 3.0, 4.0}));
  EXPECT_EQ(j["gyro"]["b_rad_s"], nlohmann::json({0.0, 0.001, 0.002}));
  EXPECT_EQ(j["num_poses"], 18);
}

}  // namespace
