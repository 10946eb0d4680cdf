#pragma once
// The calibration file: one JSON document per device serial holding an ImuCalibration
// (imu_calibration.hpp; model of thesis eq. 3.2–3.5, temperature polynomial of §6.1.4).
// Versioned ("format": "forearm-calibration", "version": 1); units are in the field names
// (b_m_s2, b_rad_s, misalignment_deg, …); T is a 3×3 array of rows, K the 3 diagonal scale
// factors. Loading checks every field and throws CalibrationFileError naming the file and the
// field ("calib.json: accel.T: expected 3 rows of 3 numbers"). A newer version than this code
// reads is refused rather than half-read.
//
// Example (abridged):
//   {"format": "forearm-calibration", "version": 1, "device_serial": "BMX055-0042",
//    "g_m_s2": 9.80665,
//    "accel": {"T": [[1,-0.01,0.02],[0,1,-0.015],[0,0,1]], "K": [1.01,0.99,1.0],
//              "b_m_s2": [0.2,-0.1,0.3], ...},
//    "gyro": {"T": [[...]], "K": [...], "b_rad_s": [...], ...},
//    "temperature": null | {"reference_c": 25, "order": 3,
//                           "accel_bias_m_s2_per_K^i": [[c1x,c1y,c1z],[c2…],[c3…]],
//                           "gyro_bias_rad_s_per_K^i": [[…],[…],[…]]}}

#include "calibration/imu_calibration.hpp"

#include <nlohmann/json_fwd.hpp>

#include <stdexcept>
#include <string>

namespace forearm {

constexpr int kCalibrationFileVersion = 1;

class CalibrationFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The JSON forms the file uses: a number (NaN, which JSON lacks, as null), a vector of three, a
// 3×3 matrix as nested rows. Summaries written next to calibration files use the same.
nlohmann::json json_number(double value);
nlohmann::json json_vec3(const Vec3& v);
nlohmann::json json_rows(const Mat3& m);

nlohmann::json calibration_to_json(const ImuCalibration& calibration);
// `where` names the source in messages (a path).
ImuCalibration calibration_from_json(const nlohmann::json& j, const std::string& where);

// A short name for a calibration that changes with its content: "<device_serial>-<8 hex digits
// of a hash of its JSON form>", e.g. "sim:7-3fa2c91b". TRACKER_STATUS and CALIBRATION carry it
// so a log says which parameters were in effect.
std::string calibration_id(const ImuCalibration& calibration);

// Writes atomically (a temporary next to it, then rename) so a reader never sees half a file.
void save_calibration_file(const std::string& path, const ImuCalibration& calibration);
ImuCalibration load_calibration_file(const std::string& path);

}  // namespace forearm
