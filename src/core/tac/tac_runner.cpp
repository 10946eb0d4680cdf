#include "tac/tac_runner.hpp"

#include "common/enum_names.hpp"

#include <cmath>
#include <stdexcept>

namespace forearm {

namespace {

int64_t to_us(double s) { return std::llround(s * 1e6); }

constexpr double kJointLimitDeg = 90.0;  // the set-points never leave ±this (the cursor plot's)

}  // namespace

constexpr EnumNames<TacDevice, 3> kTacDeviceNames{
    {{TacDevice::kImu, "imu"}, {TacDevice::kEmg4, "emg4"}, {TacDevice::kMouse, "mouse"}}};

const char* to_string(TacDevice device) { return enum_name(kTacDeviceNames, device); }

TacDevice parse_tac_device(const std::string& name) {
  if (const std::optional<TacDevice> d = enum_from_name(kTacDeviceNames, name)) return *d;
  throw std::invalid_argument("unknown device \"" + name +
                              "\" (known: " + enum_name_list(kTacDeviceNames) + ")");
}

constexpr EnumNames<RunnerPhase, 8> kRunnerPhaseNames{{{RunnerPhase::kIdle, "idle"},
                                                       {RunnerPhase::kTraining, "training"},
                                                       {RunnerPhase::kPreparing, "preparing"},
                                                       {RunnerPhase::kTrial, "trial"},
                                                       {RunnerPhase::kInterval, "interval"},
                                                       {RunnerPhase::kBreakBetweenRuns, "break"},
                                                       {RunnerPhase::kPaused, "paused"},
                                                       {RunnerPhase::kDone, "done"}}};

const char* to_string(RunnerPhase phase) { return enum_name(kRunnerPhaseNames, phase); }

void validate(const TacRunnerSettings& s) {
  auto require = [](bool ok, const char* field, const char* what) {
    if (!ok) throw std::invalid_argument(std::string(field) + ": " + what);
  };
  require(std::isfinite(s.interval_s) && s.interval_s >= 0, "interval_s", "must be ≥ 0");
  require(std::isfinite(s.break_s), "break_s", "must be finite (< 0: wait for the operator)");
  require(std::isfinite(s.stall_s) && s.stall_s > 0, "stall_s", "must be > 0");
  require(std::isfinite(s.start_tolerance_deg) && s.start_tolerance_deg > 0, "start_tolerance_deg",
          "must be > 0");
  require(std::isfinite(s.start_retry_s) && s.start_retry_s > 0, "start_retry_s", "must be > 0");
  require(std::isfinite(s.training_radius_deg) && s.training_radius_deg > 0 &&
              s.training_radius_deg <= 90,
          "training_radius_deg", "must be in (0, 90]");
  require(std::isfinite(s.metrics.first_movement_deg) && s.metrics.first_movement_deg > 0,
          "metrics.first_movement_deg", "must be > 0");
}

void RunnerActions::merge(RunnerActions o) {
  activate_control = activate_control || o.activate_control;
  deactivate_control = deactivate_control || o.deactivate_control;
  if (o.rotation_only) rotation_only = o.rotation_only;
  if (o.move_setpoint) move_setpoint = o.move_setpoint;
  for (TacTrialRecord& r : o.finished) finished.push_back(std::move(r));
  for (TacTrialRecord& r : o.training_finished) training_finished.push_back(std::move(r));
  changed = changed || o.changed;
}

TacRunner::TacRunner(TacSchedule schedule, TacRunnerSettings settings)
    : schedule_(std::move(schedule)), settings_(std::move(settings)) {
  validate(settings_);
  if (schedule_.runs.empty()) throw std::invalid_argument("the schedule has no runs");
  for (size_t r = 0; r < schedule_.runs.size(); ++r)
    if (schedule_.runs[r].targets.empty())
      throw std::invalid_argument("the schedule's run " + std::to_string(r + 1) +
                                  " has no targets");
  config_ =
      forearm::trial_config(schedule_, settings_.metrics, settings_.device == TacDevice::kMouse);
}

const ScheduledTarget& TacRunner::current_target() const {
  return training_ ? training_target_ : schedule_.runs[run_index_].targets[trial_index_];
}

RunnerActions TacRunner::command(const std::string& name, int64_t utime) {
  if (name == "task:start") return start(utime);
  if (name == "task:pause") return pause(utime);
  if (name == "task:resume") return resume(utime);
  if (name == "task:abort") return abort(utime);
  throw std::invalid_argument("unknown task command \"" + name +
                              "\" (known: task:start, task:pause, task:resume, task:abort)");
}

RunnerActions TacRunner::start(int64_t utime) {
  RunnerActions out;
  if (training_) {
    if (phase_ == RunnerPhase::kTrial) out = abort_trial(utime);  // kept as a training record
    end_training(utime);
    // The test starts where the schedule says its runs start (the origin; a prosthesis trial
    // moves the hand to its own start below), not where the training left the set-point, and
    // with control off, so the first attempt begins with its own activation.
    out.move_setpoint = Vec2::Zero();
    out.deactivate_control = settings_.device != TacDevice::kMouse;
  }
  if (phase_ != RunnerPhase::kIdle) return out;
  out.rotation_only = schedule_.task == TacTask::kSingleDof;
  out.merge(begin_target(utime));
  return out;
}

RunnerActions TacRunner::begin_training(int64_t utime, std::vector<ScheduledTarget> scheduled) {
  if (phase_ != RunnerPhase::kIdle) return {};
  training_ = true;
  training_list_ = std::move(scheduled);
  training_next_ = 0;
  training_tally_ = TrainingTally{};
  training_tally_.began_utime = utime;
  RunnerActions out;
  out.rotation_only = schedule_.task == TacTask::kSingleDof;
  out.merge(back_to_training(utime));
  return out;
}

RunnerActions TacRunner::back_to_training(int64_t utime) {
  if (training_next_ < training_list_.size()) {  // the training's own list first
    training_target_ = training_list_[training_next_++];
    ++training_tally_.placed;
    return begin_target(utime);
  }
  phase_ = RunnerPhase::kTraining;
  phase_since_utime_ = utime;
  RunnerActions out;
  // Free control: the four-channel participant has no switch of their own (as in a trial).
  out.activate_control = settings_.device == TacDevice::kEmg4;
  out.changed = true;
  return out;
}

void TacRunner::end_training(int64_t utime) {
  training_ = false;
  training_tally_.ended_utime = utime;
  phase_ = RunnerPhase::kIdle;
}

RunnerActions TacRunner::place_training_target(const Vec2& phi_rad, int64_t utime) {
  if (!training_ || !phi_rad.allFinite()) return {};
  RunnerActions out;
  if (phase_ == RunnerPhase::kTrial) out = abort_trial(utime);  // replaced: kept as aborted
  const double limit = kJointLimitDeg;
  Vec2 at = (phi_rad * kDegPerRad).cwiseMax(-limit).cwiseMin(limit);
  if (schedule_.task == TacTask::kSingleDof) at.y() = 0;  // §5.5.2: the horizontal axis only
  ScheduledTarget t;
  if (schedule_.task == TacTask::kProsthesis) {
    t.kind = TargetKind::kStartConfiguration;
    t.start_deg = at;
    t.radius_deg = schedule_.runs[0].targets[0].radius_deg;  // the schedule's tolerance
  } else {
    t.kind = TargetKind::kPeripheral;
    t.centre_deg = at;
    t.radius_deg = settings_.training_radius_deg;
  }
  training_target_ = t;
  ++training_tally_.placed;
  out.merge(begin_target(utime));
  return out;
}

RunnerActions TacRunner::pause(int64_t utime) {
  if (training_) return {};  // the training has no runs to pause; Start test ends it
  RunnerActions out;
  switch (phase_) {
    case RunnerPhase::kTrial:
      out = abort_trial(utime);
      if (!advance()) {
        phase_ = RunnerPhase::kDone;
        return out;
      }
      break;
    case RunnerPhase::kInterval:
      if (!advance()) {
        phase_ = RunnerPhase::kDone;
        out.changed = true;
        return out;
      }
      break;
    case RunnerPhase::kPreparing:
    case RunnerPhase::kBreakBetweenRuns:
      break;  // the same target comes on resume
    default:
      return {};
  }
  phase_ = RunnerPhase::kPaused;
  phase_since_utime_ = utime;
  out.changed = true;
  return out;
}

RunnerActions TacRunner::resume(int64_t utime) {
  if (training_) return {};
  if (phase_ == RunnerPhase::kIdle) return start(utime);
  if (phase_ == RunnerPhase::kPaused || phase_ == RunnerPhase::kBreakBetweenRuns)
    return begin_target(utime);
  return {};
}

RunnerActions TacRunner::abort(int64_t utime) {
  if (phase_ == RunnerPhase::kDone) return {};
  RunnerActions out;
  if (phase_ == RunnerPhase::kTrial) out = abort_trial(utime);
  if (training_) end_training(utime);
  phase_ = RunnerPhase::kDone;
  phase_since_utime_ = utime;
  out.changed = true;
  return out;
}

RunnerActions TacRunner::begin_target(int64_t utime) {
  target_ = trial_target(current_target());
  phase_since_utime_ = utime;
  if (!target_.has_start) return show_target(utime);
  phase_ = RunnerPhase::kPreparing;
  RunnerActions out;
  out.move_setpoint = target_.start_rad;
  out.changed = true;
  return out;
}

RunnerActions TacRunner::show_target(int64_t utime) {
  phase_ = RunnerPhase::kTrial;
  phase_since_utime_ = utime;
  trial_ = trial_begin(utime);
  last_step_ = TrialStep{};
  last_step_utime_ = utime;
  RunnerActions out;
  out.activate_control = settings_.device == TacDevice::kEmg4;
  activation_asked_utime_ = utime;
  out.changed = true;
  return out;
}

bool TacRunner::attempt_started(const RunnerSetpoint& sp) const {
  switch (settings_.device) {
    case TacDevice::kImu:
      return sp.active;
    case TacDevice::kEmg4:
      return sp.active && sp.velocity_rad_s.squaredNorm() > 0.0;
    case TacDevice::kMouse:
      return false;  // the first movement, by the trial's own rule
  }
  return false;
}

RunnerActions TacRunner::on_setpoint(const RunnerSetpoint& sp) {
  if (!sp.phi_rad.allFinite())
    return {};  // the tracker never sends these; a bad peer must not count
  have_setpoint_ = true;
  last_setpoint_ = sp;
  if (phase_ == RunnerPhase::kPreparing) {
    const double tol = deg_to_rad(settings_.start_tolerance_deg);
    if ((sp.phi_rad - target_.start_rad).norm() > tol) return {};
    RunnerActions out = show_target(sp.utime);
    out.merge(step_trial({sp.utime, sp.phi_rad, attempt_started(sp)}));
    return out;
  }
  if (phase_ != RunnerPhase::kTrial) return {};
  RunnerActions out = step_trial({sp.utime, sp.phi_rad, attempt_started(sp)});
  if (phase_ == RunnerPhase::kTrial && settings_.device == TacDevice::kEmg4 && !sp.active &&
      double(sp.utime - activation_asked_utime_) * 1e-6 >= settings_.start_retry_s) {
    out.activate_control = true;
    activation_asked_utime_ = sp.utime;
  }
  return out;
}

RunnerActions TacRunner::step_trial(const TrialInput& input) {
  const TrialPhase before = trial_.phase;
  last_step_ = trial_step(trial_, target_, config_, input);
  last_step_utime_ = input.utime;
  RunnerActions out;
  out.changed = trial_.phase != before;
  if (last_step_.finished) out.merge(end_trial(input.utime));
  return out;
}

RunnerActions TacRunner::end_trial(int64_t utime) {
  RunnerActions out;
  if (training_) {
    out.training_finished.push_back(
        make_trial_record(0, training_tally_.placed, current_target(), trial_, config_));
    training_tally_.reached += trial_.phase == TrialPhase::kSuccess;
    training_tally_.timeouts += trial_.phase == TrialPhase::kTimeout;
    training_tally_.aborted += trial_.phase == TrialPhase::kAborted;
  } else {
    out.finished.push_back(make_trial_record(int(run_index_) + 1, int(trial_index_) + 1,
                                             current_target(), trial_, config_));
    ++trials_done_;
  }
  out.deactivate_control = settings_.device != TacDevice::kMouse;
  out.changed = true;
  phase_ = RunnerPhase::kInterval;
  phase_since_utime_ = utime;
  return out;
}

RunnerActions TacRunner::abort_trial(int64_t utime) {
  // A trial aborted before its first set-point has no home; give it the last one known.
  if (trial_.trajectory.empty() && have_setpoint_)
    trial_.trajectory.push_back({utime, last_setpoint_.phi_rad});
  last_step_ = trial_abort(trial_, utime);
  return end_trial(utime);
}

bool TacRunner::advance() {
  new_run_ = false;
  if (++trial_index_ < schedule_.runs[run_index_].targets.size()) return true;
  trial_index_ = 0;
  new_run_ = true;
  if (++run_index_ < schedule_.runs.size()) return true;
  run_index_ = schedule_.runs.size() - 1;  // keep the indices valid for view()
  trial_index_ = schedule_.runs[run_index_].targets.size() - 1;
  return false;
}

RunnerActions TacRunner::after_interval(int64_t utime) {
  if (training_) return back_to_training(utime);
  RunnerActions out;
  out.changed = true;
  if (!advance()) {
    phase_ = RunnerPhase::kDone;
    phase_since_utime_ = utime;
    return out;
  }
  if (new_run_) {
    phase_ = RunnerPhase::kBreakBetweenRuns;
    phase_since_utime_ = utime;
    return out;
  }
  return begin_target(utime);
}

RunnerActions TacRunner::tick(int64_t utime) {
  const int64_t since = utime - phase_since_utime_;
  switch (phase_) {
    case RunnerPhase::kTrial:
      // Only a running attempt has a clock to run out; a waiting one waits for its start.
      if (have_setpoint_ && !trial_.trajectory.empty() && trial_.phase != TrialPhase::kWaiting &&
          utime - last_step_utime_ >= to_us(settings_.stall_s))
        return step_trial({utime, last_setpoint_.phi_rad, false});
      return {};
    case RunnerPhase::kPreparing:
      if (since >= to_us(settings_.start_retry_s)) {
        RunnerActions out;
        out.move_setpoint = target_.start_rad;
        phase_since_utime_ = utime;
        return out;
      }
      return {};
    case RunnerPhase::kInterval:
      if (since >= to_us(settings_.interval_s)) return after_interval(utime);
      return {};
    case RunnerPhase::kBreakBetweenRuns:
      if (settings_.break_s >= 0 && since >= to_us(settings_.break_s)) return begin_target(utime);
      return {};
    default:
      return {};
  }
}

RunnerView TacRunner::view(int64_t utime) const {
  RunnerView v;
  v.phase = phase_;
  v.trial_phase = trial_.phase;
  v.control_active = have_setpoint_ && last_setpoint_.active;
  v.cursor_rad = have_setpoint_ ? last_setpoint_.phi_rad : Vec2::Zero();
  v.trials_done = trials_done_;
  v.training = training_;
  v.training_targets = training_tally_.placed;
  if (training_) {
    v.trial = training_tally_.placed;  // run 0: the training's targets are numbered on their own
    v.training_scheduled = int(training_list_.size());
    if (phase_ != RunnerPhase::kTraining) v.target = current_target();
  } else if (phase_ != RunnerPhase::kIdle) {
    v.run = int(run_index_) + 1;
    v.trial = int(trial_index_) + 1;
    v.trials_in_run = int(schedule_.runs[run_index_].targets.size());
    v.target = current_target();
  }
  if (phase_ == RunnerPhase::kTrial || phase_ == RunnerPhase::kInterval) {
    v.elapsed_s = last_step_.elapsed_s;
    v.dwell_s = last_step_.dwell_s;
  }
  const double since_s = double(utime - phase_since_utime_) * 1e-6;
  switch (phase_) {
    case RunnerPhase::kIdle:
      v.message = "waiting for the operator to start";
      break;
    case RunnerPhase::kTraining:
      v.message = "training: free control; the conductor shows the next spot";
      break;
    case RunnerPhase::kPreparing:
      v.message = "moving to the start configuration";
      break;
    case RunnerPhase::kTrial:
      v.message =
          trial_.phase == TrialPhase::kWaiting
              ? (settings_.device == TacDevice::kImu ? "click to start" : "start when ready")
              : "";
      break;
    case RunnerPhase::kInterval:
      v.message = to_string(trial_.phase);
      break;
    case RunnerPhase::kBreakBetweenRuns:
      v.message =
          settings_.break_s < 0
              ? "break: resume when ready"
              : "break: next run in " +
                    std::to_string(int(std::ceil(std::max(0.0, settings_.break_s - since_s)))) +
                    " s";
      break;
    case RunnerPhase::kPaused:
      v.message = "paused: resume when ready";
      break;
    case RunnerPhase::kDone:
      v.message = "done";
      break;
  }
  return v;
}

}  // namespace forearm
