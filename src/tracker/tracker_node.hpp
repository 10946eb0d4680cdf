#pragma once
// forearm-track's node: IMU in; ORIENTATION and SETPOINT out for every sample, TRACKER_STATUS a
// few times per second; CONTROL_CMD handled (EMG_ADJUST_ACCEPT also saves the accepted sEMG
// thresholds as the participant's EMG config); CALIBRATION once at start when a calibration is in
// effect and whenever a live capture solves one (which it also saves). All logic is in Tracker;
// this is the bus glue. TRACKER_STATUS also says whether the latest IMU and EMG samples carried
// FLAG_SIMULATED: the tracker is the one node that hears every sample, so the viz and the lab
// learn it from the status they already read instead of subscribing to 1 kHz IMU themselves.

#include "bus/node_options.hpp"
#include "tracker/tracker.hpp"

#include <string>

namespace forearm {

struct TrackerNodeSettings {
  bus::NodeOptions bus;
  TrackerSettings tracker;
  // Where a live calibration is saved; "" : calibration-<device serial>.json in the working
  // directory. calibration_file: the file the tracker's calibration came from, for CALIBRATION.
  std::string calibration_out;
  std::string calibration_file;
  // Where an accepted sEMG adjustment is saved (the participant's --emg-config format); "" :
  // emg-config.json in the working directory.
  std::string emg_config_out;
  // Said on stderr once the bus is open (e.g. which calibration is in use), so that a bus error
  // stays the one line a failed start prints.
  std::string startup_note;
  double status_period_s = 0.2;
  double duration_s = 0.0;  // 0: until SIGINT/SIGTERM
};

struct TrackerNodeReport {
  int64_t received = 0;
  int64_t gaps = 0;
  int64_t missing = 0;
  int64_t rejected = 0;
};

TrackerNodeReport run_tracker_node(const TrackerNodeSettings& settings);

}  // namespace forearm
