// The replay source on its own (no bus): CSV parsing with bad lines named by file:line, log
// replay keeping device timestamps, counters, flags, truth and EMG, pacing in real time versus
// as fast as possible, truncated and corrupt logs replayed up to the damage, and the CSV export
// reading back to the same values.
#include "acquisition/replay_cli.hpp"
#include "acquisition/replay_source.hpp"
#include "bus/clock.hpp"
#include "support/run_command.hpp"

#include "forearm/emg_sample_t.hpp"
#include "forearm/imu_sample_t.hpp"
#include "forearm/imu_truth_t.hpp"

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace forearm;
using namespace forearm::test;
namespace fs = std::filesystem;

namespace {

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}

std::vector<SourceReading> replay_all(ReplaySource& source) {
  std::vector<SourceReading> all;
  for (int guard = 0; guard < 100000; ++guard) {
    if (source.read(all, bus::monotonic_ns() + 50000000) == SourceState::kFinished) return all;
  }
  ADD_FAILURE() << "replay never finished";
  return all;
}

std::vector<SourceReading> replay_file(const std::string& path,
                                       const std::string& channel = "IMU") {
  ReplaySource source(open_replay(path, channel), 0.0);
  return replay_all(source);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

// ---- CSV --------------------------------------------------------------------------------------

TEST(ReplayCsv, ReadsDocumentedColumnsWithCommentsAndKeepsTimestamps) {
  TempDir dir("replay-csv");
  const std::string path = dir.path() + "/rec.csv";
  write_file(path,
             "# recorded on the bench\n"
             "t,ax,ay,az,gx,gy,gz,temp\n"
             "10.000,0.1,0.2,9.8,0.01,-0.02,0.03,25.5\n"
             "# a comment between rows\n"
             "10.001,0.11,0.21,9.81,0.011,-0.021,0.031,25.6\n"
             "10.002 , 1e-3 ,2,3,4,5,6,26\n");
  ReplaySource source(open_replay(path, "IMU"), 0.0);
  EXPECT_EQ(source.kind(), "replay");
  EXPECT_EQ(source.device_id(), "csv:rec.csv");
  EXPECT_NEAR(source.rate_hz(), 1000.0, 1e-6);
  const auto all = replay_all(source);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].imu.device_time_us, 10000000);
  EXPECT_EQ(all[1].imu.device_time_us, 10001000);
  EXPECT_EQ(all[2].imu.device_time_us, 10002000);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(all[i].imu.counter, i);  // the row index
  EXPECT_EQ(all[0].imu.accel_m_s2, Vec3(0.1, 0.2, 9.8));
  EXPECT_EQ(all[1].imu.gyro_rad_s, Vec3(0.011, -0.021, 0.031));
  EXPECT_EQ(all[2].imu.accel_m_s2.x(), 1e-3);
  EXPECT_EQ(all[1].imu.temperature_c, 25.6);
  EXPECT_FALSE(all[0].truth);
  EXPECT_TRUE(all[0].emg_v.empty());
  EXPECT_EQ(source.device_gaps(), 0);
  EXPECT_NE(source.message().find("replayed 3 IMU samples"), std::string::npos) << source.message();
  EXPECT_TRUE(source.warning().empty());
}

TEST(ReplayCsv, WithoutTemperatureColumnTheTemperatureIsInvalid) {
  TempDir dir("replay-csv");
  const std::string path = dir.path() + "/a.csv";
  write_file(path, "t,ax,ay,az,gx,gy,gz\n0,1,2,3,4,5,6\n0.01,1,2,3,4,5,6\n");
  const auto all = replay_file(path);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_TRUE(std::isnan(all[0].imu.temperature_c));
}

TEST(ReplayCsv, GapsAreReplayedAndFlagged) {
  TempDir dir("replay-csv");
  const std::string path = dir.path() + "/gap.csv";
  write_file(path,
             "t,ax,ay,az,gx,gy,gz\n0,0,0,0,0,0,0\n0.01,0,0,0,0,0,0\n0.02,0,0,0,0,0,0\n0.05,0,0,0,0,"
             "0,0\n0.06,0,0,0,0,0,0\n");
  ReplaySource source(open_replay(path, "IMU"), 0.0);
  const auto all = replay_all(source);
  ASSERT_EQ(all.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(bool(all[i].flags & imu_sample_t::FLAG_GAP_BEFORE), i == 3) << i;
  }
  EXPECT_EQ(source.device_gaps(), 1);
}

struct BadCsv {
  const char* text;
  const char* expected;  // after "<path>"
};

TEST(ReplayCsv, ABadLineIsNamedByFileLineAndField) {
  const BadCsv cases[] = {
      {"t,ax,ay,az,gx,gy,gz\n0,0,0,0,0,0,0\n0.01,0,0,0,0,x,0\n",
       ":3: field 'gy' is not a number: 'x'"},
      {"# c\nt,ax,ay,az,gx,gy,gz\n0,0,0,0,0,0,0\n# c\n0.01,0,0,0,0,0\n",
       ":5: 6 fields, expected 7 as in the header"},
      {"t,ax,ay,az,gx,gy,gz\n0,0,0,0,0,0,0\n0.01,0,0,0,0,0,0,7\n",
       ":3: more fields than the 7 of the header"},
      {"t,ax,ay,az,gx,gy,gz\n0,0,0,0,0,0,0\n0.01,0,,0,0,0,0\n",
       ":3: field 'ay' is empty, expected a number"},
      {"t,ax,ay,az,gx,gy,gz\n0,0,0,0,0,0,0\n0.01,nan,0,0,0,0,0\n", ":3: field 'ax' is NaN"},
      {"t,ax,ay,az,gx,gy,gz\n0,0,0,0,0,0,0\n0.01,0,0,0,0,0,0\n0.005,0,0,0,0,0,0\n",
       ":4: timestamp 0.005 s does not increase"},
      {"t,ax,ay,az,gx,gy,gz\n0,0,0,0,0,0,0\n\n0.01,0,0,0,0,0,0\n", ":4: data after a blank line"},
      {"t,ax,ay,az,gx,gy,gz,wx\n0,0,0,0,0,0,0,0\n", ":1: column 8: unknown column 'wx'"},
      {"t,ax,ay,az,gx,gy\n0,0,0,0,0,0\n0.01,0,0,0,0,0\n", "': the header has no column 'gz'"},
      {"# only a comment\n", ":2: no header line"},
  };
  TempDir dir("replay-bad");
  int i = 0;
  for (const BadCsv& c : cases) {
    const std::string path = dir.path() + "/bad" + std::to_string(i++) + ".csv";
    write_file(path, c.text);
    const std::string err = error_of([&] { open_replay(path, "IMU"); });
    EXPECT_NE(err.find(path + c.expected), std::string::npos) << "case " << i << ": " << err;
    EXPECT_EQ(err.find('\n'), std::string::npos) << err;  // one line
  }
}

TEST(ReplayCsv, NeitherCsvNorLogIsAClearError) {
  TempDir dir("replay-bad");
  const std::string path = dir.path() + "/x.dat";
  write_file(path, "hello");
  EXPECT_NE(error_of([&] { open_replay(path, "IMU"); }).find("neither a .csv"), std::string::npos);
}

// ---- pacing -----------------------------------------------------------------------------------

std::string write_csv_record(const std::string& dir, double seconds, double rate) {
  const std::string path = dir + "/pace.csv";
  std::ofstream f(path);
  f << "t,ax,ay,az,gx,gy,gz\n";
  const int n = int(std::llround(seconds * rate));
  for (int k = 0; k <= n; ++k) f << 5.0 + k / rate << ",0,0,9.8,0,0,0\n";
  return path;
}

// Release time of every reading, relative to the first read() call.
std::vector<double> release_times(ReplaySource& source, std::vector<SourceReading>& all) {
  std::vector<double> t;
  const int64_t start = bus::monotonic_ns();
  for (;;) {
    const size_t before = all.size();
    const SourceState s = source.read(all, bus::monotonic_ns() + 20000000);
    const double now = double(bus::monotonic_ns() - start) * 1e-9;
    for (size_t i = before; i < all.size(); ++i) t.push_back(now);
    if (s == SourceState::kFinished) return t;
  }
}

TEST(ReplayPacing, RealTimeFollowsTheDeviceClockAndSpeedZeroDoesNotWait) {
  TempDir dir("replay-pace");
  const std::string path = write_csv_record(dir.path(), 0.3, 1000.0);

  ReplaySource real_time(open_replay(path, "IMU"), 1.0);
  std::vector<SourceReading> all;
  const std::vector<double> t = release_times(real_time, all);
  ASSERT_EQ(all.size(), 301u);
  EXPECT_GE(t.back(), 0.299);
  EXPECT_LT(t.back(), 0.45);  // generous: a busy CI machine
  // No sample leaves before its time (relative to the first), and none lags far behind.
  double worst_early = 0, worst_late = 0;
  for (size_t k = 0; k < t.size(); ++k) {
    const double due = double(all[k].imu.device_time_us - all[0].imu.device_time_us) * 1e-6;
    worst_early = std::max(worst_early, due - t[k]);
    worst_late = std::max(worst_late, t[k] - due);
  }
  EXPECT_LT(worst_early, 0.001);
  EXPECT_LT(worst_late, 0.1);

  ReplaySource twice(open_replay(path, "IMU"), 2.0);
  all.clear();
  const double t2 = release_times(twice, all).back();
  EXPECT_GE(t2, 0.149);
  EXPECT_LT(t2, 0.3);

  ReplaySource fast(open_replay(path, "IMU"), 0.0);
  all.clear();
  const double t0 = release_times(fast, all).back();
  EXPECT_EQ(all.size(), 301u);
  EXPECT_LT(t0, 0.1);
}

TEST(ReplayPacing, ANegativeSpeedIsRejected) {
  TempDir dir("replay-pace");
  const std::string path = write_csv_record(dir.path(), 0.01, 1000.0);
  EXPECT_NE(error_of([&] { ReplaySource(open_replay(path, "IMU"), -1.0); }).find("--speed"),
            std::string::npos);
}

// ---- logs -------------------------------------------------------------------------------------

struct LogWriter {
  explicit LogWriter(const std::string& path) : log(path, "w") {}
  template <typename T>
  int64_t write(const std::string& channel, const T& m) {
    std::vector<uint8_t> buf(m.getEncodedSize());
    m.encode(buf.data(), 0, int(buf.size()));
    lcm::LogEvent e;
    e.timestamp = ++utime;
    e.channel = channel;
    e.datalen = int32_t(buf.size());
    e.data = buf.data();
    log.writeEvent(&e);
    std::fflush(log.getFilePtr());
    return int64_t(ftello(log.getFilePtr()));  // offset after this event, independent of LogReader
  }
  lcm::LogFile log;
  int64_t utime = 1000;
};

imu_sample_t imu_message(int64_t k, int64_t counter) {
  imu_sample_t m{};
  m.utime = 1700000000000000 + k;
  m.seq = k;
  m.device_time_us = 123456789 + counter * 2000;  // 500 Hz
  m.device_counter = counter;
  m.device_id = "BOARD-7";
  for (int i = 0; i < 3; ++i) {
    m.gyro_rad_s[i] = 0.1 * i + 1e-3 * k + 1.0 / 3.0;
    m.accel_m_s2[i] = 9.80665 * (i == 2) - 1e-4 * k + M_PI * 1e-7;
    m.mag_ut[i] = NAN;
  }
  m.temperature_c = 24.0 + 0.01 * k;
  m.flags = imu_sample_t::FLAG_TEMPERATURE_VALID | imu_sample_t::FLAG_SIMULATED;
  return m;
}

// n samples on P_IMU with truth and EMG beside each, a counter gap before sample 5, and noise
// on another channel. Returns the offset after each written event.
std::vector<int64_t> write_session_log(const std::string& path, int n, bool truth_first = false) {
  LogWriter w(path);
  std::vector<int64_t> ends;
  for (int k = 0; k < n; ++k) {
    const int64_t counter = k < 5 ? k : k + 3;
    imu_sample_t m = imu_message(k, counter);
    if (k == 5) m.flags |= imu_sample_t::FLAG_GAP_BEFORE;
    imu_truth_t t{};
    t.seq = k;
    t.device_time_us = m.device_time_us;
    t.q_ns[0] = 1;
    t.q_ns[3] = 1e-3 * k;
    t.q_sb[0] = 1;
    t.omega_s_rad_s[2] = 0.5 + k;
    t.temperature_c = 24;
    t.motion = "demo";
    emg_sample_t e{};
    e.device_time_us = m.device_time_us;
    e.device_id = "BOARD-7";
    e.num_channels = 2;
    e.envelope_v = {0.1 * k, 0.2 * k};
    if (truth_first) ends.push_back(w.write("P_IMU_TRUTH", t));
    ends.push_back(w.write("P_IMU", m));
    if (!truth_first) ends.push_back(w.write("P_IMU_TRUTH", t));
    ends.push_back(w.write("P_EMG", e));
    if (k % 10 == 0) ends.push_back(w.write("P_OTHER", e));
  }
  return ends;
}

// 0-based index of sample k's IMU event in write_session_log (IMU written first).
size_t imu_event_index(int k) {
  size_t i = 0;
  for (int j = 0; j < k; ++j) i += 3 + (j % 10 == 0 ? 1 : 0);
  return i;
}

TEST(ReplayLog, KeepsDeviceTimesCountersValuesTruthAndEmg) {
  TempDir dir("replay-log");
  const std::string path = dir.path() + "/s.lcmlog";
  write_session_log(path, 40);
  std::string motion;
  ReplayCliOptions o;
  o.file = path;
  o.speed = 0;
  o.channel = "P_IMU";
  std::unique_ptr<SampleSource> source = make_replay_source(o, bus::NodeOptions{}, &motion);
  EXPECT_EQ(source->kind(), "replay");
  EXPECT_EQ(source->device_id(), "BOARD-7");
  EXPECT_EQ(motion, "demo");
  EXPECT_NEAR(source->rate_hz(), 500.0, 1e-6);
  std::vector<SourceReading> all;
  while (source->read(all, bus::monotonic_ns() + 50000000) != SourceState::kFinished) {}
  ASSERT_EQ(all.size(), 40u);
  for (int k = 0; k < 40; ++k) {
    const imu_sample_t m = imu_message(k, k < 5 ? k : k + 3);
    const SourceReading& r = all[k];
    EXPECT_EQ(r.imu.device_time_us, m.device_time_us) << k;
    EXPECT_EQ(r.imu.counter, m.device_counter) << k;
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(r.imu.gyro_rad_s[i], m.gyro_rad_s[i]);
      EXPECT_EQ(r.imu.accel_m_s2[i], m.accel_m_s2[i]);
    }
    EXPECT_EQ(r.imu.temperature_c, m.temperature_c);
    EXPECT_TRUE(r.flags & imu_sample_t::FLAG_SIMULATED);
    EXPECT_EQ(bool(r.flags & imu_sample_t::FLAG_GAP_BEFORE), k == 5);
    ASSERT_TRUE(r.truth) << k;
    EXPECT_EQ(r.truth->omega_s_rad_s.z(), 0.5 + k);
    EXPECT_EQ(r.truth->q_ns.z(), 1e-3 * k);
    ASSERT_EQ(r.emg_v.size(), 2u) << k;
    EXPECT_EQ(r.emg_v[1], 0.2 * k);
  }
  EXPECT_EQ(source->device_gaps(), 1);
}

TEST(ReplayLog, TruthLoggedBeforeItsSampleStillFindsIt) {
  TempDir dir("replay-log");
  const std::string path = dir.path() + "/s.lcmlog";
  write_session_log(path, 20, /*truth_first=*/true);
  const auto all = replay_file(path, "P_IMU");
  ASSERT_EQ(all.size(), 20u);
  for (int k = 0; k < 20; ++k) {
    ASSERT_TRUE(all[k].truth) << k;
    EXPECT_EQ(all[k].truth->omega_s_rad_s.z(), 0.5 + k);
  }
}

TEST(ReplayLog, AChannelWithoutSamplesIsAnErrorListingTheChannels) {
  TempDir dir("replay-log");
  const std::string path = dir.path() + "/s.lcmlog";
  write_session_log(path, 3);
  const std::string err = error_of([&] { open_replay(path, "IMU"); });
  EXPECT_NE(err.find("no imu_sample_t events on channel 'IMU'"), std::string::npos) << err;
  EXPECT_NE(err.find("P_IMU (3)"), std::string::npos) << err;
  EXPECT_NE(err.find("--replay-channel"), std::string::npos) << err;
}

TEST(ReplayLog, ATruncatedLogReplaysTheIntactPartAndSaysWhereItStopped) {
  TempDir dir("replay-log");
  const std::string path = dir.path() + "/s.lcmlog";
  const std::vector<int64_t> ends = write_session_log(path, 50);
  ASSERT_EQ(int64_t(fs::file_size(path)), ends.back());
  // Cut 7 bytes into the event after sample 30's IMU event.
  const size_t imu30 = imu_event_index(30);
  const int64_t intact = ends[imu30];
  fs::resize_file(path, uint64_t(intact + 7));

  ReplaySource source(open_replay(path, "P_IMU"), 0.0);
  const auto all = replay_all(source);
  ASSERT_EQ(all.size(), 31u);
  EXPECT_EQ(all.back().imu.counter, 30 + 3);
  EXPECT_FALSE(all.back().truth);  // its truth was cut off
  EXPECT_TRUE(all[29].truth);
  const std::string expected =
      "replayed 31 IMU samples; the log ends in a damaged event after byte " +
      std::to_string(intact) + " (event " + std::to_string(imu30 + 2) +
      ": cut off in its header; 7 bytes to the end of the file unread)";
  EXPECT_NE(source.warning().find(expected), std::string::npos)
      << source.warning() << "\nexpected: " << expected;
  EXPECT_EQ(source.message(), source.warning());
}

TEST(ReplayLog, GarbageInsideTheLogStopsTheReplayThere) {
  TempDir dir("replay-log");
  const std::string path = dir.path() + "/s.lcmlog";
  const std::vector<int64_t> ends = write_session_log(path, 20);
  // Overwrite the event marker of event 13 (0-based 12). LCM's own reader would also drop the
  // intact event 12 before it; this one keeps it.
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(ends[11]);
    f.write("\0\0\0\0", 4);
  }
  ReplaySource source(open_replay(path, "P_IMU"), 0.0);
  const auto all = replay_all(source);
  // Events 0..11 intact: samples 0, 1, 2 whole, then sample 3's IMU and truth.
  ASSERT_EQ(imu_event_index(3), 10u);
  EXPECT_EQ(all.size(), 4u);
  EXPECT_NE(source.warning().find("after byte " + std::to_string(ends[11]) +
                                  " (event 13: no event marker"),
            std::string::npos)
      << source.warning();
}

TEST(ReplayLog, AnEventThatDoesNotDecodeEndsTheReplayWithAWarning) {
  TempDir dir("replay-log");
  const std::string path = dir.path() + "/s.lcmlog";
  const std::vector<int64_t> ends = write_session_log(path, 20);
  // Sample 2's IMU event (0-based 7, starting where event 6 ends): corrupt its type fingerprint
  // (after the 28-byte header and the 5-byte channel name).
  ASSERT_EQ(imu_event_index(2), 7u);
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(ends[6] + 28 + 5);
    f.write("\x55\x55", 2);
  }
  ReplaySource source(open_replay(path, "P_IMU"), 0.0);
  const auto all = replay_all(source);
  EXPECT_EQ(all.size(), 2u);
  EXPECT_NE(source.warning().find("after byte " + std::to_string(ends[6]) +
                                  " (event 8: not an imu_sample_t"),
            std::string::npos)
      << source.warning();
}

// ---- export -----------------------------------------------------------------------------------

TEST(ReplayExport, LogToCsvAndBackGivesTheSameValues) {
  TempDir dir("replay-export");
  const std::string log = dir.path() + "/s.lcmlog", csv = dir.path() + "/s.csv";
  write_session_log(log, 30);
  const CsvExportReport r = export_replay_csv(log, "P_IMU", csv);
  EXPECT_EQ(r.rows, 30);
  EXPECT_EQ(r.gaps, 1);
  EXPECT_TRUE(r.damage.empty());
  const auto from_log = replay_file(log, "P_IMU");
  ReplaySource source(open_replay(csv, "ignored"), 0.0);
  const auto from_csv = replay_all(source);
  ASSERT_EQ(from_csv.size(), from_log.size());
  for (size_t k = 0; k < from_log.size(); ++k) {
    EXPECT_EQ(from_csv[k].imu.device_time_us, from_log[k].imu.device_time_us) << k;
    EXPECT_EQ(from_csv[k].imu.counter, int64_t(k));
    EXPECT_EQ(from_csv[k].imu.gyro_rad_s, from_log[k].imu.gyro_rad_s) << k;  // exact, not near
    EXPECT_EQ(from_csv[k].imu.accel_m_s2, from_log[k].imu.accel_m_s2) << k;
    EXPECT_EQ(from_csv[k].imu.temperature_c, from_log[k].imu.temperature_c) << k;
  }
  // The gap (3 missing samples before sample 5) shows as a time step, flagged again on replay.
  EXPECT_TRUE(from_csv[5].flags & imu_sample_t::FLAG_GAP_BEFORE);
  EXPECT_EQ(source.device_gaps(), 1);
}

}  // namespace
