// The TAC task runner as a real process on a real bus, with a headless forearm-viz beside it: a
// full headless run in CI of a short cursor schedule and a short prosthesis schedule, driven by
// scripted set-points, with the metrics checked against the script. This test
// plays the tracker: it publishes the set-points of a scripted participant (a click, then a
// straight movement, one with an overshoot), obeys the runner's DEACTIVATE / SET_SETPOINT, and
// computes CT, PE and overshoots from what it published, independently of tac_metrics. The
// results folder, the TRIAL_RESULT messages and the recompute from the raw trajectories must
// all agree with the script.
#include "bus/channels.hpp"
#include "bus/clock.hpp"
#include "bus/lcm_connection.hpp"
#include "tac/tac_results.hpp"
#include "tac/tac_schedule.hpp"
#include "support/run_command.hpp"

#include "forearm/control_cmd_t.hpp"
#include "forearm/setpoint_t.hpp"
#include "forearm/task_state_t.hpp"
#include "forearm/trial_result_t.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

using namespace forearm;
using namespace forearm::test;
namespace fs = std::filesystem;

namespace {

constexpr double kStepDeg = 0.5;           // scripted speed: 0.5° per 10-ms set-point (50°/s)
constexpr double kOvershootDeg = 3.0;      // trial 2 goes this far past the far edge, then back
constexpr double kFirstMovementDeg = 1.0;  // forearm-task's default threshold

// What the script did in one trial, in its own terms.
struct ScriptedTrial {
  std::vector<int64_t> utimes;
  std::vector<Vec2> phi_deg;
  std::vector<bool> active;
  Vec2 target_deg = Vec2::Zero();
  double radius_deg = 0;
};

// The metrics of a scripted trial by the definitions of §5.5 / eq. 5.22–5.23, computed here
// from the script's own record. Every scripted movement into the target is radial, so the
// distance to the edge crossing into s1 is |p(s1−1) − c| − r.
struct ScriptMetrics {
  int64_t s0 = -1, s1 = -1;
  double completion_time_s = NAN, path_efficiency = NAN;
  int overshoots = 0;
};
ScriptMetrics script_metrics(const ScriptedTrial& t) {
  ScriptMetrics m;
  const auto in = [&](size_t k) { return (t.phi_deg[k] - t.target_deg).norm() <= t.radius_deg; };
  const Vec2 home = t.phi_deg.front();
  size_t start = 0;
  while (start < t.active.size() && !t.active[start]) ++start;
  for (size_t k = start; k < t.phi_deg.size(); ++k) {
    if (m.s0 < 0 && ((t.phi_deg[k] - home).norm() >= kFirstMovementDeg || in(k))) m.s0 = int64_t(k);
    if (k > start && in(k) && !in(k - 1)) m.s1 = int64_t(k);
    if (k > start && !in(k) && in(k - 1)) ++m.overshoots;
  }
  if (m.s0 < 0 || m.s1 <= m.s0) return m;
  m.completion_time_s = double(t.utimes[size_t(m.s1)] - t.utimes[size_t(m.s0)]) * 1e-6;
  double travelled = 0;
  for (int64_t k = m.s0 + 1; k < m.s1; ++k) travelled += (t.phi_deg[k] - t.phi_deg[k - 1]).norm();
  travelled += (t.phi_deg[size_t(m.s1 - 1)] - t.target_deg).norm() - t.radius_deg;
  const double shortest =
      std::max(0.0, (t.phi_deg[size_t(m.s0)] - t.target_deg).norm() - t.radius_deg);
  m.path_efficiency = shortest / travelled;
  return m;
}

// Plays tracker and participant: 100 Hz set-points; on a new target (TASK_STATE waiting) waits
// 0.2 s, "clicks" (active), moves straight to the target centre — or, for overshoot trials, on
// along the same line to kOvershootDeg past the far edge and back to the centre.
class ScriptedTracker {
 public:
  ScriptedTracker(const std::string& url, const bus::Channels& ch, std::vector<bool> overshoot)
      : lcm_(bus::open_lcm(url)), ch_(ch), overshoot_(std::move(overshoot)) {
    bus::subscribe(*lcm_, ch_.task_state(), &ScriptedTracker::on_state, this);
    bus::subscribe(*lcm_, ch_.control_cmd(), &ScriptedTracker::on_command, this);
    bus::subscribe(*lcm_, ch_.trial_result(), &ScriptedTracker::on_result, this);
  }

  // Runs until TASK_STATE says done (or the time limit).
  void run(double limit_s) {
    const auto start = std::chrono::steady_clock::now();
    auto next = start;
    while (std::chrono::steady_clock::now() - start < std::chrono::duration<double>(limit_s)) {
      while (lcm_->handleTimeout(0) > 0) {}
      if (done_ && ++after_done_ > 20) return;
      step();
      next += std::chrono::milliseconds(10);
      std::this_thread::sleep_until(next);
    }
    timed_out_ = true;
  }

  std::vector<ScriptedTrial> trials;
  std::vector<trial_result_t> results;
  int deactivations = 0, set_setpoints = 0, states = 0;
  bool timed_out_ = false;

 private:
  void on_state(const lcm::ReceiveBuffer*, const std::string&, const task_state_t* m) {
    ++states;
    state_ = *m;
    if (m->phase == task_state_t::PHASE_DONE) done_ = true;
  }
  void on_command(const lcm::ReceiveBuffer*, const std::string&, const control_cmd_t* m) {
    if (m->command == control_cmd_t::DEACTIVATE) {
      active_ = false;
      ++deactivations;
    } else if (m->command == control_cmd_t::SET_SETPOINT) {
      phi_deg_ = Vec2(rad_to_deg(m->setpoint_rad[0]), rad_to_deg(m->setpoint_rad[1]));
      ++set_setpoints;
    }
  }
  void on_result(const lcm::ReceiveBuffer*, const std::string&, const trial_result_t* m) {
    results.push_back(*m);
  }

  void step() {
    const int trial_key = state_.run * 1000 + state_.trial;
    const bool at_start =
        state_.task != "prosthesis" || (phi_deg_ - deg(state_.start_rad)).norm() < 1e-6;
    if (state_.phase == task_state_t::PHASE_WAITING && trial_key != current_key_ && at_start) {
      // A new target: the script begins it (after the runner has shown it with our start).
      current_key_ = trial_key;
      trials.emplace_back();
      ticks_in_trial_ = 0;
      target_ = deg(state_.target_rad);
      radius_ = rad_to_deg(state_.target_radius_rad);
      home_ = phi_deg_;
      const Vec2 to_target = target_ - home_;
      dir_ = to_target / to_target.norm();
      over_ = overshoot_[trials.size() - 1];
      turn_ = target_ + dir_ * (radius_ + kOvershootDeg);
      going_out_ = true;
    }
    if (current_key_ >= 0 && state_.phase >= task_state_t::PHASE_WAITING &&
        state_.phase <= task_state_t::PHASE_IN_TARGET && !trials.empty()) {
      ++ticks_in_trial_;
      if (ticks_in_trial_ == 20) active_ = true;  // the click, 0.2 s after the target appeared
      if (active_ && ticks_in_trial_ > 20) move();
    }
    publish();
  }

  void move() {
    const Vec2 goal = over_ && going_out_ ? turn_ : target_;
    const Vec2 d = goal - phi_deg_;
    if (d.norm() <= kStepDeg) {
      phi_deg_ = goal;
      if (over_ && going_out_) going_out_ = false;
    } else {
      phi_deg_ += d / d.norm() * kStepDeg;
    }
  }

  void publish() {
    setpoint_t m{};
    m.utime = bus::host_utime();
    m.seq = seq_++;
    m.sample_utime = m.utime;
    m.sample_seq = m.seq;
    m.phi_rad[0] = deg_to_rad(phi_deg_.x());
    m.phi_rad[1] = deg_to_rad(phi_deg_.y());
    m.active = active_;
    m.mode = setpoint_t::MODE_IMU_ORIENTATION;
    m.source = "test:scripted";
    lcm_->publish(ch_.setpoint(), &m);
    // The script's record of the trial, for the checks (only while a trial runs).
    if (trials.empty() || state_.phase < task_state_t::PHASE_WAITING ||
        state_.phase > task_state_t::PHASE_IN_TARGET)
      return;
    ScriptedTrial& t = trials.back();
    t.utimes.push_back(m.utime);
    t.phi_deg.push_back(phi_deg_);
    t.active.push_back(active_);
    t.target_deg = target_;
    t.radius_deg = radius_;
  }

  static Vec2 deg(const double rad[2]) { return Vec2(rad_to_deg(rad[0]), rad_to_deg(rad[1])); }

  std::unique_ptr<lcm::LCM> lcm_;
  bus::Channels ch_;
  std::vector<bool> overshoot_;
  task_state_t state_{};
  bool done_ = false;
  int after_done_ = 0;
  int current_key_ = -1;
  int ticks_in_trial_ = 0;
  bool active_ = false;
  Vec2 phi_deg_ = Vec2::Zero();
  Vec2 target_ = Vec2::Zero(), home_ = Vec2::Zero(), dir_ = Vec2::Zero(), turn_ = Vec2::Zero();
  double radius_ = 0;
  bool over_ = false, going_out_ = true;
  int64_t seq_ = 0;
};

ScheduledTarget target(TargetKind kind, Vec2 centre, double radius, Vec2 start = Vec2::Zero()) {
  return ScheduledTarget{kind, centre, radius, start};
}

struct Outcome {
  CommandResult task, viz;
  std::vector<ScriptedTrial> script;
  std::vector<trial_result_t> results;
  TacSessionData session;
  int deactivations = 0, set_setpoints = 0;
};

Outcome run_session(const TacSchedule& schedule, std::vector<bool> overshoot,
                    const std::string& tag) {
  TempDir dir(tag);
  const std::string schedule_path = dir.path() + "/schedule.json";
  save_schedule(schedule, schedule_path);
  const std::string url = isolated_lcm_url();
  const std::string prefix = "TASK" + std::to_string(getpid()) + tag + "_";
  const std::string results = dir.path() + "/results";
  ScriptedTracker script(url, bus::Channels{prefix}, std::move(overshoot));

  Outcome o;
  int viz_pid = 0;
  std::thread viz([&] {
    CommandOptions opt{60.0, {}, {}};
    opt.actions.push_back({0.0, [&](int pid) { viz_pid = pid; }});
    o.viz = run_command(
        {bin("forearm-viz"), "--headless", "--frames-dir", dir.path() + "/frames",
         "--frame-every-s", "0.5", "--fps", "30", "--lcm-url", url, "--channel-prefix", prefix},
        opt);
  });
  std::thread task([&] {
    o.task = run_command(
        {bin("forearm-task"), "--schedule", schedule_path, "--device", "imu", "--participant",
         "P99", "--group", "able-bodied", "--results", results, "--autostart", "--interval-s",
         "0.3", "--lcm-url", url, "--channel-prefix", prefix},
        CommandOptions{60.0, {}, {}});
  });
  script.run(50.0);
  task.join();
  if (viz_pid > 0) ::kill(viz_pid, SIGTERM);
  viz.join();
  EXPECT_FALSE(script.timed_out_) << "the session did not end; task: " << o.task.err;
  o.script = script.trials;
  o.results = script.results;
  o.deactivations = script.deactivations;
  o.set_setpoints = script.set_setpoints;
  o.session = read_tac_session(results);
  return o;
}

void expect_matches_script(const Outcome& o, size_t n) {
  ASSERT_EQ(o.task.exit_code, 0) << o.task.out << o.task.err;
  ASSERT_EQ(o.session.trials.size(), n) << o.task.err;
  ASSERT_EQ(o.results.size(), n);
  ASSERT_GE(o.script.size(), n);
  EXPECT_EQ(o.deactivations, int(n));  // control off after every trial (§5.5)
  for (size_t i = 0; i < n; ++i) {
    SCOPED_TRACE("trial " + std::to_string(i + 1));
    const TacTrialRecord& r = o.session.trials[i];
    const ScriptMetrics s = script_metrics(o.script[i]);
    ASSERT_EQ(r.outcome, TrialPhase::kSuccess);
    ASSERT_GE(s.s0, 0);
    ASSERT_GT(s.s1, s.s0);
    EXPECT_NEAR(r.metrics.completion_time_s, s.completion_time_s, 1e-9);
    EXPECT_NEAR(r.metrics.path_efficiency, s.path_efficiency, 1e-6);
    EXPECT_EQ(r.metrics.overshoots, s.overshoots);
    // The bus carries the same numbers as the files.
    EXPECT_EQ(o.results[i].completion_time_s, r.metrics.completion_time_s);
    EXPECT_EQ(o.results[i].path_efficiency, r.metrics.path_efficiency);
    EXPECT_EQ(o.results[i].num_points, int32_t(r.trajectory.size()));
  }
  // Recomputing every metric from the raw trajectories gives the same numbers.
  const std::vector<TacTrialRecord> again = recompute_tac_session(o.session);
  ASSERT_EQ(again.size(), n);
  for (size_t i = 0; i < n; ++i)
    EXPECT_TRUE(compare_trial_records(again[i], o.session.trials[i]).empty());
  // The viz drew the session as it went.
  EXPECT_NE(o.viz.out.find("wrote"), std::string::npos) << o.viz.out << o.viz.err;
}

TEST(TaskProcess, CursorScheduleMetricsMatchTheScript) {
  TacSchedule s;
  s.task = TacTask::kCursor;
  s.name = "process-test";
  s.dwell_s = 0.5;
  s.timeout_s = 10.0;
  s.runs = {TacRun{{target(TargetKind::kPeripheral, Vec2(30, 10), 5.0),
                    target(TargetKind::kOrigin, Vec2(0, 0), 4.0)}}};
  const Outcome o = run_session(s, {false, true}, "cursor");
  expect_matches_script(o, 2);
  if (o.session.trials.size() == 2) {
    EXPECT_EQ(o.session.trials[0].metrics.overshoots, 0);
    EXPECT_NEAR(o.session.trials[0].metrics.path_efficiency, 1.0, 1e-6);  // a straight line
    EXPECT_EQ(o.session.trials[1].metrics.overshoots, 1);
    EXPECT_LT(o.session.trials[1].metrics.path_efficiency, 0.9);
  }
  EXPECT_EQ(o.set_setpoints, 0);  // cursor targets have no start configuration
}

TEST(TaskProcess, ProsthesisScheduleStartsEachTrialFromItsConfiguration) {
  TacSchedule s;
  s.task = TacTask::kProsthesis;
  s.name = "process-test";
  s.dwell_s = 0.5;
  s.timeout_s = 10.0;
  s.runs = {TacRun{{target(TargetKind::kStartConfiguration, Vec2::Zero(), 9.0, Vec2(-35, 20)),
                    target(TargetKind::kStartConfiguration, Vec2::Zero(), 9.0, Vec2(20, -40))}}};
  const Outcome o = run_session(s, {false, false}, "prosthesis");
  expect_matches_script(o, 2);
  ASSERT_EQ(o.session.trials.size(), 2u);
  EXPECT_GE(o.set_setpoints, 2);
  const Vec2 starts[] = {Vec2(-35, 20), Vec2(20, -40)};
  for (size_t i = 0; i < 2; ++i) {
    const Vec2 home = o.session.trials[i].trajectory.front().phi_rad;
    EXPECT_NEAR(rad_to_deg(home.x()), starts[i].x(), 1e-9);
    EXPECT_NEAR(rad_to_deg(home.y()), starts[i].y(), 1e-9);
  }
}

}  // namespace

namespace {

TEST(TaskProcess, WritesTheScheduleItWouldRunAndTheLongTermLists) {
  TempDir dir("task-schedule");
  const std::string path = dir.path() + "/day2.json";
  const CommandResult r =
      run_command({bin("forearm-task"), "--long-term-day", "2", "--long-term-list", "training",
                   "--seed", "5", "--write-schedule", path});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const TacSchedule written = load_schedule(path);
  EXPECT_EQ(schedule_id(written), schedule_id(long_term_day(5, 2).training));
  EXPECT_NE(schedule_id(written), schedule_id(long_term_day(5, 2).test));
  ASSERT_EQ(written.runs.size(), 3u);
  EXPECT_EQ(written.runs[0].targets.size(), 15u);

  const std::string cursor = dir.path() + "/cursor.json";
  ASSERT_EQ(run_command({bin("forearm-task"), "--task", "cursor", "--seed", "9", "--runs", "1",
                         "--trials-per-run", "4", "--write-schedule", cursor})
                .exit_code,
            0);
  ScheduleSettings g = cursor_preset(9);
  g.runs = 1;
  g.trials_per_run = 4;
  EXPECT_EQ(schedule_id(load_schedule(cursor)), schedule_id(generate_schedule(g)));
}

TEST(TaskProcess, BadInputIsOneClearLine) {
  TempDir dir("task-bad");
  const CommandResult missing =
      run_command({bin("forearm-task"), "--schedule", dir.path() + "/none.json", "--results",
                   dir.path() + "/r"});
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.err.find("none.json"), std::string::npos) << missing.err;
  const CommandResult odd = run_command({bin("forearm-task"), "--task", "cursor",
                                         "--trials-per-run", "3", "--results", dir.path() + "/r2"});
  EXPECT_NE(odd.exit_code, 0);
  EXPECT_NE(odd.err.find("trials_per_run"), std::string::npos) << odd.err;
  const CommandResult device = run_command({bin("forearm-task"), "--device", "joystick"});
  EXPECT_NE(device.exit_code, 0);
  EXPECT_NE(device.err.find("joystick"), std::string::npos) << device.err;
}

}  // namespace
