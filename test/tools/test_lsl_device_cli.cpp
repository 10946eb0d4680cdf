// forearm-lsl-device's options to the stream it announces and the units it sends, without liblsl.

#include "tools/lsl_device_cli.hpp"
#include "common/quaternion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace forearm;

namespace {

LslDeviceSettings settings_from(std::vector<std::string> args) {
  CLI::App app{"test", "forearm-lsl-device"};
  LslDeviceCliOptions o;
  add_lsl_device_options(app, o);
  std::reverse(args.begin(), args.end());  // CLI11 takes them last first
  app.parse(args);
  return lsl_device_settings(o);
}

}  // namespace

TEST(LslDeviceCli, DefaultIsAnImuInDegreesPerSecondAndG) {
  const LslDeviceSettings d = settings_from({});
  EXPECT_EQ(d.signal, LslDeviceSignal::kImu);
  EXPECT_EQ(d.stream.name, "ForearmLslIMU");
  EXPECT_EQ(d.stream.type, "IMU");
  EXPECT_EQ(d.stream.source_id, "ForearmLslIMU-1");
  EXPECT_DOUBLE_EQ(d.stream.nominal_rate_hz, 100.0);
  EXPECT_EQ(d.stream.format, lsl::ChannelFormat::kDouble64);
  ASSERT_EQ(d.stream.channels.size(), 6u);
  EXPECT_EQ(d.stream.channels[0].label, "gx");
  EXPECT_EQ(d.stream.channels[0].unit, "deg/s");
  EXPECT_EQ(d.stream.channels[0].type, "AngularVelocity");
  EXPECT_EQ(d.stream.channels[5].label, "az");
  EXPECT_EQ(d.stream.channels[5].unit, "g");
  ASSERT_EQ(d.si_per_unit.size(), 6u);
  EXPECT_DOUBLE_EQ(d.si_per_unit[0], kPi / 180.0);
  EXPECT_DOUBLE_EQ(d.si_per_unit[5], 9.80665);
}

TEST(LslDeviceCli, EmgStreamsAndTheirUnits) {
  const LslDeviceSettings raw =
      settings_from({"--type", "EMG", "--emg-signal", "raw", "--emg-unit", "uV"});
  EXPECT_EQ(raw.signal, LslDeviceSignal::kEmgRaw);
  EXPECT_EQ(raw.stream.name, "ForearmLslEMG");
  ASSERT_EQ(raw.stream.channels.size(), 2u);
  EXPECT_EQ(raw.stream.channels[1].label, "u2");
  EXPECT_EQ(raw.stream.channels[1].type, "EMG");
  EXPECT_DOUBLE_EQ(raw.si_per_unit[1], 1e-6);
  const LslDeviceSettings envelope = settings_from({"--type", "EMG"});
  EXPECT_EQ(envelope.signal, LslDeviceSignal::kEmgEnvelope);
  EXPECT_EQ(envelope.stream.channels[0].type, "EMGEnvelope");
  EXPECT_DOUBLE_EQ(envelope.si_per_unit[0], 1e-3);
}

TEST(LslDeviceCli, AnnouncementOptions) {
  const LslDeviceSettings d =
      settings_from({"--name", "ArmIMU", "--source-id", "arm-7", "--irregular", "--rate", "500",
                     "--format", "float32", "--no-metadata", "--gyro-unit", "rad/s", "--accel-unit",
                     "m/s^2", "--chunk", "32", "--stop-after", "3"});
  EXPECT_EQ(d.stream.name, "ArmIMU");
  EXPECT_EQ(d.stream.source_id, "arm-7");
  EXPECT_DOUBLE_EQ(d.stream.nominal_rate_hz, 0.0);  // irregular
  EXPECT_DOUBLE_EQ(d.rate_hz, 500.0);
  EXPECT_TRUE(d.irregular);
  EXPECT_EQ(d.stream.format, lsl::ChannelFormat::kFloat32);
  ASSERT_EQ(d.stream.channels.size(), 6u);  // the count stays; labels and units go
  EXPECT_TRUE(d.stream.channels[0].label.empty());
  EXPECT_TRUE(d.stream.channels[0].unit.empty());
  EXPECT_DOUBLE_EQ(d.si_per_unit[0], 1.0);
  EXPECT_DOUBLE_EQ(d.si_per_unit[3], 1.0);
  EXPECT_EQ(d.chunk, 32);
  EXPECT_DOUBLE_EQ(d.stop_after_s, 3.0);
}

TEST(LslDeviceCli, UnknownUnitIsNamed) {
  try {
    si_per_unit("furlong/s", "--gyro-unit");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "--gyro-unit: unit 'furlong/s' is not one of rad/s deg/s m/s^2 g V mV uV");
  }
  EXPECT_THROW(settings_from({"--gyro-unit", "furlong/s"}), CLI::ValidationError);
}
