#pragma once
// Scripted forearm motion with known ground truth, for the simulator and for tests.
//
// The forearm orientation is q_NB(t) = q_NB0 ⊗ Rz(ψ) ⊗ Ry(θ) ⊗ Rx(ρ): ψ is a sweep about the
// forearm's z (shoulder rotation, moves φ1), θ a rotation about its y (elbow flexion, moves φ2),
// ρ a rotation about its x (pronation/supination of the forearm, moves neither set-point).
// Between keyframes each angle follows a minimum-jerk profile, so rates and accelerations are
// continuous and zero at every keyframe, like a person's point-to-point movement.

#include "core/quaternion.hpp"

#include <string>
#include <vector>

namespace forearm {

struct MotionKeyframe {
  double t_s = 0.0;
  double yaw_rad = 0.0;    // ψ about B z
  double pitch_rad = 0.0;  // θ about B y
  double roll_rad = 0.0;   // ρ about B x
};

struct MotionScript {
  std::string name = "static";
  Quat q_nb0 = Quat::Identity();        // forearm orientation for zero angles
  std::vector<MotionKeyframe> keyframes;  // sorted by time; held before the first, after the last
  double duration_s() const { return keyframes.empty() ? 0.0 : keyframes.back().t_s; }
};

struct ForearmState {
  Quat q_nb = Quat::Identity();     // maps B to N
  Vec3 omega_b_rad_s = Vec3::Zero(); // angular rate in B
  double yaw_rad = 0, pitch_rad = 0, roll_rad = 0;
};

// The state at time t (s since the start of the script).
ForearmState forearm_motion_at(const MotionScript& script, double t_s);

// The demo's script: rest, then sweeps about z, y and x separately and together, within the
// ±18° of forearm motion that k = 5 maps to the whole wrist range. Rest for `rest_s` first
// (the time to activate control), `duration_s` in all.
MotionScript demo_motion_script(double duration_s = 8.0, double rest_s = 1.0);

}  // namespace forearm
