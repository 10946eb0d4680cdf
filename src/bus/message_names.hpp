#pragma once
// Names for people of the enumerations in the messages (task phases, tracker states), in one
// place for every display and log line.

#include "forearm/task_state_t.hpp"
#include "forearm/tracker_status_t.hpp"

#include <cstdint>
#include <string>

namespace forearm::bus {

inline const char* task_phase_name(int8_t phase) {
  switch (phase) {
    case task_state_t::PHASE_IDLE:
      return "idle";
    case task_state_t::PHASE_WAITING:
      return "waiting";
    case task_state_t::PHASE_RUNNING:
      return "running";
    case task_state_t::PHASE_IN_TARGET:
      return "in target";
    case task_state_t::PHASE_SUCCESS:
      return "success";
    case task_state_t::PHASE_TIMEOUT:
      return "timeout";
    case task_state_t::PHASE_BREAK:
      return "break";
    case task_state_t::PHASE_DONE:
      return "done";
    default:
      return "?";
  }
}

// A CONTROL_CMD from the participant's own switch rather than from the task, the lab or the
// conductor: its source ends in ":click" ("viz:click", "forearm-participant:click"). The clutch
// rule (orientation_control.hpp) applies to these only, so the conductor can always switch off.
inline bool is_participant_click(const std::string& source) {
  static const std::string suffix = ":click";
  return source.size() >= suffix.size() &&
         source.compare(source.size() - suffix.size(), suffix.size(), suffix) == 0;
}

inline const char* tracker_state_name(int8_t state) {
  switch (state) {
    case tracker_status_t::STATE_WAITING_FOR_IMU:
      return "waiting for IMU";
    case tracker_status_t::STATE_TRACKING:
      return "tracking";
    case tracker_status_t::STATE_ACTIVE:
      return "ACTIVE";
    case tracker_status_t::STATE_FROZEN:
      return "FROZEN";
    case tracker_status_t::STATE_ALIGNING:
      return "aligning";
    case tracker_status_t::STATE_CALIBRATING:
      return "calibrating";
    case tracker_status_t::STATE_ADJUSTING_EMG:
      return "adjusting sEMG";
    default:
      return "?";
  }
}

}  // namespace forearm::bus
