#pragma once
// How an IMU calibration (imu_calibration.hpp) is made from one recording (thesis §5.1, §6.2.1;
// Tedaldi et al. 2014): the front door of the calibration library.
//
// calibrate_imu() is the offline pipeline over one recording of static poses joined by
// rotations: static intervals are detected for several rate thresholds (Tedaldi's search over
// thresholds, here as shares of the moves' rate, static_detector.hpp) and the set whose
// accelerometer fit has the smallest residual variance per degree of freedom is kept; then the
// accelerometer fit (accel_calibration.hpp), the gyro bias over all intervals and the gyro fit
// (gyro_calibration.hpp); then a held-out
// evaluation: poses (and rotations) are split into folds, each fold is predicted by a fit to the
// others, and the mean absolute error of ‖a0‖ − g per pose mean (eq. 6.1, Table 6.2) and the
// gyro's gravity-direction error are reported before and after calibration.
//
// The three stages (a_i the mean specific force of pose i of N, e_i = ‖a0_i‖ − g its residual,
// F = max_folds, M the rotations between the poses):
//  threshold selection: for each share f in rate_fractions the static intervals I(f) and the
//     accelerometer fit to their means; f* = argmin Σ e_i² / (N − 9)   (eq. 5.1 per degree of
//     freedom; an exact fit, N = 9, ranks last)                                                (C1)
//  final fits on I(f*): T_a, K_a, b_a (eq. 5.1–5.3), b_g the sample-weighted mean rate over
//     the intervals (eq. 3.7), then T_g, K_g from the rotations (eq. 3.3–3.5)                  (C2)
//  held-out evaluation: folds = ⌈N/s⌉ of size s = max(1, min(⌈N/F⌉, N − 9)), pose i in fold
//     i mod folds, each fold predicted by the fit to the others;
//     MAE = the mean of |e_i| over the held-out poses, before (a0_i = a_i) and after
//     (eq. 6.1, Table 6.2)                                                                     (C3)
//     gyro: min(folds, ⌊M/4⌋) folds of the rotations, RMS of the gravity-direction
//     error raw, with the bias only and with the fold's fit                                    (C4)
//
// A live node uses the parts instead: StaticDetector per sample, calibrate_accel() on the pose
// means, then gyro_transitions()/calibrate_gyro() on the samples it kept.

#include "calibration/accel_calibration.hpp"
#include "calibration/gyro_calibration.hpp"
#include "calibration/imu_calibration.hpp"
#include "calibration/static_detector.hpp"
#include "common/imu_sample.hpp"

#include <functional>
#include <string>
#include <vector>

namespace forearm {

struct CalibrationSettings {
  double g = kStandardGravity;
  StaticDetectorSettings detector;
  // Shares of the moves' rate tried as the static rate threshold (StaticDetectorSettings::
  // rate_fraction); the best accelerometer fit wins.
  std::vector<double> rate_fractions = {0.005, 0.01, 0.015, 0.02};
  AccelCalibrationSettings accel;  // its g is overwritten by `g`
  GyroCalibrationSettings gyro;
  bool gyro_fit = true;  // false: gyro bias only (no rotations in the record)
  int max_folds = 5;     // held-out evaluation (0: none)
  std::function<void(const std::string&)> progress;  // one line per step, or empty
};

struct ThresholdTrial {
  double rate_fraction = 0.0;
  double rate_threshold_rad_s = 0.0;
  int intervals = 0;
  double residual_var_per_dof = NAN;  // (m/s²)², NaN when no fit was possible
  std::string why_not;                // when no fit
};

struct HeldOutEvaluation {
  int folds = 0;
  int test_poses = 0, test_transitions = 0;
  double accel_mae_before_m_s2 = NAN, accel_mae_after_m_s2 = NAN;
  std::vector<double> accel_errors_after_m_s2;  // ‖a0‖ − g per test pose, pose order
  double gyro_rms_raw_rad = NAN;                // no correction at all
  double gyro_rms_bias_only_rad = NAN;          // bias removed, T_g = K_g = I
  double gyro_rms_after_rad = NAN;
  std::string note;  // why something is missing
};

struct CalibrationResult {
  int64_t samples = 0;
  double rate_hz = 0.0;
  std::vector<ThresholdTrial> trials;
  StaticDetection detection;  // the chosen one
  AccelCalibration accel;
  Vec3 gyro_bias_rad_s = Vec3::Zero(), gyro_bias_sigma_rad_s = Vec3::Constant(NAN);
  GyroCalibration gyro;  // model holds the bias too; identity T, K without gyro_fit
  bool gyro_fitted = false;
  int gyro_skipped_transitions = 0;
  HeldOutEvaluation held_out;
  double solve_time_s = 0.0;           // the final accelerometer and gyro solves together
  ImuCalibration calibration() const;  // the result as a file holds it (serial etc. left default)
};

// The sample rate from device timestamps (median period); throws CalibrationError if unusable.
double rate_from_samples(const std::vector<ImuSample>& samples);

// Throws CalibrationError (no static intervals, too few poses, degenerate set, non-finite
// samples) with a message that says what to record instead.
CalibrationResult calibrate_imu(const std::vector<ImuSample>& samples,
                                const CalibrationSettings& settings);

}  // namespace forearm
