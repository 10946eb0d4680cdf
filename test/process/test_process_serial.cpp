// The real forearm-acquire binary with --source serial, reading a real pseudo-terminal whose other
// side a thread of this test drives as a board would: it answers the device-info request and
// sends sample frames at 1 kHz, with garbage, a cut frame and a flipped byte in between; then it
// goes away (the pty closes and its path vanishes) and comes back on a new pty at the same path
// (a symlink, re-pointed, as udev's /dev/serial/by-id names are). The IMU samples on the bus must
// be the SI values of the counts, the damaged frames lost and counted and nothing else, the loss
// reported and the stream resumed. Also the CSV mode, and a bad --port.
#include "acquisition/hid_report.hpp"
#include "acquisition/serial_frame.hpp"
#include "bus/lcm_connection.hpp"
#include "support/acquire_listener.hpp"
#include "support/pty_board.hpp"
#include "support/run_command.hpp"

#include "forearm/acquire_status_t.hpp"
#include "forearm/imu_sample_t.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <mutex>
#include <thread>
#include <unistd.h>

using namespace forearm;
using namespace forearm::test;

namespace {

using Bytes = std::vector<uint8_t>;
using Clock = std::chrono::steady_clock;
constexpr double kPiValue = 3.14159265358979323846;

hid::DeviceConfig board_config() {
  hid::DeviceConfig c;
  c.gyro_range_dps = 1000;
  c.accel_range_g = 8;
  c.odr_hz = 1000;
  c.samples_per_report = 1;
  c.serial = "FA-SER-01";
  return c;
}

hid::RawSample counts(int phase, int k, uint16_t counter, uint32_t time_us) {
  hid::RawSample s;
  s.counter = counter;
  s.timestamp_us = time_us;
  s.gyro = {int16_t(97 * k - 16000), int16_t(-13 * k + 50 * phase), int16_t(0)};
  s.accel = {int16_t(1024), int16_t(-7 * (k % 200)), int16_t(k - 300 * phase)};
  s.temperature = int8_t(k % 30 - 5);
  s.flags = hid::kTemperatureValid;
  if (k % 3 == 0) {
    s.flags |= hid::kMagValid;
    s.mag = {int16_t(8 * k), int16_t(0), int16_t(-320)};
  }
  return s;
}

using Listener = test::AcquireListener;

struct Expected {
  hid::RawSample raw;
  int phase;
  bool gap_before;
};

// Sends `frames` paced at 1 kHz.
void send_paced(PtyBoard& board, const std::vector<Bytes>& frames) {
  const auto start = Clock::now();
  for (size_t i = 0; i < frames.size(); ++i) {
    std::this_thread::sleep_until(start + std::chrono::microseconds(1000 * i));
    board.write(frames[i]);
  }
}

constexpr int kPhase1 = 300, kPhase2 = 200;
constexpr int kGarbageAfter = 50, kCut = 100, kFlipped = 150;

TEST(SerialProcess, FramesOverAPtyWithDamageAndAnUnplugBecomeExactSamples) {
  TempDir dir("serial");
  const std::string link = dir.path() + "/ttyFA";
  const std::string url = isolated_lcm_url();
  const std::string prefix = "SER" + std::to_string(getpid()) + "_";
  Listener listener(url, prefix);
  std::atomic<int> acquire_pid{0};
  std::vector<Expected> expected;
  std::string board_error;

  auto board = std::make_unique<PtyBoard>(link);
  std::thread writer([&] {
    try {
      const Bytes info = serial::encode_frame(serial::info_payload(board_config()));
      if (!board->wait_for_info_request(10.0))
        throw std::runtime_error("no info request from the host");
      board->write(info);
      std::vector<Bytes> frames;
      for (int k = 0; k < kPhase1; ++k) {
        const hid::RawSample s =
            counts(1, k, uint16_t(65400 + k), uint32_t(4294900000u + 1000u * uint32_t(k)));
        Bytes f = serial::encode_frame(serial::sample_payload(s));
        if (k == kCut) {
          f.resize(f.size() / 2);  // the rest never comes; the next frame's delimiter ends it
        } else if (k == kFlipped) {
          f[f.size() / 2] ^= f[f.size() / 2] == 0x01 ? 0x02 : 0x01;
        } else {
          expected.push_back({s, 1, k == kCut + 1 || k == kFlipped + 1});
        }
        if (k == kGarbageAfter) {
          const std::string junk = "boot: hello \xff\xfe\x7f garbage";
          f.insert(f.end(), junk.begin(), junk.end());
        }
        frames.push_back(f);
      }
      send_paced(*board, frames);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      board->close();  // unplugged: the host's reads fail, the path goes
      ::unlink(link.c_str());
      std::this_thread::sleep_for(std::chrono::milliseconds(400));
      board = std::make_unique<PtyBoard>(link);  // plugged in again: a new pty, rebooted board
      if (!board->wait_for_info_request(10.0))
        throw std::runtime_error("no info request after the replug");
      board->write(info);
      frames.clear();
      for (int k = 0; k < kPhase2; ++k) {
        const hid::RawSample s = counts(2, k, uint16_t(k), uint32_t(3000 + 1000 * k));
        expected.push_back({s, 2, k == 0});
        frames.push_back(serial::encode_frame(serial::sample_payload(s)));
      }
      send_paced(*board, frames);
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
    } catch (const std::exception& e) {
      board_error = e.what();
    }
    while (acquire_pid == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ::kill(acquire_pid, SIGINT);
  });
  CommandOptions opts{30.0, {}, {{0.0, [&](int pid) { acquire_pid = pid; }}}};
  const CommandResult r = run_command(
      {bin("forearm-acquire"), "--source", "serial", "--port", link, "--reconnect-initial", "0.05",
       "--reconnect-max", "0.2", "--lcm-url", url, "--channel-prefix", prefix},
      opts);
  writer.join();
  listener.finish();
  ASSERT_TRUE(board_error.empty()) << board_error << "\n" << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("published " + std::to_string(expected.size()) + " IMU samples"),
            std::string::npos)
      << r.out;

  ASSERT_EQ(listener.imu.size(), expected.size());
  const double gyro_lsb = 1000.0 / 32768.0 * kPiValue / 180.0, accel_lsb = 8.0 * 9.80665 / 2048.0;
  int gaps = 0;
  for (size_t i = 0; i < expected.size(); ++i) {
    const imu_sample_t& m = listener.imu[i];
    const Expected& e = expected[i];
    SCOPED_TRACE("sample " + std::to_string(i));
    EXPECT_EQ(m.device_id, "FA-SER-01");
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(m.gyro_rad_s[a], e.raw.gyro[a] * gyro_lsb, 1e-12);
      EXPECT_NEAR(m.accel_m_s2[a], e.raw.accel[a] * accel_lsb, 1e-12);
    }
    EXPECT_DOUBLE_EQ(m.temperature_c, 23.0 + 0.5 * e.raw.temperature);
    const bool mag = e.raw.flags & hid::kMagValid;
    EXPECT_EQ((m.flags & imu_sample_t::FLAG_MAG_VALID) != 0, mag);
    if (mag) {
      EXPECT_DOUBLE_EQ(m.mag_ut[2], -20.0);  // -320 counts of 1/16 µT
    }
    EXPECT_EQ((m.flags & imu_sample_t::FLAG_GAP_BEFORE) != 0, e.gap_before);
    gaps += e.gap_before;
    if (i > 0) {
      const imu_sample_t& p = listener.imu[i - 1];
      EXPECT_GT(m.device_counter, p.device_counter);
      EXPECT_GT(m.device_time_us, p.device_time_us);
      if (!e.gap_before) {
        // Through the 16-bit counter's and the 32-bit clock's wrap: one step, one period.
        EXPECT_EQ(m.device_counter, p.device_counter + 1);
        EXPECT_EQ(m.device_time_us, p.device_time_us + 1000);
      } else if (e.phase == 1) {
        EXPECT_EQ(m.device_counter, p.device_counter + 2);  // exactly the one lost frame
      }
    }
  }
  EXPECT_EQ(gaps, 3);

  bool lost = false, streaming_after = false;
  for (const acquire_status_t& s : listener.status) {
    EXPECT_EQ(s.source, "serial");
    if (s.state == acquire_status_t::STATE_DEVICE_LOST) {
      if (!lost) {
        EXPECT_EQ(s.message.rfind("disconnected: retrying in 0.05 s; " + link + " went away", 0),
                  0u)
            << s.message;
      }
      lost = true;
    }
    if (lost && s.state == acquire_status_t::STATE_STREAMING) streaming_after = true;
  }
  EXPECT_TRUE(lost);
  EXPECT_TRUE(streaming_after);
  ASSERT_FALSE(listener.status.empty());
  const acquire_status_t& last = listener.status.back();
  EXPECT_EQ(int(last.state), int(acquire_status_t::STATE_FINISHED));
  EXPECT_EQ(last.device_gaps, 3);
  EXPECT_EQ(last.imu_published, int64_t(expected.size()));
  EXPECT_DOUBLE_EQ(last.rate_hz, 1000.0);
  // The last status while streaming names the damage: garbage, the cut frame, the flipped byte.
  const acquire_status_t* streaming = nullptr;
  for (const acquire_status_t& s : listener.status) {
    if (s.state == acquire_status_t::STATE_STREAMING) streaming = &s;
  }
  ASSERT_NE(streaming, nullptr);
  EXPECT_NE(streaming->message.find("3 corrupt frames dropped"), std::string::npos)
      << streaming->message;
  EXPECT_NE(streaming->message.find("reconnected 1 time"), std::string::npos) << streaming->message;
}

TEST(SerialProcess, CsvLinesBecomeSiSamplesWithLostLinesFlagged) {
  TempDir dir("serial-csv");
  const std::string link = dir.path() + "/ttyCSV";
  const std::string url = isolated_lcm_url();
  const std::string prefix = "SERCSV" + std::to_string(getpid()) + "_";
  Listener listener(url, prefix);
  std::atomic<int> acquire_pid{0};
  constexpr int kLines = 200, kGarbled = 60, kMissing = 120;
  std::vector<int> expected;  // line numbers that must arrive
  std::string board_error;
  PtyBoard board(link);
  std::thread writer([&] {
    try {
      if (!listener.wait_for_status(10.0))
        throw std::runtime_error("forearm-acquire did not start");
      board.write("t_us,gx,gy,gz,ax,ay,az\r\n");  // what a sketch prints in setup()
      const auto start = Clock::now();
      for (int k = 0; k < kLines; ++k) {
        std::this_thread::sleep_until(start + std::chrono::microseconds(2000 * k));
        if (k == kMissing) continue;
        if (k == kGarbled) {
          board.write("7120000,1.5,-2,3\xff\r\n");
          continue;
        }
        char line[160];
        std::snprintf(line, sizeof line, "%d,%.3f,%d,3.25,%.4f,-1,0.5\r\n", 7000000 + 2000 * k,
                      0.5 * k, -k, 0.001 * k);
        board.write(line);
        expected.push_back(k);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
    } catch (const std::exception& e) {
      board_error = e.what();
    }
    while (acquire_pid == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ::kill(acquire_pid, SIGINT);
  });
  CommandOptions opts{30.0, {}, {{0.0, [&](int pid) { acquire_pid = pid; }}}};
  const CommandResult r = run_command(
      {bin("forearm-acquire"), "--source", "serial", "--port", link, "--serial-format", "csv",
       "--csv-units", "deg/s,g", "--csv-rate", "500", "--lcm-url", url, "--channel-prefix", prefix},
      opts);
  writer.join();
  listener.finish();
  ASSERT_TRUE(board_error.empty()) << board_error << "\n" << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  ASSERT_EQ(listener.imu.size(), expected.size());
  const double deg = kPiValue / 180.0, g = 9.80665;
  for (size_t i = 0; i < expected.size(); ++i) {
    const int k = expected[i];
    const imu_sample_t& m = listener.imu[i];
    SCOPED_TRACE("line " + std::to_string(k));
    EXPECT_EQ(m.device_id, "serial:" + link);
    EXPECT_EQ(m.device_time_us, 7000000 + 2000 * k);
    EXPECT_EQ(m.device_counter, k);  // from the time stamps at 500 Hz: lost lines leave their place
    EXPECT_NEAR(m.gyro_rad_s[0], 0.5 * k * deg, 1e-12);
    EXPECT_NEAR(m.gyro_rad_s[1], -k * deg, 1e-12);
    EXPECT_NEAR(m.gyro_rad_s[2], 3.25 * deg, 1e-12);
    EXPECT_NEAR(m.accel_m_s2[0], 0.001 * k * g, 1e-12);
    EXPECT_NEAR(m.accel_m_s2[1], -g, 1e-12);
    EXPECT_NEAR(m.accel_m_s2[2], 0.5 * g, 1e-12);
    EXPECT_EQ((m.flags & imu_sample_t::FLAG_GAP_BEFORE) != 0,
              k == kGarbled + 1 || k == kMissing + 1);
    EXPECT_EQ(m.flags & imu_sample_t::FLAG_TEMPERATURE_VALID, 0);
  }
  ASSERT_FALSE(listener.status.empty());
  EXPECT_EQ(listener.status.back().device_gaps, 2);
  EXPECT_DOUBLE_EQ(listener.status.back().rate_hz, 500.0);
  const acquire_status_t* streaming = nullptr;
  for (const acquire_status_t& s : listener.status) {
    if (s.state == acquire_status_t::STATE_STREAMING) streaming = &s;
  }
  ASSERT_NE(streaming, nullptr);
  EXPECT_NE(streaming->message.find("1 unreadable line skipped (last: '7120000,1.5,-2,3"),
            std::string::npos)
      << streaming->message;
  EXPECT_NE(streaming->message.find("2 samples missing in 2 gaps"), std::string::npos)
      << streaming->message;
}

void expect_one_line_error(const std::vector<std::string>& args,
                           const std::vector<std::string>& texts) {
  std::vector<std::string> argv = {bin("forearm-acquire")};
  argv.insert(argv.end(), args.begin(), args.end());
  const CommandResult r = run_command(argv, CommandOptions{20.0, {}, {}});
  EXPECT_NE(r.exit_code, 0) << r.out;
  for (const std::string& t : texts)
    EXPECT_NE(r.err.find(t), std::string::npos) << t << " in " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(SerialProcess, BadPortIsOneLineNamingThePortAndWhatToCheck) {
  expect_one_line_error(
      {"--source", "serial", "--port", "/dev/ttyNOSUCH9"},
      {"forearm-acquire: error: cannot open serial port /dev/ttyNOSUCH9: No such file or directory",
       "plugged in", "dialout"});
  TempDir dir("serial-bad");
  const std::string plain = dir.path() + "/not-a-tty";
  std::fclose(std::fopen(plain.c_str(), "w"));
  expect_one_line_error({"--source", "serial", "--port", plain},
                        {"cannot open serial port " + plain + ": not a serial port", "dialout"});
  expect_one_line_error({"--source", "serial"},
                        {"--source serial needs --port, e.g. --port /dev/ttyACM0"});
  expect_one_line_error({"--source", "serial", "--port", "/dev/ttyACM0", "--baud", "12345"},
                        {"--baud 12345 is not a standard rate"});
  expect_one_line_error({"--source", "serial", "--port", plain, "--serial-format", "csv"},
                        {"--serial-format csv needs the columns' units: --csv-units deg/s,g"});
  expect_one_line_error({"--source", "serial", "--port", plain, "--serial-format", "csv",
                         "--csv-units", "deg/s,furlong"},
                        {"--csv-units: unit 'furlong' is not an acceleration"});
  expect_one_line_error({"--port", "/dev/ttyACM0"}, {"--port is for --source serial"});
  // A terminal that never answers with the device info: a board that is not a forearm board.
  PtyBoard silent(dir.path() + "/ttySILENT");
  expect_one_line_error(
      {"--source", "serial", "--port", dir.path() + "/ttySILENT"},
      {"no device-info frame from " + dir.path() + "/ttySILENT within 2 s", "--serial-format csv"});
}

TEST(SerialProcess, HelpShowsTheSerialOptionsWithAnExample) {
  const CommandResult r =
      run_command({bin("forearm-acquire"), "--help"}, CommandOptions{20.0, {}, {}});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* s : {"--port", "--baud", "--serial-format", "--csv-units", "--csv-profile",
                        "--csv-rate", "forearm-acquire --source serial --port /dev/ttyACM0"}) {
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
  }
}

}  // namespace
