#pragma once
// Gyroscope calibration between static poses (thesis eq. 3.3–3.5; Tedaldi et al. 2014, ref. [20]).
//
// Bias: at rest ω0 = 0, so b_g is the mean reading over all static intervals (weighted by their
// samples), not over one initial rest: 50 poses of 3.5 s average the white noise over 175 s.
//
// Scale and misalignment: for each pair of consecutive static intervals, the calibrated
// accelerometer gives the gravity direction u_i at the end of the first and u_{i+1} during the
// second. Integrating the corrected rates ω0 = T_g K_g (ω_m − b_g) sample by sample from the end
// of interval i to the start of interval i+1 with the exact constant-rate update (eq. 3.9–3.12;
// sample k moves the state from t_{k−1} to t_k) gives the rotation R; the prediction is
// u_pred = Rᵀ u_i. The 9 parameters (β_yz, β_zy, β_xz, β_zx, β_xy, β_yx of gyro_misalignment(),
// k_x, k_y, k_z) minimise Σ ‖u_pred − u_{i+1}‖² / (3M) over the M transitions, with Ceres and an
// analytic Jacobian propagated along the integration (so a 50-pose solve takes milliseconds).
// Each transition's residual is weighted by its expected noise (GyroTransition::sigma_rad).
// T_g is relative to the accelerometer's orthogonal frame, since gravity is measured by it.
//
// The integration window is the rotation itself, found in the gyro rates (beyond Tedaldi, who
// integrates between the detected intervals): every rest sample inside it adds the gyro's angle
// random walk (σ_ω² dt per axis) and nothing else, and that random walk is what limits K_g. The
// detector's intervals lie about half its window inside the rest and a fixed window needs a margin
// for gentle starts (margin_s), so it carries tenths of a second of rest per rotation; the window
// found here carries a few samples (see gyro_transitions()).
//
// A transition whose timestamps have a gap is skipped: the rotation during the gap is unknown.

#include "calibration/accel_calibration.hpp"
#include "common/imu_sample.hpp"
#include "calibration/sensor_error_model.hpp"
#include "calibration/static_detector.hpp"

#include <array>
#include <vector>

namespace forearm {

// The data of one rotation between consecutive static poses.
struct GyroTransition {
  int from = 0, to = 0;          // interval indices
  Vec3 up_from = Vec3::UnitZ();  // unit gravity direction in S (calibrated accelerometer)
  Vec3 up_to = Vec3::UnitZ();
  std::vector<Vec3> rates_rad_s;  // raw readings of the samples that move the state across
  std::vector<double> dt_s;       // their periods
  // The state moves from sample first_sample (at rest in `from`) to last_sample (at rest in `to`).
  int64_t first_sample = 0, last_sample = 0;
  bool motion_found = false;  // the window is the motion found in the rates, not the margin
  double rotation_rad = 0.0;  // angle between up_from and up_to
  // Expected error of the predicted direction, rad: the two poses' accelerometer noise and the
  // gyro's angle random walk over the transition's duration. Weights the fit (1/σ), so long,
  // noisy rotations count less than short, clean ones.
  double sigma_rad = 1.0;
};

struct GyroCalibrationSettings {
  double gap_factor = 1.5;  // a period longer than this × the median is a gap
  // The integration window of each rotation (gyro_transitions()).
  bool trim_to_motion = true;     // false: the detected intervals ± margin_s
  double motion_search_s = 0.3;   // how far into each interval to look for the motion's ends
  int motion_window_samples = 5;  // the rate-energy window (odd)
  double motion_enter = 2.5;      // window energy, × the pose's rest level, that is surely motion
  double motion_leave = 4.0 / 3.0;  // ... and at or below which a window is rest again
  double margin_s = 0.1;            // without trimming, or where no motion is found
  double min_conditioning = 0.02;   // smallest/largest singular value ratio of the Jacobian
  int max_iterations = 100;
};

struct GyroCalibration {
  TriadErrorModel model;                     // T_g (6 angles), K_g, b_g (rad/s)
  std::array<double, 6> misalignment_rad{};  // β in gyro_misalignment() order
  std::array<double, 6> misalignment_sigma_rad{NAN, NAN, NAN, NAN, NAN, NAN};
  Vec3 scale_sigma = Vec3::Constant(NAN);
  Vec3 bias_sigma_rad_s = Vec3::Constant(NAN);  // standard error of the static mean
  int transitions = 0;
  int skipped_transitions = 0;  // with a gap, or joining poses more than one interval apart
  int bias_intervals = 0;
  double cost = 0.0;                     // mean squared direction residual (dimensionless)
  double residual_rms_rad = 0.0;         // RMS angle between predicted and measured gravity
  std::vector<double> angle_errors_rad;  // per transition, after
  double conditioning = 0.0;
  int iterations = 0;
  bool converged = false;
  double solve_time_s = 0.0;
};

// Sample-weighted mean gyro reading over the intervals, and its standard error per axis.
Vec3 gyro_bias_from_static(const std::vector<StaticInterval>& intervals,
                           Vec3* standard_error = nullptr);

// The transitions between consecutive intervals of `samples` (indices as in the intervals),
// gravity directions from the calibrated accelerometer `accel`. `skipped` counts those dropped
// for a gap.
//
// Window (trim_to_motion): within motion_search_s of the end of interval i and of the start of
// interval i+1 the rates are tested per sample by their energy over motion_window_samples,
// E = mean ‖ω_m − ω̄‖² / (3 σ²) with the adjacent pose's mean reading ω̄ and per-axis variance σ²
// (E ≈ 1 at rest, hand tremor included). Hysteresis: the first window from each pose above
// motion_enter is surely the rotation; from there the window widens towards the pose while
// windows stay above motion_leave, i.e. until the rate is about the noise (≈ 1 σ per axis). The
// state moves from the first sample of the first quiet window before the rotation to the last
// of the first quiet window after it. What a smooth start below the noise leaves out is small
// beside a rotation's own angle random walk, and each rotation carries less rest, so less angle
// random walk, than in the fixed window (test_calibration_gyro checks both against the script's
// truth: at most 1e-4 rad left out per end; on average at most 0.1 s of rest per rotation, the
// fixed window 0.3 s or more). Under hand tremor the rest level is the tremor's and the window
// stops where the rotation falls below it, leaving out more per end; the scale error still falls
// there, the fixed window also misses the starts the detector let into its intervals. A false start
// at rest only widens the window. Where no motion is found (or without trimming) the window runs
// from margin_s before the end of interval i to margin_s after the start of interval i+1: a
// detector calls the first samples of a gentle (minimum-jerk) start still, and a rotation left out
// there would bias the scale factors.
//
// Gravity directions: the mean over the interval's samples outside the windows of its two
// rotations (a detector that let the slow start of a rotation into the interval would tilt the
// mean towards it; the accelerometer fit's magnitudes do not see that, the direction does).
std::vector<GyroTransition> gyro_transitions(const std::vector<ImuSample>& samples,
                                             const std::vector<StaticInterval>& intervals,
                                             const TriadErrorModel& accel,
                                             const GyroCalibrationSettings& settings = {},
                                             int* skipped = nullptr);

// T_g and K_g from the transitions with b_g fixed. Throws CalibrationError with too few
// transitions (< 3) or rotations that do not separate the parameters (all about one axis).
GyroCalibration calibrate_gyro(const std::vector<GyroTransition>& transitions,
                               const Vec3& bias_rad_s, const GyroCalibrationSettings& settings);

// The gravity direction after the transition predicted with `model` (Rᵀ u_from).
Vec3 predict_up(const GyroTransition& transition, const TriadErrorModel& model);
// Angle between predicted and measured gravity direction, rad, per transition.
std::vector<double> gyro_angle_errors(const std::vector<GyroTransition>& transitions,
                                      const TriadErrorModel& model);

}  // namespace forearm
