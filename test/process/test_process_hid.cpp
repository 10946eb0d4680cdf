// The real forearm-acquire binary with the HID source, driven by a capture file this test writes
// with the reference encoder (what the board's firmware would send): a gap, a garbage report and
// an unplug with the board rebooting. The IMU samples on the bus must be the SI values of the
// counts, on the device clock, with the gaps flagged; the status must say "disconnected" and then
// stream again in the same process. Also: --list, --hid-capture fidelity, and bad input.
#include "acquisition/hid_capture.hpp"
#include "acquisition/hid_report.hpp"
#include "bus/lcm_connection.hpp"
#include "support/acquire_listener.hpp"
#include "support/run_command.hpp"

#include "forearm/acquire_status_t.hpp"
#include "forearm/emg_sample_t.hpp"
#include "forearm/imu_sample_t.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <thread>

using namespace forearm;
using namespace forearm::test;

namespace {

constexpr double kPiValue = 3.14159265358979323846;
constexpr int kPhase1 = 60, kPhase2 = 60;
constexpr int kGapFirst = 30, kGapLen = 3;  // samples 30, 31, 32 never arrive

hid::DeviceConfig board() {
  hid::DeviceConfig c;
  c.gyro_range_dps = 500;
  c.accel_range_g = 4;
  c.odr_hz = 200;
  c.samples_per_report = 2;
  c.emg_channels = 2;
  c.emg_lsb_nv = 1000000;
  c.serial = "FA055-PROC";
  return c;
}

// The counts of the k-th sample of a phase, distinct per sample and axis.
hid::RawSample counts(int phase, int k, uint16_t counter, uint32_t time_us) {
  hid::RawSample s;
  s.counter = counter;
  s.timestamp_us = time_us;
  s.gyro = {int16_t(311 * k - 9000), int16_t(-17 * k + 40 * phase), int16_t(1000 * phase + k)};
  s.accel = {int16_t(512), int16_t(-11 * k), int16_t(3 * k - 100 * phase)};
  s.temperature = int8_t(k % 40 - 10);
  s.flags = hid::kTemperatureValid | hid::kEmg0Valid | hid::kEmg1Valid;
  s.emg = {uint16_t(k), uint16_t(100 + k)};
  if (k % 2 == 0) {  // every other sample carries a magnetometer reading
    s.flags |= hid::kMagValid;
    s.mag = {int16_t(16 * k), int16_t(-8 * k), int16_t(400)};
  }
  return s;
}

struct Expected {
  hid::RawSample raw;
  int phase;
  bool gap_before;
};

// The capture, and what forearm-acquire must publish from it, sample for sample.
hid::Capture make_capture(std::vector<Expected>& expected) {
  hid::Capture cap;
  cap.device = {hid::kVendorId, hid::kProductId, "FA055-PROC", "forearm lab", "forearm IMU", ""};
  int64_t t = 0;
  const auto feature = hid::encode_feature_report(board());
  const auto add_reports = [&](std::vector<hid::RawSample> samples) {
    for (size_t i = 0; i < samples.size(); i += 2) {
      hid::InputReport in;
      in.samples.assign(samples.begin() + long(i),
                        samples.begin() + long(std::min(i + 2, samples.size())));
      const hid::Report r = hid::encode_input_report(in);
      t += 10000;  // two samples at 200 Hz
      cap.records.push_back({'I', t, {r.begin(), r.end()}});
      if (i == 20)
        cap.records.push_back({'I', t, std::vector<uint8_t>(20, 0x01)});  // truncated garbage
    }
  };
  cap.records.push_back({'F', 0, {feature.begin(), feature.end()}});
  std::vector<hid::RawSample> phase1;
  for (int k = 0; k < kPhase1; ++k) {
    if (k >= kGapFirst && k < kGapFirst + kGapLen) continue;
    phase1.push_back(counts(1, k, uint16_t(1000 + k), uint32_t(5000000 + 5000 * k)));
    expected.push_back({phase1.back(), 1, k == kGapFirst + kGapLen});
  }
  add_reports(phase1);
  t += 10000;
  cap.records.push_back({'D', t, {}});
  t += 300000;  // unplugged for 0.3 s; the board reboots: counter and clock start again
  cap.records.push_back({'F', t, {feature.begin(), feature.end()}});
  std::vector<hid::RawSample> phase2;
  for (int k = 0; k < kPhase2; ++k) {
    phase2.push_back(counts(2, k, uint16_t(k), uint32_t(2000 + 5000 * k)));
    expected.push_back({phase2.back(), 2, k == 0});
  }
  add_reports(phase2);
  return cap;
}

using Listener = test::AcquireListener;

TEST(HidProcess, ReplaysACaptureWithAGapAndAnUnplugIntoSiSamplesOnTheBus) {
  TempDir dir("hid");
  std::vector<Expected> expected;
  const hid::Capture cap = make_capture(expected);
  const std::string cap_path = dir.path() + "/board.hidcap";
  const std::string recapture_path = dir.path() + "/again.hidcap";
  hid::write_capture(cap_path, cap);
  const std::string url = isolated_lcm_url();
  const std::string prefix = "HID" + std::to_string(getpid()) + "_";

  Listener listener(url, prefix);
  const CommandResult r = run_command(
      {bin("forearm-acquire"), "--source", "hid", "--hid-replay", cap_path, "--hid-capture",
       recapture_path, "--reconnect-initial", "0.05", "--lcm-url", url, "--channel-prefix", prefix},
      CommandOptions{30.0, {}, {}});
  listener.finish();
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("published " + std::to_string(expected.size()) + " IMU samples"),
            std::string::npos)
      << r.out;

  // Every sample, in order, in SI from the datasheet scaling of its counts.
  ASSERT_EQ(listener.imu.size(), expected.size());
  const double gyro_lsb = 500.0 / 32768.0 * kPiValue / 180.0, accel_lsb = 4.0 * 9.80665 / 2048.0;
  int gaps = 0;
  for (size_t i = 0; i < expected.size(); ++i) {
    const imu_sample_t& m = listener.imu[i];
    const Expected& e = expected[i];
    SCOPED_TRACE("sample " + std::to_string(i));
    EXPECT_EQ(m.seq, int64_t(i));
    EXPECT_EQ(m.device_id, "FA055-PROC");
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(m.gyro_rad_s[a], e.raw.gyro[a] * gyro_lsb, 1e-12);
      EXPECT_NEAR(m.accel_m_s2[a], e.raw.accel[a] * accel_lsb, 1e-12);
    }
    EXPECT_DOUBLE_EQ(m.temperature_c, 23.0 + 0.5 * e.raw.temperature);
    EXPECT_NE(m.flags & imu_sample_t::FLAG_TEMPERATURE_VALID, 0);
    EXPECT_EQ(m.flags & imu_sample_t::FLAG_SIMULATED, 0);
    EXPECT_EQ((m.flags & imu_sample_t::FLAG_GAP_BEFORE) != 0, e.gap_before);
    const bool mag = e.raw.flags & hid::kMagValid;
    EXPECT_EQ((m.flags & imu_sample_t::FLAG_MAG_VALID) != 0, mag);
    if (mag) {
      for (int a = 0; a < 3; ++a)
        EXPECT_DOUBLE_EQ(m.mag_ut[a], e.raw.mag[a] / 16.0);  // 1/16 µT per count
    } else {
      EXPECT_TRUE(std::isnan(m.mag_ut[0]));
    }
    gaps += e.gap_before;
    if (e.phase == 1) {  // the board's own counter and clock, as sent
      EXPECT_EQ(m.device_counter, e.raw.counter);
      EXPECT_EQ(m.device_time_us, int64_t(e.raw.timestamp_us));
    }
    if (i > 0) {
      const imu_sample_t& p = listener.imu[i - 1];
      EXPECT_GT(m.device_counter, p.device_counter);
      EXPECT_GT(m.device_time_us, p.device_time_us);
      if (!e.gap_before) {
        EXPECT_EQ(m.device_counter, p.device_counter + 1);
        EXPECT_EQ(m.device_time_us, p.device_time_us + 5000);  // the device's period, not arrival
      }
    }
  }
  EXPECT_EQ(gaps, 2);
  // The gap's size is known exactly from the counter.
  EXPECT_EQ(listener.imu[kGapFirst].device_counter - listener.imu[kGapFirst - 1].device_counter,
            kGapLen + 1);
  ASSERT_EQ(listener.emg.size(), expected.size());
  EXPECT_NEAR(listener.emg[5].envelope_v[1], (100 + 5) * 1e-3, 1e-12);

  // The status told the story: streaming, disconnected with a retry, streaming again, finished.
  ASSERT_FALSE(listener.status.empty());
  bool lost = false, streaming_after = false;
  for (const acquire_status_t& s : listener.status) {
    EXPECT_EQ(s.source, "hid");
    if (s.state == acquire_status_t::STATE_DEVICE_LOST) {
      if (!lost) {
        EXPECT_EQ(s.message.rfind("disconnected: retrying in 0.05 s", 0), 0u) << s.message;
      }
      lost = true;
    }
    if (lost && s.state == acquire_status_t::STATE_STREAMING) {
      streaming_after = true;
      EXPECT_NE(s.message.find(
                    "1 malformed report skipped (last: input report is 20 bytes, expected 64)"),
                std::string::npos)
          << s.message;
      EXPECT_NE(s.message.find("reconnected 1 time"), std::string::npos) << s.message;
    }
  }
  EXPECT_TRUE(lost);
  EXPECT_TRUE(streaming_after);
  const acquire_status_t& last = listener.status.back();
  EXPECT_EQ(int(last.state), int(acquire_status_t::STATE_FINISHED));
  EXPECT_EQ(last.device_gaps, 2);
  EXPECT_EQ(last.imu_published, int64_t(expected.size()));
  EXPECT_DOUBLE_EQ(last.rate_hz, 200.0);

  // --hid-capture wrote the same reports and events back, so the replay can be replayed.
  const hid::Capture again = hid::read_capture(recapture_path);
  EXPECT_EQ(again.device.serial, "FA055-PROC");
  ASSERT_EQ(again.records.size(), cap.records.size());
  for (size_t i = 0; i < cap.records.size(); ++i) {
    EXPECT_EQ(again.records[i].kind, cap.records[i].kind) << i;
    EXPECT_EQ(again.records[i].bytes, cap.records[i].bytes) << i;
  }
}

TEST(HidProcess, ListSaysWhenNoBoardIsPluggedIn) {
  const CommandResult r =
      run_command({bin("forearm-acquire"), "--list"}, CommandOptions{20.0, {}, {}});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(
      r.out,
      "no forearm IMU found (looked for 1209:A055); is it plugged in? see docs/hid_protocol.md\n");
}

TEST(HidProcess, ListShowsTheBoardOfACapture) {
  TempDir dir("hid-list");
  std::vector<Expected> expected;
  hid::write_capture(dir.path() + "/c.hidcap", make_capture(expected));
  const CommandResult r =
      run_command({bin("forearm-acquire"), "--list", "--hid-replay", dir.path() + "/c.hidcap"},
                  CommandOptions{20.0, {}, {}});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("1209:A055  FA055-PROC"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("forearm IMU"), std::string::npos) << r.out;
}

// One line on stderr naming the problem, and a non-zero exit.
void expect_one_line_error(const std::vector<std::string>& args, const std::string& text) {
  std::vector<std::string> argv = {bin("forearm-acquire")};
  argv.insert(argv.end(), args.begin(), args.end());
  const CommandResult r = run_command(argv, CommandOptions{20.0, {}, {}});
  EXPECT_NE(r.exit_code, 0) << r.out;
  EXPECT_NE(r.err.find(text), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(HidProcess, BadInputIsOneClearLine) {
  expect_one_line_error(
      {"--source", "hid"},
      "forearm-acquire: error: no forearm IMU found (looked for 1209:A055); is it plugged in?");
  expect_one_line_error({"--source", "hid", "--device", "12:zz"},
                        "--device: '12:zz' is not VID:PID[:SERIAL]");
  expect_one_line_error({"--source", "hid", "--device", "1209A055"},
                        "--device: '1209A055' is not VID:PID[:SERIAL]");
  expect_one_line_error({"--source", "hid", "--hid-replay", "/nonexistent/x.hidcap"},
                        "cannot open the HID capture '/nonexistent/x.hidcap'");
  {  // an option value CLI11 rejects: its own message (plus its "Run with --help" hint)
    const CommandResult r =
        run_command({bin("forearm-acquire"), "--source", "usb"}, CommandOptions{20.0, {}, {}});
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.err.find("--source: usb not in {sim,hid,serial,lsl,replay}"), std::string::npos)
        << r.err;
  }
  TempDir dir("hid-bad");
  const std::string bad = dir.path() + "/bad.hidcap";
  std::ofstream(bad) << "forearm-hid-capture 1\ndevice 1209:A055 X\nF 0 02 zz\n";
  expect_one_line_error({"--source", "hid", "--hid-replay", bad},
                        "HID capture '" + bad + "' line 3: 'zz' is not a hex byte");
  // The capture holds another board than the one asked for.
  std::vector<Expected> expected;
  const std::string good = dir.path() + "/good.hidcap";
  hid::write_capture(good, make_capture(expected));
  expect_one_line_error({"--source", "hid", "--hid-replay", good, "--device", "1209:A055:OTHER"},
                        "no forearm IMU found (looked for 1209:A055:OTHER)");
}

TEST(HidProcess, HelpShowsTheHidOptionsWithAnExample) {
  const CommandResult r =
      run_command({bin("forearm-acquire"), "--help"}, CommandOptions{20.0, {}, {}});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* s : {"--source", "--list", "--device", "--hid-capture", "--hid-replay",
                        "--reconnect-initial", "forearm-acquire --source hid --device 1209:A055"}) {
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
  }
}

}  // namespace
