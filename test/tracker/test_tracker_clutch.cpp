// The clutch rule (thesis §5.5: one activation per attempt) and the watchdog of each input:
// a second click during a trial leaves control on and the reference unchanged; the IMU's
// watchdog does not switch the four-channel control off, the sEMG's does, and a bad sEMG
// sample holds the set-point.
#include "tracker/tracker.hpp"
#include "support/imu_samples.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace forearm;

namespace {

using test::level_sample;

// 100 Hz samples turning at `omega` about sensor z, host time = device time.
struct ImuFeed {
  Tracker& tracker;
  int64_t k = 0;
  TrackerOutput run(double seconds, const Vec3& omega) {
    TrackerOutput out;
    for (int i = 0; i < std::lround(seconds * 100); ++i, ++k)
      out = tracker.on_imu(level_sample(k, omega), k, double(k) * 0.01);
    return out;
  }
};

TrackerSettings exact_settings() {
  TrackerSettings s;
  s.filter = Filter::kExact;
  s.estimation.bias.enabled = false;
  return s;
}

TEST(TrackerClutch, ASecondClickDuringATrialIsIgnoredAndTheReferenceKept) {
  // The same motion twice: once with a second click (off, then on again) mid-attempt. Under
  // one-activation-per-trial the set-points are identical to the ones without it.
  const Vec3 omega(0, 0, 0.2);
  Vec2 plain, clicked;
  for (int with_clicks = 0; with_clicks < 2; ++with_clicks) {
    Tracker tracker(exact_settings());
    ImuFeed feed{tracker};
    feed.run(0.5, Vec3::Zero());
    tracker.set_trial_running(true, ClutchRule::kOneActivationPerTrial);
    EXPECT_TRUE(tracker.participant_switch(ParticipantSwitch::kOn, "viz:click"));
    feed.run(0.5, omega);
    if (with_clicks) {
      EXPECT_FALSE(tracker.participant_switch(ParticipantSwitch::kOff, "viz:click"));
      EXPECT_TRUE(tracker.control_active());
      EXPECT_EQ(tracker.reason_code(), TrackerReason::kSwitchIgnored) << tracker.reason();
      EXPECT_FALSE(tracker.participant_switch(ParticipantSwitch::kOn, "viz:click"));
      EXPECT_EQ(tracker.ignored_switches(), 2);
    }
    const TrackerOutput out = feed.run(0.5, omega);
    EXPECT_TRUE(out.active);
    (with_clicks ? clicked : plain) = out.phi_rad;
  }
  EXPECT_NEAR(plain.x(), 5.0 * std::sin(0.2), 1e-9);  // 1 s at 0.2 rad/s from the activation
  EXPECT_EQ(clicked, plain);
}

TEST(TrackerClutch, TheConductorAndTheTaskStillSwitchOffAndTheFreeRuleToggles) {
  Tracker tracker(exact_settings());
  ImuFeed feed{tracker};
  feed.run(0.2, Vec3::Zero());
  tracker.set_trial_running(true, ClutchRule::kOneActivationPerTrial);
  tracker.participant_switch(ParticipantSwitch::kOn, "viz:click");
  tracker.deactivate("requested by forearm-task");  // not the participant's switch
  EXPECT_FALSE(tracker.control_active());
  // Control went off (end of an attempt, a watchdog): the participant may switch it on again.
  EXPECT_TRUE(tracker.participant_switch(ParticipantSwitch::kOn, "viz:click"));
  EXPECT_TRUE(tracker.control_active());
  // Between trials, and under the free rule, the click toggles as it always did.
  tracker.set_trial_running(false);
  EXPECT_TRUE(tracker.participant_switch(ParticipantSwitch::kToggle, "viz:click"));
  EXPECT_FALSE(tracker.control_active());
  tracker.set_trial_running(true, ClutchRule::kFree);
  tracker.participant_switch(ParticipantSwitch::kOn, "viz:click");
  EXPECT_TRUE(tracker.participant_switch(ParticipantSwitch::kOff, "viz:click"));
  EXPECT_FALSE(tracker.control_active());
  EXPECT_EQ(tracker.ignored_switches(), 0);
  EXPECT_EQ(parse_clutch_rule(to_string(ClutchRule::kFree)), ClutchRule::kFree);
  EXPECT_THROW(parse_clutch_rule("sometimes"), std::invalid_argument);
}

TEST(TrackerWatchdogs, AStaleImuDoesNotSwitchTheFourChannelControlOff) {
  TrackerSettings s = exact_settings();
  s.scheme = ControlScheme::kFourChannelEmg;
  Tracker tracker(s);
  tracker.on_imu(level_sample(0), 0, 0.0);
  tracker.on_emg(0.0, 0.0, 0.0, 0.0);
  tracker.activate("forearm-task");
  ASSERT_TRUE(tracker.control_active());
  double t = 0.0;
  for (int k = 1; k <= 100; ++k) {  // 1 s of sEMG, no IMU sample after t = 0
    t = 0.01 * k;
    tracker.on_emg(t, 0.0, 0.0, t);
    tracker.check_stale(t);
  }
  EXPECT_TRUE(tracker.control_active()) << tracker.reason();
  EXPECT_EQ(tracker.reason_code(), TrackerReason::kImuStale) << tracker.reason();
  EXPECT_EQ(tracker.state(), TrackerState::kActive);
}

TEST(TrackerWatchdogs, StaleSemgHoldsTheSetpointSwitchesOffAndRefusesActivationUntilItResumes) {
  TrackerSettings s = exact_settings();
  s.scheme = ControlScheme::kFourChannelEmg;
  s.emg_stale_after_s = 0.1;
  s.four_channel.u_on_v = 0.1;
  s.four_channel.u_high_v = 0.5;
  Tracker tracker(s);
  tracker.on_imu(level_sample(0), 0, 0.0);
  tracker.activate("forearm-task");
  double t = 0.0;
  for (int k = 0; k <= 100; ++k, t += 0.01) tracker.on_emg(t, std::min(0.3, 0.1 + 0.1 * t), 0, t);
  const Vec2 held = tracker.setpoint();
  ASSERT_GT(held.x(), 0.0);  // it moved
  const double last = t - 0.01;
  tracker.check_stale(last + 0.09);
  EXPECT_TRUE(tracker.control_active());
  EXPECT_TRUE(tracker.check_stale(last + 0.12));
  EXPECT_FALSE(tracker.control_active());
  EXPECT_EQ(tracker.state(), TrackerState::kFrozen);
  EXPECT_EQ(tracker.reason_code(), TrackerReason::kEmgStale) << tracker.reason();
  tracker.activate("forearm-task");
  EXPECT_FALSE(tracker.control_active());
  EXPECT_EQ(tracker.reason_code(), TrackerReason::kActivationRefusedInput);
  EXPECT_EQ(tracker.setpoint(), held);
  // Samples resume: activation works again and the set-point continues from where it was held.
  t += 0.5;
  tracker.on_emg(t, 0.0, 0.0, t);
  EXPECT_EQ(tracker.state(), TrackerState::kTracking);
  tracker.activate("forearm-task");
  EXPECT_TRUE(tracker.control_active());
  EXPECT_EQ(tracker.setpoint(), held);
}

TEST(TrackerWatchdogs, AnInfiniteSemgSampleIsRejectedAndHoldsTheSetpoint) {
  TrackerSettings s = exact_settings();
  s.scheme = ControlScheme::kFourChannelEmg;
  Tracker tracker(s);
  tracker.on_imu(level_sample(0), 0, 0.0);
  tracker.activate("forearm-task");
  tracker.on_emg(0.00, 0.3, 0.0, 0.00);
  tracker.on_emg(0.01, 0.3, 0.0, 0.01);
  const Vec2 before = tracker.setpoint();
  const Tracker::EmgOutput out = tracker.on_emg(0.02, INFINITY, 0.0, 0.02);
  EXPECT_FALSE(out.active);
  EXPECT_EQ(out.phi_rad, before);
  EXPECT_EQ(tracker.emg_rejected(), 1);
  EXPECT_EQ(tracker.reason_code(), TrackerReason::kEmgRejected);
  // The node's rejection (a NaN without FLAG_CHANNEL_MISSING) does the same.
  tracker.on_emg(0.03, 0.0, 0.0, 0.03);
  tracker.activate("forearm-task");
  tracker.reject_emg("sEMG sample 7 has a NaN envelope without FLAG_CHANNEL_MISSING");
  EXPECT_FALSE(tracker.control_active());
  EXPECT_EQ(tracker.emg_rejected(), 2);
}

}  // namespace
