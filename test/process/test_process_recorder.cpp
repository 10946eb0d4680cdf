// forearm-record keeps every message of a burst far larger than LCM's default queue of 30 (which
// is what makes lcm-logger drop under load), and writes a log that LCM's reader reads back
// event for event, in order and byte for byte.
#include "bus/lcm_connection.hpp"
#include "bus/log_reader.hpp"
#include "support/run_command.hpp"

#include "forearm/imu_sample_t.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <thread>

using namespace forearm;
using namespace forearm::test;
namespace fs = std::filesystem;

namespace {

TEST(RecorderProcess, KeepsEveryMessageOfABurstAndStopsCleanly) {
  TempDir dir("recorder");
  const std::string log_path = dir.path() + "/burst.lcmlog";
  const std::string url = isolated_lcm_url();
  const std::string prefix = "REC" + std::to_string(getpid()) + "_";
  constexpr int kBurst = 5000;
  bool warmed_up = false;

  CommandOptions options;
  options.timeout_s = 30;
  options.actions.push_back(
      {0.2, [&](int pid) {
         auto lcm = bus::open_lcm(url);
         imu_sample_t m{};
         m.device_id = "test";
         // Until the recorder has written something it may not be subscribed yet.
         for (int i = 0; i < 100 && !warmed_up; ++i) {
           lcm->publish(prefix + "WARMUP", &m);
           std::this_thread::sleep_for(std::chrono::milliseconds(50));
           std::error_code ec;
           warmed_up = fs::exists(log_path, ec) && fs::file_size(log_path, ec) > 0;
         }
         for (int i = 0; i < kBurst; ++i) {  // as fast as the sender can: no pacing at all
           m.seq = i;
           m.gyro_rad_s[0] = 0.001 * i;
           lcm->publish(prefix + "IMU", &m);
         }
         std::this_thread::sleep_for(std::chrono::milliseconds(500));
         kill(pid, SIGINT);
       }});
  const CommandResult r = run_command(
      {bin("forearm-record"), "--lcm-url", url, "--channel", prefix + ".*", log_path}, options);
  ASSERT_TRUE(warmed_up) << r.out << r.err;
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(", 0 dropped"), std::string::npos) << r.out;

  int64_t expected_seq = 0;
  bus::for_each_log_event(log_path, [&](const bus::LogEvent& e) {
    if (*e.channel != prefix + "IMU") return;
    imu_sample_t m;
    ASSERT_TRUE(bus::decode(e, m));
    EXPECT_EQ(m.seq, expected_seq);
    EXPECT_DOUBLE_EQ(m.gyro_rad_s[0], 0.001 * expected_seq);
    ++expected_seq;
  });
  EXPECT_EQ(expected_seq, kBurst);
}

TEST(RecorderProcess, AnUnwritableLogIsAClearError) {
  const CommandResult r = run_command({bin("forearm-record"), "/nonexistent-dir/x.lcmlog"},
                                      CommandOptions{10.0, {}, {}});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("cannot write the log '/nonexistent-dir/x.lcmlog'"), std::string::npos)
      << r.err;
}

}  // namespace
