#pragma once
// Checking the predicted drift on the static record itself (thesis §6.1.2, §6.2.3, Fig. 6.2,
// 6.9, 6.10): the record is cut into consecutive bins of 5 s (500 in the thesis), each bin is
// integrated from zero as a stream of its own, and the spread of the results across the streams
// is compared with the prediction from the identified ARW / VRW (drift_prediction.hpp).
//  - gyro: orientation by the thesis' first-order scheme (integrate_euler, eq. 5.6–5.7) from the
//    identity; the angle error per axis is the rotation vector of the result.
//  - accelerometer: velocity and position by eq. 5.10–5.11 in the sensor frame (the sensor is
//    static, so its frame is fixed); gravity is part of the removed offset.
// The bias (gyro) or offset incl. gravity (accelerometer) is the mean of a bin before the
// stream: the bin right before each stream (`kPreceding`, each stream independent), or one bin
// before the first stream shared by all (`kFirst`, the thesis' wording in §6.1.2).

#include "common/quaternion.hpp"

#include <array>
#include <string>
#include <vector>

namespace forearm {

enum class BiasBin { kPreceding, kFirst };
std::string bias_bin_name(BiasBin b);  // "preceding" | "first"
BiasBin parse_bias_bin(const std::string& text);

struct DriftVerificationSettings {
  double bin_s = 5.0;
  int bins = 500;  // streams wanted; fewer when the record is shorter (reported)
  BiasBin bias = BiasBin::kPreceding;
};

// The spread across streams at every sample time t_k = k·dt of a bin (k = 1 … L).
struct DriftSpread {
  std::vector<double> t_s;
  std::array<std::vector<double>, 3> std;  // standard deviation about the mean over streams
  std::array<std::vector<double>, 3> rms;  // root mean square about zero
  std::vector<std::array<double, 3>> end;  // each stream's value at the end of the bin
};

// Streams available in n samples: min(wanted, ⌊n/L⌋ − 1), L = round(bin_s·rate).
int drift_streams_available(int64_t n_samples, double rate_hz, const DriftVerificationSettings& s);

// gyro_rad_s: the first samples of the record (at least (streams+1)·L); result in rad.
DriftSpread verify_angle_drift(const std::vector<Vec3>& gyro_rad_s, double rate_hz,
                               const DriftVerificationSettings& s);

struct VelocityPositionSpread {
  DriftSpread velocity_m_s;
  DriftSpread position_m;
};
VelocityPositionSpread verify_velocity_position_drift(const std::vector<Vec3>& accel_m_s2,
                                                      double rate_hz,
                                                      const DriftVerificationSettings& s);

// Rotation vector (axis·angle, rad) of a unit quaternion, angle in [0, π].
Vec3 rotation_vector(const Quat& q);

}  // namespace forearm
