// The four-channel adjustment inside the tracker: control off while it runs and while its
// proposal waits, the proposal the pure procedure makes from the same samples, accepted
// thresholds in effect for the four-channel control; the EMG config file written the way
// --emg-config reads it.
#include "tracker/control_config.hpp"
#include "tracker/tracker.hpp"
#include "support/emg_adjustment_script.hpp"
#include "support/imu_samples.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <fstream>

using namespace forearm;
using namespace forearm::test;

namespace {

constexpr double kRateHz = 500.0;

// Feeds the adjustment script to the tracker and to a procedure of its own; returns that
// procedure's state.
FourChannelAdjustmentState feed(Tracker& tracker, EmgScript script, double duration_s = 60.0) {
  SimulatedEmg emg(std::move(script), 11);
  FourChannelAdjustmentState own;
  four_channel_adjustment_start(own);
  for (int i = 0; i < int(duration_s * kRateHz); ++i) {
    const double t = i / kRateHz;
    const std::vector<double> u = emg.sample(t);
    tracker.on_emg(t, u[0], u[1], t);
    four_channel_adjustment_step(tracker.settings().emg_adjustment, own, t, u[0], u[1]);
    if (own.step == AdjustmentStep::kProposed || own.step == AdjustmentStep::kRefused) break;
  }
  return own;
}

TrackerSettings emg_settings() {
  TrackerSettings s;
  s.scheme = ControlScheme::kFourChannelEmg;
  s.four_channel.v_max_rad_s = 1.5;
  s.emg_adjustment.step_timeout_s = 15.0;
  return s;
}

TEST(TrackerEmgAdjustment, ControlOffWhileItRunsThenTheAcceptedProposalIsInEffect) {
  Tracker tracker(emg_settings());
  tracker.on_imu(level_sample(0), 0, 0.0);
  tracker.activate("test");
  ASSERT_TRUE(tracker.control_active());
  tracker.start_emg_adjustment();
  EXPECT_FALSE(tracker.control_active());
  EXPECT_EQ(tracker.state(), TrackerState::kAdjustingEmg);
  tracker.activate("test");
  EXPECT_FALSE(tracker.control_active());
  EXPECT_NE(tracker.reason().find("the sEMG adjustment is running"), std::string::npos);

  const FourChannelAdjustmentState own = feed(tracker, adjustment_script());
  ASSERT_EQ(own.step, AdjustmentStep::kProposed) << own.result.reason;
  EXPECT_TRUE(tracker.take_emg_adjustment_finished());
  const FourChannelAdjustmentState& p = tracker.emg_adjustment_progress();
  ASSERT_EQ(p.step, AdjustmentStep::kProposed) << p.result.reason;
  EXPECT_DOUBLE_EQ(p.result.proposal.u_on_v, own.result.proposal.u_on_v);
  EXPECT_DOUBLE_EQ(p.result.proposal.u_high_v, own.result.proposal.u_high_v);
  EXPECT_DOUBLE_EQ(p.result.proposal.t_s, own.result.proposal.t_s);
  EXPECT_EQ(p.result.proposal.v_max_rad_s, 1.5);  // kept from the settings in effect
  // The proposal waits: control stays off until it is accepted.
  EXPECT_EQ(tracker.state(), TrackerState::kAdjustingEmg);
  tracker.activate("test");
  EXPECT_FALSE(tracker.control_active());

  FourChannelSettings changed = p.result.proposal;
  changed.u_on_v += 0.01;
  ASSERT_TRUE(tracker.accept_emg_adjustment(changed)) << tracker.reason();
  EXPECT_EQ(tracker.settings().four_channel.u_on_v, changed.u_on_v);
  EXPECT_EQ(tracker.settings().four_channel.u_high_v, changed.u_high_v);
  EXPECT_EQ(tracker.state(), TrackerState::kTracking);
  tracker.activate("test");
  EXPECT_TRUE(tracker.control_active());
  // A second accept has nothing to accept.
  EXPECT_FALSE(tracker.accept_emg_adjustment(changed));
}

TEST(TrackerEmgAdjustment, ARefusedOrCancelledAdjustmentKeepsTheThresholds) {
  Tracker tracker(emg_settings());
  const FourChannelSettings before = tracker.settings().four_channel;
  tracker.start_emg_adjustment();
  const FourChannelAdjustmentState own = feed(tracker, adjustment_script(nullptr, 0));
  ASSERT_EQ(own.step, AdjustmentStep::kRefused);
  EXPECT_FALSE(tracker.adjusting_emg());
  EXPECT_EQ(tracker.reason(),
            "sEMG adjustment refused: no maximal contraction of electrode 1 within 15 s (0 of 3)");
  EXPECT_FALSE(tracker.accept_emg_adjustment(before));
  EXPECT_EQ(tracker.settings().four_channel.u_on_v, before.u_on_v);

  tracker.start_emg_adjustment();
  tracker.cancel_emg_adjustment("test");
  EXPECT_FALSE(tracker.adjusting_emg());
  EXPECT_EQ(tracker.reason(), "sEMG adjustment cancelled: test");
}

TEST(TrackerEmgAdjustment, SavedConfigLoadsBackAndChangesNameTheirSource) {
  TempDir dir("emg-adjust");
  const std::string path = dir.path() + "/emg.json";
  FourChannelSettings s;
  s.u_on_v = 0.0731;
  s.u_high_v = 0.4417;
  s.t_s = 0.327;
  s.v_max_rad_s = deg_to_rad(75.0);
  s.second_mode_enabled = false;
  save_four_channel_config(path, s, "test");
  const FourChannelSettings back = load_four_channel_config(path);
  EXPECT_EQ(back.u_on_v, s.u_on_v);
  EXPECT_EQ(back.u_high_v, s.u_high_v);
  EXPECT_EQ(back.t_s, s.t_s);
  EXPECT_NEAR(back.v_max_rad_s, s.v_max_rad_s, 1e-12);
  EXPECT_FALSE(back.second_mode_enabled);

  const FourChannelSettings changed = parse_four_channel_config(R"({"u_on_v": 0.09})", "accept", s);
  EXPECT_EQ(changed.u_on_v, 0.09);
  EXPECT_EQ(changed.u_high_v, s.u_high_v);
  EXPECT_EQ(parse_four_channel_config("", "accept", s).t_s, s.t_s);
  try {
    parse_four_channel_config(R"({"u_high_v": 0.05})", "accept", s);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("accept: four-channel control: u_high_v must exceed"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(save_four_channel_config(dir.path() + "/no/such/dir/emg.json", s),
               std::runtime_error);
}

}  // namespace
