#pragma once
// What forearm-lsl-out puts on LSL, without the bus or liblsl's network: the outlets' stream
// infos (channel labels, units, types), one LSL sample per bus message, the LSL timestamp of
// each, and the marker strings for the task's and the control's events. docs/sessions.md, "Recording
// forearm with LabRecorder" and docs/lsl.md describe the result for users.
//
// Timestamps. A set-point is stamped with its own utime: it is a command, in force from the
// moment the tracker (or the viz, for the mouse) issued it, and set-points published on a
// command (SET_SETPOINT, the end of a trial) share their input sample with an earlier one. An
// orientation is stamped with its IMU sample's utime (sample_utime): it estimates the sensor at
// that moment, and with an LSL IMU source that is the IMU's own LSL timestamp, so the two line
// up exactly in the XDF file. Markers carry the utime of the message that showed the event. The
// bus's utime (µs since the epoch) becomes LSL's clock by subtracting epoch_minus_local_clock_s.
//
// Marker text: `<event> key=value key=value …`; a value with a space, '"' or '=' in it, or an
// empty one, is written in double quotes with '"' and '\' escaped by '\'. Numbers as %.9g
// (nan when a trial event did not happen).

#include "lsl/lsl.hpp"
#include "lsl_out/stream_names.hpp"

#include "forearm/control_cmd_t.hpp"
#include "forearm/orientation_t.hpp"
#include "forearm/setpoint_t.hpp"
#include "forearm/task_state_t.hpp"
#include "forearm/tracker_status_t.hpp"
#include "forearm/trial_result_t.hpp"

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace forearm::lsl_out {

// Set-points: phi1 (rotation), phi2 (flexion) in rad; active and frozen (0/1); mode
// (setpoint_t.MODE_*: 1 IMU orientation, 2 four-channel EMG, 3 mouse: the viz's set-points and
// the tracker's share SETPOINT, and this tells them apart); input_age in s (utime − sample_utime:
// how long after its input sample the set-point was issued).
inline constexpr int kSetpointChannels = 6;
// Orientation: q_nb (forearm, B to N) then q_ns (sensor, S to N), each w x y z.
inline constexpr int kOrientationChannels = 8;

// Irregular rate (0) for the sample streams: SETPOINT carries the set-points of whichever input
// drives (IMU rate, EMG rate, the viz's frame rate) and extra ones on commands, so a nominal rate
// would make XDF readers replace the exact timestamps by a grid.
lsl::OutletSpec setpoint_spec(const StreamNames& names);
lsl::OutletSpec orientation_spec(const StreamNames& names);
lsl::OutletSpec marker_spec(const StreamNames& names);

std::array<double, kSetpointChannels> setpoint_sample(const setpoint_t& m);
std::array<double, kOrientationChannels> orientation_sample(const orientation_t& m);
int64_t setpoint_stamp_utime(const setpoint_t& m);
int64_t orientation_stamp_utime(const orientation_t& m);  // sample_utime, utime if it has none

// A bus utime in LSL's clock (seconds of lsl::local_clock()).
inline double to_lsl_time(int64_t utime_us, double epoch_minus_local_clock_s) {
  return double(utime_us) * 1e-6 - epoch_minus_local_clock_s;
}

// `value` as a marker value: bare, or quoted and escaped (see the header comment).
std::string marker_value(const std::string& value);
std::string marker_number(double value);
using MarkerFields = std::vector<std::pair<std::string, std::string>>;
std::string marker_text(const std::string& event, const MarkerFields& fields);

struct Marker {
  int64_t utime = 0;  // the bus time of the event
  std::string text;
};

// Names used in markers, e.g. "running", "activate", "frozen".
std::string phase_name(int8_t phase);
std::string command_name(const control_cmd_t& m);
std::string tracker_state_name(int8_t state);
std::string mode_name(int8_t mode);

// Turns the bus's state messages into events: a marker when something changed, none for the
// repeats (TASK_STATE comes 30 times a second, TRACKER_STATUS a few).
//   task_phase phase=… run=… trial=…            every change of the task's phase (the first
//                                               TASK_STATE seen, too)
//   trial_start run=… trial=… task=… device=… target_phi1_rad=… target_phi2_rad=…
//       target_radius_rad=… start_phi1_rad=… start_phi2_rad=… origin_target=0|1 timeout_s=…
//                                               a new trial's target is shown
//   trial_end run=… trial=… success=0|1 completion_time_s=… path_efficiency=… overshoots=…
//       t_first_move_s=… t_end_s=…              TRIAL_RESULT
//   command name=… source=… [mode=…|dof=…|phi1_rad=… phi2_rad=…|argument=…]   every CONTROL_CMD
//   control_on mode=… / control_off mode=…      a set-point's active flag changed (per mode;
//                                               off before the first set-point), stamped with
//                                               that set-point
//   tracker_state state=… reason=…              TRACKER_STATUS's state changed
class EventMarkers {
 public:
  // trial_start (first) and task_phase, either, or none.
  std::vector<Marker> on_task_state(const task_state_t& m);
  Marker on_trial_result(const trial_result_t& m);
  Marker on_control_cmd(const control_cmd_t& m);
  std::optional<Marker> on_setpoint(const setpoint_t& m);
  std::optional<Marker> on_tracker_status(const tracker_status_t& m);

 private:
  std::optional<int8_t> phase_;
  std::optional<std::pair<int32_t, int32_t>> trial_;  // (run, trial) last shown
  std::map<int8_t, bool> active_;                     // per set-point mode
  std::optional<int8_t> tracker_state_;
};

}  // namespace forearm::lsl_out
