// forearm-calibrate's options to the settings of its run, parsed as the app parses them.

#include "tools/calibrate_cli.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace forearm;

namespace {

CalibrateToolSettings settings_from(std::vector<std::string> args) {
  CLI::App app{"test", "forearm-calibrate"};
  CalibrateCliOptions o;
  add_calibrate_options(app, o);
  std::reverse(args.begin(), args.end());  // CLI11 takes them last first
  app.parse(args);
  return calibrate_tool_settings(o);
}

}  // namespace

TEST(CalibrateCli, Defaults) {
  const CalibrateToolSettings s = settings_from({"poses.csv"});
  EXPECT_EQ(s.input, "poses.csv");
  EXPECT_DOUBLE_EQ(s.calibration.g, 9.80665);
  EXPECT_DOUBLE_EQ(s.calibration.detector.min_interval_s, 1.0);
  EXPECT_DOUBLE_EQ(s.calibration.detector.window_s, 0.4);
  EXPECT_TRUE(s.calibration.gyro_fit);
  EXPECT_TRUE(std::isnan(s.reference_c));
  EXPECT_EQ(s.channel, "IMU");
  EXPECT_TRUE(s.out.empty());
  EXPECT_FALSE(s.quiet);
}

TEST(CalibrateCli, OptionsReachTheirSettings) {
  const CalibrateToolSettings s = settings_from({"poses.lcmlog",
                                                 "--g",
                                                 "9.8094",
                                                 "--out",
                                                 "c.json",
                                                 "--summary",
                                                 "s.json",
                                                 "--serial",
                                                 "FA055-0042",
                                                 "--channel",
                                                 "ARM",
                                                 "--temperature-sweep",
                                                 "sweep.csv",
                                                 "--reference-temp",
                                                 "31.5",
                                                 "--min-pose",
                                                 "2",
                                                 "--window",
                                                 "0.5",
                                                 "--no-gyro-fit",
                                                 "--quiet",
                                                 "--xdf-stream",
                                                 "name=ArmIMU",
                                                 "--device-profile",
                                                 "generic-imu"});
  EXPECT_DOUBLE_EQ(s.calibration.g, 9.8094);
  EXPECT_EQ(s.out, "c.json");
  EXPECT_EQ(s.summary, "s.json");
  EXPECT_EQ(s.serial, "FA055-0042");
  EXPECT_EQ(s.channel, "ARM");
  EXPECT_EQ(s.sweep, "sweep.csv");
  EXPECT_DOUBLE_EQ(s.reference_c, 31.5);
  EXPECT_DOUBLE_EQ(s.calibration.detector.min_interval_s, 2.0);
  EXPECT_DOUBLE_EQ(s.calibration.detector.window_s, 0.5);
  EXPECT_FALSE(s.calibration.gyro_fit);
  EXPECT_TRUE(s.quiet);
  EXPECT_EQ(s.xdf_stream, "name=ArmIMU");
  EXPECT_EQ(s.device_profile, "generic-imu");
}

TEST(CalibrateCli, OutOfRangeGravityIsRefused) {
  EXPECT_THROW(settings_from({"poses.csv", "--g", "3"}), CLI::ValidationError);
}
