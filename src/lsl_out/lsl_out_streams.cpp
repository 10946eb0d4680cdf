#include "lsl_out/lsl_out_streams.hpp"

#include "bus/message_names.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace forearm::lsl_out {
namespace {

lsl::OutletSpec base_spec(const StreamName& n) {
  lsl::OutletSpec s;
  s.name = n.name;
  s.type = n.type;
  s.source_id = n.source_id;
  s.nominal_rate_hz = 0.0;
  s.manufacturer = "forearm";
  return s;
}

bool plain(const std::string& v) {
  if (v.empty()) return false;
  for (char c : v)
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '"' || c == '=' || c == '\\')
      return false;
  return true;
}

}  // namespace

lsl::OutletSpec setpoint_spec(const StreamNames& names) {
  lsl::OutletSpec s = base_spec(names.setpoints);
  s.format = lsl::ChannelFormat::kDouble64;
  s.channels = {{"phi1", "rad", "Rotation"}, {"phi2", "rad", "Flexion"},
                {"active", "", "Flag"},      {"frozen", "", "Flag"},
                {"mode", "", "Mode"},        {"input_age", "s", "Latency"}};
  return s;
}

lsl::OutletSpec orientation_spec(const StreamNames& names) {
  lsl::OutletSpec s = base_spec(names.orientation);
  s.format = lsl::ChannelFormat::kDouble64;
  // The XDF MoCap meta-data's quaternion types: A the scalar, B C D the axial components.
  for (const char* q : {"q_nb", "q_ns"})
    for (const auto& [axis, type] : {std::pair{"w", "OrientationA"},
                                     {"x", "OrientationB"},
                                     {"y", "OrientationC"},
                                     {"z", "OrientationD"}})
      s.channels.push_back({fmt::format("{}_{}", q, axis), "", type});
  return s;
}

lsl::OutletSpec marker_spec(const StreamNames& names) {
  lsl::OutletSpec s = base_spec(names.markers);
  s.format = lsl::ChannelFormat::kString;
  s.channels = {{"event", "", "Marker"}};
  return s;
}

std::array<double, kSetpointChannels> setpoint_sample(const setpoint_t& m) {
  const double age_s = m.sample_utime > 0 ? double(m.utime - m.sample_utime) * 1e-6 : 0.0;
  return {m.phi_rad[0],         m.phi_rad[1],   m.active ? 1.0 : 0.0,
          m.frozen ? 1.0 : 0.0, double(m.mode), age_s};
}

std::array<double, kOrientationChannels> orientation_sample(const orientation_t& m) {
  return {m.q_nb[0], m.q_nb[1], m.q_nb[2], m.q_nb[3], m.q_ns[0], m.q_ns[1], m.q_ns[2], m.q_ns[3]};
}

int64_t setpoint_stamp_utime(const setpoint_t& m) { return m.utime; }
int64_t orientation_stamp_utime(const orientation_t& m) {
  return m.sample_utime > 0 ? m.sample_utime : m.utime;
}

std::string marker_value(const std::string& value) {
  if (plain(value)) return value;
  std::string out = "\"";
  for (char c : value) {
    if (c == '"' || c == '\\') out += '\\';
    out += (c == '\n' || c == '\r' || c == '\t') ? ' ' : c;
  }
  return out + "\"";
}

std::string marker_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", value);
  return buf;
}

std::string marker_text(const std::string& event, const MarkerFields& fields) {
  std::string out = event;
  for (const auto& [key, value] : fields) out += " " + key + "=" + marker_value(value);
  return out;
}

std::string phase_name(int8_t phase) {
  // A marker's token: the display name (one list of names, bus/message_names.hpp) with '_' for
  // spaces; an unknown value as its number.
  std::string name = bus::task_phase_name(phase);
  if (name == "?") return std::to_string(int(phase));
  std::replace(name.begin(), name.end(), ' ', '_');
  return name;
}

std::string command_name(const control_cmd_t& m) {
  switch (m.command) {
    case control_cmd_t::ACTIVATE:
      return "activate";
    case control_cmd_t::DEACTIVATE:
      return "deactivate";
    case control_cmd_t::TOGGLE:
      return "toggle";
    case control_cmd_t::ALIGN_START:
      return "align_start";
    case control_cmd_t::ALIGN_CANCEL:
      return "align_cancel";
    case control_cmd_t::CALIBRATE_START:
      return "calibrate_start";
    case control_cmd_t::CALIBRATE_CANCEL:
      return "calibrate_cancel";
    case control_cmd_t::SET_MODE:
      return "set_mode";
    case control_cmd_t::SET_DOF:
      return "set_dof";
    case control_cmd_t::RESET_SETPOINT:
      return "reset_setpoint";
    case control_cmd_t::CAPTURE_FRAME:
      return "capture_frame";
    case control_cmd_t::SET_SETPOINT:
      return "set_setpoint";
    case control_cmd_t::EMG_ADJUST_START:
      return "emg_adjust_start";
    case control_cmd_t::EMG_ADJUST_CANCEL:
      return "emg_adjust_cancel";
    case control_cmd_t::EMG_ADJUST_ACCEPT:
      return "emg_adjust_accept";
    case 0:
      return m.argument.empty() ? "none"
                                : m.argument;  // the task's buttons (bus/task_commands.hpp)
  }
  return std::to_string(int(m.command));
}

std::string tracker_state_name(int8_t state) {
  switch (state) {
    case tracker_status_t::STATE_WAITING_FOR_IMU:
      return "waiting_for_imu";
    case tracker_status_t::STATE_TRACKING:
      return "tracking";
    case tracker_status_t::STATE_ACTIVE:
      return "active";
    case tracker_status_t::STATE_FROZEN:
      return "frozen";
    case tracker_status_t::STATE_ALIGNING:
      return "aligning";
    case tracker_status_t::STATE_CALIBRATING:
      return "calibrating";
    case tracker_status_t::STATE_ADJUSTING_EMG:
      return "adjusting_emg";
  }
  return std::to_string(int(state));
}

std::string mode_name(int8_t mode) {
  switch (mode) {
    case setpoint_t::MODE_NONE:
      return "none";
    case setpoint_t::MODE_IMU_ORIENTATION:
      return "imu";
    case setpoint_t::MODE_FOUR_CHANNEL_EMG:
      return "emg4";
    case setpoint_t::MODE_MOUSE:
      return "mouse";
  }
  return std::to_string(int(mode));
}

std::vector<Marker> EventMarkers::on_task_state(const task_state_t& m) {
  std::vector<Marker> out;
  const bool showing = m.phase == task_state_t::PHASE_WAITING ||
                       m.phase == task_state_t::PHASE_RUNNING ||
                       m.phase == task_state_t::PHASE_IN_TARGET;
  const std::pair<int32_t, int32_t> trial{m.run, m.trial};
  if (showing && trial_ != trial) {
    trial_ = trial;
    out.push_back({m.utime, marker_text("trial_start",
                                        {{"run", std::to_string(m.run)},
                                         {"trial", std::to_string(m.trial)},
                                         {"task", m.task},
                                         {"device", m.device},
                                         {"target_phi1_rad", marker_number(m.target_rad[0])},
                                         {"target_phi2_rad", marker_number(m.target_rad[1])},
                                         {"target_radius_rad", marker_number(m.target_radius_rad)},
                                         {"start_phi1_rad", marker_number(m.start_rad[0])},
                                         {"start_phi2_rad", marker_number(m.start_rad[1])},
                                         {"origin_target", m.is_origin_target ? "1" : "0"},
                                         {"timeout_s", marker_number(m.timeout_s)}})});
  }
  if (phase_ != m.phase) {
    phase_ = m.phase;
    out.push_back({m.utime, marker_text("task_phase", {{"phase", phase_name(m.phase)},
                                                       {"run", std::to_string(m.run)},
                                                       {"trial", std::to_string(m.trial)}})});
  }
  return out;
}

Marker EventMarkers::on_trial_result(const trial_result_t& m) {
  return {m.utime,
          marker_text("trial_end", {{"run", std::to_string(m.run)},
                                    {"trial", std::to_string(m.trial)},
                                    {"success", m.success ? "1" : "0"},
                                    {"completion_time_s", marker_number(m.completion_time_s)},
                                    {"path_efficiency", marker_number(m.path_efficiency)},
                                    {"overshoots", std::to_string(m.overshoots)},
                                    {"t_first_move_s", marker_number(m.t_first_move_s)},
                                    {"t_end_s", marker_number(m.t_end_s)}})};
}

Marker EventMarkers::on_control_cmd(const control_cmd_t& m) {
  MarkerFields f = {{"name", command_name(m)}, {"source", m.source}};
  switch (m.command) {
    case control_cmd_t::SET_MODE:
      f.push_back({"mode", mode_name(m.mode)});
      break;
    case control_cmd_t::SET_DOF:
      f.push_back({"dof", m.dof == setpoint_t::DOF_ROTATION_ONLY ? "rotation_only" : "both"});
      break;
    case control_cmd_t::SET_SETPOINT:
      f.push_back({"phi1_rad", marker_number(m.setpoint_rad[0])});
      f.push_back({"phi2_rad", marker_number(m.setpoint_rad[1])});
      break;
    default:
      break;
  }
  if (m.command != 0 && !m.argument.empty()) f.push_back({"argument", m.argument});
  return {m.utime, marker_text("command", f)};
}

std::optional<Marker> EventMarkers::on_setpoint(const setpoint_t& m) {
  bool& was = active_[m.mode];  // false before the first set-point of a mode
  if (m.active == was) return std::nullopt;
  was = m.active;
  return Marker{setpoint_stamp_utime(m), marker_text(m.active ? "control_on" : "control_off",
                                                     {{"mode", mode_name(m.mode)}})};
}

std::optional<Marker> EventMarkers::on_tracker_status(const tracker_status_t& m) {
  if (tracker_state_ == m.state) return std::nullopt;
  tracker_state_ = m.state;
  return Marker{m.utime, marker_text("tracker_state", {{"state", tracker_state_name(m.state)},
                                                       {"reason", m.reason}})};
}

}  // namespace forearm::lsl_out
