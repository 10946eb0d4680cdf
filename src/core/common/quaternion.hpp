#pragma once
// Quaternion and frame helpers fixing the conventions of docs/design.md in code.
//
// Hamilton quaternions, scalar first (w, x, y, z), unit. q_AB maps coordinates in frame B to
// frame A: (0, x_A) = q_AB ⊗ (0, x_B) ⊗ q_AB* (thesis eq. 2.9, 2.14). Eigen::Quaterniond's
// product is the Hamilton product and its (w, x, y, z) constructor matches; its coeffs() is
// (x, y, z, w), so serialise only through to_wxyz()/from_wxyz().

#include <Eigen/Geometry>

#include <array>

namespace forearm {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;
constexpr double kRadPerDeg = kPi / 180.0;
constexpr double deg_to_rad(double deg) { return deg * kRadPerDeg; }
constexpr double rad_to_deg(double rad) { return rad * kDegPerRad; }

// Standard gravity, the default for g (docs/design.md); local gravity is configurable where it
// matters.
constexpr double kStandardGravity = 9.80665;

inline Quat from_wxyz(const double wxyz[4]) { return Quat(wxyz[0], wxyz[1], wxyz[2], wxyz[3]); }
inline std::array<double, 4> to_wxyz(const Quat& q) { return {q.w(), q.x(), q.y(), q.z()}; }
inline void to_wxyz(const Quat& q, double out[4]) {
  out[0] = q.w();
  out[1] = q.x();
  out[2] = q.y();
  out[3] = q.z();
}

// Rotation by `angle_rad` about `axis` (normalised here), right-handed.
inline Quat axis_angle(const Vec3& axis, double angle_rad) {
  return Quat(Eigen::AngleAxisd(angle_rad, axis.normalized()));
}
inline Quat rot_x(double angle_rad) { return axis_angle(Vec3::UnitX(), angle_rad); }
inline Quat rot_y(double angle_rad) { return axis_angle(Vec3::UnitY(), angle_rad); }
inline Quat rot_z(double angle_rad) { return axis_angle(Vec3::UnitZ(), angle_rad); }

// x_A = q_AB x_B, the sandwich product of eq. 2.9 written out.
inline Vec3 rotate(const Quat& q_ab, const Vec3& x_b) { return q_ab * x_b; }

// Smallest rotation angle between two orientations, in [0, π].
inline double angle_between(const Quat& a, const Quat& b) { return a.angularDistance(b); }

// The unit quaternion with w ≥ 0 (q and −q are the same rotation).
inline Quat canonical(const Quat& q) {
  return q.w() < 0 ? Quat(-q.w(), -q.x(), -q.y(), -q.z()) : q;
}

}  // namespace forearm
