// forearm-acquire's serial options: the CSV columns' layout from --csv-units or a device profile
// (the same resolution as any stream's, streams/stream_layout), and the option checks' texts.
#include "acquisition/serial_cli.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <fstream>

using namespace forearm;

namespace {

constexpr double kPiValue = 3.14159265358979323846;

TEST(SerialCli, CsvUnitsScaleTheColumnsToSi) {
  SerialCliOptions o;
  o.csv_units = "deg/s,g";
  const ImuLayout l = csv_layout(o);
  EXPECT_EQ(l.gyro, (std::array<int, 3>{1, 2, 3}));
  EXPECT_EQ(l.accel, (std::array<int, 3>{4, 5, 6}));
  EXPECT_DOUBLE_EQ(l.gyro_scale[2], kPiValue / 180.0);
  EXPECT_DOUBLE_EQ(l.accel_scale[0], 9.80665);
  const double line[7] = {0, 90, 0, 0, 0, 0, 1};
  const ImuSample s = imu_sample(l, line);
  EXPECT_NEAR(s.gyro_rad_s.x(), kPiValue / 2, 1e-15);
  EXPECT_NEAR(s.accel_m_s2.z(), 9.80665, 1e-15);
}

TEST(SerialCli, ADeviceProfileGivesUnitsAndAxes) {
  test::TempDir dir("serial-cli");
  const std::string path = dir.path() + "/board.json";
  std::ofstream(path)
      << R"({"format": "forearm-device-profile", "version": 1, "name": "upside-down",
    "imu": {"gyro_unit": "rad/s", "accel_unit": "m/s^2", "axes": ["x", "-y", "-z"]}})";
  SerialCliOptions o;
  o.format = "csv";
  o.csv_profile = path;
  const double line[7] = {0, 0.1, 0.2, 0.3, 1, 2, 3};
  const ImuSample s = imu_sample(csv_layout(o), line);
  EXPECT_NEAR(s.gyro_rad_s.x(), 0.1, 1e-15);
  EXPECT_NEAR(s.gyro_rad_s.y(), -0.2, 1e-15);
  EXPECT_NEAR(s.gyro_rad_s.z(), -0.3, 1e-15);
  EXPECT_NEAR(s.accel_m_s2.y(), -2, 1e-15);
  // The profile wins over --csv-units, as for any stream.
  o.csv_units = "deg/s,g";
  EXPECT_NEAR(imu_sample(csv_layout(o), line).gyro_rad_s.x(), 0.1, 1e-15);
}

TEST(SerialCli, BadOptionsSayWhatIsExpected) {
  SerialCliOptions o;
  o.csv_units = "deg/s";
  try {
    csv_layout(o);
    ADD_FAILURE() << "one unit accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--csv-units 'deg/s' is not GYRO,ACCEL (e.g. deg/s,g)");
  }
  o.csv_units = "rpm,g";
  try {
    csv_layout(o);
    ADD_FAILURE() << "rpm accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--csv-units: unit 'rpm' is not an angular rate"),
              std::string::npos)
        << e.what();
  }
  SerialCliOptions frames;
  frames.port = "/dev/ttyACM0";
  frames.csv_rate_hz = 100;
  EXPECT_THROW(check_serial_options(frames, "serial"),
               std::invalid_argument);  // CSV option without csv
  frames.csv_rate_hz = 0;
  EXPECT_NO_THROW(check_serial_options(frames, "serial"));
  EXPECT_THROW(check_serial_options(frames, "hid"), std::invalid_argument);
}

}  // namespace
