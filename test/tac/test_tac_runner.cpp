// The TAC session runner: runs and trials in order, the interval and the break between runs, the
// prosthesis start configuration, per-device attempt starts, pause / resume / abort, and
// timeouts while no set-points arrive (thesis §5.5). Driven by scripted set-points whose
// completion times and path efficiencies are known in closed form.
#include "tac/tac_runner.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace forearm {
namespace {

constexpr int64_t kT0 = 10'000'000;  // µs
constexpr int64_t kStep = 10'000;    // 100 Hz set-points

// Two runs of two cursor targets: (30°, 0) r 5°, then the origin r 4°; then (0, −40°) r 6°, origin
// r 3°.
TacSchedule cursor_schedule() {
  TacSchedule s;
  s.task = TacTask::kCursor;
  s.name = "test";
  s.dwell_s = 1.0;
  s.timeout_s = 15.0;
  s.runs = {TacRun{{ScheduledTarget{TargetKind::kPeripheral, Vec2(30, 0), 5.0, Vec2::Zero()},
                    ScheduledTarget{TargetKind::kOrigin, Vec2(0, 0), 4.0, Vec2::Zero()}}},
            TacRun{{ScheduledTarget{TargetKind::kPeripheral, Vec2(0, -40), 6.0, Vec2::Zero()},
                    ScheduledTarget{TargetKind::kOrigin, Vec2(0, 0), 3.0, Vec2::Zero()}}}};
  return s;
}

TacSchedule prosthesis_schedule() {
  TacSchedule s;
  s.task = TacTask::kProsthesis;
  s.name = "test";
  s.runs = {
      TacRun{{ScheduledTarget{TargetKind::kStartConfiguration, Vec2::Zero(), 9.0, Vec2(40, 30)}}}};
  return s;
}

Vec2 deg(double a, double b) { return Vec2(deg_to_rad(a), deg_to_rad(b)); }

// Feeds set-points and ticks like the node does, collecting everything the runner asks for.
struct Driver {
  TacRunner runner;
  int64_t now = kT0;
  Vec2 phi = Vec2::Zero();
  bool active = false;
  Vec2 velocity = Vec2::Zero();
  RunnerActions all;
  int activations = 0, deactivations = 0, moves = 0;

  Driver(TacSchedule s, TacRunnerSettings settings) : runner(std::move(s), settings) {}

  void take(RunnerActions a) {
    activations += a.activate_control;
    deactivations += a.deactivate_control;
    moves += a.move_setpoint.has_value();
    if (a.move_setpoint) phi = *a.move_setpoint;  // an obliging tracker
    all.merge(std::move(a));
  }
  // One 10-ms step: a set-point at `now`, then a tick.
  void step() {
    now += kStep;
    take(runner.on_setpoint({now, phi, active, velocity}));
    take(runner.tick(now));
  }
  void wait(double s) {
    for (int64_t end = now + std::llround(s * 1e6); now < end;) step();
  }
  // Straight line from the current phi to `to` in `s` seconds.
  void move_to(const Vec2& to, double s) {
    const Vec2 from = phi;
    const int n = int(std::lround(s * 1e6 / double(kStep)));
    for (int k = 1; k <= n; ++k) {
      phi = from + (to - from) * (double(k) / n);
      step();
    }
  }
  void command(const std::string& name) { take(runner.command(name, now)); }
};

TacRunnerSettings imu_settings() {
  TacRunnerSettings s;
  s.device = TacDevice::kImu;
  s.interval_s = 0.5;
  s.break_s = -1.0;
  return s;
}

TEST(TacRunner, IdleUntilTheOperatorStarts) {
  Driver d(cursor_schedule(), imu_settings());
  d.wait(1.0);
  EXPECT_EQ(d.runner.view(d.now).phase, RunnerPhase::kIdle);
  d.command("task:start");
  const RunnerView v = d.runner.view(d.now);
  EXPECT_EQ(v.phase, RunnerPhase::kTrial);
  EXPECT_EQ(v.run, 1);
  EXPECT_EQ(v.trial, 1);
  EXPECT_EQ(v.trials_in_run, 2);
  EXPECT_EQ(v.target.centre_deg, Vec2(30, 0));
  ASSERT_TRUE(d.all.rotation_only.has_value());
  EXPECT_FALSE(*d.all.rotation_only);
}

TEST(TacRunner, ImuTrialStartsWithActivationAndEndsWithDeactivation) {
  Driver d(cursor_schedule(), imu_settings());
  d.command("task:start");
  d.wait(2.0);  // shown, not started: no timeout however long
  EXPECT_EQ(d.runner.view(d.now).trial_phase, TrialPhase::kWaiting);
  d.active = true;  // the click
  d.wait(0.3);
  EXPECT_EQ(d.runner.view(d.now).trial_phase, TrialPhase::kRunning);
  // Straight to the centre in 1 s: enters the 5° circle at 25°, i.e. after 25/30 of the move.
  d.move_to(deg(30, 0), 1.0);
  d.wait(1.2);
  ASSERT_EQ(d.all.finished.size(), 1u);
  const TacTrialRecord& r = d.all.finished[0];
  EXPECT_EQ(r.run, 1);
  EXPECT_EQ(r.trial, 1);
  EXPECT_EQ(r.outcome, TrialPhase::kSuccess);
  // s0: the first sample ≥ 1° from home, 0.04 s into the move (1.2°); s1: the first ≥ 25°
  // (k = 84 of 100, 25.2°). CT = 0.80 s; a straight path gives PE = 1.
  EXPECT_NEAR(r.metrics.completion_time_s, 0.80, 1e-9);
  EXPECT_NEAR(r.metrics.path_efficiency, 1.0, 1e-9);
  EXPECT_EQ(r.metrics.overshoots, 0);
  EXPECT_EQ(d.deactivations, 1);
  EXPECT_EQ(d.runner.view(d.now).phase, RunnerPhase::kInterval);
}

TEST(TacRunner, IntervalThenNextTargetThenBreakBetweenRunsThenDone) {
  Driver d(cursor_schedule(), imu_settings());
  d.command("task:start");
  const Vec2 targets[] = {deg(30, 0), deg(0, 0), deg(0, -40), deg(0, 0)};
  for (int i = 0; i < 4; ++i) {
    if (i == 2) {
      d.wait(3.0);  // break_s < 0: waits for the operator however long
      EXPECT_EQ(d.runner.view(d.now).phase, RunnerPhase::kBreakBetweenRuns);
      EXPECT_EQ(d.runner.view(d.now).run, 2);
      d.command("task:resume");
    }
    ASSERT_EQ(d.runner.view(d.now).phase, RunnerPhase::kTrial) << "trial " << i;
    d.active = true;
    d.step();
    d.move_to(targets[i], 0.5);
    d.wait(1.1);
    d.active = false;  // the tracker obeyed the deactivation
    EXPECT_EQ(d.all.finished.size(), size_t(i + 1));
    // Success came 1.0 s after the entry (at 0.42 s of 0.5): 0.18 s into the 0.5-s interval.
    EXPECT_EQ(d.runner.view(d.now).phase, RunnerPhase::kInterval);
    d.wait(0.25);
    EXPECT_EQ(d.runner.view(d.now).phase, RunnerPhase::kInterval);
    d.wait(0.2);
  }
  EXPECT_EQ(d.runner.view(d.now).phase, RunnerPhase::kDone);
  EXPECT_TRUE(d.runner.done());
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(d.all.finished[i].outcome, TrialPhase::kSuccess);
    EXPECT_EQ(d.all.finished[i].run, int(i / 2) + 1);
    EXPECT_EQ(d.all.finished[i].trial, int(i % 2) + 1);
  }
}

TEST(TacRunner, TimedBreakContinuesByItself) {
  TacRunnerSettings s = imu_settings();
  s.break_s = 2.0;
  s.interval_s = 0.0;
  Driver d(cursor_schedule(), s);
  d.command("task:start");
  for (int i = 0; i < 2; ++i) {
    d.active = true;
    d.step();
    d.move_to(i == 0 ? deg(30, 0) : deg(0, 0), 0.3);
    d.wait(1.05);
    d.active = false;
  }
  d.wait(0.05);
  EXPECT_EQ(d.runner.view(d.now).phase, RunnerPhase::kBreakBetweenRuns);
  d.wait(1.5);
  EXPECT_EQ(d.runner.view(d.now).phase, RunnerPhase::kBreakBetweenRuns);
  d.wait(0.7);
  EXPECT_EQ(d.runner.view(d.now).phase, RunnerPhase::kTrial);
  EXPECT_EQ(d.runner.view(d.now).run, 2);
}

TEST(TacRunner, TimeoutFiresWhileSetpointsStop) {
  Driver d(cursor_schedule(), imu_settings());
  d.command("task:start");
  d.active = true;
  d.step();
  // No more set-points (a frozen tracker): ticks alone must end the trial at 15 s.
  for (int k = 0; k < 1600; ++k) {
    d.now += kStep;
    d.take(d.runner.tick(d.now));
  }
  ASSERT_EQ(d.all.finished.size(), 1u);
  const TacTrialRecord& r = d.all.finished[0];
  EXPECT_EQ(r.outcome, TrialPhase::kTimeout);
  EXPECT_NEAR(end_time_s(r) - event_time_s(r, TrialEventType::kStart), 15.0, 0.11);
  EXPECT_TRUE(std::isnan(r.metrics.completion_time_s));
  EXPECT_EQ(d.deactivations, 1);
}

TEST(TacRunner, ProsthesisTrialIsShownOnlyOnceTheSetpointIsAtTheStart) {
  TacRunnerSettings s = imu_settings();
  Driver d(prosthesis_schedule(), s);
  // A tracker that does not (yet) obey: the request is repeated, nothing is shown.
  d.take(d.runner.start(d.now));
  ASSERT_EQ(d.moves, 1);
  ASSERT_TRUE(d.all.move_setpoint.has_value());
  EXPECT_NEAR((*d.all.move_setpoint - deg(40, 30)).norm(), 0.0, 1e-12);
  d.phi = Vec2::Zero();  // ignore the request
  for (int k = 0; k < 120; ++k) {
    d.now += kStep;
    d.runner.on_setpoint({d.now, Vec2::Zero(), false, Vec2::Zero()});
    const RunnerActions a = d.runner.tick(d.now);
    d.moves += a.move_setpoint.has_value();
  }
  EXPECT_EQ(d.runner.view(d.now).phase, RunnerPhase::kPreparing);
  EXPECT_EQ(d.moves, 3);  // at 0, 0.5 and 1.0 s
  // Now it obeys: the trial is shown with the start as its first sample.
  d.phi = deg(40, 30);
  d.step();
  EXPECT_EQ(d.runner.view(d.now).phase, RunnerPhase::kTrial);
  d.active = true;
  d.step();
  d.move_to(Vec2::Zero(), 1.0);
  d.wait(1.1);
  ASSERT_EQ(d.all.finished.size(), 1u);
  const TacTrialRecord& r = d.all.finished[0];
  EXPECT_EQ(r.outcome, TrialPhase::kSuccess);
  EXPECT_NEAR((r.trajectory.front().phi_rad - deg(40, 30)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(r.metrics.path_efficiency, 1.0, 1e-9);
  EXPECT_TRUE(d.runner.done() || d.runner.view(d.now).phase == RunnerPhase::kInterval);
}

TEST(TacRunner, FourChannelControlIsSwitchedOnAtShowAndStartsWithVelocity) {
  TacRunnerSettings s = imu_settings();
  s.device = TacDevice::kEmg4;
  Driver d(cursor_schedule(), s);
  d.command("task:start");
  EXPECT_EQ(d.activations, 1);
  d.active = true;  // the tracker obeyed
  d.wait(1.0);
  EXPECT_EQ(d.runner.view(d.now).trial_phase, TrialPhase::kWaiting);  // active, but no EMG yet
  d.velocity = Vec2(0.5, 0);
  d.step();
  EXPECT_EQ(d.runner.view(d.now).trial_phase, TrialPhase::kRunning);
}

// The tracker's watchdog switched the four-channel control off while the target was shown (a
// stale sensor): the runner asks again every start_retry_s, so the trial does not wait for ever;
// once control is on it asks no more.
TEST(TacRunner, FourChannelControlSwitchedOffByTheTrackerIsAskedForAgain) {
  TacRunnerSettings s = imu_settings();
  s.device = TacDevice::kEmg4;
  s.start_retry_s = 0.5;
  Driver d(cursor_schedule(), s);
  d.command("task:start");
  EXPECT_EQ(d.activations, 1);
  d.active = false;  // the tracker refused, or its watchdog went off at once
  d.wait(1.2);       // set-points at 100 Hz: asked again at 0.5 s and 1.0 s
  EXPECT_EQ(d.activations, 3);
  EXPECT_EQ(d.runner.view(d.now).trial_phase, TrialPhase::kWaiting);
  d.active = true;
  d.wait(1.0);
  EXPECT_EQ(d.activations, 3);
  d.velocity = Vec2(0.5, 0);
  d.step();
  EXPECT_EQ(d.runner.view(d.now).trial_phase, TrialPhase::kRunning);
}

TEST(TacRunner, MouseStartsWithTheFirstMovementAndHasNoControlToSwitch) {
  TacRunnerSettings s = imu_settings();
  s.device = TacDevice::kMouse;
  Driver d(cursor_schedule(), s);
  d.command("task:start");
  d.active = true;  // the mouse's set-points are always active
  d.wait(1.0);
  EXPECT_EQ(d.runner.view(d.now).trial_phase, TrialPhase::kWaiting);
  d.move_to(deg(30, 0), 0.5);
  d.wait(1.1);
  ASSERT_EQ(d.all.finished.size(), 1u);
  EXPECT_EQ(d.all.finished[0].outcome, TrialPhase::kSuccess);
  EXPECT_EQ(d.activations + d.deactivations, 0);
}

TEST(TacRunner, PauseAbortsTheRunningTrialAndResumesWithTheNextTarget) {
  Driver d(cursor_schedule(), imu_settings());
  d.command("task:start");
  d.active = true;
  d.step();
  d.move_to(deg(10, 0), 0.3);
  d.command("task:pause");
  ASSERT_EQ(d.all.finished.size(), 1u);
  EXPECT_EQ(d.all.finished[0].outcome, TrialPhase::kAborted);
  EXPECT_EQ(d.deactivations, 1);
  d.active = false;
  d.wait(5.0);
  EXPECT_EQ(d.runner.view(d.now).phase, RunnerPhase::kPaused);
  d.command("task:resume");
  const RunnerView v = d.runner.view(d.now);
  EXPECT_EQ(v.phase, RunnerPhase::kTrial);
  EXPECT_EQ(v.trial, 2);
  EXPECT_EQ(v.target.kind, TargetKind::kOrigin);
}

TEST(TacRunner, AbortEndsTheSessionKeepingTheTrial) {
  Driver d(cursor_schedule(), imu_settings());
  d.command("task:start");
  d.active = true;
  d.step();
  d.move_to(deg(10, 0), 0.3);
  d.command("task:abort");
  ASSERT_EQ(d.all.finished.size(), 1u);
  EXPECT_EQ(d.all.finished[0].outcome, TrialPhase::kAborted);
  EXPECT_TRUE(d.runner.done());
  d.command("task:resume");  // nothing more after the end
  d.wait(1.0);
  EXPECT_EQ(d.all.finished.size(), 1u);
}

TEST(TacRunner, NonFiniteSetpointsAreIgnored) {
  Driver d(cursor_schedule(), imu_settings());
  d.command("task:start");
  d.active = true;
  d.step();
  d.take(d.runner.on_setpoint({d.now + 1, Vec2(NAN, 0), true, Vec2::Zero()}));
  d.move_to(deg(30, 0), 0.5);
  d.wait(1.1);
  ASSERT_EQ(d.all.finished.size(), 1u);
  for (const TrajectorySample& p : d.all.finished[0].trajectory) EXPECT_TRUE(p.phi_rad.allFinite());
}

TEST(TacRunner, SingleDofSessionsAskForRotationOnly) {
  TacSchedule s = cursor_schedule();
  s.task = TacTask::kSingleDof;
  Driver d(s, imu_settings());
  d.command("task:start");
  ASSERT_TRUE(d.all.rotation_only.has_value());
  EXPECT_TRUE(*d.all.rotation_only);
}

TEST(TacRunner, BadInputIsRefusedWithTheName) {
  Driver d(cursor_schedule(), imu_settings());
  try {
    d.command("task:stop");
    FAIL() << "accepted an unknown command";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("task:stop"), std::string::npos);
  }
  TacRunnerSettings bad = imu_settings();
  bad.stall_s = 0;
  EXPECT_THROW(TacRunner(cursor_schedule(), bad), std::invalid_argument);
  TacSchedule empty = cursor_schedule();
  empty.runs.clear();
  EXPECT_THROW(TacRunner(empty, imu_settings()), std::invalid_argument);
  EXPECT_EQ(parse_tac_device("emg4"), TacDevice::kEmg4);
  EXPECT_THROW(parse_tac_device("joystick"), std::invalid_argument);
}

// Training (§6.3.1): targets the conductor places, run like trials, recorded apart; Start test
// runs the schedule as without a training.
namespace training {

TEST(TacRunnerTraining, TargetsAreRunButNeverCountedAndStartTestRunsTheSchedule) {
  Driver d(cursor_schedule(), imu_settings());
  d.take(d.runner.begin_training(d.now));
  RunnerView v = d.runner.view(d.now);
  EXPECT_EQ(v.phase, RunnerPhase::kTraining);
  EXPECT_TRUE(v.training);
  EXPECT_EQ(v.run, 0);
  EXPECT_EQ(v.training_targets, 0);
  d.wait(1.0);  // free control: nothing shown, nothing ends
  EXPECT_EQ(d.runner.view(d.now).phase, RunnerPhase::kTraining);

  d.take(d.runner.place_training_target(deg(20, 10), d.now));
  v = d.runner.view(d.now);
  EXPECT_EQ(v.phase, RunnerPhase::kTrial);
  EXPECT_EQ(v.trial, 1);
  EXPECT_NEAR((v.target.centre_deg - Vec2(20, 10)).norm(), 0.0, 1e-9);
  EXPECT_EQ(v.target.radius_deg, 5.4);  // the settings' default
  d.active = true;
  d.wait(0.1);
  d.move_to(deg(20, 10), 1.0);
  d.wait(1.2);  // dwell 1 s
  ASSERT_EQ(d.all.training_finished.size(), 1u);
  EXPECT_TRUE(d.all.finished.empty()) << "a training target is never a result";
  EXPECT_EQ(d.all.training_finished[0].run, 0);
  EXPECT_EQ(d.all.training_finished[0].trial, 1);
  EXPECT_EQ(d.all.training_finished[0].outcome, TrialPhase::kSuccess);
  d.active = false;  // the runner switched control off at the end, as after a trial
  d.wait(0.6);       // the interval
  EXPECT_EQ(d.runner.view(d.now).phase, RunnerPhase::kTraining);

  // A second target, replaced by Start test while it runs: kept as an aborted training record.
  d.take(d.runner.place_training_target(deg(-40, 0), d.now));
  d.active = true;
  d.move_to(deg(-10, 0), 0.5);
  d.all.move_setpoint.reset();
  d.all.deactivate_control = false;
  d.command("task:start");
  // The test starts from the schedule's start (the origin), not where the training left the
  // cursor, and with control off (the first attempt is activated anew).
  ASSERT_TRUE(d.all.move_setpoint.has_value());
  EXPECT_EQ(*d.all.move_setpoint, Vec2::Zero());
  EXPECT_TRUE(d.all.deactivate_control);
  ASSERT_EQ(d.all.training_finished.size(), 2u);
  EXPECT_EQ(d.all.training_finished[1].outcome, TrialPhase::kAborted);
  const TrainingTally& t = d.runner.training_tally();
  EXPECT_EQ(t.placed, 2);
  EXPECT_EQ(t.reached, 1);
  EXPECT_EQ(t.aborted, 1);
  EXPECT_EQ(t.ended_utime, d.now);
  EXPECT_NEAR(t.duration_s(), double(d.now - kT0) * 1e-6, 1e-9);

  v = d.runner.view(d.now);
  EXPECT_FALSE(v.training);
  EXPECT_EQ(v.run, 1);
  EXPECT_EQ(v.trial, 1);
  EXPECT_EQ(v.target.centre_deg, Vec2(30, 0)) << "the test starts with the schedule's first";
  EXPECT_EQ(v.trials_done, 0);

  // The schedule's four trials, by timeout; then done with exactly those four records.
  d.active = false;
  for (int i = 0; i < 4 && !d.runner.done(); ++i) {
    d.wait(0.2);
    d.active = true;
    d.wait(16.0);
    d.active = false;
    d.command("task:resume");  // the break after run 1
  }
  d.wait(1.0);
  EXPECT_TRUE(d.runner.done());
  EXPECT_EQ(d.all.finished.size(), 4u);
  EXPECT_EQ(d.all.training_finished.size(), 2u);
  EXPECT_EQ(d.runner.view(d.now).trials_done, 4);
}

TEST(TacRunnerTraining, PlacementsReplaceClampAndKeepTheSingleDofAxis) {
  TacSchedule s = cursor_schedule();
  s.task = TacTask::kSingleDof;
  Driver d(s, imu_settings());
  EXPECT_FALSE(d.runner.place_training_target(deg(10, 10), d.now).changed) << "not training yet";
  d.take(d.runner.begin_training(d.now));
  ASSERT_TRUE(d.all.rotation_only.has_value());
  EXPECT_TRUE(*d.all.rotation_only);
  d.take(d.runner.place_training_target(deg(20, 30), d.now));
  EXPECT_NEAR((d.runner.view(d.now).target.centre_deg - Vec2(20, 0)).norm(), 0.0, 1e-9);
  d.active = true;
  d.wait(0.3);
  // A new spot while this one runs: the running one is kept as aborted, the new one shown.
  d.take(d.runner.place_training_target(deg(200, 0), d.now));
  ASSERT_EQ(d.all.training_finished.size(), 1u);
  EXPECT_EQ(d.all.training_finished[0].outcome, TrialPhase::kAborted);
  EXPECT_NEAR((d.runner.view(d.now).target.centre_deg - Vec2(90, 0)).norm(), 0.0, 1e-9);
  EXPECT_EQ(d.runner.view(d.now).training_targets, 2);
  EXPECT_FALSE(d.runner.place_training_target(Vec2(NAN, 0), d.now).changed);
  EXPECT_EQ(d.runner.view(d.now).training_targets, 2);
  // Pause and resume belong to the test.
  EXPECT_FALSE(d.runner.pause(d.now).changed);
  EXPECT_FALSE(d.runner.resume(d.now).changed);
  EXPECT_TRUE(d.runner.training());
}

TEST(TacRunnerTraining, ProsthesisSpotIsAStartConfigurationWithTheScheduleTolerance) {
  Driver d(prosthesis_schedule(), imu_settings());
  d.take(d.runner.begin_training(d.now));
  d.take(d.runner.place_training_target(deg(-30, 20), d.now));
  ASSERT_TRUE(d.all.move_setpoint.has_value());
  EXPECT_NEAR((*d.all.move_setpoint - deg(-30, 20)).norm(), 0.0, 1e-12);
  d.step();  // the obliging tracker is there: shown
  const RunnerView v = d.runner.view(d.now);
  EXPECT_EQ(v.phase, RunnerPhase::kTrial);
  EXPECT_EQ(v.target.kind, TargetKind::kStartConfiguration);
  EXPECT_EQ(v.target.radius_deg, 9.0);
  EXPECT_EQ(v.target.centre_deg, Vec2::Zero());
}

// The long-term protocol's training list (§5.5.3): placed by the runner one after another, then
// the conductor's targets, then Start test.
TEST(TacRunnerTraining, ATrainingListIsPlacedFirstOneAfterAnother) {
  const TacSchedule list = prosthesis_schedule();
  std::vector<ScheduledTarget> scheduled = {
      ScheduledTarget{TargetKind::kStartConfiguration, Vec2::Zero(), 9.0, Vec2(-20, 10)},
      ScheduledTarget{TargetKind::kStartConfiguration, Vec2::Zero(), 9.0, Vec2(35, -5)}};
  Driver d(list, imu_settings());
  d.take(d.runner.begin_training(d.now, scheduled));
  ASSERT_TRUE(d.all.move_setpoint.has_value());
  EXPECT_NEAR((*d.all.move_setpoint - deg(-20, 10)).norm(), 0.0, 1e-12);
  for (int k = 0; k < 2; ++k) {
    d.step();  // at the start: shown
    RunnerView v = d.runner.view(d.now);
    EXPECT_EQ(v.phase, RunnerPhase::kTrial) << k;
    EXPECT_EQ(v.trial, k + 1);
    EXPECT_EQ(v.training_scheduled, 2);
    EXPECT_EQ(v.target.start_deg, scheduled[k].start_deg);
    d.active = true;
    d.step();
    d.move_to(Vec2::Zero(), 0.5);
    d.wait(1.1);
    d.active = false;
    d.wait(0.6);  // the interval; then the next of the list
  }
  ASSERT_EQ(d.all.training_finished.size(), 2u);
  EXPECT_EQ(d.all.training_finished[0].outcome, TrialPhase::kSuccess);
  EXPECT_EQ(d.all.training_finished[1].outcome, TrialPhase::kSuccess);
  EXPECT_EQ(d.runner.view(d.now).phase, RunnerPhase::kTraining) << "the list is done: waiting";
  EXPECT_TRUE(d.all.finished.empty());
  d.command("task:start");
  EXPECT_EQ(d.runner.training_tally().placed, 2);
  EXPECT_FALSE(d.runner.training());
  EXPECT_EQ(d.runner.view(d.now).target.start_deg, Vec2(40, 30)) << "the test's first";
}

TEST(TacRunnerTraining, FourChannelControlIsOnBetweenTrainingTargets) {
  TacRunnerSettings s = imu_settings();
  s.device = TacDevice::kEmg4;
  Driver d(cursor_schedule(), s);
  d.take(d.runner.begin_training(d.now));
  EXPECT_EQ(d.activations, 1) << "free control with no switch of the participant's own";
  d.take(d.runner.abort(d.now));
  EXPECT_TRUE(d.runner.done());
  EXPECT_FALSE(d.runner.training());
  EXPECT_EQ(d.runner.training_tally().ended_utime, d.now);
}

}  // namespace training

}  // namespace
}  // namespace forearm
