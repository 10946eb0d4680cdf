#pragma once
// One IMU sample as plain data, the form every algorithm takes (the bus form is
// forearm::imu_sample_t; bus/convert.hpp converts). SI units, sensor frame S.

#include "common/quaternion.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

namespace forearm {

struct ImuSample {
  int64_t device_time_us = 0;
  int64_t counter = 0;
  Vec3 gyro_rad_s = Vec3::Zero();
  Vec3 accel_m_s2 = Vec3::Zero();
  double temperature_c = std::numeric_limits<double>::quiet_NaN();
};

// True when every rate and acceleration component is finite; anything else must not reach an
// integrator (one NaN would poison the orientation for good).
inline bool is_finite(const ImuSample& s) {
  return s.gyro_rad_s.allFinite() && s.accel_m_s2.allFinite();
}

}  // namespace forearm
