#pragma once
// forearm-lsl-out's node: forearm's own signals as LSL outlets, so LabRecorder records them in
// one XDF file with the lab's EEG, EMG and motion capture, on one clock. In: SETPOINT,
// ORIENTATION, TASK_STATE, TRIAL_RESULT, CONTROL_CMD, TRACKER_STATUS. Out: three outlets
// (lsl_out_streams.hpp says what they hold and how they are stamped), one LSL sample per bus
// message, pushed as it arrives. The offset between the bus's clock and LSL's is measured again
// every second, so a slewed wall clock never shifts the stamps by more than it moved meanwhile.

#include "bus/node_options.hpp"

#include <cstdint>
#include <string>

namespace forearm::lsl_out {

struct LslOutSettings {
  bus::NodeOptions bus;
  std::string rig_id;       // part of every source id; "": the hostname
  bool orientation = true;  // the orientation outlet (1 kHz of 8 doubles at most)
  double duration_s = 0.0;  // 0: until SIGINT/SIGTERM
};

struct LslOutReport {
  int64_t setpoints = 0, orientations = 0, markers = 0;
};

// Throws std::runtime_error (liblsl's words) if an outlet cannot be opened.
LslOutReport run_lsl_out_node(const LslOutSettings& settings);

}  // namespace forearm::lsl_out
