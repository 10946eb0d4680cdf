#pragma once
// Madgwick's gradient-descent orientation filter, IMU version (gyro + accelerometer; thesis §3.4,
// ref. [38], and the report ref. [34]). Per sample the gyro rate is integrated and the estimate
// is pulled, at a fixed angular rate β, down the normalised gradient of the vector-matching cost
// f(q) = q* ⊗ (0, e_z) ⊗ q − a/|a| (ref. [38] eq. 25-26 with the earth reference d = e_z, since
// the accelerometer reads +g up at rest):
//     q⁻ = q_{k-1} ⊗ exp(½ (0, ω_k) dt),   q_k = normalise( q⁻ − w · β · ∇f(q⁻)/|∇f(q⁻)| · dt ).
// The gradient is taken at the gyro prediction q⁻, at t_k like a_k (ref. [38] takes it at
// q_{k-1}, one sample old, which matters at fast rotations). The gyro part is the exact step
// (orientation_integration.hpp), so β = 0 or w = 0 reproduce integrate_exact; w is the adaptive
// accelerometer weight (accel_aiding.hpp, refs. [39], [40]).
// One parameter: β ≈ √(3/4)·ω̃ for a gyro error ω̃ (ref. [38] eq. 50); the filter has no bias
// state, so it cannot remove a gyro bias, only bound the tilt error it causes (about ω_b/β).
//
// Convention: q = q_NS, dq/dt = ½ q ⊗ (0, ω_S); sample k moves q_{k-1} to q_k with
// dt = t_k − t_{k-1} (orientation_integration.hpp).
//
// The step in two forms: madgwick_step_textbook, the equations above as written (read this one
// first), and madgwick_step, the fast form the tracker runs, equal to it up to rounding
// (test_filter_equivalence.cpp; bench_filters times both).

#include "common/quaternion.hpp"
#include "orientation/accel_aiding.hpp"
#include "orientation/orientation_integration.hpp"

#include <algorithm>
#include <cmath>

namespace forearm {

struct MadgwickSettings {
  double beta = 0.033;  // rad/s; ref. [38] used 0.033 for the IMU case
  // Small errors are corrected slowly (mahony.hpp, "Small errors"): below a gradient norm of
  // small_gradient (|∇f| ≈ 2 sin of the tilt error, so about 2°) the step shrinks with
  // (|∇f|/small_gradient)². Madgwick's fixed-length step would otherwise keep the estimate
  // jittering by β·dt per sample about the accelerometer's up, and correct in a second the error a
  // movement left: both show in 5-s windows of the relative orientation.
  double small_gradient = 2.0 * std::sin(deg_to_rad(2.0));
  AccelWeightSettings accel;
};

struct MadgwickState {
  Quat q = Quat::Identity();
  MotionGateState gate;  // accel_aiding.hpp
};

// The equations above, step by step with Eigen expressions: q⁻ from the gyro, the gradient
// ∇f = J^T f of ref. [38] eq. 25-26 at q⁻, a step of w·β·dt down its direction, renormalised.
inline void madgwick_step_textbook(const MadgwickSettings& s, MadgwickState& st, const Vec3& gyro,
                                   const Vec3& accel, double dt) {
  Quat r = st.q * rotation_step(gyro, dt);
  const double a_norm = accel.norm();
  const double gate = motion_gate(s.accel, st.gate, gyro, accel, dt);
  const double w = a_norm > 0.0 ? gate * accel_weight_textbook(s.accel, a_norm) : 0.0;
  if (w > 0.0 && s.beta > 0.0) {
    const Quat q = r;
    const Vec3 v = accel / a_norm;
    const Vec3 f = up_in_sensor(q) - v;
    const double q0 = q.w(), q1 = q.x(), q2 = q.y(), q3 = q.z();
    const double g0 = -2.0 * q2 * f.x() + 2.0 * q1 * f.y();
    const double g1 = 2.0 * q3 * f.x() + 2.0 * q0 * f.y() - 4.0 * q1 * f.z();
    const double g2 = -2.0 * q0 * f.x() + 2.0 * q3 * f.y() - 4.0 * q2 * f.z();
    const double g3 = 2.0 * q1 * f.x() + 2.0 * q2 * f.y();
    const double n2 = g0 * g0 + g1 * g1 + g2 * g2 + g3 * g3;
    // At the minimum the gradient vanishes and its direction is noise: no correction then.
    if (n2 > 1e-30) {
      const double norm = std::sqrt(n2), g0 = s.small_gradient;
      const double k = w * s.beta * dt * std::min(1.0 / norm, norm / (g0 * g0));
      r = Quat(r.w() - k * g0, r.x() - k * g1, r.y() - k * g2, r.z() - k * g3);
    }
  }
  st.q = renormalize_near_unit(r);
}

// The fast form: inline, and written for the dependency chain through q (each sample feeds the
// next, as in the tracker), not for the operation count: what depends only on the sample (the gyro
// step, 1/|a|, the weight) runs ahead of the chain; on the chain are the product, the gradient in
// closed form, one √ and one ÷ side by side, and a renormalisation whose norm is known without
// waiting for the corrected quaternion. Equal to madgwick_step_textbook up to rounding.
inline void madgwick_step(const MadgwickSettings& s, MadgwickState& st, const Vec3& gyro,
                          const Vec3& accel, double dt) {
  // --- From the sample alone. ---
  const Quat d = rotation_step_estrin(gyro.x(), gyro.y(), gyro.z(), dt);  // eq. 3.12
  const double a2 = accel.squaredNorm();
  const double a_norm = std::sqrt(a2);
  const double w = aiding_weight(s.accel, st.gate, gyro, accel, a_norm, dt);
  // A weight of zero (also for |a| = 0 or a non-finite a) makes the correction exactly zero by
  // selection, not by a branch: the weight changes sample by sample when a rest is disturbed (the
  // gate opening and closing, a knock), where a branch on it would be mispredicted. The measured up is zeroed too, so that a NaN reading cannot leak
  // into the gradient (0 · NaN).
  const bool use = w > 0.0;
  const double inv_a = a_norm * (1.0 / a2);                // 1/|a|, the √ and the ÷ side by side
  const double hv1 = use ? 0.5 * accel.x() * inv_a : 0.0;  // v/2, v_z: J^T v/4 is linear in these
  const double hv2 = use ? 0.5 * accel.y() * inv_a : 0.0;
  const double v3 = use ? accel.z() * inv_a : 0.0;
  const double c = use ? w * s.beta * dt : 0.0;  // the step length w·β·dt

  // --- The chain. r = q⁻, the gyro prediction at t_k, where a_k was measured. ---
  const double q0 = st.q.w(), q1 = st.q.x(), q2 = st.q.y(), q3 = st.q.z();
  const double rw = (q0 * d.w() - q1 * d.x()) - (q2 * d.y() + q3 * d.z());
  const double rx = (q0 * d.x() + q1 * d.w()) + (q2 * d.z() - q3 * d.y());
  const double ry = (q0 * d.y() + q2 * d.w()) + (q3 * d.x() - q1 * d.z());
  const double rz = (q0 * d.z() + q3 * d.w()) + (q1 * d.y() - q2 * d.x());
  // G = ∇f/4, ∇f = J^T (up(r) − v) split as J^T up(r) − J^T v (only the direction of ∇f is used,
  // and the factor 4 is exact). With p = x² + y² and n = |r|², the products of up's entries
  // cancel to J^T up(r) = 4 (w p, x (p + n − 1), y (p + n − 1), z p), so the predicted up need
  // not be formed. n − 1 is not quite 0: the Newton renormalisation of the last step leaves |q|²
  // about 1e-7 from 1 (renormalize_near_unit); n = |q|² |d|² is ready before r is.
  const double nr = ((q0 * q0 + q1 * q1) + (q2 * q2 + q3 * q3)) * d.squaredNorm();
  const double p = rx * rx + ry * ry;
  const double pn = p + (nr - 1.0);
  const double g0 = p * rw - (hv2 * rx - hv1 * ry);
  const double g1 = pn * rx - ((hv2 * rw + hv1 * rz) - v3 * rx);
  const double g2 = pn * ry - ((hv2 * rz - hv1 * rw) - v3 * ry);
  const double g3 = p * rz - (hv1 * rx + hv2 * ry);
  const double n2 = (g0 * g0 + g1 * g1) + (g2 * g2 + g3 * g3);
  // At the minimum the gradient vanishes and its direction is noise: no correction then.
  if (!(n2 > 1e-30 / 16)) {
    st.q = renormalize_near_unit(Quat(rw, rx, ry, rz));
    return;
  }
  // k = c · min(1/|G|, 16 |G|/small_gradient²) (|∇f| = 4 |G|) = √n2 · (c/n2 or 16 c/sg²), the
  // branch chosen by 16 n2 against sg² (the same test, squared): the only operations after the
  // square root are one product for k and the three below; the division runs beside the root.
  const double sg2 = s.small_gradient * s.small_gradient;
  const bool full = 16.0 * n2 > sg2;
  const double c_small = c * (16.0 / sg2);
  const double root = std::sqrt(n2), c_inv_n2 = c * (1.0 / n2);
  const double k = root * (full ? c_inv_n2 : c_small);
  // The corrected r' = r − k G has |r'|² = |r|² − 2k r·G + k² n2, so the Newton factor
  // (3 − |r'|²)/2 of renormalize_near_unit follows from k at once; k² n2 (c², or c_small² n2²)
  // needs no root.
  const double k2n2 = full ? c * c : c_small * c_small * (n2 * n2);
  const double rg = (rw * g0 + rx * g1) + (ry * g2 + rz * g3);
  const double f = (1.5 - 0.5 * (nr + k2n2)) + k * rg;
  const Quat corrected(rw - k * g0, rx - k * g1, ry - k * g2, rz - k * g3);
  // renormalize_near_unit's choice: the Newton step for |r'|² within 1e-3 of 1, i.e. f within
  // 5e-4 of 1 (β·dt ≈ 3e-4 keeps it there), the full normalisation farther.
  st.q = std::fabs(f - 1.0) < 0.5e-3
             ? Quat(corrected.w() * f, corrected.x() * f, corrected.y() * f, corrected.z() * f)
             : renormalize_near_unit(corrected);
}

}  // namespace forearm
