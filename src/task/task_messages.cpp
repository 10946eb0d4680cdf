#include "task/task_messages.hpp"

#include <cmath>

namespace forearm::task {

namespace {

// Both messages carry the target the same way: centre, radius and start in rad.
template <typename Message>
void set_target(Message& m, const ScheduledTarget& target) {
  const TrialTarget t = trial_target(target);
  m.target_rad[0] = t.circle.centre.x();
  m.target_rad[1] = t.circle.centre.y();
  m.target_radius_rad = t.circle.radius;
  m.start_rad[0] = t.start_rad.x();
  m.start_rad[1] = t.start_rad.y();
}

}  // namespace

int8_t task_phase(const RunnerView& v) {
  switch (v.phase) {
    case RunnerPhase::kIdle:
    case RunnerPhase::kTraining:
      return task_state_t::PHASE_IDLE;
    case RunnerPhase::kPreparing:
      return task_state_t::PHASE_WAITING;
    case RunnerPhase::kTrial:
    case RunnerPhase::kInterval:
      switch (v.trial_phase) {
        case TrialPhase::kWaiting:
          return task_state_t::PHASE_WAITING;
        case TrialPhase::kRunning:
          return task_state_t::PHASE_RUNNING;
        case TrialPhase::kInTarget:
          return task_state_t::PHASE_IN_TARGET;
        case TrialPhase::kSuccess:
          return task_state_t::PHASE_SUCCESS;
        case TrialPhase::kTimeout:
          return task_state_t::PHASE_TIMEOUT;
        case TrialPhase::kAborted:
          return task_state_t::PHASE_WAITING;
      }
      return task_state_t::PHASE_WAITING;
    case RunnerPhase::kBreakBetweenRuns:
    case RunnerPhase::kPaused:
      return task_state_t::PHASE_BREAK;
    case RunnerPhase::kDone:
      return task_state_t::PHASE_DONE;
  }
  return task_state_t::PHASE_IDLE;
}

task_state_t task_state_message(const RunnerView& v, const TacRunner& runner,
                                const TacSessionInfo& info, const std::string& schedule_id) {
  task_state_t m{};
  m.task = to_string(runner.schedule().task);
  m.device = info.device;
  m.schedule_id = schedule_id;
  m.run = v.run;
  m.trial = v.trial;
  m.trials_in_run = v.trials_in_run;
  m.phase = task_phase(v);
  set_target(m, v.target);
  m.cursor_rad[0] = v.cursor_rad.x();
  m.cursor_rad[1] = v.cursor_rad.y();
  m.is_origin_target = v.target.kind == TargetKind::kOrigin;
  m.elapsed_s = v.elapsed_s;
  m.dwell_s = v.dwell_s;
  m.dwell_required_s = runner.trial_config().dwell_s;
  m.timeout_s = runner.trial_config().timeout_s;
  m.control_active = v.control_active;
  // Training is free control (§6.3.1): the participant may switch as they like.
  m.clutch = v.training || runner.settings().metrics.clutch == ClutchRule::kFree
                 ? task_state_t::CLUTCH_FREE
                 : task_state_t::CLUTCH_ONE_ACTIVATION_PER_TRIAL;
  m.training = v.training;
  if (v.training) m.trials_in_run = v.training_scheduled;
  m.training_targets = v.training_targets;
  m.message = v.message;
  return m;
}

trial_result_t trial_result_message(const TacTrialRecord& r, const TacSessionInfo& info,
                                    TacTask task, const std::string& schedule_id) {
  trial_result_t m{};
  m.session_id = info.session_id;
  m.task = to_string(task);
  m.device = info.device;
  m.schedule_id = schedule_id;
  m.run = r.run;
  m.trial = r.trial;
  m.is_origin_target = r.target.kind == TargetKind::kOrigin;
  m.success = r.outcome == TrialPhase::kSuccess;
  set_target(m, r.target);
  m.t_start_s = event_time_s(r, TrialEventType::kStart);
  m.t_first_move_s = event_time_s(r, TrialEventType::kFirstMovement);
  m.t_final_entry_s = final_entry_time_s(r);
  m.t_end_s = end_time_s(r);
  m.completion_time_s = r.metrics.completion_time_s;
  m.path_efficiency = r.metrics.path_efficiency;
  m.overshoots = r.metrics.overshoots;
  m.travelled_rad = r.metrics.travelled;
  m.shortest_rad = r.metrics.shortest;
  m.num_points = int32_t(r.trajectory.size());
  m.trajectory_t_s.reserve(r.trajectory.size());
  m.trajectory_rad.reserve(r.trajectory.size());
  for (const TrajectorySample& p : r.trajectory) {
    m.trajectory_t_s.push_back(double(p.utime - r.shown_utime) * 1e-6);
    m.trajectory_rad.push_back({p.phi_rad.x(), p.phi_rad.y()});
  }
  return m;
}

}  // namespace forearm::task
