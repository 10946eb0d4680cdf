// The TAC trial state machine: attempt start, dwell, overshoot, timeout, abort, event order and
// the "control deactivates at the end of each trial" flag (thesis §5.5).
#include "tac/tac_trial.hpp"

#include <gtest/gtest.h>

#include <functional>

namespace forearm {
namespace {

constexpr int64_t kShown = 5'000'000;  // µs
constexpr int64_t kStep = 10'000;      // 100 Hz

// Target at (0.5, 0) rad, radius 0.1; outside = (0, 0), inside = (0.5, 0).
TrialTarget target() {
  TrialTarget t;
  t.circle = {Vec2(0.5, 0.0), 0.1};
  return t;
}
const Vec2 kOut(0.0, 0.0);
const Vec2 kIn(0.5, 0.0);

struct Driven {
  TrialState state = trial_begin(kShown);
  std::vector<TrialStep> steps;
  int deactivations = 0;
};

// Steps samples k = 0, 1, … at kShown + k·kStep with the position `at(k)` and the start flag
// on sample `start_k`, until the trial ends or max_k.
Driven drive(const std::function<Vec2(int)>& at, int start_k, int max_k, TrialConfig config = {}) {
  Driven r;
  for (int k = 0; k <= max_k && !trial_finished(r.state); ++k) {
    TrialInput in{kShown + k * kStep, at(k), k == start_k};
    r.steps.push_back(trial_step(r.state, target(), config, in));
    r.deactivations += r.steps.back().deactivate_control;
  }
  return r;
}

std::vector<TrialEventType> types(const TrialState& s) {
  std::vector<TrialEventType> out;
  for (const TrialEvent& e : s.events) out.push_back(e.type);
  return out;
}

int64_t utime_of(const TrialState& s, TrialEventType type, int nth = 0) {
  for (const TrialEvent& e : s.events)
    if (e.type == type && nth-- == 0) return e.utime;
  return -1;
}

using E = TrialEventType;

TEST(TacTrial, DwellCompletesAfterOneSecondInside) {
  // Start at k = 0, inside from k = 20 (0.2 s): success at the first sample 1 s after entering.
  const Driven r = drive([](int k) { return k < 20 ? kOut : kIn; }, 0, 1000);
  EXPECT_EQ(r.state.phase, TrialPhase::kSuccess);
  EXPECT_EQ(types(r.state),
            (std::vector<E>{E::kShown, E::kStart, E::kFirstMovement, E::kEnter, E::kSuccess}));
  EXPECT_EQ(utime_of(r.state, E::kEnter), kShown + 200'000);
  EXPECT_EQ(utime_of(r.state, E::kSuccess), kShown + 1'200'000);
  EXPECT_EQ(r.state.trajectory.size(), 121u);  // k = 0 … 120
  // One sample before the dwell completes it is still dwelling, 0.99 s in.
  const TrialStep& before = r.steps[119];
  EXPECT_EQ(before.phase, TrialPhase::kInTarget);
  EXPECT_NEAR(before.dwell_s, 0.99, 1e-12);
  EXPECT_TRUE(r.steps.back().finished);
  EXPECT_EQ(r.deactivations, 1);  // only on the last step
  EXPECT_TRUE(r.steps.back().deactivate_control);
}

TEST(TacTrial, LeavingBeforeTheDwellIsAnOvershootAndRestartsTheDwell) {
  // Inside 0.2 – 0.9 s, out 0.9 – 1.0 s, inside again from 1.0 s: success at 2.0 s, not 1.2 s.
  const Driven r =
      drive([](int k) { return (k >= 20 && k < 90) || k >= 100 ? kIn : kOut; }, 0, 1000);
  EXPECT_EQ(r.state.phase, TrialPhase::kSuccess);
  EXPECT_EQ(types(r.state), (std::vector<E>{E::kShown, E::kStart, E::kFirstMovement, E::kEnter,
                                            E::kExit, E::kEnter, E::kSuccess}));
  EXPECT_EQ(utime_of(r.state, E::kExit), kShown + 900'000);
  EXPECT_EQ(utime_of(r.state, E::kEnter, 1), kShown + 1'000'000);
  EXPECT_EQ(utime_of(r.state, E::kSuccess), kShown + 2'000'000);
  const TrialConfig config;
  const TrialMetrics m = trial_metrics(r.state, target(), config);
  EXPECT_EQ(m.overshoots, 1);
  // CT from s0 (the jump at 0.2 s) to the final entry at 1.0 s: 0.8 s, the dwell excluded.
  EXPECT_NEAR(m.completion_time_s, 0.8, 1e-12);
}

TEST(TacTrial, TimeoutFifteenSecondsAfterTheStart) {
  // Start at k = 50 (0.5 s after shown); never inside: timeout at 15.5 s after shown.
  const Driven r = drive([](int k) { return Vec2(0.001 * k, 0.3); }, 50, 5000);
  EXPECT_EQ(r.state.phase, TrialPhase::kTimeout);
  EXPECT_EQ(utime_of(r.state, E::kStart), kShown + 500'000);
  EXPECT_EQ(utime_of(r.state, E::kTimeout), kShown + 15'500'000);
  EXPECT_EQ(r.steps[r.steps.size() - 2].phase, TrialPhase::kRunning);
  EXPECT_NEAR(r.steps[r.steps.size() - 2].elapsed_s, 14.99, 1e-9);
  EXPECT_EQ(r.deactivations, 1);
  EXPECT_TRUE(std::isnan(trial_metrics(r.state, target(), TrialConfig{}).completion_time_s));
}

TEST(TacTrial, DwellAndTimeoutAreConfigurable) {
  TrialConfig config;
  config.dwell_s = 0.5;
  config.timeout_s = 2.0;
  const Driven ok = drive([](int k) { return k < 20 ? kOut : kIn; }, 0, 1000, config);
  EXPECT_EQ(utime_of(ok.state, E::kSuccess), kShown + 700'000);
  const Driven late = drive([](int) { return kOut; }, 0, 1000, config);
  EXPECT_EQ(utime_of(late.state, E::kTimeout), kShown + 2'000'000);
}

TEST(TacTrial, NoTimeoutAndNoEventsBeforeTheAttemptStarts) {
  // 30 s shown without a start (the participant takes a break): still waiting, samples kept.
  const Driven r = drive([](int) { return kIn; }, -1, 3000);
  EXPECT_EQ(r.state.phase, TrialPhase::kWaiting);
  EXPECT_EQ(types(r.state), (std::vector<E>{E::kShown}));
  EXPECT_EQ(r.deactivations, 0);
  EXPECT_EQ(r.state.trajectory.size(), 3001u);
}

TEST(TacTrial, InsideAtTheStartIsAnEntryAtTheStart) {
  const Driven r = drive([](int) { return kIn; }, 10, 1000);
  EXPECT_EQ(types(r.state),
            (std::vector<E>{E::kShown, E::kStart, E::kFirstMovement, E::kEnter, E::kSuccess}));
  EXPECT_EQ(utime_of(r.state, E::kEnter), kShown + 100'000);
  EXPECT_EQ(utime_of(r.state, E::kSuccess), kShown + 1'100'000);
}

TEST(TacTrial, MouseAttemptStartsWithTheFirstMovement) {
  TrialConfig config;
  config.start_on_first_movement = true;
  // Rests at 0 for 0.3 s, then moves 0.01 rad per sample: 0.01 < 1° (0.01745), 0.02 ≥ 1°.
  const Driven r =
      drive([](int k) { return k < 30 ? kOut : Vec2(std::min(0.01 * (k - 29), 0.5), 0); }, -1, 2000,
            config);
  EXPECT_EQ(utime_of(r.state, E::kStart), kShown + 310'000);
  EXPECT_EQ(utime_of(r.state, E::kFirstMovement), kShown + 310'000);
  EXPECT_EQ(r.state.phase, TrialPhase::kSuccess);
}

TEST(TacTrial, FirstMovementEventIsTheMetricsS0) {
  const Driven r = drive([](int k) { return Vec2(std::min(0.004 * k, 0.5), 0.0); }, 3, 2000);
  const TrialMetrics m = trial_metrics(r.state, target(), TrialConfig{});
  ASSERT_GE(m.s0, 0);
  EXPECT_EQ(utime_of(r.state, E::kFirstMovement), r.state.trajectory[m.s0].utime);
  EXPECT_EQ(utime_of(r.state, E::kEnter), r.state.trajectory[m.s1].utime);
  // 0.004 k ≥ 0.0174533 first at k = 5.
  EXPECT_EQ(m.s0, 5);
}

TEST(TacTrial, EventsAreInTimeOrderAndCarryTheirSample) {
  const Driven r =
      drive([](int k) { return (k >= 20 && k < 40) || k >= 60 ? kIn : kOut; }, 2, 1000);
  int64_t last = kShown;
  for (const TrialEvent& e : r.state.events) {
    EXPECT_GE(e.utime, last) << to_string(e.type);
    last = e.utime;
    if (e.type == E::kShown) continue;
    ASSERT_GE(e.sample, 0);
    EXPECT_EQ(r.state.trajectory[e.sample].utime, e.utime);
    EXPECT_EQ(r.state.trajectory[e.sample].phi_rad, e.phi_rad);
  }
}

TEST(TacTrial, AbortEndsTheTrialAndDeactivates) {
  TrialState s = trial_begin(kShown);
  const TrialConfig config;
  trial_step(s, target(), config, {kShown + kStep, kOut, true});
  const TrialStep a = trial_abort(s, kShown + 25'000);
  EXPECT_TRUE(a.finished);
  EXPECT_TRUE(a.deactivate_control);
  EXPECT_EQ(s.phase, TrialPhase::kAborted);
  EXPECT_EQ(s.events.back().type, E::kAborted);
  EXPECT_EQ(s.events.back().utime, kShown + 25'000);
  EXPECT_FALSE(trial_abort(s, kShown + 30'000).deactivate_control);  // already ended
}

TEST(TacTrial, StepsAfterTheEndChangeNothing) {
  Driven r = drive([](int k) { return k < 20 ? kOut : kIn; }, 0, 1000);
  const size_t samples = r.state.trajectory.size(), events = r.state.events.size();
  const TrialStep after =
      trial_step(r.state, target(), TrialConfig{}, {kShown + 9'000'000, kOut, true});
  EXPECT_FALSE(after.finished);
  EXPECT_FALSE(after.deactivate_control);
  EXPECT_EQ(r.state.trajectory.size(), samples);
  EXPECT_EQ(r.state.events.size(), events);
}

TEST(TacTrial, TargetInRadAndConfigFromTheSchedule) {
  ScheduledTarget st;
  st.kind = TargetKind::kStartConfiguration;
  st.radius_deg = 9.0;
  st.start_deg = Vec2(30.0, -45.0);
  const TrialTarget t = trial_target(st);
  EXPECT_TRUE(t.has_start);
  EXPECT_NEAR(t.circle.radius, 9.0 * kPi / 180.0, 1e-15);
  EXPECT_NEAR(t.start_rad.y(), -kPi / 4.0, 1e-15);
  EXPECT_EQ(t.circle.centre, Vec2::Zero());
  TacSchedule schedule;
  schedule.dwell_s = 0.75;
  schedule.timeout_s = 20.0;
  const TrialConfig c = trial_config(schedule, MetricsSettings{2.0}, true);
  EXPECT_EQ(c.dwell_s, 0.75);
  EXPECT_EQ(c.timeout_s, 20.0);
  EXPECT_EQ(c.metrics.first_movement_deg, 2.0);
  EXPECT_TRUE(c.start_on_first_movement);
}

}  // namespace
}  // namespace forearm
