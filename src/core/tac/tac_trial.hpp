#pragma once
// One TAC trial as a state machine (thesis §3.7, §5.5 "General Test Conditions"): the target is
// shown, the attempt starts, the set-point runs into the target, and the trial ends with success
// after the dwell (1 s) inside or with a timeout (15 s after the attempt start); the operator can
// abort. One step per set-point sample (utime, φ1, φ2); every sample is recorded, so the
// trajectory is the raw data every metric is computed from (tac_metrics.hpp).
//
//   waiting ──start──▶ running ──enter──▶ in_target ──dwell──▶ success
//                         ▲                   │
//                         └──────exit─────────┘   (either) ──timeout──▶ timeout
//
// What starts the attempt depends on the device (§5.5): a click for IMU control (which also
// activates control), the first EMG activity above U_on for four-channel control, the first
// movement for the mouse. The caller decides and says so with TrialInput::start; for the mouse,
// TrialConfig::start_on_first_movement lets the machine use the metrics' first-movement rule.
// The time before the start is not part of the evaluation (§6.3.1), so the timeout counts from
// the start.
//
// Control deactivates at the end of each trial (§5.5): TrialStep::deactivate_control is set on
// the step that ends it, and the node acts on it (CONTROL_CMD DEACTIVATE).
//
// The node must have the set-point at its start position (e.g. the prosthesis start
// configuration) before the first step: the first sample is the trial's home (tac_metrics.hpp).

#include "tac/tac_metrics.hpp"
#include "tac/tac_schedule.hpp"

#include <cstdint>
#include <vector>

namespace forearm {

enum class TrialPhase { kWaiting, kRunning, kInTarget, kSuccess, kTimeout, kAborted };
enum class TrialEventType {
  kShown,
  kStart,
  kFirstMovement,
  kEnter,
  kExit,
  kSuccess,
  kTimeout,
  kAborted
};
const char* to_string(TrialPhase phase);
const char* to_string(TrialEventType type);
// Throws std::invalid_argument listing the known names.
TrialEventType parse_trial_event_type(const std::string& name);

struct TrialEvent {
  TrialEventType type = TrialEventType::kShown;
  int64_t utime = 0;
  int64_t sample = -1;          // index into the trajectory (−1 for "shown": before any sample)
  Vec2 phi_rad = Vec2::Zero();  // set-point at that sample
};

// A scheduled target in set-point units (rad): the circle to reach, and the prosthesis start.
struct TrialTarget {
  TargetKind kind = TargetKind::kPeripheral;
  TargetCircle circle;
  bool has_start = false;
  Vec2 start_rad = Vec2::Zero();
};
TrialTarget trial_target(const ScheduledTarget& target);

struct TrialConfig {
  double dwell_s = 1.0;
  double timeout_s = 15.0;
  bool start_on_first_movement = false;  // mouse: the first movement starts the attempt
  MetricsSettings metrics;               // the first-movement threshold
};
TrialConfig trial_config(const TacSchedule& schedule, const MetricsSettings& metrics,
                         bool start_on_first_movement = false);

struct TrialInput {
  int64_t utime = 0;
  Vec2 phi_rad = Vec2::Zero();
  bool start = false;  // the device's attempt-start condition holds at this sample
};

struct TrialState {
  TrialPhase phase = TrialPhase::kWaiting;
  int64_t shown_utime = 0;
  int64_t start_index = -1;  // trajectory index of the attempt start
  int64_t start_utime = 0;
  int64_t entry_utime = 0;  // of the current stay inside (phase in_target)
  bool first_movement_seen = false;
  Trajectory trajectory;           // every sample stepped, from the first after "shown"
  std::vector<TrialEvent> events;  // in order
};

struct TrialStep {
  TrialPhase phase = TrialPhase::kWaiting;
  bool finished = false;            // this step ended the trial
  bool deactivate_control = false;  // switch control off now (end of trial, §5.5)
  bool inside = false;
  double elapsed_s = 0;  // since the attempt start; 0 while waiting
  double dwell_s = 0;    // time inside so far; 0 outside
};

TrialState trial_begin(int64_t shown_utime);
// A step after the trial ended changes nothing and returns finished = false.
TrialStep trial_step(TrialState& state, const TrialTarget& target, const TrialConfig& config,
                     const TrialInput& input);
// The operator aborts (e.g. the participant needs a break); no-op after the end.
TrialStep trial_abort(TrialState& state, int64_t utime);
bool trial_finished(const TrialState& state);

// The metrics of a finished trial, from its trajectory (not from the events: the recompute of
// a results folder has only the raw trajectory and gets the same numbers).
TrialMetrics trial_metrics(const TrialState& state, const TrialTarget& target,
                           const TrialConfig& config);

}  // namespace forearm
