#pragma once
// The systematic error model of an accelerometer or gyroscope triad (thesis eq. 3.2-3.5,
// Tedaldi et al. 2014):
//   a0 = T_a K_a (a_m − b_a),    ω0 = T_g K_g (ω_m − b_g)
// T maps the non-orthogonal sensing axes onto an orthogonal frame (small angles), K is the
// diagonal scale correction, b the bias. The accelerometer's orthogonal frame is aligned with its
// x axis and has its y axis in the sensing x-y plane, so T_a is upper triangular (3 angles); the
// gyro's T_g is full (6 angles), relative to the accelerometer's orthogonal frame.
//
// correct() is what a calibration applies to readings; distort() is its inverse, what a
// simulator applies to the truth.

#include "common/quaternion.hpp"

#include <array>

namespace forearm {

struct TriadErrorModel {
  Mat3 misalignment = Mat3::Identity();  // T
  Vec3 scale = Vec3::Ones();             // diagonal of K
  Vec3 bias = Vec3::Zero();              // b, in the reading's unit
};

// T_a of eq. 3.4 from (α_yz, α_zy, α_zx), rad.
Mat3 accel_misalignment(double alpha_yz, double alpha_zy, double alpha_zx);

// T_g of eq. 3.4 from (β_yz, β_zy, β_xz, β_zx, β_xy, β_yx), rad.
Mat3 gyro_misalignment(const std::array<double, 6>& beta);

// a0 = T K (a_m − b): the corrected reading (eq. 3.2, 3.3).
inline Vec3 correct(const TriadErrorModel& m, const Vec3& reading) {
  return m.misalignment * (m.scale.asDiagonal() * (reading - m.bias));
}

// a_m = (T K)⁻¹ a0 + b: the reading a sensor with these errors gives for the true value.
Vec3 distort(const TriadErrorModel& m, const Vec3& true_value);

}  // namespace forearm
