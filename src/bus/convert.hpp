#pragma once
// Between the plain structs the algorithms use and the LCM messages on the bus.

#include "common/imu_sample.hpp"
#include "common/quaternion.hpp"

#include "forearm/imu_sample_t.hpp"

namespace forearm::bus {

inline ImuSample from_message(const imu_sample_t& m) {
  ImuSample s;
  s.device_time_us = m.device_time_us;
  s.counter = m.device_counter;
  s.gyro_rad_s = Vec3(m.gyro_rad_s[0], m.gyro_rad_s[1], m.gyro_rad_s[2]);
  s.accel_m_s2 = Vec3(m.accel_m_s2[0], m.accel_m_s2[1], m.accel_m_s2[2]);
  s.temperature_c = (m.flags & imu_sample_t::FLAG_TEMPERATURE_VALID)
                        ? m.temperature_c
                        : std::numeric_limits<double>::quiet_NaN();
  return s;
}

inline void to_array(const Vec3& v, double out[3]) {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = v.z();
}

inline Vec3 to_vec3(const double v[3]) { return Vec3(v[0], v[1], v[2]); }

}  // namespace forearm::bus
