// The firmware's board logic (firmware/board/imu_board.c) run on the host with the BMX055
// register model and a simulated clock and USB endpoint; every report goes through the host's
// parser and sample clock (src/acquisition/hid_report.*, hid_sample_clock.*), so what is
// checked is what forearm-acquire would make of the board: every sample accounted for, the
// FIFO-overflow flag and the counter step agreeing, two samples per report when the host is late.
#include "../firmware/board/imu_board.h"
#include "acquisition/hid_report.hpp"
#include "acquisition/hid_sample_clock.hpp"
#include "support/bmx055_model.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <vector>

namespace forearm {
namespace {

struct Rig {
  test::Bmx055Model chip;
  bmx_i2c bus = chip.bus();
  fa_board board{};
  fa_config config{};
  hid::DeviceConfig host_config;
  hid::SampleClock clock;
  uint32_t now_us = 5000;               // the device clock; starts anywhere
  std::vector<hid::RawSample> samples;  // as the host parsed them
  std::vector<hid::Step> steps;
  std::vector<int> samples_per_report;
  int overflow_reports = 0;
  uint16_t emg_value[2] = {0, 0};

  explicit Rig(uint16_t odr = 1000, uint8_t emg_channels = 0) {
    config.gyro_range_dps = 2000;
    config.accel_range_g = 4;
    config.gyro_bits = 16;
    config.accel_bits = 12;
    config.samples_per_report = 2;
    config.odr_hz = odr;
    config.firmware_major = 1;
    config.emg_channels = emg_channels;
    config.emg_lsb_nv = emg_channels ? 4882813 : 0;
    std::strcpy(config.serial, "FA055-TEST");
    board.read_emg = [](void* ctx, uint8_t ch) { return static_cast<Rig*>(ctx)->emg_value[ch]; };
    board.emg_ctx = this;
    EXPECT_EQ(fa_board_init(&board, &bus, &config, now_us), BMX_OK);
    uint8_t feature[FA_REPORT_SIZE];
    fa_encode_feature_report(feature, &config);
    const auto parsed = hid::parse_feature_report(feature, sizeof feature);
    EXPECT_TRUE(parsed.ok()) << parsed.reason;
    host_config = parsed.value;
  }

  // The host polls the endpoint; one report per poll at most, as one interrupt IN per frame.
  void usb_poll() {
    uint8_t report[FA_REPORT_SIZE];
    if (!fa_board_take_report(&board, report)) return;
    const auto parsed = hid::parse_input_report(report, sizeof report, host_config);
    ASSERT_TRUE(parsed.ok()) << parsed.reason;
    samples_per_report.push_back(int(parsed.value.samples.size()));
    if (parsed.value.report_flags & hid::kFifoOverflow) ++overflow_reports;
    for (const auto& s : parsed.value.samples) {
      samples.push_back(s);
      steps.push_back(hid::step(clock, s.counter, s.timestamp_us, host_config.odr_hz));
    }
  }

  // Runs the main loop for `us` microseconds, the loop taking `loop_us` per pass, the host polling
  // every `poll_us` (0: never).
  void run(uint32_t us, uint32_t loop_us, uint32_t poll_us,
           const std::function<void(uint32_t)>& each = {}) {
    uint32_t next_poll = now_us;
    for (uint32_t end = now_us + us; int32_t(end - now_us) > 0; now_us += loop_us) {
      if (each) each(now_us);
      fa_board_poll(&board, now_us);
      if (poll_us && int32_t(now_us - next_poll) >= 0) {
        usb_poll();
        next_poll += poll_us;
      }
    }
  }

  int64_t gaps() const {
    int64_t missing = 0;
    for (const auto& s : steps) missing += s.missing;
    return missing;
  }
};

TEST(FirmwareBoard, StreamsEverySampleAtTheOutputRate) {
  Rig rig(1000);
  int k = 0;
  rig.run(2000000, 50, 1000, [&](uint32_t) {
    rig.chip.set_gyro_counts(k % 30000, -(k % 1000), 7);
    ++k;
  });
  ASSERT_GE(rig.samples.size(), 1999u);
  EXPECT_EQ(rig.gaps(), 0);
  EXPECT_EQ(rig.overflow_reports, 0);
  for (size_t i = 1; i < rig.samples.size(); ++i) {
    ASSERT_EQ(rig.steps[i].kind, hid::StepKind::kNext) << i;
    // Device time steps by the period (the loop's 50 us granularity).
    const int64_t dt = rig.steps[i].time_us - rig.steps[i - 1].time_us;
    ASSERT_GE(dt, 950) << i;
    ASSERT_LE(dt, 1050) << i;
    ASSERT_TRUE(rig.samples[i].flags & hid::kTemperatureValid);
  }
  // The counter crossed its 16-bit wrap? Not in 2 s at 1 kHz; it started at 0.
  EXPECT_EQ(rig.samples.front().counter, 0);
  for (int n : rig.samples_per_report) EXPECT_EQ(n, 1);
}

TEST(FirmwareBoard, PacksTwoSamplesPerReportWhenTheHostIsLate) {
  Rig rig(1000);
  rig.run(100000, 50, 2000);  // the host polls every 2 ms
  ASSERT_GE(rig.samples.size(), 98u);
  EXPECT_EQ(rig.gaps(), 0);
  EXPECT_EQ(rig.overflow_reports, 0);
  int two = 0;
  for (int n : rig.samples_per_report) two += n == 2;
  EXPECT_GE(two, int(rig.samples_per_report.size()) - 2);
}

TEST(FirmwareBoard, QueueOverflowIsFlaggedAndTheCounterSaysHowManyWereLost) {
  Rig rig(1000);
  // Streaming, the host polls at 0, 1, ... 19 ms; it does not poll for 40 ms and comes back at
  // 60 ms, after the sample of that instant: samples 20 ... 60 ms, 41 of them, wait for one poll
  // and 16 fit in the queue.
  rig.run(20000, 50, 1000);
  rig.run(40000, 50, 0);
  const size_t before = rig.samples.size();
  rig.run(50000, 50, 1000);
  ASSERT_GT(rig.samples.size(), before);
  EXPECT_EQ(rig.overflow_reports, 1);
  EXPECT_EQ(rig.gaps(), 41 - int(FA_QUEUE_LENGTH));
  EXPECT_EQ(rig.board.samples_lost, uint32_t(41 - FA_QUEUE_LENGTH));
  // The gap sits between the last sample sent before the stall and the oldest one kept.
  int gap_steps = 0;
  for (const auto& s : rig.steps) gap_steps += s.kind == hid::StepKind::kGap;
  EXPECT_EQ(gap_steps, 1);
}

TEST(FirmwareBoard, AStalledLoopSkipsTheCounterValuesOfTheMissedPeriods) {
  Rig rig(200);  // 5 ms period
  rig.run(50000, 100, 1000);
  // The loop is away for 27 ms. Of the sampling slots that come due meanwhile, the first is
  // taken late, when the loop is back; the others are lost.
  const uint32_t due_in = rig.board.next_due_us - rig.now_us;
  const int64_t slots = (27000 - int64_t(due_in)) / 5000 + 1;
  rig.now_us += 27000;
  rig.run(50000, 100, 1000);
  EXPECT_EQ(rig.gaps(), slots - 1);
  EXPECT_GE(slots - 1, 4);
  EXPECT_EQ(rig.overflow_reports, 1);
  for (const auto& s : rig.steps) ASSERT_NE(s.kind, hid::StepKind::kDuplicate);
}

TEST(FirmwareBoard, CounterAndClockWrapAsTheHostUnwrapsThem) {
  Rig rig(1000);
  rig.board.counter = 65530;
  rig.now_us = 0xFFFFFFFFu - 3500;
  rig.board.next_due_us = rig.now_us;
  rig.run(20000, 50, 1000);
  ASSERT_GE(rig.samples.size(), 19u);
  EXPECT_EQ(rig.gaps(), 0);
  bool wrapped = false;
  for (size_t i = 1; i < rig.samples.size(); ++i) {
    EXPECT_EQ(rig.steps[i].counter, rig.steps[i - 1].counter + 1);
    EXPECT_GT(rig.steps[i].time_us, rig.steps[i - 1].time_us);
    wrapped |= rig.samples[i].counter < rig.samples[i - 1].counter;
  }
  EXPECT_TRUE(wrapped);
}

TEST(FirmwareBoard, SensorValuesAndSaturationReachTheHost) {
  Rig rig(100);
  rig.chip.set_accel_counts(2047, -100, 5);
  rig.chip.set_gyro_counts(100, -32768, 0);
  rig.chip.set_temperature_count(-46);
  rig.run(30000, 100, 1000);
  ASSERT_FALSE(rig.samples.empty());
  const hid::RawSample& s = rig.samples.back();
  EXPECT_EQ(s.accel[0], 2047);
  EXPECT_EQ(s.accel[1], -100);
  EXPECT_EQ(s.gyro[1], -32768);
  EXPECT_EQ(s.temperature, -46);
  EXPECT_TRUE(s.flags & hid::kGyroSaturated);
  EXPECT_TRUE(s.flags & hid::kAccelSaturated);
  EXPECT_FALSE(s.flags & hid::kMagValid);  // the magnetometer is not read
  const hid::SiSample si = hid::to_si(s, rig.host_config);
  EXPECT_DOUBLE_EQ(si.temperature_c, 0.0);
}

TEST(FirmwareBoard, EmgInputsAreSampledWithTheirValidBits) {
  for (uint8_t channels : {0, 1, 2}) {
    Rig rig(1000, channels);
    rig.emg_value[0] = 512;
    rig.emg_value[1] = 1023;
    rig.run(5000, 50, 1000);
    ASSERT_FALSE(rig.samples.empty());
    const hid::RawSample& s = rig.samples.back();
    EXPECT_EQ(bool(s.flags & hid::kEmg0Valid), channels >= 1);
    EXPECT_EQ(bool(s.flags & hid::kEmg1Valid), channels >= 2);
    EXPECT_EQ(s.emg[0], channels >= 1 ? 512 : 0);
    EXPECT_EQ(s.emg[1], channels >= 2 ? 1023 : 0);
    const hid::SiSample si = hid::to_si(s, rig.host_config);
    if (channels == 2) {
      ASSERT_EQ(si.emg_v.size(), 2u);
      EXPECT_NEAR(si.emg_v[0], 2.5, 1e-6);  // 512 of 1024 counts over 5 V
      EXPECT_NEAR(si.emg_v[1], 1023 * 5.0 / 1024, 1e-6);
    }
  }
}

TEST(FirmwareBoard, AReadErrorSpendsItsSlotAndTheHostSeesTheGap) {
  Rig rig(1000);
  rig.run(10000, 50, 1000);
  rig.chip.fail_next_transfers(1);
  rig.run(10000, 50, 1000);
  EXPECT_EQ(rig.board.read_errors, 1u);
  EXPECT_EQ(rig.gaps(), 1);
  EXPECT_EQ(rig.overflow_reports, 1);
}

TEST(FirmwareBoard, ALostImuIsFoundAgainAndTheOutageCountedInTheCounter) {
  Rig rig(1000);
  rig.run(10000, 50, 1000);
  rig.chip.fail_next_transfers(1000000);  // the wire comes loose
  rig.run(200000, 50, 1000);
  EXPECT_FALSE(rig.board.imu_ok);
  EXPECT_EQ(rig.board.read_errors, FA_MAX_READ_ERRORS);
  // Plugged back; the main loop re-initialises (firmware/avr: once a second).
  rig.chip.fail_next_transfers(0);
  ASSERT_EQ(fa_board_init(&rig.board, &rig.bus, &rig.config, rig.now_us), BMX_OK);
  rig.run(10000, 50, 1000);
  // Every millisecond slot of the outage is missing, no more, no less: the host's count of
  // missing samples plus what it received covers the whole run.
  const int64_t span_ms = rig.steps.back().counter - rig.steps.front().counter + 1;
  EXPECT_EQ(span_ms, int64_t(rig.samples.size()) + rig.gaps());
  const int64_t span_us = rig.steps.back().time_us - rig.steps.front().time_us;
  EXPECT_NEAR(double(span_ms - 1), span_us / 1000.0, 1.5);
  for (const auto& st : rig.steps) ASSERT_FALSE(st.restarted);
}

TEST(FirmwareBoard, EmgLsbOfTheFeatureReport) {
  EXPECT_EQ(fa_adc_lsb_nv(3300, 12), 805664u);   // docs/hid_protocol.md's example
  EXPECT_EQ(fa_adc_lsb_nv(5000, 10), 4882813u);  // the 32u4 on 5 V: 4.8828125 mV
  EXPECT_EQ(fa_adc_lsb_nv(2560, 10), 2500000u);  // the internal 2.56 V reference
}

TEST(FirmwareBoard, WithoutAnImuNothingIsSent) {
  test::Bmx055Model chip(0, 0);
  const bmx_i2c bus = chip.bus();
  fa_board board{};
  fa_config config{};
  config.odr_hz = 1000;
  config.gyro_range_dps = 2000;
  config.accel_range_g = 4;
  config.samples_per_report = 2;
  EXPECT_EQ(fa_board_init(&board, &bus, &config, 0), BMX_NO_ACCEL);
  uint8_t report[FA_REPORT_SIZE];
  for (uint32_t t = 0; t < 10000; t += 100) {
    fa_board_poll(&board, t);
    EXPECT_EQ(fa_board_take_report(&board, report), 0);
  }
}

}  // namespace
}  // namespace forearm
