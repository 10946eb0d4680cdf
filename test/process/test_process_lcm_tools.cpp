// LCM's own tools with forearm, as docs/sessions.md's "Recording and replaying" promises: a session
// recorded with the real lcm-logger while forearm-acquire and forearm-track run is read back by
// forearm's log reader with every IMU sample and its set-point in it; and a forearm log played
// with the real lcm-logplayer into a live forearm-track gives the orientation and set-points
// that forearm-track --replay computes offline from the same log, sample for sample.
// Both on this test's own multicast port (ttl=0) and channel prefix.
#include "bus/channels.hpp"
#include "bus/lcm_connection.hpp"
#include "bus/log_reader.hpp"
#include "support/background_bus.hpp"
#include "support/background_process.hpp"
#include "support/orientation_sim_data.hpp"
#include "support/run_command.hpp"

#include "forearm/acquire_status_t.hpp"
#include "forearm/control_cmd_t.hpp"
#include "forearm/imu_sample_t.hpp"
#include "forearm/orientation_t.hpp"
#include "forearm/setpoint_t.hpp"
#include "forearm/tracker_status_t.hpp"

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

using namespace forearm;
using namespace forearm::test;
namespace fs = std::filesystem;

namespace {

// What a live tracker published, by the IMU sample it answers (the last message per sample).
struct Heard {
  std::mutex mutex;
  std::map<int64_t, setpoint_t> setpoints;
  std::map<int64_t, orientation_t> orientations;
  int64_t setpoint_messages = 0;
  int statuses = 0;
  void on_setpoint(const lcm::ReceiveBuffer*, const std::string&, const setpoint_t* m) {
    setpoints[m->sample_seq] = *m;
    ++setpoint_messages;
  }
  void on_orientation(const lcm::ReceiveBuffer*, const std::string&, const orientation_t* m) {
    orientations[m->sample_seq] = *m;
  }
  void on_status(const lcm::ReceiveBuffer*, const std::string&, const tracker_status_t*) {
    ++statuses;
  }
};

// An LCM tool on PATH (Debian liblcm-bin, installed by scripts/setup.sh); run_command execs a
// path, not a name.
std::string lcm_tool(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin");
  std::string d;
  while (std::getline(dirs, d, ':'))
    if (!d.empty() && ::access((d + "/" + name).c_str(), X_OK) == 0) return d + "/" + name;
  ADD_FAILURE() << name << " not found on PATH: install liblcm-bin (scripts/setup.sh)";
  return name;
}

std::vector<std::string> tracker_argv(const std::string& url, const std::string& prefix) {
  // A generous staleness limit: a busy machine must not freeze the set-point mid-test.
  return {bin("forearm-track"), "--lcm-url", url, "--channel-prefix", prefix, "--stale-ms", "5000"};
}

TEST(LcmToolsProcess, LcmLoggerRecordsASessionThatForearmReads) {
  TempDir dir("lcm-logger");
  const std::string url = isolated_lcm_url();
  const std::string prefix = "LOGGER" + std::to_string(getpid()) + "_";
  const bus::Channels ch{prefix};
  const std::string log_path = dir.path() + "/session.lcmlog";
  constexpr int kRate = 100, kDuration = 2;

  Heard heard;
  BackgroundBus probe(url, prefix, heard.mutex);
  bus::subscribe(probe.lcm(), ch.setpoint(), &Heard::on_setpoint, &heard);
  bus::subscribe(probe.lcm(), ch.tracker_status(), &Heard::on_status, &heard);
  probe.start();

  Background logger({lcm_tool("lcm-logger"), "--lcm-url", url, "--channel", prefix + ".*",
                     "--force", "--flush-interval", "20", "--quiet", log_path},
                    60.0);
  Background tracker(tracker_argv(url, prefix), 60.0);
  ASSERT_GT(logger.pid(), 0);
  ASSERT_GT(tracker.pid(), 0);
  // The logger is listening once something it heard is on disk; the tracker once it reports.
  {
    auto lcm = bus::open_lcm(url);
    control_cmd_t hello{};
    hello.source = "test:warm-up";
    bool written = false;
    for (int i = 0; i < 200 && !written; ++i) {
      lcm->publish(prefix + "WARMUP", &hello);
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
      std::error_code ec;
      written = fs::exists(log_path, ec) && fs::file_size(log_path, ec) > 0;
    }
    ASSERT_TRUE(written) << "lcm-logger wrote nothing";
  }
  ASSERT_TRUE(probe.wait_for([&] { return heard.statuses > 0; }, 10.0));

  const CommandResult acquire =
      run_command({bin("forearm-acquire"), "--lcm-url", url, "--channel-prefix", prefix, "--source",
                   "sim", "--rate", std::to_string(kRate), "--duration", std::to_string(kDuration)},
                  CommandOptions{30.0, {}, {}});
  ASSERT_EQ(acquire.exit_code, 0) << acquire.err;
  const int64_t n = int64_t(kRate) * kDuration + 1;  // samples at t = 0, 1/rate, …, duration
  EXPECT_TRUE(probe.wait_for([&] { return heard.setpoints.count(n - 1) > 0; }, 10.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // two flush intervals and more
  kill(tracker.pid(), SIGINT);
  kill(logger.pid(), SIGINT);
  EXPECT_EQ(tracker.join().exit_code, 0) << tracker.join().err;
  EXPECT_EQ(logger.join().exit_code, 0) << logger.join().err;

  // Forearm's reader: the whole log intact, every event decodable as its channel's type.
  std::vector<imu_sample_t> imu;
  std::vector<setpoint_t> setpoints;
  std::vector<acquire_status_t> acquire_status;
  std::map<std::string, int64_t> per_channel;
  // (Event timestamps are lcm-logger's receive times: they may step back by microseconds from
  // one channel's message to the next, so order is checked by sequence number below.)
  bus::LogReader reader(log_path);
  while (const bus::LogEvent* e = reader.next()) {
    ++per_channel[*e->channel];
    EXPECT_EQ(e->channel->rfind(prefix, 0), 0u) << *e->channel;  // only this test's channels
    if (*e->channel == ch.imu()) {
      ASSERT_TRUE(bus::decode(*e, imu.emplace_back()));
    } else if (*e->channel == ch.setpoint()) {
      ASSERT_TRUE(bus::decode(*e, setpoints.emplace_back()));
    } else if (*e->channel == ch.acquire_status()) {
      ASSERT_TRUE(bus::decode(*e, acquire_status.emplace_back()));
    } else if (*e->channel == ch.tracker_status()) {
      tracker_status_t m;
      EXPECT_TRUE(bus::decode(*e, m));
    }
  }
  EXPECT_FALSE(reader.end().damaged()) << reader.end().damage;
  EXPECT_EQ(reader.end().intact_bytes, reader.end().file_bytes);

  // Every sample of the run, once and in order: the count the rate and duration give.
  ASSERT_EQ(int64_t(imu.size()), n);
  for (int64_t i = 0; i < n; ++i) {
    EXPECT_EQ(imu[i].seq, i);
    EXPECT_EQ(imu[i].device_time_us, imu[0].device_time_us + i * 1000000 / kRate);
  }
  ASSERT_FALSE(acquire_status.empty());
  EXPECT_EQ(acquire_status.back().imu_published, n);
  // The simulator starts at rest: the specific force is gravity.
  const double a0 = std::sqrt(imu[0].accel_m_s2[0] * imu[0].accel_m_s2[0] +
                              imu[0].accel_m_s2[1] * imu[0].accel_m_s2[1] +
                              imu[0].accel_m_s2[2] * imu[0].accel_m_s2[2]);
  EXPECT_NEAR(a0, 9.80665, 0.05);
  // One set-point per sample (control off: no commands were sent), answering it.
  ASSERT_EQ(int64_t(setpoints.size()), n);
  for (int64_t i = 0; i < n; ++i) {
    EXPECT_EQ(setpoints[i].sample_seq, i);
    EXPECT_EQ(setpoints[i].source, "forearm-track");
    EXPECT_FALSE(setpoints[i].active);
  }
  EXPECT_EQ(per_channel[ch.orientation()], n);
  EXPECT_GT(per_channel[ch.tracker_status()], 0);
}

TEST(LcmToolsProcess, LcmLogplayerIntoTheTrackerMatchesTheOfflineReplay) {
  TempDir dir("lcm-logplayer");
  const std::string url = isolated_lcm_url();
  const std::string prefix = "PLAYER" + std::to_string(getpid()) + "_";
  const bus::Channels ch{prefix};
  const std::string log_path = dir.path() + "/forearm.lcmlog";

  // A forearm log (the format forearm-record writes): 4 s of simulated forearm motion at
  // 100 Hz on IMU, and a click (CONTROL_CMD ACTIVATE) right after sample kActivate.
  const SimRecord rec = record(calibrated_sim("thesis", 3, human_forearm_motion(4.0, 3)), 4.0);
  const int64_t n = int64_t(rec.samples.size());
  constexpr int64_t kActivate = 150;
  {
    lcm::LogFile log(log_path, "w");
    int64_t eventnum = 0;
    auto write = [&](const std::string& channel, int64_t timestamp, const auto& m) {
      std::vector<uint8_t> buf(m.getEncodedSize());
      m.encode(buf.data(), 0, int(buf.size()));
      lcm::LogEvent e{};
      e.eventnum = eventnum++;
      e.timestamp = timestamp;
      e.channel = channel;
      e.datalen = int32_t(buf.size());
      e.data = buf.data();
      log.writeEvent(&e);
    };
    for (int64_t i = 0; i < n; ++i) {
      const ImuSample& s = rec.samples[i];
      imu_sample_t m{};
      m.utime = 1'700'000'000'000'000 + s.device_time_us;
      m.seq = i;
      m.device_time_us = s.device_time_us;
      m.device_id = "sim:log";
      m.flags = imu_sample_t::FLAG_SIMULATED;
      for (int a = 0; a < 3; ++a) {
        m.accel_m_s2[a] = s.accel_m_s2[a];
        m.gyro_rad_s[a] = s.gyro_rad_s[a];
      }
      write(ch.imu(), m.utime, m);
      if (i == kActivate) {
        control_cmd_t c{};
        c.utime = m.utime;
        c.command = control_cmd_t::ACTIVATE;
        c.source = "test:click";
        write(ch.control_cmd(), m.utime, c);
      }
    }
  }

  // The expectation: forearm-track --replay on the same log, activated after the same sample
  // (the first sample at least activate-after past the first one: half a period before it).
  const std::string offline = dir.path() + "/offline.csv";
  const double activate_after_s =
      double(rec.samples[kActivate].device_time_us - rec.samples[0].device_time_us) * 1e-6 -
      0.5 / rec.rate_hz;
  char after[32];
  std::snprintf(after, sizeof after, "%.6f", activate_after_s);
  const CommandResult r =
      run_command({bin("forearm-track"), "--replay", log_path, "--channel-prefix", prefix,
                   "--activate-after", after, "--out", offline});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  struct Row {
    double q[4], phi[2];
    int active;
  };
  std::vector<Row> rows;
  {
    std::ifstream f(offline);
    std::string line;
    std::getline(f, line);
    while (std::getline(f, line)) {
      Row row{};
      double t, bx, by, bz;
      int still;
      ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%d,%lf,%lf,%d", &t,
                            &row.q[0], &row.q[1], &row.q[2], &row.q[3], &bx, &by, &bz, &still,
                            &row.phi[0], &row.phi[1], &row.active),
                12)
          << line;
      rows.push_back(row);
    }
  }
  ASSERT_EQ(int64_t(rows.size()), n);

  // Live: the real lcm-logplayer (at twice the speed) into a running forearm-track.
  Heard heard;
  BackgroundBus probe(url, prefix, heard.mutex);
  bus::subscribe(probe.lcm(), ch.setpoint(), &Heard::on_setpoint, &heard);
  bus::subscribe(probe.lcm(), ch.orientation(), &Heard::on_orientation, &heard);
  bus::subscribe(probe.lcm(), ch.tracker_status(), &Heard::on_status, &heard);
  probe.start();
  Background tracker(tracker_argv(url, prefix), 60.0);
  ASSERT_GT(tracker.pid(), 0);
  ASSERT_TRUE(probe.wait_for([&] { return heard.statuses > 0; }, 10.0));
  const CommandResult player =
      run_command({lcm_tool("lcm-logplayer"), "--lcm-url", url, "--speed", "2", log_path},
                  CommandOptions{30.0, {}, {}});
  EXPECT_EQ(player.exit_code, 0) << player.err;
  EXPECT_TRUE(probe.wait_for([&] { return heard.setpoints.count(n - 1) > 0; }, 10.0));
  kill(tracker.pid(), SIGINT);
  EXPECT_EQ(tracker.join().exit_code, 0) << tracker.join().err;

  std::lock_guard<std::mutex> lock(heard.mutex);
  // Every sample tracked once, and the same numbers as offline: the orientation (printed with 12
  // digits there) and the set-point (9 digits), active from the click on.
  EXPECT_EQ(heard.setpoint_messages, n);
  ASSERT_EQ(int64_t(heard.setpoints.size()), n);
  ASSERT_EQ(int64_t(heard.orientations.size()), n);
  double worst_q = 0, worst_phi = 0, largest_phi = 0;
  int64_t active = 0;
  for (int64_t i = 0; i < n; ++i) {
    const setpoint_t& sp = heard.setpoints.at(i);
    const orientation_t& o = heard.orientations.at(i);
    for (int k = 0; k < 4; ++k) worst_q = std::max(worst_q, std::abs(o.q_ns[k] - rows[i].q[k]));
    for (int k = 0; k < 2; ++k) {
      worst_phi = std::max(worst_phi, std::abs(sp.phi_rad[k] - rows[i].phi[k]));
      largest_phi = std::max(largest_phi, std::abs(sp.phi_rad[k]));
    }
    EXPECT_FALSE(sp.frozen) << i;
    // Offline the click lands after the sample's own row is computed, live before the next one.
    if (i != kActivate) {
      EXPECT_EQ(int(sp.active), rows[i].active) << i;
    }
    active += sp.active;
  }
  std::printf(
      "live vs offline over %lld samples: |dq| max %.3g, |dphi| max %.3g rad (largest "
      "|phi| %.3f rad)\n",
      (long long)n, worst_q, worst_phi, largest_phi);
  EXPECT_EQ(active, n - kActivate - 1);
  EXPECT_LT(worst_q, 1e-9);
  EXPECT_LT(worst_phi, 1e-7);
  EXPECT_GT(largest_phi, 0.1);  // the motion moved the set-point: the comparison means something
}

}  // namespace
