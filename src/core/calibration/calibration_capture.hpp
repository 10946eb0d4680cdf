#pragma once
// The live, guided calibration capture (thesis §5.1; Tedaldi et al. 2014, ref. [20]) as a
// per-sample state machine for the tracker: the operator turns the sensor through static poses
// while raw samples are kept; a StaticDetector (static_detector.hpp) reports each pose as it
// ends. Its reference (gyro bias, the moves' rate) is learnt from the first min_reference_windows
// windows, after which the recording so far is judged again with it, so the first pose counts
// too. A pose whose gravity direction lies within min_separation_deg of one already captured is
// rejected (it adds averaging, not information, and the operator should turn on); after each
// accepted pose check_accel_poses() gives the coverage of directions and the direction worth
// holding next. Once target_poses distinct poses are in and their directions separate the nine
// accelerometer parameters, the recording is solved by the offline pipeline (calibrate_imu:
// threshold search, Ceres accelerometer and gyro fits, held-out figures), so a live calibration
// and forearm-calibrate on the same samples agree.
//
// The solve uses every static interval of the recording, repeated directions included: a
// repeated pose never hurts the conditioning, and its rotation to the next pose still informs the
// gyro fit. If the solve refuses (e.g. rotations all about one axis), the capture asks for
// extra_poses_on_failure more poses and tries again, up to max_poses; max_duration_s bounds it.

#include "calibration/calibrate_imu.hpp"

#include <optional>
#include <string>
#include <vector>

namespace forearm {

struct CalibrationCaptureSettings {
  int target_poses = 12;  // distinct poses before the first solve (≥ 9, eq. 5.1)
  int max_poses = 24;     // give up when solving still fails with this many
  int extra_poses_on_failure = 3;
  double min_separation_deg = 30.0;  // closer to a captured pose than this: rejected
  double max_duration_s = 600.0;     // a capture running longer is abandoned
  int rate_samples = 50;             // samples buffered to measure the rate before detecting
  StaticDetectorSettings detector = live_detector();
  CalibrationSettings solve;  // the offline pipeline's settings (g, thresholds, folds)

  // Streaming needs its reference early: 10 windows (4 s) instead of the offline 20.
  static StaticDetectorSettings live_detector() {
    StaticDetectorSettings d;
    d.min_reference_windows = 10;
    return d;
  }
};

enum class CaptureEvent { kNone, kPoseAccepted, kPoseRejected, kSolved, kFailed };

struct CapturedPose {
  Vec3 up_s = Vec3::UnitZ();  // unit direction of the raw mean specific force
  double start_s = 0.0, duration_s = 0.0;
};

struct CalibrationCaptureState {
  std::vector<ImuSample> samples;  // raw, from the start of the capture
  std::optional<StaticDetector> detector;
  int64_t fed = 0;               // samples given to the detector
  bool reference_fixed = false;  // the detector runs on the reference of the first windows
  double rate_hz = 0.0;
  std::vector<CapturedPose> poses;  // accepted
  int rejected = 0;
  int target = 0;      // target_poses, raised after a failed solve
  PoseSetCheck check;  // of the accepted poses, after the last one
  std::string note;    // the last thing worth telling (rejection, failed solve)
  bool finished = false;
  bool solved = false;
  CalibrationResult result;  // when solved
};

// Starts a capture (clears everything).
void calibration_capture_start(const CalibrationCaptureSettings& settings,
                               CalibrationCaptureState& state);

// Feeds one raw, finite sample. Returns kSolved once (state.result holds the calibration) or
// kFailed once (state.note says why); kNone after the capture finished.
CaptureEvent calibration_capture_step(const CalibrationCaptureSettings& settings,
                                      CalibrationCaptureState& state, const ImuSample& raw);

// What to do next, for TRACKER_STATUS.guidance ("hold +z up, still for 2 s; 35 % of directions
// covered"), and the direction in S worth pointing up next (zero when none).
std::string calibration_capture_guidance(const CalibrationCaptureSettings& settings,
                                         const CalibrationCaptureState& state);
Vec3 calibration_capture_next_up(const CalibrationCaptureState& state);

}  // namespace forearm
