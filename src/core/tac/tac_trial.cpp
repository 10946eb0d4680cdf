#include "tac/tac_trial.hpp"

#include "common/enum_names.hpp"

#include <cmath>
#include <stdexcept>

namespace forearm {

namespace {

// Durations compared in integer µs, so that "inside for exactly 1 s" is not a rounding question.
int64_t to_us(double s) { return std::llround(s * 1e6); }
double to_s(int64_t us) { return static_cast<double>(us) * 1e-6; }

void record(TrialState& st, TrialEventType type, int64_t utime) {
  TrialEvent e;
  e.type = type;
  e.utime = utime;
  if (!st.trajectory.empty()) {
    e.sample = static_cast<int64_t>(st.trajectory.size()) - 1;
    e.phi_rad = st.trajectory.back().phi_rad;
  }
  st.events.push_back(e);
}

TrialStep report(const TrialState& st, int64_t utime, bool inside_now) {
  TrialStep out;
  out.phase = st.phase;
  out.inside = inside_now;
  if (st.start_index >= 0) out.elapsed_s = to_s(utime - st.start_utime);
  if (st.phase == TrialPhase::kInTarget || st.phase == TrialPhase::kSuccess)
    out.dwell_s = to_s(utime - st.entry_utime);
  return out;
}

TrialStep finish(TrialState& st, TrialPhase phase, TrialEventType type, int64_t utime,
                 bool inside_now) {
  st.phase = phase;
  record(st, type, utime);
  TrialStep out = report(st, utime, inside_now);
  out.finished = true;
  out.deactivate_control = true;
  return out;
}

}  // namespace

constexpr EnumNames<TrialPhase, 6> kTrialPhaseNames{{{TrialPhase::kWaiting, "waiting"},
                                                     {TrialPhase::kRunning, "running"},
                                                     {TrialPhase::kInTarget, "in_target"},
                                                     {TrialPhase::kSuccess, "success"},
                                                     {TrialPhase::kTimeout, "timeout"},
                                                     {TrialPhase::kAborted, "aborted"}}};

const char* to_string(TrialPhase phase) { return enum_name(kTrialPhaseNames, phase); }

constexpr EnumNames<TrialEventType, 8> kTrialEventTypeNames{
    {{TrialEventType::kShown, "shown"},
     {TrialEventType::kStart, "start"},
     {TrialEventType::kFirstMovement, "first_movement"},
     {TrialEventType::kEnter, "enter"},
     {TrialEventType::kExit, "exit"},
     {TrialEventType::kSuccess, "success"},
     {TrialEventType::kTimeout, "timeout"},
     {TrialEventType::kAborted, "aborted"}}};

const char* to_string(TrialEventType type) { return enum_name(kTrialEventTypeNames, type); }

TrialEventType parse_trial_event_type(const std::string& name) {
  for (int i = 0; i <= static_cast<int>(TrialEventType::kAborted); ++i)
    if (name == to_string(static_cast<TrialEventType>(i))) return static_cast<TrialEventType>(i);
  throw std::invalid_argument(
      "unknown event \"" + name +
      "\" (known: shown, start, first_movement, enter, exit, success, timeout, aborted)");
}

TrialTarget trial_target(const ScheduledTarget& t) {
  TrialTarget out;
  out.kind = t.kind;
  out.circle.centre = t.centre_deg * kRadPerDeg;
  out.circle.radius = deg_to_rad(t.radius_deg);
  out.has_start = t.kind == TargetKind::kStartConfiguration;
  if (out.has_start) out.start_rad = t.start_deg * kRadPerDeg;
  return out;
}

TrialConfig trial_config(const TacSchedule& schedule, const MetricsSettings& metrics,
                         bool start_on_first_movement) {
  TrialConfig c;
  c.dwell_s = schedule.dwell_s;
  c.timeout_s = schedule.timeout_s;
  c.metrics = metrics;
  c.start_on_first_movement = start_on_first_movement;
  return c;
}

TrialState trial_begin(int64_t shown_utime) {
  TrialState st;
  st.shown_utime = shown_utime;
  record(st, TrialEventType::kShown, shown_utime);
  return st;
}

bool trial_finished(const TrialState& st) {
  return st.phase == TrialPhase::kSuccess || st.phase == TrialPhase::kTimeout ||
         st.phase == TrialPhase::kAborted;
}

TrialStep trial_step(TrialState& st, const TrialTarget& target, const TrialConfig& config,
                     const TrialInput& in) {
  const bool inside_now = inside(target.circle, in.phi_rad);
  if (trial_finished(st)) return report(st, in.utime, inside_now);
  st.trajectory.push_back({in.utime, in.phi_rad});
  const Vec2& home = st.trajectory.front().phi_rad;

  if (st.phase == TrialPhase::kWaiting) {
    const bool start =
        in.start || (config.start_on_first_movement && moved(config.metrics, home, in.phi_rad));
    if (!start) return report(st, in.utime, inside_now);
    st.phase = TrialPhase::kRunning;
    st.start_index = static_cast<int64_t>(st.trajectory.size()) - 1;
    st.start_utime = in.utime;
    record(st, TrialEventType::kStart, in.utime);
  }

  // The same rule as first_movement_index(), so the event and the metric's s0 agree.
  if (!st.first_movement_seen && (moved(config.metrics, home, in.phi_rad) || inside_now)) {
    st.first_movement_seen = true;
    record(st, TrialEventType::kFirstMovement, in.utime);
  }

  if (inside_now && st.phase == TrialPhase::kRunning) {
    st.phase = TrialPhase::kInTarget;
    st.entry_utime = in.utime;
    record(st, TrialEventType::kEnter, in.utime);
  } else if (!inside_now && st.phase == TrialPhase::kInTarget) {
    // Leaving before the dwell completed: an overshoot; the dwell starts again at the next entry.
    st.phase = TrialPhase::kRunning;
    record(st, TrialEventType::kExit, in.utime);
  }

  // Success is checked first: completing the dwell on the timeout's sample still counts.
  if (st.phase == TrialPhase::kInTarget && in.utime - st.entry_utime >= to_us(config.dwell_s))
    return finish(st, TrialPhase::kSuccess, TrialEventType::kSuccess, in.utime, inside_now);
  if (in.utime - st.start_utime >= to_us(config.timeout_s))
    return finish(st, TrialPhase::kTimeout, TrialEventType::kTimeout, in.utime, inside_now);
  return report(st, in.utime, inside_now);
}

TrialStep trial_abort(TrialState& st, int64_t utime) {
  if (trial_finished(st)) {
    TrialStep out;
    out.phase = st.phase;
    return out;
  }
  const bool inside_now = st.phase == TrialPhase::kInTarget;
  return finish(st, TrialPhase::kAborted, TrialEventType::kAborted, utime, inside_now);
}

TrialMetrics trial_metrics(const TrialState& st, const TrialTarget& target,
                           const TrialConfig& config) {
  return trial_metrics(st.trajectory, st.start_index, target.circle,
                       st.phase == TrialPhase::kSuccess, config.metrics);
}

}  // namespace forearm
