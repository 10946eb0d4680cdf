#pragma once
// What an IMU calibration is and how it is applied (thesis §5.1, §6.1.4; Tedaldi et al. 2014): the
// accelerometer and gyro error models (eq. 3.2–3.5), the biases' temperature polynomial, and the
// figures that say how good they are. How one is made from a recording is calibrate_imu.hpp (the
// front door of this library); its file is calibration_file.hpp.

#include "calibration/sensor_error_model.hpp"
#include "calibration/accel_calibration.hpp"  // CalibrationError
#include "common/imu_sample.hpp"

#include <array>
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

}  // namespace forearm
