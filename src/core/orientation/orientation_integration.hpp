#pragma once
// Gyro-only orientation integration of dq_NS/dt = ½ q_NS ⊗ (0, ω_S) (docs/design.md, thesis eq.
// 2.15).
//
// Sample convention, used everywhere in forearm: IMU sample k carries the rate ω_k and the device
// time t_k; it moves the state from q_{k-1} (at t_{k-1}) to q_k (at t_k) with dt = t_k − t_{k-1}.
// The rate is held constant over that interval. Both steps are inline and allocation-free: the
// tracker runs one per sample and the benchmark measures them directly.
//
// Eq. 3.12, the step quaternion, lives here and only here (rotation_step); every filter uses it.

#include "common/quaternion.hpp"

#include <cmath>
#include <string>

namespace forearm {

// The tracker's one selection point for the orientation estimate. The first two integrate the
// gyro alone (this header); the others also use the accelerometer and are stepped through
// orientation_estimator.hpp, which dispatches on this value.
enum class Filter {
  kEuler,     // first-order Euler with renormalisation, as in the thesis (eq. 5.13-5.14)
  kExact,     // exact update for a rate constant over the step (eq. 3.9-3.12)
  kMadgwick,  // gradient-descent filter (ref. [38]), madgwick.hpp
  kMahony,    // complementary filter with integral bias feedback (ref. [41]), mahony.hpp
  kEkf,       // multiplicative EKF with a gyro-bias state (ref. [33]), orientation_ekf.hpp
};

// Forward Euler step q + ½ q ⊗ (0, ω) dt (eq. 5.13), then renormalisation (eq. 5.14).
inline Quat integrate_euler(const Quat& q, const Vec3& omega, double dt) {
  const double h = 0.5 * dt;
  const double wx = omega.x() * h, wy = omega.y() * h, wz = omega.z() * h;
  // q ⊗ (0, ω h) expanded; the body rate multiplies from the right.
  const double w = q.w() - q.x() * wx - q.y() * wy - q.z() * wz;
  const double x = q.x() + q.w() * wx + q.y() * wz - q.z() * wy;
  const double y = q.y() + q.w() * wy - q.x() * wz + q.z() * wx;
  const double z = q.z() + q.w() * wz + q.x() * wy - q.y() * wx;
  const double inv_norm = 1.0 / std::sqrt(w * w + x * x + y * y + z * z);
  return Quat(w * inv_norm, x * inv_norm, y * inv_norm, z * inv_norm);
}

// Below this a² (a = |ω| dt/2 < 0.25 rad: 14° per sample, 2800 °/s at 100 Hz) both forms of the
// step use the Taylor series, beyond it std::cos and std::sin.
constexpr double kRotationStepSeriesA2 = 0.0625;

// The step quaternion exp(½ (0, ω) dt) = (cos(|ω|dt/2), ω/|ω| sin(|ω|dt/2)) of eq. 3.12.
// cos(a) and sin(a)/a are both functions of a², so small steps need neither sqrt nor trig:
// their Taylor series to a¹⁰, in Horner's form, are exact to double precision
// for a² < kRotationStepSeriesA2.
inline Quat rotation_step(const Vec3& omega, double dt) {
  const double h = 0.5 * dt;
  const Vec3 half_angle = omega * h;  // axis · a, with a = |ω| dt / 2
  const double a2 = half_angle.squaredNorm();
  double c, s_over_a;
  if (a2 < kRotationStepSeriesA2) {
    c = 1.0 +
        a2 * (-1.0 / 2 + a2 * (1.0 / 24 + a2 * (-1.0 / 720 + a2 * (1.0 / 40320 - a2 / 3628800))));
    s_over_a =
        1.0 + a2 * (-1.0 / 6 +
                    a2 * (1.0 / 120 + a2 * (-1.0 / 5040 + a2 * (1.0 / 362880 - a2 / 39916800))));
  } else {
    const double a = std::sqrt(a2);
    c = std::cos(a);
    s_over_a = std::sin(a) / a;
  }
  return Quat(c, half_angle.x() * s_over_a, half_angle.y() * s_over_a, half_angle.z() * s_over_a);
}

// q/|q|, for a q whose norm is close to 1 (|q|² within 1e-3 of 1) by one Newton step of 1/√n
// about n = 1, (3 − n)/2, without a square root or a division: its error is quadratic in |q|² − 1
// (below 1e-6 at the limit, double precision for the rounding-sized drift of a filter step); a
// farther one is normalised in full.
inline Quat renormalize_near_unit(const Quat& r) {
  const double n = r.w() * r.w() + r.vec().squaredNorm();
  const double s = std::fabs(n - 1.0) < 1e-3 ? 0.5 * (3.0 - n) : 1.0 / std::sqrt(n);
  return Quat(r.w() * s, r.x() * s, r.y() * s, r.z() * s);
}

// Exact constant-rate update q ⊗ q̃ (eq. 3.9-3.12 in the body-rate form of eq. 2.15). The step
// is unit to rounding, so the norm drifts only by rounding; one Newton step of 1/√n about n = 1,
// (3 − n)/2, removes that drift to double precision without a square root or a division.
inline Quat integrate_exact(const Quat& q, const Vec3& omega, double dt) {
  const Quat r = q * rotation_step(omega, dt);
  const double s = 0.5 * (3.0 - (r.w() * r.w() + r.vec().squaredNorm()));
  return Quat(r.w() * s, r.x() * s, r.y() * s, r.z() * s);
}

// Gyro-only step; the aided kinds fall back to the exact update here (their correction needs the
// accelerometer and a filter state: orientation_step in orientation_estimator.hpp).
inline Quat integrate(Filter filter, const Quat& q, const Vec3& omega, double dt) {
  return filter == Filter::kEuler ? integrate_euler(q, omega, dt) : integrate_exact(q, omega, dt);
}

// "euler" / "exact" / "madgwick" / "mahony" / "ekf"; parse_filter throws
// std::invalid_argument naming the accepted values.
std::string filter_name(Filter filter);
Filter parse_filter(const std::string& name);

}  // namespace forearm
