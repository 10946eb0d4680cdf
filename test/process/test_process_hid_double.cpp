// The unmodified forearm-acquire --source hid with the hidapi test double
// (test/hidapi_double/hidapi_double.c) loaded by LD_PRELOAD: the host's real hidapi code opens the
// scripted board, reads its feature report, streams 1- and 2-sample reports at 1 kHz through a
// counter gap and a wrap of the counter and device clock, sees the board fall silent without an
// error (reads return 0), then unplugged (reads return -1, nothing enumerates) and replugged, and
// ends at --duration. Every scripted sample must be on the bus once, in SI from its counts; the
// status must tell each of those stories once. Also: --duration for another source (a replay).
#include "bus/clock.hpp"
#include "bus/lcm_connection.hpp"
#include "support/acquire_listener.hpp"
#include "support/run_command.hpp"

#include "forearm/acquire_status_t.hpp"
#include "forearm/emg_sample_t.hpp"
#include "forearm/imu_sample_t.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

using namespace forearm;
using namespace forearm::test;

namespace {

constexpr double kPi = 3.14159265358979323846;
// The board: ±2000 °/s in 16 bits, ±8 g in 12 bits, 2 samples a report at 1 kHz, EMG 1 µV/count.
constexpr int kGyroDps = 2000, kAccelG = 8, kGyroBits = 16, kAccelBits = 12, kOdr = 1000,
              kEmgLsbNv = 1000;
const char* kSerial = "FA055-DBL7";

struct Sample {
  uint16_t counter;
  uint32_t t_us;
  int gyro[3], accel[3], mag[3];
  int temperature, flags, emg[2];
  bool gap_before;
};

Sample make(int k, uint16_t counter, uint32_t t_us, bool gap_before) {
  Sample s{};
  s.counter = counter;
  s.t_us = t_us;
  s.gyro[0] = 80 * k - 28000;
  s.gyro[1] = -13 * k;
  s.gyro[2] = k % 7 - 3;
  s.accel[0] = 1024 - k;
  s.accel[1] = -2 * k % 2000;
  s.accel[2] = 256;
  s.mag[0] = 16 * (k % 50);
  s.mag[1] = -100;
  s.mag[2] = 7;
  s.temperature = k % 20 - 5;
  s.flags =
      0x08 | 0x10 | 0x20 | (k % 3 == 0 ? 0x04 : 0);  // temperature, EMG 0 and 1; mag every third
  if (k % 50 == 7) s.flags &= ~0x10;           // EMG 0's electrode is off: EMG 1 must still arrive
  if (k % 50 == 8) s.flags &= ~(0x10 | 0x20);  // no EMG measured at all: no EMG message
  s.emg[0] = 10 * k;
  s.emg[1] = 5000 + k;
  s.gap_before = gap_before;
  return s;
}

std::string sample_text(const Sample& s) {
  std::ostringstream o;
  o << s.counter << ' ' << s.t_us;
  for (int v : s.gyro) o << ' ' << v;
  for (int v : s.accel) o << ' ' << v;
  for (int v : s.mag) o << ' ' << v;
  o << ' ' << s.temperature << ' ' << s.flags << ' ' << s.emg[0] << ' ' << s.emg[1];
  return o.str();
}

// The script and the samples it sends, in order.
struct Scenario {
  std::string script;
  std::vector<Sample> samples;
};

Scenario scenario() {
  Scenario sc;
  std::ostringstream o;
  o << "device " << kSerial << "\n";
  o << "feature " << kGyroDps << ' ' << kAccelG << ' ' << kGyroBits << ' ' << kAccelBits << " 2 "
    << kOdr << " 1 0 " << kEmgLsbNv << " 2 " << kSerial << "\n";
  // The counter wraps (65535 -> 0) at k = 136, the µs clock (2^32 -> 0) at k = 150.
  uint16_t counter = 65400;
  uint32_t t = uint32_t(4294967296ull - 150000);
  std::vector<Sample> pending;
  const auto flush = [&](size_t per_report) {
    for (size_t i = 0; i < pending.size(); i += per_report) {
      const size_t n = std::min(per_report, pending.size() - i);
      o << "report 0 " << n;
      for (size_t j = 0; j < n; ++j) o << ' ' << sample_text(pending[i + j]);
      o << "\n";
    }
    sc.samples.insert(sc.samples.end(), pending.begin(), pending.end());
    pending.clear();
  };
  bool gap = false;
  for (int k = 0; k < 700; ++k) {
    if (k == 200) {  // samples 200..202 are lost on the board: the counter and clock step over them
      counter = uint16_t(counter + 3);
      t += 3000;
      gap = true;
    }
    if (k == 100) flush(1);  // the first 100 one sample a report, the rest two
    if (k == 300) {
      flush(2);
      o << "pause 0.8\n";  // the board stops sending, without an error
    }
    if (k == 500) {
      flush(2);
      o << "unplug 0.4\n";  // and then away, for 0.4 s; its clock goes on meanwhile
      counter = uint16_t(counter + 400);
      t += 400000;
      gap = true;
    }
    pending.push_back(make(k, counter, t, gap));
    gap = false;
    counter = uint16_t(counter + 1);
    t += 1000;
  }
  flush(2);
  sc.script = o.str();
  return sc;
}

using Listener = test::AcquireListener;

TEST(HidDouble, TheRealProcessStreamsThroughAGapAWrapASilenceAndAReplug) {
  TempDir dir("hid-double");
  const Scenario sc = scenario();
  const std::string script = dir.path() + "/board.txt", log = dir.path() + "/released.txt";
  std::ofstream(script) << sc.script;
  const std::string url = isolated_lcm_url();
  const std::string prefix = "HIDD" + std::to_string(getpid()) + "_";

  Listener listener(url, prefix);
  CommandOptions opts{30.0, {}, {}};
  opts.env["LD_PRELOAD"] = std::string(FOREARM_HIDAPI_DOUBLE);
  opts.env["FOREARM_HIDAPI_DOUBLE_SCRIPT"] = script;
  opts.env["FOREARM_HIDAPI_DOUBLE_LOG"] = log;
  const CommandResult r =
      run_command({bin("forearm-acquire"), "--source", "hid", "--duration", "4", "--silent-after",
                   "0.5", "--reconnect-initial", "0.05", "--reconnect-max", "0.05", "--lcm-url",
                   url, "--channel-prefix", prefix},
                  opts);
  listener.finish();
  ASSERT_FALSE(r.timed_out) << "--duration 4 did not end the process";
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("published " + std::to_string(sc.samples.size()) + " IMU samples"),
            std::string::npos)
      << r.out;

  // Every sample once, in order, in SI from the datasheet scaling of its counts.
  const double gyro_lsb = kGyroDps / 32768.0 * kPi / 180.0, accel_lsb = kAccelG * 9.80665 / 2048.0;
  ASSERT_EQ(listener.imu.size(), sc.samples.size());
  std::vector<const Sample*> with_emg;
  for (const Sample& e : sc.samples) {
    if (e.flags & 0x30) with_emg.push_back(&e);
  }
  ASSERT_EQ(listener.emg.size(), with_emg.size());
  int gaps = 0;
  for (size_t i = 0; i < sc.samples.size(); ++i) {
    const Sample& e = sc.samples[i];
    const imu_sample_t& m = listener.imu[i];
    SCOPED_TRACE("sample " + std::to_string(i));
    EXPECT_EQ(m.device_id, kSerial);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(m.gyro_rad_s[a], e.gyro[a] * gyro_lsb, 1e-12);
      EXPECT_NEAR(m.accel_m_s2[a], e.accel[a] * accel_lsb, 1e-12);
    }
    EXPECT_DOUBLE_EQ(m.temperature_c, 23.0 + 0.5 * e.temperature);
    const bool mag = e.flags & 0x04;
    EXPECT_EQ((m.flags & imu_sample_t::FLAG_MAG_VALID) != 0, mag);
    if (mag) {
      for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(m.mag_ut[a], e.mag[a] / 16.0);
    }
    EXPECT_EQ((m.flags & imu_sample_t::FLAG_GAP_BEFORE) != 0, e.gap_before);
    gaps += e.gap_before;
    EXPECT_EQ(uint16_t(m.device_counter), e.counter);  // unwrapped, it is the raw counter mod 2^16
    EXPECT_EQ(uint32_t(m.device_time_us), e.t_us);
    if (i >
        0) {  // unwrapped: the counter and clock step by what the raw values step, mod 2^16/2^32
      const Sample& p = sc.samples[i - 1];
      EXPECT_EQ(m.device_counter - listener.imu[i - 1].device_counter,
                int64_t(uint16_t(e.counter - p.counter)));
      EXPECT_EQ(m.device_time_us - listener.imu[i - 1].device_time_us,
                int64_t(uint32_t(e.t_us - p.t_us)));
    }
  }
  // EMG per channel: a channel whose valid bit is clear is NaN and flagged; the other is exact.
  int missing = 0;
  for (size_t i = 0; i < with_emg.size(); ++i) {
    const Sample& e = *with_emg[i];
    const emg_sample_t& g = listener.emg[i];
    SCOPED_TRACE("EMG sample " + std::to_string(i));
    EXPECT_EQ(uint32_t(g.device_time_us), e.t_us);
    ASSERT_EQ(g.num_channels, 2);
    for (int c = 0; c < 2; ++c) {
      if (e.flags & (0x10 << c)) {
        EXPECT_NEAR(g.envelope_v[c], e.emg[c] * kEmgLsbNv * 1e-9, 1e-15);
      } else {
        EXPECT_TRUE(std::isnan(g.envelope_v[c]));
      }
    }
    const bool one_off = (e.flags & 0x30) != 0x30;
    EXPECT_EQ((g.flags & emg_sample_t::FLAG_CHANNEL_MISSING) != 0, one_off);
    missing += one_off;
  }
  EXPECT_EQ(missing, 14);  // k = 7, 57, ..., 657
  EXPECT_EQ(gaps, 2);      // the counter gap, and the samples lost while unplugged
  EXPECT_GT(listener.imu.back().device_counter, 65536);  // it wrapped and went on
  EXPECT_GT(listener.imu.back().device_time_us, int64_t(1) << 32);

  // The status, in order: streaming; silent (no error: still the same connection); streaming;
  // disconnected; streaming after one reconnect; silent after the script; finished at --duration.
  std::vector<std::string> story;
  for (const acquire_status_t& s : listener.status) {
    EXPECT_EQ(s.source, "hid");
    if (s.state != acquire_status_t::STATE_STARTING) EXPECT_EQ(s.device_id, kSerial);
    std::string what = s.state == acquire_status_t::STATE_STARTING    ? "starting"
                       : s.state == acquire_status_t::STATE_FINISHED  ? "finished: " + s.message
                       : s.state == acquire_status_t::STATE_STREAMING ? "streaming"
                       : s.message.rfind("no samples for ", 0) == 0   ? "silent"
                       : s.message.rfind("disconnected: retrying in 0.05 s", 0) == 0
                           ? "disconnected"
                           : "lost: " + s.message;
    if (what == "silent") {
      const double quiet_s = std::stod(s.message.substr(15));
      EXPECT_GE(quiet_s, 0.5) << s.message;  // never before --silent-after
      EXPECT_EQ(s.message.substr(s.message.size() - 2), " s") << s.message;
    }
    if (what == "streaming" && !story.empty() && story.back() == "disconnected") {
      EXPECT_NE(s.message.find("reconnected 1 time"), std::string::npos) << s.message;
    }
    if (story.empty() || story.back() != what) story.push_back(what);
  }
  const std::vector<std::string> told = {
      "starting",     "streaming", "silent", "streaming",
      "disconnected", "streaming", "silent", "finished: --duration 4 s reached"};
  EXPECT_EQ(story, told);
  EXPECT_EQ(listener.status.back().imu_published, int64_t(sc.samples.size()));
  EXPECT_EQ(listener.status.back().device_gaps, 2);
  EXPECT_DOUBLE_EQ(listener.status.back().rate_hz, kOdr);

  // The latency from a report's scheduled release by the double to the IMU message of its first
  // sample on the bus, printed for the record (a figure, not a test).
  std::map<unsigned, int64_t> released;
  std::ifstream in(log);
  unsigned c;
  double us;
  while (in >> c >> us) released[c] = int64_t(us);
  std::vector<double> latency_us;
  for (size_t i = 0; i < listener.imu.size(); ++i) {
    const auto it = released.find(unsigned(uint16_t(listener.imu[i].device_counter)));
    if (it != released.end())
      latency_us.push_back(double(listener.imu_received_us[i] - it->second));
  }
  ASSERT_EQ(latency_us.size(), released.size());
  std::sort(latency_us.begin(), latency_us.end());
  std::printf(
      "hidapi double -> IMU on LCM latency over %zu reports: median %.0f us, p99 %.0f us, max %.0f "
      "us\n",
      latency_us.size(), latency_us[latency_us.size() / 2],
      latency_us[latency_us.size() * 99 / 100], latency_us.back());
}

TEST(HidDouble, DurationEndsAReplayToo) {
  TempDir dir("duration");
  const std::string csv = dir.path() + "/long.csv";
  {
    std::ofstream o(csv);
    o << "t,ax,ay,az,gx,gy,gz\n";
    for (int i = 0; i < 6000; ++i) o << i * 0.1 << ",0,0,9.8,0,0,0\n";  // ten minutes at 10 Hz
  }
  const std::string url = isolated_lcm_url();
  const std::string prefix = "DUR" + std::to_string(getpid()) + "_";
  Listener listener(url, prefix);
  const CommandResult r = run_command({bin("forearm-acquire"), "--replay", csv, "--duration", "1",
                                       "--lcm-url", url, "--channel-prefix", prefix},
                                      CommandOptions{30.0, {}, {}});
  listener.finish();
  ASSERT_FALSE(r.timed_out) << "--duration 1 did not end the replay";
  EXPECT_EQ(r.exit_code, 0) << r.err;
  ASSERT_FALSE(listener.status.empty());
  EXPECT_EQ(int(listener.status.back().state), int(acquire_status_t::STATE_FINISHED));
  EXPECT_EQ(listener.status.back().message, "--duration 1 s reached");
  EXPECT_LT(listener.imu.size(), 6000u);
}

}  // namespace
