#pragma once
// Scripted forearm motion with known ground truth, for the simulator and for tests.
//
// The forearm orientation is q_NB(t) = q_NB0 ⊗ Rz(ψ) ⊗ Ry(θ) ⊗ Rx(ρ): ψ is a sweep about the
// forearm's z (shoulder rotation, moves φ1), θ a rotation about its y (elbow flexion, moves φ2),
// ρ a rotation about its x (pronation/supination of the forearm, moves neither set-point).
// Between keyframes each angle follows a minimum-jerk profile, so rates and accelerations are
// continuous and zero at every keyframe, like a person's point-to-point movement. The elbow (the
// centre of these rotations) may move too, by the same profile (the hand's translation while the
// arm moves, cm scale): the simulator puts the sensor at a lever arm from it.

#include "common/quaternion.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace forearm {

struct MotionKeyframe {
  double t_s = 0.0;
  double yaw_rad = 0.0;           // ψ about B z
  double pitch_rad = 0.0;         // θ about B y
  double roll_rad = 0.0;          // ρ about B x
  Vec3 elbow_n_m = Vec3::Zero();  // displacement of the rotation centre in N
};

struct MotionScript {
  std::string name = "static";
  Quat q_nb0 = Quat::Identity();          // forearm orientation for zero angles
  std::vector<MotionKeyframe> keyframes;  // sorted by time; held before the first, after the last
  double duration_s() const { return keyframes.empty() ? 0.0 : keyframes.back().t_s; }
};

struct ForearmState {
  Quat q_nb = Quat::Identity();        // maps B to N
  Vec3 omega_b_rad_s = Vec3::Zero();   // angular rate in B
  Vec3 alpha_b_rad_s2 = Vec3::Zero();  // angular acceleration in B (d/dt of omega_b)
  double yaw_rad = 0, pitch_rad = 0, roll_rad = 0;
  Vec3 elbow_n_m = Vec3::Zero();           // the rotation centre's displacement in N
  Vec3 elbow_accel_n_m_s2 = Vec3::Zero();  // and its acceleration
};

// The state at time t (s since the start of the script).
ForearmState forearm_motion_at(const MotionScript& script, double t_s);

// Holds one orientation for `duration_s`.
MotionScript static_motion(const Quat& q_nb, double duration_s);

// A calibration sequence (thesis §5.1, Tedaldi et al.): `poses` static orientations whose
// gravity directions cover the sphere (a Fibonacci lattice, randomly turned and shuffled by the
// seed, with a random heading each), held `hold_s` each, joined by minimum-jerk rotations at
// about `rotation_rate_rad_s` peak. The first pose starts at t = 0: no long initial rest.
struct CalibrationSequenceSettings {
  int poses = 50;
  double hold_s = 3.5;
  double rotation_rate_rad_s = deg_to_rad(90.0);
  double min_transition_s = 1.0;
  uint64_t seed = 1;
};
MotionScript calibration_sequence(const CalibrationSequenceSettings& settings);

// The static intervals of a calibration sequence, [start, end] in s, for tests.
std::vector<std::pair<double, double>> static_intervals(const MotionScript& script);

// Forearm-like use: a rest, then movements of movement_s (drawn in range) made of aimed
// point-to-point submovements within human ranges (shoulder rotation ψ, elbow flexion θ,
// pronation/supination ρ), separated by rests. Each submovement also moves the elbow to a point
// drawn within ±translation_range_m per axis of where it started (from a random stream of its
// own, so the angles do not depend on it). Deterministic for a seed.
struct ForearmLikeSettings {
  double duration_s = 600.0;
  double initial_rest_s = 2.0;
  double rest_min_s = 1.0, rest_max_s = 3.0;
  double movement_min_s = 5.0, movement_max_s = 15.0;
  double submovement_min_s = 0.4, submovement_max_s = 1.2;
  double yaw_range_rad = deg_to_rad(40.0);
  double pitch_min_rad = deg_to_rad(-30.0), pitch_max_rad = deg_to_rad(60.0);
  double roll_range_rad = deg_to_rad(80.0);
  double max_rate_rad_s = deg_to_rad(300.0);  // peak angular rate of any one angle
  double translation_range_m = 0.02;
  uint64_t seed = 1;
};
MotionScript forearm_like_motion(const ForearmLikeSettings& settings);

// The demo's script: rest, then sweeps about z, y and x separately and together, within the
// ±18° of forearm motion that k = 5 maps to the whole wrist range. Rest for `rest_s` first
// (the time to activate control), `duration_s` in all.
MotionScript demo_motion_script(double duration_s = 8.0, double rest_s = 1.0);

}  // namespace forearm
