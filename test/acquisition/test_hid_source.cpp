// HidSource over a scripted transport: streaming in SI on the device clock, gaps, counter wrap,
// unplugging mid-stream (DEVICE_LOST, back-off, reconnect, resume), garbage skipped and counted,
// and a missing or garbled feature report refused with the reason.
#include "acquisition/hid_source.hpp"
#include "bus/clock.hpp"
#include "support/fake_hid_transport.hpp"

#include "forearm/imu_sample_t.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace forearm;
using namespace forearm::hid;
using forearm::test::FakeHidScript;
using forearm::test::FakeHidTransport;

namespace {

constexpr double kPiValue = 3.14159265358979323846;

DeviceConfig board_config() {
  DeviceConfig c;
  c.gyro_range_dps = 500;
  c.accel_range_g = 4;
  c.odr_hz = 1000;
  c.serial = "FA055-0001";
  c.emg_channels = 2;
  c.emg_lsb_nv = 1000000;  // 1 mV per count
  return c;
}

std::vector<uint8_t> feature_bytes(const DeviceConfig& c) {
  const Report r = encode_feature_report(c);
  return {r.begin(), r.end()};
}

// Sample k of a synthetic stream: counts that differ per sample and axis.
RawSample synthetic(int64_t k, uint16_t counter, uint32_t time_us) {
  RawSample s;
  s.counter = counter;
  s.timestamp_us = time_us;
  s.gyro = {int16_t(100 * k), int16_t(-7 * k), 300};
  s.accel = {int16_t(512), int16_t(-3 * k), int16_t(k % 2000)};
  s.temperature = int8_t(k % 50);
  s.flags = kTemperatureValid | kEmg0Valid | kEmg1Valid;
  s.emg = {uint16_t(k), uint16_t(2 * k)};
  return s;
}

Report one(const RawSample& s) {
  InputReport in;
  in.samples = {s};
  return encode_input_report(in);
}

struct Rig {
  std::shared_ptr<FakeHidScript> script = std::make_shared<FakeHidScript>();
  HidSourceSettings settings;
  Rig() {
    script->feature = feature_bytes(board_config());
    settings.backoff_initial_s = 0.01;
    settings.backoff_max_s = 0.04;
  }
  std::unique_ptr<HidSource> source() {
    return std::make_unique<HidSource>(std::make_unique<FakeHidTransport>(script), settings);
  }
};

struct Drained {
  std::vector<SourceReading> readings;
  std::vector<SourceState> states;
  std::vector<std::string> lost_messages;
  std::string last_message;
};

// Reads until the source finishes (the script ran out), as the acquire node would.
Drained drain(HidSource& source, int max_calls = 10000) {
  Drained run;
  for (int i = 0; i < max_calls; ++i) {
    const SourceState st = source.read(run.readings, bus::monotonic_ns() + 50000000);
    run.states.push_back(st);
    if (st == SourceState::kDeviceLost) run.lost_messages.push_back(source.message());
    if (st == SourceState::kFinished) break;
  }
  run.last_message = source.message();
  return run;
}

double gyro_si(int count) { return count * 500.0 / 32768.0 * kPiValue / 180.0; }
double accel_si(int count) { return count * 4.0 * 9.80665 / 2048.0; }

TEST(HidSource, StreamsSiSamplesOnTheDeviceClock) {
  Rig rig;
  for (int k = 0; k < 20; k += 2) {
    InputReport in;
    in.samples = {synthetic(k, uint16_t(k), uint32_t(5000 + 1000 * k)),
                  synthetic(k + 1, uint16_t(k + 1), uint32_t(6000 + 1000 * k))};
    rig.script->report(encode_input_report(in));
    if (k == 8) rig.script->timeout();
  }
  auto source = rig.source();
  source->start();
  EXPECT_EQ(source->device_id(), "FA055-0001");
  EXPECT_EQ(source->kind(), "hid");
  EXPECT_DOUBLE_EQ(source->rate_hz(), 1000.0);
  const Drained run = drain(*source);
  ASSERT_EQ(run.readings.size(), 20u);
  EXPECT_EQ(run.states.back(), SourceState::kFinished);
  for (int k = 0; k < 20; ++k) {
    const SourceReading& r = run.readings[size_t(k)];
    EXPECT_EQ(r.imu.counter, k);
    EXPECT_EQ(r.imu.device_time_us, 5000 + 1000 * k);
    EXPECT_NEAR(r.imu.gyro_rad_s.x(), gyro_si(100 * k), 1e-12);
    EXPECT_NEAR(r.imu.gyro_rad_s.y(), gyro_si(-7 * k), 1e-12);
    EXPECT_NEAR(r.imu.gyro_rad_s.z(), gyro_si(300), 1e-12);
    EXPECT_NEAR(r.imu.accel_m_s2.x(), 9.80665, 1e-12);  // 512 counts at ±4 g: 1 g
    EXPECT_NEAR(r.imu.accel_m_s2.y(), accel_si(-3 * k), 1e-12);
    EXPECT_DOUBLE_EQ(r.imu.temperature_c, 23.0 + 0.5 * (k % 50));
    ASSERT_EQ(r.emg_v.size(), 2u);
    EXPECT_NEAR(r.emg_v[1], 2e-3 * k, 1e-12);
    EXPECT_EQ(r.flags, 0) << k;
    EXPECT_FALSE(r.truth.has_value());
  }
  EXPECT_EQ(source->device_gaps(), 0);
  EXPECT_EQ(run.last_message, "");
}

TEST(HidSource, AGapIsFlaggedOnTheSampleAfterIt) {
  Rig rig;
  for (int c : {0, 1, 2, 5, 6})
    rig.script->report(one(synthetic(c, uint16_t(c), uint32_t(1000 * c))));
  auto source = rig.source();
  source->start();
  const Drained run = drain(*source);
  ASSERT_EQ(run.readings.size(), 5u);
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_EQ((run.readings[i].flags & imu_sample_t::FLAG_GAP_BEFORE) != 0, i == 3) << i;
  }
  EXPECT_EQ(run.readings[3].imu.counter, 5);
  EXPECT_EQ(source->device_gaps(), 1);
  EXPECT_EQ(source->stats().missing, 2);
  EXPECT_NE(run.last_message.find("2 samples missing in 1 gaps"), std::string::npos)
      << run.last_message;
}

// docs/hid_protocol.md host rule 6: the counter decides, not the FIFO-overflow bit.
TEST(HidSource, TheFifoOverflowBitFlagsNothingTheCounterStepDoes) {
  Rig rig;
  const auto with_bit = [](const RawSample& s) {
    InputReport in;
    in.samples = {s};
    in.report_flags = kFifoOverflow;
    return encode_input_report(in);
  };
  rig.script->report(one(synthetic(0, 0, 0)));
  rig.script->report(with_bit(synthetic(1, 1, 1000)));  // bit set, counter contiguous: no gap
  rig.script->report(one(synthetic(4, 4, 4000)));       // bit clear, counter steps by 3: a gap
  auto source = rig.source();
  source->start();
  const Drained run = drain(*source);
  ASSERT_EQ(run.readings.size(), 3u);
  EXPECT_EQ(run.readings[1].flags & imu_sample_t::FLAG_GAP_BEFORE, 0);
  EXPECT_NE(run.readings[2].flags & imu_sample_t::FLAG_GAP_BEFORE, 0);
  EXPECT_EQ(source->stats().missing, 2);
}

// Host rule 10: the feature serial names the board; the USB serial is what a reconnect matches.
TEST(HidSource, TheFeatureSerialNamesTheBoardAndTheUsbSerialIsMatched) {
  Rig rig;
  rig.script->device.serial = "USB-7";  // the feature report says FA055-0001
  rig.script->report(one(synthetic(0, 0, 0)));
  rig.script->unplug();
  rig.script->report(one(synthetic(1, 1, 1000)));
  auto source = rig.source();
  source->start();
  EXPECT_EQ(source->device_id(), "FA055-0001");
  const Drained run = drain(*source);
  EXPECT_EQ(run.readings.size(), 2u);  // back after the unplug: the board with USB serial USB-7
  EXPECT_EQ(source->stats().reconnects, 1);
}

// Host rule 11: an EMG channel whose valid bit is clear is NaN; the other one is kept.
TEST(HidSource, AnInvalidEmgChannelIsNanAndTheOtherIsKept) {
  Rig rig;
  RawSample s = synthetic(3, 3, 3000);
  s.flags &= uint8_t(~kEmg1Valid);
  rig.script->report(one(s));
  auto source = rig.source();
  source->start();
  const Drained run = drain(*source);
  ASSERT_EQ(run.readings.size(), 1u);
  ASSERT_EQ(run.readings[0].emg_v.size(), 2u);
  EXPECT_NEAR(run.readings[0].emg_v[0], 3e-3, 1e-15);  // 3 counts at 1 mV
  EXPECT_TRUE(std::isnan(run.readings[0].emg_v[1]));
}

TEST(HidSource, CounterAndClockWrapsAreContinuous) {
  Rig rig;
  const uint32_t t0 = 0xFFFFF830u;  // 2000 µs before the clock wraps
  for (int i = 0; i < 6; ++i) {
    rig.script->report(one(synthetic(i, uint16_t(65533 + i), t0 + uint32_t(1000 * i))));
  }
  auto source = rig.source();
  source->start();
  const Drained run = drain(*source);
  ASSERT_EQ(run.readings.size(), 6u);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(run.readings[size_t(i)].imu.counter, 65533 + i);
    EXPECT_EQ(run.readings[size_t(i)].imu.device_time_us, int64_t(t0) + 1000 * i);
    EXPECT_EQ(run.readings[size_t(i)].flags & imu_sample_t::FLAG_GAP_BEFORE, 0);
  }
  EXPECT_EQ(source->device_gaps(), 0);
}

TEST(HidSource, UnplugMidStreamBacksOffReconnectsAndResumes) {
  Rig rig;
  for (int c = 0; c < 5; ++c)
    rig.script->report(one(synthetic(c, uint16_t(1000 + c), uint32_t(1000000 + 1000 * c))));
  rig.script->unplug();
  // A USB-powered board restarts when replugged: counter and clock begin again at 0.
  for (int c = 0; c < 5; ++c)
    rig.script->report(one(synthetic(c, uint16_t(c), uint32_t(1000 * c))));
  auto source = rig.source();
  source->start();
  rig.script->failing_opens = 3;  // absent for three retries: back-off 0.01, 0.02, 0.04, 0.04
  const int64_t t_start = bus::monotonic_ns();
  const Drained run = drain(*source);
  const double elapsed_s = double(bus::monotonic_ns() - t_start) * 1e-9;
  ASSERT_EQ(run.readings.size(), 10u);
  ASSERT_GE(run.lost_messages.size(), 4u);
  EXPECT_EQ(run.lost_messages.front().rfind("disconnected: retrying in 0.01 s", 0), 0u)
      << run.lost_messages.front();
  // Each failed attempt doubles the delay up to the cap, and the status says so.
  std::vector<std::string> delays;
  for (const std::string& m : run.lost_messages) {
    const std::string d = m.substr(0, m.find(';'));
    if (delays.empty() || delays.back() != d) delays.push_back(d);
  }
  EXPECT_EQ(delays, (std::vector<std::string>{"disconnected: retrying in 0.01 s",
                                              "disconnected: retrying in 0.02 s",
                                              "disconnected: retrying in 0.04 s"}));
  EXPECT_NE(run.lost_messages.back().find("last attempt: no device 1209:A055:FA055-0001 present"),
            std::string::npos)
      << run.lost_messages.back();
  EXPECT_GE(elapsed_s, 0.01 + 0.02 + 0.04 + 0.04 - 0.005);
  EXPECT_EQ(rig.script->opens, 1 + 3 + 1);
  EXPECT_EQ(rig.script->feature_reads, 2);  // read again at the reconnect
  // Streaming resumed in the same source; counter and clock kept increasing across the restart.
  const SourceReading& last_before = run.readings[4];
  const SourceReading& first_after = run.readings[5];
  EXPECT_NE(first_after.flags & imu_sample_t::FLAG_GAP_BEFORE, 0);
  EXPECT_GT(first_after.imu.counter, last_before.imu.counter);
  EXPECT_GT(first_after.imu.device_time_us, last_before.imu.device_time_us);
  for (size_t i = 6; i < 10; ++i) {
    EXPECT_EQ(run.readings[i].imu.counter, run.readings[i - 1].imu.counter + 1);
    EXPECT_EQ(run.readings[i].imu.device_time_us, run.readings[i - 1].imu.device_time_us + 1000);
    EXPECT_EQ(run.readings[i].flags & imu_sample_t::FLAG_GAP_BEFORE, 0);
  }
  EXPECT_EQ(source->stats().disconnects, 1);
  EXPECT_EQ(source->stats().reconnects, 1);
  EXPECT_EQ(source->stats().restarts, 1);
  EXPECT_EQ(source->device_gaps(), 1);
  EXPECT_NE(run.last_message.find("reconnected 1 time"), std::string::npos) << run.last_message;
  // DEVICE_LOST came between streaming before and streaming after.
  const auto lost = std::find(run.states.begin(), run.states.end(), SourceState::kDeviceLost);
  ASSERT_NE(lost, run.states.end());
  EXPECT_NE(std::find(lost, run.states.end(), SourceState::kStreaming), run.states.end());
}

TEST(HidSource, ABoardThatKeptRunningThroughAGlitchKeepsItsExactCount) {
  Rig rig;
  for (int c = 0; c < 3; ++c)
    rig.script->report(one(synthetic(c, uint16_t(c), uint32_t(1000 * c))));
  rig.script->unplug();
  // Counter and clock ran on by 100 ms; the outage (one 10 ms back-off) is shorter than that
  // but of the same order, so this is the same run and exactly 99 samples are missing.
  rig.script->report(one(synthetic(3, 102, 102000)));
  rig.script->report(one(synthetic(4, 103, 103000)));
  rig.settings.backoff_initial_s = 0.06;
  auto source = rig.source();
  source->start();
  const Drained run = drain(*source);
  ASSERT_EQ(run.readings.size(), 5u);
  EXPECT_EQ(run.readings[3].imu.counter, 102);
  EXPECT_EQ(run.readings[3].imu.device_time_us, 102000);
  EXPECT_NE(run.readings[3].flags & imu_sample_t::FLAG_GAP_BEFORE, 0);
  EXPECT_EQ(source->stats().missing, 99);
  EXPECT_EQ(source->stats().restarts, 0);
}

TEST(HidSource, GarbageReportsAreSkippedAndCountedWithoutAGap) {
  Rig rig;
  rig.script->report(one(synthetic(0, 0, 0)));
  rig.script->bytes({0x01, 0x01, 0x01});  // truncated
  Report wrong_id = one(synthetic(1, 1, 1000));
  wrong_id[0] = 0x07;
  rig.script->report(wrong_id);
  Report v2 = one(synthetic(1, 1, 1000));
  v2[1] = 2;
  rig.script->report(v2);
  Report too_many = one(synthetic(1, 1, 1000));
  too_many[2] = 9;
  rig.script->report(too_many);
  rig.script->bytes(std::vector<uint8_t>(64, 0xA5));  // noise
  rig.script->bytes({});                              // empty
  rig.script->report(one(synthetic(1, 1, 1000)));
  rig.script->report(one(synthetic(2, 2, 2000)));
  rig.script->report(one(synthetic(2, 2, 2000)));  // the same sample twice
  rig.script->report(one(synthetic(3, 3, 3000)));
  auto source = rig.source();
  source->start();
  const Drained run = drain(*source);
  ASSERT_EQ(run.readings.size(), 4u);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(run.readings[i].imu.counter, int64_t(i));
    EXPECT_EQ(run.readings[i].flags & imu_sample_t::FLAG_GAP_BEFORE, 0);
  }
  EXPECT_EQ(source->stats().malformed, 6);
  EXPECT_EQ(source->stats().duplicates, 1);
  EXPECT_EQ(source->device_gaps(), 0);
  EXPECT_NE(run.last_message.find(
                "6 malformed reports skipped (last: input report is 0 bytes, expected 64)"),
            std::string::npos)
      << run.last_message;
  EXPECT_NE(run.last_message.find("1 duplicate samples dropped"), std::string::npos)
      << run.last_message;
}

TEST(HidSource, SaturationIsFlagged) {
  Rig rig;
  RawSample s = synthetic(0, 0, 0);
  s.gyro[1] = 32767;
  rig.script->report(one(s));
  s = synthetic(1, 1, 1000);
  s.accel[0] = -2048;
  rig.script->report(one(s));
  auto source = rig.source();
  source->start();
  const Drained run = drain(*source);
  ASSERT_EQ(run.readings.size(), 2u);
  EXPECT_EQ(run.readings[0].flags, imu_sample_t::FLAG_GYRO_SATURATED);
  EXPECT_EQ(run.readings[1].flags, imu_sample_t::FLAG_ACCEL_SATURATED);
}

TEST(HidSource, AMissingFeatureReportIsAClearError) {
  Rig rig;
  rig.script->feature.reset();
  auto source = rig.source();
  try {
    source->start();
    FAIL() << "start() accepted a device without a feature report";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "cannot read the feature report of 1209:A055: broken pipe");
  }
  EXPECT_FALSE(rig.script->is_open);  // closed again
}

TEST(HidSource, AGarbledFeatureReportIsAClearError) {
  Rig rig;
  DeviceConfig c = board_config();
  c.gyro_range_dps = 300;
  rig.script->feature = feature_bytes(c);
  EXPECT_THROW(
      {
        try {
          rig.source()->start();
        } catch (const std::runtime_error& e) {
          EXPECT_NE(std::string(e.what()).find("gyro range 300 deg/s is not one of"),
                    std::string::npos)
              << e.what();
          throw;
        }
      },
      std::runtime_error);
  rig.script->feature = std::vector<uint8_t>(10, 0x02);
  try {
    rig.source()->start();
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("feature report is 10 bytes, expected 64"),
              std::string::npos)
        << e.what();
  }
  c = board_config();
  c.version = 2;
  rig.script->feature = feature_bytes(c);
  try {
    rig.source()->start();
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("protocol version 2; this driver speaks version 1"),
              std::string::npos)
        << e.what();
  }
}

TEST(HidSource, NoDeviceAtStartIsAClearError) {
  Rig rig;
  rig.script->failing_opens = 1;
  try {
    rig.source()->start();
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "no device 1209:A055 present");
  }
}

TEST(HidSource, AGarbledFeatureReportAtReconnectKeepsRetryingAndSaysWhy) {
  Rig rig;
  rig.script->report(one(synthetic(0, 0, 0)));
  rig.script->unplug();
  rig.script->report(one(synthetic(1, 1, 1000)));
  auto source = rig.source();
  source->start();
  std::vector<SourceReading> out;
  EXPECT_EQ(source->read(out, bus::monotonic_ns() + 50000000), SourceState::kDeviceLost);
  ASSERT_EQ(out.size(), 1u);
  DeviceConfig c = board_config();
  c.accel_range_g = 5;
  rig.script->feature = feature_bytes(c);
  std::string message;
  for (int i = 0; i < 20 && message.find("accelerometer range 5 g") == std::string::npos; ++i) {
    EXPECT_EQ(source->read(out, bus::monotonic_ns() + 50000000), SourceState::kDeviceLost);
    message = source->message();
  }
  EXPECT_NE(message.find("disconnected: retrying in"), std::string::npos) << message;
  EXPECT_NE(message.find("accelerometer range 5 g"), std::string::npos) << message;
  rig.script->feature = feature_bytes(board_config());  // firmware fixed, plugged in again
  const Drained run = drain(*source);
  ASSERT_EQ(run.readings.size(), 1u);
  EXPECT_EQ(source->stats().reconnects, 1);
}

TEST(HidSource, ReconnectsOnlyToTheSameBoard) {
  Rig rig;
  rig.script->report(one(synthetic(0, 0, 0)));
  rig.script->unplug();
  rig.script->report(one(synthetic(1, 1, 1000)));
  auto source = rig.source();
  source->start();
  std::vector<SourceReading> out;
  source->read(out, bus::monotonic_ns() + 50000000);
  rig.script->device.serial = "OTHER-BOARD";  // another board with the same VID:PID
  for (int i = 0; i < 5; ++i)
    EXPECT_EQ(source->read(out, bus::monotonic_ns() + 50000000), SourceState::kDeviceLost);
  EXPECT_NE(source->message().find("no device 1209:A055:FA055-0001 present"), std::string::npos)
      << source->message();
  EXPECT_EQ(out.size(), 1u);
}

}  // namespace
