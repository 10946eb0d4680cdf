// Stream channels to samples: metadata by label and unit, device profiles, and the errors a
// person sees when neither says enough.

#include "streams/device_profile.hpp"
#include "streams/stream_layout.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace forearm {
namespace {

StreamShape labelled(std::vector<StreamChannel> channels) {
  StreamShape s;
  s.name = "ArmIMU";
  s.channel_count = int(channels.size());
  s.channels = std::move(channels);
  return s;
}

TEST(StreamLayout, FindsAxesByLabelCaseInsensitiveAnyOrderAndConvertsUnits) {
  const StreamShape s = labelled({{"AX", "g"},
                                  {"ay", "g"},
                                  {"az", "G"},
                                  {"battery", "%"},
                                  {"gz", "deg/s"},
                                  {"Gy", "deg/s"},
                                  {"gx", "rad/s"},
                                  {"temp_c", "degC"}});
  const ImuLayout l = imu_layout(s, nullptr);
  EXPECT_EQ(l.gyro, (std::array<int, 3>{6, 5, 4}));
  EXPECT_EQ(l.accel, (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(l.temperature, 7);
  const double v[8] = {0.5, -1.0, 2.0, 99.0, 90.0, -45.0, 0.25, 31.5};
  const ImuSample x = imu_sample(l, v);
  // Independent figures: g_n = 9.80665 m/s² exactly (CGPM 1901), 1° = π/180 rad.
  EXPECT_DOUBLE_EQ(x.accel_m_s2.x(), 0.5 * 9.80665);
  EXPECT_DOUBLE_EQ(x.accel_m_s2.y(), -9.80665);
  EXPECT_DOUBLE_EQ(x.accel_m_s2.z(), 2.0 * 9.80665);
  EXPECT_DOUBLE_EQ(x.gyro_rad_s.x(), 0.25);
  EXPECT_DOUBLE_EQ(x.gyro_rad_s.y(), -M_PI / 4.0);
  EXPECT_DOUBLE_EQ(x.gyro_rad_s.z(), M_PI / 2.0);
  EXPECT_DOUBLE_EQ(x.temperature_c, 31.5);
}

TEST(StreamLayout, WithoutTemperatureChannelTheSampleHasNone) {
  const ImuLayout l = imu_layout(labelled({{"gx", "rad/s"},
                                           {"gy", "rad/s"},
                                           {"gz", "rad/s"},
                                           {"ax", "m/s^2"},
                                           {"ay", "m/s^2"},
                                           {"az", "m/s^2"}}),
                                 nullptr);
  const double v[6] = {1, 2, 3, 4, 5, 6};
  EXPECT_TRUE(std::isnan(imu_sample(l, v).temperature_c));
}

TEST(StreamLayout, AProfileNamesChannelsUnitsAndAxesOfAStreamWithoutMetadata) {
  const DeviceProfile p = parse_device_profile(R"({
    "format": "forearm-device-profile", "version": 1, "name": "test",
    "imu": {"channels": {"gx": 3, "gy": 4, "gz": 5, "ax": 0, "ay": 1, "az": 2},
            "gyro_unit": "deg/s", "accel_unit": "m/s^2", "axes": ["y", "-x", "z"]}})",
                                               "test.json");
  StreamShape s;
  s.name = "bare";
  s.channel_count = 6;  // no desc/channels at all
  const ImuLayout l = imu_layout(s, &*p.imu);
  const double v[6] = {1.0, 2.0, 3.0, 10.0, 20.0, 30.0};
  const ImuSample x = imu_sample(l, v);
  // S_x = device y, S_y = −device x, S_z = device z.
  EXPECT_DOUBLE_EQ(x.accel_m_s2.x(), 2.0);
  EXPECT_DOUBLE_EQ(x.accel_m_s2.y(), -1.0);
  EXPECT_DOUBLE_EQ(x.accel_m_s2.z(), 3.0);
  EXPECT_DOUBLE_EQ(x.gyro_rad_s.x(), 20.0 * M_PI / 180.0);
  EXPECT_DOUBLE_EQ(x.gyro_rad_s.y(), -10.0 * M_PI / 180.0);
}

TEST(StreamLayout, AProfileCanNameTheDevicesOwnLabels) {
  const DeviceProfile p = parse_device_profile(R"({
    "format": "forearm-device-profile", "version": 1, "name": "test",
    "imu": {"channels": {"gx": "GyroX", "gy": "GyroY", "gz": "GyroZ", "ax": "AccX", "ay": "AccY", "az": "AccZ"},
            "gyro_unit": "dps", "accel_unit": "g"}})",
                                               "test.json");
  const ImuLayout l = imu_layout(
      labelled(
          {{"AccX", ""}, {"AccY", ""}, {"AccZ", ""}, {"GyroX", ""}, {"GyroY", ""}, {"GyroZ", ""}}),
      &*p.imu);
  EXPECT_EQ(l.gyro, (std::array<int, 3>{3, 4, 5}));
  EXPECT_DOUBLE_EQ(l.accel_scale[2], 9.80665);
}

TEST(StreamLayout, ErrorsSayWhichChannelAndWhatToDo) {
  try {
    imu_layout(
        labelled(
            {{"gx", "rad/s"}, {"gy", "rad/s"}, {"ax", "g"}, {"ay", "g"}, {"az", "g"}, {"q", ""}}),
        nullptr);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no channel labelled 'gz'"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("device profile"), std::string::npos) << e.what();
  }
  try {
    imu_layout(labelled({{"gx", "rpm"},
                         {"gy", "rad/s"},
                         {"gz", "rad/s"},
                         {"ax", "g"},
                         {"ay", "g"},
                         {"az", "g"}}),
               nullptr);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'rpm' is not an angular rate"), std::string::npos)
        << e.what();
  }
  try {
    imu_layout(
        labelled(
            {{"gx", ""}, {"gy", "rad/s"}, {"gz", "rad/s"}, {"ax", "g"}, {"ay", "g"}, {"az", "g"}}),
        nullptr);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("gx has no unit: give imu.gyro_unit"), std::string::npos)
        << e.what();
  }
}

TEST(StreamLayout, EmgDefaultsToTheFirstTwoChannelsInVolts) {
  StreamShape s = labelled({{"u1", "mV"}, {"u2", "mV"}, {"aux", "V"}});
  const EmgLayout l = emg_layout(s, nullptr);
  EXPECT_EQ(l.channels, (std::array<int, 2>{0, 1}));
  EXPECT_DOUBLE_EQ(l.scale[0], 1e-3);
  EXPECT_FALSE(l.raw);
}

TEST(DeviceProfile, MisspeltOrWrongFieldsAreErrorsNamingFileAndField) {
  const auto error_of = [](const std::string& text) {
    try {
      parse_device_profile(text, "myo.json");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of(R"({"format": "forearm-device-profile", "version": 1, "name": "x",
                         "imu": {"gyro_units": "deg/s"}})")
                .substr(0, 34),
            "myo.json: imu.gyro_units: unknown ");
  EXPECT_NE(error_of(R"({"format": "forearm-device-profile", "version": 1, "name": "x",
                         "imu": {"axes": ["x", "y", "-z"]}})")
                .find("myo.json: imu.axes: these axes make a left-handed frame"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"format": "forearm-device-profile", "version": 1, "name": "x",
                         "imu": {"channels": {"gx": -1}}})")
                .find("myo.json: imu.channels.gx: expected a channel index"),
            std::string::npos);
  EXPECT_NE(
      error_of(R"({"format": "forearm-device-profile", "version": 2, "name": "x", "imu": {}})")
          .find("myo.json: version: this forearm reads version 1"),
      std::string::npos);
  EXPECT_NE(error_of("{not json").find("myo.json: not valid JSON"), std::string::npos);
}

TEST(DeviceProfile, AxesAreASignedPermutationThatIsARotation) {
  const Mat3 m = axes_from_names({"-y", "x", "z"});
  EXPECT_DOUBLE_EQ(m.determinant(), 1.0);
  EXPECT_TRUE((m * m.transpose()).isApprox(Mat3::Identity()));
  EXPECT_THROW(axes_from_names({"x", "x", "z"}), std::invalid_argument);
  EXPECT_THROW(axes_from_names({"x", "w", "z"}), std::invalid_argument);
}

}  // namespace
}  // namespace forearm
