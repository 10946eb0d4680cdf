#pragma once
// Strapdown position tracking by double integration (thesis §3.5, §5.2 eq. 5.8–5.11): the
// orientation q_LS from the gyro by the first-order scheme (integrate_euler, eq. 5.6–5.7), the
// specific force rotated into L and gravity removed, a = q a_m q* − (0, 0, g) (eq. 5.9), then
// forward Euler v_{k+1} = v_k + a_k·dt (5.10), s_{k+1} = s_k + v_k·dt (5.11). Not for control:
// for the error propagation of §6.2.3 (noise/position_error.hpp) and the position of a recorded
// session (forearm-track --replay --position).
//
// Sample convention (orientation_integration.hpp): sample k first moves q from t_{k−1} to t_k
// with ω_k, then its specific force is rotated with that q.

#include "orientation/orientation_integration.hpp"
#include "common/quaternion.hpp"

#include <cstdint>
#include <vector>

namespace forearm {

struct PositionState {
  Quat q_ls = Quat::Identity();
  Vec3 v_m_s = Vec3::Zero();
  Vec3 s_m = Vec3::Zero();
};

inline void position_step(PositionState& st, const Vec3& gyro, const Vec3& accel, double dt,
                          double g) {
  st.q_ls = integrate_euler(st.q_ls, gyro, dt);
  const Vec3 a = rotate(st.q_ls, accel) - Vec3(0.0, 0.0, g);  // eq. 5.9
  st.s_m += st.v_m_s * dt;                                    // eq. 5.11
  st.v_m_s += a * dt;                                         // eq. 5.10
}

// Position as an analysis output of a recorded session (forearm-track --replay --position): the
// double integration of eq. 5.9-5.11 with the rate the tracker's bias estimator corrected, and
// optional zero-velocity updates (§3.5): on a sample judged still the velocity is set to zero,
// which bounds the error a specific-force error integrates to (σs ∝ t^1.5, eq. 5.5) by the
// length of one movement instead of the session. Still = the gyro bias estimator's block decision
// (adaptive to the sensor's noise) and, since that decision lags a movement's start by up to a
// block, the sample itself: its rate and its acceleration without gravity both small.
//
// The orientation is its own gyro integration (integrate_exact), not the tracker's aided filter:
// those filters pull the tilt towards the apparent vertical during a movement (β·t: 2° after a
// 1-s slide with Madgwick's default), and every degree leaks 0.17 m/s² of gravity into the
// acceleration; the gyro alone keeps the tilt over the seconds between rests. L is levelled with
// the accelerometer where the integration starts: with zero-velocity updates the first still
// sample (nothing is integrated before it, as v is unknown there; the origin is there), without
// them the first sample. A record should therefore start at rest.
struct PositionTrackingSettings {
  double g = kStandardGravity;
  bool zero_velocity_updates = true;
  double zupt_max_rate_rad_s = 0.1;   // a sample turning faster is moving, whatever the block said
  double zupt_max_accel_m_s2 = 0.15;  // |a_L − g e_z| above this: moving
};

struct PositionTrackingState {
  bool started = false;
  Quat q_ls = Quat::Identity();
  Vec3 v_m_s = Vec3::Zero();
  Vec3 s_m = Vec3::Zero();
  bool zero_velocity = false;  // the last sample's update set v to zero
  int64_t zero_velocity_updates = 0;
};

// Sample k: specific force a_k and rate ω_k with the bias removed, dt = t_k − t_{k−1} (0 for a
// sample the tracker did not integrate: the first, or after a gap; position and velocity are
// held over it), `still` the bias estimator's decision for it.
inline void position_tracking_step(const PositionTrackingSettings& s, PositionTrackingState& st,
                                   const Vec3& accel, const Vec3& rate_rad_s, double dt,
                                   bool still) {
  const Quat level = Quat::FromTwoVectors(accel, Vec3::UnitZ()).normalized();
  if (st.started && dt > 0.0) st.q_ls = integrate_exact(st.q_ls, rate_rad_s, dt);
  const Quat q = st.started ? st.q_ls : level;
  const Vec3 a = rotate(q, accel) - Vec3(0.0, 0.0, s.g);  // eq. 5.9
  const bool at_rest =
      still && rate_rad_s.norm() <= s.zupt_max_rate_rad_s && a.norm() <= s.zupt_max_accel_m_s2;
  st.zero_velocity = false;
  if (!st.started) {
    if (s.zero_velocity_updates && !at_rest) return;
    st.started = true;
    st.q_ls = level;
    st.zero_velocity = s.zero_velocity_updates;
    return;
  }
  if (dt <= 0.0) return;
  st.s_m += st.v_m_s * dt;  // eq. 5.11
  st.v_m_s += a * dt;       // eq. 5.10
  if (s.zero_velocity_updates && at_rest) {
    st.v_m_s.setZero();
    st.zero_velocity = true;
    ++st.zero_velocity_updates;
  }
}

}  // namespace forearm
