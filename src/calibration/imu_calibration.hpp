#pragma once
// A whole IMU calibration and how it is made and applied (thesis §5.1, §6.1.4, §6.2.1;
// Tedaldi et al. 2014): the accelerometer and gyro error models (eq. 3.2–3.5), the biases'
// temperature polynomial, and the figures that say how good they are.
//
// calibrate_imu() is the offline pipeline over one recording of static poses joined by
// rotations: static intervals are detected for several thresholds (Tedaldi's search over
// multiples of the noise floor) and the set whose accelerometer fit has the smallest residual
// variance per degree of freedom is kept; then the accelerometer fit (accel_calibration.hpp), the
// gyro bias over all intervals and the gyro fit (gyro_calibration.hpp); then a held-out
// evaluation: poses (and rotations) are split into folds, each fold is predicted by a fit to the
// others, and the mean absolute error of ‖a0‖ − g per pose mean (eq. 6.1, Table 6.2) and the
// gyro's gravity-direction error are reported before and after calibration.
//
// A live node uses the parts instead: StaticDetector per sample, calibrate_accel() on the pose
// means, then gyro_transitions()/calibrate_gyro() on the samples it kept.

#include "calibration/accel_calibration.hpp"
#include "calibration/gyro_calibration.hpp"
#include "common/imu_sample.hpp"
#include "calibration/static_detector.hpp"

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace forearm {

// b(T) = b + Σ_{i=1..3} c_i (T − reference_c)^i per axis, in the reading's units (§6.1.4,
// ref. [31]); c_i of orders above `order` are zero.
struct TemperatureBiasModel {
  bool present = false;
  double reference_c = NAN;
  int order = 0;
  double span_c = 0.0;  // temperature range of the sweep it was fitted to
  std::array<Vec3, 3> accel_m_s2{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};  // per K^i
  std::array<Vec3, 3> gyro_rad_s{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
};

inline Vec3 temperature_offset(const std::array<Vec3, 3>& c, double dT) {
  return dT * (c[0] + dT * (c[1] + dT * c[2]));
}

// The temperature model of a static record under a temperature sweep (samples with
// temperature_c), as offsets from `reference_c` (the temperature of the calibration record).
// Throws CalibrationError when the samples have no temperature or span less than 2 bins.
TemperatureBiasModel temperature_model_from_sweep(const std::vector<ImuSample>& samples,
                                                  double reference_c, double bin_c = 1.0);

struct ImuCalibration {
  std::string device_serial = "unknown";
  std::string created_utc;  // ISO 8601
  std::string source;       // what it was made from
  double g_m_s2 = kStandardGravity;
  TriadErrorModel accel, gyro;  // gyro bias at temperature.reference_c when a model is present
  TemperatureBiasModel temperature;
  // Quality, as found when it was made (NaN when unknown).
  int poses = 0, transitions = 0;
  Vec3 accel_misalignment_sigma_rad = Vec3::Constant(NAN), accel_scale_sigma = Vec3::Constant(NAN),
       accel_bias_sigma_m_s2 = Vec3::Constant(NAN);
  std::array<double, 6> gyro_misalignment_sigma_rad{NAN, NAN, NAN, NAN, NAN, NAN};
  Vec3 gyro_scale_sigma = Vec3::Constant(NAN), gyro_bias_sigma_rad_s = Vec3::Constant(NAN);
  double accel_mae_before_m_s2 = NAN, accel_mae_after_m_s2 = NAN;  // held-out, eq. 6.1
  double gyro_rms_before_rad = NAN, gyro_rms_after_rad = NAN;      // held-out direction error
};

// The calibrated sample: a0 = T_a K_a (a_m − b_a(T)), ω0 = T_g K_g (ω_m − b_g(T)), with the
// temperature offsets when the model is present and the sample has a temperature.
ImuSample apply_calibration(const ImuCalibration& calibration, const ImuSample& raw);

// The same correction split for a node whose gyro bias estimator carries the temperature model
// (gyro_bias_estimator.hpp, GyroBiasSettings::temperature_bias): the accelerometer fully
// corrected, the gyro as T_g K_g (ω_m − b_g) with only the bias at the reference temperature
// removed. Since T K is linear, subtracting gyro_temperature_bias() of the same sample from that
// rate gives exactly apply_calibration()'s ω0; the estimator then learns only what the file does
// not know (turn-on bias change), in corrected units.
ImuSample apply_calibration_except_gyro_temperature(const ImuCalibration& calibration,
                                                    const ImuSample& raw);
// T_g K_g Σ c_i (T − T_ref)^i: the temperature part of the bias, corrected units (zero without a
// model or a finite temperature).
Vec3 gyro_temperature_bias(const ImuCalibration& calibration, double temperature_c);

struct CalibrationSettings {
  double g = kStandardGravity;
  StaticDetectorSettings detector;
  // Multiples of the noise floor tried as the static threshold; the best accelerometer fit wins.
  std::vector<double> threshold_factors = {3, 4, 6, 8, 12, 16};
  AccelCalibrationSettings accel;  // its g is overwritten by `g`
  GyroCalibrationSettings gyro;
  bool gyro_fit = true;  // false: gyro bias only (no rotations in the record)
  int max_folds = 5;     // held-out evaluation (0: none)
  std::function<void(const std::string&)> progress;  // one line per step, or empty
};

struct ThresholdTrial {
  double factor = 0.0;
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
