#pragma once
// LCM channel names of the forearm system, in one place (docs/design.md "Processes and messages").
// Every node takes --channel-prefix so that two rigs, or two tests running at once, never hear
// each other: the prefix is prepended to every name ("RIG2_" + "IMU").

#include <string>

namespace forearm::bus {

struct Channels {
  std::string prefix;

  std::string imu() const { return prefix + "IMU"; }
  std::string imu_truth() const { return prefix + "IMU_TRUTH"; }
  std::string emg() const { return prefix + "EMG"; }
  std::string acquire_status() const { return prefix + "ACQUIRE_STATUS"; }
  std::string orientation() const { return prefix + "ORIENTATION"; }
  std::string setpoint() const { return prefix + "SETPOINT"; }
  std::string tracker_status() const { return prefix + "TRACKER_STATUS"; }
  std::string control_cmd() const { return prefix + "CONTROL_CMD"; }
  std::string calibration() const { return prefix + "CALIBRATION"; }
  std::string alignment() const { return prefix + "ALIGNMENT"; }
  std::string task_state() const { return prefix + "TASK_STATE"; }
  std::string trial_result() const { return prefix + "TRIAL_RESULT"; }
  std::string lab_status() const { return prefix + "LAB_STATUS"; }
  std::string questionnaire_answer() const { return prefix + "QUESTIONNAIRE_ANSWER"; }
};

}  // namespace forearm::bus
