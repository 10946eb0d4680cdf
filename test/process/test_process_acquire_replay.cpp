// forearm-acquire --replay as a user meets it: a recorded simulated session (noise, dropped
// samples) replayed as fast as possible onto another prefix comes out sample for sample identical;
// its IMU channel exported to CSV reads back exactly; a truncated log replays what is intact and
// says where it stopped; a bad CSV line is named.
#include "support/run_command.hpp"
#include "support/session_log.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

using namespace forearm;
using namespace forearm::test;
namespace fs = std::filesystem;

namespace {

// Records `prefix`.* into `log` while `producer` runs.
CommandResult record_while(const std::string& url, const std::string& prefix,
                           const std::string& log, const std::vector<std::string>& producer,
                           CommandResult& produced) {
  CommandOptions options;
  options.timeout_s = 60;
  options.actions.push_back({0.5, [&](int pid) {
                               produced = run_command(producer, CommandOptions{40.0, {}, {}});
                               std::this_thread::sleep_for(std::chrono::milliseconds(400));
                               kill(pid, SIGINT);
                             }});
  return run_command({bin("forearm-record"), "--lcm-url", url, "--channel", prefix + ".*", log},
                     options);
}

std::vector<imu_sample_t> imu_of(const std::string& log, const std::string& prefix) {
  return read_session_log(log, bus::Channels{prefix}).imu;
}

class AcquireReplay : public ::testing::Test {
 protected:
  void SetUp() override {
    const CommandResult rec = record_while(
        url_, "A" + tag_, original_,
        {bin("forearm-acquire"), "--lcm-url", url_, "--channel-prefix", "A" + tag_, "--duration",
         "1", "--rate", "500", "--preset", "bmx055", "--drop-probability", "0.01", "--emg", "demo"},
        produced_);
    ASSERT_EQ(produced_.exit_code, 0) << produced_.err;
    ASSERT_EQ(rec.exit_code, 0) << rec.err;
    original_imu_ = imu_of(original_, "A" + tag_);
    ASSERT_GT(original_imu_.size(), 400u);
  }

  TempDir dir_{"acquire-replay"};
  std::string tag_ = std::to_string(getpid()) + "_";
  std::string url_ = isolated_lcm_url();
  std::string original_ = dir_.path() + "/original.lcmlog";
  CommandResult produced_;
  std::vector<imu_sample_t> original_imu_;
};

TEST_F(AcquireReplay, AsFastAsPossibleOntoAnotherPrefixGivesTheSameSamples) {
  const std::string replayed = dir_.path() + "/replayed.lcmlog";
  CommandResult acquire;
  const CommandResult rec =
      record_while(url_, "B" + tag_, replayed,
                   {bin("forearm-acquire"), "--lcm-url", url_, "--channel-prefix", "B" + tag_,
                    "--replay", original_, "--replay-channel", "A" + tag_ + "IMU", "--speed", "0"},
                   acquire);
  ASSERT_EQ(acquire.exit_code, 0) << acquire.err;
  ASSERT_EQ(rec.exit_code, 0);
  const auto again = imu_of(replayed, "B" + tag_);
  ASSERT_EQ(again.size(), original_imu_.size());
  int gaps = 0;
  for (size_t i = 0; i < again.size(); ++i) {
    const imu_sample_t &a = original_imu_[i], &b = again[i];
    EXPECT_EQ(b.device_time_us, a.device_time_us);
    EXPECT_EQ(b.device_counter, a.device_counter);
    EXPECT_EQ(b.flags, a.flags);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(b.gyro_rad_s[k], a.gyro_rad_s[k]);
      EXPECT_EQ(b.accel_m_s2[k], a.accel_m_s2[k]);
    }
    gaps += (a.flags & imu_sample_t::FLAG_GAP_BEFORE) != 0;
  }
  EXPECT_GT(gaps, 0);  // the dropped samples' gaps survived the round trip
}

TEST_F(AcquireReplay, ExportedCsvReadsBackExactly) {
  const std::string csv = dir_.path() + "/imu.csv";
  const CommandResult r = run_command({bin("forearm-acquire"), "--replay", original_,
                                       "--replay-channel", "A" + tag_ + "IMU", "--export-csv", csv},
                                      CommandOptions{30.0, {}, {}});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(csv);
  std::string line;
  size_t row = 0;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      EXPECT_EQ(line.rfind("t,ax,ay,az,gx,gy,gz", 0), 0u) << line;
      header = true;
      continue;
    }
    ASSERT_LT(row, original_imu_.size());
    std::vector<double> v;
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, ',')) v.push_back(std::strtod(field.c_str(), nullptr));
    ASSERT_GE(v.size(), 7u) << line;
    const imu_sample_t& m = original_imu_[row++];
    EXPECT_EQ(v[0], double(m.device_time_us) * 1e-6);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(v[1 + k], m.accel_m_s2[k]);
      EXPECT_EQ(v[4 + k], m.gyro_rad_s[k]);
    }
  }
  EXPECT_EQ(row, original_imu_.size());
}

TEST_F(AcquireReplay, ATruncatedLogReplaysItsIntactPartAndSaysWhereItStopped) {
  const std::string cut = dir_.path() + "/cut.lcmlog";
  fs::copy_file(original_, cut);
  fs::resize_file(cut, fs::file_size(cut) / 2 + 3);  // mid-event
  const std::string replayed = dir_.path() + "/cut-replayed.lcmlog";
  CommandResult acquire;
  record_while(url_, "C" + tag_, replayed,
               {bin("forearm-acquire"), "--lcm-url", url_, "--channel-prefix", "C" + tag_,
                "--replay", cut, "--replay-channel", "A" + tag_ + "IMU", "--speed", "0"},
               acquire);
  EXPECT_EQ(acquire.exit_code, 0) << acquire.err;
  EXPECT_NE(acquire.err.find("damaged event after byte"), std::string::npos) << acquire.err;
  const auto again = imu_of(replayed, "C" + tag_);
  EXPECT_GT(again.size(), original_imu_.size() / 4);
  EXPECT_LT(again.size(), original_imu_.size());
  for (size_t i = 0; i < again.size(); ++i)
    EXPECT_EQ(again[i].device_time_us, original_imu_[i].device_time_us);
}

TEST(AcquireReplayFiles, ABadCsvLineIsNamed) {
  TempDir dir("acquire-replay-csv");
  const std::string csv = dir.path() + "/bad.csv";
  std::ofstream(csv) << "t,ax,ay,az,gx,gy,gz\n0,0,0,9.8,0,0,0\n0.01,0,0,9.8,x,0,0\n";
  const CommandResult r = run_command(
      {bin("forearm-acquire"), "--replay", csv, "--speed", "0", "--lcm-url", isolated_lcm_url()},
      CommandOptions{10.0, {}, {}});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bad.csv:3"), std::string::npos) << r.err;
}

}  // namespace
