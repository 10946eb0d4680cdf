// The four-channel adjustment (§6.3.1) as a real forearm-track on a real bus: the test sends
// CONTROL_CMD EMG_ADJUST_START, publishes the envelopes of a participant going through the steps
// (support/emg_adjustment_script) on EMG faster than real time (the procedure runs on the device
// clock), watches the guidance in TRACKER_STATUS, and accepts with EMG_ADJUST_ACCEPT. The file
// saved at --emg-config-out must read back (as --emg-config reads it) equal to the proposal the
// pure procedure makes from the same samples, with the conductor's change applied.
#include "support/background_process.hpp"
#include "support/emg_conductor.hpp"
#include "support/run_command.hpp"
#include "orientation/four_channel_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <csignal>

using namespace forearm;
using namespace forearm::test;

namespace {

TEST(EmgAdjustmentProcess, TheAcceptedThresholdsAreSavedAsTheParticipantsEmgConfig) {
  TempDir dir("emg-adjust");
  const std::string out = dir.path() + "/p07-emg.json";
  const std::string url = isolated_lcm_url();
  const std::string prefix = "EMGADJ" + std::to_string(getpid()) + "_";
  EmgConductor conductor(url, prefix);
  Background tracker(
      {bin("forearm-track"), "--lcm-url", url, "--channel-prefix", prefix, "--emg-config-out", out},
      60.0);
  ASSERT_TRUE(conductor.wait_for([&] { return !conductor.statuses.empty(); }, 10.0))
      << "no TRACKER_STATUS";
  conductor.command(control_cmd_t::EMG_ADJUST_START);
  ASSERT_TRUE(conductor.wait_for(
      [&] {
        return conductor.statuses.back().state == tracker_status_t::STATE_ADJUSTING_EMG &&
               conductor.status_is(tracker_status_t::REASON_EMG_ADJUSTMENT_STARTED);
      },
      5.0));

  // The participant, and the same samples through the procedure here.
  const FourChannelAdjustmentSettings settings;  // the tracker's defaults
  const FourChannelAdjustmentState own = conductor.play_adjustment(23);
  ASSERT_EQ(own.step, AdjustmentStep::kProposed) << own.result.reason;
  ASSERT_TRUE(conductor.wait_for(
      [&] { return conductor.status_is(tracker_status_t::REASON_EMG_ADJUSTMENT_PROPOSED); }, 5.0))
      << conductor.statuses.back().reason;
  const tracker_status_t proposed = conductor.statuses.back();
  EXPECT_EQ(proposed.step_done, kFourChannelAdjustmentSteps);
  EXPECT_EQ(proposed.step_total, kFourChannelAdjustmentSteps);
  EXPECT_EQ(proposed.guidance, four_channel_adjustment_guidance(settings, own));
  // The panel's bars get the proposal's thresholds and the envelopes heard last.
  EXPECT_DOUBLE_EQ(proposed.emg_u_on_v, own.result.proposal.u_on_v);
  EXPECT_DOUBLE_EQ(proposed.emg_u_high_v, own.result.proposal.u_high_v);
  EXPECT_DOUBLE_EQ(proposed.emg_t_s, own.result.proposal.t_s);  // the panel prefills from these
  EXPECT_TRUE(std::isfinite(proposed.emg_envelope_v[0]));
  bool saw_electrode_2 = false;
  for (const auto& s : conductor.statuses)
    saw_electrode_2 =
        saw_electrode_2 || s.guidance.find("electrode 2: contract moderately") != std::string::npos;
  EXPECT_TRUE(saw_electrode_2) << "no guidance for the last step";

  // The conductor lowers t_s and accepts.
  conductor.command(control_cmd_t::EMG_ADJUST_ACCEPT, R"({"t_s": 0.3})");
  ASSERT_TRUE(conductor.wait_for(
      [&] { return conductor.status_is(tracker_status_t::REASON_EMG_ADJUSTMENT_ACCEPTED); }, 5.0))
      << conductor.statuses.back().reason;
  EXPECT_EQ(int(conductor.statuses.back().state), int(tracker_status_t::STATE_WAITING_FOR_IMU));
  EXPECT_DOUBLE_EQ(conductor.statuses.back().emg_t_s, 0.3);  // the values in effect now
  EXPECT_DOUBLE_EQ(conductor.statuses.back().emg_u_on_v, own.result.proposal.u_on_v);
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
