// Whole forearm-lab sessions driven by LSL devices in other processes (forearm-lsl-device):
// a cursor TAC with the IMU control whose forearm IMU is an LSL outlet replaying a recording,
// and the four-channel sEMG control whose electrodes are an LSL EMG outlet (with an LSL IMU
// beside it, which activation needs). The source is given as forearm-acquire options
// (--acquire-arg=--source=lsl …); the recorded session must hold the LSL samples as they were
// sent, the control must have followed them, and the manifest must name the LSL source.
#include "support/clicking_participant.hpp"
#include "support/lsl_scope.hpp"
#include "support/run_command.hpp"
#include "support/session_log.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <unistd.h>

using namespace forearm;
using namespace forearm::test;
namespace fs = std::filesystem;

namespace {

constexpr double kPiValue = 3.14159265358979323846;

class LslSessionProcess : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { use_machine_scope_lsl("test_process_lsl_session"); }
};

// A recording as forearm-acquire --replay reads it: the forearm swinging gently about all three
// axes (a few degrees: the cursor moves, but reaches no target, so every trial times out).
void write_recording(const std::string& path, double seconds, double rate_hz) {
  std::ofstream f(path);
  f << "t,ax,ay,az,gx,gy,gz\n";
  for (int k = 0; k < int(seconds * rate_hz); ++k) {
    const double t = k / rate_hz;
    f << t << ",0,0,9.80665," << 0.06 * std::sin(2 * kPiValue * 0.2 * t) << ","
      << 0.05 * std::sin(2 * kPiValue * 0.3 * t) << "," << 0.04 * std::sin(2 * kPiValue * 0.25 * t)
      << "\n";
  }
}

std::vector<std::vector<double>> truth_values(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    for (int c = 0; std::getline(ss, cell, ','); ++c) {
      if (c >= 3) v.push_back(std::stod(cell));
    }
    rows.push_back(v);
  }
  return rows;
}

struct Device {
  Device(std::vector<std::string> args) {
    thread = std::thread([this, args] {
      std::vector<std::string> argv = {bin("forearm-lsl-device"), "--wait-consumer", "30",
                                       "--until-unconsumed"};
      argv.insert(argv.end(), args.begin(), args.end());
      result = run_command(argv, CommandOptions{120.0, {}, {}});
    });
  }
  ~Device() {
    if (thread.joinable()) thread.join();
  }
  void join() { thread.join(); }
  CommandResult result;
  std::thread thread;
};

fs::path session_dir(const std::string& root) {
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.path().filename() == "manifest.json") return e.path().parent_path();
  return {};
}

// How far joint `j` moved from where control was switched on, over the session.
double largest_active_move(const SessionLog& log, int j) {
  double largest = 0.0, at_on = 0.0;
  bool was_active = false;
  for (const auto& sp : log.setpoints) {
    if (sp.active && !was_active) at_on = sp.phi_rad[j];
    if (sp.active) largest = std::max(largest, std::fabs(sp.phi_rad[j] - at_on));
    was_active = sp.active;
  }
  return largest;
}

bool has_arg(const nlohmann::json& args, const std::string& want) {
  for (const auto& a : args)
    if (a.get<std::string>() == want) return true;
  return false;
}

TEST_F(LslSessionProcess, CursorTaskWithTheImuControlFromAnLslOutletReplayingARecording) {
  TempDir dir("lslsession");
  const std::string url = isolated_lcm_url();
  const std::string prefix = "LSLSES" + std::to_string(getpid()) + "_";
  const std::string recording = dir.path() + "/forearm.csv", truth = dir.path() + "/sent.csv";
  write_recording(recording, 60.0, 200.0);
  Device device({"--name", "LabIMU", "--replay", recording, "--format", "float32", "--chunk", "4",
                 "--truth", truth});

  ClickingParticipant participant(url, bus::Channels{prefix}, true);
  std::atomic<bool> stop{false};
  std::thread clicker([&] { participant.run_until(stop); });
  const CommandResult r = run_command({bin("forearm-lab"),
                                       "--session-root",
                                       dir.path() + "/sessions",
                                       "--task",
                                       "cursor",
                                       "--device",
                                       "imu",
                                       "--participant",
                                       "P07",
                                       "--group",
                                       "able-bodied",
                                       "--runs",
                                       "1",
                                       "--trials-per-run",
                                       "2",
                                       "--timeout-s",
                                       "2",
                                       "--autostart",
                                       "--headless",
                                       "--frame-every-s",
                                       "1",
                                       "--acquire-arg=--source=lsl",
                                       "--acquire-arg=--lsl-imu=name='LabIMU'",
                                       "--lcm-url",
                                       url,
                                       "--channel-prefix",
                                       prefix},
                                      CommandOptions{90.0, {}, {}});
  stop = true;
  clicker.join();
  device.join();
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(device.result.exit_code, 0) << device.result.out << device.result.err;
  EXPECT_NE(r.out.find("the task is done"), std::string::npos) << r.out;
  EXPECT_GE(participant.clicks, 2);

  const fs::path session = session_dir(dir.path() + "/sessions");
  ASSERT_FALSE(session.empty());
  const nlohmann::json m = nlohmann::json::parse(std::ifstream(session / "manifest.json"));
  EXPECT_TRUE(has_arg(m["run"]["acquire_args"], "--source=lsl")) << m["run"].dump();
  EXPECT_EQ(m["outcome"], "completed");
  // What the session heard, not only what it asked for: the source's kind and device id from
  // ACQUIRE_STATUS, and samples without FLAG_SIMULATED.
  EXPECT_EQ(m["source"]["kind"], "lsl") << m["source"].dump();
  EXPECT_EQ(m["source"]["device_ids"], nlohmann::json::array({"lsl:LabIMU"})) << m["source"].dump();
  EXPECT_EQ(m["source"]["simulated"], false) << m["source"].dump();

  const SessionLog log =
      read_session_log((session / "session.lcmlog").string(), bus::Channels{prefix});
  ASSERT_FALSE(log.acquire_status.empty());
  EXPECT_EQ(log.acquire_status.back().source, "lsl");
  EXPECT_EQ(log.acquire_status.back().device_id, "lsl:LabIMU");
  // The samples in the session are the recording's as the outlet sent them (float32, deg/s and
  // g on the wire), in order from the first, none lost.
  const std::vector<std::vector<double>> sent = truth_values(truth);
  ASSERT_GT(log.imu.size(), 400u);
  ASSERT_LE(log.imu.size(), sent.size());
  for (size_t i = 0; i < log.imu.size(); ++i) {
    const imu_sample_t& s = log.imu[i];
    ASSERT_EQ(s.device_counter, int64_t(i));
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(s.gyro_rad_s[a], sent[i][size_t(a)] * kPiValue / 180.0, 1e-12) << i;
      EXPECT_NEAR(s.accel_m_s2[a], sent[i][size_t(3 + a)] * 9.80665, 1e-12) << i;
    }
  }
  // The forearm's swing moved the cursor while control was on.
  EXPECT_GT(largest_active_move(log, 0) + largest_active_move(log, 1), 0.01);
}

TEST_F(LslSessionProcess, FourChannelControlFromAnLslEmgOutlet) {
  TempDir dir("lslemg4");
  const std::string url = isolated_lcm_url();
  const std::string prefix = "LSLEMG" + std::to_string(getpid()) + "_";
  Device imu({"--name", "LabIMU4", "--rate", "200", "--truth", dir.path() + "/imu.csv",
              "--gyro-unit", "rad/s"});
  Device emg({"--type", "EMG", "--name", "LabEMG", "--rate", "1000", "--chunk", "10", "--emg-unit",
              "mV", "--truth", dir.path() + "/emg.csv"});

  ClickingParticipant participant(url, bus::Channels{prefix});
  std::atomic<bool> stop{false};
  std::thread clicker([&] { participant.run_until(stop); });
  const CommandResult r = run_command({bin("forearm-lab"),
                                       "--session-root",
                                       dir.path() + "/sessions",
                                       "--task",
                                       "cursor",
                                       "--device",
                                       "emg4",
                                       "--participant",
                                       "P08",
                                       "--group",
                                       "able-bodied",
                                       "--runs",
                                       "1",
                                       "--trials-per-run",
                                       "2",
                                       "--timeout-s",
                                       "3",
                                       "--autostart",
                                       "--headless",
                                       "--frame-every-s",
                                       "1",
                                       "--acquire-arg=--source=lsl",
                                       "--acquire-arg=--lsl-imu=name='LabIMU4'",
                                       "--acquire-arg=--lsl-emg=name='LabEMG'",
                                       "--lcm-url",
                                       url,
                                       "--channel-prefix",
                                       prefix},
                                      CommandOptions{90.0, {}, {}});
  stop = true;
  clicker.join();
  imu.join();
  emg.join();
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("the task is done"), std::string::npos) << r.out;

  const fs::path session = session_dir(dir.path() + "/sessions");
  ASSERT_FALSE(session.empty());
  const nlohmann::json m = nlohmann::json::parse(std::ifstream(session / "manifest.json"));
  EXPECT_TRUE(has_arg(m["run"]["acquire_args"], "--source=lsl")) << m["run"].dump();
  EXPECT_TRUE(has_arg(m["run"]["acquire_args"], "--lsl-emg=name='LabEMG'")) << m["run"].dump();
  EXPECT_EQ(m["source"]["kind"], "lsl") << m["source"].dump();

  const SessionLog log =
      read_session_log((session / "session.lcmlog").string(), bus::Channels{prefix});
  ASSERT_FALSE(log.acquire_status.empty());
  EXPECT_EQ(log.acquire_status.back().source, "lsl");
  EXPECT_GT(log.acquire_status.back().emg_published, 1000);
  // Electrode 1 of the device contracts to 0.52 V (below U_high: no mode switch) from 0.5 s to
  // 2 s of every 4 s cycle, so within the 3 s of control the four-channel law turns joint 0.
  EXPECT_GT(largest_active_move(log, 0), 0.05);
}

}  // namespace
