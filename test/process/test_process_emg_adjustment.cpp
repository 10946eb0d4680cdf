// The four-channel adjustment (§6.3.1) as a real forearm-track on a real bus: the test sends
// CONTROL_CMD EMG_ADJUST_START, publishes the envelopes of a participant going through the steps
// (support/emg_adjustment_script) on EMG faster than real time (the procedure runs on the device
// clock), watches the guidance in TRACKER_STATUS, and accepts with EMG_ADJUST_ACCEPT. The file
// saved at --emg-config-out must read back (as --emg-config reads it) equal to the proposal the
// pure procedure makes from the same samples, with the conductor's change applied.
#include "bus/channels.hpp"
#include "bus/lcm_connection.hpp"
#include "orientation/four_channel_adjustment.hpp"
#include "support/background_process.hpp"
#include "support/emg_adjustment_script.hpp"
#include "support/run_command.hpp"
#include "tracker/control_config.hpp"

#include "forearm/control_cmd_t.hpp"
#include "forearm/emg_sample_t.hpp"
#include "forearm/tracker_status_t.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <functional>
#include <thread>

using namespace forearm;
using namespace forearm::test;

namespace {

constexpr double kRateHz = 250.0;

class Conductor {
 public:
  Conductor(const std::string& url, const std::string& prefix)
      : channels_{prefix}, lcm_(bus::open_lcm(url)) {
    bus::subscribe(*lcm_, channels_.tracker_status(), &Conductor::on_status, this);
  }
  bool wait_for(const std::function<bool()>& pred, double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (!pred() && std::chrono::steady_clock::now() < end) lcm_->handleTimeout(5);
    return pred();
  }
  void command(int8_t what, const std::string& argument = "") {
    control_cmd_t m{};
    m.command = what;
    m.source = "test:conductor";
    m.argument = argument;
    lcm_->publish(channels_.control_cmd(), &m);
  }
  void publish(emg_sample_t& m) {
    lcm_->publish(channels_.emg(), &m);
    lcm_->handleTimeout(0);  // keep up with the statuses
  }
  bool status_says(const std::string& part) const {
    return !statuses.empty() && statuses.back().reason.find(part) != std::string::npos;
  }
  std::vector<tracker_status_t> statuses;

 private:
  void on_status(const lcm::ReceiveBuffer*, const std::string&, const tracker_status_t* m) {
    statuses.push_back(*m);
  }
  bus::Channels channels_;
  std::unique_ptr<lcm::LCM> lcm_;
};

TEST(EmgAdjustmentProcess, TheAcceptedThresholdsAreSavedAsTheParticipantsEmgConfig) {
  TempDir dir("emg-adjust");
  const std::string out = dir.path() + "/p07-emg.json";
  const std::string url = isolated_lcm_url();
  const std::string prefix = "EMGADJ" + std::to_string(getpid()) + "_";
  Conductor conductor(url, prefix);
  Background tracker(
      {bin("forearm-track"), "--lcm-url", url, "--channel-prefix", prefix, "--emg-config-out", out},
      60.0);
  ASSERT_TRUE(conductor.wait_for([&] { return !conductor.statuses.empty(); }, 10.0))
      << "no TRACKER_STATUS";
  conductor.command(control_cmd_t::EMG_ADJUST_START);
  ASSERT_TRUE(conductor.wait_for(
      [&] {
        return conductor.statuses.back().state == tracker_status_t::STATE_ADJUSTING_EMG &&
               conductor.status_says("relax both muscles");
      },
      5.0));

  // The participant, and the same samples through the procedure here.
  SimulatedEmg emg(adjustment_script(), 23);
  const FourChannelAdjustmentSettings settings;  // the tracker's defaults
  FourChannelAdjustmentState own;
  four_channel_adjustment_start(own);
  emg_sample_t m{};
  m.device_id = "test:emg";
  m.num_channels = 2;
  m.envelope_v.resize(2);
  for (int64_t k = 0; own.step != AdjustmentStep::kProposed && k < int64_t(80 * kRateHz); ++k) {
    m.seq = k;
    m.device_time_us = k * int64_t(1e6 / kRateHz);
    m.utime = m.device_time_us;
    const std::vector<double> u = emg.sample(double(m.device_time_us) * 1e-6);
    m.envelope_v = u;
    conductor.publish(m);
    four_channel_adjustment_step(settings, own, double(m.device_time_us) * 1e-6, u[0], u[1]);
    if (k % 8 == 7) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_EQ(own.step, AdjustmentStep::kProposed) << own.result.reason;
  ASSERT_TRUE(conductor.wait_for(
      [&] { return conductor.status_says("sEMG adjustment proposed: U_on"); }, 5.0))
      << conductor.statuses.back().reason;
  const tracker_status_t proposed = conductor.statuses.back();
  EXPECT_EQ(proposed.step_done, kFourChannelAdjustmentSteps);
  EXPECT_EQ(proposed.step_total, kFourChannelAdjustmentSteps);
  EXPECT_EQ(proposed.guidance, four_channel_adjustment_guidance(settings, own));
  // The panel's bars get the proposal's thresholds and the envelopes heard last.
  EXPECT_DOUBLE_EQ(proposed.emg_u_on_v, own.result.proposal.u_on_v);
  EXPECT_DOUBLE_EQ(proposed.emg_u_high_v, own.result.proposal.u_high_v);
  EXPECT_TRUE(std::isfinite(proposed.emg_envelope_v[0]));
  bool saw_electrode_2 = false;
  for (const auto& s : conductor.statuses)
    saw_electrode_2 =
        saw_electrode_2 || s.guidance.find("electrode 2: contract moderately") != std::string::npos;
  EXPECT_TRUE(saw_electrode_2) << "no guidance for the last step";

  // The conductor lowers t_s and accepts.
  conductor.command(control_cmd_t::EMG_ADJUST_ACCEPT, R"({"t_s": 0.3})");
  ASSERT_TRUE(
      conductor.wait_for([&] { return conductor.status_says("sEMG adjustment accepted"); }, 5.0))
      << conductor.statuses.back().reason;
  EXPECT_EQ(int(conductor.statuses.back().state), int(tracker_status_t::STATE_WAITING_FOR_IMU));
  kill(tracker.pid(), SIGINT);
  const CommandResult& r = tracker.join();
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("saved to " + out), std::string::npos) << r.err;

  const FourChannelSettings saved = load_four_channel_config(out);
  const FourChannelSettings& p = own.result.proposal;
  EXPECT_DOUBLE_EQ(saved.u_on_v, p.u_on_v);
  EXPECT_DOUBLE_EQ(saved.u_high_v, p.u_high_v);
  EXPECT_DOUBLE_EQ(saved.t_s, 0.3);
  EXPECT_NE(saved.t_s, p.t_s);
  EXPECT_NEAR(saved.v_max_rad_s, p.v_max_rad_s, 1e-12);
  EXPECT_EQ(saved.second_mode_enabled, p.second_mode_enabled);
}

}  // namespace
