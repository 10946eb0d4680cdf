#pragma once
// forearm-track --replay: the tracker's code (Tracker: the selected orientation filter, the
// gyro bias estimator, the control law) run as fast as possible over a recorded session, so a
// new filter or control law can be tried on recorded data (docs/design.md "developer of control
// schemes").
//
// Input: an lcm-logger log (the IMU channel's imu_sample_t events), a CSV with a header naming
// t (s, device clock), ax ay az (m/s²), gx gy gz (rad/s) and optionally temp_c, or an XDF file's
// IMU stream, read by the existing readers (bus/imu_log_import.hpp, records/imu_record_files.hpp,
// streams/xdf_record.hpp) with gaps allowed: the
// tracker itself decides what a gap means (a step longer than max_step_s restarts integration).
// Data may move: the readers do not ask for stillness.
// Output CSV, one row per sample:
//   t,qw,qx,qy,qz,bias_gx_rad_s,bias_gy_rad_s,bias_gz_rad_s,still,phi1_rad,phi2_rad,active
// q = q_NS (scalar first), the total gyro bias removed, the bias estimator's stillness decision,
// the wrist set-points of eq. 5.21 (φ1 pronation/supination, φ2 flexion/extension) and whether
// control was active. Control is activated once, activate_after_s after the first sample (as a
// click would), unless that is negative. The host time the tracker sees is the device time, so
// staleness never fires; gaps show as restarts.
// With `position`, three more columns px_m,py_m,pz_m and zupt: the position by double
// integration with the tracker's bias-corrected rate and zero-velocity updates
// (position_tracking.hpp, §3.5, eq. 5.8-5.11; an analysis output, not used for control), and
// whether the sample's zero-velocity update applied. NaN before the position starts (the first
// still sample).

#include "orientation/position_tracking.hpp"
#include "tracker/tracker.hpp"

#include <cstdint>
#include <string>

namespace forearm {

struct OfflineReplaySettings {
  std::string input;
  std::string output;
  TrackerSettings tracker;
  std::string channel = "IMU";    // lcm-logger input only
  std::string xdf_stream;         // XDF input only: the stream (streams/xdf_record.hpp)
  std::string device_profile;     // XDF input only: a device profile for its channels
  double activate_after_s = 2.0;  // < 0: never
  bool position = false;          // also write px_m,py_m,pz_m,zupt
  PositionTrackingSettings position_tracking;
};

struct OfflineReplayReport {
  int64_t samples = 0;
  int64_t integrated = 0;
  int64_t restarts = 0;     // samples not integrated: the first and those after a gap
  double duration_s = 0.0;  // device time covered
  double wall_s = 0.0;
  int64_t zero_velocity_updates = 0;  // with position
};

// Throws std::runtime_error naming the file (and line/event) for unreadable input.
OfflineReplayReport run_offline_replay(const OfflineReplaySettings& settings);

}  // namespace forearm
