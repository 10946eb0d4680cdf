// The serial source on a real pseudo-terminal, in this process: which board it takes back after
// an unplug (only the one it first saw), and what it says when the device info is unusable.
#include "acquisition/serial_source.hpp"
#include "bus/clock.hpp"
#include "support/pty_board.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <thread>

using namespace forearm;
using namespace forearm::test;

namespace {

hid::DeviceConfig board(const std::string& serial) {
  hid::DeviceConfig c;
  c.odr_hz = 100;
  c.serial = serial;
  return c;
}

std::vector<uint8_t> sample_frame(uint16_t counter, uint32_t time_us) {
  hid::RawSample s;
  s.counter = counter;
  s.timestamp_us = time_us;
  s.gyro = {int16_t(counter), 0, 0};
  return serial::encode_frame(serial::sample_payload(s));
}

// Reads until `n` samples have come or the source reports `until`, for at most timeout_s.
SourceState read_for(SerialSource& source, std::vector<SourceReading>& out, size_t n,
                     SourceState until, double timeout_s) {
  const int64_t end = bus::monotonic_ns() + int64_t(timeout_s * 1e9);
  SourceState st = SourceState::kStreaming;
  while (bus::monotonic_ns() < end && out.size() < n) {
    st = source.read(out, bus::monotonic_ns() + 50000000);
    if (st == until) break;
  }
  return st;
}

TEST(SerialSource, TakesBackOnlyTheBoardItFirstSaw) {
  TempDir dir("serial-source");
  const std::string link = dir.path() + "/tty";
  auto pty = std::make_unique<PtyBoard>(link);
  std::thread answer([&] {
    if (pty->wait_for_info_request(5.0))
      pty->write(serial::encode_frame(serial::info_payload(board("BOARD-A"))));
  });
  SerialSourceSettings settings;
  settings.backoff_initial_s = 0.02;
  settings.backoff_max_s = 0.05;
  settings.info_timeout_s = 0.5;
  SerialSource source(serial::make_termios_port(link, 115200), settings);
  source.start();
  answer.join();
  EXPECT_EQ(source.device_id(), "BOARD-A");
  EXPECT_DOUBLE_EQ(source.rate_hz(), 100.0);
  for (uint16_t k = 0; k < 5; ++k) pty->write(sample_frame(k, 10000u * k));
  std::vector<SourceReading> out;
  read_for(source, out, 5, SourceState::kDeviceLost, 5.0);
  ASSERT_EQ(out.size(), 5u);
  EXPECT_EQ(out[4].imu.counter, 4);
  EXPECT_EQ(out[4].imu.device_time_us, 40000);

  pty->close();
  EXPECT_EQ(read_for(source, out, 99, SourceState::kDeviceLost, 5.0), SourceState::kDeviceLost);
  EXPECT_EQ(source.message().rfind("disconnected: retrying in 0.02 s; " + link + " went away", 0),
            0u)
      << source.message();

  // Another board on the same path: asked, refused, still lost.
  pty = std::make_unique<PtyBoard>(link);
  std::thread other([&] {
    if (pty->wait_for_info_request(5.0))
      pty->write(serial::encode_frame(serial::info_payload(board("BOARD-B"))));
  });
  bool refused = false;
  for (int i = 0; i < 100 && !refused; ++i) {
    EXPECT_EQ(source.read(out, bus::monotonic_ns() + 50000000), SourceState::kDeviceLost);
    refused = source.message().find(link + " has board 'BOARD-B', not 'BOARD-A' seen first") !=
              std::string::npos;
  }
  other.join();
  EXPECT_TRUE(refused) << source.message();
  EXPECT_EQ(source.stats().reconnects, 0);

  // The first board again: taken back, and its samples follow on (it kept running: 1 s later).
  pty = std::make_unique<PtyBoard>(link);
  std::thread back([&] {
    if (!pty->wait_for_info_request(5.0)) return;
    pty->write(serial::encode_frame(serial::info_payload(board("BOARD-A"))));
  });
  SourceState st = SourceState::kDeviceLost;
  for (int i = 0; i < 200 && st != SourceState::kStreaming; ++i)
    st = source.read(out, bus::monotonic_ns() + 50000000);
  back.join();
  ASSERT_EQ(st, SourceState::kStreaming) << source.message();
  EXPECT_EQ(source.stats().reconnects, 1);
  EXPECT_NE(source.message().find("reconnected 1 time"), std::string::npos) << source.message();
  pty->write(sample_frame(5, 50000));  // same run or taken for a restart: either way onwards
  read_for(source, out, 6, SourceState::kDeviceLost, 5.0);
  ASSERT_EQ(out.size(), 6u);
  EXPECT_GT(out[5].imu.counter, out[4].imu.counter);
  EXPECT_GT(out[5].imu.device_time_us, out[4].imu.device_time_us);
}

TEST(SerialSource, AnUnusableDeviceInfoSaysWhichField) {
  TempDir dir("serial-source-bad");
  const std::string link = dir.path() + "/tty";
  PtyBoard pty(link);
  hid::DeviceConfig c = board("BAD");
  c.accel_range_g = 3;
  std::thread answer([&] {
    if (pty.wait_for_info_request(5.0)) pty.write(serial::encode_frame(serial::info_payload(c)));
  });
  SerialSourceSettings settings;
  settings.info_timeout_s = 2.0;
  SerialSource source(serial::make_termios_port(link, 115200), settings);
  try {
    source.start();
    ADD_FAILURE() << "a range of 3 g accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              link + ": device info: accelerometer range 3 g is not one of 2, 4, 8, 16");
  }
  answer.join();
}

}  // namespace
