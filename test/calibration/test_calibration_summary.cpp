// forearm-calibrate's summary as a plain function: on a simulated ten-pose calibration, the
// summary reports what the calibration found, in the units its field names say.

#include "calibration/calibration_summary.hpp"
#include "support/calibration_data.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace forearm;
using namespace forearm::test;

TEST(CalibrationSummary, ReportsTheResultInTheUnitsItsFieldsName) {
  CalibrationRecordSettings rs;
  rs.poses = 10;
  rs.seed = 4;
  const auto rec = simulate_calibration(rs);
  CalibrationSettings cs;
  cs.g = 9.81;
  cs.detector.window_s = 0.5;
  const CalibrationResult r = calibrate_imu(rec.samples, cs);
  ImuCalibration cal = r.calibration();
  cal.device_serial = "FA055-0042";
  const nlohmann::json j = calibration_summary_json(r, cal, cs, "poses.csv", false);

  EXPECT_EQ(j["input"], "poses.csv");
  EXPECT_EQ(j["device_serial"], "FA055-0042");
  EXPECT_DOUBLE_EQ(j["g_m_s2"].get<double>(), 9.81);
  EXPECT_DOUBLE_EQ(j["static_detection"]["window_s"].get<double>(), 0.5);
  EXPECT_EQ(j["static_detection"]["intervals_found"], 10);
  ASSERT_EQ(j["static_detection"]["intervals"].size(), 10u);
  const auto& a = j["accel"];
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(a["K"][i].get<double>(), r.accel.model.scale[i]);
    EXPECT_DOUBLE_EQ(a["b"][i].get<double>(), r.accel.model.bias[i]);
  }
  EXPECT_NEAR(a["misalignment_deg"]["alpha_zx"].get<double>(),
              r.accel.misalignment_rad[2] * 180.0 / 3.14159265358979323846, 1e-12);
  EXPECT_NEAR(a["held_out"]["mae_after_g"].get<double>(), r.held_out.accel_mae_after_m_s2 / 9.81,
              1e-15);
  EXPECT_EQ(a["poses"], 10);
  EXPECT_EQ(j["gyro"]["misalignment_deg"].size(), 6u);
  EXPECT_EQ(j["gyro"]["fitted"], r.gyro_fitted);
  EXPECT_TRUE(j["temperature"].is_null());
  EXPECT_EQ(j["has_temperature"], false);
}

TEST(CalibrationSummary, WriterNamesThePathItCannotWrite) {
  try {
    write_calibration_summary("/nonexistent/forearm/summary.json", nlohmann::json::object());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/forearm/summary.json"), std::string::npos);
  }
}
