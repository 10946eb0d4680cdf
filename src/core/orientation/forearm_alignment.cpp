#include "orientation/forearm_alignment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace forearm {
namespace {

std::string format(const char* fmt, double a, double b = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

}  // namespace

AlignmentResult align_forearm(const AlignmentPose& v, const AlignmentPose& h,
                              const AlignmentSettings& s) {
  AlignmentResult r;
  const char* names[2] = {"vertical", "horizontal"};
  const AlignmentPose* poses[2] = {&v, &h};
  for (int i = 0; i < 2; ++i) {
    const AlignmentPose& p = *poses[i];
    if (!p.mean_accel_m_s2.allFinite() || p.mean_accel_m_s2.norm() < 1e-6) {
      r.reason = std::string("the ") + names[i] + " pose has no valid accelerometer mean";
      return r;
    }
    if (p.duration_s < s.min_duration_s) {
      r.reason = std::string("the ") + names[i] + " pose was held " +
                 format("%.1f s, need %.1f s", p.duration_s, s.min_duration_s);
      return r;
    }
    if (p.rms_gyro_rad_s > s.max_rms_gyro_rad_s) {
      r.reason = std::string("the forearm moved during the ") + names[i] +
                 format(" pose (%.1f deg/s RMS, limit %.1f): hold it still",
                        rad_to_deg(p.rms_gyro_rad_s), rad_to_deg(s.max_rms_gyro_rad_s));
      return r;
    }
    if (std::abs(p.mean_accel_m_s2.norm() - s.g) > s.max_gravity_error * s.g) {
      r.reason = std::string("the ") + names[i] +
                 format(" pose reads %.2f m/s^2, not g = %.2f: hold it still",
                        p.mean_accel_m_s2.norm(), s.g);
      return r;
    }
  }
  const Vec3 x = -v.mean_accel_m_s2.normalized();
  const Vec3 z_measured = h.mean_accel_m_s2.normalized();
  r.axis_angle_deg = rad_to_deg(std::acos(std::clamp(x.dot(z_measured), -1.0, 1.0)));
  if (std::abs(r.axis_angle_deg - 90.0) > s.max_axis_error_deg) {
    r.reason = format(
        "the two poses are %.0f deg apart, not 90 (limit +-%.0f): hold the forearm vertical "
        "(hand down), then horizontal",
        r.axis_angle_deg, s.max_axis_error_deg);
    return r;
  }
  const Vec3 y = z_measured.cross(x).normalized();  // (5.15)
  const Vec3 z = x.cross(y);
  r.a_sb.col(0) = x;  // (5.16)
  r.a_sb.col(1) = y;
  r.a_sb.col(2) = z;
  r.q_sb = Quat(r.a_sb).normalized();
  r.accepted = true;
  r.reason = "ok";
  return r;
}

}  // namespace forearm
