#pragma once
// A TAC session of one task with one input device (thesis §5.5, Table 5.1): the schedule's runs
// and trials in order, with an interval between trials, a break between runs, and the operator's
// start / pause / resume / abort. It owns one trial at a time (tac_trial.hpp) and says what the
// node must do on the bus; it never touches the bus or files itself (the task node does both).
//
//   idle ──start──▶ [preparing] ──▶ trial ──end──▶ interval ──▶ next trial … ──▶ break ──▶ … done
//                        ▲                                          (last trial of a run)
//   pause: the running trial is aborted (kept, as aborted; not counted in the rates) and the
//   session continues with the next target on resume, so that every scheduled trial has one
//   record and one trajectory file; abort: the running trial is aborted and the session is done.
//
// Per device, what starts an attempt (§5.5) and what the runner asks of the control:
//  - imu:   the control mode switching on (the participant's click, a co-contraction or a
//           CONTROL_CMD all show as setpoint_t.active); control is switched off at each end.
//  - emg4:  the first EMG activity above U_on, seen as a non-zero commanded velocity; the
//           runner switches control on when the target is shown and off at the end. Control
//           that goes off during the trial (the tracker's sEMG watchdog, a stale sensor) is asked
//           for again every start_retry_s: the participant has no switch of their own, so
//           without this the trial would wait for ever.
//  - mouse: the first movement (tac_metrics' rule); there is no control mode.
// Prosthesis trials start from a configuration: the runner asks for the set-point there
// (Actions::move_setpoint) and shows the target only once a set-point at the start has arrived,
// so that the trial's first sample is its home. The request is repeated until it is honoured.
//
// Training (§6.3.1, before each block's test): begin_training() from idle starts a phase of free
// control with the task's display and no target; the conductor places targets one at a time
// (place_training_target: a spot for the cursor, a start configuration for the prosthesis), each
// run as a trial (same state machine, dwell and timeout) whose record goes to
// RunnerActions::training_finished, never to `finished`: nothing of the training is counted. A
// new placement replaces a running training target (kept as aborted). start() ("Start test")
// ends the training, and the schedule's test runs as without it. A training may also have a list
// of its own (the long-term protocol's daily training list, §5.5.3): the runner then places the
// list's targets itself, one after another, before any the conductor places.
//
//   idle ──begin_training──▶ training ⇄ training target ──start──▶ the test, as above
//
// Time is host utime (µs) throughout: the set-points' utime and the node's clock for tick().
// tick() lets a trial end by timeout while no set-points arrive (a frozen tracker, a mouse at
// rest): after stall_s without one it steps the trial with the last set-point at the tick's time.
#include "tac/tac_summary.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace forearm {

enum class TacDevice { kImu, kEmg4, kMouse };
const char* to_string(TacDevice device);
// Throws std::invalid_argument listing the accepted names.
TacDevice parse_tac_device(const std::string& name);

struct TacRunnerSettings {
  TacDevice device = TacDevice::kImu;
  MetricsSettings metrics;
  double interval_s = 0.5;  // from a trial's end to the next target
  // Between runs: < 0 waits for the operator's "resume"; otherwise continues after this long.
  double break_s = -1.0;
  double stall_s = 0.1;               // see tick()
  double start_tolerance_deg = 0.05;  // a set-point this close to the start configuration is there
  double start_retry_s = 0.5;  // repeat an unanswered move_setpoint (emg4: activation) this late
  // Training: the radius of a cursor target the conductor places (the thesis' pencil spot has
  // none; the middle of the test targets' U(1.8°, 9°)).
  double training_radius_deg = 5.4;
};

// Throws std::invalid_argument naming the bad field.
void validate(const TacRunnerSettings& settings);

// kTraining: the training phase between its targets (free control, nothing shown); a training
// target runs through kPreparing, kTrial and kInterval like a test trial (TacRunner::training()).
enum class RunnerPhase {
  kIdle,
  kTraining,
  kPreparing,
  kTrial,
  kInterval,
  kBreakBetweenRuns,
  kPaused,
  kDone
};
const char* to_string(RunnerPhase phase);

// One set-point as the runner sees it.
struct RunnerSetpoint {
  int64_t utime = 0;
  Vec2 phi_rad = Vec2::Zero();
  bool active = false;                 // control mode on
  Vec2 velocity_rad_s = Vec2::Zero();  // commanded velocity (four-channel control)
};

// What the node must do after a call, in this order.
struct RunnerActions {
  bool activate_control = false;
  bool deactivate_control = false;
  std::optional<bool> rotation_only;     // single-DoF task (§5.5.2): hold φ2 at zero, or not
  std::optional<Vec2> move_setpoint;     // rad
  std::vector<TacTrialRecord> finished;  // trials that ended (to write and publish)
  // Training targets that ended (run 0, trial = the target's number): for the log and the
  // training folder, not for the results.
  std::vector<TacTrialRecord> training_finished;
  bool changed = false;  // the view changed (publish TASK_STATE now)
  void merge(RunnerActions other);
};

// What the participant and the operator see (TASK_STATE).
struct RunnerView {
  RunnerPhase phase = RunnerPhase::kIdle;
  TrialPhase trial_phase =
      TrialPhase::kWaiting;  // during phase trial; the last outcome during interval
  int run = 0;               // from 1; 0 before the start
  int trial = 0;             // from 1 within the run
  int trials_in_run = 0;
  ScheduledTarget target;  // the current (or next) target, deg
  Vec2 cursor_rad = Vec2::Zero();
  double elapsed_s = 0;  // since the attempt start
  double dwell_s = 0;
  bool control_active = false;
  int trials_done = 0;  // finished trials in the session, aborted ones included
  bool training = false;
  int training_targets = 0;    // placed so far
  int training_scheduled = 0;  // of the training's own list (shown as trials_in_run)
  std::string message;         // for people: "break: resume when ready", "done", …
};

class TacRunner {
 public:
  // Throws std::invalid_argument for an empty schedule or bad settings.
  TacRunner(TacSchedule schedule, TacRunnerSettings settings);

  // Operator commands. start: from idle, or from the training ("Start test"). pause/resume:
  // anytime a test trial may run. abort: ends.
  RunnerActions start(int64_t utime);
  // From idle: the training phase, with `scheduled` targets placed one after another first.
  // Nothing otherwise.
  RunnerActions begin_training(int64_t utime, std::vector<ScheduledTarget> scheduled = {});
  // During the training: the next target at φ (rad; clamped to ±90°; single-DoF: φ2 = 0).
  // Cursor: a circle of training_radius_deg there; prosthesis: the hand starts there and is
  // brought to neutral within the schedule's tolerance. Nothing outside the training or for a
  // non-finite φ.
  RunnerActions place_training_target(const Vec2& phi_rad, int64_t utime);
  RunnerActions pause(int64_t utime);
  RunnerActions resume(int64_t utime);
  RunnerActions abort(int64_t utime);
  // "task:start", "task:pause", "task:resume", "task:abort"; anything else throws
  // std::invalid_argument naming it and listing these.
  RunnerActions command(const std::string& name, int64_t utime);

  RunnerActions on_setpoint(const RunnerSetpoint& setpoint);
  RunnerActions tick(int64_t utime);

  RunnerView view(int64_t utime) const;
  bool done() const { return phase_ == RunnerPhase::kDone; }
  bool training() const { return training_; }
  const TrainingTally& training_tally() const { return training_tally_; }
  const TacSchedule& schedule() const { return schedule_; }
  const TacRunnerSettings& settings() const { return settings_; }
  const TrialConfig& trial_config() const { return config_; }

 private:
  RunnerActions begin_target(int64_t utime);
  RunnerActions show_target(int64_t utime);
  RunnerActions step_trial(const TrialInput& input);
  RunnerActions end_trial(int64_t utime);
  RunnerActions abort_trial(int64_t utime);
  RunnerActions after_interval(int64_t utime);
  // Moves to the next scheduled trial; false when there is none (the session is done).
  bool advance();
  const ScheduledTarget& current_target() const;
  bool attempt_started(const RunnerSetpoint& setpoint) const;
  RunnerActions back_to_training(int64_t utime);
  void end_training(int64_t utime);

  TacSchedule schedule_;
  TacRunnerSettings settings_;
  TrialConfig config_;
  RunnerPhase phase_ = RunnerPhase::kIdle;
  RunnerPhase paused_from_ = RunnerPhase::kIdle;
  size_t run_index_ = 0;
  size_t trial_index_ = 0;
  TrialTarget target_;
  TrialState trial_;
  TrialStep last_step_;
  bool new_run_ = false;  // advance() crossed into the next run
  int64_t phase_since_utime_ =
      0;  // when the current phase (interval, break, preparing request) began
  bool have_setpoint_ = false;
  RunnerSetpoint last_setpoint_;
  int64_t last_step_utime_ = 0;         // of the last trial step (set-point or stall)
  int64_t activation_asked_utime_ = 0;  // emg4: when control was last asked for
  int trials_done_ = 0;
  bool training_ = false;                       // in the training phase (or one of its targets)
  ScheduledTarget training_target_;             // the current training target
  std::vector<ScheduledTarget> training_list_;  // begin_training's scheduled targets
  size_t training_next_ = 0;                    // the next of them to place
  TrainingTally training_tally_;
};

}  // namespace forearm
