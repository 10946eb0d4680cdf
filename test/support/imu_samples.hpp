#pragma once
// Hand-built IMU samples for tracker tests: sample k at `rate_hz` on the device clock, reading
// `gyro` and gravity (+g up, sensor z up).

#include "common/imu_sample.hpp"

#include <cmath>

namespace forearm::test {

inline ImuSample level_sample(int64_t k, const Vec3& gyro_rad_s = Vec3::Zero(),
                              double rate_hz = 100.0) {
  ImuSample s;
  s.device_time_us = int64_t(std::llround(double(k) * 1e6 / rate_hz));
  s.counter = k;
  s.gyro_rad_s = gyro_rad_s;
  s.accel_m_s2 = Vec3(0, 0, kStandardGravity);
  return s;
}

}  // namespace forearm::test
