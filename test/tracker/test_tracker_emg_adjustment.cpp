// The four-channel adjustment inside the tracker: control off while it runs and while its
// proposal waits, the proposal the pure procedure makes from the same samples, accepted
// thresholds in effect for the four-channel control; the EMG config file written the way
// --emg-config reads it.
#include "orientation/four_channel_config.hpp"
#include "tracker/tracker.hpp"
#include "support/emg_adjustment_script.hpp"
#include "support/imu_samples.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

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
  tracker.start(Tracker::Procedure::kEmgAdjustment);
  EXPECT_FALSE(tracker.control_active());
  EXPECT_EQ(tracker.state(), TrackerState::kAdjustingEmg);
  tracker.activate("test");
  EXPECT_FALSE(tracker.control_active());
  EXPECT_EQ(tracker.reason_code(), TrackerReason::kActivationRefusedProcedure);

  const FourChannelAdjustmentState own = feed(tracker, adjustment_script());
  ASSERT_EQ(own.step, AdjustmentStep::kProposed) << own.result.reason;
  EXPECT_EQ(tracker.take_finished(), Tracker::Procedure::kEmgAdjustment);
  EXPECT_EQ(tracker.reason_code(), TrackerReason::kEmgAdjustmentProposed);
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

// The reason the status carries is the procedure's own guidance at every sample, so the count
// of a contraction step moves on as each contraction is counted, not only when the step ends.
TEST(TrackerEmgAdjustment, TheReasonFollowsTheGuidanceContractionByContraction) {
  Tracker tracker(emg_settings());
  tracker.start(Tracker::Procedure::kEmgAdjustment);
  SimulatedEmg emg(adjustment_script(), 11);
  FourChannelAdjustmentState own;
  four_channel_adjustment_start(own);
  int counts_seen = 0, last_count = -1;
  for (int i = 0; i < int(60.0 * kRateHz); ++i) {
    const double t = i / kRateHz;
    const std::vector<double> u = emg.sample(t);
    tracker.on_emg(t, u[0], u[1], t);
    four_channel_adjustment_step(tracker.settings().emg_adjustment, own, t, u[0], u[1]);
    if (own.step == AdjustmentStep::kProposed || own.step == AdjustmentStep::kRefused) break;
    ASSERT_EQ(tracker.reason(),
              four_channel_adjustment_guidance(tracker.settings().emg_adjustment, own))
        << "at t = " << t << " s";
    if (own.step != AdjustmentStep::kRest && own.contractions != last_count) {
      last_count = own.contractions;
      ++counts_seen;
    }
  }
  ASSERT_EQ(own.step, AdjustmentStep::kProposed) << own.result.reason;
  EXPECT_GE(counts_seen, 12);  // 2 electrodes × 2 steps × 3 counts at least
}

TEST(TrackerEmgAdjustment, ARefusedOrCancelledAdjustmentKeepsTheThresholds) {
  Tracker tracker(emg_settings());
  const FourChannelSettings before = tracker.settings().four_channel;
  tracker.start(Tracker::Procedure::kEmgAdjustment);
  const FourChannelAdjustmentState own = feed(tracker, adjustment_script(nullptr, 0));
  ASSERT_EQ(own.step, AdjustmentStep::kRefused);
  EXPECT_EQ(tracker.procedure(), Tracker::Procedure::kNone);
  EXPECT_EQ(tracker.reason_code(), TrackerReason::kEmgAdjustmentRefused) << tracker.reason();
  EXPECT_FALSE(tracker.accept_emg_adjustment(before));
  EXPECT_EQ(tracker.settings().four_channel.u_on_v, before.u_on_v);

  tracker.start(Tracker::Procedure::kEmgAdjustment);
  tracker.cancel(Tracker::Procedure::kEmgAdjustment, "test");
  EXPECT_EQ(tracker.procedure(), Tracker::Procedure::kNone);
  EXPECT_EQ(tracker.reason_code(), TrackerReason::kEmgAdjustmentCancelled);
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

// EMG_ADJUST_ACCEPT's argument: the conductor's values over the proposal, and every value the
// control cannot use refused with the field named.
TEST(TrackerEmgAdjustment, TheConductorsChangesAreCheckedBeforeTheyApply) {
  FourChannelSettings p;
  p.u_on_v = 0.07;
  p.u_high_v = 0.41;
  p.t_s = 0.55;
  const FourChannelSettings same = apply_adjustment_changes("", "accept", p);
  EXPECT_EQ(same.u_on_v, 0.07);
  EXPECT_EQ(same.t_s, 0.55);
  const FourChannelSettings all =
      apply_adjustment_changes(R"({"u_on_v":0.09,"u_high_v":0.5,"t_s":0.3})", "accept", p);
  EXPECT_EQ(all.u_on_v, 0.09);
  EXPECT_EQ(all.u_high_v, 0.5);
  EXPECT_EQ(all.t_s, 0.3);
  EXPECT_EQ(all.v_max_rad_s, p.v_max_rad_s);
  const auto refused = [&](const std::string& changes) {
    try {
      apply_adjustment_changes(changes, "accept", p);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refused(R"({"u_on_v": 0})"), "accept: u_on_v: expected > 0 V");
  EXPECT_EQ(refused(R"({"u_on_v": -0.1})"),
            "accept: four-channel control: u_on_v must be >= 0");  // the control's own check
  EXPECT_EQ(refused(R"({"t_s": 0})"), "accept: four-channel control: t_s must be positive");
  // JSON has no infinity: an overflowing number is not JSON; the finite check guards the rest.
  EXPECT_EQ(refused(R"({"u_high_v": 1e999})").rfind("accept: not JSON", 0), 0u);
  EXPECT_NE(refused(R"({"u_high_v": 0.05})").find("u_high_v must exceed u_on_v"),
            std::string::npos);
  EXPECT_EQ(refused(R"({"u_on_v": "0.1"})"), "accept: u_on_v: expected a number");
  EXPECT_EQ(refused(R"({"u_on_v": null})"), "accept: u_on_v: expected a number");
  EXPECT_EQ(
      refused(R"({"v_max_deg_s": 60})"),
      "accept: v_max_deg_s: not a field of the adjustment (expected u_on_v, u_high_v or t_s)");
  EXPECT_EQ(refused("[0.1]"), "accept: expected a JSON object");
  EXPECT_EQ(refused("{u_on_v: 1").rfind("accept: not JSON", 0), 0u);

  FourChannelSettings direct = p;
  direct.u_high_v = std::numeric_limits<double>::infinity();
  EXPECT_THROW(validate_adjustment(direct), std::invalid_argument);
  direct = p;
  direct.t_s = NAN;
  try {
    validate_adjustment(direct);
    ADD_FAILURE() << "NaN t_s accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "t_s: expected a finite number");
  }
  EXPECT_NO_THROW(validate_adjustment(p));
}

TEST(TrackerEmgAdjustment, ARefusedAcceptSaysWhyAndKeepsTheProposalWaiting) {
  Tracker tracker(emg_settings());
  const FourChannelSettings before = tracker.settings().four_channel;
  EXPECT_FALSE(tracker.accept_emg_adjustment_changes("", "panel"));
  EXPECT_EQ(tracker.reason_code(), TrackerReason::kEmgAdjustmentNoProposal);
  tracker.start(Tracker::Procedure::kEmgAdjustment);
  const FourChannelAdjustmentState own = feed(tracker, adjustment_script());
  ASSERT_EQ(own.step, AdjustmentStep::kProposed) << own.result.reason;

  EXPECT_FALSE(
      tracker.accept_emg_adjustment_changes(R"({"u_on_v": 0.5, "u_high_v": 0.4})", "viz:panel"));
  EXPECT_EQ(tracker.reason_code(), TrackerReason::kEmgAdjustmentNotAccepted);
  // The conductor reads which value the control cannot use, and from whom it came.
  EXPECT_NE(tracker.reason().find("EMG_ADJUST_ACCEPT from viz:panel: "
                                  "four-channel control: u_high_v must exceed u_on_v"),
            std::string::npos)
      << tracker.reason();
  EXPECT_EQ(tracker.settings().four_channel.u_on_v, before.u_on_v);
  EXPECT_EQ(tracker.settings().four_channel.u_high_v, before.u_high_v);
  EXPECT_EQ(tracker.state(), TrackerState::kAdjustingEmg);

  ASSERT_TRUE(
      tracker.accept_emg_adjustment_changes(R"({"u_high_v": 0.5, "t_s": 0.4})", "viz:panel"))
      << tracker.reason();
  EXPECT_EQ(tracker.settings().four_channel.u_on_v, own.result.proposal.u_on_v);
  EXPECT_EQ(tracker.settings().four_channel.u_high_v, 0.5);
  EXPECT_EQ(tracker.settings().four_channel.t_s, 0.4);
  EXPECT_EQ(tracker.procedure(), Tracker::Procedure::kNone);
}

TEST(TrackerEmgAdjustment, TheSavedConfigRecordsTheRuleAndTheLevels) {
  Tracker tracker(emg_settings());
  tracker.start(Tracker::Procedure::kEmgAdjustment);
  const FourChannelAdjustmentState own = feed(tracker, adjustment_script());
  ASSERT_EQ(own.step, AdjustmentStep::kProposed) << own.result.reason;
  TempDir dir("emg-adjust");
  const std::string path = dir.path() + "/emg.json";
  FourChannelSettings accepted = own.result.proposal;
  accepted.t_s = 0.4;
  save_four_channel_config(path, accepted, "test", &own.result);
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(path));
  EXPECT_EQ(j["t_s"].get<double>(), 0.4);
  const nlohmann::json& a = j["adjustment"];
  EXPECT_EQ(a["rule"], own.result.reason);
  EXPECT_EQ(a["proposal"]["t_s"].get<double>(), own.result.proposal.t_s);
  ASSERT_EQ(a["channels"].size(), 2u);
  for (int c = 0; c < 2; ++c) {
    // The levels measured are the script's (baseline + plateau) within its noise.
    EXPECT_NEAR(a["channels"][c]["rest_mean_v"].get<double>(), kAdjustBaseline, 0.01);
    EXPECT_NEAR(a["channels"][c]["maximal_v"].get<double>(), kAdjustBaseline + kAdjustLevel[c][0],
                0.05 * kAdjustLevel[c][0]);
    EXPECT_NEAR(a["channels"][c]["moderate_v"].get<double>(), kAdjustBaseline + kAdjustLevel[c][1],
                0.05 * kAdjustLevel[c][1]);
    EXPECT_EQ(a["channels"][c]["maximal_levels_v"].size(), 3u);
  }
  EXPECT_EQ(load_four_channel_config(path).t_s, 0.4);  // the record does not disturb loading
}

}  // namespace
